"""pushgn: predict how pushes move boxes on a table, and plan pushes that reach spatial-relation goals.

See docs/python.md. Everything is the C++ library's (module pushgn._pushgn); arrays are float64 NumPy.
"""
from ._pushgn import (DatasetIterator, Model, ObservationFilter, Obstacles, Plan, Planner,  # noqa: F401
                      PlanningScene, Predictor, Scene, TriangleMesh, __version__, eval, evaluate_goal, load_obj,
                      load_planning_scene, load_scene, read_dataset)

__all__ = ["DatasetIterator", "Model", "ObservationFilter", "Obstacles", "Plan", "Planner", "PlanningScene",
           "Predictor", "Scene", "TriangleMesh", "eval", "evaluate_goal", "load_obj", "load_planning_scene",
           "load_scene", "read_dataset", "evalplan", "__version__"]


def evalplan(weights, tasks, seed, family="basic", max_pushes=1, candidates=200, first=0, physics=False,
             heuristic=False, open_loop=False):
    """Plans and executes tasks ``first .. first + tasks - 1`` of a task family in MuJoCo, as ``pushgn
    evalplan --json`` does, and returns its document as a dict (docs/planner.md, "Evaluation in MuJoCo").

    Needs a build with the tools (MuJoCo); the module pushgn._evalplan is loaded on the first call, so
    ``import pushgn`` alone never loads MuJoCo."""
    try:
        from ._evalplan import evalplan as run
    except ImportError as e:
        raise ImportError("pushgn.evalplan needs pushgn built with its tools (MuJoCo): "
                          "configure with -DPUSHGN_BUILD_TOOLS=ON") from e
    return run(weights, tasks, seed, family, max_pushes, candidates, first, physics, heuristic, open_loop)
