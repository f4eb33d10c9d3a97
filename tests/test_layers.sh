#!/usr/bin/env bash
# test_layers.sh: the library's modules call only downward.  Every object
# file of libsquama.a belongs to a module; the modules are ordered from the
# bottom (core) to the top (studies), as docs/architecture.md lays them out;
# a symbol an object uses must be defined in its own module or one below.
# A module that calls one that calls it back fails here, as does a file
# that is in no module.
set -u
LIB="$1"
. "$(dirname "$0")/lib.sh"
order="core io model state kinematics chain passive contact dynamics observe integrate drive runcfg scenario run studies"
module_of() {
  case "$1" in
    util|status|digest|io_table) echo core ;;
    io_path) echo io ;;
    beam|model|model_validate|modal) echo model ;;
    state) echo state ;;
    kinematics) echo kinematics ;;
    chain) echo chain ;;
    passive) echo passive ;;
    broadphase|narrowphase|friction|contact|contact_events) echo contact ;;
    dynamics|statics|elastica) echo dynamics ;;
    observe|stability) echo observe ;;
    integrate|implicit) echo integrate ;;
    driver) echo drive ;;
    run_keys|run_key_table|run_validate|run_items|run_defaults|run_file) echo runcfg ;;
    scenario_*) echo scenario ;;
    run) echo run ;;
    sweep|sweep_refine|sweep_rows|fit|analysis|sensitivity) echo studies ;;
    *) echo none ;;
  esac
}
rank() { local i=0; for m in $order; do [ "$m" = "$1" ] && { echo $i; return; }; i=$((i+1)); done; echo 99; }
# defined symbols -> module
declare -A def_mod
while read -r obj sym; do
  def_mod[$sym]=$(module_of "$obj")
done < <(nm -A --defined-only "$LIB" 2>/dev/null | awk '$2 ~ /^[TDRB]$/ || $3 ~ /^[TDRB]$/ {n=split($1,a,":"); o=a[n-1]; sub(/\.c\.o$/,"",o); print o, $NF}')
[ "${#def_mod[@]}" -gt 100 ] && ok || bad "read the library's symbols (${#def_mod[@]})"
while read -r obj sym; do
  m=$(module_of "$obj")
  [ "$m" = none ] && { bad "$obj.c is in no module: add it to test_layers.sh and docs/architecture.md"; continue; }
  d=${def_mod[$sym]:-}
  [ -z "$d" ] && continue # a system library's symbol
  if [ "$(rank "$d")" -gt "$(rank "$m")" ]; then
    bad "$obj.c ($m) calls $sym of the $d module, above it"
  else
    ok
  fi
done < <(nm -A --undefined-only "$LIB" 2>/dev/null | awk '{n=split($1,a,":"); o=a[n-1]; sub(/\.c\.o$/,"",o); print o, $NF}')
echo "layers: $n checks, $fail failed"
[ "$fail" = 0 ]
