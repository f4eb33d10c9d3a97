/*
 * scenario_cantilever.c: the validation of paper 3.6 (Fig. 3a).
 *
 * An initially vertical pillar clamped at its base carries a dead
 * horizontal tip load P.  Four answers are computed independently:
 *   dynamic          the pillar, from rest, with the load raised smoothly,
 *                    integrated (RK4 by default) until it is at rest;
 *   discrete_static  the same chain's nonlinear static equilibrium, solved
 *                    directly (statics.c);
 *   euler_bernoulli  linear small-deflection beam theory;
 *   elastica         the exact large-deflection solution (elastica.c).
 * The pillar base spring follows the zero-slope rule for any n.
 */
#include "core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const cant_names[] = {"dynamic", "discrete_static", "euler_bernoulli",
                                         "elastica"};

const char *sq_cantilever_model_name(sqCantileverModel k) {
  return (k >= 0 && k < SQ_CANT_MODEL_COUNT) ? cant_names[k] : "unknown";
}

sqCantileverDef sq_default_cantilever_def(void) {
  sqCantileverDef d;
  memset(&d, 0, sizeof d);
  d.load_N = 0.01;
  d.segments = 8;
  d.integrator = sq_default_integrator_def();
  d.integrator.dt_s = 0.0; /* choose from the highest natural frequency */
  d.relax_tol_rel = 1e-9;
  d.t_max_s = 1.0;
  d.load_ramp_s = 2e-3;
  d.max_steps = SQ_RUN_DEFAULT_MAX_STEPS;
  d.interrupt = NULL;
  return d;
}

static void record_nodes(const sqModel *m, const sqState *s, int n, double *nx, double *ny) {
  for (int i = 0; i <= n; i++) sq_state_node(m, s, 0, i, &nx[i], &ny[i]);
}

/* The dynamic relaxation, driven (sq_drive) until the chain is at rest:
 * when the largest rate would move it by less than relax_tol_rel rad over
 * one period of its slowest mode, checked once a period after the ramp and
 * five periods more. */
static sqStatus relax(const sqModel *m, sqState *s, const sqCantileverDef *def, double *dt_used,
                      sqStats *stats, char *err, size_t err_sz) {
  double wmax, wmin;
  sqStatus st = sq_model_max_frequency(m, &wmax);
  if (st == SQ_OK) st = sq_model_min_frequency(m, &wmin);
  if (st != SQ_OK) {
    sq__err(err, err_sz, "cantilever: eigen-analysis of the pillar failed");
    return st;
  }
  sqDriveDef dd = sq_default_drive_def();
  dd.integrator = def->integrator;
  /* RK4 is stable for w*dt < 2.78; 1.0 leaves room for the stiffening of
   * a bent chain and keeps the highest mode well resolved. */
  if (!(dd.integrator.dt_s > 0.0)) dd.integrator.dt_s = 1.0 / wmax;
  *dt_used = dd.integrator.dt_s;
  double chunk = 2.0 * SQ_PI / wmin; /* one slowest period */
  dd.t_end_s = def->t_max_s;
  dd.output_interval_s = dd.frame_interval_s = chunk;
  dd.exact_outputs = 1;
  dd.rest_rate_rad_s = def->relax_tol_rel * wmin;
  dd.rest_after_s = def->load_ramp_s + 5.0 * chunk;
  dd.max_steps = def->max_steps;
  sqDriveResult dr = {.engagements = NULL}; /* sq_drive fills the rest */
  sqDriveCallbacks cb = {.interrupt = def->interrupt};
  st = sq_drive(m, s, &dd, &cb, &dr, err, err_sz);
  *stats = dr.stats;
  if (st == SQ_ERR_INTERRUPTED) {
    sq__err(err, err_sz, "cantilever: interrupted at t = %.6g s of the relaxation", sq_state_time_s(s));
  } else if (st == SQ_ERR_BUDGET) {
    sq__err(err, err_sz,
            "cantilever: not at rest after %.3g steps of %.3g s (t = %.3g s), the step budget: a "
            "larger step (--dt-s; the default is stable), or a larger sqCantileverDef.max_steps",
            def->max_steps, dd.integrator.dt_s, sq_state_time_s(s));
  } else if (st != SQ_OK) {
    sq__err(err, err_sz, "cantilever: dynamic run failed at t = %.6g s: %s (try a smaller --dt-s)",
            dr.fail_t_s, sq_status_message(st));
  } else if (strcmp(dr.end_reason, "at_rest") != 0) {
    sq__err(err, err_sz,
            "cantilever: not at rest after %.3g s (a rate above %.3g rad/s); raise t_max or "
            "relax_tol_rel",
            sq_state_time_s(s), dd.rest_rate_rad_s);
    st = SQ_ERR_BUDGET;
  }
  return st;
}

/* The result and its curves in one block (released with sq_free). */
static sqCantileverResult *result_new(int nodes) {
  size_t per = 2 * (size_t)nodes + 2 * SQ_CANT_DENSE_POINTS;
  sqCantileverResult *r =
      calloc(1, sizeof *r + sizeof(double) * per * SQ_CANT_MODEL_COUNT);
  if (!r) return NULL;
  double *p = (double *)(r + 1);
  r->nodes = nodes;
  for (int k = 0; k < SQ_CANT_MODEL_COUNT; k++) {
    sqCantileverCurve *c = &r->model[k];
    c->node_x_mm = p;
    c->node_y_mm = p + nodes;
    c->dense_x_mm = p + 2 * nodes;
    c->dense_y_mm = c->dense_x_mm + SQ_CANT_DENSE_POINTS;
    p += per;
  }
  return r;
}

sqStatus sq_cantilever_run(const sqCantileverDef *def, sqCantileverResult **out, char *err,
                           size_t err_sz) {
  *out = NULL;
  /* 0 is the unloaded pillar; 1e-9 to 100 N the range the cantilever keeps
   * (the elastica itself solves any load to P L^2/EI = 276, docs/model.md) */
  if (!isfinite(def->load_N) || fabs(def->load_N) > 100.0 ||
      (def->load_N != 0.0 && fabs(def->load_N) < 1e-9)) {
    sq__err(err, err_sz, "cantilever: load = %g N: must be 0 or 1e-9 <= |P| <= 100 N", def->load_N);
    return SQ_ERR_INPUT;
  }
  if (!(def->max_steps >= 0.0)) {
    sq__err(err, err_sz, "cantilever: max_steps = %g: must be >= 0 (0: no budget)", def->max_steps);
    return SQ_ERR_INPUT;
  }
  if (!(def->relax_tol_rel > 0.0) || !(def->t_max_s > 0.0) || !(def->load_ramp_s >= 0.0)) {
    sq__err(err, err_sz,
            "cantilever: relax_tol_rel %g and t_max %g s must be > 0, load_ramp %g s >= 0",
            def->relax_tol_rel, def->t_max_s, def->load_ramp_s);
    return SQ_ERR_INPUT;
  }
  sqBodyDef pillar;
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  sqStatus st = sq_pillar_def(&pillar, seg, def->segments, 0.0, err, err_sz);
  if (st != SQ_OK) return st;
  int n = def->segments;
  double L = 0.0;
  for (int j = 0; j < n; j++) L += pillar.segments[j].length_mm;
  double b = pillar.segments[0].width_mm, t = pillar.segments[0].thickness_mm;
  double EI = pillar.youngs_modulus_MPa * b * t * t * t / 12.0;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &pillar;
  sqLoadDef tip_load = {0, n, pillar.segments[n - 1].length_mm, def->load_N, 0.0, def->load_ramp_s};
  w.load_count = 1;
  w.loads = &tip_load;
  sqModel *m = NULL;
  sqState *s = NULL;
  sqCantileverResult *res = result_new(n + 1);
  if (!res) return SQ_ERR_NOMEM;
  *out = res;
  if ((st = sq_model_build(&w, &m, err, err_sz)) != SQ_OK) goto done;
  if ((st = sq_state_new(m, &s)) != SQ_OK) goto done;

  /* dynamic */
  if ((st = relax(m, s, def, &res->dt_s, &res->stats, err, err_sz)) != SQ_OK) goto done;
  res->t_relaxed_s = sq_state_time_s(s);
  record_nodes(m, s, n, res->model[SQ_CANT_DYNAMIC].node_x_mm, res->model[SQ_CANT_DYNAMIC].node_y_mm);

  /* discrete static, from the straight chain */
  sq_state_reset(m, s);
  if ((st = sq_static_solve(m, s, 1e-12 * (fabs(def->load_N) * L + 1e-3), 500)) != SQ_OK) {
    sq__err(err, err_sz, "cantilever: direct static solve failed: %s", sq_status_message(st));
    goto done;
  }
  double *sx = res->model[SQ_CANT_DISCRETE_STATIC].node_x_mm, *sy = res->model[SQ_CANT_DISCRETE_STATIC].node_y_mm;
  record_nodes(m, s, n, sx, sy);
  double ds = L / n;
  res->base_fd_slope = (-3.0 * sx[0] + 4.0 * sx[1] - sx[2]) / (2.0 * ds);
  for (int k = 0; k < 2; k++) {
    int mk = k == 0 ? SQ_CANT_DYNAMIC : SQ_CANT_DISCRETE_STATIC;
    res->model[mk].tip_dx_mm = res->model[mk].node_x_mm[n];
    res->model[mk].tip_dy_mm = res->model[mk].node_y_mm[n] - L;
  }

  /* Euler-Bernoulli */
  res->model[SQ_CANT_EULER_BERNOULLI].tip_dx_mm = sq_euler_bernoulli_x(L, EI, def->load_N, L);
  res->model[SQ_CANT_EULER_BERNOULLI].tip_dy_mm = 0.0;
  for (int i = 0; i <= n; i++) {
    res->model[SQ_CANT_EULER_BERNOULLI].node_y_mm[i] = sy[i];
    res->model[SQ_CANT_EULER_BERNOULLI].node_x_mm[i] = sq_euler_bernoulli_x(L, EI, def->load_N, sy[i]);
  }
  for (int k = 0; k < SQ_CANT_DENSE_POINTS; k++) {
    double y = L * k / (SQ_CANT_DENSE_POINTS - 1);
    res->model[SQ_CANT_EULER_BERNOULLI].dense_y_mm[k] = y;
    res->model[SQ_CANT_EULER_BERNOULLI].dense_x_mm[k] = sq_euler_bernoulli_x(L, EI, def->load_N, y);
  }

  /* elastica */
  sqElasticaTip tip;
  st = sq_elastica(L, EI, def->load_N, SQ_CANT_DENSE_POINTS, res->model[SQ_CANT_ELASTICA].dense_x_mm,
                   res->model[SQ_CANT_ELASTICA].dense_y_mm, &tip);
  if (st != SQ_OK) {
    sq__err(err, err_sz, "cantilever: elastica shooting failed: %s", sq_status_message(st));
    goto done;
  }
  res->model[SQ_CANT_ELASTICA].tip_dx_mm = tip.tip_dx_mm;
  res->model[SQ_CANT_ELASTICA].tip_dy_mm = tip.tip_dy_mm;
  /* the nodes' heights, a discrete node that sits a hair above the
   * elastica's tip height taken at the tip; one solve for all of them */
  double ytop = L + tip.tip_dy_mm;
  for (int i = 0; i <= n; i++) {
    double y = sy[i];
    if (y > ytop) y = ytop;
    if (y < 0.0) y = 0.0;
    res->model[SQ_CANT_ELASTICA].node_y_mm[i] = y;
  }
  st = sq_elastica_x_at_heights(L, EI, def->load_N, n + 1, res->model[SQ_CANT_ELASTICA].node_y_mm,
                                res->model[SQ_CANT_ELASTICA].node_x_mm);
  if (st != SQ_OK) { /* slope past 90 degrees: heights are ambiguous */
    sq__err(err, err_sz, "cantilever: elastica height lookup failed: %s", sq_status_message(st));
    goto done;
  }
  /* the discrete models' dense curves are their nodes */
  for (int mk = 0; mk < 2; mk++)
    for (int k = 0; k < SQ_CANT_DENSE_POINTS; k++) {
      res->model[mk].dense_x_mm[k] = NAN;
      res->model[mk].dense_y_mm[k] = NAN;
    }
  st = SQ_OK;
done:
  sq_state_free(s);
  sq_model_free(m);
  if (st != SQ_OK) {
    sq_free(*out);
    *out = NULL;
  }
  return st;
}
