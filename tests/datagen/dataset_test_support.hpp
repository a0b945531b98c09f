// Helpers for the dataset tests: synthetic samples, temporary files, whole-file bytes.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "dataset/dataset.hpp"
#include "pushgn/shape.hpp"
#include "unit/test_support.hpp"

namespace pushgn::test {

// A fresh path in the test's temporary directory: left-overs of earlier runs are removed.
inline std::string temp_path(const std::string& name) {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  std::string file = std::string(info->test_suite_name()) + "_" + info->name() + "_" + name;
  std::replace(file.begin(), file.end(), '/', '_');  // parameterised test names contain slashes
  const std::string path = testing::TempDir() + "/" + file;
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".partial");
  return path;
}

inline std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A valid sample of n unnamed objects; the "after" scene is the "before" one moved a little.
inline data::Sample synthetic_sample(std::uint64_t scene, std::uint32_t index, int n, std::mt19937_64& rng) {
  data::Sample s;
  s.record.before = random_scene(n, rng);
  for (Object& o : s.record.before.objects) o.name.clear();
  s.record.after = s.record.before;
  std::uniform_real_distribution<double> step(-0.05, 0.05), ang(-1.0, 1.0);
  for (Object& o : s.record.after.objects) {
    o.position[0] += step(rng);
    o.position[1] += step(rng);
    o.rotation = rotation_ypr(ang(rng), 0.0, 0.0);
  }
  s.record.push = random_push(s.record.before, rng);
  s.record.scene_id = static_cast<long long>(scene);
  s.info = {
      scene,          index,         static_cast<std::uint32_t>(rng() % n), static_cast<std::uint32_t>(rng() % 1000),
      index % 2 == 0, index % 3 == 0};
  return s;
}

// What a format version 2 record adds to a synthetic sample: every other object a cylinder, each
// object's material, end velocity and rest, and the pusher.
inline void add_version2_fields(data::Sample& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t n = s.record.before.objects.size();
  s.physics.resize(n);
  s.info.unsettled = false;
  for (std::size_t i = 0; i < n; ++i) {
    Object& b = s.record.before.objects[i];
    if (i % 2 == 1) {
      b.shape = ShapeKind::cylinder;
      b.size[1] = b.size[0];
      s.record.after.objects[i].shape = ShapeKind::cylinder;
      s.record.after.objects[i].size = b.size;
    }
    data::ObjectPhysics& p = s.physics[i];
    p.material_known = i % 3 != 2;
    if (p.material_known) {
      p.friction = 0.2 + 0.8 * unit(rng);
      p.density = 100 + 2900 * unit(rng);
      p.mass = p.density * volume(b);
    }
    p.velocity_known = i % 4 != 3;
    if (p.velocity_known) {
      for (int k = 0; k < 3; ++k) {
        p.linear_velocity[k] = 0.01 * (unit(rng) - 0.5);
        p.angular_velocity[k] = 0.1 * (unit(rng) - 0.5);
      }
      p.unsettled = unit(rng) < 0.3;
    }
    s.info.unsettled = s.info.unsettled || p.unsettled;
  }
  s.record.pusher = Pusher{0.05 + 0.05 * unit(rng), 0.02 + 0.03 * unit(rng)};
}

// Writes `scenes` scenes of `per_scene` pushes (1-5 objects) in format `version` (version 2 with
// its own fields: add_version2_fields) and returns what was written.
inline std::vector<data::Sample> write_synthetic(const std::string& path, int scenes, int per_scene,
                                                 std::uint64_t seed = 1,
                                                 std::uint32_t version = data::kLatestFormatVersion) {
  std::mt19937_64 rng(seed);
  std::vector<data::Sample> written;
  data::Writer w(path, R"({"generator":"test"})", version);
  for (int sc = 0; sc < scenes; ++sc) {
    const int n = 1 + sc % 5;
    for (int i = 0; i < per_scene; ++i) {
      written.push_back(synthetic_sample(10 + sc, i, n, rng));
      if (version >= 2) add_version2_fields(written.back(), rng);
      w.write(written.back());
    }
  }
  w.close();
  return written;
}

inline void expect_same(const data::Sample& a, const data::Sample& b) {
  EXPECT_EQ(a.info.scene, b.info.scene);
  EXPECT_EQ(a.info.push_index, b.info.push_index);
  EXPECT_EQ(a.info.target, b.info.target);
  EXPECT_EQ(a.info.steps, b.info.steps);
  EXPECT_EQ(a.info.target_touched, b.info.target_touched);
  EXPECT_EQ(a.info.tipped, b.info.tipped);
  EXPECT_EQ(a.info.unsettled, b.info.unsettled);
  EXPECT_EQ(a.record.scene_id, b.record.scene_id);
  EXPECT_EQ(a.record.pusher.has_value(), b.record.pusher.has_value());
  if (a.record.pusher && b.record.pusher) {
    EXPECT_EQ(a.record.pusher->width, b.record.pusher->width);
    EXPECT_EQ(a.record.pusher->depth, b.record.pusher->depth);
  }
  ASSERT_EQ(a.physics.size(), b.physics.size());
  for (std::size_t i = 0; i < a.physics.size(); ++i) {
    const data::ObjectPhysics &x = a.physics[i], &y = b.physics[i];
    EXPECT_EQ(x.material_known, y.material_known);
    EXPECT_EQ(x.friction, y.friction);
    EXPECT_EQ(x.density, y.density);
    EXPECT_EQ(x.mass, y.mass);
    EXPECT_EQ(x.velocity_known, y.velocity_known);
    EXPECT_EQ(x.linear_velocity, y.linear_velocity);
    EXPECT_EQ(x.angular_velocity, y.angular_velocity);
    EXPECT_EQ(x.unsettled, y.unsettled);
  }
  EXPECT_EQ(a.record.push.direction, b.record.push.direction);
  EXPECT_EQ(a.record.push.endpoint, b.record.push.endpoint);
  ASSERT_EQ(a.record.before.objects.size(), b.record.before.objects.size());
  for (std::size_t i = 0; i < a.record.before.objects.size(); ++i) {
    for (auto scene : {&PushRecord::before, &PushRecord::after}) {
      const Object& x = (a.record.*scene).objects[i];
      const Object& y = (b.record.*scene).objects[i];
      EXPECT_EQ(x.position, y.position);
      EXPECT_EQ(x.rotation, y.rotation);
      EXPECT_EQ(x.size, y.size);
      EXPECT_EQ(x.shape, y.shape);
    }
  }
}

// Reads every sample; rethrows the reader's Error.
inline std::vector<data::Sample> read_all(const std::string& path,
                                          data::OpenMode mode = data::OpenMode::finished_only) {
  data::Reader r(path, mode);
  std::vector<data::Sample> out;
  data::Sample s;
  while (r.next(s)) out.push_back(s);
  return out;
}

}  // namespace pushgn::test
