#define _POSIX_C_SOURCE 200809L
/*
 * sweep.c: parameter grids over the keys of any run (Fig. 7) and their
 * points; grids that refine themselves where the result changes
 * (sweep_refine.c), and the crest of every row; the rows of sweep.csv are
 * written by sweep_rows.c.  Running the points (threads,
 * processes, resume) belongs to the caller: every point is independent,
 * and its row depends on its inputs only, so any schedule gives the same
 * file.
 *
 * Refinement (refine_levels = L).  Every point lies on a lattice: along a
 * refined parameter, 2^L steps between neighbouring grid values; along the
 * others, the grid values.  A cell of level l spans 2^(L-l) lattice steps
 * along each refined parameter (and one grid value along the others); its
 * corners are points.  After every point so far has its row, each cell of
 * the last level is split into 2^R halves (R refined parameters) when its
 * corners' results differ (another end_reason or status, or values of
 * max_horizontal_disp_mm more than refine_tol_mm apart), or when one of
 * its corners is the crest of its row (below).  The split adds the lattice
 * points of the halves' corners that are new, numbered after the points of
 * the levels before in lattice order (the last parameter fastest), so a
 * point's index and values depend only on the results before it.
 *
 * The crest of a row (every grid value of the other parameters): the point
 * along param1 with the largest max_horizontal_disp_mm among those that
 * ended normally (status ok, not anchored).  Splitting the cells at the
 * crest at every level puts its neighbours on the row at the finest step.
 */
#include "sweep_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


typedef struct {
  sqSweep *sw;
  int have_param[MAXD], have_from[MAXD], have_to[MAXD], have_count[MAXD], have_values[MAXD];
  int have_levels, have_tol, have_rparams;
  double from[MAXD], to[MAXD];
  char rparams[1024];
} SweepCtx;

static sqStatus refine_key(SweepCtx *c, const char *key, const char *value, char *err,
                           size_t err_sz) {
  sqSweep *sw = c->sw;
  double x;
  if (!strcmp(key, "refine_params")) {
    if (c->have_rparams++) goto twice;
    if (strlen(value) >= sizeof c->rparams) {
      sq__err(err, err_sz, "value is too long");
      return SQ_ERR_INPUT;
    }
    snprintf(c->rparams, sizeof c->rparams, "%s", value);
    return SQ_OK;
  }
  if (!strcmp(key, "refine_levels")) {
    if (c->have_levels++) goto twice;
    if (!sq_parse_number(value, &x) || x != floor(x) || x < 0 || x > MAX_LEVELS) {
      sq__err(err, err_sz, "'%s' must be a whole number from 0 to %d", value, MAX_LEVELS);
      return SQ_ERR_INPUT;
    }
    sw->levels = (int)x;
    return SQ_OK;
  }
  if (c->have_tol++) goto twice;
  if (!sq_parse_number(value, &x) || x < 0) {
    sq__err(err, err_sz, "'%s' must be a finite number >= 0 (mm)", value);
    return SQ_ERR_INPUT;
  }
  sw->tol_mm = x;
  return SQ_OK;
twice:
  sq__err(err, err_sz, "given twice");
  return SQ_ERR_INPUT;
}

static sqStatus sweep_key(void *user, const sqRun *run, const char *key, const char *value,
                          char *err, size_t err_sz) {
  SweepCtx *c = user;
  sqSweep *sw = c->sw;
  if (!strcmp(key, "refine_levels") || !strcmp(key, "refine_tol_mm") || !strcmp(key, "refine_params"))
    return refine_key(c, key, value, err, err_sz);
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
            "unknown key; the [sweep] keys are paramD, fromD, toD, countD and valuesD for D = 1, 2, "
            "3, and refine_levels, refine_tol_mm, refine_params");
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
    if (strlen(value) < sizeof sw->param[d] && sq_run_get(run, value, &x) == SQ_OK &&
        !sq__run_key_numeric(run, value)) {
      sq__err(err, err_sz,
              "%s is a switch or a choice, not a number: a sweep steps real or whole-numbered "
              "keys (sweep a choice by one run file per value)",
              value);
      return SQ_ERR_INPUT;
    }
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
  for (int d = 0; d < MAXD; d++) free(sw->values[d]);
  free(sw->list);
  free(sw->key);
  free(sw->lev);
  free(sw->skey);
  free(sw->sidx);
  free(sw->cells);
  free(sw);
}

/* --- the lattice of a refined sweep ---------------------------------- */

int sq__sweep_refined(const sqSweep *sw, int d) { return sw->levels > 0 && (sw->mask >> d & 1u); }

long long sq__sweep_key_of(const sqSweep *sw, const long long *c) {
  long long k = 0;
  for (int d = 0; d < sw->dims; d++) k = k * sw->size[d] + c[d];
  return k;
}

void sq__sweep_coords_of(const sqSweep *sw, long long key, long long *c) {
  for (int d = sw->dims - 1; d >= 0; d--) {
    c[d] = key % sw->size[d];
    key /= sw->size[d];
  }
}

/* The grid indexes of grid point `index` (the last parameter fastest). */
void sq__sweep_grid_indexes(const sqSweep *sw, long index, long long *b) {
  for (int d = sw->dims - 1; d >= 0; d--) {
    b[d] = index % sw->count[d];
    index /= sw->count[d];
  }
}

double sq__sweep_lattice_value(const sqSweep *sw, int d, long long c) {
  long long b = c / sw->mult[d], r = c % sw->mult[d];
  const double *v = sw->values[d];
  if (r == 0) return v[b];
  return v[b] + (v[b + 1] - v[b]) * ((double)r / (double)sw->mult[d]);
}

/* The index of the point at lattice key `key`, or -1. */
long sq__sweep_find_key(const sqSweep *sw, long long key) {
  long long c[MAXD];
  sq__sweep_coords_of(sw, key, c);
  int on_grid = 1;
  for (int d = 0; d < sw->dims; d++) on_grid &= c[d] % sw->mult[d] == 0;
  if (on_grid) {
    long i = 0;
    for (int d = 0; d < sw->dims; d++) i = i * sw->count[d] + (long)(c[d] / sw->mult[d]);
    return i;
  }
  long n = sw->npoints - sw->nbase, lo = 0, hi = n;
  while (lo < hi) {
    long m = lo + (hi - lo) / 2;
    if (sw->skey[m] < key) lo = m + 1;
    else hi = m;
  }
  return lo < n && sw->skey[lo] == key ? sw->sidx[lo] : -1;
}

void sq__sweep_point_values(const sqSweep *sw, long index, double *v) {
  if (sw->list) {
    memcpy(v, sw->list + index * sw->dims, sizeof(double) * (size_t)sw->dims);
    return;
  }
  if (sw->levels > 0) {
    long long c[MAXD];
    sq__sweep_coords_of(sw, sw->key[index], c);
    for (int d = 0; d < sw->dims; d++) v[d] = sq__sweep_lattice_value(sw, d, c[d]);
    return;
  }
  long long b[MAXD];
  sq__sweep_grid_indexes(sw, index, b);
  for (int d = 0; d < sw->dims; d++) v[d] = sw->values[d][b[d]];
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
  double v[MAXD];
  for (int d = 0; d < sw->dims && !sw->list; d++)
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

/* The refinement settings, once the parameters are known. */
static sqStatus setup_refinement(sqSweep *sw, SweepCtx *c, const sqRun *run, const char *path,
                                 char *err, size_t err_sz) {
  if ((c->have_tol || c->have_rparams) && !c->have_levels) {
    sq__err(err, err_sz, "%s: sweep: refine_tol_mm and refine_params need refine_levels", path);
    return SQ_ERR_INPUT;
  }
  for (int d = 0; d < sw->dims; d++) sw->mult[d] = 1, sw->size[d] = sw->count[d];
  if (sw->levels == 0) return SQ_OK;
  if (!c->have_tol) {
    sq__err(err, err_sz,
            "%s: sweep: refine_levels needs refine_tol_mm: cells whose corners' %s differ by more "
            "are split",
            path, METRIC);
    return SQ_ERR_INPUT;
  }
  const char *const *cols;
  int nc = sq_run_columns(run, SQ_SHOW_SWEEP, &cols), has = 0;
  for (int i = 0; i < nc; i++) has |= !strcmp(cols[i], METRIC);
  if (!has) {
    sq__err(err, err_sz, "%s: sweep: refine_levels: a run of kind %s has no %s to refine on", path,
            sq_run_kind(run), METRIC);
    return SQ_ERR_INPUT;
  }
  if (c->have_rparams) {
    char *items[MAXD];
    int n = sq__split_list(c->rparams, items, MAXD);
    for (int i = 0; i < n; i++) {
      int d = 0;
      while (d < sw->dims && strcmp(items[i], sw->param[d]) != 0) d++;
      if (d == sw->dims) {
        sq__err(err, err_sz, "%s: sweep: refine_params: '%.96s' is not one of the swept keys", path,
                items[i]);
        return SQ_ERR_INPUT;
      }
      if (sw->mask >> d & 1u) {
        sq__err(err, err_sz, "%s: sweep: refine_params: %s is given twice", path, items[i]);
        return SQ_ERR_INPUT;
      }
      sw->mask |= 1u << d;
    }
    if (n < 1 || sw->mask == 0) {
      sq__err(err, err_sz, "%s: sweep: refine_params: name at least one swept key", path);
      return SQ_ERR_INPUT;
    }
  } else {
    sw->mask = (1u << sw->dims) - 1u;
  }
  double room = 1;
  for (int d = 0; d < sw->dims; d++) {
    sw->mult[d] = sq__sweep_refined(sw, d) ? 1LL << sw->levels : 1;
    if (sq__sweep_refined(sw, d)) {
      if (!sq_run_key_is_real(run, sw->param[d])) {
        sq__err(err, err_sz, "%s: sweep: %s cannot be refined: only real-valued keys can", path,
                sw->param[d]);
        return SQ_ERR_INPUT;
      }
      if (sw->count[d] < 2) {
        sq__err(err, err_sz, "%s: sweep: %s has one value: a refined key needs two or more", path,
                sw->param[d]);
        return SQ_ERR_INPUT;
      }
      double s = sw->values[d][1] - sw->values[d][0];
      for (int i = 1; i < sw->count[d]; i++) {
        double t = sw->values[d][i] - sw->values[d][i - 1];
        if (!(t * s > 0)) {
          sq__err(err, err_sz,
                  "%s: sweep: the values of %s must rise or fall throughout to be refined (value "
                  "%d, %g, after %g)",
                  path, sw->param[d], i + 1, sw->values[d][i], sw->values[d][i - 1]);
          return SQ_ERR_INPUT;
        }
      }
    }
    sw->size[d] = (sw->count[d] - 1) * sw->mult[d] + 1;
    room *= (double)sw->size[d];
  }
  if (room > 4e18) {
    sq__err(err, err_sz, "%s: sweep: a grid this large cannot be refined %d levels", path,
            sw->levels);
    return SQ_ERR_INPUT;
  }
  sw->cap = sw->nbase > 1024 ? sw->nbase : 1024;
  sw->key = malloc(sizeof *sw->key * (size_t)sw->cap);
  sw->lev = calloc((size_t)sw->cap, 1);
  if (!sw->key || !sw->lev) return SQ_ERR_NOMEM;
  for (long i = 0; i < sw->nbase; i++) {
    long long b[MAXD];
    sq__sweep_grid_indexes(sw, i, b);
    for (int d = 0; d < sw->dims; d++) b[d] *= sw->mult[d];
    sw->key[i] = sq__sweep_key_of(sw, b);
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
  sw->nbase = 1;
  for (int d = 0; d < sw->dims; d++) sw->nbase *= sw->count[d];
  sw->npoints = sw->nbase;
  if (sw->nbase > MAX_POINTS) {
    sq__err(err, err_sz, "%s: sweep: %ld points is more than 10 million", path, sw->nbase);
    goto fail;
  }
  if ((st = setup_refinement(sw, &c, run, path, err, err_sz)) != SQ_OK) goto fail;
  if ((st = check_values(sw, run, path, err, err_sz)) != SQ_OK) goto fail;
  *out = sw;
  *base = run;
  return SQ_OK;
fail:
  sq_sweep_free(sw);
  sq_run_free(run);
  return st;
}

sqSweep *sq__sweep_list(int dims, const char (*names)[96], long n, const double *values) {
  if (dims < 1 || dims > MAXD || n < 1) return NULL;
  sqSweep *sw = calloc(1, sizeof *sw);
  if (!sw) return NULL;
  sw->list = malloc(sizeof(double) * (size_t)n * (size_t)dims);
  if (!sw->list) {
    free(sw);
    return NULL;
  }
  memcpy(sw->list, values, sizeof(double) * (size_t)n * (size_t)dims);
  sw->dims = dims;
  for (int d = 0; d < dims; d++) snprintf(sw->param[d], sizeof sw->param[d], "%s", names[d]);
  sw->nlist = sw->nbase = sw->npoints = n;
  return sw;
}

sqStatus sq_sweep_check(const sqSweep *sw, const sqRun *base, const char *path, char *err,
                        size_t err_sz) {
  return check_values(sw, base, path, err, err_sz);
}

int sq_sweep_dims(const sqSweep *sw) { return sw->dims; }
const char *sq_sweep_param(const sqSweep *sw, int d) { return d >= 0 && d < sw->dims ? sw->param[d] : ""; }
int sq_sweep_count(const sqSweep *sw, int d) {
  return d >= 0 && d < sw->dims && !sw->list ? sw->count[d] : 0;
}
double sq_sweep_value(const sqSweep *sw, int d, int i) {
  return d >= 0 && d < sw->dims && !sw->list && i >= 0 && i < sw->count[d] ? sw->values[d][i] : NAN;
}

long sq_sweep_points(const sqSweep *sw) { return sw->npoints; }
long sq_sweep_grid_points(const sqSweep *sw) { return sw->nbase; }
int sq_sweep_refine_levels(const sqSweep *sw) { return sw->levels; }
int sq_sweep_refined(const sqSweep *sw, int d) { return d >= 0 && d < sw->dims && sq__sweep_refined(sw, d); }
int sq_sweep_level(const sqSweep *sw, long index) {
  return sw->levels > 0 && index >= 0 && index < sw->npoints ? sw->lev[index] : 0;
}

sqStatus sq_sweep_point(const sqSweep *sw, const sqRun *base, long index, sqRun **out, char *err,
                        size_t err_sz) {
  *out = NULL;
  if (index < 0 || index >= sq_sweep_points(sw)) {
    sq__err(err, err_sz, "sweep point %ld: the sweep has %ld points", index, sq_sweep_points(sw));
    return SQ_ERR_INPUT;
  }
  double v[MAXD];
  sq__sweep_point_values(sw, index, v);
  return apply(sw, base, v, -1, out, err, err_sz);
}
