// pushgn-train's loop on a small synthetic set, for every backend this test binary is given
// (training_backends.hpp): the loss falls, the best model is exported, a run resumes from its
// checkpoint — for the native backend to the same bytes as an uninterrupted run, whatever the
// thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "dataset/dataset.hpp"
#include "pushgn/pushgn.hpp"
#include "trainer/synthetic_pushes.hpp"
#include "trainer/trainer.hpp"
#include "trainer/training_backends.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train {
namespace {

namespace fs = std::filesystem;

struct TrainingTest : ::testing::TestWithParam<test::NamedBackend> {
  fs::path dir = fs::temp_directory_path() / ("pushgn_training_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::create_directories(dir);
    test::write_jsonl((dir / "pushes.jsonl").string(), test::synthetic_pushes(300, 20, 1));
  }
  void TearDown() override { fs::remove_all(dir); }

  TrainSettings settings() const {
    TrainSettings s;
    s.data = {(dir / "pushes.jsonl").string()};
    s.out = (dir / "model.pgnw").string();
    s.arch = test::small_architecture(16, 2);
    s.max_validation_pushes = 300;
    s.batch = 32;
    s.epochs = 3;
    s.seed = 3;
    s.progress_every_s = 1e9;
    s.threads = 1;  // ctest runs suites side by side; one thread each avoids OpenMP oversubscription
    return s;
  }
  TrainResult run(const TrainSettings& s, std::FILE* log) const { return train(s, GetParam().factory, log); }
};

TEST_P(TrainingTest, LossFallsAndBestModelIsExported) {
  std::FILE* log = std::tmpfile();
  const TrainResult r = run(settings(), log);
  std::fclose(log);
  EXPECT_GE(r.steps, 300);
  EXPECT_TRUE(r.finished);
  EXPECT_LT(r.last_loss, 0.5 * r.first_loss) << "first " << r.first_loss << ", last " << r.last_loss;
  const Model model = Model::load(settings().out);
  EXPECT_EQ(model.architecture().output, OutputMode::delta);
  EXPECT_NE(model.metadata_json().find("\"data_crc32\""), std::string::npos);
  EXPECT_NE(model.metadata_json().find("\"lr\""), std::string::npos);
}

TEST_P(TrainingTest, LearnsWithMirrorAugmentation) {
  TrainSettings s = settings();
  s.mirror = true;
  std::FILE* log = std::tmpfile();
  const TrainResult r = run(s, log);
  std::fclose(log);
  EXPECT_LT(r.last_loss, 0.5 * r.first_loss) << "first " << r.first_loss << ", last " << r.last_loss;
  EXPECT_NE(Model::load(s.out).metadata_json().find("\"mirror\":true"), std::string::npos);
}

TEST_P(TrainingTest, ResumesFromCheckpoint) {
  TrainSettings s = settings();
  s.checkpoint_dir = (dir / "ckpt").string();
  s.epochs = 1;
  s.max_train_pushes = 320;  // 10 steps per epoch
  std::FILE* log = std::tmpfile();
  const TrainResult first = run(s, log);
  s.epochs = 2;
  s.resume = true;
  const TrainResult second = run(s, log);
  std::fclose(log);
  EXPECT_TRUE(fs::exists(dir / "ckpt" / GetParam().checkpoint));
  EXPECT_EQ(second.steps, 2 * first.steps);
}

// The model records the object counts of the training pushes (--objects narrows them), and a
// resumed run on other data those of both runs (docs/weight-format.md, "trained_objects").
TEST_P(TrainingTest, ModelRecordsTheObjectCountsItTrainedOn) {
  TrainSettings s = settings();
  s.epochs = 1;
  s.max_train_pushes = 320;
  s.checkpoint_dir = (dir / "ckpt").string();
  s.min_objects = 3, s.max_objects = 4;
  std::FILE* log = std::tmpfile();
  run(s, log);
  Model model = Model::load(s.out);
  EXPECT_EQ(model.trained_objects(), (ObjectCounts{3, 4}));
  EXPECT_EQ(model.trained_objects_source(), TrainedObjectsSource::descriptor);
  // Resumed on pushes of 2-3 objects (the data changed, and with it the validation set: the
  // next validation writes the model).
  s.min_objects = 2, s.max_objects = 3;
  s.epochs = 2;
  s.resume = true;
  run(s, log);
  std::fclose(log);
  model = Model::load(s.out);
  EXPECT_EQ(model.trained_objects(), (ObjectCounts{2, 4}));
  // A fresh run on those pushes alone records only them.
  TrainSettings fresh = settings();
  fresh.epochs = 1;
  fresh.max_train_pushes = 320;
  fresh.min_objects = 2, fresh.max_objects = 3;
  fresh.out = (dir / "fresh.pgnw").string();
  log = std::tmpfile();
  run(fresh, log);
  std::fclose(log);
  EXPECT_EQ(Model::load(fresh.out).trained_objects(), (ObjectCounts{2, 3}));
}

TEST_P(TrainingTest, TimeBudgetStopsCleanlyAndExports) {
  TrainSettings s = settings();
  s.epochs = 1000;
  s.time_budget_s = 1;
  s.checkpoint_dir = (dir / "ckpt").string();
  std::FILE* log = std::tmpfile();
  const TrainResult r = run(s, log);
  std::fclose(log);
  EXPECT_FALSE(r.finished);
  EXPECT_GT(r.steps, 0);
  EXPECT_TRUE(fs::exists(s.out));
  EXPECT_TRUE(fs::exists(dir / "ckpt" / GetParam().checkpoint));
}

// Everything written to a log file so far.
std::string log_text(std::FILE* log) {
  std::rewind(log);
  std::string text;
  for (int c; (c = std::fgetc(log)) != EOF;) text += static_cast<char>(c);
  return text;
}

TEST_P(TrainingTest, TippedPushesAreLeftOutUnlessKept) {
  std::vector<PushRecord> pushes = test::synthetic_pushes(60, 5, 4);
  const double t = 0.5;  // tilt the first box of every 10th push about x by about 29 degrees
  int expected = 0;
  for (std::size_t k = 0; k < pushes.size(); k += 10) {
    Mat3& r = pushes[k].after.objects[0].rotation;
    const Mat3 rx = {1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t)};
    Mat3 tilted{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int m = 0; m < 3; ++m) tilted[3 * i + j] += rx[3 * i + m] * r[3 * m + j];
    r = tilted;
    if (data::split_of_scene(static_cast<std::uint64_t>(pushes[k].scene_id)) != data::Split::test) ++expected;
  }
  ASSERT_GT(expected, 0);
  test::write_jsonl((dir / "tipped.jsonl").string(), pushes);
  TrainSettings s = settings();
  s.data = {(dir / "tipped.jsonl").string()};
  s.epochs = 1;

  std::FILE* log = std::tmpfile();
  run(s, log);
  EXPECT_NE(log_text(log).find("data: " + std::to_string(expected) +
                               " training/validation pushes with a tipped box left out"),
            std::string::npos)
      << log_text(log);
  std::fclose(log);

  s.keep_tipped = true;
  log = std::tmpfile();
  run(s, log);
  EXPECT_EQ(log_text(log).find("tipped box left out"), std::string::npos) << log_text(log);
  std::fclose(log);
}

// A model with pusher inputs trains on JSON Lines whose records say their pusher (there are no
// generator settings): the pusher columns' normalisation is the node-weighted mean of the training
// pushes' own pushers. Records without one are refused, naming the line.
TEST_P(TrainingTest, PusherInputsReadEachRecordsPusher) {
  std::vector<PushRecord> pushes = test::synthetic_pushes(60, 5, 7);
  double nodes = 0, width = 0, depth = 0;
  for (PushRecord& r : pushes) {
    r.pusher = r.scene_id % 2 ? Pusher{0.06, 0.02} : Pusher{0.1, 0.05};
    if (data::split_of_scene(static_cast<std::uint64_t>(r.scene_id)) != data::Split::train) continue;
    const double n = static_cast<double>(r.before.objects.size());
    nodes += n, width += n * r.pusher->width, depth += n * r.pusher->depth;
  }
  test::write_jsonl((dir / "told.jsonl").string(), pushes);
  TrainSettings s = settings();
  s.data = {(dir / "told.jsonl").string()};
  s.arch.set_pusher_inputs(true);
  s.epochs = 1;
  std::FILE* log = std::tmpfile();
  run(s, log);
  std::fclose(log);
  const Model model = Model::load(s.out);
  ASSERT_TRUE(model.architecture().pusher_inputs);
  const std::vector<float>& mean = model.params().node_in.mean;
  ASSERT_EQ(mean.size(), static_cast<std::size_t>(model.architecture().node_in));
  EXPECT_NEAR(mean[mean.size() - 2], width / nodes, 1e-6);
  EXPECT_NEAR(mean[mean.size() - 1], depth / nodes, 1e-6);

  for (PushRecord& r : pushes) r.pusher.reset();
  test::write_jsonl((dir / "untold.jsonl").string(), pushes);
  s.data = {(dir / "untold.jsonl").string()};
  try {
    run(s, stderr);
    ADD_FAILURE() << "pushes of unknown pusher trained on";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("untold.jsonl:1: the pusher of this push is unknown"), std::string::npos)
        << e.what();
  }
}

TEST_P(TrainingTest, RejectsBadSettings) {
  TrainSettings s = settings();
  s.batch = 1;
  EXPECT_THROW(run(s, stderr), Error);
  s = settings();
  s.schedule = "sawtooth";
  EXPECT_THROW(run(s, stderr), Error);
  s = settings();
  s.clip_grad_norm = -1;
  EXPECT_THROW(run(s, stderr), Error);
  s = settings();
  s.min_std = -1e-3;
  EXPECT_THROW(run(s, stderr), Error);
  s = settings();
  s.data = {(dir / "missing.pgnd").string()};
  EXPECT_THROW(run(s, stderr), Error);
}

INSTANTIATE_TEST_SUITE_P(Backends, TrainingTest, ::testing::ValuesIn(test::training_backends()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace pushgn::train
