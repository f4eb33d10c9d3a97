#!/usr/bin/env bash
# test_faults.sh: a command's output folder is all or nothing, under I/O
# errors injected at every output operation in turn (as SQLite's I/O-error
# tests do) and under a kill at every one: afterwards the folder holds the
# complete earlier output or the complete new one, never a mix, and the
# next run leaves no temporary file behind.  A sweep failed or killed at
# any operation resumes to the same sweep.csv.
#   SQUAMA_FAIL_IO=N   the N-th operation fails (ENOSPC; a write writes half)
#   SQUAMA_FAIL_IO=N+  it and every later one fail (a full disk)
#   SQUAMA_KILL_IO=N   the process is killed (SIGKILL) at the N-th
#   SQUAMA_IO_TRACE=1  prints the count of operations at exit
set -u
SQ="$1"; EX="$2"
. "$(dirname "$0")/lib.sh"

# what a folder holds: names and bytes (timing.csv: only that it is there)
snap() {
  [ -d "$1" ] || { echo "(none)"; return; }
  (cd "$1" && find . -mindepth 1 -printf '%y %p\n' | LC_ALL=C sort &&
   find . -type f ! -name timing.csv -print0 | LC_ALL=C sort -z | xargs -0 -r md5sum)
}
# leftovers: temporary siblings of $1 and temporary files anywhere inside
strays() { find "$(dirname "$1")" -maxdepth 1 -name ".$(basename "$1").*"; [ -d "$1" ] && find "$1" -name '.*.tmp.*'; }
ops() { SQUAMA_IO_TRACE=1 "$@" 2>&1 >/dev/null | sed -n 's/^squama-io: \([0-9]*\) operations$/\1/p' | tail -1; }

# --- a run into a folder holding an earlier run -------------------------
W="$T/w"
RUN=("$SQ" run "$EX/engagement_active.ini" --out "$W" --quiet --no-figures
     --set run.output_interval_s=2e-5 --set run.frame_interval_s=2e-4)
"${RUN[@]}" --set run.t_end_s=0.004 || bad "the earlier run"
snap "$W" > "$T/old.snap"; cp -a "$W" "$T/old"
rm -rf "$W"; "${RUN[@]}" --set run.t_end_s=0.005 || bad "the new run"
snap "$W" > "$T/new.snap"
cmp -s "$T/old.snap" "$T/new.snap" && bad "the two runs differ"
K=$(rm -rf "$W"; cp -a "$T/old" "$W"; ops "${RUN[@]}" --set run.t_end_s=0.005)
[ "${K:-0}" -gt 20 ] && ok || bad "operations counted: '$K'"
echo "test_faults: a run over an earlier one makes $K output operations"
check_run() { # MODE N: after the faulted command, then after a clean rerun
  local mode=$1 N=$2 rc s
  rm -rf "$W"; cp -a "$T/old" "$W"
  case $mode in
    fail) SQUAMA_FAIL_IO=$N "${RUN[@]}" --set run.t_end_s=0.005 2>"$T/err"; rc=$? ;;
    full) SQUAMA_FAIL_IO=$N+ "${RUN[@]}" --set run.t_end_s=0.005 2>"$T/err"; rc=$? ;;
    kill) { (SQUAMA_KILL_IO=$N "${RUN[@]}" --set run.t_end_s=0.005 2>"$T/err"); rc=$?; } 2>/dev/null ;;
  esac
  snap "$W" > "$T/now.snap"
  if cmp -s "$T/now.snap" "$T/old.snap"; then s=old
  elif cmp -s "$T/now.snap" "$T/new.snap"; then s=new
  else bad "$mode at operation $N (exit $rc): a mix: $(diff "$T/old.snap" "$T/now.snap" | head -5)"; return; fi
  if [ "$mode" != kill ] && [ "$rc" != 0 ]; then
    [ $s = old ] && ok || bad "$mode at $N: exit $rc, but the folder changed"
    grep -q "cannot write\|cannot create\|is as it was" "$T/err" && ok || bad "$mode at $N: no message: $(cat "$T/err")"
  fi
  [ "$mode" = kill ] || [ -z "$(find "$W" -name '.*.tmp.*')" ] && ok || bad "$mode at $N: temporary files inside the folder"
  "${RUN[@]}" --set run.t_end_s=0.005 || bad "$mode at $N: the rerun"
  snap "$W" | cmp -s - "$T/new.snap" && ok || bad "$mode at $N: the rerun's folder"
  [ -z "$(strays "$W")" ] && ok || bad "$mode at $N: left behind after the rerun: $(strays "$W")"
}
for N in $(seq 1 $((K + 1))); do check_run fail "$N"; done
for N in 1 3 $((K / 2)) $((K - 2)); do check_run full "$N"; done
for N in $(seq 1 "$K"); do check_run kill "$N"; done


# --- a fit (its best run is a folder inside the fit's) -------------------
cat > "$T/fit.ini" <<'EOF'
[run]
kind = glass_arm
t_end_s = 0.004
output_interval_s = 5e-4
[integrator]
dt_s = 5e-7
[glass_arm]
contact_height_mm = 3
speed_mm_s = 20
[fit]
parameters = glass_arm.speed_mm_s
lower = 10
upper = 30
targets = peak_F_N
measured = 0.01
starts = 1
max_evals = 3
EOF
F="$T/f"
FIT=("$SQ" fit "$T/fit.ini" --out "$F" --quiet --no-figures)
"${FIT[@]}" >/dev/null || bad "the fit"
snap "$F" > "$T/fit.snap"
[ -f "$F/best/summary.csv" ] && [ -f "$F/fit.ini" ] && ok || bad "fit folder: $(ls "$F")"
K=$(ops "${FIT[@]}")
echo "test_faults: the fit makes $K output operations"
for N in $(seq 1 "$K"); do
  SQUAMA_FAIL_IO=$N "${FIT[@]}" >/dev/null 2>"$T/err"; rc=$?
  s=$(snap "$F")
  [ "$s" = "$(cat "$T/fit.snap")" ] && ok || bad "fit, failure at $N (exit $rc): the folder changed"
  [ "$rc" = 0 ] || [ -z "$(strays "$F")" ] && ok || bad "fit, failure at $N: left behind: $(strays "$F")"
done


# --- a sweep failed or killed at every operation, then resumed ----------
{ short_engagement; cat <<'EOF'; } > "$T/sw.ini"
[sweep]
param1 = scale.theta_free_deg
values1 = 0, 10, 20
param2 = scale.k_base_Nmm_per_rad
values2 = 2, 8
EOF
SW=("$SQ" sweep "$T/sw.ini" --quiet --no-figures --threads 2)
"${SW[@]}" --out "$T/sref" || bad "the reference sweep"
K=$(ops "${SW[@]}" --out "$T/scount")
[ "${K:-0}" -gt 6 ] && ok || bad "sweep operations counted: '$K'"
echo "test_faults: the sweep makes $K output operations"
for mode in fail kill; do
  for N in $(seq 1 "$K"); do
    S="$T/s_$mode$N"
    if [ $mode = fail ]; then SQUAMA_FAIL_IO=$N "${SW[@]}" --out "$S" 2>/dev/null
    else { (SQUAMA_KILL_IO=$N "${SW[@]}" --out "$S" 2>/dev/null); } 2>/dev/null; fi
    [ ! -e "$S/sweep.csv" ] || cmp -s "$S/sweep.csv" "$T/sref/sweep.csv" || bad "sweep, $mode at $N: a wrong sweep.csv"
    "${SW[@]}" --out "$S" 2>"$T/err" || bad "sweep, $mode at $N: the resume: $(cat "$T/err")"
    cmp -s "$S/sweep.csv" "$T/sref/sweep.csv" && ok || bad "sweep, $mode at $N: the resumed sweep.csv differs"
    [ -z "$(find "$S" -name '.*.tmp.*')" ] && ok || bad "sweep, $mode at $N: left behind: $(find "$S" -name '.*.tmp.*')"
    rm -rf "$S"
  done
done

echo "faults: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
