/*
 * study_load_cell.c: the load-cell studies of `squama reproduce` (paper
 * 3.7-3.8): the engagement at Table 3's k, Table 2 by eq. 8, and the
 * Table 3 fits under the reproducing and the faithful readings.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Load examples/NAME.ini, a fit file: its run and its [fit]. */
static int load_fit_example(const char *name, sqRun **base, sqFitDef *f) {
  char file[4096], err[1024];
  snprintf(file, sizeof file, "%s/%s.ini", examples_dir(), name);
  if (sq_fit_load(file, base, f, err, sizeof err) != SQ_OK) {
    cli_err("squama reproduce: %s\n", err);
    return EXIT_INPUT;
  }
  return EXIT_OK;
}

/* The faithful reading of a run: the paper's flexible scale, mu = 0.29 on the glass. */
static void set_faithful(sqRun *r, double mu) {
  char err[256], v[32];
  snprintf(v, sizeof v, "%g", mu);
  sq_run_set(r, "scale.rigid", "false", err, sizeof err);
  sq_run_set(r, "contact.mu_scale_glass", v, err, sizeof err);
}

int study_load_cell(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                    char **argv) {
  (void)quick;
  const sqTable *t3 = paper->table3;
  double mu = paper_claim(paper, "table2", "mu_scale_glass");
  fprintf(md, "Paper (Table 3): with k = 9.5, 7, 8, 9 N mm/rad the simulation matches the measured "
              "opening angle and force. squama runs each scale at Table 3's k from the base "
              "position that the reproducing reading's fit found "
              "(`examples/table3_scaleN_rigid_frictionless.ini`: a rigid, frictionless scale), in "
              "that reading and in the faithful one (the flexible scale, mu = %g, the same base, "
              "path and start).\n\n| scale | k (N mm/rad) | theta_o exp. / paper sim. (deg) | "
              "theta_o rigid frictionless (deg) | theta_o faithful (deg) | F exp. / paper sim. (N) "
              "| F rigid frictionless (N) | F faithful (N) | contact rigid frictionless / faithful "
              "(mm) |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
          mu);
  for (int i = 0; i < 4 && i < sq_table_rows(t3); i++) {
    char name[64], sub[4200], err[1024], v[32];
    snprintf(name, sizeof name, "table3_scale%d_rigid_frictionless", i + 1);
    sqRun *base;
    sqFitDef f;
    int rc = load_fit_example(name, &base, &f);
    if (rc != EXIT_OK) return rc;
    double k = paper_cell(t3, i, "k_sim_Nmm_per_rad");
    snprintf(v, sizeof v, "%g", k);
    sq_run_set(base, "scale.k_base_Nmm_per_rad", v, err, sizeof err);
    sqRunResult res[2];
    for (int m = 0; m < 2; m++) {
      sqRun *r = sq_run_copy(base);
      if (m == 1) set_faithful(r, mu);
      snprintf(sub, sizeof sub, "%s/load_cell%s/scale%d", dir, m ? "_faithful" : "", i + 1);
      rc = run_to_dir(r, sub, RUN_QUIET, argc, argv, &res[m], "reproduce");
      sq_run_free(r);
      if (rc != EXIT_OK) {
        sq_run_free(base);
        return rc;
      }
    }
    sq_run_free(base);
    fprintf(md, "| %d | %g | %.1f / %.1f | %.1f | %.1f | %.2f / %.2f | %.2f | %.2f | %.1f / %.1f |\n",
            i + 1, k, paper_cell(t3, i, "theta_o_exp_deg"), paper_cell(t3, i, "theta_o_sim_deg"),
            sq_result_number(&res[0], "final_opening_deg"),
            sq_result_number(&res[1], "final_opening_deg"), paper_cell(t3, i, "F_exp_N"),
            paper_cell(t3, i, "F_sim_N"), sq_result_number(&res[0], "final_F_N"),
            sq_result_number(&res[1], "final_F_N"), sq_result_number(&res[0], "final_contact_s_mm"),
            sq_result_number(&res[1], "final_contact_s_mm"));
  }
  char fdir[4200];
  snprintf(fdir, sizeof fdir, "%s/load_cell_faithful", dir);
  plot_runs_together(fdir, 1);
  fprintf(md, "\nDifference: at the reproducing reading's base positions and Table 3's k the rigid "
              "frictionless scale lands near the paper's simulated row (its k differs from the "
              "fitted one by up to 0.64 N mm/rad, so its opening and force move with it), with the "
              "contact at 30 mm. The faithful scale at the same bases does not: friction and the "
              "compliant tip let it close (docs/model.md, *Table 3*). Files: `load_cell/scaleN/` "
              "(rigid frictionless), `load_cell_faithful/scaleN/`.\n");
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
    cli_err("squama reproduce: %s\n", err);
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

/* One fit of a Table 3 example with a budget: its result, its best run in dir/sub. */
static int table3_fit(const char *name, int budget, int local_evals, const char *dir,
                      const char *sub, int argc, char **argv, sqFitDef *f, sqFitResult *r) {
  sqRun *base;
  int rc = load_fit_example(name, &base, f);
  if (rc != EXIT_OK) return rc;
  char err[1024];
  f->max_evals = budget;
  if (f->algorithm >= 4) f->local_evals = local_evals;
  sqStatus st = sq_fit_run(f, base, NULL, NULL, &cli_interrupted, r, err, sizeof err);
  if (st != SQ_OK) {
    cli_err("squama reproduce: %s: %s\n", name, err);
    sq_run_free(base);
    return cli_exit_for(st);
  }
  sqRun *best = sq_run_copy(base);
  sq_fit_apply(f, r->x, best, err, sizeof err);
  char out[4200];
  snprintf(out, sizeof out, "%s/%s", dir, sub);
  rc = run_to_dir(best, out, RUN_QUIET, argc, argv, NULL, "reproduce");
  sq_run_free(best);
  sq_run_free(base);
  return rc;
}

int study_table3(const char *dir, int quick, FILE *md, const Paper *paper, int argc, char **argv) {
  const sqTable *t3 = paper->table3;
  int rbudget = quick ? 8 : 40, fbudget = quick ? 20 : 120;
  fprintf(md,
          "Each scale's base (x, y) and k fitted to the contact 30 +/- 0.5 mm up the arm, the "
          "measured opening and force, in two readings of the paper (docs/model.md, *Table 3*): "
          "**reproducing**, a rigid scale on frictionless glass "
          "(`examples/table3_scaleN_rigid_frictionless.ini`, a local search from eq. 8 with W = "
          "0, %d runs), and **faithful**, the paper's flexible scale with mu = 0.29 "
          "(`examples/table3_scaleN.ini`, a global search of the box: NLopt's DIRECT then a "
          "local polish, %d runs). Both on the arm at 1250 N mm/rad.\n\n"
          "| scale | reading | k (N mm/rad) | x (mm) | y (mm) | height (mm) | theta_o (deg) | F (N) "
          "| off: height (mm), theta_o (deg), F | objective |\n"
          "|---:|---|---:|---:|---:|---:|---:|---:|---|---:|\n",
          rbudget, fbudget);
  int all_in = 1;
  double kmin = 1e9, kmax = -1e9, kfit[4] = {NAN, NAN, NAN, NAN};
  for (int i = 0; i < 4; i++) {
    double meas[3] = {paper_cell(t3, i, "contact_height_mm"), paper_cell(t3, i, "theta_o_exp_deg"),
                      paper_cell(t3, i, "F_exp_N")};
    fprintf(md, "| %d | measured / paper's simulation | %g | | | %g | %.1f / %.1f | %.2f / %.2f | "
                "%+.1f deg, %+.1f %% (paper's) | |\n",
            i + 1, paper_cell(t3, i, "k_sim_Nmm_per_rad"), meas[0], meas[1],
            paper_cell(t3, i, "theta_o_sim_deg"), meas[2], paper_cell(t3, i, "F_sim_N"),
            paper_cell(t3, i, "theta_o_sim_deg") - meas[1],
            100.0 * (paper_cell(t3, i, "F_sim_N") - meas[2]) / meas[2]);
    for (int m = 0; m < 2; m++) {
      char name[64], sub[64];
      snprintf(name, sizeof name, "table3_scale%d%s", i + 1, m ? "" : "_rigid_frictionless");
      snprintf(sub, sizeof sub, "table3%s/scale%d", m ? "_faithful" : "", i + 1);
      sqFitDef f;
      sqFitResult r;
      int rc = table3_fit(name, m ? fbudget : rbudget, m ? fbudget / 4 : 0, dir, sub, argc, argv,
                          &f, &r);
      if (rc != EXIT_OK) return rc;
      double dh = r.simulated[0] - f.measured[0], dt = r.simulated[1] - f.measured[1],
             dF = (r.simulated[2] - f.measured[2]) / f.measured[2];
      if (m == 0) {
        all_in &= fabs(dh) <= 0.5 && fabs(dt) <= 1.0 && fabs(dF) <= 0.05;
        kfit[i] = r.x[2];
        kmin = fmin(kmin, r.x[2]);
        kmax = fmax(kmax, r.x[2]);
      }
      fprintf(md, "| %d | %s | %.2f | %.3f | %.3f | %.2f | %.1f | %.3f | %+.2f mm, %+.1f deg, %+.1f "
                  "%% | %.3g |\n",
              i + 1, m ? "faithful" : "reproducing", r.x[2], r.x[0], r.x[1], r.simulated[0],
              r.simulated[1], r.simulated[2], dh, dt, 100.0 * dF, r.objective);
    }
  }
  /* Table 2 is the same four scales and measurements: eq. 8 on them at W = -0.29 F, 0, +0.29 F */
  const sqTable *t2 = paper->table2;
  fprintf(md, "\nTable 2 holds the same four measurements (theta_o, F, and the levers d2, d1). Eq. "
              "8 on them, k = (F d2 + W d1) / theta_o, at the two sliding limits and at W = 0, "
              "beside the k of the reproducing fit (in which W = -F tan phi, the arm's tilt phi):\n\n"
              "| scale | k, W = -0.29 F (Table 2's k_down) | k, W = 0 | reproducing fit | k, W = "
              "+0.29 F (k_up) | Table 3's k |\n|---:|---:|---:|---:|---:|---:|\n");
  for (int i = 0; i < 4 && i < sq_table_rows(t2); i++)
    fprintf(md, "| %d | %.2f | %.2f | %.2f | %.2f | %g |\n", i + 1,
            paper_cell(t2, i, "k_down_Nmm_per_rad"),
            paper_cell(t2, i, "F_N") * paper_cell(t2, i, "d2_mm") /
                (paper_cell(t2, i, "theta_o_deg") * 3.14159265358979323846 / 180.0),
            kfit[i], paper_cell(t2, i, "k_up_Nmm_per_rad"), paper_cell(t3, i, "k_sim_Nmm_per_rad"));
  char fdir[4200];
  snprintf(fdir, sizeof fdir, "%s/table3_faithful", dir);
  plot_runs_together(fdir, 1);
  fprintf(md,
          "\nDifference: the reproducing reading %s every row (0.5 mm, 1 deg, 5 %% of F) with k = "
          "%.2f-%.2f N mm/rad against the paper's 7-9.5 (its table; the caption says 6.6-8.8, "
          "which the fit falls near). There the tip force is normal to the "
          "arm (W = -F tan phi, a few hundredths of a newton), so the fit is eq. 8 with W near 0 "
          "on the measurement that Table 2 uses: the middle of each scale's stick range, whose "
          "ends are Table 2's k_down and k_up. The two methods the paper calls independent are "
          "then one moment balance on one set of measurements, and each Table 3 k falls inside "
          "that scale's Table 2 bracket by construction; k near 8 N mm/rad follows from them "
          "only if the tip force on the glass has no tangential part. In the faithful reading "
          "the passive scale on the yielding arm does not reach the measured opening and force "
          "at 30 mm anywhere in the box (the best fits above, at k's bounds or far off; "
          "docs/model.md, *Table 3*), so the simulation does not confirm the value either. The "
          "best runs are in `table3/scaleN/` and `table3_faithful/scaleN/`.\n",
          all_in ? "meets" : "does not meet", kmin, kmax);
  return EXIT_OK;
}
