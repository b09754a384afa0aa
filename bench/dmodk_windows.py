#!/usr/bin/env python3
"""Flows on the busiest link of bench/platforms/fat-tree-edr.xml's fat tree (docs/scale.md,
Session 24), routed as SimGrid's FatTreeZone routes them: up by D-mod-K (a leaf's uplink chosen by
the destination's index in its leaf, an aggregation switch's by its leaf's index in its pod), then
down. For direct send, each window of 8 consecutive steps of the compositor's shift schedule
(compositor/transport.cpp: at step s rank r sends to (r + s) mod N) counted as if all ranks were
at the same steps; for radix-k (--radix AxB..), each round's groups (consecutive digits first).
A rank's own link carries at most 8 (direct send) or k - 1 (radix-k) flows each way.

    bench/dmodk_windows.py N [--radix AxB..]
"""
import collections
import sys

LEAF, POD = 18, 18 * 18  # hosts a leaf switch, a pod of 18 leaves (topo_parameters 3;18,18,16)


def route(s, d):
    """The links of s -> d: host uplink, leaf uplink, aggregation up/down, leaf downlink."""
    links = [("host", s, "up")]
    leaf_s, leaf_d = s // LEAF, d // LEAF
    if leaf_s != leaf_d:
        p = d % LEAF
        links.append(("leaf-up", leaf_s, p))
        if s // POD != d // POD:
            q = (d // LEAF) % LEAF
            links.append(("agg-up", (s // POD, p), q))
            links.append(("core-down", (p, q), d // POD))
        links.append(("agg-down", (d // POD, p), leaf_d % LEAF))
    links.append(("host", d, "down"))
    return links


def busiest(pairs):
    load = collections.Counter()
    for s, d in pairs:
        for link in route(s, d):
            load[link] += 1
    return max(load.values()) if load else 0


def direct_send(n, window=8):
    return [busiest([(r, (r + s) % n) for r in range(n) for s in range(s0, min(n, s0 + window))])
            for s0 in range(1, n, window)]


def radix_k(n, factors):
    out, stride = [], 1
    for k in factors:
        pairs = []
        for r in range(n):
            digit = (r // stride) % k
            base = r - digit * stride
            pairs += [(r, base + j * stride) for j in range(k) if j != digit]
        out.append(busiest(pairs))
        stride *= k
    return out


def main():
    args = sys.argv[1:]
    if not args or not args[0].isdigit():
        sys.exit(__doc__)
    n = int(args[0])
    if "--radix" in args:
        factors = [int(f) for f in args[args.index("--radix") + 1].split("x")]
        print(f"radix-k {'x'.join(map(str, factors))} at {n} ranks: the busiest link's flows a "
              f"round {radix_k(n, factors)}")
    else:
        w = direct_send(n)
        print(f"direct send at {n} ranks: the busiest link's flows a window of 8 steps {w} "
              f"(mean {sum(w) / len(w):.2f})")


if __name__ == "__main__":
    main()
