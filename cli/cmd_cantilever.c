/* cmd_cantilever.c: `squama cantilever`: the Fig. 3a validation. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOADS 64

static const CliOption cant_opts[] = {
    {"load-N", "LIST", "tip load(s) in N, comma separated, e.g. 0.01,0.1,1", 0},
    {"out", "DIR", "output folder (created)", 0},
    {"segments", "N", "pillar segments, 2 to 256, default 8", 0},
    {"dt-s", "DT", "fixed RK4 step (s); default 1/omega_max of the chain", 0},
    {"integrator", "NAME", "rk4 (default), rkf45 or rk8pd (GSL, adaptive), implicit (SUNDIALS), auto (implicit and RK4)", 0},
    {"quiet", NULL, "print nothing but errors (the table is in cantilever_tip.csv)", 0},
    {"no-figures", NULL, "do not draw fig3a", 0},
};

static const CliCommand cant_cmd = {
    "cantilever", "--load-N P[,P...] --out DIR [options] [--quiet] [--no-figures]",
    "The cantilever validation of paper 3.6 (Fig. 3a): a vertical pillar clamped\n"
    "at its base under a dead horizontal tip load P, by four models side by side:\n"
    "dynamic (relaxed to rest), discrete_static (direct nonlinear solve),\n"
    "euler_bernoulli (linear theory) and elastica (exact large deflection).\n"
    "Writes DIR/cantilever_tip.csv, DIR/cantilever_profile.csv and DIR/run.ini.\n",
    cant_opts, (int)(sizeof cant_opts / sizeof cant_opts[0]), 0};

int cantilever_study(const double *loads, int nloads, int segments, sqIntegratorDef integ,
                     const char *dir, FILE *table, int figures, int argc, char **argv,
                     sqCantileverResult ***results_out) {
  static const char *const names[] = {"cantilever_tip.csv", "cantilever_profile.csv", "run.ini",
                                      "*.png", "*.svg", "*.pdf", NULL};
  OutDir od;
  int rc = out_dir_begin(&od, dir, "cantilever", names);
  if (rc != EXIT_OK) return rc;
  sqCantileverResult **res = calloc((size_t)nloads, sizeof *res);
  if (!res) {
    out_dir_abort(&od);
    return EXIT_RUNTIME;
  }
  char err[512] = "";
  rc = EXIT_RUNTIME;
  cli_signals_catch(); /* SIGINT/SIGTERM: the relaxation stops, nothing is written */
  for (int k = 0; k < nloads; k++) {
    sqCantileverDef def = sq_default_cantilever_def();
    def.load_N = loads[k];
    def.segments = segments;
    def.integrator = integ;
    def.interrupt = &cli_interrupted;
    sqStatus st = sq_cantilever_run(&def, &res[k], err, sizeof err);
    if (st != SQ_OK) {
      cli_signals_release();
      if (st == SQ_ERR_INPUT && !strncmp(err, "cantilever: load =", 18)) /* it names the load */
        cli_err("squama %s\n", err);
      else
        cli_err("squama cantilever: load %g N: %s [%s]\n", loads[k], err, sq_status_name(st));
      rc = st == SQ_ERR_INTERRUPTED ? EXIT_RUNTIME : cli_exit_for(st);
      goto fail0;
    }
  }
  cli_signals_release();
  OutFile tip, prof, ini;
  if (out_dir_file(&od, &tip, "cantilever_tip.csv") != 0) goto fail0;
  if (out_dir_file(&od, &prof, "cantilever_profile.csv") != 0) goto fail1;
  if (out_dir_file(&od, &ini, "run.ini") != 0) goto fail2;
  fprintf(tip.f, "model,load_N,segments,tip_dx_mm,tip_dy_mm\n");
  fprintf(prof.f, "model,load_N,node,y_mm,x_mm\n");
  for (int k = 0; k < nloads; k++) {
    const sqCantileverResult *r = res[k];
    for (int mk = 0; mk < SQ_CANT_MODEL_COUNT; mk++) {
      const sqCantileverCurve *cv = &r->model[mk];
      int discrete = mk == SQ_CANT_DYNAMIC || mk == SQ_CANT_DISCRETE_STATIC;
      fprintf(tip.f, "%s,%.10g,", sq_cantilever_model_name(mk), loads[k]);
      if (discrete) fprintf(tip.f, "%d", segments);
      fprintf(tip.f, ",%.10g,%.10g\n", cv->tip_dx_mm, cv->tip_dy_mm);
      for (int i = 0; i < r->nodes; i++)
        fprintf(prof.f, "%s,%.10g,%d,%.10g,%.10g\n", sq_cantilever_model_name(mk), loads[k], i,
                cv->node_y_mm[i], cv->node_x_mm[i]);
      if (!discrete)
        for (int i = 0; i < SQ_CANT_DENSE_POINTS; i++)
          fprintf(prof.f, "%s,%.10g,,%.10g,%.10g\n", sq_cantilever_model_name(mk), loads[k],
                  cv->dense_y_mm[i], cv->dense_x_mm[i]);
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
            loads[k], res[k]->dt_s, loads[k], (unsigned long long)res[k]->stats.steps, loads[k],
            (unsigned long long)res[k]->stats.rhs_evals);
  fprintf(ini.f,
          "\n[pillar]\nlength_mm = 4\nwidth_mm = 24.2\nthickness_mm = 0.12\nyoungs_modulus_MPa = "
          "2280\ndensity_kg_m3 = 1390\ndamping_ratio = 0.1\nbase_rule = zero_slope\n"
          "base_factor = %.10g\n",
          sq_zero_slope_factor(segments));
  if (out_commit(&tip) != 0) {
    out_abort(&ini);
    goto fail2;
  }
  if (out_commit(&prof) != 0) {
    out_abort(&ini);
    goto fail0;
  }
  if (out_commit(&ini) != 0) goto fail0;
  long io0 = fig_io_failures();
  if (figures) figures_for(od.tmp, od.dir, 0, 1); /* they appear with the folder */
  if (fig_io_failures() != io0 || out_dir_commit(&od) != 0) { /* a figure not written: as any file */
    rc = EXIT_RUNTIME;
    goto fail0;
  }
  if (table && figures) cli_err("figures: %s/*.png, *.svg, *.pdf\n", dir);
  if (table) {
    fprintf(table, "tip deflection tip_dx_mm (pillar, %d segments)\n", segments);
    fprintf(table, "%10s %14s %16s %16s %14s   %s\n", "load_N", "dynamic", "discrete_static",
            "euler_bernoulli", "elastica", "base FD slope");
    for (int k = 0; k < nloads; k++)
      fprintf(table, "%10.4g %14.6f %16.6f %16.6f %14.6f   %.2e\n", loads[k],
              res[k]->model[0].tip_dx_mm, res[k]->model[1].tip_dx_mm, res[k]->model[2].tip_dx_mm,
              res[k]->model[3].tip_dx_mm, res[k]->base_fd_slope);
  }
  if (results_out) {
    *results_out = res;
    return EXIT_OK;
  }
  rc = EXIT_OK;
  goto fail0;
fail2:
  out_abort(&prof);
fail1:
  out_abort(&tip);
fail0:
  out_dir_abort(&od);
  for (int k = 0; k < nloads; k++) sq_free(res[k]);
  free(res);
  return rc;
}

int cmd_cantilever(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&cant_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&cant_cmd, &a, "out"), *v;
  double loads[MAX_LOADS];
  int nloads = 0, segments = 8;
  sqIntegratorDef integ = sq_default_cantilever_def().integrator;
  rc = EXIT_INPUT;
  if ((v = cli_opt(&cant_cmd, &a, "load-N")) && (nloads = sq_parse_number_list(v, loads, MAX_LOADS)) <= 0) {
    cli_err("squama cantilever: --load-N: '%s' is not a comma list of numbers (N)\n", v);
    goto end;
  }
  if ((v = cli_opt(&cant_cmd, &a, "segments")) && !cli_int(&cant_cmd, "segments", v, 2, SQ_MAX_SEGMENTS, &segments))
    goto end;
  if ((v = cli_opt(&cant_cmd, &a, "dt-s")) && (!sq_parse_number(v, &integ.dt_s) || integ.dt_s <= 0.0)) {
    cli_err("squama cantilever: --dt-s: '%s' is not a positive number (s)\n", v);
    goto end;
  }
  if ((v = cli_opt(&cant_cmd, &a, "integrator"))) {
    int k = sq_integrator_kind_from_name(v);
    if (k < 0) {
      cli_err("squama cantilever: --integrator: '%s' is not rk4, rkf45, rk8pd, implicit or auto\n", v);
      goto end;
    }
    integ.kind = (sqIntegratorKind)k;
  }
  if (nloads <= 0 || !out) {
    cli_err("squama cantilever: --load-N and --out are required (squama cantilever --help)\n");
    goto end;
  }
  if (integ.kind != SQ_INTEGRATOR_RK4 && !(integ.dt_s > 0.0)) integ.dt_s = 1e-7;
  int quiet = cli_opt(&cant_cmd, &a, "quiet") != NULL;
  rc = cantilever_study(loads, nloads, segments, integ, out, quiet ? NULL : stdout,
                        cli_opt(&cant_cmd, &a, "no-figures") == NULL, argc, argv, NULL);
end:
  cli_args_free(&a);
  return rc;
}
