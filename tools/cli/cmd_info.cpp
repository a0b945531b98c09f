// pushgn info: what a weight file holds.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "args.hpp"
#include "commands.hpp"
#include "planner/training_physics.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kInfoUsage =
    "usage: pushgn info W.pgnw\n"
    "\n"
    "Prints the architecture (latent sizes, every MLP's layers, process steps, options), the\n"
    "parameter count and the metadata JSON of a weight file, after validating it.\n";

namespace {

std::string layers_text(const MlpSpec& m) {
  std::string s = std::to_string(m.input) + " ->";
  for (int w : m.layers) s += " " + std::to_string(w);
  return s + (m.activate_final ? " (ReLU on output)" : "");
}

}  // namespace

int run_info(const std::vector<std::string>& argv) {
  const Args args(argv, {});
  if (args.positional().size() != 1) throw UsageError{"expects exactly one weight file"};
  const Model model = Model::load(args.positional()[0]);
  const Architecture& a = model.architecture();
  std::printf("file:            %s\n", args.positional()[0].c_str());
  std::printf("latent sizes:    node %d, edge %d, global %d\n", a.node_latent, a.edge_latent, a.global_latent);
  std::printf("process steps:   %d (core weights shared, %s)\n", a.steps,
              a.residual ? "residual updates" : "latents replaced");
  std::printf("aggregation:     %s; activation: ReLU\n",
              a.aggregation == Aggregation::mean ? "mean (pooled sums divided by their counts)"
              : a.aggregation == Aggregation::graph_mean
                  ? "graph-mean (incoming edges summed, the graph's nodes and edges averaged)"
                  : "sum");
  std::printf("normalisation:   %s\n", a.batch_norm ? "batch norm per step, folded into per-step scale/shift" : "none");
  std::printf("output:          %s\n",
              a.output == OutputMode::delta ? "delta (after - before, push frame)" : "absolute (push frame)");
  std::printf("box frames:      %s\n", a.box_frames == BoxFrames::canonical
                                           ? "canonical (each box relabelled: up axis z, longer footprint edge x)"
                                           : "given (rotations and sizes as described)");
  std::printf("pusher inputs:   %s\n", a.pusher_inputs ? "yes (each node also reads the pusher's width and depth)"
                                                       : "no (the model is not told the pusher's size)");
  std::printf("shape inputs:    %s\n", a.shape_inputs ? "yes (boxes and cylinders; each node reads its shape)"
                                                      : "no (boxes only; a cylinder is refused)");
  std::printf("material inputs: %s\n", a.material_inputs ? "yes (each node reads its friction and mass where known)"
                                                         : "no (the model is not told material)");
  if (a.edge_radius_mm > 0) {
    std::printf("graph edges:     edge rule, radius %.3f m (objects within it, or driven by the pusher)\n",
                a.edge_radius_mm / 1000.0);
  } else {
    std::printf("graph edges:     complete (every pair of objects)\n");
  }
  for (int m = 0; m < kMlpCount; ++m)
    std::printf("  %-14s %s\n", mlp_name(static_cast<MlpId>(m)), layers_text(a.mlps[m]).c_str());
  std::printf("parameters:      %lld (linear weights and biases)\n", a.parameter_count());
  const ObjectCounts& trained = model.trained_objects();
  switch (model.trained_objects_source()) {
    case TrainedObjectsSource::descriptor:
      std::printf("trained objects: %d-%d per scene (recorded; other counts are refused by default)\n", trained.min,
                  trained.max);
      break;
    case TrainedObjectsSource::metadata:
      std::printf(
          "trained objects: %d-%d per scene (from the metadata of this older file; other counts are refused "
          "by default)\n",
          trained.min, trained.max);
      break;
    case TrainedObjectsSource::unknown:
      std::printf("trained objects: unknown (not recorded; any count up to max_objects is accepted)\n");
      break;
  }
  const std::optional<bool> elliptic = trained_on_elliptic_cones(model.metadata_json());
  std::printf("training data:   %s\n", !elliptic   ? "none recorded"
                                       : *elliptic ? "elliptic friction cones (evalplan simulates with them)"
                                                   : "pyramidal friction cones (evalplan simulates with them)");
  std::printf("metadata:        %s\n", nlohmann::json::parse(model.metadata_json()).dump(2).c_str());
  return 0;
}

}  // namespace pushgn::cli
