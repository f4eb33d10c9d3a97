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
#include "internal.h"

#include <ctype.h>
#include <errno.h>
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
    double th = r->theta_o_deg * SQ_DEG;
    if (!(th > 0.0) || !isfinite(th)) {
      sq__err(err, err_sz, "scale %s: theta_o = %g deg: must be > 0", r->scale, r->theta_o_deg);
      return SQ_ERR_INPUT;
    }
    double W = mu * r->F_N;
    out[i].k_up_Nmm_per_rad = (r->F_N * r->d2_mm + W * r->d1_mm) / th;
    out[i].k_down_Nmm_per_rad = (r->F_N * r->d2_mm - W * r->d1_mm) / th;
    if (out[i].k_down_Nmm_per_rad > lo) lo = out[i].k_down_Nmm_per_rad;
    if (out[i].k_up_Nmm_per_rad < hi) hi = out[i].k_up_Nmm_per_rad;
  }
  *k_min = lo;
  *k_max = hi;
  *consistent = lo <= hi;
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
  o->scales_needed = o->load_N > 0.0 ? (int)ceil(o->load_N / F - 1e-12) : 0;
  return SQ_OK;
}

/* --- the measurement table ------------------------------------------- */

static const char *const cols[6] = {"scale", "theta_b_deg", "theta_o_deg", "F_N", "d2_mm", "d1_mm"};

sqStatus sq_read_load_cell_table(const char *path, sqLoadCellRow **rows_out, int *n_out, char *err,
                                 size_t err_sz) {
  *rows_out = NULL;
  *n_out = 0;
  FILE *f = fopen(path, "rb");
  if (!f) {
    sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return SQ_ERR_IO;
  }
  char line[4096];
  int lineno = 0, idx[6] = {-1, -1, -1, -1, -1, -1}, ncol = 0, have_header = 0, cap = 0, n = 0;
  sqLoadCellRow *rows = NULL;
  sqStatus st = SQ_OK;
  long got;
  while ((got = sq__read_line(f, line, sizeof line)) != 0) {
    lineno++;
    if (got == -1) {
      sq__err(err, err_sz, "%s:%d: line is longer than %zu characters", path, lineno, sizeof line - 2);
      st = SQ_ERR_INPUT;
      break;
    }
    if (got == -2) {
      sq__err(err, err_sz, "%s:%d: binary data (a NUL byte): not a CSV table", path, lineno);
      st = SQ_ERR_INPUT;
      break;
    }
    size_t len = (size_t)got;
    for (size_t i = 0; i < len; i++)
      if ((unsigned char)line[i] < 32 && line[i] != '\t' && line[i] != '\n' && line[i] != '\r') {
        sq__err(err, err_sz, "%s:%d: binary data (a control character): not a CSV table", path,
                lineno);
        st = SQ_ERR_INPUT;
        goto done;
      }
    char *s = sq__trim(line);
    if (!*s || *s == '#') continue;
    char *fld[16];
    int nf = 0;
    for (char *p = s; nf < 16;) {
      fld[nf++] = p;
      char *c = strchr(p, ',');
      if (!c) break;
      *c = '\0';
      p = c + 1;
    }
    for (int i = 0; i < nf; i++) fld[i] = sq__trim(fld[i]);
    if (!have_header) {
      for (int i = 0; i < nf; i++) {
        int known = 0;
        for (int c = 0; c < 6; c++)
          if (strcmp(fld[i], cols[c]) == 0) {
            if (idx[c] >= 0) {
              sq__err(err, err_sz, "%s:%d: column %s appears twice", path, lineno, cols[c]);
              st = SQ_ERR_INPUT;
              goto done;
            }
            idx[c] = i;
            known = 1;
          }
        if (!known) {
          sq__err(err, err_sz,
                  "%s:%d: unknown column '%s'; the header is "
                  "scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm",
                  path, lineno, fld[i]);
          st = SQ_ERR_INPUT;
          goto done;
        }
      }
      for (int c = 0; c < 6; c++)
        if (idx[c] < 0) {
          sq__err(err, err_sz, "%s:%d: column %s is missing from the header", path, lineno, cols[c]);
          st = SQ_ERR_INPUT;
          goto done;
        }
      ncol = nf;
      have_header = 1;
      continue;
    }
    if (nf != ncol) {
      sq__err(err, err_sz, "%s:%d: %d fields, the header has %d", path, lineno, nf, ncol);
      st = SQ_ERR_INPUT;
      break;
    }
    if (n == cap) {
      if (cap >= 100000) {
        sq__err(err, err_sz, "%s:%d: more than 100000 rows", path, lineno);
        st = SQ_ERR_INPUT;
        break;
      }
      cap = cap ? 2 * cap : 16;
      sqLoadCellRow *r = realloc(rows, sizeof *rows * (size_t)cap);
      if (!r) {
        st = SQ_ERR_NOMEM;
        break;
      }
      rows = r;
    }
    sqLoadCellRow *r = &rows[n];
    if (!*fld[idx[0]] || strlen(fld[idx[0]]) >= sizeof r->scale) {
      sq__err(err, err_sz, "%s:%d: scale: a label of 1 to %zu characters is needed", path, lineno,
              sizeof r->scale - 1);
      st = SQ_ERR_INPUT;
      break;
    }
    snprintf(r->scale, sizeof r->scale, "%s", fld[idx[0]]);
    double *dst[5] = {&r->theta_b_deg, &r->theta_o_deg, &r->F_N, &r->d2_mm, &r->d1_mm};
    static const double lo[5] = {-90, 0, 0, 0, 0}, hi[5] = {90, 180, 1e3, 1e3, 1e3};
    for (int c = 1; c < 6; c++) {
      char *e;
      errno = 0;
      double v = strtod(fld[idx[c]], &e);
      if (!*fld[idx[c]] || *e || errno == ERANGE || !isfinite(v)) {
        sq__err(err, err_sz, "%s:%d: %s: '%s' is not a finite number", path, lineno, cols[c],
                fld[idx[c]]);
        st = SQ_ERR_INPUT;
        goto done;
      }
      if (v < lo[c - 1] || v > hi[c - 1] || (c == 2 && v <= 0.0)) {
        sq__err(err, err_sz, "%s:%d: %s = %g is out of range (%g to %g)", path, lineno, cols[c], v,
                lo[c - 1], hi[c - 1]);
        st = SQ_ERR_INPUT;
        goto done;
      }
      *dst[c - 1] = v;
    }
    n++;
  }
  if (st == SQ_OK && !have_header) {
    sq__err(err, err_sz, "%s:%d: empty: no header scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm", path,
            lineno > 0 ? lineno : 1);
    st = SQ_ERR_INPUT;
  }
  if (st == SQ_OK && n == 0) {
    sq__err(err, err_sz, "%s:%d: no data rows after the header", path, lineno);
    st = SQ_ERR_INPUT;
  }
done:
  fclose(f);
  if (st != SQ_OK) {
    free(rows);
    return st;
  }
  *rows_out = rows;
  *n_out = n;
  return SQ_OK;
}
