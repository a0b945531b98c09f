#!/usr/bin/env python3
"""Object-weighted figures over several `pushgn eval --json` outputs (one per dataset shard).

    python3 scripts/combine_eval.py test1.json test2.json ...

Prints, for all objects, 1-5 and 6-10 boxes and each box count: the mean position and
orientation errors, the no-change baseline's, and their ratio (the model card's "relative to the
mean change"), each mean weighted by the objects it is over, as if the files were one evaluation.
"""
import json
import sys


def main(paths):
    groups, pushes = {}, 0
    for path in paths:
        with open(path) as f:
            doc = json.load(f)
        pushes += doc["pushes"]
        for count, g in doc["per_object_count"].items():
            acc = groups.setdefault(int(count), {"n": 0, "p": 0.0, "o": 0.0, "bp": 0.0, "bo": 0.0})
            n = g["objects"]
            acc["n"] += n
            acc["p"] += g["position_error_cm"]["mean"] * n
            acc["o"] += g["orientation_error_deg"]["mean"] * n
            acc["bp"] += g["baseline_no_change"]["position_error_cm"]["mean"] * n
            acc["bo"] += g["baseline_no_change"]["orientation_error_deg"]["mean"] * n
    print("pushes", pushes)

    def show(name, counts):
        chosen = [groups[c] for c in counts if c in groups]
        n = sum(a["n"] for a in chosen)
        if n == 0:
            return
        p, o = sum(a["p"] for a in chosen) / n, sum(a["o"] for a in chosen) / n
        bp, bo = sum(a["bp"] for a in chosen) / n, sum(a["bo"] for a in chosen) / n
        print("%-5s %8d objects: %.3f cm / %.3f = %.1f %%, %.3f deg / %.3f = %.1f %%"
              % (name, n, p, bp, 100 * p / bp, o, bo, 100 * o / bo))

    top = max(groups) if groups else 0
    show("all", range(1, top + 1))
    show("1-5", range(1, 6))
    show("6-10", range(6, 11))
    for c in sorted(groups):
        show(str(c), [c])


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
