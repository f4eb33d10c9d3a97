#!/usr/bin/env bash
# bench_sweep.sh: points per second of a sweep at 1 and 2 threads.
# usage: bench/bench_sweep.sh [build/squama] [examples/fig7_sweep.ini] [out.csv]
set -euo pipefail
SQ=${1:-build/squama}
SW=${2:-"$(dirname "$0")/../examples/fig7_sweep.ini"}
OUT=${3:-bench_sweep.csv}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "sweep,threads,points,wall_s,points_per_s" > "$OUT"
for th in 1 2; do
  t0=$(date +%s.%N)
  "$SQ" sweep "$SW" --out "$T/s$th" --threads "$th" --quiet
  t1=$(date +%s.%N)
  pts=$(($(grep -c . "$T/s$th/sweep.csv") - 1))
  awk -v s="$(basename "$SW")" -v th="$th" -v p="$pts" -v a="$t0" -v b="$t1" \
    'BEGIN {printf "%s,%d,%d,%.2f,%.2f\n", s, th, p, b - a, p / (b - a)}' >> "$OUT"
done
cmp -s "$T/s1/sweep.csv" "$T/s2/sweep.csv" && echo "1 and 2 threads: identical sweep.csv"
cat "$OUT"
