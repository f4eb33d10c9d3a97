#!/usr/bin/env bash
# test_sweep.sh: sweep.csv is the same bytes at any thread or process count,
# a sweep killed at any moment finishes on resume with the same file, a
# different sweep in the same folder is refused, bad sweep files name
# file:line:key, and a failing point is recorded and the sweep goes on.
set -u
SQ="$1"; EX="$2"
. "$(dirname "$0")/lib.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

# a small grid around the active engagement: 3 x 4 points, short runs
sed -e 's/^t_end_s = 0.2/t_end_s = 0.03/' -e 's/^count1 = 7/count1 = 3/' -e 's/^count2 = 6/count2 = 4/' \
  "$EX/fig7_sweep_quick.ini" > "$T/small.ini"
"$SQ" sweep "$T/small.ini" --out "$T/t1" --threads 1 --quiet || bad "1 thread"
"$SQ" sweep "$T/small.ini" --out "$T/t2" --threads 2 --quiet || bad "2 threads"
[ "$(grep -c . "$T/t1/sweep.csv")" = 13 ] && ok || bad "header + 12 rows"
head -1 "$T/t1/sweep.csv" | grep -q '^index,scale.theta_free_deg,scale.k_base_Nmm_per_rad,status,engaged,max_horizontal_disp_mm,peak_F_N,' && ok || bad "sweep.csv header"
cmp -s "$T/t1/sweep.csv" "$T/t2/sweep.csv" && ok || bad "1 and 2 threads give the same bytes"
awk -F, 'NR>1 && $1 != NR-2 {exit 1}' "$T/t1/sweep.csv" && ok || bad "rows sorted by index"

if "$SQ" version | grep -q ' mpi'; then
  mpirun -n 2 "$SQ" sweep "$T/small.ini" --out "$T/m2" --threads 1 --quiet >"$T/mpi.log" 2>&1 || bad "mpirun -n 2: $(tail -3 "$T/mpi.log")"
  cmp -s "$T/t1/sweep.csv" "$T/m2/sweep.csv" && ok || bad "1 and 2 MPI processes give the same bytes"
  mpirun -n 1 "$SQ" sweep "$T/small.ini" --out "$T/m1" --threads 2 --quiet >"$T/mpi1.log" 2>&1 || bad "mpirun -n 1"
  cmp -s "$T/t1/sweep.csv" "$T/m1/sweep.csv" && ok || bad "mpirun -n 1 gives the same bytes"
else
  echo "test_sweep: this build has no MPI: the MPI checks are skipped"
fi

# killed at any moment (SIGKILL: no clean-up), then resumed, several times
sed -e 's/^t_end_s = 0.2/t_end_s = 0.06/' -e 's/^count1 = 7/count1 = 4/' -e 's/^count2 = 6/count2 = 4/' \
  "$EX/fig7_sweep_quick.ini" > "$T/kill.ini"
"$SQ" sweep "$T/kill.ini" --out "$T/ref" --threads 2 --quiet || bad "reference sweep"
for delay in 0.3 0.7 1.1; do
  ( timeout -s KILL "$delay" "$SQ" sweep "$T/kill.ini" --out "$T/k" --threads 2 --quiet ) 2>/dev/null
done
before=$(cat "$T"/k/points.*.log 2>/dev/null | grep -c .)
echo "test_sweep: $before of 16 points were done when the last kill came"
[ -e "$T/k/sweep.csv" ] && echo "test_sweep: (the kills came too late to interrupt)"
"$SQ" sweep "$T/kill.ini" --out "$T/k" --threads 1 --quiet || bad "resume"
cmp -s "$T/ref/sweep.csv" "$T/k/sweep.csv" && ok || bad "resume after kills equals the uninterrupted file"
rows=$(cat "$T"/k/points.*.log | awk -F, '{print $1}' | sort -n | uniq -d | wc -l)
[ "$rows" = 0 ] && ok || bad "no point run twice ($rows repeated)"
# SIGINT: a clean stop, then resume
"$SQ" sweep "$T/kill.ini" --out "$T/i" --threads 2 --quiet & pid=$!
sleep 0.5; kill -INT $pid; wait $pid; rc=$?
[ "$rc" != 0 ] || [ -e "$T/i/sweep.csv" ] && ok || bad "SIGINT exit"
"$SQ" sweep "$T/kill.ini" --out "$T/i" --quiet || bad "resume after SIGINT"
cmp -s "$T/ref/sweep.csv" "$T/i/sweep.csv" && ok || bad "resume after SIGINT equals the uninterrupted file"

# a different sweep in the same folder is refused
sed 's/^count2 = 4/count2 = 5/' "$T/small.ini" > "$T/other.ini"
"$SQ" sweep "$T/other.ini" --out "$T/t1" --quiet 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "different sweep" "$T/err" && ok || bad "different sweep refused (rc $rc): $(cat "$T/err")"

# bad sweep files
printf '[run]\nkind = engagement\nt_end_s = 0.03\n[integrator]\ndt_s = 5e-7\n[scale]\nk_base_Nmm_per_rad = 4\ntheta0_deg = 5\ntheta_free_deg = 14\n[sweep]\nparam1 = scale.k_bse_Nmm_per_rad\nvalues1 = 1, 2\n' > "$T/b1.ini"
"$SQ" sweep "$T/b1.ini" --out "$T/b1" 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "b1.ini:11: sweep.param1:" "$T/err" && grep -q "did you mean scale.k_base_Nmm_per_rad" "$T/err" && ok || bad "unknown swept key: $(cat "$T/err")"
[ -e "$T/b1" ] && bad "nothing written for a bad sweep" || ok
sed 's/^values1 = 1, 2/values1 = 1, -2/; s/k_bse/k_base/' "$T/b1.ini" > "$T/b2.ini"
"$SQ" sweep "$T/b2.ini" --out "$T/b2" 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "out of range" "$T/err" && ok || bad "out-of-range grid value: $(cat "$T/err")"
sed 's/^values1 = 1, 2/from1 = 1/; s/k_bse/k_base/' "$T/b1.ini" > "$T/b3.ini"
"$SQ" sweep "$T/b3.ini" --out "$T/b3" 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "give either from1, to1 and count1, or values1" "$T/err" && ok || bad "incomplete range: $(cat "$T/err")"

# a failing point is recorded and the sweep goes on
sed -e 's/^param1 = .*/param1 = integrator.dt_s/' -e 's/^from1 = 0/from1 = 5e-7/' -e 's/^to1 = 30/to1 = 2e-5/' \
  "$T/small.ini" > "$T/fails.ini"
"$SQ" sweep "$T/fails.ini" --out "$T/f" --quiet || bad "a sweep with failing points completes"
grep -q ',SQ_ERR_' "$T/f/sweep.csv" && grep -q ',ok,' "$T/f/sweep.csv" && ok || bad "failed points recorded beside good ones"

echo "sweep: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
