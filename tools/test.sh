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
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
