/* test_cantilever.c: the Fig. 3a validation against independent results:
 * linear beam theory at small load, the exact elastica (and a classical
 * tabulated elastica value), second-order convergence of the discrete
 * chain, the zero-slope base rule, and dynamic relaxation = direct solve. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>

static const double L = 4.0;
static double EI(void) { return 2280.0 * 24.2 * 0.12 * 0.12 * 0.12 / 12.0; }

static sqCantileverResult *run_with(double P, int n, int dynamic_needed, sqIntegratorKind kind) {
  sqCantileverDef d = sq_default_cantilever_def();
  d.load_N = P;
  d.segments = n;
  d.integrator.kind = kind;
  if (!dynamic_needed) d.t_max_s = 1.0;
  sqCantileverResult *r = NULL;
  char err[512] = "";
  sqStatus st = sq_cantilever_run(&d, &r, err, sizeof err);
  CHECK(st == SQ_OK, "cantilever P=%g n=%d: %s", P, n, err);
  return r;
}

static sqCantileverResult *run(double P, int n, int dynamic_needed) {
  return run_with(P, n, dynamic_needed, SQ_INTEGRATOR_RK4);
}

int main(void) {
  /* Elastica against the classical table (Bisshopp & Drucker 1945, and
   * Timoshenko & Gere): for P L^2 / EI = 1 the tip moves 0.3017 L along
   * the load and 0.0566 L along the axis. */
  {
    double P = EI() / (L * L), x[5], y[5];
    sqElasticaTip tip;
    CHECK(sq_elastica(L, EI(), P, 5, x, y, &tip) == SQ_OK, "elastica");
    CHECK(fabs(tip.tip_dx_mm / L - 0.3017) < 2e-4, "elastica dx/L = %.5f, table 0.3017",
          tip.tip_dx_mm / L);
    CHECK(fabs(-tip.tip_dy_mm / L - 0.0566) < 2e-4, "elastica -dy/L = %.5f, table 0.0566",
          -tip.tip_dy_mm / L);
    /* small loads: elastica -> Euler-Bernoulli, with relative correction O(load^2) */
    double p = 1e-4;
    CHECK(sq_elastica(L, EI(), p, 5, x, y, &tip) == SQ_OK, "elastica small");
    CHECK_CLOSE(tip.tip_dx_mm, p * L * L * L / (3 * EI()), 1e-6, "elastica -> EB");
    double xh;
    CHECK(sq_elastica_x_at_height(L, EI(), p, 2.0, &xh) == SQ_OK, "height");
    CHECK_CLOSE(xh, sq_euler_bernoulli_x(L, EI(), p, 2.0), 1e-5, "elastica at mid-height -> EB");
  }
  /* Large loads, past where the shooting bracket [0, PL/EI] also holds
   * shots that swing past the horizontal (one gave a tip on the wrong
   * side, -1.66 mm at 30 N; another, at 52 N, 0.03 mm): the beam's own
   * root.  Bisshopp & Drucker's table gives dx/L = 0.8106 at P L^2/EI =
   * 10.  At 60 and 200 (30 and 100 N on the paper's pillar) the references
   * are computed apart from the library: the first integral
   * EI alpha'^2/2 = P (sin alpha_L - sin alpha) gives sqrt(2 P L^2/EI) =
   * int_0^alpha_L da / sqrt(sin alpha_L - sin a), x(L)/L and y(L)/L by
   * quadrature, solved for alpha_L by bisection in 40-digit mpmath
   * (tanh-sinh quadrature, the difference of sines as a product). */
  {
    double x[5], y[5];
    sqElasticaTip tip = {0, 0, 0};
    double P = 10.0 * EI() / (L * L);
    CHECK(sq_elastica(L, EI(), P, 5, x, y, &tip) == SQ_OK, "elastica at P L^2/EI = 10");
    CHECK(fabs(tip.tip_dx_mm / L - 0.8106) < 2e-4, "elastica dx/L = %.5f at 10, table 0.8106",
          tip.tip_dx_mm / L);
    static const double ref[2][4] = {/* P L^2/EI, alpha_L (rad), dx/L, -dy/L */
                                     {60.0, 1.569363201885775, 0.9243748157700171,
                                      0.8174259079098138},
                                     {200.0, 1.570793936437510, 0.9585786437613125,
                                      0.9000000000001428}};
    for (int k = 0; k < 2; k++) {
      P = ref[k][0] * EI() / (L * L);
      sqStatus st = sq_elastica(L, EI(), P, 5, x, y, &tip);
      CHECK(st == SQ_OK && fabs(tip.tip_angle_rad - ref[k][1]) < 1e-8 &&
                fabs(tip.tip_dx_mm / L - ref[k][2]) < 1e-8 &&
                fabs(-tip.tip_dy_mm / L - ref[k][3]) < 1e-8,
            "elastica at P L^2/EI = %g: status %d, slope %.12f (ref %.12f), dx/L %.12f (ref "
            "%.12f), -dy/L %.12f (ref %.12f)",
            ref[k][0], (int)st, tip.tip_angle_rad, ref[k][1], tip.tip_dx_mm / L, ref[k][2],
            -tip.tip_dy_mm / L, ref[k][3]);
      double xh;
      CHECK(sq_elastica_x_at_height(L, EI(), P, L + tip.tip_dy_mm, &xh) == SQ_OK &&
                fabs(xh - tip.tip_dx_mm) < 1e-9 * L,
            "elastica at %g: x at the tip's height %.9f, tip %.9f", ref[k][0], xh, tip.tip_dx_mm);
      /* the heights of the curve's points at equal arc length, looked up
       * in one call, give back the curve's own x (the height search is a
       * root of y(s), found apart from the points' shooting) */
      double xs[5], ybad[2] = {0.5 * L, 1.01 * L}, xbad[2];
      CHECK(sq_elastica_x_at_heights(L, EI(), P, 5, y, xs) == SQ_OK, "heights at %g", ref[k][0]);
      for (int i = 0; i < 5; i++)
        CHECK(fabs(xs[i] - x[i]) < 1e-9 * L, "elastica at %g: x at height %.6f = %.12f, the point's %.12f",
              ref[k][0], y[i], xs[i], x[i]);
      CHECK(sq_elastica_x_at_heights(L, EI(), P, 2, ybad, xbad) == SQ_ERR_INPUT,
            "a height above the tip is refused");
    }
    /* and the smallest loads, where the elliptic bracket's end must not round */
    CHECK(sq_elastica(L, EI(), 1e-18, 5, x, y, &tip) == SQ_OK &&
              fabs(tip.tip_dx_mm - 1e-18 * L * L * L / (3 * EI())) < 1e-24,
          "elastica at 1e-18 N: dx %.6g mm", tip.tip_dx_mm);
  }

  /* The implicit method (SUNDIALS ARKODE, its step set by accuracy, far
   * beyond RK4's stability limit at rest) relaxes to the same equilibrium
   * as the direct static solve of the discrete chain: 1 N on 8 and on 64
   * segments, to 1e-4 (issue 11, item 6). */
  {
    int ns[2] = {8, 64};
    for (int i = 0; i < 2; i++) {
      sqCantileverResult *r = run_with(1.0, ns[i], 1, SQ_INTEGRATOR_IMPLICIT);
      const sqCantileverCurve *dy = &r->model[SQ_CANT_DYNAMIC], *st = &r->model[SQ_CANT_DISCRETE_STATIC];
      CHECK(fabs(dy->tip_dx_mm - st->tip_dx_mm) <= 1e-4 * fabs(st->tip_dx_mm),
            "implicit, %d segments: tip dx %.9g vs static %.9g", ns[i], dy->tip_dx_mm, st->tip_dx_mm);
      CHECK(fabs(dy->tip_dy_mm - st->tip_dy_mm) <= 1e-4 * fabs(st->tip_dy_mm),
            "implicit, %d segments: tip dy %.9g vs static %.9g", ns[i], dy->tip_dy_mm, st->tip_dy_mm);
      CHECK(r->stats.steps > 0 && r->t_relaxed_s > 0, "implicit, %d segments: relaxed at %g s in %ld steps",
            ns[i], r->t_relaxed_s, (long)r->stats.steps);
      printf("implicit cantilever, %d segments: tip dx %.9g (static %.9g), dy %.9g (static %.9g), "
             "relaxed at %.4g s, %ld steps\n", ns[i], dy->tip_dx_mm, st->tip_dx_mm, dy->tip_dy_mm,
             st->tip_dy_mm, r->t_relaxed_s, (long)r->stats.steps);
      sq_free(r);
    }
  }

  /* All four models at 0.01, 0.1 and 1 N on 8 segments. */
  double loads[3] = {0.01, 0.1, 1.0};
  for (int k = 0; k < 3; k++) {
    sqCantileverResult *r = run(loads[k], 8, 1);
    double dx[SQ_CANT_MODEL_COUNT];
    for (int mk = 0; mk < SQ_CANT_MODEL_COUNT; mk++) dx[mk] = r->model[mk].tip_dx_mm;
    /* dynamic relaxation reaches the directly solved equilibrium */
    CHECK_CLOSE(dx[SQ_CANT_DYNAMIC], dx[SQ_CANT_DISCRETE_STATIC], 1e-4, "dynamic vs static tip");
    CHECK(fabs(r->model[SQ_CANT_DYNAMIC].tip_dy_mm - r->model[SQ_CANT_DISCRETE_STATIC].tip_dy_mm) <=
              1e-4 * fabs(r->model[SQ_CANT_DISCRETE_STATIC].tip_dy_mm) + 1e-12,
          "dynamic vs static tip dy at %g N", loads[k]);
    CHECK(r->model[SQ_CANT_ELASTICA].tip_dy_mm <= 0 && r->model[SQ_CANT_DISCRETE_STATIC].tip_dy_mm <= 0,
          "the tip drops");
    if (k == 0) {
      /* small load: linear theory holds; the discrete chain's linear error
       * is -1/n^2 (docs/model.md), the elastica's nonlinearity ~1e-5 */
      double eb = dx[SQ_CANT_EULER_BERNOULLI];
      CHECK(fabs(dx[SQ_CANT_DISCRETE_STATIC] / eb - (1.0 - 1.0 / 64)) < 1e-3,
            "discrete/EB = %.6f, linear theory of the chain 1 - 1/n^2 = %.6f",
            dx[SQ_CANT_DISCRETE_STATIC] / eb, 1 - 1.0 / 64);
      CHECK(fabs(dx[SQ_CANT_ELASTICA] / eb - 1) < 1e-4, "elastica/EB - 1 = %.3g",
            dx[SQ_CANT_ELASTICA] / eb - 1);
      /* zero-slope rule: the base finite-difference slope vanishes */
      CHECK(fabs(r->base_fd_slope) < 1e-6, "base FD slope %.3g", r->base_fd_slope);
      /* profile: every discrete node lies on the linear curve within
       * (1.2)/n^2 of the tip deflection (the error is largest near the base,
       * where one spring stands for half a segment of curvature) */
      for (int i = 1; i <= 8; i++) {
        double xe = r->model[SQ_CANT_EULER_BERNOULLI].node_x_mm[i], xd = r->model[SQ_CANT_DISCRETE_STATIC].node_x_mm[i];
        CHECK(fabs(xd - xe) < 1.2 * eb / 64, "node %d: %.5g vs EB %.5g", i, xd, xe);
      }
    }
    if (k == 2) {
      /* 1 N is a large deflection: linear theory over-predicts */
      CHECK(dx[SQ_CANT_EULER_BERNOULLI] > 1.2 * dx[SQ_CANT_ELASTICA], "EB %.3g vs elastica %.3g",
            dx[SQ_CANT_EULER_BERNOULLI], dx[SQ_CANT_ELASTICA]);
      CHECK(fabs(dx[SQ_CANT_DISCRETE_STATIC] / dx[SQ_CANT_ELASTICA] - 1) < 0.03,
            "discrete within 3%% of the elastica at 1 N: %.4f", dx[1] / dx[3]);
    }
    sq_free(r);
  }

  /* Second-order convergence of the static chain to the elastica, at
   * small, moderate and large deflection (30 N: P L^2/EI = 60). */
  double Ps[3] = {0.1, 1.0, 30.0};
  for (int k = 0; k < 3; k++) {
    double e[4];
    int ns[4] = {8, 16, 32, 64};
    for (int i = 0; i < 4; i++) {
      sqCantileverDef d = sq_default_cantilever_def();
      /* static only: reuse the library pieces directly */
      sqBodyDef p;
      sqSegmentDef seg[SQ_MAX_SEGMENTS];
      char err[256];
      sq_pillar_def(&p, seg, ns[i], 0.0, err, sizeof err);
      sqWorldDef w = sq_default_world_def();
      w.body_count = 1;
      w.bodies = &p;
      sqLoadDef load = {0, ns[i], L / ns[i], Ps[k], 0.0, 0.0};
      w.load_count = 1;
      w.loads = &load;
      sqModel *m;
      sqState *s;
      CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_OK, "%s", err);
      sq_state_new(m, &s);
      CHECK(sq_static_solve(m, s, 1e-12 * Ps[k] * L, 500) == SQ_OK, "static n=%d", ns[i]);
      double x, y;
      sq_state_node(m, s, 0, ns[i], &x, &y);
      sqElasticaTip tip;
      double xs[2], ys[2];
      sq_elastica(L, EI(), Ps[k], 2, xs, ys, &tip);
      e[i] = fabs(x - tip.tip_dx_mm) / tip.tip_dx_mm;
      (void)d;
      sq_state_free(s);
      sq_model_free(m);
    }
    for (int i = 0; i < 3; i++) {
      double p = log2(e[i] / e[i + 1]);
      CHECK(p > 1.8 && p < 2.2, "P=%g: order %.3f between n=%d and %d (errors %.3g, %.3g)", Ps[k],
            p, ns[i], ns[i + 1], e[i], e[i + 1]);
    }
  }
  return check_done("test_cantilever");
}
