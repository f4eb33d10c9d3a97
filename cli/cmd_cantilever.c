/* cmd_cantilever.c: `squama cantilever`: the Fig. 3a validation. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOADS 64

static const char help[] =
    "usage: squama cantilever --load-N P[,P...] --out DIR [options]\n"
    "\n"
    "The cantilever validation of paper 3.6 (Fig. 3a): a vertical pillar clamped\n"
    "at its base under a dead horizontal tip load P, by four models side by side:\n"
    "dynamic (relaxed to rest), discrete_static (direct nonlinear solve),\n"
    "euler_bernoulli (linear theory) and elastica (exact large deflection).\n"
    "\n"
    "  --load-N LIST      tip load(s) in N, comma separated, e.g. 0.01,0.1,1\n"
    "  --out DIR          output folder (created)\n"
    "  --segments N       pillar segments, >= 2, default 8\n"
    "  --dt-s DT          fixed RK4 step (s); default 1/omega_max of the chain\n"
    "  --integrator NAME  rk4 (default), rkf45 or rk8pd (GSL, adaptive)\n"
    "\n"
    "writes DIR/cantilever_tip.csv, DIR/cantilever_profile.csv and DIR/run.ini\n";

int cantilever_study(const double *loads, int nloads, int segments, sqIntegratorDef integ,
                     const char *dir, FILE *table, int argc, char **argv,
                     sqCantileverResult **results_out) {
  sqCantileverResult *res = calloc((size_t)nloads, sizeof *res);
  if (!res) return EXIT_RUNTIME;
  char err[512] = "";
  for (int k = 0; k < nloads; k++) {
    sqCantileverDef def = sq_default_cantilever_def();
    def.load_N = loads[k];
    def.segments = segments;
    def.integrator = integ;
    sqStatus st = sq_cantilever_run(&def, &res[k], err, sizeof err);
    if (st != SQ_OK) {
      fprintf(stderr, "squama cantilever: load %g N: %s [%s]\n", loads[k], err, sq_status_name(st));
      free(res);
      return cli_exit_for(st);
    }
  }
  if (out_mkdir_p(dir) != 0) {
    fprintf(stderr, "squama cantilever: cannot create folder %s\n", dir);
    free(res);
    return EXIT_RUNTIME;
  }
  OutFile tip, prof, ini;
  if (out_open(&tip, dir, "cantilever_tip.csv") != 0) goto fail0;
  if (out_open(&prof, dir, "cantilever_profile.csv") != 0) goto fail1;
  if (out_open(&ini, dir, "run.ini") != 0) goto fail2;
  fprintf(tip.f, "model,load_N,segments,tip_dx_mm,tip_dy_mm\n");
  fprintf(prof.f, "model,load_N,node,y_mm,x_mm\n");
  for (int k = 0; k < nloads; k++) {
    const sqCantileverResult *r = &res[k];
    for (int mk = 0; mk < SQ_CANT_MODEL_COUNT; mk++) {
      int discrete = mk == SQ_CANT_DYNAMIC || mk == SQ_CANT_DISCRETE_STATIC;
      fprintf(tip.f, "%s,%.10g,", sq_cantilever_model_name(mk), loads[k]);
      if (discrete) fprintf(tip.f, "%d", segments);
      fprintf(tip.f, ",%.10g,%.10g\n", r->tip_dx_mm[mk], r->tip_dy_mm[mk]);
      for (int i = 0; i < r->nodes; i++)
        fprintf(prof.f, "%s,%.10g,%d,%.10g,%.10g\n", sq_cantilever_model_name(mk), loads[k], i,
                r->node_y_mm[mk][i], r->node_x_mm[mk][i]);
      if (!discrete)
        for (int i = 0; i < SQ_CANT_DENSE_POINTS; i++)
          fprintf(prof.f, "%s,%.10g,,%.10g,%.10g\n", sq_cantilever_model_name(mk), loads[k],
                  r->dense_y_mm[mk][i], r->dense_x_mm[mk][i]);
    }
  }
  fprintf(ini.f, "# squama cantilever: the parameters that made this folder\n");
  out_provenance(ini.f, argc, argv);
  fprintf(ini.f,
          "\n[cantilever]\nsegments = %d\nload_N =", segments);
  for (int k = 0; k < nloads; k++) fprintf(ini.f, "%s%.10g", k ? "," : " ", loads[k]);
  fprintf(ini.f, "\nintegrator = %s\nload_ramp_s = %g\nrelax_tol_rel = %g\n",
          sq_integrator_kind_name(integ.kind), sq_default_cantilever_def().load_ramp_s,
          sq_default_cantilever_def().relax_tol_rel);
  for (int k = 0; k < nloads; k++)
    fprintf(ini.f, "dt_s_at_%.10gN = %.6g\nsteps_at_%.10gN = %llu\nrhs_evals_at_%.10gN = %llu\n",
            loads[k], res[k].dt_s, loads[k], (unsigned long long)res[k].stats.steps, loads[k],
            (unsigned long long)res[k].stats.rhs_evals);
  fprintf(ini.f,
          "\n[pillar]\nlength_mm = 4\nwidth_mm = 24.2\nthickness_mm = 0.12\nyoungs_modulus_MPa = "
          "2280\ndensity_kg_m3 = 1390\ndamping_ratio = 0.1\nbase_rule = zero_slope\n"
          "base_factor = %.10g\n",
          sq_zero_slope_factor(segments));
  if (out_commit(&tip) != 0 || out_commit(&prof) != 0 || out_commit(&ini) != 0) {
    free(res);
    return EXIT_RUNTIME;
  }
  figures_for(dir, 0, table == NULL);
  if (table) {
    fprintf(table, "tip deflection tip_dx_mm (pillar, %d segments)\n", segments);
    fprintf(table, "%10s %14s %16s %16s %14s   %s\n", "load_N", "dynamic", "discrete_static",
            "euler_bernoulli", "elastica", "base FD slope");
    for (int k = 0; k < nloads; k++)
      fprintf(table, "%10.4g %14.6f %16.6f %16.6f %14.6f   %.2e\n", loads[k],
              res[k].tip_dx_mm[0], res[k].tip_dx_mm[1], res[k].tip_dx_mm[2], res[k].tip_dx_mm[3],
              res[k].base_fd_slope);
  }
  if (results_out)
    *results_out = res;
  else
    free(res);
  return EXIT_OK;
fail2:
  out_abort(&prof);
fail1:
  out_abort(&tip);
fail0:
  free(res);
  return EXIT_RUNTIME;
}

int cmd_cantilever(int argc, char **argv) {
  Args a = {argc, argv, 2, "cantilever"};
  const char *v, *out = NULL;
  double loads[MAX_LOADS];
  int nloads = 0, segments = 8, bad = 0;
  sqIntegratorDef integ = sq_default_cantilever_def().integrator;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--load-N", &v, &bad)) {
      if (!bad && (nloads = parse_double_list(v, loads, MAX_LOADS)) <= 0) {
        fprintf(stderr, "squama cantilever: --load-N: '%s' is not a comma list of numbers (N)\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--out", &v, &bad)) {
      out = v;
    } else if (arg_take(&a, "--segments", &v, &bad)) {
      if (!bad && !parse_int(v, &segments)) {
        fprintf(stderr, "squama cantilever: --segments: '%s' is not a whole number\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--dt-s", &v, &bad)) {
      if (!bad && (!parse_double(v, &integ.dt_s) || integ.dt_s <= 0.0)) {
        fprintf(stderr, "squama cantilever: --dt-s: '%s' is not a positive number (s)\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--integrator", &v, &bad)) {
      int k = bad ? 0 : sq_integrator_kind_from_name(v);
      if (k < 0) {
        fprintf(stderr, "squama cantilever: --integrator: '%s' is not rk4, rkf45 or rk8pd\n", v);
        return EXIT_INPUT;
      }
      integ.kind = (sqIntegratorKind)k;
    } else {
      fprintf(stderr, "squama cantilever: unknown option '%s'\n%s", argv[a.i], help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (nloads == 0 || !out) {
    fprintf(stderr, "squama cantilever: --load-N and --out are required\n%s", help);
    return EXIT_INPUT;
  }
  if (integ.kind != SQ_INTEGRATOR_RK4 && !(integ.dt_s > 0.0)) integ.dt_s = 1e-7;
  return cantilever_study(loads, nloads, segments, integ, out, stdout, argc, argv, NULL);
}
