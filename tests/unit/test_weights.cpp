// .pgnw round trip and every class of corruption the loader must reject.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>

#include "pushgn/checksum.hpp"
#include "pushgn/model.hpp"
#include "pushgn/pushgn.h"
#include "unit/test_support.hpp"
#include "weights/pgnw_layout.hpp"

namespace pushgn {
namespace {

std::vector<std::byte> valid_bytes() {
  return serialize_weights(ModelParams::random(test::small_architecture(8, 3), 5));
}

void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = std::byte(v >> (8 * i));
}
std::uint32_t get_u32(const std::vector<std::byte>& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t(b[at + i]) << (8 * i);
  return v;
}
std::uint64_t get_u64(const std::vector<std::byte>& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t(b[at + i]) << (8 * i);
  return v;
}

// Recomputes the checksum so a deliberate edit reaches the checks behind it.
void fix_crc(std::vector<std::byte>& b) {
  put_u32(b, pgnw::kOffCrc, 0);
  put_u32(b, pgnw::kOffCrc, crc32(b));
}

std::string error_of(const std::vector<std::byte>& b) {
  try {
    parse_weights(b, "w.pgnw");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Weights, Crc32MatchesZlib) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(std::as_bytes(std::span(text, 9))), 0xCBF43926u);
}

TEST(Weights, RoundTripIsExact) {
  const ModelParams p = ModelParams::random(Architecture::paper(), 11);
  const std::vector<std::byte> bytes = serialize_weights(p);
  EXPECT_EQ(bytes.size() % 64, 0u);
  const ModelParams q = parse_weights(bytes);
  EXPECT_EQ(q.metadata_json, p.metadata_json);
  EXPECT_EQ(q.arch.steps, 10);
  EXPECT_EQ(q.arch.mlps[kCoreNode].layers, (std::vector<int>{256, 192, 96}));
  for (int m = 0; m < kMlpCount; ++m) {
    ASSERT_EQ(q.mlps[m].size(), p.mlps[m].size());
    for (std::size_t l = 0; l < p.mlps[m].size(); ++l) {
      EXPECT_EQ(q.mlps[m][l].weight, p.mlps[m][l].weight);
      EXPECT_EQ(q.mlps[m][l].scale, p.mlps[m][l].scale);
      EXPECT_EQ(q.mlps[m][l].shift, p.mlps[m][l].shift);
    }
  }
  EXPECT_EQ(q.node_out.std, p.node_out.std);
  // Serialising again gives the same bytes.
  EXPECT_EQ(serialize_weights(q), bytes);
}

TEST(Weights, TensorsAre64ByteAligned) {
  const std::vector<std::byte> b = valid_bytes();
  const std::uint32_t count = get_u32(b, pgnw::kOffTensorCount);
  ASSERT_GT(count, 0u);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t entry = pgnw::kHeaderSize + i * pgnw::kTableEntrySize;
    EXPECT_EQ(get_u64(b, entry + 64 + 8 + 32) % 64, 0u);
  }
}

TEST(Weights, PaperParameterCount) { EXPECT_EQ(Architecture::paper().parameter_count(), 255826); }

TEST(Weights, EveryTruncationIsRejected) {
  const std::vector<std::byte> b = valid_bytes();
  for (std::size_t n = 0; n < b.size(); n += (n < 512 ? 1 : 61)) {
    const std::vector<std::byte> cut(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_NE(error_of(cut), "") << "length " << n;
  }
  EXPECT_NE(error_of({b.begin(), b.end() - 1}).find("truncated"), std::string::npos);
}

TEST(Weights, EveryBitFlipIsRejected) {
  const std::vector<std::byte> good = valid_bytes();
  for (std::size_t at = 0; at < good.size(); at += 7) {
    std::vector<std::byte> b = good;
    b[at] ^= std::byte{0x10};
    EXPECT_NE(error_of(b), "") << "byte " << at;
  }
}

TEST(Weights, BadMagicVersionAndTrailingData) {
  std::vector<std::byte> b = valid_bytes();
  b[0] = std::byte{'X'};
  EXPECT_NE(error_of(b).find("bad magic"), std::string::npos);

  b = valid_bytes();
  put_u32(b, pgnw::kOffVersion, pgnw::kVersionLatest + 1);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("unsupported format version " + std::to_string(pgnw::kVersionLatest + 1)),
            std::string::npos);

  // A version 1 file relabelled version 2 lacks the box_frames field.
  b = valid_bytes();
  put_u32(b, pgnw::kOffVersion, 2);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("descriptor"), std::string::npos) << error_of(b);

  b = valid_bytes();
  b.push_back(std::byte{0});
  EXPECT_NE(error_of(b).find("trailing"), std::string::npos);

  b = valid_bytes();
  b[200] ^= std::byte{1};
  EXPECT_NE(error_of(b).find("checksum"), std::string::npos);
}

TEST(Weights, DimensionallyInconsistentDescriptorIsRejected) {
  std::vector<std::byte> b = valid_bytes();
  const std::uint64_t desc = get_u64(b, pgnw::kOffDescOffset);
  put_u32(b, desc + 4 * 4, 9);  // node_latent 8 -> 9: MLP widths no longer chain
  fix_crc(b);
  EXPECT_NE(error_of(b).find("architecture"), std::string::npos) << error_of(b);

  b = valid_bytes();
  put_u32(b, desc + 7 * 4, 4);  // steps 3 -> 4: per-step tensors have the wrong shape
  fix_crc(b);
  EXPECT_NE(error_of(b).find("shape"), std::string::npos) << error_of(b);
}

TEST(Weights, BoxFramesFieldMustBeZeroOrOne) {
  Architecture arch = test::small_architecture(8, 3);
  arch.box_frames = BoxFrames::canonical;
  std::vector<std::byte> b = serialize_weights(ModelParams::random(arch, 5));
  const std::uint64_t desc = get_u64(b, pgnw::kOffDescOffset), size = get_u64(b, pgnw::kOffDescSize);
  ASSERT_EQ(get_u32(b, desc + size - 4), 1u);  // the last descriptor field
  put_u32(b, desc + size - 4, 2);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("box_frames"), std::string::npos) << error_of(b);
  put_u32(b, desc + size - 4, 0);
  fix_crc(b);
  EXPECT_EQ(parse_weights(b).arch.box_frames, BoxFrames::given);
}

TEST(Weights, PusherInputsAreVersion3AndTheirFieldIsChecked) {
  Architecture arch = test::small_architecture(8, 3);
  EXPECT_EQ(get_u32(serialize_weights(ModelParams::random(arch, 5)), pgnw::kOffVersion), 1u);  // unchanged
  arch.set_pusher_inputs(true);
  EXPECT_EQ(arch.node_in, kNodeFeatures + kPusherFeatures);
  const ModelParams p = ModelParams::random(arch, 5);
  EXPECT_EQ(p.node_in.mean.size(), std::size_t(kNodeFeatures + kPusherFeatures));
  std::vector<std::byte> b = serialize_weights(p);
  EXPECT_EQ(get_u32(b, pgnw::kOffVersion), pgnw::kVersionPusher);
  const ModelParams q = parse_weights(b);
  EXPECT_TRUE(q.arch.pusher_inputs);
  EXPECT_EQ(q.arch.node_in, 17);
  EXPECT_EQ(q.arch.box_frames, BoxFrames::given);
  EXPECT_EQ(serialize_weights(q), b);

  const std::uint64_t desc = get_u64(b, pgnw::kOffDescOffset), size = get_u64(b, pgnw::kOffDescSize);
  ASSERT_EQ(get_u32(b, desc + size - 4), 1u);  // pusher_inputs, the last field
  put_u32(b, desc + size - 4, 2);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("pusher_inputs"), std::string::npos) << error_of(b);
  // 0 with node_in 17: the widths no longer match what the flag says.
  put_u32(b, desc + size - 4, 0);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("node feature width"), std::string::npos) << error_of(b);
  // An older reader's view: version 2 has no pusher_inputs field, so the descriptor has a trailing word.
  b = serialize_weights(p);
  put_u32(b, pgnw::kOffVersion, 2);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("descriptor"), std::string::npos) << error_of(b);
}

// Mean aggregation is version 4 (the version 3 layout); the field is checked against the version.
TEST(Weights, MeanAggregationIsVersion4AndItsFieldIsChecked) {
  Architecture arch = test::small_architecture(8, 3);
  arch.aggregation = Aggregation::mean;
  const ModelParams p = ModelParams::random(arch, 5);
  std::vector<std::byte> b = serialize_weights(p);
  EXPECT_EQ(get_u32(b, pgnw::kOffVersion), pgnw::kVersionMean);
  const ModelParams q = parse_weights(b);
  EXPECT_EQ(q.arch.aggregation, Aggregation::mean);
  EXPECT_FALSE(q.arch.pusher_inputs);
  EXPECT_EQ(q.arch.box_frames, BoxFrames::given);
  EXPECT_EQ(serialize_weights(q), b);

  const std::uint64_t desc = get_u64(b, pgnw::kOffDescOffset);
  ASSERT_EQ(get_u32(b, desc + 8 * 4), 1u);  // aggregation, after the eight widths
  put_u32(b, desc + 8 * 4, 2);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("aggregation 2"), std::string::npos) << error_of(b);
  // Relabelled version 3 (same layout): a version 3 file cannot name mean aggregation.
  b = serialize_weights(p);
  put_u32(b, pgnw::kOffVersion, 3);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("aggregation 1 is not defined in format version 3"), std::string::npos) << error_of(b);
  // A sum model keeps its older version, byte for byte.
  arch.aggregation = Aggregation::sum;
  EXPECT_EQ(get_u32(serialize_weights(ModelParams::random(arch, 5)), pgnw::kOffVersion), 1u);
}

// Trained object counts are version 5: the version 4 layout (box_frames and pusher_inputs, even
// for a version 1 architecture) with min and max appended; a model without them keeps its version.
TEST(Weights, TrainedObjectCountsAreVersion5AndTheirFieldsAreChecked) {
  ModelParams p = ModelParams::random(test::small_architecture(8, 3), 5);  // given frames, sum: version 1
  const std::vector<std::byte> before = serialize_weights(p);
  ASSERT_EQ(get_u32(before, pgnw::kOffVersion), pgnw::kVersionGiven);
  p.trained_objects = {2, 7};
  std::vector<std::byte> b = serialize_weights(p);
  EXPECT_EQ(get_u32(b, pgnw::kOffVersion), pgnw::kVersionObjectCounts);
  const std::uint64_t desc = get_u64(b, pgnw::kOffDescOffset), size = get_u64(b, pgnw::kOffDescSize);
  const std::uint64_t old_size = get_u64(before, pgnw::kOffDescSize);
  ASSERT_EQ(size, old_size + 4 * 4);  // box_frames, pusher_inputs, min, max after the version 1 fields
  const std::uint64_t old_desc = get_u64(before, pgnw::kOffDescOffset);
  EXPECT_TRUE(std::equal(before.begin() + old_desc, before.begin() + old_desc + old_size, b.begin() + desc));
  EXPECT_EQ(get_u32(b, desc + size - 16), 0u);  // box_frames given
  EXPECT_EQ(get_u32(b, desc + size - 12), 0u);  // no pusher inputs
  EXPECT_EQ(get_u32(b, desc + size - 8), 2u);
  EXPECT_EQ(get_u32(b, desc + size - 4), 7u);
  const ModelParams q = parse_weights(b);
  EXPECT_EQ(q.trained_objects, (ObjectCounts{2, 7}));
  EXPECT_EQ(serialize_weights(q), b);
  const Model model(q);
  EXPECT_EQ(model.trained_objects(), (ObjectCounts{2, 7}));
  EXPECT_EQ(model.trained_objects_source(), TrainedObjectsSource::descriptor);
  // Without counts, a reader sees the version 1 file it always saw.
  EXPECT_EQ(parse_weights(before).trained_objects, ObjectCounts{});
  EXPECT_EQ(Model(parse_weights(before)).trained_objects_source(), TrainedObjectsSource::unknown);

  for (const auto& [lo, hi, why] : {std::tuple{0u, 7u, "0-7"}, std::tuple{0u, 0u, "0-0"}, std::tuple{8u, 7u, "8-7"},
                                    std::tuple{1u, 65537u, "1-65537"}}) {
    put_u32(b, desc + size - 8, lo);
    put_u32(b, desc + size - 4, hi);
    fix_crc(b);
    EXPECT_NE(error_of(b).find(std::string("trained object counts ") + why), std::string::npos) << error_of(b);
  }
  // An older reader's view: version 4 has no counts, so the descriptor has two trailing words.
  b = serialize_weights(p);
  put_u32(b, pgnw::kOffVersion, pgnw::kVersionMean);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("8 trailing bytes"), std::string::npos) << error_of(b);
  // The writer and Model refuse a range that no file could hold.
  for (const ObjectCounts bad : {ObjectCounts{3, 2}, ObjectCounts{0, 5}, ObjectCounts{5, 0}, ObjectCounts{-1, 3},
                                 ObjectCounts{1, kMaxTrainedObjects + 1}}) {
    p.trained_objects = bad;
    EXPECT_THROW(serialize_weights(p), Error) << bad.min << "-" << bad.max;
    EXPECT_THROW(Model{p}, Error) << bad.min << "-" << bad.max;
  }
}

// Every other architecture field keeps its meaning in version 5: canonical frames, pusher inputs
// and mean aggregation round-trip with counts.
TEST(Weights, Version5KeepsEveryArchitectureField) {
  Architecture arch = test::small_architecture(8, 3);
  arch.box_frames = BoxFrames::canonical;
  arch.set_pusher_inputs(true);
  arch.aggregation = Aggregation::mean;
  ModelParams p = ModelParams::random(arch, 9);
  p.trained_objects = {1, 10};
  const std::vector<std::byte> b = serialize_weights(p);
  EXPECT_EQ(get_u32(b, pgnw::kOffVersion), 5u);
  const ModelParams q = parse_weights(b);
  EXPECT_EQ(q.arch.box_frames, BoxFrames::canonical);
  EXPECT_TRUE(q.arch.pusher_inputs);
  EXPECT_EQ(q.arch.aggregation, Aggregation::mean);
  EXPECT_EQ(q.trained_objects, (ObjectCounts{1, 10}));
  EXPECT_EQ(q.node_in.mean, p.node_in.mean);
  EXPECT_EQ(serialize_weights(q), b);
}

// An edge rule is version 7: version 6's descriptor with edge_radius_mm appended; 0 and values
// over 10 m are rejected; models without one keep their version.
TEST(Weights, EdgeRuleIsVersion7AndItsFieldIsChecked) {
  ModelParams p = ModelParams::random(test::small_architecture(8, 3), 5);
  p.trained_objects = {1, 10};
  const std::vector<std::byte> before = serialize_weights(p);
  ASSERT_EQ(get_u32(before, pgnw::kOffVersion), pgnw::kVersionObjectCounts);
  p.arch.edge_radius_mm = 200;
  std::vector<std::byte> b = serialize_weights(p);
  EXPECT_EQ(get_u32(b, pgnw::kOffVersion), pgnw::kVersionEdgeRule);
  const std::uint64_t desc = get_u64(b, pgnw::kOffDescOffset), size = get_u64(b, pgnw::kOffDescSize);
  ASSERT_EQ(size, get_u64(before, pgnw::kOffDescSize) + 3 * 4);  // shape, material, radius
  EXPECT_EQ(get_u32(b, desc + size - 4), 200u);
  const ModelParams q = parse_weights(b);
  EXPECT_EQ(q.arch.edge_radius_mm, 200);
  EXPECT_EQ(serialize_weights(q), b);
  EXPECT_EQ(parse_weights(before).arch.edge_radius_mm, 0);
  for (std::uint32_t bad : {0u, 10001u, 0xFFFFFFFFu}) {
    put_u32(b, desc + size - 4, bad);
    fix_crc(b);
    EXPECT_NE(error_of(b).find("edge_radius_mm " + std::to_string(bad)), std::string::npos) << error_of(b);
  }
  // A version 6 reader's view: one trailing word.
  b = serialize_weights(p);
  put_u32(b, pgnw::kOffVersion, pgnw::kVersionShapeMaterial);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("4 trailing bytes"), std::string::npos) << error_of(b);
  // graph_mean aggregation is version 7 too, complete graphs allowed (radius 0); an older version
  // naming it is refused.
  p.arch.edge_radius_mm = 0;
  p.arch.aggregation = Aggregation::graph_mean;
  b = serialize_weights(p);
  EXPECT_EQ(get_u32(b, pgnw::kOffVersion), pgnw::kVersionEdgeRule);
  EXPECT_EQ(parse_weights(b).arch.aggregation, Aggregation::graph_mean);
  EXPECT_EQ(parse_weights(b).arch.edge_radius_mm, 0);
  put_u32(b, pgnw::kOffVersion, pgnw::kVersionShapeMaterial);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("aggregation 2 is not defined in format version 6"), std::string::npos) << error_of(b);
  p.arch.aggregation = Aggregation::sum;
  p.arch.edge_radius_mm = -1;
  EXPECT_THROW(serialize_weights(p), Error);
  p.arch.edge_radius_mm = kMaxEdgeRadiusMm + 1;
  EXPECT_THROW(Model{p}, Error);
}

// The shipped weight files predate version 5: each still parses, writes back byte for byte, and
// gets the counts its metadata implies (read off by hand: data[i].metadata.scene.objects and the
// trainer's settings.min_objects / max_objects; docs/weight-format.md).
TEST(Weights, ShippedFilesLoadAsBeforeWithCountsFromTheirMetadata) {
  const std::vector<std::tuple<std::string, ObjectCounts>> shipped = {
      {"pushgn-general-v3", {1, 10}}, {"pushgn-general-v2", {1, 10}},     {"pushgn-paper-v2", {1, 5}},
      {"pushgn-boxes23-v2", {2, 3}},  {"pushgn-boxes23-v2-mean", {2, 3}}, {"pushgn-boxes23-v1", {2, 3}},
      {"pushgn-paper-v1", {}}};
  int found = 0;
  for (const auto& [name, counts] : shipped) {
    const std::string path = "weights/" + name + ".pgnw";
    std::ifstream f(path, std::ios::binary);
    if (!f) continue;
    ++found;
    SCOPED_TRACE(path);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::vector<std::byte> bytes(reinterpret_cast<const std::byte*>(text.data()),
                                       reinterpret_cast<const std::byte*>(text.data()) + text.size());
    EXPECT_LE(get_u32(bytes, pgnw::kOffVersion), pgnw::kVersionMean);
    const ModelParams params = parse_weights(bytes, path);
    EXPECT_EQ(params.trained_objects, ObjectCounts{});
    EXPECT_EQ(serialize_weights(params), bytes);
    const Model model(params);
    EXPECT_EQ(model.trained_objects(), counts);
    EXPECT_EQ(model.trained_objects_source(),
              counts.known() ? TrainedObjectsSource::metadata : TrainedObjectsSource::unknown);
  }
  if (found == 0) GTEST_SKIP() << "no shipped weights";
  EXPECT_EQ(found, static_cast<int>(shipped.size())) << "a shipped file is missing";
}

// The metadata rule on hand-made documents: the data's union of object ranges, narrowed by the
// trainer's filter; a filter above kMaxObjects (the trainer's default, 1-1000) bounds nothing.
TEST(Weights, TrainedObjectsFromMetadata) {
  const auto data = [](const std::string& ranges) {
    return "{\"data\": [" + ranges + "]";  // the caller closes the object
  };
  const auto file = [](int lo, int hi) {
    return "{\"metadata\": {\"scene\": {\"objects\": [" + std::to_string(lo) + ", " + std::to_string(hi) + "]}}}";
  };
  EXPECT_EQ(trained_objects_from_metadata("{}"), ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata("[1, 2]"), ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata("not json"), ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata(data(file(1, 5) + "," + file(3, 9)) + "}"), (ObjectCounts{1, 9}));
  // One file without its range: the data bounds nothing.
  EXPECT_EQ(trained_objects_from_metadata(data(file(1, 5) + ", {\"file\": \"x.pgnd\"}") + "}"), ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata(data(file(4, 2)) + "}"), ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata(data(file(1, 10)) + ", \"settings\": {\"min_objects\": 1, "
                                                              "\"max_objects\": 1000}}"),
            (ObjectCounts{1, 10}));
  EXPECT_EQ(trained_objects_from_metadata(data(file(1, 10)) + ", \"settings\": {\"min_objects\": 2, "
                                                              "\"max_objects\": 3}}"),
            (ObjectCounts{2, 3}));
  EXPECT_EQ(trained_objects_from_metadata("{\"settings\": {\"min_objects\": 2, \"max_objects\": 3}}"),
            (ObjectCounts{2, 3}));
  EXPECT_EQ(trained_objects_from_metadata("{\"settings\": {\"min_objects\": 1, \"max_objects\": 1000}}"),
            ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata("{\"settings\": {\"min_objects\": 1, \"max_objects\": 256}}"),
            (ObjectCounts{1, 256}));
  // A filter that excludes all the data: inconsistent, unknown.
  EXPECT_EQ(trained_objects_from_metadata(data(file(1, 5)) + ", \"settings\": {\"min_objects\": 6, "
                                                             "\"max_objects\": 9}}"),
            ObjectCounts{});
  EXPECT_EQ(trained_objects_from_metadata(data(file(1, 5)) + ", \"settings\": {\"min_objects\": \"2\"}}"),
            (ObjectCounts{1, 5}));
}

TEST(Weights, NonFiniteValuesAndBadStdAreRejected) {
  ModelParams p = ModelParams::random(test::small_architecture(8, 3), 5);
  p.mlps[kCoreNode][0].weight[3] = NAN;
  EXPECT_THROW(serialize_weights(p), Error);

  // The same problem written by a foreign writer is caught by the loader.
  std::vector<std::byte> b = valid_bytes();
  const std::size_t entry = pgnw::kHeaderSize;  // first tensor: encoder.node.0.weight
  const std::uint64_t data = get_u64(b, entry + 64 + 8 + 32);
  put_u32(b, data, 0x7fc00000u);  // quiet NaN
  fix_crc(b);
  EXPECT_NE(error_of(b).find("non-finite"), std::string::npos) << error_of(b);

  p = ModelParams::random(test::small_architecture(8, 3), 5);
  p.node_in.std[2] = 0;
  EXPECT_THROW(serialize_weights(p), Error);
}

TEST(Weights, ImpossibleTableIsRejected) {
  std::vector<std::byte> b = valid_bytes();
  put_u32(b, pgnw::kOffTensorCount, 0x7fffffff);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("tensor count"), std::string::npos);

  b = valid_bytes();
  put_u32(b, pgnw::kHeaderSize + 64 + 8 + 32, 0x40);  // first tensor's offset into the header
  fix_crc(b);
  EXPECT_NE(error_of(b), "");
}

TEST(Weights, MetadataMustBeAJsonObject) {
  ModelParams p = ModelParams::random(test::small_architecture(8, 2), 1);
  p.metadata_json = "[1,2";
  EXPECT_THROW(serialize_weights(p), Error);
}

TEST(Weights, LoadFromFileAndMissingFile) {
  const std::string path = testing::TempDir() + "/roundtrip.pgnw";
  write_weights(path, ModelParams::random(test::small_architecture(8, 2), 3));
  EXPECT_EQ(Model::load(path).architecture().steps, 2);
  try {
    Model::load(testing::TempDir() + "/does-not-exist.pgnw");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// Model::load reads through the shared whole-file reader: a directory is named as one (it was
// once "larger than 1 GiB"), a device is no regular file, and the size limit is checked before
// anything is read (a sparse file).
TEST(Weights, LoadRefusesDirectoriesDevicesAndHugeFiles) {
  const auto error_of = [](const std::string& path) {
    try {
      Model::load(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string dir = testing::TempDir() + "/a_weights_directory.pgnw";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of(dir), dir + ": is a directory, not a regular file (weight file expected)");
  EXPECT_EQ(error_of("/dev/zero"), "/dev/zero: not a regular file (weight file expected)");
  const std::string huge = testing::TempDir() + "/huge.pgnw";
  std::ofstream(huge) << "PGNW";
  std::filesystem::resize_file(huge, (std::uintmax_t{1} << 30) + (std::uintmax_t{1} << 20));
  EXPECT_EQ(error_of(huge), huge + ": weight file of 1025.0 MiB, more than the limit of 1024 MiB");
  std::filesystem::remove(huge);
  // The C API reports the same message.
  pushgn_model* model = nullptr;
  EXPECT_NE(pushgn_model_load(dir.c_str(), &model), PUSHGN_OK);
  EXPECT_EQ(model, nullptr);
  EXPECT_NE(std::string(pushgn_last_error()).find("is a directory"), std::string::npos) << pushgn_last_error();
}

}  // namespace
}  // namespace pushgn
