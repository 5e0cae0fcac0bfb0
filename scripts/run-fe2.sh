#!/usr/bin/env bash
# The main job: installs the dependencies, builds, runs the pure-DEM reference of the specimen
# if it is not there yet (scripts/run-biaxial.sh's run, output/dem_biaxial), then the FE2 run of
# the same specimen on its shipped default input (apps/fe2/fe2_biaxial.prm) on 2 MPI ranks, and
# draws and tabulates the comparison.
#
# Usage: scripts/run-fe2.sh [file.prm] [fe2_biaxial options, e.g. --overwrite or --restart]
#   COSMIC_RANKS (default 2) sets the number of MPI ranks.
# Results: output/fe2_biaxial/ (or the prm's 'Output/Directory'): response.csv, newton.csv,
# fe2.pvd, comparison.png, comparison.md, maps.png (at -eps22 = 3 %, beside the DEM's grain
# rotation and the REV study's couple stress, output/rev_study); see docs/fe2.md. If FE2 stops
# early, the comparison of its converged steps is still drawn, and the script exits with FE2's
# status.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
prm=apps/fe2/fe2_biaxial.prm
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then prm="$1"; shift; fi
dem_out=output/dem_biaxial
if [ ! -f "$dem_out/response.csv" ]; then
  echo "== The pure-DEM reference ($dem_out) is missing: running it first (about 4 min)"
  build/apps/dem/dem_biaxial apps/dem/dem_biaxial.prm
  /usr/bin/python3 scripts/plot_response.py "$dem_out" -o "$dem_out/response.png"
fi
rev_out=output/rev_study
if [ ! -f "$rev_out/rev_5.csv" ]; then
  echo "== The REV study of the pure-DEM run ($rev_out, for the couple-stress map): a few seconds"
  build/apps/rev/rev_study --input "$dem_out" --output "$rev_out" --overwrite
fi
mpi=(mpirun -np "${COSMIC_RANKS:-2}")
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
[ "${COSMIC_RANKS:-2}" -gt "$(nproc)" ] && mpi+=(--oversubscribe)
# Open MPI binds a run of 1 or 2 ranks to one core per rank: one rank with 'Dem rev/Threads'
# above 1 would run all its threads on one core.
[ "${COSMIC_RANKS:-2}" = 1 ] && mpi+=(--bind-to none)
# Ctrl-C: the ranks finish their load step and write a checkpoint (continue with --restart).
# mpirun runs in its own process group (setsid), so that the terminal's SIGINT reaches this
# script only, which passes it on as SIGUSR1: mpirun forwards that to the ranks without killing
# them. (On SIGINT mpirun would kill them after odls_base_sigkill_timeout seconds, and a long
# timeout makes it wait twice that after any rank's non-zero exit, even a finished one.)
echo "== FE2: ${mpi[*]} build/apps/fe2/fe2_biaxial $prm $*"
status=0
OMP_NUM_THREADS=1 setsid "${mpi[@]}" build/apps/fe2/fe2_biaxial "$prm" "$@" </dev/null &
fe2=$!
trap 'echo "== stopping at the end of the load step (checkpoint; continue with --restart)"; kill -USR1 "$fe2" 2>/dev/null || true' INT TERM
while true; do
  if wait "$fe2"; then status=0; else status=$?; fi
  kill -0 "$fe2" 2>/dev/null || break # a trapped signal interrupted the wait: wait again
done
trap - INT TERM
out=$(sed -n '/^subsection Output/,/^end/s/^ *set Directory *= *//p' "$prm" | tail -n 1)
out=${out:-output/fe2_biaxial}
/usr/bin/python3 scripts/compare_fe2_dem.py "$out" "$dem_out" -o "$out/comparison.png" \
  --table "$out/comparison.md" --maps "$out/maps.png" --rev "$rev_out" ||
  { if [ "$status" = 0 ]; then status=1; fi; }
echo "figures: $out/comparison.png, $out/maps.png; table: $out/comparison.md; ParaView: $out/fe2.pvd"
# A run that stopped early (its converged steps are in response.csv) keeps its exit status.
exit "$status"
