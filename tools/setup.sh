#!/usr/bin/env bash
# setup.sh: install dependencies and build squama into build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSQUAMA_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)"
echo "setup: built build/squama"
