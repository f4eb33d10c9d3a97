/*
 * cmd_sweep.c: `squama sweep FILE.ini --out DIR [--threads N]`, and under
 * `mpirun -n P squama sweep ...` across processes and machines.
 *
 * How it works.  Point i belongs to rank i mod P; each rank runs its
 * points with OpenMP threads (dynamic schedule) and appends each finished
 * row, whole, with one write(2) to DIR/points.RANK.log.  A row depends only
 * on its inputs, so the schedule never shows in the results.
 * - Resume: at start every rank reads all DIR/points.*.log files (a last
 *   line without its newline, cut by a kill, is ignored) and skips the
 *   points already there, so a sweep killed at any moment and started
 *   again, with any number of processes or threads, finishes the rest and
 *   nothing is lost or run twice.
 * - Same sweep only: DIR/sweep_spec.ini holds the resolved run and grid;
 *   a different sweep in the same DIR is refused.
 * - At the end rank 0 merges the logs into DIR/sweep.csv sorted by index
 *   (written to a temporary name and renamed).
 * - SIGINT/SIGTERM: no new points start; points in flight stop and are
 *   not recorded; what finished stays in the logs.
 */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef SQUAMA_HAVE_MPI
#include <mpi.h>
#endif

static const CliOption sweep_opts[] = {
    {"out", "DIR", "output folder (created; a rerun with the same arguments resumes it)", 0},
    {"threads", "N", "OpenMP threads per process (default: OMP_NUM_THREADS or all cores)", 0},
    {"quiet", NULL, "no progress display", 0},
};

static const CliCommand sweep_cmd = {
    "sweep", "FILE.ini --out DIR [--threads N] [--quiet]\n"
             "       mpirun -n P squama sweep FILE.ini --out DIR [--threads N]",
    "Runs every point of a grid over one, two or three keys of any run (Fig. 7).\n"
    "FILE.ini is a run file with a [sweep] section (docs/run-files.md#sweeps):\n"
    "  param1 = scale.theta_free_deg   from1 = 0   to1 = 30   count1 = 16\n"
    "  param2 = scale.k_base_Nmm_per_rad   values2 = 1, 2, 4, 8, 12\n"
    "Writes DIR/sweep.csv: index, the parameters, status, then the run's result\n"
    "values (engaged, max_horizontal_disp_mm, peak_F_N, ...), one row per point, the\n"
    "same bytes at any thread or process count. Killed and started again with the\n"
    "same arguments, it finishes the remaining points.\n",
    sweep_opts, (int)(sizeof sweep_opts / sizeof sweep_opts[0]), 1};

/* --- the logs ---------------------------------------------------------- */

typedef struct {
  long npoints;
  char **rows; /* rows[i]: the finished row of point i, or NULL */
  long done;
} Results;

static int field_count(const char *s) {
  int n = 1;
  for (; *s; s++) n += *s == ',';
  return n;
}

/* Read one log: complete lines whose index is in range and whose field
 * count matches the header's are results; the first of duplicates wins. */
static void read_log(const char *path, Results *r, int fields) {
  FILE *f = fopen(path, "r");
  if (!f) return;
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  while ((len = getline(&line, &cap, f)) > 0) {
    if (line[len - 1] != '\n') break; /* cut by a kill */
    char *end;
    errno = 0;
    long i = strtol(line, &end, 10);
    if (end == line || *end != ',' || errno || i < 0 || i >= r->npoints) continue;
    line[len - 1] = '\0';
    if (field_count(line) != fields) continue;
    line[len - 1] = '\n';
    if (r->rows[i]) continue;
    r->rows[i] = strdup(line);
    if (r->rows[i]) r->done++;
  }
  free(line);
  fclose(f);
}

static void read_logs(const char *dir, Results *r, int fields) {
  /* ranks are numbered from 0; read until a gap of 64 missing files */
  for (int rank = 0, miss = 0; miss < 64; rank++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/points.%d.log", dir, rank);
    if (access(path, F_OK) != 0) {
      miss++;
      continue;
    }
    miss = 0;
    read_log(path, r, fields);
  }
}

/* The resolved spec as text: the run, then the grid (where the file sits
 * is not part of it). */
static char *spec_text(const sqRun *base, const sqSweep *sw) {
  char *run = sq_run_to_ini(base), *grid = sq_sweep_to_ini(sw), *buf = NULL;
  if (run && grid && (buf = malloc(strlen(run) + strlen(grid) + 1))) {
    strcpy(buf, run);
    strcat(buf, grid);
  }
  sq_free(run);
  sq_free(grid);
  return buf;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  char *buf = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&buf, &n);
  int c;
  while (m && (c = fgetc(f)) != EOF) fputc(c, m);
  if (m) fclose(m);
  fclose(f);
  return buf;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress(long done, long total, double t0, int tty, double *last) {
  double el = now_s() - t0, rate = el > 0 ? done / el : 0, left = rate > 0 ? (total - done) / rate : 0;
  if (tty) {
    int w = 30, k = total ? (int)(w * done / total) : w;
    fprintf(stderr, "\r  [%.*s%*s] %ld/%ld points, %.2f/s, %.0f s left   ", k,
            "##############################", w - k, "", done, total, rate, left);
    if (done == total) fputc('\n', stderr);
  } else if (el - *last >= 10.0 || done == total) {
    fprintf(stderr, "  %ld/%ld points, %.2f points/s, %.0f s left\n", done, total, rate, left);
    *last = el;
  }
}

int cmd_sweep(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&sweep_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&sweep_cmd, &a, "out"), *file = a.npos ? a.pos[0] : NULL, *v;
  int threads = 0, quiet = cli_opt(&sweep_cmd, &a, "quiet") != NULL;
  if ((v = cli_opt(&sweep_cmd, &a, "threads")) && !cli_int(&sweep_cmd, "threads", v, 1, 1024, &threads)) {
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  cli_args_free(&a); /* out and file point into argv, which outlives a */
  if (!file || !out) {
    fprintf(stderr, "squama sweep: a sweep file and --out are required (squama sweep --help)\n");
    return EXIT_INPUT;
  }
  int rank = 0, size = 1;
#ifdef SQUAMA_HAVE_MPI
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
#define SQ_FINISH(rc) do { int rc_ = (rc); MPI_Finalize(); return rc_; } while (0)
#else
#define SQ_FINISH(rc) return (rc)
#endif
  sqSweep *sw = NULL;
  sqRun *base = NULL;
  char err[1024] = "";
  sqStatus st = sq_sweep_load(file, &base, &sw, err, sizeof err);
  if (st != SQ_OK) {
    if (rank == 0) fprintf(stderr, "squama sweep: %s\n", err);
    SQ_FINISH(st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT);
  }
  char *spec = spec_text(base, sw);
  char header[4096];
  sq_sweep_header(sw, base, header, sizeof header);
  int fields = field_count(header);
  char spec_path[4200];
  snprintf(spec_path, sizeof spec_path, "%s/sweep_spec.ini", out);
  rc = EXIT_OK;
  if (rank == 0) {
    if (out_mkdir_p(out) != 0) {
      fprintf(stderr, "squama sweep: cannot create folder %s: %s\n", out, out_reason());
      rc = EXIT_RUNTIME;
    } else {
      char *old = slurp(spec_path);
      if (old && strcmp(old, spec ? spec : "") != 0) {
        fprintf(stderr,
                "squama sweep: %s holds a different sweep (%s differs from %s); use another "
                "--out folder, or delete it to start over\n",
                out, spec_path, file);
        rc = EXIT_INPUT;
      } else if (!old) {
        OutFile o;
        if (out_open(&o, out, "sweep_spec.ini") != 0) {
          rc = EXIT_RUNTIME;
        } else {
          fprintf(o.f, "%s", spec ? spec : "");
          if (out_commit(&o) != 0) rc = EXIT_RUNTIME;
        }
      }
      free(old);
    }
  }
#ifdef SQUAMA_HAVE_MPI
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  free(spec);
  if (rc != EXIT_OK) {
    sq_sweep_free(sw);
    sq_run_free(base);
    SQ_FINISH(rc);
  }

  Results res = {sq_sweep_points(sw), NULL, 0};
  res.rows = calloc((size_t)res.npoints, sizeof(char *));
  if (!res.rows) SQ_FINISH(EXIT_RUNTIME);
  read_logs(out, &res, fields);
  long *todo = malloc(sizeof(long) * (size_t)(res.npoints + 1)), ntodo = 0;
  for (long i = rank; i < res.npoints; i += size)
    if (!res.rows[i]) todo[ntodo++] = i;
  char log_path[4200];
  snprintf(log_path, sizeof log_path, "%s/points.%d.log", out, rank);
  int fd = open(log_path, O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) {
    fprintf(stderr, "squama sweep: cannot write %s: %s\n", log_path, strerror(errno));
    SQ_FINISH(EXIT_RUNTIME);
  }
  cli_signals_catch();
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  int tty = isatty(2) && !quiet, show = rank == 0 && !quiet;
  long mine_done = 0;
  double t0 = now_s(), last = 0;
  if (show)
    fprintf(stderr, "sweep: %ld points, %ld done before, %ld to run here (%d process%s)\n",
            res.npoints, res.done, ntodo, size, size > 1 ? "es" : "");
  int write_failed = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < ntodo; k++) {
    if (cli_interrupted) continue;
    long i = todo[k];
    sqRun *def = NULL;
    char perr[1024], row[8192];
    sqRunResult sum;
    memset(&sum, 0, sizeof sum);
    sqStatus pst = sq_sweep_point(sw, base, i, &def, perr, sizeof perr);
    if (pst == SQ_OK) {
      sqRunCallbacks cb;
      memset(&cb, 0, sizeof cb);
      cb.interrupt = &cli_interrupted;
      pst = sq_run_execute(def, &cb, &sum, perr, sizeof perr);
    }
    sq_run_free(def);
    if (pst == SQ_ERR_INTERRUPTED) continue; /* not a result: run again on resume */
    sq_sweep_row(sw, base, i, pst, &sum, row, sizeof row);
#pragma omp critical(sweep_log)
    {
      size_t len = strlen(row);
      if (write(fd, row, len) != (ssize_t)len) write_failed = 1;
      mine_done++;
      if (show) progress(mine_done, ntodo, t0, tty, &last);
    }
  }
  close(fd);
  cli_signals_release();
  int interrupted = cli_interrupted;
#ifdef SQUAMA_HAVE_MPI
  int any_int = interrupted, any_wf = write_failed;
  MPI_Allreduce(&interrupted, &any_int, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&write_failed, &any_wf, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  interrupted = any_int;
  write_failed = any_wf;
  MPI_Barrier(MPI_COMM_WORLD);
#endif
  if (write_failed) {
    if (rank == 0) fprintf(stderr, "squama sweep: writing the point logs failed (disk full?)\n");
    rc = EXIT_RUNTIME;
  }
  if (rank == 0 && rc == EXIT_OK) {
    for (long i = 0; i < res.npoints; i++) free(res.rows[i]), res.rows[i] = NULL;
    res.done = 0;
    read_logs(out, &res, fields);
    if (res.done == res.npoints) {
      OutFile o;
      if (out_open(&o, out, "sweep.csv") != 0) {
        rc = EXIT_RUNTIME;
      } else {
        fprintf(o.f, "%s\n", header);
        long nfail = 0;
        for (long i = 0; i < res.npoints; i++) {
          fputs(res.rows[i], o.f);
          nfail += strstr(res.rows[i], ",ok,") == NULL;
        }
        if (out_commit(&o) != 0) rc = EXIT_RUNTIME;
        if (!quiet)
          fprintf(stderr, "sweep: %s/sweep.csv: %ld points, %ld failed (their status is in the file)\n",
                  out, res.npoints, nfail);
        if (rc == EXIT_OK) figures_for(out, 0, quiet);
      }
    } else {
      fprintf(stderr,
              "squama sweep: %s: %ld of %ld points done; run the same command again to finish\n",
              interrupted ? "interrupted" : "incomplete", res.done, res.npoints);
      rc = EXIT_RUNTIME;
    }
  }
#ifdef SQUAMA_HAVE_MPI
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  for (long i = 0; i < res.npoints; i++) free(res.rows[i]);
  free(res.rows);
  free(todo);
  sq_sweep_free(sw);
  sq_run_free(base);
  SQ_FINISH(rc);
}
