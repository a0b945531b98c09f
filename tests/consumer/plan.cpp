// Links the installed planner library: plans one goal on an untrained model via C++ and C.
#include <cstdio>

#include "pushgn/planner.hpp"
#include "pushgn/pushgn.hpp"

extern "C" int c_plan(const char* weights);

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer_plan OUT.pgnw\n");
    return 2;
  }
  pushgn::write_weights(argv[1], pushgn::ModelParams::random(pushgn::Architecture::paper(), 1));
  pushgn::Planner planner(pushgn::Model::load(argv[1]));
  pushgn::Scene scene;
  scene.objects.push_back({"a", {0.45, 0.1, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
  scene.objects.push_back({"b", {0.45, -0.1, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
  const pushgn::Plan plan = planner.plan(scene, pushgn::parse_goal("right_of(a, b)", scene));
  if (c_plan(argv[1]) != 0) return 1;
  std::printf("consumer_plan: pushgn %s linked, a plan of %zu push(es)\n", pushgn::kVersion, plan.pushes.size());
  return 0;
}
