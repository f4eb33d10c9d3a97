# lib.sh: the shell tests' common start: a scratch folder removed on exit,
# and pass/fail counters: ok, and bad MESSAGE (which prints it).
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0; n=0
ok()  { n=$((n+1)); }
bad() { n=$((n+1)); fail=$((fail+1)); echo "FAILED: $*" >&2; }
# a short engagement run (0.5 ms), the start of sweep files of many quick points
short_engagement() {
  printf '[run]\nkind = engagement\nt_end_s = 0.0005\noutput_interval_s = 1e-4\n[integrator]\ndt_s = 5e-7\n'
  printf '[scale]\nk_base_Nmm_per_rad = 4\ntheta0_deg = 5\ntheta_free_deg = 14\n'
}
