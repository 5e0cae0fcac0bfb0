#!/usr/bin/env bash
# Convergence of the FE2 main job on 2 cores: a mesh series and an REV-size series of
# fe2_biaxial on its default input (apps/fe2/fe2_biaxial.prm, or the file given), each run the
# first STEPS load steps (0.05 % each by default), then the table and plots of
# scripts/fe2_convergence.py.
#
# Usage: scripts/fe2_convergence.sh [file.prm]
#   COSMIC_MESHES     (default "4x8 8x16 16x32")  cells in x and y of the mesh series
#   COSMIC_SIZES      (default "5 7 9")           REV sizes of the REV-size series
#   COSMIC_SIZE_MESH  (default "4x8")             the mesh of the REV-size series
#   COSMIC_STEPS      (default 61)                rows of every run: the confined state and
#                                                 60 load steps, to -3 % (--max-steps)
#   COSMIC_RANKS      (default 2)                 MPI ranks
#   COSMIC_OUT        (default output/fe2_convergence)
# Every run goes to COSMIC_OUT/mesh_<nx>x<ny> or COSMIC_OUT/rev_<n> with its own response.csv
# and newton.csv (the residual of every Newton iteration). An existing run folder is
# continued with --restart if it has a checkpoint, else refused (remove it to start over).
# Needs the build (scripts/build.sh) and the pure-DEM reference (output/dem_biaxial).
set -euo pipefail
cd "$(dirname "$0")/.."
prm=$(realpath "${1:-apps/fe2/fe2_biaxial.prm}")
out=${COSMIC_OUT:-output/fe2_convergence}
steps=${COSMIC_STEPS:-61}
mkdir -p "$out"
mpi=(mpirun -np "${COSMIC_RANKS:-2}")
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
[ "${COSMIC_RANKS:-2}" -gt "$(nproc)" ] && mpi+=(--oversubscribe)

run() { # name nx ny size
  local dir="$out/$1"
  local input="$out/$1.prm"
  cat >"$input" <<EOF
include $prm
subsection Mesh
  set Cells in x = $2
  set Cells in y = $3
end
subsection Material model
  subsection Dem rev
    set REV size = $4
  end
end
subsection Output
  set Directory = $dir
end
EOF
  local extra=() todo=$steps
  if [ -f "$dir/response.csv" ]; then
    local done_steps # rows: step 0 (the confined state) and the load steps after it
    done_steps=$(($(wc -l <"$dir/response.csv") - 1))
    if [ "$done_steps" -ge "$steps" ]; then
      echo "== $1: done ($done_steps steps)"
      return 0
    fi
    extra=(--restart)
    todo=$((steps - done_steps))
  fi
  echo "== $1: ${2}x${3} cells, REV_$4, $steps load steps"
  local status=0
  OMP_NUM_THREADS=1 "${mpi[@]}" build/apps/fe2/fe2_biaxial "$input" --max-steps "$todo" \
    "${extra[@]}" || status=$?
  # 2: stopped after --max-steps, as asked.
  if [ "$status" != 0 ] && [ "$status" != 2 ]; then
    echo "== $1 ended with status $status (its converged steps stay in $dir/response.csv)"
  fi
}

for m in ${COSMIC_MESHES:-4x8 8x16 16x32}; do
  run "mesh_$m" "${m%x*}" "${m#*x}" 5
done
sm=${COSMIC_SIZE_MESH:-4x8}
for n in ${COSMIC_SIZES:-5 7 9}; do
  run "rev_$n" "${sm%x*}" "${sm#*x}" "$n"
done
/usr/bin/python3 scripts/fe2_convergence.py "$out" output/dem_biaxial
