// The dataset commands of the pushgn CLI end to end: datagen, merge, convert, datastats.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "dataset_test_support.hpp"

namespace pushgn::test {
namespace {

using Result = CliResult;

// Runs the CLI with stderr merged into stdout.
Result cli(const std::string& args) { return run_cli(args); }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

const char* const kTiny = " --scenes 3 --seed 5 --pushes 3 --objects 1-2 --threads 2";

TEST(DatagenCli, HelpForEveryCommand) {
  for (const char* command : {"datagen", "merge", "convert", "datastats"}) {
    const Result r = cli(std::string(command) + " --help");
    EXPECT_EQ(r.code, 0) << command;
    EXPECT_NE(r.out.find("usage: pushgn "), std::string::npos) << r.out;
  }
  EXPECT_NE(cli("--help").out.find("datastats"), std::string::npos);
}

TEST(DatagenCli, BadUsageGivesOneLineAndExitCode2) {
  const std::string out = temp_path("x.pgnd");
  const std::vector<std::string> cases = {"datagen --out " + out + " --scenes 2",
                                          "datagen --out " + out + " --scenes 2 --seed 1 --shard 3/2",
                                          "datagen --out " + out + " --scenes 2 --seed 1 --objects 0-5",
                                          "datagen --out " + out + " --scenes 2 --seed 1 --cone round",
                                          "datagen --out " + out + " --scenes 2 --seed 1 --friction -1",
                                          "datagen --out " + out + " --scenes 2 --seed 1 --dr-density 500-100",
                                          "convert only-one-file",
                                          "datastats",
                                          "datastats a b",
                                          "datastats " + out + " --split dev",
                                          "merge --out " + out};
  for (const std::string& args : cases) {
    const Result r = cli(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_EQ(lines(r.out), 1) << args << ": " << r.out;
  }
}

TEST(DatagenCli, FailuresGiveOneLineAndExitCode1) {
  const std::string bad = temp_path("bad.pgnd");
  std::ofstream(bad) << "this is not a dataset";
  const std::vector<std::string> cases = {"datastats " + temp_path("missing.pgnd"), "datastats " + bad,
                                          "merge --out " + temp_path("m.pgnd") + " " + bad};
  for (const std::string& args : cases) {
    const Result r = cli(args);
    EXPECT_EQ(r.code, 1) << args << ": " << r.out;
    EXPECT_EQ(lines(r.out), 1) << args << ": " << r.out;
  }
}

TEST(DatagenCli, GenerateStatsAndConvertRoundTrip) {
  const std::string d = temp_path("d.pgnd"), jsonl = temp_path("d.jsonl"), meta = temp_path("meta.json"),
                    back = temp_path("back.pgnd");
  Result r = cli("datagen --out " + d + kTiny);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("9 pushes"), std::string::npos) << r.out;
  EXPECT_EQ(cli("datagen --out " + d + kTiny).code, 1) << "overwrote an existing dataset";

  r = cli("datastats " + d);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("position change (cm)"), std::string::npos) << r.out;
  r = cli("datastats --json " + d);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["all"]["pushes"], 9);
  EXPECT_EQ(j["scenes"], 3);

  r = cli("convert " + d + " " + jsonl + " --metadata " + meta);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(jsonl);
  std::string first;
  std::getline(in, first);
  EXPECT_NE(first.find("\"info\":{"), std::string::npos) << first;
  EXPECT_NE(first.find("\"objects_before\""), std::string::npos) << first;
  r = cli("convert " + jsonl + " " + back + " --metadata " + meta);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(file_bytes(back), file_bytes(d));
}

TEST(DatagenCli, JsonLinesWithoutInfoAreConvertedWithANote) {
  const std::string jsonl = temp_path("plain.jsonl"), d = temp_path("plain.pgnd");
  std::ofstream(jsonl)
      << R"({"scene":4,"objects_before":[{"position":[0,0,0.05],"rotation":[1,0,0,0,1,0,0,0,1],"size":[0.1,0.1,0.1]}],)"
      << R"("push":{"direction":[1,0,0],"endpoint":[0,0,0.065]},)"
      << R"("objects_after":[{"position":[0.06,0,0.05],"rotation":[1,0,0,0,1,0,0,0,1],"size":[0.1,0.1,0.1]}]})"
      << "\n";
  const Result r = cli("convert " + jsonl + " " + d);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no \"info\""), std::string::npos) << r.out;
  const auto samples = read_all(d);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].info.scene, 4u);
  EXPECT_EQ(samples[0].info.target, 0u);
  EXPECT_FALSE(samples[0].info.tipped);

  std::ofstream(jsonl) << "{\"objects_before\": 3}\n";
  const std::string d2 = temp_path("broken.pgnd");
  const Result bad = cli("convert " + jsonl + " " + d2);
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find(":1:"), std::string::npos) << "names the line: " << bad.out;
  EXPECT_FALSE(std::filesystem::exists(d2));
}

TEST(DatagenCli, ShardsThroughTheCommandLine) {
  const std::string single = temp_path("single.pgnd"), a = temp_path("a.pgnd"), b = temp_path("b.pgnd"),
                    merged = temp_path("m.pgnd");
  ASSERT_EQ(cli("datagen --out " + single + kTiny).code, 0);
  ASSERT_EQ(cli("datagen --out " + a + kTiny + " --shard 1/2").code, 0);
  ASSERT_EQ(cli("datagen --out " + b + kTiny + " --shard 2/2").code, 0);
  const Result r = cli("merge --out " + merged + " " + b + " " + a);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(file_bytes(merged), file_bytes(single));
}

// SIGTERM stops a run promptly and cleanly even when its status lines are hours apart (the main
// thread once slept a whole --status-every before it looked at the request). The 300 s guard only
// turns a hang into a failure; a clean stop takes well under a second.
TEST(DatagenCli, SigtermStopsARunCleanlyWhateverItsStatusInterval) {
  const char* cli_path = std::getenv("PUSHGN_CLI");
  ASSERT_NE(cli_path, nullptr);
  const std::string out = temp_path("stopped.pgnd"), log = temp_path("stopped.log"), sh = temp_path("stop.sh");
  std::ofstream(sh) << "P='" << cli_path << "'; OUT='" << out << "'; LOG='" << log << "'\n"
                    << "\"$P\" datagen --out \"$OUT\" --scenes 40 --seed 5 --objects 3-5 --threads 2 "
                       "--status-every 100000 >\"$LOG\" 2>&1 & pid=$!\n"
                    << "while kill -0 $pid 2>/dev/null && [ ! -f \"$OUT.partial\" ]; do sleep 0.05; done\n"
                    << "sleep 0.3; kill -TERM $pid\n"
                    << "( i=0; while kill -0 $pid 2>/dev/null && [ $i -lt 6000 ]; do sleep 0.05; i=$((i+1)); done; "
                       "kill -KILL $pid ) >/dev/null 2>&1 &\n"
                    << "wait $pid; rc=$?; cat \"$LOG\"; echo \"rc=$rc\"\n";
  const Result r = run_program("sh", sh);
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << "not a clean stop (137: hung until the guard): " << r.out;
  EXPECT_NE(r.out.find("interrupted: "), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out)) << "40 scenes of 200 pushes finished before the signal";
  const Result stats = cli("datastats --json " + out + ".partial");  // a valid dataset of whole scenes
  ASSERT_EQ(stats.code, 0) << stats.out;
  EXPECT_EQ(nlohmann::json::parse(stats.out)["all"]["pushes"].get<int>() % 200, 0) << stats.out;
}

}  // namespace
}  // namespace pushgn::test
