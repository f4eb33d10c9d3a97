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
 * each shot integrated by GSL's rk8pd at tight tolerance.  At large loads
 * that bracket also holds shots that swing past the horizontal; there the
 * beam's own root is bracketed from the first integral's closed form in
 * elliptic integrals (solve_kappa0).  Independent of the discrete chain:
 * nothing here uses segments or springs.
 *
 * Linear Euler-Bernoulli: x(y) = P y^2 (3L - y) / (6 EI), no shortening.
 */
#include "core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_ellint.h>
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

/* Brent's method on F over [lo, hi] to an interval of tol (absolute);
 * SQ_ERR_NO_CONVERGENCE if the bracket holds no sign change or does not
 * close in 200 iterations.  *root is the solver's last estimate. */
static sqStatus brent(gsl_function *F, double lo, double hi, double tol, double *root) {
  gsl_root_fsolver *r = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!r) return SQ_ERR_NOMEM;
  sqStatus st = SQ_ERR_NO_CONVERGENCE;
  if (gsl_root_fsolver_set(r, F, lo, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_root_fsolver_iterate(r) != GSL_SUCCESS) break;
      double a = gsl_root_fsolver_x_lower(r), b = gsl_root_fsolver_x_upper(r);
      if (gsl_root_test_interval(a, b, 0.0, tol) == GSL_SUCCESS) {
        st = SQ_OK;
        break;
      }
    }
  }
  *root = gsl_root_fsolver_root(r);
  gsl_root_fsolver_free(r);
  return st;
}

/* Brent on the shot's tip moment over [lo, hi] */
static sqStatus brent_kappa0(ShotCtx *ctx, double lo, double hi, double *kappa0) {
  gsl_function F = {tip_moment, ctx};
  return brent(&F, lo, hi, 1e-14, kappa0);
}

/* The clamped beam's own root, found from its first integral.  With
 * alpha_L the tip slope, EI alpha'^2 / 2 = P (sin alpha_L - sin alpha), so
 * kappa0 = sqrt(2 P sin(alpha_L) / EI), and the beam's length fixes alpha_L
 * in (0, 90 deg) uniquely and monotonically (Bisshopp & Drucker 1945):
 *     sqrt(P L^2 / EI) = K(k) - F(phi1, k),
 *     k = sqrt((1 + sin alpha_L) / 2),   sin(phi1) = 1 / (sqrt(2) k),
 * with GSL's complete and incomplete elliptic integrals of the first kind.
 * Written in delta = alpha_L / 2: sqrt(2) k = cos(delta) + sin(delta), so
 * sin(phi1) = 1 / (cos(delta) + sin(delta)) is exactly 1 at delta = 0 (no
 * rounding below it at the smallest loads) and k keeps its digits near 1;
 * delta <= pi/4 - 1e-7 reaches P L^2 / EI of about 276, and past it the
 * solve is refused (SQ_ERR_NO_CONVERGENCE). */
typedef struct {
  double target; /* sqrt(P L^2 / EI) */
  int fail;
} EllCtx;

static double ell_residual(double delta, void *params) {
  EllCtx *c = params;
  double cs = cos(delta) + sin(delta), k = cs / sqrt(2.0), s1 = 1.0 / cs;
  if (k > 1.0) k = 1.0;
  if (s1 > 1.0) s1 = 1.0;
  gsl_sf_result K = {0.0, 0.0}, F = {0.0, 0.0};
  if (gsl_sf_ellint_Kcomp_e(k, GSL_PREC_DOUBLE, &K) != GSL_SUCCESS ||
      gsl_sf_ellint_F_e(asin(s1), k, GSL_PREC_DOUBLE, &F) != GSL_SUCCESS)
    c->fail = 1;
  return K.val - F.val - c->target;
}

static sqStatus tip_slope_elliptic(const Beam *b, double *alpha_L) {
  EllCtx c = {sqrt(b->P * b->L * b->L / b->EI), 0};
  gsl_function F = {ell_residual, &c};
  double delta;
  /* the residual rises from -target at delta = 0 (alpha_L = 0) to +inf at
   * delta -> pi/4 (alpha_L -> 90 deg) */
  sqStatus st = brent(&F, 0.0, 0.25 * SQ_PI - 1e-7, 1e-15, &delta);
  *alpha_L = 2.0 * delta;
  return c.fail ? SQ_ERR_SOLVE : st;
}

/* the clamped beam's slope rises from 0 and stays at most 90 deg, its tip
 * moves along the load, and its tip slope is the first integral's alpha_L
 * (a shot that swings past 90 deg and back can end below 90 deg, at
 * another slope: P L^2/EI = 270 does) */
static int physical(const Beam *b, double kappa0, double alpha_L) {
  double u[4];
  if (shoot(b, kappa0, b->L, u) != GSL_SUCCESS) return 0;
  if (!(fabs(u[0] - alpha_L) <= 1e-6)) return 0;
  return u[0] >= 0.0 && u[0] <= 0.5 * SQ_PI + 1e-9 && u[2] > 0.0;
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
  double k0, aL;
  sqStatus st = tip_slope_elliptic(&bb, &aL);
  if (st != SQ_OK) return st; /* past P L^2/EI of about 276: out of reach */
  /* first the whole bracket [0, PL/EI] (the residual is < 0 at 0 and >= 0
   * at PL/EI), which at small loads holds the beam's root only */
  st = brent_kappa0(&ctx, 0.0, bb.P * bb.L / bb.EI, &k0);
  if (st == SQ_ERR_NOMEM) return st;
  if (ctx.fail) return SQ_ERR_SOLVE;
  int ok = st == SQ_OK && physical(&bb, k0, aL);
  if (!ok) {
    /* past about P L^2 / EI = 6 the bracket holds shots that swing past
     * the horizontal too, and Brent may land on one: bracket the beam's
     * own root instead, from the first integral's kappa0, widening until
     * the shot's residual changes sign across it.  Below a slope of 1e-6
     * rad the first integral's alpha_L has too few digits (its floor is
     * about 2e-16 rad) and linear theory's PL/EI is kappa0 to 1e-12. */
    double kc = aL > 1e-6 ? sqrt(2.0 * bb.P * sin(aL) / bb.EI) : bb.P * bb.L / bb.EI;
    st = SQ_ERR_NO_CONVERGENCE;
    for (double w = 1e-9; w < 0.2 && st != SQ_OK; w *= 10.0) {
      double lo = kc * (1.0 - w), hi = kc * (1.0 + w);
      if (tip_moment(lo, &ctx) * tip_moment(hi, &ctx) > 0.0) continue;
      st = brent_kappa0(&ctx, lo, hi, &k0);
      if (st == SQ_ERR_NOMEM) return st;
    }
    if (ctx.fail) return SQ_ERR_SOLVE;
    ok = st == SQ_OK && physical(&bb, k0, aL);
  }
  if (st == SQ_OK && !ok) st = SQ_ERR_NO_CONVERGENCE;
  *kappa0 = sign * k0;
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
  if (n_points < 0 || (n_points > 0 && (!x || !y))) return SQ_ERR_INPUT;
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

/* x at height y of the solved beam (k0, its tip state utip) */
static sqStatus x_at_height(const Beam *b, double k0, const double *utip, double y, double *x) {
  double L = b->L, u[4];
  /* y(s) is monotone while the slope stays below 90 degrees; a height a
   * rounding above the tip's (L + tip_dy_mm need not give back y(L) to the
   * last bit) is the tip */
  if (y > utip[3] && y <= utip[3] + 1e-12 * L) y = utip[3];
  if (fabs(utip[0]) >= 0.5 * SQ_PI || !(y >= 0.0) || y > utip[3]) return SQ_ERR_INPUT;
  if (y == 0.0) {
    *x = 0.0;
    return SQ_OK;
  }
  HeightCtx ctx = {b, k0, y, 0};
  gsl_function F = {height_residual, &ctx};
  double hi = L;
  sqStatus st;
  if (height_residual(hi, &ctx) == 0.0) {
    st = SQ_OK;
  } else {
    double root;
    st = brent(&F, 0.0, hi, 1e-14, &root);
    if (st == SQ_OK) hi = root;
  }
  if (st == SQ_OK) {
    if (shoot(b, k0, hi, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
    *x = u[2];
  }
  if (ctx.fail) st = SQ_ERR_SOLVE;
  return st;
}

sqStatus sq_elastica_x_at_heights(double L, double EI, double P, int n, const double *y,
                                  double *x) {
  sqStatus st = check(L, EI, P);
  if (st != SQ_OK) return st;
  if (n < 0 || (n > 0 && (!y || !x))) return SQ_ERR_INPUT;
  if (n == 0) return SQ_OK;
  Beam b = {L, EI, P};
  double k0, u[4];
  if ((st = solve_kappa0(&b, &k0)) != SQ_OK) return st; /* once for every height */
  if (shoot(&b, k0, L, u) != GSL_SUCCESS) return SQ_ERR_SOLVE;
  for (int i = 0; i < n; i++)
    if ((st = x_at_height(&b, k0, u, y[i], &x[i])) != SQ_OK) return st;
  return SQ_OK;
}

sqStatus sq_elastica_x_at_height(double L, double EI, double P, double y, double *x) {
  return sq_elastica_x_at_heights(L, EI, P, 1, &y, x);
}

double sq_euler_bernoulli_x(double L, double EI, double P, double y) {
  return P * y * y * (3.0 * L - y) / (6.0 * EI);
}
