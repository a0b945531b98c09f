// Shared helpers for the unit tests: random scenes and small models.
#pragma once

#include <cmath>
#include <random>

#include "pushgn/pushgn.hpp"

namespace pushgn::test {

// A proper rotation from yaw, pitch, roll (radians), row-major.
inline Mat3 rotation_ypr(double yaw, double pitch, double roll) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch), cr = std::cos(roll),
               sr = std::sin(roll);
  return {cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,  //
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,  //
          -sp,
          cp * sr,
          cp * cr};
}

// A random scene of n boxes in a 1 m square, random full 3-D orientation.
inline Scene random_scene(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-0.5, 0.5), ang(-3.14159, 3.14159), size(0.05, 0.2);
  Scene s;
  for (int i = 0; i < n; ++i) {
    Object o;
    o.name = "box" + std::to_string(i);
    o.position = {pos(rng), pos(rng), size(rng) / 2};
    o.rotation = rotation_ypr(ang(rng), ang(rng) / 4, ang(rng) / 4);
    o.size = {size(rng), size(rng), size(rng)};
    s.objects.push_back(o);
  }
  return s;
}

// A random horizontal push ending near the scene's first object.
inline Push random_push(const Scene& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ang(-3.14159, 3.14159), off(-0.05, 0.05);
  const double a = ang(rng);
  const Vec3& t = s.objects[0].position;
  return {{std::cos(a), std::sin(a), 0.0}, {t[0] + off(rng), t[1] + off(rng), 0.065}};
}

// The scene mirrored in world coordinates across the vertical plane through the push line
// (written out independently of pushgn::mirrored_across_push, which it checks):
// p -> H p about the endpoint, H = I - 2 n n^T with n the horizontal normal of d (unit), and R -> H R S:
// H R maps the box onto its mirror image but is improper; S = diag(1, -1, 1), a reflection of the
// box's own y axis that maps the box onto itself, makes it a rotation again.
inline Scene mirrored_scene(const Scene& scene, const Push& push) {
  const Vec3 n = {-push.direction[1], push.direction[0], 0};
  Mat3 h{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) h[i * 3 + j] = (i == j ? 1.0 : 0.0) - 2 * n[i] * n[j];
  Scene out = scene;
  for (Object& o : out.objects) {
    double along = 0;
    for (int i = 0; i < 3; ++i) along += (o.position[i] - push.endpoint[i]) * n[i];
    for (int i = 0; i < 3; ++i) o.position[i] -= 2 * along * n[i];
    Mat3 hrs{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) hrs[i * 3 + j] += h[i * 3 + k] * o.rotation[k * 3 + j];
        if (j == 1) hrs[i * 3 + j] = -hrs[i * 3 + j];
      }
    o.rotation = hrs;
  }
  return out;
}

// The paper architecture shrunk to width w (fast tests), same structure.
inline Architecture small_architecture(int w, int steps) {
  Architecture a = Architecture::paper();
  a.node_latent = a.edge_latent = a.global_latent = w;
  a.steps = steps;
  a.mlps[kEncoderNode] = {a.node_in, {w, w}, true};
  a.mlps[kEncoderEdge] = {a.edge_in, {w, w}, true};
  a.mlps[kCoreEdge] = {4 * w, {w, w}, false};
  a.mlps[kCoreNode] = {3 * w, {w, w}, false};
  a.mlps[kCoreGlobal] = {3 * w, {w, w}, false};
  a.mlps[kDecoderNode] = {w, {w, a.node_out}, false};
  a.mlps[kDecoderEdge] = {w, {w, a.edge_out}, false};
  return a;
}

inline double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  double m = a.size() == b.size() ? 0.0 : INFINITY;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(double(a[i]) - double(b[i])));
  return m;
}

}  // namespace pushgn::test
