// MaterialEstimator (docs/material-estimation.md): it recovers the material that made the observed
// pushes when the model is the simulator, keeps the prior for objects that never moved, gives the
// same bytes for a seed whatever the threads, and names bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "pushgn/material_estimator.hpp"
#include "pushgn/model.hpp"

namespace pushgn {
namespace {

// A random model with material inputs whose material columns are scaled up (std 0.05), so that
// material changes its predictions strongly: an oracle for the search.
ModelParams material_model() {
  Architecture a = Architecture::paper();
  a.set_pusher_inputs(true);
  a.set_material_inputs(true);
  ModelParams p = ModelParams::random(a, 17);
  for (int c = 17; c < 21; ++c) p.node_in.std[static_cast<std::size_t>(c)] = 0.05f;
  return p;
}

Scene three_boxes() {
  Scene s;
  s.objects = {{"a", {0.40, 0.00, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.10, 0.10, 0.10}},
               {"b", {0.52, 0.02, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.10, 0.12, 0.10}},
               {"far", {0.90, 0.60, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.10, 0.10, 0.10}}};
  return s;
}

// The pushes, "observed" by predicting them with the true material told; a third box (the far one)
// is observed never to move.
std::vector<ObservedPush> observe(Predictor& p, const Scene& truth) {
  const std::vector<Push> pushes = {{{1, 0, 0}, {0.40, 0.0, 0.065}}, {{0.8, 0.6, 0}, {0.45, 0.05, 0.065}}};
  std::vector<ObservedPush> seen;
  Scene before = truth;
  for (const Push& push : pushes) {
    std::vector<Scene> after;
    p.predict(before, {&push, 1}, after);
    if (after[0].objects.size() > 2) after[0].objects[2] = before.objects[2];
    seen.push_back({before, push, after[0], {0.08, 0.03}});
    before = after[0];
  }
  for (ObservedPush& o : seen) {
    for (Scene* s : {&o.before, &o.after})
      for (Object& x : s->objects) x.friction.reset(), x.mass.reset();  // the robot is not told
  }
  return seen;
}

// How badly `material` (friction, mass per object; unknown where empty) explains the observations:
// the squared position error (cm^2) of the predicted after-scenes, summed.
double misfit(Predictor& p, const std::vector<ObservedPush>& seen, const Scene& material) {
  double e = 0;
  for (const ObservedPush& o : seen) {
    Scene before = o.before;
    for (std::size_t i = 0; i < before.objects.size(); ++i) {
      before.objects[i].friction = material.objects[i].friction;
      before.objects[i].mass = material.objects[i].mass;
    }
    std::vector<Scene> after;
    p.predict(before, {&o.push, 1}, after);
    for (std::size_t i = 0; i < before.objects.size(); ++i) {
      const Vec3 &x = after[0].objects[i].position, &y = o.after.objects[i].position;
      e += 1e4 * ((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]));
    }
  }
  return e;
}

// The model is the simulator here (a random model told the truth made the observations of two
// boxes), so the truth explains them exactly. A random network need not make material identifiable
// (here friction and mass trade against each other), so the test asks what the search guarantees:
// a belief narrower than the prior that explains the pushes far better than the prior does. Recovery
// of physical material needs a trained model and simulated pushes (docs/material-estimation.md).
TEST(MaterialEstimator, FindsMaterialThatExplainsThePushes) {
  Predictor predictor{Model(material_model())};
  Scene truth = three_boxes();
  truth.objects.pop_back();
  truth.objects[0].friction = 0.3, truth.objects[0].mass = 0.6;
  truth.objects[1].friction = 0.8, truth.objects[1].mass = 3.0;
  const std::vector<ObservedPush> seen = observe(predictor, truth);
  MaterialEstimatorOptions o;
  o.iterations = 8;
  MaterialEstimator estimator(predictor, o);
  const std::vector<MaterialBelief> b = estimator.estimate(seen);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_TRUE(b[0].touched);
  EXPECT_TRUE(b[1].touched);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(b[i].ln_friction_sd, 0.5 * MaterialEstimator::prior(truth.objects[i]).ln_friction_sd) << i;
    EXPECT_LT(b[i].ln_mass_sd, 0.5 * MaterialEstimator::prior(truth.objects[i]).ln_mass_sd) << i;
  }
  Scene estimate = truth, prior = truth;
  for (int i = 0; i < 2; ++i) {
    estimate.objects[i].friction = b[i].touched ? std::optional<double>(b[i].friction) : std::nullopt;
    estimate.objects[i].mass = b[i].touched ? std::optional<double>(b[i].mass) : std::nullopt;
    prior.objects[i].friction.reset(), prior.objects[i].mass.reset();
  }
  const double at_estimate = misfit(predictor, seen, estimate), at_prior = misfit(predictor, seen, prior);
  EXPECT_EQ(misfit(predictor, seen, truth), 0.0);
  EXPECT_LT(at_estimate, 0.05 * at_prior) << "estimate " << at_estimate << ", prior " << at_prior;
}

// An object that never moved in any observation keeps the prior.
TEST(MaterialEstimator, AnObjectThatNeverMovedKeepsThePrior) {
  Predictor predictor{Model(material_model())};
  Scene truth = three_boxes();
  truth.objects[0].friction = 0.3, truth.objects[0].mass = 0.6;
  const std::vector<MaterialBelief> b = MaterialEstimator(predictor).estimate(observe(predictor, truth));
  ASSERT_EQ(b.size(), 3u);
  EXPECT_TRUE(b[0].touched);
  const MaterialBelief untouched = MaterialEstimator::prior(truth.objects[2]);
  EXPECT_FALSE(b[2].touched);
  EXPECT_EQ(b[2].friction, untouched.friction);
  EXPECT_EQ(b[2].mass, untouched.mass);
  EXPECT_EQ(b[2].ln_mass_sd, untouched.ln_mass_sd);
  EXPECT_NEAR(untouched.friction, std::sqrt(0.2), 1e-12);
  EXPECT_NEAR(untouched.mass, 0.001 * std::sqrt(100.0 * 3000.0), 1e-9);
  EXPECT_NEAR(untouched.ln_friction_sd, std::log(5.0) / std::sqrt(12.0), 1e-12);
}

TEST(MaterialEstimator, SameBytesForASeedWhateverTheThreads) {
  const ModelParams params = material_model();
  Predictor one{Model(params), [] {
                  PredictorOptions o;
                  o.threads = 1;
                  return o;
                }()};
  Predictor two{Model(params), [] {
                  PredictorOptions o;
                  o.threads = 2;
                  return o;
                }()};
  Scene truth = three_boxes();
  truth.objects[0].friction = 0.5, truth.objects[0].mass = 1.0;
  const std::vector<ObservedPush> seen = observe(one, truth);
  const std::vector<MaterialBelief> a = MaterialEstimator(one).estimate(seen);
  const std::vector<MaterialBelief> b = MaterialEstimator(two).estimate(seen);
  MaterialEstimatorOptions other;
  other.seed = 2;
  const std::vector<MaterialBelief> c = MaterialEstimator(one, other).estimate(seen);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].friction, b[i].friction);
    EXPECT_EQ(a[i].mass, b[i].mass);
    EXPECT_EQ(a[i].ln_mass_sd, b[i].ln_mass_sd);
  }
  EXPECT_NE(a[0].mass, c[0].mass);
}

TEST(MaterialEstimator, BadInputIsANamedError) {
  const auto error_of = [](auto f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Predictor blind{Model(ModelParams::random(Architecture::paper(), 1))};
  EXPECT_NE(error_of([&] { MaterialEstimator e(blind); }).find("the model has no material inputs"), std::string::npos);
  Predictor p{Model(material_model())};
  EXPECT_NE(error_of([&] {
              MaterialEstimatorOptions o;
              o.elites = 100;
              MaterialEstimator e(p, o);
            }).find("elites 100 outside [1, hypotheses = 64]"),
            std::string::npos);
  MaterialEstimator e(p);
  EXPECT_NE(error_of([&] { e.estimate({}); }).find("no observed pushes"), std::string::npos);
  std::vector<ObservedPush> seen = observe(p, three_boxes());
  std::vector<ObservedPush> bad = seen;
  bad[1].after.objects.pop_back();
  EXPECT_NE(error_of([&] { e.estimate(bad); }).find("observation 1 after: 2 objects, observation 0 has 3"),
            std::string::npos);
  bad = seen;
  bad[1].before.objects[1].size[0] = 0.2;
  EXPECT_NE(error_of([&] { e.estimate(bad); }).find("observation 1 before object 1: not the object of observation 0"),
            std::string::npos);
  bad = seen;
  bad[0].after.objects[0].position[1] = std::nan("");
  EXPECT_NE(error_of([&] { e.estimate(bad); }).find("observation 0 after object 0 position: not finite"),
            std::string::npos);
  bad = seen;
  bad[0].push.direction = {0, 0, 0};
  EXPECT_NE(error_of([&] { e.estimate(bad); }).find("direction is zero"), std::string::npos);
}

}  // namespace
}  // namespace pushgn
