#define _POSIX_C_SOURCE 200809L /* open_memstream */
/*
 * fit.c: fitting run parameters to measured targets with NLopt's
 * derivative-free methods (paper 3.8, Table 3).
 *
 * The objective is sum_i ((simulated_i - measured_i) / tolerance_i)^2 over
 * the targets, each a number read off a run's summary.  Parameters are
 * scaled to the unit box, so one initial step suits all of them.  A local
 * method runs from several starts that share the evaluation budget: the
 * first at the file's start (or the box's centre), the others at Halton
 * points of the box.  A global method searches the whole box (DIRECT,
 * DIRECT-L and MLSL-LDS are deterministic, CRS2 and ISRES run from a fixed
 * seed), then a
 * local method polishes its best point.  A fit is the same every time it is
 * run.  A run that fails numerically scores 1e12 and the search goes on.
 */
#include "fit.h"

#include <gsl/gsl_qrng.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const algo_names[] = {"sbplx",  "neldermead", "bobyqa", "cobyla", "direct",
                                         "direct_l", "crs2",     "isres",  "mlsl",   NULL};

/* The final state's names for the load-cell measurement (Table 3). */
static const char *const aliases[3][2] = {{"opening_deg", "final_opening_deg"},
                                         {"F_N", "final_F_N"},
                                         {"contact_height_mm", "final_contact_s_mm"}};

static const char *target_value_name(const char *target) {
  for (int i = 0; i < 3; i++)
    if (!strcmp(target, aliases[i][0])) return aliases[i][1];
  return target;
}

double sq_fit_target_value(const char *target, const sqRunResult *r) {
  const sqValue *v = sq_result_find(r, target_value_name(target));
  return v && (v->kind == SQ_VALUE_NUMBER || v->kind == SQ_VALUE_COUNT) ? v->number : NAN;
}

/* --- the [fit] section ------------------------------------------------ */

typedef struct {
  sqFitDef *f;
  int seen[13];
  int nlower, nupper, nstart, nmeasured, ntol;
} FitCtx;

/* A comma list of at most SQ_FIT_MAX numbers into out; the count or -1. */
static int numbers(const char *value, double *out, char *err, size_t err_sz) {
  double v[SQ_FIT_MAX + 1];
  int n = sq_parse_number_list(value, v, SQ_FIT_MAX + 1);
  if (n < 0) {
    sq__err(err, err_sz, "'%.80s' is not a list of at most %d finite numbers", value, SQ_FIT_MAX);
    return -1;
  }
  if (n > SQ_FIT_MAX) {
    sq__err(err, err_sz, "at most %d values", SQ_FIT_MAX);
    return -1;
  }
  memcpy(out, v, sizeof(double) * (size_t)n);
  return n;
}

/* A result value of the run's kind that a fit can match (numbers and
 * counts), by its name or an alias. */
static int is_target(const sqRun *run, const char *name) {
  static const char *const known[] = {"first_contact_t_s", "lost_contact_t_s",
                                      "max_horizontal_disp_mm", "peak_F_N", "min_contact_s_mm",
                                      "final_opening_deg", "final_F_N", "final_W_N",
                                      "final_contact_s_mm",
                                      "steps", "rhs_evals", NULL};
  (void)run; /* every kind of the paper reports the same values */
  const char *v = target_value_name(name);
  for (int i = 0; known[i]; i++)
    if (!strcmp(v, known[i])) return 1;
  return 0;
}

static sqStatus fit_key(void *user, const sqRun *run, const char *key, const char *value,
                        char *err, size_t err_sz) {
  FitCtx *c = user;
  sqFitDef *f = c->f;
  static const char *const keys[] = {"parameters", "lower",     "upper",    "start",
                                     "targets",    "measured",  "tolerance", "algorithm",
                                     "starts",     "xtol_rel",  "max_evals", "local",
                                     "local_evals"};
  int k = -1;
  for (int i = 0; i < 13; i++)
    if (!strcmp(key, keys[i])) k = i;
  if (k < 0) {
    sq__err(err, err_sz,
            "unknown key; the [fit] keys are parameters, lower, upper, start, targets, measured, "
            "tolerance, algorithm, starts, xtol_rel, max_evals, local, local_evals");
    return SQ_ERR_INPUT;
  }
  if (c->seen[k]++) {
    sq__err(err, err_sz, "given twice");
    return SQ_ERR_INPUT;
  }
  char buf[2048], *items[SQ_FIT_MAX];
  int n;
  double x;
  switch (k) {
  case 0:
  case 4:
    if (strlen(value) >= sizeof buf) {
      sq__err(err, err_sz, "value is too long");
      return SQ_ERR_INPUT;
    }
    snprintf(buf, sizeof buf, "%s", value);
    if ((n = sq__split_list(buf, items, SQ_FIT_MAX)) < 0) {
      sq__err(err, err_sz, "at most %d names", SQ_FIT_MAX);
      return SQ_ERR_INPUT;
    }
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < i; j++)
        if (!strcmp(items[i], items[j])) {
          sq__err(err, err_sz, "'%s' is given twice", items[i]);
          return SQ_ERR_INPUT;
        }
      if (k == 0) {
        if (strlen(items[i]) >= sizeof f->param[i] || !sq_run_key_is_real(run, items[i])) {
          char hint[300] = "";
          sq__run_key_hint(run, items[i], hint, sizeof hint);
          sq__err(err, err_sz,
                  "'%s' is not a real-valued run key of kind %s (a fit varies continuous keys: "
                  "%s)",
                  items[i], sq_run_kind(run), hint);
          return SQ_ERR_INPUT;
        }
        snprintf(f->param[i], sizeof f->param[i], "%s", items[i]);
      } else {
        if (strlen(items[i]) >= sizeof f->target[i] || !is_target(run, items[i])) {
          sq__err(err, err_sz,
                  "'%s' is not a target: opening_deg, F_N, contact_height_mm (the final state), "
                  "max_horizontal_disp_mm, peak_F_N, or another numeric result value",
                  items[i]);
          return SQ_ERR_INPUT;
        }
        snprintf(f->target[i], sizeof f->target[i], "%s", items[i]);
      }
    }
    if (k == 0)
      f->nparam = n;
    else
      f->ntarget = n;
    return SQ_OK;
  case 1: n = numbers(value, f->lower, err, err_sz); c->nlower = n; break;
  case 2: n = numbers(value, f->upper, err, err_sz); c->nupper = n; break;
  case 3: n = numbers(value, f->start, err, err_sz); c->nstart = n; f->have_start = 1; break;
  case 5: n = numbers(value, f->measured, err, err_sz); c->nmeasured = n; break;
  case 6: n = numbers(value, f->tolerance, err, err_sz); c->ntol = n; break;
  case 7:
    for (int i = 0; algo_names[i]; i++)
      if (!strcmp(value, algo_names[i])) {
        f->algorithm = i;
        return SQ_OK;
      }
    sq__err(err, err_sz,
            "'%s' is not one of sbplx, neldermead, bobyqa, cobyla (local), direct, direct_l, crs2, "
            "isres, mlsl (global)",
            value);
    return SQ_ERR_INPUT;
  case 11:
    for (int i = 0; i < 4; i++)
      if (!strcmp(value, algo_names[i])) {
        f->local = i;
        return SQ_OK;
      }
    sq__err(err, err_sz, "'%s' is not one of the local methods sbplx, neldermead, bobyqa, cobyla",
            value);
    return SQ_ERR_INPUT;
  default:
    if (!sq_parse_number(value, &x)) {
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
    } else if (k == 10) {
      if (x != floor(x) || x < 1 || x > 1e7) {
        sq__err(err, err_sz, "%s must be a whole number from 1 to 1e7", value);
        return SQ_ERR_INPUT;
      }
      f->max_evals = (int)x;
    } else {
      if (x != floor(x) || x < 0 || x > 1e7) {
        sq__err(err, err_sz, "%s must be a whole number from 0 to 1e7", value);
        return SQ_ERR_INPUT;
      }
      f->local_evals = (int)x;
    }
    return SQ_OK;
  }
  return n < 0 ? SQ_ERR_INPUT : SQ_OK;
}

sqStatus sq_fit_load(const char *path, sqRun **base, sqFitDef *f, char *err, size_t err_sz) {
  *base = NULL;
  memset(f, 0, sizeof *f);
  f->algorithm = 0;
  f->starts = 3;
  f->xtol_rel = 1e-4;
  f->max_evals = 300;
  FitCtx c;
  memset(&c, 0, sizeof c);
  c.f = f;
  sqRun *run = NULL;
  sqStatus st = sq_run_load_with(path, &run, "fit", fit_key, &c, err, err_sz);
  if (st != SQ_OK) return st;
  st = SQ_ERR_INPUT;
  if (f->nparam < 1 || f->ntarget < 1) {
    sq__err(err, err_sz, "%s: [fit]: parameters and targets are required", path);
    goto fail;
  }
  if (c.nlower != f->nparam || c.nupper != f->nparam || (f->have_start && c.nstart != f->nparam)) {
    sq__err(err, err_sz, "%s: [fit]: lower, upper (and start) need one value per parameter (%d)",
            path, f->nparam);
    goto fail;
  }
  if (f->local_evals >= f->max_evals) {
    sq__err(err, err_sz, "%s: [fit]: local_evals = %d must be below max_evals = %d", path,
            f->local_evals, f->max_evals);
    goto fail;
  }
  if (c.nmeasured != f->ntarget) {
    sq__err(err, err_sz, "%s: [fit]: measured needs one value per target (%d)", path, f->ntarget);
    goto fail;
  }
  if (c.ntol == 0) {
    for (int i = 0; i < f->ntarget; i++) f->tolerance[i] = fabs(f->measured[i]) > 0 ? 0.01 * fabs(f->measured[i]) : 1.0;
  } else if (c.ntol != f->ntarget) {
    sq__err(err, err_sz, "%s: [fit]: tolerance needs one value per target (%d)", path, f->ntarget);
    goto fail;
  }
  for (int i = 0; i < f->ntarget; i++)
    if (!(f->tolerance[i] > 0)) {
      sq__err(err, err_sz, "%s: [fit]: tolerance %d = %g must be > 0", path, i + 1, f->tolerance[i]);
      goto fail;
    }
  for (int i = 0; i < f->nparam; i++) {
    if (!(f->lower[i] < f->upper[i])) {
      sq__err(err, err_sz, "%s: [fit]: %s: lower %g must be below upper %g", path, f->param[i],
              f->lower[i], f->upper[i]);
      goto fail;
    }
    if (f->have_start && (f->start[i] < f->lower[i] || f->start[i] > f->upper[i])) {
      sq__err(err, err_sz, "%s: [fit]: %s: start %g is outside [%g, %g]", path, f->param[i],
              f->start[i], f->lower[i], f->upper[i]);
      goto fail;
    }
  }
  /* each bound a valid setting, and the box's corners of every lower and
   * every upper bound valid runs with the file's other keys: bounds that
   * keys bound each other by (an arm below the pillar's top) hold there */
  for (int e = 0; e < 2; e++) {
    sqRun *probe = sq_run_copy(run);
    char msg[512] = "";
    sqStatus ps = probe ? sq_fit_apply(f, e ? f->upper : f->lower, probe, msg, sizeof msg) : SQ_ERR_NOMEM;
    int set = ps == SQ_OK;
    if (set) ps = sq_run_validate(probe, msg, sizeof msg);
    sq_run_free(probe);
    if (ps != SQ_OK) {
      sq__err(err, err_sz, "%s: [fit]: %s%s bound: %s", path, set ? "at every parameter's " : "",
              e ? "upper" : "lower", msg);
      st = ps;
      goto fail;
    }
  }
  *base = run;
  return SQ_OK;
fail:
  sq_run_free(run);
  return st;
}

static void put_numbers(FILE *f, const char *key, const double *v, int n) {
  int col = fprintf(f, "%s =", key);
  for (int i = 0; i < n; i++) {
    char b[40];
    sq__format_exact(b, sizeof b, v[i]);
    sq__ini_item(f, &col, i == 0, b);
  }
  fputc('\n', f);
}

char *sq_fit_to_ini(const sqFitDef *f) {
  char *buf = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&buf, &n);
  if (!m) return NULL;
  int col = fprintf(m, "\n[fit]\nparameters =") - 7;
  for (int i = 0; i < f->nparam; i++) sq__ini_item(m, &col, i == 0, f->param[i]);
  fputc('\n', m);
  put_numbers(m, "lower", f->lower, f->nparam);
  put_numbers(m, "upper", f->upper, f->nparam);
  if (f->have_start) put_numbers(m, "start", f->start, f->nparam);
  col = fprintf(m, "targets =");
  for (int i = 0; i < f->ntarget; i++) sq__ini_item(m, &col, i == 0, f->target[i]);
  fputc('\n', m);
  put_numbers(m, "measured", f->measured, f->ntarget);
  put_numbers(m, "tolerance", f->tolerance, f->ntarget);
  char x[40];
  sq__format_exact(x, sizeof x, f->xtol_rel);
  fprintf(m, "algorithm = %s\nstarts = %d\nxtol_rel = %s\nmax_evals = %d\n",
          algo_names[f->algorithm], f->starts, x, f->max_evals);
  if (f->algorithm >= 4) fprintf(m, "local = %s\nlocal_evals = %d\n", algo_names[f->local], f->local_evals);
  if (fclose(m) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

/* --- the search ------------------------------------------------------- */

/* The NLopt algorithm of each name, in algo_names' order. */
static const nlopt_algorithm algos[] = {NLOPT_LN_SBPLX, NLOPT_LN_NELDERMEAD, NLOPT_LN_BOBYQA,
                                        NLOPT_LN_COBYLA, NLOPT_GN_DIRECT,   NLOPT_GN_DIRECT_L,
                                        NLOPT_GN_CRS2_LM, NLOPT_GN_ISRES,   NLOPT_G_MLSL_LDS};
#define FIT_LOCAL_ALGOS 4
/* the seed of the stochastic global methods (crs2, isres): a fit is the
 * same every time */
#define FIT_SEED 20240601UL

typedef struct {
  const sqFitDef *f;
  sqSearchFn fn;
  void *user;
  volatile int *interrupt;
  sqSearchResult *res;
  nlopt_opt opt; /* the optimiser running (to stop it) */
  int cap;       /* res->evals at which the running search has spent its budget */
} SearchCtx;

static void to_real(const sqFitDef *f, const double *u, double *x) {
  for (int i = 0; i < f->nparam; i++) x[i] = f->lower[i] + u[i] * (f->upper[i] - f->lower[i]);
}

static double search_objective(unsigned n, const double *u, double *grad, void *data) {
  (void)n;
  (void)grad;
  SearchCtx *c = data;
  sqSearchResult *r = c->res;
  if (r->stopped || (c->interrupt && *c->interrupt)) {
    r->stopped = 1;
    nlopt_force_stop(c->opt);
    return HUGE_VAL;
  }
  if (r->evals >= c->cap) { /* NLopt can ask for one more than its maxeval (DIRECT at 1,
                               CRS2 at 300): the budget is the user's, so it is not run */
    nlopt_force_stop(c->opt);
    return HUGE_VAL;
  }
  double x[SQ_FIT_MAX];
  to_real(c->f, u, x);
  double obj = c->fn(c->user, x, r->evals + 1);
  r->evals++;
  if (obj < r->best_f) {
    r->best_f = obj;
    memcpy(r->best_u, u, sizeof(double) * (size_t)c->f->nparam);
  }
  return obj;
}

/* One NLopt run of algorithm a from u (unit box), at most `budget`
 * evaluations, first steps `step`; mlsl's local searches use `local`. */
static sqStatus search_once(SearchCtx *c, int a, double *u, int budget, double step, char *err,
                            size_t err_sz) {
  int n = c->f->nparam;
  double lo[SQ_FIT_MAX], hi[SQ_FIT_MAX], st[SQ_FIT_MAX], val;
  for (int i = 0; i < n; i++) lo[i] = 0.0, hi[i] = 1.0, st[i] = step;
  nlopt_opt opt = nlopt_create(algos[a], (unsigned)n), loc = NULL;
  if (!opt) {
    sq__err(err, err_sz, "NLopt could not create the optimiser");
    return SQ_ERR_NOMEM;
  }
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, search_objective, c);
  nlopt_set_xtol_rel(opt, c->f->xtol_rel);
  nlopt_set_initial_step(opt, st);
  nlopt_set_maxeval(opt, budget);
  if (algos[a] == NLOPT_GN_CRS2_LM || algos[a] == NLOPT_GN_ISRES) nlopt_srand(FIT_SEED);
  if (algos[a] == NLOPT_G_MLSL_LDS) {
    if (!(loc = nlopt_create(algos[c->f->local], (unsigned)n))) {
      nlopt_destroy(opt);
      sq__err(err, err_sz, "NLopt could not create the local optimiser");
      return SQ_ERR_NOMEM;
    }
    nlopt_set_xtol_rel(loc, c->f->xtol_rel);
    nlopt_set_initial_step(loc, st);
    nlopt_set_local_optimizer(opt, loc);
  }
  c->opt = opt;
  c->cap = c->res->evals + budget;
  nlopt_result r = nlopt_optimize(opt, u, &val);
  if (r == NLOPT_FORCED_STOP && !c->res->stopped) r = NLOPT_MAXEVAL_REACHED; /* the cap */
  c->res->nlopt_result = (int)r;
  c->res->starts_done++;
  c->opt = NULL;
  nlopt_destroy(loc);
  nlopt_destroy(opt);
  return SQ_OK;
}

/* A caller's fit, checked as sq_fit_load checks a file's: the box and the
 * search's settings (a struct filled by hand reaches NLopt and the arrays
 * only in range). */
static sqStatus search_check(const sqFitDef *f, char *err, size_t err_sz) {
  if (f->nparam < 1 || f->nparam > SQ_FIT_MAX) {
    sq__err(err, err_sz, "fit: nparam = %d: must be from 1 to %d", f->nparam, SQ_FIT_MAX);
    return SQ_ERR_INPUT;
  }
  for (int i = 0; i < f->nparam; i++) {
    if (!(isfinite(f->lower[i]) && isfinite(f->upper[i]) && f->lower[i] < f->upper[i])) {
      sq__err(err, err_sz, "fit: parameter %d: lower %g must be below upper %g, both finite",
              i + 1, f->lower[i], f->upper[i]);
      return SQ_ERR_INPUT;
    }
    if (f->have_start && !(f->start[i] >= f->lower[i] && f->start[i] <= f->upper[i])) {
      sq__err(err, err_sz, "fit: parameter %d: start %g is outside [%g, %g]", i + 1, f->start[i],
              f->lower[i], f->upper[i]);
      return SQ_ERR_INPUT;
    }
  }
  if (f->algorithm < 0 || f->algorithm > 8 || f->local < 0 || f->local >= FIT_LOCAL_ALGOS) {
    sq__err(err, err_sz,
            "fit: algorithm %d must be from 0 to 8 (sbplx ... mlsl) and local %d from 0 to 3 "
            "(sbplx, neldermead, bobyqa, cobyla)",
            f->algorithm, f->local);
    return SQ_ERR_INPUT;
  }
  if (f->starts < 1 || f->starts > 100 || !(f->xtol_rel > 0.0 && f->xtol_rel <= 1.0) ||
      f->max_evals < 1 || f->max_evals > 10000000 || f->local_evals < 0 ||
      f->local_evals >= f->max_evals) {
    sq__err(err, err_sz,
            "fit: starts %d must be from 1 to 100, xtol_rel %g in (0, 1], max_evals %d from 1 "
            "to 1e7 and local_evals %d from 0 to below max_evals",
            f->starts, f->xtol_rel, f->max_evals, f->local_evals);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

/* The run side of a caller's fit: its keys real-valued keys of base's kind,
 * each once, its targets result values, and (with scored) their
 * measurements and tolerances numbers: an objective may be evaluated before
 * the measurements are known, for its simulated values. */
static sqStatus fit_check(const sqFitDef *f, const sqRun *base, int scored, char *err,
                          size_t err_sz) {
  if (f->nparam < 1 || f->nparam > SQ_FIT_MAX || f->ntarget < 1 || f->ntarget > SQ_FIT_MAX) {
    sq__err(err, err_sz, "fit: nparam = %d and ntarget = %d: each must be from 1 to %d",
            f->nparam, f->ntarget, SQ_FIT_MAX);
    return SQ_ERR_INPUT;
  }
  for (int i = 0; i < f->nparam; i++) {
    if (!memchr(f->param[i], '\0', sizeof f->param[i]) || !sq_run_key_is_real(base, f->param[i])) {
      sq__err(err, err_sz, "fit: parameter %d, '%.*s': not a real-valued run key of kind %s", i + 1,
              (int)sizeof f->param[i], f->param[i], sq_run_kind(base));
      return SQ_ERR_INPUT;
    }
    for (int j = 0; j < i; j++)
      if (!strcmp(f->param[i], f->param[j])) {
        sq__err(err, err_sz, "fit: parameter '%s' is given twice", f->param[i]);
        return SQ_ERR_INPUT;
      }
  }
  for (int t = 0; t < f->ntarget; t++) {
    if (!memchr(f->target[t], '\0', sizeof f->target[t]) || !is_target(base, f->target[t])) {
      sq__err(err, err_sz, "fit: target %d, '%.*s': not a result value a fit can match", t + 1,
              (int)sizeof f->target[t], f->target[t]);
      return SQ_ERR_INPUT;
    }
    if (scored &&
        (!isfinite(f->measured[t]) || !(isfinite(f->tolerance[t]) && f->tolerance[t] > 0.0))) {
      sq__err(err, err_sz, "fit: target %s: measured %g must be finite and tolerance %g > 0",
              f->target[t], f->measured[t], f->tolerance[t]);
      return SQ_ERR_INPUT;
    }
  }
  return SQ_OK;
}

sqStatus sq__search(const sqFitDef *f, sqSearchFn fn, void *user, volatile int *interrupt,
                    sqSearchResult *res, char *err, size_t err_sz) {
  memset(res, 0, sizeof *res);
  res->best_f = HUGE_VAL;
  sqStatus chk = search_check(f, err, err_sz);
  if (chk != SQ_OK) return chk;
  int n = f->nparam;
  SearchCtx c = {f, fn, user, interrupt, res, NULL, 0};
  double u[SQ_FIT_MAX];
  for (int i = 0; i < n; i++)
    u[i] = f->have_start ? (f->start[i] - f->lower[i]) / (f->upper[i] - f->lower[i]) : 0.5;
  sqStatus st = SQ_OK;
  if (f->algorithm >= FIT_LOCAL_ALGOS) { /* the box, then a polish of the best point */
    int polish = f->local_evals < f->max_evals ? f->local_evals : f->max_evals - 1;
    st = search_once(&c, f->algorithm, u, f->max_evals - polish, 0.1, err, err_sz);
    if (st == SQ_OK && polish > 0 && !res->stopped && isfinite(res->best_f) &&
        res->evals < f->max_evals) {
      memcpy(u, res->best_u, sizeof(double) * (size_t)n);
      st = search_once(&c, f->local, u, f->max_evals - res->evals, 0.02, err, err_sz);
    }
  } else { /* several starts: the file's (or the centre), then Halton points of the box (GSL) */
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_halton, (unsigned)n);
    if (!q) {
      sq__err(err, err_sz, "out of memory for the Halton sequence");
      return SQ_ERR_NOMEM;
    }
    int per = f->max_evals / f->starts;
    if (per < 2 * n + 2) per = 2 * n + 2;
    double h0[SQ_FIT_MAX];
    if (!f->have_start) /* the sequence's first point is the centre, the first start already */
      gsl_qrng_get(q, h0);
    for (int s = 0; s < f->starts && res->evals < f->max_evals && !res->stopped && st == SQ_OK;
         s++) {
      double h[SQ_FIT_MAX];
      if (s > 0) {
        gsl_qrng_get(q, h);
        for (int i = 0; i < n; i++) u[i] = 0.1 + 0.8 * h[i];
      }
      int left = f->max_evals - res->evals;
      st = search_once(&c, f->algorithm, u, per < left ? per : left, 0.1, err, err_sz);
    }
    gsl_qrng_free(q);
  }
  to_real(f, res->best_u, res->best_x);
  return st;
}

/* --- fitting a run ---------------------------------------------------- */

typedef struct {
  const sqFitDef *f;
  const sqRun *base;
  sqFitResult *res;
  sqFitProgress progress;
  void *user;
  int have_best; /* an evaluation is recorded as the best (even one whose objective overflowed) */
} FitRunCtx;

sqStatus sq_fit_apply(const sqFitDef *f, const double *x, sqRun *run, char *err, size_t err_sz) {
  if (f->nparam < 1 || f->nparam > SQ_FIT_MAX) {
    sq__err(err, err_sz, "fit: nparam = %d: must be from 1 to %d", f->nparam, SQ_FIT_MAX);
    return SQ_ERR_INPUT;
  }
  for (int i = 0; i < f->nparam; i++) {
    if (!memchr(f->param[i], '\0', sizeof f->param[i])) {
      sq__err(err, err_sz, "fit: parameter %d: its name has no end within %d bytes", i + 1,
              (int)sizeof f->param[i]);
      return SQ_ERR_INPUT;
    }
    char v[40];
    snprintf(v, sizeof v, "%.17g", x[i]);
    sqStatus st = sq_run_set(run, f->param[i], v, err, err_sz);
    if (st != SQ_OK) return st;
  }
  return SQ_OK;
}

double sq_fit_objective(const sqFitDef *f, const sqRun *base, const double *x, double *sim,
                        sqRunResult *res, sqStatus *st) {
  char err[512];
  memset(res, 0, sizeof *res);
  if ((*st = fit_check(f, base, 0, err, sizeof err)) != SQ_OK) return HUGE_VAL;
  sqRun *d = sq_run_copy(base);
  *st = d ? sq_fit_apply(f, x, d, err, sizeof err) : SQ_ERR_NOMEM;
  if (*st == SQ_OK) *st = sq_run_execute(d, NULL, res, err, sizeof err);
  sq_run_free(d);
  double obj = 0.0;
  for (int t = 0; t < f->ntarget; t++) {
    sim[t] = *st == SQ_OK ? sq_fit_target_value(f->target[t], res) : NAN;
    double r = (sim[t] - f->measured[t]) / f->tolerance[t];
    obj += isfinite(r) ? r * r : 1e12;
  }
  return obj;
}

static double fit_eval(void *user, const double *x, int eval) {
  FitRunCtx *c = user;
  sqFitResult *r = c->res;
  double sim[SQ_FIT_MAX];
  sqRunResult run;
  sqStatus st;
  double obj = sq_fit_objective(c->f, c->base, x, sim, &run, &st);
  r->evals = eval;
  if (st != SQ_OK) r->failed_evals++;
  if (!c->have_best || obj < r->objective) {
    c->have_best = 1;
    r->objective = obj;
    memcpy(r->x, x, sizeof(double) * SQ_FIT_MAX);
    memcpy(r->simulated, sim, sizeof sim);
    r->best = run;
  }
  if (c->progress) c->progress(c->user, eval, c->f->max_evals, obj, r->objective, x);
  return obj;
}

sqStatus sq_fit_run(const sqFitDef *f, const sqRun *base, sqFitProgress progress, void *user,
                    volatile int *interrupt, sqFitResult *res, char *err, size_t err_sz) {
  memset(res, 0, sizeof *res);
  res->objective = HUGE_VAL;
  sqStatus chk = fit_check(f, base, 1, err, err_sz);
  if (chk != SQ_OK) return chk;
  FitRunCtx c = {f, base, res, progress, user, 0};
  sqSearchResult sr;
  sqStatus st = sq__search(f, fit_eval, &c, interrupt, &sr, err, err_sz);
  res->evals = sr.evals;
  res->starts_done = sr.starts_done;
  res->nlopt_result = sr.nlopt_result;
  res->interrupted = sr.stopped;
  if (st != SQ_OK) return st;
  if (res->interrupted) return SQ_ERR_INTERRUPTED;
  if (res->evals > 0 && res->failed_evals == res->evals) {
    sq__err(err, err_sz, "every run of the fit failed; see the run's own messages (squama run)");
    return SQ_ERR_NO_CONVERGENCE;
  }
  if (!isfinite(res->objective) || res->objective >= 1e12) {
    /* the runs ran, but none came near: a target with no value in them
     * (scored 1e12), or residuals of 1e6 tolerances and more */
    int none = -1;
    for (int t = 0; t < f->ntarget && none < 0; t++)
      if (!isfinite(res->simulated[t])) none = t;
    if (res->best.status != SQ_OK)
      sq__err(err, err_sz,
              "no usable fit: the best objective, %.3g, is a failed run's (%s; %d of %d runs "
              "failed) and the runs that ran scored worse (residuals of a million tolerances "
              "or more); check measured and tolerance",
              res->objective, sq_status_name(res->best.status), res->failed_evals, res->evals);
    else if (none >= 0)
      sq__err(err, err_sz,
              "no usable fit: %s has no value in the best run (%d of %d runs failed); is it a "
              "result of this kind of run, and does it apply here (e.g. lost_contact_t_s of a "
              "scale that never lets go)?",
              f->target[none], res->failed_evals, res->evals);
    else
      sq__err(err, err_sz,
              "no usable fit: the best objective, %.3g, is 1e12 or more (%d of %d runs failed): "
              "the residuals are a million tolerances or more; check measured and tolerance",
              res->objective, res->failed_evals, res->evals);
    return SQ_ERR_NO_CONVERGENCE;
  }
  return SQ_OK;
}
