#define _POSIX_C_SOURCE 200809L /* open_memstream */
/*
 * sweep_rows.c: the text of a sweep: sweep.csv's header and rows (the
 * swept keys, the status, the level, the kind's values) and the [sweep]
 * section written back to the folder's sweep_spec.ini.
 */
#include "sweep_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sq_sweep_header(const sqSweep *sw, const sqRun *base, char *buf, size_t n) {
  size_t k = (size_t)snprintf(buf, n, "index");
  for (int d = 0; d < sw->dims && k < n; d++) k += (size_t)snprintf(buf + k, n - k, ",%s", sw->param[d]);
  if (k < n) k += (size_t)snprintf(buf + k, n - k, ",status,level");
  const char *const *cols;
  int nc = sq_run_columns(base, SQ_SHOW_SWEEP, &cols);
  for (int i = 0; i < nc && k < n; i++) k += (size_t)snprintf(buf + k, n - k, ",%s", cols[i]);
}

int sq__sweep_field(const sqSweep *sw, const sqRun *base, const char *name) {
  const char *const *cols;
  int nc = sq_run_columns(base, SQ_SHOW_SWEEP, &cols);
  for (int i = 0; i < nc; i++)
    if (!strcmp(cols[i], name)) return sw->dims + 3 + i; /* index, params, status, level */
  return -1;
}

const char *sq__row_field(const char *row, int k, char *buf, size_t n) {
  for (int i = 0; i < k; i++) {
    row = strchr(row, ',');
    if (!row) return NULL;
    row++;
  }
  size_t len = strcspn(row, ",\n");
  if (len >= n) len = n - 1;
  memcpy(buf, row, len);
  buf[len] = '\0';
  return buf;
}

/* One result value as CSV text (empty where it does not apply). */
static size_t cell(char *buf, size_t n, const sqValue *v) {
  if (!v) return (size_t)snprintf(buf, n, ",");
  switch (v->kind) {
  case SQ_VALUE_BOOL: return (size_t)snprintf(buf, n, ",%s", v->number != 0.0 ? "true" : "false");
  case SQ_VALUE_COUNT: return (size_t)snprintf(buf, n, ",%llu", (unsigned long long)v->number);
  case SQ_VALUE_TEXT: return (size_t)snprintf(buf, n, ",%s", v->text);
  default:
    return isfinite(v->number) ? (size_t)snprintf(buf, n, ",%.10g", v->number == 0.0 ? 0.0 : v->number)
                               : (size_t)snprintf(buf, n, ","); /* a negative zero is written 0 */
  }
}

void sq_sweep_row(const sqSweep *sw, const sqRun *base, long index, sqStatus st,
                  const sqRunResult *res, char *buf, size_t n) {
  double v[MAXD];
  if (index >= 0 && index < sw->npoints)
    sq__sweep_point_values(sw, index, v);
  else
    for (int d = 0; d < sw->dims; d++) v[d] = NAN;
  size_t k = (size_t)snprintf(buf, n, "%ld", index);
  for (int d = 0; d < sw->dims && k < n; d++)
    k += isfinite(v[d]) ? (size_t)snprintf(buf + k, n - k, ",%.10g", v[d])
                        : (size_t)snprintf(buf + k, n - k, ",");
  if (k < n)
    k += (size_t)snprintf(buf + k, n - k, ",%s,%d", st == SQ_OK ? "ok" : sq_status_name(st),
                          sq_sweep_level(sw, index));
  const char *const *cols;
  int nc = sq_run_columns(base, SQ_SHOW_SWEEP, &cols);
  for (int i = 0; i < nc && k < n; i++)
    k += cell(buf + k, n - k, st == SQ_ERR_INPUT || !res ? NULL : sq_result_find(res, cols[i]));
  if (k < n) snprintf(buf + k, n - k, "\n");
}

char *sq_sweep_to_ini(const sqSweep *sw) {
  char *buf = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&buf, &n);
  if (!m) return NULL;
  fprintf(m, "\n[sweep]\n");
  for (int d = 0; d < sw->dims && !sw->list; d++) {
    int col = fprintf(m, "param%d = %s\nvalues%d =", d + 1, sw->param[d], d + 1) -
              (int)strlen(sw->param[d]) - 10;
    for (int i = 0; i < sw->count[d]; i++) {
      char b[40];
      sq__format_exact(b, sizeof b, sw->values[d][i]);
      sq__ini_item(m, &col, i == 0, b);
    }
    fputc('\n', m);
  }
  if (sw->levels > 0) {
    char t[40];
    sq__format_exact(t, sizeof t, sw->tol_mm);
    int col = fprintf(m, "refine_levels = %d\nrefine_tol_mm = %s\nrefine_params =", sw->levels, t);
    col = (int)strlen("refine_params =");
    for (int d = 0, first = 1; d < sw->dims; d++)
      if (sq__sweep_refined(sw, d)) {
        sq__ini_item(m, &col, first, sw->param[d]);
        first = 0;
      }
    fputc('\n', m);
  }
  if (fclose(m) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}
