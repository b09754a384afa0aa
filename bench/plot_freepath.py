#!/usr/bin/env python3
"""Efficiency of the transmittance estimators against the control cell size (bench/README.md).

Reads bench/results/freepath_transmittance.csv (build/bench/freepath's) and writes
docs/freepath-efficiency.svg: per medium, efficiency per unit time over Woodcock's (log scale)
against the cell size, for residual ratio tracking (at the cost model's rate) and unbiased
raymarching (step one voxel), with the jittered raymarch (biased) and the majorant grid's ratio
tracking as marks at the right. Plain SVG, no plotting library (none in Debian's python3 base).

    bench/plot_freepath.py
"""
import csv
import math
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
COLOURS = ["#1b6ca8", "#d1495b", "#2e8b57", "#6a4c93"]
W, H, LEFT, RIGHT, TOP, BOTTOM = 760, 420, 70, 190, 20, 50


def series():
    """{medium: {label: [(cell, efficiency ÷ woodcock)]}} and {medium: {mark: efficiency}}."""
    rows = list(csv.DictReader(open(ROOT / "bench" / "results" / "freepath_transmittance.csv")))
    woodcock = {r["medium"]: float(r["efficiency_time"]) for r in rows
                if r["estimator"] == "woodcock, ratio"}
    lines, marks = {}, {}
    for r in rows:
        m, est, cell = r["medium"], r["estimator"], r["cell"]
        eff = float(r["efficiency_time"]) / woodcock[m]
        if est == "residual":
            size = int(cell.split(",")[0].split()[0])
            # The first row at a cell size is at the model's rate (the rate rows come after).
            if not any(p[0] == size for p in lines.get(m, {}).get("residual", [])):
                lines.setdefault(m, {}).setdefault("residual", []).append((size, eff))
        elif est == "unbiased raymarch" and "step 1" in cell:
            lines.setdefault(m, {}).setdefault("unbiased raymarch", []).append(
                (int(cell.split(",")[0].split()[0]), eff))
        elif est.startswith("raymarch"):
            marks.setdefault(m, {})["raymarch (biased)"] = eff
    return lines, marks


def main():
    lines, marks = series()
    values = [e for m in lines.values() for s in m.values() for _, e in s]
    values += [e for m in marks.values() for e in m.values()]
    lo = 10 ** math.floor(math.log10(min(values)))
    hi = 10 ** math.ceil(math.log10(max(values)))
    pw, ph = W - LEFT - RIGHT, H - TOP - BOTTOM

    def x(cell):
        return LEFT + pw * math.log2(cell) / 4.0  # 1 … 16 voxels

    def y(e):
        return TOP + ph * (1 - (math.log10(e) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)))

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
           'font-family="sans-serif" font-size="12">', f'<rect width="{W}" height="{H}" fill="white"/>']
    for p in range(int(math.log10(lo)), int(math.log10(hi)) + 1):
        yy = y(10 ** p)
        out.append(f'<line x1="{LEFT}" y1="{yy:.1f}" x2="{LEFT + pw}" y2="{yy:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{LEFT - 6}" y="{yy + 4:.1f}" text-anchor="end">1e{p}</text>')
    for c in (1, 2, 4, 8, 16):
        out.append(f'<text x="{x(c):.1f}" y="{TOP + ph + 18}" text-anchor="middle">{c}</text>')
    out.append(f'<text x="{LEFT + pw / 2}" y="{H - 10}" text-anchor="middle">control cell '
               '(voxels)</text>')
    out.append(f'<text x="14" y="{TOP + ph / 2}" transform="rotate(-90 14 {TOP + ph / 2})" '
               'text-anchor="middle">efficiency per unit time ÷ Woodcock</text>')
    legend = TOP + 10
    for i, medium in enumerate(sorted(lines)):
        colour = COLOURS[i % len(COLOURS)]
        for label, dash in (("residual", "5,4"), ("unbiased raymarch", "")):
            pts = sorted(lines[medium].get(label, []))
            if not pts:
                continue
            path = " ".join(f"{x(c):.1f},{y(e):.1f}" for c, e in pts)
            out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2" '
                       f'stroke-dasharray="{dash}"/>')
        for label, e in marks.get(medium, {}).items():
            out.append(f'<circle cx="{LEFT + pw + 12}" cy="{y(e):.1f}" r="4" fill="{colour}"/>')
        out.append(f'<text x="{LEFT + pw + 24}" y="{legend}" fill="{colour}">{medium}</text>')
        legend += 16
    out.append(f'<text x="{LEFT + pw + 24}" y="{legend + 10}">solid: unbiased raymarch</text>')
    out.append(f'<text x="{LEFT + pw + 24}" y="{legend + 26}">dashed: residual ratio</text>')
    out.append(f'<text x="{LEFT + pw + 24}" y="{legend + 42}">dot: raymarch (biased)</text>')
    out.append("</svg>")
    (ROOT / "docs" / "freepath-efficiency.svg").write_text("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
