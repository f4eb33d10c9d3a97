#!/usr/bin/env bash
# install-deps.sh: the Debian 12 packages squama needs to build and test.
# Installs only what is missing; uses sudo when not root.
# python3-numpy, -cffi (the Python package over libsquama), -matplotlib (its
# Fig. 5 example), -pandas (Result.frame(), optional for users, tested in
# CI); help2man (the man pages, from the CLI's --help).
set -euo pipefail
pkgs=(build-essential cmake pkg-config git clang libomp-dev libgsl-dev libinih-dev libnlopt-dev
      libopenmpi-dev openmpi-bin libclang-rt-14-dev cppcheck valgrind
      libplplot-dev plplot-driver-cairo libcmark-gfm-dev libcmark-gfm-extensions-dev ffmpeg
      python3 python3-numpy python3-cffi python3-matplotlib python3-pandas help2man)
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
