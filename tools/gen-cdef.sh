#!/usr/bin/env bash
# gen-cdef.sh CC squama.h OUT: the declarations of squama.h as plain C for
# cffi's cdef (the Python package): preprocessed without the system
# headers (cffi knows size_t and uint64_t) or compiler macros (SQ_API is
# then empty), and the header's integer constants kept as #define lines.
set -euo pipefail
CC=$1 H=$2 OUT=$3
fake=$(mktemp -d)
trap 'rm -rf "$fake"' EXIT
touch "$fake/stddef.h" "$fake/stdint.h"
{
  echo "/* generated from squama.h by tools/gen-cdef.sh: do not edit */"
  grep -E '^#define SQ_[A-Z0-9_]+ +[0-9]+$' "$H"
  "$CC" -E -P -undef -nostdinc -I"$fake" "$H"
} >"$OUT.tmp"
mv "$OUT.tmp" "$OUT"
