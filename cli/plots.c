/*
 * plots.c: the paper's figures, drawn from the CSV files squama writes, so
 * that `squama plot DIR` redraws any earlier result:
 *   cantilever_profile.csv            -> fig3a  (deflection vs height, per load)
 *   glass_arm runs (timeseries.csv)   -> fig3b  (force vs arm travel, slide-off marked)
 *   engagement runs                   -> fig5   (base angle, overlap, pillar tip vs travel)
 *   load_cell runs                    -> load_cell (force and opening vs time)
 *   sweep.csv                         -> fig7   (heat map with colour bar, failed points marked)
 * A folder whose sub-folders hold runs of one kind gets one figure of all
 * of them (reproduce's glass_arm/ and engagement/ folders).
 */
#include "cli.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

#define MAXSER FIG_NSERIES

/* Axis labels as a paper prints them: the symbol (PLplot's #d...#u is a
 * subscript) and the unit, for the keys and result columns that figures
 * show; other names fall back to "name (unit)" from their suffix. */
void label_of(const char *name, char *out, size_t sz) {
  static const char *const sym[][2] = {
      {"theta_free_deg", "\u03B8#dfree#u (deg)"},
      {"theta0_deg", "\u03B8#d0#u (deg)"},
      {"belly_angle_deg", "\u03B8#db#u (deg)"},
      {"k_base_Nmm_per_rad", "k#dbase#u (N\u00B7mm/rad)"},
      {"max_horizontal_disp_mm", "engaged travel (mm)"},
      {"peak_F_N", "peak force F#dmax#u (N)"},
      {"min_contact_s_mm", "lowest contact s#dmin#u (mm)"},
      {"final_opening_deg", "final opening \u03B8#do#u (deg)"},
      {"final_F_N", "final force F (N)"},
      {"first_contact_t_s", "first contact t (s)"},
      {"lost_contact_t_s", "contact lost t (s)"},
      {"F0_N", "F#d0#u (N)"},
      {"start.overlap_mm", "start depth below the pillar top (mm)"},
      {"scale.youngs_modulus_MPa", "E#dscale#u (MPa)"},
      {"pillar.youngs_modulus_MPa", "E#dpillar#u (MPa)"},
      {"scale.segments", "scale segments"},
      {"pillar.segments", "pillar segments"},
      {"mu_scale_plastic", "\u03BC scale\u2013pillar"},
      {"mu_scale_glass", "\u03BC scale\u2013glass"},
      {"mu_glass_plastic", "\u03BC glass\u2013pillar"},
      {"mu_scale_wood", "\u03BC scale\u2013floor"},
      {"Kn_N_per_mm", "K#dn#u (N/mm)"},
      {"Ks_N_per_mm", "K#ds#u (N/mm)"},
      {"d_ref_mm", "d#dref#u (mm)"},
      {"youngs_modulus_MPa", "E (MPa)"},
      {"density_kg_m3", "\u03C1 (kg/m#u3#d)"},
      {"damping_ratio", "\u03B6"},
      {"dt_s", "\u0394t (s)"},
      {"vx_mm_s", "v#dx#u (mm/s)"},
      {"vy_mm_s", "v#dy#u (mm/s)"},
      {"speed_mm_s", "v (mm/s)"},
      {"contact_height_mm", "a (mm)"},
      {"k_Nmm_per_rad", "k#darm#u (N\u00B7mm/rad)"},
      {"scale_base_x_mm", "x#dbase#u (mm)"},
      {"initial_opening_deg", "\u03B8#do,0#u (deg)"},
  };
  static const char *const suf[][2] = {
      {"_Nmm_per_rad", "N\u00B7mm/rad"}, {"_N_per_mm", "N/mm"}, {"_kg_m3", "kg/m#u3#d"},
      {"_mm_s", "mm/s"}, {"_deg", "deg"}, {"_MPa", "MPa"}, {"_mm", "mm"}, {"_kg", "kg"},
      {"_N", "N"}, {"_s", "s"}};
  const char *dot = strrchr(name, '.');
  const char *b = dot ? dot + 1 : name;
  /* the whole "section.key" first (keys two sections share), then the key */
  for (int pass = 0; pass < 2; pass++)
    for (size_t i = 0; i < sizeof sym / sizeof sym[0]; i++)
      if (strcmp(pass ? b : name, sym[i][0]) == 0) {
        snprintf(out, sz, "%s", sym[i][1]);
        return;
      }
  size_t n = strlen(b);
  for (size_t i = 0; i < sizeof suf / sizeof suf[0]; i++) {
    size_t m = strlen(suf[i][0]);
    if (n > m && strcmp(b + n - m, suf[i][0]) == 0) {
      snprintf(out, sz, "%.*s (%s)", (int)(n - m), b, suf[i][1]);
      return;
    }
  }
  snprintf(out, sz, "%s", b);
}

/* ------------------------------------------------------------ Fig. 3a -- */

typedef struct {
  sqTable *t;
  int c_model, c_load, c_y, c_x;
  double loads[16];
  int nloads;
} Fig3a;

/* A viewport given in pixels of a w x h page, y measured from the top. */
static void viewport_px(double w, double h, double x0, double x1, double top, double bottom) {
  fig_viewport(x0 / w, x1 / w, 1.0 - bottom / h, 1.0 - top / h);
}

/* Fig. 3a's page: panels of 420 x 520 px, three across, after a 60 px
 * margin, and a 60 px strip at the bottom for the legend (two rows of it
 * on a one-panel page). */
#define F3A_W 420
#define F3A_H 520
#define F3A_L 60
#define F3A_LEGEND 60

static void draw_fig3a(void *vp) {
  Fig3a *f = vp;
  static const char *const models[4] = {"dynamic", "discrete_static", "euler_bernoulli", "elastica"};
  static const char *const names[4] = {"dynamic (relaxed)", "discrete static", "Euler-Bernoulli",
                                       "elastica (exact)"};
  static const int color[4] = {FIG_VERMILLION, FIG_BLUE, FIG_GREEN, FIG_BLACK};
  static const int style[4] = {0, 1, 2, 1};
  static const char *const symbol[4] = {FIG_CIRCLE, FIG_PLUS, NULL, NULL};
  int cols = f->nloads < 3 ? f->nloads : 3, rows = (f->nloads + cols - 1) / cols;
  double W = F3A_W * cols + F3A_L, H = F3A_H * rows + F3A_LEGEND;
  fig_next(0);
  fig_char_scale(0.8);
  double *x = malloc(sizeof(double) * (size_t)sq_table_rows(f->t)), *y = malloc(sizeof(double) * (size_t)sq_table_rows(f->t));
  if (!x || !y) goto out;
  for (int l = 0; l < f->nloads; l++) {
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    for (int r = 0; r < sq_table_rows(f->t); r++)
      if (sq_table_value(f->t, r, f->c_load) == f->loads[l]) {
        double a = sq_table_value(f->t, r, f->c_x), b = sq_table_value(f->t, r, f->c_y);
        fig_range(&a, 1, &x0, &x1);
        fig_range(&b, 1, &y0, &y1);
      }
    fig_pad(&x0, &x1, 0.05);
    y1 *= 1.05;
    char title[64];
    snprintf(title, sizeof title, "tip load %g N", f->loads[l]);
    double px = F3A_L + F3A_W * (l % cols), py = F3A_H * (l / cols);
    viewport_px(W, H, px + 40, px + F3A_W - 20, py + 50, py + F3A_H - 70);
    fig_window(x0, x1, y0, y1);
    /* the height axis is the same in every panel: labelled in the first column */
    fig_box("horizontal position x (mm)", l % cols == 0 ? "height y (mm)" : "", title);
    for (int m = 0; m < 4; m++) {
      int n = 0;
      for (int r = 0; r < sq_table_rows(f->t); r++)
        if (sq_table_value(f->t, r, f->c_load) == f->loads[l] &&
            strcmp(sq_table_text(f->t, r, f->c_model), models[m]) == 0) {
          /* the continuous models list the discrete heights first (node
           * given), then the dense curve: draw the curve as a line */
          x[n] = sq_table_value(f->t, r, f->c_x);
          y[n] = sq_table_value(f->t, r, f->c_y);
          n++;
        }
      if (style[m] > 0 && m >= 2) {
        /* skip the node rows: the dense curve is the last 41 points */
        int off = n > 41 ? n - 41 : 0;
        fig_line(x + off, y + off, n - off, color[m], style[m], 2.0);
      } else {
        if (style[m] > 0) fig_line(x, y, n, color[m], style[m], 1.5);
        fig_points(x, y, n, color[m], symbol[m]);
      }
    }
  }
  /* one legend for every panel, in its strip below them */
  viewport_px(W, H, 0, W, H - F3A_LEGEND, H - 4);
  fig_window(0, 1, 0, 1);
  fig_legend(4, names, color, style, symbol, FIG_STRIP);
out:
  free(x);
  free(y);
}

static int plot_fig3a(const char *dir, int quiet) {
  char path[4096], err[8192];
  snprintf(path, sizeof path, "%s/cantilever_profile.csv", dir);
  Fig3a f;
  memset(&f, 0, sizeof f);
  if (cli_table_read(path, &f.t, err, sizeof err) != 0) goto fail;
  static const char *const need[4] = {"model", "load_N", "y_mm", "x_mm"};
  int c[4];
  if (cli_table_require(f.t, need, c, 4, err, sizeof err) != 0 ||
      cli_table_numbers(f.t, c + 1, 3, err, sizeof err) != 0)
    goto fail;
  f.c_model = c[0], f.c_load = c[1], f.c_y = c[2], f.c_x = c[3];
  f.nloads = 0;
  for (int r = 0; r < sq_table_rows(f.t); r++) {
    double l = sq_table_value(f.t, r, f.c_load);
    int seen = 0;
    for (int k = 0; k < f.nloads; k++) seen |= f.loads[k] == l;
    if (!seen && isfinite(l) && f.nloads < 9) f.loads[f.nloads++] = l;
  }
  if (f.nloads == 0) {
    snprintf(err, sizeof err, "%s: no rows", path);
    goto fail;
  }
  int cols = f.nloads < 3 ? f.nloads : 3, rows = (f.nloads + cols - 1) / cols;
  if (fig_write(dir, "fig3a", F3A_W * cols + F3A_L, F3A_H * rows + F3A_LEGEND, draw_fig3a, &f, err,
                sizeof err) != 0)
    goto fail;
  sq_table_free(f.t);
  if (!quiet) cli_err("figure: %s/fig3a.png, .svg, .pdf\n", dir);
  return 1;
fail:
  sq_table_free(f.t);
  cli_figure_error(err);
  return -1;
}

/* ------------------------------------------------------ run time series -- */

typedef struct {
  char label[128];
  int n;
  double *t, *disp, *angle, *tipdx, *overlap, *F, *ncont, *cs;
  double lost_t; /* when the engagement ended (summary.csv's lost_contact_t_s), or NaN */
} Series;

typedef struct {
  int kind; /* CLI_KIND_* */
  Series s[MAXSER];
  int ns;
  int w, h;    /* the page (px) */
  double head; /* the title's and the legend's rows above the first panel (px) */
} RunFig;

static void series_free(Series *s) {
  free(s->t);
  memset(s, 0, sizeof *s);
}

static int series_read(const char *dir, const char *label, Series *s, int *kind, char *err,
                       size_t err_sz) {
  memset(s, 0, sizeof *s);
  char path[4096];
  snprintf(path, sizeof path, "%s/run.ini", dir);
  sqRun *def;
  if (sq_run_load(path, &def, err, err_sz) != SQ_OK) return -1;
  *kind = cli_kind(def);
  double a = 0.0;
  if (*kind == CLI_KIND_GLASS_ARM && sq_run_get(def, "glass_arm.contact_height_mm", &a) == SQ_OK)
    snprintf(s->label, sizeof s->label, "a = %g mm", a);
  else
    snprintf(s->label, sizeof s->label, "%s", label);
  sq_run_free(def);
  snprintf(path, sizeof path, "%s/timeseries.csv", dir);
  sqTable *t = NULL;
  if (cli_table_read(path, &t, err, err_sz) != 0) return -1;
  static const char *const need[8] = {"t_s", "base_disp_mm", "base_angle_deg", "pillar_tip_dx_mm",
                                      "overlap_mm", "F_N", "n_contacts", "contact_s_mm"};
  int c[8];
  if (cli_table_require(t, need, c, 8, err, err_sz) != 0 || cli_table_numbers(t, c, 8, err, err_sz) != 0) {
    sq_table_free(t);
    return -1;
  }
  s->n = sq_table_rows(t);
  s->t = malloc(sizeof(double) * 8 * (size_t)(sq_table_rows(t) > 0 ? sq_table_rows(t) : 1));
  if (!s->t) {
    sq_table_free(t);
    snprintf(err, err_sz, "%s: out of memory", path);
    return -1;
  }
  double *cols[8];
  for (int k = 0; k < 8; k++) cols[k] = s->t + (size_t)k * (size_t)sq_table_rows(t);
  s->disp = cols[1], s->angle = cols[2], s->tipdx = cols[3], s->overlap = cols[4], s->F = cols[5];
  s->ncont = cols[6], s->cs = cols[7];
  for (int r = 0; r < sq_table_rows(t); r++)
    for (int k = 0; k < 8; k++) cols[k][r] = sq_table_value(t, r, c[k]);
  sq_table_free(t);
  /* the loss of contact the summary reports (the end of the engagement),
   * not the last row with a contact: a released pillar ringing against the
   * scale's underside still touches it */
  s->lost_t = NAN;
  snprintf(path, sizeof path, "%s/summary.csv", dir);
  sqTable *sm = NULL;
  if (cli_table_read(path, &sm, err, err_sz) == 0) {
    int c = sq_table_column(sm, "lost_contact_t_s");
    if (c >= 0 && sq_table_rows(sm) > 0) s->lost_t = sq_table_value(sm, 0, c);
    sq_table_free(sm);
  }
  err[0] = '\0';
  return 0;
}

/* The last row of series s at or before time t (the last state sampled
 * while engaged: a force that drops to 0 within one output interval is not
 * drawn half-way down), its x (time or travel) and y; 0 if there is none. */
static int series_at(const Series *s, const double *x, const double *y, double t, double *xt,
                     double *yt) {
  int r = -1;
  for (int k = 0; k < s->n && s->t[k] <= t; k++) r = k;
  if (r < 0) return 0;
  *xt = x[r];
  *yt = y[r];
  return isfinite(*xt) && isfinite(*yt);
}

/* The run figures' page: a head of 70 px for the title and one row of
 * legend (and a row's height more for each further row), then n panels
 * stacked, each with room for its axis labels. */
#define RUN_HEAD 70
#define RUN_LEFT 100
#define RUN_RIGHT 30

/* The legend's entries: each run, then the lost-contact mark if any run has
 * one; their count. */
static int run_legend(const RunFig *f, int mark_lost, const char **txt, int *col, int *sty,
                      const char **sym) {
  int nl = 0, any_lost = 0;
  for (int i = 0; i < f->ns; i++) {
    txt[nl] = f->s[i].label, col[nl] = fig_series_color[i], sty[nl] = fig_series_style[i];
    sym[nl++] = NULL;
    any_lost |= mark_lost && isfinite(f->s[i].lost_t);
  }
  if (any_lost) {
    txt[nl] = f->kind == CLI_KIND_GLASS_ARM ? "slide-off (contact lost)" : "contact lost";
    col[nl] = FIG_BLACK, sty[nl] = 0, sym[nl++] = FIG_CROSS;
  }
  return nl;
}

/* The head, at the text size set for the page: RUN_HEAD with room for every
 * row of the legend (four runs took three rows and pushed the title off). */
static void run_head(RunFig *f, int mark_lost) {
  const char *txt[MAXSER + 1], *sym[MAXSER + 1];
  int col[MAXSER + 1], sty[MAXSER + 1];
  int nl = run_legend(f, mark_lost, txt, col, sty, sym);
  viewport_px(f->w, f->h, RUN_LEFT, f->w - RUN_RIGHT, 0, f->h / 2.0); /* the panels' width */
  double row_px;
  int rows = fig_legend_rows(nl, txt, f->w, &row_px);
  f->head = RUN_HEAD + (rows > 1 ? (rows - 1) * row_px : 0.0);
}

/* Panel i of n: y(series) against base travel (or time) for every series;
 * the first carries the title and, above its axes, the legend. */
static void run_panel(const RunFig *f, int i_panel, int n_panels, int use_time, int which,
                      const char *ylab, const char *title, int mark_lost) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int i = 0; i < f->ns; i++) {
    const Series *s = &f->s[i];
    const double *x = use_time ? s->t : s->disp;
    const double *ys[4] = {s->F, s->angle, s->overlap, s->tipdx};
    for (int r = 0; r < s->n; r++)
      if (isfinite(x[r]) && isfinite(ys[which][r])) {
        fig_range(x + r, 1, &x0, &x1);
        fig_range(ys[which] + r, 1, &y0, &y1);
      }
  }
  fig_pad(&x0, &x1, 0.02);
  fig_pad(&y0, &y1, 0.08);
  double slot = (f->h - f->head) / (double)n_panels, top = f->head + i_panel * slot;
  viewport_px(f->w, f->h, RUN_LEFT, f->w - RUN_RIGHT, top + (i_panel ? 20 : 10), top + slot - 60);
  fig_window(x0, x1, y0, y1);
  fig_box(use_time ? "time t (s)"
          : f->kind == CLI_KIND_GLASS_ARM ? "arm travel since first contact (mm)"
                                        : "base travel since first contact (mm)",
          ylab, "");
  for (int i = 0; i < f->ns; i++) {
    const Series *s = &f->s[i];
    const double *x = use_time ? s->t : s->disp;
    const double *ys[4] = {s->F, s->angle, s->overlap, s->tipdx};
    fig_line(x, ys[which], s->n, fig_series_color[i], fig_series_style[i], 2.0);
    double xl, yl;
    if (mark_lost && isfinite(s->lost_t) && series_at(s, x, ys[which], s->lost_t, &xl, &yl))
      fig_points(&xl, &yl, 1, fig_series_color[i], FIG_CROSS);
  }
  if (i_panel > 0) return;
  /* every panel shows the same runs: one legend, and every lost contact */
  const char *txt[MAXSER + 1], *sym[MAXSER + 1];
  int col[MAXSER + 1], sty[MAXSER + 1];
  int nl = run_legend(f, mark_lost, txt, col, sty, sym);
  double lh = fig_legend(nl, txt, col, sty, sym, FIG_ABOVE);
  fig_title(title, lh + 1.0);
}

static void draw_fig3b(void *vp) {
  RunFig *f = vp;
  fig_next(0);
  run_head(f, 1);
  run_panel(f, 0, 1, 0, 0, "horizontal force on the pillar F (N)",
            "Pillar pushed by a glass arm (Fig. 3b)", 1);
}

static void draw_fig5(void *vp) {
  RunFig *f = vp;
  fig_next(0);
  fig_char_scale(0.75);
  run_head(f, 1);
  run_panel(f, 0, 3, 0, 1, "base angle \u03B8 (deg)", "Scale-pillar engagement (Fig. 5)", 1);
  run_panel(f, 1, 3, 0, 2, "overlap (mm)", "", 1);
  run_panel(f, 2, 3, 0, 3, "pillar tip deflection \u03B4 (mm)", "", 1);
}

static void draw_load_cell(void *vp) {
  RunFig *f = vp;
  fig_next(0);
  fig_char_scale(0.85);
  run_head(f, 0);
  run_panel(f, 0, 2, 1, 0, "horizontal force on the arm F (N)",
            "Scale on the load-cell arm (Table 3)", 0);
  /* to the horizontal: Table 3's opening \u03B8_o adds the belly's angle
   * (summary.csv's final_opening_deg) */
  run_panel(f, 1, 2, 1, 1, "base angle \u03B8 to the horizontal (deg)", "", 0);
}

static int plot_runs(const char *dir, char labels[][128], char paths[][4096], int n, int quiet) {
  if (n > 0 && cli_dir_kind(paths[0]) == CLI_KIND_BELLY) { /* a figure of its own */
    char (*bl)[128] = malloc(sizeof(*bl) * (size_t)n);
    char (*bp)[4096] = malloc(sizeof(*bp) * (size_t)n);
    int nb = 0, r = -1;
    for (int i = 0; bl && bp && i < n; i++)
      if (cli_dir_kind(paths[i]) == CLI_KIND_BELLY) {
        memcpy(bl[nb], labels[i], sizeof bl[nb]);
        memcpy(bp[nb++], paths[i], sizeof bp[nb - 1]);
      }
    if (bl && bp) r = plot_belly(dir, bl, bp, nb, quiet);
    free(bl);
    free(bp);
    return r;
  }
  RunFig f;
  memset(&f, 0, sizeof f);
  char err[8192];
  int rc = -1;
  for (int i = 0; i < n && i < MAXSER; i++) {
    int k;
    if (cli_dir_kind(paths[i]) == CLI_KIND_BELLY) continue; /* drawn by plot_belly */
    if (series_read(paths[i], labels[i], &f.s[f.ns], &k, err, sizeof err) != 0) {
      cli_figure_error(err);
      goto out;
    }
    if (f.ns > 0 && k != f.kind) {
      series_free(&f.s[f.ns]);
      continue; /* different kinds are not drawn together */
    }
    f.kind = k;
    f.ns++;
  }
  if (f.ns == 0) {
    rc = 0;
    goto out;
  }
  const char *name = f.kind == CLI_KIND_GLASS_ARM ? "fig3b" : f.kind == CLI_KIND_ENGAGEMENT ? "fig5" : "load_cell";
  FigDrawFn fn = f.kind == CLI_KIND_GLASS_ARM ? draw_fig3b : f.kind == CLI_KIND_ENGAGEMENT ? draw_fig5 : draw_load_cell;
  f.w = 900;
  f.h = f.kind == CLI_KIND_GLASS_ARM ? 600 : f.kind == CLI_KIND_ENGAGEMENT ? 1100 : 800;
  if (fig_write(dir, name, f.w, f.h, fn, &f, err, sizeof err) != 0) {
    cli_figure_error(err);
    goto out;
  }
  if (!quiet) cli_err("figure: %s/%s.png, .svg, .pdf\n", dir, name);
  rc = 1;
out:
  for (int i = 0; i < f.ns; i++) series_free(&f.s[i]);
  return rc;
}

/* ---------------------------------------------------------- dispatcher -- */

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The figures of dir: its own files' and, recursively two levels down, its
 * sub-folders' (if own), and one figure of the runs in its sub-folders when
 * there are two or more of one kind. */
static int plot_walk(const char *dir, const char *shown, const char *metric, int quiet, int depth,
                     int own) {
  int count = 0, r;
  if (own && out_exists(dir, "cantilever_profile.csv")) {
    if ((r = plot_fig3a(dir, quiet)) < 0) return -1;
    count += r;
  }
  /* the folder's name (its last component, DIR/ as DIR), not that of a
   * temporary folder it is drawn in */
  char name[1][128];
  size_t end = strlen(shown), start;
  while (end > 1 && shown[end - 1] == '/') end--;
  for (start = end; start > 0 && shown[start - 1] != '/'; start--) {}
  if (snprintf(name[0], sizeof name[0], "%.*s", (int)(end - start), shown + start) < 0) return -1;
  char cwd[4096];
  if (start == 0 && end == 1 && shown[0] == '.' && getcwd(cwd, sizeof cwd)) {
    const char *b = strrchr(cwd, '/'); /* "squama plot .": the folder's own name */
    if (b && b[1]) snprintf(name[0], sizeof name[0], "%s", b + 1);
  }
  if (own && out_exists(dir, "sweep.csv")) {
    if ((r = plot_sweep(dir, name[0], metric, quiet)) < 0) return -1;
    count += r;
  }
  if (own && out_exists(dir, "sobol.csv")) {
    if ((r = plot_sobol(dir, quiet)) < 0) return -1;
    count += r;
  }
  if (own && out_exists(dir, "timeseries.csv") && out_exists(dir, "run.ini")) {
    char p[1][4096];
    if (snprintf(p[0], sizeof p[0], "%s", dir) >= (int)sizeof p[0]) return -1;
    if ((r = plot_runs(dir, name, p, 1, quiet)) < 0) return -1;
    count += r;
  }
  if (depth >= 2) return count;
  DIR *d = opendir(dir);
  if (!d) return count;
  char *names[256];
  int nn = 0;
  struct dirent *e;
  while ((e = readdir(d)) && nn < 256) {
    if (e->d_name[0] == '.') continue;
    char sub[4096];
    struct stat sb;
    if (snprintf(sub, sizeof sub, "%s/%s", dir, e->d_name) >= (int)sizeof sub) continue;
    if (stat(sub, &sb) == 0 && S_ISDIR(sb.st_mode)) names[nn++] = strdup(e->d_name);
  }
  closedir(d);
  qsort(names, (size_t)nn, sizeof names[0], cmp_str); /* the same order on every machine */
  char (*lab)[128] = malloc(sizeof(*lab) * MAXSER);
  char (*paths)[4096] = malloc(sizeof(*paths) * MAXSER);
  int nr = 0;
  for (int i = 0; i < nn && lab && paths; i++) {
    if (!names[i]) continue;
    char sub[4096];
    if (snprintf(sub, sizeof sub, "%s/%s", dir, names[i]) >= (int)sizeof sub) continue;
    if (nr < MAXSER && out_exists(sub, "timeseries.csv") && out_exists(sub, "run.ini") &&
        snprintf(lab[nr], 128, "%s", names[i]) >= 0 && snprintf(paths[nr], 4096, "%s", sub) >= 0)
      nr++;
    if (own) {
      if ((r = plot_walk(sub, sub, metric, quiet, depth + 1, 1)) < 0) {
        count = -1;
        goto out;
      }
      count += r;
    }
  }
  /* a figure of the runs together: of the kind most of them are (the
   * first such alphabetically), if two or more are */
  int kinds[MAXSER], best = -1, most = 0;
  for (int i = 0; i < nr; i++) kinds[i] = cli_dir_kind(paths[i]);
  for (int i = 0; i < nr; i++) {
    int c = 0;
    for (int j = 0; j < nr; j++) c += kinds[j] == kinds[i];
    if (c > most) most = c, best = kinds[i];
  }
  if (most >= 2) {
    int m = 0;
    for (int i = 0; i < nr; i++)
      if (kinds[i] == best) {
        if (m != i) {
          memcpy(lab[m], lab[i], sizeof lab[m]);
          memcpy(paths[m], paths[i], sizeof paths[m]);
        }
        m++;
      }
    r = plot_runs(dir, lab, paths, m, quiet);
    count = r < 0 ? -1 : count + r;
  }
out:
  free(lab);
  free(paths);
  for (int i = 0; i < nn; i++) free(names[i]);
  return count;
}

/* 0 if every sweep.csv plot_walk would map (dir's, and two levels down)
 * has a column `metric` in its header; else -1, its path in bad. */
static int metric_check(const char *dir, const char *metric, int depth, char *bad, size_t bad_sz) {
  char path[4200];
  snprintf(path, sizeof path, "%s/sweep.csv", dir);
  FILE *f = out_exists(dir, "sweep.csv") ? fopen(path, "r") : NULL;
  if (f) {
    char *head = malloc(65536);
    int found = 0;
    if (head && fgets(head, 65536, f)) {
      head[strcspn(head, "\r\n")] = '\0';
      int after_status = 0; /* a result column: after index, the parameters and status */
      for (char *c = strtok(head, ","); c && !found; c = strtok(NULL, ",")) {
        found = after_status && !strcmp(c, metric);
        after_status |= !strcmp(c, "status");
      }
    }
    fclose(f);
    free(head);
    if (!found) {
      snprintf(bad, bad_sz, "%s", path);
      return -1;
    }
  }
  if (depth >= 2) return 0;
  DIR *d = opendir(dir);
  if (!d) return 0;
  int rc = 0;
  struct dirent *e;
  while (rc == 0 && (e = readdir(d))) {
    char sub[4096];
    struct stat sb;
    if (e->d_name[0] == '.' || snprintf(sub, sizeof sub, "%s/%s", dir, e->d_name) >= (int)sizeof sub)
      continue;
    if (stat(sub, &sb) == 0 && S_ISDIR(sb.st_mode)) rc = metric_check(sub, metric, depth + 1, bad, bad_sz);
  }
  closedir(d);
  return rc;
}

int plot_dir(const char *dir, const char *metric, int quiet) {
  char bad[4200];
  if (metric && metric_check(dir, metric, 0, bad, sizeof bad) != 0) { /* before any figure */
    char err[4600];
    snprintf(err, sizeof err,
             "%s: no result column '%s' to map (--metric names one of the columns after status)",
             bad, metric);
    cli_figure_error(err);
    return -1;
  }
  return plot_walk(dir, dir, metric, quiet, 0, 1);
}

int plot_runs_together(const char *dir, int quiet) { return plot_walk(dir, dir, NULL, quiet, 0, 0); }

void figures_for(const char *dir, const char *shown, int is_run, int quiet) {
  fig_shown_as(dir, shown);
  long io0 = fig_io_failures();
  int n = plot_walk(dir, shown, NULL, quiet, 0, 1);
  if (is_run && n >= 0 && draw_frames(dir, NULL, -1, "fig4", quiet) != EXIT_OK) n = -1;
  fig_shown_as(NULL, NULL);
  if (n < 0 && fig_io_failures() == io0) /* (a file not written: the caller says what became of it) */
    cli_err("%s: the figures of %s could not all be drawn; the CSV files are complete\n",
            cli_prefix(), shown);
}
