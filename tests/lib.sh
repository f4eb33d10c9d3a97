# lib.sh: the shell tests' common start: a scratch folder removed on exit,
# and pass/fail counters: ok, and bad MESSAGE (which prints it).
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0; n=0
ok()  { n=$((n+1)); }
bad() { n=$((n+1)); fail=$((fail+1)); echo "FAILED: $*" >&2; }
