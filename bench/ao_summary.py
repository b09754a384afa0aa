#!/usr/bin/env python3
"""Summarises bench/ao_quality's output (its stdout, saved to a file) per scene and R: the issue-19
criteria against the first round's estimator and the thesis claims, as markdown tables (docs/ao.md).
The first round's rows (one depth layer, one test a direction, 4×4 interleave and 5×5 blur) come
from a CSV of an earlier run, bench/results/ao_quality_first_round.csv.
  bench/ao_summary.py ao_quality.log [first_round.csv]"""
import csv
import os
import sys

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

first = {}
first_path = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "results", "ao_quality_first_round.csv")
for r in csv.DictReader(open(first_path)):
    first[(r["scene"], float(r["radius"]), r["setting"], r["method"], int(r["samples"]))] = {
        "rmse": float(r["rmse_ao"]), "ms": float(r["ms"])}

scenes = []
for k in rows:
    if (k[0], k[1]) not in scenes:
        scenes.append((k[0], k[1]))


def get(scene, r, setting, method, n, field="rmse"):
    v = rows.get((scene, r, setting, method, n))
    return v[field] if v else float("nan")


def falls(values):
    return all(b <= a for a, b in zip(values, values[1:]))


DEFAULTS, RAW = "pipeline+layer2+march", "raw+layer2+march"
print("| scene | R | first round N=16: raw | pipeline | the defaults N=16: RMSE | ratio to the first "
      "round's pipeline | p99 | mean error | raw, two layers + march: RMSE | ratio | N=4→32 | falls "
      "| raw, two layers, one test a direction: ratio |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
met = {"ratio": 0, "p99": 0, "raw ratio": 0, "falls": 0}
for scene, r in scenes:
    fr = first.get((scene, r, "raw", "importance", 16), {"rmse": float("nan")})["rmse"]
    fp = first.get((scene, r, "pipeline", "importance", 16), {"rmse": float("nan")})["rmse"]
    d = get(scene, r, DEFAULTS, "importance", 16)
    raw = get(scene, r, RAW, "importance", 16)
    seq = [get(scene, r, RAW, "importance", n) for n in (4, 8, 16, 32)]
    p99 = get(scene, r, DEFAULTS, "importance", 16, "p99")
    layer2 = get(scene, r, "raw+layer2", "importance", 16)
    met["ratio"] += d / fp <= 0.7
    met["p99"] += p99 <= 0.10
    met["raw ratio"] += raw / fr <= 0.7
    met["falls"] += falls(seq)
    print(f"| {scene} | {r:g} | {fr:.4f} | {fp:.4f} | {d:.4f} | {d / fp:.2f} | {p99:.3f} "
          f"| {get(scene, r, DEFAULTS, 'importance', 16, 'mean'):+.4f} | {raw:.4f} | {raw / fr:.2f} "
          f"| {' / '.join(f'{v:.4f}' for v in seq)} | {'yes' if falls(seq) else 'no'} "
          f"| {layer2 / fr:.2f} |")
print(f"\nOf {len(scenes)} rows: the defaults at most 0.7× the first round's pipeline on {met['ratio']}, "
      f"p99 ≤ 0.10 on {met['p99']}; raw at most 0.7× the first round's raw on {met['raw ratio']}, "
      f"falling from N = 4 to 32 on {met['falls']}.")
ms = [(get(s, r, DEFAULTS, "importance", 16, "ms"),
       first.get((s, r, "pipeline", "importance", 16), {"ms": float("nan")})["ms"],
       get(s, r, "pipeline", "importance", 16, "ms")) for s, r in scenes]
print("AO pass at N = 16 (ambient and blur), median over the rows: the defaults "
      f"{sorted(m[0] for m in ms)[len(ms) // 2]:.1f} ms; one layer, one test a direction with "
      f"this run's interleave and blur {sorted(m[2] for m in ms)[len(ms) // 2]:.1f} ms; the first "
      f"round's pipeline in its own run {sorted(m[1] for m in ms)[len(ms) // 2]:.1f} ms.")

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
print("| scene | R | 2.1 importance < uniform, raw N=4/8/16 vs O_ref: one layer | holds | two layers + march "
      "| holds | 2.2 vao-slope < vao, raw N=16 vs V_ref: one layer | two layers | holds (both) "
      "| 2.3 interreflection < obscurance (importance N=16, T) | holds |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for scene, r in scenes:
    cells = []
    for setting in ("raw", RAW):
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
