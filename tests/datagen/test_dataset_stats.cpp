// Motion measures and the Table II statistics on hand-made pushes.
#include <gtest/gtest.h>

#include <cmath>

#include "dataset/motion.hpp"
#include "dataset/stats.hpp"
#include "dataset_test_support.hpp"

namespace pushgn::test {
namespace {

data::Sample one_box_push(const Vec3& moved_by, const Mat3& after_rotation, std::uint64_t scene,
                          int extra_objects = 0) {
  data::Sample s;
  Object o;
  o.size = {0.1, 0.1, 0.1};
  o.position = {0, 0, 0.05};
  s.record.before.objects.assign(1 + extra_objects, o);
  for (int i = 0; i < extra_objects; ++i) s.record.before.objects[1 + i].position[0] = 1.0 + i;
  s.record.after = s.record.before;
  for (int k = 0; k < 3; ++k) s.record.after.objects[0].position[k] += moved_by[k];
  s.record.after.objects[0].rotation = after_rotation;
  s.record.push = {{1, 0, 0}, {0, 0, 0.065}};
  s.info.scene = scene;
  s.info.tipped = data::any_tipped(s.record);
  return s;
}

TEST(DatasetStats, MotionMeasures) {
  const Mat3 identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const Mat3 yaw90 = rotation_ypr(M_PI / 2, 0, 0), roll90 = rotation_ypr(0, 0, M_PI / 2),
             pitch3 = rotation_ypr(0, 0.05, 0);
  Object a, b;
  a.rotation = identity;
  b.rotation = yaw90;
  EXPECT_NEAR(data::orientation_change(a, b), M_PI / 2, 1e-12);
  EXPECT_NEAR(data::tilt_change(a, b), 0.0, 1e-7) << "turning about z is planar";
  b.rotation = roll90;
  EXPECT_NEAR(data::tilt_change(a, b), M_PI / 2, 1e-12);
  b.rotation = pitch3;
  EXPECT_NEAR(data::tilt_change(a, b), 0.05, 1e-12);

  EXPECT_TRUE(data::moved_nothing(one_box_push({0.0005, 0, 0}, identity, 0).record));
  EXPECT_FALSE(data::moved_nothing(one_box_push({0.002, 0, 0}, identity, 0).record));
  EXPECT_FALSE(data::moved_nothing(one_box_push({0, 0, 0}, rotation_ypr(0.03, 0, 0), 0).record));
  EXPECT_TRUE(data::any_tipped(one_box_push({0, 0, 0}, roll90, 0).record));
  EXPECT_FALSE(data::any_tipped(one_box_push({0.1, 0, 0}, yaw90, 0).record));

  // Off its base: tipped by this push, or lying on another face from before and only turned.
  EXPECT_TRUE(data::any_off_base(one_box_push({0, 0, 0}, roll90, 0).record));
  data::Sample lying = one_box_push({0.01, 0, 0}, roll90, 0);
  lying.record.before.objects[0].rotation = roll90;
  lying.record.after.objects[0].rotation = rotation_ypr(0.3, 0, M_PI / 2);
  EXPECT_FALSE(data::any_tipped(lying.record));
  EXPECT_TRUE(data::any_off_base(lying.record));
  EXPECT_FALSE(data::any_off_base(one_box_push({0.1, 0, 0}, yaw90, 0).record));
  EXPECT_FALSE(data::any_off_base(one_box_push({0, 0, 0}, pitch3, 0).record)) << "3 degrees is within 5";
}

TEST(DatasetStats, TableIIFigures) {
  const Mat3 identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::string path = temp_path("stats.pgnd");
  {
    data::Writer w(path, "{}");
    w.write(one_box_push({0.10, 0, 0}, identity, 0));                         // 10 cm, one object
    w.write(one_box_push({0, 0, 0}, identity, 0));                            // nothing
    w.write(one_box_push({0.04, 0, 0}, rotation_ypr(0, 0, M_PI / 2), 1, 1));  // 4 cm tipped, 2 objects
    w.close();
  }
  const data::DatasetStats st = data::dataset_stats(path);
  EXPECT_EQ(st.scenes, 2u);
  EXPECT_EQ(st.all.pushes, 3u);
  EXPECT_EQ(st.all.position_cm.count(), 4u);  // every object of every push
  EXPECT_NEAR(st.all.position_cm.mean(), (10.0 + 0 + 4 + 0) / 4, 1e-9);
  EXPECT_NEAR(st.all.position_cm.stddev(), std::sqrt((6.5 * 6.5 + 3.5 * 3.5 + 0.5 * 0.5 + 3.5 * 3.5) / 4), 1e-9);
  EXPECT_NEAR(st.all.orientation_deg.mean(), 90.0 / 4, 1e-9);
  EXPECT_EQ(st.all.moved_nothing, 1u);
  EXPECT_EQ(st.all.tipped, 1u);
  ASSERT_EQ(st.by_object_count.size(), 2u);
  EXPECT_EQ(st.by_object_count.at(1).pushes, 2u);
  EXPECT_NEAR(st.by_object_count.at(2).position_cm.mean(), 2.0, 1e-9);
  EXPECT_NE(data::stats_to_table(st).find("all"), std::string::npos);
  const data::Split only = data::split_of_scene(0);
  EXPECT_EQ(data::dataset_stats(path, &only).all.pushes, data::split_of_scene(1) == only ? 3u : 2u);
}

// A chain: the target (at x = 0) pushed along +x hits box 1, 5 cm beyond it, which moves; box 2,
// beside the path 30 cm away, stays. The reach is the 5 cm gap the motion crossed; with box 1 left
// still, nothing moved beyond the pusher's path.
TEST(InteractionReach, IsTheGapTheMotionCrossed) {
  data::Sample s = one_box_push({0.1, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, 0, 2);
  std::vector<Object>& before = s.record.before.objects;
  before[1].position = {0.15, 0, 0.05};  // faces at x = 0.05 and 0.10: a 5 cm gap
  before[2].position = {0.2, 0.4, 0.05};
  s.record.after.objects[1] = before[1];
  s.record.after.objects[2] = before[2];
  EXPECT_LT(data::interaction_reach(s.record, 0), 0) << "box 1 did not move";
  s.record.after.objects[1].position[0] += 0.04;
  EXPECT_NEAR(data::interaction_reach(s.record, 0), 0.05, 1e-9);
  // Through a still relay: box 2 moves, 12 cm from box 1 and farther from the target.
  s.record.after.objects[2].position[1] += 0.01;
  before[2].position = {0.37, 0, 0.05};
  EXPECT_NEAR(data::interaction_reach(s.record, 0), 0.12, 1e-9);
  data::DatasetStats stats;
  data::accumulate(stats, s);
  EXPECT_EQ(stats.reach.pushes, 1u);
}

}  // namespace
}  // namespace pushgn::test
