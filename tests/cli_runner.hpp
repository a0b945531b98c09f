// Runs the pushgn command line from a test: shared by the CLI tests of every layer.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace pushgn::test {

// Exit code (-1 if the process did not exit normally) and merged stdout + stderr.
struct CliResult {
  int code;
  std::string out;
};

// Runs the CLI (path from PUSHGN_CLI, set by CTest) with stderr merged into stdout, or with
// stderr left alone (for output that must parse, such as --json).
inline CliResult run_cli(const std::string& args, bool merge_stderr = true) {
  const char* cli = std::getenv("PUSHGN_CLI");
  EXPECT_NE(cli, nullptr);
  const std::string cmd = std::string(cli ? cli : "pushgn") + " " + args + (merge_stderr ? " 2>&1" : "");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace pushgn::test
