#!/usr/bin/env bash
# test_sweep.sh: sweep.csv is the same bytes at any thread or process count,
# a sweep killed at any moment finishes on resume with the same file, a
# different sweep in the same folder is refused, bad sweep files name
# file:line:key, and a failing point is recorded and the sweep goes on.
# Refined sweeps: the same at any thread or process count and after kills,
# levels that split where corners differ, crests at the finest step.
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
head -1 "$T/t1/sweep.csv" | grep -q '^index,scale.theta_free_deg,scale.k_base_Nmm_per_rad,status,level,engaged,max_horizontal_disp_mm,peak_F_N,' && ok || bad "sweep.csv header"
cmp -s "$T/t1/sweep.csv" "$T/t2/sweep.csv" && ok || bad "1 and 2 threads give the same bytes"
awk -F, 'NR>1 && $1 != NR-2 {exit 1}' "$T/t1/sweep.csv" && ok || bad "rows sorted by index"
# a folder of something else (a run's) is not a sweep's to write into
mkdir -p "$T/other" && echo x > "$T/other/summary.csv"
"$SQ" sweep "$T/small.ini" --out "$T/other" --quiet 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q "holds summary.csv, another squama command's result, and no sweep_spec.ini" "$T/err" && [ ! -e "$T/other/sweep.lock" ] && ok || bad "sweep into a foreign folder: exit $rc: $(cat "$T/err")"
# a folder where the sweep writes a file (its spec, its sweep.csv) is refused before it runs
for f in sweep_spec.ini sweep.csv; do
  rm -rf "$T/dirs" && mkdir -p "$T/dirs/$f"
  "$SQ" sweep "$T/small.ini" --out "$T/dirs" --quiet 2>"$T/err"; rc=$?
  [ $rc = 2 ] && grep -q "dirs/$f is a folder, where the sweep writes its file" "$T/err" && [ ! -e "$T/dirs/sweep.lock" ] && ok || bad "$f as a folder: exit $rc: $(cat "$T/err")"
done
# a thread count OpenMP cannot use is bad input, refused before anything is written
for v in abc 100000 0; do
  OMP_NUM_THREADS=$v "$SQ" sweep "$T/small.ini" --out "$T/omp" --quiet 2>"$T/err"; rc=$?
  [ $rc = 2 ] && [ ! -e "$T/omp" ] && grep -q "OMP_NUM_THREADS = '$v'" "$T/err" && ok || bad "OMP_NUM_THREADS=$v: exit $rc: $(tail -1 "$T/err")"
done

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
"$SQ" sweep "$T/fails.ini" --out "$T/f" --quiet 2>"$T/err" || bad "a sweep with failing points completes"
grep -q ',SQ_ERR_' "$T/f/sweep.csv" && grep -q ',ok,' "$T/f/sweep.csv" && ok || bad "failed points recorded beside good ones"
# and it says why the first of them failed (the status alone does not)
first=$(awk -F, 'NR>1 && $4 != "ok" {print $1; exit}' "$T/f/sweep.csv")
nf=$(awk -F, 'NR>1 && $4 != "ok"' "$T/f/sweep.csv" | wc -l)
grep -q "^squama sweep: $nf points\{0,1\} failed (the status column has each); the first, point $first: SQ_ERR_[A-Z]*: at t = " "$T/err" &&
  ok || bad "the first failure's reason: $(cat "$T/err")"
if "$SQ" version | grep -q ' mpi'; then # said once, for every process's points
  mpirun -n 2 "$SQ" sweep "$T/fails.ini" --out "$T/fm" --threads 1 --quiet 2>"$T/err" >/dev/null || bad "mpirun sweep with failures"
  [ "$(grep -c "failed (the status column has each); the first, point $first:" "$T/err")" = 1 ] &&
    grep -q "^squama sweep: $nf points" "$T/err" && ok || bad "MPI: the failures said once: $(cat "$T/err")"
fi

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
awk 'NR == 20 {sub(/,ok,0,true,0\./, ",ok,0,true,1.")} {print}' "$LOG" > "$T/tk/points.0.log"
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


# --- refined sweeps -------------------------------------------------------------
# 4 free angles x 2 stiffnesses, refined 3 levels along the free angle (10 deg -> 1.25 deg)
sed -e 's/^t_end_s = 0.2/t_end_s = 0.03/' -e 's/^count1 = 7/count1 = 4/' -e 's/^from2 = 1/values2 = 2, 8/' \
  -e '/^to2 = /d' -e '/^count2 = /d' "$EX/fig7_sweep_quick.ini" > "$T/ref.ini"
printf 'refine_levels = 3\nrefine_tol_mm = 0.05\nrefine_params = scale.theta_free_deg\n' >> "$T/ref.ini"
RS=("$SQ" sweep "$T/ref.ini" --quiet --no-figures)
"${RS[@]}" --out "$T/r1" --threads 1 || bad "refined sweep, 1 thread"
"${RS[@]}" --out "$T/r2" --threads 2 || bad "refined sweep, 2 threads"
cmp -s "$T/r1/sweep.csv" "$T/r2/sweep.csv" && cmp -s "$T/r1/crest.csv" "$T/r2/crest.csv" && ok || bad "refined: 1 and 2 threads give the same sweep.csv and crest.csv"
awk -F, 'NR>1 && $1 != NR-2 {exit 1}' "$T/r1/sweep.csv" && ok || bad "refined: rows sorted by index"
# the grid first (level 0, 8 points), then levels 1, 2, 3 in order
awk -F, 'NR>1 {if ($5 < last || (NR<=9) != ($5==0)) bad=1; last=$5} END {exit bad}' "$T/r1/sweep.csv" && ok || bad "refined: the grid's 8 points, then the levels in order"
[ "$(awk -F, 'NR>1 && $5==3' "$T/r1/sweep.csv" | wc -l)" -gt 0 ] && ok || bad "refined: points of level 3"
# every new point halves a cell of the level before: its free angle is an odd multiple of 10/2^level
awk -F, 'NR>1 && $5>0 {s=10/2^$5; q=$2/s; if (q != int(q) || int(q)%2 != 1) bad=1} END {exit bad}' "$T/r1/sweep.csv" && ok || bad "refined: new points at the midpoints of split cells"
# a split happens where corners differ: between two neighbours on a row that differ by more than
# the tolerance (or end differently) there is no gap wider than the finest step unless ... none
python3 - "$T/r1/sweep.csv" <<'PY' && ok || bad "refined: a gap wider than 1.25 deg only between like neighbours"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
bad = 0
for k in {r['scale.k_base_Nmm_per_rad'] for r in rows}:
    rr = sorted((r for r in rows if r['scale.k_base_Nmm_per_rad'] == k), key=lambda r: float(r['scale.theta_free_deg']))
    for a, b in zip(rr, rr[1:]):
        gap = float(b['scale.theta_free_deg']) - float(a['scale.theta_free_deg'])
        da, db = float(a['max_horizontal_disp_mm']), float(b['max_horizontal_disp_mm'])
        if gap > 1.25 + 1e-9 and (abs(da - db) > 0.05 or a['end_reason'] != b['end_reason']):
            print("unsplit cell", k, a['scale.theta_free_deg'], b['scale.theta_free_deg'], da, db, file=sys.stderr); bad = 1
sys.exit(bad)
PY
head -1 "$T/r1/crest.csv" | grep -q '^k_base_Nmm_per_rad,theta_crest_deg,max_horizontal_disp_mm,' && ok || bad "crest.csv header: $(head -1 "$T/r1/crest.csv")"
[ "$(grep -c . "$T/r1/crest.csv")" = 3 ] && ok || bad "crest.csv: a row per stiffness"
# the crest is the largest normal engagement of its row, located to the finest step (1.25 deg)
python3 - "$T/r1/sweep.csv" "$T/r1/crest.csv" <<'PY' && ok || bad "crest.csv: the row's maximum, within 1.25 deg"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
bad = 0
for c in csv.DictReader(open(sys.argv[2])):
    rr = [r for r in rows if float(r['scale.k_base_Nmm_per_rad']) == float(c['k_base_Nmm_per_rad'])
          and r['status'] == 'ok' and r['end_reason'] != 'anchored']
    best = max(float(r['max_horizontal_disp_mm']) for r in rr)
    if abs(best - float(c['max_horizontal_disp_mm'])) > 1e-12 or float(c['theta_step_deg']) > 1.25 + 1e-9:
        print("crest", c, best, file=sys.stderr); bad = 1
sys.exit(bad)
PY
grep -q '^refine_levels = 3$' "$T/r1/sweep_spec.ini" && grep -q '^refine_params = scale.theta_free_deg$' "$T/r1/sweep_spec.ini" && ok || bad "sweep_spec.ini records the refinement"
"$SQ" sweep "$T/r1/sweep_spec.ini" --out "$T/r1" --quiet --no-figures 2>"$T/err" && cmp -s "$T/r1/sweep.csv" "$T/r2/sweep.csv" && ok || bad "sweep_spec.ini is the same sweep: $(cat "$T/err")"
if "$SQ" version | grep -q ' mpi'; then
  mpirun -n 2 "${RS[@]}" --out "$T/rm2" --threads 1 >"$T/mpi.log" 2>&1 || bad "refined, mpirun -n 2: $(tail -3 "$T/mpi.log")"
  cmp -s "$T/r1/sweep.csv" "$T/rm2/sweep.csv" && cmp -s "$T/r1/crest.csv" "$T/rm2/crest.csv" && ok || bad "refined: 1 and 2 MPI processes give the same files"
  [ -s "$T/rm2/points.1.log" ] && awk -F, '$5 > 0' "$T/rm2/points.1.log" | grep -q . && ok || bad "refined: rank 1 ran points of the refined levels"
fi
# killed at any moment (SIGKILL), on any level, resumed with another thread count
for delay in 0.8 1.2 1.2 1.2 1.2 1.2 1.2 1.2; do
  { timeout -s KILL "$delay" "${RS[@]}" --out "$T/rk" --threads 2; } 2>/dev/null
  [ -e "$T/rk/sweep.csv" ] && break
  echo "test_sweep: refined: killed with $(cat "$T"/rk/points.*.log 2>/dev/null | grep -c .) points done, up to level $(cut -f1 "$T"/rk/points.*.log 2>/dev/null | awk -F, '$5 > m {m = $5} END {print m + 0}')"
done
echo "test_sweep: refined: $(cat "$T"/rk/points.*.log 2>/dev/null | grep -c .) of $(($(grep -c . "$T/r1/sweep.csv") - 1)) points were done when the last kill came"
"${RS[@]}" --out "$T/rk" --threads 1 || bad "refined: resume"
cmp -s "$T/r1/sweep.csv" "$T/rk/sweep.csv" && cmp -s "$T/r1/crest.csv" "$T/rk/crest.csv" && ok || bad "refined: resume after kills equals the uninterrupted files"
rows=$(cat "$T"/rk/points.*.log | awk -F, '{print $1}' | sort -n | uniq -d | wc -l)
[ "$rows" = 0 ] && ok || bad "refined: no point run twice ($rows repeated)"
# a log cut in the middle of level 2: the resume rebuilds levels 0-1 from their rows and goes on
rm -rf "$T/rc"; mkdir "$T/rc"; cp "$T/r1/sweep_spec.ini" "$T/rc/"
n2=$(awk -F, 'NR>1 && $5 < 2' "$T/r1/sweep.csv" | wc -l)
cut -f1 "$T/r1/points.0.log" | awk -F, -v n="$n2" '$1 < n + 3' | while IFS= read -r row; do
  printf '%s\t%s\n' "$row" "$(printf '%s' "$row" | sha256sum | cut -c1-16)"; done > "$T/rc/points.0.log"
"${RS[@]}" --out "$T/rc" --threads 2 && cmp -s "$T/rc/sweep.csv" "$T/r1/sweep.csv" && ok || bad "refined: resumed inside level 2"
# bad refinement settings
for bad_case in "refine_levels = 2|needs refine_tol_mm" "refine_tol_mm = 0.1|need refine_levels" \
                "refine_levels = 2;refine_tol_mm = 0.1;refine_params = scale.theta0_deg|not one of the swept keys" \
                "refine_levels = 13;refine_tol_mm = 0.1|from 0 to 12" \
                "refine_levels = 2;refine_tol_mm = -1|>= 0"; do
  body=${bad_case%%|*}; want=${bad_case#*|}
  { grep -v '^refine_' "$T/ref.ini"; printf '%s\n' "$body" | tr ';' '\n'; } > "$T/rb.ini"
  "$SQ" sweep "$T/rb.ini" --out "$T/rb" --quiet 2>"$T/err"; rc=$?
  [ "$rc" = 2 ] && grep -q -- "$want" "$T/err" && [ ! -e "$T/rb" ] && ok || bad "bad refinement '$body' (rc $rc): $(cat "$T/err")"
done
{ grep -v '^refine_' "$T/ref.ini" | sed 's/^param2 = .*/param2 = scale.segments/; s/^values2 = .*/values2 = 8, 10/'
  printf 'refine_levels = 2\nrefine_tol_mm = 0.1\n'; } > "$T/rb.ini"
"$SQ" sweep "$T/rb.ini" --out "$T/rb" --quiet 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "scale.segments cannot be refined" "$T/err" && ok || bad "refining a whole-number key (rc $rc): $(cat "$T/err")"

# --- a path table: each study's folder keeps a copy, so its spec reruns there alone ---
mkdir -p "$T/pt/sub" "$T/elsewhere"
printf 't_s,x_mm,y_mm\n0,0,0\n0.01,0.26,0\n0.02,0.52,0.01\n0.05,1.3,0.02\n' > "$T/pt/sub/path.csv"
sed -e 's/^kind = constant_velocity/kind = table\nfile = sub\/path.csv/' -e '/^vx_mm_s/d' \
  -e 's/^theta_free_deg = initial/theta_free_deg = 5/' -e 's/^t_end_s = .*/t_end_s = 0.01/' "$EX/engagement_passive.ini" > "$T/pt/e.ini"
{ cat "$T/pt/e.ini"; printf '[sweep]\nparam1 = scale.theta_free_deg\nvalues1 = 0, 10\n'; } > "$T/pt/sw.ini"
{ cat "$T/pt/e.ini"; printf '[fit]\nparameters = scale.k_base_Nmm_per_rad\nlower = 3\nupper = 8\ntargets = peak_F_N\nmeasured = 0.2\nmax_evals = 3\nstarts = 1\n'; } > "$T/pt/fit.ini"
{ cat "$T/pt/e.ini"; printf '[sensitivity]\nparameters = scale.k_base_Nmm_per_rad, start.F0_N\nlower = 3, 0.1\nupper = 8, 0.2\nsamples = 2\nbootstrap = 0\n'; } > "$T/pt/se.ini"
"$SQ" sweep "$T/pt/sw.ini" --out "$T/psw1" --quiet --threads 1 || bad "sweep with a path table"
"$SQ" fit "$T/pt/fit.ini" --out "$T/pfit1" --quiet 2>/dev/null || bad "fit with a path table"
"$SQ" sensitivity "$T/pt/se.ini" --out "$T/pse1" --quiet --threads 1 --no-figures 2>/dev/null || bad "sensitivity with a path table"
for d in psw1 pfit1 pse1; do
  cmp -s "$T/pt/sub/path.csv" "$T/$d/path_table.csv" && ok || bad "$d: the table is copied into the folder"
done
grep -qx "file = path_table.csv" "$T/psw1/sweep_spec.ini" && grep -qx "file = path_table.csv" "$T/pfit1/fit.ini" &&
  grep -qx "file = path_table.csv" "$T/pse1/sensitivity_spec.ini" && ok || bad "each spec reads the folder's copy"
rm -rf "$T/pt/sub" # the original gone: the folders rerun from what they hold, from elsewhere
(cd "$T/elsewhere" && "$SQ" sweep ../psw1/sweep_spec.ini --out ../psw2 --quiet --threads 2) &&
  cmp -s "$T/psw1/sweep.csv" "$T/psw2/sweep.csv" && ! grep -q SQ_ERR "$T/psw2/sweep.csv" && ok || bad "the sweep's spec reruns its folder"
(cd "$T/elsewhere" && "$SQ" fit ../pfit1/fit.ini --out ../pfit2 --quiet 2>/dev/null) &&
  cmp -s "$T/pfit1/fit.csv" "$T/pfit2/fit.csv" && cmp -s "$T/pfit1/evals.csv" "$T/pfit2/evals.csv" && ok || bad "the fit's fit.ini reruns its folder"
(cd "$T/elsewhere" && "$SQ" sensitivity ../pse1/sensitivity_spec.ini --out ../pse2 --quiet --threads 2 --no-figures 2>/dev/null) &&
  cmp -s "$T/pse1/samples.csv" "$T/pse2/samples.csv" && cmp -s "$T/pse1/sobol.csv" "$T/pse2/sobol.csv" && ok || bad "the sensitivity spec reruns its folder"
"$SQ" sweep "$T/psw1/sweep_spec.ini" --out "$T/psw1" --quiet --threads 1 && ok || bad "a resume from the folder's own spec"
# a table named by its SHA-256 but missing is refused before anything is written (it ran every point into SQ_ERR_INPUT)
"$SQ" sweep "$T/psw1/sweep_spec.ini" --out "$T/psw3" --quiet --set path.file=nope.csv 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "nope.csv: cannot open" "$T/err" && [ ! -e "$T/psw3" ] && ok || bad "a missing table with its sha256 (rc $rc): $(cat "$T/err")"
echo "0.06,1.5,0.02" >> "$T/psw2/path_table.csv"
"$SQ" sweep "$T/psw2/sweep_spec.ini" --out "$T/psw4" --quiet 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "path.sha256: .* has SHA-256" "$T/err" && [ ! -e "$T/psw4" ] && ok || bad "another table than the sha256's (rc $rc): $(cat "$T/err")"

echo "sweep: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
