/*
 * options.c: every command's options from one table (getopt_long), their
 * help text, strict number parsing, exit statuses, and the reader of
 * squama's own CSV files for the figures.
 */
#include "cli.h"

#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

int cli_exit_for(sqStatus st) {
  switch (st) {
  case SQ_OK: return EXIT_OK;
  case SQ_ERR_INPUT: return EXIT_INPUT;
  case SQ_ERR_IO:
  case SQ_ERR_NOMEM: return EXIT_RUNTIME;
  default: return EXIT_NUMERICAL;
  }
}

void cli_help(const CliCommand *c, FILE *f) {
  fprintf(f, "usage: squama %s %s\n", c->cmd, c->usage);
  if (c->about && *c->about) fprintf(f, "\n%s", c->about);
  fprintf(f, "\noptions:\n");
  for (int i = 0; i < c->nopts; i++) {
    char left[64];
    snprintf(left, sizeof left, "--%s%s%s", c->opts[i].name, c->opts[i].arg ? " " : "",
             c->opts[i].arg ? c->opts[i].arg : "");
    fprintf(f, "  %-26s %s%s\n", left, c->opts[i].help, c->opts[i].repeat ? " (repeatable)" : "");
  }
  fprintf(f, "  %-26s %s\n", "--help, -h", "this text");
  fprintf(f, "\nexit status: 0 success, 1 runtime (a file not written, the folder held by another\n"
             "sweep, interrupted), 2 bad input (nothing written), 3 numerical failure of a run\n");
}

static int find_opt(const CliCommand *c, const char *name) {
  for (int i = 0; i < c->nopts; i++)
    if (!strcmp(c->opts[i].name, name)) return i;
  return -1;
}

void cli_args_free(CliArgs *a) {
  if (a->list)
    for (int i = 0; i < 64; i++) free(a->list[i]);
  free(a->value);
  free(a->list);
  free(a->count);
  free(a->pos);
  memset(a, 0, sizeof *a);
}

/* Why getopt refused arg: a flag given a value (--quiet=1), a prefix of
 * several options (--m: --mass-kg, --mu-body), or no such option. */
static void unknown_option(const CliCommand *c, const char *arg, int short_opt) {
  if (short_opt) { /* one letter of a cluster (-qx): getopt gives the letter, not the word */
    cli_err("squama %s: unknown option '-%c' (squama %s --help lists them)\n", c->cmd, short_opt,
            c->cmd);
    return;
  }
  const char *name = arg[0] == '-' && arg[1] == '-' ? arg + 2 : NULL;
  size_t len = name ? strcspn(name, "=") : 0;
  int nmatch = 0, flag = -1, exact = 0;
  for (int i = 0; name && i < c->nopts; i++)
    if (len > 0 && !strncmp(c->opts[i].name, name, len)) {
      nmatch++;
      exact |= strlen(c->opts[i].name) == len;
      if (!c->opts[i].arg && (flag < 0 || strlen(c->opts[i].name) == len)) flag = i;
    }
  int help = len > 0 && !strncmp("help", name, len);
  if (name && name[len] == '=' && (help || (flag >= 0 && (nmatch == 1 || exact)))) {
    cli_err("squama %s: --%s takes no value ('%s')\n", c->cmd, help ? "help" : c->opts[flag].name,
            arg);
    return;
  }
  if (nmatch > 1) {
    cli_err("squama %s: '%s' is ambiguous: it could be", c->cmd, arg);
    for (int i = 0, k = 0; i < c->nopts; i++)
      if (!strncmp(c->opts[i].name, name, len)) {
        k++;
        cli_err("%s --%s", k == 1 ? "" : k == nmatch ? " or" : ",", c->opts[i].name);
      }
    cli_err("\n");
    return;
  }
  cli_err("squama %s: unknown option '%s' (squama %s --help lists them)\n", c->cmd, arg, c->cmd);
}

int cli_parse(const CliCommand *c, int argc, char **argv, CliArgs *a) {
  memset(a, 0, sizeof *a);
  int n = c->nopts;
  struct option *lo = calloc((size_t)n + 2, sizeof *lo);
  a->value = calloc((size_t)n + 1, sizeof *a->value);
  a->list = calloc(64, sizeof *a->list);
  a->count = calloc((size_t)n + 1, sizeof *a->count);
  a->pos = calloc((size_t)argc + 1, sizeof *a->pos);
  if (!lo || !a->value || !a->list || !a->count || !a->pos || n > 63) {
    free(lo);
    cli_args_free(a);
    cli_err("squama %s: out of memory\n", c->cmd);
    return EXIT_RUNTIME;
  }
  for (int i = 0; i < n; i++)
    lo[i] = (struct option){c->opts[i].name, c->opts[i].arg ? required_argument : no_argument, NULL,
                            256 + i};
  lo[n] = (struct option){"help", no_argument, NULL, 'h'};
  /* getopt_long over the command's own argv (argv[1] is the command) */
  int sub_argc = argc - 1;
  char **sub = argv + 1;
  optind = 0; /* a full reset: commands may parse more than once (reproduce) */
  opterr = 0;
  int rc = EXIT_OK, ch;
  while (rc == EXIT_OK && (ch = getopt_long(sub_argc, sub, "-:h", lo, NULL)) != -1) {
    if (ch == 'h') {
      a->help = 1;
    } else if (ch == 1) { /* a positional argument, in order */
      if (a->npos >= c->max_positional) {
        cli_err("squama %s: unexpected argument '%s'\n", c->cmd, optarg);
        rc = EXIT_INPUT;
      } else {
        a->pos[a->npos++] = optarg;
      }
    } else if (ch == ':') {
      cli_err("squama %s: %s needs a value\n", c->cmd, sub[optind - 1]);
      rc = EXIT_INPUT;
    } else if (ch == '?') {
      const char *w = sub[optind - 1];
      int longopt = w[0] == '-' && w[1] == '-'; /* (--help=1 sets optopt to 'h' too) */
      unknown_option(c, w, !longopt && optopt > 0 && optopt < 256 ? optopt : 0);
      rc = EXIT_INPUT;
    } else {
      int i = ch - 256;
      a->value[i] = optarg ? optarg : "";
      if (c->opts[i].repeat) {
        const char **l = realloc(a->list[i], sizeof *l * (size_t)(a->count[i] + 1));
        if (!l) {
          rc = EXIT_RUNTIME;
          break;
        }
        l[a->count[i]] = optarg;
        a->list[i] = l;
      } else if (a->count[i] > 0) {
        cli_err("squama %s: --%s given twice\n", c->cmd, c->opts[i].name);
        rc = EXIT_INPUT;
      }
      a->count[i]++;
    }
  }
  free(lo);
  for (; rc == EXIT_OK && optind < sub_argc; optind++) { /* after "--" */
    if (a->npos >= c->max_positional) {
      cli_err("squama %s: unexpected argument '%s'\n", c->cmd, sub[optind]);
      rc = EXIT_INPUT;
    } else {
      a->pos[a->npos++] = sub[optind];
    }
  }
  if (rc == EXIT_OK && a->help) cli_help(c, stdout);
  if (rc != EXIT_OK) cli_args_free(a);
  return rc;
}

const char *cli_opt(const CliCommand *c, const CliArgs *a, const char *name) {
  int i = find_opt(c, name);
  return i >= 0 ? a->value[i] : NULL;
}

const char **cli_opts(const CliCommand *c, const CliArgs *a, const char *name, int *n) {
  int i = find_opt(c, name);
  *n = i >= 0 ? a->count[i] : 0;
  return i >= 0 ? a->list[i] : NULL;
}

int cli_number(const CliCommand *c, const char *opt, const char *v, double *out) {
  if (sq_parse_number(v, out)) return 1;
  cli_err("squama %s: --%s: '%s' is not a number\n", c->cmd, opt, v);
  return 0;
}

int cli_int(const CliCommand *c, const char *opt, const char *v, int lo, int hi, int *out) {
  double x;
  if (sq_parse_number(v, &x) && x == floor(x) && x >= lo && x <= hi) {
    *out = (int)x;
    return 1;
  }
  cli_err("squama %s: --%s: '%s' must be a whole number from %d to %d\n", c->cmd, opt, v,
          lo, hi);
  return 0;
}

/* The bytes of p[i..] to write as \xNN (n of them), or 0 to copy *len
 * bytes: C0 controls but newline and tab, DEL, the C1 controls U+0080 to
 * U+009F (UTF-8 C2 80 to C2 9F: a terminal may take U+009B as CSI), and
 * any byte that is not part of valid UTF-8 (an 8-bit terminal may). */
static int escaped(const unsigned char *p, size_t *len) {
  unsigned char c = p[0];
  *len = 1;
  if (c < 0x80) return ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) ? 1 : 0;
  size_t n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
  for (size_t i = 1; i < n; i++)
    if ((p[i] & 0xc0) != 0x80) n = 0; /* a cut or broken sequence (p[i] may be the end) */
  if (n == 0) return 1;
  *len = n;
  return c == 0xc2 && p[1] < 0xa0 ? 2 : 0;
}

/* "squama CMD", the command being run, for messages of code that several
 * commands share (figures, output files): set once by main before the
 * command starts. */
static char prefix[64] = "squama";
void cli_set_command(const char *name) { snprintf(prefix, sizeof prefix, "squama %s", name); }
const char *cli_prefix(void) { return prefix; }

void cli_err(const char *fmt, ...) {
  char buf[2048], *p = buf;
  va_list ap, aq;
  va_start(ap, fmt);
  va_copy(aq, ap);
  int n = vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n >= (int)sizeof buf && (p = malloc((size_t)n + 1)) != NULL)
    vsnprintf(p, (size_t)n + 1, fmt, aq);
  else if (!p)
    p = buf; /* out of memory: the message cut short */
  va_end(aq);
  if (n < 0) return;
  const unsigned char *u = (const unsigned char *)p;
  size_t len = strlen(p), bad = 0, k;
  for (size_t i = 0; i < len; i += k) bad += (size_t)escaped(u + i, &k);
  char *q = bad ? malloc(len + 3 * bad + 1) : NULL;
  if (q) {
    char *o = q;
    for (size_t i = 0; i < len; i += k) {
      int e = escaped(u + i, &k);
      for (int j = 0; j < e; j++) o += sprintf(o, "\\x%02x", u[i + (size_t)j]);
      if (!e) memcpy(o, p + i, k), o += k;
      else k = (size_t)e;
    }
    *o = '\0';
  } else if (bad) {
    for (size_t i = 0; i < len; i += k) /* out of memory: a '?' for each */
      if (escaped(u + i, &k)) p[i] = '?', k = 1;
  }
  fputs(q ? q : p, stderr); /* one write, so that threads' messages never mix */
  free(q);
  if (p != buf) free(p);
}

static int progress_open; /* a progress line without its newline is on stderr */

void cli_progress_line(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputc('\r', stderr);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  progress_open = 1;
}

void cli_progress_open(int open) { progress_open = open; }

void cli_progress_done(void) {
  if (progress_open) fputc('\n', stderr);
  progress_open = 0;
}

int cli_table_read(const char *path, sqTable **t, char *err, size_t err_sz) {
  sqTableDef d = sq_default_table_def();
  d.delimiter = ',';
  d.max_line_bytes = 1 << 20;
  d.max_rows = 200000000L;
  d.max_bytes = 1LL << 36;
  return sq_table_read(path, &d, t, err, err_sz) == SQ_OK ? 0 : -1;
}

int cli_table_require(const sqTable *t, const char *const *names, int *cols, int n, char *err,
                      size_t err_sz) {
  return sq_table_require(t, names, cols, n, err, err_sz) == SQ_OK ? 0 : -1;
}

int cli_table_numbers(const sqTable *t, const int *cols, int n, char *err, size_t err_sz) {
  return sq_table_check_numbers(t, cols, n, err, err_sz) == SQ_OK ? 0 : -1;
}

int cli_frames_index(const sqTable *fr, int t_col, const char *path, double **times, int **start,
                     int *n, char *err, size_t err_sz) {
  *times = NULL, *start = NULL, *n = 0;
  int rows = sq_table_rows(fr);
  if (rows == 0) {
    snprintf(err, err_sz, "%s: no frames", path);
    return -1;
  }
  double *ft = malloc(sizeof(double) * (size_t)rows);
  int *fs = malloc(sizeof(int) * (size_t)(rows + 1)), nf = 0;
  if (!ft || !fs) {
    free(ft);
    free(fs);
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  for (int r = 0; r < rows; r++) {
    double t = sq_table_value(fr, r, t_col);
    if (!isfinite(t)) {
      snprintf(err, err_sz, "%s:%d: t_s is not a number", path, r + 2);
      free(ft);
      free(fs);
      return -1;
    }
    if (nf == 0 || t != ft[nf - 1]) {
      ft[nf] = t;
      fs[nf++] = r;
    }
  }
  fs[nf] = rows;
  *times = ft, *start = fs, *n = nf;
  return 0;
}

int cli_kind(const sqRun *r) {
  static const char *const k[4] = {"engagement", "glass_arm", "load_cell", "belly"};
  for (int i = 0; i < 4; i++)
    if (!strcmp(sq_run_kind(r), k[i])) return i;
  return CLI_KIND_OTHER;
}

int cli_dir_kind(const char *dir) {
  char path[4096], err[512];
  if (snprintf(path, sizeof path, "%s/run.ini", dir) >= (int)sizeof path) return -1;
  sqRun *r;
  if (sq_run_load(path, &r, err, sizeof err) != SQ_OK) return -1;
  int k = cli_kind(r);
  sq_run_free(r);
  return k;
}
