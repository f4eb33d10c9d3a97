/* test_dynamics.c: the right-hand side and the integrators against
 * independent results: a torsion pendulum's and a compound pendulum's
 * analytic periods, the cantilever's first natural frequency from beam
 * theory, RK4's fourth order, energy conservation without damping,
 * Galilean invariance of a uniformly moving base, and a rigid body
 * (sqBodyDef.rigid) against the constrained Lagrange equations, its
 * pendulum frequency and damping, a single segment, and its statics. */
#include "check.h"

#include <gsl/gsl_interp.h>
#include <gsl/gsl_linalg.h>
#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static sqModel *build(const sqWorldDef *w) {
  sqModel *m = NULL;
  char err[256];
  sqStatus st = sq_model_build(w, &m, err, sizeof err);
  CHECK(st == SQ_OK, "build: %s", err);
  return m;
}

/* A world of the one body d, no loads, no gravity. */
static sqModel *build_one(const sqBodyDef *d) {
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = d;
  return build(&w);
}

static sqIntegrator *integ(const sqModel *m, sqIntegratorKind k, double dt) {
  sqIntegratorDef id = sq_default_integrator_def();
  id.kind = k;
  id.dt_s = dt;
  sqIntegrator *in = NULL;
  char err[256];
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_OK, "integrator: %s", err);
  return in;
}

/* Mean period from upward zero crossings of angle(seg 1) - ref. */
static double period(const sqModel *m, sqState *s, sqIntegrator *in, double ref, double t_max) {
  double prev = sq_state_angle_rad(m, s, 0, 1) - ref, tprev = 0.0, tc[4] = {0};
  int n = 0;
  while (n < 4 && sq_state_time_s(s) < t_max) {
    CHECK(sq_step(m, s, in, 1e9) == SQ_OK, "step");
    double a = sq_state_angle_rad(m, s, 0, 1) - ref, t = sq_state_time_s(s);
    if (prev < 0 && a >= 0) tc[n++] = tprev + (t - tprev) * (-prev) / (a - prev);
    prev = a;
    tprev = t;
  }
  CHECK(n == 4, "found %d zero crossings", n);
  return (tc[3] - tc[0]) / 3.0;
}

/* One rigid segment on a torsional spring: T = 2 pi sqrt(J/k), J about the pivot. */
static void test_torsion_pendulum(void) {
  sqBodyDef d = sq_default_body_def();
  sqSegmentDef seg = {10.0, 1.0, 2.0, 0.0, SQ_SECTION_RECT};
  d.segment_count = 1;
  d.segments = &seg;
  d.youngs_modulus_MPa = 1000;
  d.density_kg_m3 = 2500;
  d.base_stiffness_Nmm_per_rad = 50.0;
  d.rest_direction_deg = 90;
  d.initial_direction_deg = 90.5;
  sqModel *m = build_one(&d);
  sqState *s;
  sq_state_new(m, &s);
  /* by hand, tonne and mm: m = rho b t L; J = m L^2/3 + rho L (b t^3/12) */
  double rho = 2500e-12, mass = rho * 2.0 * 1.0 * 10.0;
  double J = mass * 100.0 / 3.0 + rho * 10.0 * (2.0 * 1.0 / 12.0);
  double T = 2 * PI * sqrt(J / 50.0);
  sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, T / 2000);
  CHECK_CLOSE(period(m, s, in, PI / 2, 10 * T), T, 1e-6, "torsion pendulum period");
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* A rigid rod hanging under gravity on a weak spring: small-amplitude
 * T = 2 pi sqrt(J / (k + m g L/2)). */
static void test_compound_pendulum(void) {
  sqBodyDef d = sq_default_body_def();
  sqSegmentDef seg = {20.0, 0.5, 1.0, 0.0, SQ_SECTION_RECT};
  d.segment_count = 1;
  d.segments = &seg;
  d.youngs_modulus_MPa = 1000;
  d.density_kg_m3 = 7800;
  d.base_stiffness_Nmm_per_rad = 1e-6;
  d.rest_direction_deg = -90;
  d.initial_direction_deg = -90.2;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &d;
  w.gravity_mm_s2[1] = -9806.65;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  double rho = 7800e-12, mass = rho * 1.0 * 0.5 * 20.0;
  double J = mass * 400.0 / 3.0 + rho * 20.0 * (1.0 * 0.125 / 12.0);
  double T = 2 * PI * sqrt(J / (1e-6 + mass * 9806.65 * 10.0));
  sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, T / 2000);
  /* amplitude 0.2 deg: the finite-amplitude correction theta0^2/16 is 8e-7 */
  CHECK_CLOSE(period(m, s, in, -PI / 2, 10 * T), T, 3e-6, "compound pendulum period");
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

static sqModel *pillar(int n, double zeta) {
  sqBodyDef d; /* the model copies what it needs */
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  char err[256];
  sq_pillar_def(&d, seg, n, 0.0, err, sizeof err);
  d.damping_ratio = zeta;
  return build_one(&d);
}

/* The discrete chain's first natural frequency converges to the clamped
 * Euler-Bernoulli cantilever's, w1 = 1.8751^2 sqrt(EI / (rho A L^4)). */
static void test_first_frequency(void) {
  double EI = 2280.0 * 24.2 * pow(0.12, 3) / 12.0, rhoA = 1390e-12 * 24.2 * 0.12;
  double beta = 1.87510406871196;
  double w_eb = beta * beta * sqrt(EI / (rhoA * pow(4.0, 4)));
  double err8 = 0, err32 = 0;
  for (int k = 0; k < 2; k++) {
    int n = k ? 32 : 8;
    sqModel *m = pillar(n, 0.0);
    double w1;
    CHECK(sq_model_min_frequency(m, &w1) == SQ_OK, "eigen");
    *(k ? &err32 : &err8) = fabs(w1 - w_eb) / w_eb;
    sq_model_free(m);
  }
  CHECK(err8 < 0.02, "n = 8: first frequency %.3g off beam theory", err8);
  CHECK(err32 < 0.002, "n = 32: first frequency %.3g off beam theory", err32);
  CHECK(err32 < err8 / 8, "converges at second order: %.3g -> %.3g", err8, err32);
}

static double total(sqEnergy e) { return e.kinetic_mJ + e.spring_mJ + e.gravity_mJ + e.load_mJ; }

/* A smooth bent shape, released from rest. */
static void bend(const sqModel *m, sqState *s, double amp) {
  int n = sq_model_segment_count(m, 0);
  double a[SQ_MAX_SEGMENTS];
  for (int j = 0; j < n; j++) {
    double u = (j + 0.5) / n;
    a[j] = PI / 2 - amp * (2 * u - u * u);
  }
  sq_state_set_angles(m, s, 0, a);
}

/* All segment angles after t_end from the bent start. */
static void angles_after(sqModel *m, sqIntegratorKind k, double dt, double tol, double t_end,
                         double *out) {
  sqState *s;
  sq_state_new(m, &s);
  bend(m, s, 0.2);
  sqIntegratorDef id = sq_default_integrator_def();
  id.kind = k;
  id.dt_s = dt;
  id.abs_tol = id.rel_tol = tol;
  sqIntegrator *in = NULL;
  char err[256];
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_OK, "integrator: %s", err);
  CHECK(sq_advance(m, s, in, t_end) == SQ_OK, "advance");
  for (int j = 1; j <= sq_model_segment_count(m, 0); j++) out[j - 1] = sq_state_angle_rad(m, s, 0, j);
  sq_integrator_free(in);
  sq_state_free(s);
}

static double maxdiff(const double *a, const double *b, int n) {
  double d = 0;
  for (int j = 0; j < n; j++)
    if (fabs(a[j] - b[j]) > d) d = fabs(a[j] - b[j]);
  return d;
}

/* Undamped, so that the stiff modes' errors are not damped away; the
 * error is the largest angle error against a tight rk8pd reference. */
static void test_rk4_order(void) {
  sqModel *m = pillar(8, 0.0);
  double wmax;
  sq_model_max_frequency(m, &wmax);
  /* four halvings; the order is the least-squares slope of log error
   * against log step (single ratios wobble as modes' errors interfere) */
  double t_end = 1e-3, dt = 0.25 / wmax, ref[8], a[8], e[4];
  angles_after(m, SQ_INTEGRATOR_RK8PD, 1e-8, 1e-14, t_end, ref);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < 4; k++) {
    angles_after(m, SQ_INTEGRATOR_RK4, dt / (1 << k), 0, t_end, a);
    e[k] = maxdiff(a, ref, 8);
    double x = -k * log(2.0), y = log(e[k]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  double p = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
  printf("rk4 errors %.3e %.3e %.3e %.3e: fitted order %.3f\n", e[0], e[1], e[2], e[3], p);
  CHECK(p > 3.8 && p < 4.2, "RK4 observed order %.3f", p);
  CHECK(e[3] < e[2] && e[2] < e[1] && e[1] < e[0], "errors fall with the step");
  sq_model_free(m);
}

/* Damping off: RK4's energy error per step on a mode is about (w dt)^6/144;
 * at w_max dt = 0.2 that is 4.4e-7 for the stiffest mode, and the smooth
 * initial shape puts little energy there: bound 1e-5 over 5000 steps. */
static void test_energy(void) {
  sqModel *m = pillar(8, 0.0);
  double wmax;
  sq_model_max_frequency(m, &wmax);
  sqState *s;
  sq_state_new(m, &s);
  bend(m, s, 0.2);
  double e0 = total(sq_state_energy(m, s)), drift = 0;
  sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, 0.2 / wmax);
  for (int k = 0; k < 5000; k++) {
    sq_step(m, s, in, 1e9);
    double d = fabs(total(sq_state_energy(m, s)) - e0) / e0;
    if (d > drift) drift = d;
  }
  printf("energy drift over 5000 undamped RK4 steps: %.3e\n", drift);
  CHECK(drift < 1e-5, "undamped energy drift %.3e", drift);
  /* and with damping the energy must fall */
  sq_model_free(m);
  m = pillar(8, 0.1);
  sq_integrator_free(in);
  in = integ(m, SQ_INTEGRATOR_RK4, 0.2 / wmax);
  sq_state_reset(m, s);
  bend(m, s, 0.2);
  double prev = total(sq_state_energy(m, s));
  int rises = 0;
  for (int k = 0; k < 2000; k++) {
    sq_step(m, s, in, 1e9);
    double e = total(sq_state_energy(m, s));
    if (e > prev * (1 + 1e-12)) rises++;
    prev = e;
  }
  CHECK(rises == 0, "damped energy rose %d times", rises);
  CHECK(prev < 0.9 * e0, "damped energy fell: %.3g of %.3g", prev, e0);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* A pillar whose base moves at constant velocity stays straight and rides
 * along: no fictitious forces in a uniformly moving frame. */
static void test_galilean(void) {
  sqBodyDef d;
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  char err[256];
  sq_pillar_def(&d, seg, 8, 0.0, err, sizeof err);
  d.path.kind = SQ_PATH_CONSTANT_VELOCITY;
  d.path.vx_mm_s = 26.2;
  sqModel *m = build_one(&d);
  sqState *s;
  sq_state_new(m, &s);
  sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, 1e-6);
  /* zero angular rates: every node moves with the base from the start */
  CHECK(sq_advance(m, s, in, 1e-3) == SQ_OK, "advance");
  double maxdev = 0;
  for (int j = 1; j <= 8; j++) {
    double dv = fabs(sq_state_angle_rad(m, s, 0, j) - PI / 2);
    if (dv > maxdev) maxdev = dv;
  }
  double x, y;
  sq_state_node(m, s, 0, 8, &x, &y);
  CHECK(maxdev < 1e-13, "angles moved by %.3g rad", maxdev);
  CHECK_CLOSE(x, 26.2e-3, 1e-9, "tip rides with the base");
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* The adaptive GSL steppers agree with fine RK4. */
static void test_adaptive(void) {
  sqModel *m = pillar(8, 0.1);
  double a[8], b[8], c[8];
  angles_after(m, SQ_INTEGRATOR_RKF45, 1e-7, 1e-11, 1e-3, a);
  angles_after(m, SQ_INTEGRATOR_RK8PD, 1e-7, 1e-11, 1e-3, b);
  angles_after(m, SQ_INTEGRATOR_RK4, 2e-8, 0, 1e-3, c);
  CHECK(maxdiff(a, c, 8) < 1e-8, "rkf45 vs rk4: %.3g rad", maxdiff(a, c, 8));
  CHECK(maxdiff(b, c, 8) < 1e-8, "rk8pd vs rk4: %.3g rad", maxdiff(b, c, 8));
  sq_model_free(m);
}

static void test_bad_integrator(void) {
  sqModel *m = pillar(8, 0.1);
  sqIntegratorDef id = sq_default_integrator_def();
  id.dt_s = -1;
  sqIntegrator *in = NULL;
  char err[256] = "";
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_ERR_INPUT && !in, "negative dt");
  CHECK(strstr(err, "dt") != NULL, "message: %s", err);
  CHECK(sq_integrator_kind_from_name("rk8pd") == SQ_INTEGRATOR_RK8PD, "name");
  CHECK(sq_integrator_kind_from_name("euler") == -1, "unknown name");
  /* RK4's true stability limit on an undamped mode is w dt = 2 sqrt(2)
   * (|R(iy)| = 1 there): the check must refuse any step beyond it before
   * it is taken, and not be much more cautious than it */
  sqState *s;
  sq_state_new(m, &s);
  bend(m, s, 0.2);
  double wmax, limit;
  sq_model_max_frequency(m, &wmax);
  limit = 2.0 * sqrt(2.0) / wmax;
  in = integ(m, SQ_INTEGRATOR_RK4, 1.01 * limit);
  sqStatus st = sq_step(m, s, in, 1e9);
  CHECK(st == SQ_ERR_UNSTABLE, "a step past RK4's limit is refused: %s", sq_status_name(st));
  double stable = sq_integrator_stable_dt_s(in);
  CHECK(stable <= limit && stable >= 0.95 * limit, "reported stable step %.4g vs the limit %.4g",
        stable, limit);
  CHECK(sq_state_time_s(s) == 0.0, "the state did not move");
  sq_integrator_free(in);
  /* just inside the reported limit the undamped chain runs, its energy
   * bounded (RK4 inside its limit damps each mode a little) */
  sq_model_free(m);
  m = pillar(8, 0.0);
  sq_state_reset(m, s);
  bend(m, s, 0.2);
  in = integ(m, SQ_INTEGRATOR_RK4, 0.98 * stable);
  double e0 = total(sq_state_energy(m, s)), emax = e0;
  for (int k = 0; k < 4000 && st != SQ_ERR_NONFINITE; k++) {
    st = sq_step(m, s, in, 1e9);
    double e = total(sq_state_energy(m, s));
    if (e > emax) emax = e;
  }
  CHECK(st == SQ_OK, "0.98 of the reported step is stable: %s", sq_status_name(st));
  CHECK(emax <= e0 * (1 + 1e-9), "undamped energy bounded inside the limit: %.3g of %.3g", emax, e0);
  sq_integrator_free(in);
  /* with the stability check off, a step 3 % past the true limit makes
   * the undamped world unstable: its energy grows without input (the
   * stiffest mode's amplification is 1.23 a step) and that is caught
   * before it overflows */
  sq_state_reset(m, s);
  bend(m, s, 0.2);
  sqIntegratorDef id2 = sq_default_integrator_def();
  id2.dt_s = 1.03 * limit;
  id2.check_every = 1;
  id2.check_stability = 0;
  char err2[256];
  CHECK(sq_integrator_new(m, &id2, &in, err2, sizeof err2) == SQ_OK, "%s", err2);
  st = SQ_OK;
  for (int k = 0; k < 100000 && st == SQ_OK; k++) st = sq_step(m, s, in, 1e9);
  CHECK(st == SQ_ERR_ENERGY, "energy growth reported: %s", sq_status_name(st));
  CHECK(isfinite(sq_state_angle_rad(m, s, 0, 8)), "state left finite");
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* an adaptive step forced below its floor is reported as a collapse, not
 * retried for ever: a tolerance no step can meet, with a floor of 1 us */
static void test_step_collapse(void) {
  sqModel *m = pillar(8, 0.1);
  sqState *s;
  sq_state_new(m, &s);
  bend(m, s, 0.2);
  sqIntegratorDef id = sq_default_integrator_def();
  id.kind = SQ_INTEGRATOR_RKF45;
  id.dt_s = 1e-5;
  id.abs_tol = 1e-16;
  id.rel_tol = 0;
  id.min_dt_s = 1e-6;
  sqIntegrator *in = NULL;
  char err[256] = "";
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_OK, "%s", err);
  sqStatus st = SQ_OK;
  for (int k = 0; k < 100000 && st == SQ_OK; k++) st = sq_step(m, s, in, 1e9);
  CHECK(st == SQ_ERR_STEP_COLLAPSE, "collapse reported: %s", sq_status_name(st));
  CHECK(isfinite(sq_state_angle_rad(m, s, 0, 8)), "state left finite");
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* The right-hand side against Lagrange's equations written out densely,
 * here, from docs/model.md: M_ij = I_i d_ij + ds_i ds_j cos(phi_i - phi_j)
 * mu_max(i,j) and Q = springs + dampers + the generalised forces of
 * m_j (g - a_j) at each centre of mass, a_j the base's acceleration plus
 * the centripetal terms; solved by GSL's LU.  Random bent, moving chains
 * (a tapered scale and uniform pillars of 8 to 64 segments) under gravity
 * on an accelerating base. */
static void test_rhs_vs_lagrange(void) {
  static const double tt[3] = {0.0, 1e-3, 2e-3}, tx[3] = {0.0, 0.01, 0.05}, ty[3] = {0.0, -0.02, 0.01};
  const double g[2] = {2000.0, -9806.65}, t = 0.7e-3;
  int ns[6] = {8, 8, 16, 32, 64, 8};
  srand(7);
  for (int c = 0; c < 6; c++) {
    int n = ns[c], rigid = c == 5; /* the last: the scale as one rigid body */
    sqBodyDef d;
    sqSegmentDef seg[SQ_MAX_SEGMENTS];
    char err[256];
    if (c == 0 || rigid)
      sq_scale_def(&d, seg, n, 5.0, 4.0, err, sizeof err);
    else
      sq_pillar_def(&d, seg, n, 0.0, err, sizeof err);
    d.rigid = rigid;
    d.path.kind = SQ_PATH_TABLE;
    d.path.table = (sqPathTable){3, tt, tx, ty};
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = &d;
    w.gravity_mm_s2[0] = g[0];
    w.gravity_mm_s2[1] = g[1];
    sqModel *m = build(&w);
    sqState *s;
    sq_state_new(m, &s);
    sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, 1e-7);
    double y[2 * SQ_MAX_SEGMENTS], dy[2 * SQ_MAX_SEGMENTS], phi = d.initial_direction_deg * PI / 180;
    double om0 = 200.0 * (rand() / (double)RAND_MAX - 0.5);
    for (int j = 0; j < n; j++) {
      if (!rigid) phi += 0.3 * (rand() / (double)RAND_MAX - 0.5);
      y[j] = phi;
      y[n + j] = rigid ? om0 : 200.0 * (rand() / (double)RAND_MAX - 0.5);
    }
    CHECK(sq_state_set(m, s, t, y) == SQ_OK, "set");
    CHECK(sq_eval_rhs(m, s, in, dy) == SQ_OK, "rhs");
    /* the dense form, in tonne-mm-s */
    double mass[SQ_MAX_SEGMENTS], I[SQ_MAX_SEGMENTS], ds[SQ_MAX_SEGMENTS], k[SQ_MAX_SEGMENTS + 1];
    double cdamp[SQ_MAX_SEGMENTS];
    for (int j = 0; j < n; j++) {
      sqSegmentProps p;
      sq_model_segment(m, 0, j + 1, &p);
      mass[j] = 1e-3 * p.mass_kg;
      I[j] = 1e-3 * p.inertia_kg_mm2;
      ds[j] = p.length_mm;
      k[j] = p.k_joint_Nmm_per_rad;
      cdamp[j] = p.damping_Nmms_per_rad;
    }
    k[n] = 0.0;
    gsl_interp *ix = gsl_interp_alloc(gsl_interp_steffen, 3), *iy = gsl_interp_alloc(gsl_interp_steffen, 3);
    gsl_interp_init(ix, tt, tx, 3);
    gsl_interp_init(iy, tt, ty, 3);
    double a0[2] = {gsl_interp_eval_deriv2(ix, tt, tx, t, NULL), gsl_interp_eval_deriv2(iy, tt, ty, t, NULL)};
    gsl_interp_free(ix);
    gsl_interp_free(iy);
    gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector *Q = gsl_vector_alloc((size_t)n), *acc = gsl_vector_alloc((size_t)n);
    gsl_permutation *perm = gsl_permutation_alloc((size_t)n);
    double rest = d.rest_direction_deg * PI / 180;
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < n; j++) {
        int hi = i > j ? i : j;
        double mu = (i == j ? 0.25 : 0.5) * mass[hi];
        for (int q = hi + 1; q < n; q++) mu += mass[q];
        gsl_matrix_set(M, (size_t)i, (size_t)j, (i == j ? I[i] : 0.0) + ds[i] * ds[j] * cos(y[i] - y[j]) * mu);
      }
      double Qi = -k[i] * (y[i] - (i ? y[i - 1] : rest)) + k[i + 1] * (i + 1 < n ? y[i + 1] - y[i] : 0.0);
      Qi -= cdamp[i] * y[n + i];
      /* every segment j >= i: its force m_j (g - a_j) at its centre, through segment i */
      double ax = a0[0], ay = a0[1];
      for (int j = 0; j < n; j++) {
        double om2 = y[n + j] * y[n + j], hx = -0.5 * ds[j] * om2 * cos(y[j]), hy = -0.5 * ds[j] * om2 * sin(y[j]);
        double Fx = mass[j] * (g[0] - (ax + hx)), Fy = mass[j] * (g[1] - (ay + hy));
        double lever = j > i ? ds[i] : j == i ? 0.5 * ds[i] : 0.0;
        Qi += lever * (-sin(y[i]) * Fx + cos(y[i]) * Fy);
        ax -= ds[j] * om2 * cos(y[j]);
        ay -= ds[j] * om2 * sin(y[j]);
      }
      gsl_vector_set(Q, (size_t)i, Qi);
    }
    if (rigid) {
      /* locked joints, phi_j = psi for all j: (1^T M 1) psi'' = 1^T Q, the
       * springs and dampers of the locked joints absent (their k and c are 0) */
      double sM = 0.0, sQ = 0.0;
      for (int i = 0; i < n; i++) {
        CHECK(i == 0 || (k[i] == 0.0 && cdamp[i] == 0.0), "rigid: joint %d locked", i + 1);
        sQ += gsl_vector_get(Q, (size_t)i);
        for (int j = 0; j < n; j++) sM += gsl_matrix_get(M, (size_t)i, (size_t)j);
      }
      gsl_vector_set_all(acc, sQ / sM);
    } else {
      int sign;
      gsl_linalg_LU_decomp(M, perm, &sign);
      gsl_linalg_LU_solve(M, perm, Q, acc);
    }
    double worst = 0.0, scale = 0.0;
    for (int j = 0; j < n; j++) scale = fmax(scale, fabs(gsl_vector_get(acc, (size_t)j)));
    for (int j = 0; j < n; j++) worst = fmax(worst, fabs(dy[n + j] - gsl_vector_get(acc, (size_t)j)));
    CHECK(worst <= 1e-9 * scale, "%s of %d segments: accelerations %.3g off Lagrange's (of %.3g)",
          rigid ? "rigid scale" : c == 0 ? "scale" : "pillar", n, worst, scale);
    for (int j = 0; j < n; j++) CHECK(dy[j] == y[n + j], "the rates are the angles' derivatives");
    gsl_permutation_free(perm);
    gsl_vector_free(acc);
    gsl_vector_free(Q);
    gsl_matrix_free(M);
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(m);
  }
}

/* The rigid scale's moment of inertia about its base, by hand from its
 * segments: J = sum_j I_j + m_j (s_j + ds_j/2)^2 (t mm^2), and its mass. */
static double rigid_J(const sqModel *m, int body, double *mass) {
  double J = 0.0, s0 = 0.0;
  *mass = 0.0;
  for (int j = 1; j <= sq_model_segment_count(m, body); j++) {
    sqSegmentProps p;
    sq_model_segment(m, body, j, &p);
    double mj = 1e-3 * p.mass_kg, r = s0 + 0.5 * p.length_mm;
    J += 1e-3 * p.inertia_kg_mm2 + mj * r * r;
    *mass += mj;
    s0 += p.length_mm;
  }
  return J;
}

/* A rigid scale (8 tapered segments) on its base spring: it swings at
 * w = sqrt(k/J) as one body, its segments stay aligned, its damping ratio
 * is the body's (log decrement), and the model's frequency is that w. */
static void test_rigid_pendulum(void) {
  for (int damped = 0; damped < 2; damped++) {
    sqBodyDef d;
    sqSegmentDef seg[SQ_MAX_SEGMENTS];
    char err[256];
    CHECK(sq_scale_def(&d, seg, 8, 20.0, 8.0, err, sizeof err) == SQ_OK, "scale: %s", err);
    d.rigid = 1;
    d.damping_ratio = damped ? 0.05 : 0.0;
    d.initial_direction_deg = -21.0; /* 1 deg from its rest at -20 */
    sqModel *m = build_one(&d);
    sqState *s;
    sq_state_new(m, &s);
    double mass, J = rigid_J(m, 0, &mass), wn = sqrt(8.0 / J), T = 2 * PI / wn, wmax;
    CHECK(sq_model_max_frequency(m, &wmax) == SQ_OK, "frequency");
    CHECK_CLOSE(wmax, wn, 1e-12, "rigid body's natural frequency sqrt(k/J)");
    sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, T / 2000);
    if (!damped) {
      CHECK_CLOSE(period(m, s, in, -20.0 * PI / 180, 10 * T), T, 1e-6, "rigid scale period");
      double spread = 0.0;
      for (int j = 2; j <= 8; j++)
        spread = fmax(spread, fabs(sq_state_angle_rad(m, s, 0, j) - sq_state_angle_rad(m, s, 0, 1)));
      CHECK(spread == 0.0, "the segments stay aligned: %.3g rad apart", spread);
    } else { /* two successive maxima: ln(a0/a1) = 2 pi zeta / sqrt(1 - zeta^2) */
      double rest = -20.0 * PI / 180, peaks[3], prev = -1.0, cur;
      int np = 0, rising = 0;
      while (np < 3 && sq_state_time_s(s) < 10 * T) {
        CHECK(sq_step(m, s, in, 1e9) == SQ_OK, "step");
        cur = fabs(sq_state_angle_rad(m, s, 0, 1) - rest);
        if (rising && cur < prev) peaks[np++] = prev;
        rising = cur > prev;
        prev = cur;
      }
      CHECK(np == 3, "found %d peaks", np);
      /* |angle| peaks twice a cycle: the decrement over half a cycle */
      double zeta = 0.05, dec = log(peaks[0] / peaks[2]);
      CHECK_CLOSE(dec, 2 * PI * zeta / sqrt(1 - zeta * zeta), 2e-3, "rigid damping: log decrement");
    }
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(m);
  }
}

/* A uniform chain of 8 segments made rigid moves as one segment of the same
 * length and section (their mass and inertia about the base agree:
 * m L^2/3 + rho L I_A), under a tip load, gravity and a moving base. */
static void test_rigid_as_one_segment(void) {
  static const double tt[3] = {0.0, 2e-3, 4e-3}, tx[3] = {0.0, 0.3, 0.2}, ty[3] = {0.0, -0.1, 0.4};
  double tip[2][2];
  for (int c = 0; c < 2; c++) {
    int n = c ? 8 : 1;
    sqSegmentDef seg[8];
    for (int j = 0; j < n; j++) seg[j] = (sqSegmentDef){10.0 / n, 0.3, 5.0, 0.0, SQ_SECTION_RECT};
    sqBodyDef d = sq_default_body_def();
    d.segment_count = n;
    d.segments = seg;
    d.youngs_modulus_MPa = 400;
    d.density_kg_m3 = 4900;
    d.base_stiffness_Nmm_per_rad = 5.0;
    d.rest_direction_deg = -30;
    d.initial_direction_deg = -40;
    d.damping_ratio = 0.02;
    d.rigid = c;
    d.path.kind = SQ_PATH_TABLE;
    d.path.table = (sqPathTable){3, tt, tx, ty};
    sqLoadDef ld = {0, n, 10.0 / n, 0.3, -0.2, 1e-3};
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = &d;
    w.load_count = 1;
    w.loads = &ld;
    w.gravity_mm_s2[1] = -9806.65;
    sqModel *m = build(&w);
    sqState *s;
    sq_state_new(m, &s);
    sqIntegrator *in = integ(m, SQ_INTEGRATOR_RK4, 1e-6);
    while (sq_state_time_s(s) < 5e-3 - 1e-12) CHECK(sq_step(m, s, in, 5e-3) == SQ_OK, "step");
    double a = sq_state_angle_rad(m, s, 0, 1);
    tip[c][0] = 10.0 * cos(a);
    tip[c][1] = 10.0 * sin(a);
    CHECK(fabs(a - (-40.0 * PI / 180)) > 0.05, "it moved: %.4g rad", a);
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(m);
  }
  CHECK(hypot(tip[1][0] - tip[0][0], tip[1][1] - tip[0][1]) < 1e-10,
        "rigid 8-segment chain vs one segment: tips %.3g mm apart",
        hypot(tip[1][0] - tip[0][0], tip[1][1] - tip[0][1]));
}

/* Statics of a rigid scale under a tip dead load: k (phi - rest) equals the
 * load's moment about the base, L (cos phi Fy - sin phi Fx), and the
 * segments stay aligned. */
static void test_rigid_static(void) {
  sqBodyDef d;
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  char err[256];
  sq_scale_def(&d, seg, 8, 30.0, 8.0, err, sizeof err);
  d.rigid = 1;
  sqLoadDef ld = {0, 8, seg[7].length_mm, -0.4, 0.9, 0.0};
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &d;
  w.load_count = 1;
  w.loads = &ld;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  CHECK(sq_static_solve(m, s, 1e-12, 500) == SQ_OK, "rigid static solve");
  double phi = sq_state_angle_rad(m, s, 0, 1), L = 9.4, rest = -30.0 * PI / 180;
  double lhs = 8.0 * (phi - rest), rhs = L * (cos(phi) * 0.9 - sin(phi) * -0.4);
  CHECK(fabs(lhs - rhs) < 1e-9, "k (phi - rest) = %.12g, moment %.12g", lhs, rhs);
  CHECK(fabs(phi - rest) > 0.3, "it turned: %.4g rad", phi - rest);
  for (int j = 2; j <= 8; j++)
    CHECK(fabs(sq_state_angle_rad(m, s, 0, j) - phi) < 1e-12, "segment %d aligned", j);
  double a[8] = {0, 0, 0, 0, 0, 0, 0, 0.1};
  CHECK(sq_state_set_angles(m, s, 0, a) == SQ_ERR_INPUT, "a rigid body refuses a bent shape");
  sq_state_free(s);
  sq_model_free(m);
}

/* Two chains in one world run their recursions interleaved
 * (sq__chain_accelerations2), one chain alone its own: the same operations
 * in the same order, so the right-hand side of a scale and a pillar far
 * apart is, bit for bit, that of each alone; with chains of different
 * lengths (6 and 8 segments), and a rigid scale (the one-at-a-time path). */
static void test_paired_chains(void) {
  for (int rigid = 0; rigid < 2; rigid++) {
    sqBodyDef b[2];
    sqSegmentDef s0[SQ_MAX_SEGMENTS], s1[SQ_MAX_SEGMENTS];
    char err[256];
    CHECK(sq_scale_def(&b[0], s0, 6, 5.0, 4.0, err, sizeof err) == SQ_OK, "scale: %s", err);
    CHECK(sq_pillar_def(&b[1], s1, 8, 500.0, err, sizeof err) == SQ_OK, "pillar: %s", err);
    b[0].rigid = rigid;
    sqWorldDef w = sq_default_world_def();
    w.body_count = 2;
    w.bodies = b;
    sqModel *both = build(&w), *one[2] = {build_one(&b[0]), build_one(&b[1])};
    if (!both || !one[0] || !one[1]) return;
    int n[2] = {sq_model_dof(one[0]), sq_model_dof(one[1])}, nd = sq_model_dof(both);
    CHECK(nd == n[0] + n[1], "dof %d = %d + %d", nd, n[0], n[1]);
    double y[64], dy[64], yo[2][32], dyo[2][32];
    sqState *s = NULL;
    sqIntegrator *in = integ(both, SQ_INTEGRATOR_RK4, 1e-7);
    sq_state_new(both, &s);
    sq_state_get(both, s, y);
    for (int j = 0; j < nd; j++) { /* bent and turning; a rigid body's angles stay equal */
      int b1 = j >= n[0], k = b1 ? j - n[0] : j;
      double bend = rigid && !b1 ? 0.3 : 0.3 + 0.05 * k;
      y[j] += bend * (b1 ? -1.0 : 1.0);
      y[nd + j] = (rigid && !b1 ? 2.0 : 2.0 + 0.7 * k) * (b1 ? 1.5 : -1.0);
    }
    CHECK(sq_state_set(both, s, 1e-3, y) == SQ_OK, "set the pair");
    CHECK(sq_eval_rhs(both, s, in, dy) == SQ_OK, "rhs of the pair");
    for (int i = 0; i < 2; i++) {
      int off = i ? n[0] : 0;
      for (int j = 0; j < n[i]; j++) {
        yo[i][j] = y[off + j];
        yo[i][n[i] + j] = y[nd + off + j];
      }
      sqState *so = NULL;
      sqIntegrator *io = integ(one[i], SQ_INTEGRATOR_RK4, 1e-7);
      sq_state_new(one[i], &so);
      CHECK(sq_state_set(one[i], so, 1e-3, yo[i]) == SQ_OK, "set body %d", i);
      CHECK(sq_eval_rhs(one[i], so, io, dyo[i]) == SQ_OK, "rhs of body %d", i);
      int same = 1;
      for (int j = 0; j < n[i]; j++)
        same &= memcmp(&dy[nd + off + j], &dyo[i][n[i] + j], sizeof(double)) == 0 &&
                memcmp(&dy[off + j], &dyo[i][j], sizeof(double)) == 0;
      CHECK(same, "%s: body %d's accelerations in the pair are not the same bits as alone "
                  "(first: %.17g vs %.17g)", rigid ? "rigid scale" : "flexible scale", i,
            dy[nd + off], dyo[i][n[i]]);
      CHECK(fabs(dyo[i][n[i]]) > 0.0, "body %d accelerates", i);
      sq_integrator_free(io);
      sq_state_free(so);
    }
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(both);
    sq_model_free(one[0]);
    sq_model_free(one[1]);
  }
}

int main(void) {
  test_rigid_pendulum();
  test_rigid_as_one_segment();
  test_rigid_static();
  test_rhs_vs_lagrange();
  test_torsion_pendulum();
  test_compound_pendulum();
  test_first_frequency();
  test_rk4_order();
  test_energy();
  test_galilean();
  test_adaptive();
  test_bad_integrator();
  test_step_collapse();
  test_paired_chains();
  return check_done("test_dynamics");
}
