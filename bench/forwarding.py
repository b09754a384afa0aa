#!/usr/bin/env python3
"""Brick mode with path forwarding against tile mode at equal samples (issue 17's benchmark).

Renders the default scene (its cloud, 32 paths per pixel) with `clusterlight render --stats` on
2 ranks, and on 3 and 4 ranks oversubscribed on this machine's cores (labelled so), in tile mode
and in brick mode (volume.brick_scattering = "forward"), and prints: the volume pass's time (the
slowest rank's), the rounds, the paths and bytes forwarded per round (summed over the ranks), each
rank's trace and exchange time, and each rank's block of the volume against the whole.

    bench/forwarding.py [--exe build/clusterlight] [--ranks 2 3 4] [--repeat 2] [--set key=value ...]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def render(exe, ranks, mode, settings, folder):
    stats = os.path.join(folder, f"{mode}_{ranks}.json")
    env = dict(os.environ, LP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    cmd = ["mpirun", "-n", str(ranks), exe, "render", "-q", "--mode", mode,
           "-o", os.path.join(folder, f"{mode}_{ranks}.exr"), "--stats", stats]
    for s in settings:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, env=env)
    with open(stats) as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--exe", default="build/clusterlight")
    p.add_argument("--ranks", type=int, nargs="+", default=[2, 3, 4])
    p.add_argument("--repeat", type=int, default=2, help="runs per row (the fastest is kept)")
    p.add_argument("--set", dest="settings", action="append", default=[])
    a = p.parse_args()
    cores = os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as folder:
        whole = render(a.exe, 1, "tiles", a.settings, folder)["per_rank"][0]["volume"]
        whole_voxels = whole["block_voxels"]
        print(f"# forwarding: default scene, {cores} cores, LP_NUM_THREADS=1 per rank; whole volume "
              f"{whole_voxels} voxels ({'×'.join(map(str, whole['block_size']))})\n")
        print("| ranks | tile volume ms | brick volume ms | brick ÷ tile | rounds | paths forwarded "
              "| MB forwarded | largest block ÷ (whole / N) |")
        print("|---|---|---|---|---|---|---|---|")
        detail = []
        for n in a.ranks:
            label = f"{n}" + (" (oversubscribed)" if n > cores else "")
            tile = min((render(a.exe, n, "tiles", a.settings, folder) for _ in range(a.repeat)),
                       key=lambda d: d["first_frame"]["passes_ms"]["volume"])
            brick = min((render(a.exe, n, "bricks", a.settings, folder) for _ in range(a.repeat)),
                        key=lambda d: d["first_frame"]["passes_ms"]["volume"])
            t = tile["first_frame"]["passes_ms"]["volume"]
            b = brick["first_frame"]["passes_ms"]["volume"]
            ranks = brick["per_rank"]
            rounds = ranks[0]["forwarding"]["rounds"]
            sent = sum(r["forwarding"]["per_round"][k]["paths_sent"] for r in ranks
                       for k in range(rounds))
            mb = sum(r["forwarding"]["per_round"][k]["bytes_sent"] for r in ranks
                     for k in range(rounds)) / 1e6
            largest = max(r["volume"]["block_voxels"] for r in ranks)
            print(f"| {label} | {t:.0f} | {b:.0f} | {b / t:.2f} | {rounds} | {sent} | {mb:.1f} | "
                  f"{largest / (whole_voxels / n):.2f} |")
            detail.append((label, ranks, rounds))
        for label, ranks, rounds in detail:
            print(f"\n## {label} ranks, per round (paths sent / bytes sent / trace ms / exchange ms "
                  "per rank)\n")
            print("| round | camera jobs by rank | " + " | ".join(f"rank {r['rank']}" for r in ranks) + " |")
            print("|---|---|" + "---|" * len(ranks))
            for k in range(rounds):
                cells = []
                for r in ranks:
                    x = r["forwarding"]["per_round"][k]
                    cells.append(f"{x['paths_sent']} / {x['bytes_sent']} / {x['trace_ms']:.0f} / "
                                 f"{x['exchange_ms']:.0f}")
                units = "/".join(str(r["forwarding"]["per_round"][k]["camera_units"]) for r in ranks)
                print(f"| {k} | {units} | " + " | ".join(cells) + " |")
            print("\nblocks: " + ", ".join(
                f"rank {r['rank']} {r['volume']['block_voxels']} voxels "
                f"({'×'.join(map(str, r['volume']['block_size']))})" for r in ranks))
            launched = [sum(r["forwarding"]["launched"].values()) for r in ranks]
            ended = [sum(r["forwarding"]["ended_here"].values()) for r in ranks]
            print(f"paths launched {sum(launched)}, ended {sum(ended)} (by rank: ended "
                  f"{ended}), lost {sum(r['forwarding']['lost'] for r in ranks)}")


if __name__ == "__main__":
    sys.exit(main())
