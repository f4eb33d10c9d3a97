/* out.c: output files that are never left half-written, and provenance. */
#include "cli.h"

#include <errno.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int out_errno; /* why the last out_mkdir_p failed */

const char *out_reason(void) { return strerror(out_errno); }

int out_mkdir_p(const char *dir) {
  char buf[4096];
  size_t n = strlen(dir);
  out_errno = ENAMETOOLONG;
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, dir, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        out_errno = errno;
        return -1;
      }
      struct stat sb;
      if (stat(buf, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        out_errno = ENOTDIR;
        return -1;
      }
      buf[i] = c;
    }
  }
  return 0;
}

int out_refuse_file(const char *dir, const char *cmd) {
  struct stat sb;
  if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
    fprintf(stderr, "squama %s: --out %s is a file, not a folder\n", cmd, dir);
    return 1;
  }
  return 0;
}

int out_exists(const char *dir, const char *name) {
  char p[8400];
  struct stat sb;
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

int out_open(OutFile *o, const char *dir, const char *name) {
  memset(o, 0, sizeof *o);
  if (snprintf(o->path, sizeof o->path, "%s/%s", dir, name) >= (int)sizeof o->path) return -1;
  if (snprintf(o->tmp, sizeof o->tmp, "%s/.%s.tmp.%ld", dir, name, (long)getpid()) >=
      (int)sizeof o->tmp)
    return -1;
  o->f = fopen(o->tmp, "w");
  if (!o->f) {
    fprintf(stderr, "squama: cannot write %s: %s\n", o->tmp, strerror(errno));
    return -1;
  }
  return 0;
}

int out_commit(OutFile *o) {
  int bad = ferror(o->f);
  if (fclose(o->f) != 0) bad = 1;
  o->f = NULL;
  if (bad || rename(o->tmp, o->path) != 0) {
    fprintf(stderr, "squama: cannot write %s: %s\n", o->path, strerror(errno));
    remove(o->tmp);
    return -1;
  }
  return 0;
}

void out_abort(OutFile *o) {
  if (o->f) fclose(o->f);
  o->f = NULL;
  remove(o->tmp);
}

void csv_num(FILE *f, double v) {
  if (isnan(v)) return;
  fprintf(f, "%.10g", v);
}

void csv_value(FILE *f, const sqValue *v) {
  if (!v) return;
  switch (v->kind) {
  case SQ_VALUE_BOOL: fputs(v->number != 0.0 ? "true" : "false", f); break;
  case SQ_VALUE_COUNT: fprintf(f, "%llu", (unsigned long long)v->number); break;
  case SQ_VALUE_TEXT: fputs(v->text, f); break;
  default: csv_num(f, v->number);
  }
}

void out_provenance(FILE *f, int argc, char **argv) {
  fprintf(f, "[provenance]\nsquama_version = %s\ngit_revision = %s\ncommand =", sq_version(),
          sq_git_revision());
  for (int i = 0; i < argc; i++) fprintf(f, " %s", argv[i]);
  fprintf(f, "\n");
}

volatile int cli_interrupted = 0;
static struct sigaction old_int, old_term;

static void on_signal(int sig) {
  (void)sig;
  cli_interrupted = 1;
}

/* Nested catches (reproduce around its runs) install and restore once. */
static int catch_depth;

void cli_signals_catch(void) {
  if (catch_depth++ > 0) return;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

void cli_signals_release(void) {
  if (catch_depth == 0 || --catch_depth > 0) return;
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
}
