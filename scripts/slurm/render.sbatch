#!/usr/bin/env bash
#SBATCH --job-name=clusterlight
#SBATCH --ntasks=2
#SBATCH --output=clusterlight-%j.log
# clusterlight on a Slurm allocation: `clusterlight render` on the job's ranks, rank 0 writing the
# EXR, PNG and stats on the shared file system (the paths as given, from the submit folder).
#
#   sbatch [sbatch options] scripts/slurm/render.sbatch [SCENE.toml] -o OUT.exr [render options]
#
# GPU nodes, one rank per GPU (each rank opens the EGL device of its node-local rank):
#   sbatch --nodes 4 --ntasks-per-node 4 --gpus-per-node 4 scripts/slurm/render.sbatch scene.toml -o out/scene.exr
# CPU-only nodes (llvmpipe), one rank per node with all its cores:
#   sbatch --nodes 8 --ntasks-per-node 1 --cpus-per-task 32 scripts/slurm/render.sbatch scene.toml -o out/scene.exr
#
# CLUSTERLIGHT: the executable (default: build/clusterlight of the submit folder, else the one on
# PATH). LP_NUM_THREADS (llvmpipe's threads a rank) defaults to the task's CPUs. The ranks start
# through Open MPI's mpirun, which takes the allocation's nodes and slots from Slurm; scancel ends
# every rank (SIGTERM), and a rank that is stopped leaves no partial output file.
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
exe=${CLUSTERLIGHT:-}
if [[ -z $exe ]]; then
  if [[ -x build/clusterlight ]]; then exe=$PWD/build/clusterlight; else exe=clusterlight; fi
fi
ranks=${SLURM_NTASKS:?render.sbatch runs under sbatch (no SLURM_NTASKS)}
export LP_NUM_THREADS=${LP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
# Open MPI refuses root without these (container jobs often run as root).
if [[ $(id -u) -eq 0 ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
echo "render.sbatch: job ${SLURM_JOB_ID:-?}, $ranks ranks on ${SLURM_JOB_NODELIST:-?}, LP_NUM_THREADS=$LP_NUM_THREADS"
exec mpirun -n "$ranks" -x LP_NUM_THREADS "$exe" render "$@"
