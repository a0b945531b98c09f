"""pushgn: predict how pushes move boxes on a table, and plan pushes that reach spatial-relation goals.

See docs/python.md. Everything is the C++ library's (module pushgn._pushgn); arrays are float64 NumPy.
"""
from ._pushgn import (Model, Plan, Planner, Predictor, Scene, __version__, evaluate_goal,  # noqa: F401
                      load_scene)

__all__ = ["Model", "Plan", "Planner", "Predictor", "Scene", "evaluate_goal", "load_scene", "__version__"]
