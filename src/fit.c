/*
 * fit.c: fitting run parameters to measured targets with NLopt's
 * derivative-free local methods (paper 3.8, Table 3).
 *
 * The objective is sum_i ((simulated_i - measured_i) / tolerance_i)^2 over
 * the targets, each a number read off a run's summary.  Parameters are
 * scaled to the unit box, so one initial step suits all of them.  Several
 * starts share the evaluation budget: the first at the file's start (or the
 * box's centre), the others at Halton points of the box, so a fit is the
 * same every time it is run.  A run that fails numerically scores 1e12 and
 * the search goes on.
 */
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const target_names[SQ_TARGET_COUNT] = {
    "opening_deg", "F_N", "contact_height_mm", "max_horizontal_disp_mm", "peak_F_N"};
static const char *const target_units[SQ_TARGET_COUNT] = {"deg", "N", "mm", "mm", "N"};
static const char *const algo_names[] = {"sbplx", "neldermead", "bobyqa", "cobyla", NULL};

const char *sq_fit_target_name(int t) { return t >= 0 && t < SQ_TARGET_COUNT ? target_names[t] : "?"; }
const char *sq_fit_target_unit(int t) { return t >= 0 && t < SQ_TARGET_COUNT ? target_units[t] : ""; }

double sq_fit_target_value(int t, const sqRunSummary *s) {
  switch (t) {
  case SQ_TARGET_OPENING_DEG: return s->final_opening_deg;
  case SQ_TARGET_F_N: return s->final_F_N;
  case SQ_TARGET_CONTACT_HEIGHT_MM: return s->final_contact_s_mm;
  case SQ_TARGET_MAX_DISP_MM: return s->max_horizontal_disp_mm;
  case SQ_TARGET_PEAK_F_N: return s->peak_F_N;
  default: return NAN;
  }
}

/* --- the [fit] section ------------------------------------------------ */

typedef struct {
  sqFitDef *f;
  int seen[11];
  int nlower, nupper, nstart, nmeasured, ntol;
} FitCtx;

/* Split a comma list into trimmed items in place. */
static int split_list(char *s, char **items, int max) {
  int n = 0;
  char *p = s;
  while (n < max) {
    while (isspace((unsigned char)*p)) p++;
    items[n++] = p;
    char *c = strchr(p, ',');
    char *e = c ? c : p + strlen(p);
    while (e > p && isspace((unsigned char)e[-1])) e--;
    *e = '\0';
    if (!c) break;
    p = c + 1;
  }
  return n;
}

static int numbers(const char *value, double *out, int max, char *err, size_t err_sz) {
  char buf[2048], *items[SQ_FIT_MAX + 1];
  if (strlen(value) >= sizeof buf) {
    sq__err(err, err_sz, "value is too long");
    return -1;
  }
  snprintf(buf, sizeof buf, "%s", value);
  int n = split_list(buf, items, SQ_FIT_MAX + 1);
  if (n > max) {
    sq__err(err, err_sz, "at most %d values", max);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    char *e;
    errno = 0;
    out[i] = strtod(items[i], &e);
    if (!*items[i] || *e || errno == ERANGE || !isfinite(out[i])) {
      sq__err(err, err_sz, "value %d, '%s', is not a finite number", i + 1, items[i]);
      return -1;
    }
  }
  return n;
}

static sqStatus fit_key(void *user, const char *key, const char *value, char *err, size_t err_sz) {
  FitCtx *c = user;
  sqFitDef *f = c->f;
  static const char *const keys[] = {"parameters", "lower", "upper", "start", "targets",
                                     "measured", "tolerance", "algorithm", "starts", "xtol_rel",
                                     "max_evals"};
  int k = -1;
  for (int i = 0; i < 11; i++)
    if (!strcmp(key, keys[i])) k = i;
  if (k < 0) {
    sq__err(err, err_sz,
            "unknown key; the [fit] keys are parameters, lower, upper, start, targets, measured, "
            "tolerance, algorithm, starts, xtol_rel, max_evals");
    return SQ_ERR_INPUT;
  }
  if (c->seen[k]++) {
    sq__err(err, err_sz, "given twice");
    return SQ_ERR_INPUT;
  }
  char buf[2048], *items[SQ_FIT_MAX + 1];
  int n;
  double x;
  char *e;
  switch (k) {
  case 0:
  case 4:
    if (strlen(value) >= sizeof buf) {
      sq__err(err, err_sz, "value is too long");
      return SQ_ERR_INPUT;
    }
    snprintf(buf, sizeof buf, "%s", value);
    n = split_list(buf, items, SQ_FIT_MAX + 1);
    if (n > SQ_FIT_MAX) {
      sq__err(err, err_sz, "at most %d names", SQ_FIT_MAX);
      return SQ_ERR_INPUT;
    }
    for (int i = 0; i < n; i++) {
      if (k == 0) {
        sqRunDef probe = sq_default_run_def(SQ_RUN_ENGAGEMENT);
        if (strlen(items[i]) >= sizeof f->param[i] || sq_run_get(&probe, items[i], &x) != SQ_OK) {
          char hint[300] = "";
          sq_run_set(&probe, items[i], "0", hint, sizeof hint);
          sq__err(err, err_sz, "'%s' is not a numeric run key (%s)", items[i],
                  hint[0] ? hint : "see squama run --keys");
          return SQ_ERR_INPUT;
        }
        snprintf(f->param[i], sizeof f->param[i], "%s", items[i]);
      } else {
        int t = -1;
        for (int j = 0; j < SQ_TARGET_COUNT; j++)
          if (!strcmp(items[i], target_names[j])) t = j;
        if (t < 0) {
          sq__err(err, err_sz,
                  "'%s' is not a target: opening_deg, F_N, contact_height_mm, "
                  "max_horizontal_disp_mm or peak_F_N",
                  items[i]);
          return SQ_ERR_INPUT;
        }
        f->target[i] = t;
      }
    }
    if (k == 0)
      f->nparam = n;
    else
      f->ntarget = n;
    return SQ_OK;
  case 1: n = numbers(value, f->lower, SQ_FIT_MAX, err, err_sz); c->nlower = n; break;
  case 2: n = numbers(value, f->upper, SQ_FIT_MAX, err, err_sz); c->nupper = n; break;
  case 3: n = numbers(value, f->start, SQ_FIT_MAX, err, err_sz); c->nstart = n; f->have_start = 1; break;
  case 5: n = numbers(value, f->measured, SQ_FIT_MAX, err, err_sz); c->nmeasured = n; break;
  case 6: n = numbers(value, f->tolerance, SQ_FIT_MAX, err, err_sz); c->ntol = n; break;
  case 7:
    for (int i = 0; algo_names[i]; i++)
      if (!strcmp(value, algo_names[i])) {
        f->algorithm = i;
        return SQ_OK;
      }
    sq__err(err, err_sz, "'%s' is not one of sbplx, neldermead, bobyqa, cobyla", value);
    return SQ_ERR_INPUT;
  default:
    errno = 0;
    x = strtod(value, &e);
    if (!*value || *e || errno || !isfinite(x)) {
      sq__err(err, err_sz, "'%s' is not a finite number", value);
      return SQ_ERR_INPUT;
    }
    if (k == 8) {
      if (x != floor(x) || x < 1 || x > 100) {
        sq__err(err, err_sz, "%s must be a whole number from 1 to 100", value);
        return SQ_ERR_INPUT;
      }
      f->starts = (int)x;
    } else if (k == 9) {
      if (!(x > 0) || x > 1) {
        sq__err(err, err_sz, "%s must be in (0, 1]", value);
        return SQ_ERR_INPUT;
      }
      f->xtol_rel = x;
    } else {
      if (x != floor(x) || x < 1 || x > 1e7) {
        sq__err(err, err_sz, "%s must be a whole number from 1 to 1e7", value);
        return SQ_ERR_INPUT;
      }
      f->max_evals = (int)x;
    }
    return SQ_OK;
  }
  return n < 0 ? SQ_ERR_INPUT : SQ_OK;
}

sqStatus sq_fit_load(const char *path, sqRunDef *base, sqFitDef *f, char *err, size_t err_sz) {
  memset(f, 0, sizeof *f);
  f->algorithm = 0;
  f->starts = 3;
  f->xtol_rel = 1e-4;
  f->max_evals = 300;
  FitCtx c;
  memset(&c, 0, sizeof c);
  c.f = f;
  sqStatus st = sq_run_load_with(path, base, "fit", fit_key, &c, err, err_sz);
  if (st != SQ_OK) return st;
  if (f->nparam < 1 || f->ntarget < 1) {
    sq__err(err, err_sz, "%s: [fit]: parameters and targets are required", path);
    return SQ_ERR_INPUT;
  }
  if (c.nlower != f->nparam || c.nupper != f->nparam || (f->have_start && c.nstart != f->nparam)) {
    sq__err(err, err_sz, "%s: [fit]: lower, upper (and start) need one value per parameter (%d)",
            path, f->nparam);
    return SQ_ERR_INPUT;
  }
  if (c.nmeasured != f->ntarget) {
    sq__err(err, err_sz, "%s: [fit]: measured needs one value per target (%d)", path, f->ntarget);
    return SQ_ERR_INPUT;
  }
  if (c.ntol == 0) {
    for (int i = 0; i < f->ntarget; i++) f->tolerance[i] = fabs(f->measured[i]) > 0 ? 0.01 * fabs(f->measured[i]) : 1.0;
  } else if (c.ntol != f->ntarget) {
    sq__err(err, err_sz, "%s: [fit]: tolerance needs one value per target (%d)", path, f->ntarget);
    return SQ_ERR_INPUT;
  }
  for (int i = 0; i < f->ntarget; i++)
    if (!(f->tolerance[i] > 0)) {
      sq__err(err, err_sz, "%s: [fit]: tolerance %d = %g must be > 0", path, i + 1, f->tolerance[i]);
      return SQ_ERR_INPUT;
    }
  for (int i = 0; i < f->nparam; i++) {
    if (!(f->lower[i] < f->upper[i])) {
      sq__err(err, err_sz, "%s: [fit]: %s: lower %g must be below upper %g", path, f->param[i],
              f->lower[i], f->upper[i]);
      return SQ_ERR_INPUT;
    }
    if (f->have_start && (f->start[i] < f->lower[i] || f->start[i] > f->upper[i])) {
      sq__err(err, err_sz, "%s: [fit]: %s: start %g is outside [%g, %g]", path, f->param[i],
              f->start[i], f->lower[i], f->upper[i]);
      return SQ_ERR_INPUT;
    }
    for (int e = 0; e < 2; e++) { /* both bounds must be valid settings */
      sqRunDef probe = *base;
      char v[40], msg[512];
      snprintf(v, sizeof v, "%.17g", e ? f->upper[i] : f->lower[i]);
      if (sq_run_set(&probe, f->param[i], v, msg, sizeof msg) != SQ_OK) {
        sq__err(err, err_sz, "%s: [fit]: %s bound: %s", path, e ? "upper" : "lower", msg);
        return SQ_ERR_INPUT;
      }
    }
  }
  return SQ_OK;
}

/* --- the search ------------------------------------------------------- */

typedef struct {
  const sqFitDef *f;
  const sqRunDef *base;
  sqFitResult *res;
  sqFitProgress progress;
  void *user;
  int budget;
  volatile int *interrupt;
  nlopt_opt opt;
} Ctx;

static void to_real(const sqFitDef *f, const double *u, double *x) {
  for (int i = 0; i < f->nparam; i++) x[i] = f->lower[i] + u[i] * (f->upper[i] - f->lower[i]);
}

sqStatus sq_fit_apply(const sqFitDef *f, const double *x, sqRunDef *def, char *err, size_t err_sz) {
  for (int i = 0; i < f->nparam; i++) {
    char v[40];
    snprintf(v, sizeof v, "%.17g", x[i]);
    sqStatus st = sq_run_set(def, f->param[i], v, err, err_sz);
    if (st != SQ_OK) return st;
  }
  return SQ_OK;
}

double sq_fit_objective(const sqFitDef *f, const sqRunDef *base, const double *x, double *sim,
                        sqRunSummary *sum, sqStatus *st) {
  sqRunDef d = *base;
  char err[512];
  *st = sq_fit_apply(f, x, &d, err, sizeof err);
  if (*st == SQ_OK) *st = sq_run_execute(&d, NULL, sum, err, sizeof err);
  double obj = 0.0;
  for (int t = 0; t < f->ntarget; t++) {
    sim[t] = *st == SQ_OK ? sq_fit_target_value(f->target[t], sum) : NAN;
    double r = (sim[t] - f->measured[t]) / f->tolerance[t];
    obj += isfinite(r) ? r * r : 1e12;
  }
  return obj;
}

static double objective(unsigned n, const double *u, double *grad, void *data) {
  (void)n;
  (void)grad;
  Ctx *c = data;
  sqFitResult *r = c->res;
  if (c->interrupt && *c->interrupt) {
    r->interrupted = 1;
    nlopt_force_stop(c->opt);
    return HUGE_VAL;
  }
  double x[SQ_FIT_MAX], sim[SQ_FIT_MAX];
  to_real(c->f, u, x);
  sqRunSummary sum;
  sqStatus st;
  double obj = sq_fit_objective(c->f, c->base, x, sim, &sum, &st);
  r->evals++;
  if (st != SQ_OK) r->failed_evals++;
  if (obj < r->objective) {
    r->objective = obj;
    memcpy(r->x, x, sizeof x);
    memcpy(r->simulated, sim, sizeof sim);
    r->best = sum;
  }
  if (c->progress) c->progress(c->user, r->evals, c->budget, obj, r->objective, x);
  return obj;
}

/* Radical inverse in base b: the Halton sequence. */
static double halton(int i, int b) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= b) {
    f /= b;
    r += f * (i % b);
  }
  return r;
}

sqStatus sq_fit_run(const sqFitDef *f, const sqRunDef *base, sqFitProgress progress, void *user,
                    volatile int *interrupt, sqFitResult *res, char *err, size_t err_sz) {
  memset(res, 0, sizeof *res);
  res->objective = HUGE_VAL;
  static const nlopt_algorithm algos[] = {NLOPT_LN_SBPLX, NLOPT_LN_NELDERMEAD, NLOPT_LN_BOBYQA,
                                          NLOPT_LN_COBYLA};
  int n = f->nparam;
  Ctx c = {f, base, res, progress, user, f->max_evals, interrupt, NULL};
  static const int primes[SQ_FIT_MAX] = {2, 3, 5, 7, 11, 13, 17, 19};
  int per = f->max_evals / f->starts;
  if (per < 2 * n + 2) per = 2 * n + 2;
  for (int s = 0; s < f->starts && res->evals < f->max_evals && !res->interrupted; s++) {
    nlopt_opt opt = nlopt_create(algos[f->algorithm], (unsigned)n);
    if (!opt) {
      sq__err(err, err_sz, "NLopt could not create the optimiser");
      return SQ_ERR_NOMEM;
    }
    c.opt = opt;
    double lo[SQ_FIT_MAX], hi[SQ_FIT_MAX], u[SQ_FIT_MAX], step[SQ_FIT_MAX], val;
    for (int i = 0; i < n; i++) {
      lo[i] = 0.0;
      hi[i] = 1.0;
      step[i] = 0.1;
      if (s == 0)
        u[i] = f->have_start ? (f->start[i] - f->lower[i]) / (f->upper[i] - f->lower[i]) : 0.5;
      else
        u[i] = 0.1 + 0.8 * halton(s, primes[i]);
    }
    int left = f->max_evals - res->evals;
    nlopt_set_lower_bounds(opt, lo);
    nlopt_set_upper_bounds(opt, hi);
    nlopt_set_min_objective(opt, objective, &c);
    nlopt_set_xtol_rel(opt, f->xtol_rel);
    nlopt_set_initial_step(opt, step);
    nlopt_set_maxeval(opt, per < left ? per : left);
    nlopt_result r = nlopt_optimize(opt, u, &val);
    res->nlopt_result = (int)r;
    res->starts_done++;
    nlopt_destroy(opt);
  }
  if (res->interrupted) return SQ_ERR_INTERRUPTED;
  if (!isfinite(res->objective) || res->objective >= 1e12) {
    sq__err(err, err_sz, "every run of the fit failed; see the run's own messages (squama run)");
    return SQ_ERR_NO_CONVERGENCE;
  }
  return SQ_OK;
}
