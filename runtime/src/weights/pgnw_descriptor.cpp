// Descriptor: a sequence of little-endian u32 (docs/weight-format.md, "Architecture descriptor").
#include "weights/pgnw_descriptor.hpp"

#include <string>

#include "pushgn/byte_io.hpp"
#include "weights/pgnw_layout.hpp"

namespace pushgn::pgnw {
namespace {

constexpr std::uint32_t kMaxLayers = 16;

int as_int(std::uint32_t v, const char* field) {
  if (v > 1u << 20)
    throw Error("weights: descriptor field " + std::string(field) + " = " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

bool as_bool(std::uint32_t v, const char* field) {
  if (v > 1)
    throw Error("weights: descriptor flag " + std::string(field) + " must be 0 or 1, got " + std::to_string(v));
  return v == 1;
}

}  // namespace

std::uint32_t format_version(const Architecture& a, const ObjectCounts& trained_objects) {
  if (a.edge_radius_mm > 0 || a.aggregation == Aggregation::graph_mean) return kVersionEdgeRule;
  if (a.shape_inputs || a.material_inputs) return kVersionShapeMaterial;
  if (trained_objects.known()) return kVersionObjectCounts;
  if (a.aggregation == Aggregation::mean) return kVersionMean;
  if (a.pusher_inputs) return kVersionPusher;
  return a.box_frames == BoxFrames::given ? kVersionGiven : kVersionCanonical;
}

void validate_trained_objects(const ObjectCounts& c, const std::string& what) {
  if (c == ObjectCounts{}) return;
  if (c.min < 1 || c.min > c.max || c.max > kMaxTrainedObjects) {
    throw Error(what + ": trained object counts " + std::to_string(c.min) + "-" + std::to_string(c.max) +
                " must satisfy 1 <= min <= max <= " + std::to_string(kMaxTrainedObjects) + " (0-0: unknown)");
  }
}

std::vector<std::byte> encode_descriptor(const Architecture& a, const ObjectCounts& trained_objects) {
  validate_trained_objects(trained_objects, "weights");
  ByteWriter w;
  for (int v : {a.node_in, a.edge_in, a.node_out, a.edge_out, a.node_latent, a.edge_latent, a.global_latent, a.steps}) {
    w.u32(static_cast<std::uint32_t>(v));
  }
  w.u32(static_cast<std::uint32_t>(a.aggregation));
  w.u32(static_cast<std::uint32_t>(a.activation));
  w.u32(a.batch_norm);
  w.u32(a.batch_norm_folded);
  w.u32(a.residual);
  w.u32(static_cast<std::uint32_t>(a.output));
  w.u32(kMlpCount);
  for (const MlpSpec& m : a.mlps) {
    w.u32(static_cast<std::uint32_t>(m.input));
    w.u32(m.activate_final);
    w.u32(static_cast<std::uint32_t>(m.layers.size()));
    for (int width : m.layers) w.u32(static_cast<std::uint32_t>(width));
  }
  const std::uint32_t version = format_version(a, trained_objects);
  if (version >= kVersionCanonical) w.u32(static_cast<std::uint32_t>(a.box_frames));
  if (version >= kVersionPusher) w.u32(a.pusher_inputs);
  if (version >= kVersionObjectCounts) {
    // A version 6 or 7 model always names its counts; one that comes without them (a test's, a random
    // one) is recorded as trained on every count.
    const ObjectCounts c = trained_objects.known() ? trained_objects : ObjectCounts{1, kMaxTrainedObjects};
    w.u32(static_cast<std::uint32_t>(c.min));
    w.u32(static_cast<std::uint32_t>(c.max));
  }
  if (version >= kVersionShapeMaterial) {
    w.u32(a.shape_inputs);
    w.u32(a.material_inputs);
  }
  if (version >= kVersionEdgeRule) w.u32(static_cast<std::uint32_t>(a.edge_radius_mm));
  return std::move(w.bytes());
}

Descriptor decode_descriptor(std::span<const std::byte> block, std::uint32_t version) {
  ByteReader r(block, "weights: architecture descriptor");
  Descriptor d;
  Architecture& a = d.arch;
  a.node_in = as_int(r.u32(), "node_in");
  a.edge_in = as_int(r.u32(), "edge_in");
  a.node_out = as_int(r.u32(), "node_out");
  a.edge_out = as_int(r.u32(), "edge_out");
  a.node_latent = as_int(r.u32(), "node_latent");
  a.edge_latent = as_int(r.u32(), "edge_latent");
  a.global_latent = as_int(r.u32(), "global_latent");
  a.steps = as_int(r.u32(), "steps");
  const std::uint32_t aggregation = r.u32();
  // Mean aggregation came with version 4, graph_mean with 7: an older file that names one is
  // corrupt, not such a model.
  if (aggregation > 2 || (aggregation == 1 && version < kVersionMean) ||
      (aggregation == 2 && version < kVersionEdgeRule)) {
    throw Error("weights: descriptor aggregation " + std::to_string(aggregation) +
                " is not defined in format version " + std::to_string(version) +
                " (0 = sum; 1 = mean from version 4; 2 = graph_mean from version 7)");
  }
  a.aggregation = static_cast<Aggregation>(aggregation);
  a.activation = static_cast<Activation>(r.u32());
  a.batch_norm = as_bool(r.u32(), "batch_norm");
  a.batch_norm_folded = as_bool(r.u32(), "batch_norm_folded");
  a.residual = as_bool(r.u32(), "residual");
  a.output = static_cast<OutputMode>(r.u32());
  const std::uint32_t mlps = r.u32();
  if (mlps != kMlpCount) {
    throw Error("weights: descriptor lists " + std::to_string(mlps) + " MLPs, expected " + std::to_string(kMlpCount));
  }
  for (MlpSpec& m : a.mlps) {
    m.input = as_int(r.u32(), "mlp input");
    m.activate_final = as_bool(r.u32(), "activate_final");
    const std::uint32_t layers = r.u32();
    if (layers == 0 || layers > kMaxLayers) {
      throw Error("weights: descriptor MLP layer count " + std::to_string(layers) + " outside [1, 16]");
    }
    m.layers.resize(layers);
    for (int& width : m.layers) width = as_int(r.u32(), "layer width");
  }
  if (version >= kVersionCanonical) {
    const std::uint32_t frames = r.u32();
    if (frames > 1) throw Error("weights: descriptor box_frames must be 0 or 1, got " + std::to_string(frames));
    a.box_frames = static_cast<BoxFrames>(frames);
  }
  if (version >= kVersionPusher) a.pusher_inputs = as_bool(r.u32(), "pusher_inputs");
  if (version >= kVersionObjectCounts) {
    // Read as u32 and bounded before the int conversion; version 5 always names a known range.
    const std::uint32_t lo = r.u32(), hi = r.u32();
    if (lo < 1 || lo > hi || hi > static_cast<std::uint32_t>(kMaxTrainedObjects)) {
      throw Error("weights: descriptor trained object counts " + std::to_string(lo) + "-" + std::to_string(hi) +
                  " must satisfy 1 <= min <= max <= " + std::to_string(kMaxTrainedObjects));
    }
    d.trained_objects = {static_cast<int>(lo), static_cast<int>(hi)};
  }
  if (version >= kVersionShapeMaterial) {
    a.shape_inputs = as_bool(r.u32(), "shape_inputs");
    a.material_inputs = as_bool(r.u32(), "material_inputs");
  }
  if (version >= kVersionEdgeRule) {
    const std::uint32_t radius = r.u32();
    if (radius > static_cast<std::uint32_t>(kMaxEdgeRadiusMm) || (radius == 0 && aggregation != 2)) {
      throw Error("weights: descriptor edge_radius_mm " + std::to_string(radius) + " must be in [1, " +
                  std::to_string(kMaxEdgeRadiusMm) +
                  "] (format version 7 names an edge rule; 0, complete graphs, only with graph_mean aggregation)");
    }
    a.edge_radius_mm = static_cast<int>(radius);
  }
  if (r.remaining() != 0) throw Error("weights: descriptor has " + std::to_string(r.remaining()) + " trailing bytes");
  try {
    a.validate();
  } catch (const Error& e) {
    throw Error(std::string("weights: ") + e.what());
  }
  return d;
}

}  // namespace pushgn::pgnw

namespace pushgn {

ArchitectureBlock encode_architecture(const Architecture& arch) {
  arch.validate();
  return {pgnw::format_version(arch), pgnw::encode_descriptor(arch)};
}

Architecture decode_architecture(std::span<const std::byte> block, std::uint32_t format_version) {
  if (format_version < 1 || format_version > pgnw::kVersionLatest) {
    throw Error("weights: no descriptor encoding for format version " + std::to_string(format_version));
  }
  return pgnw::decode_descriptor(block, format_version).arch;
}

}  // namespace pushgn
