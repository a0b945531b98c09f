// pushgn-train's loop on a small synthetic set: the loss falls, the best model is exported, and a
// run resumes from its checkpoint.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "pushgn/pushgn.hpp"
#include "trainer.hpp"
#include "trainer/synthetic_pushes.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train {
namespace {

namespace fs = std::filesystem;

struct TrainingTest : ::testing::Test {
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
};

TEST_F(TrainingTest, LossFallsAndBestModelIsExported) {
  std::FILE* log = std::tmpfile();
  const TrainResult r = train(settings(), log);
  std::fclose(log);
  EXPECT_GE(r.steps, 300);
  EXPECT_TRUE(r.finished);
  EXPECT_LT(r.last_loss, 0.5 * r.first_loss) << "first " << r.first_loss << ", last " << r.last_loss;
  const Model model = Model::load(settings().out);
  EXPECT_EQ(model.architecture().output, OutputMode::delta);
  EXPECT_NE(model.metadata_json().find("\"data_crc32\""), std::string::npos);
  EXPECT_NE(model.metadata_json().find("\"lr\""), std::string::npos);
}

TEST_F(TrainingTest, ResumesFromCheckpoint) {
  TrainSettings s = settings();
  s.checkpoint_dir = (dir / "ckpt").string();
  s.epochs = 1;
  s.max_train_pushes = 320;  // 10 steps per epoch
  std::FILE* log = std::tmpfile();
  const TrainResult first = train(s, log);
  s.epochs = 2;
  s.resume = true;
  const TrainResult second = train(s, log);
  std::fclose(log);
  EXPECT_TRUE(fs::exists(dir / "ckpt" / "checkpoint.pt"));
  EXPECT_EQ(second.steps, 2 * first.steps);
}

TEST_F(TrainingTest, TimeBudgetStopsCleanlyAndExports) {
  TrainSettings s = settings();
  s.epochs = 1000;
  s.time_budget_s = 1;
  s.checkpoint_dir = (dir / "ckpt").string();
  std::FILE* log = std::tmpfile();
  const TrainResult r = train(s, log);
  std::fclose(log);
  EXPECT_FALSE(r.finished);
  EXPECT_GT(r.steps, 0);
  EXPECT_TRUE(fs::exists(s.out));
  EXPECT_TRUE(fs::exists(dir / "ckpt" / "checkpoint.pt"));
}

TEST_F(TrainingTest, RejectsBadSettings) {
  TrainSettings s = settings();
  s.batch = 1;
  EXPECT_THROW(train(s, stderr), Error);
  s = settings();
  s.schedule = "sawtooth";
  EXPECT_THROW(train(s, stderr), Error);
  s = settings();
  s.data = {(dir / "missing.pgnd").string()};
  EXPECT_THROW(train(s, stderr), Error);
}

}  // namespace
}  // namespace pushgn::train
