#!/usr/bin/env bash
# test.sh: install dependencies, build from scratch and run the whole test
# suite twice: with gcc, and with clang under AddressSanitizer and
# UndefinedBehaviorSanitizer.  Both builds use -Wall -Wextra -Wpedantic -Werror.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
jobs=$(nproc)
rm -rf build-test build-asan

echo "== gcc build and tests =="
cmake -S . -B build-test -DCMAKE_C_COMPILER=gcc -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-test -j"$jobs"
ctest --test-dir build-test --output-on-failure -j"$jobs"

echo "== clang + ASan + UBSan build and tests =="
# without MPI here: Open MPI's own allocations would show up as leaks; the
# MPI sweep test runs in the gcc build above
cmake -S . -B build-asan -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DSQUAMA_SANITIZE=ON -DSQUAMA_BENCH=OFF -DSQUAMA_MPI=OFF >/dev/null
cmake --build build-asan -j"$jobs"
# fontconfig and pango (under PLplot's cairo driver) keep font caches they
# never free: tests/lsan.supp names them, and nothing of squama's
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp":print_suppressions=0 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

echo "== cppcheck on the library =="
cppcheck --enable=warning,performance,portability --std=c11 --error-exitcode=1 -q \
  -I include -I src -I build-test/generated src/

echo "== valgrind memcheck of one short run =="
valgrind --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite,indirect -q \
  build-test/squama run examples/engagement_passive.ini --out "$(mktemp -d)/vg" --quiet --no-figures \
  --set run.t_end_s=0.002

echo "== fuzzing the file readers (libFuzzer, ${SQUAMA_FUZZ_SECONDS:-10} s each) =="
rm -rf build-fuzz
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DSQUAMA_FUZZ=ON -DSQUAMA_TESTS=OFF \
      -DSQUAMA_BENCH=OFF -DSQUAMA_MPI=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$jobs"
# fuzz_spec: the [sweep] and [fit] readers behind a valid run, written back and read
# again; fuzz_endless: each input repeated without end into a pipe, which every
# reader must refuse at once (a hang fails by -timeout)
for h in run_file:run path:path table:table csv:csv spec:spec endless:endless; do
  corpus=$(mktemp -d)
  cp fuzz/corpus/"${h#*:}"/* "$corpus"/
  log="$corpus.log"
  if ! build-fuzz/fuzz/fuzz_"${h%%:*}" -max_total_time="${SQUAMA_FUZZ_SECONDS:-10}" -max_len=4096 \
       -timeout=60 -rss_limit_mb=2048 "$corpus" >"$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz_${h%%:*}: a crash or sanitizer report (the input is in the current folder)"
    exit 1
  fi
  echo "fuzz_${h%%:*}: $(grep -E '^Done' "$log")"
done
echo "all checks passed"
