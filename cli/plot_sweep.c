/*
 * plot_sweep.c: Fig. 7 from a sweep.csv: a heat map of a two-parameter
 * sweep (cells at their own size, those of a refined sweep too; colour bar,
 * anchored points vermillion (a colour viridis lacks: black read as its
 * lowest value) with a circle, failed points grey and crossed, the
 * largest value marked, the crests of crest.csv as a white line), or a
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
  long nfail, nanch, nrefined, nempty; /* nempty: ended normally, no value (e.g. no contact) */
  char fail_status[64];
  int fig7;                  /* the metric is Fig. 7's max_horizontal_disp_mm */
  int c_level, refined[2];   /* refined[k]: param k+1 has points off the grid */
  double *crest_x, *crest_y; /* crest.csv's crests, if the folder has one */
  int ncrest;
  const char *label;         /* the folder's name, in the title */
  double paper_x, paper_y;   /* the paper's best point on Fig. 7's axes, or NAN */
  char paper_note[128];      /* and what it is */
  double extra_px;           /* the page's height beyond FIG7_H for the notes' lines */
} Fig7;

/* Fig. 7's page (px) and the map's viewport on it (fractions) */
#define FIG7_W 1000
#define FIG7_H 720
#define FIG7_VX0 0.1
#define FIG7_VX1 0.84
#define FIG7_VY0 0.17
#define FIG7_VY1 0.9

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

/* --- the cells of a refined map ----------------------------------------
 * A refined sweep's points sit on the corners of cells: the grid's, and
 * the halves of those that were split (docs/run-files.md#sweeps).  A cell
 * was split if the point at its centre exists; each leaf cell is drawn as
 * its corners' quarters, each in its corner's colour, so every point owns
 * the area nearer to it than to the other corners of its cells (on a plain
 * grid: a rectangle from midpoint to midpoint, as the cells of Fig. 7). */

typedef struct {
  double x, y;
  int r;
} Pt;

typedef struct {
  double x0, x1, y0, y1;
} Rect;

static int cmp_pt(const void *a, const void *b) {
  const Pt *p = a, *q = b;
  if (p->x != q->x) return (p->x > q->x) - (p->x < q->x);
  return (p->y > q->y) - (p->y < q->y);
}

typedef struct {
  Fig7 *f;
  Pt *pts;
  int n;
  double tx, ty;       /* how near a point must be to count as at a place */
  int ref[2];          /* parameter k is refined */
  Rect *q;             /* the quarters, per point: q[k] of point qi[k] */
  int *qi, nq, capq;
} Cells;

static int pt_at(const Cells *c, double x, double y) {
  int lo = 0, hi = c->n;
  while (lo < hi) { /* the first with x >= x - tx */
    int m = (lo + hi) / 2;
    if (c->pts[m].x < x - c->tx) lo = m + 1;
    else hi = m;
  }
  for (int i = lo; i < c->n && c->pts[i].x <= x + c->tx; i++)
    if (fabs(c->pts[i].y - y) <= c->ty) return c->pts[i].r;
  return -1;
}

static void add_quarter(Cells *c, int r, double x0, double x1, double y0, double y1) {
  if (r < 0) return;
  if (c->nq == c->capq) {
    int cap = c->capq ? 2 * c->capq : 1024;
    Rect *q = realloc(c->q, sizeof *q * (size_t)cap);
    int *qi = q ? realloc(c->qi, sizeof *qi * (size_t)cap) : NULL;
    if (q) c->q = q;
    if (!q || !qi) return;
    c->qi = qi;
    c->capq = cap;
  }
  c->q[c->nq] = (Rect){fmin(x0, x1), fmax(x0, x1), fmin(y0, y1), fmax(y0, y1)};
  c->qi[c->nq++] = r;
}

/* A cell: along a refined parameter from a to b, along another at a (b
 * unused); ex, ey: its extent along an unrefined one (the grid cell), and
 * where the outer quarters reach at the map's edges. */
static void cell(Cells *c, double xa, double xb, double ya, double yb, const double *ex,
                 const double *ey, int depth) {
  double xm = c->ref[0] ? 0.5 * (xa + xb) : xa, ym = c->ref[1] ? 0.5 * (ya + yb) : ya;
  if (depth < 30 && pt_at(c, xm, ym) >= 0) {
    int nx = c->ref[0] ? 2 : 1, ny = c->ref[1] ? 2 : 1;
    for (int i = 0; i < nx; i++)
      for (int j = 0; j < ny; j++) {
        double e[2][2] = {{ex[0], ex[1]}, {ey[0], ey[1]}};
        /* a half keeps the map's edge only on its own side */
        if (c->ref[0]) e[0][1 - i] = NAN;
        if (c->ref[1]) e[1][1 - j] = NAN;
        cell(c, i ? xm : xa, i ? xb : xm, j ? ym : ya, j ? yb : ym, e[0], e[1], depth + 1);
      }
    return;
  }
  int nx = c->ref[0] ? 2 : 1, ny = c->ref[1] ? 2 : 1;
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      double px = i ? xb : xa, py = j ? yb : ya, x0, x1, y0, y1;
      if (c->ref[0]) {
        x0 = xm;
        x1 = isfinite(ex[i]) ? ex[i] : px; /* the map's edge, or the corner */
      } else {
        x0 = ex[0], x1 = ex[1];
      }
      if (c->ref[1]) {
        y0 = ym;
        y1 = isfinite(ey[j]) ? ey[j] : py;
      } else {
        y0 = ey[0], y1 = ey[1];
      }
      add_quarter(c, pt_at(c, px, py), x0, x1, y0, y1);
    }
}

typedef struct {
  int r, k; /* point, quarter */
} QOrder;

static int cmp_qorder(const void *a, const void *b) {
  const QOrder *p = a, *q = b;
  if (p->r != q->r) return (p->r > q->r) - (p->r < q->r);
  return (p->k > q->k) - (p->k < q->k);
}

/* The smallest positive gap between sorted values, or 1. */
static double min_gap(double *v, int n) {
  double g = INFINITY;
  for (int i = 1; i < n; i++)
    if (v[i] > v[i - 1] && v[i] - v[i - 1] < g) g = v[i] - v[i - 1];
  return isfinite(g) ? g : 1.0;
}

/* The colour of point r's area. */
static void fill_point(Fig7 *f, int r, const Rect *q, double span, long *best_r, double *best) {
  double v = sq_table_value(f->t, r, f->c_metric);
  int oc = outcome(f, r);
  if (oc == 1) { /* anchored: the scale holds, off the colour scale */
    fig_fill_rect(q->x0, q->x1, q->y0, q->y1, 0, FIG_VERMILLION);
  } else if (oc == 0 && isfinite(v)) {
    fig_fill_rect(q->x0, q->x1, q->y0, q->y1, (v - f->lo) / span, -1);
    if (v > *best) *best = v, *best_r = r;
  } else {
    fig_fill_rect(q->x0, q->x1, q->y0, q->y1, 0, FIG_LIGHTGREY);
  }
}

/* The notes under the map, a line each (the points' marks, failures, the
 * lines and the star, the refinement); their count. */
#define FIG7_NOTES 4
#define FIG7_NOTE_STEP 1.35 /* line spacing, character heights: 19 px at 0.85 */
#define FIG7_NOTE_PX 19.0
static int fig7_notes(const Fig7 *f, char lines[FIG7_NOTES][384]) {
  int n = 0;
  char anote[96] = "";
  if (f->nanch)
    snprintf(anote, sizeof anote, "vermillion, o: %ld anchored point%s;  ", f->nanch,
             f->nanch == 1 ? "" : "s");
  snprintf(lines[n++], sizeof lines[0], "%s+: the largest value", anote);
  if (f->nfail && f->nempty)
    snprintf(lines[n++], sizeof lines[0], "grey, x: %ld failed point%s (%s), %ld with no value",
             f->nfail, f->nfail == 1 ? "" : "s", f->fail_status, f->nempty);
  else if (f->nfail)
    snprintf(lines[n++], sizeof lines[0], "grey, x: %ld failed point%s (%s)", f->nfail,
             f->nfail == 1 ? "" : "s", f->fail_status);
  else if (f->nempty)
    snprintf(lines[n++], sizeof lines[0], "grey, x: %ld point%s with no value (it does not apply)",
             f->nempty, f->nempty == 1 ? "" : "s");
  const char *crest = f->ncrest ? "white line: the crest of each row" : "";
  const char *star = isfinite(f->paper_x) ? f->paper_note : "";
  if (crest[0] || star[0])
    snprintf(lines[n++], sizeof lines[0], "%s%s%s", crest, crest[0] && star[0] ? ";  " : "", star);
  if (f->nrefined)
    snprintf(lines[n++], sizeof lines[0],
             "refined: %ld of the %d points were added where the map changes; cells at their own size",
             f->nrefined, sq_table_rows(f->t));
  return n;
}

static void draw_fig7(void *vp) {
  Fig7 *f = vp;
  fig_next(0);
  int nrows = sq_table_rows(f->t);
  if (f->np == 1) {
    double x0 = f->ux[0], x1 = f->ux[f->nx - 1], y0 = f->lo, y1 = f->hi;
    fig_pad(&x0, &x1, 0.03);
    fig_pad(&y0, &y1, 0.08);
    fig_viewport(0.12, 0.95, 0.12, 0.9);
    fig_window(x0, x1, y0, y1);
    char t1[256];
    snprintf(t1, sizeof t1, "%s: %s over the sweep", f->label, f->mlab);
    fig_box(f->plab[0], f->mlab, t1);
    Pt *p = malloc(sizeof *p * (size_t)(nrows + 1));
    double *x = malloc(sizeof(double) * (size_t)(nrows + 1)), *y = malloc(sizeof(double) * (size_t)(nrows + 1));
    if (!x || !y || !p) {
      free(x), free(y), free(p);
      return;
    }
    for (int r = 0; r < nrows; r++) p[r] = (Pt){sq_table_value(f->t, r, f->c_p[0]), 0, r};
    qsort(p, (size_t)nrows, sizeof *p, cmp_pt); /* refined points follow the grid's */
    for (int k = 0; k < nrows; k++) {
      int r = p[k].r;
      x[k] = p[k].x;
      y[k] = outcome(f, r) == 0 ? sq_table_value(f->t, r, f->c_metric) : NAN;
    }
    fig_line(x, y, nrows, FIG_BLUE, 1, 2.0);
    fig_points(x, y, nrows, FIG_BLUE, FIG_CIRCLE);
    for (int k = 0; k < nrows; k++)
      if (outcome(f, p[k].r) != 0) { /* at the foot: anchored a vermillion circle, as on the
                                         map; failed a grey cross */
        double yy = y0 + 0.05 * (y1 - y0);
        if (outcome(f, p[k].r) == 1)
          fig_points(x + k, &yy, 1, FIG_VERMILLION, FIG_CIRCLE);
        else
          fig_points(x + k, &yy, 1, FIG_GREY, FIG_CROSS);
      }
    free(x), free(y), free(p);
    return;
  }
  double x0 = edge(f->ux, f->nx, 0), x1 = edge(f->ux, f->nx, f->nx);
  double y0 = edge(f->uy, f->ny, 0), y1 = edge(f->uy, f->ny, f->ny);
  /* the map the same size in px however many notes are under it */
  double ph = FIG7_H + f->extra_px, vy0 = (FIG7_VY0 * FIG7_H + f->extra_px) / ph;
  double vy1 = 1.0 - (1.0 - FIG7_VY1) * FIG7_H / ph;
  fig_viewport(FIG7_VX0, FIG7_VX1, vy0, vy1);
  fig_window(x0, x1, y0, y1);
  /* the marks of anchored and failed points: no larger than the grid's
   * cells (41 x 41 of them overlapped into one band), smaller on a refined
   * map, whose cells can be narrow */
  double cw = INFINITY, ch = INFINITY; /* the narrowest cell (a grid of values need not be even) */
  for (int i = 0; i < f->nx; i++) cw = fmin(cw, edge(f->ux, f->nx, i + 1) - edge(f->ux, f->nx, i));
  for (int j = 0; j < f->ny; j++) ch = fmin(ch, edge(f->uy, f->ny, j + 1) - edge(f->uy, f->ny, j));
  double cell_px = fmin(cw / (x1 - x0) * (FIG7_VX1 - FIG7_VX0) * FIG7_W,
                        ch / (y1 - y0) * (vy1 - vy0) * ph);
  double mark = fig_char_px(0.8 * cell_px, FIG7_W);
  if (f->nrefined) mark = fmin(mark, 0.55);
  fig_char_scale(1.0);
  double span = f->hi > f->lo ? f->hi - f->lo : 1.0;
  long best_r = -1;
  double best = -INFINITY;
  Cells c;
  memset(&c, 0, sizeof c);
  c.f = f;
  c.ref[0] = f->refined[0], c.ref[1] = f->refined[1];
  c.pts = malloc(sizeof *c.pts * (size_t)(nrows + 1));
  double *all = malloc(sizeof(double) * (size_t)(nrows + 1));
  if (!c.pts || !all) {
    free(c.pts), free(all);
    return;
  }
  for (int r = 0; r < nrows; r++) {
    double x = sq_table_value(f->t, r, f->c_p[0]), y = sq_table_value(f->t, r, f->c_p[1]);
    if (isfinite(x) && isfinite(y)) c.pts[c.n++] = (Pt){x, y, r};
  }
  for (int k = 0; k < 2; k++) {
    for (int i = 0; i < c.n; i++) all[i] = k ? c.pts[i].y : c.pts[i].x;
    qsort(all, (size_t)c.n, sizeof *all, cmp_d);
    (k ? &c.ty : &c.tx)[0] = 0.25 * min_gap(all, c.n); /* nearer than any two points */
  }
  free(all);
  qsort(c.pts, (size_t)c.n, sizeof *c.pts, cmp_pt);
  /* the grid's cells, each split where refined */
  int cx = c.ref[0] ? f->nx - 1 : f->nx, cy = c.ref[1] ? f->ny - 1 : f->ny;
  for (int i = 0; i < cx; i++)
    for (int j = 0; j < cy; j++) {
      double xa = f->ux[i], xb = c.ref[0] ? f->ux[i + 1] : xa;
      double ya = f->uy[j], yb = c.ref[1] ? f->uy[j + 1] : ya;
      double ex[2], ey[2];
      if (c.ref[0]) {
        ex[0] = i == 0 ? x0 : NAN;
        ex[1] = i == cx - 1 ? x1 : NAN;
      } else {
        ex[0] = edge(f->ux, f->nx, i), ex[1] = edge(f->ux, f->nx, i + 1);
      }
      if (c.ref[1]) {
        ey[0] = j == 0 ? y0 : NAN;
        ey[1] = j == cy - 1 ? y1 : NAN;
      } else {
        ey[0] = edge(f->uy, f->ny, j), ey[1] = edge(f->uy, f->ny, j + 1);
      }
      cell(&c, xa, xb, ya, yb, ex, ey, 0);
    }
  /* each point's quarters: one rectangle where they make one */
  QOrder *order = malloc(sizeof *order * (size_t)(c.nq + 1));
  for (int k = 0; order && k < c.nq; k++) order[k] = (QOrder){c.qi[k], k};
  if (order) qsort(order, (size_t)c.nq, sizeof *order, cmp_qorder);
  for (int a = 0, b; order && a < c.nq; a = b) {
    int r = order[a].r;
    Rect box = c.q[order[a].k];
    double area = 0;
    for (b = a; b < c.nq && order[b].r == r; b++) {
      const Rect *q = &c.q[order[b].k];
      area += (q->x1 - q->x0) * (q->y1 - q->y0);
      box.x0 = fmin(box.x0, q->x0), box.x1 = fmax(box.x1, q->x1);
      box.y0 = fmin(box.y0, q->y0), box.y1 = fmax(box.y1, q->y1);
    }
    double whole = (box.x1 - box.x0) * (box.y1 - box.y0);
    if (fabs(whole - area) <= 1e-9 * whole)
      fill_point(f, r, &box, span, &best_r, &best);
    else
      for (int k = a; k < b; k++) fill_point(f, r, &c.q[order[k].k], span, &best_r, &best);
    int oc = outcome(f, r);
    if (oc != 0 || !isfinite(sq_table_value(f->t, r, f->c_metric))) { /* its mark, at the point */
      double px = sq_table_value(f->t, r, f->c_p[0]), py = sq_table_value(f->t, r, f->c_p[1]);
      if (!c.ref[0]) px = 0.5 * (box.x0 + box.x1);
      if (!c.ref[1]) py = 0.5 * (box.y0 + box.y1);
      fig_char_scale(mark);
      fig_points(&px, &py, 1, oc == 1 ? FIG_WHITE : FIG_BLACK, oc == 1 ? FIG_CIRCLE : FIG_CROSS);
      fig_char_scale(1.0);
    }
  }
  free(order);
  free(c.q);
  free(c.qi);
  free(c.pts);
  char title[320];
  if (f->fig7)
    snprintf(title, sizeof title, "%s: engagement over the sweep (Fig. 7)", f->label);
  else
    snprintf(title, sizeof title, "%s: %s over the sweep", f->label, f->mlab);
  fig_box(f->plab[0], f->plab[1], title);
  if (f->ncrest > 0) { /* crest.csv: the largest engagement along param1, per row */
    fig_line(f->crest_x, f->crest_y, f->ncrest, FIG_WHITE, 1, 1.5);
    fig_points(f->crest_x, f->crest_y, f->ncrest, FIG_WHITE, FIG_DOT);
  }
  if (isfinite(f->paper_x)) { /* a white star edged in black, seen on every colour */
    fig_char_scale(1.5);
    fig_points(&f->paper_x, &f->paper_y, 1, FIG_BLACK, FIG_STAR);
    fig_char_scale(0.95);
    fig_points(&f->paper_x, &f->paper_y, 1, FIG_WHITE, FIG_STAR);
    fig_char_scale(1.0);
  }
  if (best_r >= 0) { /* black: the largest value is the top of the scale, yellow;
                       over the star where they coincide */
    double bx = sq_table_value(f->t, (int)best_r, f->c_p[0]), by = sq_table_value(f->t, (int)best_r, f->c_p[1]);
    fig_points(&bx, &by, 1, FIG_BLACK, FIG_PLUS);
  }
  char lines[FIG7_NOTES][384];
  int nl = fig7_notes(f, lines);
  fig_char_scale(0.85);
  for (int i = 0; i < nl; i++) fig_mtex("b", 5.6 + FIG7_NOTE_STEP * i, 0.0, 0.0, lines[i]);
  fig_char_scale(1.0);
  fig_colorbar(f->lo, f->hi, f->mlab);
}

/* The map's value without --metric: max_horizontal_disp_mm (Fig. 7) if
 * the kind has it, else the first result column after `level` that holds a
 * number (the belly's mu_eff, the load cell's final_opening_deg). */
static const char *default_metric(const sqTable *t) {
  const char *fig7 = "max_horizontal_disp_mm";
  int c0 = sq_table_column(t, "level");
  if (sq_table_column(t, fig7) >= 0 || c0 < 0) return fig7;
  for (int c = c0 + 1; c < sq_table_columns(t); c++)
    for (int r = 0; r < sq_table_rows(t); r++)
      if (isfinite(sq_table_value(t, r, c))) return sq_table_name(t, c);
  return fig7;
}

int plot_sweep(const char *dir, const char *label, const char *metric, int quiet) {
  char path[4096], err[8192];
  snprintf(path, sizeof path, "%s/sweep.csv", dir);
  Fig7 f;
  memset(&f, 0, sizeof f);
  f.label = label;
  f.paper_x = f.paper_y = NAN;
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
    if (!quiet)
      cli_err("%s: figures: %s: no map of a %d-parameter sweep (a map takes 1 or 2; "
              "the file has every point's values)\n",
              cli_prefix(), path, f.np);
    sq_table_free(f.t);
    return 0;
  }
  for (int k = 0; k < f.np; k++) {
    f.c_p[k] = 1 + k;
    label_of(sq_table_name(f.t, 1 + k), f.plab[k], sizeof f.plab[k]);
  }
  const char *m = metric ? metric : default_metric(f.t);
  f.c_metric = sq_table_column(f.t, m);
  if (f.c_metric < 0) {
    snprintf(err, sizeof err, "%s: no column '%s' to map (--metric names one of the result columns)", path, m);
    goto fail;
  }
  if (f.c_metric <= f.np || sq_table_check_numbers(f.t, &f.c_metric, 1, err, sizeof err) != SQ_OK) {
    snprintf(err, sizeof err,
             "%s: --metric %s: not a numeric result column (the map's value must be a number, "
             "e.g. max_horizontal_disp_mm)",
             path, m);
    goto fail;
  }
  if (sq_table_check_numbers(f.t, f.c_p, f.np, err, sizeof err) != SQ_OK) goto fail;
  label_of(m, f.mlab, sizeof f.mlab);
  f.fig7 = !strcmp(m, "max_horizontal_disp_mm");
  if (f.fig7 && f.np == 2) { /* Fig. 7's axes: the paper's best point (examples/paper/claims.csv) */
    const char *th = "scale.theta_free_deg", *kb = "scale.k_base_Nmm_per_rad";
    const char *n1 = sq_table_name(f.t, f.c_p[0]), *n2 = sq_table_name(f.t, f.c_p[1]);
    int sw = !strcmp(n1, kb) && !strcmp(n2, th);
    Paper pp;
    char perr[256];
    if ((sw || (!strcmp(n1, th) && !strcmp(n2, kb))) && paper_load(&pp, perr, sizeof perr) == 0) {
      double bt = paper_claim(&pp, "fig7", "best_theta_free_deg");
      double bk = paper_claim(&pp, "fig7", "best_k_base_Nmm_per_rad");
      f.paper_x = sw ? bk : bt;
      f.paper_y = sw ? bt : bk;
      snprintf(f.paper_note, sizeof f.paper_note,
               FIG_STAR ": the paper's best (%g\u00B0, %g N\u00B7mm/rad)", bt, bk);
      paper_free(&pp);
    }
  }
  size_t n = (size_t)(sq_table_rows(f.t) > 0 ? sq_table_rows(f.t) : 1);
  f.ux = malloc(sizeof(double) * n);
  f.uy = malloc(sizeof(double) * n);
  if (!f.ux || !f.uy) {
    snprintf(err, sizeof err, "out of memory");
    goto fail;
  }
  f.lo = INFINITY, f.hi = -INFINITY;
  f.c_level = sq_table_column(f.t, "level");
  int ng = 0; /* the grid's points: their values are the cells' edges */
  for (int r = 0; r < sq_table_rows(f.t); r++) {
    int lev = f.c_level >= 0 ? (int)sq_table_value(f.t, r, f.c_level) : 0;
    if (lev > 0) {
      f.nrefined++;
    } else {
      f.ux[ng] = sq_table_value(f.t, r, f.c_p[0]);
      f.uy[ng++] = f.np > 1 ? sq_table_value(f.t, r, f.c_p[1]) : 0;
    }
    int oc = outcome(&f, r);
    if (oc == 0) {
      double v = sq_table_value(f.t, r, f.c_metric);
      fig_range(&v, 1, &f.lo, &f.hi);
      if (!isfinite(v)) f.nempty++;
    } else if (oc == 1) {
      f.nanch++;
    } else {
      f.nfail++;
      snprintf(f.fail_status, sizeof f.fail_status, "%s", sq_table_text(f.t, r, f.c_status));
    }
  }
  /* the colour scale: one value alone sits in the middle of a scale of its
   * own 10 % (PLplot refuses an empty window: "Invalid window limits"; a
   * value too small for that gets +-0.5); no value at all (every point
   * anchored or failed) gives 0..1, below */
  if (isfinite(f.lo) && !(f.hi > f.lo)) {
    double d = 0.05 * fabs(f.hi), lo = f.lo - d, hi = f.hi + d;
    if (!(hi > lo)) lo = f.lo - 0.5, hi = f.hi + 0.5;
    f.lo = lo;
    f.hi = hi;
  }
  f.nx = uniq(f.ux, ng);
  f.ny = uniq(f.uy, ng);
  if (f.nx == 0 || f.ny == 0) {
    snprintf(err, sizeof err, "%s: no points", path);
    goto fail;
  }
  for (int r = 0; r < sq_table_rows(f.t) && f.nrefined; r++) { /* which parameters were refined */
    if (find(f.ux, f.nx, sq_table_value(f.t, r, f.c_p[0])) < 0) f.refined[0] = 1;
    if (f.np > 1 && find(f.uy, f.ny, sq_table_value(f.t, r, f.c_p[1])) < 0) f.refined[1] = 1;
  }
  if (f.np == 2 && !f.refined[0] && !f.refined[1]) /* a plain grid: cells between its values */
    f.refined[0] = f.nx > 1, f.refined[1] = f.ny > 1;
  if (f.np == 2 && out_exists(dir, "crest.csv")) { /* the crests, drawn over the map */
    char cp[4200], cerr[1024];
    sqTable *ct;
    snprintf(cp, sizeof cp, "%s/crest.csv", dir);
    if (cli_table_read(cp, &ct, cerr, sizeof cerr) == 0) {
      int nr = sq_table_rows(ct);
      f.crest_x = malloc(sizeof(double) * (size_t)(nr + 1));
      f.crest_y = malloc(sizeof(double) * (size_t)(nr + 1));
      for (int r = 0; f.crest_x && f.crest_y && r < nr && sq_table_columns(ct) > 2; r++) {
        double k = sq_table_value(ct, r, 0), th = sq_table_value(ct, r, 1);
        if (isfinite(k) && isfinite(th)) f.crest_x[f.ncrest] = th, f.crest_y[f.ncrest++] = k;
      }
      sq_table_free(ct);
    }
  }
  if (!isfinite(f.lo)) f.lo = 0, f.hi = 1;
  if (isfinite(f.paper_x) && f.np == 2 && /* on the map, or not shown */
      !(f.paper_x >= edge(f.ux, f.nx, 0) && f.paper_x <= edge(f.ux, f.nx, f.nx) &&
        f.paper_y >= edge(f.uy, f.ny, 0) && f.paper_y <= edge(f.uy, f.ny, f.ny)))
    f.paper_x = f.paper_y = NAN;
  char lines[FIG7_NOTES][384];
  f.extra_px = f.np == 2 ? FIG7_NOTE_PX * (fig7_notes(&f, lines) - 1) : 0.0;
  if (fig_write(dir, "fig7", FIG7_W, FIG7_H + (int)f.extra_px, draw_fig7, &f, err, sizeof err) != 0) goto fail;
  if (!quiet) cli_err("figure: %s/fig7.png, .svg, .pdf\n", dir);
  rc = 1;
  goto out;
fail:
  cli_figure_error(err);
out:
  free(f.ux);
  free(f.uy);
  free(f.crest_x);
  free(f.crest_y);
  sq_table_free(f.t);
  return rc;
}

