// Architecture descriptor: the paper's defaults and consistency checks.
#include <string>

#include "pushgn/model.hpp"
#include "pushgn/node_inputs.hpp"
#include "pushgn/wiring.hpp"

namespace pushgn {

const char* mlp_name(MlpId id) {
  static const char* const names[kMlpCount] = {"encoder.node", "encoder.edge", "core.edge",   "core.node",
                                               "core.global",  "decoder.node", "decoder.edge"};
  return (id >= 0 && id < kMlpCount) ? names[id] : "invalid";
}

const char* aggregation_name(Aggregation a) {
  switch (a) {
    case Aggregation::sum:
      return "sum";
    case Aggregation::mean:
      return "mean";
    case Aggregation::graph_mean:
      return "graph-mean";
  }
  return "invalid";
}

Architecture Architecture::paper() {
  Architecture a;
  const int v = a.node_latent, e = a.edge_latent, u = a.global_latent;
  a.mlps[kEncoderNode] = {a.node_in, {64, 64, v}, true};
  a.mlps[kEncoderEdge] = {a.edge_in, {64, 64, e}, true};
  a.mlps[kCoreEdge] = {core_input_width(a, kCoreEdge), {128, e}, false};
  a.mlps[kCoreNode] = {core_input_width(a, kCoreNode), {256, 192, v}, false};
  a.mlps[kCoreGlobal] = {core_input_width(a, kCoreGlobal), {64, u}, false};
  a.mlps[kDecoderNode] = {v, {64, 64, a.node_out}, false};
  a.mlps[kDecoderEdge] = {e, {64, 64, a.edge_out}, false};
  return a;
}

namespace {

constexpr int kMaxWidth = 4096;
constexpr int kMaxLayers = 16;
constexpr int kMaxSteps = 100;

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("architecture: " + what);
}

}  // namespace

namespace {
// The node encoder's input width follows the schema's groups.
void fit_node_encoder(Architecture& a) {
  a.node_in = node_input_schema(a).width();
  a.mlps[kEncoderNode].input = a.node_in;
}
}  // namespace

void Architecture::set_pusher_inputs(bool on) {
  pusher_inputs = on;
  fit_node_encoder(*this);
}

void Architecture::set_shape_inputs(bool on) {
  shape_inputs = on;
  fit_node_encoder(*this);
}

void Architecture::set_material_inputs(bool on) {
  material_inputs = on;
  fit_node_encoder(*this);
}

void Architecture::validate() const {
  const int want_node_in = node_input_schema(*this).width();
  require(node_in == want_node_in && node_out == kNodeFeatures,
          "node feature width must be " + std::to_string(want_node_in) + " in (15 object features" +
              (pusher_inputs ? " + pusher width and depth" : "") + (shape_inputs ? " + shape one-hot (2)" : "") +
              (material_inputs ? " + material (4)" : "") + ") and " + std::to_string(kNodeFeatures) + " out (got in " +
              std::to_string(node_in) + ", out " + std::to_string(node_out) + ")");
  require(edge_in == kEdgeFeatures && edge_out == kEdgeFeatures,
          "edge feature width must be " + std::to_string(kEdgeFeatures) + " (got in " + std::to_string(edge_in) +
              ", out " + std::to_string(edge_out) + ")");
  for (int w : {node_latent, edge_latent, global_latent}) {
    require(w >= 1 && w <= kMaxWidth, "latent width " + std::to_string(w) + " outside [1, 4096]");
  }
  require(steps >= 1 && steps <= kMaxSteps, "process steps " + std::to_string(steps) + " outside [1, 100]");
  require(aggregation == Aggregation::sum || aggregation == Aggregation::mean || aggregation == Aggregation::graph_mean,
          "unknown aggregation " + std::to_string(static_cast<unsigned>(aggregation)));
  require(activation == Activation::relu, "unknown activation " + std::to_string(static_cast<unsigned>(activation)));
  require(!batch_norm || batch_norm_folded, "batch norm must be folded into per-step scale/shift");
  require(output == OutputMode::absolute || output == OutputMode::delta,
          "unknown output mode " + std::to_string(static_cast<unsigned>(output)));
  require(box_frames == BoxFrames::given || box_frames == BoxFrames::canonical,
          "unknown box frames " + std::to_string(static_cast<unsigned>(box_frames)));
  require(edge_radius_mm >= 0 && edge_radius_mm <= kMaxEdgeRadiusMm,
          "edge rule radius " + std::to_string(edge_radius_mm) + " mm outside [0, " + std::to_string(kMaxEdgeRadiusMm) +
              "] (0: complete graphs)");

  const int v = node_latent, e = edge_latent, u = global_latent;
  const int want_in[kMlpCount] = {node_in,
                                  edge_in,
                                  core_input_width(*this, kCoreEdge),
                                  core_input_width(*this, kCoreNode),
                                  core_input_width(*this, kCoreGlobal),
                                  v,
                                  e};
  const int want_out[kMlpCount] = {v, e, e, v, u, node_out, edge_out};
  for (int m = 0; m < kMlpCount; ++m) {
    const MlpSpec& s = mlps[m];
    const std::string name = mlp_name(static_cast<MlpId>(m));
    require(s.input == want_in[m],
            name + " input width " + std::to_string(s.input) + ", expected " + std::to_string(want_in[m]));
    require(!s.layers.empty() && s.layers.size() <= kMaxLayers, name + " needs 1 to 16 layers");
    for (int w : s.layers)
      require(w >= 1 && w <= kMaxWidth, name + " layer width " + std::to_string(w) + " outside [1, 4096]");
    require(s.layers.back() == want_out[m],
            name + " output width " + std::to_string(s.layers.back()) + ", expected " + std::to_string(want_out[m]));
  }
}

int Architecture::norm_sets(MlpId id) const {
  return (id == kCoreEdge || id == kCoreNode || id == kCoreGlobal) ? steps : 1;
}

long long Architecture::parameter_count() const {
  long long n = 0;
  for (const MlpSpec& s : mlps) {
    long long in = s.input;
    for (int w : s.layers) {
      n += in * w + w;
      in = w;
    }
  }
  return n;
}

}  // namespace pushgn
