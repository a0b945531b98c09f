// pushgn-bench-noise-floor on the committed regression pushes: the yaw-0 re-simulation reproduces
// the recorded outcomes, pyramidal cones (this data's, read from its metadata) leave a floor that
// elliptic ones remove, redrawing randomised physics leaves a floor of its own, bad input is named.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace {

pushgn::test::CliResult run(const std::string& args, bool merge_stderr) {
  return pushgn::test::run_program(PUSHGN_NOISE_FLOOR_BIN, args, merge_stderr);
}

nlohmann::json floor_of(const std::string& extra) {
  const auto r = run("--data tests/data/regression-test.pgnd --split all --pushes 8 --yaws 2 --json " + extra, false);
  EXPECT_EQ(r.code, 0) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  // Without --cone the data's own cones, from its metadata (the regression pushes are pyramidal).
  EXPECT_EQ(doc["cones"], extra.empty() ? "pyramidal" : "elliptic");
  return doc["groups"]["all"];
}

TEST(NoiseFloorCli, PyramidalConesLeaveAFloorEllipticOnesDoNot) {
  const nlohmann::json pyramidal = floor_of(""), elliptic = floor_of("--cone elliptic");
  ASSERT_GT(pyramidal["objects"].get<double>(), 8);
  const double change = pyramidal["mean_change"]["position_cm"].get<double>();
  const double floor = pyramidal["lower_bound"]["position_cm"].get<double>();
  EXPECT_GT(change, 0.5);
  EXPECT_GT(floor, 0.0);
  EXPECT_LT(floor, change);
  // The re-simulation is the generator's physics: the recorded outcome comes back.
  EXPECT_LT(pyramidal["yaw0_vs_recorded"]["position_cm"].get<double>(), 0.05 * change);
  // Isotropic friction: turning the scene no longer changes the outcome.
  EXPECT_LT(elliptic["lower_bound"]["position_cm"].get<double>(), 0.1 * floor);
}

TEST(NoiseFloorCli, RedrawnPhysicsLeavesAFloorTurningDoesNotWithEllipticCones) {
  // regression-general-v2: elliptic cones, friction, density and pusher randomised per scene.
  const auto floor = [](const std::string& vary) {
    const auto r = run(
        "--data tests/data/regression-general-v2.pgnd --split all --pushes 12 --yaws 2 --json --vary " + vary, false);
    EXPECT_EQ(r.code, 0) << r.out;
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["vary"], vary);
    EXPECT_EQ(doc["cones"], "elliptic");
    return doc["groups"]["all"];
  };
  const nlohmann::json yaw = floor("yaw"), physics = floor("physics");
  const double change = physics["mean_change"]["position_cm"].get<double>();
  EXPECT_GT(change, 0.3);
  // The same pushes, so the same recorded change, and the k = 0 simulation is the recorded one.
  EXPECT_DOUBLE_EQ(yaw["mean_change"]["position_cm"].get<double>(), change);
  EXPECT_LT(physics["yaw0_vs_recorded"]["position_cm"].get<double>(), 0.05 * change);
  // Other friction, density and pusher move the boxes differently; turning an isotropic scene does not.
  EXPECT_GT(physics["lower_bound"]["position_cm"].get<double>(), 0.02 * change);
  EXPECT_LT(yaw["lower_bound"]["position_cm"].get<double>(), 0.1 * physics["lower_bound"]["position_cm"].get<double>());
}

TEST(NoiseFloorCli, BadInputIsNamed) {
  EXPECT_EQ(run("", true).code, 2);
  const auto missing = run("--data no/such/file.pgnd", true);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("no/such/file.pgnd"), std::string::npos) << missing.out;
  EXPECT_EQ(run("--data tests/data/regression-test.pgnd --vary wind", true).code, 2);
  // Nothing to redraw in data of one fixed physics.
  const auto fixed = run("--data tests/data/regression-test.pgnd --pushes 2 --vary material", true);
  EXPECT_EQ(fixed.code, 1);
  EXPECT_NE(fixed.out.find("--vary material"), std::string::npos) << fixed.out;
}

}  // namespace
