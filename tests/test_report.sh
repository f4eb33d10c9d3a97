#!/usr/bin/env bash
# test_report.sh: `squama reproduce` writes report.md and report.html with
# every study's table and figures; a study made to fail (a broken example
# file) is reported as failed, with its message, and the others still run.
# usage: test_report.sh SQUAMA EXAMPLES full|subset
#   full: every study at --quick (the gcc build); subset: the fast studies
#   (the sanitizer build, where the sweep and fits would take long)
set -u
SQ="$1"; EX="$2"; MODE="${3:-full}"
. "$(dirname "$0")/lib.sh"

# each study's table, by its header
declare -A table=(
  [cantilever]='| load (N) | dynamic | discrete static |'
  [glass_arm]='| a (mm) | initial slope (N/mm) |'
  [engagement]='| active: base travel while engaged |'
  [load_cell]='| scale | k (N mm/rad) | theta_o exp. / paper sim. (deg) |'
  [table2]='| scale | k up, paper | k up, squama |'
  [table3]='| scale | reading | k (N mm/rad) |'
  [fig7]='| largest engagement |'
  [scales]='| force (N) | mass (kg) | share of weight |'
  [belly_wall]='| active scales | held | end | most engaged |'
  [anisotropy]='| | paper / literature | active | passive |'
  [fig7_refined]='| k (N mm/rad) | crest free angle (deg) | engagement there (mm) | located to (deg) |'
  [unprinted]="| the paper's claim | over the box | driven by (ST) | survives? |"
)
declare -A figs=(
  [cantilever]='cantilever/fig3a' [glass_arm]='glass_arm/fig3b' [engagement]='engagement/fig5 engagement/active/fig4'
  [load_cell]='load_cell/load_cell load_cell_faithful/load_cell' [table3]='table3/load_cell table3_faithful/load_cell' [fig7]='fig7/fig7 fig7/surface/fig7'
  [anisotropy]='anisotropy/anisotropy' [fig7_refined]='fig7_refined/fig7'
  [unprinted]='unprinted/active/sobol unprinted/passive/sobol'
)
if [ "$MODE" = full ]; then
  studies="cantilever glass_arm engagement load_cell table2 table3 fig7 scales belly_wall anisotropy fig7_refined unprinted"
  sel=()
else
  studies="cantilever engagement table2 scales"
  sel=(--studies cantilever,engagement,table2,scales)
fi

"$SQ" reproduce --quick --out "$T/r" "${sel[@]}" >"$T/out" 2>"$T/err"; rc=$?
[ $rc = 0 ] && ok || bad "reproduce exit $rc: $(tail -5 "$T/err")"
for s in $studies; do
  grep -qF "${table[$s]}" "$T/r/report.md" && ok || bad "report.md lacks the $s table"
  for f in ${figs[$s]:-}; do
    [ -s "$T/r/$f.png" ] && [ -s "$T/r/$f.svg" ] && [ -s "$T/r/$f.pdf" ] && grep -qF "]($f.png)" "$T/r/report.md" && ok || bad "figure $f"
  done
done
# both contact geometries where the issue asks for them (Figs. 5 and 7, the passive distance)
grep -qF '| passive, bodies with thickness |' "$T/r/report.md" && ok || bad "the engagement table lacks the surface geometry"
if [ "$MODE" = full ]; then
  grep -qF '| anchored points (the scale holds) |' "$T/r/report.md" && ok || bad "the Fig. 7 table lacks the anchored count"
  grep -qF '| dips > 2 % (deepest) |' "$T/r/report.md" && ok || bad "the glass-arm table lacks the dips"
fi
grep -q "squama $("$SQ" version | awk '{print $2}')" "$T/r/report.md" && grep -q "git revision" "$T/r/report.md" && ok || bad "version and revision in the report"
grep -q "none failed" "$T/r/report.md" && ok || bad "summary says none failed"
[ "$(grep -c '<table>' "$T/r/report.html")" -ge "$(echo $studies | wc -w)" ] && ok || bad "report.html has the tables"
grep -q '<img src="cantilever/fig3a.png"' "$T/r/report.html" && ok || bad "report.html shows the figures"
ls "$T/r" | grep -q '\.tmp\.' && bad "temporary files left" || ok

# a study made to fail: a broken example file
cp -r "$EX" "$T/ex"
printf '[run]\nkind = engagement\nt_end_s = banana\n' > "$T/ex/engagement_active.ini"
SQUAMA_EXAMPLES="$T/ex" "$SQ" reproduce --quick --out "$T/f" --studies cantilever,engagement,scales >"$T/out" 2>"$T/err"; rc=$?
[ $rc = 3 ] && ok || bad "a failed study gives exit 3, got $rc"
grep -q '\*\*FAILED\*\* (exit status 2: bad input)' "$T/f/report.md" && ok || bad "the failure is in the report"
grep -q 'engagement_active.ini:3: run.t_end_s' "$T/f/report.md" && ok || bad "with its message: $(grep -A3 FAILED "$T/f/report.md")"
grep -qF "${table[cantilever]}" "$T/f/report.md" && grep -qF "${table[scales]}" "$T/f/report.md" && ok || bad "the other studies still ran"
grep -q "2 of 3 studies ok; failed: engagement" "$T/f/report.md" && ok || bad "summary names the failed study"
grep -q "(2 of 3 studies ok; failed: engagement)" "$T/err" && ok || bad "stderr counts as the report does: $(tail -1 "$T/err")"
[ -s "$T/f/report.html" ] && ok || bad "report.html written despite the failure"
# SIGINT: the running study stops, the rest are not started, the report says so
"$SQ" reproduce --quick --out "$T/i" --studies engagement,glass_arm,scales >"$T/out" 2>"$T/err" &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid; rc=$?
[ $rc = 1 ] && ok || bad "interrupted reproduce exits 1, got $rc"
grep -q "interrupted" "$T/i/report.md" && grep -q "not run: .*scales" "$T/i/report.md" && ok || bad "the report says what was not run: $(tail -5 "$T/i/report.md")"
ls "$T/i" | grep -q '\.tmp\.' && bad "temporary files left after SIGINT" || ok
# stderr's count is the report's: the studies not run are not ok
cnt=$(sed -n 's/^\([0-9]*\) of 3 studies ok.*/\1/p' "$T/i/report.md")
grep -q "($cnt of 3 studies ok.*not run (interrupted))" "$T/err" && ok || bad "stderr after SIGINT: $(tail -1 "$T/err"), report: $cnt ok"
# bad options
"$SQ" reproduce --out "$T/x" --studies nosuch 2>"$T/err"; [ $? = 2 ] && grep -q "unknown study 'nosuch'" "$T/err" && [ ! -e "$T/x" ] && ok || bad "unknown study"

echo "report: $((n - fail)) passed, $fail failed"
[ "$fail" = 0 ]
