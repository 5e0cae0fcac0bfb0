#!/usr/bin/env bash
# fe2_biaxial checkpoints and restarts:
#   1. a run stopped by --max-steps on NP_STOP ranks (exit 2, checkpoint.bin) and restarted
#      on NP_RESTART ranks gives the response of the uninterrupted run REFERENCE: every
#      column bit for bit on the same rank count, strains and stresses to 1e-8 otherwise
#      (check_response.py);
#   2. a restart with another parameter is refused naming the entry, unless it is a solver
#      control and --change-controls allows it (listed); a mesh entry is refused even then;
#   3. a corrupted checkpoint is refused (checksum), and the folder's results stay as they were.
# Usage: restart.sh <fe2_biaxial> <mpirun> <small.prm> <work dir> <NP_STOP> <NP_RESTART>
#                   <reference response.csv> <check_response.py> [NAME]
# (NAME tells the files of runs of another input apart in the same work dir.)
set -u
app="$1"; mpirun="$2"; small="$3"; work="$4"; np_stop="$5"; np_restart="$6"; ref="$7"; check="$8"
name="restart_${np_stop}_${np_restart}${9:+_$9}"
out="$work/output/fe2_$name"
prm="$work/$name.prm"
rm -rf "$out"
printf 'include %s\nsubsection Output\n set Directory = %s\nend\n' "$small" "$out" > "$prm"
run() { # run <np> <args...>
  local np="$1"; shift
  if [ "$np" -eq 1 ]; then "$app" "$@"; else
    "$mpirun" --allow-run-as-root --oversubscribe -np "$np" "$app" "$@"; fi
}
fail() { echo "FAIL: $*"; exit 1; }

run "$np_stop" "$prm" --max-steps 2; rc=$?
[ "$rc" -eq 2 ] || fail "exit status $rc after --max-steps, expected 2"
[ -f "$out/checkpoint.bin" ] || fail "no checkpoint after --max-steps"
cp "$out/checkpoint.bin" "$work/$name.good"

# 2. other parameters
printf 'include %s\nsubsection Output\n set Directory = %s\nend\nsubsection Newton\n set Max iterations = 14\nend\n' \
  "$small" "$out" > "$work/$name.other.prm"
msg=$(run 1 "$work/$name.other.prm" --restart 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "a restart with other parameters was accepted"
echo "$msg" | grep -q "Newton/Max iterations" || fail "the refusal does not name the entry: $msg"
# ... unless solver controls may change (--change-controls): then the change is listed
msg=$(run 1 "$work/$name.other.prm" --restart --change-controls --max-steps 1 2>&1); rc=$?
[ "$rc" -eq 2 ] || fail "a restart with a changed solver control ended with $rc: $msg"
echo "$msg" | grep -q "changed solver control: 'Newton/Max iterations' was 15" ||
  fail "the changed control is not listed: $msg"
cp "$work/$name.good" "$out/checkpoint.bin"
# ... and what is solved may not change even then
printf 'include %s\nsubsection Output\n set Directory = %s\nend\nsubsection Mesh\n set Cells in x = 3\nend\n' \
  "$small" "$out" > "$work/$name.mesh.prm"
msg=$(run 1 "$work/$name.mesh.prm" --restart --change-controls 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "a restart on another mesh was accepted"
echo "$msg" | grep -q "Mesh/Cells in x.*not a solver control" ||
  fail "the refusal does not name the mesh entry: $msg"
msg=$(run 1 "$prm" --change-controls 2>&1); rc=$?
[ "$rc" -ne 0 ] && echo "$msg" | grep -q -- "--change-controls is an option of --restart" ||
  fail "--change-controls without --restart was not refused: $msg"

# 3. a corrupted checkpoint
before=$(md5sum < "$out/response.csv")
/usr/bin/python3 - "$out/checkpoint.bin" <<'PY'
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
b[len(b) // 2] ^= 0x5A
open(p, "wb").write(bytes(b))
PY
msg=$(run 1 "$prm" --restart 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "a corrupted checkpoint was accepted"
echo "$msg" | grep -q "checksum" || fail "the refusal does not name the checksum: $msg"
[ "$(md5sum < "$out/response.csv")" = "$before" ] || fail "a refused restart changed response.csv"
cp "$work/$name.good" "$out/checkpoint.bin"

# 1. the restart finishes and equals the uninterrupted run
run "$np_restart" "$prm" --restart || fail "the restart did not finish"
/usr/bin/python3 "$check" "$ref" "$out/response.csv" 1e5 || fail "restarted response differs"
if [ "$np_stop" -eq "$np_restart" ]; then
  # Every column but the timings (rev_seconds and rev_load_imbalance, found by name).
  untimed() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) skip[i] = ($i == "rev_seconds" || $i == "rev_load_imbalance") }
             { s = ""; for (i = 1; i <= NF; ++i) if (!skip[i]) s = s (s == "" ? "" : ",") $i; print s }' "$1"
  }
  grep -q "rev_seconds" "$ref" || fail "response.csv has no column rev_seconds"
  diff <(untimed "$ref") <(untimed "$out/response.csv") ||
    fail "the restart on the same rank count is not bit-identical"
  diff "$(dirname "$ref")/newton.csv" "$out/newton.csv" || fail "newton.csv differs"
fi
echo "ok: stopped on $np_stop rank(s), restarted on $np_restart, same response"
