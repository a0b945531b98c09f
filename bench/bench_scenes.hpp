// The scenes and pushes the model benchmarks time (pushgn-bench, pushgn-bench-crowded): one place,
// so that their rows describe the same workload.
#pragma once

#include <random>
#include <vector>

#include "pushgn/types.hpp"

namespace pushgn::bench {

// A random table-top scene of n boxes (edges 5-20 cm) in a square of side 0.25 m * sqrt(n), yaw only.
Scene random_scene(int n, std::mt19937_64& rng);

// Candidate pushes at random directions ending near random objects (what a planner samples).
std::vector<Push> random_pushes(const Scene& s, int count, std::mt19937_64& rng);

}  // namespace pushgn::bench
