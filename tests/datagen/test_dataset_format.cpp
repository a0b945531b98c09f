// The .pgnd format: exact round trip, streaming, resume, and rejection of damaged files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "dataset_test_support.hpp"
#include "pushgn/checksum.hpp"

namespace pushgn::test {
namespace {

using data::OpenMode;
using data::Reader;
using data::Sample;
using data::Writer;

TEST(DatasetFormat, RoundTripIsExact) {
  const std::string path = temp_path("rt.pgnd");
  const auto written = write_synthetic(path, 7, 13);
  Reader r(path);
  EXPECT_EQ(r.pushes(), written.size());
  EXPECT_EQ(r.scenes(), 7u);
  EXPECT_TRUE(r.finished());
  EXPECT_EQ(r.metadata_json(), R"({"generator":"test"})");
  for (int pass = 0; pass < 2; ++pass) {
    Sample s;
    std::size_t i = 0;
    while (r.next(s)) {
      ASSERT_LT(i, written.size());
      expect_same(s, written[i++]);
    }
    EXPECT_EQ(i, written.size());
    EXPECT_FALSE(r.next(s));
    r.rewind();
  }
}

TEST(DatasetFormat, Version1RoundTripsAndHoldsNoVersion2Fields) {
  const std::string path = temp_path("v1.pgnd");
  const auto written = write_synthetic(path, 4, 5, 3, 1);
  Reader r(path);
  EXPECT_EQ(r.format_version(), 1u);
  Sample s;
  std::size_t i = 0;
  while (r.next(s)) {
    expect_same(s, written[i++]);
    EXPECT_TRUE(s.physics.empty());
    EXPECT_FALSE(s.record.pusher);
  }
  EXPECT_EQ(i, written.size());
  // A version 1 record is 80 + 216 n bytes: the file is exactly that long.
  std::size_t expected = 64 + std::string(R"({"generator":"test"})").size();
  for (const Sample& w : written) expected += 8 + 80 + 216 * w.record.before.objects.size();
  EXPECT_EQ(file_bytes(path).size(), expected);
  // What version 1 cannot hold: a cylinder is an error naming the version; material is not stored.
  std::mt19937_64 rng(5);
  Sample cyl = synthetic_sample(1, 0, 2, rng);
  add_version2_fields(cyl, rng);
  Writer w(temp_path("v1-cyl.pgnd"), "{}", 1);
  try {
    w.write(cyl);
    ADD_FAILURE() << "a cylinder written to a version 1 file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("format version 2"), std::string::npos) << e.what();
  }
}

TEST(DatasetFormat, Version2HoldsShapesMaterialVelocitiesAndPusher) {
  const std::string path = temp_path("v2.pgnd");
  const auto written = write_synthetic(path, 5, 4, 9, 2);
  Reader r(path);
  EXPECT_EQ(r.format_version(), 2u);
  Sample s;
  std::size_t i = 0, cylinders = 0;
  while (r.next(s)) {
    expect_same(s, written[i++]);
    for (const Object& o : s.record.before.objects) cylinders += o.shape == ShapeKind::cylinder;
  }
  EXPECT_EQ(i, written.size());
  EXPECT_GT(cylinders, 0u);
  std::size_t expected = 64 + std::string(R"({"generator":"test"})").size();
  for (const Sample& w : written) expected += 8 + 96 + 296 * w.record.before.objects.size();
  EXPECT_EQ(file_bytes(path).size(), expected);
}

TEST(DatasetFormat, Version2ChecksNameTheProblem) {
  std::mt19937_64 rng(11);
  Sample base = synthetic_sample(1, 0, 3, rng);
  add_version2_fields(base, rng);
  base.physics[0].material_known = true;
  base.physics[0].mass = base.physics[0].density * volume(base.record.before.objects[0]);
  auto expect_rejected = [&](Sample s, const std::string& needle) {
    Writer w(temp_path("v2-bad.pgnd"), "{}");
    try {
      w.write(s);
      ADD_FAILURE() << "accepted a sample that should fail with '" << needle << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Sample heavy = base;
  heavy.physics[0].mass *= 1.01;
  expect_rejected(heavy, "density x volume");
  Sample oval = base;
  oval.record.before.objects[1].size[1] *= 1.1;
  oval.record.after.objects[1].size = oval.record.before.objects[1].size;
  expect_rejected(oval, "diameter");
  Sample blind = base;
  blind.physics[0].velocity_known = false;
  blind.physics[0].unsettled = true;
  blind.info.unsettled = true;
  expect_rejected(blind, "unsettled without its velocity");
  Sample flag = base;
  flag.info.unsettled = !flag.info.unsettled;
  expect_rejected(flag, "unsettled flag");
  Sample nan = base;
  nan.physics[0].friction = std::nan("");
  expect_rejected(nan, "finite");
  Sample pusher = base;
  pusher.record.pusher = Pusher{-0.1, 0.03};
  expect_rejected(pusher, "pusher width");
  Sample shape = base;
  shape.record.after.objects[0].shape = ShapeKind::cylinder;
  shape.record.after.objects[0].size[1] = shape.record.after.objects[0].size[0];
  shape.record.before.objects[0].size = shape.record.after.objects[0].size;
  expect_rejected(shape, "shape differs");
}

TEST(DatasetFormat, EmptyDatasetIsValid) {
  const std::string path = temp_path("empty.pgnd");
  Writer w(path, "{}");
  w.close();
  EXPECT_TRUE(read_all(path).empty());
}

TEST(DatasetFormat, SplitIsAFixedSeventyTwentyTen) {
  // Test vector from docs/dataset-format.md: the split of scenes 0..11.
  const char* expected = "ttttvttvtttt";
  for (int i = 0; i < 12; ++i) EXPECT_EQ(data::split_name(data::split_of_scene(i))[0], expected[i]) << "scene " << i;
  int counts[3] = {};
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[static_cast<int>(data::split_of_scene(i))];
  EXPECT_NEAR(counts[0], 0.7 * n, 0.01 * n);
  EXPECT_NEAR(counts[1], 0.2 * n, 0.01 * n);
  EXPECT_NEAR(counts[2], 0.1 * n, 0.01 * n);
  EXPECT_EQ(data::parse_split("validation"), data::Split::validation);
  EXPECT_THROW(data::parse_split("dev"), Error);
}

TEST(DatasetFormat, EveryTruncationIsRejected) {
  const std::string path = temp_path("full.pgnd"), cut = temp_path("cut.pgnd");
  write_synthetic(path, 1, 2);  // one object per push: a small file, so every length is tried
  const auto bytes = file_bytes(path);
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    write_bytes(cut, std::vector<char>(bytes.begin(), bytes.begin() + len));
    EXPECT_THROW(read_all(cut), Error) << "truncated to " << len << " bytes";
  }
  try {
    write_bytes(cut, std::vector<char>(bytes.begin(), bytes.end() - 10));
    read_all(cut);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(DatasetFormat, EverySingleBitFlipIsRejected) {
  const std::string path = temp_path("full.pgnd"), bad = temp_path("bad.pgnd");
  write_synthetic(path, 2, 2);
  const auto bytes = file_bytes(path);
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    auto copy = bytes;
    copy[at] ^= static_cast<char>(1 << (at % 8));
    write_bytes(bad, copy);
    EXPECT_THROW(read_all(bad), Error) << "bit flip at byte " << at;
  }
}

TEST(DatasetFormat, WrongVersionMagicAndTrailingBytesAreNamed) {
  const std::string path = temp_path("full.pgnd"), bad = temp_path("bad.pgnd");
  write_synthetic(path, 1, 2);
  const auto bytes = file_bytes(path);
  auto expect_message = [&](const std::vector<char>& content, const std::string& needle) {
    write_bytes(bad, content);
    try {
      read_all(bad);
      ADD_FAILURE() << "accepted a file that should fail with '" << needle << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto v3 = bytes;
  v3[8] = 3;  // version 3 with a consistent header checksum: only the version is wrong
  const std::uint32_t crc = crc32(std::as_bytes(std::span(v3.data(), 60)));
  std::memcpy(v3.data() + 60, &crc, 4);
  expect_message(v3, "version 3");
  auto magic = bytes;
  magic[0] = 'X';
  expect_message(magic, "not a pushgn dataset");
  auto longer = bytes;
  longer.push_back(0);
  expect_message(longer, "unexpected bytes");
  expect_message({'{', '}'}, "not a pushgn dataset");
}

TEST(DatasetFormat, UnfinishedFilesAreRejectedUnlessAllowed) {
  const std::string path = temp_path("open.pgnd");
  std::mt19937_64 rng(5);
  std::vector<Sample> written;
  {
    Writer w(path, "{}");
    for (int i = 0; i < 4; ++i) {
      written.push_back(synthetic_sample(0, i, 3, rng));
      w.write(written.back());
    }
  }  // destroyed without close(), as after a crash
  try {
    Reader r(path);
    ADD_FAILURE() << "accepted an unfinished file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unfinished"), std::string::npos) << e.what();
  }
  auto got = read_all(path, OpenMode::allow_unfinished);
  ASSERT_EQ(got.size(), 4u);
  for (int i = 0; i < 4; ++i) expect_same(got[i], written[i]);

  // A torn last record ends the readable prefix instead of failing.
  const auto bytes = file_bytes(path);
  ASSERT_GT(bytes.size(), 7u);
  write_bytes(path, std::vector<char>(bytes.begin(), bytes.end() - 7));
  got = read_all(path, OpenMode::allow_unfinished);
  EXPECT_EQ(got.size(), 3u);
}

TEST(DatasetFormat, ResumedWriterGivesTheBytesOfAnUninterruptedOne) {
  const std::string whole = temp_path("whole.pgnd"), resumed = temp_path("resumed.pgnd");
  std::mt19937_64 rng(9);
  std::vector<Sample> samples;
  for (int i = 0; i < 6; ++i) samples.push_back(synthetic_sample(i / 2, i % 2, 1 + i % 4, rng));
  {
    Writer w(whole, R"({"a":1})");
    for (const auto& s : samples) w.write(s);
    w.close();
  }
  std::uint64_t keep = 0;
  {
    Writer w(resumed, R"({"a":1})");
    for (int i = 0; i < 5; ++i) w.write(samples[i]);
    w.close();  // a finished partial file, as Ctrl-C leaves it
    Reader r(resumed);
    Sample s;
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(r.next(s));
    keep = r.offset();
  }
  {
    Writer w(resumed, keep);  // drops the 5th sample, appends 5th and 6th again
    w.write(samples[4]);
    w.write(samples[5]);
    w.close();
  }
  EXPECT_EQ(file_bytes(whole), file_bytes(resumed));
  EXPECT_THROW(Writer(resumed, keep + 1), Error);
}

TEST(DatasetFormat, WriterRejectsInvalidSamples) {
  const std::string path = temp_path("w.pgnd");
  EXPECT_THROW(Writer(path, "[1,2]"), Error);
  EXPECT_THROW(Writer(path, "not json"), Error);
  std::mt19937_64 rng(3);
  Writer w(path, "{}");
  const Sample good = synthetic_sample(1, 0, 2, rng);
  auto expect_rejected = [&](auto&& spoil, const std::string& needle) {
    Sample s = good;
    spoil(s);
    try {
      w.write(s);
      ADD_FAILURE() << "accepted a sample that should fail with '" << needle << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_rejected([](Sample& s) { s.record.after.objects[1].position[0] = NAN; }, "object 1 after position");
  expect_rejected([](Sample& s) { s.record.before.objects[0].rotation[0] = 2; }, "not orthonormal");
  expect_rejected([](Sample& s) { s.record.after.objects.pop_back(); }, "after");
  expect_rejected([](Sample& s) { s.info.target = 2; }, "target 2");
  expect_rejected([](Sample& s) { s.record.scene_id = 7; }, "scene_id");
  expect_rejected([](Sample& s) { s.record.after.objects[0].size[0] += 0.01; }, "size differs");
  expect_rejected([](Sample& s) { s.record.push.direction = {0, 0, 1}; }, "horizontal");
  w.write(good);
  w.close();
  EXPECT_EQ(read_all(path).size(), 1u);
  EXPECT_THROW(w.write(good), Error);
}

}  // namespace
}  // namespace pushgn::test
