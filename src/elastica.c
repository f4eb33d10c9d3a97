/*
 * elastica.c: reference solutions for a uniform clamped cantilever under a
 * dead tip force P normal to its undeformed axis (paper 3.6, Fig. 3a).
 *
 * Exact large deflection (the elastica): with alpha(s) the slope from the
 * undeformed axis at arc length s, x along the load and y along the axis,
 *     EI alpha'' = -P cos(alpha),  x' = sin(alpha),  y' = cos(alpha),
 *     alpha(0) = 0 (clamped),      alpha'(L) = 0 (no moment at the tip).
 * Solved by shooting on kappa0 = alpha'(0) in [0, PL/EI] (bracketed: the
 * residual alpha'(L) is < 0 at 0 and >= 0 at PL/EI) with Brent's method,
 * each shot integrated by GSL's rk8pd at tight tolerance.  Independent of
 * the discrete chain: nothing here uses segments or springs.
 *
 * Linear Euler-Bernoulli: x(y) = P y^2 (3L - y) / (6 EI), no shortening.
 */
#include "core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <math.h>

typedef struct {
  double L, EI, P;
} Beam;

static int ela_rhs(double s, const double u[], double du[], void *params) {
  (void)s;
  const Beam *b = params;
  du[0] = u[1];
  du[1] = -(b->P / b->EI) * cos(u[0]);
  du[2] = sin(u[0]);
  du[3] = cos(u[0]);
  return GSL_SUCCESS;
}

/* Integrate from the base with alpha'(0) = kappa0 to arc length s_end. */
static int shoot(const Beam *b, double kappa0, double s_end, double u[4]) {
  gsl_odeiv2_system sys = {ela_rhs, NULL, 4, (void *)b};
  gsl_odeiv2_driver *d =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4 * b->L, 1e-14, 1e-13);
  if (!d) return GSL_ENOMEM;
  u[0] = 0.0;
  u[1] = kappa0;
  u[2] = 0.0;
  u[3] = 0.0;
  double s = 0.0;
  int g = s_end > 0.0 ? gsl_odeiv2_driver_apply(d, &s, s_end, u) : GSL_SUCCESS;
  gsl_odeiv2_driver_free(d);
  return g;
}

typedef struct {
  const Beam *b;
  int fail;
} ShotCtx;

static double tip_moment(double kappa0, void *params) {
  ShotCtx *c = params;
  double u[4];
  if (shoot(c->b, kappa0, c->b->L, u) != GSL_SUCCESS) c->fail = 1;
  return u[1];
}

static sqStatus solve_kappa0(const Beam *b, double *kappa0) {
  if (b->P == 0.0) {
    *kappa0 = 0.0;
    return SQ_OK;
  }
  double sign = b->P > 0.0 ? 1.0 : -1.0;
  Beam bb = *b;
  bb.P = fabs(b->P); /* mirror symmetry */
  ShotCtx ctx = {&bb, 0};
  gsl_function F = {tip_moment, &ctx};
  gsl_root_fsolver *r = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!r) return SQ_ERR_NOMEM;
  double hi = bb.P * bb.L / bb.EI;
  sqStatus st = SQ_ERR_NO_CONVERGENCE;
  if (gsl_root_fsolver_set(r, &F, 0.0, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_root_fsolver_iterate(r) != GSL_SUCCESS) break;
      double lo = gsl_root_fsolver_x_lower(r), up = gsl_root_fsolver_x_upper(r);
      if (gsl_root_test_interval(lo, up, 0.0, 1e-14) == GSL_SUCCESS) {
        st = SQ_OK;
        break;
      }
    }
  }
  *kappa0 = sign * gsl_root_fsolver_root(r);
  gsl_root_fsolver_free(r);
  if (ctx.fail) st = SQ_ERR_SOLVE;
  if (st == SQ_OK) {
    /* the clamped beam's slope rises from 0 and stays at most 90 deg; a
     * root whose shot swings past that (the bracket [0, PL/EI] holds such
     * roots too at large loads: 30 N on the paper's pillar) is not the
     * beam's, and is refused rather than returned */
    double u[4];
    if (shoot(&bb, fabs(*kappa0), bb.L, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
    if (!(u[0] >= 0.0 && u[0] <= 0.5 * SQ_PI + 1e-9 && u[2] > 0.0)) st = SQ_ERR_NO_CONVERGENCE;
  }
  return st;
}

static sqStatus check(double L, double EI, double P) {
  sq__gsl_quiet(); /* a public entry: GSL's statuses are checked here, not aborted on */
  if (!(L > 0.0) || !(EI > 0.0) || !isfinite(L) || !isfinite(EI) || !isfinite(P))
    return SQ_ERR_INPUT;
  return SQ_OK;
}

sqStatus sq_elastica(double L, double EI, double P, int n_points, double *x, double *y,
                     sqElasticaTip *tip) {
  sqStatus st = check(L, EI, P);
  if (st != SQ_OK) return st;
  Beam b = {L, EI, P};
  double k0;
  if ((st = solve_kappa0(&b, &k0)) != SQ_OK) return st;
  double u[4];
  for (int i = 0; i < n_points; i++) {
    double s = n_points > 1 ? L * i / (n_points - 1) : L;
    if (shoot(&b, k0, s, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
    x[i] = u[2];
    y[i] = u[3];
  }
  if (shoot(&b, k0, L, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
  if (tip) {
    tip->tip_dx_mm = u[2];
    tip->tip_dy_mm = u[3] - L;
    tip->tip_angle_rad = u[0];
  }
  return SQ_OK;
}

typedef struct {
  const Beam *b;
  double k0, y;
  int fail;
} HeightCtx;

static double height_residual(double s, void *params) {
  HeightCtx *c = params;
  double u[4];
  if (shoot(c->b, c->k0, s, u) != GSL_SUCCESS) c->fail = 1;
  return u[3] - c->y;
}

sqStatus sq_elastica_x_at_height(double L, double EI, double P, double y, double *x) {
  sqStatus st = check(L, EI, P);
  if (st != SQ_OK) return st;
  Beam b = {L, EI, P};
  double k0, u[4];
  if ((st = solve_kappa0(&b, &k0)) != SQ_OK) return st;
  if (shoot(&b, k0, L, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
  /* y(s) is monotone while the slope stays below 90 degrees */
  if (fabs(u[0]) >= 0.5 * SQ_PI || y < 0.0 || y > u[3]) return SQ_ERR_INPUT;
  if (y == 0.0) {
    *x = 0.0;
    return SQ_OK;
  }
  HeightCtx ctx = {&b, k0, y, 0};
  gsl_function F = {height_residual, &ctx};
  gsl_root_fsolver *r = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!r) return SQ_ERR_NOMEM;
  st = SQ_ERR_NO_CONVERGENCE;
  double hi = L;
  if (height_residual(hi, &ctx) == 0.0) {
    st = SQ_OK;
  } else if (gsl_root_fsolver_set(r, &F, 0.0, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_root_fsolver_iterate(r) != GSL_SUCCESS) break;
      double lo = gsl_root_fsolver_x_lower(r), up = gsl_root_fsolver_x_upper(r);
      if (gsl_root_test_interval(lo, up, 0.0, 1e-14) == GSL_SUCCESS) {
        hi = gsl_root_fsolver_root(r);
        st = SQ_OK;
        break;
      }
    }
  }
  gsl_root_fsolver_free(r);
  if (st == SQ_OK) {
    if (shoot(&b, k0, hi, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
    *x = u[2];
  }
  if (ctx.fail) st = SQ_ERR_SOLVE;
  return st;
}

double sq_euler_bernoulli_x(double L, double EI, double P, double y) {
  return P * y * y * (3.0 * L - y) / (6.0 * EI);
}
