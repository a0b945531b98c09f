// The planner's C API: handles around Planner and Plan, errors as status codes plus the one
// thread-local message of the C API (pushgn_last_error; pushgn_planner_last_error is an alias).
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <utility>

#include "api/c_handles.hpp"
#include "api/c_options.hpp"
#include "api/c_status.hpp"
#include "pushgn/io.hpp"
#include "pushgn/planner.hpp"
#include "pushgn/pushgn_planner.h"

struct PUSHGN_HANDLE pushgn_planner {
  pushgn::Model model;
  pushgn::PredictorOptions options;  // how its Predictor runs (pushgn_planner_create_with_options)
  pushgn::PlannerSetup setup;
  std::unique_ptr<pushgn::Planner> planner;     // made at the first plan; keeps its predictor after
  bool setup_changed = false;                   // setup differs from planner's: applied at the next plan
  double pose_noise_m = 0, pose_noise_deg = 0;  // pushgn_planner_set_pose_noise, for every plan
  int noise_samples = 0;
};

struct PUSHGN_HANDLE pushgn_plan {
  pushgn::Plan plan;
  std::string json;
};

struct PUSHGN_HANDLE pushgn_observation_filter {
  pushgn::ObservationFilter filter;
};

namespace {

using pushgn::detail::fail;
using pushgn::detail::guarded;
using pushgn::detail::succeed;

pushgn::Object to_object(const pushgn_object& o) {
  pushgn::Object out;
  std::memcpy(out.position.data(), o.position, sizeof o.position);
  std::memcpy(out.rotation.data(), o.rotation, sizeof o.rotation);
  std::memcpy(out.size.data(), o.size, sizeof o.size);
  return out;
}

void from_object(const pushgn::Object& o, pushgn_object& out) {
  std::memcpy(out.position, o.position.data(), sizeof out.position);
  std::memcpy(out.rotation, o.rotation.data(), sizeof out.rotation);
  std::memcpy(out.size, o.size.data(), sizeof out.size);
}

pushgn::Scene to_scene(const pushgn_object* objects, size_t n) {
  pushgn::Scene s;
  for (size_t i = 0; i < n; ++i) s.objects.push_back(to_object(objects[i]));
  return s;
}

// pushgn_plan_goal and pushgn_replan_goal (origin and pushed NULL: a plan from the scene given).
pushgn_status plan_goal(const std::string& fn, pushgn_planner* planner, const pushgn_object* objects,
                        const char* const* names, size_t n_objects, const char* goal,
                        const pushgn_plan_options* options, const pushgn_object* origin, const int* pushed,
                        pushgn_plan** out) {
  if (out == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, fn + ": out is NULL");
  *out = nullptr;
  if (planner == nullptr || objects == nullptr || goal == nullptr) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, fn + ": NULL argument");
  }
  if (n_objects == 0) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, fn + ": no objects");
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] {
    pushgn_plan_options o;
    pushgn_plan_options_default(&o);
    if (options != nullptr) o = *options;
    pushgn::Scene scene = to_scene(objects, n_objects);
    for (size_t i = 0; names != nullptr && i < n_objects; ++i) {
      if (names[i] != nullptr) scene.objects[i].name = names[i];
    }
    pushgn::Goal g = pushgn::parse_goal(goal, scene);
    g.stay_put = o.stay_put != 0;
    std::memcpy(g.frame.right.data(), o.right, sizeof o.right);
    std::memcpy(g.frame.forward.data(), o.forward, sizeof o.forward);
    const auto narrow = [](size_t v) { return v > 1000000 ? 1000000 : static_cast<int>(v); };
    pushgn::PlanOptions po;
    po.candidates = narrow(o.candidates);
    po.max_pushes = narrow(o.max_pushes);
    po.refine_rounds = narrow(o.refine_rounds);
    po.extra_rounds = narrow(o.extra_rounds);
    po.seed = o.seed;
    po.pose_noise_m = planner->pose_noise_m;
    po.pose_noise_deg = planner->pose_noise_deg;
    po.noise_samples = planner->noise_samples;
    if (!planner->planner) {
      planner->planner = std::make_unique<pushgn::Planner>(planner->model, planner->setup, planner->options);
    } else if (planner->setup_changed) {
      planner->planner->set_setup(planner->setup);  // a new collision scene; the predictor stays
    }
    planner->setup_changed = false;
    auto plan = std::make_unique<pushgn_plan>();
    pushgn::Scene initial;
    pushgn::PlanOrigin from;
    if (origin != nullptr) {
      initial = to_scene(origin, n_objects);
      from.initial = &initial;
    }
    if (pushed != nullptr) {
      for (size_t i = 0; i < n_objects; ++i) from.pushed.push_back(pushed[i] != 0 ? 1 : 0);
    }
    plan->plan = planner->planner->plan(scene, g, po, from);
    plan->json = pushgn::plan_to_json(plan->plan, scene, g, planner->setup);
    *out = plan.release();
  });
}

}  // namespace

extern "C" {

void pushgn_plan_options_default(pushgn_plan_options* options) {
  if (options == nullptr) return;
  const pushgn::PlanOptions d;
  *options = {static_cast<size_t>(d.candidates),
              static_cast<size_t>(d.max_pushes),
              static_cast<size_t>(d.refine_rounds),
              static_cast<size_t>(d.extra_rounds),
              d.seed,
              1,
              {1, 0, 0},
              {0, 1, 0}};
}

pushgn_status pushgn_planner_create(const char* weights_path, pushgn_planner** out) {
  if (out == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_create: out is NULL");
  *out = nullptr;
  if (weights_path == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_create: path is NULL");
  if (!std::ifstream(weights_path, std::ios::binary)) {
    return fail(PUSHGN_ERROR_IO, std::string(weights_path) + ": cannot open weight file");
  }
  return guarded(PUSHGN_ERROR_FORMAT, [&] {
    auto p =
        std::make_unique<pushgn_planner>(pushgn_planner{pushgn::Model::load(weights_path), {}, {}, nullptr, false});
    *out = p.release();
  });
}

pushgn_status pushgn_planner_create_from_model(const pushgn_model* model, pushgn_planner** out) {
  if (out == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_create_from_model: out is NULL");
  *out = nullptr;
  if (model == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_create_from_model: model is NULL");
  return guarded(PUSHGN_ERROR_INTERNAL, [&] {
    auto p = std::make_unique<pushgn_planner>(pushgn_planner{model->model, {}, {}, nullptr, false});
    *out = p.release();
  });
}

pushgn_status pushgn_planner_create_with_options(const pushgn_model* model, const pushgn_predictor_options* options,
                                                 pushgn_planner** out) {
  const std::string fn = "pushgn_planner_create_with_options";
  if (out == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, fn + ": out is NULL");
  *out = nullptr;
  if (model == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, fn + ": model is NULL");
  if (options == nullptr) return pushgn_planner_create_from_model(model, out);
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] {
    const pushgn::PredictorOptions o = pushgn::detail::predictor_options_from_c(*options, fn);
    (void)pushgn::Predictor(model->model, o);  // bad options fail here, not at the first plan
    auto p = std::make_unique<pushgn_planner>(pushgn_planner{model->model, o, {}, nullptr, false});
    *out = p.release();
  });
}

void pushgn_planner_free(pushgn_planner* planner) { delete planner; }

pushgn_status pushgn_planner_add_box_obstacle(pushgn_planner* planner, const pushgn_object* box) {
  if (planner == nullptr || box == nullptr)
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_add_box_obstacle: NULL argument");
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] {
    const pushgn::Object o = to_object(*box);
    pushgn::validate_object(o, "pushgn_planner_add_box_obstacle");
    planner->setup.obstacles.boxes.push_back(o);
    planner->setup_changed = true;
  });
}

pushgn_status pushgn_planner_add_mesh_obstacle(pushgn_planner* planner, const char* obj_path) {
  if (planner == nullptr || obj_path == nullptr)
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_add_mesh_obstacle: NULL argument");
  if (!std::ifstream(obj_path)) return fail(PUSHGN_ERROR_IO, std::string(obj_path) + ": cannot open OBJ file");
  return guarded(PUSHGN_ERROR_FORMAT, [&] {
    planner->setup.obstacles.meshes.push_back(pushgn::load_obj(obj_path));
    planner->setup_changed = true;
  });
}

pushgn_status pushgn_planner_set_reachable(pushgn_planner* planner, double min_x, double min_y, double max_x,
                                           double max_y) {
  if (planner == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_set_reachable: planner is NULL");
  if (!(min_x < max_x) || !(min_y < max_y)) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_set_reachable: min must be below max (and finite)");
  }
  planner->setup.reachable = {{min_x, min_y}, {max_x, max_y}};
  planner->setup_changed = true;
  return succeed();
}

pushgn_status pushgn_planner_set_pose_noise(pushgn_planner* planner, double metres, double degrees, size_t samples) {
  if (planner == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_planner_set_pose_noise: planner is NULL");
  if (!(metres >= 0 && metres <= 1) || !(degrees >= 0 && degrees <= 180) || samples > 64) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT,
                "pushgn_planner_set_pose_noise: metres must be in [0, 1], degrees in [0, 180], samples <= 64");
  }
  planner->pose_noise_m = metres;
  planner->pose_noise_deg = degrees;
  planner->noise_samples = static_cast<int>(samples);
  return succeed();
}

pushgn_status pushgn_plan_goal(pushgn_planner* planner, const pushgn_object* objects, const char* const* names,
                               size_t n_objects, const char* goal, const pushgn_plan_options* options,
                               pushgn_plan** out) {
  return plan_goal("pushgn_plan_goal", planner, objects, names, n_objects, goal, options, nullptr, nullptr, out);
}

pushgn_status pushgn_replan_goal(pushgn_planner* planner, const pushgn_object* objects, const char* const* names,
                                 size_t n_objects, const char* goal, const pushgn_plan_options* options,
                                 const pushgn_object* origin, const int* pushed, pushgn_plan** out) {
  return plan_goal("pushgn_replan_goal", planner, objects, names, n_objects, goal, options, origin, pushed, out);
}

int pushgn_plan_satisfied(const pushgn_plan* plan) { return plan != nullptr && plan->plan.satisfied ? 1 : 0; }

size_t pushgn_plan_push_count(const pushgn_plan* plan) { return plan == nullptr ? 0 : plan->plan.pushes.size(); }

pushgn_status pushgn_plan_push(const pushgn_plan* plan, size_t index, pushgn_push* push, pushgn_object* predicted) {
  if (plan == nullptr || push == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_plan_push: NULL argument");
  if (index >= plan->plan.pushes.size()) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_plan_push: index " + std::to_string(index) +
                                                   " but the plan has " + std::to_string(plan->plan.pushes.size()) +
                                                   " pushes");
  }
  const pushgn::PlannedPush& p = plan->plan.pushes[index];
  std::memcpy(push->direction, p.push.direction.data(), sizeof push->direction);
  std::memcpy(push->endpoint, p.push.endpoint.data(), sizeof push->endpoint);
  if (predicted != nullptr) {
    for (size_t i = 0; i < p.predicted.objects.size(); ++i) from_object(p.predicted.objects[i], predicted[i]);
  }
  return succeed();
}

const char* pushgn_plan_json(const pushgn_plan* plan) { return plan == nullptr ? "" : plan->json.c_str(); }

void pushgn_plan_free(pushgn_plan* plan) { delete plan; }

const char* pushgn_planner_last_error(void) { return pushgn::detail::c_last_error().c_str(); }

pushgn_status pushgn_observation_filter_create(double metres, double degrees, pushgn_observation_filter** out) {
  if (out == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_observation_filter_create: out is NULL");
  *out = nullptr;
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT,
                 [&] { *out = new pushgn_observation_filter{pushgn::ObservationFilter(metres, degrees)}; });
}

void pushgn_observation_filter_free(pushgn_observation_filter* filter) { delete filter; }

pushgn_status pushgn_observation_filter_observe(pushgn_observation_filter* filter, const pushgn_object* objects,
                                                size_t n_objects) {
  if (filter == nullptr || objects == nullptr) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_observation_filter_observe: NULL argument");
  }
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] { filter->filter.observe(to_scene(objects, n_objects)); });
}

pushgn_status pushgn_observation_filter_expect(pushgn_observation_filter* filter, const pushgn_object* predicted,
                                               size_t n_objects) {
  if (filter == nullptr || predicted == nullptr) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_observation_filter_expect: NULL argument");
  }
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] { filter->filter.expect(to_scene(predicted, n_objects)); });
}

pushgn_status pushgn_observation_filter_get(const pushgn_observation_filter* filter, pushgn_object* scene,
                                            pushgn_object* origin, size_t n_objects) {
  if (filter == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_observation_filter_get: filter is NULL");
  const size_t have = filter->filter.scene().objects.size();
  if (have == 0) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_observation_filter_get: no observation yet");
  if (n_objects != have) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_observation_filter_get: n_objects is " +
                                                   std::to_string(n_objects) + ", the observations have " +
                                                   std::to_string(have));
  }
  for (size_t i = 0; i < have; ++i) {
    if (scene != nullptr) from_object(filter->filter.scene().objects[i], scene[i]);
    if (origin != nullptr) from_object(filter->filter.origin().objects[i], origin[i]);
  }
  return succeed();
}

}  // extern "C"
