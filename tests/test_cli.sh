#!/usr/bin/env bash
# test_cli.sh: the squama CLI's contract: commands, files, columns, exit codes.
set -u
SQ="$1"; SQA=$(realpath "$1")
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
expect 2 "$SQ" describe --body scale --k-base-Nmm-per-rad 1e300
grep -q "out of range: allowed 1e-06 to 1e+06" "$T/err" && ok || bad "describe --k-base 1e300: $(cat "$T/err")"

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
# a rerun into its own folder replaces it (the figures it wrote are its own)
expect 0 "$SQ" cantilever --load-N 0.01,0.1 --out "$T/c2"
# --quiet prints nothing; --no-figures draws none; the numbers are the same
expect 0 "$SQ" cantilever --load-N 0.01,0.1 --out "$T/c2" --quiet --no-figures
[ ! -s "$T/out" ] && [ ! -s "$T/err" ] && ok || bad "cantilever --quiet printed: $(cat "$T/out" "$T/err")"
ls "$T/c2" | grep -q 'fig3a' && bad "cantilever --no-figures drew fig3a" || ok
cmp -s "$T/c/cantilever_tip.csv" "$T/c2/cantilever_tip.csv" && ok || bad "cantilever --quiet --no-figures: other numbers"

expect 2 "$SQ" cantilever --load-N abc --out "$T/d"
expect 2 "$SQ" cantilever --load-N 0.1 --segments 1 --out "$T/e"
expect 2 "$SQ" cantilever --load-N 1e-300 --out "$T/e"
# SIGTERM stops the relaxation: exit 1, no folder and no temporary one
"$SQ" cantilever --load-N 0.1 --dt-s 1e-9 --out "$T/cint" >/dev/null 2>"$T/err" &
pid=$!; sleep 1; kill -TERM $pid; wait $pid; rc=$?
[ $rc = 1 ] && [ ! -e "$T/cint" ] && ! ls -a "$T" | grep -q '^\.cint\.tmp' && grep -q "interrupted" "$T/err" && ok || bad "cantilever after SIGTERM: exit $rc: $(cat "$T/err")"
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
# a command line with a control byte (a file name may hold one) is recorded as $'..\x01..',
# so the run.ini runs again and its figures are drawn
mkdir -p "$T/$(printf 'c\001d')" && cp "$EX/engagement_passive.ini" "$T/$(printf 'c\001d')/e.ini"
expect 0 "$SQ" run "$T/$(printf 'c\001d')/e.ini" --out "$T/b8" --quiet --set run.t_end_s=0.002
grep -qF "c\x01d/e.ini'" "$T/b8/run.ini" && [ -e "$T/b8/fig5.svg" ] && ok || bad "a control byte in the command: $(grep command "$T/b8/run.ini" | cat -v)"
expect 0 "$SQ" run "$T/b8/run.ini" --out "$T/b9" --quiet
# a [sweep] key is set in the sweep file, not by --set (one message, the library's)
expect 2 "$SQ" sweep "$EX/fig7_sweep_quick.ini" --out "$T/b7" --set sweep.count1=3
grep -q "sweep.count1: unknown key; a \[sweep\] section makes a file a sweep (squama sweep), not a single run, and its keys are set in that file" "$T/err" && ok || bad "--set of a [sweep] key: $(cat "$T/err")"
# a control byte (here an escape sequence) is named by its code, never echoed to the terminal
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "$T/b5" --set "scale.theta_free_deg=1$(printf '\033')[31m4"
grep -q "scale.theta_free_deg: control character 0x1b at character 2 of the value" "$T/err" && ! grep -q "$(printf '\033')" "$T/err" && ok || bad "--set with a control byte: $(cat -v "$T/err")"
# nor is one in a path the message names (a file name may hold an escape sequence)
expect 2 "$SQ" run "$T/no$(printf '\033')[31mfile.ini" --out "$T/b5"
grep -qF 'no\x1b[31mfile.ini: cannot open' "$T/err" && ! grep -q "$(printf '\033')" "$T/err" && ok || bad "a path with a control byte: $(cat -v "$T/err")"
# the C1 control CSI (U+009B, UTF-8 c2 9b) too, while other UTF-8 stays as it is
expect 2 "$SQ" run "$T/n$(printf '\303\251')$(printf '\302\233')31m.ini" --out "$T/b5"
grep -qF "n$(printf '\303\251')\xc2\x9b31m.ini: cannot open" "$T/err" && ok || bad "a path with a C1 control: $(cat -v "$T/err")"
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "" --quiet
grep -q "a folder needs a name" "$T/err" && ok || bad "--out empty: $(cat "$T/err")"
# a kind's defaults, as a run file that runs
expect 0 "$SQ" run --defaults glass_arm
cp "$T/out" "$T/gdef.ini"
grep -qx 'kind = glass_arm' "$T/gdef.ini" && ok || bad "--defaults: $(head -3 "$T/gdef.ini")"
expect 0 "$SQ" run "$T/gdef.ini" --out "$T/gdef" --quiet --no-figures --set run.t_end_s=0.002
expect 2 "$SQ" run --defaults bogus
# --keys gives each numeric key's range
expect 0 "$SQ" run --keys
grep -q '^glass_arm.contact_height_mm  *mm  *G  *0.05..1000 ' "$T/out" && ok || bad "--keys range: $(grep contact_height "$T/out")"
expect 2 "$SQ" estimate-k "$EX/table2.csv" --out "$T/kmu" --mu -1
grep -q "estimate-k: --mu -1: must be in \[0, 10\]" "$T/err" && [ ! -e "$T/kmu" ] && ok || bad "--mu -1: $(cat "$T/err")"
expect 0 "$SQ" run "$EX/engagement_passive.ini" --out "$T/b6" --quiet --no-figures --set run.t_end_s=0.01 --set ' run.t_end_s = 0.002 '
grep -q "^t_end_s = 0.002 " "$T/b6/run.ini" && ok || bad "--set with blanks around the key and value, the last of two"
# numerical failure: exit 3 with the time and what to change
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nf" --quiet --set integrator.dt_s=2e-5 --set run.output_interval_s=1e-4
grep -q "at t = " "$T/err" && grep -q "integrator.dt_s" "$T/err" && ok || bad "failure names the time and the fix: $(cat "$T/err")"
grep -q ',SQ_ERR_' "$T/nf/summary.csv" && ok || bad "summary records the failure"
# every row and frame once: the failed step left the state where the last row was
for f in timeseries frames; do
  [ -z "$(cut -d, -f1-3 "$T/nf/$f.csv" | sort | uniq -d)" ] && ok || bad "$f.csv repeats a row after the failure: $(cut -d, -f1-3 "$T/nf/$f.csv" | sort | uniq -d | head -2)"
done
# a model too large for the implicit method's dense Jacobian is refused by name
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/nj" --quiet --set integrator.method=implicit --set run.replicas=500
grep -q "dense Jacobian of the 16000 state variables" "$T/err" && [ ! -e "$T/nj" ] && ok || bad "implicit, too large: $(cat "$T/err")"
# budgets: an RK4 run beyond its step budget is refused before it starts
# (the default budget too: 1e12 steps would take months); an adaptive one
# is stopped when it has spent it
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nb" --quiet --set run.max_steps=200
grep -q "6e+05 steps, more than the budget run.max_steps = 200" "$T/err" && [ ! -e "$T/nb" ] && ok || bad "step budget, RK4: $(cat "$T/err")"
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/nb" --set integrator.dt_s=1e-12 --set run.t_end_s=1
grep -q "1e+12 steps, more than the budget run.max_steps = 1e+08 (the default): raise run.max_steps" "$T/err" && [ ! -e "$T/nb" ] && ok || bad "default step budget: $(cat "$T/err")"
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nb" --quiet --set run.max_steps=200 --set integrator.method=rkf45
grep -q "run.max_steps" "$T/err" && grep -q ',SQ_ERR_BUDGET,' "$T/nb/summary.csv" && ok || bad "step budget, adaptive: $(cat "$T/err")"
[ -z "$(cut -d, -f1 "$T/nb/timeseries.csv" | uniq -d)" ] && ok || bad "timeseries.csv repeats its last row at the budget"
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/nw" --quiet --set run.max_wall_s=1e-6
grep -q ',SQ_ERR_BUDGET,' "$T/nw/summary.csv" && ok || bad "wall-time budget: $(cat "$T/err")"
expect 3 "$SQ" run "$EX/engagement_passive.ini" --out "$T/np" --quiet --set contact.penetration_limit_mm=1e-3
grep -q "contact.penetration_limit_mm" "$T/err" && grep -q ',SQ_ERR_PENETRATION,' "$T/np/summary.csv" && ok || bad "penetration: $(cat "$T/err")"
expect 2 "$SQ" run "$EX/engagement_passive.ini" --out "$T/n0" --quiet --set contact.penetration_limit_mm=1e-5
grep -q "already overlap by .* mm at t = 0" "$T/err" && [ ! -e "$T/n0" ] && ok || bad "initial overlap: $(cat "$T/err")"

# help for every command the usage lists, version and help among them
expect 0 "$SQ" help version
grep -q "^usage: squama version" "$T/out" && ok || bad "squama help version: $(cat "$T/out" "$T/err")"
expect 0 "$SQ" help help
grep -q "^usage: squama <command>" "$T/out" && ok || bad "squama help help: $(cat "$T/out" "$T/err")"

# estimate-k: Table 2
expect 0 "$SQ" estimate-k "$EX/table2.csv" --out "$T/k"
head -1 "$T/k/k_estimates.csv" | grep -qx 'scale,k_up_Nmm_per_rad,k_down_Nmm_per_rad' && ok || bad "k_estimates header"
head -1 "$T/k/k_interval.csv" | grep -qx 'k_min_Nmm_per_rad,k_max_Nmm_per_rad,consistent' && ok || bad "k_interval header"
grep -q ',true$' "$T/k/k_interval.csv" && ok || bad "Table 2 is consistent"
grep -q "consistent with every row: 7.22 to 8.35" "$T/out" && ok || bad "readable table printed"
# the folder keeps the table it read, and reruns from it alone
cmp -s "$T/k/load_cell_table.csv" "$EX/table2.csv" && grep -qx 'table_copy = load_cell_table.csv' "$T/k/run.ini" &&
  ok || bad "estimate-k keeps its table"
expect 0 "$SQ" estimate-k "$T/k/load_cell_table.csv" --out "$T/k2"
cmp -s "$T/k/k_estimates.csv" "$T/k2/k_estimates.csv" && cmp -s "$T/k/k_interval.csv" "$T/k2/k_interval.csv" &&
  ok || bad "estimate-k reruns from its folder's table"
# its run.ini is a record, not a run file, and squama run says so
expect 2 "$SQ" run "$T/k/run.ini" --out "$T/krun"
grep -q "is the record of a squama estimate-k folder (its options), not a run file" "$T/err" && [ ! -e "$T/krun" ] &&
  ok || bad "squama run of a record: $(cat "$T/err")"
for c in sweep fit sensitivity; do
  expect 2 "$SQ" $c "$T/k/run.ini" --out "$T/k$c"
  grep -q "^squama $c: .*is the record of a squama estimate-k folder" "$T/err" && ok || bad "squama $c of a record: $(cat "$T/err")"
done
# a table read twice (estimates, copy) must read the same: a pipe does not
expect 2 "$SQ" estimate-k <(cat "$EX/table2.csv") --out "$T/kpipe"
grep -q "read twice, it gave other rows" "$T/err" && [ ! -e "$T/kpipe" ] && ok || bad "estimate-k of a pipe: $(cat "$T/err")"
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
# option mistakes said for what they are
expect 2 "$SQ" scales-needed --m 1
grep -qx "squama scales-needed: '--m' is ambiguous: it could be --mass-kg or --mu-body" "$T/err" && ok || bad "ambiguous prefix: $(cat "$T/err")"
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/q1" --quiet=1
grep -q "^squama run: --quiet takes no value ('--quiet=1')" "$T/err" && [ ! -e "$T/q1" ] && ok || bad "flag with a value: $(cat "$T/err")"
expect 2 "$SQ" run -qx "$EX/engagement_active.ini" --out "$T/q2"
grep -q "^squama run: unknown option '-q'" "$T/err" && ok || bad "a short option in a cluster: $(cat "$T/err")"
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/q3" --help=1
grep -q "^squama run: --help takes no value" "$T/err" && ok || bad "--help=1: $(cat "$T/err")"
expect 2 "$SQ" reproduce --studies "table2," --out "$T/rcomma"
[ ! -e "$T/rcomma" ] && ok || bad "--studies with a trailing comma ran"
expect 2 "$SQ" scales-needed --from "$T/r/summary.csv" --force-N 1
grep -q "both give the forces" "$T/err" && ok || bad "--from with --force-N: $(cat "$T/err")"
# an empty study list is no list; blanks around names are allowed
expect 2 "$SQ" reproduce --studies "" --out "$T/rnone"
[ ! -e "$T/rnone" ] && grep -q "no study named" "$T/err" && ok || bad "--studies '': $(cat "$T/err")"
# a load out of range is named once, not with a second prefix and the status
expect 2 "$SQ" cantilever --load-N 5e-10 --out "$T/cz"
grep -qx "squama cantilever: load = 5e-10 N: must be 0 or 1e-9 <= |P| <= 100 N" "$T/err" && ok || bad "cantilever's message: $(cat "$T/err")"
# the paper's 16 scales are quoted for its vertical surface only
expect 0 "$SQ" scales-needed --incline-deg 0
grep -q "no scale is needed" "$T/out" && ! grep -q "16 engaged scales hold" "$T/out" && ok || bad "scales-needed at incline 0: $(tail -1 "$T/out")"
grep -q '^squama_version = ' "$T/s/run.ini" && grep -qx 'force_N = 0.16, 0.35, 0.5' "$T/s/run.ini" && ok || bad "scales-needed records its inputs and version"
awk 'BEGIN {print "peak_F_N"; for (i = 0; i <= 100000; i++) print 0.1}' > "$T/forces.csv"
expect 2 "$SQ" scales-needed --from "$T/forces.csv"
grep -q "forces.csv:100002: more than 100000 forces" "$T/err" && ok || bad "forces past the limit are not dropped silently: $(cat "$T/err")"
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

# --- what the hostile-input probe (issue 16) found ------------------------------
# endless inputs end at once: the readers hold a bounded line, a bounded file
printf '[run]\nkind = engagement\nt_end_s = 0.01\n[integrator]\ndt_s = 5e-7\n[scale]\nk_base_Nmm_per_rad = 4\ntheta0_deg = 5\ntheta_free_deg = 14\n[path]\nkind = table\nfile = %s\n' /dev/zero > "$T/zero.ini"
expect 2 timeout 20 "$SQ" run "$T/zero.ini" --out "$T/z1" --quiet
grep -q "/dev/zero:1: binary data (a NUL byte)" "$T/err" && ok || bad "a path table at /dev/zero: $(cat "$T/err")"
expect 2 timeout 20 "$SQ" estimate-k /dev/zero --out "$T/z2"
grep -q "/dev/zero:1: binary data" "$T/err" && ok || bad "estimate-k /dev/zero: $(cat "$T/err")"
expect 2 timeout 20 "$SQ" run /dev/zero --out "$T/z3"
expect 2 timeout 20 "$SQ" run <(yes 'a = 1') --out "$T/z4"
grep -q "more than 1048576 bytes: not a run file" "$T/err" && ok || bad "an endless run file: $(cat "$T/err")"
expect 2 timeout 20 "$SQ" sweep <(yes '; a comment') --out "$T/z5"
mkfifo "$T/endless.csv"
{ printf 'scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n1,'; yes 1 | tr -d '\n'; } > "$T/endless.csv" 2>/dev/null &
expect 2 timeout 20 "$SQ" estimate-k "$T/endless.csv" --out "$T/z6"
grep -q "endless.csv:2: line is longer than 4096 characters" "$T/err" && ok || bad "an endless line: $(cat "$T/err")"
wait 2>/dev/null
# a path table is read more than once: a pipe is refused, not waited for
sed "s|/dev/zero|$T/endless.csv|" "$T/zero.ini" > "$T/endless.ini"
expect 2 timeout 20 "$SQ" run "$T/endless.ini" --out "$T/z7" --quiet
grep -q "path.file: .*endless.csv is a pipe, not a file" "$T/err" && ok || bad "a pipe as path table: $(cat "$T/err")"
[ ! -e "$T/z1" ] && [ ! -e "$T/z4" ] && [ ! -e "$T/z6" ] && [ ! -e "$T/z7" ] && ok || bad "nothing written for endless inputs"
# a run file from a pipe
expect 0 "$SQ" run <(cat "$EX/engagement_active.ini") --out "$T/pipe" --quiet --no-figures --set run.t_end_s=0.002
# run.ini reads back, however long the command line: "command =" goes on in
# indented lines of at most 120 characters
sets=(); for i in $(seq 40); do sets+=(--set "scale.theta0_deg=5"); done
long="$T/$(printf 'd%.0s' $(seq 230))"
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$long" --quiet --set run.t_end_s=0.002 "${sets[@]}"
awk 'length > 120 {exit 1}' "$long/run.ini" && ok || bad "run.ini: a line over 120 characters"
[ "$(sed -n '/^command = /,/^$/p' "$long/run.ini" | grep -c '^  ')" -gt 3 ] && ok || bad "the command goes on in continuation lines"
expect 0 "$SQ" run "$long/run.ini" --out "$T/long2" --quiet --no-figures
cmp -s "$long/timeseries.csv" "$T/long2/timeseries.csv" && ok || bad "the long run.ini reruns"
expect 0 "$SQ" plot "$long"
# 300 --set, the last one wins
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$T/m300" --quiet --no-figures --set run.t_end_s=0.001 "${sets[@]}" "${sets[@]}" "${sets[@]}" "${sets[@]}" "${sets[@]}" "${sets[@]}" "${sets[@]}" --set scale.theta0_deg=6
grep -q '^theta0_deg = 6 ' "$T/m300/run.ini" && ok || bad "the 281st --set is applied"
# bad input that used to succeed
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/k1" --set run.kind=glass_arm
grep -q "run.kind: cannot be changed" "$T/err" && [ ! -e "$T/k1" ] && ok || bad "--set run.kind: $(cat "$T/err")"
expect 2 "$SQ" estimate-k "$EX/table2.csv" --out "$T/k2" --mu 11
printf 'scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n1,2.5,1e-300,1.13,6.41,6.87\n' > "$T/tiny.csv"
expect 2 "$SQ" estimate-k "$T/tiny.csv" --out "$T/k3" --mu 10
grep -q "theta_o_deg = 1e-300 is out of range" "$T/err" && [ ! -e "$T/k3" ] && ok || bad "theta_o = 1e-300: $(cat "$T/err")"
expect 2 "$SQ" fit "$T/fit.ini" --out "$T/k4" --set glass_arm.contact_height_mm=3
grep -q "is a fitted parameter" "$T/err" && [ ! -e "$T/k4" ] && ok || bad "fit --set of a fitted key: $(cat "$T/err")"
# messages: a folder as run file, a table without its file, a byte-order mark
expect 2 "$SQ" run "$EX" --out "$T/k5"
grep -q "is a folder, not a run file" "$T/err" && ok || bad "a folder as run file: $(cat "$T/err")"
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/k6" --set path.kind=table
grep -q "path.file: missing; path.kind = table needs it" "$T/err" && ok || bad "path.kind=table without a file: $(cat "$T/err")"
{ printf '\xef\xbb\xbf'; cat "$EX/table2.csv"; } > "$T/bom.csv"
expect 0 "$SQ" estimate-k "$T/bom.csv" --out "$T/k7"
cmp -s "$T/k7/k_estimates.csv" "$T/k/k_estimates.csv" && ok || bad "a table with a byte-order mark reads as without"
# measurement tables: 100000 rows read, the 100001st refused
awk 'BEGIN {print "scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm"; for (i = 0; i < 100000; i++) print i ",2.5,45.5,1.13,6.41,6.87"}' > "$T/rows.csv"
expect 0 "$SQ" estimate-k "$T/rows.csv" --out "$T/k8"
echo "x,2.5,45.5,1.13,6.41,6.87" >> "$T/rows.csv"
expect 2 "$SQ" estimate-k "$T/rows.csv" --out "$T/k9"
grep -q "rows.csv:100002: more than 100000 rows" "$T/err" && ok || bad "the 100001st row: $(cat "$T/err")"
# path tables: the 10 000 001st row is refused (10 million are read: 18 s, 1.3 GB, not run here)
awk 'BEGIN {print "t,x,y"; for (i = 0; i <= 10000000; i++) printf "%d,0,0\n", i}' > "$T/rows_path.csv"
sed "s|/dev/zero|$T/rows_path.csv|" "$T/zero.ini" > "$T/rows_path.ini"
expect 2 "$SQ" run "$T/rows_path.ini" --out "$T/k10" --quiet
grep -q "rows_path.csv:10000002: more than 10000000 rows" "$T/err" && ok || bad "the 10 000 001st path row: $(cat "$T/err")"
rm -f "$T/rows_path.csv"
# --out on a regular file: refused by every command, before any work
: > "$T/afile"
for c in "run $EX/engagement_active.ini" "fit $T/fit.ini" "sweep $EX/fig7_sweep_quick.ini" "estimate-k $EX/table2.csv" \
         "cantilever --load-N 0.1" "scales-needed" "reproduce --quick --studies scales"; do
  expect 2 "$SQ" $c --out "$T/afile"
  grep -q "is a file, not a folder" "$T/err" && [ ! -s "$T/afile" ] && ok || bad "$c --out FILE: $(cat "$T/err")"
done

# --- an output folder is replaced as a whole, or refused ---------------------
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$T/whole" --quiet --set run.t_end_s=0.002
ls "$T/whole"/*.png >/dev/null 2>&1 && ok || bad "a run draws its figures"
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$T/whole" --quiet --set run.t_end_s=0.003 --no-figures
! ls "$T/whole"/*.png >/dev/null 2>&1 && ok || bad "run --no-figures leaves no earlier figures beside its data"
[ -z "$(find "$T" -maxdepth 1 -name '.whole.*')" ] && [ -z "$(find "$T/whole" -name '.*')" ] && ok || bad "no temporary files after a run"
echo "notes" > "$T/whole/notes.txt"
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/whole" --quiet --set run.t_end_s=0.002
grep -q "holds notes.txt, which squama run does not write" "$T/err" && [ -f "$T/whole/notes.txt" ] && ok || bad "a folder holding other files: $(cat "$T/err")"
# by any spelling: a missing folder and .. (the check was skipped, and the folder replaced)
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/nowhere/../whole" --quiet --set run.t_end_s=0.002
[ -f "$T/whole/notes.txt" ] && ok || bad "--out missing/../DIR replaced DIR's files"
# a new folder spelt NEW/. is made; a link to nothing is refused before the run
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$T/newdot/." --quiet --no-figures --set run.t_end_s=0.002
[ -s "$T/newdot/summary.csv" ] && ok || bad "--out NEW/.: $(ls -a "$T/newdot" 2>&1)"
ln -s "$T/nothing_here" "$T/dangling"
expect 2 "$SQ" run "$EX/engagement_active.ini" --out "$T/dangling" --quiet --set run.t_end_s=0.002
# so is reproduce: a report goes into a new folder or an earlier report's, not among other files
expect 2 "$SQ" reproduce --out "$T/whole" --studies table2
grep -q "holds [a-z.]*, which squama reproduce does not write" "$T/err" && [ ! -e "$T/whole/report.md" ] && ok || bad "reproduce into a folder of other files: $(cat "$T/err")"
mkdir -p "$T/empty"
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$T/empty" --quiet --no-figures --set run.t_end_s=0.002
# stale temporary folders and files of a killed process are removed by the next run
mkdir "$T/.whole2.tmp.999999999"; mkdir -p "$T/whole2"; : > "$T/whole2/.summary.csv.tmp.999999999"
expect 0 "$SQ" run "$EX/engagement_active.ini" --out "$T/whole2" --quiet --no-figures --set run.t_end_s=0.002
[ ! -e "$T/.whole2.tmp.999999999" ] && [ ! -e "$T/whole2/.summary.csv.tmp.999999999" ] && ok || bad "leftovers of a killed run removed"

# --- a path table is copied into the folder and named by its SHA-256 --------
mkdir -p "$T/tab"
awk 'BEGIN {print "t,x,y"; for (i = 0; i <= 100; i++) printf "%.3f,%.5f,0\n", i * 0.001, i * 0.0262}' > "$T/tab/base.csv"
sed -e 's/^kind = constant_velocity/kind = table\nfile = base.csv/' -e '/^vx_mm_s/d' "$EX/engagement_active.ini" > "$T/tab/run.ini"
expect 0 "$SQ" run "$T/tab/run.ini" --out "$T/tr1" --quiet --no-figures --set run.t_end_s=0.05
cmp -s "$T/tab/base.csv" "$T/tr1/path_table.csv" && ok || bad "the table is copied"
grep -qx "file = path_table.csv" "$T/tr1/run.ini" && grep -qx "sha256 = $(sha256sum < "$T/tab/base.csv" | cut -c1-64)" "$T/tr1/run.ini" && ok || bad "run.ini names the copy and its sha256"
rm "$T/tab/base.csv"
(cd / && "$SQA" run "$T/tr1/run.ini" --out "$T/tr2" --quiet --no-figures) && ok || bad "OUT/run.ini runs without the original table"
for f in timeseries.csv frames.csv summary.csv path_table.csv; do cmp -s "$T/tr1/$f" "$T/tr2/$f" && ok || bad "rerun: $f differs"; done
echo "9,9,0" >> "$T/tr2/path_table.csv"
expect 2 "$SQ" run "$T/tr2/run.ini" --out "$T/tr3" --quiet
grep -q "path.sha256: .* the table is not the one this run was made with" "$T/err" && ok || bad "a changed table is refused: $(cat "$T/err")"
# a sweep over a path table pins the table's bytes: the spec names its
# SHA-256, and a resume after the table changed is refused, not mixed
awk 'BEGIN {print "t,x,y"; for (i = 0; i <= 100; i++) printf "%.3f,%.5f,0\n", i * 0.001, i * 0.0262}' > "$T/tab/base.csv"
{ sed 's/^t_end_s = .*/t_end_s = 0.01/' "$T/tab/run.ini"; printf '\n[sweep]\nparam1 = scale.k_base_Nmm_per_rad\nvalues1 = 3, 4\n'; } > "$T/tab/sw.ini"
expect 0 "$SQ" sweep "$T/tab/sw.ini" --out "$T/tsw" --quiet --no-figures
grep -qx "sha256 = $(sha256sum < "$T/tab/base.csv" | cut -c1-64)" "$T/tsw/sweep_spec.ini" && ok || bad "sweep_spec.ini pins the table"
echo "0.101,2.7,0" >> "$T/tab/base.csv"
expect 2 "$SQ" sweep "$T/tab/sw.ini" --out "$T/tsw" --quiet --no-figures
# the fit folder's spec names its squama
grep -q "^squama_version = " "$T/fit/fit.ini" && grep -q '^\[fit\]' "$T/fit/fit.ini" && ok || bad "fit.ini: version and the resolved fit"
expect 0 "$SQ" fit "$T/fit/fit.ini" --out "$T/fit2" --quiet --no-figures
cmp -s "$T/fit/fit.csv" "$T/fit2/fit.csv" && ok || bad "fit.ini reruns the fit"

echo "cli: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ]
