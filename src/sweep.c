#define _POSIX_C_SOURCE 200809L /* open_memstream */
/*
 * sweep.c: parameter grids over the keys of any run (Fig. 7), their points
 * and the rows of sweep.csv.  Running the points (threads, processes,
 * resume) belongs to the caller: every point is independent, and its row
 * depends on its inputs only, so any schedule gives the same file.
 */
#include "runcfg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sqSweep {
  int dims;
  char param[SQ_SWEEP_MAX_DIMS][96];
  int count[SQ_SWEEP_MAX_DIMS];
  double *values[SQ_SWEEP_MAX_DIMS];
};

typedef struct {
  sqSweep *sw;
  int have_param[SQ_SWEEP_MAX_DIMS], have_from[SQ_SWEEP_MAX_DIMS], have_to[SQ_SWEEP_MAX_DIMS],
      have_count[SQ_SWEEP_MAX_DIMS], have_values[SQ_SWEEP_MAX_DIMS];
  double from[SQ_SWEEP_MAX_DIMS], to[SQ_SWEEP_MAX_DIMS];
  char *values_text[SQ_SWEEP_MAX_DIMS];
} SweepCtx;

static sqStatus sweep_key(void *user, const sqRun *run, const char *key, const char *value,
                          char *err, size_t err_sz) {
  SweepCtx *c = user;
  sqSweep *sw = c->sw;
  static const char *const names[] = {"param", "from", "to", "count", "values"};
  int which = -1;
  size_t len = 0;
  for (int i = 0; i < 5; i++) {
    len = strlen(names[i]);
    if (strncmp(key, names[i], len) == 0 && key[len] >= '1' && key[len] <= '3' && !key[len + 1]) {
      which = i;
      break;
    }
  }
  if (which < 0) {
    sq__err(err, err_sz,
            "unknown key; the [sweep] keys are paramD, fromD, toD, countD and valuesD for D = 1, 2, 3");
    return SQ_ERR_INPUT;
  }
  int d = key[len] - '1';
  int *seen[5] = {c->have_param, c->have_from, c->have_to, c->have_count, c->have_values};
  if (seen[which][d]) {
    sq__err(err, err_sz, "given twice");
    return SQ_ERR_INPUT;
  }
  seen[which][d] = 1;
  double x;
  switch (which) {
  case 0:
    if (strlen(value) >= sizeof sw->param[d] || sq_run_get(run, value, &x) != SQ_OK) {
      char hint[300] = "";
      sq__run_key_hint(run, value, hint, sizeof hint);
      sq__err(err, err_sz, "'%.96s' is not a numeric run key of kind %s (%s)", value,
              sq_run_kind(run), hint[0] ? hint : "see squama run --keys");
      return SQ_ERR_INPUT;
    }
    snprintf(sw->param[d], sizeof sw->param[d], "%s", value);
    return SQ_OK;
  case 1:
  case 2:
    if (!sq_parse_number(value, &x)) {
      sq__err(err, err_sz, "'%s' is not a finite number", value);
      return SQ_ERR_INPUT;
    }
    (which == 1 ? c->from : c->to)[d] = x;
    return SQ_OK;
  case 3:
    if (!sq_parse_number(value, &x) || x != floor(x) || x < 1 || x > SQ_SWEEP_MAX_VALUES) {
      sq__err(err, err_sz, "'%s' must be a whole number from 1 to %d", value, SQ_SWEEP_MAX_VALUES);
      return SQ_ERR_INPUT;
    }
    sw->count[d] = (int)x;
    return SQ_OK;
  default: {
    size_t n = strlen(value);
    char *buf = malloc(n + 1), *items[SQ_SWEEP_MAX_VALUES];
    if (!buf) return SQ_ERR_NOMEM;
    memcpy(buf, value, n + 1);
    int k = sq__split_list(buf, items, SQ_SWEEP_MAX_VALUES);
    if (k < 0) {
      free(buf);
      sq__err(err, err_sz, "too many values (at most %d)", SQ_SWEEP_MAX_VALUES);
      return SQ_ERR_INPUT;
    }
    sw->values[d] = malloc(sizeof(double) * (size_t)k);
    if (!sw->values[d]) {
      free(buf);
      return SQ_ERR_NOMEM;
    }
    for (int i = 0; i < k; i++)
      if (!sq_parse_number(items[i], &sw->values[d][i])) {
        sq__err(err, err_sz, "value %d, '%.40s', is not a finite number", i + 1, items[i]);
        free(buf);
        return SQ_ERR_INPUT;
      }
    free(buf);
    sw->count[d] = k;
    return SQ_OK;
  }
  }
}

void sq_sweep_free(sqSweep *sw) {
  if (!sw) return;
  for (int d = 0; d < SQ_SWEEP_MAX_DIMS; d++) free(sw->values[d]);
  free(sw);
}

static void point_values(const sqSweep *sw, long index, double *v) {
  for (int d = sw->dims - 1; d >= 0; d--) {
    v[d] = sw->values[d][index % sw->count[d]];
    index /= sw->count[d];
  }
}

/* base with the values v of the sweep's parameters set into *out. */
static sqStatus apply(const sqSweep *sw, const sqRun *base, const double *v, int only_dim,
                      sqRun **out, char *err, size_t err_sz) {
  sqRun *r = sq_run_copy(base);
  if (!r) return SQ_ERR_NOMEM;
  sqStatus st = SQ_OK;
  for (int d = 0; d < sw->dims && st == SQ_OK; d++) {
    if (only_dim >= 0 && d != only_dim) continue;
    char s[40];
    snprintf(s, sizeof s, "%.17g", v[d]);
    st = sq_run_set(r, sw->param[d], s, err, err_sz);
  }
  if (st == SQ_OK) st = sq_run_validate(r, err, err_sz);
  if (st != SQ_OK) {
    sq_run_free(r);
    return st;
  }
  *out = r;
  return SQ_OK;
}

/* Every value of every dimension must be a valid setting of its key with
 * the rest of the run; and, for grids small enough to check quickly, every
 * point too (keys that only fail together). */
static sqStatus check_values(const sqSweep *sw, const sqRun *base, const char *path, char *err,
                             size_t err_sz) {
  char msg[512];
  double v[SQ_SWEEP_MAX_DIMS];
  for (int d = 0; d < sw->dims; d++)
    for (int i = 0; i < sw->count[d]; i++) {
      sqRun *r;
      v[d] = sw->values[d][i];
      if (apply(sw, base, v, d, &r, msg, sizeof msg) != SQ_OK) {
        sq__err(err, err_sz, "%s: sweep value %d of param%d: %s", path, i + 1, d + 1, msg);
        return SQ_ERR_INPUT;
      }
      sq_run_free(r);
    }
  long n = sq_sweep_points(sw);
  if (n > 100000L) return SQ_OK;
  for (long i = 0; i < n; i++) {
    sqRun *r;
    if (sq_sweep_point(sw, base, i, &r, msg, sizeof msg) != SQ_OK) {
      sq__err(err, err_sz, "%s: sweep point %ld: %s", path, i, msg);
      return SQ_ERR_INPUT;
    }
    sq_run_free(r);
  }
  return SQ_OK;
}

sqStatus sq_sweep_load(const char *path, sqRun **base, sqSweep **out, char *err, size_t err_sz) {
  *out = NULL;
  *base = NULL;
  sqSweep *sw = calloc(1, sizeof *sw);
  if (!sw) return SQ_ERR_NOMEM;
  SweepCtx c;
  memset(&c, 0, sizeof c);
  c.sw = sw;
  sqRun *run = NULL;
  sqStatus st = sq_run_load_with(path, &run, "sweep", sweep_key, &c, err, err_sz);
  if (st != SQ_OK) goto fail;
  st = SQ_ERR_INPUT;
  for (int d = 0; d < SQ_SWEEP_MAX_DIMS; d++) {
    int any = c.have_param[d] | c.have_from[d] | c.have_to[d] | c.have_count[d] | c.have_values[d];
    if (!any) break;
    if (!c.have_param[d]) {
      sq__err(err, err_sz, "%s: sweep.param%d: missing", path, d + 1);
      goto fail;
    }
    if (c.have_values[d] == (c.have_from[d] || c.have_to[d] || c.have_count[d]) ||
        (!c.have_values[d] && !(c.have_from[d] && c.have_to[d] && c.have_count[d]))) {
      sq__err(err, err_sz, "%s: sweep: give either from%d, to%d and count%d, or values%d", path,
              d + 1, d + 1, d + 1, d + 1);
      goto fail;
    }
    if (!c.have_values[d]) {
      int n = sw->count[d];
      if (!(sw->values[d] = malloc(sizeof(double) * (size_t)n))) {
        st = SQ_ERR_NOMEM;
        goto fail;
      }
      for (int i = 0; i < n; i++)
        sw->values[d][i] = n == 1 ? c.from[d] : c.from[d] + (c.to[d] - c.from[d]) * i / (n - 1);
      if (n > 1) sw->values[d][n - 1] = c.to[d]; /* exactly the end */
    }
    sw->dims = d + 1;
  }
  if (sw->dims == 0) {
    sq__err(err, err_sz, "%s: [sweep]: no param1: a sweep needs at least one parameter", path);
    goto fail;
  }
  for (int a = 0; a < sw->dims; a++)
    for (int b = 0; b < a; b++)
      if (!strcmp(sw->param[a], sw->param[b])) {
        sq__err(err, err_sz, "%s: sweep: %s is swept twice", path, sw->param[a]);
        goto fail;
      }
  if (sq_sweep_points(sw) > 10000000L) {
    sq__err(err, err_sz, "%s: sweep: %ld points is more than 10 million", path, sq_sweep_points(sw));
    goto fail;
  }
  if ((st = check_values(sw, run, path, err, err_sz)) != SQ_OK) goto fail;
  *out = sw;
  *base = run;
  return SQ_OK;
fail:
  sq_sweep_free(sw);
  sq_run_free(run);
  return st;
}

sqStatus sq_sweep_check(const sqSweep *sw, const sqRun *base, const char *path, char *err,
                        size_t err_sz) {
  return check_values(sw, base, path, err, err_sz);
}

int sq_sweep_dims(const sqSweep *sw) { return sw->dims; }
const char *sq_sweep_param(const sqSweep *sw, int d) { return d >= 0 && d < sw->dims ? sw->param[d] : ""; }
int sq_sweep_count(const sqSweep *sw, int d) { return d >= 0 && d < sw->dims ? sw->count[d] : 0; }
double sq_sweep_value(const sqSweep *sw, int d, int i) {
  return d >= 0 && d < sw->dims && i >= 0 && i < sw->count[d] ? sw->values[d][i] : NAN;
}

long sq_sweep_points(const sqSweep *sw) {
  long n = 1;
  for (int d = 0; d < sw->dims; d++) n *= sw->count[d];
  return n;
}

sqStatus sq_sweep_point(const sqSweep *sw, const sqRun *base, long index, sqRun **out, char *err,
                        size_t err_sz) {
  *out = NULL;
  if (index < 0 || index >= sq_sweep_points(sw)) {
    sq__err(err, err_sz, "sweep point %ld: the grid has %ld points", index, sq_sweep_points(sw));
    return SQ_ERR_INPUT;
  }
  double v[SQ_SWEEP_MAX_DIMS];
  point_values(sw, index, v);
  return apply(sw, base, v, -1, out, err, err_sz);
}

void sq_sweep_header(const sqSweep *sw, const sqRun *base, char *buf, size_t n) {
  size_t k = (size_t)snprintf(buf, n, "index");
  for (int d = 0; d < sw->dims && k < n; d++) k += (size_t)snprintf(buf + k, n - k, ",%s", sw->param[d]);
  if (k < n) k += (size_t)snprintf(buf + k, n - k, ",status");
  const char *const *cols;
  int nc = sq_run_columns(base, SQ_SHOW_SWEEP, &cols);
  for (int i = 0; i < nc && k < n; i++) k += (size_t)snprintf(buf + k, n - k, ",%s", cols[i]);
}

/* One result value as CSV text (empty where it does not apply). */
static size_t cell(char *buf, size_t n, const sqValue *v) {
  if (!v) return (size_t)snprintf(buf, n, ",");
  switch (v->kind) {
  case SQ_VALUE_BOOL: return (size_t)snprintf(buf, n, ",%s", v->number != 0.0 ? "true" : "false");
  case SQ_VALUE_COUNT: return (size_t)snprintf(buf, n, ",%llu", (unsigned long long)v->number);
  case SQ_VALUE_TEXT: return (size_t)snprintf(buf, n, ",%s", v->text);
  default:
    return isfinite(v->number) ? (size_t)snprintf(buf, n, ",%.10g", v->number)
                               : (size_t)snprintf(buf, n, ",");
  }
}

void sq_sweep_row(const sqSweep *sw, const sqRun *base, long index, sqStatus st,
                  const sqRunResult *res, char *buf, size_t n) {
  double v[SQ_SWEEP_MAX_DIMS];
  point_values(sw, index, v);
  size_t k = (size_t)snprintf(buf, n, "%ld", index);
  for (int d = 0; d < sw->dims && k < n; d++)
    k += isfinite(v[d]) ? (size_t)snprintf(buf + k, n - k, ",%.10g", v[d])
                        : (size_t)snprintf(buf + k, n - k, ",");
  if (k < n) k += (size_t)snprintf(buf + k, n - k, ",%s", st == SQ_OK ? "ok" : sq_status_name(st));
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
  for (int d = 0; d < sw->dims; d++) {
    int col = fprintf(m, "param%d = %s\nvalues%d =", d + 1, sw->param[d], d + 1) -
              (int)strlen(sw->param[d]) - 10;
    for (int i = 0; i < sw->count[d]; i++) {
      char b[40];
      sq__format_exact(b, sizeof b, sw->values[d][i]);
      sq__ini_item(m, &col, i == 0, b);
    }
    fputc('\n', m);
  }
  if (fclose(m) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}
