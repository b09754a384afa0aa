#!/usr/bin/env python3
"""Summarises bench/ao_quality's output (its stdout, saved to a file) per scene and R: the issue-19
criteria and the thesis claims, as markdown tables (docs/ao.md).
  bench/ao_summary.py ao_quality.log"""
import sys
from collections import defaultdict

rows = {}
transfers = {}
for line in open(sys.argv[1]):
    if not line.startswith("| "):
        continue
    c = [x.strip() for x in line.strip().strip("|").split("|")]
    if len(c) == 13 and c[4].isdigit():
        scene, radius, setting, method, n = c[0], float(c[1]), c[2], c[3], int(c[4])
        rows[(scene, radius, setting, method, n)] = {
            "fetches": int(c[5]), "ms": float(c[6]), "rmse": float(c[7]), "p99": float(c[8]),
            "mean": float(c[9]), "rmseV": float(c[10])}
    elif len(c) == 5 and c[3] in ("obscurance", "interreflection", "multibounce"):
        try:
            transfers[(c[0], float(c[1]), c[2], c[3])] = float(c[4])
        except ValueError:
            pass

scenes = []
for k in rows:
    if (k[0], k[1]) not in scenes:
        scenes.append((k[0], k[1]))


def get(scene, r, setting, method, n, field="rmse"):
    v = rows.get((scene, r, setting, method, n))
    return v[field] if v else float("nan")


def falls(values):
    return all(b <= a for a, b in zip(values, values[1:]))


print("| scene | R | importance raw N=16: RMSE 1 layer | 2 layers | ratio | pipeline 1 layer | 2 layers "
      "| ratio | p99 (raw, 2 layers) | p99 (pipeline, 2 layers) | mean error (raw, 2 layers) "
      "| raw 2 layers N=4→32 | falls |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for scene, r in scenes:
    a, b = get(scene, r, "raw", "importance", 16), get(scene, r, "raw+layer2", "importance", 16)
    pa, pb = get(scene, r, "pipeline", "importance", 16), get(scene, r, "pipeline+layer2", "importance", 16)
    seq = [get(scene, r, "raw+layer2", "importance", n) for n in (4, 8, 16, 32)]
    print(f"| {scene} | {r:g} | {a:.4f} | {b:.4f} | {b / a:.2f} | {pa:.4f} | {pb:.4f} | {pb / pa:.2f} "
          f"| {get(scene, r, 'raw+layer2', 'importance', 16, 'p99'):.3f} "
          f"| {get(scene, r, 'pipeline+layer2', 'importance', 16, 'p99'):.3f} "
          f"| {get(scene, r, 'raw+layer2', 'importance', 16, 'mean'):+.4f} "
          f"| {' / '.join(f'{v:.4f}' for v in seq)} | {'yes' if falls(seq) else 'no'} |")

print()
print("| scene | R | GTAO raw vs O_ref N=4/8/16/32 | non-increasing | vs V_ref | non-increasing "
      "| pipeline vs V_ref | non-increasing |")
print("|---|---|---|---|---|---|---|---|")
for scene, r in scenes:
    o = [get(scene, r, "raw", "gtao", n) for n in (4, 8, 16, 32)]
    v = [get(scene, r, "raw", "gtao", n, "rmseV") for n in (4, 8, 16, 32)]
    pv = [get(scene, r, "pipeline", "gtao", n, "rmseV") for n in (4, 8, 16, 32)]
    print(f"| {scene} | {r:g} | {' / '.join(f'{x:.4f}' for x in o)} | {'yes' if falls(o) else 'no'} "
          f"| {' / '.join(f'{x:.4f}' for x in v)} | {'yes' if falls(v) else 'no'} "
          f"| {' / '.join(f'{x:.4f}' for x in pv)} | {'yes' if falls(pv) else 'no'} |")

print()
print("| scene | R | 2.1 importance < uniform, raw N=4/8/16 vs O_ref: one layer | holds | two layers "
      "| holds | 2.2 vao-slope < vao, raw N=16 vs V_ref: one layer | two layers | holds (both) "
      "| 2.3 interreflection < obscurance (importance N=16, T) | holds |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for scene, r in scenes:
    cells = []
    for setting in ("raw", "raw+layer2"):
        imp = [get(scene, r, setting, "importance", n) for n in (4, 8, 16)]
        uni = [get(scene, r, setting, "uniform", n) for n in (4, 8, 16)]
        cells.append((" / ".join(f"{i:.4f}<{u:.4f}" for i, u in zip(imp, uni)),
                      all(i < u for i, u in zip(imp, uni))))
    vc = get(scene, r, "raw", "vao", 16, "rmseV")
    vs1, vs2 = (get(scene, r, st, "vao-slope", 16, "rmseV") for st in ("raw", "raw+layer2"))
    ti = transfers.get((scene, r, "importance", "interreflection"), float("nan"))
    to = transfers.get((scene, r, "importance", "obscurance"), float("nan"))
    print(f"| {scene} | {r:g} | {cells[0][0]} | {'yes' if cells[0][1] else 'no'} | {cells[1][0]} "
          f"| {'yes' if cells[1][1] else 'no'} | {vs1:.4f} < {vc:.4f} | {vs2:.4f} < {vc:.4f} "
          f"| {'yes' if vs1 < vc and vs2 < vc else ('one layer only' if vs1 < vc else ('two layers only' if vs2 < vc else 'no'))} "
          f"| {ti:.4f} < {to:.4f} | {'yes' if ti < to else 'no'} |")
