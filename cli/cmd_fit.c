/* cmd_fit.c: `squama fit FILE.ini --out DIR` (paper 3.8, Table 3). */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const CliOption fit_opts[] = {
    {"out", "DIR", "output folder (created)", 0},
    {"quiet", NULL, "no progress display", 0},
};

static const CliCommand fit_cmd = {
    "fit", "FILE.ini --out DIR [--quiet]",
    "Fits run parameters to measured targets with NLopt's derivative-free\n"
    "methods (paper 3.8, Table 3). FILE.ini is a run file with a [fit] section\n"
    "(docs/run-files.md#fits): parameters, lower, upper, [start], targets,\n"
    "measured, [tolerance], [algorithm], [starts], [xtol_rel], [max_evals].\n"
    "Writes DIR/fit.csv (parameter,value,unit,lower,upper), DIR/targets.csv\n"
    "(target,measured,simulated,residual), DIR/evals.csv (every evaluation), and\n"
    "the best run in DIR/best/ (timeseries.csv, summary.csv, frames.csv, run.ini).\n",
    fit_opts, (int)(sizeof fit_opts / sizeof fit_opts[0]), 1};

/* The unit of a target: its name's ending. */
static const char *target_unit(const char *t) {
  static const char *const u[][2] = {{"_deg", "deg"}, {"_mm", "mm"}, {"_N", "N"}, {"_s", "s"}};
  size_t n = strlen(t);
  for (int i = 0; i < 4; i++) {
    size_t m = strlen(u[i][0]);
    if (n > m && !strcmp(t + n - m, u[i][0])) return u[i][1];
  }
  return "";
}

typedef struct {
  FILE *evals;
  const sqFitDef *f;
  int tty, quiet;
} FitOut;

static void on_eval(void *user, int evals, int budget, double obj, double best, const double *x) {
  FitOut *o = user;
  fprintf(o->evals, "%d", evals);
  for (int i = 0; i < o->f->nparam; i++) fprintf(o->evals, ",%.10g", x[i]);
  fprintf(o->evals, ",%.10g\n", obj);
  if (o->quiet) return;
  if (o->tty)
    cli_progress_line("  evaluation %d of at most %d, objective %.4g, best %.4g   ", evals, budget,
                      obj, best);
  else if (evals % 20 == 0)
    fprintf(stderr, "  evaluation %d of at most %d, best objective %.4g\n", evals, budget, best);
}

/* The unit of a run key, from the key table. */
static const char *key_unit(const char *key) {
  char name[128];
  const char *unit, *doc;
  for (int i = 0; sq_run_key(NULL, i, name, sizeof name, &unit, &doc); i++)
    if (!strcmp(name, key)) return unit;
  return "";
}

int cmd_fit(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&fit_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&fit_cmd, &a, "out"), *file = a.npos ? a.pos[0] : NULL;
  int quiet = cli_opt(&fit_cmd, &a, "quiet") != NULL;
  cli_args_free(&a);
  if (!file || !out) {
    fprintf(stderr, "squama fit: a fit file and --out are required (squama fit --help)\n");
    return EXIT_INPUT;
  }
  sqRun *base;
  sqFitDef f;
  char err[1024] = "";
  sqStatus st = sq_fit_load(file, &base, &f, err, sizeof err);
  if (st != SQ_OK) {
    fprintf(stderr, "squama fit: %s\n", err);
    return st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT;
  }
  rc = EXIT_RUNTIME;
  if (out_mkdir_p(out) != 0) {
    fprintf(stderr, "squama fit: cannot create folder %s: %s\n", out, out_reason());
    goto end;
  }
  OutFile ev;
  if (out_open(&ev, out, "evals.csv") != 0) goto end;
  fprintf(ev.f, "eval");
  for (int i = 0; i < f.nparam; i++) fprintf(ev.f, ",%s", f.param[i]);
  fprintf(ev.f, ",objective\n");
  FitOut fo = {ev.f, &f, isatty(2), quiet};
  cli_signals_catch();
  sqFitResult r;
  st = sq_fit_run(&f, base, on_eval, &fo, &cli_interrupted, &r, err, sizeof err);
  cli_signals_release();
  cli_progress_done(); /* the messages below on lines of their own */
  if (out_commit(&ev) != 0) goto end;
  if (st != SQ_OK && r.evals == 0) {
    fprintf(stderr, "squama fit: %s\n", err);
    rc = cli_exit_for(st);
    goto end;
  }
  OutFile fp, ft;
  if (out_open(&fp, out, "fit.csv") != 0 || out_open(&ft, out, "targets.csv") != 0) goto end;
  fprintf(fp.f, "parameter,value,unit,lower,upper\n");
  for (int i = 0; i < f.nparam; i++)
    fprintf(fp.f, "%s,%.10g,%s,%.10g,%.10g\n", f.param[i], r.x[i], key_unit(f.param[i]), f.lower[i],
            f.upper[i]);
  fprintf(ft.f, "target,measured,simulated,residual\n");
  for (int t = 0; t < f.ntarget; t++) {
    fprintf(ft.f, "%s,%.10g,", f.target[t], f.measured[t]);
    csv_num(ft.f, r.simulated[t]);
    fputc(',', ft.f);
    csv_num(ft.f, r.simulated[t] - f.measured[t]);
    fputc('\n', ft.f);
  }
  if (out_commit(&fp) != 0 || out_commit(&ft) != 0) goto end;
  /* the best run, with its full outputs */
  sqRun *best = sq_run_copy(base);
  if (!best) goto end;
  sq_fit_apply(&f, r.x, best, err, sizeof err);
  char sub[4200];
  snprintf(sub, sizeof sub, "%s/best", out);
  rc = run_to_dir(best, sub, RUN_QUIET, argc, argv, NULL);
  sq_run_free(best);
  if (!quiet) {
    printf("fit: %d evaluations (%d failed), %d start%s, objective %.4g\n", r.evals, r.failed_evals,
           r.starts_done, r.starts_done == 1 ? "" : "s", r.objective);
    for (int i = 0; i < f.nparam; i++)
      printf("  %-32s %12.6g %s  [%g, %g]\n", f.param[i], r.x[i], key_unit(f.param[i]), f.lower[i],
             f.upper[i]);
    for (int t = 0; t < f.ntarget; t++)
      printf("  %-20s measured %10.5g  simulated %10.5g  (%s)\n", f.target[t], f.measured[t],
             r.simulated[t], target_unit(f.target[t]));
  }
  if (st == SQ_ERR_INTERRUPTED) {
    fprintf(stderr, "squama fit: interrupted after %d evaluations; the best so far is written\n", r.evals);
    rc = EXIT_RUNTIME;
  } else if (st != SQ_OK) {
    fprintf(stderr, "squama fit: %s\n", err);
    rc = cli_exit_for(st);
  }
end:
  sq_run_free(base);
  return rc;
}
