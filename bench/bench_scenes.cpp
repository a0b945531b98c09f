// The benchmarks' scenes and pushes (bench_scenes.hpp).
#include "bench_scenes.hpp"

#include <cmath>
#include <string>

namespace pushgn::bench {

Scene random_scene(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double side = 0.25 * std::sqrt(static_cast<double>(n));
  Scene s;
  for (int i = 0; i < n; ++i) {
    Object o;
    o.name = "box" + std::to_string(i);
    o.size = {0.05 + 0.15 * unit(rng), 0.05 + 0.15 * unit(rng), 0.05 + 0.15 * unit(rng)};
    o.position = {side * (unit(rng) - 0.5), side * (unit(rng) - 0.5), o.size[2] / 2};
    const double yaw = 6.283185307179586 * unit(rng), c = std::cos(yaw), sn = std::sin(yaw);
    o.rotation = {c, -sn, 0, sn, c, 0, 0, 0, 1};
    s.objects.push_back(o);
  }
  return s;
}

std::vector<Push> random_pushes(const Scene& s, int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Push> out;
  for (int i = 0; i < count; ++i) {
    const Object& o = s.objects[static_cast<std::size_t>(unit(rng) * s.objects.size()) % s.objects.size()];
    const double a = 6.283185307179586 * unit(rng);
    out.push_back({{std::cos(a), std::sin(a), 0},
                   {o.position[0] + 0.1 * (unit(rng) - 0.5), o.position[1] + 0.1 * (unit(rng) - 0.5), 0.065}});
  }
  return out;
}

}  // namespace pushgn::bench
