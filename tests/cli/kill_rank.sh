#!/usr/bin/env bash
# A rank that dies mid-render: start a long render on 2 ranks, SIGKILL rank 1 once it is rendering,
# and check that the job ends within 10 s of the kill, with a non-zero status, a message naming the
# lost rank, and no output file left behind.
#   kill_rank.sh MPIEXEC CLUSTERLIGHT OUT_PREFIX [MODE]
# MODE bricks: in brick mode, rank 1 killed while paths are forwarded between the bricks in rounds.
set -u
mpiexec=$1 exe=$2 out=$3 mode=${4:-tiles}
rm -f "$out.exr" "$out.png" "$out.log"
# Long enough that rank 1 is still tracing paths when it is killed (minutes of work).
"$mpiexec" -n 2 "$exe" render --mode "$mode" --set volume.samples=65536 -o "$out.exr" >"$out.log" 2>&1 &
job=$!

# Rank 0's volume progress line: samples per pixel (tile mode), camera jobs per round (bricks).
progress="samples per pixel|camera jobs launched"
# Rank 1: the clusterlight process whose environment says so (Open MPI sets OMPI_COMM_WORLD_RANK).
rank1=""
for _ in $(seq 1 600); do  # up to 60 s: the start-up of 2 ranks on a loaded CI machine
  for pid in $(pgrep -f -- "-o $out.exr"); do  # this test's job only (CTest runs others)
    if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then
      rank1=$pid
    fi
  done
  # Rendering: rank 0 has logged its volume progress (the scene is loaded, GL is up).
  [[ -n $rank1 ]] && grep -Eq "$progress" "$out.log" && break
  sleep 0.1
done
if [[ -z $rank1 ]] || ! grep -Eq "$progress" "$out.log"; then
  echo "FAIL: rank 1 not found rendering"; cat "$out.log"; kill -9 $job; exit 1
fi
kill -9 "$rank1"
killed=$(date +%s.%N)
wait $job
status=$?
ended=$(date +%s.%N)
seconds=$(echo "$ended - $killed" | bc)
echo "killed rank 1 (pid $rank1); the job ended $seconds s later with status $status"
cat "$out.log" | tail -20
fail=0
[[ $status -ne 0 ]] || { echo "FAIL: exit status 0"; fail=1; }
(($(echo "$seconds < 10" | bc))) || { echo "FAIL: took $seconds s"; fail=1; }
grep -Eq "rank 1( |,|:)" "$out.log" || { echo "FAIL: no message names rank 1"; fail=1; }
for f in "$out.exr" "$out.png"; do [[ -e $f ]] && { echo "FAIL: $f left behind"; fail=1; }; done
ls "$(dirname "$out")" | grep -q "$(basename "$out").*tmp" && { echo "FAIL: a temporary file left"; fail=1; }
exit $fail
