#!/usr/bin/env bash
# keys-table.sh SQUAMA: the key table of docs/run-files.md, from `squama run
# --keys` (the library's own table of keys), as markdown on stdout.
# tests/test_docs.sh checks that the docs hold exactly this.
set -eu
"$1" run --keys | awk '
  NR == 1 { print "| key | unit | kinds | range | meaning |"; print "|---|---|---|---|---|"; next }
  /^kinds:/ { sub(/^kinds: /, ""); kinds = $0; next }
  {
    key = $1; unit = $2; k = $3; range = $4
    $1 = ""; $2 = ""; $3 = ""; $4 = ""; sub(/^ +/, "")
    if (unit == "-") unit = ""
    if (range == "-") range = ""; else sub(/\.\./, " to ", range)
    printf "| `%s` | %s | %s | %s | %s |\n", key, unit, k, range, $0
  }
  END { printf "\nKinds: %s (`squama run --keys` prints this table).\n", kinds }'
