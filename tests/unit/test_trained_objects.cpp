// The object counts a model was trained on (docs/model.md, "Trained object counts"): a Predictor,
// and the planner through it, refuses other counts unless told otherwise; in a 30-box scene, the
// boxes far from a push must stay put for a model that is let predict there.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pushgn/planner.hpp"
#include "pushgn/pushgn.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

// n boxes 0.2 m apart on a line along y, upright, 0.1 m cubes.
Scene row_of_boxes(int n) {
  Scene s;
  for (int i = 0; i < n; ++i) {
    Object o;
    o.name = "box" + std::to_string(i);
    o.position = {0.5, 0.2 * i, 0.05};
    o.size = {0.1, 0.1, 0.1};
    s.objects.push_back(o);
  }
  return s;
}

const Push kPush = {{1, 0, 0}, {0.52, 0.0, 0.065}};  // pushes box0 along +x

std::string error_of(Predictor& p, const Scene& scene) {
  std::vector<Scene> out;
  try {
    p.predict(scene, std::span(&kPush, 1), out);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool same_positions(const Scene& a, const Scene& b) {
  if (a.objects.size() != b.objects.size()) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    if (a.objects[i].position != b.objects[i].position || a.objects[i].rotation != b.objects[i].rotation) return false;
  }
  return true;
}

// A small model that records 2-4 objects, and the same parameters with no record.
struct TwoModels {
  ModelParams params = ModelParams::random(test::small_architecture(16, 2), 3);
  Model recorded = with_counts({2, 4});
  Model unrecorded = with_counts({});
  Model with_counts(ObjectCounts c) const {
    ModelParams p = params;
    p.trained_objects = c;
    return Model(std::move(p));
  }
};

TEST(TrainedObjects, PredictorRefusesCountsOutsideTheTrainedRange) {
  const TwoModels m;
  ASSERT_EQ(m.recorded.trained_objects(), (ObjectCounts{2, 4}));
  ASSERT_EQ(m.unrecorded.trained_objects_source(), TrainedObjectsSource::unknown);
  PredictorOptions o;
  o.threads = 1;
  Predictor refusing(m.recorded, o), reference(m.unrecorded, o);
  o.allow_untrained_object_counts = true;
  Predictor allowing(m.recorded, o);
  for (int n = 1; n <= 6; ++n) {
    SCOPED_TRACE(n);
    const Scene scene = row_of_boxes(n);
    std::vector<Scene> want, got;
    reference.predict(scene, std::span(&kPush, 1), want);
    allowing.predict(scene, std::span(&kPush, 1), got);
    EXPECT_TRUE(same_positions(got[0], want[0]));  // the option changes nothing else
    const std::string e = error_of(refusing, scene);
    if (n >= 2 && n <= 4) {
      EXPECT_EQ(e, "");
      refusing.predict(scene, std::span(&kPush, 1), got);
      EXPECT_TRUE(same_positions(got[0], want[0]));  // inside the range: as a model without a record
    } else {
      EXPECT_NE(e.find("predict: scene 0 has " + std::to_string(n) + " objects"), std::string::npos) << e;
      EXPECT_NE(e.find("trained on (2-4)"), std::string::npos) << e;
      EXPECT_NE(e.find("PredictorOptions::allow_untrained_object_counts"), std::string::npos) << e;
      EXPECT_NE(e.find("--allow-untrained-object-counts"), std::string::npos) << e;
    }
  }
  // Mirror averaging predicts the same scenes twice: the same check.
  o.allow_untrained_object_counts = false;
  o.mirror_average = true;
  Predictor mirrored(m.recorded, o);
  EXPECT_NE(error_of(mirrored, row_of_boxes(5)).find("has 5 objects"), std::string::npos);
  EXPECT_EQ(error_of(mirrored, row_of_boxes(4)), "");
}

TEST(TrainedObjects, EveryPredictPathIsChecked) {
  const TwoModels m;
  Predictor p(m.recorded);
  // Many scenes: the first one outside the range is named.
  const std::vector<Scene> scenes = {row_of_boxes(3), row_of_boxes(4), row_of_boxes(6)};
  const std::vector<Push> pushes(3, kPush);
  std::vector<Scene> out;
  try {
    p.predict(scenes, pushes, out);
    ADD_FAILURE() << "a 6-object scene was predicted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene 2 has 6 objects"), std::string::npos) << e.what();
  }
  // Prebuilt graphs: their node counts.
  GraphPrediction pred;
  const GraphBatch inside = build_push_graphs(row_of_boxes(2), std::vector<Push>{kPush});
  EXPECT_NO_THROW(p.predict_graphs(inside, pred));
  GraphBatch outside = inside;
  append_push_graph(outside, row_of_boxes(1), kPush, m.recorded.architecture().box_frames);
  try {
    p.predict_graphs(outside, pred);
    ADD_FAILURE() << "a 1-object graph was predicted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("predict_graphs: graph 1 has 1 objects"), std::string::npos) << e.what();
  }
  PredictorOptions allow;
  allow.allow_untrained_object_counts = true;
  Predictor q(m.recorded, allow);
  EXPECT_NO_THROW(q.predict_graphs(outside, pred));
  // max_objects stays the first limit: a scene over it names that limit, whatever the range.
  PredictorOptions small;
  small.max_objects = 5;
  Predictor r(m.recorded, small);
  EXPECT_NE(error_of(r, row_of_boxes(6)).find("limit of 5"), std::string::npos);
  // A model without a record is refused nothing but max_objects.
  Predictor u(m.unrecorded, small);
  EXPECT_EQ(error_of(u, row_of_boxes(1)), "");
  EXPECT_EQ(error_of(u, row_of_boxes(5)), "");
}

TEST(TrainedObjects, PlannerRefusesBeforeAnyWorkAndTheOptionLetsItPlan) {
  const TwoModels m;
  const Scene scene = row_of_boxes(5);
  const Goal goal = parse_goal("right_of(box0, box1)", scene);
  PlanOptions options;
  options.candidates = 16;
  options.max_pushes = 1;
  options.refine_rounds = 0;
  options.extra_rounds = 0;
  Planner refusing(m.recorded);
  try {
    refusing.plan(scene, goal, options);
    ADD_FAILURE() << "planned on 5 objects";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("plan: the scene has 5 objects", 0), 0u) << what;
    EXPECT_NE(what.find("(2-4)"), std::string::npos) << what;
    EXPECT_NE(what.find("allow_untrained_object_counts"), std::string::npos) << what;
  }
  PredictorOptions allow;
  allow.threads = 1;
  allow.allow_untrained_object_counts = true;
  Planner allowing(m.recorded, {}, allow);
  const Plan plan = allowing.plan(scene, goal, options);
  EXPECT_GT(plan.filtered.predicted, 0);  // the model was asked
  Planner inside(m.recorded);
  const Scene four = row_of_boxes(4);
  EXPECT_NO_THROW(inside.plan(four, parse_goal("right_of(box0, box1)", four), options));
}

// ---------------------------------------------------------------------------------------------
// Thirty boxes, one pushed.

// The bounds of MeanModelKeepsFarBoxesStillAtThirtyBoxes: about twice what it measured (mean
// 0.228 cm, max 0.430 cm over 617 far boxes; docs/model.md, "Trained object counts").
constexpr double kFarMeanBoundCm = 0.5, kFarMaxBoundCm = 1.0;

double frac(double x) { return x - std::floor(x); }

// 6 x 5 upright boxes 0.2 m apart (centres jittered by up to 1.5 cm), edges 5-10 cm, turned
// about z: no two footprints touch (half-diagonals <= 7.1 cm, gaps >= 20 - 3 - 14.2 cm).
Scene thirty_boxes() {
  Scene s;
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 6; ++c) {
      const int i = 6 * r + c;
      Object o;
      o.name = "box" + std::to_string(i);
      o.size = {0.05 + 0.05 * frac(0.618 * i), 0.05 + 0.05 * frac(0.382 * i + 0.5),
                0.05 + 0.05 * frac(0.27 * i + 0.25)};
      o.position = {-0.5 + 0.2 * c + 0.015 * (2 * frac(0.73 * i) - 1),
                    -0.4 + 0.2 * r + 0.015 * (2 * frac(0.41 * i) - 1), 0.5 * o.size[2]};
      o.rotation = test::rotation_ypr(3.14159265358979 * frac(0.577 * i), 0, 0);
      s.objects.push_back(o);
    }
  }
  return s;
}

// Pushes of the boxes on the border straight out of the grid (corners also diagonally), the
// pusher's centre ending 3 cm past the box's: in the physics nothing but the pushed box moves.
struct OutwardPush {
  int target;
  Push push;
};
std::vector<OutwardPush> outward_pushes(const Scene& s) {
  std::vector<OutwardPush> out;
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 6; ++c) {
      const int dx = c == 0 ? -1 : c == 5 ? 1 : 0, dy = r == 0 ? -1 : r == 4 ? 1 : 0;
      std::vector<std::array<double, 2>> dirs;
      if (dx != 0) dirs.push_back({double(dx), 0});
      if (dy != 0) dirs.push_back({0, double(dy)});
      if (dx != 0 && dy != 0) dirs.push_back({dx / std::sqrt(2.0), dy / std::sqrt(2.0)});
      const Vec3& t = s.objects[6 * r + c].position;
      for (const auto& d : dirs)
        out.push_back({6 * r + c, {{d[0], d[1], 0}, {t[0] + 0.03 * d[0], t[1] + 0.03 * d[1], 0.065}}});
    }
  }
  return out;
}

struct FarMotion {
  double pushed_mean_cm = 0;  // the pushed box's predicted displacement, mean over pushes
  double far_mean_cm = 0, far_max_cm = 0;
  int far_boxes = 0;  // (push, box) pairs more than 40 cm from the pushed box
};

// Predicted displacement of the boxes whose centres lie more than 40 cm (horizontally) from the
// pushed box's, over every outward push.
FarMotion far_motion(Predictor& p, const Scene& scene) {
  const std::vector<OutwardPush> pushes = outward_pushes(scene);
  std::vector<Push> ps;
  for (const OutwardPush& o : pushes) ps.push_back(o.push);
  std::vector<Scene> after;
  p.predict(scene, ps, after);
  FarMotion m;
  const auto moved = [](const Object& a, const Object& b) {
    return 100 *
           std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1], a.position[2] - b.position[2]);
  };
  for (std::size_t k = 0; k < pushes.size(); ++k) {
    const Object& target = scene.objects[pushes[k].target];
    m.pushed_mean_cm += moved(target, after[k].objects[pushes[k].target]) / double(pushes.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Object& o = scene.objects[i];
      if (std::hypot(o.position[0] - target.position[0], o.position[1] - target.position[1]) <= 0.4) continue;
      const double d = moved(o, after[k].objects[i]);
      m.far_mean_cm += d;
      m.far_max_cm = std::max(m.far_max_cm, d);
      ++m.far_boxes;
    }
  }
  m.far_mean_cm /= std::max(1, m.far_boxes);
  return m;
}

std::vector<std::string> shipped_weights() {
  std::vector<std::string> out;
  if (!std::filesystem::is_directory("weights")) return out;
  for (const auto& e : std::filesystem::directory_iterator("weights"))
    if (e.path().extension() == ".pgnw") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The scene is what the tests below claim: 30 boxes, none touching another, every push aimed
// out of the grid, and far boxes in every push.
TEST(TrainedObjects, ThirtyBoxSceneIsAsDescribed) {
  const Scene s = thirty_boxes();
  ASSERT_EQ(s.objects.size(), 30u);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    for (std::size_t j = i + 1; j < s.objects.size(); ++j) {
      const double half_i = 0.5 * std::hypot(s.objects[i].size[0], s.objects[i].size[1]);
      const double half_j = 0.5 * std::hypot(s.objects[j].size[0], s.objects[j].size[1]);
      EXPECT_GT(std::hypot(s.objects[i].position[0] - s.objects[j].position[0],
                           s.objects[i].position[1] - s.objects[j].position[1]),
                half_i + half_j + 0.01)
          << i << ", " << j;
    }
  }
  const std::vector<OutwardPush> pushes = outward_pushes(s);
  EXPECT_EQ(pushes.size(), 26u);  // 14 border boxes once, 4 corners three times
  for (const OutwardPush& p : pushes) {
    // Out of the grid: the box's centre moves away from the grid's centre (0.1 m from the origin at most).
    const Vec3& t = s.objects[p.target].position;
    EXPECT_GT(p.push.direction[0] * (t[0] - 0.0) + p.push.direction[1] * (t[1] - 0.0), 0.25);
  }
}

// The default Predictor refuses the 30-box scene for every shipped model whose trained range ends
// below 30 (all of them but one that records none). For the record, each one's far-box motion when
// let predict there is printed (docs/model.md, "Trained object counts").
TEST(TrainedObjects, ThirtyBoxesAreRefusedByEveryShippedModelTrainedOnFewer) {
  const std::vector<std::string> weights = shipped_weights();
  if (weights.empty()) GTEST_SKIP() << "no shipped weights";
  const Scene scene = thirty_boxes();
  int refused = 0;
  bool general = false;
  std::printf("%-36s %9s %14s %14s %14s\n", "30 boxes, allowed", "trained", "pushed (cm)", "far mean (cm)",
              "far max (cm)");
  for (const std::string& path : weights) {
    SCOPED_TRACE(path);
    const Model model = Model::load(path);
    const ObjectCounts c = model.trained_objects();
    Predictor predictor(model);
    const std::string e = error_of(predictor, scene);
    if (c.known() && c.max < 30) {
      ++refused;
      general = general || path.ends_with("pushgn-general-v3.pgnw");
      EXPECT_NE(e.find("has 30 objects"), std::string::npos) << e;
      EXPECT_NE(e.find("(" + std::to_string(c.min) + "-" + std::to_string(c.max) + ")"), std::string::npos) << e;
    } else {
      EXPECT_EQ(e, "");
    }
    PredictorOptions allow;
    allow.allow_untrained_object_counts = true;
    Predictor allowed(model, allow);
    const FarMotion m = far_motion(allowed, scene);
    const std::string range = c.known() ? std::to_string(c.min) + "-" + std::to_string(c.max) : "unknown";
    std::printf("%-36s %9s %14.3g %14.3g %14.3g\n", std::filesystem::path(path).filename().c_str(), range.c_str(),
                m.pushed_mean_cm, m.far_mean_cm, m.far_max_cm);
  }
  EXPECT_GE(refused, 5);
  EXPECT_TRUE(general) << "the default model was not among the refusing ones";
}

// The mean-aggregation model trained on 2-3 boxes, let predict 30: the boxes more than 40 cm from
// the pushed one (none of which the physics moves) stay within the bounds docs/model.md states
// (measured: see there), while the pushed box itself is predicted to move.
TEST(TrainedObjects, MeanModelKeepsFarBoxesStillAtThirtyBoxes) {
  const std::string path = "weights/pushgn-boxes23-v2-mean.pgnw";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path;
  const Model model = Model::load(path);
  ASSERT_EQ(model.trained_objects(), (ObjectCounts{2, 3}));
  Predictor refusing(model);
  EXPECT_NE(error_of(refusing, thirty_boxes()).find("has 30 objects"), std::string::npos);
  PredictorOptions allow;
  allow.allow_untrained_object_counts = true;
  Predictor allowed(model, allow);
  const FarMotion m = far_motion(allowed, thirty_boxes());
  std::printf("boxes23-v2-mean at 30 boxes: pushed box %.3f cm; %d far boxes: mean %.4f cm, max %.4f cm\n",
              m.pushed_mean_cm, m.far_boxes, m.far_mean_cm, m.far_max_cm);
  EXPECT_GT(m.far_boxes, 26 * 10);
  EXPECT_GT(m.pushed_mean_cm, 3.0);
  EXPECT_LT(m.far_mean_cm, kFarMeanBoundCm);
  EXPECT_LT(m.far_max_cm, kFarMaxBoundCm);
}

}  // namespace
}  // namespace pushgn

namespace pushgn {
namespace {

// A model with the edge rule (r = 0.2 m) and graph_mean aggregation, trained on 1-10 objects
// (the issue 42 A/B's third arm, 6,000 steps; docs/model.md, "Interaction graph"): on the 30-box
// scene the boxes far from the push stay within issue 42's 1 mm on average, where the same
// command with sums (complete graphs or the rule) predicts them to move metres or centimetres.
TEST(TrainedObjects, EdgeRuleGraphMeanModelKeepsFarBoxesStillAtThirtyBoxes) {
  const std::string path = "tests/data/edge-rule-graph-mean-6k.pgnw";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path;
  const Model model = Model::load(path);
  ASSERT_EQ(model.architecture().edge_radius_mm, 200);
  ASSERT_EQ(model.architecture().aggregation, Aggregation::graph_mean);
  ASSERT_EQ(model.trained_objects(), (ObjectCounts{1, 10}));
  PredictorOptions allow;
  allow.allow_untrained_object_counts = true;
  Predictor allowed(model, allow);
  const FarMotion m = far_motion(allowed, thirty_boxes());
  std::printf("edge rule + graph_mean at 30 boxes: pushed box %.3f cm; %d far boxes: mean %.4f cm, max %.4f cm\n",
              m.pushed_mean_cm, m.far_boxes, m.far_mean_cm, m.far_max_cm);
  EXPECT_GT(m.far_boxes, 26 * 10);
  EXPECT_GT(m.pushed_mean_cm, 3.0);  // the pushed box does move
  EXPECT_LT(m.far_mean_cm, 0.1);     // issue 42: less than 1 mm
  EXPECT_LT(m.far_max_cm, kFarMaxBoundCm);
}

}  // namespace
}  // namespace pushgn
