// Planner test helpers: boxes, scenes, and an analytic outcome model whose behaviour is known.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pushgn/planner.hpp"

namespace pushgn::test {

// A temporary file path private to the running test (ctest runs tests in parallel processes and
// the temporary folder is shared): <tmp>/planner_<suite>_<test>_<name>.
inline std::string temp_path(const std::string& name) {
  const testing::TestInfo* t = testing::UnitTest::GetInstance()->current_test_info();
  return testing::TempDir() + "/planner_" + t->test_suite_name() + "_" + t->name() + "_" + name;
}

// An upright box on the table with yaw `yaw_deg`.
inline Object box(const std::string& name, double x, double y, double sx, double sy, double sz, double yaw_deg = 0) {
  const double a = yaw_deg * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  Object o;
  o.name = name;
  o.position = {x, y, 0.5 * sz};
  o.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
  o.size = {sx, sy, sz};
  return o;
}

// Extent of a footprint along unit direction (dx, dy): {min, max}.
inline std::pair<double, double> extent(const Footprint& f, double dx, double dy) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < f.count; ++i) {
    const double t = f.vertices[i][0] * dx + f.vertices[i][1] * dy;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return {lo, hi};
}

// "Boxes slide along d": the object whose footprint holds the endpoint moves along d until its
// rear is at the pusher's front face; an object it then overlaps is shoved along d just enough
// to clear it (one level). Nothing turns. Exact, so tests can predict the planner's outcome.
class SlideModel final : public PushOutcomeModel {
 public:
  explicit SlideModel(Pusher pusher = {}) : pusher_(pusher) {}

  // One push on one scene.
  Scene apply(const Scene& scene, const Push& push) const {
    Scene out = scene;
    const double n = std::hypot(push.direction[0], push.direction[1]);
    const double dx = push.direction[0] / n, dy = push.direction[1] / n;
    int target = -1;
    for (std::size_t i = 0; i < scene.objects.size() && target < 0; ++i) {
      if (footprint_contains(footprint(scene.objects[i]), {push.endpoint[0], push.endpoint[1]}))
        target = static_cast<int>(i);
    }
    if (target < 0) return out;
    const double front = push.endpoint[0] * dx + push.endpoint[1] * dy + 0.5 * pusher_.depth;
    const double shift = front - extent(footprint(scene.objects[target]), dx, dy).first;
    if (shift <= 0) return out;
    Object& t = out.objects[target];
    t.position[0] += shift * dx;
    t.position[1] += shift * dy;
    const Footprint moved = footprint(t);
    for (std::size_t j = 0; j < out.objects.size(); ++j) {
      if (static_cast<int>(j) == target) continue;
      Object& o = out.objects[j];
      const Footprint f = footprint(o);
      if (footprint_gap(moved, f) >= 0) continue;
      const double overlap = extent(moved, dx, dy).second - extent(f, dx, dy).first;
      if (overlap <= 0) continue;
      o.position[0] += overlap * dx;
      o.position[1] += overlap * dy;
    }
    return out;
  }

  void predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) override {
    out.resize(pushes.size());
    for (std::size_t i = 0; i < pushes.size(); ++i) out[i] = apply(scene, pushes[i]);
    ++batches;
    scenes += static_cast<long long>(pushes.size());
  }
  void predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) override {
    out.resize(pushes.size());
    for (std::size_t i = 0; i < pushes.size(); ++i) out[i] = apply(scenes[i], pushes[i]);
    ++batches;
    this->scenes += static_cast<long long>(pushes.size());
  }

  int batches = 0;
  long long scenes = 0;  // predicted, over all batches

 private:
  Pusher pusher_;
};

}  // namespace pushgn::test
