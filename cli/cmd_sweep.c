/*
 * cmd_sweep.c: `squama sweep FILE.ini --out DIR [--threads N]` (and under
 * `mpirun`): the command, its folder's sweep.csv and crest.csv and its
 * figure; the points are run by sweep_run.c, which says how.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const CliOption sweep_opts[] = {
    {"out", "DIR", "output folder (created; a rerun with the same arguments resumes it)", 0},
    {"set", "K=V", "override a key of the run before sweeping, e.g. --set run.t_end_s=0.1", 1},
    {"threads", "N", "OpenMP threads per process (default: OMP_NUM_THREADS or all cores)", 0},
    {"quiet", NULL, "no progress display", 0},
    {"no-figures", NULL, "do not draw fig7 from sweep.csv", 0},
};

static const CliCommand sweep_cmd = {
    "sweep", "FILE.ini --out DIR [--set section.key=value ...] [--threads N] [--quiet] [--no-figures]\n"
             "       mpirun -n P squama sweep FILE.ini --out DIR [--threads N]",
    "Runs every point of a grid over one, two or three keys of any run (Fig. 7).\n"
    "FILE.ini is a run file with a [sweep] section (docs/run-files.md#sweeps):\n"
    "  param1 = scale.theta_free_deg   from1 = 0   to1 = 30   count1 = 16\n"
    "  param2 = scale.k_base_Nmm_per_rad   values2 = 1, 2, 4, 8, 12\n"
    "With refine_levels = L and refine_tol_mm, cells whose corners differ are split,\n"
    "level by level (an adaptive map that finds its own crests).\n"
    "Writes DIR/sweep.csv: index, the parameters, status, level, then the run's\n"
    "result values (engaged, max_horizontal_disp_mm, peak_F_N, ...), one row per\n"
    "point, the same bytes at any thread or process count; for the kinds with\n"
    "max_horizontal_disp_mm, DIR/crest.csv: along param1, the largest engagement of\n"
    "every row. Killed and started again with the\n"
    "same arguments, it finishes the remaining points.\n",
    sweep_opts, (int)(sizeof sweep_opts / sizeof sweep_opts[0]), 1};

/* --- squama sweep ---------------------------------------------------------- */

typedef struct {
  const char *out;
  sqSweep *sw;
  const sqRun *base;
  int quiet, figures;
} SweepOut;

/* The run's kind has crests: its sweep rows carry max_horizontal_disp_mm
 * (engagement, glass_arm; not load_cell or belly). */
static int has_crests(const sqRun *base) {
  return run_shows(base, SQ_SHOW_SWEEP, "max_horizontal_disp_mm");
}

/* DIR/crest.csv from the rows (the caller knows the kind has crests); 0 or
 * -1 after a message. */
static int write_crests(const SweepOut *s, char **rows) {
  long nr = 1;
  for (int d = 1; d < sq_sweep_dims(s->sw); d++) nr *= sq_sweep_count(s->sw, d);
  sqSweepCrest *c = malloc(sizeof *c * (size_t)nr);
  char err[1024], hdr[1024];
  if (!c || sq_sweep_crests(s->sw, s->base, (const char *const *)rows, c, nr, err, sizeof err) < 0) {
    cli_err("squama sweep: crest.csv: %s\n", c ? err : "out of memory");
    free(c);
    return -1;
  }
  sq_sweep_crest_header(s->sw, s->base, hdr, sizeof hdr);
  OutFile o;
  if (out_open(&o, s->out, "crest.csv") != 0) {
    free(c);
    return -1;
  }
  fprintf(o.f, "%s\n", hdr);
  for (long r = 0; r < nr; r++) {
    for (int d = 1; d < sq_sweep_dims(s->sw); d++) {
      csv_num(o.f, c[r].at[d]);
      fputc(',', o.f);
    }
    csv_num(o.f, c[r].crest);
    fputc(',', o.f);
    csv_num(o.f, c[r].value_mm);
    fputc(',', o.f);
    csv_num(o.f, c[r].step);
    if (c[r].index >= 0)
      fprintf(o.f, ",%ld,%ld,", c[r].index, c[r].anchored);
    else
      fprintf(o.f, ",,%ld,", c[r].anchored);
    csv_num(o.f, c[r].anchored_from);
    fputc(',', o.f);
    csv_num(o.f, c[r].anchored_to);
    fputc('\n', o.f);
  }
  free(c);
  return out_commit(&o);
}

static int sweep_finish(void *user, const char *header, char **rows, long n) {
  SweepOut *s = user;
  OutFile o;
  if (out_open(&o, s->out, "sweep.csv") != 0) return EXIT_RUNTIME;
  fprintf(o.f, "%s\n", header);
  long nfail = 0;
  for (long i = 0; i < n; i++) {
    fputs(rows[i], o.f);
    nfail += strstr(rows[i], ",ok,") == NULL;
  }
  if (out_commit(&o) != 0) return EXIT_RUNTIME;
  int crests = has_crests(s->base);
  if (crests && write_crests(s, rows) != 0) return EXIT_RUNTIME;
  if (!s->quiet) {
    int lv = sq_sweep_refine_levels(s->sw);
    char refined[128] = "";
    if (lv > 0)
      snprintf(refined, sizeof refined, " (%ld on the grid, %ld from refinement)",
               sq_sweep_grid_points(s->sw), n - sq_sweep_grid_points(s->sw));
    cli_err("sweep: %s/sweep.csv: %ld points%s, %ld failed (their status is in the file)", s->out,
            n, refined, nfail);
    if (crests) cli_err("; %s/crest.csv", s->out);
    fputc('\n', stderr);
  }
  long io0 = fig_io_failures();
  if (s->figures) figures_for(s->out, s->out, 0, s->quiet);
  return fig_io_failures() != io0 ? EXIT_RUNTIME : EXIT_OK; /* sweep.csv whole, a figure not */
}

int cmd_sweep(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&sweep_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&sweep_cmd, &a, "out"), *file = a.npos ? a.pos[0] : NULL, *v;
  int threads = 0, quiet = cli_opt(&sweep_cmd, &a, "quiet") != NULL, nsets = 0,
      figures = cli_opt(&sweep_cmd, &a, "no-figures") == NULL;
  if ((v = cli_opt(&sweep_cmd, &a, "threads")) && !cli_int(&sweep_cmd, "threads", v, 1, 1024, &threads)) {
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  if (!file || !out) {
    cli_err("squama sweep: a sweep file and --out are required (squama sweep --help)\n");
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  const char **sets = cli_opts(&sweep_cmd, &a, "set", &nsets);
  int rank, size, mpi = cli_mpi_begin(&argc, &argv, &rank, &size);
  sqSweep *sw = NULL;
  sqRun *base = NULL;
  char err[1024] = "";
  sqStatus st = sq_sweep_load(file, &base, &sw, err, sizeof err);
  if (st != SQ_OK) {
    if (rank == 0) cli_load_error("sweep", file, err);
    rc = st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT;
    goto done;
  }
  if (nsets > 0) { /* --set: on the run, then every point checked again */
    const char *keys[SQ_SWEEP_MAX_DIMS];
    int nk = 0, which, i;
    for (; nk < sq_sweep_dims(sw) && nk < SQ_SWEEP_MAX_DIMS; nk++) keys[nk] = sq_sweep_param(sw, nk);
    if ((i = set_assigning(sets, nsets, keys, nk, &which)) >= 0) {
      if (rank == 0)
        cli_err("squama sweep: --set %s: %s is swept (param%d); change its values in %s\n",
                sets[i], keys[which], which + 1, file);
      rc = EXIT_INPUT;
    }
    if (rc == EXIT_OK) rc = apply_sets(base, sets, nsets, "sweep");
    if (rc == EXIT_OK && sq_sweep_check(sw, base, file, err, sizeof err) != SQ_OK) {
      if (rank == 0) cli_err("squama sweep: %s\n", err);
      rc = EXIT_INPUT;
    }
    if (rc != EXIT_OK) goto done;
  }
  /* the spec names the path table's bytes: a resume with another is refused */
  if ((rc = pin_path_table(base, "sweep", rank == 0)) != EXIT_OK) goto done;
  char *spec = sweep_spec_text(base, sq_sweep_to_ini(sw));
  if (!spec) {
    rc = EXIT_RUNTIME;
    goto done;
  }
  SweepOut so = {out, sw, base, quiet, figures};
  static const char *const writes[] = {"sweep_spec.ini", "sweep.lock", "sweep.csv", "crest.csv",
                                       NULL};
  SweepJob job = {"sweep", "sweep", file, out, sw, base, "sweep_spec.ini", spec, threads, quiet,
                  rank, size, mpi, sweep_finish, &so, writes};
  rc = sweep_run(&job);
  free(spec);
done:
  sq_sweep_free(sw);
  sq_run_free(base);
  cli_args_free(&a);
  cli_mpi_end(mpi);
  return rc;
}
