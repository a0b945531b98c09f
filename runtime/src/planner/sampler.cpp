// The paper's push sampler and the cross-entropy distribution around elites.
#include "planner/sampler.hpp"

#include <algorithm>
#include <cmath>

#include "pushgn/shape.hpp"

namespace pushgn::detail {
namespace {

constexpr double kMinStdOffset = 0.005;            // m
constexpr double kMinStdYaw = 2.0 * M_PI / 180.0;  // rad
constexpr int kTries = 32;

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

bool offset_inside(const Footprint& f, const Object& o, double x, double y) {
  return footprint_contains(f, {o.position[0] + x, o.position[1] + y});
}

}  // namespace

Push make_push(const Scene& scene, const PushParams& p, const Pusher& pusher) {
  const Object& o = scene.objects[p.target];
  return {{std::cos(p.yaw), std::sin(p.yaw), 0.0},
          {o.position[0] + p.offset_x, o.position[1] + p.offset_y, pusher.centre_z()}};
}

PushParams sample_uniform(const Scene& scene, int target, Rng& rng) {
  const Object& o = scene.objects[target];
  const Footprint f = footprint(o);
  double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
  for (int i = 0; i < f.count; ++i) {
    lo_x = std::min(lo_x, f.vertices[i][0] - o.position[0]);
    hi_x = std::max(hi_x, f.vertices[i][0] - o.position[0]);
    lo_y = std::min(lo_y, f.vertices[i][1] - o.position[1]);
    hi_y = std::max(hi_y, f.vertices[i][1] - o.position[1]);
  }
  PushParams p;
  p.target = target;
  p.yaw = rng.uniform(-M_PI, M_PI);
  // Rejection from the bounding box: a footprint fills at least half of it.
  for (int k = 0; k < kTries; ++k) {
    const double x = rng.uniform(lo_x, hi_x), y = rng.uniform(lo_y, hi_y);
    if (offset_inside(f, o, x, y)) {
      p.offset_x = x;
      p.offset_y = y;
      break;
    }
  }
  return p;
}

ParamDistribution fit_distribution(std::span<const PushParams> elites) {
  ParamDistribution d;
  const double n = static_cast<double>(elites.size());
  double s = 0, c = 0;
  for (const PushParams& p : elites) {
    d.mean_x += p.offset_x / n;
    d.mean_y += p.offset_y / n;
    s += std::sin(p.yaw);
    c += std::cos(p.yaw);
  }
  d.mean_yaw = std::atan2(s, c);
  for (const PushParams& p : elites) {
    d.std_x += (p.offset_x - d.mean_x) * (p.offset_x - d.mean_x) / n;
    d.std_y += (p.offset_y - d.mean_y) * (p.offset_y - d.mean_y) / n;
    const double dy = wrap(p.yaw - d.mean_yaw);
    d.std_yaw += dy * dy / n;
  }
  d.std_x = std::max(std::sqrt(d.std_x), kMinStdOffset);
  d.std_y = std::max(std::sqrt(d.std_y), kMinStdOffset);
  d.std_yaw = std::max(std::sqrt(d.std_yaw), kMinStdYaw);
  return d;
}

PushParams sample_distribution(const Scene& scene, int target, const ParamDistribution& d, Rng& rng) {
  const Object& o = scene.objects[target];
  const Footprint f = footprint(o);
  PushParams p;
  p.target = target;
  p.yaw = wrap(d.mean_yaw + d.std_yaw * rng.normal());
  const bool mean_inside = offset_inside(f, o, d.mean_x, d.mean_y);
  p.offset_x = mean_inside ? d.mean_x : 0.0;
  p.offset_y = mean_inside ? d.mean_y : 0.0;
  for (int k = 0; k < kTries; ++k) {
    const double x = d.mean_x + d.std_x * rng.normal(), y = d.mean_y + d.std_y * rng.normal();
    if (offset_inside(f, o, x, y)) {
      p.offset_x = x;
      p.offset_y = y;
      break;
    }
  }
  return p;
}

}  // namespace pushgn::detail
