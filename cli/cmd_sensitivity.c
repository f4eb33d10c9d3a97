/*
 * cmd_sensitivity.c: `squama sensitivity FILE.ini --out DIR`: the Sobol
 * indices of the engagement's outputs over a box of parameters
 * (docs/run-files.md#sensitivity).  The library makes the design and the
 * estimates (src/sensitivity.c); the design's runs go through the sweep
 * runner (cmd_sweep.c: threads, MPI, logs, resume, the folder's lock), so
 * a sensitivity folder resumes as a sweep folder does.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const CliOption sens_opts[] = {
    {"out", "DIR", "output folder (created; a rerun with the same arguments resumes it)", 0},
    {"set", "K=V", "override a key of the run first, e.g. --set run.t_end_s=0.1", 1},
    {"threads", "N", "OpenMP threads per process (default: OMP_NUM_THREADS or all cores)", 0},
    {"quiet", NULL, "no progress display", 0},
    {"no-figures", NULL, "do not draw the bar figure (sobol.png)", 0},
};

static const CliCommand sens_cmd = {
    "sensitivity",
    "FILE.ini --out DIR [--set section.key=value ...] [--threads N] [--quiet] [--no-figures]\n"
    "       mpirun -n P squama sensitivity FILE.ini --out DIR [--threads N]",
    "Global sensitivity of a run's outputs (max_horizontal_disp_mm, peak_F_N, and\n"
    "engaged: 1 if the run engaged, its mean the share that engage) to parameters with\n"
    "ranges. FILE.ini is a run file with a [sensitivity] section\n"
    "(docs/run-files.md#sensitivity):\n"
    "  parameters = start.F0_N, scale.theta0_deg   lower = 0.1, 2   upper = 0.3, 8\n"
    "  samples = 64   (base samples N: N (k + 2) runs for k parameters)\n"
    "Saltelli's design on GSL's Sobol sequence; first-order (Saltelli 2010) and total\n"
    "(Jansen) Sobol indices with percentile bootstrap intervals (bootstrap = 200,\n"
    "confidence = 0.95). Writes DIR/sobol.csv\n"
    "(output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi), DIR/outputs.csv (each output's\n"
    "mean, least and largest value), DIR/samples.csv (every run: its base sample,\n"
    "matrix, parameters and results) and DIR/sobol.png/.svg/.pdf. The runs go as a\n"
    "sweep's: threads, MPI, the same files at any count, and killed and started again\n"
    "with the same arguments it finishes the remaining runs.\n",
    sens_opts, (int)(sizeof sens_opts / sizeof sens_opts[0]), 1};

typedef struct {
  const char *out;
  const sqSensitivity *s;
  const sqSweep *pts;
  const sqRun *base;
  int quiet, figures;
} SensOut;

/* samples.csv: index, sample, matrix, then the rest of the sweep row */
static int write_samples(const SensOut *c, const char *header, char **rows, long n) {
  OutFile o;
  if (out_open(&o, c->out, "samples.csv") != 0) return -1;
  int k = sq_sensitivity_params(c->s);
  const char *rest = strchr(header, ',');
  fprintf(o.f, "index,sample,matrix%s\n", rest ? rest : "");
  for (long p = 0; p < n; p++) {
    long j = p / (k + 2);
    int r = (int)(p % (k + 2));
    const char *tail = strchr(rows[p], ',');
    if (r < 2)
      fprintf(o.f, "%ld,%ld,%s%s", p, j, r ? "B" : "A", tail ? tail : "\n");
    else
      fprintf(o.f, "%ld,%ld,AB%d%s", p, j, r - 1, tail ? tail : "\n");
  }
  return out_commit(&o);
}

static void csv_cell(FILE *f, double v) {
  fputc(',', f);
  if (isfinite(v)) csv_num(f, v);
}

static int sens_finish(void *user, const char *header, char **rows, long n) {
  SensOut *c = user;
  const char *outs[4];
  int no = sq_sensitivity_outputs(c->base, outs, 4), k = sq_sensitivity_params(c->s);
  OutFile so, oo;
  if (out_open(&so, c->out, "sobol.csv") != 0) return EXIT_RUNTIME;
  if (out_open(&oo, c->out, "outputs.csv") != 0) {
    out_abort(&so);
    return EXIT_RUNTIME;
  }
  fprintf(so.f, "output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi\n");
  fprintf(oo.f, "output,mean,min,max,runs,runs_with_value,base_samples_used\n");
  long most_used = 0; /* of any output: 0 means the study has no estimate at all */
  if (!c->quiet)
    cli_err("%-24s %-28s %8s %19s %8s %19s\n", "output", "parameter", "S1", "interval",
            "ST", "interval");
  for (int o = 0; o < no; o++) {
    sqSobolIndex ix[SQ_SOBOL_MAX_PARAMS];
    sqSensitivityStats st;
    char err[1024];
    if (sq_sensitivity_analyse(c->s, c->pts, c->base, (const char *const *)rows, outs[o], ix, &st,
                               err, sizeof err) != SQ_OK) {
      cli_err("squama sensitivity: %s\n", err);
      out_abort(&so);
      out_abort(&oo);
      return EXIT_RUNTIME;
    }
    fprintf(oo.f, "%s", outs[o]);
    csv_cell(oo.f, st.mean);
    csv_cell(oo.f, st.min);
    csv_cell(oo.f, st.max);
    fprintf(oo.f, ",%ld,%ld,%ld\n", st.runs, st.finite, st.used);
    if (st.used > most_used) most_used = st.used;
    for (int i = 0; i < k; i++) {
      fprintf(so.f, "%s,%s", outs[o], sq_sensitivity_param(c->s, i));
      const double v[6] = {ix[i].S1, ix[i].S1_lo, ix[i].S1_hi, ix[i].ST, ix[i].ST_lo, ix[i].ST_hi};
      for (int m = 0; m < 6; m++) csv_cell(so.f, v[m]);
      fputc('\n', so.f);
      if (!c->quiet)
        cli_err("%-24s %-28s %8.3f [%8.3f, %8.3f] %8.3f [%8.3f, %8.3f]\n", outs[o],
                sq_sensitivity_param(c->s, i), ix[i].S1, ix[i].S1_lo, ix[i].S1_hi, ix[i].ST,
                ix[i].ST_lo, ix[i].ST_hi);
    }
    if (!c->quiet && st.used < sq_sensitivity_samples(c->s))
      cli_err("sensitivity: %s: %ld of %ld base samples kept (the others had a failed run)\n",
              outs[o], st.used, sq_sensitivity_samples(c->s));
  }
  if (out_commit(&so) != 0) {
    out_abort(&oo);
    return EXIT_RUNTIME;
  }
  if (out_commit(&oo) != 0 || write_samples(c, header, rows, n) != 0) return EXIT_RUNTIME;
  if (!c->quiet)
    cli_err("sensitivity: %s/sobol.csv, outputs.csv, samples.csv: %ld runs\n", c->out, n);
  if (most_used == 0) { /* the files are the record of why; the study has no result */
    cli_err("squama sensitivity: no estimate: no base sample has a value of any output in all its "
            "runs (each had a failed run, or the outputs do not apply); samples.csv gives every "
            "run's status\n");
    return EXIT_NUMERICAL;
  }
  if (c->figures && plot_sobol(c->out, c->quiet) < 0)
    cli_err("squama sensitivity: warning: the figure could not be drawn; the CSV files are the result\n");
  return EXIT_OK;
}

int cmd_sensitivity(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&sens_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&sens_cmd, &a, "out"), *file = a.npos ? a.pos[0] : NULL, *v;
  int threads = 0, quiet = cli_opt(&sens_cmd, &a, "quiet") != NULL, nsets = 0,
      figures = cli_opt(&sens_cmd, &a, "no-figures") == NULL;
  if ((v = cli_opt(&sens_cmd, &a, "threads")) && !cli_int(&sens_cmd, "threads", v, 1, 1024, &threads)) {
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  if (!file || !out) {
    cli_err("squama sensitivity: a sensitivity file and --out are required (squama sensitivity --help)\n");
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  const char **sets = cli_opts(&sens_cmd, &a, "set", &nsets);
  int rank, size, mpi = cli_mpi_begin(&argc, &argv, &rank, &size);
  sqSensitivity *s = NULL;
  sqSweep *pts = NULL;
  sqRun *base = NULL;
  char *spec = NULL;
  char err[1024] = "";
  sqStatus st = sq_sensitivity_load(file, &base, &s, err, sizeof err);
  if (st != SQ_OK) {
    if (rank == 0) cli_load_error("sensitivity", file, err);
    rc = st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT;
    goto done;
  }
  const char *outs[4];
  if (sq_sensitivity_outputs(base, outs, 4) == 0) {
    if (rank == 0)
      cli_err("squama sensitivity: %s: a %s run has none of max_horizontal_disp_mm, peak_F_N, engaged\n",
              file, sq_run_kind(base));
    rc = EXIT_INPUT;
    goto done;
  }
  if (nsets > 0) {
    const char *keys[SQ_SOBOL_MAX_PARAMS];
    int nk = 0, which, i;
    for (; nk < sq_sensitivity_params(s) && nk < SQ_SOBOL_MAX_PARAMS; nk++)
      keys[nk] = sq_sensitivity_param(s, nk);
    if ((i = set_assigning(sets, nsets, keys, nk, &which)) >= 0) {
      if (rank == 0)
        cli_err("squama sensitivity: --set %s: %s is a parameter of the design; change its range in %s\n",
                sets[i], keys[which], file);
      rc = EXIT_INPUT;
    }
    if (rc == EXIT_OK) rc = apply_sets(base, sets, nsets, "sensitivity");
    if (rc == EXIT_OK && sq_sensitivity_check(s, base, file, err, sizeof err) != SQ_OK) {
      if (rank == 0) cli_err("squama sensitivity: %s\n", err);
      rc = EXIT_INPUT;
    }
    if (rc != EXIT_OK) goto done;
  }
  if ((rc = pin_path_table(base, "sensitivity", rank == 0)) != EXIT_OK) goto done;
  if (!(pts = sq_sensitivity_points(s)) || !(spec = sweep_spec_text(base, sq_sensitivity_to_ini(s)))) {
    cli_err("squama sensitivity: out of memory\n");
    rc = EXIT_RUNTIME;
    goto done;
  }
  SensOut so = {out, s, pts, base, quiet, figures};
  static const char *const writes[] = {"sensitivity_spec.ini", "sweep.lock", "samples.csv",
                                       "sobol.csv", "outputs.csv", NULL};
  SweepJob job = {"sensitivity", "sensitivity study", file, out, pts, base, "sensitivity_spec.ini",
                  spec, threads, quiet, rank, size, mpi, sens_finish, &so, writes};
  rc = sweep_run(&job);
done:
  free(spec);
  sq_sweep_free(pts);
  sq_sensitivity_free(s);
  sq_run_free(base);
  cli_args_free(&a);
  cli_mpi_end(mpi);
  return rc;
}
