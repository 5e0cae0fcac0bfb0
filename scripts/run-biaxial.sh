#!/usr/bin/env bash
# The pure-DEM reference of the main job: installs the dependencies, builds, runs the pure-DEM
# biaxial test on its shipped default input (apps/dem/dem_biaxial.prm), and draws the
# stress-strain curve and the grain rotations after the first shear bands.
#
# Usage: scripts/run-biaxial.sh [file.prm] [dem_biaxial options, e.g. --overwrite --threads 2]
# Results: output/dem_biaxial/ (or the prm's 'Output/Directory'); see README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
prm=apps/dem/dem_biaxial.prm
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then prm="$1"; shift; fi
build/apps/dem/dem_biaxial "$prm" "$@"
out=$(sed -n 's/^ *set Directory *= *//p' "$prm" | tail -n 1)
out=${out:-output/dem_biaxial}
/usr/bin/python3 scripts/plot_response.py "$out" -o "$out/response.png"
snaps=("$out"/snapshots/snapshot_*.bin)
# The rotation field at about 3 % axial strain (snapshot 12 at the default interval), or the last.
pick="${snaps[-1]}"
[ -f "$out/snapshots/snapshot_0012.bin" ] && pick="$out/snapshots/snapshot_0012.bin"
/usr/bin/python3 scripts/plot_rotation.py "$pick" --reference "${snaps[0]}" -o "$out/rotation.png"
echo "figures: $out/response.png $out/rotation.png; ParaView: $out/grains.pvd $out/contacts.pvd"
