#!/usr/bin/env bash
# test_bad_inputs.sh: every file in tests/bad_inputs/ is refused with the
# message its .expect names (FILE:LINE: key: what is wrong), exit status 2,
# and no output folder.  NAME.expect: line 1 the command (run, sweep, fit,
# estimate-k, or path: a run file that reads NAME as its base path), line 2
# the text the message must contain.
set -u
SQ="$1"; DIR="$2"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0; n=0
for e in "$DIR"/*.expect; do
  name=$(basename "$e" .expect)
  kind=$(sed -n 1p "$e"); want=$(sed -n 2p "$e")
  f=$(realpath "$(ls "$DIR/$name".* | grep -v '\.expect$' | head -1)")
  out="$T/out_$name"
  case "$kind" in
    run|sweep|fit) "$SQ" "$kind" "$f" --out "$out" --quiet >/dev/null 2>"$T/err"; rc=$? ;;
    estimate-k) "$SQ" estimate-k "$f" --out "$out" >/dev/null 2>"$T/err"; rc=$? ;;
    path)
      printf '[run]\nkind = engagement\nt_end_s = 0.01\n[integrator]\ndt_s = 5e-7\n[scale]\nk_base_Nmm_per_rad = 4\ntheta0_deg = 5\ntheta_free_deg = 14\n[path]\nkind = table\nfile = %s\n' "$f" > "$T/wrap.ini"
      "$SQ" run "$T/wrap.ini" --out "$out" --quiet >/dev/null 2>"$T/err"; rc=$? ;;
    *) echo "FAILED: $name: unknown kind $kind"; fail=$((fail+1)); continue ;;
  esac
  n=$((n+1))
  if [ "$rc" != 2 ]; then
    echo "FAILED: $name: exit $rc, want 2: $(head -c 300 "$T/err")"; fail=$((fail+1))
  elif ! grep -qF -- "$want" "$T/err"; then
    echo "FAILED: $name: message lacks '$want': $(head -c 300 "$T/err")"; fail=$((fail+1))
  elif [ -e "$out" ]; then
    echo "FAILED: $name: $out was created"; fail=$((fail+1))
  elif [ "$(grep -c . "$T/err")" != 1 ]; then
    echo "FAILED: $name: more than one message line: $(cat "$T/err")"; fail=$((fail+1))
  fi
done
echo "bad inputs: $((n-fail)) passed, $fail failed"
[ "$fail" = 0 ] && [ "$n" -ge 40 ]
