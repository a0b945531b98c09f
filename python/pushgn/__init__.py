"""pushgn: predict how pushes move boxes on a table, and plan pushes that reach spatial-relation goals.

See docs/python.md. Everything is the C++ library's (module pushgn._pushgn); arrays are float64 NumPy.
"""
from ._pushgn import (DatasetIterator, Model, ObservationFilter, Obstacles, Plan, Planner,  # noqa: F401
                      PlanningScene, Predictor, Scene, TriangleMesh, __version__, eval, evaluate_goal, load_obj,
                      load_planning_scene, load_scene, read_dataset)

__all__ = ["DatasetIterator", "Model", "ObservationFilter", "Obstacles", "Plan", "Planner", "PlanningScene",
           "Predictor", "Scene", "TriangleMesh", "eval", "evaluate_goal", "load_obj", "load_planning_scene",
           "load_scene", "read_dataset", "__version__"]
