#!/bin/bash
# Runs rev_figures.py and checks that it wrote every figure (non-empty PNG) and the tables.
#   check_rev_figures.sh PYTHON rev_figures.py STUDY_DIR RUN_DIR FIG_DIR
set -euo pipefail
python=$1 script=$2 study=$3 run=$4 figs=$5
rm -rf "$figs"
log=$("$python" "$script" "$study" "$run" -o "$figs" 2>&1) || {
  echo "$log"
  echo "rev_figures.py failed"
  exit 1
}
echo "$log"
status=0
for f in fig7a_basis_particles fig7b_stress_strain fig8a_couple_stress_rev3 \
  fig8b_couple_stress_rev5 fig9a_asymmetry_rev3 fig9b_asymmetry_rev5 fig10_map_rev3 \
  fig11_map_rev5 fig12_band_vs_rest fig13_size_floor; do
  if [ ! -s "$figs/$f.png" ] || [ "$(head -c 4 "$figs/$f.png" | od -An -c | tr -d ' ')" != "211PNG" ]; then
    echo "missing or not a PNG: $figs/$f.png"
    status=1
  fi
done
for text in "population means" "finite-REV floor" "REV_7: N_b"; do
  grep -q "$text" <<<"$log" || {
    echo "no '$text' in the output"
    status=1
  }
done
exit $status
