// pushgn-bench-noise-floor on the committed regression pushes: the yaw-0 re-simulation reproduces
// the recorded outcomes, pyramidal cones leave a floor that elliptic ones remove, bad input is named.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Result {
  int code;
  std::string out;
};

Result run(const std::string& args, bool merge_stderr) {
  const std::string cmd = std::string(PUSHGN_NOISE_FLOOR_BIN) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

nlohmann::json floor_of(const std::string& extra) {
  const Result r = run("--data tests/data/regression-test.pgnd --split all --pushes 8 --yaws 2 --json " + extra, false);
  EXPECT_EQ(r.code, 0) << r.out;
  return nlohmann::json::parse(r.out)["groups"]["all"];
}

TEST(NoiseFloorCli, PyramidalConesLeaveAFloorEllipticOnesDoNot) {
  const nlohmann::json pyramidal = floor_of(""), elliptic = floor_of("--elliptic-cones");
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

TEST(NoiseFloorCli, BadInputIsNamed) {
  EXPECT_EQ(run("", true).code, 2);
  const Result missing = run("--data no/such/file.pgnd", true);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("no/such/file.pgnd"), std::string::npos) << missing.out;
}

}  // namespace
