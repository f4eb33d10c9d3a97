/*
 * plot_belly.c: the figures of a belly run (docs/formats.md#belly):
 *   belly          resisting force and normal load, and the engaged and
 *                  anchored scales, against the body's travel since the
 *                  drive started (one run, or the belly runs of a folder
 *                  drawn together);
 *   belly_frames   the belly on the surface at chosen times (frames.csv):
 *                  the floor, the pillars, the scales and the belly line.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BELLY_MAXSER FIG_NSERIES

typedef struct {
  char label[128];
  int n;
  double *t, *travel, *F, *W, *eng, *anc;
} BellySeries;

typedef struct {
  BellySeries s[BELLY_MAXSER];
  int ns;
} BellyFig;

/* What a belly run folder's run.ini says about its drive: when it starts
 * (s) and the direction its travel counts in (+1 tail-ward). */
static int belly_drive(const char *dir, double *release_s, double *dir_sign, char *err,
                       size_t err_sz) {
  char path[4096];
  snprintf(path, sizeof path, "%s/run.ini", dir);
  sqRun *r;
  if (sq_run_load(path, &r, err, err_sz) != SQ_OK) return -1;
  double kind, direction, mass, incline, pull;
  sq_run_get(r, "belly.lower_s", release_s);
  sq_run_get(r, "drive.kind", &kind);
  sq_run_get(r, "drive.direction", &direction);
  sq_run_get(r, "belly.mass_kg", &mass);
  sq_run_get(r, "surface.incline_deg", &incline);
  sq_run_get(r, "drive.pull_N", &pull);
  sq_run_free(r);
  if (kind == 0) { /* velocity: backward is +x */
    *dir_sign = direction == 0 ? 1.0 : -1.0;
  } else { /* force: the way gravity and the pull point */
    double load = mass * 9.80665 * sin(incline * 3.14159265358979323846 / 180.0) + pull;
    *dir_sign = load >= 0.0 ? 1.0 : -1.0;
  }
  return 0;
}

static void series_free(BellySeries *s) {
  free(s->t);
  memset(s, 0, sizeof *s);
}

static int series_read(const char *dir, const char *label, BellySeries *s, char *err,
                       size_t err_sz) {
  memset(s, 0, sizeof *s);
  snprintf(s->label, sizeof s->label, "%s", label);
  double release, sign;
  if (belly_drive(dir, &release, &sign, err, err_sz) != 0) return -1;
  char path[4096];
  snprintf(path, sizeof path, "%s/timeseries.csv", dir);
  sqTable *t = NULL;
  if (cli_table_read(path, &t, err, err_sz) != 0) return -1;
  static const char *const need[6] = {"t_s",        "body_x_mm",      "resisting_F_N",
                                      "normal_W_N", "engaged_scales", "anchored_scales"};
  int c[6];
  if (cli_table_require(t, need, c, 6, err, err_sz) != 0 || cli_table_numbers(t, c, 6, err, err_sz) != 0) {
    sq_table_free(t);
    return -1;
  }
  int n = sq_table_rows(t);
  s->t = malloc(sizeof(double) * 6 * (size_t)(n > 0 ? n : 1));
  if (!s->t) {
    sq_table_free(t);
    snprintf(err, err_sz, "%s: out of memory", path);
    return -1;
  }
  s->travel = s->t + n, s->F = s->travel + n, s->W = s->F + n, s->eng = s->W + n;
  s->anc = s->eng + n;
  double x0 = NAN;
  for (int r = 0; r < n; r++) {
    double tt = sq_table_value(t, r, c[0]), x = sq_table_value(t, r, c[1]);
    if (tt < release) continue; /* the lowering: no travel yet */
    if (!isfinite(x0)) x0 = x;
    int k = s->n++;
    s->t[k] = tt;
    s->travel[k] = sign * (x - x0);
    s->F[k] = sq_table_value(t, r, c[2]);
    s->W[k] = sq_table_value(t, r, c[3]);
    s->eng[k] = sq_table_value(t, r, c[4]);
    s->anc[k] = sq_table_value(t, r, c[5]);
  }
  sq_table_free(t);
  return 0;
}

/* The page: a head for title and legend, then two panels. */
#define HEAD 130
#define LEFT 130
#define RIGHT 30
#define PANEL 330
#define GAP 70
#define PAGE_W 900
#define PAGE_H (HEAD + 2 * PANEL + GAP + 90)

static void panel(const BellyFig *f, int which, double top_px) {
  double H = PAGE_H, x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int i = 0; i < f->ns; i++) {
    const BellySeries *s = &f->s[i];
    fig_range(s->travel, s->n, &x0, &x1);
    if (which == 0) {
      fig_range(s->F, s->n, &y0, &y1);
      fig_range(s->W, s->n, &y0, &y1);
    } else {
      fig_range(s->eng, s->n, &y0, &y1);
      fig_range(s->anc, s->n, &y0, &y1);
    }
  }
  if (!(x1 > x0)) x0 = 0.0, x1 = 1.0;
  if (which == 1) y0 = 0.0, y1 = fmax(y1 + 1.0, 2.0);
  fig_pad(&x0, &x1, 0.02);
  if (which == 0) fig_pad(&y0, &y1, 0.08);
  fig_viewport(LEFT / (double)PAGE_W, 1.0 - RIGHT / (double)PAGE_W, 1.0 - (top_px + PANEL) / H,
               1.0 - top_px / H);
  fig_window(x0, x1, y0, y1);
  fig_box(which == 1 ? "body travel since the drive started (mm)" : "",
          which == 0 ? "force on the scales (N)" : "scales (count)", "");
  for (int i = 0; i < f->ns; i++) {
    const BellySeries *s = &f->s[i];
    int c = f->ns > 1 ? fig_series_color[i] : FIG_BLUE;
    if (which == 0) {
      fig_line(s->travel, s->F, s->n, c, 1, 1.5);
      fig_line(s->travel, s->W, s->n, f->ns > 1 ? c : FIG_VERMILLION, 2, 1.0);
    } else {
      fig_line(s->travel, s->eng, s->n, c, 1, 1.5);
      fig_line(s->travel, s->anc, s->n, f->ns > 1 ? c : FIG_VERMILLION, 2, 1.0);
    }
  }
}

static void draw_belly_page(void *vp) {
  const BellyFig *f = vp;
  fig_next(0);
  /* the legend: one entry per run (solid: resisting / engaged, dashed:
   * normal / anchored), or the four meanings for a single run */
  const char *text[2 * BELLY_MAXSER];
  int color[2 * BELLY_MAXSER], style[2 * BELLY_MAXSER], n = 0;
  if (f->ns == 1) {
    static const char *const one[2] = {"resisting F, engaged scales (solid)",
                                       "normal W, anchored scales (dashed)"};
    for (int i = 0; i < 2; i++) {
      text[n] = one[i];
      color[n] = i ? FIG_VERMILLION : FIG_BLUE;
      style[n++] = i ? 2 : 1;
    }
  } else {
    for (int i = 0; i < f->ns; i++) {
      text[n] = f->s[i].label;
      color[n] = fig_series_color[i];
      style[n++] = 1;
    }
  }
  fig_viewport(LEFT / (double)PAGE_W, 1.0 - RIGHT / (double)PAGE_W,
               1.0 - (HEAD + PANEL) / (double)PAGE_H, 1.0 - HEAD / (double)PAGE_H);
  fig_window(0, 1, 0, 1);
  const char *symbol[2 * BELLY_MAXSER] = {NULL};
  double lh = fig_legend(n, text, color, style, symbol, FIG_ABOVE);
  fig_title(f->ns > 1 ? "Belly runs: resisting force (solid), normal load (dashed)"
                      : "Belly on the surface: the surface's forces on the scales",
            lh + 1.0);
  panel(f, 0, HEAD);
  panel(f, 1, HEAD + PANEL + GAP);
}

int plot_belly(const char *dir, char labels[][128], char paths[][4096], int n, int quiet) {
  BellyFig f;
  memset(&f, 0, sizeof f);
  char err[8192];
  int rc = -1;
  for (int i = 0; i < n && f.ns < BELLY_MAXSER; i++)
    if (series_read(paths[i], labels[i], &f.s[f.ns], err, sizeof err) == 0) {
      f.ns++;
    } else {
      cli_figure_error(err);
      goto out;
    }
  if (fig_write(dir, "belly", PAGE_W, PAGE_H, draw_belly_page, &f, err, sizeof err) != 0) {
    cli_figure_error(err);
    goto out;
  }
  if (!quiet) cli_err("figure: %s/belly.png, .svg, .pdf\n", dir);
  rc = 1;
out:
  for (int i = 0; i < f.ns; i++) series_free(&f.s[i]);
  return rc;
}

/* ---- the belly on the surface ------------------------------------------ */

typedef struct {
  sqTable *fr;
  int c[5];          /* t_s, body, node, x_mm, y_mm */
  int nsel;
  int lo[16], hi[16]; /* rows of each chosen frame */
  double times[16], travel[16];
  double box[4];     /* x0 x1 y0 y1 */
} BellyFrames;

#define FR_W 1200
#define FR_LEFT 130
#define FR_PANEL 170
#define FR_GAP 135
#define FR_TOP 70
#define FR_BOTTOM 100

static int frames_page_h(int n) { return FR_TOP + n * FR_PANEL + (n - 1) * FR_GAP + FR_BOTTOM; }

static void draw_frames_belly(void *vp) {
  const BellyFrames *f = vp;
  fig_next(0);
  double H = frames_page_h(f->nsel), W = FR_W;
  /* how much the heights are stretched against the lengths */
  double stretch = (FR_PANEL / (f->box[3] - f->box[2])) / ((W - FR_LEFT - RIGHT) / (f->box[1] - f->box[0]));
  for (int i = 0; i < f->nsel; i++) {
    double top = FR_TOP + i * (FR_PANEL + FR_GAP);
    fig_viewport(FR_LEFT / W, 1.0 - RIGHT / W, 1.0 - (top + FR_PANEL) / H, 1.0 - top / H);
    fig_window(f->box[0], f->box[1], f->box[2], f->box[3]);
    char title[200];
    int n = snprintf(title, sizeof title, "t = %.1f ms, travel %.2f mm", 1e3 * f->times[i],
                     f->travel[i]);
    if (i == 0 && fabs(stretch - 1.0) > 0.05 && n > 0)
      snprintf(title + n, sizeof title - (size_t)n, "   (heights drawn %.3g x their scale)", stretch);
    fig_box(i == f->nsel - 1 ? "x along the surface (mm)" : "", "y (mm)", title);
    /* chains start at node 0; the scales' base nodes mark the belly line */
    double x[SQ_MAX_SEGMENTS + 1], y[SQ_MAX_SEGMENTS + 1], bx[2048], by[2048];
    int nb = 0, r = f->lo[i];
    while (r < f->hi[i]) {
      const char *b = sq_table_text(f->fr, r, f->c[1]);
      int k = 0;
      do {
        x[k] = sq_table_value(f->fr, r, f->c[3]);
        y[k] = sq_table_value(f->fr, r, f->c[4]);
        k++;
        r++;
      } while (r < f->hi[i] && k <= SQ_MAX_SEGMENTS && sq_table_value(f->fr, r, f->c[2]) > 0);
      int floor = !strcmp(b, "floor");
      int color = !strcmp(b, "scale") ? FIG_BLUE : !strcmp(b, "pillar") ? FIG_GREEN : FIG_GREY;
      if (floor) { /* a long rigid floor: only the part in view */
        double fx[2] = {f->box[0], f->box[1]}, fy[2] = {y[0], y[0]};
        fig_line(fx, fy, 2, color, 1, 2.0);
      } else {
        fig_line(x, y, k, color, 1, 1.5);
      }
      if (!strcmp(b, "scale") && nb < 2048) {
        bx[nb] = x[0];
        by[nb++] = y[0];
      }
    }
    if (nb > 1) fig_line(bx, by, nb, FIG_BLACK, 1, 3.0);
  }
}

/* frames.csv, and where each frame starts: *ft the nft frame times, *fs
 * the first row of each (fs[nft] = the row count). */
static int frames_index(const char *dir, BellyFrames *f, double **ft, int **fs, int *nft, char *err,
                        size_t err_sz) {
  memset(f, 0, sizeof *f);
  *ft = NULL, *fs = NULL, *nft = 0;
  char p[4096];
  snprintf(p, sizeof p, "%s/frames.csv", dir);
  if (cli_table_read(p, &f->fr, err, err_sz) != 0) return -1;
  static const char *const nf[5] = {"t_s", "body", "node", "x_mm", "y_mm"};
  if (cli_table_require(f->fr, nf, f->c, 5, err, err_sz) != 0 ||
      cli_table_numbers(f->fr, (const int[]){f->c[0], f->c[2], f->c[3], f->c[4]}, 4, err, err_sz) != 0)
    return -1;
  return cli_frames_index(f->fr, f->c[0], p, ft, fs, nft, err, err_sz);
}

/* The body's travel at the row of the series nearest t (mm). */
static double travel_at(const BellySeries *s, double t) {
  double v = 0.0;
  for (int r = 0; r < s->n; r++)
    if (r == 0 || !cli_nearer(s->t[r - 1], s->t[r], t)) v = s->travel[r];
  return v;
}

/* The box of f's panels: the scales over the rows [lo[i], hi[i]) of n
 * frames, the floor to their top. */
static void scales_box(BellyFrames *f, const int *lo, const int *hi, int n) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = 0.0, y1 = -INFINITY;
  for (int i = 0; i < n; i++)
    for (int r = lo[i]; r < hi[i]; r++) {
      if (strcmp(sq_table_text(f->fr, r, f->c[1]), "scale") != 0) continue;
      double x = sq_table_value(f->fr, r, f->c[3]), y = sq_table_value(f->fr, r, f->c[4]);
      fig_range(&x, 1, &x0, &x1);
      fig_range(&y, 1, &y0, &y1);
    }
  if (!isfinite(x0)) x0 = -10, x1 = 10, y1 = 5;
  fig_pad(&x0, &x1, 0.03);
  y1 += 0.1 * (y1 - y0) + 0.2;
  y0 -= 0.3;
  f->box[0] = x0, f->box[1] = x1, f->box[2] = y0, f->box[3] = y1;
}

/* The frames of frames.csv nearest the times t (n of them), and the box. */
static int belly_frames_load(const char *dir, BellyFrames *f, const double *t, int n,
                             const BellySeries *s, char *err, size_t err_sz) {
  double *ft;
  int *fs, nft;
  if (frames_index(dir, f, &ft, &fs, &nft, err, err_sz) != 0) {
    free(ft);
    free(fs);
    return -1;
  }
  for (int i = 0; i < n && f->nsel < 16; i++) {
    int best = 0;
    for (int k = 1; k < nft; k++)
      if (cli_nearer(ft[k], ft[best], t[i])) best = k;
    int dup = 0;
    for (int j = 0; j < f->nsel; j++) dup |= f->lo[j] == fs[best];
    if (dup) continue;
    f->lo[f->nsel] = fs[best];
    f->hi[f->nsel] = fs[best + 1];
    f->times[f->nsel] = ft[best];
    f->travel[f->nsel] = travel_at(s, ft[best]);
    f->nsel++;
  }
  free(ft);
  free(fs);
  scales_box(f, f->lo, f->hi, f->nsel);
  return 0;
}

/* ---- the belly as an animation (squama animate) ---------------------- */

struct BellyAnim {
  BellyFrames f;
  BellySeries s;
  double *ft;
  int *fs, nft;
};

BellyAnim *belly_anim_open(const char *dir, int *nframes, int *w, int *h, char *err, size_t err_sz) {
  BellyAnim *a = calloc(1, sizeof *a);
  if (!a) {
    snprintf(err, err_sz, "out of memory");
    return NULL;
  }
  if (series_read(dir, "", &a->s, err, err_sz) != 0 ||
      frames_index(dir, &a->f, &a->ft, &a->fs, &a->nft, err, err_sz) != 0) {
    belly_anim_close(a);
    return NULL;
  }
  /* one box for every frame, so the surface stays put */
  int all_lo = 0, all_hi = a->fs[a->nft];
  scales_box(&a->f, &all_lo, &all_hi, 1);
  *nframes = a->nft;
  *w = FR_W;
  *h = frames_page_h(1);
  return a;
}

void belly_anim_select(BellyAnim *a, int k) {
  a->f.nsel = 1;
  a->f.lo[0] = a->fs[k];
  a->f.hi[0] = a->fs[k + 1];
  a->f.times[0] = a->ft[k];
  a->f.travel[0] = travel_at(&a->s, a->ft[k]);
}

void belly_anim_draw(void *vp) { draw_frames_belly(&((BellyAnim *)vp)->f); }

void belly_anim_close(BellyAnim *a) {
  if (!a) return;
  sq_table_free(a->f.fr);
  series_free(&a->s);
  free(a->ft);
  free(a->fs);
  free(a);
}

int draw_belly(const char *dir, const double *t, int n, const char *name, int quiet) {
  char err[8192];
  BellySeries s;
  BellyFrames f;
  memset(&f, 0, sizeof f);
  int rc = EXIT_INPUT;
  if (series_read(dir, "", &s, err, sizeof err) != 0) {
    cli_err("%s: %s\n", cli_prefix(), err);
    return EXIT_INPUT;
  }
  double at[16];
  int na = 0;
  if (n > 0) {
    for (int i = 0; i < n && i < 16; i++) at[na++] = t[i];
  } else if (s.n > 0) {
    /* the drive's start, the most scales engaged, the peak resisting
     * force, the end */
    int ke = 0, kf = 0;
    for (int r = 1; r < s.n; r++) {
      if (s.eng[r] > s.eng[ke]) ke = r;
      if (s.F[r] > s.F[kf]) kf = r;
    }
    at[na++] = s.t[0];
    if (ke < kf) {
      at[na++] = s.t[ke];
      at[na++] = s.t[kf];
    } else {
      at[na++] = s.t[kf];
      at[na++] = s.t[ke];
    }
    at[na++] = s.t[s.n - 1];
  }
  if (na == 0) {
    rc = n < 0 ? EXIT_OK : EXIT_INPUT;
    if (n >= 0)
      cli_err("%s: %s: the drive never started; give --at\n", cli_prefix(),
              dir);
    goto out;
  }
  if (belly_frames_load(dir, &f, at, na, &s, err, sizeof err) != 0) {
    cli_err("%s: %s\n", cli_prefix(), err);
    goto out;
  }
  if (fig_write(dir, name, FR_W, frames_page_h(f.nsel), draw_frames_belly, &f, err, sizeof err) != 0) {
    cli_err("%s: %s\n", cli_prefix(), err);
    rc = EXIT_RUNTIME;
    goto out;
  }
  if (!quiet) {
    cli_err("figure: %s/%s.png, .svg, .pdf at t =", dir, name);
    for (int i = 0; i < f.nsel; i++) cli_err(" %.6g", f.times[i]);
    cli_err(" s\n");
  }
  rc = EXIT_OK;
out:
  sq_table_free(f.fr);
  series_free(&s);
  return rc;
}
