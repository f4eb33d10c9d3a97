#!/usr/bin/env bash
# bench_belly.sh: the cost of a belly against its size (issue 12: 100
# scales over 100 pillars may cost at most 12x what 10 over 10 do).  The
# same run at 10 and 100 scales (each over as many pillars, in phase,
# dragged backward at 26.2 mm/s, dt = 1 us), one after the other in this
# session; prints the ratio of their wall times and the wall time per
# simulated second.  The ratio is taken on CPU time (user + system of the
# process), which other work on a shared machine does not inflate as it
# does wall time; both are printed.  usage: bench/bench_belly.sh [build/squama] [out.csv] [t_end_s]
set -euo pipefail
SQ=${1:-build/squama}
OUT=${2:-bench_belly.csv}
TEND=${3:-0.1}
EX="$(dirname "$0")/../examples/belly_drag_backward.ini"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "scales,pillars,t_end_s,steps,rhs_evals,wall_s,cpu_s,cpu_s_per_simulated_s,max_engaged_scales" > "$OUT"
for n in 10 100; do
  TIMEFORMAT='%U %S'
  { time "$SQ" run "$EX" --out "$T/b$n" --quiet --no-figures --set belly.scales=$n --set surface.pillars=$n \
    --set belly.length_mm=$((10 * n + 20)) --set belly.mass_kg=$(awk -v n=$n 'BEGIN{print 0.0075 * n}') \
    --set run.t_end_s="$TEND" --set run.frame_interval_s="$TEND" ; } 2> "$T/time$n"
  cpu=$(awk '{print $1 + $2}' "$T/time$n")
  wall=$(tail -1 "$T/b$n/timing.csv")
  awk -F, -v n=$n -v te="$TEND" -v w="$wall" -v c="$cpu" 'NR==2 {printf "%d,%d,%s,%s,%s,%s,%s,%.1f,%s\n", n, n, te, $7, $8, w, c, c/te, $4}' \
    "$T/b$n/summary.csv" >> "$OUT"
done
cat "$OUT"
awk -F, 'NR==2 {a=$7; wa=$6} NR==3 {b=$7; wb=$6} END {printf "100 scales / 10 scales: %.2f x the CPU time (the issue allows 12); wall %.2f x\n", b/a, wb/wa}' "$OUT"
