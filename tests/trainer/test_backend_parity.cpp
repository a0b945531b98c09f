// Parity of the two training backends: the same data, seed, schedule and initial weights for
// 2,000 steps train models whose validation loss and orientation error agree within 3 %. The
// native run starts from LibTorch's initial draw, handed over as a step-0 checkpoint (the two
// random generators differ, and on this small task the initial draw alone moves the errors by
// ~30 %). The mean position error is printed, not compared: on this task it is a noisy readout —
// from identical weights it differed by 7 %, 17 % and 10 % for seeds 5, 6, 7, in both directions,
// while the losses agreed within 1 % and the orientation errors within 1.5 % (docs/training.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "dataset/dataset.hpp"
#include "trainer/native/checkpoint.hpp"
#include "trainer/native/eigen_dense.hpp"
#include "trainer/native/native_backend.hpp"
#include "trainer/push_graphs.hpp"
#include "trainer/synthetic_pushes.hpp"
#include "trainer/torch_backend.hpp"
#include "trainer/torch_parameter_map.hpp"
#include "trainer/trainer.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train {
namespace {

namespace fs = std::filesystem;

// A step-0 native checkpoint holding the weights the torch backend starts from with `s`.
native::Checkpoint torch_initial_draw(const TrainSettings& s, const Normalisation& norm) {
  torch::manual_seed(s.seed);  // as the torch backend draws them
  GraphNetwork torch_net(s.arch, norm);
  native::Network<double> layout(s.arch, norm, std::make_unique<native::EigenDense<double>>());
  native::Checkpoint c;
  c.arch = s.arch;
  c.seed = s.seed;
  c.norm = norm;
  c.parameters.assign(layout.parameters().size(), 0.0f);
  native::for_each_parameter(layout, torch_net, [&](const std::string&, torch::Tensor t, std::size_t offset) {
    const torch::Tensor v = t.detach().contiguous();
    for (std::int64_t i = 0; i < v.numel(); ++i) c.parameters[offset + i] = v.data_ptr<float>()[i];
  });
  c.running_statistics.assign(layout.running_statistics().begin(), layout.running_statistics().end());
  c.adam_first.assign(c.parameters.size(), 0.0f);
  c.adam_second.assign(c.parameters.size(), 0.0f);
  return c;
}

TEST(BackendParity, TwoThousandStepsFromTheSameWeightsGiveTheSameValidationLossAndOrientationError) {
  const fs::path dir = fs::temp_directory_path() / ("pushgn_parity_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<PushRecord> pushes = test::synthetic_pushes(200, 20, 11, /*smooth=*/true);
  test::write_jsonl((dir / "pushes.jsonl").string(), pushes);
  TrainSettings s;
  s.data = {(dir / "pushes.jsonl").string()};
  s.arch = test::small_architecture(32, 2);
  s.arch.box_frames = BoxFrames::canonical;
  s.batch = 32;
  s.epochs = 1000;
  s.max_steps = 2000;
  s.schedule_steps = 2000;
  s.clip_grad_norm = 1;
  s.seed = 5;
  s.validate_every_steps = 250;
  s.progress_every_s = 1e9;
  s.threads = 1;

  // The training split's normalisation, as the loop computes it (all pushes upright, none left out).
  PushGraphs train_split(s.arch.box_frames);
  for (const PushRecord& r : pushes) {
    if (data::split_of_scene(static_cast<std::uint64_t>(r.scene_id)) == data::Split::train) train_split.add(r);
  }
  s.checkpoint_dir = (dir / "native").string();
  fs::create_directories(s.checkpoint_dir);
  native::write_checkpoint(s.checkpoint_dir + "/checkpoint.pgnc",
                           torch_initial_draw(s, train_split.normalisation(s.arch.output, s.min_std)));

  std::FILE* log = std::tmpfile();
  s.out = (dir / "native.pgnw").string();
  s.resume = true;
  const TrainResult native = train(s, make_native_backend, log);
  s.resume = false;
  s.checkpoint_dir.clear();
  s.out = (dir / "torch.pgnw").string();
  const TrainResult torch = train(s, make_torch_backend, log);
  std::fclose(log);
  fs::remove_all(dir);
  EXPECT_EQ(native.steps, 2000);
  EXPECT_EQ(torch.steps, 2000);
  std::printf("parity: native %.4f cm / %.4f deg / loss %.5f, torch %.4f cm / %.4f deg / loss %.5f\n",
              native.best_position_error_cm, native.best_orientation_error_deg, native.best_validation_loss,
              torch.best_position_error_cm, torch.best_orientation_error_deg, torch.best_validation_loss);
  const double dl = native.best_validation_loss / torch.best_validation_loss - 1;
  const double dr = native.best_orientation_error_deg / torch.best_orientation_error_deg - 1;
  EXPECT_LE(std::abs(dl), 0.03) << "native " << native.best_validation_loss << ", torch " << torch.best_validation_loss;
  EXPECT_LE(std::abs(dr), 0.03) << "native " << native.best_orientation_error_deg << " deg, torch "
                                << torch.best_orientation_error_deg << " deg";
}

}  // namespace
}  // namespace pushgn::train
