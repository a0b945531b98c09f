// Runs the pushgn command line (or another tool) from a test: shared by the CLI tests of every layer.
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

// Runs `program` with `args`, stderr merged into stdout, or left alone (for output that must
// parse, such as --json).
inline CliResult run_program(const std::string& program, const std::string& args, bool merge_stderr = true) {
  const std::string cmd = program + " " + args + (merge_stderr ? " 2>&1" : "");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Runs the CLI (path from PUSHGN_CLI, set by CTest); see run_program.
inline CliResult run_cli(const std::string& args, bool merge_stderr = true) {
  const char* cli = std::getenv("PUSHGN_CLI");
  EXPECT_NE(cli, nullptr);
  return run_program(cli ? cli : "pushgn", args, merge_stderr);
}

}  // namespace pushgn::test
