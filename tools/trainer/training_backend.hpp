// What pushgn-train's loop (trainer.cpp) needs from the code that trains the network: one
// optimiser step, the model as ModelParams, and checkpoints. The loop itself — data, schedule,
// validation on the exported model, keep-best export — is the same for every backend.
//
//   std::unique_ptr<TrainingBackend> b = make_native_backend(settings, normalisation);
//   double loss = b->step(batch, lr);                        // one Adam step
//   write_weights("w.pgnw", b->export_params(metadata));     // batch norm folded
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "pushgn/model.hpp"
#include "trainer/normalisation.hpp"
#include "trainer/push_batch.hpp"

namespace pushgn::train {

struct TrainSettings;

// Validation figures of one model (trainer.cpp computes them on the exported model).
struct Validation {
  double loss = std::numeric_limits<double>::infinity();  // the training loss, eval mode
  double position_cm = 0, orientation_deg = 0;            // mean over validation objects
};

// Where a run stands: everything beyond the network and optimiser that a resumed run needs.
struct RunProgress {
  int epoch = 0;                                             // 0-based, the one in progress
  std::int64_t step_in_epoch = 0;                            // next step within it
  std::int64_t step = 0;                                     // optimiser steps taken in total
  double train_seconds = 0;                                  // over all runs
  Validation best;                                           // the best validation so far
  std::int64_t best_step = -1;                               // its step (-1: none)
  std::uint32_t data_checksum = 0, validation_checksum = 0;  // PushGraphs::checksum of both splits
  // The object counts of every training push so far: this run's and, resumed, the checkpoint's
  // (the model records them; unknown in a checkpoint written before they were kept).
  ObjectCounts trained_objects;
};

class TrainingBackend {
 public:
  virtual ~TrainingBackend() = default;
  // The backend as the model metadata and docs name it: "native-fp32" or "libtorch".
  virtual std::string name() const = 0;
  // One training step on `batch` (>= 2 graphs) at learning rate `lr`: forward, backward, gradient
  // clipping (the settings' clip_grad_norm), Adam. Returns the batch's loss before the update.
  virtual double step(const PushBatch& batch, double lr) = 0;
  // The model as it stands, batch norm folded from the running statistics; validated.
  virtual ModelParams export_params(const std::string& metadata_json) const = 0;
  // The checkpoint's file name inside --checkpoint-dir.
  virtual std::string checkpoint_name() const = 0;
  // Writes a checkpoint of the network, the optimiser and `progress` to `path` (via path.tmp and
  // a rename, so a crash leaves the previous one).
  virtual void save_checkpoint(const std::string& path, const RunProgress& progress) const = 0;
  // Restores network, optimiser and normalisation from a checkpoint and returns its progress;
  // throws Error naming the problem (another architecture included).
  virtual RunProgress load_checkpoint(const std::string& path) = 0;
};

// Makes a backend for a run: the settings' architecture, initialised from the settings' seed.
using BackendFactory =
    std::function<std::unique_ptr<TrainingBackend>(const TrainSettings& settings, const Normalisation& norm)>;

}  // namespace pushgn::train
