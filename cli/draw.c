/*
 * draw.c: the bodies of a run as the paper's Fig. 4 shows them, from
 * frames.csv (every body's nodes at each frame time) and timeseries.csv
 * (the contact force and where it acts), to scale, with the force the
 * scale exerts on the pillar as an arrow; and the whole run as an
 * animation (PNG frames joined by ffmpeg).
 */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define MAXBODY 8

typedef struct {
  sqTable *fr, *ts;
  int f_t, f_body, f_x, f_y;
  int s_t, s_F, s_W, s_cs, s_nc;
  double *times; /* distinct frame times */
  int *start;    /* first row of each frame, and one past the last */
  int nframes;
  double box[4]; /* x0 x1 y0 y1, for every panel */
  double arrow_mm_per_N;
  const int *sel; /* frames drawn */
  int nsel;
  char target[32];
} Frames;

static void frames_free(Frames *f) {
  sq_table_free(f->fr);
  sq_table_free(f->ts);
  free(f->times);
  free(f->start);
}

static int body_color(const char *b) {
  if (strcmp(b, "scale") == 0) return FIG_BLUE;
  if (strcmp(b, "pillar") == 0) return FIG_GREEN;
  if (strcmp(b, "glass_arm") == 0) return FIG_SKY;
  if (strcmp(b, "load_cell_arm") == 0) return FIG_ORANGE;
  return FIG_GREY;
}

/* timeseries row nearest to t */
static int ts_row(const Frames *f, double t) {
  int best = -1;
  for (int r = 0; r < sq_table_rows(f->ts); r++) {
    double tr = sq_table_value(f->ts, r, f->s_t);
    if (isfinite(tr) && (best < 0 || cli_nearer(tr, sq_table_value(f->ts, best, f->s_t), t))) best = r;
  }
  return best;
}

/* the point at arc length s along the target body's nodes in frame k */
static int target_point(const Frames *f, int k, double s, double *px, double *py) {
  double acc = 0, lx = NAN, ly = NAN;
  for (int r = f->start[k]; r < f->start[k + 1]; r++) {
    if (strcmp(sq_table_text(f->fr, r, f->f_body), f->target) != 0) continue;
    double x = sq_table_value(f->fr, r, f->f_x), y = sq_table_value(f->fr, r, f->f_y);
    if (isfinite(lx)) {
      double l = hypot(x - lx, y - ly);
      if (acc + l >= s && l > 0) {
        double u = (s - acc) / l;
        *px = lx + u * (x - lx);
        *py = ly + u * (y - ly);
        return 0;
      }
      acc += l;
    }
    lx = x, ly = y;
  }
  if (isfinite(lx)) {
    *px = lx, *py = ly;
    return 0;
  }
  return -1;
}

/* the page: n panels in a row, each 400 px wide and as high as the box's
 * aspect wants, so that the drawing is to scale */
#define PANEL_W 400
#define PANEL_GAP 110
#define PAGE_L 120
#define PAGE_B 120
#define PAGE_T 60
static int panel_h(const Frames *f) {
  double h = PANEL_W * (f->box[3] - f->box[2]) / (f->box[1] - f->box[0]);
  return h < 150 ? 150 : h > 520 ? 520 : (int)h;
}
static int page_w(int n) { return PAGE_L + n * PANEL_W + (n - 1) * PANEL_GAP + 30; }
static int page_h(const Frames *f) { return PAGE_B + panel_h(f) + PAGE_T; }

static void draw_panel(const Frames *f, int k, int i, int n) {
  double W = page_w(n), H = page_h(f);
  double px0 = PAGE_L + i * (PANEL_W + PANEL_GAP);
  fig_viewport(px0 / W, (px0 + PANEL_W) / W, PAGE_B / H, (PAGE_B + panel_h(f)) / H);
  /* the window keeps the box's aspect inside the clamped panel */
  double bx = f->box[1] - f->box[0], by = f->box[3] - f->box[2], ph = panel_h(f);
  double x0 = f->box[0], x1 = f->box[1], y0 = f->box[2], y1 = f->box[3];
  if (by / bx > ph / PANEL_W) { /* too tall: widen x */
    double w = by * PANEL_W / ph, c = 0.5 * (x0 + x1);
    x0 = c - 0.5 * w, x1 = c + 0.5 * w;
  } else { /* too wide: heighten y */
    double h = bx * ph / PANEL_W;
    y1 = y0 + h;
  }
  fig_window(x0, x1, y0, y1);
  int labels = i == 0;
  char title[64];
  snprintf(title, sizeof title, "t = %.2f ms", 1e3 * f->times[k]);
  fig_box("x (mm)", labels ? "y (mm)" : "", title);
  /* bodies: consecutive rows of one name form its chain */
  int r = f->start[k];
  while (r < f->start[k + 1]) {
    const char *b = sq_table_text(f->fr, r, f->f_body);
    int e = r;
    while (e < f->start[k + 1] && strcmp(sq_table_text(f->fr, e, f->f_body), b) == 0) e++;
    double x[512], y[512];
    int n = 0;
    for (int q = r; q < e && n < 512; q++, n++) {
      x[n] = sq_table_value(f->fr, q, f->f_x);
      y[n] = sq_table_value(f->fr, q, f->f_y);
    }
    int c = body_color(b);
    fig_line(x, y, n, c, 1, strcmp(b, "floor") == 0 ? 4.0 : 3.0);
    if (strcmp(b, "floor") != 0) fig_points(x, y, n, FIG_BLACK, FIG_DOT);
    r = e;
  }
  /* the contact force on the target, at its contact point */
  int row = ts_row(f, f->times[k]);
  if (row >= 0 && sq_table_value(f->ts, row, f->s_nc) > 0) {
    double F = sq_table_value(f->ts, row, f->s_F), W = sq_table_value(f->ts, row, f->s_W);
    double s = sq_table_value(f->ts, row, f->s_cs), px, py;
    if (!isfinite(W)) W = 0;
    if (isfinite(F) && isfinite(s) && target_point(f, k, s, &px, &py) == 0) {
      fig_arrow(px, py, F * f->arrow_mm_per_N, W * f->arrow_mm_per_N, FIG_VERMILLION);
      char lab[64]; /* the horizontal force, as the paper's Fig. 4 gives it (and Fig. 5's F) */
      snprintf(lab, sizeof lab, "F = %.3f N", F);
      fig_text(px + F * f->arrow_mm_per_N, py + W * f->arrow_mm_per_N + 0.06 * (y1 - y0), lab,
               FIG_VERMILLION, F >= 0 ? 0.0 : 1.0);
    }
  }
}

/* the text's height: a 1570 x 330 page's default, on every page (a taller
 * or wider one would put the height axis's label past the left edge) */
#define TEXT_PX 19.0

static void draw_fig4(void *vp) {
  const Frames *f = vp;
  fig_next(0);
  fig_char_px(TEXT_PX, page_w(f->nsel));
  for (int i = 0; i < f->nsel; i++) draw_panel(f, f->sel[i], i, f->nsel);
  char note[160];
  snprintf(note, sizeof note, "to scale; arrow: the contact force on the %s, 1 mm = %.3g N",
           strcmp(f->target, "pillar") == 0 ? "pillar" : "arm", 1.0 / f->arrow_mm_per_N);
  fig_viewport(0, 1, 0, 1);
  fig_window(0, 1, 0, 1);
  fig_char_px(0.8 * TEXT_PX, page_w(f->nsel));
  fig_text(0.5, 12.0 / page_h(f), note, FIG_BLACK, 0.5);
  fig_char_px(TEXT_PX, page_w(f->nsel));
}

static void draw_one(void *vp) {
  const Frames *f = vp;
  fig_next(0);
  fig_char_px(TEXT_PX, page_w(1));
  draw_panel(f, f->sel[0], 0, 1);
}

static int frames_load(const char *dir, Frames *f, char *err, size_t err_sz) {
  memset(f, 0, sizeof *f);
  char p[4096];
  snprintf(p, sizeof p, "%s/frames.csv", dir);
  if (cli_table_read(p, &f->fr, err, err_sz) != 0) return -1;
  static const char *const nf[4] = {"t_s", "body", "x_mm", "y_mm"};
  int c[5];
  if (cli_table_require(f->fr, nf, c, 4, err, err_sz) != 0 ||
      cli_table_numbers(f->fr, (const int[]){c[0], c[2], c[3]}, 3, err, err_sz) != 0)
    return -1;
  f->f_t = c[0], f->f_body = c[1], f->f_x = c[2], f->f_y = c[3];
  snprintf(p, sizeof p, "%s/timeseries.csv", dir);
  if (cli_table_read(p, &f->ts, err, err_sz) != 0) return -1;
  static const char *const ns[5] = {"t_s", "F_N", "W_N", "contact_s_mm", "n_contacts"};
  if (cli_table_require(f->ts, ns, c, 5, err, err_sz) != 0 ||
      cli_table_numbers(f->ts, c, 5, err, err_sz) != 0)
    return -1;
  f->s_t = c[0], f->s_F = c[1], f->s_W = c[2], f->s_cs = c[3], f->s_nc = c[4];
  snprintf(p, sizeof p, "%s/frames.csv", dir);
  if (cli_frames_index(f->fr, f->f_t, p, &f->times, &f->start, &f->nframes, err, err_sz) != 0)
    return -1;
  int have_scale = 0, have_pillar = 0;
  for (int r = 0; r < sq_table_rows(f->fr); r++) {
    const char *b = sq_table_text(f->fr, r, f->f_body);
    have_scale |= strcmp(b, "scale") == 0;
    have_pillar |= strcmp(b, "pillar") == 0;
  }
  snprintf(f->target, sizeof f->target, "%s", have_scale && !have_pillar ? "load_cell_arm" : "pillar");
  /* one box for every panel: every body but the floor, over all frames */
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int r = 0; r < sq_table_rows(f->fr); r++) {
    if (strcmp(sq_table_text(f->fr, r, f->f_body), "floor") == 0) continue;
    double x = sq_table_value(f->fr, r, f->f_x), y = sq_table_value(f->fr, r, f->f_y);
    fig_range(&x, 1, &x0, &x1);
    fig_range(&y, 1, &y0, &y1);
  }
  if (y0 > 0) y0 = 0; /* show the floor */
  fig_pad(&x0, &x1, 0.08);
  fig_pad(&y0, &y1, 0.08);
  f->box[0] = x0, f->box[1] = x1, f->box[2] = y0, f->box[3] = y1;
  double Fmax = 0;
  for (int r = 0; r < sq_table_rows(f->ts); r++) {
    double F = hypot(sq_table_value(f->ts, r, f->s_F), sq_table_value(f->ts, r, f->s_W));
    if (isfinite(F) && F > Fmax) Fmax = F;
  }
  double size = fmin(x1 - x0, y1 - y0);
  f->arrow_mm_per_N = Fmax > 0 ? 0.3 * size / Fmax : 1.0;
  f->box[1] += 0.9 * size; /* room for the arrow and its label */
  return 0;
}

static int nearest_frame(const Frames *f, double t) {
  int best = 0;
  for (int k = 1; k < f->nframes; k++)
    if (cli_nearer(f->times[k], f->times[best], t)) best = k;
  return best;
}

int draw_frames(const char *dir, const double *t, int n, const char *name, int quiet) {
  if (cli_dir_kind(dir) == CLI_KIND_BELLY) /* the belly on the surface */
    return draw_belly(dir, t, n, strcmp(name, "fig4") == 0 ? "belly_frames" : name, quiet);
  Frames f;
  char err[8192];
  int sel[16];
  int rc = EXIT_INPUT;
  if (frames_load(dir, &f, err, sizeof err) != 0) {
    cli_err("%s: %s\n", cli_prefix(), err);
    goto out;
  }
  int ns = 0;
  if (n > 0) {
    for (int i = 0; i < n && i < 16; i++) sel[ns++] = nearest_frame(&f, t[i]);
  } else {
    /* first contact, deepest engagement (lowest contact along the target),
     * last contact */
    double tf = NAN, tl = NAN, td = NAN, smin = INFINITY;
    for (int r = 0; r < sq_table_rows(f.ts); r++) {
      if (!(sq_table_value(f.ts, r, f.s_nc) > 0)) continue;
      double tt = sq_table_value(f.ts, r, f.s_t), s = sq_table_value(f.ts, r, f.s_cs);
      if (!isfinite(tf)) tf = tt;
      tl = tt;
      if (isfinite(s) && s < smin) smin = s, td = tt;
    }
    if (!isfinite(tf)) {
      if (n < 0) { /* a command's own figures: nothing to show */
        rc = EXIT_OK;
        goto out;
      }
      cli_err("%s: %s: the bodies never touch; give the times with --at\n", cli_prefix(), dir);
      goto out;
    }
    if (!isfinite(td)) td = 0.5 * (tf + tl);
    sel[0] = nearest_frame(&f, tf), sel[1] = nearest_frame(&f, td), sel[2] = nearest_frame(&f, tl);
    /* a contact that never slides down has its deepest point at the start:
     * show the middle of the engagement instead, and no frame twice */
    if (sel[1] == sel[0] || sel[1] == sel[2]) sel[1] = nearest_frame(&f, 0.5 * (tf + tl));
    ns = 1;
    for (int i = 1; i < 3; i++)
      if (sel[i] != sel[ns - 1]) sel[ns++] = sel[i];
  }
  f.sel = sel;
  f.nsel = ns;
  if (fig_write(dir, name, page_w(ns), page_h(&f), draw_fig4, &f, err, sizeof err) != 0) {
    cli_err("%s: %s\n", cli_prefix(), err);
    rc = EXIT_RUNTIME;
    goto out;
  }
  if (!quiet) {
    cli_err("figure: %s/%s.png, .svg, .pdf at t =", dir, name);
    for (int i = 0; i < ns; i++) cli_err(" %.6g", f.times[sel[i]]);
    cli_err(" s\n");
  }
  rc = EXIT_OK;
out:
  frames_free(&f);
  return rc;
}

static void progress_bar(const char *what, int done, int total) {
  if (isatty(2)) {
    int w = 30, k = total ? w * done / total : w;
    cli_progress_line("  %s [%.*s%*s] %d/%d", what, k, "##############################", w - k, "",
                      done, total);
    if (done == total) cli_progress_done();
  } else if (done == total || done % 50 == 0) {
    cli_err("  %s: %d/%d frames\n", what, done, total);
  }
}

/* is prog an executable on PATH? */
static int on_path(const char *prog) {
  const char *path = getenv("PATH");
  if (!path) return 0;
  char buf[4096];
  const char *p = path;
  while (*p) {
    const char *e = strchr(p, ':');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    snprintf(buf, sizeof buf, "%.*s/%s", (int)n, p, prog);
    if (n > 0 && access(buf, X_OK) == 0) return 1;
    if (!e) break;
    p = e + 1;
  }
  return 0;
}

/* argv run in the folder cwd (NULL: this one); its exit status, or -1. */
static int run_prog(char *const argv[], const char *cwd) {
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (cwd && chdir(cwd) != 0) _exit(126);
    execvp(argv[0], argv);
    _exit(127);
  }
  int st;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* What animate draws: nframes frames on w x h pages; select(ctx, k) makes
 * frame k the one draw(ctx) draws. */
typedef struct {
  int nframes, w, h;
  void (*select)(void *ctx, int k);
  void (*draw)(void *ctx);
  void *ctx;
} AnimSource;

/* One scale's frames, one at a time (f first: draw_one reads the Frames). */
typedef struct {
  Frames f;
  int sel[1];
} ScaleAnim;

static void scale_select(void *ctx, int k) { ((ScaleAnim *)ctx)->sel[0] = k; }

static void belly_select(void *ctx, int k) { belly_anim_select(ctx, k); }

/* Frames 0..n-1 of the folder removed, and the folder if that empties it. */
static void remove_frames(const char *fdir, int n) {
  for (int i = 0; i < n; i++) {
    char p[4200];
    snprintf(p, sizeof p, "%s/frame_%05d.png", fdir, i);
    remove(p);
  }
  rmdir(fdir);
}

/* The frames of src (at most max_frames, evenly spaced) as PNGs, joined by
 * ffmpeg into DIR/NAME.mp4 (.gif); an exit status. */
static int animate_source(const char *dir, const char *name_out, const AnimSource *src, double fps,
                          int max_frames, int gif, int quiet) {
  char err[8192];
  int rc = EXIT_INPUT;
  int have_ffmpeg = on_path("ffmpeg");
  char fdir[4096];
  snprintf(fdir, sizeof fdir, "%s/animation_frames", dir);
  if (out_mkdir_p(fdir) != 0) {
    cli_err("squama animate: cannot create %s\n", fdir);
    return EXIT_RUNTIME;
  }
  int n = src->nframes < max_frames ? src->nframes : max_frames;
  for (int i = n;; i++) { /* frames of an earlier, longer animation would join this one */
    char p[4200];
    snprintf(p, sizeof p, "%s/frame_%05d.png", fdir, i);
    if (remove(p) != 0) break;
  }
  cli_signals_catch();
  for (int i = 0; i < n; i++) {
    if (cli_interrupted) {
      cli_progress_done();
      cli_err("squama animate: interrupted after %d of %d frames\n", i, n);
      remove_frames(fdir, i); /* a part of the frames is nothing to keep */
      rc = EXIT_RUNTIME;
      goto out;
    }
    src->select(src->ctx, n > 1 ? (int)((long)i * (src->nframes - 1) / (n - 1)) : 0);
    char name[64];
    snprintf(name, sizeof name, "frame_%05d", i);
    if (fig_write_png(fdir, name, src->w, src->h, src->draw, src->ctx, err, sizeof err) != 0) {
      cli_progress_done();
      cli_err("squama animate: %s\n", err);
      remove_frames(fdir, i);
      rc = EXIT_RUNTIME;
      goto out;
    }
    if (!quiet) progress_bar("animate", i + 1, n);
  }
  if (!have_ffmpeg) {
    cli_err(
            "squama animate: ffmpeg was not found on PATH, so no animation was made; the %d "
            "frames are in %s/frame_NNNNN.png. Install it (apt-get install ffmpeg) and run "
            "squama animate again.\n",
            n, fdir);
    rc = EXIT_RUNTIME;
    goto out;
  }
  {
    char rate[32], in[] = "frame_%05d.png", tmp[4200], rel[256], dst[4200];
    snprintf(rate, sizeof rate, "%g", fps);
    const char *ext = gif ? "gif" : "mp4";
    /* ffmpeg runs in the frames' folder with names relative to it: the
     * run folder's own name (a '%', a ':' that ffmpeg reads as a protocol)
     * never reaches its command line */
    snprintf(rel, sizeof rel, "../.%s.tmp.%ld.%s", name_out, (long)getpid(), ext);
    snprintf(tmp, sizeof tmp, "%s/.%s.tmp.%ld.%s", dir, name_out, (long)getpid(), ext);
    snprintf(dst, sizeof dst, "%s/%s.%s", dir, name_out, ext);
    char *mp4[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i", in,
                   "-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2",
                   rel, NULL};
    char *gf[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i", in, "-vf",
                  "split[a][b];[a]palettegen[p];[b][p]paletteuse", "-loop", "0", rel, NULL};
    int st = run_prog(gif ? gf : mp4, fdir);
    if (st != 0 || rename(tmp, dst) != 0) {
      remove(tmp);
      cli_err("squama animate: ffmpeg failed (status %d); the frames are in %s\n", st, fdir);
      rc = EXIT_RUNTIME;
      goto out;
    }
    if (!quiet) cli_err("animation: %s (%d frames at %g frames/s)\n", dst, n, fps);
    remove_frames(fdir, n); /* the frames were a means */
    rc = EXIT_OK;
  }
out:
  cli_signals_release();
  return rc;
}

int animate_frames(const char *dir, double fps, int max_frames, int gif, int quiet) {
  char err[8192];
  if (cli_dir_kind(dir) == CLI_KIND_BELLY) { /* the belly on the surface */
    AnimSource src = {0, 0, 0, belly_select, belly_anim_draw, NULL};
    BellyAnim *a = belly_anim_open(dir, &src.nframes, &src.w, &src.h, err, sizeof err);
    if (!a) {
      cli_err("squama animate: %s\n", err);
      return EXIT_INPUT;
    }
    src.ctx = a;
    int rc = animate_source(dir, "belly", &src, fps, max_frames, gif, quiet);
    belly_anim_close(a);
    return rc;
  }
  ScaleAnim a;
  if (frames_load(dir, &a.f, err, sizeof err) != 0) {
    cli_err("squama animate: %s\n", err);
    frames_free(&a.f);
    return EXIT_INPUT;
  }
  a.sel[0] = 0;
  a.f.sel = a.sel;
  a.f.nsel = 1;
  AnimSource src = {a.f.nframes, page_w(1), page_h(&a.f), scale_select, draw_one, &a};
  int rc = animate_source(dir, "engagement", &src, fps, max_frames, gif, quiet);
  frames_free(&a.f);
  return rc;
}
