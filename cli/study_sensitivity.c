/*
 * study_sensitivity.c: the report's studies of issue 14 (`squama reproduce`):
 *   fig7_refined  Fig. 7 refined at its crests (fig7_sweep_adaptive.ini):
 *                 the crest of every k, and the points it took against a
 *                 uniform grid at the finest step;
 *   unprinted     "What survives the unprinted parameters": the paper's
 *                 claims over the box of sensitivity_active.ini and
 *                 sensitivity_passive.ini, with the Sobol indices that
 *                 drive them.
 * Both run the commands in child processes (study_spawn: MPI initialises
 * once a process); --quick runs smaller copies of the shipped files.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Copy examples/NAME into DIR/AS, every line starting with `from` replaced
 * by `to` (NULL: none), and `tail` appended (may be NULL).  0 or -1. */
static int copy_example(const char *name, const char *dir, const char *as, const char *from,
                        const char *to, const char *tail) {
  char src[4096];
  snprintf(src, sizeof src, "%s/%s", examples_dir(), name);
  FILE *in = fopen(src, "r");
  OutFile o;
  if (!in || out_mkdir_p(dir) != 0 || out_open(&o, dir, as) != 0) {
    if (in) fclose(in);
    cli_err("squama reproduce: cannot copy %s into %s\n", src, dir);
    return -1;
  }
  char line[1024];
  while (fgets(line, sizeof line, in))
    fputs(from && !strncmp(line, from, strlen(from)) ? to : line, o.f);
  fclose(in);
  if (tail) fputs(tail, o.f);
  return out_commit(&o);
}

static sqTable *read_csv(const char *dir, const char *name) {
  char path[4300], err[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  sqTable *t;
  if (cli_table_read(path, &t, err, sizeof err) != 0) {
    cli_err("squama reproduce: %s\n", err);
    return NULL;
  }
  return t;
}

/* ---- Fig. 7 refined ------------------------------------------------------ */

int study_fig7_refined(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                       char **argv) {
  (void)argc;
  char out[4200], file[4300];
  snprintf(out, sizeof out, "%s/fig7_refined", dir);
  if (quick) { /* the quick grid, refined 2 levels */
    if (copy_example("fig7_sweep_quick.ini", out, "fig7_sweep_adaptive_quick.ini", NULL, NULL,
                     "refine_levels = 2\nrefine_tol_mm = 0.1\nrefine_params = scale.theta_free_deg\n") != 0)
      return EXIT_RUNTIME;
    snprintf(file, sizeof file, "%s/fig7_sweep_adaptive_quick.ini", out);
  } else {
    snprintf(file, sizeof file, "%s/fig7_sweep_adaptive.ini", examples_dir());
  }
  char *av[] = {argv[0], "sweep", file, "--out", out, "--quiet", NULL};
  int rc = study_spawn(av);
  if (rc != EXIT_OK) return rc;
  sqTable *sw = read_csv(out, "sweep.csv"), *cr = read_csv(out, "crest.csv");
  if (!sw || !cr) {
    sq_table_free(sw);
    sq_table_free(cr);
    return EXIT_RUNTIME;
  }
  int c_lev = sq_table_column(sw, "level"), c_th = sq_table_column(sw, "scale.theta_free_deg");
  long n = sq_table_rows(sw), grid = 0;
  int maxlev = 0;
  double tlo = INFINITY, thi = -INFINITY;
  for (int r = 0; r < n; r++) {
    int l = (int)sq_table_value(sw, r, c_lev);
    grid += l == 0;
    if (l > maxlev) maxlev = l;
    double th = sq_table_value(sw, r, c_th);
    if (th < tlo) tlo = th;
    if (th > thi) thi = th;
  }
  static const char *const names[] = {"k_base_Nmm_per_rad", "theta_crest_deg", "max_horizontal_disp_mm",
                                      "theta_step_deg", "anchored_points", "anchored_from_deg",
                                      "anchored_to_deg"};
  int c[7];
  char err[1024];
  if (sq_table_require(cr, names, c, 7, err, sizeof err) != SQ_OK) {
    cli_err("squama reproduce: %s\n", err);
    sq_table_free(sw);
    sq_table_free(cr);
    return EXIT_RUNTIME;
  }
  int nk = sq_table_rows(cr);
  double step = 0;
  for (int r = 0; r < nk; r++) step = fmax(step, sq_table_value(cr, r, c[3]));
  /* a uniform grid at the finest step: (range / step + 1) free angles per k */
  long uniform = (long)(floor((thi - tlo) / step + 0.5) + 1) * nk;
  double bk = paper_claim(paper, "fig7", "best_k_base_Nmm_per_rad"),
         bt = paper_claim(paper, "fig7", "best_theta_free_deg");
  fprintf(md,
          "`%s`: the grid of the Fig. 7 sweep (%ld points), refined %d levels along the free "
          "angle where the engagement changes by more than %s mm, ends differently, or has its "
          "row's crest: %ld points in all. Every k's crest is located to %.4g deg; a uniform grid "
          "at that step would take %ld points: the refined map took %.0f %% of them (the aim "
          "is at most a fifth%s).\n\n",
          quick ? "fig7_sweep_quick.ini refined 2 levels (--quick)" : "fig7_sweep_adaptive.ini",
          grid, maxlev, "0.1", n, step, uniform, 100.0 * (double)n / (double)uniform,
          quick ? "; a grid this coarse cannot save much" : "");
  fprintf(md, "| k (N mm/rad) | crest free angle (deg) | engagement there (mm) | located to (deg) | "
              "anchored band (deg) |\n|---:|---:|---:|---:|---|\n");
  double at_bk = NAN;
  for (int r = 0; r < nk; r++) {
    double k = sq_table_value(cr, r, c[0]);
    if (k == bk) at_bk = sq_table_value(cr, r, c[1]);
    char band[64] = "-";
    if (sq_table_value(cr, r, c[4]) > 0)
      snprintf(band, sizeof band, "%s-%s (%s point%s)", sq_table_text(cr, r, c[5]),
               sq_table_text(cr, r, c[6]), sq_table_text(cr, r, c[4]),
               sq_table_value(cr, r, c[4]) == 1 ? "" : "s");
    fprintf(md, "| %g | %s | %s | %s | %s |\n", k, sq_table_text(cr, r, c[1]),
            sq_table_text(cr, r, c[2]), sq_table_text(cr, r, c[3]), band);
  }
  fprintf(md, "\n");
  double small = -INFINITY;
  int c_m = sq_table_column(sw, "max_horizontal_disp_mm"), c_st = sq_table_column(sw, "status");
  for (int r = 0; r < n; r++)
    if (sq_table_value(sw, r, c_th) <= 2 && !strcmp(sq_table_text(sw, r, c_st), "ok"))
      small = fmax(small, sq_table_value(sw, r, c_m));
  if (isfinite(small))
    fprintf(md, "Small free angles (up to 2 deg, every k): at most %.3f mm of engagement; the "
                "paper: no displacement.\n\n", small);
  if (isfinite(at_bk))
    fprintf(md, "At k = %g N mm/rad the crest is at %g deg; the paper's best free angle is %g deg.\n\n",
            bk, at_bk, bt);
  sq_table_free(sw);
  sq_table_free(cr);
  return EXIT_OK;
}

/* ---- What survives the unprinted parameters -------------------------------- */

typedef struct {
  sqTable *sobol, *outs, *samples;
} SensRun;

static void sens_free(SensRun *s) {
  sq_table_free(s->sobol);
  sq_table_free(s->outs);
  sq_table_free(s->samples);
}

static int sens_run(const char *dir, const char *sub, const char *file, int quick, char **argv,
                    SensRun *s) {
  char out[4200], path[4400];
  snprintf(out, sizeof out, "%s/%s", dir, sub);
  if (quick) {
    if (copy_example(file, out, "quick.ini", "samples =", "samples = 4\n", NULL) != 0) return EXIT_RUNTIME;
    snprintf(path, sizeof path, "%s/quick.ini", out);
  } else {
    snprintf(path, sizeof path, "%s/%s", examples_dir(), file);
  }
  char *av[] = {argv[0], "sensitivity", path, "--out", out, "--quiet", NULL};
  int rc = study_spawn(av);
  if (rc != EXIT_OK) return rc;
  s->sobol = read_csv(out, "sobol.csv");
  s->outs = read_csv(out, "outputs.csv");
  s->samples = read_csv(out, "samples.csv");
  return s->sobol && s->outs && s->samples ? EXIT_OK : EXIT_RUNTIME;
}

/* outputs.csv's row of output o: mean, min, max */
static int out_stats(const SensRun *s, const char *o, double *mean, double *lo, double *hi) {
  for (int r = 0; r < sq_table_rows(s->outs); r++)
    if (!strcmp(sq_table_text(s->outs, r, 0), o)) {
      *mean = sq_table_value(s->outs, r, 1);
      *lo = sq_table_value(s->outs, r, 2);
      *hi = sq_table_value(s->outs, r, 3);
      return 0;
    }
  *mean = *lo = *hi = NAN;
  return -1;
}

/* The three parameters with the largest ST for output o, as text; and the
 * ST (with its interval) of parameter `param` into st[3]. */
static void drivers(const SensRun *s, const char *o, const char *param, char *buf, size_t n,
                    double st[3]) {
  int rows[32], m = 0;
  st[0] = st[1] = st[2] = NAN;
  for (int r = 0; r < sq_table_rows(s->sobol) && m < 32; r++)
    if (!strcmp(sq_table_text(s->sobol, r, 0), o)) {
      rows[m++] = r;
      if (param && !strcmp(sq_table_text(s->sobol, r, 1), param))
        for (int i = 0; i < 3; i++) st[i] = sq_table_value(s->sobol, r, 5 + i);
    }
  for (int a = 1; a < m; a++) /* by ST, largest first (NaN last) */
    for (int b = a; b > 0; b--) {
      double x = sq_table_value(s->sobol, rows[b], 5), y = sq_table_value(s->sobol, rows[b - 1], 5);
      if (!(x > y || (isfinite(x) && !isfinite(y)))) break;
      int t = rows[b];
      rows[b] = rows[b - 1];
      rows[b - 1] = t;
    }
  size_t k = 0;
  buf[0] = '\0';
  for (int i = 0; i < m && i < 3 && k < n; i++) {
    double S1 = sq_table_value(s->sobol, rows[i], 2), ST = sq_table_value(s->sobol, rows[i], 5);
    if (!isfinite(ST)) break;
    k += (size_t)snprintf(buf + k, n - k, "%s`%s` %.2f (S1 %.2f)", i ? ", " : "",
                          sq_table_text(s->sobol, rows[i], 1), ST, S1);
  }
  if (!buf[0]) snprintf(buf, n, "none: it does not vary");
}

/* Share of the runs of samples.csv where column c is below x. */
static double share_below(const SensRun *s, const char *col, double x, long *n) {
  int c = sq_table_column(s->samples, col), cs = sq_table_column(s->samples, "status");
  long below = 0;
  *n = 0;
  for (int r = 0; r < sq_table_rows(s->samples); r++) {
    if (strcmp(sq_table_text(s->samples, r, cs), "ok") != 0) continue;
    double v = sq_table_value(s->samples, r, c);
    if (!isfinite(v)) continue;
    (*n)++;
    below += v < x;
  }
  return *n ? (double)below / (double)*n : NAN;
}

/* Whether a claim that holds at a share of the box's points survives. */
static const char *verdict(double share, char *buf, size_t n) {
  if (!isfinite(share)) return "-";
  if (share == 1) return "yes, everywhere";
  snprintf(buf, n, "%s (%.0f %% of the box)",
           share >= 0.9 ? "yes, nearly everywhere" : share >= 0.5 ? "in most of the box" : share > 0 ? "only in part of the box" : "no",
           100 * share);
  return buf;
}

int study_unprinted(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                    char **argv) {
  (void)argc;
  SensRun a = {0}, p = {0};
  int rc = sens_run(dir, "unprinted/active", "sensitivity_active.ini", quick, argv, &a);
  if (rc == EXIT_OK) rc = sens_run(dir, "unprinted/passive", "sensitivity_passive.ini", quick, argv, &p);
  if (rc != EXIT_OK) {
    sens_free(&a);
    sens_free(&p);
    return rc;
  }
  /* the box, from the design's spec */
  sqRun *base = NULL;
  sqSensitivity *sd = NULL;
  char spec[4300], err[1024];
  snprintf(spec, sizeof spec, "%s/unprinted/active/sensitivity_spec.ini", dir);
  long nbase = 0;
  int k = 0;
  if (sq_sensitivity_load(spec, &base, &sd, err, sizeof err) == SQ_OK) {
    nbase = sq_sensitivity_samples(sd);
    k = sq_sensitivity_params(sd);
  }
  fprintf(md,
          "The paper prints neither the first frame's preload F0 nor the initial angle and "
          "overlap, the tangential stiffness K_s, the damping or the base speed it simulated. "
          "Each of its claims is checked here over a box of them (`%s`, `%s`): %ld base samples "
          "of Saltelli's design on a Sobol sequence, %ld runs each for the active and the passive "
          "scale, at the same points. For each claim: its range over the box and the parameters "
          "with the largest total Sobol index ST (S1: first order; an index is a share of the "
          "output's variance over the box; `unprinted/*/sobol.csv` has all of them with 95 %% "
          "bootstrap intervals).\n\n",
          "sensitivity_active.ini", "sensitivity_passive.ini", nbase, nbase * (k + 2));
  if (sd) {
    fprintf(md, "| parameter | from | to | engagement_active.ini |\n|---|---:|---:|---:|\n");
    /* the bounds, from the spec's text */
    char *txt = sq_sensitivity_to_ini(sd);
    double lo[SQ_SOBOL_MAX_PARAMS], hi[SQ_SOBOL_MAX_PARAMS];
    const char *l = txt ? strstr(txt, "\nlower =") : NULL, *u = txt ? strstr(txt, "\nupper =") : NULL;
    int nl = 0, nu = 0;
    if (l && u) {
      char lb[1024], ub[1024];
      snprintf(lb, sizeof lb, "%.*s", (int)strcspn(l + 8, "\n"), l + 8);
      snprintf(ub, sizeof ub, "%.*s", (int)strcspn(u + 8, "\n"), u + 8);
      nl = sq_parse_number_list(lb, lo, SQ_SOBOL_MAX_PARAMS);
      nu = sq_parse_number_list(ub, hi, SQ_SOBOL_MAX_PARAMS);
    }
    sq_free(txt);
    sqRun *def = NULL;
    char ex[4300];
    snprintf(ex, sizeof ex, "%s/engagement_active.ini", examples_dir());
    if (sq_run_load(ex, &def, err, sizeof err) != SQ_OK) def = NULL;
    for (int i = 0; i < k; i++) {
      double d = NAN;
      if (def) sq_run_get(def, sq_sensitivity_param(sd, i), &d);
      fprintf(md, "| `%s` | %g | %g | %g |\n", sq_sensitivity_param(sd, i), i < nl ? lo[i] : NAN,
              i < nu ? hi[i] : NAN, d);
    }
    sq_run_free(def);
    fprintf(md, "\n");
  }
  sq_sensitivity_free(sd);
  sq_run_free(base);

  double am, alo, ahi, pm, plo, phi, ae, ae0, ae1, pe, pe0, pe1;
  out_stats(&a, "max_horizontal_disp_mm", &am, &alo, &ahi);
  out_stats(&p, "max_horizontal_disp_mm", &pm, &plo, &phi);
  out_stats(&a, "engaged", &ae, &ae0, &ae1);
  out_stats(&p, "engaged", &pe, &pe0, &pe1);
  double pmax = paper_claim(paper, "engagement", "passive_travel_max_mm");
  long np = 0;
  double early = share_below(&p, "max_horizontal_disp_mm", pmax, &np);
  /* active against passive at the same points */
  int ca = sq_table_column(a.samples, "max_horizontal_disp_mm"),
      cp = sq_table_column(p.samples, "max_horizontal_disp_mm");
  long pairs = 0, longer = 0;
  for (int r = 0; r < sq_table_rows(a.samples) && r < sq_table_rows(p.samples); r++) {
    double x = sq_table_value(a.samples, r, ca), y = sq_table_value(p.samples, r, cp);
    if (!isfinite(x) || !isfinite(y)) continue;
    pairs++;
    longer += x > y;
  }
  char dp[512], da[512], dpf[512], daf[512];
  double stk[3], stk_a[3];
  drivers(&p, "max_horizontal_disp_mm", "scale.k_base_Nmm_per_rad", dp, sizeof dp, stk);
  drivers(&a, "max_horizontal_disp_mm", "scale.k_base_Nmm_per_rad", da, sizeof da, stk_a);
  double dummy[3];
  drivers(&p, "peak_F_N", NULL, dpf, sizeof dpf, dummy);
  drivers(&a, "peak_F_N", NULL, daf, sizeof daf, dummy);
  char vp[64], va[64];
  fprintf(md, "| the paper's claim | over the box | driven by (ST) | survives? |\n|---|---|---|---|\n");
  fprintf(md,
          "| the passive scale leaves early: before %g mm of base travel | passive engagement "
          "%.3f-%.3f mm (mean %.3f); %.0f %% of %ld runs below %g mm | %s | %s |\n",
          pmax, plo, phi, pm, 100 * early, np, pmax, dp, verdict(early, vp, sizeof vp));
  fprintf(md,
          "| ... and independently of k | ST of k_base for the passive engagement %.3f [%.3f, "
          "%.3f] | | %s |\n",
          stk[0], stk[1], stk[2],
          isfinite(stk[2]) && stk[2] < 0.05 ? "yes (k explains under 5 % of the variance)"
          : isfinite(stk[0]) && stk[0] < 0.1 ? "mostly (k explains under 10 %)"
                                             : "no");
  fprintf(md,
          "| the active scale engages longer | active %.3f-%.3f mm (mean %.3f); longer than the "
          "passive at %ld of %ld points | %s | %s |\n",
          alo, ahi, am, longer, pairs, da,
          verdict(pairs ? (double)longer / (double)pairs : NAN, va, sizeof va));
  fprintf(md, "| (the share of runs that engage) | active %.2f, passive %.2f | | |\n", ae, pe);
  fprintf(md, "| (peak force) | | active: %s; passive: %s | |\n\n", daf, dpf);
  fprintf(md,
          "The other two claims are about the free angle, which the box does not vary (it is "
          "Fig. 7's axis): the best free angle near %g deg at k = %g N mm/rad, and no engagement "
          "at small free angles. The refined map (study fig7_refined) gives them at the shipped "
          "values of the other parameters; the k_base index above says how much the stiffness "
          "moves the engagement over the box (active: ST %.2f [%.2f, %.2f]).%s\n\n",
          paper_claim(paper, "fig7", "best_theta_free_deg"),
          paper_claim(paper, "fig7", "best_k_base_Nmm_per_rad"), stk_a[0], stk_a[1], stk_a[2],
          quick ? " With --quick the design has 4 base samples: the indices are only indicative." : "");
  sens_free(&a);
  sens_free(&p);
  return EXIT_OK;
}
