// The .pgnc checkpoint (docs/checkpoint-format.md): a round trip keeps every value, and every kind
// of damage — truncation, flipped bytes, values the format forbids behind a valid CRC — is an error
// naming the problem, never a crash.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "pushgn/checksum.hpp"
#include "trainer/native/checkpoint.hpp"
#include "trainer/native/network.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train::native {
namespace {

constexpr float kMarker = 12345.678f;  // parameters[0], to find the arrays in the bytes

FeatureNorm norm_of(int n, float base) {
  FeatureNorm f;
  for (int i = 0; i < n; ++i) {
    f.mean.push_back(base + 0.1f * i);
    f.std.push_back(1.0f + 0.5f * i);
  }
  return f;
}

Checkpoint sample() {
  Checkpoint c;
  c.arch = test::small_architecture(8, 2);
  c.arch.box_frames = BoxFrames::canonical;
  c.settings_json = R"({"backend":"native-fp32","lr":0.001})";
  c.progress.epoch = 3;
  c.progress.step_in_epoch = 5;
  c.progress.step = 77;
  c.progress.train_seconds = 12.5;
  c.progress.best = {0.25, 0.5, 1.5};
  c.progress.best_step = 70;
  c.progress.data_checksum = 0xdeadbeef;
  c.progress.validation_checksum = 0x01234567;
  c.progress.trained_objects = {2, 9};
  c.seed = 42;
  c.norm = {norm_of(15, 0.f), norm_of(3, 1.f), norm_of(15, 2.f), norm_of(3, 3.f)};
  const ParameterLayout layout = parameter_layout(c.arch);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  for (std::size_t i = 0; i < layout.parameters; ++i) {
    c.parameters.push_back(u(rng));
    c.adam_first.push_back(u(rng));
    c.adam_second.push_back(std::abs(u(rng)));
  }
  c.parameters[0] = kMarker;
  for (std::size_t i = 0; i < layout.running_statistics; ++i) c.running_statistics.push_back(std::abs(u(rng)));
  return c;
}

// Recomputes the CRC after a deliberate change, so the reader's other checks are reached.
void reseal(std::vector<std::byte>& b) {
  for (int i = 0; i < 4; ++i) b[16 + i] = std::byte{0};
  const std::uint32_t crc = crc32(b);
  for (int i = 0; i < 4; ++i) b[16 + i] = static_cast<std::byte>(crc >> (8 * i));
}

std::size_t find_float(const std::vector<std::byte>& b, float v) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
  for (std::size_t i = 0; i + 4 <= b.size(); i += 4) {
    std::uint32_t x;
    std::memcpy(&x, b.data() + i, 4);
    if (x == bits) return i;
  }
  return b.size();
}

void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>(v >> (8 * i));
}

// The error message of parsing `b`, or "" if it parsed.
std::string parse_error(const std::vector<std::byte>& b) {
  try {
    parse_checkpoint(b, "t.pgnc");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(NativeCheckpoint, RoundTripKeepsEveryValue) {
  const Checkpoint c = sample();
  const std::vector<std::byte> bytes = serialize_checkpoint(c);
  EXPECT_EQ(bytes.size() % 64, 0u);
  const Checkpoint r = parse_checkpoint(bytes);
  EXPECT_EQ(encode_architecture(r.arch).bytes, encode_architecture(c.arch).bytes);
  EXPECT_EQ(r.arch.box_frames, BoxFrames::canonical);
  EXPECT_EQ(r.settings_json, c.settings_json);
  EXPECT_EQ(r.progress.epoch, 3);
  EXPECT_EQ(r.progress.step_in_epoch, 5);
  EXPECT_EQ(r.progress.step, 77);
  EXPECT_EQ(r.progress.train_seconds, 12.5);
  EXPECT_EQ(r.progress.best.loss, 0.25);
  EXPECT_EQ(r.progress.best.position_cm, 0.5);
  EXPECT_EQ(r.progress.best.orientation_deg, 1.5);
  EXPECT_EQ(r.progress.best_step, 70);
  EXPECT_EQ(r.progress.data_checksum, 0xdeadbeefu);
  EXPECT_EQ(r.progress.validation_checksum, 0x01234567u);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.progress.trained_objects, (ObjectCounts{2, 9}));
  EXPECT_EQ(r.norm.edge_out.mean, c.norm.edge_out.mean);
  EXPECT_EQ(r.norm.node_in.std, c.norm.node_in.std);
  EXPECT_EQ(r.parameters, c.parameters);
  EXPECT_EQ(r.running_statistics, c.running_statistics);
  EXPECT_EQ(r.adam_first, c.adam_first);
  EXPECT_EQ(r.adam_second, c.adam_second);
  EXPECT_EQ(serialize_checkpoint(r), bytes);
}

TEST(NativeCheckpoint, NoBestValidationYetIsInfinity) {
  Checkpoint c = sample();
  c.progress.best = {};
  c.progress.best_step = -1;
  const Checkpoint r = parse_checkpoint(serialize_checkpoint(c));
  EXPECT_EQ(r.progress.best.loss, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.progress.best_step, -1);
}

TEST(NativeCheckpoint, FileIsReplacedAtomically) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pgnc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "checkpoint.pgnc").string();
  Checkpoint c = sample();
  write_checkpoint(path, c);
  c.progress.step = 78;
  write_checkpoint(path, c);
  EXPECT_EQ(read_checkpoint(path).progress.step, 78);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_THROW(read_checkpoint((dir / "missing.pgnc").string()), Error);
  std::filesystem::remove_all(dir);
}

TEST(NativeCheckpoint, EveryTruncationIsAnError) {
  const std::vector<std::byte> bytes = serialize_checkpoint(sample());
  for (std::size_t cut = 0; cut < bytes.size(); cut += cut < 256 ? 1 : 61) {
    const std::vector<std::byte> part(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_NE(parse_error(part), "") << "cut at " << cut;
  }
  std::vector<std::byte> longer = bytes;
  longer.resize(bytes.size() + 64);
  EXPECT_NE(parse_error(longer).find("header says"), std::string::npos) << parse_error(longer);
}

TEST(NativeCheckpoint, FlippedBytesFailTheCrc) {
  const std::vector<std::byte> bytes = serialize_checkpoint(sample());
  for (std::size_t at = 0; at < bytes.size(); at += 97) {
    if (at >= 8 && at < 20) continue;  // size and CRC fields have their own messages
    std::vector<std::byte> b = bytes;
    b[at] ^= std::byte{0x10};
    EXPECT_NE(parse_error(b), "") << "byte " << at;
  }
  std::vector<std::byte> b = bytes;
  b[bytes.size() - 100] ^= std::byte{1};
  EXPECT_NE(parse_error(b).find("CRC"), std::string::npos) << parse_error(b);
}

TEST(NativeCheckpoint, ForbiddenValuesBehindAValidCrcAreNamed) {
  const std::vector<std::byte> bytes = serialize_checkpoint(sample());
  const std::size_t params = find_float(bytes, kMarker);
  ASSERT_LT(params, bytes.size());
  auto expect = [&](auto change, const char* message) {
    std::vector<std::byte> b = bytes;
    change(b);
    reseal(b);
    const std::string e = parse_error(b);
    EXPECT_NE(e.find(message), std::string::npos) << "expected '" << message << "', got '" << e << "'";
  };
  expect([&](auto& b) { put_u32(b, params, std::bit_cast<std::uint32_t>(std::nanf(""))); },
         "parameters[0] is not finite");
  expect([&](auto& b) { put_u32(b, params, std::bit_cast<std::uint32_t>(INFINITY)); }, "not finite");
  expect([&](auto& b) { b[0] = std::byte{'X'}; }, "bad magic");
  expect([&](auto& b) { put_u32(b, 4, 2); }, "format version 2");
  expect([&](auto& b) { put_u32(b, 20, 32); }, "header size");
  expect([&](auto& b) { put_u32(b, 32, 5); }, "parameters and");
  expect([&](auto& b) { put_u32(b, 48, 2); }, "scalar type");
  expect([&](auto& b) { put_u32(b, 52, 64); }, "progress block");
  expect([&](auto& b) { put_u32(b, 56, 9); }, "format version 9");
  expect([&](auto& b) { put_u32(b, 24, 1u << 21); }, "over 1 MiB");
  expect([&](auto& b) { put_u32(b, 64, 999); }, "node feature width");  // the descriptor's node_in
}

TEST(NativeCheckpoint, InconsistentProgressAndStatisticsAreNamed) {
  Checkpoint c = sample();
  c.progress.step_in_epoch = c.progress.step + 1;
  EXPECT_NE(parse_error(serialize_checkpoint(c)).find("inconsistent progress"), std::string::npos);
  c = sample();
  c.progress.best_step = c.progress.step + 5;
  EXPECT_NE(parse_error(serialize_checkpoint(c)).find("inconsistent progress"), std::string::npos);
  c = sample();
  c.norm.edge_in.std[1] = 0;
  EXPECT_NE(parse_error(serialize_checkpoint(c)).find("edge_in std holds a non-positive"), std::string::npos);
  c = sample();
  c.adam_second[3] = -1;
  EXPECT_NE(parse_error(serialize_checkpoint(c)).find("negative Adam second moment"), std::string::npos);
  c = sample();
  c.settings_json = "[1, 2";
  EXPECT_NE(parse_error(serialize_checkpoint(c)).find("settings are not a JSON object"), std::string::npos);
  c = sample();
  c.progress.train_seconds = std::nan("");
  EXPECT_NE(parse_error(serialize_checkpoint(c)).find("non-finite"), std::string::npos);
  // Trained object counts: 0-0 (a checkpoint from before they were kept) is unknown; others must be a range.
  c = sample();
  c.progress.trained_objects = {};
  EXPECT_EQ(parse_checkpoint(serialize_checkpoint(c)).progress.trained_objects, ObjectCounts{});
  for (const ObjectCounts bad : {ObjectCounts{5, 3}, ObjectCounts{0, 3}, ObjectCounts{1, kMaxTrainedObjects + 1}}) {
    c.progress.trained_objects = bad;
    EXPECT_NE(parse_error(serialize_checkpoint(c)).find("trained object counts"), std::string::npos)
        << bad.min << "-" << bad.max;
  }
}

TEST(NativeCheckpoint, WriterRejectsArraysOfTheWrongSize) {
  Checkpoint c = sample();
  c.parameters.pop_back();
  EXPECT_THROW(serialize_checkpoint(c), Error);
  c = sample();
  c.running_statistics.push_back(0);
  EXPECT_THROW(serialize_checkpoint(c), Error);
  c = sample();
  c.norm.node_out.std.pop_back();
  EXPECT_THROW(serialize_checkpoint(c), Error);
}

}  // namespace
}  // namespace pushgn::train::native
