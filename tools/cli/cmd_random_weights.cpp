// pushgn random-weights: an untrained model for tests, benchmarks and the pre-training demo.
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kRandomWeightsUsage =
    "usage: pushgn random-weights --out W.pgnw [--seed S] [--width N] [--steps K] [--box-frames F]\n"
    "                             [--pusher-inputs] [--shape-inputs] [--material-inputs]\n"
    "                             [--edge-radius R]\n"
    "\n"
    "Writes a model of the paper's architecture with deterministic random weights. It is\n"
    "untrained: its predictions are meaningless; use it to test and benchmark.\n"
    "  --seed S    random seed (default 1)\n"
    "  --width N   use N for every latent and hidden width instead of the paper's sizes\n"
    "  --steps K   process steps (default 10)\n"
    "  --box-frames F  given (default) or canonical: the model's input convention\n"
    "  --pusher-inputs, --shape-inputs, --material-inputs\n"
    "              the node input groups of docs/model.md, \"Node inputs\" (default: none)\n"
    "  --edge-radius R  the edge rule's radius in metres (docs/model.md, \"Interaction graph\";\n"
    "              default 0: complete graphs)\n";

int run_random_weights(const std::vector<std::string>& argv) {
  const Args args(argv, {{"out", true},
                         {"seed", true},
                         {"width", true},
                         {"steps", true},
                         {"box-frames", true},
                         {"pusher-inputs", false},
                         {"shape-inputs", false},
                         {"material-inputs", false},
                         {"edge-radius", true}});
  Architecture a = Architecture::paper();
  a.steps = static_cast<int>(args.integer("steps", a.steps));
  const std::string frames = args.get("box-frames", "given");
  if (frames != "given" && frames != "canonical") {
    throw UsageError{"--box-frames expects given or canonical, got '" + frames + "'"};
  }
  a.box_frames = frames == "canonical" ? BoxFrames::canonical : BoxFrames::given;
  if (args.has("width")) {
    const long long w = args.integer("width", 0);
    if (w < 1 || w > 4096) throw UsageError{"--width must be in [1, 4096]"};
    const int n = static_cast<int>(w);
    a.node_latent = a.edge_latent = a.global_latent = n;
    a.mlps[kEncoderNode] = {a.node_in, {n, n}, true};
    a.mlps[kEncoderEdge] = {a.edge_in, {n, n}, true};
    a.mlps[kCoreEdge] = {4 * n, {n, n}, false};
    a.mlps[kCoreNode] = {3 * n, {n, n}, false};
    a.mlps[kCoreGlobal] = {3 * n, {n, n}, false};
    a.mlps[kDecoderNode] = {n, {n, a.node_out}, false};
    a.mlps[kDecoderEdge] = {n, {n, a.edge_out}, false};
  }
  a.set_pusher_inputs(args.has("pusher-inputs"));
  a.set_shape_inputs(args.has("shape-inputs"));
  a.set_material_inputs(args.has("material-inputs"));
  a.edge_radius_mm = edge_radius_mm(args.number("edge-radius", 0), "--edge-radius");
  const std::string out = args.required("out");
  write_weights(out, ModelParams::random(a, static_cast<std::uint64_t>(args.integer("seed", 1))));
  std::printf("wrote %s (untrained, %lld parameters)\n", out.c_str(), a.parameter_count());
  return 0;
}

}  // namespace pushgn::cli
