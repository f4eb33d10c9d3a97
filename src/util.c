/* util.c: the library's text toolkit: errors, trimming, numbers and lists. */
#include "core.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include <gsl/gsl_errno.h>

void sq__err(char *err, size_t err_sz, const char *fmt, ...) {
  if (!err || err_sz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, err_sz, fmt, ap);
  va_end(ap);
}

void sq_free(void *p) { free(p); }

long sq__control_char(const char *s, size_t n, int allow_newline) {
  for (size_t i = 0; i < n; i++) {
    unsigned char ch = (unsigned char)s[i];
    if (ch == '\t' || ch == '\r' || (ch == '\n' && allow_newline)) continue;
    if (ch < 32 || ch == 127) return (long)i;
  }
  return -1;
}

/* GSL's error handler is process-wide; every GSL status is checked in the
 * library, so it is switched off once, thread-safely (sweeps build models
 * on many threads at once), by every entry point that calls GSL first. */
static once_flag gsl_once = ONCE_FLAG_INIT;
static void gsl_off(void) { gsl_set_error_handler_off(); }
void sq__gsl_quiet(void) { call_once(&gsl_once, gsl_off); }

char *sq__trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  return s;
}

int sq__hex_number(const char *s) {
  while (isspace((unsigned char)*s)) s++;
  const char *d = s + (*s == '+' || *s == '-');
  return d[0] == '0' && (d[1] == 'x' || d[1] == 'X');
}

int sq_parse_number(const char *v, double *out) {
  if (!v) return 0;
  while (isspace((unsigned char)*v)) v++;
  /* decimal only: strtod also reads hexadecimal (0x10 is 16, 0x1p3 is 8) */
  if (!*v || sq__hex_number(v)) return 0;
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  while (isspace((unsigned char)*end)) end++;
  /* ERANGE: an overflow (infinite: refused) or an underflow, a finite value
   * below DBL_MIN that the caller's range judges (5e-324 s is a time, too
   * short) */
  if (end == v || *end || !isfinite(x)) return 0;
  *out = x;
  return 1;
}

int sq__split_list(char *s, char **items, int max) {
  int n = 0;
  char *p = s;
  for (;;) {
    if (n >= max) return -1;
    char *c = strchr(p, ',');
    if (c) *c = '\0';
    items[n++] = sq__trim(p);
    if (!c) return n;
    p = c + 1;
  }
}

int sq_parse_number_list(const char *text, double *out, int max) {
  if (!text || max < 1) return -1;
  size_t len = strlen(text);
  char *buf = malloc(len + 1);
  char **items = malloc(sizeof(char *) * (size_t)max);
  int n = -1;
  if (buf && items) {
    memcpy(buf, text, len + 1);
    n = sq__split_list(buf, items, max);
    for (int i = 0; i < n; i++)
      if (!sq_parse_number(items[i], &out[i])) {
        n = -1;
        break;
      }
  }
  free(buf);
  free(items);
  return n;
}

void sq__format_exact(char *buf, size_t n, double v) {
  for (int prec = 6; prec <= 17; prec++) {
    snprintf(buf, n, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) return;
  }
}

void sq__ini_item(FILE *f, int *col, int first, const char *item) {
  int n = (int)strlen(item);
  if (first) {
    fputc(' ', f);
    *col += 1;
  } else if (*col + 2 + n > SQ__INI_WIDTH) { /* an indented line goes on with the value */
    fputs(",\n  ", f);
    *col = 2;
  } else {
    fputs(", ", f);
    *col += 2;
  }
  fputs(item, f);
  *col += n;
}
