// `pushgn quantize` end to end: the shipped default model calibrated on the train split of the
// committed general regression set keeps int8 within the accuracy budget (+0.03 cm, +0.1 deg mean
// error, docs/performance.md) on its test split; bad requests are one-line usage errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "accuracy.hpp"
#include "cli_runner.hpp"
#include "push_source.hpp"
#include "pushgn/pushgn.hpp"

namespace {

using namespace pushgn;

const char* const kWeights = "weights/pushgn-general-v2.pgnw";
const char* const kData = "tests/data/regression-general-v2.pgnd";

eval::AccuracyTable table_of(const Model& model, Precision precision) {
  Predictor predictor(model, PredictorOptions{0, Isa::automatic, precision});
  eval::PushSource source(kData, data::Split::test);
  eval::AccuracyTable table;
  std::vector<Scene> out;
  for (PushRecord r; source.next(r);) {
    predictor.predict(r.before, std::span(&r.push, 1), out);
    table.add(r.before, r.after, out[0]);
  }
  return table;
}

TEST(Int8Calibration, QuantizedDefaultModelStaysWithinTheBudget) {
  const std::string out = testing::TempDir() + "/general-int8.pgnw";
  const test::CliResult r = test::run_cli(std::string("quantize --weights ") + kWeights + " --data " + kData +
                                          " --split train --pushes 600 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const Model calibrated = Model::load(out);
  ASSERT_TRUE(calibrated.params().int8_calibrated());
  EXPECT_NE(calibrated.metadata_json().find("\"int8_calibration\""), std::string::npos);
  EXPECT_NE(test::run_cli("info " + out).out.find("int8:            calibrated"), std::string::npos);

  const eval::AccuracyTable fp32 = table_of(Model::load(kWeights), Precision::fp32);
  const eval::AccuracyTable int8 = table_of(calibrated, Precision::int8);
  ASSERT_GT(fp32.pushes(), 100);
  const double cm = int8.all().position_cm.mean() - fp32.all().position_cm.mean();
  const double deg = int8.all().orientation_deg.mean() - fp32.all().orientation_deg.mean();
  EXPECT_LE(cm, 0.03) << "int8 - fp32 position error";
  EXPECT_LE(deg, 0.1) << "int8 - fp32 orientation error";
  // The calibration is used: the same model without it predicts other bytes.
  EXPECT_NE(int8.all().position_cm.mean(), table_of(Model::load(kWeights), Precision::int8).all().position_cm.mean());
}

TEST(Int8Calibration, QuantizeRejectsBadRequests) {
  const std::string out = testing::TempDir() + "/bad-int8.pgnw";
  const std::string base = std::string("quantize --weights ") + kWeights + " --data " + kData + " --out " + out;
  for (const char* extra : {" --percentile 0", " --percentile 101", " --pushes 0", " --split sideways"}) {
    const test::CliResult r = test::run_cli(base + extra);
    EXPECT_EQ(r.code, 2) << extra << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << extra << ": " << r.out;
  }
  const test::CliResult missing =
      test::run_cli(std::string("quantize --weights ") + kWeights + " --data /nonexistent.pgnd --out " + out);
  EXPECT_EQ(missing.code, 1) << missing.out;
  EXPECT_EQ(std::count(missing.out.begin(), missing.out.end(), '\n'), 1) << missing.out;
}

}  // namespace
