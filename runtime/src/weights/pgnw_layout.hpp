// Constants and tensor naming of the .pgnw format shared by its writer and reader
// (docs/weight-format.md is the specification).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pushgn/model.hpp"

namespace pushgn::pgnw {

inline constexpr char kMagic[4] = {'P', 'G', 'N', 'W'};
// Version 1: no box_frames field (boxes as given); version 2 adds it; version 3 adds
// pusher_inputs; version 4 (the layout of 3) allows mean aggregation; version 5 adds the trained
// object counts; version 6 adds shape_inputs and material_inputs; version 7 edge_radius_mm
// (docs/weight-format.md).
inline constexpr std::uint32_t kVersionGiven = 1;
inline constexpr std::uint32_t kVersionCanonical = 2;
inline constexpr std::uint32_t kVersionPusher = 3;
inline constexpr std::uint32_t kVersionMean = 4;
inline constexpr std::uint32_t kVersionObjectCounts = 5;
inline constexpr std::uint32_t kVersionShapeMaterial = 6;
inline constexpr std::uint32_t kVersionEdgeRule = 7;
inline constexpr std::uint32_t kVersionLatest = kVersionEdgeRule;
inline constexpr std::size_t kHeaderSize = 64;
inline constexpr std::size_t kTableEntrySize = 128;
inline constexpr std::size_t kNameSize = 64;
inline constexpr std::size_t kAlignment = 64;
inline constexpr std::size_t kMaxTensors = 4096;
inline constexpr std::size_t kMaxDims = 4;
inline constexpr std::uint32_t kDtypeF32 = 0;

// Header field offsets.
inline constexpr std::size_t kOffVersion = 4, kOffFileSize = 8, kOffCrc = 16, kOffHeaderSize = 20, kOffDescOffset = 24,
                             kOffDescSize = 32, kOffMetaOffset = 40, kOffMetaSize = 48, kOffTensorCount = 56;

// A tensor the architecture requires: its name, shape, and where it lives in ModelParams.
struct TensorSlot {
  std::string name;
  std::vector<std::size_t> shape;
  std::vector<float>* data;
};

// Every tensor of `params` in file order, with the shape `params.arch` requires (the vectors
// themselves are not touched).
std::vector<TensorSlot> tensor_slots(ModelParams& params);

// Sizes every layer and normalisation vector of `params` as `params.arch` requires.
void size_for_architecture(ModelParams& params);

inline std::size_t align_up(std::size_t x) { return (x + kAlignment - 1) / kAlignment * kAlignment; }

}  // namespace pushgn::pgnw
