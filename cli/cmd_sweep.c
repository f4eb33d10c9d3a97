/*
 * cmd_sweep.c: `squama sweep FILE.ini --out DIR [--threads N]`, and under
 * `mpirun -n P squama sweep ...` across processes and machines.
 *
 * How it works.  Point i belongs to rank i mod P; each rank runs its
 * points with OpenMP threads (dynamic schedule) and appends each finished
 * row, whole, with one write(2) to DIR/points.RANK.log, as a record that
 * checks itself: ROW, a tab, and 16 hex digits of ROW's SHA-256.  A row
 * depends only on its inputs, so the schedule never shows in the results.
 * - Resume: at start every rank reads all DIR/points.*.log files through
 *   the table reader (bounded lines) and keeps the records up to the first
 *   that is not whole (cut without its newline by a full disk or a kill,
 *   or failing its checksum); each rank cuts its own log back to there
 *   before it appends, so a torn record is never joined to the next one.
 *   The points not kept are run again, so a sweep killed at any moment and
 *   started again, with any number of processes or threads, gives the
 *   same sweep.csv.
 * - One sweep at a time: rank 0 holds a lock (flock) on DIR/sweep.lock
 *   while it runs; a second sweep into DIR fails at once.  The lock dies
 *   with the process: a killed sweep never leaves the folder locked.
 * - Same sweep only: DIR/sweep_spec.ini holds the squama version and
 *   revision, the resolved run and grid; a different sweep (or another
 *   squama) in the same DIR is refused.
 * - At the end rank 0 merges the logs into DIR/sweep.csv sorted by index
 *   (written to a temporary name and renamed).
 * - SIGINT/SIGTERM: no new points start; points in flight stop and are
 *   not recorded; what finished stays in the logs.
 */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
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
    "Writes DIR/sweep.csv: index, the parameters, status, then the run's result\n"
    "values (engaged, max_horizontal_disp_mm, peak_F_N, ...), one row per point, the\n"
    "same bytes at any thread or process count. Killed and started again with the\n"
    "same arguments, it finishes the remaining points.\n",
    sweep_opts, (int)(sizeof sweep_opts / sizeof sweep_opts[0]), 1};

/* --- the logs ---------------------------------------------------------- */

typedef struct {
  long npoints;
  char **rows; /* rows[i]: the finished row of point i (with its newline), or NULL */
  long done;
} Results;

static int field_count(const char *s) {
  int n = 1;
  for (; *s; s++) n += *s == ',';
  return n;
}

enum { CHECK_HEX = 16, LOG_LINE_MAX = 16384 };

/* The checksum of a row: the first 16 hex digits of its SHA-256. */
static void row_check(const char *row, size_t n, char out[CHECK_HEX + 1]) {
  char hex[65];
  sq_sha256_hex(row, n, hex);
  memcpy(out, hex, CHECK_HEX);
  out[CHECK_HEX] = '\0';
}

typedef struct {
  Results *r;
  int fields;
  long long good_end; /* where the last whole record ends */
} LogCtx;

/* A record: ROW<TAB>CHECK, a newline after it, the checksum right, the
 * index in the grid and the field count of the header.  The first record
 * that is not ends the log: it and all after it are run again. */
static int log_record(void *user, const sqTableLine *L, char *err, size_t err_sz) {
  (void)err;
  (void)err_sz;
  LogCtx *c = user;
  if (!L->ended || L->count != 2 || strlen(L->field[1]) != CHECK_HEX) return 1;
  const char *row = L->field[0];
  char check[CHECK_HEX + 1];
  row_check(row, strlen(row), check);
  if (strcmp(check, L->field[1]) != 0) return 1;
  char *end;
  errno = 0;
  long i = strtol(row, &end, 10);
  if (end == row || *end != ',' || errno || i < 0 || i >= c->r->npoints ||
      field_count(row) != c->fields)
    return 1;
  c->good_end = L->offset + (long long)L->length + 1;
  if (c->r->rows[i]) return 0; /* the first of duplicates wins */
  size_t n = strlen(row);
  char *copy = malloc(n + 2);
  if (!copy) return 1;
  memcpy(copy, row, n);
  memcpy(copy + n, "\n", 2);
  c->r->rows[i] = copy;
  c->r->done++;
  return 0;
}

/* Read one log; returns the offset where its whole records end. */
static long long read_log(const char *path, Results *r, int fields) {
  sqTableDef d = sq_default_table_def();
  d.delimiter = '\t';
  d.comments = 0;
  d.max_line_bytes = LOG_LINE_MAX;
  d.max_rows = LONG_MAX - 1;
  d.max_bytes = 1LL << 42;
  LogCtx c = {r, fields, 0};
  sq_table_scan(path, &d, log_record, &c, NULL, 0); /* an error is where the log ends */
  return c.good_end;
}

/* Every rank's log; *own_end gets where the whole records of rank own's
 * end (0 if it has none). */
static void read_logs(const char *dir, Results *r, int fields, int own, long long *own_end) {
  if (own_end) *own_end = 0;
  /* ranks are numbered from 0; read until a gap of 64 missing files */
  for (int rank = 0, miss = 0; miss < 64; rank++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/points.%d.log", dir, rank);
    if (access(path, F_OK) != 0) {
      miss++;
      continue;
    }
    miss = 0;
    long long end = read_log(path, r, fields);
    if (rank == own && own_end) *own_end = end;
  }
}

/* The resolved spec as text: who made it, the run, then the grid (where
 * the file sits is not part of it). */
static char *spec_text(const sqRun *base, const sqSweep *sw) {
  char *run = sq_run_to_ini(base), *grid = sq_sweep_to_ini(sw), *buf = NULL;
  if (run && grid) {
    const char *fmt = "[provenance]\nsquama_version = %s\ngit_revision = %s\n\n%s%s";
    int n = snprintf(NULL, 0, fmt, sq_version(), sq_git_revision(), run, grid);
    if (n > 0 && (buf = malloc((size_t)n + 1)))
      snprintf(buf, (size_t)n + 1, fmt, sq_version(), sq_git_revision(), run, grid);
  }
  sq_free(run);
  sq_free(grid);
  return buf;
}

/* At most max bytes of a file (NULL if it cannot be read). */
static char *read_at_most(const char *path, size_t max) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = malloc(max + 1);
  size_t n = buf ? fread(buf, 1, max, f) : 0;
  fclose(f);
  if (buf) buf[n] = '\0';
  return buf;
}

/* Where a spec's part after its provenance block starts. */
static size_t spec_body(const char *s) {
  const char *p = strstr(s, "\n\n");
  return p ? (size_t)(p - s) + 2 : 0;
}

/* Take the folder's lock; -1 after a message if another sweep holds it. */
static int lock_folder(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/sweep.lock", dir);
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    fprintf(stderr, "squama sweep: cannot write %s: %s\n", path, strerror(errno));
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = "";
    ssize_t n = read(fd, pid, sizeof pid - 1);
    pid[n > 0 ? n : 0] = '\0';
    pid[strcspn(pid, "\n")] = '\0';
    fprintf(stderr,
            "squama sweep: %s is in use by another sweep%s%s%s; wait for it to end, or use "
            "another --out folder\n",
            dir, pid[0] ? " (process " : "", pid, pid[0] ? ")" : "");
    close(fd);
    return -2;
  }
  char pid[32];
  int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
  if (ftruncate(fd, 0) == 0 && write(fd, pid, (size_t)n) < 0) { /* only informative */
  }
  return fd;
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
    cli_progress_open(done != total);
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
  int threads = 0, quiet = cli_opt(&sweep_cmd, &a, "quiet") != NULL, nsets = 0,
      figures = cli_opt(&sweep_cmd, &a, "no-figures") == NULL;
  if ((v = cli_opt(&sweep_cmd, &a, "threads")) && !cli_int(&sweep_cmd, "threads", v, 1, 1024, &threads)) {
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  if (!file || !out) {
    fprintf(stderr, "squama sweep: a sweep file and --out are required (squama sweep --help)\n");
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  const char **sets = cli_opts(&sweep_cmd, &a, "set", &nsets);
  int rank = 0, size = 1;
#ifdef SQUAMA_HAVE_MPI
  /* MPI only under a launcher (mpirun, srun): its start-up costs half a
   * second, and a lone process is one rank anyway */
  int mpi = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMI_RANK") ||
            getenv("PMIX_RANK") || getenv("MPI_LOCALNRANKS");
  if (mpi) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
#define SQ_FINISH(rc) do { int rc_ = (rc); cli_args_free(&a); if (mpi) MPI_Finalize(); return rc_; } while (0)
#else
#define SQ_FINISH(rc) do { int rc_ = (rc); cli_args_free(&a); return rc_; } while (0)
#endif
  sqSweep *sw = NULL;
  sqRun *base = NULL;
  char err[1024] = "";
  sqStatus st = sq_sweep_load(file, &base, &sw, err, sizeof err);
  if (st != SQ_OK) {
    if (rank == 0) fprintf(stderr, "squama sweep: %s\n", err);
    SQ_FINISH(st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT);
  }
  if (nsets > 0) { /* --set: on the run, then every point checked again */
    for (int i = 0; i < nsets && rc == EXIT_OK; i++)
      for (int d = 0; d < sq_sweep_dims(sw); d++) {
        size_t n = strlen(sq_sweep_param(sw, d));
        if (!strncmp(sets[i], sq_sweep_param(sw, d), n) && sets[i][n] == '=') {
          if (rank == 0)
            fprintf(stderr, "squama sweep: --set %s: %s is swept (param%d); change its values in %s\n",
                    sets[i], sq_sweep_param(sw, d), d + 1, file);
          rc = EXIT_INPUT;
        }
      }
    if (rc == EXIT_OK) rc = apply_sets(base, sets, nsets, "sweep");
    if (rc == EXIT_OK && sq_sweep_check(sw, base, file, err, sizeof err) != SQ_OK) {
      if (rank == 0) fprintf(stderr, "squama sweep: %s\n", err);
      rc = EXIT_INPUT;
    }
    if (rc != EXIT_OK) {
      sq_sweep_free(sw);
      sq_run_free(base);
      SQ_FINISH(rc);
    }
  }
  char *spec = spec_text(base, sw);
  char header[4096];
  sq_sweep_header(sw, base, header, sizeof header);
  int fields = field_count(header), lock = -1;
  char spec_path[4200];
  snprintf(spec_path, sizeof spec_path, "%s/sweep_spec.ini", out);
  rc = spec ? EXIT_OK : EXIT_RUNTIME;
  if (rank == 0 && rc == EXIT_OK) {
    if (out_refuse_file(out, "sweep")) {
      rc = EXIT_INPUT;
    } else if (out_mkdir_p(out) != 0) {
      fprintf(stderr, "squama sweep: cannot create folder %s: %s\n", out, out_reason());
      rc = EXIT_RUNTIME;
    } else if ((lock = lock_folder(out)) < 0) {
      rc = EXIT_RUNTIME;
    } else {
      out_clean_stale(out); /* temporary files of killed sweeps */
      size_t n = strlen(spec);
      char *old = read_at_most(spec_path, n + 1);
      if (old && strcmp(old, spec) != 0) {
        if (strcmp(old + spec_body(old), spec + spec_body(spec)) == 0)
          fprintf(stderr,
                  "squama sweep: %s was started by another squama (its %s names the version and "
                  "revision), and one sweep.csv holds the rows of one squama only; use another "
                  "--out folder, or delete it to start over\n",
                  out, spec_path);
        else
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
          fputs(spec, o.f);
          if (out_commit(&o) != 0) rc = EXIT_RUNTIME;
        }
      }
      free(old);
    }
  }
#ifdef SQUAMA_HAVE_MPI
  if (mpi) MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  free(spec);
  if (rc != EXIT_OK) {
    if (lock >= 0) close(lock);
    sq_sweep_free(sw);
    sq_run_free(base);
    SQ_FINISH(rc);
  }

  Results res = {sq_sweep_points(sw), NULL, 0};
  res.rows = calloc((size_t)res.npoints, sizeof(char *));
  long *todo = malloc(sizeof(long) * (size_t)(res.npoints + 1)), ntodo = 0;
  if (!res.rows || !todo) {
    fprintf(stderr, "squama sweep: out of memory for %ld points\n", res.npoints);
    SQ_FINISH(EXIT_RUNTIME);
  }
  long long log_size; /* this rank's log: cut back to its last whole record, then appended to */
  read_logs(out, &res, fields, rank, &log_size);
  char log_path[4200];
  snprintf(log_path, sizeof log_path, "%s/points.%d.log", out, rank);
  int fd = open(log_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0 || ftruncate(fd, (off_t)log_size) != 0) {
    fprintf(stderr, "squama sweep: cannot write %s: %s\n", log_path, strerror(errno));
    SQ_FINISH(EXIT_RUNTIME);
  }
  for (long i = rank; i < res.npoints; i += size)
    if (!res.rows[i]) todo[ntodo++] = i;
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
  int write_failed = 0, write_errno = 0;
  long n_refused = 0, first_refused = -1; /* points whose run is bad input (grids past 100 000) */
  char refused_why[1024] = "";
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < ntodo; k++) {
    int stop;
#pragma omp atomic read
    stop = write_failed;
    if (cli_interrupted || stop) continue;
    long i = todo[k];
    sqRun *def = NULL;
    char perr[1024], row[8192], rec[8192 + CHECK_HEX + 2];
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
    if (pst == SQ_ERR_INPUT) {
#pragma omp critical(sweep_refused)
      {
        if (n_refused++ == 0 || i < first_refused) {
          first_refused = i;
          snprintf(refused_why, sizeof refused_why, "%s", perr);
        }
      }
    }
    sq_sweep_row(sw, base, i, pst, &sum, row, sizeof row);
    size_t n = strcspn(row, "\n");
    char check[CHECK_HEX + 1];
    row_check(row, n, check);
    int len = snprintf(rec, sizeof rec, "%.*s\t%s\n", (int)n, row, check);
#pragma omp critical(sweep_log)
    {
      if (!write_failed) {
        if (out_write_all(fd, rec, (size_t)len) != 0) {
          write_errno = errno;
          /* no torn record stays behind to be joined to the next one */
          if (ftruncate(fd, (off_t)log_size) != 0) { /* resume cuts it then */
          }
#pragma omp atomic write
          write_failed = 1;
        } else {
          log_size += len;
          mine_done++;
          if (show) progress(mine_done, ntodo, t0, tty, &last);
        }
      }
    }
  }
  close(fd);
  cli_signals_release();
  cli_progress_done();
  int interrupted = cli_interrupted;
#ifdef SQUAMA_HAVE_MPI
  int any_int = interrupted, any_wf = write_failed;
  if (mpi) {
    MPI_Allreduce(&interrupted, &any_int, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&write_failed, &any_wf, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  interrupted = any_int;
  write_failed = any_wf;
#endif
  if (n_refused > 0) /* the status column says SQ_ERR_INPUT; here is why */
    fprintf(stderr, "squama sweep: %ld point%s refused as bad input; point %ld: %s\n", n_refused,
            n_refused == 1 ? "" : "s", first_refused, refused_why);
  if (write_failed) {
    if (rank == 0)
      fprintf(stderr,
              "squama sweep: cannot write %s: %s; the points done are kept: run the same command "
              "again to finish\n",
              log_path, strerror(write_errno ? write_errno : EIO));
    rc = EXIT_RUNTIME;
  }
  if (rank == 0 && rc == EXIT_OK) {
    for (long i = 0; i < res.npoints; i++) free(res.rows[i]), res.rows[i] = NULL;
    res.done = 0;
    read_logs(out, &res, fields, -1, NULL);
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
        if (!quiet && rc == EXIT_OK)
          fprintf(stderr, "sweep: %s/sweep.csv: %ld points, %ld failed (their status is in the file)\n",
                  out, res.npoints, nfail);
        if (rc == EXIT_OK && figures) figures_for(out, 0, quiet);
      }
    } else {
      fprintf(stderr,
              "squama sweep: %s: %ld of %ld points done; run the same command again to finish\n",
              interrupted ? "interrupted" : "incomplete", res.done, res.npoints);
      rc = EXIT_RUNTIME;
    }
  }
#ifdef SQUAMA_HAVE_MPI
  if (mpi) MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  if (lock >= 0) close(lock);
  for (long i = 0; i < res.npoints; i++) free(res.rows[i]);
  free(res.rows);
  free(todo);
  sq_sweep_free(sw);
  sq_run_free(base);
  SQ_FINISH(rc);
}
