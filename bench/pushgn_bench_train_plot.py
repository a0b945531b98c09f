#!/usr/bin/env python3
"""Plots training samples/s from pushgn-bench-train --json as a standalone SVG bar chart (no
plotting library): for each box-count group, native fp32 against LibTorch at each thread count,
with each bar's fraction of the FMA peak.

    python3 bench/pushgn_bench_train_plot.py --bench bench-train.json --out docs/performance/train-throughput.svg
"""
import argparse
import json

COLOURS = {"native-fp32": "#2166ac", "native-bf16": "#1b7837", "libtorch": "#b2182b"}


def label(row):
    if row["impl"] == "libtorch":
        return "LibTorch, %d thread%s" % (row["threads"], "" if row["threads"] == 1 else "s")
    return "%s, %d threads" % (row["impl"].replace("native-", "pushgn native "), row["threads"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = [r for r in json.load(open(a.bench))["rows"] if "samples_per_s" in r]  # not the fma-peak rows
    groups = []
    for r in rows:
        if r["objects"] not in groups:
            groups.append(r["objects"])
    width, height, left, top, bottom = 640, 360, 70, 40, 60
    plot_h = height - top - bottom
    ymax = max(r["samples_per_s"] for r in rows) * 1.15
    group_w = (width - left - 20) / len(groups)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" '
           'font-size="12">' % (width, height),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="20" font-size="14">Training throughput, batch %d (pushgn-bench-train)</text>'
           % (left, rows[0]["batch"])]
    step = 10 ** max(0, len(str(int(ymax))) - 1)
    tick = 0
    while tick <= ymax:
        y = top + plot_h - tick / ymax * plot_h
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (left, y, width - 20, y))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%d</text>' % (left - 6, y + 4, tick))
        tick += step
    out.append('<text x="16" y="%d" transform="rotate(-90 16 %d)" text-anchor="middle">samples/s</text>'
               % (top + plot_h // 2, top + plot_h // 2))
    legend = []
    for g, name in enumerate(groups):
        members = [r for r in rows if r["objects"] == name]
        bar_w = group_w * 0.8 / len(members)
        x0 = left + g * group_w + group_w * 0.1
        for i, r in enumerate(members):
            h = r["samples_per_s"] / ymax * plot_h
            x = x0 + i * bar_w
            colour = COLOURS.get(r["impl"], "#666")
            opacity = 1.0 if r["impl"] != "libtorch" or r.get("best_libtorch") else 0.55
            out.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s" fill-opacity="%.2f"/>'
                       % (x + 2, top + plot_h - h, bar_w - 4, h, colour, opacity))
            out.append('<text x="%.1f" y="%.1f" text-anchor="middle">%d</text>'
                       % (x + bar_w / 2, top + plot_h - h - 16, round(r["samples_per_s"])))
            out.append('<text x="%.1f" y="%.1f" text-anchor="middle" fill="#555">%.0f%% peak</text>'
                       % (x + bar_w / 2, top + plot_h - h - 3, 100 * r["peak_fraction"]))
            if (label(r), colour, opacity) not in legend:
                legend.append((label(r), colour, opacity))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s boxes</text>'
                   % (left + g * group_w + group_w / 2, top + plot_h + 18, name))
    for i, (text, colour, opacity) in enumerate(legend):
        x = left + i * 190
        out.append('<rect x="%d" y="%d" width="12" height="12" fill="%s" fill-opacity="%.2f"/>'
                   % (x, height - 22, colour, opacity))
        out.append('<text x="%d" y="%d">%s</text>' % (x + 16, height - 12, text))
    out.append("</svg>")
    open(a.out, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
