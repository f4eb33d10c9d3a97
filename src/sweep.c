#define _POSIX_C_SOURCE 200809L /* open_memstream */
/*
 * sweep.c: parameter grids over the keys of any run (Fig. 7), their points
 * and the rows of sweep.csv; grids that refine themselves where the result
 * changes, and the crest of every row.  Running the points (threads,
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
#include "studies.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXD SQ__LIST_MAX_DIMS
#define METRIC "max_horizontal_disp_mm"
#define MAX_LEVELS 12
#define MAX_POINTS 10000000L

struct sqSweep {
  int dims;
  char param[MAXD][96];
  int count[MAXD];
  double *values[MAXD];
  /* a list of points (a sensitivity design): nlist x dims values */
  double *list;
  long nlist;
  /* refinement */
  int levels;               /* refine_levels: 0 none */
  double tol_mm;            /* refine_tol_mm */
  unsigned mask;            /* bit d: param d+1 is refined */
  int level;                /* levels added so far */
  long long mult[MAXD];     /* lattice steps per grid step: 2^L refined, 1 otherwise */
  long long size[MAXD];     /* lattice points along each parameter */
  long nbase, npoints, cap;
  long long *key;           /* lattice key of every point (refined sweeps) */
  unsigned char *lev;       /* level of every point */
  long long *skey;          /* the points past the grid, sorted by key ... */
  long *sidx;               /* ... and their indexes */
  long long *cells;         /* lower-corner keys of the cells of the last level added */
  long ncells;
};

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

static int refined(const sqSweep *sw, int d) { return sw->levels > 0 && (sw->mask >> d & 1u); }

static long long key_of(const sqSweep *sw, const long long *c) {
  long long k = 0;
  for (int d = 0; d < sw->dims; d++) k = k * sw->size[d] + c[d];
  return k;
}

static void coords_of(const sqSweep *sw, long long key, long long *c) {
  for (int d = sw->dims - 1; d >= 0; d--) {
    c[d] = key % sw->size[d];
    key /= sw->size[d];
  }
}

/* The grid indexes of grid point `index` (the last parameter fastest). */
static void grid_indexes(const sqSweep *sw, long index, long long *b) {
  for (int d = sw->dims - 1; d >= 0; d--) {
    b[d] = index % sw->count[d];
    index /= sw->count[d];
  }
}

static double lattice_value(const sqSweep *sw, int d, long long c) {
  long long b = c / sw->mult[d], r = c % sw->mult[d];
  const double *v = sw->values[d];
  if (r == 0) return v[b];
  return v[b] + (v[b + 1] - v[b]) * ((double)r / (double)sw->mult[d]);
}

static int cmp_ll(const void *a, const void *b) {
  long long x = *(const long long *)a, y = *(const long long *)b;
  return (x > y) - (x < y);
}

/* The index of the point at lattice key `key`, or -1. */
static long find_key(const sqSweep *sw, long long key) {
  long long c[MAXD];
  coords_of(sw, key, c);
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

static void point_values(const sqSweep *sw, long index, double *v) {
  if (sw->list) {
    memcpy(v, sw->list + index * sw->dims, sizeof(double) * (size_t)sw->dims);
    return;
  }
  if (sw->levels > 0) {
    long long c[MAXD];
    coords_of(sw, sw->key[index], c);
    for (int d = 0; d < sw->dims; d++) v[d] = lattice_value(sw, d, c[d]);
    return;
  }
  long long b[MAXD];
  grid_indexes(sw, index, b);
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
    sw->mult[d] = refined(sw, d) ? 1LL << sw->levels : 1;
    if (refined(sw, d)) {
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
    grid_indexes(sw, i, b);
    for (int d = 0; d < sw->dims; d++) b[d] *= sw->mult[d];
    sw->key[i] = key_of(sw, b);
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
int sq_sweep_refined(const sqSweep *sw, int d) { return d >= 0 && d < sw->dims && refined(sw, d); }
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
  point_values(sw, index, v);
  return apply(sw, base, v, -1, out, err, err_sz);
}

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
    return isfinite(v->number) ? (size_t)snprintf(buf, n, ",%.10g", v->number)
                               : (size_t)snprintf(buf, n, ",");
  }
}

void sq_sweep_row(const sqSweep *sw, const sqRun *base, long index, sqStatus st,
                  const sqRunResult *res, char *buf, size_t n) {
  double v[MAXD];
  if (index >= 0 && index < sw->npoints)
    point_values(sw, index, v);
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
      if (refined(sw, d)) {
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

/* --- what the points gave ---------------------------------------------- */

typedef struct {
  double value;    /* the metric, NaN if empty */
  short cls;       /* what became of it (end_reason if ok, else the status), interned */
  char normal;     /* ended normally: status ok, not anchored */
  char anchored;
} Outcome;

typedef struct {
  char name[64][64];
  int n;
} Classes;

static short intern(Classes *c, const char *s) {
  for (int i = 0; i < c->n; i++)
    if (!strcmp(c->name[i], s)) return (short)i;
  if (c->n == 64) return 63; /* 64 kinds of ending: the rest count as one */
  snprintf(c->name[c->n], sizeof c->name[0], "%s", s);
  return (short)c->n++;
}

/* Every point's outcome from its row; SQ_ERR_INPUT if one is missing. */
static sqStatus outcomes(const sqSweep *sw, const sqRun *base, const char *const *rows,
                         Outcome **out, char *err, size_t err_sz) {
  *out = NULL;
  Outcome *o = malloc(sizeof *o * (size_t)(sw->npoints > 0 ? sw->npoints : 1));
  Classes *cl = calloc(1, sizeof *cl);
  if (!o || !cl) {
    free(o);
    free(cl);
    return SQ_ERR_NOMEM;
  }
  int fm = sq__sweep_field(sw, base, METRIC), fe = sq__sweep_field(sw, base, "end_reason");
  int fs = sw->dims + 1;
  for (long i = 0; i < sw->npoints; i++) {
    char st[64], v[64], e[64];
    if (!rows[i] || !sq__row_field(rows[i], fs, st, sizeof st)) {
      sq__err(err, err_sz, "sweep point %ld has no result yet", i);
      free(o);
      free(cl);
      return SQ_ERR_INPUT;
    }
    if (fm < 0 || !sq__row_field(rows[i], fm, v, sizeof v) || !sq_parse_number(v, &o[i].value))
      o[i].value = NAN;
    if (fe < 0 || !sq__row_field(rows[i], fe, e, sizeof e)) e[0] = '\0';
    int ok = !strcmp(st, "ok");
    o[i].anchored = (char)(ok && !strcmp(e, "anchored"));
    o[i].normal = (char)(ok && !o[i].anchored && isfinite(o[i].value));
    o[i].cls = intern(cl, ok ? e : st);
  }
  free(cl);
  *out = o;
  return SQ_OK;
}

/* The rows: every combination of grid values of params 2..D; row r's
 * point on the grid, or -1 if point i is off the grid in those. */
static long row_count(const sqSweep *sw) {
  long n = 1;
  for (int d = 1; d < sw->dims; d++) n *= sw->count[d];
  return n;
}

static long row_of(const sqSweep *sw, long i, long long *c0) {
  long long c[MAXD];
  if (sw->levels > 0) {
    coords_of(sw, sw->key[i], c);
  } else {
    grid_indexes(sw, i, c);
  }
  long r = 0;
  for (int d = 1; d < sw->dims; d++) {
    if (c[d] % sw->mult[d] != 0) return -1;
    r = r * sw->count[d] + (long)(c[d] / sw->mult[d]);
  }
  *c0 = c[0];
  return r;
}

/* best[r]: the crest point of row r (-1: none ended normally). */
static void crest_points(const sqSweep *sw, const Outcome *o, long *best) {
  long nr = row_count(sw);
  long long *bc = malloc(sizeof *bc * (size_t)nr);
  for (long r = 0; r < nr; r++) best[r] = -1;
  for (long i = 0; i < sw->npoints && bc; i++) {
    long long c0;
    long r = row_of(sw, i, &c0);
    if (r < 0 || !o[i].normal) continue;
    long b = best[r];
    /* the largest value; of equal ones, the smallest param1 */
    if (b < 0 || o[i].value > o[b].value || (o[i].value == o[b].value && c0 < bc[r]))
      best[r] = i, bc[r] = c0;
  }
  free(bc);
}

/* --- refinement ---------------------------------------------------------- */

static sqStatus grow(sqSweep *sw, long need) {
  if (need <= sw->cap) return SQ_OK;
  long cap = sw->cap;
  while (cap < need) cap *= 2;
  long long *k = realloc(sw->key, sizeof *k * (size_t)cap);
  if (!k) return SQ_ERR_NOMEM;
  sw->key = k;
  unsigned char *l = realloc(sw->lev, (size_t)cap);
  if (!l) return SQ_ERR_NOMEM;
  sw->lev = l;
  sw->cap = cap;
  return SQ_OK;
}

typedef struct {
  long long key;
  long idx;
} KeyIdx;

static int cmp_keyidx(const void *a, const void *b) {
  long long x = ((const KeyIdx *)a)->key, y = ((const KeyIdx *)b)->key;
  return (x > y) - (x < y);
}

/* Cells of the current level: the grid's (level 0) or the list. */
static long cell_count(const sqSweep *sw) {
  if (sw->level > 0) return sw->ncells;
  long n = 1;
  for (int d = 0; d < sw->dims; d++) n *= refined(sw, d) ? sw->count[d] - 1 : sw->count[d];
  return n;
}

static long long cell_key(const sqSweep *sw, long j) {
  if (sw->level > 0) return sw->cells[j];
  long long c[MAXD];
  for (int d = sw->dims - 1; d >= 0; d--) {
    long m = refined(sw, d) ? sw->count[d] - 1 : sw->count[d];
    c[d] = (j % m) * sw->mult[d];
    j /= m;
  }
  return key_of(sw, c);
}

sqStatus sq_sweep_refine(sqSweep *sw, const sqRun *base, const char *const *rows, long *added,
                         char *err, size_t err_sz) {
  *added = 0;
  if (sw->list || sw->levels == 0 || sw->level >= sw->levels) return SQ_OK;
  Outcome *o;
  sqStatus st = outcomes(sw, base, rows, &o, err, err_sz);
  if (st != SQ_OK) return st;
  long nr = row_count(sw), ncell = cell_count(sw);
  long *best = malloc(sizeof *best * (size_t)nr);
  unsigned char *crest = calloc((size_t)sw->npoints, 1);
  int R = 0, rd[MAXD] = {0}; /* R >= 1: a refined sweep refines at least one key (setup_refinement) */
  for (int d = 0; d < sw->dims; d++)
    if (refined(sw, d)) rd[R++] = d;
  int ncorner = 1 << R, nsub = 1;
  for (int i = 0; i < R; i++) nsub *= 3;
  long long s = sw->mult[rd[0]] >> sw->level, h = s / 2; /* this level's cell size, in steps */
  long long *kids = NULL, *fresh = NULL;
  long nkids = 0, nfresh = 0, capk = 0, capf = 0;
  st = SQ_ERR_NOMEM;
  if (!best || !crest) goto out;
  if (refined(sw, 0)) {
    crest_points(sw, o, best);
    for (long r = 0; r < nr; r++)
      if (best[r] >= 0) crest[best[r]] = 1;
  }
  for (long j = 0; j < ncell; j++) {
    long long c[MAXD], k0 = cell_key(sw, j);
    coords_of(sw, k0, c);
    int split = 0, nfin = 0, at_crest = 0;
    double lo = INFINITY, hi = -INFINITY;
    short cls = -1;
    for (int q = 0; q < ncorner; q++) {
      long long cc[MAXD];
      memcpy(cc, c, sizeof cc);
      for (int t = 0; t < R; t++)
        if (q >> t & 1) cc[rd[t]] += s;
      long i = find_key(sw, key_of(sw, cc));
      if (i < 0) {
        sq__err(err, err_sz, "sweep refinement: a corner of a level-%d cell is missing", sw->level);
        st = SQ_ERR_INPUT;
        goto out;
      }
      if (q == 0) cls = o[i].cls;
      split |= o[i].cls != cls;
      at_crest |= crest[i];
      if (isfinite(o[i].value)) {
        nfin++;
        if (o[i].value < lo) lo = o[i].value;
        if (o[i].value > hi) hi = o[i].value;
      }
    }
    split |= (nfin > 0 && nfin < ncorner) || (nfin > 0 && hi - lo > sw->tol_mm) || at_crest;
    if (!split) continue;
    /* the halves' corners that are not this cell's, and the halves */
    for (int q = 0; q < nsub; q++) {
      long long cc[MAXD];
      memcpy(cc, c, sizeof cc);
      int corner = 1;
      for (int t = 0, u = q; t < R; t++, u /= 3) {
        cc[rd[t]] += (u % 3) * h;
        corner &= u % 3 != 1;
      }
      if (corner) continue;
      if (nfresh == capf) {
        capf = capf ? 2 * capf : 1024;
        long long *p = realloc(fresh, sizeof *p * (size_t)capf);
        if (!p) goto out;
        fresh = p;
      }
      fresh[nfresh++] = key_of(sw, cc);
    }
    for (int q = 0; q < ncorner; q++) {
      long long cc[MAXD];
      memcpy(cc, c, sizeof cc);
      for (int t = 0; t < R; t++)
        if (q >> t & 1) cc[rd[t]] += h;
      if (nkids == capk) {
        capk = capk ? 2 * capk : 1024;
        long long *p = realloc(kids, sizeof *p * (size_t)capk);
        if (!p) goto out;
        kids = p;
      }
      kids[nkids++] = key_of(sw, cc);
    }
  }
  /* new points in lattice order, once each */
  if (nfresh > 0) qsort(fresh, (size_t)nfresh, sizeof *fresh, cmp_ll);
  long m = 0;
  for (long i = 0; i < nfresh; i++)
    if ((m == 0 || fresh[i] != fresh[m - 1]) && find_key(sw, fresh[i]) < 0) fresh[m++] = fresh[i];
  if (sw->npoints + m > MAX_POINTS) {
    sq__err(err, err_sz, "sweep refinement: level %d would pass 10 million points", sw->level + 1);
    st = SQ_ERR_INPUT;
    goto out;
  }
  if ((st = grow(sw, sw->npoints + m)) != SQ_OK) goto out;
  st = SQ_ERR_NOMEM;
  long nold = sw->npoints - sw->nbase;
  KeyIdx *ki = malloc(sizeof *ki * (size_t)(nold + m + 1));
  if (!ki) goto out;
  for (long i = 0; i < nold; i++) ki[i].key = sw->skey[i], ki[i].idx = sw->sidx[i];
  for (long i = 0; i < m; i++) {
    sw->key[sw->npoints + i] = fresh[i];
    sw->lev[sw->npoints + i] = (unsigned char)(sw->level + 1);
    ki[nold + i].key = fresh[i];
    ki[nold + i].idx = sw->npoints + i;
  }
  qsort(ki, (size_t)(nold + m), sizeof *ki, cmp_keyidx);
  long long *sk = realloc(sw->skey, sizeof *sk * (size_t)(nold + m + 1));
  long *si = sk ? realloc(sw->sidx, sizeof *si * (size_t)(nold + m + 1)) : NULL;
  if (sk) sw->skey = sk;
  if (!sk || !si) {
    free(ki);
    goto out;
  }
  sw->sidx = si;
  for (long i = 0; i < nold + m; i++) sw->skey[i] = ki[i].key, sw->sidx[i] = ki[i].idx;
  free(ki);
  sw->npoints += m;
  free(sw->cells);
  sw->cells = kids;
  sw->ncells = nkids;
  kids = NULL;
  sw->level++;
  if (m == 0) sw->level = sw->levels; /* nothing more to split */
  *added = m;
  st = SQ_OK;
out:
  free(o);
  free(best);
  free(crest);
  free(kids);
  free(fresh);
  return st;
}

/* --- crests -------------------------------------------------------------- */

/* The unit suffix of a key's name ("deg" of theta_free_deg, "Nmm_per_rad"
 * of k_base_Nmm_per_rad): the shortest tail after a '_' spelling the unit
 * of the key table; "" if none. */
static const char *unit_suffix(const sqRun *base, const char *param) {
  const char *name = strchr(param, '.');
  name = name ? name + 1 : param;
  char unit_alnum[64] = "";
  char kn[128];
  const char *unit = NULL, *doc;
  for (int i = 0; sq_run_key(sq_run_kind(base), i, kn, sizeof kn, &unit, &doc); i++)
    if (!strcmp(kn, param)) break;
    else unit = NULL;
  if (!unit) return "";
  size_t u = 0;
  for (const char *p = unit; *p && u + 1 < sizeof unit_alnum; p++)
    if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9'))
      unit_alnum[u++] = *p;
  unit_alnum[u] = '\0';
  if (!u) return "";
  for (const char *t = name + strlen(name); t > name; t--) {
    if (t[-1] != '_') continue;
    char a[64];
    size_t k = 0;
    for (const char *p = t; *p && k + 1 < sizeof a; p++) {
      if (!strncmp(p, "per_", 4) && p > t) { /* "Nmm_per_rad" spells N*mm/rad */
        p += 3;
        continue;
      }
      if (*p != '_') a[k++] = *p;
    }
    a[k] = '\0';
    if (!strcmp(a, unit_alnum)) return t;
  }
  return "";
}

/* "theta_crest_deg" of scale.theta_free_deg: the key's first word, `what`,
 * and its unit suffix. */
static void derived_name(const sqRun *base, const char *param, const char *what, char *buf,
                         size_t n) {
  const char *name = strchr(param, '.');
  name = name ? name + 1 : param;
  const char *suf = unit_suffix(base, param);
  size_t w = strcspn(name, "_");
  snprintf(buf, n, "%.*s_%s%s%s", (int)w, name, what, suf[0] ? "_" : "", suf);
}

void sq_sweep_crest_header(const sqSweep *sw, const sqRun *base, char *buf, size_t n) {
  size_t k = 0;
  buf[0] = '\0';
  for (int d = 1; d < sw->dims && k < n; d++) {
    const char *name = strchr(sw->param[d], '.');
    k += (size_t)snprintf(buf + k, n - k, "%s,", name ? name + 1 : sw->param[d]);
  }
  char crest[128], step[128], from[128], to[128];
  derived_name(base, sw->param[0], "crest", crest, sizeof crest);
  derived_name(base, sw->param[0], "step", step, sizeof step);
  const char *suf = unit_suffix(base, sw->param[0]);
  snprintf(from, sizeof from, "anchored_from%s%s", suf[0] ? "_" : "", suf);
  snprintf(to, sizeof to, "anchored_to%s%s", suf[0] ? "_" : "", suf);
  if (k < n)
    snprintf(buf + k, n - k, "%s,%s,%s,index,anchored_points,%s,%s", crest, METRIC, step, from, to);
}

long sq_sweep_crests(const sqSweep *sw, const sqRun *base, const char *const *rows,
                     sqSweepCrest *out, long max, char *err, size_t err_sz) {
  if (sw->list) {
    sq__err(err, err_sz, "a list of points has no rows to find crests on");
    return -1;
  }
  Outcome *o;
  if (outcomes(sw, base, rows, &o, err, err_sz) != SQ_OK) return -1;
  long nr = row_count(sw);
  long *best = malloc(sizeof *best * (size_t)nr);
  long long *lo = malloc(sizeof *lo * (size_t)nr), *hi = malloc(sizeof *hi * (size_t)nr),
            *bc = malloc(sizeof *bc * (size_t)nr);
  if (!best || !lo || !hi || !bc) {
    free(o), free(best), free(lo), free(hi), free(bc);
    sq__err(err, err_sz, "out of memory");
    return -1;
  }
  crest_points(sw, o, best);
  for (long r = 0; r < nr && r < max; r++) {
    sqSweepCrest *c = &out[r];
    memset(c, 0, sizeof *c);
    long q = r;
    c->at[0] = NAN;
    for (int d = sw->dims - 1; d >= 1; d--) {
      c->at[d] = sw->values[d][q % sw->count[d]];
      q /= sw->count[d];
    }
    c->index = best[r];
    c->crest = c->value_mm = c->step = c->anchored_from = c->anchored_to = NAN;
    lo[r] = -1, hi[r] = -1, bc[r] = -1;
    if (best[r] >= 0) {
      double v[MAXD];
      point_values(sw, best[r], v);
      c->crest = v[0];
      c->value_mm = o[best[r]].value;
      long long c0;
      row_of(sw, best[r], &c0);
      bc[r] = c0;
    }
  }
  /* the crest's neighbours on its row, and the anchored points */
  for (long i = 0; i < sw->npoints; i++) {
    long long c0;
    long r = row_of(sw, i, &c0);
    if (r < 0 || r >= max) continue;
    sqSweepCrest *c = &out[r];
    double v[MAXD];
    if (o[i].anchored) {
      point_values(sw, i, v);
      c->anchored++;
      if (!(v[0] >= c->anchored_from)) c->anchored_from = v[0];
      if (!(v[0] <= c->anchored_to)) c->anchored_to = v[0];
    }
    if (bc[r] < 0 || i == best[r]) continue;
    if (c0 < bc[r] && (lo[r] < 0 || c0 > lo[r])) lo[r] = c0;
    if (c0 > bc[r] && (hi[r] < 0 || c0 < hi[r])) hi[r] = c0;
  }
  for (long r = 0; r < nr && r < max; r++) {
    sqSweepCrest *c = &out[r];
    if (bc[r] < 0) continue;
    double step = 0;
    if (lo[r] >= 0) step = fmax(step, fabs(c->crest - lattice_value(sw, 0, lo[r])));
    if (hi[r] >= 0) step = fmax(step, fabs(lattice_value(sw, 0, hi[r]) - c->crest));
    c->step = step;
  }
  free(o), free(best), free(lo), free(hi), free(bc);
  return nr;
}
