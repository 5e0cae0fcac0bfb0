#!/bin/bash
# Compares Google Benchmark binaries on a drifting VM: runs them in turn, `rounds` times, and
# prints the median and the minimum of every repetition's real time per binary.
#   scripts/bench-alternate.sh ROUNDS FILTER BINARY... (environment passes through, e.g.
#   COSMIC_BENCH_SNAPSHOT=output/dem_biaxial/snapshots/snapshot_0040.bin)
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 ROUNDS FILTER BINARY..." >&2
  exit 2
fi
rounds=$1
filter=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for i in $(seq "$rounds"); do
  n=0
  for b in "$@"; do
    "$b" --benchmark_repetitions=4 --benchmark_min_time=0.3 --benchmark_filter="$filter" \
      --benchmark_format=csv 2>/dev/null |
      awk -F, '/^"[^"]*",/ && $1 !~ /_(mean|median|stddev|cv)"$/ {print $3}' >>"$tmp/$n"
    n=$((n + 1))
  done
done
n=0
for b in "$@"; do
  sort -g "$tmp/$n" | awk -v b="$b" '{a[NR] = $1} END {
    if (NR == 0) { printf "%s: no results\n", b; exit }
    printf "%s: median %.3g, min %.3g (%d runs; unit as the benchmark reports)\n", b,
           a[int((NR + 1) / 2)], a[1], NR }'
  n=$((n + 1))
done
