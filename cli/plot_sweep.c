/*
 * plot_sweep.c: Fig. 7 from a sweep.csv: a heat map of a two-parameter
 * sweep (cells at their own size, colour bar, anchored points black with a
 * circle, failed points grey and crossed, the largest value marked), or a
 * line for one parameter.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------- Fig. 7 -- */

typedef struct {
  sqTable *t;
  int c_p[2], np, c_status, c_metric, c_end;
  char plab[2][128], mlab[128];
  double *ux, *uy;
  int nx, ny;
  double lo, hi;
  long nfail, nanch;
  char fail_status[64];
} Fig7;

/* What became of point r: 0 it ended normally (its value is on the colour
 * scale), 1 it anchored (end_reason "anchored": the scale holds, its own
 * category, docs/model.md#anchoring), 2 it failed. */
static int outcome(const Fig7 *f, int r) {
  if (strcmp(sq_table_text(f->t, r, f->c_status), "ok") != 0) return 2;
  return f->c_end >= 0 && strcmp(sq_table_text(f->t, r, f->c_end), "anchored") == 0;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int uniq(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_d);
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i]) && (m == 0 || v[i] != v[m - 1])) v[m++] = v[i];
  return m;
}

static int find(const double *v, int n, double x) {
  for (int i = 0; i < n; i++)
    if (v[i] == x) return i;
  return -1;
}

static double edge(const double *u, int n, int i) { /* lower edge of cell i (i = n: upper edge of the last) */
  if (n == 1) return u[0] + (i == 0 ? -0.5 : 0.5);
  if (i == 0) return u[0] - 0.5 * (u[1] - u[0]);
  if (i == n) return u[n - 1] + 0.5 * (u[n - 1] - u[n - 2]);
  return 0.5 * (u[i - 1] + u[i]);
}

static void draw_fig7(void *vp) {
  Fig7 *f = vp;
  fig_next(0);
  if (f->np == 1) {
    double x0 = f->ux[0], x1 = f->ux[f->nx - 1], y0 = f->lo, y1 = f->hi;
    fig_pad(&x0, &x1, 0.03);
    fig_pad(&y0, &y1, 0.08);
    fig_viewport(0.12, 0.95, 0.12, 0.9);
    fig_window(x0, x1, y0, y1);
    fig_box(f->plab[0], f->mlab, "Parameter sweep");
    double *x = malloc(sizeof(double) * (size_t)sq_table_rows(f->t)), *y = malloc(sizeof(double) * (size_t)sq_table_rows(f->t));
    if (!x || !y) {
      free(x);
      free(y);
      return;
    }
    int n = 0;
    for (int r = 0; r < sq_table_rows(f->t); r++) {
      x[n] = sq_table_value(f->t, r, f->c_p[0]);
      y[n] = outcome(f, r) == 0 ? sq_table_value(f->t, r, f->c_metric) : NAN;
      n++;
    }
    fig_line(x, y, n, FIG_BLUE, 1, 2.0);
    fig_points(x, y, n, FIG_BLUE, FIG_CIRCLE);
    for (int r = 0; r < n; r++)
      if (outcome(f, r) != 0) { /* anchored: a black dot; failed: a cross, at the foot */
        double yy = y0 + 0.05 * (y1 - y0);
        if (outcome(f, r) == 1)
          fig_points(x + r, &yy, 1, FIG_BLACK, FIG_DOT);
        else
          fig_points(x + r, &yy, 1, FIG_VERMILLION, FIG_CROSS);
      }
    free(x);
    free(y);
    return;
  }
  double x0 = edge(f->ux, f->nx, 0), x1 = edge(f->ux, f->nx, f->nx);
  double y0 = edge(f->uy, f->ny, 0), y1 = edge(f->uy, f->ny, f->ny);
  fig_viewport(0.1, 0.84, 0.17, 0.9);
  fig_window(x0, x1, y0, y1);
  double span = f->hi > f->lo ? f->hi - f->lo : 1.0;
  long best_r = -1;
  double best = -INFINITY;
  for (int r = 0; r < sq_table_rows(f->t); r++) {
    int ix = find(f->ux, f->nx, sq_table_value(f->t, r, f->c_p[0]));
    int iy = find(f->uy, f->ny, sq_table_value(f->t, r, f->c_p[1]));
    if (ix < 0 || iy < 0) continue;
    double v = sq_table_value(f->t, r, f->c_metric);
    int oc = outcome(f, r);
    double cx0 = edge(f->ux, f->nx, ix), cx1 = edge(f->ux, f->nx, ix + 1);
    double cy0 = edge(f->uy, f->ny, iy), cy1 = edge(f->uy, f->ny, iy + 1);
    if (oc == 1) { /* anchored: the scale holds, off the colour scale */
      fig_fill_rect(cx0, cx1, cy0, cy1, 0, FIG_BLACK);
      double cx = 0.5 * (cx0 + cx1), cy = 0.5 * (cy0 + cy1);
      fig_points(&cx, &cy, 1, FIG_WHITE, FIG_CIRCLE);
    } else if (oc == 0 && isfinite(v)) {
      fig_fill_rect(cx0, cx1, cy0, cy1, (v - f->lo) / span, -1);
      if (v > best) best = v, best_r = r;
    } else {
      fig_fill_rect(cx0, cx1, cy0, cy1, 0, FIG_LIGHTGREY);
      double cx = 0.5 * (cx0 + cx1), cy = 0.5 * (cy0 + cy1);
      fig_points(&cx, &cy, 1, FIG_BLACK, FIG_CROSS);
    }
  }
  fig_box(f->plab[0], f->plab[1], "Engagement over the sweep (Fig. 7)");
  if (best_r >= 0) {
    double bx = sq_table_value(f->t, (int)best_r, f->c_p[0]), by = sq_table_value(f->t, (int)best_r, f->c_p[1]);
    fig_points(&bx, &by, 1, FIG_WHITE, FIG_PLUS);
  }
  char note[256], anote[96] = "";
  if (f->nanch) snprintf(anote, sizeof anote, "black, o: %ld anchored points;  ", f->nanch);
  if (f->nfail)
    snprintf(note, sizeof note, "%sgrey, x: %ld failed points (%s);  +: the largest value", anote,
             f->nfail, f->fail_status);
  else
    snprintf(note, sizeof note, "%s+: the largest value", anote);
  fig_char_scale(0.85);
  fig_mtex("b", 5.6, 0.0, 0.0, note);
  fig_char_scale(1.0);
  fig_colorbar(f->lo, f->hi, f->mlab);
}

int plot_sweep(const char *dir, const char *metric, int quiet) {
  char path[4096], err[8192];
  snprintf(path, sizeof path, "%s/sweep.csv", dir);
  Fig7 f;
  memset(&f, 0, sizeof f);
  int rc = -1;
  if (cli_table_read(path, &f.t, err, sizeof err) != 0) goto fail;
  f.c_status = sq_table_column(f.t, "status");
  if (f.c_status < 1 || sq_table_column(f.t, "index") != 0) {
    snprintf(err, sizeof err, "%s: not a sweep.csv (no index, ..., status columns)", path);
    goto fail;
  }
  f.np = f.c_status - 1;
  f.c_end = sq_table_column(f.t, "end_reason");
  if (f.np > 2) {
    if (!quiet) fprintf(stderr, "plot: %s: a %d-parameter sweep has no map; plot two at a time\n", path, f.np);
    sq_table_free(f.t);
    return 0;
  }
  const char *m = metric ? metric : "max_horizontal_disp_mm";
  f.c_metric = sq_table_column(f.t, m);
  if (f.c_metric < 0) {
    snprintf(err, sizeof err, "%s: no column '%s' to map (--metric names one of the result columns)", path, m);
    goto fail;
  }
  label_of(m, f.mlab, sizeof f.mlab);
  for (int k = 0; k < f.np; k++) {
    f.c_p[k] = 1 + k;
    label_of(sq_table_name(f.t, 1 + k), f.plab[k], sizeof f.plab[k]);
  }
  size_t n = (size_t)(sq_table_rows(f.t) > 0 ? sq_table_rows(f.t) : 1);
  f.ux = malloc(sizeof(double) * n);
  f.uy = malloc(sizeof(double) * n);
  if (!f.ux || !f.uy) {
    snprintf(err, sizeof err, "out of memory");
    goto fail;
  }
  f.lo = INFINITY, f.hi = -INFINITY;
  for (int r = 0; r < sq_table_rows(f.t); r++) {
    f.ux[r] = sq_table_value(f.t, r, f.c_p[0]);
    f.uy[r] = f.np > 1 ? sq_table_value(f.t, r, f.c_p[1]) : 0;
    int oc = outcome(&f, r);
    if (oc == 0) {
      double v = sq_table_value(f.t, r, f.c_metric);
      fig_range(&v, 1, &f.lo, &f.hi);
    } else if (oc == 1) {
      f.nanch++;
    } else {
      f.nfail++;
      snprintf(f.fail_status, sizeof f.fail_status, "%s", sq_table_text(f.t, r, f.c_status));
    }
  }
  f.nx = uniq(f.ux, sq_table_rows(f.t));
  f.ny = uniq(f.uy, sq_table_rows(f.t));
  if (f.nx == 0 || f.ny == 0) {
    snprintf(err, sizeof err, "%s: no points", path);
    goto fail;
  }
  if (!isfinite(f.lo)) f.lo = 0, f.hi = 1;
  if (fig_write(dir, "fig7", 1000, 720, draw_fig7, &f, err, sizeof err) != 0) goto fail;
  if (!quiet) fprintf(stderr, "figure: %s/fig7.png, .svg, .pdf\n", dir);
  rc = 1;
  goto out;
fail:
  fprintf(stderr, "squama plot: %s\n", err);
out:
  free(f.ux);
  free(f.uy);
  sq_table_free(f.t);
  return rc;
}

