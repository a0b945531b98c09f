// Each recorded scene's pusher from the generator settings (ScenePushers), on the committed
// general-v2 regression data (pusher width and depth drawn per scene) and the fixed-physics v2 data.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "datagen/config.hpp"
#include "trainer/push_source.hpp"
#include "trainer/scene_pushers.hpp"

namespace pushgn::eval {
namespace {

TEST(ScenePushers, RandomisedDataGivesEachSceneItsOwnDraw) {
  const std::string path = "tests/data/regression-general-v2.pgnd";
  PushSource source(path, std::nullopt);
  const datagen::GeneratorConfig config = datagen::config_from_metadata(source.metadata_json());
  ASSERT_TRUE(config.randomization.pusher_width && config.randomization.pusher_depth);
  ScenePushers pushers(source.metadata_json(), path);
  std::set<std::pair<double, double>> distinct;
  std::set<long long> scenes;
  PushRecord record, first;
  while (source.next(record)) {
    const Pusher p = pushers.of(record);
    EXPECT_GE(p.width, config.randomization.pusher_width->lo);
    EXPECT_LE(p.width, config.randomization.pusher_width->hi);
    EXPECT_GE(p.depth, config.randomization.pusher_depth->lo);
    EXPECT_LE(p.depth, config.randomization.pusher_depth->hi);
    distinct.insert({p.width, p.depth});
    if (scenes.empty()) first = record;
    scenes.insert(record.scene_id);
  }
  EXPECT_GE(scenes.size(), 5u);
  EXPECT_EQ(distinct.size(), scenes.size());  // one draw per scene, and the draws differ

  // A scene whose boxes are not the generator's draw for it (another size): an error naming it.
  PushRecord other = first;
  other.scene_id = first.scene_id + 1;
  ScenePushers fresh(source.metadata_json(), path);
  try {
    fresh.of(other);
    ADD_FAILURE() << "boxes of another scene accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene " + std::to_string(other.scene_id)), std::string::npos) << e.what();
  }
  other = first;
  other.scene_id = -1;
  EXPECT_THROW(fresh.of(other), Error);
}

TEST(ScenePushers, FixedPhysicsAndMissingSettings) {
  const std::string path = "tests/data/regression-v2.pgnd";
  PushSource source(path, std::nullopt);
  ScenePushers pushers(source.metadata_json(), path);
  PushRecord record;
  ASSERT_TRUE(source.next(record));
  const Pusher p = pushers.of(record);
  const datagen::GeneratorConfig config = datagen::config_from_metadata(source.metadata_json());
  EXPECT_EQ(p.width, config.pusher.width);
  EXPECT_EQ(p.depth, config.pusher.depth);
  // No generator settings (JSON Lines): no pusher unless the record or an option says it.
  for (const char* metadata : {"{}", "not json"}) {
    ScenePushers none(metadata, "x.jsonl");
    EXPECT_FALSE(none.find(record, 5));
    EXPECT_THROW(none.of(record, 5), Error);
  }
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

PushRecord with_pusher(PushRecord r, double width, double depth) {
  r.pusher = Pusher{width, depth};
  return r;
}

// docs/json-formats.md, "The pusher of a push": the record's own, else the option (for records
// without their own), else the generator settings, which the other two must agree with.
TEST(ScenePushers, RecordThenOptionWithoutGeneratorSettings) {
  PushRecord plain;
  plain.scene_id = 3;
  const PushRecord own = with_pusher(plain, 0.1, 0.05);
  ScenePushers none("{}", "p.jsonl", std::nullopt, "--pusher");
  EXPECT_EQ(error_of([&] { none.of(plain, 5); }),
            "p.jsonl:5: the pusher of this push is unknown: the record has no \"pusher\", no --pusher was given and "
            "the metadata holds no generator settings (a model with pusher inputs needs it; docs/json-formats.md, "
            "\"The pusher of a push\")");
  EXPECT_EQ(none.of(own).width, 0.1);
  ScenePushers trainer("{}", "p.jsonl");  // no option to name
  EXPECT_EQ(error_of([&] { trainer.of(plain); }).find("--pusher"), std::string::npos);
  EXPECT_EQ(error_of([&] { trainer.of(plain); }).rfind("p.jsonl: the pusher of this push is unknown", 0), 0u);

  ScenePushers option("{}", "p.jsonl", Pusher{0.07, 0.04}, "--pusher");
  EXPECT_EQ(option.of(plain).width, 0.07);
  EXPECT_EQ(option.of(plain).depth, 0.04);
  EXPECT_EQ(option.of(own).width, 0.1);  // the record's own comes first
  EXPECT_EQ(option.of(own).depth, 0.05);

  EXPECT_EQ(error_of([] {
              ScenePushers("{}", "p.jsonl", Pusher{-0.08, 0.03}, "pusher");
            }),
            "pusher width must be in [0.001, 1] m, got -0.08");
  EXPECT_EQ(error_of([] {
              ScenePushers("{}", "p.jsonl", Pusher{0.08, std::nan("")}, "--pusher");
            }),
            "--pusher depth must be in [0.001, 1] m, got nan");
}

TEST(ScenePushers, FixedGeneratorSettingsMustAgreeWithRecordAndOption) {
  const std::string path = "tests/data/regression-v2.pgnd";  // fixed pusher 0.08 x 0.03 m
  PushSource source(path, std::nullopt);
  PushRecord record;
  ASSERT_TRUE(source.next(record));
  const std::string metadata = source.metadata_json();
  ScenePushers same(metadata, path, Pusher{0.08, 0.03}, "--pusher");
  EXPECT_EQ(same.of(record).width, 0.08);
  EXPECT_EQ(same.of(with_pusher(record, 0.08 + 5e-7, 0.03)).width, 0.08 + 5e-7);  // within 1e-6 m
  EXPECT_EQ(error_of([&] { same.of(with_pusher(record, 0.08, 0.03 + 2e-6)); }),
            path + ": pusher: the record's 0.08 x 0.030002 m differs from the generator settings' 0.08 x 0.03 m");
  EXPECT_EQ(error_of([&] {
              ScenePushers(metadata, path, Pusher{0.09, 0.03}, "--pusher");
            }),
            path + ": --pusher 0.09 x 0.03 m differs from the generator settings' 0.08 x 0.03 m");
  ScenePushers settings(metadata, path);
  EXPECT_EQ(error_of([&] { settings.of(with_pusher(record, 0.1, 0.03), 12); }),
            path + ":12: pusher: the record's 0.1 x 0.03 m differs from the generator settings' 0.08 x 0.03 m");
}

TEST(ScenePushers, RandomisedGeneratorSettingsMustAgreeWithRecordAndOption) {
  const std::string path = "tests/data/regression-general-v2.pgnd";  // a pusher drawn per scene
  PushSource source(path, std::nullopt);
  PushRecord record;
  ASSERT_TRUE(source.next(record));
  ScenePushers settings(source.metadata_json(), path);
  const Pusher drawn = settings.of(record);
  EXPECT_NE(drawn.width, Pusher{}.width);
  EXPECT_EQ(settings.of(with_pusher(record, drawn.width, drawn.depth)).depth, drawn.depth);
  ScenePushers option(source.metadata_json(), path, Pusher{}, "--pusher");  // only scenes can disagree
  const std::string e = error_of([&] { option.of(record); });
  EXPECT_EQ(e.rfind(path + ": --pusher 0.08 x 0.03 m differs from the generator settings' ", 0), 0u) << e;
  EXPECT_NE(e.find(" of scene " + std::to_string(record.scene_id)), std::string::npos) << e;
  EXPECT_NE(error_of([&] { settings.of(with_pusher(record, drawn.width + 0.01, drawn.depth)); }).find("the record's"),
            std::string::npos);
}

}  // namespace
}  // namespace pushgn::eval
