#!/usr/bin/env bash
# --overwrite with a shorter run leaves no result of the earlier one (before, its later
# .pvtu/.vtu files stayed beside the new ones), and keeps a user's own file.
# Usage: overwrite_shorter.sh <macro_biaxial> <biaxial_small.prm> <work dir>
set -u
app="$1"; small="$2"; work="$3"
out="$work/overwrite_shorter"
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out"
printf 'include %s\nsubsection Output\n set Directory = %s\nend\n' "$small" "$out" > "$work/long.prm"
printf 'include %s\nsubsection Load stepping\n set Number of load steps = 1\nend\nsubsection Output\n set Directory = %s\nend\n' \
  "$small" "$out" > "$work/short.prm"
"$app" "$work/long.prm" > /dev/null || fail "the first run failed"
[ -f "$out/biaxial_00003.pvtu" ] || fail "the first run wrote no step 3"
echo "mine" > "$out/notes.txt"
"$app" "$work/short.prm" --overwrite > /dev/null || fail "the shorter run failed"
for f in biaxial_00002.pvtu biaxial_00003.pvtu biaxial_00003.0000.vtu; do
  [ ! -e "$out/$f" ] || fail "$f of the earlier run is still there"
done
[ -f "$out/biaxial_00001.pvtu" ] || fail "the shorter run wrote no step 1"
[ "$(cat "$out/notes.txt")" = mine ] || fail "a user's file was removed"
[ "$(grep -c . "$out/stress_strain.csv")" -eq 3 ] || fail "stress_strain.csv is not the shorter run's"
echo "ok: the shorter run replaced the earlier one's files, and only those"
