#!/usr/bin/env python3
"""Log-log plots of simulated compositing time against ranks (docs/scale.md, issue 20).

Reads the table rows of bench/results/scale/<platform>.md (as bench/simulate_scale.sh wrote
them) and writes docs/scale-<platform>.svg: one line per (image, coverage, strategy kind: the
fastest of its plans at each count), the cost model's prediction dashed beside each (its most
refined figure the run printed). Plain SVG, no plotting library (none in Debian's python3 base).
With --table, prints the rows as docs/scale.md's tables instead (the last run of each case,
sorted), with the fastest strategy at each count marked and auto's choice checked.

    bench/plot_scale.py [--table] [PLATFORM...]
"""
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
COLOURS = ["#1b6ca8", "#d1495b", "#2e8b57", "#edae49", "#6a4c93", "#00798c", "#8d5a97", "#444444"]


def cells_of(platform):
    path = ROOT / "bench" / "results" / "scale" / f"{platform}.md"
    for line in path.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 12 and cells[0] == platform:
            yield cells


def table(platform):
    """Markdown: ranks, image, coverage, strategy, compress, ms, model, error, MB a rank."""
    last = {}
    for c in cells_of(platform):
        last[(int(c[1]), float(c[2]), c[3], c[4], c[5])] = c
    print(f"| ranks | MP | coverage | strategy | compress | simulated ms | frames/s | model ms | "
          f"model error | MB sent/rank | fastest |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    groups = {}
    for key, c in last.items():
        groups.setdefault(key[:3] + (key[4],), []).append(c)
    for key in sorted(groups):
        group = groups[key]
        named = [c for c in group if not c[4].startswith("auto")]
        best = min(float(c[6]) for c in named) if named else None
        for c in sorted(group, key=lambda c: c[4]):
            ms = float(c[6])
            mark = ""
            if best:
                mark = "fastest" if not c[4].startswith("auto") and ms == best else f"{ms / best:.2f}× fastest"
            print(f"| {c[1]} | {c[2]} | {c[3]} | {c[4]} | {c[5]} | {ms:.2f} | {1000 / ms:.0f} | {c[9]} | "
                  f"{c[10]} | {c[7]} | {mark} |")


def refined_models(platform):
    """The later models' figures a run printed beside the plain one, by (ranks, MP, coverage,
    plan): the link-sharing model's rows (10 cells, the torus) and the models evaluated alone
    (`composite_scale --model-ranks`: a row whose simulated time is 0 — the active-bounds model
    with link sharing and the encoder's cost), the latter preferred."""
    path = ROOT / "bench" / "results" / "scale" / f"{platform}.md"
    sharing, alone = {}, {}
    for line in path.read_text().splitlines():
        c = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(c) == 10 and c[0] == platform:
            sharing[(int(c[1]), c[2], c[3], c[4].removeprefix("auto: "))] = float(c[8])
        elif len(c) == 12 and c[0] == platform and float(c[6]) == 0.0:
            alone[(int(c[1]), c[2], c[3], c[4].removeprefix("auto: "))] = float(c[9])
    return {**sharing, **alone}


def rows(platform):
    """(ranks, label, ms, model ms) for every simulated row of the platform's results, the model
    the most refined one printed for that case."""
    out = []
    refined = refined_models(platform)
    for cells in cells_of(platform):
        ranks, mp, coverage, plan, compress = int(cells[1]), cells[2], cells[3], cells[4], cells[5]
        if float(cells[6]) <= 0.0:
            continue  # a model evaluated alone, no simulation
        kind = plan.split()[0]
        label = f"{mp} MP {coverage} {kind}" + (" rle" if compress == "on" else "")
        model = refined.get((ranks, mp, coverage, plan.removeprefix("auto: ")), float(cells[9]))
        out.append((ranks, label, float(cells[6]), model))
    return out


def plot(platform):
    data = rows(platform)
    if not data:
        return None
    series = {}
    for ranks, label, ms, model in data:
        # Of a kind's plans at one count (radix-k's factors), the fastest.
        points = series.setdefault(label, {})
        if ranks not in points or ms < points[ranks][0]:
            points[ranks] = (ms, model)
    xs = [r for r, *_ in data]
    ys = [v for *_, ms, model in data for v in (ms, model) if v > 0]
    x0, x1 = math.log2(min(xs)), math.log2(max(xs))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    if x1 == x0:
        x1 = x0 + 1
    if y1 == y0:
        y1 = y0 + 1
    W, H, L, R, T, B = 760, 460, 70, 230, 30, 50

    def px(r):
        return L + (math.log2(r) - x0) / (x1 - x0) * (W - L - R)

    def py(v):
        return H - B - (math.log10(v) - y0) / (y1 - y0) * (H - T - B)

    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{L}" y="18" font-size="14">{platform}: simulated compositing time (solid) and the cost model (dashed: its most refined figure)</text>']
    for e in range(int(x0), int(x1) + 1):
        x = px(2 ** e)
        svg.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#ddd"/>')
        svg.append(f'<text x="{x:.1f}" y="{H - B + 16}" text-anchor="middle">{2 ** e}</text>')
    for e in range(y0, y1 + 1):
        y = py(10 ** e)
        svg.append(f'<line x1="{L}" y1="{y:.1f}" x2="{W - R}" y2="{y:.1f}" stroke="#ddd"/>')
        svg.append(f'<text x="{L - 6}" y="{y + 4:.1f}" text-anchor="end">{10.0 ** e:g} ms</text>')
    svg.append(f'<text x="{(L + W - R) / 2:.0f}" y="{H - 12}" text-anchor="middle">ranks</text>')
    for i, (label, points) in enumerate(sorted(series.items())):
        colour = COLOURS[i % len(COLOURS)]
        pts = sorted(points.items())
        for which, dash in ((0, ""), (1, ' stroke-dasharray="5,4"')):
            path = " ".join(f"{px(r):.1f},{py(v[which]):.1f}" for r, v in pts if v[which] > 0)
            svg.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>')
        for r, v in pts:
            svg.append(f'<circle cx="{px(r):.1f}" cy="{py(v[0]):.1f}" r="3" fill="{colour}"/>')
        y = T + 16 * i + 10
        svg.append(f'<line x1="{W - R + 12}" y1="{y}" x2="{W - R + 32}" y2="{y}" stroke="{colour}" stroke-width="2"/>')
        svg.append(f'<text x="{W - R + 38}" y="{y + 4}">{label}</text>')
    svg.append("</svg>")
    target = ROOT / "docs" / f"scale-{platform}.svg"
    target.write_text("\n".join(svg) + "\n")
    return target


def main():
    args = sys.argv[1:]
    as_table = "--table" in args
    args = [a for a in args if a != "--table"]
    platforms = args or sorted(p.stem for p in (ROOT / "bench" / "results" / "scale").glob("*.md"))
    for platform in platforms:
        if as_table:
            print(f"\n{platform}:\n")
            table(platform)
            continue
        target = plot(platform)
        print(f"{platform}: {target or 'no rows'}")


if __name__ == "__main__":
    main()
