/* test_contact.c: the contact and friction law.
 *
 * A finger (one rigid segment on a base spring) presses its tip on a rail
 * (a rigid two-segment body) that is then dragged one way and back:
 * - stick below mu N (|T| < mu N while the tangential spring loads),
 * - slip at mu N (|T| = mu N while sliding),
 * - the anchor carried across the rail's segment boundary without a jump,
 * - reversal of the sliding direction (stick, then slip the other way).
 * Then a frictionless, undamped pillar bouncing on a rigid wall conserves
 * kinetic + spring + contact energy, and a node never tunnels through. */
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
  b[0] = sq_default_body_def();
  b[0].name = "rail";
  b[0].segment_count = 2;
  b[0].segments[0] = b[0].segments[1] = (sqSegmentDef){2.0, 1.0, 5.0, 0.0, SQ_SECTION_RECT};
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
  b[1].segments[0] = (sqSegmentDef){L, 0.5, 2.0, 0.0, SQ_SECTION_RECT};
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
  w.contact.Ks_N_per_mm = 1.0; /* soft, so the stick phase spans many steps */
  double mu = 0.2;
  for (int i = 0; i < SQ_MAT_COUNT; i++)
    for (int j = 0; j < SQ_MAT_COUNT; j++) w.contact.mu[i][j] = mu;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  sqIntegrator *in = rk4(m, 2e-7);
  sqContactInfo c;
  int saw_stick_loading = 0, saw_slip_pos = 0, saw_slip_neg = 0, saw_stick_reversal = 0;
  int crossed = 0, seg_prev = -1, lost = 0, order_ok = 1;
  double max_slip_err = 0.0, T_prev = NAN, max_jump = 0.0;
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
    if (c.slipping) {
      double e = fabs(fabs(T) - cap) / cap;
      if (e > max_slip_err) max_slip_err = e;
    } else {
      CHECK(fabs(T) <= cap * (1 + 1e-12), "stick above mu N: %g > %g", fabs(T), cap);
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
  CHECK(max_slip_err < 1e-12, "slipping |T| = mu N: worst relative error %.3g", max_slip_err);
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
  char err[256];
  sq_pillar_def(&b[0], 8, 0.0, err, sizeof err);
  b[0].damping_ratio = 0.0;
  b[1] = sq_default_body_def();
  b[1].name = "wall";
  b[1].segment_count = 1;
  b[1].segments[0] = (sqSegmentDef){3.0, 1.0, 5.0, 0.0, SQ_SECTION_RECT};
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
  memset(w.contact.mu, 0, sizeof w.contact.mu);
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

int main(void) {
  test_friction_law();
  test_frictionless_energy();
  return check_done("test_contact");
}
