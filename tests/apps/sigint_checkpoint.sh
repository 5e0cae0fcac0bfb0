#!/usr/bin/env bash
# SIGINT during a run: the app writes a checkpoint and exits with 130; --restart then finishes.
# Usage: sigint_checkpoint.sh <dem_biaxial> <prm> <output dir>
set -u
app="$1"; prm="$2"; out="$3"
rm -rf "$out"
"$app" "$prm" --threads 1 > "$out.log" 2>&1 &
pid=$!
# Wait until the run is under way (the consolidation table exists), then interrupt it.
for _ in $(seq 1 200); do
  [ -f "$out/consolidation.csv" ] && break
  sleep 0.05
done
sleep 0.3
kill -INT "$pid"
wait "$pid"; rc=$?
cat "$out.log"
[ "$rc" -eq 130 ] || { echo "FAIL: exit status $rc after SIGINT, expected 130"; exit 1; }
[ -f "$out/checkpoint.bin" ] || { echo "FAIL: no checkpoint after SIGINT"; exit 1; }
grep -q "checkpoint written" "$out.log" || { echo "FAIL: no checkpoint message"; exit 1; }
"$app" "$prm" --restart --threads 1 || { echo "FAIL: restart did not finish"; exit 1; }
[ -f "$out/response.csv" ] || { echo "FAIL: no response.csv after restart"; exit 1; }
echo "ok: interrupted with a checkpoint, restarted to the end"
