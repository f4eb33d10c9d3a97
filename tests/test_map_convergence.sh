#!/bin/bash
# test_map_convergence.sh: the Fig. 7 map's step is converged.  The quick
# map (fig7_sweep_quick.ini: 7 free angles x 6 base stiffnesses, RK4 at the
# shipped 0.5 us) against the same map at half the step, by
# bench/map_accuracy.py: at every point the same outcome (status,
# end_reason, engaged) and max_horizontal_disp_mm, the map's value, within
# 0.5 % or 2 um.  (peak_F_N is not held: at (30 deg, 12 N*mm/rad) it is a
# spike that moves with the step, docs/benchmarks.md.)  The check has teeth:
# the pillar's start force 3 % higher (F0 0.165 N instead of 0.16) moves
# the map beyond the same bounds at many points.
set -u
SQ="$1"; EX="$2"; PY="${3:-python3}"
. "$(dirname "$0")/lib.sh"
MA="$(dirname "$0")/../bench/map_accuracy.py"
grep -q '^dt_s = 5e-7' "$EX/fig7_sweep_quick.ini" && ok || bad "fig7_sweep_quick.ini no longer runs at 0.5 us"
map() { # name, then --set values
  local name=$1; shift
  "$SQ" sweep "$EX/fig7_sweep_quick.ini" --out "$T/$name" --threads 2 --quiet --no-figures "$@" \
    && [ -s "$T/$name/sweep.csv" ] && ok || bad "the map $name"
}
map shipped
map half --set integrator.dt_s=2.5e-7
map F0 --set start.F0_N=0.165
"$PY" "$MA" "$T/half/sweep.csv" "$T/shipped/sweep.csv" --values max_horizontal_disp_mm \
  --list 20 >"$T/out" 2>&1 && ok || bad "the map at 0.5 us is not converged: $(cat "$T/out")"
grep -q ": 0 of 42 points fail" "$T/out" && ok || bad "42 points compared: $(cat "$T/out")"
"$PY" "$MA" "$T/shipped/sweep.csv" "$T/F0/sweep.csv" --values max_horizontal_disp_mm \
  >"$T/F0out" 2>&1 && bad "F0 3 % higher passed the check: $(cat "$T/F0out")" || ok
k=$(sed -n 's/^.*: \([0-9]*\) of 42 points fail.*$/\1/p' "$T/F0out")
[ "${k:-0}" -ge 10 ] && ok || bad "F0 3 % higher moves only ${k:-0} of 42 points: $(cat "$T/F0out")"
echo "map_convergence: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
