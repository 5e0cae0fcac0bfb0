#!/usr/bin/env bash
# One run per output folder: while a dem_biaxial run is alive, a second one on its folder is
# refused (even with --overwrite) and the first run's files are untouched; after the first is
# killed with -9, its stale lock is recognised and --restart continues from its checkpoint.
# Usage: folder_lock.sh <dem_biaxial> <prm> <output dir>
set -u
app="$1"; prm="$2"; out="$3"
fail() { echo "FAIL: $*"; kill -9 "${pid:-0}" 2> /dev/null; exit 1; }
rm -rf "$out"
"$app" "$prm" --threads 1 > "$out.first.log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  [ -f "$out/.cosmic-lock" ] && [ -f "$out/parameters.prm" ] && break
  sleep 0.05
done
[ -f "$out/.cosmic-lock" ] || fail "the first run holds no lock"
before=$(md5sum < "$out/parameters.prm")
msg=$("$app" "$prm" --threads 1 --overwrite --max-steps 10 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "a second run on a folder in use was accepted"
echo "$msg" | grep -q "is in use by dem_biaxial (pid $pid)" || fail "the refusal does not name the first run: $msg"
[ "$(md5sum < "$out/parameters.prm")" = "$before" ] || fail "the refused run changed the first run's files"
# kill -9 once a checkpoint exists: the stale lock is taken over and --restart continues.
for _ in $(seq 1 400); do
  [ -f "$out/checkpoint.bin" ] && break
  sleep 0.05
done
[ -f "$out/checkpoint.bin" ] || fail "the first run wrote no checkpoint"
kill -9 "$pid"; wait "$pid" 2> /dev/null
[ -f "$out/.cosmic-lock" ] || fail "kill -9 left no stale lock to test"
"$app" "$prm" --threads 1 --restart --max-steps 10 > "$out.second.log" 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "the restart after kill -9 exited $rc, expected 2: $(tail -3 "$out.second.log")"
grep -q "restarted from" "$out.second.log" || fail "the run did not restart from the checkpoint"
[ ! -f "$out/.cosmic-lock" ] || fail "the lock stayed after the run"
echo "ok: a live run's folder is refused; after kill -9 the stale lock is taken over and the run restarts"
