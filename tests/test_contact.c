/* test_contact.c: the contact and friction law.
 *
 * A finger (one rigid segment on a base spring) presses its tip on a rail
 * (a rigid two-segment body) that is then dragged one way and back:
 * - stick while the tangential spring loads, then slip, in the direction
 *   that opposes the relative sliding,
 * - while sliding steadily, the base spring balances the moment of the
 *   contact force about the pivot (statics),
 * - the anchor carried across the rail's segment boundary without a jump,
 * - reversal of the sliding direction (stick, then slip the other way).
 * Then a frictionless, undamped pillar bouncing on a rigid wall conserves
 * kinetic + spring + contact energy, and a node never tunnels through; and
 * three bodies (pusher, pillar, stop) give the stiffness of a cantilever,
 * then of a propped cantilever (beam theory). */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static sqModel *build(const sqWorldDef *w) {
  sqModel *m = NULL;
  char err[256];
  CHECK(sq_model_build(w, &m, err, sizeof err) == SQ_OK, "build: %s", err);
  return m;
}

static sqIntegrator *rk4(const sqModel *m, double dt) {
  sqIntegratorDef id = sq_default_integrator_def();
  id.dt_s = dt;
  sqIntegrator *in = NULL;
  char err[256];
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_OK, "integrator: %s", err);
  return in;
}

/* the finger's tip contact on the rail, or -1 */
static int tip_contact(const sqState *s, sqContactInfo *c) {
  for (int i = 0; i < sq_state_contact_count(s); i++) {
    sq_state_contact(s, i, c);
    if (c->node_body == 1 && c->node == 1 && c->active) return i;
  }
  return -1;
}

static void test_friction_law(void) {
  /* rail: x from -2 to 2 at y = 0, two 2 mm segments; dragged +1 mm then back */
  static const double t[] = {0.0, 4e-3, 14e-3, 16e-3, 26e-3};
  static const double dx[] = {0.0, 0.0, 1.0, 1.0, 0.0};
  static const double dy[] = {0.0, 0.0, 0.0, 0.0, 0.0};
  sqBodyDef b[2];
  sqSegmentDef rail[2] = {{2.0, 1.0, 5.0, 0.0, SQ_SECTION_RECT}, {2.0, 1.0, 5.0, 0.0, SQ_SECTION_RECT}};
  sqSegmentDef finger = {5.0, 0.5, 2.0, 0.0, SQ_SECTION_RECT};
  b[0] = sq_default_body_def();
  b[0].name = "rail";
  b[0].segment_count = 2;
  b[0].segments = rail;
  b[0].youngs_modulus_MPa = 1e4;
  b[0].density_kg_m3 = 1000;
  b[0].kinematic = 1;
  b[0].group = 1;
  b[0].initial_direction_deg = b[0].rest_direction_deg = 0.0;
  b[0].path.kind = SQ_PATH_TABLE;
  b[0].path.x0_mm = -2.0;
  b[0].path.table = (sqPathTable){5, t, dx, dy};
  /* finger: 5 mm at 60 deg below the horizontal, tip at x = 0.3 (arc 2.3
   * on the rail) just touching (d = d_ref); its spring rests 0.6 deg lower,
   * so it presses the tip onto the rail */
  double L = 5.0, a = -60.0 * PI / 180, dref = 0.009;
  b[1] = sq_default_body_def();
  b[1].name = "finger";
  b[1].segment_count = 1;
  b[1].segments = &finger;
  b[1].youngs_modulus_MPa = 1e4;
  b[1].density_kg_m3 = 2000;
  b[1].damping_ratio = 0.7;
  b[1].base_stiffness_Nmm_per_rad = 10.0;
  b[1].group = 2;
  b[1].initial_direction_deg = -60.0;
  b[1].rest_direction_deg = -60.6;
  b[1].path.x0_mm = 0.3 - L * cos(a);
  b[1].path.y0_mm = dref - L * sin(a);
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2;
  w.bodies = b;
  double mu = 0.2;
  w.pair_count = 0; /* every pair: the world default */
  w.contact.other.Ks_N_per_mm = 1.0; /* soft, so the stick phase spans many steps */
  /* a normal dashpot near critical for the tip's bounce on the rail (the
   * finger's contact mode rings at ~5e5 rad/s otherwise), so that the
   * sliding is quasi-static and statics applies */
  w.contact.other.damping_Ns_per_mm = 3e-3;
  w.contact.other.mu = mu;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  sqIntegrator *in = rk4(m, 2e-7);
  sqContactInfo c;
  int saw_stick_loading = 0, saw_slip_pos = 0, saw_slip_neg = 0, saw_stick_reversal = 0;
  int crossed = 0, seg_prev = -1, lost = 0, order_ok = 1;
  double max_balance_err = 0.0, T_prev = NAN, max_jump = 0.0;
  int n_balance = 0;
  double last_double = -1.0;
  int phase = 0; /* 0 settle, 1 drag +, 2 hold, 3 drag back */
  while (sq_state_time_s(s) < 26e-3) {
    CHECK(sq_step(m, s, in, 1.0) == SQ_OK, "step");
    double tt = sq_state_time_s(s);
    phase = tt < 4e-3 ? 0 : tt < 14e-3 ? 1 : tt < 16e-3 ? 2 : 3;
    if (tip_contact(s, &c) < 0) {
      if (tt > 1e-3) {
        if (lost < 3) printf("tip off the rail at t = %.7f s\n", tt);
        lost++;
      }
      continue;
    }
    double cap = mu * c.normal_N, T = c.tangential_N;
    /* quasi-static moment balance about the finger's pivot: the base
     * spring carries the moment of the contact force (normal and friction)
     * at the tip, r x F = k (phi - phi_rest); a statics result the
     * dynamics must reproduce while the tip slides steadily */
    double since = phase == 1 ? tt - 4e-3 : tt - 16e-3; /* time into a drag */
    /* the tip alone on the rail for 0.5 ms (not the rail's joint passing
     * under it, and its transient gone) */
    int single = 1;
    for (int i = 0; i < sq_state_contact_count(s); i++) {
      sqContactInfo q;
      sq_state_contact(s, i, &q);
      if (q.active && q.node_body == 0) single = 0;
    }
    if (!single) last_double = tt;
    single = single && tt - last_double > 0.5e-3;
    if ((phase == 1 || phase == 3) && c.slipping && since > 1e-3 && single) {
      double phi = sq_state_angle_rad(m, s, 1, 1), bx, by, tx, ty;
      sq_state_node(m, s, 1, 0, &bx, &by);
      sq_state_node(m, s, 1, 1, &tx, &ty);
      double M = (tx - bx) * c.fy_N - (ty - by) * c.fx_N;
      n_balance++;
      double spring = 10.0 * (phi - (-60.6 * PI / 180));
      double e = fabs(spring - M) / fabs(M);
      if (e > max_balance_err) max_balance_err = e;
    }
    if (phase == 1 && !c.slipping && fabs(T) > 0.1 * cap && fabs(T) < 0.9 * cap) saw_stick_loading = 1;
    if (phase == 1 && c.slipping && T > 0) saw_slip_pos = 1;
    if (phase == 3 && !c.slipping && saw_slip_pos && !saw_slip_neg) saw_stick_reversal = 1;
    if (phase == 3 && c.slipping && T < 0) {
      saw_slip_neg = 1;
      if (!saw_stick_reversal) order_ok = 0;
    }
    /* the rail moves +x under the tip: the contact runs from segment 2 onto 1 */
    if (seg_prev == 2 && c.segment == 1) crossed = 1;
    if (isfinite(T_prev) && (phase == 1 || phase == 3) && c.slipping) {
      double j = fabs(T - T_prev);
      if (j > max_jump) max_jump = j;
    }
    seg_prev = c.segment;
    T_prev = T;
  }
  /* the rail dragged +x pulls the tip along +x: friction on the node is +x */
  CHECK(lost == 0, "the tip lost contact %d times", lost);
  CHECK(saw_stick_loading, "a stick phase with 0.1 mu N < |T| < 0.9 mu N while loading");
  CHECK(saw_slip_pos, "slip while dragged +x");
  CHECK(saw_slip_neg, "slip the other way after the reversal");
  CHECK(saw_stick_reversal && order_ok, "the reversal passes through stick before slipping back");
  printf("sliding finger: moment balance within %.3g of r x F over %d steps\n", max_balance_err,
         n_balance);
  CHECK(n_balance > 10000, "steady sliding seen: %d steps", n_balance);
  CHECK(max_balance_err < 5e-3, "spring moment = moment of the contact force: worst %.3g",
        max_balance_err);
  CHECK(crossed, "the contact crossed the rail's segment boundary");
  CHECK(max_jump < 0.05 * mu * c.normal_N, "no jump in T while sliding across: %.3g N", max_jump);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

static double total(sqEnergy e) {
  return e.kinetic_mJ + e.spring_mJ + e.gravity_mJ + e.load_mJ + e.contact_mJ;
}

/* A frictionless undamped pillar, bent and released, strikes a rigid wall
 * and bounces: the energy exchanged with the penalty spring comes back. */
static void test_frictionless_energy(void) {
  sqBodyDef b[2];
  sqSegmentDef seg[SQ_MAX_SEGMENTS], wall = {3.0, 1.0, 5.0, 0.0, SQ_SECTION_RECT};
  char err[256];
  sq_pillar_def(&b[0], seg, 8, 0.0, err, sizeof err);
  b[0].damping_ratio = 0.0;
  b[1] = sq_default_body_def();
  b[1].name = "wall";
  b[1].segment_count = 1;
  b[1].segments = &wall;
  b[1].youngs_modulus_MPa = 1e4;
  b[1].density_kg_m3 = 1000;
  b[1].kinematic = 1;
  b[1].group = 3;
  b[1].material = SQ_MAT_GLASS;
  b[1].initial_direction_deg = b[1].rest_direction_deg = -90.0; /* top down: normal faces -x */
  b[1].path.x0_mm = 0.05;
  b[1].path.y0_mm = 4.5;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2;
  w.bodies = b;
  w.pair_count = 0;
  w.contact.other.mu = 0.0;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  double a[8];
  for (int j = 0; j < 8; j++) a[j] = PI / 2 + 0.05 * (j + 0.5) / 8.0; /* leaning -x */
  sq_state_set_angles(m, s, 0, a);
  sq_state_refresh_contacts(m, s);
  double e0 = total(sq_state_energy(m, s)), drift = 0.0, xmax = -1.0;
  int contacts = 0, was = 0;
  sqIntegrator *in = rk4(m, 5e-8);
  while (sq_state_time_s(s) < 3e-3) {
    CHECK(sq_step(m, s, in, 1.0) == SQ_OK, "step");
    double d = fabs(total(sq_state_energy(m, s)) - e0) / e0;
    if (d > drift) drift = d;
    int on = 0;
    for (int i = 0; i < sq_state_contact_count(s); i++) {
      sqContactInfo c;
      sq_state_contact(s, i, &c);
      on |= c.active;
    }
    contacts += on && !was;
    was = on;
    for (int k = 0; k <= 8; k++) {
      double x, y;
      sq_state_node(m, s, 0, k, &x, &y);
      if (y > 1.5 && x > xmax) xmax = x;
    }
  }
  printf("frictionless bounce: %d impacts, energy drift %.3e, deepest x %.6f mm\n", contacts, drift,
         xmax);
  CHECK(contacts >= 2, "the pillar struck the wall %d times", contacts);
  CHECK(drift < 1e-4, "energy drift %.3e over the bounces", drift);
  CHECK(xmax < 0.05, "no node passed the wall: deepest x = %.6f mm", xmax);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

/* Least-squares slope of y over x for x in (lo, hi]. */
static double slope(const double *x, const double *y, int n, double lo, double hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (int i = 0; i < n; i++) {
    if (!(x[i] > lo && x[i] <= hi)) continue;
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    k++;
  }
  CHECK(k >= 10, "%d points for the slope in (%g, %g]", k, lo, hi);
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

typedef struct {
  int n;
  double u[20000], F[20000];
} Push;

static int keep_push(void *user, const sqRow *r) {
  Push *p = user;
  if (p->n < 20000 && isfinite(r->values[1])) {
    p->u[p->n] = r->values[1];
    p->F[p->n] = r->values[2];
    p->n++;
  }
  return 0;
}

/* Three bodies: a rigid pusher drives a clamped pillar at height a into a
 * rigid stop at height b on its far side.  Quasi-static and frictionless,
 * the force rises at the cantilever's stiffness until the pillar reaches
 * the stop, then at the stiffness of a propped cantilever (Euler-Bernoulli,
 * with the two penalty springs of K_n in series and at the prop):
 *   delta/P = c_aa - c_ab^2 / (c_bb + 1/K_n) + 1/K_n,
 *   c_aa = a^3/3EI, c_ab = a^2 (3b - a)/6EI, c_bb = b^3/3EI. */
static void test_propped_cantilever(void) {
  /* a and b between nodes of the 16-segment pillar, and the two rigid
   * bodies horizontal, pointing away from it: only their end nodes touch
   * it, and no pillar node comes within the band of their segments */
  const double a = 2.1, b = 3.6, EI = 2280.0 * 24.2 * pow(0.12, 3) / 12.0, Kn = 930.0;
  const int n = 16;
  sqBodyDef bd[3];
  sqSegmentDef ps[SQ_MAX_SEGMENTS], rod = {5.0, 1.0, 5.0, 0.0, SQ_SECTION_RECT};
  char err[256];
  sq_pillar_def(&bd[0], ps, n, 0.0, err, sizeof err);
  for (int k = 1; k < 3; k++) {
    bd[k] = sq_default_body_def();
    bd[k].segment_count = 1;
    bd[k].segments = &rod;
    bd[k].youngs_modulus_MPa = 7e4;
    bd[k].density_kg_m3 = 2500;
    bd[k].kinematic = 1;
    bd[k].group = 2 + k;
    bd[k].material = SQ_MAT_GLASS;
  }
  bd[1].name = "pusher"; /* its end node touches the pillar's face at a */
  bd[1].initial_direction_deg = bd[1].rest_direction_deg = 180.0;
  bd[1].path = (sqPathDef){SQ_PATH_CONSTANT_VELOCITY, -0.009, a, 2.0, 0.0, {0, NULL, NULL, NULL}};
  bd[2].name = "stop"; /* its end node, 10 um clear of the far face at b */
  bd[2].initial_direction_deg = bd[2].rest_direction_deg = 0.0;
  bd[2].path.x0_mm = 0.019;
  bd[2].path.y0_mm = b;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 3;
  w.bodies = bd;
  w.pair_count = 0;
  w.contact.other.mu = 0.0;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  sqObserverDef obs[3];
  for (int k = 0; k < 3; k++) obs[k] = sq_default_observer_def();
  obs[0] = (sqObserverDef){"t_s", SQ_OBSERVE_TIME, 0, 0, 0, 1.0, 0.0, -1, -1};
  obs[1] = (sqObserverDef){"u_mm", SQ_OBSERVE_NODE_X, 1, 0, 0, 1.0, 0.009, -1, -1};
  obs[2] = (sqObserverDef){"F_N", SQ_OBSERVE_PAIR_FX, 1, 0, 0, 1.0, 0.0, -1, -1};
  sqDriveDef dd = sq_default_drive_def();
  dd.t_end_s = 0.03;
  dd.output_interval_s = 2e-6;
  dd.integrator.dt_s = 1.25e-7;
  dd.observer_count = 3;
  dd.observers = obs;
  static Push push;
  push.n = 0;
  sqDriveCallbacks cb = {.sample = keep_push, .user = &push};
  sqDriveResult res;
  res.engagements = NULL;
  sqStatus st = sq_drive(m, s, &dd, &cb, &res, err, sizeof err);
  CHECK(st == SQ_OK, "propped cantilever drive: %s %s", sq_status_name(st), err);
  double caa = a * a * a / (3 * EI), cab = a * a * (3 * b - a) / (6 * EI), cbb = b * b * b / (3 * EI);
  double k1 = 1.0 / (caa + 1.0 / Kn), k2 = 1.0 / (caa - cab * cab / (cbb + 1.0 / Kn) + 1.0 / Kn);
  /* the stop engages when the pillar at b has moved 10 um: u = 10 um c_aa / c_ab */
  double u_stop = 0.010 * caa / cab;
  double s1 = slope(push.u, push.F, push.n, 0.1 * u_stop, 0.8 * u_stop);
  double s2 = slope(push.u, push.F, push.n, 2.5 * u_stop, 0.055);
  printf("pusher, pillar, stop: slope %.4f N/mm before the stop (beam theory %.4f), %.4f after "
         "(propped cantilever %.4f)\n", s1, k1, s2, k2);
  CHECK_CLOSE(s1, k1, 0.01, "cantilever stiffness before the stop");
  CHECK_CLOSE(s2, k2, 0.01, "propped-cantilever stiffness after it");
  CHECK(s2 > 5 * s1, "the stop stiffens the pillar: %.3g vs %.3g", s2, s1);
  sq_state_free(s);
  sq_model_free(m);
}

int main(void) {
  test_propped_cantilever();
  test_friction_law();
  test_frictionless_energy();
  return check_done("test_contact");
}
