# Sourced by the scripts: what mpirun needs on this kind of machine.
# Open MPI refuses root without these two (our CI and dev machines run as root).
if [[ $(id -u) -eq 0 ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
# More ranks than cores is fine for tests and demos.
export OMPI_MCA_rmaps_base_oversubscribe=1
