#!/usr/bin/env python3
"""Figures over several `pushgn evalplan --json` outputs, as if they were one evaluation.

    python3 scripts/combine_evalplan.py run1.json run2.json ...

Long evaluations are run in chunks of tasks (`--tasks N --first T`, each chunk finishing within
one sitting) and over several seeds; this merges their per-task rows (a task counted once per
(family, seed, task index): a repeated chunk is an error) and prints, per method, the feasible
count, success among feasible tasks with its 95 % Wilson interval (as evalplan computes it),
predicted-but-failed, and planning time mean / median, per seed and over all files.
"""
import json
import math
import statistics
import sys


def wilson(successes, n, z=1.96):
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (centre - half, centre + half)


def summarise(rows, methods):
    feasible = sum(1 for r in rows if r["feasible"])
    lines = [f"  tasks {len(rows)}, feasible {feasible}"]
    for m in methods:
        got = [r[m] for r in rows if m in r]
        ok = sum(1 for r in rows if m in r and r["feasible"] and r[m]["success"])
        lo, hi = wilson(ok, feasible)
        rate = ok / feasible if feasible else float("nan")
        line = f"  {m:10s} success among feasible {ok} / {feasible} = {100 * rate:.1f} % (95 %: {100 * lo:.1f}-{100 * hi:.1f} %)"
        if got and "predicted" in got[0]:
            failed = sum(1 for g in got if g["predicted"] and not g["success"])
            ms = [g["ms"] for g in got]
            line += f", predicted but failed {failed}, plan ms mean {statistics.mean(ms):.1f} median {statistics.median(ms):.1f}"
        lines.append(line)
    return "\n".join(lines)


def main(paths):
    seen, by_seed, methods, family = set(), {}, [], None
    for path in paths:
        with open(path) as f:
            doc = json.load(f)
        if family is not None and doc["family"] != family:
            sys.exit(f"{path}: family {doc['family']}, the others {family}")
        family = doc["family"]
        for m in doc["methods"]:
            if m["method"] not in methods:
                methods.append(m["method"])
        for r in doc["rows"]:
            key = (doc["seed"], r["task"])
            if key in seen:
                sys.exit(f"{path}: task {r['task']} of seed {doc['seed']} is in an earlier file too")
            seen.add(key)
            by_seed.setdefault(doc["seed"], []).append(r)
    every = []
    for seed in sorted(by_seed):
        print(f"{family}, seed {seed}:")
        print(summarise(by_seed[seed], methods))
        every += by_seed[seed]
    if len(by_seed) > 1:
        print(f"{family}, all {len(by_seed)} seeds:")
        print(summarise(every, methods))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
