#define _POSIX_C_SOURCE 200809L /* open_memstream */
/*
 * sensitivity.c: global sensitivity of a run's outputs to parameters with
 * ranges (`squama sensitivity`): Saltelli's design on GSL's Sobol
 * sequence, first-order and total Sobol indices by the estimators of
 * Saltelli et al. (2010) and Jansen (1999), percentile bootstrap intervals.
 *
 * The design.  The Sobol sequence in 2k dimensions (gsl_qrng_sobol, at most
 * 40: k <= 20) gives n points; the first k coordinates of point j are
 * A_j, the last k are B_j.  Base point j contributes k + 2 runs: A_j, B_j,
 * and for each parameter i, AB_j^i = A_j with coordinate i taken from B_j.
 * The first point of the sequence (all zeros: every parameter at its
 * lower bound) is passed over.
 *
 * The estimators, with V the variance of f over the A and B runs together:
 *   S1_i = mean_j f(B_j) (f(AB_j^i) - f(A_j)) / V          (Saltelli 2010)
 *   ST_i = mean_j (f(A_j) - f(AB_j^i))^2 / (2 V)           (Jansen 1999)
 * Bootstrap: the base points resampled with replacement (GSL's mt19937,
 * seeded with 1, so the intervals are the same every time), the indices
 * computed again, and the (1 - c)/2 and (1 + c)/2 quantiles taken.
 */
#include "studies.h"

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXK SQ_SOBOL_MAX_PARAMS
#define MAX_BASE 1000000L
#define MAX_BOOT 100000
#define MAX_RUNS 1000000L /* the design: runs x parameters doubles, 160 MB at most */
#define CHECK_RUNS 100000L /* designs up to this many runs are checked run by run */

sqStatus sq_sobol_design(int k, long n, double *x, char *err, size_t err_sz) {
  if (k < 1 || k > MAXK || n < 2 || n > MAX_BASE) {
    sq__err(err, err_sz, "a Sobol design needs 1 to %d parameters and 2 to %ld base samples", MAXK,
            MAX_BASE);
    return SQ_ERR_INPUT;
  }
  gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)(2 * k));
  if (!q) return SQ_ERR_NOMEM;
  double u[2 * MAXK];
  gsl_qrng_get(q, u); /* the origin: passed over */
  for (long j = 0; j < n; j++) {
    gsl_qrng_get(q, u);
    double *row = x + (size_t)j * (size_t)(k + 2) * (size_t)k;
    for (int r = 0; r < k + 2; r++)
      for (int i = 0; i < k; i++) {
        int from_b = r == 1 || (r >= 2 && r - 2 == i);
        row[r * k + i] = u[from_b ? k + i : i];
      }
  }
  gsl_qrng_free(q);
  return SQ_OK;
}

/* The indices of parameter i over the base points sel[0..m-1]. */
static void estimate(int k, const double *y, const long *sel, long m, int i, double v, double *s1,
                     double *st) {
  double a = 0, b = 0;
  for (long t = 0; t < m; t++) {
    const double *yj = y + (size_t)sel[t] * (size_t)(k + 2);
    double fa = yj[0], fb = yj[1], fab = yj[2 + i];
    a += fb * (fab - fa);
    b += (fa - fab) * (fa - fab);
  }
  *s1 = v > 0 ? a / (double)m / v : NAN;
  *st = v > 0 ? b / (2.0 * (double)m) / v : NAN;
}

/* The variance of f over the A and B runs of the base points sel. */
static double variance(int k, const double *y, const long *sel, long m, double *buf) {
  for (long t = 0; t < m; t++) {
    buf[2 * t] = y[(size_t)sel[t] * (size_t)(k + 2)];
    buf[2 * t + 1] = y[(size_t)sel[t] * (size_t)(k + 2) + 1];
  }
  return gsl_stats_variance(buf, 1, (size_t)(2 * m));
}

sqStatus sq_sobol_indices(int k, long n, const double *y, int nboot, double conf,
                          sqSobolIndex *out, long *used, char *err, size_t err_sz) {
  if (k < 1 || k > MAXK || n < 2 || nboot < 0 || nboot > MAX_BOOT || !(conf > 0 && conf < 1)) {
    sq__err(err, err_sz,
            "Sobol indices need 1 to %d parameters, 2 or more base samples, 0 to %d bootstrap "
            "samples and a confidence between 0 and 1",
            MAXK, MAX_BOOT);
    return SQ_ERR_INPUT;
  }
  long *sel = malloc(sizeof *sel * (size_t)n), *pick = malloc(sizeof *pick * (size_t)n);
  double *buf = malloc(sizeof *buf * 2 * (size_t)n);
  double *bs1 = malloc(sizeof *bs1 * (size_t)(nboot + 1) * (size_t)k);
  double *bst = malloc(sizeof *bst * (size_t)(nboot + 1) * (size_t)k);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  sqStatus st = SQ_ERR_NOMEM;
  if (!sel || !pick || !buf || !bs1 || !bst || !rng) goto done;
  long m = 0; /* the base points whose k + 2 outputs are all numbers */
  for (long j = 0; j < n; j++) {
    int ok = 1;
    for (int r = 0; r < k + 2; r++) ok &= isfinite(y[(size_t)j * (size_t)(k + 2) + (size_t)r]) != 0;
    if (ok) sel[m++] = j;
  }
  *used = m;
  for (int i = 0; i < k; i++) {
    out[i].S1 = out[i].S1_lo = out[i].S1_hi = NAN;
    out[i].ST = out[i].ST_lo = out[i].ST_hi = NAN;
  }
  st = SQ_OK;
  if (m < 2) goto done;
  double v = variance(k, y, sel, m, buf);
  for (int i = 0; i < k; i++) estimate(k, y, sel, m, i, v, &out[i].S1, &out[i].ST);
  if (nboot == 0 || !(v > 0)) goto done;
  gsl_rng_set(rng, 1);
  for (int b = 0; b < nboot; b++) {
    for (long t = 0; t < m; t++) pick[t] = sel[gsl_rng_uniform_int(rng, (unsigned long)m)];
    double vb = variance(k, y, pick, m, buf);
    for (int i = 0; i < k; i++)
      estimate(k, y, pick, m, i, vb, &bs1[(size_t)i * (size_t)nboot + (size_t)b],
               &bst[(size_t)i * (size_t)nboot + (size_t)b]);
  }
  double lo = (1 - conf) / 2, hi = (1 + conf) / 2;
  for (int i = 0; i < k; i++) {
    double *s1 = bs1 + (size_t)i * (size_t)nboot, *t = bst + (size_t)i * (size_t)nboot;
    int nf1 = 0, nft = 0; /* a resample whose variance is 0 has no index */
    for (int b = 0; b < nboot; b++) {
      if (isfinite(s1[b])) s1[nf1++] = s1[b];
      if (isfinite(t[b])) t[nft++] = t[b];
    }
    gsl_sort(s1, 1, (size_t)nf1);
    gsl_sort(t, 1, (size_t)nft);
    if (nf1 > 0) {
      out[i].S1_lo = gsl_stats_quantile_from_sorted_data(s1, 1, (size_t)nf1, lo);
      out[i].S1_hi = gsl_stats_quantile_from_sorted_data(s1, 1, (size_t)nf1, hi);
    }
    if (nft > 0) {
      out[i].ST_lo = gsl_stats_quantile_from_sorted_data(t, 1, (size_t)nft, lo);
      out[i].ST_hi = gsl_stats_quantile_from_sorted_data(t, 1, (size_t)nft, hi);
    }
  }
done:
  if (st == SQ_ERR_NOMEM) sq__err(err, err_sz, "out of memory for %ld base samples", n);
  free(sel);
  free(pick);
  free(buf);
  free(bs1);
  free(bst);
  if (rng) gsl_rng_free(rng);
  return st;
}

/* --- sensitivity files ----------------------------------------------------- */

struct sqSensitivity {
  int k;
  char param[MAXK][96];
  double lo[MAXK], hi[MAXK];
  long n;         /* base samples */
  int nboot;      /* bootstrap resamples */
  double conf;    /* confidence of the intervals */
  double *unit;   /* the design in the unit cube: n (k + 2) x k */
};

typedef struct {
  sqSensitivity *s;
  int have_params, have_lower, have_upper, have_samples, have_boot, have_conf;
  int nlo, nhi;
  char params[2048];
} SensCtx;

static int count_numbers(const char *value, double *out, int max) {
  return sq_parse_number_list(value, out, max);
}

static sqStatus sens_key(void *user, const sqRun *run, const char *key, const char *value,
                         char *err, size_t err_sz) {
  (void)run;
  SensCtx *c = user;
  sqSensitivity *s = c->s;
  double x;
  int *seen = !strcmp(key, "parameters") ? &c->have_params
              : !strcmp(key, "lower")    ? &c->have_lower
              : !strcmp(key, "upper")    ? &c->have_upper
              : !strcmp(key, "samples")  ? &c->have_samples
              : !strcmp(key, "bootstrap") ? &c->have_boot
              : !strcmp(key, "confidence") ? &c->have_conf
                                           : NULL;
  if (!seen) {
    sq__err(err, err_sz,
            "unknown key; the [sensitivity] keys are parameters, lower, upper, samples, "
            "bootstrap and confidence");
    return SQ_ERR_INPUT;
  }
  if ((*seen)++) {
    sq__err(err, err_sz, "given twice");
    return SQ_ERR_INPUT;
  }
  if (seen == &c->have_params) {
    if (strlen(value) >= sizeof c->params) {
      sq__err(err, err_sz, "value is too long");
      return SQ_ERR_INPUT;
    }
    snprintf(c->params, sizeof c->params, "%s", value);
    return SQ_OK;
  }
  if (seen == &c->have_lower || seen == &c->have_upper) {
    int n = count_numbers(value, seen == &c->have_lower ? s->lo : s->hi, MAXK);
    if (n < 1) {
      sq__err(err, err_sz, "'%s' must be a list of 1 to %d numbers, one per parameter", value, MAXK);
      return SQ_ERR_INPUT;
    }
    *(seen == &c->have_lower ? &c->nlo : &c->nhi) = n;
    return SQ_OK;
  }
  if (!sq_parse_number(value, &x)) {
    sq__err(err, err_sz, "'%s' is not a number", value);
    return SQ_ERR_INPUT;
  }
  if (seen == &c->have_samples) {
    if (x != floor(x) || x < 2 || x > MAX_BASE) {
      sq__err(err, err_sz, "'%s' must be a whole number of base samples from 2 to %ld", value,
              MAX_BASE);
      return SQ_ERR_INPUT;
    }
    s->n = (long)x;
  } else if (seen == &c->have_boot) {
    if (x != floor(x) || x < 0 || x > MAX_BOOT) {
      sq__err(err, err_sz, "'%s' must be a whole number from 0 to %d", value, MAX_BOOT);
      return SQ_ERR_INPUT;
    }
    s->nboot = (int)x;
  } else {
    if (!(x > 0 && x < 1)) {
      sq__err(err, err_sz, "'%s' must be between 0 and 1 (0.95: 95 %% intervals)", value);
      return SQ_ERR_INPUT;
    }
    s->conf = x;
  }
  return SQ_OK;
}

void sq_sensitivity_free(sqSensitivity *s) {
  if (!s) return;
  free(s->unit);
  free(s);
}

/* Point p of the design, in the parameters' units. */
static void design_point(const sqSensitivity *s, long p, double *v) {
  for (int i = 0; i < s->k; i++) {
    double u = s->unit[(size_t)p * (size_t)s->k + (size_t)i];
    v[i] = s->lo[i] + (s->hi[i] - s->lo[i]) * u;
  }
}

/* Every parameter at its bounds, alone and all together, must be a valid
 * run; and so must every point of the design. */
sqStatus sq_sensitivity_check(const sqSensitivity *s, const sqRun *base, const char *path,
                              char *err, size_t err_sz) {
  char msg[512];
  long np = s->n * (s->k + 2);
  if (np > CHECK_RUNS) np = 0; /* the bounds only; a bad run is refused when it comes (SQ_ERR_INPUT) */
  double v[MAXK];
  for (long p = -2; p < np; p++) {
    sqRun *r = sq_run_copy(base);
    if (!r) return SQ_ERR_NOMEM;
    sqStatus st = SQ_OK;
    if (p >= 0) design_point(s, p, v);
    for (int i = 0; i < s->k && st == SQ_OK; i++) {
      char txt[40];
      snprintf(txt, sizeof txt, "%.17g", p == -2 ? s->lo[i] : p == -1 ? s->hi[i] : v[i]);
      st = sq_run_set(r, s->param[i], txt, msg, sizeof msg);
      if (st != SQ_OK && p < 0) {
        sq__err(err, err_sz, "%s: sensitivity: %s bound of %s: %s", path, p == -2 ? "lower" : "upper",
                s->param[i], msg);
        sq_run_free(r);
        return SQ_ERR_INPUT;
      }
    }
    if (st == SQ_OK) st = sq_run_validate(r, msg, sizeof msg);
    sq_run_free(r);
    if (st != SQ_OK) {
      if (p < 0)
        sq__err(err, err_sz, "%s: sensitivity: every parameter at its %s bound: %s", path,
                p == -2 ? "lower" : "upper", msg);
      else
        sq__err(err, err_sz, "%s: sensitivity: design point %ld: %s", path, p, msg);
      return SQ_ERR_INPUT;
    }
  }
  return SQ_OK;
}

sqStatus sq_sensitivity_load(const char *path, sqRun **base, sqSensitivity **out, char *err,
                             size_t err_sz) {
  *out = NULL;
  *base = NULL;
  sqSensitivity *s = calloc(1, sizeof *s);
  if (!s) return SQ_ERR_NOMEM;
  s->nboot = 200;
  s->conf = 0.95;
  SensCtx c;
  memset(&c, 0, sizeof c);
  c.s = s;
  sqRun *run = NULL;
  sqStatus st = sq_run_load_with(path, &run, "sensitivity", sens_key, &c, err, err_sz);
  if (st != SQ_OK) goto fail;
  st = SQ_ERR_INPUT;
  if (!c.have_params || !c.have_lower || !c.have_upper || !c.have_samples) {
    sq__err(err, err_sz, "%s: [sensitivity]: needs parameters, lower, upper and samples", path);
    goto fail;
  }
  char *items[MAXK + 1];
  int k = sq__split_list(c.params, items, MAXK);
  if (k < 1) {
    sq__err(err, err_sz, "%s: sensitivity.parameters: name 1 to %d real-valued keys", path, MAXK);
    goto fail;
  }
  s->k = k;
  for (int i = 0; i < k; i++) {
    if (strlen(items[i]) >= sizeof s->param[i] || !sq_run_key_is_real(run, items[i])) {
      char hint[300] = ""; /* the nearest key, as the sweep's and the run file's messages give */
      if (strlen(items[i]) < sizeof s->param[i]) sq__run_key_hint(run, items[i], hint, sizeof hint);
      sq__err(err, err_sz, "%s: sensitivity.parameters: '%.96s' is not a real-valued key of the %s kind (%s)",
              path, items[i], sq_run_kind(run), hint[0] ? hint : "squama run --keys");
      goto fail;
    }
    snprintf(s->param[i], sizeof s->param[i], "%s", items[i]);
    for (int j = 0; j < i; j++)
      if (!strcmp(s->param[i], s->param[j])) {
        sq__err(err, err_sz, "%s: sensitivity.parameters: %s is given twice", path, s->param[i]);
        goto fail;
      }
  }
  if (c.nlo != k || c.nhi != k) {
    sq__err(err, err_sz, "%s: sensitivity: lower and upper need %d values each (one per parameter), not %d and %d",
            path, k, c.nlo, c.nhi);
    goto fail;
  }
  for (int i = 0; i < k; i++)
    if (!(s->lo[i] < s->hi[i])) {
      sq__err(err, err_sz, "%s: sensitivity: %s: lower %g must be below upper %g", path, s->param[i],
              s->lo[i], s->hi[i]);
      goto fail;
    }
  if (s->n * (long)(k + 2) > MAX_RUNS) {
    sq__err(err, err_sz, "%s: sensitivity: %ld x %d runs is more than a million", path, s->n, k + 2);
    goto fail;
  }
  s->unit = malloc(sizeof(double) * (size_t)s->n * (size_t)(k + 2) * (size_t)k);
  if (!s->unit) {
    st = SQ_ERR_NOMEM;
    goto fail;
  }
  if ((st = sq_sobol_design(k, s->n, s->unit, err, err_sz)) != SQ_OK) goto fail;
  if ((st = sq_sensitivity_check(s, run, path, err, err_sz)) != SQ_OK) goto fail;
  *out = s;
  *base = run;
  return SQ_OK;
fail:
  sq_sensitivity_free(s);
  sq_run_free(run);
  return st;
}

int sq_sensitivity_params(const sqSensitivity *s) { return s->k; }
const char *sq_sensitivity_param(const sqSensitivity *s, int i) {
  return i >= 0 && i < s->k ? s->param[i] : "";
}
long sq_sensitivity_samples(const sqSensitivity *s) { return s->n; }

sqSweep *sq_sensitivity_points(const sqSensitivity *s) {
  long np = s->n * (s->k + 2);
  double *v = malloc(sizeof *v * (size_t)np * (size_t)s->k);
  if (!v) return NULL;
  for (long p = 0; p < np; p++) design_point(s, p, v + (size_t)p * (size_t)s->k);
  sqSweep *sw = sq__sweep_list(s->k, (const char (*)[96])s->param, np, v);
  free(v);
  return sw;
}

char *sq_sensitivity_to_ini(const sqSensitivity *s) {
  char *buf = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&buf, &n);
  if (!m) return NULL;
  fprintf(m, "\n[sensitivity]\nparameters = ");
  for (int i = 0; i < s->k; i++) fprintf(m, "%s%s", i ? ", " : "", s->param[i]);
  const double *b[2] = {s->lo, s->hi};
  for (int w = 0; w < 2; w++) {
    fprintf(m, "\n%s =", w ? "upper" : "lower");
    for (int i = 0; i < s->k; i++) {
      char t[40];
      sq__format_exact(t, sizeof t, b[w][i]);
      fprintf(m, "%s %s", i ? "," : "", t);
    }
  }
  char t[40];
  sq__format_exact(t, sizeof t, s->conf);
  fprintf(m, "\nsamples = %ld\nbootstrap = %d\nconfidence = %s\n", s->n, s->nboot, t);
  if (fclose(m) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

static const char *const sens_outputs[] = {"max_horizontal_disp_mm", "peak_F_N", "engaged"};

int sq_sensitivity_outputs(const sqRun *base, const char **names, int max) {
  const char *const *cols;
  int nc = sq_run_columns(base, SQ_SHOW_SWEEP, &cols), n = 0;
  for (int o = 0; o < 3; o++)
    for (int i = 0; i < nc; i++)
      if (!strcmp(cols[i], sens_outputs[o]) && n < max) names[n++] = sens_outputs[o];
  return n;
}

/* Output `name` of a row as a number: empty or non-numeric cells NaN,
 * true/false 1/0, and NaN for a point that failed. */
static double row_value(const sqSweep *sw, const sqRun *base, const char *row, int field) {
  char buf[128];
  int status = sq_sweep_dims(sw) + 1;
  if (!sq__row_field(row, status, buf, sizeof buf) || strcmp(buf, "ok") != 0) return NAN;
  if (!sq__row_field(row, field, buf, sizeof buf)) return NAN;
  (void)base;
  if (!strcmp(buf, "true")) return 1;
  if (!strcmp(buf, "false")) return 0;
  double x;
  return sq_parse_number(buf, &x) ? x : NAN;
}

sqStatus sq_sensitivity_analyse(const sqSensitivity *s, const sqSweep *points, const sqRun *base,
                                const char *const *rows, const char *output, sqSobolIndex *out,
                                sqSensitivityStats *stats, char *err, size_t err_sz) {
  int field = sq__sweep_field(points, base, output);
  if (field < 0) {
    sq__err(err, err_sz, "a %s run has no %s", sq_run_kind(base), output);
    return SQ_ERR_INPUT;
  }
  long np = s->n * (s->k + 2);
  if (sq_sweep_points(points) != np) {
    sq__err(err, err_sz, "the points are not the design's (%ld, not %ld)", sq_sweep_points(points), np);
    return SQ_ERR_INPUT;
  }
  double *y = malloc(sizeof *y * (size_t)np);
  if (!y) return SQ_ERR_NOMEM;
  memset(stats, 0, sizeof *stats);
  stats->min = INFINITY;
  stats->max = -INFINITY;
  double sum = 0;
  long nf = 0;
  for (long p = 0; p < np; p++) {
    y[p] = row_value(points, base, rows[p], field);
    if (isfinite(y[p])) {
      nf++;
      sum += y[p];
      if (y[p] < stats->min) stats->min = y[p];
      if (y[p] > stats->max) stats->max = y[p];
    }
  }
  stats->runs = np;
  stats->finite = nf;
  stats->mean = nf ? sum / (double)nf : NAN;
  if (!nf) stats->min = stats->max = NAN;
  sqStatus st = sq_sobol_indices(s->k, s->n, y, s->nboot, s->conf, out, &stats->used, err, err_sz);
  free(y);
  return st;
}
