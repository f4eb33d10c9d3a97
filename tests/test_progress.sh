#!/usr/bin/env bash
# test_progress.sh SQUAMA EXAMPLES: on a terminal, a progress display is
# one line redrawn with carriage returns; whatever is printed after it (the
# result, "interrupted", an error) starts on a line of its own.  Each
# command runs under script(1) for a terminal and is stopped with SIGTERM
# while its display is up.
set -u
SQ="$1"; EX="$2"
. "$(dirname "$0")/lib.sh"
if ! command -v script >/dev/null; then
  echo "test_progress: script(1) not installed: skipped" >&2
  exit 0
fi
# tty NAME SECONDS CMD...: run CMD on a terminal, SIGTERM after SECONDS
tty() {
  local name=$1 secs=$2; shift 2
  printf '%q ' "$@" >"$T/$name.cmd"
  script -qec "$(cat "$T/$name.cmd") & p=\$!; sleep $secs; kill -TERM \$p 2>/dev/null; wait \$p" /dev/null \
    >"$T/$name.tty" 2>&1
}
# own_line NAME BAR MESSAGE: MESSAGE is in the output, not on a line with BAR
own_line() {
  local name=$1 barre=$2 msg=$3
  if ! grep -aq -- "$msg" "$T/$name.tty"; then
    bad "$name: no '$msg' in the output: $(tr '\r' '|' <"$T/$name.tty" | head -c 400)"
  elif grep -a -- "$msg" "$T/$name.tty" | grep -aq -- "$barre"; then
    bad "$name: '$msg' printed on the progress line: $(grep -a -- "$msg" "$T/$name.tty" | tr '\r' '|' | head -c 300)"
  else
    ok
  fi
}

# animate: 300 frames take seconds; stopped after 1.5 s
"$SQ" run "$EX/engagement_active.ini" --out "$T/act" --quiet --no-figures \
  --set run.t_end_s=0.03 --set run.frame_interval_s=1e-4 || bad "run for the animation"
tty animate 1.5 env PATH=/nonexistent "$SQ" animate "$T/act" --max-frames 300
own_line animate "animate \[" "squama animate: interrupted after"
# fit: its evaluations on one line, then the result and "interrupted"
tty fit 3 "$SQ" fit "$EX/table3_scale1.ini" --out "$T/fit"
own_line fit "evaluation [0-9]* of at most" "squama fit: interrupted after"
own_line fit "evaluation [0-9]* of at most" "^fit: [0-9]* evaluations"
echo "progress: $((n - fail)) passed, $fail failed"
[ "$fail" = 0 ]
