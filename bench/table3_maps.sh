#!/usr/bin/env bash
# table3_maps.sh: why the Table 3 fits of the faithful reading fail (issue 13).
# For each scale, a squama sweep of the load-cell run of
# examples/table3_scaleN${READING}.ini over the final base position (x, y) at
# the file's k (Table 3's k), with the final state of every point: the
# reachable (opening, contact height), the force, and the fit's objective
# there (its measured values and tolerances).  Writes OUT/scaleN/sweep.csv,
# OUT/scaleN/map.csv (x, y, final state, objective) and the maps of the
# opening and the contact height (squama plot), then sweeps k (2-20) at the
# map's best base (OUT/scaleN/k/sweep.csv), and prints per scale the k
# profile, the reachable ranges and the best point.
# usage: bench/table3_maps.sh [build/squama] [OUT] [READING: "" or _rigid_frictionless] [NX] [NY]
set -euo pipefail
SQ=${1:-build/squama}
OUT=${2:-table3_maps}
READING=${3:-}
NX=${4:-6}
NY=${5:-5}
EX="$(dirname "$0")/../examples"
mkdir -p "$OUT"
for n in 1 2 3 4; do
  f="$EX/table3_scale$n$READING.ini"
  d="$OUT/scale$n"
  rm -rf "$d" "$OUT/scale$n.ini"
  # the run part of the fit file, and a sweep of the base over the fit's box
  sed '/^\[fit\]/,$d' "$f" > "$OUT/scale$n.ini"
  cat >> "$OUT/scale$n.ini" <<EOS
[sweep]
param1 = load_cell.scale_base_x_mm
from1 = -8
to1 = -1
count1 = $NX
param2 = load_cell.scale_base_y_mm
from2 = 31
to2 = 39
count2 = $NY
EOS
  nice -n 10 "$SQ" sweep "$OUT/scale$n.ini" --out "$d" --threads 1 --quiet --no-figures
  meas=$(sed -n 's/^measured *= *//p' "$f")
  tol=$(sed -n 's/^tolerance *= *//p' "$f")
  awk -F, -v meas="$meas" -v tol="$tol" '
    BEGIN { split(meas, m, " *, *"); split(tol, t, " *, *"); OFS = "," }
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
              print "x_mm,y_mm,status,opening_deg,F_N,W_N,contact_mm,end_reason,objective"; next }
    { h = $c["final_contact_s_mm"]; o = $c["final_opening_deg"]; F = $c["final_F_N"]
      ok = $c["status"] == "ok" && h != "" && o != "" && F != ""
      obj = ok ? ((h - m[1]) / t[1])^2 + ((o - m[2]) / t[2])^2 + ((F - m[3]) / t[3])^2 : 1e12
      print $c["load_cell.scale_base_x_mm"], $c["load_cell.scale_base_y_mm"], $c["status"], o, F,
            $c["final_W_N"], h, $c["end_reason"], obj }' "$d/sweep.csv" > "$d/map.csv"
  for metric in final_opening_deg final_contact_s_mm final_F_N; do
    mkdir -p "$d/$metric" && cp "$d/sweep.csv" "$d/$metric/"
    "$SQ" plot "$d/$metric" --metric "$metric" --quiet || true
  done
  # the k profile at the map's best base: the same run at k from 2 to 20 N*mm/rad
  bx=$(awk -F, 'NR > 1 && (!b++ || $9 < m) { m = $9; x = $1; y = $2 } END { print x, y }' "$d/map.csv")
  sed '/^\[fit\]/,$d' "$f" > "$OUT/scale${n}_k.ini"
  cat >> "$OUT/scale${n}_k.ini" <<EOS
[sweep]
param1 = scale.k_base_Nmm_per_rad
values1 = 2, 4, 6, 8, 10, 14, 20
EOS
  rm -rf "$d/k"
  nice -n 10 "$SQ" sweep "$OUT/scale${n}_k.ini" --out "$d/k" --threads 1 --quiet --no-figures \
    --set load_cell.scale_base_x_mm="${bx% *}" --set load_cell.scale_base_y_mm="${bx#* }"
  echo "scale $n: k profile at the best base ($bx): k, opening, F, contact"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { printf "  %s: %s deg, %s N, %s mm (%s)\n", $c["scale.k_base_Nmm_per_rad"], $c["final_opening_deg"],
             $c["final_F_N"], $c["final_contact_s_mm"], $c["end_reason"] }' "$d/k/sweep.csv"
  awk -F, -v n="$n" -v meas="$meas" '
    NR > 1 && $3 == "ok" && $7 == "" { off++ }
    NR > 1 && $3 != "ok" { failed++ }
    NR > 1 && $3 == "ok" && $7 != "" { if (!s++ || $4 < omin) omin = $4; if (s == 1 || $4 > omax) omax = $4
      if (s == 1 || $7 < hmin) hmin = $7; if (s == 1 || $7 > hmax) hmax = $7
      if ($7 >= 29.5 && $7 <= 30.5) { if (!w++ || $4 > ow) { ow = $4; Fw = $5 } }
      if (s == 1 || $9 < best) { best = $9; bl = $1 "," $2 ": opening " $4 ", F " $5 ", contact " $7 } }
    END { printf "scale %s (measured %s): %d points end on the arm, %d off it (no contact), %d failed; " \
                 "on the arm: opening %.1f..%.1f deg, contact %.1f..%.1f mm; " \
                 "with contact 29.5-30.5 mm: %d points, largest opening %s (F %s); best objective %.3g at %s\n",
                 n, meas, s, off, failed, omin, omax, hmin, hmax, w, w ? ow : "-", w ? Fw : "-", best, bl }' "$d/map.csv"
done
