// The generator's random numbers: one stream per scene, identical on every platform and thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "dataset/mix.hpp"
#include "pushgn/random_bits.hpp"

namespace pushgn::datagen {

// std::mt19937_64 is fully specified by the standard; the distributions below are written out
// because std's are not, so the same (seed, scene) gives the same draws everywhere.
class Rng {
 public:
  // The stream of scene `scene` in a generation seeded with `seed`; attempt > 0 gives the
  // independent streams used to redraw a scene that could not be simulated.
  Rng(std::uint64_t seed, std::uint64_t scene, std::uint64_t attempt = 0)
      : engine_(stream_seed(seed, scene, attempt)) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return unit_double(engine_()); }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller on two uniforms; u kept above 0 for the logarithm).
  double normal() {
    const double u = std::max(uniform(), 1e-300), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }
  // Uniform integer in [lo, hi], by rejection (no modulo bias).
  std::uint64_t integer(std::uint64_t lo, std::uint64_t hi) {
    const std::uint64_t span = hi - lo + 1;
    if (span == 0) return engine_();  // the full 64-bit range
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t x;
    do x = engine_();
    while (x >= limit);
    return lo + x % span;
  }

 private:
  static std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t scene, std::uint64_t attempt) {
    const std::uint64_t base = data::splitmix64(data::splitmix64(seed) ^ scene);
    return attempt == 0 ? base : data::splitmix64(base ^ data::splitmix64(attempt));
  }

  std::mt19937_64 engine_;
};

}  // namespace pushgn::datagen
