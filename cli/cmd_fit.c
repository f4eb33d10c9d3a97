/* cmd_fit.c: `squama fit FILE.ini --out DIR` (paper 3.8, Table 3). */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const CliOption fit_opts[] = {
    {"out", "DIR", "output folder (created; an earlier fit there is replaced as a whole)", 0},
    {"set", "K=V", "override a key of the run before fitting, e.g. --set run.t_end_s=0.5", 1},
    {"quiet", NULL, "no progress display", 0},
    {"no-figures", NULL, "do not draw the best run's figures", 0},
};

static const CliCommand fit_cmd = {
    "fit", "FILE.ini --out DIR [--set section.key=value ...] [--quiet] [--no-figures]",
    "Fits run parameters to measured targets with NLopt's derivative-free\n"
    "methods (paper 3.8, Table 3). FILE.ini is a run file with a [fit] section\n"
    "(docs/run-files.md#fits): parameters, lower, upper, [start], targets,\n"
    "measured, [tolerance], [algorithm], [starts], [xtol_rel], [max_evals].\n"
    "Writes DIR/fit.csv (parameter,value,unit,lower,upper), DIR/targets.csv\n"
    "(target,measured,simulated,residual), DIR/evals.csv (every evaluation),\n"
    "DIR/fit.ini (the resolved fit, version and revision), and the best run in\n"
    "DIR/best/ (the run's files and figures, as squama run writes them).  The folder\n"
    "appears complete at the end, or not at all.\n",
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
    cli_err("  evaluation %d of at most %d, best objective %.4g\n", evals, budget, best);
}

/* The unit of a run key, from the key table. */
static const char *key_unit(const char *key) {
  char name[128];
  const char *unit, *doc;
  for (int i = 0; sq_run_key(NULL, i, name, sizeof name, &unit, &doc); i++)
    if (!strcmp(name, key)) return unit;
  return "";
}

/* What a fit folder may hold (an earlier fit, replaced as a whole). */
static const char *const fit_names[] = {"evals.csv", "fit.csv", "targets.csv",  "fit.ini",
                                        "best",      "*.png",   "*.svg",        "path_table.*",
                                        "path_table", NULL}; /* a table without extension */

int cmd_fit(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&fit_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&fit_cmd, &a, "out"), *file = a.npos ? a.pos[0] : NULL;
  int quiet = cli_opt(&fit_cmd, &a, "quiet") != NULL, nsets,
      run_flags = RUN_QUIET | (cli_opt(&fit_cmd, &a, "no-figures") ? RUN_NO_FIGURES : 0);
  const char **sets = cli_opts(&fit_cmd, &a, "set", &nsets);
  if (!file || !out) {
    cli_err("squama fit: a fit file and --out are required (squama fit --help)\n");
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  sqRun *base;
  sqFitDef f;
  char err[1024] = "";
  sqStatus st = sq_fit_load(file, &base, &f, err, sizeof err);
  if (st != SQ_OK) {
    cli_load_error("fit", file, err);
    cli_args_free(&a);
    return st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT;
  }
  const char *keys[SQ_FIT_MAX];
  int nk = 0, which, i;
  for (; nk < f.nparam && nk < SQ_FIT_MAX; nk++) keys[nk] = f.param[nk];
  if ((i = set_assigning(sets, nsets, keys, nk, &which)) >= 0) {
    cli_err("squama fit: --set %s: %s is a fitted parameter; change its bounds in %s\n",
            sets[i], keys[which], file);
    cli_args_free(&a);
    sq_run_free(base);
    return EXIT_INPUT;
  }
  rc = apply_sets(base, sets, nsets, "fit");
  if (rc == EXIT_OK) rc = pin_path_table(base, "fit", 1); /* every evaluation reads the same table */
  cli_args_free(&a); /* out and file point into argv */
  if (rc != EXIT_OK) {
    sq_run_free(base);
    return rc;
  }
  OutDir od;
  if ((rc = out_dir_begin(&od, out, "fit", fit_names)) != EXIT_OK) {
    sq_run_free(base);
    return rc;
  }
  rc = EXIT_RUNTIME;
  OutFile ev, spec;
  /* fit.ini reads the folder's copy of a path table, so that it reruns there */
  char *run_text = run_ini_recorded(base, &od, "fit"), *fit_text = sq_fit_to_ini(&f);
  int ok = run_text && fit_text && out_dir_file(&od, &spec, "fit.ini") == 0;
  if (ok) {
    fprintf(spec.f, "# squama fit: the resolved fit of this folder (squama fit fit.ini reruns it)\n");
    out_provenance(spec.f, argc, argv);
    fprintf(spec.f, "\n%s%s", run_text, fit_text);
    ok = out_commit(&spec) == 0;
  }
  sq_free(run_text);
  sq_free(fit_text);
  if (!ok || out_dir_file(&od, &ev, "evals.csv") != 0) goto fail;
  fprintf(ev.f, "eval");
  for (int i = 0; i < f.nparam; i++) fprintf(ev.f, ",%s", f.param[i]);
  fprintf(ev.f, ",objective\n");
  FitOut fo = {ev.f, &f, isatty(2), quiet};
  cli_signals_catch();
  sqFitResult r;
  st = sq_fit_run(&f, base, on_eval, &fo, &cli_interrupted, &r, err, sizeof err);
  cli_signals_release();
  cli_progress_done(); /* the messages below on lines of their own */
  if (out_commit(&ev) != 0) goto fail;
  if (st != SQ_OK && r.evals == 0) {
    cli_err("squama fit: %s\n", err);
    out_dir_abort(&od);
    sq_run_free(base);
    return cli_exit_for(st);
  }
  OutFile fp, ft;
  if (out_dir_file(&od, &fp, "fit.csv") != 0) goto fail;
  if (out_dir_file(&od, &ft, "targets.csv") != 0) {
    out_abort(&fp);
    goto fail;
  }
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
  if (out_commit(&fp) != 0) {
    out_abort(&ft);
    goto fail;
  }
  if (out_commit(&ft) != 0) goto fail;
  /* the best run, with its full outputs, inside the new folder; an
   * interrupt of the search has been answered (it stopped), so the best
   * run starts with the flag down (a second interrupt stops it) */
  cli_interrupted = 0;
  sqRun *best = sq_run_copy(base);
  if (!best) goto fail;
  if (sq_fit_apply(&f, r.x, best, err, sizeof err) != SQ_OK) { /* the best point is in the box */
    cli_err("squama fit: %s\n", err);
    sq_run_free(best);
    goto fail;
  }
  char sub[sizeof od.tmp + 8];
  snprintf(sub, sizeof sub, "%s/best", od.tmp);
  int brc = run_to_dir(best, sub, run_flags, argc, argv, NULL, "fit");
  sq_run_free(best);
  if (brc == EXIT_RUNTIME || brc == EXIT_INPUT) goto fail;
  if (out_dir_commit(&od) != 0) {
    sq_run_free(base);
    return EXIT_RUNTIME;
  }
  rc = brc;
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
    cli_err("squama fit: interrupted after %d evaluations; the best so far is written\n", r.evals);
    rc = EXIT_RUNTIME;
  } else if (st != SQ_OK) {
    cli_err("squama fit: %s\n", err);
    rc = cli_exit_for(st);
  }
  sq_run_free(base);
  return rc;
fail:
  cli_err("squama fit: %s is as it was before this fit\n", out);
  out_dir_abort(&od);
  sq_run_free(base);
  return EXIT_RUNTIME;
}
