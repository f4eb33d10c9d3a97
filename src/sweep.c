/*
 * sweep.c: parameter grids over run keys (Fig. 7), their points and the
 * rows of sweep.csv.  Running the points (threads, processes, resume)
 * belongs to the caller: every point is independent, and its row depends
 * on its inputs only, so any schedule gives the same file.
 */
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  sqSweepDef *sw;
  int have_param[SQ_SWEEP_MAX_DIMS], have_from[SQ_SWEEP_MAX_DIMS], have_to[SQ_SWEEP_MAX_DIMS],
      have_count[SQ_SWEEP_MAX_DIMS], have_values[SQ_SWEEP_MAX_DIMS];
  double from[SQ_SWEEP_MAX_DIMS], to[SQ_SWEEP_MAX_DIMS];
} SweepCtx;

static int parse_num(const char *v, double *out) {
  char *e;
  while (isspace((unsigned char)*v)) v++;
  errno = 0;
  double x = strtod(v, &e);
  while (isspace((unsigned char)*e)) e++;
  if (e == v || *e || errno == ERANGE || !isfinite(x)) return 0;
  *out = x;
  return 1;
}

static sqStatus sweep_key(void *user, const char *key, const char *value, char *err, size_t err_sz) {
  SweepCtx *c = user;
  sqSweepDef *sw = c->sw;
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
  case 0: {
    sqRunDef probe = sq_default_run_def(SQ_RUN_ENGAGEMENT);
    if (strlen(value) >= sizeof sw->param[d] || sq_run_get(&probe, value, &x) != SQ_OK) {
      char hint[256] = "";
      sq_run_set(&probe, value, "0", hint, sizeof hint);
      sq__err(err, err_sz, "'%s' is not a numeric run key (%s)", value,
              hint[0] ? hint : "see squama run --keys");
      return SQ_ERR_INPUT;
    }
    snprintf(sw->param[d], sizeof sw->param[d], "%s", value);
    return SQ_OK;
  }
  case 1:
  case 2:
    if (!parse_num(value, &x)) {
      sq__err(err, err_sz, "'%s' is not a finite number", value);
      return SQ_ERR_INPUT;
    }
    (which == 1 ? c->from : c->to)[d] = x;
    return SQ_OK;
  case 3:
    if (!parse_num(value, &x) || x != floor(x) || x < 1 || x > SQ_SWEEP_MAX_VALUES) {
      sq__err(err, err_sz, "'%s' must be a whole number from 1 to %d", value, SQ_SWEEP_MAX_VALUES);
      return SQ_ERR_INPUT;
    }
    sw->count[d] = (int)x;
    return SQ_OK;
  default: {
    int n = 0;
    const char *p = value;
    char buf[64];
    while (*p) {
      const char *q = strchr(p, ',');
      size_t l = q ? (size_t)(q - p) : strlen(p);
      if (l >= sizeof buf || n >= SQ_SWEEP_MAX_VALUES) {
        sq__err(err, err_sz, "too many or too long values (at most %d)", SQ_SWEEP_MAX_VALUES);
        return SQ_ERR_INPUT;
      }
      memcpy(buf, p, l);
      buf[l] = '\0';
      char *b = sq__trim(buf);
      if (!parse_num(b, &sw->values[d][n])) {
        sq__err(err, err_sz, "value %d, '%s', is not a finite number", n + 1, b);
        return SQ_ERR_INPUT;
      }
      n++;
      if (!q) break;
      p = q + 1;
    }
    if (n == 0) {
      sq__err(err, err_sz, "no values");
      return SQ_ERR_INPUT;
    }
    sw->count[d] = n;
    return SQ_OK;
  }
  }
}

sqStatus sq_sweep_load(const char *path, sqRunDef *base, sqSweepDef *sw, char *err, size_t err_sz) {
  memset(sw, 0, sizeof *sw);
  SweepCtx c;
  memset(&c, 0, sizeof c);
  c.sw = sw;
  sqStatus st = sq_run_load_with(path, base, "sweep", sweep_key, &c, err, err_sz);
  if (st != SQ_OK) return st;
  for (int d = 0; d < SQ_SWEEP_MAX_DIMS; d++) {
    int any = c.have_param[d] | c.have_from[d] | c.have_to[d] | c.have_count[d] | c.have_values[d];
    if (!any) break;
    if (!c.have_param[d]) {
      sq__err(err, err_sz, "%s: sweep.param%d: missing", path, d + 1);
      return SQ_ERR_INPUT;
    }
    if (c.have_values[d] == (c.have_from[d] || c.have_to[d] || c.have_count[d]) ||
        (!c.have_values[d] && !(c.have_from[d] && c.have_to[d] && c.have_count[d]))) {
      sq__err(err, err_sz, "%s: sweep: give either from%d, to%d and count%d, or values%d", path,
              d + 1, d + 1, d + 1, d + 1);
      return SQ_ERR_INPUT;
    }
    if (!c.have_values[d]) {
      int n = sw->count[d];
      for (int i = 0; i < n; i++)
        sw->values[d][i] = n == 1 ? c.from[d] : c.from[d] + (c.to[d] - c.from[d]) * i / (n - 1);
      if (n > 1) sw->values[d][n - 1] = c.to[d]; /* exactly the end */
    }
    sw->dims = d + 1;
  }
  if (sw->dims == 0) {
    sq__err(err, err_sz, "%s: [sweep]: no param1: a sweep needs at least one parameter", path);
    return SQ_ERR_INPUT;
  }
  for (int a = 0; a < sw->dims; a++)
    for (int b = 0; b < a; b++)
      if (!strcmp(sw->param[a], sw->param[b])) {
        sq__err(err, err_sz, "%s: sweep: %s is swept twice", path, sw->param[a]);
        return SQ_ERR_INPUT;
      }
  if (sq_sweep_points(sw) > 10000000L) {
    sq__err(err, err_sz, "%s: sweep: %ld points is more than 10 million", path, sq_sweep_points(sw));
    return SQ_ERR_INPUT;
  }
  /* every value must be a valid setting of its key */
  for (int d = 0; d < sw->dims; d++)
    for (int i = 0; i < sw->count[d]; i++) {
      sqRunDef probe = *base;
      char v[40], msg[512];
      snprintf(v, sizeof v, "%.17g", sw->values[d][i]);
      if (sq_run_set(&probe, sw->param[d], v, msg, sizeof msg) != SQ_OK) {
        sq__err(err, err_sz, "%s: sweep value %d of param%d: %s", path, i + 1, d + 1, msg);
        return SQ_ERR_INPUT;
      }
    }
  return SQ_OK;
}

long sq_sweep_points(const sqSweepDef *sw) {
  long n = 1;
  for (int d = 0; d < sw->dims; d++) n *= sw->count[d];
  return n;
}

static void point_values(const sqSweepDef *sw, long index, double *v) {
  for (int d = sw->dims - 1; d >= 0; d--) {
    v[d] = sw->values[d][index % sw->count[d]];
    index /= sw->count[d];
  }
}

sqStatus sq_sweep_point_def(const sqSweepDef *sw, const sqRunDef *base, long index, sqRunDef *out,
                            char *err, size_t err_sz) {
  if (index < 0 || index >= sq_sweep_points(sw)) return SQ_ERR_INPUT;
  double v[SQ_SWEEP_MAX_DIMS];
  point_values(sw, index, v);
  *out = *base;
  for (int d = 0; d < sw->dims; d++) {
    char s[40];
    snprintf(s, sizeof s, "%.17g", v[d]);
    sqStatus st = sq_run_set(out, sw->param[d], s, err, err_sz);
    if (st != SQ_OK) return st;
  }
  return sq_run_validate(out, err, err_sz);
}

static const char *const metrics =
    "engaged,max_horizontal_disp_mm,peak_F_N,min_contact_s_mm,first_contact_t_s,lost_contact_t_s,"
    "final_opening_deg,final_F_N,end_reason,steps";

void sq_sweep_header(const sqSweepDef *sw, char *buf, size_t n) {
  size_t k = (size_t)snprintf(buf, n, "index");
  for (int d = 0; d < sw->dims && k < n; d++) k += (size_t)snprintf(buf + k, n - k, ",%s", sw->param[d]);
  if (k < n) snprintf(buf + k, n - k, ",status,%s", metrics);
}

static size_t num(char *buf, size_t n, double v) {
  return isfinite(v) ? (size_t)snprintf(buf, n, ",%.10g", v) : (size_t)snprintf(buf, n, ",");
}

void sq_sweep_row(const sqSweepDef *sw, long index, sqStatus st, const sqRunSummary *s, char *buf,
                  size_t n) {
  double v[SQ_SWEEP_MAX_DIMS];
  point_values(sw, index, v);
  size_t k = (size_t)snprintf(buf, n, "%ld", index);
  for (int d = 0; d < sw->dims && k < n; d++) k += num(buf + k, n - k, v[d]);
  if (k < n) k += (size_t)snprintf(buf + k, n - k, ",%s", st == SQ_OK ? "ok" : sq_status_name(st));
  if (k >= n) return;
  if (st == SQ_ERR_INPUT) { /* nothing was simulated */
    snprintf(buf + k, n - k, ",,,,,,,,,,\n");
    return;
  }
  k += (size_t)snprintf(buf + k, n - k, ",%s", s->engaged ? "true" : "false");
  double m[] = {s->max_horizontal_disp_mm, s->peak_F_N, s->min_contact_s_mm, s->first_contact_t_s,
                s->lost_contact_t_s, s->final_opening_deg, s->final_F_N};
  for (size_t i = 0; i < sizeof m / sizeof m[0] && k < n; i++) k += num(buf + k, n - k, m[i]);
  if (k < n) snprintf(buf + k, n - k, ",%s,%llu\n", s->end_reason, (unsigned long long)s->steps);
}

void sq_sweep_write_ini(const sqSweepDef *sw, void *file) {
  FILE *f = file;
  fprintf(f, "\n[sweep]\n");
  for (int d = 0; d < sw->dims; d++) {
    fprintf(f, "param%d = %s\nvalues%d = ", d + 1, sw->param[d], d + 1);
    for (int i = 0; i < sw->count[d]; i++) fprintf(f, "%s%.17g", i ? ", " : "", sw->values[d][i]);
    fprintf(f, "\n");
  }
}
