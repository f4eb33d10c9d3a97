#!/usr/bin/env bash
# test_docs.sh: the docs say what the program does.  docs/run-files.md's key
# table is the library's table of keys (tools/keys-table.sh), every kind's
# required keys are listed, and every example is described.
set -u
SQ="$1"; SRC="$(cd "$(dirname "$0")/.." && pwd)"
. "$(dirname "$0")/lib.sh"
"$SRC/tools/keys-table.sh" "$SQ" > "$T/table.md"
awk '/^\| key \| unit \| kinds \| range \| meaning \|/,/prints this table\)\.$/' "$SRC/docs/run-files.md" > "$T/docs.md"
if diff -u "$T/docs.md" "$T/table.md" > "$T/diff"; then ok; else bad "docs/run-files.md's key table differs from squama run --keys (tools/keys-table.sh): $(head -20 "$T/diff")"; fi
for e in "$SRC"/examples/*.ini; do
  ex=$(basename "$e" .ini); fam=${ex%[0-9]}
  # a numbered family (table3_scale1..4) may be described as a whole
  if [ "$fam" != "$ex" ]; then pat="${fam}[0-9N]"; else pat="$ex\.ini"; fi
  if grep -rqE "$pat" "$SRC/docs" "$SRC/README.md"; then ok; else bad "examples/$ex.ini is described nowhere in docs/ or README.md"; fi
done
echo "docs: $n checks, $fail failed"
[ "$fail" = 0 ]
