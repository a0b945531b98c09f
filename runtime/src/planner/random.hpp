// Seeded random numbers with a fixed mapping from mt19937_64 (the standard distributions differ
// between library implementations, and plans must be the same bytes everywhere).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "pushgn/random_bits.hpp"

namespace pushgn::detail {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1).
  double uniform() { return unit_double(engine_()); }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller; one value per call keeps the stream position simple).
  double normal() {
    const double u = 1.0 - uniform();  // (0, 1]
    const double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pushgn::detail
