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
  { timeout -s KILL "$delay" "$SQ" sweep "$T/kill.ini" --out "$T/k" --threads 2 --quiet; } 2>/dev/null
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

# --- resume logs that cannot lie --------------------------------------------
# a grid of short runs (40 points)
{ short_engagement; cat <<'EOF2'; } > "$T/torn.ini"
[sweep]
param1 = scale.theta_free_deg
from1 = 0
to1 = 30
count1 = 8
param2 = scale.k_base_Nmm_per_rad
values2 = 1, 2, 4, 8, 12
EOF2
TS=("$SQ" sweep "$T/torn.ini" --threads 1 --quiet --no-figures)
"${TS[@]}" --out "$T/tr" || bad "the torn-log reference sweep"
LOG="$T/tr/points.0.log"
[ "$(grep -c . "$LOG")" = 40 ] && ok || bad "40 records in the log"
awk -F'\t' 'NF != 2 || length($2) != 16 {exit 1}' "$LOG" && ok || bad "each record: the row, a tab, 16 hex digits of its checksum"
# torn at every byte offset of the last two records: the resume gives the same sweep.csv
size=$(stat -c %s "$LOG"); start=$(head -n -2 "$LOG" | wc -c); torn_bad=0
for off in $(seq "$start" $((size - 1))); do
  rm -rf "$T/tt"; mkdir "$T/tt"; cp "$T/tr/sweep_spec.ini" "$T/tt/"
  head -c "$off" "$LOG" > "$T/tt/points.0.log"
  "${TS[@]}" --out "$T/tt" 2>/dev/null && cmp -s "$T/tt/sweep.csv" "$T/tr/sweep.csv" || torn_bad=$((torn_bad + 1))
done
[ "$torn_bad" = 0 ] && ok || bad "$torn_bad of $((size - start)) logs torn inside their last two records resumed to another sweep.csv"
echo "test_sweep: the log torn at each of its last $((size - start)) bytes resumes to the same sweep.csv"
# the probe's case: points 0 and 2-30 kept, then '3' without its newline (a cut inside the
# index digits), resumed twice
rm -rf "$T/tc"; mkdir "$T/tc"; cp "$T/tr/sweep_spec.ini" "$T/tc/"
awk -F, '$1 == 0 || ($1 >= 2 && $1 <= 30)' "$LOG" > "$T/tc/points.0.log"; printf 3 >> "$T/tc/points.0.log"
"${TS[@]}" --out "$T/tc" && "${TS[@]}" --out "$T/tc" && cmp -s "$T/tc/sweep.csv" "$T/tr/sweep.csv" && ok || bad "a log cut inside an index resumes to the same sweep.csv"
# a record changed inside (one digit), or a block of NUL bytes after a crash: detected, run again
rm -rf "$T/tk"; mkdir "$T/tk"; cp "$T/tr/sweep_spec.ini" "$T/tk/"
awk 'NR == 20 {sub(/,ok,true,0\./, ",ok,true,1.")} {print}' "$LOG" > "$T/tk/points.0.log"
cmp -s "$LOG" "$T/tk/points.0.log" && bad "the test changed no record"
"${TS[@]}" --out "$T/tk" && cmp -s "$T/tk/sweep.csv" "$T/tr/sweep.csv" && ok || bad "a changed record is run again"
rm -rf "$T/tn"; mkdir "$T/tn"; cp "$T/tr/sweep_spec.ini" "$T/tn/"
head -n 25 "$LOG" > "$T/tn/points.0.log"; head -c 300 /dev/zero >> "$T/tn/points.0.log"
"${TS[@]}" --out "$T/tn" && cmp -s "$T/tn/sweep.csv" "$T/tr/sweep.csv" && ok || bad "NUL bytes after the records"
[ "$(grep -c . "$T/tn/points.0.log")" = 40 ] && ! grep -qaP '\x00' "$T/tn/points.0.log" && ok || bad "the log was cut back before the resume appended"

# --- one sweep at a time ----------------------------------------------------
sed 's/^t_end_s = 0.0005/t_end_s = 0.01/' "$T/torn.ini" > "$T/lock.ini"
"$SQ" sweep "$T/lock.ini" --out "$T/lk" --threads 1 --quiet --no-figures & pid=$!
for i in $(seq 50); do [ -s "$T/lk/sweep.lock" ] && break; sleep 0.1; done
"$SQ" sweep "$T/lock.ini" --out "$T/lk" --quiet --no-figures 2>"$T/err"; rc=$?
[ "$rc" = 1 ] && grep -q "is in use by another sweep (process $pid)" "$T/err" && ok || bad "a second sweep into the folder fails at once (rc $rc): $(cat "$T/err")"
{ kill -KILL $pid; wait $pid; } 2>/dev/null
"$SQ" sweep "$T/lock.ini" --out "$T/lk" --quiet --no-figures 2>"$T/err" && ok || bad "a killed sweep leaves the folder unlocked: $(cat "$T/err")"

# --- the spec names its squama; --set on sweeps; --out on a file ------------------
grep -q "^squama_version = " "$T/tr/sweep_spec.ini" && grep -q "^git_revision = " "$T/tr/sweep_spec.ini" && ok || bad "sweep_spec.ini records version and revision"
sed -i 's/^git_revision = .*/git_revision = 000000000000/' "$T/tk/sweep_spec.ini"; rm "$T/tk/sweep.csv"
"${TS[@]}" --out "$T/tk" 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "was started by another squama" "$T/err" && ok || bad "a sweep of another squama is refused (rc $rc): $(cat "$T/err")"
"${TS[@]}" --out "$T/ts" --set run.t_end_s=0.0004 || bad "sweep --set"
grep -q "^t_end_s = 0.0004" "$T/ts/sweep_spec.ini" && ! cmp -s "$T/ts/sweep.csv" "$T/tr/sweep.csv" && ok || bad "sweep --set reaches every point and the spec"
"${TS[@]}" --out "$T/ts2" --set scale.theta_free_deg=3 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "is swept (param1)" "$T/err" && [ ! -e "$T/ts2" ] && ok || bad "--set of a swept key (rc $rc): $(cat "$T/err")"
"${TS[@]}" --out "$T/ts3" --set scale.segments=3 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "must be even" "$T/err" && [ ! -e "$T/ts3" ] && ok || bad "--set checked at every point (rc $rc): $(cat "$T/err")"
sed -e 's/^param2 = .*/param2 = scale.segments/' -e 's/^values2 = .*/values2 = 3, 5/' "$T/torn.ini" > "$T/seg.ini"
"$SQ" sweep "$T/seg.ini" --out "$T/seg" --quiet 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "sweep value 1 of param2" "$T/err" && grep -q "must be even" "$T/err" && [ ! -e "$T/seg" ] && ok || bad "values valid only per point refused (rc $rc): $(cat "$T/err")"
: > "$T/afile"
"${TS[@]}" --out "$T/afile" 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "is a file, not a folder" "$T/err" && ok || bad "--out on a file (rc $rc): $(cat "$T/err")"

echo "sweep: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
