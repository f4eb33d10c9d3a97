"""svg_ticks.py FILE.svg X0 X1 Y: are the tick labels under an axis readable?

The labels under the axis that spans X0..X1 (px) with its bottom edge at Y
are the first row of glyphs below Y (past the y axis's lowest label) in the SVG that PLplot's cairo
driver writes: one <use x= y=> per glyph, each a <symbol> whose outline
gives its width.  Glyphs closer than a character's width belong to one
label.  The labels are readable when there are at least two of them, that
is, when neighbouring labels are more than a character's width apart;
labels that run together ("0.000 0.005 0.010" with 3 px between them) make
one.  Prints what it found; exit status 0 if readable, 1 if not.
"""
import collections
import re
import sys


def glyph_extents(svg):
    """symbol id -> (left, right) of its outline, from the path's x values."""
    ext = {}
    for gid, d in re.findall(r'<symbol[^>]*id="([^"]+)"[^>]*>\s*<path[^>]*d="([^"]*)"', svg):
        nums = [float(v) for v in re.findall(r"-?[0-9.]+(?:e-?[0-9]+)?", d)]
        xs = nums[0::2]
        if xs:
            ext[gid] = (min(xs), max(xs))
    return ext


def main():
    path, x0, x1, ybot = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    with open(path, encoding="utf-8") as f:
        svg = f.read()
    ext = glyph_extents(svg)
    rows = collections.defaultdict(list)
    for gid, x, y in re.findall(r'<use xlink:href="#([^"]+)" x="([-0-9.]+)" y="([-0-9.]+)"', svg):
        x, y = float(x), float(y)
        # below the y axis's lowest label (centred on the bottom edge), above the axis title
        if ybot + 12 < y < ybot + 45 and x0 - 40 <= x <= x1 + 40 and gid in ext:
            rows[round(y, 1)].append((x + ext[gid][0], x + ext[gid][1]))
    if not rows:
        print("%s: no tick labels below y = %g" % (path, ybot))
        return 1
    glyphs = sorted(rows[min(rows)])
    widths = sorted(r - l for l, r in glyphs)
    char_w = widths[len(widths) // 2]
    labels, gaps = 1, []
    for (l0, r0), (l1, r1) in zip(glyphs, glyphs[1:]):
        if l1 - r0 > char_w:
            labels += 1
            gaps.append(l1 - r0)
    print("%s: %d tick labels under x %g..%g, %s px apart (a character is %.0f px wide)"
          % (path, labels, x0, x1, "%.0f" % min(gaps) if gaps else "-", char_w))
    return 0 if labels >= 2 else 1


if __name__ == "__main__":
    sys.exit(main())
