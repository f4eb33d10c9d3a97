/*
 * sweep_run.c: the runner of sweep points that `squama sweep` and
 * `squama sensitivity` share (sweep_run), on threads and under
 * `mpirun -n P` across processes and machines.
 *
 * How it works.  Point i belongs to rank i mod P; each rank runs its
 * points with OpenMP threads (dynamic schedule) and appends each finished
 * row, whole, with one write(2) to DIR/points.RANK.log, as a record that
 * checks itself: ROW, a tab, and 16 hex digits of ROW's SHA-256.  A row
 * depends only on its inputs, so the schedule never shows in the results.
 * - Levels: a refined sweep (refine_levels) runs its grid, then, once
 *   every rank has finished and every rank has read every log, the points
 *   that sq_sweep_refine adds from those rows, and so on; the points of a
 *   level and their indexes depend only on the rows before them, so they
 *   are the same at any thread or process count.
 * - Resume: at start every rank reads all DIR/points.*.log files through
 *   the table reader (bounded lines) and keeps the records up to the first
 *   that is not whole (cut without its newline by a full disk or a kill,
 *   or failing its checksum); each rank cuts its own log back to there
 *   before it appends, so a torn record is never joined to the next one.
 *   The points not kept are run again (levels already done are rebuilt
 *   from their rows without running anything), so a sweep killed at any
 *   moment and started again, with any number of processes or threads,
 *   gives the same sweep.csv.
 * - One sweep at a time: rank 0 holds a lock (flock) on DIR/sweep.lock
 *   while it runs; a second sweep into DIR fails at once.  The lock dies
 *   with the process: a killed sweep never leaves the folder locked.
 * - Same sweep only: DIR/sweep_spec.ini holds the squama version and
 *   revision, the resolved run and grid; a different sweep (or another
 *   squama) in the same DIR is refused.
 * - At the end rank 0 merges the logs into DIR/sweep.csv sorted by index
 *   (written to a temporary name and renamed), and the crests of its rows
 *   into DIR/crest.csv.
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

/* --- the logs ---------------------------------------------------------- */

typedef struct {
  long cap;    /* rows has room for this many points */
  char **rows; /* rows[i]: the finished row of point i (with its newline), or NULL */
} Results;

/* The most points a sweep has (sweep.c's limit), refined levels included. */
#define MAX_POINTS 10000000L

/* Room for point i; 0 or -1 (out of memory). */
static int results_room(Results *r, long i) {
  if (i < r->cap) return 0;
  long cap = r->cap ? r->cap : 1024;
  while (cap <= i) cap *= 2;
  char **p = realloc(r->rows, sizeof(char *) * (size_t)cap);
  if (!p) return -1;
  memset(p + r->cap, 0, sizeof(char *) * (size_t)(cap - r->cap));
  r->rows = p;
  r->cap = cap;
  return 0;
}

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

/* A record: ROW<TAB>CHECK, a newline after it, the checksum right, an
 * index below the sweep limit and the field count of the header (a point
 * of a level not yet reached waits in memory until its level comes).  The first record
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
  if (end == row || *end != ',' || errno || i < 0 || i >= MAX_POINTS ||
      field_count(row) != c->fields || results_room(c->r, i) != 0)
    return 1;
  c->good_end = L->offset + (long long)L->length + 1;
  if (c->r->rows[i]) return 0; /* the first of duplicates wins */
  size_t n = strlen(row);
  char *copy = malloc(n + 2);
  if (!copy) return 1;
  memcpy(copy, row, n);
  memcpy(copy + n, "\n", 2);
  c->r->rows[i] = copy;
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

char *sweep_spec_text(const sqRun *base, char *grid) {
  /* a path table by the folder's copy (prepare_folder makes it), with the
   * same bytes and so the same path.sha256: the spec reruns there alone */
  char file[4200], name[64], err[256];
  sqRun *rec = NULL;
  if (path_table_copy(base, file, sizeof file, name, sizeof name) &&
      (!(rec = sq_run_copy(base)) || sq_run_set(rec, "path.file", name, err, sizeof err) != SQ_OK)) {
    sq_run_free(rec);
    sq_free(grid);
    return NULL;
  }
  char *run = sq_run_to_ini(rec ? rec : base), *buf = NULL;
  sq_run_free(rec);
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
static int lock_folder(const char *dir, const char *cmd) {
  char path[4200];
  snprintf(path, sizeof path, "%s/sweep.lock", dir);
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    cli_err("squama %s: cannot write %s: %s\n", cmd, path, strerror(errno));
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = "";
    ssize_t n = read(fd, pid, sizeof pid - 1);
    pid[n > 0 ? n : 0] = '\0';
    pid[strcspn(pid, "\n")] = '\0';
    cli_err(
            "squama %s: %s is in use by another sweep%s%s%s; wait for it to end, or use "
            "another --out folder\n",
            cmd, dir, pid[0] ? " (process " : "", pid, pid[0] ? ")" : "");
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
    cli_err("  %ld/%ld points, %.2f points/s, %.0f s left\n", done, total, rate, left);
    *last = el;
  }
}

/* --- MPI --------------------------------------------------------------- */

int cli_mpi_begin(int *argc, char ***argv, int *rank, int *size) {
  *rank = 0;
  *size = 1;
#ifdef SQUAMA_HAVE_MPI
  /* MPI only under a launcher (mpirun, srun): its start-up costs half a
   * second, and a lone process is one rank anyway */
  int mpi = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMI_RANK") ||
            getenv("PMIX_RANK") || getenv("MPI_LOCALNRANKS");
  if (mpi) {
    MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
  }
  return mpi;
#else
  (void)argc;
  (void)argv;
  return 0;
#endif
}

void cli_mpi_end(int mpi) {
#ifdef SQUAMA_HAVE_MPI
  if (mpi) MPI_Finalize();
#else
  (void)mpi;
#endif
}

/* rank 0's exit status to every rank */
static int share_rc(const SweepJob *j, int rc) {
#ifdef SQUAMA_HAVE_MPI
  if (j->mpi) MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#else
  (void)j;
#endif
  return rc;
}

/* every rank's v combined: their largest, sum or smallest */
typedef enum { RANKS_MAX, RANKS_SUM, RANKS_MIN } RankOp;
static long ranks(const SweepJob *j, long v, RankOp op) {
#ifdef SQUAMA_HAVE_MPI
  long all = v;
  if (j->mpi)
    MPI_Allreduce(&v, &all, 1, MPI_LONG, op == RANKS_MAX ? MPI_MAX : op == RANKS_SUM ? MPI_SUM : MPI_MIN,
                  MPI_COMM_WORLD);
  return all;
#else
  (void)j;
  (void)op;
  return v;
#endif
}

/* The points of one kind (refused, failed) this rank ran: how many, and
 * why the lowest-indexed of them went so. */
typedef struct {
  long n, first;
  char why[1200];
} FirstOf;

static void first_of(FirstOf *f, long i, const char *why) { /* inside a critical section */
  if (f->n++ == 0 || i < f->first) {
    f->first = i;
    snprintf(f->why, sizeof f->why, "%s", why);
  }
}

/* Of the points this command ran (every rank's), how many were refused or
 * failed (`what`) and why the lowest-indexed did: said once, by the rank
 * that ran it.  `resumed`: points were done before, and are not counted. */
static void say_first(const SweepJob *j, const FirstOf *f, const char *what, int resumed) {
  long all = ranks(j, f->n, RANKS_SUM), lowest = ranks(j, f->n > 0 ? f->first : LONG_MAX, RANKS_MIN);
  if (all > 0 && f->n > 0 && f->first == lowest)
    cli_err("squama %s: %ld point%s %s%s (the status column has each); the first, point %ld: %s\n",
            j->cmd, all, all == 1 ? "" : "s", resumed ? "run now " : "", what, lowest, f->why);
}

static void barrier(const SweepJob *j) {
#ifdef SQUAMA_HAVE_MPI
  if (j->mpi) MPI_Barrier(MPI_COMM_WORLD);
#else
  (void)j;
#endif
}

/* --- the runner ---------------------------------------------------------- */

/* The first line where a and b differ, as "line N: 'A' against 'B'". */
static void first_difference(const char *a, const char *b, char *buf, size_t n) {
  int line = 1;
  const char *la = a, *lb = b;
  for (; *a && *a == *b; a++, b++)
    if (*a == '\n') line++, la = a + 1, lb = b + 1;
  int wa = (int)strcspn(la, "\n"), wb = (int)strcspn(lb, "\n");
  snprintf(buf, n, "line %d: '%.*s' against '%.*s'", line, wa < 120 ? wa : 120, la,
           wb < 120 ? wb : 120, lb);
}

/* A folder that holds another squama command's results and no spec of
 * ours (a run's folder, a fit's, a report, another kind of study): a
 * sweep does not write among them.  Other files (the sweep's own run
 * file, notes) are left alone.  Names the first such file into `one`. */
static int foreign_folder(const char *out, const char *spec_path, char *one, size_t n) {
  static const char *const others[] = {"summary.csv",       "timeseries.csv",  "frames.csv",
                                       "fit.ini",           "fit.csv",         "report.md",
                                       "cantilever_tip.csv", "k_estimates.csv", "scales_needed.csv",
                                       "sweep_spec.ini",    "sensitivity_spec.ini"};
  struct stat sb;
  if (stat(spec_path, &sb) == 0) return 0;
  for (size_t i = 0; i < sizeof others / sizeof others[0]; i++) {
    char p[4300];
    snprintf(p, sizeof p, "%s/%s", out, others[i]);
    if (stat(p, &sb) == 0) {
      snprintf(one, n, "%s", others[i]);
      return 1;
    }
  }
  return 0;
}

/* The folder's copy of the run's path table, which its spec reads
 * (sweep_spec_text): made unless it is there with the pinned bytes (a
 * resume, or a rerun of the folder's own spec into it); 0 or -1 after a
 * message. */
static int copy_table(const SweepJob *j) {
  char file[4200], name[64], dest[4400], sha[65], want[80] = "", err[1024];
  if (!path_table_copy(j->base, file, sizeof file, name, sizeof name)) return 0;
  snprintf(dest, sizeof dest, "%s/%s", j->out, name);
  if (sq_run_get_text(j->base, "path.sha256", want, sizeof want) == SQ_OK && want[0] &&
      sq_file_sha256(dest, sha, err, sizeof err) == SQ_OK && strcmp(sha, want) == 0)
    return 0;
  if (out_copy_into(file, j->out, j->out, name, err, sizeof err) != 0) {
    if (err[0]) cli_err("squama %s: path.file: %s\n", j->cmd, err); /* (a write failure was said) */
    return -1;
  }
  return 0;
}

/* Rank 0: the folder made, locked, its spec checked or written; an exit
 * status (and *lock). */
static int prepare_folder(const SweepJob *j, int *lock) {
  const char *out = j->out;
  char spec_path[4200], one[256];
  snprintf(spec_path, sizeof spec_path, "%s/%s", out, j->spec_name);
  if (out_refuse_file(out, j->cmd)) return EXIT_INPUT;
  for (int i = 0; j->writes && j->writes[i]; i++) { /* before anything is made or locked */
    char p[4300];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", out, j->writes[i]);
    if (lstat(p, &sb) == 0 && !S_ISREG(sb.st_mode)) {
      cli_err(
              "squama %s: %s is %s, where the %s writes its file of that name; move it, or use "
              "another --out folder\n",
              j->cmd, p, S_ISDIR(sb.st_mode) ? "a folder" : "not a regular file", j->what);
      return EXIT_INPUT;
    }
  }
  if (foreign_folder(out, spec_path, one, sizeof one)) {
    cli_err(
            "squama %s: --out %s holds %s, another squama command's result, and no %s; use a new "
            "or empty folder\n",
            j->cmd, out, one, j->spec_name);
    return EXIT_INPUT;
  }
  if (out_mkdir_p(out) != 0) {
    cli_err("squama %s: cannot create folder %s: %s\n", j->cmd, out, out_reason());
    return EXIT_RUNTIME;
  }
  if ((*lock = lock_folder(out, j->cmd)) < 0) return EXIT_RUNTIME;
  out_clean_stale(out); /* temporary files of killed sweeps */
  int rc = EXIT_OK;
  size_t n = strlen(j->spec);
  char *old = read_at_most(spec_path, n + 1);
  if (old && strcmp(old, j->spec) != 0) {
    if (strcmp(old + spec_body(old), j->spec + spec_body(j->spec)) == 0)
      cli_err(
              "squama %s: %s was started by another squama (its %s names the version and "
              "revision), and one folder holds the rows of one squama only; use another "
              "--out folder, or delete it to start over\n",
              j->cmd, out, spec_path);
    else {
      char diff[400];
      first_difference(old, j->spec, diff, sizeof diff);
      cli_err(
              "squama %s: %s holds a different %s (%s differs from %s, first at its %s); use "
              "another --out folder, or delete it to start over\n",
              j->cmd, out, j->what, spec_path, j->file, diff);
    }
    rc = EXIT_INPUT;
  } else if (rc == EXIT_OK && copy_table(j) != 0) {
    rc = EXIT_RUNTIME; /* before the spec: a folder with a spec has its table */
  } else if (!old) {
    OutFile o;
    if (out_open(&o, out, j->spec_name) != 0) {
      rc = EXIT_RUNTIME;
    } else {
      fputs(j->spec, o.f);
      if (out_commit(&o) != 0) rc = EXIT_RUNTIME;
    }
  }
  free(old);
  return rc;
}

int sweep_run(const SweepJob *j) {
  const char *out = j->out;
  sqSweep *sw = j->sw;
  int rank = j->rank, size = j->size, lock = -1;
  char header[4096];
  sq_sweep_header(sw, j->base, header, sizeof header);
  int fields = field_count(header);
  int rc = rank == 0 ? prepare_folder(j, &lock) : EXIT_OK;
  if ((rc = share_rc(j, rc)) != EXIT_OK) {
    if (lock >= 0) close(lock);
    return rc;
  }
  Results res = {0, NULL};
  long *todo = NULL;
  if (results_room(&res, sq_sweep_points(sw)) != 0) {
    cli_err("squama %s: out of memory for %ld points\n", j->cmd, sq_sweep_points(sw));
    if (lock >= 0) close(lock);
    return EXIT_RUNTIME;
  }
  long long log_size; /* this rank's log: cut back to its last whole record, then appended to */
  read_logs(out, &res, fields, rank, &log_size);
  char log_path[4200];
  snprintf(log_path, sizeof log_path, "%s/points.%d.log", out, rank);
  int fd = open(log_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0 || ftruncate(fd, (off_t)log_size) != 0) {
    cli_err("squama %s: cannot write %s: %s\n", j->cmd, log_path, strerror(errno));
    if (fd >= 0) close(fd);
    rc = EXIT_RUNTIME;
    goto done;
  }
  cli_signals_catch();
#ifdef _OPENMP
  if (j->threads > 0) omp_set_num_threads(j->threads);
#endif
  int tty = isatty(2) && !j->quiet, show = rank == 0 && !j->quiet, levels = sq_sweep_refine_levels(sw);
  int write_failed = 0, write_errno = 0, interrupted = 0, complete = 0;
  FirstOf refused = {0, -1, ""}; /* points whose run is bad input (grids past 100 000) */
  FirstOf failed = {0, -1, ""};  /* points whose run failed numerically */
  int resumed = 0;               /* points were done by an earlier command */
  for (int level = 0;; level++) {
    long npoints = sq_sweep_points(sw), ntodo = 0, before = 0;
    long *t = realloc(todo, sizeof(long) * (size_t)(npoints + 1));
    if (!t || results_room(&res, npoints) != 0) {
      cli_err("squama %s: out of memory for %ld points\n", j->cmd, npoints);
      rc = EXIT_RUNTIME;
      break;
    }
    todo = t;
    for (long i = 0; i < npoints; i++) before += res.rows[i] != NULL;
    if (level == 0) resumed = before > 0;
    for (long i = rank; i < npoints; i += size)
      if (!res.rows[i]) todo[ntodo++] = i;
    long mine_done = 0;
    double t0 = now_s(), last = 0;
    if (show && (level == 0 || before < npoints)) {
      if (levels > 0)
        cli_err("%s: level %d of %d: %ld points, %ld done before, %ld to run here (%d process%s)\n",
                j->cmd, level, levels, npoints, before, ntodo, size, size > 1 ? "es" : "");
      else
        cli_err("%s: %ld points, %ld done before, %ld to run here (%d process%s)\n", j->cmd,
                npoints, before, ntodo, size, size > 1 ? "es" : "");
    }
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < ntodo; k++) {
      int stop;
#pragma omp atomic read
      stop = write_failed;
      if (cli_interrupted || stop) continue;
      long i = todo[k];
      sqRun *def = NULL;
      char perr[1024] = "", row[8192], rec[8192 + CHECK_HEX + 2];
      sqRunResult sum;
      memset(&sum, 0, sizeof sum);
      sqStatus pst = sq_sweep_point(sw, j->base, i, &def, perr, sizeof perr);
      if (pst == SQ_OK) {
        sqRunCallbacks cb;
        memset(&cb, 0, sizeof cb);
        cb.interrupt = &cli_interrupted;
        pst = sq_run_execute(def, &cb, &sum, perr, sizeof perr);
      }
      sq_run_free(def);
      if (pst == SQ_ERR_INTERRUPTED) continue; /* not a result: run again on resume */
      if (pst != SQ_OK) { /* bad input says why in perr; a failed run in its message */
        char why[1200];
        if (pst == SQ_ERR_INPUT)
          snprintf(why, sizeof why, "%s", perr);
        else
          snprintf(why, sizeof why, "%s: %s", sq_status_name(pst), sum.message[0] ? sum.message : perr);
#pragma omp critical(sweep_refused)
        first_of(pst == SQ_ERR_INPUT ? &refused : &failed, i, why);
      }
      sq_sweep_row(sw, j->base, i, pst, &sum, row, sizeof row);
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
    cli_progress_done();
    interrupted = (int)ranks(j, cli_interrupted, RANKS_MAX);
    write_failed = (int)ranks(j, write_failed, RANKS_MAX);
    barrier(j);
    if (interrupted || write_failed) break;
    read_logs(out, &res, fields, -1, NULL); /* every rank's rows of this level */
    long have = 0;
    for (long i = 0; i < npoints; i++) have += res.rows[i] != NULL;
    if (have < npoints) break; /* incomplete: said below */
    if (level >= levels) {
      complete = 1;
      break;
    }
    long added = 0;
    char err[1024];
    if (sq_sweep_refine(sw, j->base, (const char *const *)res.rows, &added, err, sizeof err) != SQ_OK) {
      if (rank == 0) cli_err("squama %s: %s\n", j->cmd, err);
      rc = EXIT_RUNTIME;
      break;
    }
    if (added == 0) {
      complete = 1;
      break;
    }
  }
  close(fd);
  cli_signals_release();
  cli_progress_done();
  /* the status column has each; here is why for the first (after every rank's points) */
  say_first(j, &refused, "refused as bad input", resumed);
  say_first(j, &failed, "failed", resumed);
  if (write_failed) {
    if (rank == 0)
      cli_err(
              "squama %s: cannot write %s: %s; the points done are kept: run the same command "
              "again to finish\n",
              j->cmd, log_path, strerror(write_errno ? write_errno : EIO));
    rc = EXIT_RUNTIME;
  }
  if (rank == 0 && rc == EXIT_OK) {
    if (!complete) read_logs(out, &res, fields, -1, NULL); /* what every rank finished */
    long npoints = sq_sweep_points(sw), have = 0;
    for (long i = 0; i < npoints; i++) have += res.rows[i] != NULL;
    if (complete && have == npoints) {
      rc = j->finish(j->user, header, res.rows, npoints);
    } else {
      cli_err(
              "squama %s: %s: %ld of %ld points%s done; run the same command again to finish\n",
              j->cmd, interrupted ? "interrupted" : "incomplete", have, npoints,
              levels > 0 ? " (of the levels reached so far)" : "");
      rc = EXIT_RUNTIME;
    }
  }
done:
  rc = share_rc(j, rc);
  if (lock >= 0) close(lock);
  for (long i = 0; i < res.cap; i++) free(res.rows[i]);
  free(res.rows);
  free(todo);
  return rc;
}
