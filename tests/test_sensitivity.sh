#!/bin/bash
# test_sensitivity.sh: `squama sensitivity` on a small design (3 parameters,
# 8 base samples, 40 short runs): the files and their columns, the design's
# layout in samples.csv, indices that the rows give again by the estimators'
# formulas, the same bytes at 1 and 2 threads and 2 MPI processes and after
# kills, and bad files refused before anything is written. The estimators
# themselves are checked on the Ishigami function (test_sensitivity.c).
set -u
SQ="$1"; EX="$2"
. "$(dirname "$0")/lib.sh"

sed -e 's/^t_end_s = 0.3/t_end_s = 0.02/' "$EX/engagement_active.ini" > "$T/s.ini"
cat >> "$T/s.ini" <<'INI'

[sensitivity]
parameters = start.F0_N, scale.theta0_deg,
  scale.k_base_Nmm_per_rad
lower = 0.05, 2, 2
upper = 0.3, 8, 12
samples = 8
bootstrap = 50
INI
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
SS=("$SQ" sensitivity "$T/s.ini" --quiet)
"${SS[@]}" --out "$T/a1" --threads 1 || bad "1 thread"
"${SS[@]}" --out "$T/a2" --threads 2 --no-figures || bad "2 threads"
for f in sobol.csv outputs.csv samples.csv sensitivity_spec.ini sobol.png sobol.svg sobol.pdf; do
  [ -s "$T/a1/$f" ] && ok || bad "no $f"
done
[ ! -e "$T/a2/sobol.png" ] && ok || bad "--no-figures drew the figure"
[ "$(head -1 "$T/a1/sobol.csv")" = "output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi" ] && ok || bad "sobol.csv header: $(head -1 "$T/a1/sobol.csv")"
[ "$(grep -c . "$T/a1/sobol.csv")" = 10 ] && ok || bad "sobol.csv: 3 outputs x 3 parameters"
[ "$(cut -d, -f1 "$T/a1/sobol.csv" | sort -u | tr '\n' ' ')" = "engaged max_horizontal_disp_mm output peak_F_N " ] && ok || bad "sobol.csv outputs"
[ "$(grep -c . "$T/a1/samples.csv")" = 41 ] && ok || bad "samples.csv: 8 x (3 + 2) runs"
head -1 "$T/a1/samples.csv" | grep -q '^index,sample,matrix,start.F0_N,scale.theta0_deg,scale.k_base_Nmm_per_rad,status,level,engaged,max_horizontal_disp_mm,peak_F_N,' && ok || bad "samples.csv header"
for f in sobol.csv outputs.csv samples.csv; do
  cmp -s "$T/a1/$f" "$T/a2/$f" && ok || bad "$f: 1 and 2 threads differ"
done
# the design and the indices, from samples.csv by the estimators' formulas
python3 - "$T/a1" <<'PY' && ok || bad "samples.csv: the design's layout, and sobol.csv from its rows"
import csv, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/samples.csv")))
P = ["start.F0_N", "scale.theta0_deg", "scale.k_base_Nmm_per_rad"]
lo, hi = [0.05, 2, 2], [0.3, 8, 12]
k, bad = 3, 0
for j in range(8):
    g = rows[j * (k + 2):(j + 1) * (k + 2)]
    if [r["matrix"] for r in g] != ["A", "B", "AB1", "AB2", "AB3"] or any(int(r["sample"]) != j for r in g):
        print("layout", j, file=sys.stderr); bad = 1
    A, B = [float(g[0][p]) for p in P], [float(g[1][p]) for p in P]
    for i in range(k):
        want = [B[c] if c == i else A[c] for c in range(k)]
        if [float(g[2 + i][p]) for p in P] != want:
            print("AB", j, i, file=sys.stderr); bad = 1
    for c in range(k):
        if not (lo[c] <= A[c] <= hi[c] and lo[c] <= B[c] <= hi[c]):
            print("outside the box", j, c, file=sys.stderr); bad = 1
def y(r, o):
    return (1.0 if r[o] == "true" else 0.0) if o == "engaged" else float(r[o])
sob = {(r["output"], r["parameter"]): r for r in csv.DictReader(open(d + "/sobol.csv"))}
for o in ["max_horizontal_disp_mm", "peak_F_N"]:
    ya = [y(rows[j * 5], o) for j in range(8)]; yb = [y(rows[j * 5 + 1], o) for j in range(8)]
    allv = ya + yb; m = sum(allv) / 16; V = sum((v - m) ** 2 for v in allv) / 15
    for i, p in enumerate(P):
        yab = [y(rows[j * 5 + 2 + i], o) for j in range(8)]
        s1 = sum(yb[j] * (yab[j] - ya[j]) for j in range(8)) / 8 / V
        st = sum((ya[j] - yab[j]) ** 2 for j in range(8)) / 16 / V
        r = sob[(o, p)]
        if abs(float(r["S1"]) - s1) > 1e-6 * max(1, abs(s1)) or abs(float(r["ST"]) - st) > 1e-6 * max(1, abs(st)):
            print("indices", o, p, r["S1"], s1, r["ST"], st, file=sys.stderr); bad = 1
        if not (float(r["S1_lo"]) <= float(r["S1_hi"]) and float(r["ST_lo"]) <= float(r["ST_hi"])):
            print("interval", o, p, file=sys.stderr); bad = 1
sys.exit(bad)
PY
awk -F, 'NR>1 && $1=="engaged" {s=$2} END {exit !(s >= 0 && s <= 1)}' "$T/a1/outputs.csv" && ok || bad "outputs.csv: a share of runs that engage"
if "$SQ" version | grep -q ' mpi'; then
  mpirun -n 2 "${SS[@]}" --out "$T/am" --threads 1 --no-figures >"$T/mpi.log" 2>&1 || bad "mpirun -n 2: $(tail -3 "$T/mpi.log")"
  cmp -s "$T/a1/sobol.csv" "$T/am/sobol.csv" && cmp -s "$T/a1/samples.csv" "$T/am/samples.csv" && ok || bad "2 MPI processes give other files"
  [ -s "$T/am/points.1.log" ] && ok || bad "rank 1 ran nothing"
fi
# killed at any moment, resumed with another thread count
for delay in 0.5 0.8 0.8 0.8 0.8 0.8 0.8; do
  { timeout -s KILL "$delay" "${SS[@]}" --out "$T/ak" --threads 2 --no-figures; } 2>/dev/null
  [ -e "$T/ak/sobol.csv" ] && break
done
"${SS[@]}" --out "$T/ak" --threads 1 --no-figures || bad "resume"
cmp -s "$T/a1/sobol.csv" "$T/ak/sobol.csv" && cmp -s "$T/a1/samples.csv" "$T/ak/samples.csv" && ok || bad "resume after kills gives other files"
# the spec is the same study; another study in the folder is refused
"$SQ" sensitivity "$T/a1/sensitivity_spec.ini" --out "$T/a1" --quiet --no-figures && cmp -s "$T/a1/sobol.csv" "$T/a2/sobol.csv" && ok || bad "sensitivity_spec.ini is the same study"
sed 's/^samples = 8/samples = 9/' "$T/s.ini" > "$T/s9.ini"
"$SQ" sensitivity "$T/s9.ini" --out "$T/a1" --quiet 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "holds a different sensitivity study" "$T/err" && ok || bad "another study in the folder (rc $rc): $(cat "$T/err")"
# the figure is redrawn by plot
"$SQ" plot "$T/a2" --quiet && [ -s "$T/a2/sobol.png" ] && ok || bad "squama plot draws sobol"
# bad files: exit 2, nothing written
for case in 's/^samples = 8/samples = 1/|samples' 's/^lower = 0.05, 2, 2/lower = 0.05, 2/|need 3 values each' \
            's/^upper = 0.3, 8, 12/upper = 0.3, 8, 1/|must be below upper' 's/^bootstrap = 50/bootstrapx = 50/|unknown key' \
            's/^  scale.k_base/  scale.segments, scale.k_base/|not a real-valued key' \
            's/^upper = 0.3, 8, 12/upper = 0.3, 8, 1e9/|upper bound of scale.k_base' \
            's/^confidence.*//; s/^samples = 8/samples = 8\nconfidence = 1.5/|between 0 and 1' \
            's/^parameters = .*/parameters = start.F0_N, start.F0_N,/|given twice'; do
  sed -e "${case%%|*}" "$T/s.ini" > "$T/b.ini"; want=${case#*|}
  "$SQ" sensitivity "$T/b.ini" --out "$T/bx" --quiet 2>"$T/err"; rc=$?
  [ "$rc" = 2 ] && grep -q -- "$want" "$T/err" && [ ! -e "$T/bx" ] && ok || bad "bad file '${case%%|*}' (rc $rc): $(cat "$T/err")"
done
"$SQ" sensitivity "$T/s.ini" --out "$T/bx" --set start.F0_N=0.2 2>"$T/err"; rc=$?
[ "$rc" = 2 ] && grep -q "is a parameter of the design" "$T/err" && [ ! -e "$T/bx" ] && ok || bad "--set on a parameter (rc $rc)"
# a study whose every run fails has no estimate: exit 3, with the files as the record (it exited 0)
"$SQ" sensitivity "$T/s.ini" --out "$T/fails" --quiet --no-figures --set integrator.dt_s=4e-5 2>"$T/err"; rc=$?
[ "$rc" = 3 ] && grep -q "no estimate" "$T/err" && [ -s "$T/fails/samples.csv" ] && ok || bad "every run failing (rc $rc): $(cat "$T/err")"
"$SQ" sensitivity --help | grep -q "sobol.csv" && ok || bad "--help"
echo "sensitivity_cli: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
