#!/usr/bin/env bash
# CTest smpi.composite_16 (issue 20): the compositor's own code under SimGrid's SMPI on 16
# simulated ranks (scripts/simulate builds build-smpi/ first), every strategy dense, at 10 %
# coverage and with the bricks' footprints, compression on and off: each case's gathered composite must equal the serial one bit
# for bit, and every case must report a positive simulated time.
set -euo pipefail
out=$("$1"/scripts/simulate --ranks 16 --platform fat-tree-edr --check --megapixels 0.25 \
  --coverage dense,sparse,bricks --compress both --strategies direct-send,binary-swap,radix-k,radix-k:4x4,auto \
  --repetitions 1)
echo "$out"
rows=$(grep -c '^| fat-tree-edr | 16 |' <<<"$out" || true)
equal=$(grep '^| fat-tree-edr | 16 |' <<<"$out" | grep -c '| equal |$' || true)
positive=$(grep '^| fat-tree-edr | 16 |' <<<"$out" | awk -F'|' '$8 + 0 > 0' | wc -l)
echo "rows $rows, equal $equal, positive times $positive (want 30 each)"
[[ $rows -eq 30 && $equal -eq 30 && $positive -eq 30 ]]
