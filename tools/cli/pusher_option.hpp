// The --pusher W,D option of predict and eval: the pusher's width across the push and depth along it.
#pragma once

#include <cstdio>
#include <string>

#include "args.hpp"
#include "pushgn/types.hpp"

namespace pushgn::cli {

// Parses "W,D" in metres, each in validate_pusher's range [0.001, 1]; throws UsageError naming the
// option and the text otherwise.
inline Pusher parse_pusher_option(const std::string& text) {
  Pusher pusher;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &pusher.width, &pusher.depth, &rest) != 2) {
    throw UsageError{"--pusher expects W,D in metres, e.g. 0.08,0.03, got '" + text + "'"};
  }
  try {
    validate_pusher(pusher, "--pusher");
  } catch (const Error& e) {
    throw UsageError{e.what()};
  }
  return pusher;
}

}  // namespace pushgn::cli
