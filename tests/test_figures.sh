#!/usr/bin/env bash
# test_figures.sh: every figure command draws a non-empty PNG of the size it
# promises, its SVG and its PDF (of the same size in points) from a small
# run; tick labels do not run together; `squama plot` redraws from the CSV
# files alone; draw and animate refuse bad input and say what is missing.
set -u
SQ="$1"; EX="$2"
. "$(dirname "$0")/lib.sh"

# png FILE W H: a PNG of W x H pixels that is not blank.  A blank white
# image of these sizes compresses to under 4 kB; a drawn figure does not.
png() {
  local f=$1 w=$2 h=$3
  if [ ! -s "$f" ]; then bad "$f missing"; return; fi
  local sig dims
  sig=$(od -An -tx1 -N8 "$f" | tr -d ' \n')
  [ "$sig" = 89504e470d0a1a0a ] || { bad "$f is not a PNG"; return; }
  dims=$(od -An -tu1 -j16 -N8 "$f" | awk '{print $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}')
  [ "$dims" = "$w $h" ] || { bad "$f is $dims, want $w $h"; return; }
  [ "$(stat -c %s "$f")" -gt 8000 ] || { bad "$f looks blank ($(stat -c %s "$f") bytes)"; return; }
  ok
}
svg() {
  local f=$1
  [ -s "$f" ] && grep -q '<svg' "$f" && [ "$(grep -c '<path' "$f")" -gt 20 ] && ok || bad "$f: not a drawn SVG"
}
# pdf FILE W H: a one-page PDF of W x H points that is not blank (a blank
# page of cairo's compresses to under 2 kB)
pdf() {
  local f=$1 w=$2 h=$3
  if [ ! -s "$f" ]; then bad "$f missing"; return; fi
  [ "$(head -c 5 "$f")" = "%PDF-" ] || { bad "$f is not a PDF"; return; }
  grep -aq "MediaBox \[ 0 0 $w $h \]" "$f" || { bad "$f: page is not $w x $h"; return; }
  [ "$(stat -c %s "$f")" -gt 5000 ] || { bad "$f looks blank ($(stat -c %s "$f") bytes)"; return; }
  ok
}
# ticks SVG X0 X1 Y: the tick labels under the axis X0..X1 (px) whose
# bottom is at Y are apart from each other (tests/svg_ticks.py)
ticks() {
  python3 "$(dirname "$0")/svg_ticks.py" "$@" >"$T/ticks" 2>&1 && ok || bad "tick labels run together: $(cat "$T/ticks")"
}

# a short engagement run: its figures come with it
"$SQ" run "$EX/engagement_active.ini" --out "$T/act" --quiet --set run.t_end_s=0.03 2>"$T/err" || bad "run: $(cat "$T/err")"
png "$T/act/fig5.png" 900 1100; svg "$T/act/fig5.svg"; pdf "$T/act/fig5.pdf" 900 1100
ticks "$T/act/fig5.svg" 100 870 1040
h4=$(od -An -tu1 -j20 -N4 "$T/act/fig4.png" | awk '{print $1*16777216+$2*65536+$3*256+$4}')
[ "$h4" -ge 330 ] && [ "$h4" -le 700 ] && ok || bad "fig4 height $h4 outside 330-700"
png "$T/act/fig4.png" 1570 "$h4"
svg "$T/act/fig4.svg"; pdf "$T/act/fig4.pdf" 1570 "$h4"
# a rerun into a folder of the same name gives the same figures, byte for byte: the curve is
# labelled by the folder's name (not the temporary folder it was drawn in, .act.tmp.PID) and a
# PDF's creation date is fixed (cairo stamps the time)
mkdir -p "$T/again"
"$SQ" run "$T/act/run.ini" --out "$T/again/act" --quiet 2>"$T/err" || bad "rerun: $(cat "$T/err")"
for f in fig5.png fig5.svg fig5.pdf fig4.png fig4.svg fig4.pdf; do
  cmp -s "$T/act/$f" "$T/again/act/$f" && ok || bad "a rerun's $f differs"
done
# --no-figures
"$SQ" run "$EX/engagement_passive.ini" --out "$T/pas" --quiet --no-figures --set run.t_end_s=0.02 || bad "run --no-figures"
[ ! -e "$T/pas/fig5.png" ] && ok || bad "--no-figures drew a figure"
# plot redraws from the CSV files alone, one figure for the two runs
rm -f "$T/act"/fig*.png "$T/act"/fig*.svg
"$SQ" plot "$T" --quiet 2>"$T/err" || bad "plot: $(cat "$T/err")"
png "$T/act/fig5.png" 900 1100
png "$T/fig5.png" 900 1100; svg "$T/fig5.svg"; pdf "$T/fig5.pdf" 900 1100
# glass arm: Fig. 3b
"$SQ" run "$EX/glass_arm_a3.ini" --out "$T/ga" --quiet --set run.t_end_s=0.05 2>"$T/err" || bad "glass arm: $(cat "$T/err")"
png "$T/ga/fig3b.png" 900 600; svg "$T/ga/fig3b.svg"; pdf "$T/ga/fig3b.pdf" 900 600
# cantilever: Fig. 3a, one panel per load (420 x 520 px, after 60 px), a
# 60 px legend strip below; the small load's panel had its ticks run together
"$SQ" cantilever --load-N 0.01,1 --out "$T/c" >/dev/null 2>"$T/err" || bad "cantilever: $(cat "$T/err")"
png "$T/c/fig3a.png" 900 580; svg "$T/c/fig3a.svg"; pdf "$T/c/fig3a.pdf" 900 580
ticks "$T/c/fig3a.svg" 100 460 450; ticks "$T/c/fig3a.svg" 520 880 450
# a 3 x 2 sweep: Fig. 7
sed -e 's/^t_end_s = 0.2/t_end_s = 0.02/' -e 's/^count1 = 7/count1 = 3/' -e 's/^count2 = 6/count2 = 2/' \
  "$EX/fig7_sweep_quick.ini" > "$T/sw.ini"
# (1000 x 720 px with one line of notes under the map, 19 px more for each
# further line: here the largest value; the crests and the paper's best
# point (14 deg, 4 N*mm/rad), which lies on these axes)
"$SQ" sweep "$T/sw.ini" --out "$T/sw" --quiet 2>"$T/err" || bad "sweep: $(cat "$T/err")"
png "$T/sw/fig7.png" 1000 739; svg "$T/sw/fig7.svg"; pdf "$T/sw/fig7.pdf" 1000 739
ticks "$T/sw/fig7.svg" 100 840 598
# a PDF has the same bytes in every time zone (cairo wrote the stamp's zone
# as Z in UTC and +HH'MM elsewhere, a length that moved every byte after it)
for tz in UTC0 IST-5:30 EST5EDT; do # (folders of one name: the title names it)
  mkdir -p "$T/tz_$tz/sw" && cp "$T/sw/sweep.csv" "$T/sw/crest.csv" "$T/tz_$tz/sw/"
  TZ=$tz "$SQ" plot "$T/tz_$tz/sw" --quiet || bad "plot in TZ=$tz"
done
cmp -s "$T/tz_UTC0/sw/fig7.pdf" "$T/tz_IST-5:30/sw/fig7.pdf" &&
  cmp -s "$T/tz_UTC0/sw/fig7.pdf" "$T/tz_EST5EDT/sw/fig7.pdf" &&
  ok || bad "fig7.pdf differs between time zones"
# a figure is an output file as the CSV files are: flushed, then renamed into
# place, its three files drawn before any is renamed; a write, flush or rename
# that fails leaves the earlier figure whole and no temporary file, and
# exits 1 (a file not written). The data change first, so that the new
# figure differs from the old (SQUAMA_FAIL_IO: the N-th output operation fails)
mkdir -p "$T/io/sw" && cp "$T/sw/sweep.csv" "$T/sw/crest.csv" "$T/io/sw/" && "$SQ" plot "$T/io/sw" --quiet
md5sum "$T/io/sw"/fig7.* > "$T/io.md5"
awk -F, 'BEGIN {OFS=","} NR == 2 {$7 = 0.1} {print}' "$T/sw/sweep.csv" > "$T/io/sw/sweep.csv"
n=$(SQUAMA_IO_TRACE=1 "$SQ" plot "$T/io/sw" --quiet --metric max_horizontal_disp_mm 2>&1 >/dev/null |
    sed -n 's/^squama-io: \([0-9]*\) operations$/\1/p')
[ "${n:-0}" = 6 ] && ok || bad "plot of one map: $n output operations, not 6 (3 flushes, 3 renames)"
md5sum -c --quiet "$T/io.md5" >/dev/null 2>&1 && bad "the changed data drew the same figure" || ok
cp "$T/sw/sweep.csv" "$T/io/sw/" && "$SQ" plot "$T/io/sw" --quiet && md5sum -c --quiet "$T/io.md5" && ok || bad "the old figure again"
awk -F, 'BEGIN {OFS=","} NR == 2 {$7 = 0.1} {print}' "$T/sw/sweep.csv" > "$T/io/sw/sweep.csv"
for N in 1 2 3 4; do # the three flushes, the first rename: the earlier figure, all three files
  SQUAMA_FAIL_IO=$N "$SQ" plot "$T/io/sw" --quiet 2>"$T/err"; rc=$?
  [ $rc = 1 ] && grep -q "^squama plot: figures: cannot write" "$T/err" && md5sum -c --quiet "$T/io.md5" &&
    [ -z "$(find "$T/io/sw" -name '.*.tmp.*')" ] && ok || bad "plot, output operation $N failing: exit $rc, $(cat "$T/err")"
done
# in a run, a figure not written is a file not written: exit 1, the earlier folder as it was
"$SQ" run "$EX/engagement_active.ini" --out "$T/iorun" --quiet --set run.t_end_s=0.01 || bad "the earlier run"
(cd "$T/iorun" && find . -type f ! -name timing.csv | LC_ALL=C sort | xargs md5sum) > "$T/iorun.md5"
K=$(SQUAMA_IO_TRACE=1 "$SQ" run "$EX/engagement_active.ini" --out "$T/iorun_n" --quiet --set run.t_end_s=0.011 2>&1 |
    sed -n 's/^squama-io: \([0-9]*\) operations$/\1/p')
for N in $((K - 14)) $((K - 8)) $((K - 3)); do # a flush and renames of fig4 and fig5
  SQUAMA_FAIL_IO=$N "$SQ" run "$EX/engagement_active.ini" --out "$T/iorun" --quiet --set run.t_end_s=0.011 2>"$T/err"; rc=$?
  [ $rc = 1 ] && grep -q "^squama run: \(figures: \)\{0,1\}cannot write $T/iorun/fig" "$T/err" && grep -q "iorun is as it was" "$T/err" &&
    (cd "$T/iorun" && md5sum -c --quiet "$T/iorun.md5") &&
    ok || bad "run, output operation $N of $K failing: exit $rc, $(cat "$T/err")"
done
# a failed point is drawn as failed: make one fail and redraw
awk -F, 'BEGIN {OFS=","} NR == 3 {$4 = "SQ_ERR_PENETRATION"} {print}' "$T/sw/sweep.csv" > "$T/sw2.csv"
mkdir -p "$T/swf" && mv "$T/sw2.csv" "$T/swf/sweep.csv"
# (three lines: the largest value, the failed point, the paper's point; no crest.csv here)
"$SQ" plot "$T/swf" --quiet && png "$T/swf/fig7.png" 1000 758 || bad "plot of a sweep with a failed point"
# another metric is not Fig. 7's: no paper's point, two lines
"$SQ" plot "$T/swf" --metric peak_F_N --quiet && png "$T/swf/fig7.png" 1000 739 || bad "plot --metric: the paper's point"
"$SQ" plot "$T/swf" --metric peak_F_N --quiet && ok || bad "plot --metric"
"$SQ" plot "$T/swf" --metric no_such_column 2>"$T/err"; [ $? = 2 ] && grep -q "^squama plot: figures: .*no result column 'no_such_column'" "$T/err" && ok || bad "unknown metric: $(cat "$T/err")"
# bad input before any output: beside a run, an unknown metric draws nothing
mkdir -p "$T/pm" && cp -r "$T/swf" "$T/pm/sw" && cp -r "$T/act" "$T/pm/run" && rm -f "$T/pm/run"/fig*.*
"$SQ" plot "$T/pm" --metric no_such_column 2>"$T/err"; rc=$?
[ $rc = 2 ] && [ -z "$(ls "$T/pm/run" | grep '^fig')" ] && grep -q "no result column 'no_such_column'" "$T/err" &&
  ok || bad "unknown metric beside a run: exit $rc, drew $(ls "$T/pm/run"): $(cat "$T/err")"

# a belly: its closing line gives its own values (not the engagement's NaNs),
# animate draws it, and a sweep of it maps mu_eff, without crest.csv
"$SQ" run "$EX/belly_drag_backward.ini" --set run.t_end_s=0.05 --set belly.scales=2 --out "$T/be" \
  --no-figures 2>"$T/err" || bad "belly run: $(cat "$T/err")"
tail -1 "$T/err" | grep -q '^held no, mu_eff [0-9.]*, peak_resisting_F_N ' && ! tail -1 "$T/err" | grep -qi nan && ok ||
  bad "belly closing line: $(tail -1 "$T/err")"
# animate draws the belly on the surface, one frame a page (without ffmpeg: the frames kept)
PATH=/nonexistent "$SQ" animate "$T/be" --quiet 2>"$T/err"; [ $? = 1 ] && grep -q "ffmpeg was not found" "$T/err" && ok || bad "animate of a belly: $(cat "$T/err")"
png "$T/be/animation_frames/frame_00000.png" 1200 340
[ "$(ls "$T/be/animation_frames" | wc -l)" = "$(cut -d, -f1 "$T/be/frames.csv" | sed 1d | uniq | wc -l)" ] && ok || bad "a page per frame of the belly"
# runs of several kinds together: one figure of the kind two or more are, none of a lone belly
mkdir -p "$T/mix"; cp -r "$T/be" "$T/mix/a_belly"; cp -r "$T/act" "$T/mix/e1"; cp -r "$T/act" "$T/mix/e2"
rm -rf "$T/mix/a_belly/animation_frames"
"$SQ" plot "$T/mix" --quiet 2>"$T/err" && [ -s "$T/mix/fig5.png" ] && [ ! -e "$T/mix/belly.png" ] && ok || bad "runs of two kinds together: $(ls "$T/mix") $(cat "$T/err")"
{ cat "$EX/belly_drag_backward.ini"; printf '\n[sweep]\nparam1 = surface.height_mm\nvalues1 = 3, 4\n'; } > "$T/bsw.ini"
"$SQ" sweep "$T/bsw.ini" --set run.t_end_s=0.05 --set belly.scales=2 --out "$T/bsw" 2>"$T/err" || bad "belly sweep: $(cat "$T/err")"
png "$T/bsw/fig7.png" 1000 720
[ ! -e "$T/bsw/crest.csv" ] && ! grep -q "crest" "$T/err" && ok || bad "a belly sweep has no crests: $(cat "$T/err")"

# a map of one value everywhere (an empty colour scale, which PLplot refused
# as an invalid window), and one where every point anchored (no value at
# all): drawn without PLplot's warnings
for case in flat anchored; do
  mkdir -p "$T/sw_$case"
  awk -F, -v c="$case" 'BEGIN {OFS=","} NR == 1 {for (i = 1; i <= NF; i++) k[$i] = i; print; next}
    {if (c == "flat") $k["max_horizontal_disp_mm"] = "0.25"; else $k["end_reason"] = "anchored"; print}' \
    "$T/sw/sweep.csv" > "$T/sw_$case/sweep.csv"
  "$SQ" plot "$T/sw_$case" --quiet 2>"$T/err" && ! grep -qi "warning" "$T/err" && ok ||
    bad "plot of a $case map: $(cat "$T/err")"
  png "$T/sw_$case/fig7.png" 1000 739
done

# draw at chosen times: two panels
"$SQ" draw "$T/act" --at 0.001,0.02 --name two --quiet || bad "draw --at"
png "$T/act/two.png" 1060 "$h4"
"$SQ" draw "$T/act" --at abc 2>"$T/err"; [ $? = 2 ] && ok || bad "draw --at abc accepted"
# a time far after the run is its last frame, one far before its first
# (1e300 s was drawn at t = 0: every distance rounded to 1e300)
last=$(tail -1 "$T/act/frames.csv" | cut -d, -f1)
"$SQ" draw "$T/act" --at 1e300,-1e300 --name far 2>"$T/err" &&
  grep -q "at t = $(printf '%.6g' "$last") 0 s" "$T/err" && ok || bad "draw --at 1e300,-1e300: $(cat "$T/err"), last frame $last"
"$SQ" draw "$T/nowhere" 2>"$T/err"; [ $? = 2 ] && grep -q "no such folder" "$T/err" && ok || bad "draw of a missing folder"
"$SQ" draw "$T/c" 2>"$T/err"; [ $? = 2 ] && grep -q "frames.csv" "$T/err" && ok || bad "draw without frames.csv: $(cat "$T/err")"
"$SQ" plot "$T/nowhere" 2>"$T/err"; [ $? = 2 ] && ok || bad "plot of a missing folder"
mkdir -p "$T/empty"; "$SQ" plot "$T/empty" 2>"$T/err"; [ $? = 2 ] && grep -q "nothing drawn from" "$T/err" && ok || bad "plot of an empty folder"
# a truncated CSV is an error naming the file and line, not a crash
mkdir -p "$T/trunc"; cp "$T/act/run.ini" "$T/trunc/"; head -c 300 "$T/act/timeseries.csv" > "$T/trunc/timeseries.csv"
"$SQ" plot "$T/trunc" 2>"$T/err"; [ $? = 2 ] && grep -q "timeseries.csv:[0-9]*: .* fields" "$T/err" && ok || bad "truncated timeseries: $(cat "$T/err")"
# a cell that is not a number, in a column the figure draws, is named too (it was drawn as a gap)
mkdir -p "$T/nan"; cp "$T/act/run.ini" "$T/nan/"
awk -F, 'BEGIN{OFS=","} NR==1{for(i=1;i<=NF;i++) if($i=="F_N") c=i} NR==5{$c="abc"} {print}' "$T/act/timeseries.csv" > "$T/nan/timeseries.csv"
"$SQ" plot "$T/nan" 2>"$T/err"; [ $? = 2 ] && grep -q "timeseries.csv:[0-9]*: F_N: 'abc' is not a number" "$T/err" && ok || bad "a cell that is not a number: $(cat "$T/err")"
# a sweep's map is of a numeric column, not of end_reason or engaged
"$SQ" plot "$T/swf" --metric end_reason 2>"$T/err"; [ $? = 2 ] && grep -q "end_reason: not a numeric result column" "$T/err" && ok || bad "--metric end_reason: $(cat "$T/err")"

# a file of comments only (found by fuzz_csv) is refused, not read past its end
mkdir -p "$T/cm"; printf '#a,#2 cobxA' > "$T/cm/sweep.csv"
"$SQ" plot "$T/cm" 2>"$T/err"; [ $? = 2 ] && grep -q "no header line" "$T/err" && ok || bad "comment-only CSV: $(cat "$T/err")"

# animate: without ffmpeg on PATH it says so, keeps the frames, exits 1
PATH=/nonexistent "$SQ" animate "$T/act" --quiet 2>"$T/err"; rc=$?
[ $rc = 1 ] && grep -q "ffmpeg was not found" "$T/err" && ok || bad "animate without ffmpeg (rc $rc): $(cat "$T/err")"
png "$T/act/animation_frames/frame_00000.png" 550 "$h4"
if command -v ffmpeg >/dev/null; then
  "$SQ" animate "$T/act" --quiet --max-frames 10 2>"$T/err" || bad "animate: $(cat "$T/err")"
  [ "$(stat -c %s "$T/act/engagement.mp4" 2>/dev/null || echo 0)" -gt 2000 ] && ok || bad "engagement.mp4"
  [ ! -e "$T/act/animation_frames" ] && ok || bad "frames left after a made animation"
  "$SQ" animate "$T/act" --quiet --gif --max-frames 5 && [ -s "$T/act/engagement.gif" ] && ok || bad "engagement.gif"
  # a folder whose name holds a % (an image pattern field to ffmpeg) or a : (a protocol)
  cp -r "$T/act" "$T/p%dq"
  "$SQ" animate "$T/p%dq" --quiet --max-frames 3 2>"$T/err" && [ -s "$T/p%dq/engagement.mp4" ] && ok || bad "animate of a folder with a %: $(cat "$T/err")"
  cp -r "$T/act" "$T/an:x"
  (SQR=$(realpath "$SQ"); cd "$T" && "$SQR" animate "an:x" --quiet --max-frames 3 2>"$T/err") && [ -s "$T/an:x/engagement.mp4" ] && ok || bad "animate of a folder an:x: $(cat "$T/err")"
else
  echo "test_figures: ffmpeg not installed: the MP4 and GIF checks were skipped" >&2
fi
"$SQ" animate "$T/act" --fps 0 2>/dev/null; [ $? = 2 ] && ok || bad "animate --fps 0 accepted"

echo "figures: $((n - fail)) passed, $fail failed"
[ "$fail" = 0 ]
