#!/usr/bin/env bash
# test_cli.sh: the squama CLI's contract: commands, files, columns, exit codes.
set -u
SQ="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0; n=0
ok()  { n=$((n+1)); }
bad() { n=$((n+1)); fail=$((fail+1)); echo "FAILED: $*" >&2; }
expect() { # expect STATUS CMD...
  local want=$1; shift
  "$@" >"$T/out" 2>"$T/err"; local got=$?
  if [ "$got" = "$want" ]; then ok; else bad "exit $got (want $want): $* :: $(head -c 300 "$T/err")"; fi
}

expect 0 "$SQ" --help
expect 0 "$SQ" version
expect 2 "$SQ" no-such-command
expect 0 "$SQ" describe --help
expect 0 "$SQ" cantilever --help
expect 0 "$SQ" reproduce --help

expect 0 "$SQ" describe --body scale
head -1 "$T/out" | grep -qx 'segment,length_mm,thickness_mm,width_mm,wall_height_mm,area_mm2,mass_kg,inertia_kg_mm2,I_area_mm4,k_joint_Nmm_per_rad,damping_Nmms_per_rad' && ok || bad "describe header"
[ "$(wc -l < "$T/out")" = 9 ] && ok || bad "describe scale: 8 rows"
expect 0 "$SQ" describe --body pillar --segments 16
[ "$(wc -l < "$T/out")" = 17 ] && ok || bad "describe pillar: 16 rows"
expect 2 "$SQ" describe --body wing
grep -q "wing" "$T/err" && ok || bad "describe names the bad value"
expect 2 "$SQ" describe --body scale --segments 7
expect 2 "$SQ" describe --body pillar --segments x

expect 0 "$SQ" cantilever --load-N 0.01,0.1 --out "$T/c"
head -1 "$T/c/cantilever_tip.csv" | grep -qx 'model,load_N,segments,tip_dx_mm,tip_dy_mm' && ok || bad "tip header"
head -1 "$T/c/cantilever_profile.csv" | grep -qx 'model,load_N,node,y_mm,x_mm' && ok || bad "profile header"
[ "$(grep -c . "$T/c/cantilever_tip.csv")" = 9 ] && ok || bad "tip rows: 4 models x 2 loads"
for mdl in dynamic discrete_static euler_bernoulli elastica; do
  grep -q "^$mdl,0.1," "$T/c/cantilever_tip.csv" && ok || bad "model $mdl in tip csv"
done
[ "$(grep -c '^elastica,0.01,' "$T/c/cantilever_profile.csv")" -ge 49 ] && ok || bad "elastica profile: nodes + 41 points"
grep -q '^git_revision = ' "$T/c/run.ini" && ok || bad "run.ini records the revision"
ls -a "$T/c" | grep -q '\.tmp\.' && bad "temporary files left" || ok
# the same inputs give the same bytes
expect 0 "$SQ" cantilever --load-N 0.01,0.1 --out "$T/c2"
cmp -s "$T/c/cantilever_tip.csv" "$T/c2/cantilever_tip.csv" && cmp -s "$T/c/cantilever_profile.csv" "$T/c2/cantilever_profile.csv" && ok || bad "bit-identical reruns"

expect 2 "$SQ" cantilever --load-N abc --out "$T/d"
expect 2 "$SQ" cantilever --load-N 0.1 --segments 1 --out "$T/e"
[ -e "$T/e" ] && bad "no output folder after bad input" || ok
expect 2 "$SQ" cantilever --load-N 0.1
expect 2 "$SQ" cantilever --load-N 0.1 --out "$T/f" --integrator euler

echo "cli: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
