/* test_fit.c: the fitter recovers known parameters from synthetic targets,
 * and the measurement-table analyses give the paper's printed numbers.
 * - A glass-arm run with contact height a = 3.2 mm and pillar modulus
 *   E = 2000 MPa makes the targets (peak force, arm travel at slide-off);
 *   a fit started elsewhere in the box must find (3.2, 2000) again.
 * - Table 2: eq. 8 on examples/paper/table2.csv gives the eight printed k within
 *   rounding, and the interval 7.21-8.36 N*mm/rad.
 * - Section 4: 0.5 N on a 0.73 kg snake is 7 % of its weight: 15 scales.
 * - Table 3, the reproducing reading (examples/table3_scaleN_rigid_frictionless.ini):
 *   at the shipped fit every row is within 0.5 mm of the 30 mm contact, 1 deg
 *   of theta_o and 5 % of F; and the settled run is the statics of a rigid
 *   scale on frictionless glass, which the dynamics does not assume: the
 *   force on the tilted arm is normal to it (W = -F tan phi, phi = F h /
 *   k_arm) and the base spring balances its moment (eq. 8: k theta_o =
 *   F d2 + W d1, d2 = y - h, d1 = h tan phi - d_ref - x). */
#include "check.h"

#include <squama/squama.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void test_recovery(void) {
  char path[1024], err[1024] = "";
  snprintf(path, sizeof path, "%s/examples/glass_arm_a3.ini", SQUAMA_SOURCE_DIR);
  sqRun *base;
  CHECK(sq_run_load(path, &base, err, sizeof err) == SQ_OK, "%s", err);
  sq_run_set(base, "glass_arm.speed_mm_s", "100", err, sizeof err);
  sq_run_set(base, "integrator.dt_s", "1e-6", err, sizeof err);
  sq_run_set(base, "run.output_interval_s", "1e-3", err, sizeof err);
  sqFitDef f;
  memset(&f, 0, sizeof f);
  f.nparam = 2;
  snprintf(f.param[0], sizeof f.param[0], "glass_arm.contact_height_mm");
  snprintf(f.param[1], sizeof f.param[1], "pillar.youngs_modulus_MPa");
  f.lower[0] = 2.6, f.upper[0] = 3.8;
  f.lower[1] = 1500, f.upper[1] = 3000;
  f.start[0] = 3.6, f.start[1] = 2700;
  f.have_start = 1;
  f.ntarget = 2;
  snprintf(f.target[0], sizeof f.target[0], "peak_F_N");
  snprintf(f.target[1], sizeof f.target[1], "max_horizontal_disp_mm");
  f.algorithm = 0;
  f.starts = 1;
  f.xtol_rel = 1e-4;
  f.max_evals = 50;
  /* the synthetic measurement */
  double truth[2] = {3.2, 2000.0}, sim[SQ_FIT_MAX];
  sqRunResult sum;
  sqStatus st;
  sq_fit_objective(&f, base, truth, sim, &sum, &st);
  CHECK(st == SQ_OK, "synthetic run: %s", sq_status_name(st));
  for (int t = 0; t < 2; t++) {
    f.measured[t] = sim[t];
    f.tolerance[t] = 1e-3 * fabs(sim[t]);
  }
  printf("synthetic targets: peak F %.6f N, travel %.6f mm\n", sim[0], sim[1]);
  sqFitResult r;
  st = sq_fit_run(&f, base, NULL, NULL, NULL, &r, err, sizeof err);
  CHECK(st == SQ_OK, "fit: %s", err);
  printf("recovered a = %.5f mm, E = %.2f MPa after %d evaluations (objective %.3g)\n", r.x[0],
         r.x[1], r.evals, r.objective);
  CHECK_CLOSE(r.x[0], 3.2, 5e-3, "contact height recovered");
  CHECK_CLOSE(r.x[1], 2000.0, 5e-3, "pillar modulus recovered");
  CHECK(r.objective < 1.0, "targets matched within their tolerance: %.3g", r.objective);
  CHECK(r.evals <= f.max_evals, "budget kept: %d", r.evals);
  /* the same fit again gives the same answer, to the bit */
  sqFitResult r2;
  sq_fit_run(&f, base, NULL, NULL, NULL, &r2, err, sizeof err);
  CHECK(r2.x[0] == r.x[0] && r2.x[1] == r.x[1] && r2.evals == r.evals, "deterministic");
  /* a fit whose every objective overflows (tolerances of 1e-160) still
   * reports a point it evaluated, inside the box, and says why it is no
   * fit; every run succeeded, so not "every run failed" (it reported
   * x = 0, outside the box, before) */
  sqFitDef g = f;
  g.tolerance[0] = g.tolerance[1] = 1e-160;
  g.max_evals = 3;
  st = sq_fit_run(&g, base, NULL, NULL, NULL, &r2, err, sizeof err);
  CHECK(st == SQ_ERR_NO_CONVERGENCE && r2.failed_evals == 0 && strstr(err, "no usable fit") &&
            r2.x[0] >= g.lower[0] && r2.x[0] <= g.upper[0] && r2.x[1] >= g.lower[1] &&
            r2.x[1] <= g.upper[1],
        "an overflowing objective: %s, x = (%g, %g): %s", sq_status_name(st), r2.x[0], r2.x[1], err);
  sq_run_free(base);
}

/* The paper's printed numbers, from the CSV files of examples/paper */
static double claim(const char *quantity) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/examples/paper/claims.csv", SQUAMA_SOURCE_DIR);
  sqTable *t;
  double v = NAN;
  CHECK(sq_table_read(path, NULL, &t, err, sizeof err) == SQ_OK, "%s", err);
  for (int r = 0; r < sq_table_rows(t); r++)
    if (!strcmp(sq_table_text(t, r, sq_table_column(t, "quantity")), quantity))
      v = sq_table_value(t, r, sq_table_column(t, "value"));
  sq_table_free(t);
  CHECK(isfinite(v), "claim %s", quantity);
  return v;
}

static void test_table2(void) {
  char path[1024], err[1024] = "";
  snprintf(path, sizeof path, "%s/examples/paper/table2.csv", SQUAMA_SOURCE_DIR);
  sqLoadCellRow *rows;
  int n;
  CHECK(sq_read_load_cell_table(path, &rows, &n, err, sizeof err) == SQ_OK && n == 4, "%s", err);
  sqStiffnessEstimate k[4];
  double lo, hi, mu = claim("mu_scale_glass");
  int ok;
  CHECK(sq_estimate_k(rows, n, mu, k, &lo, &hi, &ok, err, sizeof err) == SQ_OK, "%s", err);
  /* the printed k: printed to 2 decimals from inputs printed to 2-3 digits:
   * within 0.015 */
  double up[4], down[4];
  sqTable *t;
  CHECK(sq_table_read(path, NULL, &t, err, sizeof err) == SQ_OK && sq_table_rows(t) == 4, "%s", err);
  for (int i = 0; i < 4; i++) {
    up[i] = sq_table_value(t, i, sq_table_column(t, "k_up_Nmm_per_rad"));
    down[i] = sq_table_value(t, i, sq_table_column(t, "k_down_Nmm_per_rad"));
  }
  sq_table_free(t);
  double kmin = claim("k_consistent_min_Nmm_per_rad"), kmax = claim("k_consistent_max_Nmm_per_rad");
  for (int i = 0; i < 4; i++) {
    CHECK(fabs(k[i].k_up_Nmm_per_rad - up[i]) <= 0.015, "scale %d up: %.4f vs %.2f", i + 1,
          k[i].k_up_Nmm_per_rad, up[i]);
    CHECK(fabs(k[i].k_down_Nmm_per_rad - down[i]) <= 0.015, "scale %d down: %.4f vs %.2f", i + 1,
          k[i].k_down_Nmm_per_rad, down[i]);
  }
  CHECK(ok && fabs(lo - kmin) <= 0.015 && fabs(hi - kmax) <= 0.015, "interval %.3f-%.3f vs %g-%g",
        lo, hi, kmin, kmax);
  /* dividing by theta (from the horizontal) instead would not give the table */
  sqLoadCellRow alt[4];
  memcpy(alt, rows, sizeof alt);
  for (int i = 0; i < 4; i++) alt[i].theta_o_deg = rows[i].theta_o_deg - rows[i].theta_b_deg;
  sqStiffnessEstimate ka[4];
  sq_estimate_k(alt, 4, mu, ka, &lo, &hi, &ok, err, sizeof err);
  CHECK(fabs(ka[2].k_up_Nmm_per_rad - up[2]) > 1.0, "theta, not theta_o, misses scale 3: %.2f",
        ka[2].k_up_Nmm_per_rad);
  /* a friction so large that every k_down is negative: the interval starts
   * at 0, not at a negative stiffness */
  CHECK(sq_estimate_k(rows, n, 2.0, k, &lo, &hi, &ok, err, sizeof err) == SQ_OK, "%s", err);
  CHECK(k[0].k_down_Nmm_per_rad < 0 && k[1].k_down_Nmm_per_rad < 0 && k[2].k_down_Nmm_per_rad < 0 &&
            k[3].k_down_Nmm_per_rad < 0 && lo == 0.0 && ok && hi > 0,
        "mu = 2: k_down %.3f ..., interval %.3f-%.3f", k[0].k_down_Nmm_per_rad, lo, hi);
  /* no consistent k when the rows disagree */
  rows[0].F_N = 3.0;
  sq_estimate_k(rows, n, mu, k, &lo, &hi, &ok, err, sizeof err);
  CHECK(!ok && lo > hi, "inconsistent rows detected");
  /* a k that is not finite is refused, not reported as consistent */
  rows[0].theta_o_deg = 1e-306;
  CHECK(sq_estimate_k(rows, n, 10, k, &lo, &hi, &ok, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "not finite"),
        "infinite k refused: %s", err);
  sq_free(rows);
}

static void test_scales_needed(void) {
  sqScalesNeeded r;
  CHECK(sq_scales_needed(0.5, 0.73, 90, 0, &r) == SQ_OK, "scales");
  CHECK_CLOSE(r.weight_N, 0.73 * 9.80665, 1e-12, "weight");
  CHECK(fabs(r.share_of_weight - 0.0698) < 5e-4 && r.scales_needed == 15, "0.5 N of 7.16 N: %d",
        r.scales_needed);
  sq_scales_needed(0.5, 0.85, 90, 0, &r);
  CHECK(fabs(r.share_of_weight - 0.060) < 5e-4 && r.scales_needed == 17, "0.85 kg: 6 %%, %d",
        r.scales_needed);
  sq_scales_needed(0.5, 0.73, 30, 0, &r);
  CHECK(r.scales_needed == 8, "a 30 deg incline halves the load: %d", r.scales_needed);
  sq_scales_needed(0.5, 0.73, 10, 0.3, &r);
  CHECK(r.scales_needed == 0 && r.load_N == 0, "body friction alone holds a shallow incline");
  CHECK(sq_scales_needed(-1, 0.73, 90, 0, &r) == SQ_ERR_INPUT, "negative force refused");
  /* 8.5e12 scales: more than an int counts, refused rather than wrapped */
  r.scales_needed = 7;
  CHECK(sq_scales_needed(1e-6, 1e6, 60, 0, &r) == SQ_ERR_INPUT && r.scales_needed == 7,
        "a count beyond INT_MAX refused (%d)", r.scales_needed);
  CHECK(sq_scales_needed(1e-300, 1e300, 90, 0, &r) == SQ_ERR_INPUT, "an infinite count refused");
}

/* A fit filled by the caller, not read from a file: every field out of its
 * range is refused by name before a run or an NLopt call (an index past
 * the arrays used to read and write out of bounds). */
static void test_caller_fit(void) {
  char path[1024], err[1024];
  snprintf(path, sizeof path, "%s/examples/table3_scale1_rigid_frictionless.ini", SQUAMA_SOURCE_DIR);
  sqRun *base;
  sqFitDef good;
  CHECK(sq_fit_load(path, &base, &good, err, sizeof err) == SQ_OK, "%s", err);
  struct {
    const char *what, *says;
    void (*spoil)(sqFitDef *);
  } cases[] = {
      {"algorithm 42", "algorithm 42", NULL}, {"local 9", "local 9", NULL},
      {"nparam 99", "nparam = 99", NULL},     {"ntarget 99", "ntarget = 99", NULL},
      {"max_evals 0", "max_evals 0", NULL},   {"tolerance 0", "tolerance 0", NULL},
      {"lower > upper", "must be below upper", NULL}, {"unknown key", "not a real-valued", NULL},
      {"unknown target", "not a result value", NULL}, {"starts 0", "starts 0", NULL},
      {"xtol NaN", "xtol_rel nan", NULL},     {"unterminated key", "not a real-valued", NULL},
  };
  int nc = (int)(sizeof cases / sizeof cases[0]);
  for (int c = 0; c < nc; c++) {
    sqFitDef f = good;
    switch (c) {
    case 0: f.algorithm = 42; break;
    case 1: f.local = 9; break;
    case 2: f.nparam = 99; break;
    case 3: f.ntarget = 99; break;
    case 4: f.max_evals = 0; break;
    case 5: f.tolerance[0] = 0.0; break;
    case 6: f.lower[0] = f.upper[0] + 1.0; f.have_start = 0; break;
    case 7: snprintf(f.param[0], sizeof f.param[0], "scale.no_such_key"); break;
    case 8: snprintf(f.target[0], sizeof f.target[0], "no_such_value"); break;
    case 9: f.starts = 0; break;
    case 10: f.xtol_rel = NAN; break;
    default: memset(f.param[0], 'a', sizeof f.param[0]); break;
    }
    sqFitResult res;
    int evals = 0;
    err[0] = '\0';
    sqStatus st = sq_fit_run(&f, base, NULL, NULL, NULL, &res, err, sizeof err);
    evals = res.evals;
    CHECK(st == SQ_ERR_INPUT && strstr(err, cases[c].says) && evals == 0,
          "%s: %s, %d runs: %s", cases[c].what, sq_status_name(st), evals, err);
    if (c == 2 || c == 3 || c == 7 || c == 8 || c == 11) { /* what an evaluation reads */
      double sim[SQ_FIT_MAX];
      sqRunResult rr;
      sq_fit_objective(&f, base, f.start, sim, &rr, &st);
      CHECK(st == SQ_ERR_INPUT, "%s: sq_fit_objective %s", cases[c].what, sq_status_name(st));
    }
  }
  sqFitDef f = good;
  f.nparam = -1;
  CHECK(sq_fit_apply(&f, good.start, base, err, sizeof err) == SQ_ERR_INPUT, "apply: nparam -1");
  sq_run_free(base);
}

static void test_bad_tables(void) {
  char dir[] = "/tmp/squama_fit_XXXXXX";
  if (!mkdtemp(dir)) return;
  struct {
    const char *text, *needle;
  } cases[] = {
      {"scale,theta_b_deg,theta_o_deg,F_N,d2_mm\n1,2,3,4,5\n", ":1: column d1_mm is missing"},
      {"scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n1,2.5,45.5,abc,6.41,6.87\n", ":2: F_N: 'abc'"},
      {"scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n1,2.5,0,1,6.41,6.87\n", ":2: theta_o_deg = 0"},
      {"scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n1,2.5,45\n", ":2: 3 fields"},
      {"scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm,extra\n", ":1: unknown column 'extra'"},
      {"scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm\n", "no data rows"},
      {"", "empty"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char p[256];
    snprintf(p, sizeof p, "%s/t%zu.csv", dir, i);
    FILE *fp = fopen(p, "w");
    fputs(cases[i].text, fp);
    fclose(fp);
    sqLoadCellRow *rows = NULL;
    int n;
    char err[512] = "";
    CHECK(sq_read_load_cell_table(p, &rows, &n, err, sizeof err) == SQ_ERR_INPUT && !rows,
          "case %zu refused", i);
    CHECK(strstr(err, cases[i].needle) != NULL, "case %zu: '%s' in: %s", i, cases[i].needle, err);
    remove(p);
  }
  rmdir(dir);
}

static void test_table3_reproducing(void) {
  static const double paper[4][3] = {{30, 45.5, 1.13}, {30, 62.8, 1.02}, {30, 63.3, 1.34},
                                     {30, 53.9, 1.19}}; /* Table 3: height, theta_o, F */
  for (int i = 0; i < 4; i++) {
    char path[1024], err[1024] = "";
    snprintf(path, sizeof path, "%s/examples/table3_scale%d_rigid_frictionless.ini",
             SQUAMA_SOURCE_DIR, i + 1);
    sqRun *base;
    sqFitDef f;
    CHECK(sq_fit_load(path, &base, &f, err, sizeof err) == SQ_OK, "%s", err);
    double sim[SQ_FIT_MAX];
    sqRunResult res;
    sqStatus st;
    sq_fit_objective(&f, base, f.start, sim, &res, &st);
    CHECK(st == SQ_OK, "scale %d: %s", i + 1, sq_status_name(st));
    CHECK(fabs(sim[0] - paper[i][0]) <= 0.5, "scale %d: contact %.3f mm", i + 1, sim[0]);
    CHECK(fabs(sim[1] - paper[i][1]) <= 1.0, "scale %d: theta_o %.3f deg", i + 1, sim[1]);
    CHECK(fabs(sim[2] - paper[i][2]) <= 0.05 * paper[i][2], "scale %d: F %.4f N", i + 1, sim[2]);
    double x, y, k, ka, dref;
    sq_run_get(base, "load_cell.scale_base_x_mm", &x);
    sq_run_get(base, "load_cell.scale_base_y_mm", &y);
    sq_run_get(base, "scale.k_base_Nmm_per_rad", &k);
    sq_run_get(base, "load_cell.k_Nmm_per_rad", &ka);
    sq_run_get(base, "contact.d_ref_mm", &dref);
    double F = sim[2], h = sim[0], th = sim[1] * 3.14159265358979323846 / 180.0;
    double W = sq_result_number(&res, "final_W_N"), phi = F * h / ka;
    CHECK(fabs(W + F * tan(phi)) <= 0.02 * F * tan(phi), "scale %d: W %.5f N, not -F tan phi = %.5f",
          i + 1, W, -F * tan(phi));
    double M = F * (y - h) + W * (h * tan(phi) - dref - x);
    CHECK(fabs(k * th - M) <= 0.01 * M, "scale %d: k theta_o %.4f against the tip's moment %.4f",
          i + 1, k * th, M);
    sq_run_free(base);
  }
}

/* Bounds that keys bound each other by are checked at the box's corners
 * with every fitted key set, not against the file's value of another
 * fitted key: a fit of pillar length 2.9-6 mm and arm height 1-2 mm is
 * valid everywhere, though the file's height (3 mm) is above the shortest
 * pillar; one of height 3-4.5 mm over 2.9-4 mm is not (its corners are not). */
static void test_bounds_together(void) {
  char path[256], err[1024] = "";
  snprintf(path, sizeof path, "/tmp/squama_test_fit_%ld.ini", (long)getpid());
  for (int k = 0; k < 2; k++) {
    FILE *f = fopen(path, "w");
    if (!f) return;
    fprintf(f, "[run]\nkind = glass_arm\nt_end_s = 0.05\n[integrator]\ndt_s = 5e-7\n"
               "[glass_arm]\ncontact_height_mm = 3\nspeed_mm_s = 100\n[fit]\n"
               "parameters = pillar.length_mm, glass_arm.contact_height_mm\n%s\n"
               "targets = peak_F_N\nmeasured = 0.9\n",
            k ? "lower = 2.9, 3\nupper = 4, 4.5" : "lower = 2.9, 1\nupper = 6, 2");
    fclose(f);
    sqRun *base = NULL;
    sqFitDef fd;
    sqStatus st = sq_fit_load(path, &base, &fd, err, sizeof err);
    CHECK(k ? st == SQ_ERR_INPUT && strstr(err, "must be below the pillar") : st == SQ_OK, "bounds together %d: %s",
          k, st == SQ_OK ? "loaded" : err);
    if (st == SQ_OK) sq_run_free(base);
  }
  remove(path);
}

int main(void) {
  test_caller_fit();
  test_bounds_together();
  test_table3_reproducing();
  test_table2();
  test_scales_needed();
  test_bad_tables();
  test_recovery();
  return check_done("test_fit");
}
