// Footprints, footprint gaps, the six relations (truth tables and margins), viewer frames and
// the stay-put constraint, on hand-built scenes whose answers are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/planner_test_support.hpp"

namespace pushgn {
namespace {

using test::box;

TEST(Footprint, UprightBoxIsItsRotatedRectangle) {
  const Footprint f = footprint(box("a", 1.0, 2.0, 0.2, 0.1, 0.3, 90));
  ASSERT_EQ(f.count, 4);
  double area = 0;
  for (int i = 0; i < f.count; ++i) {
    const Point2& p = f.vertices[i];
    const Point2& q = f.vertices[(i + 1) % f.count];
    area += p[0] * q[1] - q[0] * p[1];
    // Turned by 90 deg: 0.1 wide in x, 0.2 in y.
    EXPECT_NEAR(std::abs(p[0] - 1.0), 0.05, 1e-12);
    EXPECT_NEAR(std::abs(p[1] - 2.0), 0.10, 1e-12);
  }
  EXPECT_NEAR(0.5 * area, 0.02, 1e-12);  // counter-clockwise: positive area
  EXPECT_TRUE(footprint_contains(f, {1.04, 2.09}));
  EXPECT_FALSE(footprint_contains(f, {1.06, 2.0}));
}

TEST(Footprint, TiltedBoxIsAHexagon) {
  Object o = box("a", 0, 0, 0.1, 0.1, 0.1);
  // Tipped 45 deg about x, then turned 30 deg about z: a generic orientation.
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4), cz = std::cos(M_PI / 6), sz = std::sin(M_PI / 6);
  const Mat3 rx = {1, 0, 0, 0, c, -s, 0, s, c};
  const Mat3 rz = {cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      o.rotation[3 * i + j] = 0;
      for (int k = 0; k < 3; ++k) o.rotation[3 * i + j] += rz[3 * i + k] * rx[3 * k + j];
    }
  }
  const Footprint f = footprint(o);
  EXPECT_EQ(f.count, 4);  // about a box axis: still a rectangle, 0.1 x 0.1*sqrt(2)
  double area = 0;
  for (int i = 0; i < f.count; ++i) {
    const Point2& p = f.vertices[i];
    const Point2& q = f.vertices[(i + 1) % f.count];
    area += p[0] * q[1] - q[0] * p[1];
  }
  EXPECT_NEAR(0.5 * area, 0.1 * 0.1 * std::sqrt(2.0), 1e-12);
  // Tipped about two axes: the six silhouette corners of a cube seen along a body diagonal-ish.
  const Mat3 ry = {c, 0, s, 0, 1, 0, -s, 0, c};
  Mat3 r2{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) r2[3 * i + j] += o.rotation[3 * i + k] * ry[3 * k + j];
    }
  }
  o.rotation = r2;
  EXPECT_EQ(footprint(o).count, 6);
}

TEST(FootprintGap, SeparatedOverlappingAndCornerToCorner) {
  const Footprint a = footprint(box("a", 0, 0, 0.1, 0.1, 0.1));
  // Side by side: 0.30 between centres, 0.05 + 0.05 half widths.
  EXPECT_NEAR(footprint_gap(a, footprint(box("b", 0.30, 0.02, 0.1, 0.1, 0.1))), 0.20, 1e-12);
  // Diagonal: corner (0.05, 0.05) to corner (0.15, 0.15).
  EXPECT_NEAR(footprint_gap(a, footprint(box("b", 0.20, 0.20, 0.1, 0.1, 0.1))), 0.1 * std::sqrt(2.0), 1e-12);
  // A diamond whose corner points at a's edge: 0.2 - 0.05 - 0.05*sqrt(2).
  EXPECT_NEAR(footprint_gap(a, footprint(box("b", 0.20, 0.0, 0.1, 0.1, 0.1, 45))), 0.15 - 0.05 * std::sqrt(2.0), 1e-12);
  // Overlap by 0.03 in x (and 0.08 in y): penetration depth is the smaller.
  EXPECT_NEAR(footprint_gap(a, footprint(box("b", 0.07, 0.02, 0.1, 0.1, 0.1))), -0.03, 1e-12);
  // Touching.
  EXPECT_NEAR(footprint_gap(a, footprint(box("b", 0.10, 0.0, 0.1, 0.1, 0.1))), 0.0, 1e-12);
  // Symmetric.
  const Footprint b = footprint(box("b", 0.13, -0.21, 0.07, 0.12, 0.1, 33));
  EXPECT_NEAR(footprint_gap(a, b), footprint_gap(b, a), 1e-12);
}

// The subject at `angle_deg` from the reference, `distance` away (default frame).
Scene pair_at(double angle_deg, double distance = 0.3) {
  const double a = angle_deg * M_PI / 180.0;
  return {{box("ref", 0, 0, 0.1, 0.1, 0.1), box("sub", distance * std::cos(a), distance * std::sin(a), 0.1, 0.1, 0.1)}};
}

TEST(Relations, DirectionalTruthTable) {
  struct Row {
    double angle;
    bool right, behind, left, front;
  };
  const Row rows[] = {
      {0, true, false, false, false},   {44, true, false, false, false},   {46, false, true, false, false},
      {90, false, true, false, false},  {134, false, true, false, false},  {136, false, false, true, false},
      {180, false, false, true, false}, {-136, false, false, true, false}, {-134, false, false, false, true},
      {-90, false, false, false, true}, {-44, true, false, false, false}};
  const ViewerFrame frame;
  for (const Row& row : rows) {
    const Scene s = pair_at(row.angle);
    SCOPED_TRACE(row.angle);
    EXPECT_EQ(evaluate_relation(s, {RelationKind::right_of, 1, 0}, frame).holds, row.right);
    EXPECT_EQ(evaluate_relation(s, {RelationKind::behind, 1, 0}, frame).holds, row.behind);
    EXPECT_EQ(evaluate_relation(s, {RelationKind::left_of, 1, 0}, frame).holds, row.left);
    EXPECT_EQ(evaluate_relation(s, {RelationKind::in_front_of, 1, 0}, frame).holds, row.front);
    // The converse relation of the reference.
    EXPECT_EQ(evaluate_relation(s, {RelationKind::left_of, 0, 1}, frame).holds, row.right);
  }
}

TEST(Relations, DirectionalMarginsAreDegreesInsideTheSector) {
  const ViewerFrame frame;
  const RelationResult r = evaluate_relation(pair_at(30), {RelationKind::right_of, 1, 0}, frame);
  EXPECT_NEAR(r.angle_deg, 30, 1e-9);
  EXPECT_NEAR(r.margin, 15, 1e-9);
  EXPECT_NEAR(r.normalized_margin, 15.0 / 45.0, 1e-9);
  EXPECT_NEAR(evaluate_relation(pair_at(30), {RelationKind::behind, 1, 0}, frame).margin, -15, 1e-9);
  EXPECT_NEAR(evaluate_relation(pair_at(-170), {RelationKind::left_of, 1, 0}, frame).margin, 35, 1e-9);
  EXPECT_NEAR(evaluate_relation(pair_at(170), {RelationKind::in_front_of, 1, 0}, frame).margin, -55, 1e-9);
  RelationThresholds narrow;
  narrow.sector_half_angle_deg = 20;
  EXPECT_FALSE(evaluate_relation(pair_at(30), {RelationKind::right_of, 1, 0}, frame, narrow).holds);
}

TEST(Relations, OverlappingFootprintsBreakDirections) {
  // 8 cm apart, 10 cm boxes: right in angle, but the footprints overlap.
  const RelationResult r = evaluate_relation(pair_at(0, 0.08), {RelationKind::right_of, 1, 0}, ViewerFrame{});
  EXPECT_GT(r.margin, 0);
  EXPECT_NEAR(r.gap, -0.02, 1e-12);
  EXPECT_FALSE(r.holds);
  EXPECT_TRUE(evaluate_relation(pair_at(0, 0.10), {RelationKind::right_of, 1, 0}, ViewerFrame{}).holds);  // touching
}

TEST(Relations, NearAndApartByFootprintGap) {
  const ViewerFrame frame;
  // Centres 0.25 apart along x: gap 0.15.
  RelationResult near = evaluate_relation(pair_at(0, 0.25), {RelationKind::near, 1, 0}, frame);
  RelationResult apart = evaluate_relation(pair_at(0, 0.25), {RelationKind::apart, 1, 0}, frame);
  EXPECT_FALSE(near.holds);
  EXPECT_NEAR(near.margin, -0.05, 1e-12);
  EXPECT_TRUE(apart.holds);
  EXPECT_NEAR(apart.margin, 0.05, 1e-12);
  EXPECT_NEAR(apart.normalized_margin, 0.5, 1e-12);
  // Gap 0.06.
  near = evaluate_relation(pair_at(90, 0.16), {RelationKind::near, 1, 0}, frame);
  apart = evaluate_relation(pair_at(90, 0.16), {RelationKind::apart, 1, 0}, frame);
  EXPECT_TRUE(near.holds);
  EXPECT_NEAR(near.margin, 0.04, 1e-12);
  EXPECT_FALSE(apart.holds);
  // Overlapping is no nearer than touching: the margin stops at the threshold.
  near = evaluate_relation(pair_at(0, 0.08), {RelationKind::near, 1, 0}, frame);
  EXPECT_TRUE(near.holds);
  EXPECT_NEAR(near.gap, -0.02, 1e-12);
  EXPECT_NEAR(near.margin, 0.10, 1e-12);
  // Exactly at the threshold both hold (<= and >=).
  RelationThresholds th;
  th.near_gap = th.apart_gap =
      footprint_gap(footprint(box("a", 0, 0, 0.1, 0.1, 0.1)), footprint(box("b", 0.2, 0, 0.1, 0.1, 0.1)));
  EXPECT_TRUE(evaluate_relation(pair_at(0, 0.2), {RelationKind::near, 1, 0}, frame, th).holds);
  EXPECT_TRUE(evaluate_relation(pair_at(0, 0.2), {RelationKind::apart, 1, 0}, frame, th).holds);
}

TEST(Relations, ViewerFrameTurnsTheDirections) {
  // A viewer on the +x side looking along -x: right = +y... forward = -x, right = (0, 1).
  const ViewerFrame turned = validated_frame({{0, 1, 0}, {-1, 0, 0}}, "test");
  const Scene s = pair_at(0);  // subject at +x of the reference: towards the viewer
  EXPECT_TRUE(evaluate_relation(s, {RelationKind::in_front_of, 1, 0}, turned).holds);
  EXPECT_FALSE(evaluate_relation(s, {RelationKind::right_of, 1, 0}, turned).holds);
  EXPECT_TRUE(evaluate_relation(pair_at(90), {RelationKind::right_of, 1, 0}, turned).holds);
  // Axes need not be unit.
  const ViewerFrame scaled = validated_frame({{0, 3, 0}, {-2, 0, 0}}, "test");
  EXPECT_NEAR(scaled.right[1], 1.0, 1e-15);
}

TEST(Relations, BadFramesAreRejected) {
  const auto message = [](const ViewerFrame& f) {
    try {
      validated_frame(f, "scene.json:3: frame");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{1, 0, 0}, {1, 0, 0}}).find("perpendicular"), std::string::npos);
  EXPECT_NE(message({{0, 1, 0}, {1, 0, 0}}).find("right-handed"), std::string::npos);
  EXPECT_NE(message({{1, 0, 0.5}, {0, 1, 0}}).find("horizontal"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {0, 1, 0}}).find("zero"), std::string::npos);
  EXPECT_NE(message({{NAN, 0, 0}, {0, 1, 0}}).find("finite"), std::string::npos);
  EXPECT_NE(message({{1, 0, 0}, {1, 0, 0}}).find("scene.json:3"), std::string::npos);
}

TEST(Goal, StayPutCoversEveryObjectButSubjectsAndMovables) {
  const Scene before = {{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.3, 0, 0.1, 0.1, 0.1),
                         box("c", 0, 0.3, 0.1, 0.1, 0.1), box("d", 0.3, 0.3, 0.1, 0.1, 0.1)}};
  Scene after = before;
  after.objects[0].position[0] = 0.6;                      // subject: moves freely
  after.objects[1].position[1] += 0.019;                   // 1.9 cm: still put
  after.objects[2] = box("c", 0, 0.3, 0.1, 0.1, 0.1, 11);  // turned 11 deg
  Goal goal;
  goal.relations = {{RelationKind::right_of, 0, 1}};
  GoalResult r = evaluate_goal(before, after, goal);
  EXPECT_TRUE(r.relations[0].holds);
  ASSERT_EQ(r.stay_put.size(), 3u);
  EXPECT_TRUE(r.stay_put[0].ok);
  EXPECT_NEAR(r.stay_put[0].moved, 0.019, 1e-12);
  EXPECT_FALSE(r.stay_put[1].ok);
  EXPECT_NEAR(r.stay_put[1].turned_deg, 11, 1e-6);
  EXPECT_FALSE(r.satisfied);
  // c pushed on purpose by the plan: exempt.
  const std::vector<char> movable = {0, 0, 1, 0};
  r = evaluate_goal(before, after, goal, movable);
  EXPECT_EQ(r.stay_put.size(), 2u);
  EXPECT_TRUE(r.satisfied);
  // Disabled: only the relation counts.
  goal.stay_put = false;
  EXPECT_TRUE(evaluate_goal(before, after, goal).satisfied);
  EXPECT_TRUE(evaluate_goal(before, after, goal).stay_put.empty());
}

}  // namespace
}  // namespace pushgn
