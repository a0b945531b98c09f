// pushgn estimate: beliefs for every object as JSON, and named errors for a model without material
// inputs and for a file with no records.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace pushgn {
namespace {

using test::run_cli;

TEST(EstimateCli, PrintsABeliefPerObjectAndNamesBadInput) {
  const std::string dir = testing::TempDir();
  const std::string told = dir + "/estimate_told.pgnw", blind = dir + "/estimate_blind.pgnw";
  ASSERT_EQ(run_cli("random-weights --out " + told + " --width 16 --shape-inputs --material-inputs").code, 0);
  ASSERT_EQ(run_cli("random-weights --out " + blind + " --width 16 --shape-inputs").code, 0);
  const std::string observed = "tests/fuzz/corpus/json/record-cylinder-material.json";
  const test::CliResult r =
      run_cli("estimate --weights " + told + " --observed " + observed + " --json --hypotheses 16 --elites 4", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["observed_pushes"], 1);
  ASSERT_EQ(j["objects"].size(), 2u);
  EXPECT_EQ(j["objects"][0]["name"], "can");
  EXPECT_TRUE(j["objects"][0]["touched"]);   // it moved 5 cm
  EXPECT_FALSE(j["objects"][1]["touched"]);  // the box stayed: the prior
  EXPECT_NEAR(j["objects"][1]["friction"].get<double>(), std::sqrt(0.2), 1e-9);
  const test::CliResult text = run_cli("estimate --weights " + told + " --observed " + observed);
  EXPECT_EQ(text.code, 0) << text.out;
  EXPECT_NE(text.out.find("can"), std::string::npos) << text.out;
  const test::CliResult no_material = run_cli("estimate --weights " + blind + " --observed " + observed);
  EXPECT_EQ(no_material.code, 1);
  EXPECT_NE(no_material.out.find("the model has no material inputs"), std::string::npos) << no_material.out;
  const std::string empty = dir + "/estimate_empty.jsonl";
  std::ofstream(empty) << "\n";
  const test::CliResult none = run_cli("estimate --weights " + told + " --observed " + empty);
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.out.find("no push records"), std::string::npos) << none.out;
  EXPECT_EQ(run_cli("estimate --weights " + told + " --observed " + observed + " --elites 999").code, 2);
}

}  // namespace
}  // namespace pushgn
