/*
 * study_belly.c: the report's belly studies (`squama reproduce`), both made
 * of `squama sweep` runs over belly run files (docs/model.md#the-belly):
 *   belly_wall   section 4 by simulation: the fewest active scales that
 *                hold a 0.73 kg snake on a vertical array of pillars,
 *                beside scales-needed's arithmetic;
 *   anisotropy   mu_eff backward over forward, for active and passive
 *                scales, over the pillars' pitch and height (a map).
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Sweep FILE (in the examples) into DIR/SUB without figures, with the
 * NULL-ended --set values `sets` (may be NULL).  Returns an exit status. */
static int sweep_into(const char *dir, const char *sub, const char *file, const char *const *sets,
                      char *out, size_t out_sz, char **argv) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", examples_dir(), file);
  snprintf(out, out_sz, "%s/%s", dir, sub);
  if (out_mkdir_p(out) != 0) {
    cli_err("squama reproduce: cannot create %s: %s\n", out, out_reason());
    return EXIT_RUNTIME;
  }
  char *av[24] = {argv[0], "sweep", path, "--out", out, "--quiet", "--no-figures"};
  int ac = 7;
  for (int i = 0; sets && sets[i] && ac + 2 < 24; i++) {
    av[ac++] = "--set";
    av[ac++] = (char *)sets[i];
  }
  av[ac] = NULL;
  return cmd_sweep(ac, av);
}

/* A sweep.csv read whole, with the columns asked for (-1 if absent). */
static sqTable *sweep_table(const char out[4200], const char *const *names, int *cols, int n) {
  char csv[4300], err[1024];
  snprintf(csv, sizeof csv, "%s/sweep.csv", out);
  sqTable *t;
  if (cli_table_read(csv, &t, err, sizeof err) != 0) {
    cli_err("squama reproduce: %s\n", err);
    return NULL;
  }
  for (int i = 0; i < n; i++) cols[i] = sq_table_column(t, names[i]);
  return t;
}

/* A value to two decimals, or - if it has none. */
static const char *num2(char *buf, size_t n, double v) {
  if (isfinite(v))
    snprintf(buf, n, "%.2f", v);
  else
    snprintf(buf, n, "-");
  return buf;
}

int study_belly_wall(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                     char **argv) {
  (void)argc;
  char out[4200];
  static const char *const quick_sets[] = {"run.t_end_s=0.1", NULL};
  int rc = sweep_into(dir, "belly_wall", "belly_scales_sweep.ini", quick ? quick_sets : NULL, out,
                      sizeof out, argv);
  if (rc != EXIT_OK) return rc;
  static const char *const names[] = {"belly.scales", "status", "held", "end_reason",
                                      "max_engaged_scales", "peak_resisting_F_N", "slide_mm"};
  int c[7];
  sqTable *t = sweep_table(out, names, c, 7);
  if (!t) return EXIT_RUNTIME;
  double mass = paper_claim(paper, "section4", "snake1_mass_kg");
  double weight = mass * 9.80665;
  fprintf(md, "A %g kg corn snake (weight %.2f N) on a vertical array of the paper's pillars (4 mm, "
              "10 mm apart), its belly line held 4.6 mm above the surface, each scale active (4 "
              "N mm/rad about a free angle of 14 deg), let go along the wall "
              "(`examples/belly_scales_sweep.ini`%s: `belly_vertical.ini` with the number of "
              "scales swept; a run that slides 30 mm ends `slid`).\n\n"
              "| active scales | held | end | most engaged | peak resisting force (N) | slide (mm) |\n"
              "|---:|---|---|---:|---:|---:|\n",
          mass, weight, quick ? ", 0.1 s (--quick)" : ", 0.2 s");
  int nmin = -1, nmax_fail = 0;
  double peak_at_min = NAN;
  for (int r = 0; r < sq_table_rows(t); r++) {
    int n = (int)sq_table_value(t, r, c[0]);
    const char *status = sq_table_text(t, r, c[1]), *held = sq_table_text(t, r, c[2]);
    int ok = strcmp(status, "ok") == 0, h = ok && strcmp(held, "true") == 0;
    char pk[32], sl[32]; /* rounded as the report's other tables; the CSV has every digit */
    num2(pk, sizeof pk, sq_table_value(t, r, c[5]));
    num2(sl, sizeof sl, sq_table_value(t, r, c[6]));
    fprintf(md, "| %d | %s | %s | %s | %s | %s |\n", n, ok ? held : "-",
            ok ? sq_table_text(t, r, c[3]) : status, sq_table_text(t, r, c[4]), pk, sl);
    if (h && nmin < 0) {
      nmin = n;
      peak_at_min = sq_table_value(t, r, c[5]);
    }
    if (!ok && n > nmax_fail) nmax_fail = n;
  }
  sq_table_free(t);
  /* the arithmetic, with the paper's forces */
  double F[3] = {paper_claim(paper, "engagement", "F_first_frame_N"),
                 paper_claim(paper, "engagement", "F_middle_frame_N"),
                 paper_claim(paper, "engagement", "F_last_frame_N")};
  int need[3];
  for (int i = 0; i < 3; i++) {
    sqScalesNeeded sn;
    if (sq_scales_needed(F[i], mass, 90, 0, &sn) != SQ_OK) return EXIT_INPUT;
    need[i] = sn.scales_needed;
  }
  fprintf(md, "\n| | scales that hold the snake |\n|---|---|\n");
  fprintf(md, "| the paper (section 4) | about %g |\n", paper_claim(paper, "section4", "scales_needed"));
  fprintf(md, "| `scales-needed` with the paper's forces %g, %g, %g N | %d, %d, %d |\n", F[0], F[1],
          F[2], need[0], need[1], need[2]);
  if (nmin > 0)
    fprintf(md, "| simulation: the fewest that held | %d |\n\n", nmin);
  else
    fprintf(md, "| simulation: the fewest that held | none of the counts run held |\n\n");
  if (nmin > 0)
    fprintf(md,
            "Why they differ: the arithmetic divides the weight by the force of a scale *sliding* "
            "along a pillar (the paper's video frames: 0.16-0.5 N). On the wall the simulated "
            "scales do not slide off: with the belly line held 4.6 mm up, an opening scale reaches "
            "down its pillar to the root, where the block stops its tip, and there the pillar "
            "carries whatever the scale brings to it; the contact's stiffness, not friction, bounds "
            "the force (%.1f N over the belly at %d scales, %.1f N a scale, against the %.2f N of "
            "weight a scale then carries). Their catch is a wedge, not the sliding engagement the "
            "paper measured%s. The result depends on that geometry: a belly held higher, or a "
            "scale that cannot open as far, turns back into the sliding case "
            "(`belly_wall/sweep.csv`; `squama run examples/belly_vertical.ini` draws it).\n",
            peak_at_min, nmin, peak_at_min / nmin, weight / nmin,
            nmax_fail > 0 ? "; at fewer scales the jam's force passes what the penalty contact "
                            "can carry (`SQ_ERR_PENETRATION`): the model's limit, not a slide"
                          : "");
  return EXIT_OK;
}

/* ---- anisotropy --------------------------------------------------------- */

#define ANI_MAX 256

typedef struct {
  int n;
  double pitch[ANI_MAX], height[ANI_MAX], free[ANI_MAX], back[ANI_MAX], fwd[ANI_MAX];
} Aniso;

typedef struct {
  const Aniso *a;
  double lo, hi; /* of log2 ratio */
} AniFig;

/* the paper's pillars: 4 mm tall; their pitch is not printed (10 mm here) */
#define PAPER_PITCH_MM 10.0
#define PAPER_HEIGHT_MM 4.0

static double ratio(const Aniso *a, int i) {
  return isfinite(a->back[i]) && isfinite(a->fwd[i]) && a->fwd[i] > 0 && a->back[i] > 0
             ? a->back[i] / a->fwd[i]
             : NAN;
}

/* The cell edges of grid values v (sorted, distinct, n of them). */
static void edges(const double *v, int n, int i, double *e0, double *e1) {
  double d0 = i > 0 ? 0.5 * (v[i] - v[i - 1]) : (n > 1 ? 0.5 * (v[1] - v[0]) : 0.5);
  double d1 = i + 1 < n ? 0.5 * (v[i + 1] - v[i]) : d0;
  *e0 = v[i] - d0;
  *e1 = v[i] + d1;
}

static int distinct(const double *v, int n, double *out) {
  int k = 0;
  for (int i = 0; i < n; i++) {
    int seen = 0;
    for (int j = 0; j < k; j++) seen |= out[j] == v[i];
    if (!seen) out[k++] = v[i];
  }
  for (int i = 1; i < k; i++) /* insertion sort */
    for (int j = i; j > 0 && out[j - 1] > out[j]; j--) {
      double x = out[j];
      out[j] = out[j - 1];
      out[j - 1] = x;
    }
  return k;
}

static void draw_aniso(void *vp) {
  const AniFig *f = vp;
  const Aniso *a = f->a;
  double P[ANI_MAX], H[ANI_MAX], Fr[ANI_MAX];
  int np = distinct(a->pitch, a->n, P), nh = distinct(a->height, a->n, H);
  int nf = distinct(a->free, a->n, Fr);
  fig_next(0);
  fig_cmap1_diverging(); /* white: isotropic (log2 0, the middle of the symmetric scale) */
  for (int k = 0; k < nf && k < 2; k++) {
    double x0 = 0.09 + 0.40 * k, x1 = x0 + 0.31;
    fig_viewport(x0, x1, 0.24, 0.80);
    double p0, p1, h0, h1, dummy;
    edges(P, np, 0, &p0, &dummy);
    edges(P, np, np - 1, &dummy, &p1);
    edges(H, nh, 0, &h0, &dummy);
    edges(H, nh, nh - 1, &dummy, &h1);
    fig_window(p0, p1, h0, h1);
    for (int i = 0; i < a->n; i++) {
      if (a->free[i] != Fr[k]) continue;
      int ip = 0, ih = 0;
      while (P[ip] != a->pitch[i]) ip++;
      while (H[ih] != a->height[i]) ih++;
      double e0, e1, g0, g1, r = ratio(a, i);
      edges(P, np, ip, &e0, &e1);
      edges(H, nh, ih, &g0, &g1);
      if (isfinite(r)) {
        fig_fill_rect(e0, e1, g0, g1, (log2(r) - f->lo) / (f->hi - f->lo), -1);
      } else { /* grey with a cross (a darker grey than Fig. 7's failed cells, apart from
                  the white of a ratio of 1); the paper's cell keeps its circle alone */
        fig_fill_rect(e0, e1, g0, g1, 0, FIG_GREY);
        double cx = 0.5 * (e0 + e1), cy = 0.5 * (g0 + g1);
        if (!(a->pitch[i] == PAPER_PITCH_MM && a->height[i] == PAPER_HEIGHT_MM))
          fig_points(&cx, &cy, 1, FIG_BLACK, FIG_CROSS);
      }
    }
    double mx = PAPER_PITCH_MM, my = PAPER_HEIGHT_MM;
    fig_points(&mx, &my, 1, FIG_BLACK, FIG_CIRCLE);
    char title[96];
    snprintf(title, sizeof title, "%s scales (free angle %g deg)", Fr[k] > 10 ? "active" : "passive",
             Fr[k]);
    fig_box("pillar pitch (mm)", k == 0 ? "pillar height (mm)" : "", title);
  }
  /* the colour bar beside the last panel (whose viewport is current) */
  fig_colorbar(f->lo, f->hi, "log2 of mu_eff backward / forward");
  /* what the page is, and what grey and the circle mean */
  fig_viewport(0, 1, 0, 1);
  fig_window(0, 1, 0, 1);
  fig_text(0.5, 0.955, "Friction anisotropy of a belly: mu_eff backward over forward", FIG_BLACK,
           0.5);
  fig_char_scale(0.75);
  fig_text(0.5, 0.065, "grey, x: no ratio (a run failed, or a mu_eff is not positive);  o: the "
           "paper's pillars (4 mm; pitch 10 mm, not printed)", FIG_BLACK, 0.5);
  fig_text(0.5, 0.025, "white: isotropic (log2 0);  blue, below 0: the belly resists sliding "
           "backward less than forward;  red: more", FIG_BLACK, 0.5);
  fig_char_scale(1.0);
}

int study_anisotropy(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                     char **argv) {
  (void)argc;
  char ob[4200], of[4200];
  /* --quick: a smaller, shorter belly over the same grid */
  static const char *const quick_sets[] = {"run.t_end_s=0.06", "belly.scales=2",
                                           "surface.pillars=3", NULL};
  const char *const *set = quick ? quick_sets : NULL;
  int rc = sweep_into(dir, "anisotropy/backward", "belly_anisotropy_backward.ini", set, ob,
                      sizeof ob, argv);
  if (rc == EXIT_OK)
    rc = sweep_into(dir, "anisotropy/forward", "belly_anisotropy_forward.ini", set, of, sizeof of,
                    argv);
  if (rc != EXIT_OK) return rc;
  static const char *const names[] = {"surface.pitch_mm", "surface.height_mm",
                                      "scale.theta_free_deg", "status", "mu_eff"};
  int cb[5], cf[5];
  sqTable *tb = sweep_table(ob, names, cb, 5), *tf = sweep_table(of, names, cf, 5);
  if (!tb || !tf || sq_table_rows(tb) != sq_table_rows(tf) || sq_table_rows(tb) > ANI_MAX) {
    sq_table_free(tb);
    sq_table_free(tf);
    cli_err("squama reproduce: the anisotropy sweeps do not match point for point\n");
    return EXIT_RUNTIME;
  }
  Aniso a;
  int nfail = 0;
  char fail_status[64] = "";
  a.n = sq_table_rows(tb);
  for (int r = 0; r < a.n; r++) { /* the same grid, in the same order */
    a.pitch[r] = sq_table_value(tb, r, cb[0]);
    a.height[r] = sq_table_value(tb, r, cb[1]);
    a.free[r] = sq_table_value(tb, r, cb[2]);
    int okb = !strcmp(sq_table_text(tb, r, cb[3]), "ok"), okf = !strcmp(sq_table_text(tf, r, cf[3]), "ok");
    a.back[r] = okb ? sq_table_value(tb, r, cb[4]) : NAN;
    a.fwd[r] = okf ? sq_table_value(tf, r, cf[4]) : NAN;
    if (!okb || !okf) {
      nfail++;
      snprintf(fail_status, sizeof fail_status, "%s",
               !okb ? sq_table_text(tb, r, cb[3]) : sq_table_text(tf, r, cf[3]));
    }
  }
  sq_table_free(tb);
  sq_table_free(tf);
  /* anisotropy.csv */
  char adir[4300], err[1024];
  snprintf(adir, sizeof adir, "%s/anisotropy", dir);
  OutFile o;
  if (out_open(&o, adir, "anisotropy.csv") != 0) return EXIT_RUNTIME;
  fprintf(o.f, "pitch_mm,height_mm,theta_free_deg,mu_eff_backward,mu_eff_forward,backward_over_forward\n");
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < a.n; i++) {
    fprintf(o.f, "%.10g,%.10g,%.10g,", a.pitch[i], a.height[i], a.free[i]);
    csv_num(o.f, a.back[i]);
    fputc(',', o.f);
    csv_num(o.f, a.fwd[i]);
    fputc(',', o.f);
    csv_num(o.f, ratio(&a, i));
    fputc('\n', o.f);
    double r = ratio(&a, i);
    if (isfinite(r)) {
      if (log2(r) < lo) lo = log2(r);
      if (log2(r) > hi) hi = log2(r);
    }
  }
  if (out_commit(&o) != 0) return EXIT_RUNTIME;
  /* a scale symmetric about log2 = 0, so that its middle (white) is a ratio of 1 */
  double half = fmax(fabs(lo), fabs(hi));
  if (!(half > 0) || !isfinite(half)) half = 1;
  AniFig fig = {&a, -half, half};
  if (fig_write(adir, "anisotropy", 1100, 520, draw_aniso, &fig, err, sizeof err) != 0)
    cli_err("squama reproduce: %s\n", err);
  /* the report */
  double h4 = PAPER_HEIGHT_MM, p10 = PAPER_PITCH_MM;
  double lit = paper_claim(paper, "belly", "rearward_over_forward_friction");
  double act = paper_claim(paper, "belly", "conscious_over_unconscious_friction");
  double r_act = NAN, r_pas = NAN, b_act = NAN, b_pas = NAN, rmin[2] = {INFINITY, INFINITY},
         rmax[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < a.n; i++) {
    int k = a.free[i] > 10;
    double r = ratio(&a, i);
    if (isfinite(r)) {
      if (r < rmin[k]) rmin[k] = r;
      if (r > rmax[k]) rmax[k] = r;
    }
    if (a.pitch[i] == p10 && a.height[i] == h4) {
      if (k) r_act = r, b_act = a.back[i];
      else r_pas = r, b_pas = a.back[i];
    }
  }
  fprintf(md, "A belly section (4 scales over 10 pillars) free on its scales under its weight, "
              "dragged backward (tail first) and forward at 26.2 mm/s "
              "(`examples/belly_anisotropy_backward.ini`, `..._forward.ini`%s); mu_eff is the "
              "surface's mean resisting force over its mean normal load while it slides, at each "
              "pillar pitch and height, for active scales (free angle 14 deg) and passive ones "
              "(5 deg, the initial angle: no opening moment), at the same base spring.\n\n",
          quick ? "; --quick: 2 scales over 3 pillars, 0.06 s" : "");
  char q[6][32];
  fprintf(md, "| | paper / literature | active | passive |\n|---|---|---|---|\n");
  fprintf(md, "| backward / forward at the paper's pillars (4 mm; pitch 10 mm, not printed) | %g "
              "(Hu et al., on flat substrates, cited in the paper) | %s | %s |\n",
          lit, num2(q[0], 32, r_act), num2(q[1], 32, r_pas));
  fprintf(md, "| over the map | | %s to %s | %s to %s |\n", num2(q[2], 32, rmin[1]),
          num2(q[3], 32, rmax[1]), num2(q[4], 32, rmin[0]), num2(q[5], 32, rmax[0]));
  fprintf(md, "| backward: active over passive at the paper's pillars | %g (conscious over "
              "unconscious, Marvi et al.) | %s | |\n\n",
          act, num2(q[0], 32, isfinite(b_act) && b_pas > 0 ? b_act / b_pas : NAN));
  /* every point without a ratio, by why: a failed run, or a mu_eff that is
   * not positive (the surface pushing the belly along: no resistance to
   * divide by) */
  int nonpos = 0, below = 0, above = 0;
  for (int i = 0; i < a.n; i++) {
    double r = ratio(&a, i);
    if (isfinite(r)) {
      below += r < 1.0;
      above += r > 1.0;
    } else if (isfinite(a.back[i]) && isfinite(a.fwd[i])) {
      nonpos++;
    }
  }
  if (nfail || nonpos) {
    fprintf(md, "%d of %d points have no ratio:", nfail + nonpos, a.n);
    if (nfail)
      fprintf(md, " at %d a run ended %s (a jam past what the penalty contact can carry)%s", nfail,
              fail_status, nonpos ? ";" : "");
    if (nonpos)
      fprintf(md, " at %d a mu_eff is not positive (the surface's mean force along the drag "
                  "helps it: no resistance to divide by)",
              nonpos);
    fprintf(md, "; grey in the map.\n\n");
  }
  if (below && !above)
    fprintf(md, "Every ratio is below 1: here the belly resists sliding backward *less* "
                "than forward, the reverse of the literature's %g.\n\n",
            lit);
  else if (below)
    fprintf(md, "%d of the ratios are below 1 (backward resists less than forward, the reverse "
                "of the literature's %g) and %d above.\n\n",
            below, lit, above);
  if (quick)
    fprintf(md, "With --quick these numbers are a smoke test, not the study: 0.06 s leaves 0.8 mm "
                "of drag after the lowering and the speed's ramp, less than one pitch, so each "
                "mean is a fraction of one catch (the full study, 8 mm of travel: "
                "docs/model.md#the-belly).\n\n");
  fprintf(md, "Every point is in `anisotropy/anisotropy.csv`; the map is `anisotropy/anisotropy.png` "
              "(the circle marks the paper's pillars).\n");
  return EXIT_OK;
}
