#!/usr/bin/env bash
# install-deps.sh: the Debian 12 packages squama needs to build and test.
# Installs only what is missing; uses sudo when not root.
# python3-numpy, -cffi (the Python package over libsquama), -matplotlib (its
# Fig. 5 example), -pandas (Result.frame(), optional for users, tested in
# CI); help2man (the man pages, from the CLI's --help); libsundials-dev
# (integrator.method = implicit: SUNDIALS ARKODE; Debian has no lighter
# package with its headers: without recommends it brings 99 packages, 56 MB
# to download, 252 MiB installed, most of it PETSc and hypre that squama
# never links; docs/benchmarks.md#what-sundials-costs-ci).
set -euo pipefail
pkgs=(build-essential cmake pkg-config git clang libomp-dev libgsl-dev libinih-dev libnlopt-dev nettle-dev
      libopenmpi-dev openmpi-bin libclang-rt-14-dev cppcheck valgrind
      libplplot-dev plplot-driver-cairo libcmark-gfm-dev libcmark-gfm-extensions-dev ffmpeg
      python3 python3-numpy python3-cffi python3-matplotlib python3-pandas help2man
      libsundials-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" = 0 ] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
