// Each recorded scene's pusher from the generator settings (ScenePushers), on the committed
// general-v2 regression data (pusher width and depth drawn per scene) and the fixed-physics v2 data.
#include <gtest/gtest.h>

#include <set>

#include "config.hpp"
#include "push_source.hpp"
#include "scene_pushers.hpp"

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
    const PusherSize p = pushers.of(record);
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
  const PusherSize p = pushers.of(record);
  const datagen::GeneratorConfig config = datagen::config_from_metadata(source.metadata_json());
  EXPECT_EQ(p.width, config.pusher.width);
  EXPECT_EQ(p.depth, config.pusher.depth);
  EXPECT_THROW(ScenePushers("{}", "x.jsonl"), Error);
  EXPECT_THROW(ScenePushers("not json", "x"), Error);
}

}  // namespace
}  // namespace pushgn::eval
