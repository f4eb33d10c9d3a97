/* args.c: strict option and number parsing for the CLI. */
#include "cli.h"

#include <errno.h>
#include <math.h>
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

int arg_take(Args *a, const char *name, const char **val, int *bad) {
  const char *arg = a->argv[a->i];
  size_t n = strlen(name);
  if (strncmp(arg, name, n) != 0) return 0;
  if (arg[n] == '=') {
    *val = arg + n + 1;
    a->i++;
    return 1;
  }
  if (arg[n] != '\0') return 0;
  if (a->i + 1 >= a->argc) {
    fprintf(stderr, "squama %s: %s needs a value\n", a->cmd, name);
    *bad = 1;
    a->i++;
    return 1;
  }
  *val = a->argv[a->i + 1];
  a->i += 2;
  return 1;
}

int arg_flag(Args *a, const char *name) {
  if (strcmp(a->argv[a->i], name) == 0) {
    a->i++;
    return 1;
  }
  return 0;
}

int parse_double(const char *s, double *out) {
  if (!s || !*s) return 0;
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (*end != '\0' || errno == ERANGE || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

int parse_int(const char *s, int *out) {
  if (!s || !*s) return 0;
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (*end != '\0' || errno == ERANGE || v < -1000000000L || v > 1000000000L) return 0;
  *out = (int)v;
  return 1;
}

int parse_double_list(const char *s, double *out, int max) {
  int n = 0;
  const char *p = s;
  char buf[128];
  while (*p) {
    const char *c = strchr(p, ',');
    size_t len = c ? (size_t)(c - p) : strlen(p);
    if (len == 0 || len >= sizeof buf || n >= max) return -1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    if (!parse_double(buf, &out[n++])) return -1;
    if (!c) break;
    p = c + 1;
    if (!*p) return -1;
  }
  return n;
}
