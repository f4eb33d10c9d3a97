/*
 * studies.c: the studies of `squama reproduce`, one function each: the
 * paper's claim or number (from examples/paper/, paper.c), squama's, and
 * the difference, as a section of the report.
 */
#include "cli.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

extern char **environ;

int study_cantilever(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                     char **argv) {
  (void)quick;
  (void)paper;
  double loads[3] = {0.01, 0.1, 1.0};
  char sub[4096];
  snprintf(sub, sizeof sub, "%s/cantilever", dir);
  sqCantileverResult **res = NULL;
  sqIntegratorDef integ = sq_default_cantilever_def().integrator;
  int rc = cantilever_study(loads, 3, 8, integ, sub, NULL, 1, argc, argv, &res);
  if (rc != EXIT_OK) return rc;
  fprintf(md,
          "Paper: the dynamic simulation relaxed to equilibrium, Euler-Bernoulli theory and the "
          "static solution of the discrete spring chain agree (\"excellent agreement\") for a "
          "pillar under a 1 N tip load, with the base spring set by the zero-slope rule.\n\n"
          "squama: pillar of 8 segments, base factor 2n/(n-1) = %.4f. Tip deflection "
          "(mm) along the load:\n\n",
          sq_zero_slope_factor(8));
  fprintf(md, "| load (N) | dynamic | discrete static | Euler-Bernoulli | elastica (exact) | "
              "dynamic vs static (relative) | discrete vs elastica | EB vs elastica |\n");
  fprintf(md, "|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  double d[3][4];
  for (int k = 0; k < 3; k++) {
    for (int m = 0; m < 4; m++) d[k][m] = res[k]->model[m].tip_dx_mm;
    fprintf(md, "| %g | %.5f | %.5f | %.5f | %.5f | %+.2e | %+.2f %% | %+.2f %% |\n", loads[k],
            d[k][0], d[k][1], d[k][2], d[k][3], (d[k][0] - d[k][1]) / d[k][1],
            100.0 * (d[k][1] - d[k][3]) / d[k][3], 100.0 * (d[k][2] - d[k][3]) / d[k][3]);
    sq_free(res[k]);
  }
  free(res);
  fprintf(md,
          "\nDifference: at 0.01 N all four agree within the discretisation error of 8 "
          "segments (about 1/n^2 = 1.6 %%). At 1 N the pillar's tip moves %.2f mm on a 4 mm "
          "pillar: linear beam theory is then %.0f %% off the exact elastica, while the discrete "
          "chain stays within %.1f %% of it. The paper's Fig. 3a shows the linear theory "
          "agreeing at 1 N, which a 4 mm x 0.12 mm pillar of E = 2280 MPa cannot do; the "
          "discrete chain agrees with the exact large-deflection solution instead.\n\n"
          "Files: `cantilever/cantilever_tip.csv`, `cantilever/cantilever_profile.csv`, "
          "`cantilever/run.ini`.\n",
          d[2][3], 100.0 * (d[2][2] - d[2][3]) / d[2][3], 100.0 * fabs(d[2][1] - d[2][3]) / d[2][3]);
  return EXIT_OK;
}

/* Run examples/NAME.ini, with the keys `set` (NULL: none) changed, into
 * dir/sub. */
static int run_example_set(const char *name, const char *set, const char *dir, const char *sub,
                           int argc, char **argv, sqRunResult *res) {
  char file[4096], out[4096];
  snprintf(file, sizeof file, "%s/%s.ini", examples_dir(), name);
  snprintf(out, sizeof out, "%s/%s", dir, sub);
  sqRun *def;
  int rc = load_run_with_sets(file, &set, set ? 1 : 0, &def, "reproduce");
  if (rc != EXIT_OK) return rc;
  rc = run_to_dir(def, out, RUN_QUIET, argc, argv, res, "reproduce");
  sq_run_free(def);
  return rc;
}

static int run_example(const char *name, const char *dir, const char *sub, int argc, char **argv,
                       sqRunResult *res) {
  return run_example_set(name, NULL, dir, sub, argc, argv, res);
}

/* Least-squares slope (GSL) of F_N over base_disp_mm in (lo, hi] of a run's
 * timeseries.csv. */
static double slope_from(const char *dir, const char *sub, double lo, double hi) {
  char path[4096], err[1024];
  snprintf(path, sizeof path, "%s/%s/timeseries.csv", dir, sub);
  sqTable *t;
  if (cli_table_read(path, &t, err, sizeof err) != 0) return NAN;
  int cx = sq_table_column(t, "base_disp_mm"), cy = sq_table_column(t, "F_N"), n = 0;
  double *x = malloc(sizeof(double) * (size_t)(sq_table_rows(t) + 1));
  double *y = malloc(sizeof(double) * (size_t)(sq_table_rows(t) + 1));
  for (int r = 0; x && y && r < sq_table_rows(t); r++) {
    double d = sq_table_value(t, r, cx), f = sq_table_value(t, r, cy);
    if (!isfinite(d) || !isfinite(f) || d <= lo || d > hi) continue;
    x[n] = d;
    y[n++] = f;
  }
  double c0, c1, cov00, cov01, cov11, sumsq, k = NAN;
  if (n >= 3 && gsl_fit_linear(x, 1, y, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) == 0)
    k = c1;
  free(x);
  free(y);
  sq_table_free(t);
  return k;
}

/* Dips of a run's force curve (F_N over base_disp_mm in timeseries.csv):
 * samples more than 2 % below the mean of their two neighbours, among the
 * interior samples of the engaged curve (the sample and both neighbours in
 * contact) with F above 2 % of the peak (first-touch ringing below that is
 * not the curve).  Returns the count, or -1; *worst gets the deepest
 * relative departure (< 0 below the mean), *at its travel (mm). */
static int dips_of(const char *dir, const char *sub, double *worst, double *at, double *fall,
                   double *peak_at) {
  char path[4096], err[1024];
  snprintf(path, sizeof path, "%s/%s/timeseries.csv", dir, sub);
  sqTable *t;
  *worst = 0.0;
  *at = *fall = *peak_at = NAN;
  if (cli_table_read(path, &t, err, sizeof err) != 0) return -1;
  int cx = sq_table_column(t, "base_disp_mm"), cf = sq_table_column(t, "F_N"), n = 0, dips = 0;
  double *x = malloc(sizeof(double) * (size_t)(sq_table_rows(t) + 1));
  double *f = malloc(sizeof(double) * (size_t)(sq_table_rows(t) + 1)), peak = 0.0;
  for (int r = 0; x && f && r < sq_table_rows(t); r++) {
    double d = sq_table_value(t, r, cx), F = sq_table_value(t, r, cf);
    if (!isfinite(d) || !(F > 0.0)) continue;
    x[n] = d;
    f[n++] = F;
    if (F > peak) peak = F, *peak_at = d;
  }
  /* how far the force has fallen from its peak at the last sample in
   * contact: 0 for a force that grows up to the slide-off */
  if (n > 0 && peak > 0.0) *fall = 1.0 - f[n - 1] / peak;
  for (int i = 1; i + 1 < n; i++) {
    if (f[i] < 0.02 * peak) continue;
    double rel = f[i] / (0.5 * (f[i - 1] + f[i + 1])) - 1.0;
    if (rel < *worst) *worst = rel, *at = x[i];
    dips += rel < -0.02;
  }
  free(x);
  free(f);
  sq_table_free(t);
  return dips;
}

int study_glass_arm(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                    char **argv) {
  (void)quick;
  const char *names[2] = {"glass_arm_a3", "glass_arm_a3.5"};
  double a[2] = {paper_claim(paper, "glass_arm", "contact_height_low_mm"),
                 paper_claim(paper, "glass_arm", "contact_height_high_mm")};
  double EI = 2280.0 * 24.2 * 0.12 * 0.12 * 0.12 / 12.0;
  fprintf(md, "Paper: the force-displacement slope falls as the contact height a rises; the force "
              "grows with a decreasing rate as the contact slides toward the pillar tip, and contact "
              "is lost when the arm slides past the tip. (The paper's curves are not tabulated.)\n\n");
  fprintf(md, "| a (mm) | initial slope (N/mm) | 3EI/a^3 (N/mm) | difference | peak F (N) | arm travel "
              "at slide-off (mm) | end | dips > 2 %% (deepest) | fall from the peak before "
              "slide-off |\n|---:|---:|---:|---:|---:|---:|---|---|---:|\n");
  double fall[2] = {NAN, NAN}, peak_at[2] = {NAN, NAN};
  for (int i = 0; i < 2; i++) {
    sqRunResult res;
    char sub[64];
    snprintf(sub, sizeof sub, "glass_arm/a%g", a[i]);
    int rc = run_example(names[i], dir, sub, argc, argv, &res);
    if (rc != EXIT_OK) return rc;
    double k = slope_from(dir, sub, 0.01, 0.1), kt = 3 * EI / (a[i] * a[i] * a[i]), worst, at;
    int dips = dips_of(dir, sub, &worst, &at, &fall[i], &peak_at[i]);
    fprintf(md, "| %g | %.4f | %.4f | %+.1f %% | %.3f | %.3f | %s | %d (%+.2f %% at %.2f mm) | "
                "%.1f %% |\n",
            a[i], k, kt, 100 * (k - kt) / kt, sq_result_number(&res, "peak_F_N"),
            sq_result_number(&res, "max_horizontal_disp_mm"), res.end_reason, dips, 100 * worst, at,
            100 * fall[i]);
  }
  for (int i = 0; i < 2; i++)
    if (fall[i] > 0.02) /* the paper's curves grow (at a decreasing rate) up to the slide-off */
      fprintf(md, "\nDifference: at a = %g mm the force peaks at %.2f mm of arm travel and has "
                  "fallen %.0f %% from that peak when contact is lost; the paper describes a force "
                  "that grows, at a decreasing rate, up to the slide-off.\n",
              a[i], peak_at[i], 100 * fall[i]);
  fprintf(md, "\nThe slope is fitted over the first 0.1 mm of the 20 mm/s push; the quasi-static "
              "test (test_engagement) gives +1.9 %% at 8 segments and +0.6 %% at 16. A dip is a "
              "sample of the force curve more than 2 %% below the mean of its two neighbours "
              "(among the samples in contact above 2 %% of the peak): the curve of a monotone push "
              "has none, since joints are rounded and a cap never starts a force (docs/model.md, "
              "*Contact*). Files: `glass_arm/a3/`, `glass_arm/a3.5/`.\n");
  return EXIT_OK;
}

int study_engagement(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                     char **argv) {
  (void)quick;
  sqRunResult act, pas, act_s, pas_s;
  static const char *const surf = "contact.geometry=surface";
  int rc = run_example("engagement_active", dir, "engagement/active", argc, argv, &act);
  if (rc == EXIT_OK) rc = run_example("engagement_passive", dir, "engagement/passive", argc, argv, &pas);
  if (rc == EXIT_OK)
    rc = run_example_set("engagement_active", surf, dir, "engagement/active_surface", argc, argv, &act_s);
  if (rc == EXIT_OK)
    rc = run_example_set("engagement_passive", surf, dir, "engagement/passive_surface", argc, argv, &pas_s);
  if (rc != EXIT_OK) return rc;
  double amin = sq_result_number(&act, "min_contact_s_mm"), pmin = sq_result_number(&pas, "min_contact_s_mm");
  fprintf(md, "| | paper | squama |\n|---|---|---|\n");
  fprintf(md, "| active (k = %g N mm/rad, free angle %g deg): slides down, then up | yes | %s "
              "(contact down to %.2f mm of pillar arc) |\n",
          paper_claim(paper, "engagement", "active_k_base_Nmm_per_rad"),
          paper_claim(paper, "engagement", "active_theta_free_deg"), amin < 3.5 ? "yes" : "no", amin);
  fprintf(md, "| active: base travel while engaged | %g mm (%g s) | %.2f mm (%.3f s) |\n",
          paper_claim(paper, "engagement", "active_travel_mm"),
          paper_claim(paper, "engagement", "active_duration_s"),
          sq_result_number(&act, "max_horizontal_disp_mm"), sq_result_number(&act, "lost_contact_t_s"));
  fprintf(md, "| active: horizontal force | %g, %g, %g N (first, middle, last frame) | %g N "
              "at the start (set, not computed: `start.F0_N` is the paper's first-frame force), "
              "peak %.2f N |\n",
          paper_claim(paper, "engagement", "F_first_frame_N"),
          paper_claim(paper, "engagement", "F_middle_frame_N"),
          paper_claim(paper, "engagement", "F_last_frame_N"),
          paper_claim(paper, "engagement", "F_first_frame_N"), sq_result_number(&act, "peak_F_N"));
  fprintf(md, "| passive (k = %g): slides up only | yes | %s |\n",
          paper_claim(paper, "engagement", "passive_k_base_Nmm_per_rad"), pmin >= 3.79 ? "yes" : "no");
  fprintf(md, "| passive: base travel before losing contact | < %g mm | %.3f mm |\n",
          paper_claim(paper, "engagement", "passive_travel_max_mm"),
          sq_result_number(&pas, "max_horizontal_disp_mm"));
  double da = sq_result_number(&act, "max_horizontal_disp_mm"),
         das = sq_result_number(&act_s, "max_horizontal_disp_mm"),
         dp = sq_result_number(&pas, "max_horizontal_disp_mm"),
         dps = sq_result_number(&pas_s, "max_horizontal_disp_mm");
  fprintf(md, "| active, bodies with thickness (contact.geometry = surface) | | %.3f mm (%+.1f %%), "
              "peak %.2f N |\n", das, 100 * (das - da) / da, sq_result_number(&act_s, "peak_F_N"));
  fprintf(md, "| passive, bodies with thickness | < %g mm | %.3f mm (%+.1f %%) |\n\n",
          paper_claim(paper, "engagement", "passive_travel_max_mm"), dps, 100 * (dps - dp) / dp);
  double peak = sq_result_number(&act, "peak_F_N"),
         last = paper_claim(paper, "engagement", "F_last_frame_N");
  fprintf(md, "Difference: both contrasts hold; the distances differ and depend on the first-frame "
              "parameters the paper does not print (F0, initial angle, overlap, damping, speed): see "
              "docs/model.md, *Results against the paper*. The force does not agree either: the "
              "first frame's is imposed, and the simulated active force peaks at %.2f N just before "
              "release, %.1f times the paper's largest (%g N, the last frame); section 4's count of "
              "scales divides the weight by the paper's forces, and a force this large would give "
              "fewer (`squama scales-needed --force-N %.2f`).\n\n",
          peak, peak / last, last, peak);
  fprintf(md, ""
              "Thickness: the paper's contact rule acts between nodes and centre lines (the default, "
              "`contact.geometry = centerline`); with `surface` every segment is a capsule of half "
              "its thickness (the scale 0.32 mm at its base to 0.045 mm at its tip, the pillar 0.06 "
              "mm) and the gap is between the surfaces, so the scale's tip meets the pillar 0.105 mm "
              "further from the pillar's centre line; the first frame starts that much further out. "
              "Both contrasts hold in both geometries; Fig. 5 shows the four runs (docs/model.md, "
              "*Surface geometry*). Files: `engagement/active/`, `engagement/passive/`, "
              "`engagement/active_surface/`, `engagement/passive_surface/` (timeseries.csv, "
              "frames.csv, summary.csv, run.ini).\n");
  return EXIT_OK;
}

/* What a Fig. 7 sweep.csv holds, for the report. */
typedef struct {
  long n, nfail, nanch;
  double best, bt, bk, at_paper, small_free, fail_disp;
  char fail_status[64];
  /* anchored points: where (per free angle, the k range), how far, how hard */
  double th[64], klo[64], khi[64];
  double ks[64][64];    /* per free angle: the anchored k values */
  int nk[64], nth;
  double kstep;         /* the grid's k spacing */
  double dlo, dhi, flo, fhi;
  char at_paper_k[256]; /* the free angles anchored at the grid's k nearest the paper's */
  int paper_anchored;   /* the paper's point itself anchored */
  double knear, tnear;  /* the grid's k and free angle nearest the paper's best point */
} Fig7Sum;

static int fig7_summary(const char *csv, const Paper *paper, Fig7Sum *o) {
  char err[1024];
  sqTable *t;
  memset(o, 0, sizeof *o);
  if (cli_table_read(csv, &t, err, sizeof err) != 0) {
    cli_err("squama reproduce: %s\n", err);
    return -1;
  }
  int c_th = 1, c_k = 2, c_st = sq_table_column(t, "status"), c_end = sq_table_column(t, "end_reason");
  int c_d = sq_table_column(t, "max_horizontal_disp_mm"), c_F = sq_table_column(t, "peak_F_N");
  double bk0 = paper_claim(paper, "fig7", "best_k_base_Nmm_per_rad");
  double bt0 = paper_claim(paper, "fig7", "best_theta_free_deg");
  double dpaper = INFINITY;
  o->best = -1;
  o->at_paper = NAN;
  o->dlo = o->flo = INFINITY;
  o->dhi = o->fhi = -INFINITY;
  o->n = sq_table_rows(t);
  o->kstep = INFINITY;
  /* the paper's k and free angle need not be grid values (the quick grid
   * has neither): the nearest are */
  o->knear = o->tnear = NAN;
  for (long r = 0; r < o->n; r++) {
    double th = sq_table_value(t, (int)r, c_th), kb = sq_table_value(t, (int)r, c_k);
    if (!(fabs(kb - bk0) >= fabs(o->knear - bk0))) o->knear = kb;
    if (!(fabs(th - bt0) >= fabs(o->tnear - bt0))) o->tnear = th;
  }
  for (long r = 0; r < o->n; r++) {
    double th = sq_table_value(t, (int)r, c_th), kb = sq_table_value(t, (int)r, c_k);
    if (r > 0) { /* k varies fastest: neighbouring rows are a grid step apart */
      double dk = fabs(kb - sq_table_value(t, (int)r - 1, c_k));
      if (dk > 0.0 && dk < o->kstep) o->kstep = dk;
    }
    double disp = sq_table_value(t, (int)r, c_d), F = sq_table_value(t, (int)r, c_F);
    const char *status = sq_table_text(t, (int)r, c_st);
    double dd = fabs(th - bt0) + fabs(kb - bk0) / 2;
    if (strcmp(status, "ok") != 0) {
      o->nfail++;
      if (disp > o->fail_disp) o->fail_disp = disp;
      snprintf(o->fail_status, sizeof o->fail_status, "%s", status);
      continue;
    }
    if (c_end >= 0 && strcmp(sq_table_text(t, (int)r, c_end), "anchored") == 0) {
      /* the scale holds: its own category, not a travel (docs/model.md#anchoring) */
      o->nanch++;
      int i = 0;
      while (i < o->nth && o->th[i] != th) i++;
      if (i == o->nth && o->nth < 64) o->th[o->nth] = th, o->klo[o->nth] = o->khi[o->nth] = kb, o->nth++;
      if (i < o->nth) {
        if (kb < o->klo[i]) o->klo[i] = kb;
        if (kb > o->khi[i]) o->khi[i] = kb;
        if (o->nk[i] < 64) o->ks[i][o->nk[i]++] = kb;
      }
      if (disp < o->dlo) o->dlo = disp;
      if (disp > o->dhi) o->dhi = disp;
      if (F < o->flo) o->flo = F;
      if (F > o->fhi) o->fhi = F;
      if (kb == o->knear) {
        size_t u = strlen(o->at_paper_k);
        snprintf(o->at_paper_k + u, sizeof o->at_paper_k - u, "%s%g", u ? ", " : "", th);
      }
      if (dd < dpaper) dpaper = dd, o->paper_anchored = 1, o->at_paper = NAN;
      continue;
    }
    if (disp > o->best) o->best = disp, o->bt = th, o->bk = kb;
    if (dd < dpaper) dpaper = dd, o->at_paper = disp, o->paper_anchored = 0;
    if (th <= 2 && disp > o->small_free) o->small_free = disp;
  }
  sq_table_free(t);
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* "11 deg (k 6-12), 15 deg (k 3.5-4, 11.5-12)": where a sweep's anchored
 * points lie, the k values of each free angle as runs of the grid. */
static void anchored_where(Fig7Sum *f, char *buf, size_t n) {
  buf[0] = '\0';
  for (int i = 0; i < f->nth; i++) {
    double *k = f->ks[i];
    qsort(k, (size_t)f->nk[i], sizeof *k, cmp_double);
    size_t u = strlen(buf);
    snprintf(buf + u, n - u, "%s%g deg (k ", i ? ", " : "", f->th[i]);
    for (int a = 0, b; a < f->nk[i]; a = b) {
      for (b = a + 1; b < f->nk[i] && k[b] - k[b - 1] < 1.5 * f->kstep; b++) continue;
      u = strlen(buf);
      if (b - 1 == a)
        snprintf(buf + u, n - u, "%s%g", a ? ", " : "", k[a]);
      else
        snprintf(buf + u, n - u, "%s%g-%g", a ? ", " : "", k[a], k[b - 1]);
    }
    u = strlen(buf);
    snprintf(buf + u, n - u, ")");
  }
}

/* "lo-hi", or one number if they are equal. */
static void range_text(char *buf, size_t n, double lo, double hi, int digits) {
  char a[32], b[32];
  snprintf(a, sizeof a, "%.*f", digits, lo);
  snprintf(b, sizeof b, "%.*f", digits, hi);
  if (strcmp(a, b) == 0)
    snprintf(buf, n, "%s", a);
  else
    snprintf(buf, n, "%s-%s", a, b);
}

/* One sweep file into dir/sub (its figures included), as `squama sweep`
 * in a child process: a sweep built with MPI initialises and finalises
 * MPI, which a process can do only once. */
static int fig7_sweep(const char *file, const char *dir, const char *sub, char **argv) {
  char out[4200];
  snprintf(out, sizeof out, "%s/%s", dir, sub);
  char *av[] = {argv[0], "sweep", (char *)file, "--out", out, "--quiet", NULL};
  return study_spawn(av);
}

int study_spawn(char *const *av) {
  fflush(stdout);
  fflush(stderr);
  pid_t pid;
  int status;
  if (posix_spawnp(&pid, av[0], NULL, NULL, av, environ) != 0) {
    cli_err("squama reproduce: cannot start %s %s\n", av[0], av[1]);
    return EXIT_RUNTIME;
  }
  while (waitpid(pid, &status, 0) < 0)
    if (!cli_interrupted) return EXIT_RUNTIME;
  return WIFEXITED(status) ? WEXITSTATUS(status) : EXIT_RUNTIME;
}

int study_fig7(const char *dir, int quick, FILE *md, const Paper *paper, int argc, char **argv) {
  (void)argc;
  char file[4096], sfile[4300], csv[4300];
  snprintf(file, sizeof file, "%s/fig7_sweep%s.ini", examples_dir(), quick ? "_quick" : "");
  int rc = fig7_sweep(file, dir, "fig7", argv);
  if (rc != EXIT_OK) return rc;
  /* the same sweep with bodies of thickness: the shipped file and one key */
  char fdir[4200];
  snprintf(fdir, sizeof fdir, "%s/fig7", dir);
  snprintf(sfile, sizeof sfile, "%s/fig7_sweep_surface.ini", fdir);
  FILE *in = fopen(file, "r");
  OutFile o;
  if (!in || out_open(&o, fdir, "fig7_sweep_surface.ini") != 0) {
    if (in) fclose(in);
    cli_err("squama reproduce: cannot write %s\n", sfile);
    return EXIT_RUNTIME;
  }
  char line[1024];
  while (fgets(line, sizeof line, in)) fputs(line, o.f);
  fclose(in);
  fprintf(o.f, "\n; squama reproduce: the same sweep with contact.geometry = surface\n[contact]\n"
               "geometry = surface\n");
  if (out_commit(&o) != 0) return EXIT_RUNTIME;
  if ((rc = fig7_sweep(sfile, dir, "fig7/surface", argv)) != EXIT_OK) return rc;
  Fig7Sum c, su;
  snprintf(csv, sizeof csv, "%s/fig7/sweep.csv", dir);
  if (fig7_summary(csv, paper, &c) != 0) return EXIT_RUNTIME;
  snprintf(csv, sizeof csv, "%s/fig7/surface/sweep.csv", dir);
  if (fig7_summary(csv, paper, &su) != 0) return EXIT_RUNTIME;
  double bk0 = paper_claim(paper, "fig7", "best_k_base_Nmm_per_rad");
  double bt0 = paper_claim(paper, "fig7", "best_theta_free_deg");
  fprintf(md, "Sweep of the free angle (0-30 deg) and the base stiffness (1-12 N mm/rad) around the "
              "active engagement: %ld points (`%s`), in the paper's geometry (nodes against centre "
              "lines) and with bodies of thickness (`contact.geometry = surface`).\n\n"
              "| | paper | squama, centre lines | squama, surfaces |\n|---|---|---|---|\n",
          c.n, quick ? "fig7_sweep_quick.ini" : "fig7_sweep.ini");
  fprintf(md, "| largest engagement | near k = %g N mm/rad, free angle %g deg | %.2f mm at k = %.2f, "
              "free angle %.1f deg | %.2f mm at k = %.2f, free angle %.1f deg |\n",
          bk0, bt0, c.best, c.bk, c.bt, su.best, su.bk, su.bt);
  char a1[32], a2[32];
  snprintf(a1, sizeof a1, c.paper_anchored ? "anchors" : "%.2f mm", c.at_paper);
  snprintf(a2, sizeof a2, su.paper_anchored ? "anchors" : "%.2f mm", su.at_paper);
  fprintf(md, "| at (%g deg, %g N mm/rad) | the maximum | %s (nearest grid point) | %s |\n", bt0, bk0,
          a1, a2);
  fprintf(md, "| small free angles | no displacement | at most %.2f mm for free angles up to 2 deg | "
              "at most %.2f mm |\n", c.small_free, su.small_free);
  fprintf(md, "| anchored points (the scale holds) | | %ld | %ld |\n", c.nanch, su.nanch);
  fprintf(md, "| failed points | | %ld | %ld |\n\n", c.nfail, su.nfail);
  Fig7Sum *g[2] = {&c, &su};
  const char *gname[2] = {"centre lines", "surfaces"};
  for (int i = 0; i < 2; i++) {
    if (!g[i]->nanch) continue;
    char where[2048], d[64], f[64];
    anchored_where(g[i], where, sizeof where);
    range_text(d, sizeof d, g[i]->dlo, g[i]->dhi, 2);
    range_text(f, sizeof f, g[i]->flo, g[i]->fhi, 1);
    fprintf(md, "Anchored, %s: %ld point%s, at free angles of %s; travel before anchoring %s mm, "
                "peak force %s N.\n\n",
            gname[i], g[i]->nanch, g[i]->nanch == 1 ? "" : "s", where, d, f);
  }
  for (int i = 0; i < 2; i++) {
    if (!g[i]->nanch) continue;
    int soft = 0, at = -1;
    for (int j = 0; j < g[i]->nth; j++) {
      if (g[i]->klo[j] < g[i]->klo[soft]) soft = j;
      if (g[i]->th[j] == g[i]->tnear) at = j;
    }
    char from[64] = "does not anchor", near[96] = "";
    if (at >= 0) snprintf(from, sizeof from, "anchors from k = %g N mm/rad", g[i]->klo[at]);
    if (g[i]->tnear != bt0) /* not on the grid: say which row speaks for it */
      snprintf(near, sizeof near, " (the grid's nearest, %g deg)", g[i]->tnear);
    fprintf(md, "The softest spring that anchors (%s): k = %g N mm/rad, at a free angle of %g deg; "
                "at the paper's best free angle, %g deg%s, the scale %s.\n\n",
            gname[i], g[i]->klo[soft], g[i]->th[soft], bt0, near, from);
  }
  char knote[96] = "";
  if (c.knear != bk0) snprintf(knote, sizeof knote, " (the grid's nearest, %g N mm/rad)", c.knear);
  if (c.nanch || su.nanch)
    fprintf(md, "An anchored scale has slid down to the pillar's root and wedged there while its "
                "base keeps coming and the holding force keeps rising (docs/model.md, "
                "*Anchoring*): the strongest catch the model makes. It does not disengage at all, "
                "so by the paper's measure (base travel before disengagement) it beats every "
                "finite travel of the map: the best free angles are those of the anchored band, "
                "not the largest finite travel. At the paper's k = %g N mm/rad%s the scale anchors "
                "%s%s%s (centre lines) and %s%s%s (surfaces); at the paper's best point (%g deg, "
                "%g N mm/rad; the nearest grid point) it %s (centre lines). Vermillion cells with a "
                "circle in the maps below.\n\n",
            bk0, knote, c.at_paper_k[0] ? "at free angles of " : "at no free angle", c.at_paper_k,
            c.at_paper_k[0] ? " deg" : "", su.at_paper_k[0] ? "at free angles of " : "at no free angle",
            su.at_paper_k, su.at_paper_k[0] ? " deg" : "", bt0, bk0,
            c.paper_anchored ? "anchors" : "ends normally");
  for (int i = 0; i < 2; i++)
    if (g[i]->nfail)
      fprintf(md, "%ld points failed (%s, %s) after riding the pillar for up to %.2f mm "
                  "(docs/model.md, *Fig. 7*).\n\n",
              g[i]->nfail, gname[i], g[i]->fail_status, g[i]->fail_disp);
  fprintf(md, "The whole maps are `fig7/sweep.csv` and `fig7/surface/sweep.csv` (one row per point; "
              "`end_reason` says `anchored`).\n");
  return EXIT_OK;
}

int study_scales(const char *dir, int quick, FILE *md, const Paper *paper, int argc, char **argv) {
  (void)dir;
  (void)quick;
  (void)argc;
  (void)argv;
  double F[3] = {paper_claim(paper, "engagement", "F_first_frame_N"),
                 paper_claim(paper, "engagement", "F_middle_frame_N"),
                 paper_claim(paper, "engagement", "F_last_frame_N")};
  double m[2] = {paper_claim(paper, "section4", "snake1_mass_kg"),
                 paper_claim(paper, "section4", "snake2_mass_kg")};
  fprintf(md, "Paper: horizontal forces of %g, %g and %g N per scale are about %g %% of the "
              "body weight, so about %g engaged scales hold the snake on a vertical surface.\n\n"
              "| force (N) | mass (kg) | share of weight | scales needed |\n|---:|---:|---:|---:|\n",
          F[0], F[1], F[2], 100 * paper_claim(paper, "section4", "share_of_weight"),
          paper_claim(paper, "section4", "scales_needed"));
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 2; j++) {
      sqScalesNeeded r;
      if (sq_scales_needed(F[i], m[j], 90, 0, &r) != SQ_OK) return EXIT_INPUT;
      fprintf(md, "| %g | %g | %.1f %% | %d |\n", F[i], m[j], 100 * r.share_of_weight, r.scales_needed);
    }
  fprintf(md, "\nDifference: 6 %% is the share at the 0.5 N of the last frame (6.0-7.0 %%), where 15 "
              "(0.73 kg) to 17 (0.85 kg) scales are needed; at the first frame's 0.16 N it takes "
              "45-53. `squama scales-needed --from DIR/summary.csv` uses a run's peak force.\n");
  return EXIT_OK;
}
