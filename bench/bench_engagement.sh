#!/usr/bin/env bash
# bench_engagement.sh: wall time of one engagement (engagement_active.ini)
# with RK4, and how the cost grows with the number of scale-pillar pairs
# in one run.  usage: bench/bench_engagement.sh [build/squama] [out.csv]
set -euo pipefail
SQ=${1:-build/squama}
OUT=${2:-bench_engagement.csv}
EX="$(dirname "$0")/../examples/engagement_active.ini"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "case,dt_s,replicas,steps,wall_s,steps_per_s,pair_steps_per_s,max_horizontal_disp_mm" > "$OUT"
for spec in "5e-7 1" "1e-6 1" "1e-6 10" "1e-6 100"; do
  set -- $spec
  "$SQ" run "$EX" --out "$T/r" --quiet --no-figures --set integrator.dt_s="$1" --set run.replicas="$2"
  wall=$(tail -1 "$T/r/timing.csv")
  awk -F, -v dt="$1" -v n="$2" -v w="$wall" 'NR==2 {printf "engagement_active,%s,%s,%s,%s,%.0f,%.0f,%s\n", dt, n, $8, w, $8/w, n*$8/w, $4}' \
    "$T/r/summary.csv" >> "$OUT"
done
cat "$OUT"
