#!/usr/bin/env bash
# make-man.sh SQUAMA OUTDIR [EPOCH]: the man pages from the CLI's own help,
# with help2man: OUTDIR/squama.1 (squama --help, --version) and one page per
# command, OUTDIR/squama-CMD.1 (squama CMD --help).  The commands are read
# from `squama --help`, so a new command gets its page without a change
# here.  EPOCH (seconds, e.g. the last commit's time) dates the pages, so
# the same sources give the same pages.
set -euo pipefail
SQ=$1 OUT=$2
[ -n "${3:-}" ] && export SOURCE_DATE_EPOCH=$3
mkdir -p "$OUT"
rm -f "$OUT"/*.1 "$OUT"/*.1.tmp # no page of a command that is gone, nor of a failed run
version=$("$SQ" --version | awk '{print $2}')
# the commands: indented lines under "commands:" in squama --help
mapfile -t cmds < <("$SQ" --help | awk '/^commands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {on = 0}' |
                    grep -vxE 'help|version')
see=""
for c in "${cmds[@]}"; do see+="${see:+, }\\fBsquama-$c\\fR(1)"; done
inc=$(mktemp)
trap 'rm -f "$inc"' EXIT
printf '[SEE ALSO]\n%s\n.PP\nThe full documentation is in the docs/ folder of the source tree:\ndocs/cli.md, docs/run-files.md, docs/formats.md, docs/model.md.\n' "$see" > "$inc"
help2man -N --no-discard-stderr -n "a snake's ventral scale catching on a flexible pillar" \
  --include "$inc" -o "$OUT/squama.1.tmp" "$SQ"
mv "$OUT/squama.1.tmp" "$OUT/squama.1"
for c in "${cmds[@]}"; do
  about=$("$SQ" --help | awk -v c="$c" '$1 == c {sub(/^ *[^ ]+ +/, ""); print; exit}')
  printf '[SEE ALSO]\n\\fBsquama\\fR(1)\n' > "$inc"
  help2man -N --no-discard-stderr --version-string="$version" -n "$about" --include "$inc" \
    -o "$OUT/squama-$c.1.tmp" "$SQ $c"
  # the page's title is the command's: SQUAMA-RUN, not SQUAMA
  sed -i "s/^\\.TH SQUAMA /.TH SQUAMA-$(echo "$c" | tr a-z A-Z) /" "$OUT/squama-$c.1.tmp"
  mv "$OUT/squama-$c.1.tmp" "$OUT/squama-$c.1"
done
