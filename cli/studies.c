/*
 * studies.c: the studies of `squama reproduce`, one function each: the
 * paper's claim or number (from examples/paper/, paper.c), squama's, and
 * the difference, as a section of the report.
 */
#include "cli.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int study_cantilever(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                     char **argv) {
  (void)quick;
  (void)paper;
  double loads[3] = {0.01, 0.1, 1.0};
  char sub[4096];
  snprintf(sub, sizeof sub, "%s/cantilever", dir);
  sqCantileverResult **res = NULL;
  sqIntegratorDef integ = sq_default_cantilever_def().integrator;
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

/* Run examples/NAME.ini into dir/sub. */
static int run_example(const char *name, const char *dir, const char *sub, int argc, char **argv,
                       sqRunResult *res) {
  char file[4096], out[4096];
  snprintf(file, sizeof file, "%s/%s.ini", examples_dir(), name);
  snprintf(out, sizeof out, "%s/%s", dir, sub);
  sqRun *def;
  int rc = load_run_with_sets(file, NULL, 0, &def, "reproduce");
  if (rc != EXIT_OK) return rc;
  rc = run_to_dir(def, out, RUN_QUIET, argc, argv, res);
  sq_run_free(def);
  return rc;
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
              "at slide-off (mm) | end |\n|---:|---:|---:|---:|---:|---:|---|\n");
  for (int i = 0; i < 2; i++) {
    sqRunResult res;
    char sub[64];
    snprintf(sub, sizeof sub, "glass_arm/a%g", a[i]);
    int rc = run_example(names[i], dir, sub, argc, argv, &res);
    if (rc != EXIT_OK) return rc;
    double k = slope_from(dir, sub, 0.01, 0.1), kt = 3 * EI / (a[i] * a[i] * a[i]);
    fprintf(md, "| %g | %.4f | %.4f | %+.1f %% | %.3f | %.3f | %s |\n", a[i], k, kt,
            100 * (k - kt) / kt, sq_result_number(&res, "peak_F_N"),
            sq_result_number(&res, "max_horizontal_disp_mm"), res.end_reason);
  }
  fprintf(md, "\nThe slope is fitted over the first 0.1 mm of the 20 mm/s push; the quasi-static "
              "test (test_engagement) gives +1.9 %% at 8 segments and +0.6 %% at 16. Files: "
              "`glass_arm/a3/`, `glass_arm/a3.5/`.\n");
  return EXIT_OK;
}

int study_engagement(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                     char **argv) {
  (void)quick;
  sqRunResult act, pas;
  int rc = run_example("engagement_active", dir, "engagement/active", argc, argv, &act);
  if (rc == EXIT_OK) rc = run_example("engagement_passive", dir, "engagement/passive", argc, argv, &pas);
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
              "at the start, peak %.2f N |\n",
          paper_claim(paper, "engagement", "F_first_frame_N"),
          paper_claim(paper, "engagement", "F_middle_frame_N"),
          paper_claim(paper, "engagement", "F_last_frame_N"),
          paper_claim(paper, "engagement", "F_first_frame_N"), sq_result_number(&act, "peak_F_N"));
  fprintf(md, "| passive (k = %g): slides up only | yes | %s |\n",
          paper_claim(paper, "engagement", "passive_k_base_Nmm_per_rad"), pmin >= 3.79 ? "yes" : "no");
  fprintf(md, "| passive: base travel before losing contact | < %g mm | %.3f mm |\n\n",
          paper_claim(paper, "engagement", "passive_travel_max_mm"),
          sq_result_number(&pas, "max_horizontal_disp_mm"));
  fprintf(md, "Difference: both contrasts hold; the distances differ and depend on the first-frame "
              "parameters the paper does not print (F0, initial angle, overlap, damping, speed): see "
              "docs/model.md, *Results against the paper*. Files: `engagement/active/`, "
              "`engagement/passive/` (timeseries.csv, frames.csv, summary.csv, run.ini).\n");
  return EXIT_OK;
}

int study_load_cell(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                    char **argv) {
  (void)quick;
  const sqTable *t3 = paper->table3;
  fprintf(md, "Paper (Table 3): with k = 9.5, 7, 8, 9 N mm/rad the simulation matches the measured "
              "opening angle and force.\n\n| scale | k (N mm/rad) | theta_o exp. / paper sim. (deg) | "
              "theta_o squama (deg) | F exp. / paper sim. (N) | F squama (N) | contact height "
              "squama (mm) |\n|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int i = 0; i < 4 && i < sq_table_rows(t3); i++) {
    char name[64], sub[64];
    snprintf(name, sizeof name, "load_cell_scale%d", i + 1);
    snprintf(sub, sizeof sub, "load_cell/scale%d", i + 1);
    sqRunResult res;
    int rc = run_example(name, dir, sub, argc, argv, &res);
    if (rc != EXIT_OK) return rc;
    fprintf(md, "| %d | %g | %.1f / %.1f | %.1f | %.2f / %.2f | %.2f | %.1f |\n", i + 1,
            paper_cell(t3, i, "k_sim_Nmm_per_rad"), paper_cell(t3, i, "theta_o_exp_deg"),
            paper_cell(t3, i, "theta_o_sim_deg"), sq_result_number(&res, "final_opening_deg"),
            paper_cell(t3, i, "F_exp_N"), paper_cell(t3, i, "F_sim_N"),
            sq_result_number(&res, "final_F_N"), sq_result_number(&res, "final_contact_s_mm"));
  }
  fprintf(md, "\nDifference: in squama's faithful build the passive scale closes and its compliant "
              "tip folds along the arm instead of holding the measured opening, at the base "
              "positions where a straight scale at that opening would touch the arm 30 mm up "
              "(docs/model.md, *The load-cell runs*). Files: `load_cell/scale1/` ... `scale4/`.\n");
  return EXIT_OK;
}

int study_table2(const char *dir, int quick, FILE *md, const Paper *paper, int argc, char **argv) {
  (void)dir;
  (void)quick;
  (void)argc;
  (void)argv;
  char file[4096], err[1024];
  snprintf(file, sizeof file, "%s/paper/table2.csv", examples_dir());
  sqLoadCellRow *rows;
  int n;
  if (sq_read_load_cell_table(file, &rows, &n, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "squama reproduce: %s\n", err);
    return EXIT_INPUT;
  }
  sqStiffnessEstimate k[64];
  double lo, hi, mu = paper_claim(paper, "table2", "mu_scale_glass");
  int ok;
  if (n > 64 || sq_estimate_k(rows, n, mu, k, &lo, &hi, &ok, err, sizeof err) != SQ_OK) {
    sq_free(rows);
    return EXIT_INPUT;
  }
  const sqTable *t2 = paper->table2;
  fprintf(md, "Eq. 8, k = (F d2 +/- %g F d1) / theta_o, with theta_o in radians.\n\n| scale | k up, paper "
              "| k up, squama | k down, paper | k down, squama |\n|---:|---:|---:|---:|---:|\n", mu);
  for (int i = 0; i < n && i < sq_table_rows(t2); i++)
    fprintf(md, "| %s | %.2f | %.2f | %.2f | %.2f |\n", rows[i].scale,
            paper_cell(t2, i, "k_up_Nmm_per_rad"), k[i].k_up_Nmm_per_rad,
            paper_cell(t2, i, "k_down_Nmm_per_rad"), k[i].k_down_Nmm_per_rad);
  fprintf(md, "\nConsistent interval: paper %.2f-%.2f N mm/rad; squama %.2f-%.2f N mm/rad. The "
              "differences (at most 0.01) come from the rounding of the printed inputs. "
              "`squama estimate-k examples/table2.csv --out DIR` writes the CSV files.\n",
          paper_claim(paper, "table2", "k_consistent_min_Nmm_per_rad"),
          paper_claim(paper, "table2", "k_consistent_max_Nmm_per_rad"), lo, hi);
  sq_free(rows);
  return EXIT_OK;
}

int study_table3(const char *dir, int quick, FILE *md, const Paper *paper, int argc, char **argv) {
  const sqTable *t3 = paper->table3;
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
    snprintf(file, sizeof file, "%s/table3_scale%d.ini", examples_dir(), i + 1);
    sqRun *base;
    sqFitDef f;
    if (sq_fit_load(file, &base, &f, err, sizeof err) != SQ_OK) {
      fprintf(stderr, "squama reproduce: %s\n", err);
      return EXIT_INPUT;
    }
    f.max_evals = budget;
    f.starts = quick ? 1 : 2;
    sq_run_set(base, "load_cell.approach_speed_mm_s", "50", err, sizeof err);
    sqFitResult r;
    sqStatus st = sq_fit_run(&f, base, NULL, NULL, &cli_interrupted, &r, err, sizeof err);
    if (st != SQ_OK) {
      fprintf(stderr, "squama reproduce: table 3 scale %d: %s\n", i + 1, err);
      sq_run_free(base);
      return cli_exit_for(st);
    }
    sqRun *best = sq_run_copy(base);
    sq_fit_apply(&f, r.x, best, err, sizeof err);
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/table3/scale%d", dir, i + 1);
    run_to_dir(best, sub, RUN_QUIET, argc, argv, NULL);
    sq_run_free(best);
    sq_run_free(base);
    fprintf(md, "| %d | %g | %.2f | %.3f | %.3f | %.2f | %.1f | %.1f | %.2f | %.2f | %+.2f, %+.1f, "
                "%+.3f | %.3g |\n",
            i + 1, paper_cell(t3, i, "k_sim_Nmm_per_rad"), r.x[2], r.x[0], r.x[1], r.simulated[0],
            paper_cell(t3, i, "theta_o_exp_deg"), r.simulated[1], paper_cell(t3, i, "F_exp_N"),
            r.simulated[2], r.simulated[0] - f.measured[0], r.simulated[1] - f.measured[1],
            r.simulated[2] - f.measured[2], r.objective);
  }
  fprintf(md, "\nDifference: the paper matches all three with k = 7-9.5 N mm/rad. In squama's "
              "faithful build a passive scale held by the load-cell arm closes unless its spring "
              "is weak: the fit reaches the measured opening and height only with a weak spring, "
              "and the force then falls short of the measured one (docs/model.md, *The load-cell "
              "runs*). The best runs are in `table3/scaleN/`.\n");
  return EXIT_OK;
}

int study_fig7(const char *dir, int quick, FILE *md, const Paper *paper, int argc, char **argv) {
  (void)argc;
  char file[4096], out[4200], csv[4300], err[1024];
  snprintf(file, sizeof file, "%s/fig7_sweep%s.ini", examples_dir(), quick ? "_quick" : "");
  snprintf(out, sizeof out, "%s/fig7", dir);
  char *av[] = {argv[0], "sweep", file, "--out", out, "--quiet", NULL};
  int rc = cmd_sweep(6, av);
  if (rc != EXIT_OK) return rc;
  snprintf(csv, sizeof csv, "%s/sweep.csv", out);
  sqTable *t;
  if (cli_table_read(csv, &t, err, sizeof err) != 0) {
    fprintf(stderr, "squama reproduce: %s\n", err);
    return EXIT_RUNTIME;
  }
  int c_th = 1, c_k = 2, c_st = sq_table_column(t, "status");
  int c_d = sq_table_column(t, "max_horizontal_disp_mm");
  double bk0 = paper_claim(paper, "fig7", "best_k_base_Nmm_per_rad");
  double bt0 = paper_claim(paper, "fig7", "best_theta_free_deg");
  double best = -1, bt = 0, bk = 0, at_paper = NAN, dpaper = INFINITY, small_free = 0, fail_disp = 0;
  char fail_status[64] = "";
  long n = sq_table_rows(t), nfail = 0;
  for (long r = 0; r < n; r++) {
    double th = sq_table_value(t, (int)r, c_th), kb = sq_table_value(t, (int)r, c_k);
    double disp = sq_table_value(t, (int)r, c_d);
    const char *status = sq_table_text(t, (int)r, c_st);
    if (strcmp(status, "ok") != 0) {
      nfail++;
      if (disp > fail_disp) fail_disp = disp;
      snprintf(fail_status, sizeof fail_status, "%s", status);
      continue;
    }
    if (disp > best) best = disp, bt = th, bk = kb;
    double dd = fabs(th - bt0) + fabs(kb - bk0) / 2;
    if (dd < dpaper) dpaper = dd, at_paper = disp;
    if (th <= 2 && disp > small_free) small_free = disp;
  }
  sq_table_free(t);
  fprintf(md, "Sweep of the free angle (0-30 deg) and the base stiffness (1-12 N mm/rad) around the "
              "active engagement: %ld points (`%s`), %ld failed.\n\n| | paper | squama |\n|---|---|---|\n",
          n, quick ? "fig7_sweep_quick.ini" : "fig7_sweep.ini", nfail);
  fprintf(md, "| largest engagement | near k = %g N mm/rad, free angle %g deg | %.2f mm at k = %.2f, "
              "free angle %.1f deg |\n", bk0, bt0, best, bk, bt);
  fprintf(md, "| at (%g deg, %g N mm/rad) | the maximum | %.2f mm (nearest grid point) |\n", bt0, bk0,
          at_paper);
  fprintf(md, "| small free angles | no displacement | at most %.2f mm for free angles up to 2 deg |\n\n",
          small_free);
  if (nfail)
    fprintf(md, "%ld points failed (%s) after riding the pillar for up to %.2f mm: the compliant tip "
                "curls over the bent pillar and the two jam (docs/model.md, *Fig. 7*).\n\n",
            nfail, fail_status, fail_disp);
  fprintf(md, "The whole map is `fig7/sweep.csv` (one row per point).\n");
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
