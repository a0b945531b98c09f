// The native trainer's checkpoint: a `.pgnc` file (docs/checkpoint-format.md) holding everything a
// run needs to continue where it stopped — architecture, normalisation, parameters, running
// statistics, Adam's moments, the run's progress and settings.
//
//   native::Checkpoint c = native::read_checkpoint("ckpt/checkpoint.pgnc");  // validated
//   c.progress.step += 1;
//   native::write_checkpoint("ckpt/checkpoint.pgnc", c);                     // via .tmp + rename
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "pushgn/model.hpp"
#include "trainer/normalisation.hpp"
#include "trainer/training_backend.hpp"

namespace pushgn::train::native {

struct Checkpoint {
  Architecture arch;
  std::string settings_json = "{}";  // a JSON object: the run's settings (trainer.hpp, settings_json)
  RunProgress progress;
  std::uint64_t seed = 0;  // initialisation and shuffling
  Normalisation norm;
  // As native::Network lays them out (network.hpp): P parameters, R running statistics, and
  // Adam's first and second moments, P each.
  std::vector<float> parameters, running_statistics, adam_first, adam_second;
};

// The checkpoint's bytes; throws Error if an array's size does not match the architecture.
std::vector<std::byte> serialize_checkpoint(const Checkpoint& checkpoint);
// Parses and validates checkpoint bytes; throws Error naming the first problem (`source` names
// the file). Never reads out of bounds; allocates no more than the bytes' size.
Checkpoint parse_checkpoint(std::span<const std::byte> bytes, const std::string& source = "<memory>");
// Writes `path` atomically (path.tmp, then a rename); throws Error on I/O failure.
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Reads and validates a checkpoint file.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace pushgn::train::native
