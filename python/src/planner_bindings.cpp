// pushgn.Planner, pushgn.Plan, the planner's obstacles and region, and pushgn.evaluate_goal: goals
// as strings, plans as objects and JSON.
#include <pybind11/stl.h>

#include <map>
#include <optional>

#include "arrays.hpp"
#include "planner/plan_picture.hpp"
#include "pushgn/planner.hpp"

namespace pushgn::python {

namespace {

// A plan with what its JSON needs: the scene and goal it was made for, the planner's setup.
struct PythonPlan {
  Plan plan;
  Scene scene;
  Goal goal;
  PlannerSetup setup;
};

py::dict trajectory_dict(const Trajectory& t, const PlannerSetup& setup) {
  Array waypoints({static_cast<py::ssize_t>(t.waypoints.size()), py::ssize_t{3}});
  auto w = waypoints.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.waypoints.size(); ++i)
    for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = t.waypoints[i][k];
  py::dict d;
  d["waypoints"] = waypoints;
  d["arm"] = t.arm >= 0 ? py::object(py::str(setup.arms[static_cast<std::size_t>(t.arm)].name)) : py::none();
  d["hand_yaw_deg"] = t.hand_yaw * 180.0 / 3.14159265358979323846;
  d["arm_score"] = t.arm_score;
  return d;
}

py::dict push_dict(const PlannedPush& p, const PlannerSetup& setup) {
  py::dict d;
  d["target"] = p.target;
  d["direction"] = Array(3, p.push.direction.data());
  d["endpoint"] = Array(3, p.push.endpoint.data());
  d["start"] = Array(3, p.start.data());
  d["length"] = p.length;
  d["predicted"] = p.predicted;
  d["trajectory"] = trajectory_dict(p.trajectory, setup);
  return d;
}

py::dict goal_dict(const GoalResult& r) {
  py::list relations;
  for (const RelationResult& x : r.relations) {
    py::dict d;
    d["holds"] = x.holds;
    d["margin"] = x.margin;
    d["gap"] = x.gap;
    d["angle_deg"] = x.angle_deg;
    relations.append(d);
  }
  py::dict d;
  d["satisfied"] = r.satisfied;
  d["relations"] = relations;
  return d;
}

py::dict filtered_dict(const FilterCounts& f) {
  py::dict d;
  d["sampled"] = f.sampled;
  d["outside_reach"] = f.outside_reach;
  d["start_collision"] = f.start_collision;
  d["no_contact"] = f.no_contact;
  d["other_object_first"] = f.other_object_first;
  d["obstacle_in_path"] = f.obstacle_in_path;
  d["predicted"] = f.predicted;
  d["predicted_into_obstacle"] = f.predicted_into_obstacle;
  return d;
}

TriangleMesh mesh_from_arrays(const Array& vertices,
                              const py::array_t<int, py::array::c_style | py::array::forcecast>& triangles) {
  expect_shape(vertices, {-1, 3}, "vertices");
  if (triangles.ndim() != 2 || triangles.shape(1) != 3) {
    throw py::value_error("triangles: expected shape (n, 3) of vertex indices");
  }
  TriangleMesh m;
  for (py::ssize_t i = 0; i < vertices.shape(0); ++i)
    m.vertices.push_back({vertices.at(i, 0), vertices.at(i, 1), vertices.at(i, 2)});
  for (py::ssize_t i = 0; i < triangles.shape(0); ++i) {
    m.triangles.push_back({triangles.at(i, 0), triangles.at(i, 1), triangles.at(i, 2)});
  }
  return m;  // indices and values are checked by the planner's setup (Error names the mesh)
}

// ReachRegion from (x_min, y_min, x_max, y_max).
ReachRegion region_from_tuple(const std::array<double, 4>& r) { return ReachRegion{{r[0], r[1]}, {r[2], r[3]}}; }

// The planner's predictor options from its keyword arguments (the library's defaults otherwise).
PredictorOptions planner_predictor_options(bool allow_untrained_object_counts) {
  PredictorOptions o;
  o.allow_untrained_object_counts = allow_untrained_object_counts;
  return o;
}

// A planner setup from the keyword arguments; None keeps the default of each part.
PlannerSetup setup_from(const std::optional<Obstacles>& obstacles,
                        const std::optional<std::array<double, 4>>& reachable,
                        const std::optional<std::map<std::string, double>>& pusher) {
  PlannerSetup setup;
  if (obstacles) setup.obstacles = *obstacles;
  if (reachable) setup.reachable = region_from_tuple(*reachable);
  if (pusher) {
    for (const auto& [key, value] : *pusher) {
      double* field = key == "depth"       ? &setup.pusher.depth
                      : key == "width"     ? &setup.pusher.width
                      : key == "height"    ? &setup.pusher.height
                      : key == "clearance" ? &setup.pusher.clearance
                      : key == "approach"  ? &setup.pusher.approach
                                           : nullptr;
      if (field == nullptr) {
        throw py::value_error("pusher: unknown key '" + key + "' (width, depth, height, clearance, approach)");
      }
      *field = value;
    }
  }
  return setup;
}

// The keyword arguments of Planner.plan that become PlanOptions.
struct PlanArgs {
  int max_pushes = PlanOptions{}.max_pushes;
  std::uint64_t seed = PlanOptions{}.seed;
  int candidates = PlanOptions{}.candidates;
  double pose_noise_m = 0, pose_noise_deg = 0;
  int noise_samples = kFrontEndNoiseSamples;
  std::optional<Scene> origin;     // the scene the task started from (stay-put); None: `scene`
  std::vector<py::object> pushed;  // objects earlier pushes moved on purpose, by index or name
};

// An object given by index or by name; ValueError if `scene` has no such object.
int object_index(const py::object& o, const Scene& scene) {
  const int n = static_cast<int>(scene.objects.size());
  if (py::isinstance<py::str>(o)) {
    const std::string name = o.cast<std::string>();
    for (int i = 0; i < n; ++i)
      if (scene.objects[static_cast<std::size_t>(i)].name == name) return i;
    throw py::value_error("pushed: no object named '" + name + "' in the scene");
  }
  const long long i = o.cast<long long>();
  if (i < 0 || i >= n)
    throw py::value_error("pushed: object " + std::to_string(i) + " is not in 0.." + std::to_string(n - 1));
  return static_cast<int>(i);
}

PythonPlan plan_with(Planner& planner, const Scene& scene, const Goal& goal, const PlanArgs& a) {
  PythonPlan out{{}, scene, goal, planner.setup()};
  PlanOptions o;
  o.max_pushes = a.max_pushes;
  o.seed = a.seed;
  o.candidates = a.candidates;
  o.pose_noise_m = a.pose_noise_m;
  o.pose_noise_deg = a.pose_noise_deg;
  o.noise_samples = a.noise_samples;
  PlanOrigin origin{a.origin ? &*a.origin : nullptr, {}};
  if (!a.pushed.empty()) {
    origin.pushed.assign(scene.objects.size(), 0);
    for (const py::object& x : a.pushed) origin.pushed[static_cast<std::size_t>(object_index(x, scene))] = 1;
  }
  {
    py::gil_scoped_release release;
    out.plan = planner.plan(out.scene, out.goal, o, origin);
  }
  return out;
}

}  // namespace

void bind_planner(py::module_& m) {
  py::class_<PythonPlan>(m, "Plan", "Pushes to execute in order, with what the model predicts after each.")
      .def_property_readonly(
          "satisfied", [](const PythonPlan& p) { return p.plan.satisfied; },
          "The final predicted scene satisfies the goal.")
      .def_property_readonly(
          "robust", [](const PythonPlan& p) { return p.plan.robust; }, "... with the robustness margins.")
      .def_property_readonly(
          "pushes",
          [](const PythonPlan& p) {
            py::list l;
            for (const PlannedPush& x : p.plan.pushes) l.append(push_dict(x, p.setup));
            return l;
          },
          "A dict per push: target, direction, endpoint, start, length (m), predicted (Scene), trajectory.")
      .def_property_readonly(
          "result", [](const PythonPlan& p) { return goal_dict(p.plan.result); },
          "The goal on the final predicted scene: satisfied, and per relation holds / margin / gap.")
      .def_property_readonly(
          "time_ms",
          [](const PythonPlan& p) {
            py::dict d;
            d["total"] = p.plan.time_ms.total;
            d["prefilter"] = p.plan.time_ms.prefilter;
            d["predict"] = p.plan.time_ms.predict;
            d["scoring"] = p.plan.time_ms.scoring;
            return d;
          },
          "Planning time by stage, milliseconds.")
      .def_property_readonly(
          "filtered", [](const PythonPlan& p) { return filtered_dict(p.plan.filtered); },
          "Candidates each pre-filter removed, summed over the expansions (and how many the model saw).")
      .def_property_readonly(
          "expansions", [](const PythonPlan& p) { return p.plan.expansions; }, "Model batches.")
      .def_property_readonly(
          "utility", [](const PythonPlan& p) { return p.plan.utility; },
          "Margin less the weighted disturbance and push length of the chosen plan.")
      .def(
          "to_json", [](const PythonPlan& p) { return plan_to_json(p.plan, p.scene, p.goal, p.setup); },
          "The plan as JSON (docs/planner.md).")
      .def(
          "to_svg",
          [](const PythonPlan& p) {
            const PlanningScene ps{p.scene, p.goal.frame, p.setup.obstacles, p.setup.reachable};
            return cli::plan_svg(ps, p.goal, p.plan, p.setup);
          },
          "A top-down picture of the plan on its scene (SVG text), as `pushgn plan --svg` draws it.");

  py::class_<TriangleMesh>(m, "TriangleMesh", "A static obstacle mesh: vertices (V,3) in metres, triangles (T,3).")
      .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("triangles"),
           "A mesh from vertex positions and counter-clockwise (seen from outside) vertex-index triangles.")
      .def_property_readonly(
          "vertices",
          [](const TriangleMesh& mesh) {
            Scene points;  // positions_of reads Object::position
            for (const Vec3& v : mesh.vertices) points.objects.push_back(Object{"", v, {}, {}});
            return positions_of(points);
          },
          "Vertex positions, (V,3) float64.")
      .def_property_readonly(
          "triangles",
          [](const TriangleMesh& mesh) {
            py::array_t<int> t({static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t{3}});
            auto v = t.mutable_unchecked<2>();
            for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
              for (int k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = mesh.triangles[i][k];
            return t;
          },
          "Vertex indices, (T,3) int32.");
  m.def("load_obj", &load_obj, py::arg("path"), "Reads a Wavefront OBJ file as a TriangleMesh.");

  py::class_<Obstacles>(m, "Obstacles", "Static obstacles the pusher must not hit and no object may be pushed into.")
      .def(py::init([](const std::optional<Scene>& boxes, const std::vector<TriangleMesh>& meshes) {
             return Obstacles{boxes ? boxes->objects : std::vector<Object>{}, meshes};
           }),
           py::arg("boxes") = py::none(), py::arg("meshes") = std::vector<TriangleMesh>{},
           "Boxes (given as a Scene) and triangle meshes.")
      .def_property_readonly(
          "boxes", [](const Obstacles& o) { return Scene{o.boxes}; }, "The obstacle boxes, as a Scene.")
      .def_readonly("meshes", &Obstacles::meshes, "The obstacle meshes.");

  py::class_<PlanningScene>(m, "PlanningScene", "A scene file's objects with its frame, obstacles and region.")
      .def_readonly("scene", &PlanningScene::scene, "The movable boxes.")
      .def_readonly("obstacles", &PlanningScene::obstacles, "Static obstacles (empty when the file has none).")
      .def_property_readonly(
          "reachable",
          [](const PlanningScene& ps) -> py::object {
            if (!ps.reachable) return py::none();
            return py::make_tuple(ps.reachable->min[0], ps.reachable->min[1], ps.reachable->max[0],
                                  ps.reachable->max[1]);
          },
          "(x_min, y_min, x_max, y_max) the pusher must stay in, or None.");
  m.def("load_planning_scene", &load_planning_scene, py::arg("path"),
        "Reads a scene file with its optional frame, obstacles and reachable region (docs/planner.md).");

  py::class_<Planner>(m, "Planner", "Plans pushes with a learned model; one per thread.")
      .def(py::init([](const Model& model, const std::optional<Obstacles>& obstacles,
                       const std::optional<std::array<double, 4>>& reachable,
                       const std::optional<std::map<std::string, double>>& pusher, bool allow_untrained_object_counts) {
             return std::make_unique<Planner>(model, setup_from(obstacles, reachable, pusher),
                                              planner_predictor_options(allow_untrained_object_counts));
           }),
           py::arg("model"), py::arg("obstacles") = py::none(), py::arg("reachable") = py::none(),
           py::arg("pusher") = py::none(), py::arg("allow_untrained_object_counts") = false,
           "A planner on a loaded model; obstacles, reachable (x_min, y_min, x_max, y_max) and pusher "
           "(dict of width, depth, height, clearance, approach in m) default to the library's. "
           "allow_untrained_object_counts: plan on scenes whose object count lies outside "
           "Model.trained_objects (default: pushgn.Error).")
      .def(py::init([](const std::string& path, const std::optional<Obstacles>& obstacles,
                       const std::optional<std::array<double, 4>>& reachable,
                       const std::optional<std::map<std::string, double>>& pusher, bool allow_untrained_object_counts) {
             return std::make_unique<Planner>(Model::load(path), setup_from(obstacles, reachable, pusher),
                                              planner_predictor_options(allow_untrained_object_counts));
           }),
           py::arg("path"), py::arg("obstacles") = py::none(), py::arg("reachable") = py::none(),
           py::arg("pusher") = py::none(), py::arg("allow_untrained_object_counts") = false,
           "Loads a weight file and makes a planner on it.")
      .def_property_readonly(
          "obstacles", [](const Planner& p) { return p.setup().obstacles; }, "The obstacles it plans around.")
      .def_property_readonly(
          "reachable",
          [](const Planner& p) {
            const ReachRegion& r = p.setup().reachable;
            return py::make_tuple(r.min[0], r.min[1], r.max[0], r.max[1]);
          },
          "(x_min, y_min, x_max, y_max) the pusher stays in.")
      .def(
          "set_obstacles",
          [](Planner& p, const Obstacles& obstacles, const std::optional<std::array<double, 4>>& reachable) {
            PlannerSetup setup = p.setup();
            setup.obstacles = obstacles;
            if (reachable) setup.reachable = region_from_tuple(*reachable);
            p.set_setup(std::move(setup));
          },
          py::arg("obstacles"), py::arg("reachable") = py::none(),
          "Replaces the obstacles (and the region, if given); the loaded model stays.")
      .def(
          "plan",
          [](Planner& planner, const Scene& scene, const std::string& goal, int max_pushes, std::uint64_t seed,
             int candidates, bool stay_put, double pose_noise_m, double pose_noise_deg, int noise_samples,
             const std::optional<Scene>& origin, const std::vector<py::object>& pushed) {
            Goal g = parse_goal(goal, scene);
            g.stay_put = stay_put;
            return plan_with(
                planner, scene, g,
                {max_pushes, seed, candidates, pose_noise_m, pose_noise_deg, noise_samples, origin, pushed});
          },
          py::arg("scene"), py::arg("goal"), py::arg("max_pushes") = PlanOptions{}.max_pushes,
          py::arg("seed") = PlanOptions{}.seed, py::arg("candidates") = PlanOptions{}.candidates,
          py::arg("stay_put") = true, py::arg("pose_noise_m") = 0.0, py::arg("pose_noise_deg") = 0.0,
          py::arg("noise_samples") = kFrontEndNoiseSamples, py::arg("origin") = py::none(),
          py::arg("pushed") = std::vector<py::object>{},
          "Pushes that reach `goal` (\"right_of(a, b) and near(a, c)\"; objects by name or index). With a "
          "pose noise (metres on x and y, degrees about the vertical, one standard deviation per box), "
          "pushes must also succeed from `noise_samples` noisy copies of the scene. When replanning after "
          "pushes: `origin` the scene the task started from (stay-put compares with it), `pushed` the "
          "objects earlier pushes were aimed at (exempt from stay-put).")
      .def(
          "plan",
          [](Planner& planner, const PlanningScene& ps, const std::string& goal, int max_pushes, std::uint64_t seed,
             int candidates, bool stay_put, double pose_noise_m, double pose_noise_deg, int noise_samples,
             const std::optional<Scene>& origin, const std::vector<py::object>& pushed) {
            Goal g = parse_goal(goal, ps.scene);   // before the setup changes: a bad goal changes nothing
            PlannerSetup setup = planner.setup();  // the file's obstacles and region, as `pushgn plan`
            setup.obstacles = ps.obstacles;
            if (ps.reachable) setup.reachable = *ps.reachable;
            planner.set_setup(std::move(setup));
            g.frame = ps.frame;
            g.stay_put = stay_put;
            return plan_with(
                planner, ps.scene, g,
                {max_pushes, seed, candidates, pose_noise_m, pose_noise_deg, noise_samples, origin, pushed});
          },
          py::arg("scene"), py::arg("goal"), py::arg("max_pushes") = PlanOptions{}.max_pushes,
          py::arg("seed") = PlanOptions{}.seed, py::arg("candidates") = PlanOptions{}.candidates,
          py::arg("stay_put") = true, py::arg("pose_noise_m") = 0.0, py::arg("pose_noise_deg") = 0.0,
          py::arg("noise_samples") = kFrontEndNoiseSamples, py::arg("origin") = py::none(),
          py::arg("pushed") = std::vector<py::object>{},
          "The same on a PlanningScene, whose obstacles and region become the planner's (and its frame the goal's).");

  py::class_<ObservationFilter>(
      m, "ObservationFilter",
      "Fuses noisy observations of one task's scene between pushes: the scene to plan on and the origin "
      "stay-put compares with (an untouched box averaged over its observations).")
      .def(py::init<double, double>(), py::arg("pose_noise_m"), py::arg("pose_noise_deg"),
           "The observations' standard error: metres on x and y, degrees about the vertical.")
      .def("observe", &ObservationFilter::observe, py::arg("scene"),
           "Adds an observation (the first fixes the object count).")
      .def("expect", &ObservationFilter::expect, py::arg("predicted"),
           "The scene the push about to be executed is predicted to end in (a plan's pushes[k]['predicted']).")
      .def_property_readonly("scene", &ObservationFilter::scene, "The fused estimate to plan on.")
      .def_property_readonly("origin", &ObservationFilter::origin,
                             "The first observation, fused for the boxes that have not moved since.");

  m.def(
      "evaluate_goal",
      [](const Scene& before, const Scene& after, const std::string& goal, bool stay_put) {
        Goal g = parse_goal(goal, before);
        g.stay_put = stay_put;
        return goal_dict(evaluate_goal(before, after, g));
      },
      py::arg("before"), py::arg("after"), py::arg("goal"), py::arg("stay_put") = true,
      "Whether `after` satisfies `goal` (stay-put against `before`): satisfied, and per relation holds / margin.");
}

}  // namespace pushgn::python
