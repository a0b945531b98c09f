// Canonical box frames (docs/model.md, "Canonical box frames"): one input per physical box.
#include <cmath>
#include <cstdlib>

#include "pushgn/geometry.hpp"

namespace pushgn {
namespace {

double entry(const Mat3& r, int row, int col) { return r[row * 3 + col]; }

// Sign of the permutation (p0, p1, p2) of (0, 1, 2).
int permutation_sign(int p0, int p1, int p2) {
  const int inversions = (p0 > p1) + (p0 > p2) + (p1 > p2);
  return inversions % 2 == 0 ? 1 : -1;
}

}  // namespace

AxisMap canonical_axes(const Object& local) {
  const Mat3& r = local.rotation;
  // Up: the axis with the largest |z component|; strict comparisons keep the lower index on ties.
  int z = 0;
  for (int j = 1; j < 3; ++j) {
    if (std::abs(entry(r, 2, j)) > std::abs(entry(r, 2, z))) z = j;
  }
  const int sz = entry(r, 2, z) >= 0 ? 1 : -1;
  const int i1 = z == 0 ? 1 : 0, i2 = z == 2 ? 1 : 2;  // the footprint axes, ascending
  // Across: the longer edge; a square footprint takes the axis closer to the push direction.
  int x = i1;
  if (local.size[i2] > local.size[i1]) {
    x = i2;
  } else if (local.size[i2] == local.size[i1] && std::abs(entry(r, 0, i2)) > std::abs(entry(r, 0, i1))) {
    x = i2;
  }
  const int y = x == i1 ? i2 : i1;
  const double along = entry(r, 0, x);
  const int sx = along > 0 ? 1 : along < 0 ? -1 : (entry(r, 1, x) >= 0 ? 1 : -1);
  // y completes a proper frame: det P = sign(x, y, z) * sx * sy * sz = +1.
  const int sy = permutation_sign(x, y, z) * sx * sz;
  AxisMap m;
  m.a = {static_cast<std::int8_t>(sx * (x + 1)), static_cast<std::int8_t>(sy * (y + 1)),
         static_cast<std::int8_t>(sz * (z + 1))};
  return m;
}

Object relabel_axes(const Object& o, const AxisMap& map) {
  Object out = o;
  for (int j = 0; j < 3; ++j) {
    const int from = std::abs(map.a[j]) - 1;
    const double sign = map.a[j] > 0 ? 1.0 : -1.0;
    for (int row = 0; row < 3; ++row) out.rotation[row * 3 + j] = sign * o.rotation[row * 3 + from];
    out.size[j] = o.size[from];
  }
  return out;
}

Mat3 unrelabel_rotation(const Mat3& relabelled, const AxisMap& map) {
  Mat3 out{};
  for (int j = 0; j < 3; ++j) {
    const int to = std::abs(map.a[j]) - 1;
    const double sign = map.a[j] > 0 ? 1.0 : -1.0;
    for (int row = 0; row < 3; ++row) out[row * 3 + to] = sign * relabelled[row * 3 + j];
  }
  return out;
}

}  // namespace pushgn
