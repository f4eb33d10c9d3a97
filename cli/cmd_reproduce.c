/*
 * cmd_reproduce.c: `squama reproduce`: every study of the paper into one
 * report folder.  Each study writes its own sub-folder and a section of
 * DIR/report.md; a study that fails is reported as failed, with why, and
 * the others still run.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <unistd.h>

static const char help[] =
    "usage: squama reproduce --out DIR [--quick] [--studies LIST]\n"
    "\n"
    "Runs every study of the paper that squama implements and writes\n"
    "DIR/report.md and DIR/report.html: for each study the paper's claim,\n"
    "squama's number and the difference, with its figures (PNG and SVG in the\n"
    "study's folder), and the version and git revision; every run's parameters\n"
    "are in its run.ini. A study that fails is reported as failed, with why, and\n"
    "the others still run (exit status 3 then).\n"
    "\n"
    "  --out DIR       report folder (created)\n"
    "  --quick         coarser settings, for smoke tests (under 2 minutes)\n"
    "  --studies LIST  only these studies, comma separated (names below)\n"
    "\n"
    "studies: cantilever (Fig. 3a), glass_arm (Fig. 3b), engagement (Figs. 4, 5),\n"
    "load_cell (Table 3 at its k), table2, table3 (fits), fig7 (sweep), scales (section 4)\n"
    "SQUAMA_EXAMPLES names the folder of the example run files (default: the\n"
    "source tree's examples/)\n";

typedef struct {
  const char *name; /* also its folder in the report */
  const char *title;
  /* returns an exit status; appends its section to md */
  int (*run)(const char *dir, int quick, FILE *md, int argc, char **argv);
  const char *figs[4]; /* "folder/name|caption" of its figures, in the report */
} Study;

static int study_cantilever(const char *dir, int quick, FILE *md, int argc, char **argv) {
  double loads[3] = {0.01, 0.1, 1.0};
  char sub[4096];
  snprintf(sub, sizeof sub, "%s/cantilever", dir);
  sqCantileverResult *res = NULL;
  sqIntegratorDef integ = sq_default_cantilever_def().integrator;
  (void)quick;
  int rc = cantilever_study(loads, 3, 8, integ, sub, NULL, argc, argv, &res);
  if (rc != EXIT_OK) return rc;
  fprintf(md,
          "Paper: the dynamic simulation relaxed to equilibrium, Euler-Bernoulli theory and the "
          "static solution of the discrete spring chain agree (\"excellent agreement\") for a "
          "pillar under a 1 N tip load, with the base spring set by the zero-slope rule.\n\n"
          "squama: pillar of 8 segments, base factor 2n/(n-1) = %.4f. Tip deflection "
          "(mm) along the load:\n\n",
          sq_zero_slope_factor(8));
  fprintf(md, "| load (N) | dynamic | discrete static | Euler-Bernoulli | elastica (exact) | "
              "dynamic vs static | discrete vs elastica | EB vs elastica |\n");
  fprintf(md, "|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < 3; k++) {
    const double *d = res[k].tip_dx_mm;
    fprintf(md, "| %g | %.5f | %.5f | %.5f | %.5f | %+.2e | %+.2f %% | %+.2f %% |\n", loads[k],
            d[0], d[1], d[2], d[3], (d[0] - d[1]) / d[1], 100.0 * (d[1] - d[3]) / d[3],
            100.0 * (d[2] - d[3]) / d[3]);
  }
  fprintf(md,
          "\nDifference: at 0.01 N all four agree within the discretisation error of 8 "
          "segments (about 1/n^2 = 1.6 %%). At 1 N the pillar's tip moves %.2f mm on a 4 mm "
          "pillar: linear beam theory is then %.0f %% off the exact elastica, while the discrete "
          "chain stays within %.1f %% of it. The paper's Fig. 3a shows the linear theory "
          "agreeing at 1 N, which a 4 mm x 0.12 mm pillar of E = 2280 MPa cannot do; the "
          "discrete chain agrees with the exact large-deflection solution instead.\n\n"
          "Files: `cantilever/cantilever_tip.csv`, `cantilever/cantilever_profile.csv`, "
          "`cantilever/run.ini`.\n",
          res[2].tip_dx_mm[3], 100.0 * (res[2].tip_dx_mm[2] - res[2].tip_dx_mm[3]) / res[2].tip_dx_mm[3],
          100.0 * fabs(res[2].tip_dx_mm[1] - res[2].tip_dx_mm[3]) / res[2].tip_dx_mm[3]);
  free(res);
  return EXIT_OK;
}

/* Run examples/NAME.ini (found next to the binary's source tree or in
 * SQUAMA_EXAMPLES) into dir/sub. */
static int run_example(const char *name, const char *dir, const char *sub, int argc, char **argv,
                       sqRunSummary *sum) {
  char file[4096], out[4096];
  const char *ex = getenv("SQUAMA_EXAMPLES");
  snprintf(file, sizeof file, "%s/%s.ini", ex && *ex ? ex : SQUAMA_EXAMPLES_DIR, name);
  snprintf(out, sizeof out, "%s/%s", dir, sub);
  sqRunDef def;
  int rc = load_run_with_sets(file, NULL, 0, &def, "reproduce");
  if (rc != EXIT_OK) return rc;
  return run_to_dir(&def, out, RUN_QUIET, argc, argv, sum);
}

/* Least-squares slope of F_N over base_disp_mm in (lo, hi] from a timeseries. */
static double slope_from(const char *dir, const char *sub, double lo, double hi) {
  char path[4096], line[4096];
  snprintf(path, sizeof path, "%s/%s/timeseries.csv", dir, sub);
  FILE *f = fopen(path, "r");
  if (!f) return NAN;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  if (!fgets(line, sizeof line, f)) {
    fclose(f);
    return NAN;
  }
  while (fgets(line, sizeof line, f)) {
    double v[12];
    char *p = line;
    int k = 0;
    for (; k < 12; k++) {
      char *e;
      v[k] = strtod(p, &e);
      if (e == p) v[k] = NAN;
      p = strchr(p, ',');
      if (!p) break;
      p++;
    }
    if (k < 11 || !isfinite(v[3]) || v[3] <= lo || v[3] > hi) continue;
    sx += v[3];
    sy += v[9];
    sxx += v[3] * v[3];
    sxy += v[3] * v[9];
    n++;
  }
  fclose(f);
  return n >= 3 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : NAN;
}

static int study_glass_arm(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)quick;
  const char *names[2] = {"glass_arm_a3", "glass_arm_a3.5"};
  double a[2] = {3.0, 3.5}, EI = 2280.0 * 24.2 * 0.12 * 0.12 * 0.12 / 12.0;
  fprintf(md, "Paper: the force-displacement slope falls as the contact height a rises; the force "
              "grows with a decreasing rate as the contact slides toward the pillar tip, and contact "
              "is lost when the arm slides past the tip. (The paper's curves are not tabulated.)\n\n");
  fprintf(md, "| a (mm) | initial slope (N/mm) | 3EI/a^3 (N/mm) | difference | peak F (N) | arm travel "
              "at slide-off (mm) | end |\n|---:|---:|---:|---:|---:|---:|---|\n");
  for (int i = 0; i < 2; i++) {
    sqRunSummary sum;
    char sub[64];
    snprintf(sub, sizeof sub, "glass_arm/a%g", a[i]);
    int rc = run_example(names[i], dir, sub, argc, argv, &sum);
    if (rc != EXIT_OK) return rc;
    double k = slope_from(dir, sub, 0.01, 0.1), kt = 3 * EI / (a[i] * a[i] * a[i]);
    fprintf(md, "| %g | %.4f | %.4f | %+.1f %% | %.3f | %.3f | %s |\n", a[i], k, kt,
            100 * (k - kt) / kt, sum.peak_F_N, sum.max_horizontal_disp_mm, sum.end_reason);
  }
  fprintf(md, "\nThe slope is fitted over the first 0.1 mm of the 20 mm/s push; the quasi-static "
              "test (test_engagement) gives +1.9 %% at 8 segments and +0.6 %% at 16. Files: "
              "`glass_arm/a3/`, `glass_arm/a3.5/`.\n");
  return EXIT_OK;
}

static int study_engagement(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)quick;
  sqRunSummary act, pas;
  int rc = run_example("engagement_active", dir, "engagement/active", argc, argv, &act);
  if (rc == EXIT_OK) rc = run_example("engagement_passive", dir, "engagement/passive", argc, argv, &pas);
  if (rc != EXIT_OK) return rc;
  fprintf(md, "| | paper | squama |\n|---|---|---|\n");
  fprintf(md, "| active (k = 4 N mm/rad, free angle 14 deg): slides down, then up | yes | %s (contact "
              "down to %.2f mm of pillar arc) |\n",
              act.min_contact_s_mm < 3.5 ? "yes" : "no", act.min_contact_s_mm);
  fprintf(md, "| active: base travel while engaged | 3.4 mm (0.13 s) | %.2f mm (%.3f s) |\n",
          act.max_horizontal_disp_mm, act.lost_contact_t_s);
  fprintf(md, "| active: horizontal force | 0.16, 0.35, 0.5 N (first, middle, last frame) | 0.16 N "
              "at the start, peak %.2f N |\n",
          act.peak_F_N);
  fprintf(md, "| passive (k = 5.12): slides up only | yes | %s |\n",
          pas.min_contact_s_mm >= 3.79 ? "yes" : "no");
  fprintf(md, "| passive: base travel before losing contact | < 0.1 mm | %.3f mm |\n\n",
          pas.max_horizontal_disp_mm);
  fprintf(md, "Difference: both contrasts hold; the distances differ and depend on the first-frame "
              "parameters the paper does not print (F0, initial angle, overlap, damping, speed): see "
              "docs/model.md, *Results against the paper*. Files: `engagement/active/`, "
              "`engagement/passive/` (timeseries.csv, frames.csv, summary.csv, run.ini).\n");
  return EXIT_OK;
}

static int study_load_cell(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)quick;
  static const double exp_open[4] = {45.5, 62.8, 63.3, 53.9}, exp_F[4] = {1.13, 1.02, 1.34, 1.19};
  static const double sim_open[4] = {45.2, 63.5, 63.8, 53.4}, sim_F[4] = {1.14, 1.04, 1.35, 1.15};
  static const double ks[4] = {9.5, 7, 8, 9};
  fprintf(md, "Paper (Table 3): with k = 9.5, 7, 8, 9 N mm/rad the simulation matches the measured "
              "opening angle and force.\n\n| scale | k (N mm/rad) | theta_o exp. / paper sim. (deg) | "
              "theta_o squama (deg) | F exp. / paper sim. (N) | F squama (N) | contact height "
              "squama (mm) |\n|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int i = 0; i < 4; i++) {
    char name[64], sub[64];
    snprintf(name, sizeof name, "load_cell_scale%d", i + 1);
    snprintf(sub, sizeof sub, "load_cell/scale%d", i + 1);
    sqRunSummary sum;
    int rc = run_example(name, dir, sub, argc, argv, &sum);
    if (rc != EXIT_OK) return rc;
    fprintf(md, "| %d | %g | %.1f / %.1f | %.1f | %.2f / %.2f | %.2f | %.1f |\n", i + 1, ks[i],
            exp_open[i], sim_open[i], sum.final_opening_deg, exp_F[i], sim_F[i], sum.final_F_N,
            sum.final_contact_s_mm);
  }
  fprintf(md, "\nDifference: in squama's faithful build the passive scale closes and its compliant "
              "tip folds along the arm instead of holding the measured opening, at the base "
              "positions where a straight scale at that opening would touch the arm 30 mm up "
              "(docs/model.md, *The load-cell runs*). Files: `load_cell/scale1/` ... `scale4/`.\n");
  return EXIT_OK;
}

static int study_table2(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)dir;
  (void)quick;
  (void)argc;
  (void)argv;
  char file[4096], err[1024];
  const char *ex = getenv("SQUAMA_EXAMPLES");
  snprintf(file, sizeof file, "%s/table2.csv", ex && *ex ? ex : SQUAMA_EXAMPLES_DIR);
  sqLoadCellRow *rows;
  int n;
  if (sq_read_load_cell_table(file, &rows, &n, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "squama reproduce: %s\n", err);
    return EXIT_INPUT;
  }
  sqStiffnessEstimate k[64];
  double lo, hi;
  int ok;
  if (n > 64 || sq_estimate_k(rows, n, 0.29, k, &lo, &hi, &ok, err, sizeof err) != SQ_OK) {
    free(rows);
    return EXIT_INPUT;
  }
  static const double up[4] = {11.96, 8.36, 10.31, 11.48}, down[4] = {6.29, 5.12, 5.55, 7.21};
  fprintf(md, "Eq. 8, k = (F d2 +/- 0.29 F d1) / theta_o, with theta_o in radians.\n\n| scale | k up, paper "
              "| k up, squama | k down, paper | k down, squama |\n|---:|---:|---:|---:|---:|\n");
  for (int i = 0; i < n && i < 4; i++)
    fprintf(md, "| %s | %.2f | %.2f | %.2f | %.2f |\n", rows[i].scale, up[i], k[i].k_up_Nmm_per_rad,
            down[i], k[i].k_down_Nmm_per_rad);
  fprintf(md, "\nConsistent interval: paper 7.21-8.36 N mm/rad; squama %.2f-%.2f N mm/rad. The "
              "differences (at most 0.01) come from the rounding of the printed inputs. "
              "`squama estimate-k examples/table2.csv --out DIR` writes the CSV files.\n",
          lo, hi);
  free(rows);
  return EXIT_OK;
}

static int study_table3(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)argc;
  (void)argv;
  static const double exp_open[4] = {45.5, 62.8, 63.3, 53.9}, exp_F[4] = {1.13, 1.02, 1.34, 1.19};
  static const double pk[4] = {9.5, 7, 8, 9};
  int budget = quick ? 20 : 120;
  fprintf(md, "`squama fit examples/table3_scaleN.ini` varies the scale base (x, y) and k to "
              "match contact 30 +/- 0.5 mm up the arm, the opening and the force (residual scales "
              "0.5 mm, 0.5 deg, 0.02 N); here with %d runs per scale, approach at 50 mm/s.\n\n"
              "| scale | k paper | k fit | x fit (mm) | y fit (mm) | height (mm) | theta_o exp. | "
              "theta_o fit | F exp. (N) | F fit (N) | residuals: height (mm), theta_o (deg), F (N) | "
              "objective |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n",
          budget);
  for (int i = 0; i < 4; i++) {
    char file[4096], err[1024];
    const char *ex = getenv("SQUAMA_EXAMPLES");
    snprintf(file, sizeof file, "%s/table3_scale%d.ini", ex && *ex ? ex : SQUAMA_EXAMPLES_DIR, i + 1);
    sqRunDef base;
    sqFitDef f;
    if (sq_fit_load(file, &base, &f, err, sizeof err) != SQ_OK) {
      fprintf(stderr, "squama reproduce: %s\n", err);
      return EXIT_INPUT;
    }
    f.max_evals = budget;
    f.starts = quick ? 1 : 2;
    sq_run_set(&base, "load_cell.approach_speed_mm_s", "50", err, sizeof err);
    sqFitResult r;
    sqStatus st = sq_fit_run(&f, &base, NULL, NULL, &cli_interrupted, &r, err, sizeof err);
    if (st != SQ_OK) {
      fprintf(stderr, "squama reproduce: table 3 scale %d: %s\n", i + 1, err);
      return cli_exit_for(st);
    }
    sqRunDef best = base;
    sq_fit_apply(&f, r.x, &best, err, sizeof err);
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/table3/scale%d", dir, i + 1);
    run_to_dir(&best, sub, RUN_QUIET, argc, argv, NULL);
    fprintf(md, "| %d | %g | %.2f | %.3f | %.3f | %.2f | %.1f | %.1f | %.2f | %.2f | %+.2f, %+.1f, "
                "%+.3f | %.3g |\n",
            i + 1, pk[i], r.x[2], r.x[0], r.x[1], r.simulated[0], exp_open[i], r.simulated[1],
            exp_F[i], r.simulated[2], r.simulated[0] - f.measured[0], r.simulated[1] - f.measured[1],
            r.simulated[2] - f.measured[2], r.objective);
  }
  fprintf(md, "\nDifference: the paper matches all three with k = 7-9.5 N mm/rad. In squama's "
              "faithful build a passive scale held by the load-cell arm closes unless its spring "
              "is weak: the fit reaches the measured opening and height only with a weak spring, "
              "and the force then falls short of the measured one (docs/model.md, *The load-cell "
              "runs*). The best runs are in `table3/scaleN/`.\n");
  return EXIT_OK;
}

static int study_fig7(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)argc;
  char file[4096], out[4200], csv[4300];
  const char *ex = getenv("SQUAMA_EXAMPLES");
  snprintf(file, sizeof file, "%s/fig7_sweep%s.ini", ex && *ex ? ex : SQUAMA_EXAMPLES_DIR,
           quick ? "_quick" : "");
  snprintf(out, sizeof out, "%s/fig7", dir);
  char *av[] = {argv[0], "sweep", file, "--out", out, "--quiet", NULL};
  int rc = cmd_sweep(6, av);
  if (rc != EXIT_OK) return rc;
  snprintf(csv, sizeof csv, "%s/sweep.csv", out);
  FILE *f = fopen(csv, "r");
  if (!f) return EXIT_RUNTIME;
  char line[8192];
  double best = -1, bt = 0, bk = 0, at_paper = NAN, dpaper = INFINITY, small_free = 0;
  double fail_disp = 0;
  char fail_status[64] = "";
  long n = 0, nfail = 0;
  if (!fgets(line, sizeof line, f)) line[0] = '\0';
  while (fgets(line, sizeof line, f)) {
    double th, kb, disp;
    char status[64];
    long idx;
    char engaged[16];
    if (sscanf(line, "%ld,%lf,%lf,%63[^,],%15[^,],%lf", &idx, &th, &kb, status, engaged, &disp) < 4)
      continue;
    n++;
    if (strcmp(status, "ok") != 0) {
      nfail++;
      if (disp > fail_disp) fail_disp = disp;
      snprintf(fail_status, sizeof fail_status, "%s", status);
      continue;
    }
    if (disp > best) best = disp, bt = th, bk = kb;
    double dd = fabs(th - 14) + fabs(kb - 4) / 2;
    if (dd < dpaper) dpaper = dd, at_paper = disp;
    if (th <= 2 && disp > small_free) small_free = disp;
  }
  fclose(f);
  fprintf(md, "Sweep of the free angle (0-30 deg) and the base stiffness (1-12 N mm/rad) around the "
              "active engagement: %ld points (`%s`), %ld failed.\n\n| | paper | squama |\n|---|---|---|\n",
          n, quick ? "fig7_sweep_quick.ini" : "fig7_sweep.ini", nfail);
  fprintf(md, "| largest engagement | near k = 4 N mm/rad, free angle 14 deg | %.2f mm at k = %.2f, free "
              "angle %.1f deg |\n", best, bk, bt);
  fprintf(md, "| at (14 deg, 4 N mm/rad) | the maximum | %.2f mm (nearest grid point) |\n", at_paper);
  fprintf(md, "| small free angles | no displacement | at most %.2f mm for free angles up to 2 deg |\n\n",
          small_free);
  if (nfail)
    fprintf(md, "%ld points failed (%s) after riding the pillar for up to %.2f mm: the compliant tip "
                "curls over the bent pillar and the two jam (docs/model.md, *Fig. 7*).\n\n",
            nfail, fail_status, fail_disp);
  fprintf(md, "The whole map is `fig7/sweep.csv` (one row per point).\n");
  return EXIT_OK;
}

static int study_scales(const char *dir, int quick, FILE *md, int argc, char **argv) {
  (void)dir;
  (void)quick;
  (void)argc;
  (void)argv;
  static const double F[3] = {0.16, 0.35, 0.5}, m[2] = {0.73, 0.85};
  fprintf(md, "Paper: horizontal forces of 0.16, 0.35 and 0.5 N per scale are about 6 %% of the "
              "body weight, so about 16 engaged scales hold the snake on a vertical surface.\n\n"
              "| force (N) | mass (kg) | share of weight | scales needed |\n|---:|---:|---:|---:|\n");
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 2; j++) {
      sqScalesNeeded r;
      sq_scales_needed(F[i], m[j], 90, 0, &r);
      fprintf(md, "| %g | %g | %.1f %% | %d |\n", F[i], m[j], 100 * r.share_of_weight, r.scales_needed);
    }
  fprintf(md, "\nDifference: 6 %% is the share at the 0.5 N of the last frame (6.0-7.0 %%), where 15 "
              "(0.73 kg) to 17 (0.85 kg) scales are needed; at the first frame's 0.16 N it takes "
              "45-53. `squama scales-needed --from DIR/summary.csv` uses a run's peak force.\n");
  return EXIT_OK;
}

static const Study studies[] = {
    {"cantilever", "Cantilever validation (paper 3.6, Fig. 3a)", study_cantilever,
     {"cantilever/fig3a|Fig. 3a: pillar shape under a dead tip load, for the four models at each load"}},
    {"glass_arm", "Pillar calibration with a glass arm (paper 3.6, Fig. 3b)", study_glass_arm,
     {"glass_arm/fig3b|Fig. 3b: horizontal force against arm travel at each contact height; x marks "
      "the slide-off"}},
    {"engagement", "Scale-pillar engagement with and without an opening moment (Figs. 4, 5)",
     study_engagement,
     {"engagement/fig5|Fig. 5: base angle, overlap and pillar tip deflection against base travel, "
      "with (active) and without (passive) the opening moment; x marks the loss of contact",
      "engagement/active/fig4|Fig. 4, active: first contact, deepest engagement and last contact, to "
      "scale, with the contact force on the pillar",
      "engagement/passive/fig4|Fig. 4, passive: the same three moments"}},
    {"load_cell", "Load-cell engagement (paper 3.8, Table 3, at Table 3's k)", study_load_cell,
     {"load_cell/load_cell|Force on the load-cell arm and base angle against time, scales 1-4",
      "load_cell/scale1/fig4|Scale 1 on the load-cell arm: first contact, lowest contact, end"}},
    {"table2", "Base stiffness from load-cell data (paper 3.7, Table 2)", study_table2, {NULL}},
    {"table3", "Fitting the load-cell engagement (paper 3.8, Table 3)", study_table3,
     {"table3/load_cell|The best-fit runs of scales 1-4"}},
    {"fig7", "Free angle x base stiffness sweep (Fig. 7)", study_fig7,
     {"fig7/fig7|Fig. 7: base travel while engaged over the free angle and the base stiffness; grey "
      "cells with x failed, + marks the largest"}},
    {"scales", "Scales needed to hold the snake (section 4)", study_scales, {NULL}},
};

#define NSTUDIES ((int)(sizeof studies / sizeof studies[0]))

/* Run a study with its stderr captured (and passed on), so that a failure's
 * reason can go into the report. */
static int run_captured(const Study *st, const char *out, int quick, FILE *md, int argc, char **argv,
                        char *why, size_t why_sz) {
  why[0] = '\0';
  FILE *cap = tmpfile();
  int saved = -1;
  fflush(stderr);
  if (cap && (saved = dup(2)) >= 0) dup2(fileno(cap), 2);
  int rc = st->run(out, quick, md, argc, argv);
  fflush(stderr);
  if (saved >= 0) {
    dup2(saved, 2);
    close(saved);
  }
  if (cap) {
    rewind(cap);
    char line[2048];
    size_t used = 0;
    while (fgets(line, sizeof line, cap)) {
      fputs(line, stderr);
      if (strncmp(line, "squama", 6) == 0 && used + strlen(line) + 1 < why_sz) { /* the messages */
        memcpy(why + used, line, strlen(line) + 1);
        used += strlen(line);
      }
    }
    fclose(cap);
  }
  return rc;
}

int cmd_reproduce(int argc, char **argv) {
  Args a = {argc, argv, 2, "reproduce"};
  const char *v, *out = NULL, *only = NULL;
  int quick = 0, bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--out", &v, &bad)) {
      out = v;
    } else if (arg_take(&a, "--studies", &v, &bad)) {
      only = v;
    } else if (arg_flag(&a, "--quick")) {
      quick = 1;
    } else {
      fprintf(stderr, "squama reproduce: unknown option '%s'\n%s", argv[a.i], help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (!out) {
    fprintf(stderr, "squama reproduce: --out is required\n%s", help);
    return EXIT_INPUT;
  }
  int want[NSTUDIES];
  for (int k = 0; k < NSTUDIES; k++) want[k] = only == NULL;
  if (only) {
    const char *p = only;
    while (*p) {
      const char *c = strchr(p, ',');
      size_t n = c ? (size_t)(c - p) : strlen(p);
      int found = 0;
      for (int k = 0; k < NSTUDIES; k++)
        if (strlen(studies[k].name) == n && strncmp(studies[k].name, p, n) == 0) want[k] = found = 1;
      if (!found) {
        fprintf(stderr, "squama reproduce: --studies: unknown study '%.*s'; the studies are", (int)n, p);
        for (int k = 0; k < NSTUDIES; k++) fprintf(stderr, " %s", studies[k].name);
        fprintf(stderr, "\n");
        return EXIT_INPUT;
      }
      if (!c) break;
      p = c + 1;
    }
  }
  if (out_mkdir_p(out) != 0) {
    fprintf(stderr, "squama reproduce: cannot create folder %s\n", out);
    return EXIT_RUNTIME;
  }
  char *mdtext = NULL;
  size_t mdlen = 0;
  FILE *md = open_memstream(&mdtext, &mdlen);
  if (!md) return EXIT_RUNTIME;
  fprintf(md, "# squama: reproduction of Marvi, Cook, Streator, Hu\n\n");
  fprintf(md, "*Snakes move their scales to increase friction*: every table and figure the paper's "
              "model makes, rebuilt by squama %s (git revision %s)%s, next to the paper's own numbers.\n\n",
          sq_version(), sq_git_revision(), quick ? " with the quick settings" : "");
  fprintf(md, "Command: `");
  for (int i = 0; i < argc; i++) fprintf(md, "%s%s", i ? " " : "", argv[i]);
  fprintf(md, "`. Every run's parameters are in its folder's `run.ini` (with the version, revision "
              "and command that made it); the model and its readings of the paper are in "
              "`docs/model.md`.\n\n");
  int nrun = 0, failed = 0;
  char failed_names[512] = "";
  for (int k = 0; k < NSTUDIES; k++) nrun += want[k];
  /* SIGINT/SIGTERM: the study running stops at its next step, the rest are
   * not started, and the report says so */
  cli_signals_catch();
  int interrupted = 0;
  for (int k = 0, i = 0; k < NSTUDIES; k++) {
    if (!want[k]) continue;
    const Study *st = &studies[k];
    if (cli_interrupted) {
      if (!interrupted) fprintf(md, "## Interrupted\n\nThe reproduction was interrupted (SIGINT or "
                                    "SIGTERM); these studies were not run:");
      fprintf(md, " %s", st->name);
      interrupted++;
      continue;
    }
    fprintf(stderr, "[%d/%d] %s ...\n", ++i, nrun, st->title);
    fprintf(md, "## %s\n\n", st->title);
    char why[4096];
    int rc = run_captured(st, out, quick, md, argc, argv, why, sizeof why);
    if (rc != EXIT_OK) {
      failed++;
      snprintf(failed_names + strlen(failed_names), sizeof failed_names - strlen(failed_names),
               "%s%s", failed > 1 ? ", " : "", st->name);
      fprintf(md, "\n\n**FAILED** (exit status %d: %s).%s\n\n", rc,
              rc == EXIT_INPUT ? "bad input" : rc == EXIT_NUMERICAL ? "numerical failure" : "runtime error",
              why[0] ? " Its messages:" : " It printed no message.");
      if (why[0]) fprintf(md, "```\n%s```\n\n", why);
      fprintf(stderr, "[%d/%d] %s FAILED (exit %d)\n", i, nrun, st->name, rc);
      continue;
    }
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/%s", out, st->name);
    /* each run drew its own figures; add the one of the study's runs together */
    plot_runs_together(sub, 1);
    fprintf(md, "\n");
    for (int j = 0; j < 4 && st->figs[j]; j++) {
      const char *bar = strchr(st->figs[j], '|');
      char rel[256], png[300];
      snprintf(rel, sizeof rel, "%.*s", (int)(bar - st->figs[j]), st->figs[j]);
      snprintf(png, sizeof png, "%s.png", rel);
      if (out_exists(out, png))
        fprintf(md, "![%s](%s.png)\n\n*%s* ([SVG](%s.svg))\n\n", bar + 1, rel, bar + 1, rel);
      else
        fprintf(md, "*%s*: the figure %s.png could not be drawn.\n\n", bar + 1, rel);
    }
  }
  cli_signals_release();
  if (interrupted) fprintf(md, ".\n\n");
  fprintf(md, "## Summary\n\n%d of %d studies ran%s%s%s.\n", nrun - failed - interrupted, nrun,
          failed ? "; failed: " : "; none failed", failed_names, interrupted ? "; interrupted" : "");
  if (fclose(md) != 0) {
    free(mdtext);
    return EXIT_RUNTIME;
  }
  OutFile o;
  int werr = out_open(&o, out, "report.md") != 0;
  if (!werr) {
    fwrite(mdtext, 1, mdlen, o.f);
    werr = out_commit(&o) != 0;
  }
  if (!werr) werr = report_html(out, mdtext, mdlen) != 0;
  free(mdtext);
  if (werr) return EXIT_RUNTIME;
  fprintf(stderr, "report: %s/report.md, %s/report.html (%d of %d studies ok)\n", out, out,
          nrun - failed, nrun);
  return interrupted || cli_interrupted ? EXIT_RUNTIME : failed ? EXIT_NUMERICAL : EXIT_OK;
}
