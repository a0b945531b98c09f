#!/usr/bin/env python3
"""Plans "the brown box right of the orange box, nothing else disturbed" with the default model.

    PYTHONPATH=build/python python3 examples/plan_push.py [OUT.svg]

Prints the push to execute and writes a top-down picture of the plan (default: plan_push.svg).
"""
import sys

import pushgn

model = pushgn.Model.load("weights/pushgn-general-v3.pgnw")
scene = pushgn.load_scene("examples/five_boxes.json")
plan = pushgn.Planner(model).plan(scene, "right_of(brown_box, orange_box)", max_pushes=3, seed=1)
print("goal reached (predicted):", plan.satisfied, f"in {plan.time_ms['total']:.1f} ms")
for i, push in enumerate(plan.pushes, 1):
    d, e = push["direction"], push["endpoint"]
    print(f"push {i}: {scene.names[push['target']]} along ({d[0]:.3f}, {d[1]:.3f}) to "
          f"({e[0]:.3f}, {e[1]:.3f}, {e[2]:.3f}), {100 * push['length']:.1f} cm")
for relation in plan.result["relations"]:
    print(f"relation holds: {relation['holds']}, margin {relation['margin']:.2f}")
out = sys.argv[1] if len(sys.argv) > 1 else "plan_push.svg"
with open(out, "w") as f:
    f.write(plan.to_svg())
print("picture written to", out)
