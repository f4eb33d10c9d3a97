/* util.c: small helpers shared by the library. */
#include "internal.h"

#include <math.h>
#include <stdio.h>

void sq__err(char *err, size_t err_sz, const char *fmt, ...) {
  if (!err || err_sz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, err_sz, fmt, ap);
  va_end(ap);
}

int sq__finite(double x) { return isfinite(x); }
