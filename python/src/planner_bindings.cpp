// pushgn.Planner, pushgn.Plan and pushgn.evaluate_goal: goals as strings, plans as objects and JSON.
#include <pybind11/stl.h>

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

py::dict push_dict(const PlannedPush& p) {
  py::dict d;
  d["target"] = p.target;
  d["direction"] = Array(3, p.push.direction.data());
  d["endpoint"] = Array(3, p.push.endpoint.data());
  d["start"] = Array(3, p.start.data());
  d["length"] = p.length;
  d["predicted"] = p.predicted;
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
            for (const PlannedPush& x : p.plan.pushes) l.append(push_dict(x));
            return l;
          },
          "A dict per push: target, direction, endpoint, start, length (m), predicted (Scene).")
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

  py::class_<Planner>(m, "Planner", "Plans pushes with a learned model; one per thread.")
      .def(py::init([](const Model& model) { return std::make_unique<Planner>(model); }), py::arg("model"),
           "A planner on a loaded model, with the default pusher, region and arms.")
      .def(py::init([](const std::string& path) { return std::make_unique<Planner>(Model::load(path)); }),
           py::arg("path"), "Loads a weight file and makes a planner on it.")
      .def(
          "plan",
          [](Planner& planner, const Scene& scene, const std::string& goal, int max_pushes, std::uint64_t seed,
             int candidates, bool stay_put) {
            PythonPlan out{{}, scene, parse_goal(goal, scene), planner.setup()};
            out.goal.stay_put = stay_put;
            PlanOptions o;
            o.max_pushes = max_pushes;
            o.seed = seed;
            o.candidates = candidates;
            {
              py::gil_scoped_release release;
              out.plan = planner.plan(out.scene, out.goal, o);
            }
            return out;
          },
          py::arg("scene"), py::arg("goal"), py::arg("max_pushes") = 3, py::arg("seed") = 1,
          py::arg("candidates") = 200, py::arg("stay_put") = true,
          "Pushes that reach `goal` (\"right_of(a, b) and near(a, c)\"; objects by name or index).");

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
