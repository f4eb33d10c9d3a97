#define _POSIX_C_SOURCE 200809L
/*
 * sweep_refine.c: what the points of a sweep gave (their outcomes by row),
 * the refinement that splits the cells whose corners differ, and the crest
 * of every row (the rules are in sweep.c's opening comment).
 */
#include "sweep_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int cmp_ll(const void *a, const void *b) {
  long long x = *(const long long *)a, y = *(const long long *)b;
  return (x > y) - (x < y);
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
  *c0 = 0;
  if (sw->levels > 0) {
    sq__sweep_coords_of(sw, sw->key[i], c);
  } else {
    sq__sweep_grid_indexes(sw, i, c);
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
  for (int d = 0; d < sw->dims; d++) n *= sq__sweep_refined(sw, d) ? sw->count[d] - 1 : sw->count[d];
  return n;
}

static long long cell_key(const sqSweep *sw, long j) {
  if (sw->level > 0) return sw->cells[j];
  long long c[MAXD];
  for (int d = sw->dims - 1; d >= 0; d--) {
    long m = sq__sweep_refined(sw, d) ? sw->count[d] - 1 : sw->count[d];
    c[d] = (j % m) * sw->mult[d];
    j /= m;
  }
  return sq__sweep_key_of(sw, c);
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
    if (sq__sweep_refined(sw, d)) rd[R++] = d;
  int ncorner = 1 << R, nsub = 1;
  for (int i = 0; i < R; i++) nsub *= 3;
  long long s = sw->mult[rd[0]] >> sw->level, h = s / 2; /* this level's cell size, in steps */
  long long *kids = NULL, *fresh = NULL;
  long nkids = 0, nfresh = 0, capk = 0, capf = 0;
  st = SQ_ERR_NOMEM;
  if (!best || !crest) goto out;
  if (sq__sweep_refined(sw, 0)) {
    crest_points(sw, o, best);
    for (long r = 0; r < nr; r++)
      if (best[r] >= 0) crest[best[r]] = 1;
  }
  for (long j = 0; j < ncell; j++) {
    long long c[MAXD], k0 = cell_key(sw, j);
    sq__sweep_coords_of(sw, k0, c);
    int split = 0, nfin = 0, at_crest = 0;
    double lo = INFINITY, hi = -INFINITY;
    short cls = -1;
    for (int q = 0; q < ncorner; q++) {
      long long cc[MAXD];
      memcpy(cc, c, sizeof cc);
      for (int t = 0; t < R; t++)
        if (q >> t & 1) cc[rd[t]] += s;
      long i = sq__sweep_find_key(sw, sq__sweep_key_of(sw, cc));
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
      fresh[nfresh++] = sq__sweep_key_of(sw, cc);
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
      kids[nkids++] = sq__sweep_key_of(sw, cc);
    }
  }
  /* new points in lattice order, once each */
  if (nfresh > 0) qsort(fresh, (size_t)nfresh, sizeof *fresh, cmp_ll);
  long m = 0;
  for (long i = 0; i < nfresh; i++)
    if ((m == 0 || fresh[i] != fresh[m - 1]) && sq__sweep_find_key(sw, fresh[i]) < 0) fresh[m++] = fresh[i];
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
  if (n == 0) return; /* as every (buf, n) writer: nothing to write into */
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
      sq__sweep_point_values(sw, best[r], v);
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
      sq__sweep_point_values(sw, i, v);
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
    if (lo[r] >= 0) step = fmax(step, fabs(c->crest - sq__sweep_lattice_value(sw, 0, lo[r])));
    if (hi[r] >= 0) step = fmax(step, fabs(sq__sweep_lattice_value(sw, 0, hi[r]) - c->crest));
    c->step = step;
  }
  free(o), free(best), free(lo), free(hi), free(bc);
  return nr;
}
