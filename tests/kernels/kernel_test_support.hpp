// Helpers for the kernel and executor tests: the ISA levels this machine runs, random batches of
// mixed object counts, and error measures.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pushgn/kernels/isa.hpp"
#include "pushgn/pushgn.hpp"
#include "unit/test_support.hpp"

namespace pushgn::test {

// Every kernel ISA level this CPU supports, scalar first.
inline std::vector<kernels::Isa> supported_kernel_isas() {
  std::vector<kernels::Isa> out;
  for (int i = 0; i <= static_cast<int>(kernels::best_isa()); ++i) out.push_back(static_cast<kernels::Isa>(i));
  return out;
}

// The same levels as public Isa values.
inline std::vector<Isa> supported_isas() {
  std::vector<Isa> out;
  for (kernels::Isa k : supported_kernel_isas()) out.push_back(static_cast<Isa>(static_cast<int>(k) + 1));
  return out;
}

// One graph per random scene of `counts[i]` objects with a random push.
inline GraphBatch random_batch(const std::vector<int>& counts, std::mt19937_64& rng) {
  GraphBatch b;
  for (int n : counts) {
    const Scene s = random_scene(n, rng);
    append_push_graph(b, s, random_push(s, rng));
  }
  return b;
}

// `graphs` object counts drawn uniformly from [lo, hi].
inline std::vector<int> random_counts(int graphs, int lo, int hi, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(lo, hi);
  std::vector<int> c(graphs);
  for (int& x : c) x = pick(rng);
  return c;
}

// Largest |a - b| / max(|b|, rms(b)): relative error, with values much smaller than the
// tensor's typical size measured against that size instead of against themselves.
inline double relative_error(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return INFINITY;
  double ss = 0;
  for (float x : b) ss += double(x) * x;
  const double rms = b.empty() ? 1.0 : std::sqrt(ss / b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(double(a[i]) - b[i]);
    if (!std::isfinite(a[i])) return INFINITY;
    worst = std::max(worst, d / std::max<double>(std::abs(b[i]), rms));
  }
  return worst;
}

// RMS of (a - b) over RMS of b.
inline double rms_relative_error(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return INFINITY;
  double d2 = 0, b2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d2 += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    b2 += double(b[i]) * b[i];
  }
  return b2 > 0 ? std::sqrt(d2 / b2) : std::sqrt(d2);
}

}  // namespace pushgn::test
