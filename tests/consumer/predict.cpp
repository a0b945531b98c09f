// Links the installed prediction library: writes an untrained model, loads it and predicts via
// C++ and C.
#include <cstdio>

#include "pushgn/pushgn.hpp"

extern "C" int c_predict(const char* weights);

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer_predict OUT.pgnw\n");
    return 2;
  }
  pushgn::write_weights(argv[1], pushgn::ModelParams::random(pushgn::Architecture::paper(), 1));
  pushgn::Predictor predictor(pushgn::Model::load(argv[1]));
  pushgn::Scene scene;
  scene.objects.push_back({"box", {0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
  const pushgn::Push push{{1, 0, 0}, {0.5, 0, 0.065}};
  std::vector<pushgn::Scene> after;
  predictor.predict(scene, std::span(&push, 1), after);
  if (c_predict(argv[1]) != 0) return 1;
  std::printf("consumer_predict: pushgn %s linked, predicted %zu object(s)\n", pushgn::kVersion,
              after[0].objects.size());
  return 0;
}
