/*
 * plot_sobol.c: the bar figure of a sensitivity folder's sobol.csv: one
 * panel per output, for every parameter a bar of its first-order index S1
 * and one of its total index ST, each with its bootstrap interval.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXP 20
#define MAXO 4

typedef struct {
  int no, np;
  char out[MAXO][64], par[MAXP][96];
  double v[MAXO][MAXP][6]; /* S1, S1_lo, S1_hi, ST, ST_lo, ST_hi */
  int foot;                /* the parameters' labels below the last panel (px) */
} SobolFig;

#define PAGE_W 1000
#define PANEL 230
#define HEAD 120
#define GAP 60
#define LEFT 140
/* the parameters' labels run down from the last panel's axis, a long one
 * in two lines side by side: the foot holds the longest line (about 15.5
 * px a character at this page's text size, measured) */
#define FOOT_MIN 110
#define FOOT_CHAR_PX 15.5
#define LABEL_SPLIT 22

static size_t chars(const char *s, size_t n) { /* characters, not bytes */
  size_t k = 0;
  for (size_t i = 0; i < n && s[i]; i++) k += ((unsigned char)s[i] & 0xC0) != 0x80;
  return k;
}

/* A parameter's label, and where a long one is split into two lines (at
 * the blank nearest its middle; 0: one line). */
static size_t param_label(const char *par, char *pl, size_t sz) {
  label_of(par, pl, sz);
  size_t len = strlen(pl), best = 0;
  if (chars(pl, len) <= LABEL_SPLIT) return 0;
  for (size_t i = 1; i + 1 < len; i++)
    if (pl[i] == ' ' && (best == 0 || (i > len / 2 ? i - len / 2 : len / 2 - i) <
                                          (best > len / 2 ? best - len / 2 : len / 2 - best)))
      best = i;
  return best;
}

/* The foot for these parameters' labels. */
static int foot_px(const SobolFig *f) {
  size_t most = 0;
  for (int p = 0; p < f->np; p++) {
    char pl[160];
    size_t cut = param_label(f->par[p], pl, sizeof pl), len = strlen(pl);
    size_t n = cut ? fmax(chars(pl, cut), chars(pl + cut + 1, len - cut - 1)) : chars(pl, len);
    if (n > most) most = n;
  }
  int px = (int)(40 + FOOT_CHAR_PX * (double)most);
  return px > FOOT_MIN ? px : FOOT_MIN;
}

static void bar(double x0, double x1, double v, double lo, double hi, int color) {
  if (isfinite(v)) fig_fill_rect(x0, x1, 0, v, 0, color);
  if (isfinite(lo) && isfinite(hi)) {
    double xm = 0.5 * (x0 + x1), xs[2] = {xm, xm}, ys[2] = {lo, hi};
    fig_line(xs, ys, 2, FIG_BLACK, 1, 1.0);
    double cx[2] = {xm - 0.25 * (x1 - x0), xm + 0.25 * (x1 - x0)}, cy[2] = {lo, lo};
    fig_line(cx, cy, 2, FIG_BLACK, 1, 1.0);
    cy[0] = cy[1] = hi;
    fig_line(cx, cy, 2, FIG_BLACK, 1, 1.0);
  }
}

static void draw_sobol(void *vp) {
  const SobolFig *f = vp;
  double H = HEAD + f->no * PANEL + (f->no - 1) * GAP + f->foot;
  fig_next(0);
  double head = 0; /* the legend's height above the first panel */
  for (int o = 0; o < f->no; o++) {
    double top = HEAD + o * (PANEL + GAP);
    fig_viewport((double)LEFT / PAGE_W, 1.0 - 30.0 / PAGE_W, 1.0 - (top + PANEL) / H, 1.0 - top / H);
    /* every index and interval on the axis, whatever its sign: with few
     * samples the estimators go below 0 and above 1, and a bar cut at the
     * axis would show another value than sobol.csv's */
    double lo = -0.1, hi = 1.0;
    for (int p = 0; p < f->np; p++)
      for (int c = 0; c < 6; c++)
        if (isfinite(f->v[o][p][c])) {
          hi = fmax(hi, f->v[o][p][c]);
          lo = fmin(lo, f->v[o][p][c]);
        }
    double pad = 0.05 * (hi - lo);
    fig_window(0, f->np, lo < -0.1 ? lo - pad : lo, hi + pad);
    if (o == 0) {
      static const char *const text[2] = {"first order S1", "total ST"};
      static const int color[2] = {FIG_BLUE, FIG_ORANGE}, style[2] = {0, 0};
      static const char *const symbol[2] = {"\u25A0", "\u25A0"};
      head = fig_legend(2, text, color, style, symbol, FIG_ABOVE);
      fig_title("Sobol indices with bootstrap intervals", head + 2.0);
    }
    char lab[160];
    label_of(f->out[o], lab, sizeof lab);
    fig_box_y("index", "");
    fig_title(lab, head + 0.9);
    head = 0;
    int any = 0;
    for (int p = 0; p < f->np; p++) any |= isfinite(f->v[o][p][0]) || isfinite(f->v[o][p][3]);
    if (!any) fig_text(0.5 * f->np, 0.5, "no indices: the output does not vary over the box", FIG_BLACK, 0.5);
    double zx[2] = {0, (double)f->np}, zy[2] = {0, 0};
    fig_line(zx, zy, 2, FIG_GREY, 2, 1.0);
    for (int p = 0; p < f->np; p++) {
      bar(p + 0.12, p + 0.48, f->v[o][p][0], f->v[o][p][1], f->v[o][p][2], FIG_BLUE);
      bar(p + 0.52, p + 0.88, f->v[o][p][3], f->v[o][p][4], f->v[o][p][5], FIG_ORANGE);
      if (o == f->no - 1) {
        char pl[160];
        size_t cut = param_label(f->par[p], pl, sizeof pl);
        double at = (p + 0.5) / f->np, dx = 0.35 / (f->np * 2.0); /* down the page: no overlap */
        if (cut) {
          pl[cut] = '\0';
          fig_mtex("bv", 0.8, at - dx, 1.0, pl);
          fig_mtex("bv", 0.8, at + dx, 1.0, pl + cut + 1);
        } else {
          fig_mtex("bv", 0.8, at, 1.0, pl);
        }
      }
    }
  }
}

int plot_sobol(const char *dir, int quiet) {
  char path[4096], err[8192];
  snprintf(path, sizeof path, "%s/sobol.csv", dir);
  sqTable *t = NULL;
  if (cli_table_read(path, &t, err, sizeof err) != 0) {
    cli_figure_error(err);
    return -1;
  }
  static const char *const names[8] = {"output", "parameter", "S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi"};
  int col[8];
  SobolFig f;
  memset(&f, 0, sizeof f);
  int rc = -1;
  if (sq_table_require(t, names, col, 8, err, sizeof err) != SQ_OK ||
      sq_table_check_numbers(t, col + 2, 6, err, sizeof err) != SQ_OK) {
    cli_figure_error(err);
    goto out;
  }
  for (int r = 0; r < sq_table_rows(t); r++) {
    const char *on = sq_table_text(t, r, col[0]), *pn = sq_table_text(t, r, col[1]);
    int o = 0, p = 0;
    while (o < f.no && strcmp(f.out[o], on)) o++;
    while (p < f.np && strcmp(f.par[p], pn)) p++;
    if ((o == f.no && f.no == MAXO) || (p == f.np && f.np == MAXP)) {
      cli_err("%s: figures: %s:%d: more than %d outputs or %d parameters\n",
              cli_prefix(), path, sq_table_line(t, r), MAXO, MAXP);
      goto out;
    }
    if (o == f.no) snprintf(f.out[f.no++], sizeof f.out[0], "%s", on);
    if (p == f.np) snprintf(f.par[f.np++], sizeof f.par[0], "%s", pn);
    for (int c = 0; c < 6; c++) f.v[o][p][c] = sq_table_value(t, r, col[2 + c]);
  }
  if (f.no == 0) {
    if (!quiet) cli_err("%s: figures: %s: no rows\n", cli_prefix(), path);
    rc = 0;
    goto out;
  }
  f.foot = foot_px(&f);
  int h = HEAD + f.no * PANEL + (f.no - 1) * GAP + f.foot;
  if (fig_write(dir, "sobol", PAGE_W, h, draw_sobol, &f, err, sizeof err) != 0) {
    cli_figure_error(err);
    goto out;
  }
  if (!quiet) cli_err("figure: %s/sobol.png, .svg, .pdf\n", dir);
  rc = 1;
out:
  sq_table_free(t);
  return rc;
}
