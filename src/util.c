/* util.c: small helpers shared by the library. */
#include "internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void sq__err(char *err, size_t err_sz, const char *fmt, ...) {
  if (!err || err_sz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, err_sz, fmt, ap);
  va_end(ap);
}

int sq__finite(double x) { return isfinite(x); }

char *sq__trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  return s;
}

long sq__read_line(FILE *f, char *buf, size_t cap) {
  size_t n = 0;
  int c, nul = 0;
  while ((c = fgetc(f)) != EOF) {
    if (c == 0) nul = 1;
    if (n + 1 >= cap) {
      /* too long: skip to the end of the line so the caller can report it */
      while (c != '\n' && c != EOF) c = fgetc(f);
      buf[0] = '\0';
      return -1;
    }
    buf[n++] = (char)c;
    if (c == '\n') break;
  }
  buf[n] = '\0';
  if (nul) return -2;
  return (long)n;
}
