// The edge rule: near pairs through a uniform grid, seeds from the pusher's corridor
// (docs/model.md, "Interaction graph").
#include "graph/interaction_edges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushgn {
namespace {

// The approach before the target's footprint that the rule's corridor covers (the data
// generator's, docs/model.md): fixed by the rule, not the caller's pusher, so one model always
// sees one rule.
constexpr double kCorridorApproach = 0.10;

// Distance from the origin to a footprint (0 inside it).
double origin_distance(const Footprint& f) {
  if (footprint_contains(f, {0.0, 0.0})) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < f.count; ++i) {
    const Point2& p = f.vertices[i];
    const Point2& q = f.vertices[(i + 1) % f.count];
    const double dx = q[0] - p[0], dy = q[1] - p[1];
    const double len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(-(p[0] * dx + p[1] * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p[0] + t * dx, p[1] + t * dy));
  }
  return best;
}

}  // namespace

void NearPairs::build(const Scene& scene, double radius) {
  const int n = static_cast<int>(scene.objects.size());
  footprints_.resize(n);
  bounds_.resize(n);
  double side = 0;
  for (int i = 0; i < n; ++i) {
    footprints_[i] = footprint(scene.objects[i]);
    std::array<double, 4>& b = bounds_[i];
    b = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (int k = 0; k < footprints_[i].count; ++k) {
      const Point2& v = footprints_[i].vertices[k];
      b = {std::min(b[0], v[0]), std::min(b[1], v[1]), std::max(b[2], v[0]), std::max(b[3], v[1])};
    }
    side = std::max({side, b[2] - b[0], b[3] - b[1]});
  }
  // Two footprints within `radius` have bounding-box centres at most side + radius apart on
  // each axis (the gap is at least the boxes' separation on either axis), so with cells of that
  // side their cells are neighbours. Cell indices are clamped to +-2^20 so that keys cannot
  // overflow (a clamped cell only merges far cells: more candidates, never fewer).
  const double cell = std::max(side + radius, 1e-3);
  auto cell_of = [&](double v) {
    return static_cast<std::int64_t>(std::clamp(std::floor(v / cell), -1048576.0, 1048575.0));
  };
  auto key = [](std::int64_t cx, std::int64_t cy) {
    return (cx + (1 << 21)) * (std::int64_t{1} << 22) + (cy + (1 << 21));
  };
  by_cell_.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::array<double, 4>& b = bounds_[i];
    by_cell_[i] = {key(cell_of(0.5 * (b[0] + b[2])), cell_of(0.5 * (b[1] + b[3]))), i};
  }
  std::sort(by_cell_.begin(), by_cell_.end());
  pairs_.clear();
  for (int i = 0; i < n; ++i) {
    const std::array<double, 4>& b = bounds_[i];
    const std::int64_t cx = cell_of(0.5 * (b[0] + b[2])), cy = cell_of(0.5 * (b[1] + b[3]));
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t k = key(cx + dx, cy + dy);
        auto it = std::lower_bound(by_cell_.begin(), by_cell_.end(), std::pair<std::int64_t, std::int32_t>{k, -1});
        for (; it != by_cell_.end() && it->first == k; ++it) {
          const int j = it->second;
          if (j <= i) continue;  // each unordered pair once, from its lower index
          if (footprint_gap(footprints_[i], footprints_[j]) <= radius) {
            pairs_.emplace_back(i, j);
            pairs_.emplace_back(j, i);
          }
        }
      }
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
  offset_.assign(n + 1, 0);
  list_.resize(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    ++offset_[pairs_[k].first + 1];
    list_[k] = pairs_[k].second;
  }
  for (int i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
}

void mark_push_seeds(std::span<const Footprint> local, const Pusher& pusher, std::vector<std::uint8_t>& seed) {
  const int n = static_cast<int>(local.size());
  seed.assign(n, 0);
  if (n == 0) return;
  int target = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double d = origin_distance(local[i]);
    if (d < nearest) {  // the first of equals: the lowest index, deterministically
      nearest = d;
      target = i;
    }
  }
  seed[target] = 1;
  double behind = std::numeric_limits<double>::infinity();  // min x of the target's footprint
  for (int k = 0; k < local[target].count; ++k) behind = std::min(behind, local[target].vertices[k][0]);
  // The strip |y| <= w/2, -(b + a) <= x <= p/2, counter-clockwise.
  const double x0 = behind - kCorridorApproach, x1 = 0.5 * pusher.depth, y = 0.5 * pusher.width;
  Footprint corridor;
  corridor.count = 4;
  corridor.vertices[0] = {x0, -y};
  corridor.vertices[1] = {x1, -y};
  corridor.vertices[2] = {x1, y};
  corridor.vertices[3] = {x0, y};
  for (int i = 0; i < n; ++i) {
    if (footprint_gap(local[i], corridor) <= 0) seed[i] = 1;
  }
}

}  // namespace pushgn
