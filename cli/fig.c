/*
 * fig.c: the figure layer over PLplot (cairo driver).  A figure is a draw
 * function; fig_write renders it three times, to PNG (pngcairo), SVG
 * (svgcairo) and PDF (pdfcairo), each into a temporary file renamed when
 * complete, with one palette (Okabe-Ito, safe for colour-blind readers),
 * white background and black axes.  Axes get as many tick labels as fit
 * their length (fig_box), legends go outside the data (fig_legend).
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
  cli_err("%s: PLplot: %s\n", cli_prefix(), msg);
  return 0;
}

const int fig_series_color[FIG_NSERIES] = {FIG_BLUE,   FIG_VERMILLION, FIG_GREEN, FIG_PURPLE,
                                           FIG_ORANGE, FIG_SKY,        FIG_BLACK, FIG_GREY};
const int fig_series_style[FIG_NSERIES] = {1, 3, 2, 4, 5, 6, 7, 8};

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

void fig_cmap1_diverging(void) {
  /* ColorBrewer's RdBu, reversed: blue below the middle, white at it, red
   * above (readable in the common colour-vision deficiencies) */
  static const PLFLT pos[5] = {0, 0.25, 0.5, 0.75, 1};
  static const PLFLT cr[5] = {5 / 255., 146 / 255., 247 / 255., 244 / 255., 202 / 255.};
  static const PLFLT cg[5] = {113 / 255., 197 / 255., 247 / 255., 165 / 255., 0 / 255.};
  static const PLFLT cb[5] = {176 / 255., 222 / 255., 247 / 255., 130 / 255., 32 / 255.};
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

/* cairo 1.16 stamps a PDF with the time it was made (/CreationDate in the
 * document information at its end: D:YYYYMMDDHHMMSS then Z, or an offset
 * +HH'MM in a time zone other than UTC), and honours no SOURCE_DATE_EPOCH:
 * the stamp is set to the epoch, in place and at the same length, so that
 * the cross-reference offsets hold and the same inputs give the same bytes.
 * 0, or -1 if the file cannot be rewritten. */
static int pdf_fixed_date(const char *path) {
  FILE *f = fopen(path, "r+b");
  if (!f) return -1;
  static const char key[] = "/CreationDate (D:";
  static const char *const fixed[3] = {"19700101000000Z", "19700101000000+00'00",
                                       "19700101000000+00'00'"};
  char buf[65536];
  long start = 0;
  if (fseek(f, 0, SEEK_END) == 0) {
    long size = ftell(f);
    start = size > (long)sizeof buf ? size - (long)sizeof buf : 0;
  }
  size_t n = fseek(f, start, SEEK_SET) == 0 ? fread(buf, 1, sizeof buf, f) : 0, klen = sizeof key - 1;
  int rc = ferror(f) ? -1 : 0;
  for (size_t i = 0; rc == 0 && i + klen < n; i++) {
    if (memcmp(buf + i, key, klen) != 0) continue;
    size_t v = i + klen, e = v;
    while (e < n && e - v < 32 && buf[e] != ')') e++;
    for (int k = 0; k < 3; k++)
      if (e < n && buf[e] == ')' && e - v == strlen(fixed[k]))
        rc = fseek(f, start + (long)v, SEEK_SET) == 0 &&
                     fwrite(fixed[k], 1, e - v, f) == e - v
                 ? 0
                 : -1;
    break;
  }
  return fclose(f) == 0 ? rc : -1;
}

/* Whether a figure's file could not be written (its temporary file made,
 * flushed or renamed), as against a figure PLplot could not draw: a
 * command's output then fails as for any file not written (exit 1). */
static long io_failures;
long fig_io_failures(void) { return io_failures; }

/* The name messages give a figure drawn into a temporary folder: the
 * folder it will be (set by figures_for around its drawing). */
static const char *alias_dir, *alias_shown;
void fig_shown_as(const char *dir, const char *shown) {
  alias_dir = dir;
  alias_shown = shown;
}
/* "cannot write PATH: reason" into err, PATH as the user will know it */
static void cannot_write(char *err, size_t err_sz, const char *path, int e) {
  size_t k = alias_dir ? strlen(alias_dir) : 0;
  if (k && !strncmp(path, alias_dir, k) && (path[k] == '/' || !path[k]))
    snprintf(err, err_sz, "cannot write %s%s: %s", alias_shown, path + k, strerror(e));
  else
    snprintf(err, err_sz, "cannot write %s: %s", path, strerror(e));
}

static int write_formats(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx,
                         int nformats, char *err, size_t err_sz) {
  static const char *const dev[3] = {"pngcairo", "svgcairo", "pdfcairo"},
                          *const ext[3] = {"png", "svg", "pdf"};
  char path[3][4096], tmp[3][4200];
  /* a figure (three formats) is flushed to disk before it takes its name,
   * as every output file is, and its three files are all drawn before any
   * is renamed, so that a failure leaves the earlier figure whole; an
   * animation's frames (one format, removed once encoded) are not flushed */
  int durable = nformats == 3, k;
  for (k = 0; k < nformats; k++) {
    snprintf(path[k], sizeof path[k], "%s/%s.%s", dir, name, ext[k]);
    snprintf(tmp[k], sizeof tmp[k], "%s/.%s.%s.tmp.%ld", dir, name, ext[k], (long)getpid());
    int drawn = render(dev[k], tmp[k], w, h, draw, ctx) == 0 && (k != 2 || pdf_fixed_date(tmp[k]) == 0);
    if (!drawn || (durable && out_fsync_path(tmp[k]) != 0)) {
      int e = errno;
      struct stat sb;
      if (drawn || stat(tmp[k], &sb) != 0) io_failures++; /* not flushed, or no file made */
      cannot_write(err, err_sz, path[k], e);
      for (int i = 0; i <= k; i++) remove(tmp[i]);
      return -1;
    }
  }
  for (k = 0; k < nformats; k++)
    if ((durable ? out_rename(tmp[k], path[k]) : rename(tmp[k], path[k])) != 0) {
      io_failures++;
      cannot_write(err, err_sz, path[k], errno);
      for (int i = k; i < nformats; i++) remove(tmp[i]);
      return -1;
    }
  return 0;
}

void cli_figure_error(const char *err) {
  cli_err("%s: figures: %s\n", cli_prefix(), err);
}

int fig_write(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx, char *err,
              size_t err_sz) {
  return write_formats(dir, name, w, h, draw, ctx, 3, err, err_sz);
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

/* The width of a text line (mm) at character height ht_mm, estimated:
 * characters (UTF-8 code points, PLplot's #d/#u escapes not counted)
 * times an average advance of 0.62 heights. */
static double text_mm(const char *s, double ht_mm) {
  int n = 0;
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (p[0] == '#' && p[1]) {
      p++;
      continue;
    }
    n += (*p & 0xC0) != 0x80;
  }
  return 0.62 * ht_mm * n;
}

/* A legend in rows across a viewport vw mm wide, text ht mm high: as many
 * columns as fit (the text, PLplot's glyphs being wider than the estimate,
 * the line sample and the gaps around them, measured on PLplot's cairo
 * output); its rows. */
static int legend_grid(int n, const char *const *text, double ht, double vw, int *ncol) {
  double wmax = 0;
  for (int i = 0; i < n; i++) wmax = fmax(wmax, text_mm(text[i], ht));
  double col_mm = 1.2 * wmax + 0.04 * vw + 5.5 * ht;
  *ncol = n > 0 ? n : 1;
  while (*ncol > 1 && *ncol * col_mm > vw) (*ncol)--;
  return (n + *ncol - 1) / *ncol;
}

int fig_legend_rows(int n, const char *const *text, double page_w_px, double *row_px) {
  PLFLT vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1, def, ht;
  plgchr(&def, &ht);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  int ncol;
  int rows = legend_grid(n, text, ht, (vx1 - vx0) * (sx1 - sx0), &ncol);
  *row_px = sx1 > sx0 ? 2.0 * ht * page_w_px / (sx1 - sx0) : 0.0; /* pllegend's text spacing 2 */
  return rows;
}

double fig_legend(int n, const char *const *text, const int *color, const int *style,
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
  /* outside the viewport, so it never covers data: one row above it, or a
   * column to its right, or one row centred in a viewport of its own */
  PLINT pos, lopt = 0, nrow = n, ncol = 1;
  PLFLT x = 0.0, y = 0.0;
  if (position == FIG_RIGHT) {
    pos = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP;
    x = 0.02;
  }
  /* the text at the size the axes' labels have now (fig_char_scale) */
  PLFLT vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1, def, ht;
  plgchr(&def, &ht);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  PLFLT scale = def > 0 ? ht / def : 1.0;
  if (position != FIG_RIGHT) {
    /* in rows: as many columns as fit the viewport's width */
    pos = position == FIG_ABOVE ? PL_POSITION_OUTSIDE | PL_POSITION_TOP
                                : PL_POSITION_INSIDE | PL_POSITION_TOP;
    lopt = PL_LEGEND_ROW_MAJOR;
    int nc;
    nrow = legend_grid(n, text, ht, (vx1 - vx0) * (sx1 - sx0), &nc);
    ncol = nc;
    y = 0.01;
  }
  pllegend(&w, &h, lopt, pos, x, y, 0.04, FIG_WHITE, FIG_BLACK, 1, nrow, ncol, n, opt, 0.6,
           scale, 2.0, 0.0, tc, (PLCHAR_MATRIX)text, NULL, NULL, NULL, NULL, lc, ls, lw, sc, ss,
           sn, (PLCHAR_MATRIX)sym);
  /* its height in character heights, for a title above it */
  return ht > 0 ? h * (vy1 - vy0) * (sy1 - sy0) / ht : 0.0;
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
/* A tick spacing of 1, 2 or 5 times a power of ten, with at most
 * about max_ticks intervals over range. */
static double nice_step(double range, int max_ticks) {
  double raw = range / max_ticks, p = pow(10.0, floor(log10(raw))), m = raw / p;
  return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * p;
}

/* The widest tick label over [lo, hi] at spacing step, in characters, as
 * PLplot prints them (as many decimals as the step has). */
static int label_chars(double lo, double hi, double step) {
  int dec = step < 1.0 ? (int)ceil(-log10(step) - 1e-9) : 0, w = 1;
  char buf[64];
  for (double v = ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    int n = snprintf(buf, sizeof buf, "%.*f", dec, fabs(v) < 1e-12 * step ? 0.0 : v);
    if (n > w) w = n;
  }
  return w;
}

/* The spacing of readable ticks along an axis of len_mm for [lo, hi]:
 * labels side by side (along x) or stacked (along y) must not touch. */
static double tick_step(double lo, double hi, double len_mm, double ch_mm, int along_x) {
  double range = fabs(hi - lo);
  if (!(range > 0) || !isfinite(range) || !(ch_mm > 0)) return 0.0; /* PLplot chooses */
  if (lo > hi) {
    double t = lo;
    lo = hi, hi = t;
  }
  for (int k = 8; k >= 2; k--) {
    double step = nice_step(range, k);
    double nt = floor(hi / step + 1e-9) - ceil(lo / step - 1e-9) + 1;
    double need = along_x ? nt * (label_chars(lo, hi, step) + 2.0) * 0.62 * ch_mm /* text_mm */
                          : nt * 2.2 * ch_mm;
    if (need <= len_mm) return step;
  }
  return nice_step(range, 1);
}

void fig_box(const char *xlab, const char *ylab, const char *title) {
  PLFLT wx0, wx1, wy0, wy1, vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1, def, ht;
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  plgchr(&def, &ht);
  double xt = tick_step(wx0, wx1, (vx1 - vx0) * (sx1 - sx0), ht, 1);
  double yt = tick_step(wy0, wy1, (vy1 - vy0) * (sy1 - sy0), ht, 0);
  plcol0(FIG_BLACK);
  plbox("bcnstf", xt, 0, "bcnstfv", yt, 0);
  pllab(xlab, ylab, title);
}

/* Axes whose x side has no numbers (categories: fig_mtex names them). */
void fig_box_y(const char *ylab, const char *title) {
  PLFLT wx0, wx1, wy0, wy1, vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1, def, ht;
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  plgchr(&def, &ht);
  double yt = tick_step(wy0, wy1, (vy1 - vy0) * (sy1 - sy0), ht, 0);
  plcol0(FIG_BLACK);
  plbox("bc", 0, 0, "bcnstfv", yt, 0);
  pllab("", ylab, title);
}

void fig_title(const char *title, double disp) {
  plcol0(FIG_BLACK);
  plmtex("t", disp, 0.5, 0.5, title);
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

double fig_char_px(double px, double page_w_px) {
  /* PLplot's cairo drivers size the default text by the page (19 px on a
   * 1570 x 330 page, 24 on 2080 x 330, less on a small one): held to px at
   * most, a wider or taller page keeps its labels inside its margins, and a
   * small page keeps its smaller text (its notes fit it) */
  PLFLT def, ht, sx0, sx1, sy0, sy1;
  plgchr(&def, &ht);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  double now = sx1 > sx0 ? def * page_w_px / (sx1 - sx0) : 0.0, s = now > px ? px / now : 1.0;
  plschr(0, s);
  return s;
}
void fig_mtex(const char *side, double disp, double pos, double just, const char *s) {
  plcol0(FIG_BLACK);
  plmtex(side, disp, pos, just, s);
}
