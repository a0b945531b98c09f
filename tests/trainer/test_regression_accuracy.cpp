// The shipped weights on the committed regression sets must stay within 5 % of the figures the
// model card states (weights/regression-figures*.json, written by `pushgn eval --json` when the
// weights were shipped). Fails when preprocessing, kernels or weights break.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

constexpr double kTolerance = 0.05;

nlohmann::json eval_json(const std::string& weights, const std::string& data, const std::string& boxes,
                         const std::string& extra = "") {
  const pushgn::test::CliResult r = pushgn::test::run_cli(
      "eval --json --weights " + weights + " --data " + data + " --boxes " + boxes + extra, false);
  EXPECT_EQ(r.code, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

void expect_within(const nlohmann::json& got, const nlohmann::json& want, const std::string& what) {
  const double g = got.get<double>(), w = want.get<double>();
  EXPECT_LE(std::abs(g - w), kTolerance * std::abs(w)) << what << ": measured " << g << ", model card " << w;
}

// Every weights/regression-figures*.json: `pushgn eval --json` of the weights and data it names
// (and its --boxes selection), recorded when the weights were shipped.
TEST(RegressionAccuracy, ShippedWeightsMatchModelCard) {
  int cards = 0;
  for (const fs::directory_entry& e : fs::directory_iterator("weights")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("regression-figures", 0) != 0 || e.path().extension() != ".json") continue;
    SCOPED_TRACE(name);
    nlohmann::json card;
    std::ifstream(e.path()) >> card;
    const std::string data = card.at("data").get<std::string>();
    if (!fs::exists(data)) {
      ADD_FAILURE() << name << " names missing data " << data;
      continue;
    }
    ++cards;
    const nlohmann::json got = eval_json(card.at("weights").get<std::string>(), data, card.value("boxes", "all"));
    EXPECT_EQ(got["pushes"], card["pushes"]);
    for (const char* group : {"position_error_cm", "orientation_error_deg"}) {
      expect_within(got[group]["mean"], card[group]["mean"], std::string(group) + " mean");
      expect_within(got["moved_over_1cm"][group]["mean"], card["moved_over_1cm"][group]["mean"],
                    std::string("moved > 1 cm ") + group + " mean");
      expect_within(got["baseline_no_change"][group]["mean"], card["baseline_no_change"][group]["mean"],
                    std::string("no-change baseline ") + group + " mean");
    }
  }
  if (cards == 0) GTEST_SKIP() << "no weights/regression-figures*.json";
}

// A model trained with canonical box frames predicts pushes of scenes with a box lying on another
// face (tests/data/offbase-test.pgnd, MuJoCo, never trained on) about as well as ordinary ones:
// relative position error within 1.3x of that on the regression pushes of the same physics.
TEST(RegressionAccuracy, CanonicalModelPredictsBoxesOnAnyFace) {
  const std::string weights = "weights/pushgn-paper-v2.pgnw", off = "tests/data/offbase-test.pgnd",
                    ordinary = "tests/data/regression-v2.pgnd";
  for (const std::string& f : {weights, off, ordinary}) {
    if (!fs::exists(f)) GTEST_SKIP() << "needs " << f;
  }
  const nlohmann::json on_side = eval_json(weights, off, "off-base"), upright = eval_json(weights, ordinary, "all");
  ASSERT_GT(on_side["pushes"].get<long long>(), 50);
  const double side = on_side["relative_to_mean_change"]["position"].get<double>();
  const double base = upright["relative_to_mean_change"]["position"].get<double>();
  EXPECT_LE(side, 1.3 * base) << "off-base " << side << " vs ordinary " << base;
  EXPECT_LE(on_side["relative_to_mean_change"]["orientation"].get<double>(),
            1.3 * upright["relative_to_mean_change"]["orientation"].get<double>());
}

// The shipped default model in bf16 and int8 (`pushgn eval --bf16 / --int8`) on the committed
// general regression set stays within the budgets of docs/performance.md against its own fp32
// errors: +0.05 cm for bf16, +0.03 cm and +0.1 deg for int8 (mean over all objects).
TEST(RegressionAccuracy, ReducedPrecisionStaysWithinItsBudget) {
  const std::string weights = "weights/pushgn-general-v3.pgnw", data = "tests/data/regression-general-v2.pgnd";
  for (const std::string& f : {weights, data}) {
    if (!fs::exists(f)) GTEST_SKIP() << "needs " << f;
  }
  const nlohmann::json fp32 = eval_json(weights, data, "all");
  EXPECT_EQ(fp32["precision"], "fp32");
  const auto mean = [](const nlohmann::json& j, const char* group) { return j[group]["mean"].get<double>(); };
  for (const auto& [flag, name, cm, deg] :
       {std::tuple{" --bf16", "bf16", 0.05, 0.1}, std::tuple{" --int8", "int8", 0.03, 0.1}}) {
    const nlohmann::json got = eval_json(weights, data, "all", flag);
    EXPECT_EQ(got["precision"], name);
    EXPECT_EQ(got["pushes"], fp32["pushes"]);
    EXPECT_LE(mean(got, "position_error_cm") - mean(fp32, "position_error_cm"), cm) << name;
    EXPECT_LE(mean(got, "orientation_error_deg") - mean(fp32, "orientation_error_deg"), deg) << name;
    EXPECT_NE(mean(got, "position_error_cm"), mean(fp32, "position_error_cm")) << name << " ran as fp32";
  }
}

}  // namespace
