/*
 * analysis.c: the paper's closed-form analyses.
 *
 * Eq. 8 (paper 3.7): a passive scale held open by the load-cell arm is in
 * moment balance about its base, k theta_o = F d2 + s W d1, with the
 * vertical force W = mu F at slip: s = +1 when the scale slides up the arm
 * (friction on the scale points down and adds to the opening moment), -1
 * when it slides down.  The paper's printed k values follow with theta_o,
 * the opening from the belly line, in radians (not theta = theta_o -
 * theta_b): e.g. scale 1, (1.13 * 6.41 + 0.29 * 1.13 * 6.87) / 0.7941 =
 * 11.96.  While sticking, W lies anywhere in [-mu F, mu F], so one k that
 * fits every scale must lie in every [k_down, k_up]: the interval is
 * [max k_down, min k_up].
 *
 * Section 4: a scale resisting F holds F / (m g) of the body's weight; on
 * an incline of angle a the scales must carry m g (sin a - mu_body cos a).
 */
#include "core.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define G_M_S2 9.80665

sqStatus sq_estimate_k(const sqLoadCellRow *rows, int n, double mu, sqStiffnessEstimate *out,
                       double *k_min, double *k_max, int *consistent, char *err, size_t err_sz) {
  if (n < 1) {
    sq__err(err, err_sz, "no measurement rows");
    return SQ_ERR_INPUT;
  }
  if (!isfinite(mu) || mu < 0.0 || mu > 10.0) {
    sq__err(err, err_sz, "mu = %g: must be in [0, 10]", mu);
    return SQ_ERR_INPUT;
  }
  double lo = -INFINITY, hi = INFINITY;
  for (int i = 0; i < n; i++) {
    const sqLoadCellRow *r = &rows[i];
    if (!isfinite(r->F_N) || !isfinite(r->d1_mm) || !isfinite(r->d2_mm)) {
      sq__err(err, err_sz, "scale %s: F = %g N, d1 = %g mm, d2 = %g mm: must be finite", r->scale,
              r->F_N, r->d1_mm, r->d2_mm);
      return SQ_ERR_INPUT;
    }
    double th = r->theta_o_deg * SQ_DEG;
    if (!(th > 0.0) || !isfinite(th)) {
      sq__err(err, err_sz, "scale %s: theta_o = %g deg: must be > 0", r->scale, r->theta_o_deg);
      return SQ_ERR_INPUT;
    }
    double W = mu * r->F_N;
    out[i].k_up_Nmm_per_rad = (r->F_N * r->d2_mm + W * r->d1_mm) / th;
    out[i].k_down_Nmm_per_rad = (r->F_N * r->d2_mm - W * r->d1_mm) / th;
    if (!isfinite(out[i].k_up_Nmm_per_rad) || !isfinite(out[i].k_down_Nmm_per_rad)) {
      sq__err(err, err_sz,
              "scale %s: k is not finite (theta_o = %g deg is too small for F = %g N, mu = %g)",
              r->scale, r->theta_o_deg, r->F_N, mu);
      return SQ_ERR_INPUT;
    }
    if (out[i].k_down_Nmm_per_rad > lo) lo = out[i].k_down_Nmm_per_rad;
    if (out[i].k_up_Nmm_per_rad < hi) hi = out[i].k_up_Nmm_per_rad;
  }
  /* a negative k_down (friction's moment larger than the force's) bounds
   * nothing: a spring's k is at least 0 */
  *k_min = lo > 0.0 ? lo : 0.0;
  *k_max = hi;
  *consistent = *k_min <= hi;
  return SQ_OK;
}

sqStatus sq_scales_needed(double F, double m, double incline_deg, double mu_body,
                          sqScalesNeeded *o) {
  if (!(F > 0.0) || !(m > 0.0) || !isfinite(F) || !isfinite(m) || !isfinite(incline_deg) ||
      incline_deg < 0.0 || incline_deg > 90.0 || !isfinite(mu_body) || mu_body < 0.0)
    return SQ_ERR_INPUT;
  double a = incline_deg * SQ_DEG;
  o->weight_N = m * G_M_S2;
  double load = o->weight_N * (sin(a) - mu_body * cos(a));
  o->load_N = load > 0.0 ? load : 0.0;
  o->share_of_weight = F / o->weight_N;
  double n = o->load_N > 0.0 ? ceil(o->load_N / F - 1e-12) : 0.0;
  if (!(n <= (double)INT_MAX)) return SQ_ERR_INPUT; /* more scales than an int counts */
  o->scales_needed = (int)n;
  return SQ_OK;
}

/* --- the measurement table ------------------------------------------- */

static const char *const cols[6] = {"scale", "theta_b_deg", "theta_o_deg", "F_N", "d2_mm", "d1_mm"};

typedef struct {
  const char *path;
  int idx[6], ncol, have_header, n, cap, last_line;
  sqLoadCellRow *rows;
} TableCtx;

/* Columns of the printed Table 2 that are results, not inputs: allowed and
 * passed over, so the paper's table reads as it is. */
static const char *const printed[4] = {"theta_deg", "W_N", "k_up_Nmm_per_rad", "k_down_Nmm_per_rad"};

static int header(TableCtx *c, const sqTableLine *L, char *err, size_t err_sz) {
  for (int i = 0; i < L->count; i++) {
    int known = 0;
    for (int k = 0; k < 4; k++) known |= strcmp(L->field[i], printed[k]) == 0;
    for (int k = 0; k < 6; k++)
      if (strcmp(L->field[i], cols[k]) == 0) {
        if (c->idx[k] >= 0) {
          sq__err(err, err_sz, "%s:%d: column %s appears twice", c->path, L->line, cols[k]);
          return -1;
        }
        c->idx[k] = i;
        known = 1;
      }
    if (!known) {
      sq__err(err, err_sz,
              "%s:%d: unknown column '%.40s'; the header is "
              "scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm (and, as printed in Table 2, "
              "theta_deg,W_N,k_up_Nmm_per_rad,k_down_Nmm_per_rad)",
              c->path, L->line, L->field[i]);
      return -1;
    }
  }
  for (int k = 0; k < 6; k++)
    if (c->idx[k] < 0) {
      sq__err(err, err_sz, "%s:%d: column %s is missing from the header", c->path, L->line, cols[k]);
      return -1;
    }
  c->ncol = L->count;
  c->have_header = 1;
  return 0;
}

static int table_row(void *user, const sqTableLine *L, char *err, size_t err_sz) {
  TableCtx *c = user;
  c->last_line = L->line;
  if (!c->have_header) return header(c, L, err, err_sz);
  if (L->count != c->ncol) {
    sq__err(err, err_sz, "%s:%d: %d fields, the header has %d", c->path, L->line, L->count, c->ncol);
    return -1;
  }
  if (c->n == c->cap) {
    int cap = c->cap ? 2 * c->cap : 16;
    sqLoadCellRow *r = realloc(c->rows, sizeof *r * (size_t)cap);
    if (!r) {
      sq__err(err, err_sz, "%s:%d: out of memory", c->path, L->line);
      return -1;
    }
    c->rows = r;
    c->cap = cap;
  }
  sqLoadCellRow *r = &c->rows[c->n];
  const char *label = L->field[c->idx[0]];
  if (!*label || strlen(label) >= sizeof r->scale) {
    sq__err(err, err_sz, "%s:%d: scale: a label of 1 to %zu characters is needed", c->path,
            L->line, sizeof r->scale - 1);
    return -1;
  }
  snprintf(r->scale, sizeof r->scale, "%s", label);
  double *dst[5] = {&r->theta_b_deg, &r->theta_o_deg, &r->F_N, &r->d2_mm, &r->d1_mm};
  /* theta_o: an opening under 0.01 deg is no measurement (eq. 8 divides by it) */
  static const double lo[5] = {-90, 0.01, 0, 0, 0}, hi[5] = {90, 180, 1e3, 1e3, 1e3};
  for (int k = 1; k < 6; k++) {
    const char *text = L->field[c->idx[k]];
    double v;
    if (!sq_parse_number(text, &v)) {
      sq__err(err, err_sz, "%s:%d: %s: '%.40s' is not a finite number", c->path, L->line, cols[k],
              text);
      return -1;
    }
    if (v < lo[k - 1] || v > hi[k - 1]) {
      sq__err(err, err_sz, "%s:%d: %s = %g is out of range (%g to %g)", c->path, L->line, cols[k],
              v, lo[k - 1], hi[k - 1]);
      return -1;
    }
    *dst[k - 1] = v;
  }
  c->n++;
  return 0;
}

sqStatus sq_read_load_cell_table(const char *path, sqLoadCellRow **rows_out, int *n_out, char *err,
                                 size_t err_sz) {
  *rows_out = NULL;
  *n_out = 0;
  TableCtx c;
  memset(&c, 0, sizeof c);
  c.path = path;
  for (int k = 0; k < 6; k++) c.idx[k] = -1;
  sqTableDef d = sq_default_table_def();
  d.delimiter = ',';
  sqStatus st = sq_table_scan(path, &d, table_row, &c, err, err_sz);
  if (st == SQ_OK && !c.have_header) {
    sq__err(err, err_sz, "%s:%d: empty: no header scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm",
            path, c.last_line > 0 ? c.last_line : 1);
    st = SQ_ERR_INPUT;
  }
  if (st == SQ_OK && c.n == 0) {
    sq__err(err, err_sz, "%s:%d: no data rows after the header", path, c.last_line);
    st = SQ_ERR_INPUT;
  }
  if (st != SQ_OK) {
    free(c.rows);
    return st;
  }
  *rows_out = c.rows;
  *n_out = c.n;
  return SQ_OK;
}
