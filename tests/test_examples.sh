#!/usr/bin/env bash
# test_examples.sh: the shipped examples against their answer files in
# tests/expected/ (summary.csv and timeseries.csv of each run), within
# tolerances (compare_csv: text and counts equal, numbers within 1e-6
# relative).  Regenerate the answers only when a change is meant to move
# the results, and say why in the commit: tests/expected/update.sh.
set -u
SQ="$1"; CMP="$2"; MODE="${3:-full}"; SRC="$(cd "$(dirname "$0")/.." && pwd)"
. "$(dirname "$0")/lib.sh"
for dir in "$SRC"/tests/expected/*/; do
  name=$(basename "$dir")
  # under the sanitizers the belly examples (a minute each there) are left
  # to tests/test_belly.c, which runs the same code on smaller bellies
  [ "$MODE" = subset ] && case "$name" in belly_*) continue ;; esac
  if ! "$SQ" run "$SRC/examples/$name.ini" --out "$T/$name" --quiet --no-figures 2>"$T/err"; then
    bad "$name: the run failed: $(head -c 300 "$T/err")"
    continue
  fi
  for f in summary.csv timeseries.csv scales.csv; do
    [ -f "$dir/$f" ] || continue
    if "$CMP" "$dir/$f" "$T/$name/$f" >"$T/cmp" 2>&1; then ok; else bad "$name/$f: $(cat "$T/cmp")"; fi
  done
done
echo "examples: $n checks, $fail failed"
[ "$fail" = 0 ] && [ "$n" -ge 16 ]
