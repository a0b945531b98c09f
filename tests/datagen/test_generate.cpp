// Whole generations: determinism across runs and thread counts, shards and merge, interruption
// and resume, and the committed regression set.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "datagen/cylinder_contacts.hpp"
#include "datagen/generate.hpp"
#include "datagen/merge.hpp"
#include "datagen/metadata.hpp"
#include "datagen/scene_generator.hpp"
#include "dataset/dataset.hpp"
#include "dataset/stats.hpp"
#include "dataset_test_support.hpp"

namespace pushgn::datagen {
namespace {

using test::file_bytes;
using test::temp_path;

// Tiny generations keep the suite fast (also under sanitizers).
GeneratorConfig tiny(std::uint64_t scenes, int pushes) {
  GeneratorConfig c;
  c.seed = 42;
  c.scenes = scenes;
  c.scene.pushes = pushes;
  c.scene.max_objects = 3;
  return c;
}

RunResult run(const GeneratorConfig& c, const std::string& out, int threads, Shard shard = {}) {
  RunOptions o;
  o.threads = threads;
  o.shard = shard;
  return generate_dataset(c, out, o);
}

// The metadata with generator.version (or another generator field) set to v, as another pushgn
// release would write it.
std::string with_generator_field(const std::string& metadata, const char* key, const nlohmann::json& v) {
  nlohmann::json j = nlohmann::json::parse(metadata);
  j["generator"][key] = v;
  return j.dump();
}

// Copies a dataset's records under other metadata.
void copy_with_metadata(const std::string& from, const std::string& to, const std::string& metadata) {
  data::Reader r(from, data::OpenMode::allow_unfinished);
  data::Writer w(to, metadata, r.format_version());
  data::Sample s;
  while (r.next(s)) w.write(s);
  w.close();
}

TEST(Generate, SameSeedGivesTheSameBytesWhateverTheThreadCount) {
  const GeneratorConfig c = tiny(4, 6);
  const std::string a = temp_path("a.pgnd"), b = temp_path("b.pgnd"), one = temp_path("one.pgnd");
  ASSERT_TRUE(run(c, a, 2).complete);
  ASSERT_TRUE(run(c, b, 2).complete);
  ASSERT_TRUE(run(c, one, 1).complete);
  EXPECT_EQ(file_bytes(a), file_bytes(b));
  EXPECT_EQ(file_bytes(a), file_bytes(one));
  GeneratorConfig other = c;
  other.seed = 43;
  const std::string o = temp_path("other.pgnd");
  run(other, o, 2);
  EXPECT_NE(file_bytes(a), file_bytes(o));
}

TEST(Generate, RecordsWhatTheFormatPromises) {
  const GeneratorConfig c = tiny(3, 5);
  const std::string path = temp_path("d.pgnd");
  ASSERT_TRUE(run(c, path, 2).complete);
  data::Reader r(path);
  EXPECT_EQ(r.pushes(), 15u);
  EXPECT_EQ(r.scenes(), 3u);
  const auto meta = nlohmann::json::parse(r.metadata_json());
  EXPECT_EQ(meta["seed"], 42);
  EXPECT_EQ(meta["pushes_per_scene"], 5);
  EXPECT_EQ(meta["physics"]["timestep"], 0.002);
  EXPECT_EQ(meta["pusher"]["width"], 0.08);
  EXPECT_EQ(meta["generator"]["name"], "pushgn datagen");
  data::Sample s;
  for (std::uint64_t i = 0; r.next(s); ++i) {
    EXPECT_EQ(s.info.scene, i / 5);
    EXPECT_EQ(s.info.push_index, i % 5);
    EXPECT_NEAR(s.record.push.endpoint[2], 0.065, 1e-12);  // pusher centre height: 5 mm + 12 cm / 2
    EXPECT_LT(s.info.target, s.record.before.objects.size());
    EXPECT_GE(s.record.before.objects.size(), 1u);
    EXPECT_LE(s.record.before.objects.size(), 3u);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_THROW(run(c, path, 1), Error);  // never overwrites
}

TEST(Generate, ShardsMergeIntoTheSingleRun) {
  const GeneratorConfig c = tiny(5, 4);
  const std::string single = temp_path("single.pgnd"), merged = temp_path("merged.pgnd");
  run(c, single, 2);
  std::vector<std::string> parts;
  for (std::uint64_t k = 0; k < 3; ++k) {
    parts.push_back(temp_path("part" + std::to_string(k) + ".pgnd"));
    run(c, parts.back(), 1, {k, 3});
  }
  EXPECT_NE(file_bytes(parts[0]), file_bytes(single));
  const MergeReport report = merge_shards({parts[2], parts[0], parts[1]}, merged);
  EXPECT_EQ(report.scenes, 5u);
  EXPECT_EQ(report.pushes, 20u);
  EXPECT_EQ(file_bytes(merged), file_bytes(single));

  EXPECT_THROW(merge_shards({parts[0], parts[1]}, temp_path("missing.pgnd")), Error);
  EXPECT_THROW(merge_shards({parts[0], parts[1], parts[1]}, temp_path("twice.pgnd")), Error);
  GeneratorConfig other = c;
  other.seed = 7;
  const std::string foreign = temp_path("foreign.pgnd");
  run(other, foreign, 1, {2, 3});
  try {
    merge_shards({parts[0], parts[1], foreign}, temp_path("foreign_merge.pgnd"));
    ADD_FAILURE() << "merged shards of different generations";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(temp_path("foreign_merge.pgnd")));

  // A part written by another pushgn release of the same generator revision merges; the output
  // keeps the first input's metadata. Another revision does not merge.
  const std::string other_release = temp_path("part1-other-release.pgnd");
  copy_with_metadata(parts[1], other_release,
                     with_generator_field(data::Reader(parts[1]).metadata_json(), "version", "0.0.1"));
  const std::string merged2 = temp_path("merged2.pgnd");
  merge_shards({parts[2], parts[0], other_release}, merged2);
  EXPECT_EQ(file_bytes(merged2), file_bytes(single));
  // The output's metadata is shard 1's, whatever the order of the inputs.
  const std::string first_other = temp_path("part0-other-release.pgnd");
  copy_with_metadata(parts[0], first_other,
                     with_generator_field(data::Reader(parts[0]).metadata_json(), "version", "0.0.1"));
  const std::string in_order = temp_path("in_order.pgnd"), reordered = temp_path("reordered.pgnd");
  merge_shards({first_other, parts[1], parts[2]}, in_order);
  merge_shards({parts[2], parts[1], first_other}, reordered);
  EXPECT_EQ(file_bytes(in_order), file_bytes(reordered));
  nlohmann::json shard1 = nlohmann::json::parse(data::Reader(first_other).metadata_json());
  shard1.erase("shard");
  EXPECT_EQ(nlohmann::json::parse(data::Reader(in_order).metadata_json()), shard1);
  const std::string other_revision = temp_path("part1-other-revision.pgnd");
  copy_with_metadata(parts[1], other_revision,
                     with_generator_field(data::Reader(parts[1]).metadata_json(), "revision", 0));
  try {
    merge_shards({parts[0], other_revision, parts[2]}, temp_path("revision_merge.pgnd"));
    ADD_FAILURE() << "merged shards of different generator revisions";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("revision"), std::string::npos) << e.what();
  }
}

TEST(Generate, AnInterruptedRunLeavesAValidPartialFileAndResumesToTheSameBytes) {
  const GeneratorConfig c = tiny(4, 5);
  const std::string whole = temp_path("whole.pgnd"), out = temp_path("out.pgnd");
  run(c, whole, 1);

  RunOptions o;
  std::atomic<int> polls{0};
  o.stop = [&] { return ++polls > 12; };  // a stop request during the second or third scene
  const RunResult first = generate_dataset(c, out, o);
  ASSERT_FALSE(first.complete);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_LT(first.scenes_written, 4u);
  {
    data::Reader partial(first.partial_path);  // finished: a valid dataset of whole scenes
    EXPECT_EQ(partial.pushes(), first.scenes_written * 5);
  }
  const RunResult second = run(c, out, 2);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(second.scenes_resumed, first.scenes_written);
  EXPECT_EQ(file_bytes(out), file_bytes(whole));
}

TEST(Generate, ResumesAfterAHardKillInTheMiddleOfAScene) {
  const GeneratorConfig c = tiny(3, 4);
  const std::string whole = temp_path("whole.pgnd"), out = temp_path("out.pgnd");
  run(c, whole, 1);
  // What a killed run leaves: an unfinished file with one whole scene and a torn second one.
  {
    data::Writer w(out + ".partial", metadata_json(c, {}), dataset_format_version(c));
    for (const auto& s : generate_scene(c, 0).samples) w.write(s);
    const auto second = generate_scene(c, 1).samples;
    w.write(second[0]);
  }
  const auto bytes = file_bytes(out + ".partial");
  ASSERT_GT(bytes.size(), 3u);
  test::write_bytes(out + ".partial", std::vector<char>(bytes.begin(), bytes.end() - 3));
  const RunResult r = run(c, out, 2);
  EXPECT_EQ(r.scenes_resumed, 1u);
  EXPECT_EQ(file_bytes(out), file_bytes(whole));
}

// A run killed as it started leaves an empty (or torn-header) partial file: the next run starts
// afresh instead of refusing it.
TEST(Generate, StartsAfreshFromAPartialFileKilledBeforeItsFirstRecord) {
  const GeneratorConfig c = tiny(2, 3);
  const std::string whole = temp_path("whole.pgnd"), out = temp_path("out.pgnd");
  run(c, whole, 1);
  const auto full = file_bytes(whole);
  for (std::size_t keep : {std::size_t{0}, std::size_t{10}, std::size_t{64 + 5}}) {
    std::filesystem::remove(out);
    test::write_bytes(out + ".partial", std::vector<char>(full.begin(), full.begin() + keep));
    EXPECT_TRUE(data::ends_before_first_record(out + ".partial")) << keep;
    const RunResult r = run(c, out, 1);
    EXPECT_EQ(r.scenes_resumed, 0u);
    EXPECT_EQ(file_bytes(out), full) << keep;
  }
  EXPECT_FALSE(data::ends_before_first_record(whole));
  test::write_bytes(out + ".partial", std::vector<char>(64, 'x'));  // not a dataset at all: still refused
  EXPECT_FALSE(data::ends_before_first_record(out + ".partial"));
  std::filesystem::remove(out);
  EXPECT_THROW(run(c, out, 1), Error);
}

// A run started by another pushgn release of the same generator revision is resumed: the same
// pushes, the metadata the run was started with. Another revision is refused.
TEST(Generate, ResumesARunOfAnotherReleaseOfTheSameRevision) {
  const GeneratorConfig c = tiny(3, 4);
  const std::string whole = temp_path("whole.pgnd"), out = temp_path("out.pgnd");
  run(c, whole, 1);
  const std::string older = with_generator_field(metadata_json(c, {}), "version", "0.0.1");
  {
    data::Writer w(out + ".partial", older, dataset_format_version(c));
    for (const auto& s : generate_scene(c, 0).samples) w.write(s);
  }
  const RunResult r = run(c, out, 1);
  EXPECT_EQ(r.scenes_resumed, 1u);
  EXPECT_EQ(data::Reader(out).metadata_json(), older);
  const std::string expected = temp_path("expected.pgnd");
  copy_with_metadata(whole, expected, older);
  EXPECT_EQ(file_bytes(out), file_bytes(expected));

  std::filesystem::remove(out);
  {
    data::Writer w(out + ".partial", with_generator_field(metadata_json(c, {}), "revision", 0));
    for (const auto& s : generate_scene(c, 0).samples) w.write(s);
  }
  EXPECT_THROW(run(c, out, 1), Error);
}

TEST(Generate, RefusesToResumeAPartialFileOfOtherSettings) {
  GeneratorConfig c = tiny(2, 3);
  const std::string out = temp_path("out.pgnd");
  RunOptions o;
  o.stop = [] { return true; };
  EXPECT_FALSE(generate_dataset(c, out, o).complete);
  c.physics.friction = 0.5;
  try {
    run(c, out, 1);
    ADD_FAILURE() << "resumed with other settings";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different settings"), std::string::npos) << e.what();
  }
}

TEST(Generate, ASmallPaperGenerationCompletes) {
  GeneratorConfig c;  // the paper's distribution: 1-5 boxes, 200 pushes per scene
  c.seed = 3;
  c.scenes = 2;
  const std::string path = temp_path("paper.pgnd");
  const RunResult r = run(c, path, 2);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.pushes_written, 400u);
  const data::DatasetStats stats = data::dataset_stats(path);
  EXPECT_EQ(stats.all.pushes, 400u);
  EXPECT_GT(stats.all.target_touched, 380u) << "the endpoint lies in the target's footprint";
  EXPECT_GT(stats.all.position_cm.mean(), 0.5);
  EXPECT_LT(stats.all.position_cm.mean(), 30.0);
}

TEST(Generate, RandomisationDrawsPerScene) {
  GeneratorConfig c = tiny(3, 2);
  c.randomization.friction = Range{0.3, 0.9};
  c.randomization.pusher_width = Range{0.05, 0.1};
  const std::string a = temp_path("a.pgnd"), b = temp_path("b.pgnd");
  run(c, a, 2);
  run(tiny(3, 2), b, 2);
  EXPECT_NE(file_bytes(a), file_bytes(b));
  const auto meta = nlohmann::json::parse(data::Reader(a).metadata_json());
  EXPECT_EQ(meta["randomization"]["friction"], nlohmann::json::array({0.3, 0.9}));
  EXPECT_TRUE(meta["randomization"]["density"].is_null());
}

// The v4 spec's objects (docs/datagen.md, "Cylinders, per-object material, rolling and settling").
GeneratorConfig mixed(std::uint64_t scenes, int pushes) {
  GeneratorConfig c = tiny(scenes, pushes);
  c.scene.min_objects = 2;
  c.scene.max_objects = 4;
  c.scene.cylinders = 0.6;
  c.scene.lying = 0.5;
  c.randomization.object_friction = ObjectLaw{{0.2, 1.0}, true};
  c.randomization.object_density = ObjectLaw{{100, 3000}, true};
  c.settle.max_time = 3;
  c.settle.resettle_time = 10;
  return c;
}

TEST(Generate, CylindersAndPerObjectMaterialAreRecordedInVersion2) {
  const GeneratorConfig c = mixed(6, 4);
  const std::string a = temp_path("mixed-a.pgnd"), one = temp_path("mixed-1.pgnd");
  ASSERT_TRUE(run(c, a, 2).complete);
  ASSERT_TRUE(run(c, one, 1).complete);
  EXPECT_EQ(file_bytes(a), file_bytes(one));
  data::Reader r(a);
  EXPECT_EQ(r.format_version(), 2u);
  const auto meta = nlohmann::json::parse(r.metadata_json());
  EXPECT_EQ(meta["scene"]["cylinders"]["share"], 0.6);
  EXPECT_EQ(meta["randomization"]["object_friction"]["law"], "log-uniform");
  EXPECT_EQ(meta["physics"]["rolling"], 0.005);
  EXPECT_EQ(meta["physics"]["cylinder_contacts"]["method"], "separating axes");
  EXPECT_EQ(meta["physics"]["cylinder_contacts"]["sides"], kCylinderContactSides);
  const GeneratorConfig back = config_from_metadata(r.metadata_json());
  EXPECT_EQ(metadata_json(back, {}), metadata_json(c, {}));
  int boxes = 0, standing = 0, lying = 0;
  data::Sample s;
  while (r.next(s)) {
    ASSERT_EQ(s.physics.size(), s.record.before.objects.size());
    ASSERT_TRUE(s.record.pusher);
    EXPECT_EQ(s.record.pusher->width, 0.08);
    for (std::size_t i = 0; i < s.physics.size(); ++i) {
      const Object& o = s.record.before.objects[i];
      const data::ObjectPhysics& p = s.physics[i];
      ASSERT_TRUE(p.material_known && p.velocity_known);
      EXPECT_GE(p.friction, 0.2);
      EXPECT_LE(p.friction, 1.0);
      EXPECT_GE(p.density, 100);
      EXPECT_LE(p.density, 3000);
      EXPECT_NEAR(p.mass, p.density * volume(o), 1e-9 * p.mass);
      if (s.info.push_index != 0) continue;
      if (o.shape == ShapeKind::box) {
        ++boxes;
      } else {
        EXPECT_EQ(o.size[0], o.size[1]);
        EXPECT_GE(o.size[0], 0.04 - 1e-12);
        EXPECT_LE(o.size[0], 0.12 + 1e-12);
        // Settled on the table: the centre at the solid's resting height, within millimetres.
        EXPECT_NEAR(o.position[2], resting_height(o), 2e-3);
        ++(std::abs(o.rotation[8]) > 0.7 ? standing : lying);
      }
    }
  }
  EXPECT_GT(boxes, 0);
  EXPECT_GT(standing, 0);
  EXPECT_GT(lying, 0);
}

TEST(Generate, MaterialOptionsLeaveTheScenesAndPushesAsTheyAre) {
  // The material comes from a stream of its own: the same seed places the same objects and plans
  // the same first push whatever the material laws.
  GeneratorConfig told = mixed(3, 1), plain = mixed(3, 1);
  plain.randomization.object_friction.reset();
  plain.randomization.object_density.reset();
  const std::string a = temp_path("told.pgnd"), b = temp_path("plain.pgnd");
  ASSERT_TRUE(run(told, a, 2).complete);
  ASSERT_TRUE(run(plain, b, 2).complete);
  const auto x = test::read_all(a), y = test::read_all(b);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].record.push.direction, y[i].record.push.direction);
    // The endpoint is drawn in the target's footprint after settling, which the material may move by
    // a hair.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[i].record.push.endpoint[k], y[i].record.push.endpoint[k], 2e-3);
    ASSERT_EQ(x[i].record.before.objects.size(), y[i].record.before.objects.size());
    for (std::size_t k = 0; k < x[i].record.before.objects.size(); ++k) {
      EXPECT_EQ(x[i].record.before.objects[k].shape, y[i].record.before.objects[k].shape);
      EXPECT_EQ(x[i].record.before.objects[k].size, y[i].record.before.objects[k].size);
      EXPECT_NE(x[i].physics[k].friction, y[i].physics[k].friction);  // told: its own draw; plain: 0.6
    }
  }
}

TEST(Generate, InvalidSettingsAreNamed) {
  GeneratorConfig c = tiny(1, 1);
  c.scene.min_objects = 4;
  c.scene.max_objects = 2;
  EXPECT_THROW(validate(c), Error);
  c = tiny(1, 1);
  c.physics.friction = -1;
  try {
    validate(c);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos);
  }
  c = tiny(1, 1);
  c.scene.min_objects = c.scene.max_objects = 40;
  c.scene.region_x = c.scene.region_y = 0.3;  // 40 boxes cannot fit
  EXPECT_THROW(generate_scene(c, 0), Error);
}

// tests/data/regression-test.pgnd was generated by `pushgn datagen --out tests/data/regression-test.pgnd
// --scenes 10 --seed 1000`; regenerating its first scene must give exactly its records.
// A committed set still comes out of the generator: same settings, same first scene.
void expect_reproduced(const GeneratorConfig& c, const std::string& path) {
  SCOPED_TRACE(path);
  data::Reader r(path);
  auto stored = nlohmann::json::parse(r.metadata_json()), current = nlohmann::json::parse(metadata_json(c, {}));
  stored["generator"].erase("version");  // the project version may move on; the revision may not
  current["generator"].erase("version");
  ASSERT_EQ(stored, current) << "settings or generator revision changed: regenerate the set";
  EXPECT_EQ(r.pushes(), c.scenes * static_cast<std::uint64_t>(c.scene.pushes));
  const auto fresh = generate_scene(c, 0).samples;
  data::Sample s;
  for (const auto& expected : fresh) {
    ASSERT_TRUE(r.next(s));
    test::expect_same(s, expected);
  }
}

TEST(Generate, RegressionSetsAreReproduced) {
  GeneratorConfig c;
  c.seed = 1000;
  c.scenes = 10;
  c.physics.elliptic_cones = false;  // the v1 set: pyramidal cones, as the v1 data
  expect_reproduced(c, "tests/data/regression-test.pgnd");
  c.physics.elliptic_cones = true;  // the v2 set: the same command with today's defaults
  expect_reproduced(c, "tests/data/regression-v2.pgnd");
  GeneratorConfig off;  // boxes on side faces: pushgn datagen --scenes 10 --seed 1001 --off-base 0.5
  off.seed = 1001;
  off.scenes = 10;
  off.scene.off_base = 0.5;
  expect_reproduced(off, "tests/data/offbase-test.pgnd");
}

}  // namespace
}  // namespace pushgn::datagen
