#!/usr/bin/env python3
"""Plots candidates/s against batch size from pushgn-bench --json (and, if given, the MuJoCo
per-push time from pushgn-bench-physics --json) as a standalone SVG (no plotting library).

    python3 bench/pushgn_bench_plot.py --bench bench.json [--physics physics.json] \
        [--objects 5] --out docs/performance-candidates.svg
"""
import argparse
import json
import math

SERIES = [  # impl, label, colour
    ("pushgn-int8", "pushgn int8", "#762a83"),
    ("pushgn-bf16", "pushgn bf16", "#1b7837"),
    ("pushgn-fp32", "pushgn fp32", "#2166ac"),
    ("onednn-bf16", "oneDNN bf16 (best thread count)", "#e08214"),
    ("onednn-fp32", "oneDNN fp32 (best thread count)", "#8c510a"),
    ("libtorch", "LibTorch (best thread count)", "#b2182b"),
    ("reference", "pushgn reference forward (Eigen, 1 thread)", "#888888"),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True)
    ap.add_argument("--physics")
    ap.add_argument("--objects", type=int, default=5)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    doc = json.load(open(a.bench))
    rows = [r for r in doc["rows"] if r["objects"] == a.objects]
    series = []
    for impl, label, colour in SERIES:
        pts = sorted((r["batch"], r["candidates_per_s"]) for r in rows if r["impl"] == impl)
        if pts:
            series.append((label, colour, pts, False))
    batches = sorted({r["batch"] for r in rows})
    if a.physics:
        phys = json.load(open(a.physics))
        match = [r for r in phys["rows"] if r["objects"] == a.objects]
        if match:
            ms = match[0]["every_step_ms_per_push"]
            series.append((f"MuJoCo, every step simulated (1 thread, {ms:.1f} ms/push)", "#762a83",
                           [(b, 1000.0 / ms) for b in batches], True))

    w, h, left, right, top, bottom = 760, 460, 80, 20, 40, 150
    xs = [b for _, _, pts, _ in series for b, _ in pts]
    ys = [y for _, _, pts, _ in series for _, y in pts]
    x0, x1 = math.log10(min(xs)) - 0.1, math.log10(max(xs)) + 0.1
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))

    def px(b):
        return left + (math.log10(b) - x0) / (x1 - x0) * (w - left - right)

    def py(v):
        return top + (y1 - math.log10(v)) / (y1 - y0) * (h - top - bottom)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2}" y="20" text-anchor="middle" font-size="14">Push candidates per second, '
           f'{a.objects} objects ({doc["cores"]} cores, {doc["isa"]})</text>']
    for e in range(int(y0), int(y1) + 1):
        y = py(10 ** e)
        out.append(f'<line x1="{left}" x2="{w - right}" y1="{y:.1f}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">1e{e}</text>')
    for b in batches:
        x = px(b)
        out.append(f'<line x1="{x:.1f}" x2="{x:.1f}" y1="{top}" y2="{h - bottom}" stroke="#eee"/>')
        out.append(f'<text x="{x:.1f}" y="{h - bottom + 16}" text-anchor="middle">{b}</text>')
    out.append(f'<text x="{(left + w - right) / 2}" y="{h - bottom + 34}" text-anchor="middle">batch size (candidate pushes per call)</text>')
    out.append(f'<text transform="translate(18 {(top + h - bottom) / 2}) rotate(-90)" text-anchor="middle">candidates / s (log)</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{w - left - right}" height="{h - top - bottom}" fill="none" stroke="#444"/>')
    for i, (label, colour, pts, dashed) in enumerate(series):
        path = " ".join(f"{px(b):.1f},{py(v):.1f}" for b, v in pts)
        dash = ' stroke-dasharray="6 4"' if dashed else ""
        out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>')
        for b, v in pts:
            out.append(f'<circle cx="{px(b):.1f}" cy="{py(v):.1f}" r="3" fill="{colour}"/>')
        ly = h - bottom + 56 + 18 * i
        out.append(f'<line x1="{left}" x2="{left + 30}" y1="{ly - 4}" y2="{ly - 4}" stroke="{colour}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{left + 38}" y="{ly}">{label}</text>')
    out.append("</svg>")
    open(a.out, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
