// int8 calibration (pushgn::calibrate_int8) and its weight format (version 4): clips against an
// independent percentile, the round trip, and the loader's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "pushgn/checksum.hpp"
#include "pushgn/model.hpp"
#include "unit/test_support.hpp"
#include "weights/pgnw_layout.hpp"

namespace pushgn {
namespace {

// `graphs` random scenes of 1-8 objects, a random push each.
GraphBatch sample_batch(int graphs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> objects(1, 8);
  GraphBatch b;
  for (int g = 0; g < graphs; ++g) {
    const Scene s = test::random_scene(objects(rng), rng);
    append_push_graph(b, s, test::random_push(s, rng));
  }
  return b;
}

ModelParams calibrated_small(double percentile = 99.9) {
  const ModelParams p = ModelParams::random(test::small_architecture(8, 3), 5);
  const GraphBatch b = sample_batch(20, 1);
  return calibrate_int8(p, std::span(&b, 1), percentile);
}

void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = std::byte(v >> (8 * i));
}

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

// The percentile the way the calibration defines it, by sorting: the smallest value v with at
// least p % of the values <= v.
float sorted_percentile(std::vector<float> values, double percentile) {
  std::sort(values.begin(), values.end());
  const double want = percentile / 100.0 * static_cast<double>(values.size());
  std::size_t k = static_cast<std::size_t>(std::ceil(want));
  k = std::clamp<std::size_t>(k, 1, values.size());
  return values[k - 1];
}

// A model whose node encoder's hidden layer outputs are ReLU(node feature 3) in every unit: its
// clip must be the percentile of those features, computed here without the network.
TEST(Int8Calibration, ClipIsThePercentileOfTheLayersOutputs) {
  ModelParams p = ModelParams::shaped(test::small_architecture(8, 2));
  LayerParams& first = p.mlps[kEncoderNode][0];
  for (int j = 0; j < first.out; ++j) first.weight[static_cast<std::size_t>(j * first.in + 3)] = 1.0f;
  const GraphBatch a = sample_batch(40, 2), b = sample_batch(30, 3);
  const GraphBatch batches[] = {a, b};
  std::vector<float> outputs;
  for (const GraphBatch& g : batches) {
    for (int i = 0; i < g.total_nodes(); ++i) {
      const float x = std::max(g.nodes[static_cast<std::size_t>(i * kNodeFeatures + 3)], 0.0f);
      outputs.insert(outputs.end(), static_cast<std::size_t>(first.out), x);
    }
  }
  const float top = *std::max_element(outputs.begin(), outputs.end());
  ASSERT_GT(top, 0.0f);
  for (double percentile : {50.0, 90.0, 99.0, 100.0}) {
    const ModelParams c = calibrate_int8(p, batches, percentile);
    ASSERT_EQ(c.mlps[kEncoderNode][0].out_clip.size(), 1u);
    const float clip = c.mlps[kEncoderNode][0].out_clip[0];
    const float want = sorted_percentile(outputs, percentile);
    if (percentile == 100.0) {
      EXPECT_EQ(clip, top);
    } else {  // the upper edge of the histogram bin that holds the percentile
      EXPECT_GE(clip, want) << percentile;
      EXPECT_LE(clip, want + top / 16384.0f * 1.001f) << percentile;
    }
    EXPECT_TRUE(c.int8_calibrated());
    for (int m = 0; m < kMlpCount; ++m) {  // every hidden layer, per set; last layers none
      for (std::size_t l = 0; l < c.mlps[m].size(); ++l) {
        const bool hidden = l + 1 < c.mlps[m].size();
        EXPECT_EQ(c.mlps[m][l].out_clip.size(), hidden ? std::size_t(c.mlps[m][l].sets) : 0u);
        for (float x : c.mlps[m][l].out_clip) EXPECT_GT(x, 0.0f);  // zero layers get a positive clip
      }
    }
  }
}

// Constant latents: every node's v is (1, 2, ..., 8) and every edge's e is 0.5 x that, through all
// steps (zero core weights and shifts leave them unchanged), so each latent block's clip is a
// percentile of known values; the blocks of zeros (the core outputs' sums) get clip 1.
TEST(Int8Calibration, InputClipsArePerLatentBlock) {
  ModelParams p = ModelParams::shaped(test::small_architecture(8, 2));
  for (int j = 0; j < 8; ++j) {
    p.mlps[kEncoderNode].back().shift[static_cast<std::size_t>(j)] = float(j + 1);
    p.mlps[kEncoderEdge].back().shift[static_cast<std::size_t>(j)] = 0.5f * float(j + 1);
  }
  const GraphBatch b = sample_batch(10, 7);
  const float bin = 8.0f / 16384.0f * 1.001f;  // the histogram's resolution at the largest value 8
  for (double percentile : {50.0, 100.0}) {
    const ModelParams c = calibrate_int8(p, std::span(&b, 1), percentile);
    const float v = percentile == 100.0 ? 8.0f : 4.0f;  // 4 of the 8 values are <= 4
    const auto expect_clip = [&](MlpId m, int set, std::size_t block, float want, float tolerance) {
      const std::size_t blocks = c.arch.input_blocks(m).size();
      ASSERT_EQ(c.mlps[m][0].in_clip.size(), std::size_t(c.mlps[m][0].sets) * blocks);
      const float got = c.mlps[m][0].in_clip[std::size_t(set) * blocks + block];
      EXPECT_GE(got, want) << mlp_name(m) << " set " << set << " block " << block;
      EXPECT_LE(got, want + tolerance) << mlp_name(m) << " set " << set << " block " << block;
    };
    for (int set = 0; set < 2; ++set) {
      expect_clip(kCoreEdge, set, 0, v / 2, bin);  // e
      expect_clip(kCoreEdge, set, 1, v, bin);      // v of the sender
      expect_clip(kCoreEdge, set, 2, v, bin);      // v of the receiver
      expect_clip(kCoreEdge, set, 3, 1.0f, 0.0f);  // u = 0
      expect_clip(kCoreNode, set, 0, v, bin);
      expect_clip(kCoreNode, set, 1, 1.0f, 0.0f);  // sum of incoming e' = 0
      expect_clip(kCoreGlobal, set, 1, 1.0f, 0.0f);
    }
    expect_clip(kDecoderNode, 0, 0, v, bin);
    expect_clip(kDecoderEdge, 0, 0, v / 2, bin);
    EXPECT_TRUE(c.mlps[kEncoderNode][0].in_clip.empty());  // raw features: no input clips
    EXPECT_TRUE(c.mlps[kCoreNode][1].in_clip.empty());     // hidden inputs: the output clips before them
  }
}

TEST(Int8Calibration, CoreClipsArePerStep) {
  const ModelParams c = calibrated_small(100.0);
  const std::vector<float>& clips = c.mlps[kCoreEdge][0].out_clip;
  ASSERT_EQ(clips.size(), 3u);
  EXPECT_FALSE(clips[0] == clips[1] && clips[1] == clips[2]);  // random per-step scale and shift
}

TEST(Int8Calibration, BadRequestsAreRejected) {
  const ModelParams p = ModelParams::random(test::small_architecture(8, 3), 5);
  const GraphBatch b = sample_batch(3, 4);
  EXPECT_THROW(calibrate_int8(p, std::span(&b, 1), 0.0), Error);
  EXPECT_THROW(calibrate_int8(p, std::span(&b, 1), 100.5), Error);
  EXPECT_THROW(calibrate_int8(p, std::span(&b, 1), NAN), Error);
  EXPECT_THROW(calibrate_int8(p, std::span<const GraphBatch>(), 99.0), Error);
  const GraphBatch empty;
  EXPECT_THROW(calibrate_int8(p, std::span(&empty, 1), 99.0), Error);
}

TEST(Int8Calibration, Version4RoundTripAndFp32Unchanged) {
  const ModelParams plain = ModelParams::random(test::small_architecture(8, 3), 5);
  const ModelParams c = calibrated_small();
  const std::vector<std::byte> bytes = serialize_weights(c);
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + pgnw::kOffVersion, 4);
  EXPECT_EQ(version, pgnw::kVersionInt8);
  const ModelParams q = parse_weights(bytes);
  for (int m = 0; m < kMlpCount; ++m) {
    for (std::size_t l = 0; l < c.mlps[m].size(); ++l) {
      EXPECT_EQ(q.mlps[m][l].out_clip, c.mlps[m][l].out_clip);
      EXPECT_EQ(q.mlps[m][l].in_clip, c.mlps[m][l].in_clip);
    }
  }
  EXPECT_EQ(serialize_weights(q), bytes);
  // Without clips the file is the version-1 file of the same model, byte for byte.
  ModelParams stripped = q;
  stripped.clear_int8_calibration();
  EXPECT_EQ(serialize_weights(stripped), serialize_weights(plain));

  // fp32 and bf16 ignore the clips: the same bytes.
  const GraphBatch b = sample_batch(12, 9);
  for (Precision precision : {Precision::fp32, Precision::bf16}) {
    GraphPrediction x, y;
    Predictor(Model(plain), PredictorOptions{1, Isa::automatic, precision}).predict_graphs(b, x);
    Predictor(Model(q), PredictorOptions{1, Isa::automatic, precision}).predict_graphs(b, y);
    EXPECT_EQ(x.nodes, y.nodes);
    EXPECT_EQ(x.edges, y.edges);
  }
}

TEST(Int8Calibration, ClipsMustBeOnEveryHiddenLayerAndPositive) {
  ModelParams c = calibrated_small();
  ModelParams partial = c;
  partial.mlps[kCoreNode][0].out_clip.clear();
  EXPECT_THROW(serialize_weights(partial), Error);
  ModelParams last = c;
  last.mlps[kDecoderEdge].back().out_clip = {1.0f};
  EXPECT_THROW(serialize_weights(last), Error);
  ModelParams short_clips = c;
  short_clips.mlps[kCoreEdge][0].out_clip.pop_back();
  EXPECT_THROW(serialize_weights(short_clips), Error);
  ModelParams no_inputs = c;
  no_inputs.mlps[kDecoderNode][0].in_clip.clear();
  EXPECT_THROW(serialize_weights(no_inputs), Error);
  ModelParams encoder_inputs = c;
  encoder_inputs.mlps[kEncoderEdge][0].in_clip = {1.0f};
  EXPECT_THROW(serialize_weights(encoder_inputs), Error);
  for (float bad : {0.0f, -1.0f, NAN, INFINITY, 1e-40f}) {
    ModelParams b = c;
    b.mlps[kEncoderEdge][0].out_clip[0] = bad;
    EXPECT_THROW(serialize_weights(b), Error) << bad;
    b = c;
    b.mlps[kCoreGlobal][0].in_clip[4] = bad;
    EXPECT_THROW(serialize_weights(b), Error) << bad;
  }
}

TEST(Int8Calibration, LoaderChecksTheClipTensors) {
  const std::vector<std::byte> good = serialize_weights(calibrated_small());
  // Relabelled version 3: the clips are tensors that version does not have.
  std::vector<std::byte> b = good;
  put_u32(b, pgnw::kOffVersion, pgnw::kVersionPusher);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("unexpected tensor"), std::string::npos) << error_of(b);
  EXPECT_NE(error_of(b).find("_clip"), std::string::npos) << error_of(b);
  // A version 3 file relabelled 4 lacks them.
  Architecture arch = test::small_architecture(8, 3);
  arch.set_pusher_inputs(true);
  b = serialize_weights(ModelParams::random(arch, 5));
  put_u32(b, pgnw::kOffVersion, pgnw::kVersionInt8);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("missing tensor encoder.node.0.out_clip"), std::string::npos) << error_of(b);
  // A zero clip written by a foreign writer.
  b = good;
  const std::size_t count = std::to_integer<std::size_t>(b[pgnw::kOffTensorCount]) |
                            std::to_integer<std::size_t>(b[pgnw::kOffTensorCount + 1]) << 8;
  bool patched = false;
  for (std::size_t i = 0; i < count && !patched; ++i) {
    const std::size_t entry = pgnw::kHeaderSize + i * pgnw::kTableEntrySize;
    const char* name = reinterpret_cast<const char*>(b.data() + entry);
    if (std::string(name) != "core.edge.0.out_clip") continue;
    std::uint64_t data = 0;
    std::memcpy(&data, b.data() + entry + 104, 8);
    put_u32(b, static_cast<std::size_t>(data) + 4, 0);  // set 1
    patched = true;
  }
  ASSERT_TRUE(patched);
  fix_crc(b);
  EXPECT_NE(error_of(b).find("core.edge.0.out_clip has a clip below"), std::string::npos) << error_of(b);
}

}  // namespace
}  // namespace pushgn
