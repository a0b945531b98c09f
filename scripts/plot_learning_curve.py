#!/usr/bin/env python3
"""Plots learning curves from pushgn-train logs as a standalone SVG (no plotting library): the
validation position (cm) and orientation (deg) errors against samples seen, one line per run.

    python3 scripts/plot_learning_curve.py --batch 256 --out docs/performance/learning-curves.svg \
        "general-v2=/work/ckpt/general-v2/train.log" "paper-v2 (interim)=/work/ckpt/paper-v2/seg1.log"

Each log contributes its "validation at step N: loss L, position P cm, orientation O deg" lines
(the trainer's progress output; the loss may be left out); a step counted twice (a resumed run)
keeps its last figure.
"""
import argparse
import re

LINE = re.compile(r"validation at step (\d+):(?: loss [-0-9.e+]+,)? position ([0-9.]+) cm, orientation ([0-9.]+) deg")
COLOURS = ["#2166ac", "#b2182b", "#1b7837", "#762a83"]


def read(path):
    points = {}
    for line in open(path):
        m = LINE.search(line)
        if m:
            points[int(m.group(1))] = (float(m.group(2)), float(m.group(3)))
    return sorted(points.items())


def panel(out, x0, y0, w, h, runs, index, title, batch):
    xmax = max(step for _, pts in runs for step, _ in pts) * batch / 1e6
    ymax = max(v[index] for _, pts in runs for _, v in pts) * 1.1
    out.append('<text x="%d" y="%d" font-size="13">%s</text>' % (x0, y0 - 8, title))
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#999"/>' % (x0, y0, w, h))
    for i in range(6):
        v = ymax * i / 5
        y = y0 + h - v / ymax * h
        out.append('<text x="%d" y="%.1f" text-anchor="end">%.2f</text>' % (x0 - 4, y + 4, v))
        t = xmax * i / 5
        x = x0 + t / xmax * w
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%.1f</text>' % (x, y0 + h + 14, t))
    out.append('<text x="%d" y="%d" text-anchor="middle">samples seen (millions)</text>' % (x0 + w // 2, y0 + h + 30))
    for r, (_, pts) in enumerate(runs):
        path = " ".join("%.1f,%.1f" % (x0 + s * batch / 1e6 / xmax * w, y0 + h - v[index] / ymax * h) for s, v in pts)
        out.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="1.8"/>' % (path, COLOURS[r % 4]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=256, help="graphs per step (the runs' --batch)")
    ap.add_argument("--out", required=True)
    ap.add_argument("runs", nargs="+", help="NAME=train.log")
    a = ap.parse_args()
    runs = []
    for spec in a.runs:
        name, _, path = spec.partition("=")
        pts = read(path)
        if not pts:
            raise SystemExit("%s: no validation lines" % path)
        runs.append((name, pts))
    width, height = 760, 330
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" '
           'font-size="11">' % (width, height), '<rect width="100%" height="100%" fill="white"/>']
    panel(out, 50, 30, 300, 220, runs, 0, "validation position error (cm)", a.batch)
    panel(out, 430, 30, 300, 220, runs, 1, "validation orientation error (deg)", a.batch)
    for r, (name, _) in enumerate(runs):
        x = 50 + r * 370  # two long names to a row
        out.append('<rect x="%d" y="%d" width="12" height="12" fill="%s"/>' % (x, height - 24, COLOURS[r % 4]))
        out.append('<text x="%d" y="%d">%s</text>' % (x + 16, height - 14, name))
    out.append("</svg>")
    open(a.out, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
