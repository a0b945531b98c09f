// pushgn-train's loop on the native backend: a run interrupted and resumed ends in the same bytes
// as one never interrupted, the thread count changes no byte, and a checkpoint of another run is
// refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "trainer/native/checkpoint.hpp"
#include "trainer/native/native_backend.hpp"
#include "trainer/synthetic_pushes.hpp"
#include "trainer/trainer.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train {
namespace {

namespace fs = std::filesystem;

struct NativeTrainingTest : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("pushgn_native_training_" + std::to_string(::getpid()));
  std::FILE* log = nullptr;
  void SetUp() override {
    fs::create_directories(dir);
    test::write_jsonl((dir / "pushes.jsonl").string(), test::synthetic_pushes(60, 20, 5));
    log = std::tmpfile();
  }
  void TearDown() override {
    std::fclose(log);
    fs::remove_all(dir);
  }
  TrainSettings settings(const std::string& name) const {
    TrainSettings s;
    s.data = {(dir / "pushes.jsonl").string()};
    s.out = (dir / (name + ".pgnw")).string();
    s.checkpoint_dir = (dir / name).string();
    s.arch = test::small_architecture(16, 2);
    s.batch = 32;
    s.epochs = 2;
    s.seed = 9;
    s.clip_grad_norm = 1;
    s.mirror = true;
    s.progress_every_s = 1e9;
    s.threads = 1;
    return s;
  }
  native::Checkpoint checkpoint(const std::string& name) const {
    return native::read_checkpoint((dir / name / "checkpoint.pgnc").string());
  }
};

void expect_same_state(const native::Checkpoint& a, const native::Checkpoint& b) {
  EXPECT_EQ(a.progress.step, b.progress.step);
  EXPECT_EQ(a.progress.epoch, b.progress.epoch);
  EXPECT_EQ(a.progress.step_in_epoch, b.progress.step_in_epoch);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.running_statistics, b.running_statistics);
  EXPECT_EQ(a.adam_first, b.adam_first);
  EXPECT_EQ(a.adam_second, b.adam_second);
}

TEST_F(NativeTrainingTest, ResumedRunEqualsUninterruptedOne) {
  const TrainResult whole = train(settings("whole"), make_native_backend, log);
  EXPECT_TRUE(whole.finished);
  ASSERT_GT(whole.steps, 20);

  TrainSettings s = settings("pieces");
  s.max_steps = 7;  // stops in the middle of the first epoch
  EXPECT_FALSE(train(s, make_native_backend, log).finished);
  EXPECT_EQ(checkpoint("pieces").progress.step, 7);
  s.max_steps = whole.steps - 3;  // and again near the end of the second
  s.resume = true;
  train(s, make_native_backend, log);
  s.max_steps = 0;
  const TrainResult rest = train(s, make_native_backend, log);
  EXPECT_TRUE(rest.finished);
  EXPECT_EQ(rest.steps, whole.steps);
  expect_same_state(checkpoint("whole"), checkpoint("pieces"));
}

TEST_F(NativeTrainingTest, ThreadCountChangesNoByte) {
  TrainSettings one = settings("one");
  one.epochs = 1;
  TrainSettings two = settings("two");
  two.epochs = 1;
  two.threads = 2;
  train(one, make_native_backend, log);
  train(two, make_native_backend, log);
  expect_same_state(checkpoint("one"), checkpoint("two"));
  // The exported best models are the same model.
  EXPECT_EQ(serialize_weights(Model::load(one.out).params()).size(),
            serialize_weights(Model::load(two.out).params()).size());
  const ModelParams a = Model::load(one.out).params(), b = Model::load(two.out).params();
  for (int m = 0; m < kMlpCount; ++m) {
    for (std::size_t l = 0; l < a.mlps[m].size(); ++l) {
      EXPECT_EQ(a.mlps[m][l].weight, b.mlps[m][l].weight);
      EXPECT_EQ(a.mlps[m][l].shift, b.mlps[m][l].shift);
    }
  }
}

TEST_F(NativeTrainingTest, CheckpointRecordsTheRunAndRefusesAnother) {
  TrainSettings s = settings("run");
  s.epochs = 1;
  train(s, make_native_backend, log);
  const native::Checkpoint c = checkpoint("run");
  EXPECT_NE(c.settings_json.find("\"backend\":\"native-fp32\""), std::string::npos) << c.settings_json;
  EXPECT_EQ(c.seed, 9u);
  EXPECT_NE(Model::load(s.out).metadata_json().find("\"backend\":\"native-fp32\""), std::string::npos);

  s.resume = true;
  s.epochs = 2;
  s.seed = 10;
  EXPECT_THROW(train(s, make_native_backend, log), Error);
  s.seed = 9;
  s.arch = test::small_architecture(8, 2);
  EXPECT_THROW(train(s, make_native_backend, log), Error);
}

}  // namespace
}  // namespace pushgn::train
