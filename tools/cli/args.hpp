// A small command-line option parser: --name value, --flag, positionals, --help.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pushgn::cli {

// Thrown for bad usage; main prints it with a pointer to --help and exits 2.
struct UsageError {
  std::string message;
};

// Thrown when --help was given; main prints the usage and exits 0.
struct HelpRequested {};

class Args {
 public:
  // `options` maps each accepted --name to whether it takes a value.
  Args(const std::vector<std::string>& argv, const std::map<std::string, bool>& options);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback) const;
  std::string required(const std::string& name) const;
  double number(const std::string& name, double fallback) const;
  long long integer(const std::string& name, long long fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace pushgn::cli
