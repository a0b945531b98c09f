// A small, deterministic push "physics" for trainer and eval tests: learnable, not MuJoCo.
#pragma once

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "pushgn/pushgn.hpp"

namespace pushgn::test {

// Upright boxes; a push moves every box whose centre lies within 6 cm of the endpoint by 5 cm
// along the push and turns it about z in proportion to the lateral offset of the endpoint.
// `smooth`: every box moves and turns by those amounts times exp(-(distance / 5 cm)^2) instead, a
// function a small network learns closely (what comparisons of two trainers need), and every box
// ends with contact jitter as MuJoCo's do (height and tilt ~1e-4), so that no target column is
// constant (a constant column keeps std 1, and its tiny normalised errors would be centimetres).
inline PushRecord synthetic_push(int objects, long long scene, std::mt19937_64& rng, bool smooth = false) {
  std::uniform_real_distribution<double> pos(-0.4, 0.4), yaw(-3.1, 3.1), size(0.05, 0.2), off(-0.05, 0.05);
  PushRecord r;
  r.scene_id = scene;
  for (int i = 0; i < objects; ++i) {
    Object o;
    o.size = {size(rng), size(rng), size(rng)};
    o.position = {pos(rng), pos(rng), o.size[2] / 2};
    const double a = yaw(rng);
    o.rotation = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
    r.before.objects.push_back(o);
  }
  const double a = yaw(rng);
  const Vec3 d = {std::cos(a), std::sin(a), 0};
  const Vec3& c = r.before.objects[0].position;
  r.push = {d, {c[0] + off(rng), c[1] + off(rng), 0.065}};
  r.after = r.before;
  for (Object& o : r.after.objects) {
    const double dx = o.position[0] - r.push.endpoint[0], dy = o.position[1] - r.push.endpoint[1];
    const double distance = std::hypot(dx, dy);
    if (!smooth && distance > 0.06) continue;
    const double weight = smooth ? std::exp(-(distance / 0.05) * (distance / 0.05)) : 1.0;
    const double lateral = -d[1] * dx + d[0] * dy;  // offset of the centre across the push
    const double turn = 4.0 * lateral * weight, ct = std::cos(turn), st = std::sin(turn);
    const Mat3 rz = {ct, -st, 0, st, ct, 0, 0, 0, 1};
    Mat3 rotated{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) rotated[i * 3 + j] += rz[i * 3 + k] * o.rotation[k * 3 + j];
    o.rotation = rotated;
    o.position[0] += 0.05 * weight * d[0];
    o.position[1] += 0.05 * weight * d[1];
    if (smooth) {
      std::normal_distribution<double> jitter(0, 1e-4);
      o.position[2] += jitter(rng);
      const double t = jitter(rng), c = std::cos(t), s = std::sin(t);
      const Mat3 rx = {1, 0, 0, 0, c, -s, 0, s, c};
      Mat3 tilted{};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) tilted[i * 3 + j] += rx[i * 3 + k] * o.rotation[k * 3 + j];
      o.rotation = tilted;
    }
  }
  return r;
}

// `scenes` scenes of 1-5 objects, `pushes_per_scene` independent pushes each.
inline std::vector<PushRecord> synthetic_pushes(int scenes, int pushes_per_scene, std::uint64_t seed,
                                                bool smooth = false) {
  std::mt19937_64 rng(seed);
  std::vector<PushRecord> out;
  for (int s = 0; s < scenes; ++s) {
    const int n = 1 + static_cast<int>(rng() % 5);
    for (int p = 0; p < pushes_per_scene; ++p) out.push_back(synthetic_push(n, s, rng, smooth));
  }
  return out;
}

// Writes records as JSON Lines.
inline void write_jsonl(const std::string& path, const std::vector<PushRecord>& records, bool with_scene = true) {
  std::ofstream f(path);
  for (PushRecord r : records) {
    if (!with_scene) r.scene_id = -1;
    f << push_record_to_json(r) << "\n";
  }
}

}  // namespace pushgn::test
