// The shipped weights on the committed regression set must stay within 5 % of the figures the
// model card states (weights/regression-figures.json, written by `pushgn eval --json` when the
// weights were shipped). Fails when preprocessing, kernels or weights break.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

constexpr double kTolerance = 0.05;

nlohmann::json eval_json(const std::string& weights, const std::string& data) {
  const pushgn::test::CliResult r = pushgn::test::run_cli("eval --json --weights " + weights + " --data " + data, false);
  EXPECT_EQ(r.code, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

void expect_within(const nlohmann::json& got, const nlohmann::json& want, const std::string& what) {
  const double g = got.get<double>(), w = want.get<double>();
  EXPECT_LE(std::abs(g - w), kTolerance * std::abs(w)) << what << ": measured " << g << ", model card " << w;
}

TEST(RegressionAccuracy, ShippedWeightsMatchModelCard) {
  const fs::path figures = "weights/regression-figures.json";
  const fs::path data = "tests/data/regression-test.pgnd";
  if (!fs::exists(figures) || !fs::exists(data)) GTEST_SKIP() << "needs " << figures << " and " << data;
  nlohmann::json card;
  std::ifstream(figures) >> card;
  const nlohmann::json got = eval_json(card.at("weights").get<std::string>(), data.string());
  EXPECT_EQ(got["pushes"], card["pushes"]);
  for (const char* group : {"position_error_cm", "orientation_error_deg"}) {
    expect_within(got[group]["mean"], card[group]["mean"], std::string(group) + " mean");
    expect_within(got["moved_over_1cm"][group]["mean"], card["moved_over_1cm"][group]["mean"],
                  std::string("moved > 1 cm ") + group + " mean");
    expect_within(got["baseline_no_change"][group]["mean"], card["baseline_no_change"][group]["mean"],
                  std::string("no-change baseline ") + group + " mean");
  }
}

}  // namespace
