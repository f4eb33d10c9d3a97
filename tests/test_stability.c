/* test_stability.c: the stability check's frequency bound (stability.c)
 * against the true highest frequency of the linearised system, found here
 * by finite differences of the right-hand side and GSL's eigensolver; and
 * its independence of the number of uncoupled pairs.  And the node
 * positions the run driver reads from the integrator's scratch after a
 * step (sq__node_from) against those computed afresh.  White-box: it calls
 * the library's internal right-hand side with the contact history held. */
#include "check.h"

#include "dynamics.h"
#include "observe.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* A world of `pairs` scale-pillar pairs, 30 mm apart, each scale's tip
 * pressed 2 um into its pillar's face 0.3 mm below the top; on a carrier
 * of mass carrier_kg (free in x and y) if > 0, else each scale on its own
 * fixed base. */
static sqModel *pairs_world(int pairs, double carrier_kg, int rigid) {
  static sqSegmentDef seg[96][SQ_MAX_SEGMENTS];
  static sqBodyDef b[96];
  char err[256];
  double th = 5.0 * PI / 180, L = 9.4, dref = 0.009, press = 0.002;
  for (int k = 0; k < pairs; k++) {
    CHECK(sq_pillar_def(&b[2 * k], seg[2 * k], 8, 30.0 * k, err, sizeof err) == SQ_OK, "%s", err);
    CHECK(sq_scale_def(&b[2 * k + 1], seg[2 * k + 1], 8, 5.0, 4.0, err, sizeof err) == SQ_OK, "%s",
          err);
    /* the tip at x = -(d_ref - press) from the pillar's line, 3.7 mm up */
    double tipx = 30.0 * k - (dref - press), tipy = 3.7;
    b[2 * k + 1].rest_direction_deg = -5.0 - 3.0; /* pressing down a little */
    b[2 * k + 1].rigid = rigid;
    b[2 * k + 1].path.x0_mm = tipx - L * cos(th);
    b[2 * k + 1].path.y0_mm = tipy + L * sin(th);
    if (carrier_kg > 0) {
      b[2 * k + 1].carrier = 0;
      b[2 * k + 1].path.x0_mm -= 0.0;
    }
  }
  sqCarrierDef c = sq_default_carrier_def();
  c.mass_kg = carrier_kg;
  c.free_x = c.free_y = 1;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2 * pairs;
  w.bodies = b;
  w.carrier_count = carrier_kg > 0 ? 1 : 0;
  w.carriers = &c;
  sqModel *m = NULL;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_OK, "%s", err);
  return m;
}

/* sqrt of the largest |eigenvalue| of -d(acc)/d(q) at the state, the
 * rates zero and the contact history held. */
static double true_omega(const sqModel *m, sqState *s) {
  int dof = m->dof, dim = 2 * dof, n = 0;
  /* the coordinates: a rigid body's angles move together, as one */
  int *first = malloc(sizeof(int) * (size_t)(dof + 1)), *count = malloc(sizeof(int) * (size_t)(dof + 1));
  for (int b = 0, i = 0; b < m->body_count; b++) {
    if (m->bodies[b].kinematic) continue;
    int nb = m->bodies[b].n;
    if (m->bodies[b].rigid) {
      first[n] = i, count[n++] = nb;
    } else {
      for (int j = 0; j < nb; j++) first[n] = i + j, count[n++] = 1;
    }
    i += nb;
  }
  for (int i = m->angle_dof; i < dof; i++) first[n] = i, count[n++] = 1;
  sqScratch w;
  sq__scratch_init(&w, m);
  double *y = malloc(sizeof(double) * (size_t)dim), *f1 = malloc(sizeof(double) * (size_t)dim),
         *f2 = malloc(sizeof(double) * (size_t)dim);
  gsl_matrix *J = gsl_matrix_alloc((size_t)n, (size_t)n);
  for (int j = 0; j < n; j++) {
    memcpy(y, s->y, sizeof(double) * (size_t)dim);
    for (int i = dof; i < dim; i++) y[i] = 0.0;
    double h = 1e-7;
    for (int q = 0; q < count[j]; q++) y[first[j] + q] += h;
    sq__rhs(m, s->t, y, f1, &w, s);
    for (int q = 0; q < count[j]; q++) y[first[j] + q] -= 2 * h;
    sq__rhs(m, s->t, y, f2, &w, s);
    for (int i = 0; i < n; i++)
      gsl_matrix_set(J, (size_t)i, (size_t)j, -(f1[dof + first[i]] - f2[dof + first[i]]) / (2 * h));
  }
  gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
  gsl_eigen_nonsymm_workspace *ws = gsl_eigen_nonsymm_alloc((size_t)n);
  gsl_eigen_nonsymm(J, ev, ws);
  double best = 0.0;
  for (int i = 0; i < n; i++) {
    gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
    double mag = hypot(GSL_REAL(z), GSL_IMAG(z));
    if (mag > best) best = mag;
  }
  gsl_eigen_nonsymm_free(ws);
  gsl_vector_complex_free(ev);
  gsl_matrix_free(J);
  free(y);
  free(f1);
  free(f2);
  free(first);
  free(count);
  sq__scratch_free(&w);
  return sqrt(best);
}

static int active(const sqState *s) {
  int n = 0;
  for (int i = 0; i < s->ncon; i++) n += s->con[i].active;
  return n;
}

static void test_bound_is_a_bound(void) {
  const double carriers[5] = {0.0, 1e-4, 0.05, 0.0, 1e-4};
  const int npairs[5] = {1, 3, 3, 1, 3}, rigid[5] = {0, 0, 0, 1, 1};
  for (int c = 0; c < 5; c++) {
    sqModel *m = pairs_world(npairs[c], carriers[c], rigid[c]);
    sqState *s;
    sq_state_new(m, &s);
    CHECK(sq_state_refresh_contacts(m, s) == SQ_OK, "contacts");
    CHECK(active(s) >= npairs[c], "%d active contacts", active(s));
    sqScratch w;
    sq__scratch_init(&w, m);
    double bound = sq__omega_bound(m, s, &w), truth = true_omega(m, s);
    printf("pairs %d, carrier %g kg%s: bound %.6g rad/s, true %.6g rad/s (ratio %.3f)\n",
           npairs[c], carriers[c], rigid[c] ? ", rigid scales" : "", bound, truth, bound / truth);
    CHECK(bound >= truth, "the bound %.6g is below the true highest frequency %.6g", bound, truth);
    CHECK(bound <= 1.6 * truth, "the bound %.6g is loose: %.3f x the truth %.6g", bound,
          bound / truth, truth);
    sq__scratch_free(&w);
    sq_state_free(s);
    sq_model_free(m);
  }
}

/* N uncoupled pairs bound like one; on a heavy carrier almost like one. */
static void test_independent_pairs(void) {
  double one = 0.0;
  for (int carrier = 0; carrier < 2; carrier++)
    for (int n = 1; n <= 40; n *= 40) {
      sqModel *m = pairs_world(n, carrier ? 0.5 : 0.0, 0);
      sqState *s;
      sq_state_new(m, &s);
      sq_state_refresh_contacts(m, s);
      sqScratch w;
      sq__scratch_init(&w, m);
      double b = sq__omega_bound(m, s, &w);
      if (n == 1) one = b;
      if (carrier == 0 && n > 1) CHECK(b == one, "%d fixed pairs: %.17g vs one pair %.17g", n, b, one);
      if (carrier == 1 && n > 1)
        CHECK(b <= one * 1.001, "%d pairs on a 0.5 kg carrier: %.6g vs one pair %.6g", n, b, one);
      sq__scratch_free(&w);
      sq_state_free(s);
      sq_model_free(m);
    }
}

/* After a step the scratch's nodes are the accepted state's, the same bits
 * as sq__node's; a state or time it has not seen is computed afresh. */
static void test_node_from(void) {
  sqModel *m = pairs_world(1, 0.0, 0);
  sqState *s = NULL;
  sqIntegrator *in = NULL;
  char err[256];
  sqIntegratorDef id = sq_default_integrator_def();
  id.dt_s = 1e-7;
  CHECK(sq_state_new(m, &s) == SQ_OK, "state");
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_OK, "%s", err);
  int dim = 2 * m->dof;
  double *y = malloc(sizeof(double) * (size_t)dim);
  memcpy(y, s->y, sizeof(double) * (size_t)dim);
  for (int i = m->dof; i < dim; i++) y[i] = 3.0 + 0.5 * (i - m->dof); /* turning: nodes move */
  CHECK(sq_state_set(m, s, 0.0, y) == SQ_OK, "set");
  for (int k = 0; k < 3; k++) CHECK(sq_step(m, s, in, 1.0) == SQ_OK, "step %d", k);
  const sqScratch *w = sq__integrator_scratch(in);
  CHECK(w->key_valid && w->key_t == s->t &&
            memcmp(w->key_y, s->y, sizeof(double) * (size_t)dim) == 0,
        "the scratch holds the accepted state's nodes");
  int same = 1, checked = 0;
  for (int b = 0; b < m->body_count; b++)
    for (int j = -1; j <= m->bodies[b].n + 1; j++) { /* out of range: clamped, as sq__node */
      double x0, y0, x1, y1;
      sq__node(m, s->y, s->t, b, j, &x0, &y0);
      sq__node_from(m, w, s->y, s->t, b, j, &x1, &y1);
      same &= memcmp(&x0, &x1, sizeof x0) == 0 && memcmp(&y0, &y1, sizeof y0) == 0;
      checked++;
    }
  CHECK(same, "a node read from the scratch differs from sq__node's (%d nodes)", checked);
  /* another state, another time: not the scratch's */
  int tip = m->bodies[1].n;
  double xc, yc, xf, yf, xn, yn;
  sq__node_from(m, w, s->y, s->t, 1, tip, &xc, &yc);
  memcpy(y, s->y, sizeof(double) * (size_t)dim);
  y[m->bodies[1].dof0] += 1e-3;
  sq__node_from(m, w, y, s->t, 1, tip, &xf, &yf);
  sq__node(m, y, s->t, 1, tip, &xn, &yn);
  CHECK(xf == xn && yf == yn && (xf != xc || yf != yc),
        "a changed angle: %.17g, %.17g from the scratch against %.17g, %.17g", xf, yf, xn, yn);
  sq__node_from(m, NULL, y, s->t, 1, tip, &xf, &yf);
  CHECK(xf == xn && yf == yn, "without a scratch");
  free(y);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* A state belongs to the model it was made for: stepped, set or read
 * with another model of the same size (16 degrees of freedom as one
 * 16-segment pillar, or as a scale and a pillar of 8) it is refused or
 * read as NaN, never indexed by the other model's bodies (which overran
 * its arrays: a heap corruption). */
static void test_state_of_another_model(void) {
  sqModel *two = pairs_world(1, 0.0, 0);
  sqBodyDef b;
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  char err[256];
  CHECK(sq_pillar_def(&b, seg, 16, 0.0, err, sizeof err) == SQ_OK, "%s", err);
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &b;
  sqModel *one = NULL;
  CHECK(sq_model_build(&w, &one, err, sizeof err) == SQ_OK, "%s", err);
  if (!two || !one) return;
  CHECK(two->dof == one->dof, "the same size: %d and %d dof", two->dof, one->dof);
  sqState *s1 = NULL, *s2 = NULL;
  CHECK(sq_state_new(one, &s1) == SQ_OK && sq_state_new(two, &s2) == SQ_OK, "states");
  sqIntegratorDef d = sq_default_integrator_def();
  d.dt_s = 1e-7;
  sqIntegrator *in = NULL;
  CHECK(sq_integrator_new(two, &d, &in, err, sizeof err) == SQ_OK, "%s", err);
  CHECK(sq_step(two, s1, in, 1.0) == SQ_ERR_INPUT, "sq_step refuses another model's state");
  CHECK(sq_state_time_s(s1) == 0.0, "and leaves it as it was");
  CHECK(sq_step(two, s2, in, 1.0) == SQ_OK && sq_state_time_s(s2) > 0.0, "its own state steps");
  CHECK(sq_advance(two, s2, in, INFINITY) == SQ_ERR_INPUT &&
            sq_advance(two, s2, in, NAN) == SQ_ERR_INPUT,
        "sq_advance to infinity or NaN is refused, not an endless loop");
  double x = 0, y = 0, q[64] = {0};
  sq_state_node(two, s1, 1, 8, &x, &y);
  CHECK(isnan(x) && isnan(y), "a node of another model's state is NaN");
  CHECK(isnan(sq_state_energy(two, s1).kinetic_mJ), "so is its energy");
  CHECK(isnan(sq_state_angle_rad(two, s1, 1, 8)), "and an angle");
  /* and in its own model, a body, node or segment it does not have */
  sq_state_node(two, s2, 2, 0, &x, &y);
  CHECK(isnan(x), "node of body 2 of 2 bodies: NaN");
  sq_state_node(two, s2, 0, 9, &x, &y);
  CHECK(isnan(x), "node 9 of 8 segments: NaN");
  sq_state_node(two, s2, -1, 0, &x, &y);
  CHECK(isnan(x), "body -1: NaN");
  CHECK(isnan(sq_state_angle_rad(two, s2, 0, 0)) && isnan(sq_state_rate_rad_s(two, s2, 0, 9)) &&
            isnan(sq_state_angle_rad(two, s2, 5, 1)),
        "segments 0 and 9 of 8, body 5: NaN");
  sq_state_node(two, s2, 0, 8, &x, &y);
  CHECK(isfinite(x) && isfinite(sq_state_angle_rad(two, s2, 0, 8)), "the last node and segment");
  sq_state_get(two, s1, q);
  CHECK(isnan(q[0]) && isnan(q[2 * two->dof - 1]), "and its vector, m's size of NaN");
  CHECK(sq_state_set(two, s1, 0.0, q) == SQ_ERR_INPUT, "sq_state_set refuses it");
  CHECK(sq_state_copy(two, s2, s1) == SQ_ERR_INPUT, "sq_state_copy refuses it");
  CHECK(sq_state_refresh_contacts(two, s1) == SQ_ERR_INPUT, "refresh refuses it");
  CHECK(sq_static_solve(two, s1, 1e-9, 10) == SQ_ERR_INPUT, "the static solve refuses it");
  sq_integrator_free(in);
  sq_state_free(s1);
  sq_state_free(s2);
  sq_model_free(one);
  sq_model_free(two);
}

/* sq_step's limit for every method: +Inf is no limit (one ordinary step;
 * the implicit and automatic methods used to put the state at t = inf and
 * say SQ_OK), NaN is refused, a limit at the state's time takes no step. */
static void test_step_limits(void) {
  sqModel *m = pairs_world(1, 0.0, 0);
  if (!m) return;
  static const sqIntegratorKind kinds[] = {SQ_INTEGRATOR_RK4, SQ_INTEGRATOR_RKF45,
                                           SQ_INTEGRATOR_RK8PD, SQ_INTEGRATOR_IMPLICIT,
                                           SQ_INTEGRATOR_AUTO};
  for (int k = 0; k < 5; k++) {
    char err[256];
    sqIntegratorDef d = sq_default_integrator_def();
    d.kind = kinds[k];
    d.dt_s = 1e-7;
    d.abs_tol = d.rel_tol = 1e-6;
    sqIntegrator *in = NULL;
    sqState *s = NULL;
    CHECK(sq_integrator_new(m, &d, &in, err, sizeof err) == SQ_OK && sq_state_new(m, &s) == SQ_OK,
          "%s", err);
    if (!in || !s) continue;
    for (int i = 0; i < 3; i++) {
      double t0 = sq_state_time_s(s);
      sqStatus st = sq_step(m, s, in, INFINITY);
      double t = sq_state_time_s(s), x = NAN, y = NAN;
      sq_state_node(m, s, 0, 0, &x, &y);
      CHECK(st == SQ_OK && isfinite(t) && t > t0 && t < 1.0 && isfinite(x) && isfinite(y),
            "method %d, step %d to +Inf: %s, t = %g s, base (%g, %g)", k, i, sq_status_name(st),
            t, x, y);
    }
    double t = sq_state_time_s(s);
    CHECK(sq_step(m, s, in, NAN) == SQ_ERR_INPUT && sq_state_time_s(s) == t,
          "method %d: NaN refused, the state kept", k);
    CHECK(sq_step(m, s, in, t) == SQ_OK && sq_state_time_s(s) == t, "method %d: no step to t", k);
    sq_state_free(s);
    sq_integrator_free(in);
  }
  CHECK(isnan(sq_model_body_length_mm(m, 2)) && isnan(sq_model_body_length_mm(m, -1)) &&
            sq_model_body_length_mm(m, 0) > 0.0,
        "a body the model lacks has no length");
  sq_model_free(m);
}

/* sq_drive names the field at fault, with its value. */
static void test_drive_messages(void) {
  sqModel *m = pairs_world(1, 0.0, 0);
  sqState *s = NULL;
  if (!m || sq_state_new(m, &s) != SQ_OK) return;
  sqObserverDef obs[2] = {sq_default_observer_def(), sq_default_observer_def()};
  obs[0].name = "t_s";
  obs[0].kind = SQ_OBSERVE_TIME;
  obs[1].name = "pair_state";
  obs[1].kind = SQ_OBSERVE_PAIR_STATE;
  obs[1].body = 0;
  obs[1].other = 1;
  for (int c = 0; c < 5; c++) {
    sqDriveDef d = sq_default_drive_def();
    d.t_end_s = 1e-4;
    d.integrator.dt_s = 1e-7;
    d.observer_count = 2;
    d.observers = obs;
    const char *want = "";
    switch (c) {
    case 0: d.stop_observer = 9; want = "stop_observer 9"; break;
    case 1: d.stop_observer = 0; d.stop_at = NAN; want = "stop_at nan"; break;
    case 2: d.rest_rate_rad_s = NAN; want = "rest rate nan"; break;
    case 3: d.observer_count = -1; want = "-1 observers"; break;
    default: d.stop_observer = 1; d.stop_at = 0.0; want = "a label"; break;
    }
    char err[512] = "";
    sqDriveResult res;
    sqStatus st = sq_drive(m, s, &d, NULL, &res, err, sizeof err);
    CHECK(st == SQ_ERR_INPUT && strstr(err, want) && sq_state_time_s(s) == 0.0,
          "drive case %d: %s: '%s' should say '%s'", c, sq_status_name(st), err, want);
  }
  sq_state_free(s);
  sq_model_free(m);
}

/* sq_advance_steps in parts of a few steps reaches the state of one
 * sq_advance, bit for bit, for the fixed, implicit and automatic methods
 * (a caller that returns to its own loop between parts loses nothing);
 * each part takes at most its steps and says whether it arrived. */
static void test_advance_in_parts(void) {
  sqModel *m = pairs_world(1, 0.0, 0);
  if (!m) return;
  static const sqIntegratorKind methods[3] = {SQ_INTEGRATOR_RK4, SQ_INTEGRATOR_IMPLICIT, SQ_INTEGRATOR_AUTO};
  char err[256];
  for (int k = 0; k < 3; k++) {
    sqIntegratorDef d = sq_default_integrator_def();
    d.kind = methods[k];
    d.dt_s = 1e-6;
    if (k > 0) d.abs_tol = d.rel_tol = 1e-6;
    sqIntegrator *a = NULL, *b = NULL;
    sqState *sa = NULL, *sb = NULL;
    CHECK(sq_integrator_new(m, &d, &a, err, sizeof err) == SQ_OK &&
              sq_integrator_new(m, &d, &b, err, sizeof err) == SQ_OK,
          "method %d: %s", methods[k], err);
    CHECK(sq_state_new(m, &sa) == SQ_OK && sq_state_new(m, &sb) == SQ_OK, "states");
    if (!a || !b || !sa || !sb) return;
    const double t_end = 2e-3;
    CHECK(sq_advance(m, sa, a, t_end) == SQ_OK, "method %d: one advance", methods[k]);
    int done = -1, parts = 0, over = 0;
    long last = 0;
    while (done != 1 && parts < 100000) {
      if (sq_advance_steps(m, sb, b, t_end, 7, &done) != SQ_OK) break;
      long steps = (long)sb->stats.steps;
      over |= steps - last > 7 || (done == 0 && steps - last != 7);
      last = steps;
      parts++;
    }
    CHECK(done == 1 && sq_state_time_s(sb) == t_end && !over,
          "method %d: %d parts of at most 7 steps reach t_end (done %d, t %.17g s)", methods[k],
          parts, done, sq_state_time_s(sb));
    CHECK(parts > 2 && (long)sa->stats.steps == last, "method %d: %d parts, %ld and %ld steps",
          methods[k], parts, (long)sa->stats.steps, last);
    double ya[64], yb[64];
    sq_state_get(m, sa, ya);
    sq_state_get(m, sb, yb);
    CHECK(memcmp(ya, yb, sizeof(double) * (size_t)(2 * m->dof)) == 0,
          "method %d: the parts give one advance's bits", methods[k]);
    CHECK(sq_advance_steps(m, sb, b, t_end, 7, &done) == SQ_OK && done == 1 &&
              (long)sb->stats.steps == last,
          "at t_end: no step, done");
    CHECK(sq_advance_steps(m, sb, b, NAN, 7, &done) == SQ_ERR_INPUT && done == 0,
          "a NaN end is refused, done 0");
    sq_state_free(sa);
    sq_state_free(sb);
    sq_integrator_free(a);
    sq_integrator_free(b);
  }
  sq_model_free(m);
}

/* A minimum step above the first step is refused where it would collapse
 * at t = 0, and kept by auto, whose RK4 takes the step over. */
static void test_min_step_above_first(void) {
  sqModel *m = pairs_world(1, 0.0, 0);
  if (!m) return;
  static const sqIntegratorKind kinds[4] = {SQ_INTEGRATOR_RKF45, SQ_INTEGRATOR_RK8PD,
                                            SQ_INTEGRATOR_IMPLICIT, SQ_INTEGRATOR_AUTO};
  char err[256];
  for (int k = 0; k < 4; k++) {
    sqIntegratorDef d = sq_default_integrator_def();
    d.kind = kinds[k];
    d.dt_s = 1e-6;
    d.min_dt_s = 1e-4;
    d.abs_tol = d.rel_tol = 1e-6;
    sqIntegrator *in = NULL;
    err[0] = 0;
    sqStatus st = sq_integrator_new(m, &d, &in, err, sizeof err);
    if (kinds[k] == SQ_INTEGRATOR_AUTO)
      CHECK(st == SQ_OK, "auto keeps min_dt above dt: %s", err);
    else
      CHECK(st == SQ_ERR_INPUT && strstr(err, "min_dt = 0.0001 s is above the first step dt = 1e-06 s"),
            "kind %d: min_dt above dt refused: %s", kinds[k], err);
    d.min_dt_s = 1e-6; /* equal: allowed */
    sq_integrator_free(in);
    in = NULL;
    CHECK(sq_integrator_new(m, &d, &in, err, sizeof err) == SQ_OK, "kind %d: min_dt = dt: %s",
          kinds[k], err);
    sq_integrator_free(in);
  }
  sq_model_free(m);
}

int main(void) {
  test_min_step_above_first();
  test_advance_in_parts();
  test_step_limits();
  test_drive_messages();
  test_state_of_another_model();
  test_node_from();
  test_bound_is_a_bound();
  test_independent_pairs();
  return check_done("test_stability");
}
