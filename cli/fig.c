/*
 * fig.c: the figure layer over PLplot (cairo driver).  A figure is a draw
 * function; fig_write renders it twice, to PNG (pngcairo) and SVG
 * (svgcairo), each into a temporary file renamed when complete, with one
 * palette (Okabe-Ito, safe for colour-blind readers), white background and
 * black axes.
 */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <plplot/plplot.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* PLplot reports a fatal error through its exit handler; returning 0 tells
 * it not to exit.  The figure is then discarded. */
static int fig_exit_handler(PLCHAR_VECTOR msg) {
  fprintf(stderr, "squama: PLplot: %s\n", msg);
  return 0;
}

static void fig_palette(void) {
  static const PLINT r[FIG_NCOLORS] = {255, 0, 0, 213, 0, 204, 230, 86, 150, 225};
  static const PLINT g[FIG_NCOLORS] = {255, 0, 114, 94, 158, 121, 159, 180, 150, 225};
  static const PLINT b[FIG_NCOLORS] = {255, 0, 178, 0, 115, 167, 0, 233, 150, 225};
  plscmap0n(16);
  for (int i = 0; i < FIG_NCOLORS; i++) plscol0(i, r[i], g[i], b[i]);
  /* cmap1: viridis, by its five anchor colours */
  static const PLFLT pos[5] = {0, 0.25, 0.5, 0.75, 1};
  static const PLFLT cr[5] = {68 / 255., 59 / 255., 33 / 255., 94 / 255., 253 / 255.};
  static const PLFLT cg[5] = {1 / 255., 82 / 255., 145 / 255., 201 / 255., 231 / 255.};
  static const PLFLT cb[5] = {84 / 255., 139 / 255., 140 / 255., 98 / 255., 37 / 255.};
  plscmap1n(256);
  plscmap1l(1, 5, pos, cr, cg, cb, NULL);
}

static int render(const char *dev, const char *tmp, int w, int h, FigDrawFn draw, void *ctx) {
  /* PLplot opens (and closes) the file itself; make sure it can */
  FILE *f = fopen(tmp, "wb");
  if (!f) return -1;
  fclose(f);
  PLINT strm;
  plmkstrm(&strm);
  if (strm < 0) return -1;
  plsstrm(strm);
  plsexit(fig_exit_handler);
  plsdev(dev);
  plsfnam(tmp);
  plspage(0, 0, w, h, 0, 0);
  plscolbg(255, 255, 255);
  fig_palette();
  plinit();
  plfontld(1);
  plschr(0, 1.0);
  draw(ctx);
  plend1();
  struct stat sb;
  return stat(tmp, &sb) == 0 && sb.st_size > 0 ? 0 : -1;
}

static int write_formats(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx,
                         int nformats, char *err, size_t err_sz) {
  static const char *const dev[2] = {"pngcairo", "svgcairo"}, *const ext[2] = {"png", "svg"};
  for (int k = 0; k < nformats; k++) {
    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext[k]);
    snprintf(tmp, sizeof tmp, "%s/.%s.%s.tmp.%ld", dir, name, ext[k], (long)getpid());
    if (render(dev[k], tmp, w, h, draw, ctx) != 0 || rename(tmp, path) != 0) {
      snprintf(err, err_sz, "cannot write %s: %s", path, strerror(errno));
      remove(tmp);
      return -1;
    }
  }
  return 0;
}

int fig_write(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx, char *err,
              size_t err_sz) {
  return write_formats(dir, name, w, h, draw, ctx, 2, err, err_sz);
}

int fig_write_png(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx,
                  char *err, size_t err_sz) {
  return write_formats(dir, name, w, h, draw, ctx, 1, err, err_sz);
}

void fig_range(const double *v, int n, double *lo, double *hi) {
  double a = INFINITY, b = -INFINITY;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) {
      if (v[i] < a) a = v[i];
      if (v[i] > b) b = v[i];
    }
  if (a > *lo) a = *lo; /* merge with what the caller has */
  if (b < *hi) b = *hi;
  *lo = a;
  *hi = b;
}

void fig_pad(double *lo, double *hi, double frac) {
  if (!isfinite(*lo) || !isfinite(*hi)) {
    *lo = 0;
    *hi = 1;
    return;
  }
  double d = *hi - *lo;
  if (d <= 0) d = fabs(*hi) > 0 ? fabs(*hi) * 0.1 : 1.0;
  *lo -= frac * d;
  *hi += frac * d;
}

void fig_line(const double *x, const double *y, int n, int color, int style, double width) {
  plcol0(color);
  pllsty(style);
  plwidth(width);
  int i = 0;
  while (i < n) {
    while (i < n && !(isfinite(x[i]) && isfinite(y[i]))) i++;
    int j = i;
    while (j < n && isfinite(x[j]) && isfinite(y[j])) j++;
    if (j - i >= 2) plline(j - i, x + i, y + i);
    i = j;
  }
  pllsty(1);
  plwidth(1.0);
}

void fig_points(const double *x, const double *y, int n, int color, const char *glyph) {
  plcol0(color);
  for (int i = 0; i < n; i++)
    if (isfinite(x[i]) && isfinite(y[i])) plstring(1, x + i, y + i, glyph);
}

void fig_legend(int n, const char *const *text, const int *color, const int *style,
                const char *const *symbol, int position) {
  PLINT opt[16], tc[16], lc[16], ls[16], sc[16], sn[16];
  PLFLT lw[16], ss[16];
  const char *sym[16];
  if (n > 16) n = 16;
  for (int i = 0; i < n; i++) {
    opt[i] = (style[i] > 0 ? PL_LEGEND_LINE : 0) | (symbol[i] ? PL_LEGEND_SYMBOL : 0);
    tc[i] = FIG_BLACK;
    lc[i] = sc[i] = color[i];
    ls[i] = style[i] > 0 ? style[i] : 1;
    lw[i] = 2.0;
    ss[i] = 1.0;
    sn[i] = 1;
    sym[i] = symbol[i] ? symbol[i] : "";
  }
  PLFLT w, h;
  plcol0(FIG_BLACK);
  PLINT pos = PL_POSITION_INSIDE | (position == FIG_BOTTOM_RIGHT ? PL_POSITION_BOTTOM : PL_POSITION_TOP) |
              (position == FIG_TOP_LEFT ? PL_POSITION_LEFT : PL_POSITION_RIGHT);
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, 0.02, 0.02, 0.08,
           FIG_WHITE, FIG_BLACK, 1, 0, 0, n, opt, 1.0, 0.9, 2.0, 0.0, tc, (PLCHAR_MATRIX)text,
           NULL, NULL, NULL, NULL, lc, ls, lw, sc, ss, sn, (PLCHAR_MATRIX)sym);
}

void fig_text(double x, double y, const char *s, int color, double just) {
  plcol0(color);
  plptex(x, y, 1, 0, just, s);
}

void fig_colorbar(double lo, double hi, const char *label) {
  PLFLT w, h;
  const char *labels[1] = {label};
  PLINT lopt[1] = {PL_COLORBAR_LABEL_RIGHT};
  const char *axis[1] = {"bcvtm"};
  PLFLT ticks[1] = {0};
  PLINT subt[1] = {0};
  PLINT nv[1] = {2};
  PLFLT vals[2] = {lo, hi};
  const PLFLT *vv[1] = {vals};
  plcol0(FIG_BLACK);
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0, 0.03,
             0.9, FIG_WHITE, FIG_BLACK, 1, 1, 0, 1, 1, 1, lopt, (PLCHAR_MATRIX)labels, 1,
             (PLCHAR_MATRIX)axis, ticks, subt, nv, (PLFLT_MATRIX)vv);
}

void fig_subpage(int nx, int ny) { plssub(nx, ny); }
void fig_next(int page) { pladv(page); }
void fig_viewport(double x0, double x1, double y0, double y1) { plvpor(x0, x1, y0, y1); }
void fig_window(double x0, double x1, double y0, double y1) { plwind(x0, x1, y0, y1); }
void fig_box(const char *xlab, const char *ylab, const char *title) {
  plcol0(FIG_BLACK);
  plbox("bcnstf", 0, 0, "bcnstfv", 0, 0);
  pllab(xlab, ylab, title);
}
void fig_fill_rect(double x0, double x1, double y0, double y1, double cmap1_value, int color0) {
  PLFLT x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
  if (color0 >= 0)
    plcol0(color0);
  else
    plcol1(cmap1_value < 0 ? 0 : cmap1_value > 1 ? 1 : cmap1_value);
  plfill(4, x, y);
}

void fig_arrow(double x, double y, double dx, double dy, int color) {
  double len = hypot(dx, dy);
  if (!(len > 0)) return;
  plcol0(color);
  plwidth(2.0);
  PLFLT lx[2] = {x, x + dx}, ly[2] = {y, y + dy};
  plline(2, lx, ly);
  double ux = dx / len, uy = dy / len, hl = 0.25 * len, hw = 0.12 * len;
  PLFLT hx[3] = {x + dx, x + dx - hl * ux + hw * uy, x + dx - hl * ux - hw * uy};
  PLFLT hy[3] = {y + dy, y + dy - hl * uy - hw * ux, y + dy - hl * uy + hw * ux};
  plfill(3, hx, hy);
  plwidth(1.0);
}

void fig_char_scale(double s) { plschr(0, s); }
void fig_mtex(const char *side, double disp, double pos, double just, const char *s) {
  plcol0(FIG_BLACK);
  plmtex(side, disp, pos, just, s);
}
