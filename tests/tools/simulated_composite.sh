#!/usr/bin/env bash
# CTest smpi.composite_16 (issue 20): the compositor's own code under SimGrid's SMPI on 16
# simulated ranks (scripts/simulate builds build-smpi/ first), every strategy dense, at 10 %
# coverage and with the bricks' footprints, compression on and off: each case's gathered composite
# must equal the serial one bit for bit, and every case must report a positive simulated time.
# Then the sparse cases compressed again on shared buffers, whose pixels hold nothing and whose
# encoder works from the bands' masks of active pixels (compositor/active_mask.hpp): every rank must
# send the bytes it sent with real pixels (the MB sent a rank, maximum and mean, row by row).
set -euo pipefail
common=(--ranks 16 --platform fat-tree-edr --megapixels 0.25 --repetitions 1
  --strategies direct-send,binary-swap,radix-k,radix-k:4x4,auto)
out=$("$1"/scripts/simulate "${common[@]}" --check --coverage dense,sparse,bricks --compress both)
echo "$out"
rows=$(grep -c '^| fat-tree-edr | 16 |' <<<"$out" || true)
equal=$(grep '^| fat-tree-edr | 16 |' <<<"$out" | grep -c '| equal |$' || true)
positive=$(grep '^| fat-tree-edr | 16 |' <<<"$out" | awk -F'|' '$8 + 0 > 0' | wc -l)
echo "rows $rows, equal $equal, positive times $positive (want 30 each)"
[[ $rows -eq 30 && $equal -eq 30 && $positive -eq 30 ]]
shared=$("$1"/scripts/simulate "${common[@]}" --shared-buffers --coverage sparse,bricks --compress on)
echo "$shared"
sent() { grep '^| fat-tree-edr | 16 |' | awk -F'|' '$7 ~ /on/ && $5 !~ /dense/ { print $5 $6 $9 $10 }'; }
real=$(sent <<<"$out")
masked=$(sent <<<"$shared")
echo "MB sent a rank with real pixels:"$'\n'"$real"$'\n'"on shared buffers:"$'\n'"$masked"
[[ $(wc -l <<<"$real") -eq 10 && "$real" == "$masked" ]]
