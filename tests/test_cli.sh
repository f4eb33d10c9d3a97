#!/usr/bin/env bash
# test_cli.sh: the squama CLI's contract: commands, files, columns, exit codes.
set -u
SQ="$1"
. "$(dirname "$0")/lib.sh"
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

# squama run: the files and columns of the contract
EX="$(dirname "$0")/../examples"
expect 0 "$SQ" run --help
expect 0 "$SQ" run --keys
grep -q '^scale.k_base_Nmm_per_rad' "$T/out" && ok || bad "run --keys lists the keys"
expect 0 "$SQ" run "$EX/engagement_passive.ini" --out "$T/r" --quiet
head -1 "$T/r/timeseries.csv" | grep -qx 't_s,base_x_mm,base_y_mm,base_disp_mm,base_angle_deg,scale_tip_x_mm,scale_tip_y_mm,pillar_tip_dx_mm,overlap_mm,F_N,W_N,contact_s_mm,n_contacts,state' && ok || bad "timeseries header"
head -1 "$T/r/summary.csv" | grep -qx 'engaged,first_contact_t_s,lost_contact_t_s,max_horizontal_disp_mm,peak_F_N,min_contact_s_mm,end_reason,steps,rhs_evals' && ok || bad "summary header"
head -1 "$T/r/timing.csv" | grep -qx 'wall_s' && ok || bad "timing.csv holds the wall time"
head -1 "$T/r/frames.csv" | grep -qx 't_s,body,node,x_mm,y_mm' && ok || bad "frames header"
grep -q '^true,0,.*,lost_contact,' "$T/r/summary.csv" && ok || bad "passive engagement ends by losing contact"
grep -q '^git_revision = ' "$T/r/run.ini" && grep -q '^k_base_Nmm_per_rad = 5.12' "$T/r/run.ini" && ok || bad "run.ini resolved"
tail -1 "$T/r/timeseries.csv" | grep -q ',none$' && ok || bad "the last row has no contact"
awk -F, 'NR>1 && $14=="none" && $12!="" {bad=1} END {exit bad}' "$T/r/timeseries.csv" && ok || bad "contact_s empty without contact"
grep -q ',pillar,8,' "$T/r/frames.csv" && grep -q ',scale,8,' "$T/r/frames.csv" && ok || bad "frames hold the bodies"
# the resolved run.ini runs again to the same rows
expect 0 "$SQ" run "$T/r/run.ini" --out "$T/r2" --quiet
cmp -s "$T/r/timeseries.csv" "$T/r2/timeseries.csv" && ok || bad "run.ini reproduces the run"
expect 0 "$SQ" run "$EX/glass_arm_a3.ini" --out "$T/g" --quiet --set run.t_end_s=0.01
awk -F, 'NR==2 {exit ($5=="" && $6=="" && $9=="" ? 0 : 1)}' "$T/g/timeseries.csv" && ok || bad "glass arm: scale columns empty"
# bad input: exit 2, nothing written
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "$T/b1" --set scale.kbase=3
grep -q "did you mean scale.k_base_Nmm_per_rad" "$T/err" && ok || bad "--set suggests the key"
[ -e "$T/b1" ] && bad "nothing written for bad input" || ok
printf '[run]\nkind = engagement\nt_end_s = 0.1\n[integrator]\ndt_s = 5e-7\n[scale]\nk_base_Nmm_per_rad = 4\ntheta0_deg = 5\ntheta_free_deg = 14\n[pillar]\nsegmnts = 8\n' > "$T/bad.ini"
expect 2 "$SQ" run "$T/bad.ini" --out "$T/b2"
grep -q "bad.ini:11: pillar.segmnts: unknown key; did you mean pillar.segments" "$T/err" && ok || bad "file:line: key in the message: $(cat "$T/err")"
expect 2 "$SQ" run "$T/missing.ini" --out "$T/b3"
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "$T/b4" --set integrator.dt_s=abc
# numerical failure: exit 3 with the time and what to change
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nf" --quiet --set integrator.dt_s=2e-5 --set run.output_interval_s=1e-4
grep -q "at t = " "$T/err" && grep -q "integrator.dt_s" "$T/err" && ok || bad "failure names the time and the fix: $(cat "$T/err")"
grep -q ',SQ_ERR_' "$T/nf/summary.csv" && ok || bad "summary records the failure"
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nb" --quiet --set run.max_steps=200
grep -q "run.max_steps" "$T/err" && grep -q ',SQ_ERR_BUDGET,' "$T/nb/summary.csv" && ok || bad "step budget: $(cat "$T/err")"
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nw" --quiet --set run.max_wall_s=1e-6
grep -q ',SQ_ERR_BUDGET,' "$T/nw/summary.csv" && ok || bad "wall-time budget: $(cat "$T/err")"
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/np" --quiet --set contact.penetration_limit_mm=1e-3
grep -q "contact.penetration_limit_mm" "$T/err" && grep -q ',SQ_ERR_PENETRATION,' "$T/np/summary.csv" && ok || bad "penetration: $(cat "$T/err")"
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "$T/n0" --quiet --set contact.penetration_limit_mm=1e-5
grep -q "already overlap by .* mm at t = 0" "$T/err" && [ ! -e "$T/n0" ] && ok || bad "initial overlap: $(cat "$T/err")"

# estimate-k: Table 2
expect 0 "$SQ" estimate-k "$EX/table2.csv" --out "$T/k"
head -1 "$T/k/k_estimates.csv" | grep -qx 'scale,k_up_Nmm_per_rad,k_down_Nmm_per_rad' && ok || bad "k_estimates header"
head -1 "$T/k/k_interval.csv" | grep -qx 'k_min_Nmm_per_rad,k_max_Nmm_per_rad,consistent' && ok || bad "k_interval header"
grep -q ',true$' "$T/k/k_interval.csv" && ok || bad "Table 2 is consistent"
grep -q "consistent with every row: 7.22 to 8.35" "$T/out" && ok || bad "readable table printed"
printf 'scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n1,2.5,45.5,1.13,6.41\n' > "$T/badk.csv"
expect 2 "$SQ" estimate-k "$T/badk.csv" --out "$T/kb"
grep -q "badk.csv:2: 5 fields" "$T/err" && ok || bad "table error names the line: $(cat "$T/err")"
[ -e "$T/kb" ] && bad "nothing written for a bad table" || ok
# scales-needed
expect 0 "$SQ" scales-needed --out "$T/s"
head -1 "$T/s/scales_needed.csv" | grep -qx 'force_N,mass_kg,incline_deg,mu_body,weight_N,load_N,share_of_weight,scales_needed' && ok || bad "scales header"
grep -q '^0.5,0.73,90,0,.*,15$' "$T/s/scales_needed.csv" && ok || bad "0.5 N, 0.73 kg: 15 scales"
expect 0 "$SQ" scales-needed --from "$T/r/summary.csv" --mass-kg 0.73
expect 2 "$SQ" scales-needed --incline-deg 120
# fit: the files of the contract, on a tiny fit
{ grep -v '^;' "$EX/glass_arm_a3.ini" | sed 's/^speed_mm_s = 20/speed_mm_s = 200/'
  printf '\n[fit]\nparameters = glass_arm.contact_height_mm\nlower = 2.8\nupper = 3.4\ntargets = peak_F_N\nmeasured = 0.9\nmax_evals = 6\nstarts = 1\n'; } > "$T/fit.ini"
expect 0 "$SQ" fit "$T/fit.ini" --out "$T/fit" --quiet
head -1 "$T/fit/fit.csv" | grep -qx 'parameter,value,unit,lower,upper' && ok || bad "fit.csv header"
grep -q '^glass_arm.contact_height_mm,.*,mm,2.8,3.4$' "$T/fit/fit.csv" && ok || bad "fit.csv row"
head -1 "$T/fit/targets.csv" | grep -qx 'target,measured,simulated,residual' && ok || bad "targets.csv header"
[ -s "$T/fit/best/timeseries.csv" ] && [ -s "$T/fit/best/run.ini" ] && ok || bad "the best run is written"
[ "$(grep -c . "$T/fit/evals.csv")" = 7 ] && ok || bad "every evaluation logged"
sed 's/^upper = 3.4/upper = 2.0/' "$T/fit.ini" > "$T/fitbad.ini"
expect 2 "$SQ" fit "$T/fitbad.ini" --out "$T/fb"
grep -q "lower 2.8 must be below upper 2" "$T/err" && ok || bad "bad bounds: $(cat "$T/err")"
sed 's/^targets = peak_F_N/targets = peak_force/' "$T/fit.ini" > "$T/fitbad2.ini"
expect 2 "$SQ" fit "$T/fitbad2.ini" --out "$T/fb2"
grep -q "fitbad2.ini:.*: fit.targets: 'peak_force' is not a target" "$T/err" && ok || bad "bad target names the line: $(cat "$T/err")"

echo "cli: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
