#!/usr/bin/env bash
# Runs macro_benchmark on 1 and 2 ranks (CG + BoomerAMG and MUMPS) and prints the machine
# load before and after, for docs/performance.md (section "Macro scale"). Usage:
# benchmark.sh [build] [cells]
set -euo pipefail
build=${1:-build}
cells=${2:-150}
bin=$build/apps/macro/macro_benchmark
# One thread per rank: OpenBLAS / OpenMP threads oversubscribe the cores otherwise.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 DEAL_II_NUM_THREADS=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=(mpirun --allow-run-as-root -x OMP_NUM_THREADS -x OPENBLAS_NUM_THREADS -x DEAL_II_NUM_THREADS)
for solver in cg distributed; do
  for np in 1 2; do
    echo "== load before: $(cut -d' ' -f1-3 /proc/loadavg)"
    "${mpi[@]}" -np $np "$bin" "$cells" $solver 3
  done
done
echo "== load after: $(cut -d' ' -f1-3 /proc/loadavg)"
