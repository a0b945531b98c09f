// The --pose-noise M,DEG option of plan and evalplan: the perception error of every observed box.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>

#include "args.hpp"
#include "planner/eval_tasks.hpp"

namespace pushgn::cli {

// Parses "M,DEG" (one standard deviation per box: metres on x and on y, degrees about the
// vertical) with 0 <= M <= 0.1 and 0 <= DEG <= 45; throws UsageError naming the text.
inline PoseNoise parse_pose_noise(const std::string& text) {
  PoseNoise noise;
  char* end = nullptr;
  noise.position_m = std::strtod(text.c_str(), &end);
  const bool comma = end != text.c_str() && *end == ',';
  const char* yaw = comma ? end + 1 : "";
  noise.yaw_deg = comma ? std::strtod(yaw, &end) : -1;
  if (!comma || end == yaw || *end != '\0' || !std::isfinite(noise.position_m) || !std::isfinite(noise.yaw_deg) ||
      noise.position_m < 0 || noise.position_m > 0.1 || noise.yaw_deg < 0 || noise.yaw_deg > 45) {
    throw UsageError{"--pose-noise expects M,DEG with 0 <= M <= 0.1 (metres) and 0 <= DEG <= 45, got '" + text + "'"};
  }
  return noise;
}

// --noise-samples, 0..64 (`fallback` when absent); throws UsageError outside.
inline int parse_noise_samples(const Args& args, int fallback) {
  const long long samples = args.integer("noise-samples", fallback);
  if (samples < 0 || samples > 64) throw UsageError{"--noise-samples must be in 0..64"};
  return static_cast<int>(samples);
}

}  // namespace pushgn::cli
