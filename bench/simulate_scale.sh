#!/usr/bin/env bash
# The scaling runs of docs/scale.md (issue 20): scripts/simulate on every platform of
# bench/platforms/, shared buffers and charged kernels, one table a case into
# bench/results/scale/<platform>.md (the rows as composite_scale prints them, a header a run with
# its wall time). Hours on two cores at the largest counts; each case can be run alone:
#   bench/simulate_scale.sh [CASE...]   (fat-tree-4, fat-tree-64, fat-tree-sparse,
#   fat-tree-sparse-direct, fat-tree-sparse-auto, fat-tree-sparse-64, bgp, sva)
set -uo pipefail
cd "$(dirname "$0")/.."
out=bench/results/scale
mkdir -p "$out"
run() {  # platform ranks args...
  local platform=$1 ranks=$2
  shift 2
  local start=$SECONDS
  {
    echo "<!-- scripts/simulate --ranks $ranks --platform $platform --shared-buffers $*; $(date -u +%F) -->"
    scripts/simulate --ranks "$ranks" --platform "$platform" --shared-buffers --repetitions 1 "$@" 2>&1 |
      grep -F "| $platform |" || echo "<!-- failed -->"
    echo "<!-- wall $((SECONDS - start)) s -->"
  } >>"$out/$platform.md"
}
cases=("$@")
((${#cases[@]})) || cases=(fat-tree-4 sva fat-tree-sparse fat-tree-64 bgp)

for c in "${cases[@]}"; do
  case $c in
    fat-tree-4)
      # Direct send to 256 ranks (at 384 a run took over 30 minutes); counts that fill leaf switches
      # partly (24, 48, 96) beside the powers of two.
      for n in 2 8 24 32 48 96 128 256; do
        run fat-tree-edr $n --huge-pages --megapixels 4 --compress off --strategies binary-swap,radix-k,direct-send,auto
      done
      for n in 384 512 1024 2048 4096; do
        run fat-tree-edr $n --huge-pages --megapixels 4 --compress off --strategies binary-swap,radix-k,auto
      done ;;
    fat-tree-64)
      for n in 2 8 32 128 512 1024 2048 4096; do
        run fat-tree-edr $n --megapixels 64 --compress off --strategies binary-swap,radix-k,auto
      done ;;
    fat-tree-sparse)
      # 10 % squares, compressed: faithful on shared buffers since the bands carry masks of their
      # active pixels (compositor/active_mask.hpp). `auto`'s rows in a case of their own.
      for n in 2 8 32 128 256; do
        run fat-tree-edr $n --huge-pages --megapixels 4 --coverage sparse --compress on --strategies binary-swap,radix-k,direct-send
      done
      run fat-tree-edr 512 --huge-pages --megapixels 4 --coverage sparse --compress on --strategies binary-swap,radix-k
      # From 1024 every send rendezvous: SimGrid's detached small sends cost it time quadratic in
      # their number (scripts/simulate --rendezvous; 4096 ranks in 3.6 minutes, docs/scale.md).
      for n in 1024 2048 4096; do
        run fat-tree-edr $n --rendezvous --huge-pages --megapixels 4 --coverage sparse --compress on --strategies binary-swap,radix-k
      done ;;
    fat-tree-sparse-direct)
      # Direct send at 512 ranks, auto's pick there: 7.5 minutes with every send rendezvous (with
      # detached sends a run was stopped after 65), which reads direct send about 15 % faster.
      run fat-tree-edr 512 --rendezvous --huge-pages --megapixels 4 --coverage sparse --compress on --strategies direct-send ;;
    fat-tree-sparse-auto)
      # (Past 256 ranks auto's picks are direct send at 512, the fat-tree-sparse-direct case, and
      # the radix-k rows above from 1024: composite_scale --model-ranks N.)
      for n in 2 8 32 128 256; do
        run fat-tree-edr $n --huge-pages --megapixels 4 --coverage sparse --compress on --strategies auto
      done ;;
    fat-tree-sparse-64)
      # (Past 256 ranks `auto` plans direct send, not simulated here: composite_scale
      # --model-ranks N.)
      for n in 32 256; do
        run fat-tree-edr $n --huge-pages --megapixels 64 --coverage sparse --compress on --strategies direct-send,binary-swap,radix-k,auto
      done
      run fat-tree-edr 1024 --huge-pages --megapixels 64 --coverage sparse --compress on --strategies binary-swap,radix-k
      run fat-tree-edr 4096 --rendezvous --huge-pages --megapixels 64 --coverage sparse --compress on --strategies radix-k,binary-swap ;;
    bgp)
      for n in 4096 8192 16384 32768; do
        run bgp-torus $n --megapixels 64 --compress off --strategies binary-swap,radix-k
      done ;;
    sva)
      for n in 2 8 32 128; do
        run hp-sva $n --megapixels 4 --compress off --strategies binary-swap,radix-k,direct-send,auto
      done ;;
    *) echo "bench/simulate_scale.sh: unknown case $c" >&2; exit 2 ;;
  esac
done
