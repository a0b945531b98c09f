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
inline PushRecord synthetic_push(int objects, long long scene, std::mt19937_64& rng) {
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
    if (std::hypot(dx, dy) > 0.06) continue;
    const double lateral = -d[1] * dx + d[0] * dy;  // offset of the centre across the push
    const double turn = 4.0 * lateral, ct = std::cos(turn), st = std::sin(turn);
    const Mat3 rz = {ct, -st, 0, st, ct, 0, 0, 0, 1};
    Mat3 rotated{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) rotated[i * 3 + j] += rz[i * 3 + k] * o.rotation[k * 3 + j];
    o.rotation = rotated;
    o.position[0] += 0.05 * d[0];
    o.position[1] += 0.05 * d[1];
  }
  return r;
}

// `scenes` scenes of 1-5 objects, `pushes_per_scene` independent pushes each.
inline std::vector<PushRecord> synthetic_pushes(int scenes, int pushes_per_scene, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<PushRecord> out;
  for (int s = 0; s < scenes; ++s) {
    const int n = 1 + static_cast<int>(rng() % 5);
    for (int p = 0; p < pushes_per_scene; ++p) out.push_back(synthetic_push(n, s, rng));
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
