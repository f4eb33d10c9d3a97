#!/usr/bin/env bash
# update.sh BUILD/squama: rewrite the answer files from this build (only
# when a change is meant to move the results; say why in the commit).
set -eu
SQ="$1"; HERE="$(cd "$(dirname "$0")" && pwd)"; EX="$HERE/../../examples"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
for e in engagement_active engagement_passive glass_arm_a3 glass_arm_a3.5 \
         load_cell_scale1 load_cell_scale2 load_cell_scale3 load_cell_scale4 \
         belly_vertical belly_drag_backward belly_drag_forward; do
  "$SQ" run "$EX/$e.ini" --out "$T/$e" --quiet --no-figures
  mkdir -p "$HERE/$e"
  cp "$T/$e/summary.csv" "$T/$e/timeseries.csv" "$HERE/$e/"
  [ -f "$T/$e/scales.csv" ] && cp "$T/$e/scales.csv" "$HERE/$e/"
done
