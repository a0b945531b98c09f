// pushgn._evalplan: the closed-loop evaluation of `pushgn evalplan` (tools/planner/closed_loop_eval)
// for Python. A module of its own because it links MuJoCo, which pushgn._pushgn never loads; built
// only with the tools (PUSHGN_BUILD_TOOLS), imported by pushgn.evalplan on first use.
#include <pybind11/pybind11.h>

#include <exception>
#include <nlohmann/json.hpp>
#include <string>

#include "planner/closed_loop_eval.hpp"
#include "planner/eval_tasks.hpp"

namespace py = pybind11;

namespace {

py::object run(const std::string& weights, long long tasks, long long seed, const std::string& family, int max_pushes,
               int candidates, long long first, bool physics, bool heuristic, bool open_loop) {
  if (tasks < 1) throw py::value_error("evalplan: tasks must be >= 1");
  if (seed < 0 || first < 0) throw py::value_error("evalplan: seed and first must be >= 0");
  pushgn::cli::EvalPlanSettings s;
  s.seed = static_cast<std::uint64_t>(seed);
  s.max_pushes = max_pushes;
  s.candidates = candidates;
  s.closed_loop = !open_loop;
  s.physics = physics;
  s.heuristic = heuristic;
  std::string text;
  {
    py::gil_scoped_release release;
    s.family = pushgn::cli::parse_task_family(family);
    if (s.family == pushgn::cli::TaskFamily::noisy) s.noise = pushgn::cli::kNoisyFamilyNoise;
    pushgn::cli::ClosedLoopEvaluation eval(pushgn::Model::load(weights), s);
    nlohmann::json rows = nlohmann::json::array();
    for (long long t = first; t < first + tasks; ++t) rows.push_back(eval.run(t).json());
    nlohmann::json doc = eval.json(first, tasks, std::move(rows));
    doc["weights"] = weights;
    text = doc.dump();
  }
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace

PYBIND11_MODULE(_evalplan, m) {
  m.doc() = "pushgn evalplan's closed-loop evaluation in MuJoCo (docs/planner.md, \"Evaluation in MuJoCo\").";
  // As pushgn._pushgn: every library error (bad settings, an unreadable weight file) is a ValueError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pushgn::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("evalplan", &run, py::arg("weights"), py::arg("tasks"), py::arg("seed"), py::arg("family") = "basic",
        py::arg("max_pushes") = 1, py::arg("candidates") = 200, py::arg("first") = 0, py::arg("physics") = false,
        py::arg("heuristic") = false, py::arg("open_loop") = false,
        "Plans and executes tasks first..first+tasks-1 of a family in MuJoCo; returns the dict `pushgn evalplan "
        "--json` writes (timings aside).");
}
