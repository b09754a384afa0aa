#!/usr/bin/env bash
# CTest smpi.composite_16: the compositor's own code under SimGrid's SMPI on 16 simulated ranks
# (scripts/simulate builds build-smpi/ first), every strategy dense, at 10 % coverage and with the
# bricks' footprints, compression on and off: each case's gathered composite must equal the serial
# one bit for bit, and every case must report a positive simulated time. Then the sparse cases
# compressed again on shared buffers, whose pixels hold nothing and whose encoder works from the
# bands' masks of active pixels (compositor/active_mask.hpp): every rank must send the bytes it sent
# with real pixels (the bytes sent a rank, maximum and mean, row by row). The rows are read from
# composite_scale's JSON lines (--json), not from the table it prints for people.
set -euo pipefail
top=$1
rows=$(mktemp -d)
trap 'rm -rf "$rows"' EXIT
common=(--ranks 16 --platform fat-tree-edr --megapixels 0.25 --repetitions 1
  --strategies direct-send,binary-swap,radix-k,radix-k:4x4,auto)
"$top"/scripts/simulate "${common[@]}" --check --coverage dense,sparse,bricks --compress both \
  --json "$rows/real.json"
"$top"/scripts/simulate "${common[@]}" --shared-buffers --coverage sparse,bricks --compress on \
  --json "$rows/shared.json"
python3 - "$rows/real.json" "$rows/shared.json" <<'PY'
import json, sys
real = [json.loads(l) for l in open(sys.argv[1])]
shared = [json.loads(l) for l in open(sys.argv[2])]
ok = True
def want(cond, what):
    global ok
    print(("ok:   " if cond else "FAIL: ") + what)
    ok = ok and cond
want(len(real) == 30, f"{len(real)} cases with real pixels (want 30)")
want(all(r["ranks"] == 16 for r in real), "every case on 16 ranks")
want(all(r["check"] == "equal" for r in real), "every composite equal to the serial one")
want(all(r["ms"] > 0 for r in real), "every simulated time positive")
key = lambda r: (r["coverage"], r["strategy"])
sent = lambda r: (r["sent_max_bytes"], r["sent_mean_bytes"])
compressed = {key(r): sent(r) for r in real if r["compress"] and r["coverage"] != "dense"}
masked = {key(r): sent(r) for r in shared}
want(len(compressed) == 10 and len(masked) == 10, f"{len(masked)} cases on shared buffers (want 10)")
for k in sorted(compressed):
    want(masked.get(k) == compressed[k],
         f"{k[0]} {k[1]}: sent a rank {compressed[k]} with real pixels, {masked.get(k)} on shared buffers")
sys.exit(0 if ok else 1)
PY
