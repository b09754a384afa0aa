#!/usr/bin/env bash
# CTest slurm.render: scripts/slurm/render.sbatch on a real single-node Slurm that this test starts
# itself (Debian's slurm-wlm and munge: munged, slurmctld and slurmd of its own, on loopback ports
# it finds free, every file in a folder of its own). Then:
#  1. `sbatch --wait` a 2-rank render: the EXR must equal mpirun's bit for bit;
#  2. a long render cancelled mid-render with scancel: every rank must end and no output file,
#     whole or partial, may be left.
#   tests/slurm/slurm_test.sh SOURCE_DIR CLUSTERLIGHT EXR_EQUAL
set -euo pipefail
top=$1 exe=$2 exr_equal=$3
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$tool" >/dev/null || { echo "slurm_test: $tool is missing (scripts/deps installs slurm-wlm and munge)"; exit 1; }
done
if [[ $(id -u) -ne 0 ]]; then
  echo "slurm_test: SKIPPED: slurmd and munged of the test's own need root"
  exit 77
fi
source "$top/scripts/env.sh"
start=$(date +%s)
work=$(mktemp -d)
chmod 700 "$work"
mkdir -p "$work/state" "$work/spool" "$work/log" "$work/out"
stop() {
  scancel --quiet --full --signal=KILL "--user=$(id -un)" 2>/dev/null || true
  for d in slurmd slurmctld munged; do
    [[ -f $work/$d.pid ]] && kill "$(cat "$work/$d.pid")" 2>/dev/null || true
  done
  sleep 1
  rm -rf "$work"
}
trap stop EXIT
fail() {
  echo "slurm_test: FAILED: $*"
  for f in "$work"/log/*.log "$work"/out/*.log; do [[ -f $f ]] && { echo "--- $f"; tail -n 20 "$f"; }; done
  exit 1
}
# Waits (0.5 s steps, at most $1 s) until the command after it succeeds.
wait_for() {
  local limit=$1; shift
  for ((i = 0; i < limit * 2; ++i)); do "$@" && return 0; sleep 0.5; done
  return 1
}

cp /etc/munge/munge.key "$work/munge.key"
chmod 600 "$work/munge.key"
munged --force --socket="$work/munge.sock" --key-file="$work/munge.key" \
  --log-file="$work/log/munged.log" --pid-file="$work/munged.pid" --seed-file="$work/munged.seed"
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)
cat >"$work/slurm.conf" <<CONF
ClusterName=clusterlight-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.sock
CredType=cred/munge
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
KillWait=10
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -c -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
idle() { sinfo -h -o %t | grep -q idle; }
wait_for 60 idle || fail "the node did not come up"
echo "slurm_test: slurmctld on 127.0.0.1:$ctld_port, slurmd on :$slurmd_port, node $node idle after $(($(date +%s) - start)) s"

# 1. A 2-rank render through the job script, against mpirun's.
cd "$work/out"
size=(--set image.width=320 --set image.height=180)
CLUSTERLIGHT=$exe sbatch --wait --ntasks 2 -o "$work/out/job-%j.log" "$top/scripts/slurm/render.sbatch" \
  -q -o "$work/out/slurm.exr" "${size[@]}" >/dev/null || fail "the job failed"
[[ -f $work/out/slurm.exr ]] || fail "the job wrote no EXR"
LP_NUM_THREADS=1 mpirun -n 2 "$exe" render -q -o "$work/out/mpirun.exr" "${size[@]}" || fail "mpirun's render failed"
"$exr_equal" "$work/out/slurm.exr" "$work/out/mpirun.exr" || fail "the job's EXR differs from mpirun's"
echo "slurm_test: sbatch --wait, 2 ranks: the EXR equals mpirun's ($(($(date +%s) - start)) s)"

# 2. scancel mid-render: every rank ends, nothing is left in the output folder.
mkdir -p "$work/out/cancel"
job=$(CLUSTERLIGHT=$exe sbatch --parsable --ntasks 2 -o "$work/out/cancel.log" \
  "$top/scripts/slurm/render.sbatch" -o "$work/out/cancel/long.exr" --set volume.samples=65536)
# (Functions, not `sh -c`: pgrep -f would find the pattern in the shell's own command line.)
ranks() { pgrep -f -- "$exe render -o $work/out/cancel/long.exr" | wc -l; }
started() { (($(ranks) >= 2)); }
ended() { (($(ranks) == 0)); }
gone() { [[ -z $(squeue -h -j "$job" 2>/dev/null) ]]; }
wait_for 60 started || fail "the long job's ranks did not start"
sleep 3
[[ $(squeue -h -j "$job" -o %T) == RUNNING ]] || fail "job $job is not running"
scancel "$job"
wait_for 60 gone || fail "job $job did not end"
wait_for 30 ended || fail "ranks of job $job are still running: $(ranks)"
left=$(ls -A "$work/out/cancel")
[[ -z $left ]] || fail "files left after scancel: $left"
echo "slurm_test: scancel mid-render: every rank ended, no file left ($(($(date +%s) - start)) s in all)"
