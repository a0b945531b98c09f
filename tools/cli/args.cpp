// Option parsing with errors that say which option was wrong.
#include "args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace pushgn::cli {

Args::Args(const std::vector<std::string>& argv, const std::map<std::string, bool>& options) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") throw HelpRequested{};
    if (a.rfind("--", 0) != 0 || a.size() == 2) {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    const std::size_t eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name.resize(eq);
    }
    const auto it = options.find(name);
    if (it == options.end()) throw UsageError{"unknown option --" + name};
    if (it->second && !inline_value) {
      if (i + 1 >= argv.size()) throw UsageError{"option --" + name + " needs a value"};
      value = argv[++i];
    } else if (!it->second && inline_value) {
      throw UsageError{"option --" + name + " takes no value"};
    }
    values_[name] = value;
  }
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::string Args::required(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError{"missing required option --" + name};
  return it->second;
}

double Args::number(const std::string& name, double fallback) const {
  if (!has(name)) return fallback;
  const std::string v = get(name, "");
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0 || !std::isfinite(x))
    throw UsageError{"--" + name + " expects a number, got '" + v + "'"};
  return x;
}

long long Args::integer(const std::string& name, long long fallback) const {
  if (!has(name)) return fallback;
  const std::string v = get(name, "");
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0) throw UsageError{"--" + name + " expects an integer, got '" + v + "'"};
  return x;
}

}  // namespace pushgn::cli
