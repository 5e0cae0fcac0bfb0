#!/usr/bin/env bash
# SIGUSR1 to mpirun (forwarded to every rank; SIGINT and SIGTERM alike when mpirun grants the
# ranks the time, odls_base_sigkill_timeout): every rank stops at the end of the same load
# step, a checkpoint is written, and --restart (on 2 ranks) finishes the run with one response
# row per step.
# Usage: signal_restart.sh <fe2_biaxial> <mpirun> <small.prm> <work dir>
set -u
app="$1"; mpirun="$2"; small="$3"; work="$4"
out="$work/output/fe2_sigint"
prm="$work/sigint.prm"
rm -rf "$out"
steps=400
printf 'include %s\nsubsection Load stepping\n set Number of load steps = %d\nend\nsubsection Output\n set Directory = %s\n set ParaView interval = 0\nend\n' \
  "$small" "$steps" "$out" > "$prm"
fail() { echo "FAIL: $*"; exit 1; }
"$mpirun" --allow-run-as-root --oversubscribe -np 2 "$app" "$prm" > "$out.log" 2>&1 &
pid=$!
for _ in $(seq 1 300); do
  [ -f "$out/response.csv" ] && [ "$(wc -l < "$out/response.csv")" -ge 5 ] && break
  sleep 0.05
done
kill -USR1 "$pid"
wait "$pid"; rc=$?
cat "$out.log" | grep -v "^    Newton" | tail -5
[ "$rc" -ne 0 ] || fail "the interrupted run exited 0"
grep -q "checkpoint written" "$out.log" || fail "no checkpoint message after SIGUSR1"
[ -f "$out/checkpoint.bin" ] || fail "no checkpoint after SIGUSR1"
rows=$(($(wc -l < "$out/response.csv") - 1))
[ "$rows" -lt $((steps + 1)) ] || fail "the run was not interrupted ($rows rows)"
"$mpirun" --allow-run-as-root --oversubscribe -np 2 "$app" "$prm" --restart > "$out.restart.log" 2>&1 ||
  fail "the restart did not finish: $(tail -3 "$out.restart.log")"
rows=$(($(wc -l < "$out/response.csv") - 1))
[ "$rows" -eq $((steps + 1)) ] || fail "$rows response rows after the restart, expected $((steps + 1))"
cut -d, -f1 "$out/response.csv" | tail -n +2 | awk '$1 != NR - 1 { exit 1 }' ||
  fail "response.csv steps are not 0, 1, 2, ... after the restart"
echo "ok: interrupted after $rows rows' worth, checkpointed, restarted to the end"
