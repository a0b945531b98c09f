// Generator settings: read back from a dataset's metadata, and the off-base start option.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "datagen/config.hpp"
#include "datagen/metadata.hpp"
#include "datagen/planar.hpp"
#include "datagen/random.hpp"
#include "datagen/sampling.hpp"
#include "datagen/scene_generator.hpp"
#include "dataset/motion.hpp"

namespace pushgn::datagen {
namespace {

TEST(GeneratorConfig, MetadataReadsBackToTheSameSettings) {
  GeneratorConfig c;
  c.seed = 22;
  c.scenes = 5000;
  c.scene.min_objects = 1;
  c.scene.max_objects = 10;
  c.scene.size = {0.04, 0.18};
  c.scene.off_base = 0.25;
  c.physics.friction = 0.8;
  c.physics.density = 250;
  c.pusher.depth = 0.04;
  c.pusher.width = 0.09;
  c.randomization.friction = Range{0.4, 0.9};
  c.randomization.pusher_depth = Range{0.02, 0.05};
  c.shortcuts.sleep = false;
  for (bool elliptic : {false, true}) {
    c.physics.elliptic_cones = elliptic;
    const std::string m = metadata_json(c, {});
    EXPECT_EQ(metadata_json(config_from_metadata(m), {}), m);
  }
}

TEST(GeneratorConfig, DataWithoutARecordedConeWasPyramidal) {
  EXPECT_TRUE(GeneratorConfig{}.physics.elliptic_cones) << "the generator's default";
  EXPECT_FALSE(config_from_metadata(R"({"physics": {"friction": 0.6}})").physics.elliptic_cones);
  EXPECT_TRUE(config_from_metadata(R"({"physics": {"cone": "elliptic"}})").physics.elliptic_cones);
}

TEST(GeneratorConfig, MalformedMetadataIsNamed) {
  auto error_of = [](const std::string& m) -> std::string {
    try {
      config_from_metadata(m);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("[1, 2]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(error_of(R"({"physics": {"cone": "square"}})").find("square"), std::string::npos);
  EXPECT_NE(error_of(R"({"physics": {"friction": "high"}})").find("physics.friction"), std::string::npos);
  EXPECT_NE(error_of(R"({"scene": {"size": [0.1]}})").find("scene.size"), std::string::npos);
  EXPECT_NE(error_of(R"({"physics": {"friction": -1}})").find("friction"), std::string::npos);
}

// The up axis of a box in the world: the index of its column closest to vertical.
int up_axis_of(const Object& o) {
  int best = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(o.rotation[6 + a]) > std::abs(o.rotation[6 + best])) best = a;
  }
  return best;
}

TEST(OffBaseStart, BoxesLieOnSideFacesWithoutOverlap) {
  SceneParams scene;
  scene.min_objects = scene.max_objects = 5;
  scene.off_base = 1.0;
  int side[3] = {0, 0, 0};
  for (std::uint64_t k = 0; k < 40; ++k) {
    Rng rng(7, k, 0);
    const std::vector<Object> boxes = sample_objects(scene, rng);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Object& b = boxes[i];
      const int up = up_axis_of(b);
      ++side[up];
      EXPECT_NE(up, 2) << "every box off its base face";
      EXPECT_NEAR(std::abs(b.rotation[6 + up]), 1.0, 1e-12) << "resting flat on a face";
      EXPECT_DOUBLE_EQ(b.position[2], b.size[up] / 2) << "on the table";
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GT(footprint_gap(footprint(b), footprint(boxes[j])), 0.0);
      }
    }
  }
  EXPECT_GT(side[0], 40);
  EXPECT_GT(side[1], 40);
}

TEST(OffBaseStart, ScenesSettleAndStayOffBase) {
  GeneratorConfig c;
  c.seed = 3;
  c.scenes = 1;
  c.scene.pushes = 4;
  c.scene.min_objects = c.scene.max_objects = 3;
  c.scene.off_base = 1.0;
  const auto samples = generate_scene(c, 0).samples;
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_TRUE(data::any_off_base(samples[0].record));
}

// Crowded scenes (issue 42's evaluation sets): 30 objects compile and simulate. The contact bound
// was quadratic in the objects, and MuJoCo could not allocate its data for 30.
TEST(CrowdedScenes, ThirtyObjectsSimulate) {
  GeneratorConfig c;
  c.seed = 44;
  c.scenes = 1;
  c.scene.pushes = 2;
  c.scene.min_objects = c.scene.max_objects = 30;
  c.scene.region_x = c.scene.region_y = 1.5;
  const auto samples = generate_scene(c, 0).samples;
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].record.before.objects.size(), 30u);
}

}  // namespace
}  // namespace pushgn::datagen
