/* test_carrier.c: chains riding a carrier (docs/model.md#carriers) against
 * results that do not come from the code: a pendulum on a free cart, the
 * conservation of momentum and energy of a free system, the same motion on a
 * prescribed carrier as on the base's own path, the weight a carrier feels,
 * an applied force's impulse, a kinematic rider's contact force. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define G 9806.65

static sqModel *build(const sqWorldDef *w) {
  char err[512] = "";
  sqModel *m = NULL;
  sqStatus st = sq_model_build(w, &m, err, sizeof err);
  CHECK(st == SQ_OK, "model: %s", err);
  return m;
}

static sqIntegrator *integ(const sqModel *m, double dt) {
  sqIntegratorDef d = sq_default_integrator_def();
  d.dt_s = dt;
  d.check_every = 0;
  sqIntegrator *in = NULL;
  char err[256];
  CHECK(sq_integrator_new(m, &d, &in, err, sizeof err) == SQ_OK, "%s", err);
  return in;
}

/* a uniform rod: L mm, 1 x 0.5 mm section, steel-like density */
static sqBodyDef rod(sqSegmentDef *seg, int n, double L, double dir_deg) {
  sqBodyDef d = sq_default_body_def();
  for (int j = 0; j < n; j++) seg[j] = (sqSegmentDef){L / n, 0.5, 1.0, 0.0, SQ_SECTION_RECT};
  d.segment_count = n;
  d.segments = seg;
  d.youngs_modulus_MPa = 1000;
  d.density_kg_m3 = 7800;
  d.base_stiffness_Nmm_per_rad = 1e-6;
  d.rest_direction_deg = dir_deg;
  d.initial_direction_deg = dir_deg;
  return d;
}

/* Period from upward zero crossings of segment 1's angle about ref. */
static double period(const sqModel *m, sqState *s, sqIntegrator *in, double ref, double t_end) {
  double prev = sq_state_angle_rad(m, s, 0, 1) - ref, tprev = 0.0, tc[8];
  int n = 0;
  while (sq_state_time_s(s) < t_end && n < 5) {
    CHECK(sq_step(m, s, in, t_end) == SQ_OK, "step");
    double a = sq_state_angle_rad(m, s, 0, 1) - ref, t = sq_state_time_s(s);
    if (prev < 0 && a >= 0) tc[n++] = tprev + (t - tprev) * (-prev) / (a - prev);
    prev = a;
    tprev = t;
  }
  CHECK(n == 5, "found %d zero crossings", n);
  return (tc[4] - tc[0]) / 4.0;
}

/* A rod hanging from a cart that slides freely in x.  Linearised about the
 * vertical (theta = phi + pi/2), with h = L/2 and J_O the rod's inertia
 * about the pivot:
 *   (M + m) x'' + m h theta'' = 0,  m h x'' + J_O theta'' = -(m g h + k) theta
 * so w^2 = (m g h + k) / (J_O - m^2 h^2 / (M + m)); a fixed cart gives
 * w^2 = (m g h + k) / J_O. */
static void test_pendulum_on_cart(void) {
  double L = 20.0, rho = 7800e-12, mass = rho * 1.0 * 0.5 * L, h = L / 2;
  double J = mass * L * L / 3.0 + rho * L * (1.0 * 0.125 / 12.0), k = 1e-6;
  for (int v = 0; v < 4; v++) { /* held or free cart; one segment, or 8 locked (rigid) */
    int fixed = v & 1, n = v & 2 ? 8 : 1;
    sqSegmentDef seg[8];
    sqBodyDef d = rod(seg, n, L, -90.0);
    d.rigid = n > 1; /* the same J_O: m L^2/3 + rho L I_A */
    d.initial_direction_deg = -90.3; /* 0.3 deg: finite-amplitude error ~ 2e-6 */
    d.carrier = 0;
    sqCarrierDef c = sq_default_carrier_def();
    c.name = "cart";
    c.mass_kg = mass / 1e-3; /* as heavy as the rod: a strong coupling */
    c.free_x = !fixed;
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = &d;
    w.carrier_count = 1;
    w.carriers = &c;
    w.gravity_mm_s2[1] = -G;
    sqModel *m = build(&w);
    CHECK(sq_model_dof(m) == n + !fixed, "dof %d", sq_model_dof(m));
    sqState *s;
    sq_state_new(m, &s);
    double M = mass;
    double w2 = fixed ? (mass * G * h + k) / J : (mass * G * h + k) / (J - mass * mass * h * h / (M + mass));
    double T = 2 * PI / sqrt(w2);
    sqIntegrator *in = integ(m, T / 4000);
    CHECK_CLOSE(period(m, s, in, -PI / 2, 10 * T), T, 1e-5,
                fixed ? (n > 1 ? "rigid 8-segment pendulum on a held cart" : "pendulum on a held cart")
                      : (n > 1 ? "rigid 8-segment pendulum on a free cart" : "pendulum on a free cart"));
    if (!fixed) { /* the cart moves opposite to the bob, with no net drift of the centre of mass */
      double x, vx;
      sq_state_carrier(m, s, 0, &x, NULL, &vx, NULL);
      CHECK(fabs(x) > 0.0, "the cart moved");
    }
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(m);
  }
}

/* Linear momentum of the carrier and its riders (t*mm/s), from nodes. */
static void momentum(const sqModel *m, const sqState *s, const double *seg_mass, double P[2]) {
  double vx, vy, cm = 0.0;
  sq_state_carrier(m, s, 0, NULL, NULL, &vx, &vy);
  (void)cm;
  P[0] = P[1] = 0.0;
  for (int b = 0; b < sq_model_body_count(m); b++) {
    double bx = vx, by = vy; /* node 0 rides the carrier */
    for (int j = 1; j <= sq_model_segment_count(m, b); j++) {
      double a = sq_state_angle_rad(m, s, b, j), om = sq_state_rate_rad_s(m, s, b, j);
      double ds = sq_model_body_length_mm(m, b) / sq_model_segment_count(m, b);
      double cx = bx - 0.5 * ds * om * sin(a), cy = by + 0.5 * ds * om * cos(a);
      P[0] += seg_mass[j - 1] * cx;
      P[1] += seg_mass[j - 1] * cy;
      bx -= ds * om * sin(a);
      by += ds * om * cos(a);
    }
  }
}

/* No gravity, no contact: a free carrier with two springy chains that start
 * bent and turning.  Momentum and energy are conserved by the equations;
 * RK4 conserves them to its order, so the drift must fall ~16x when the
 * step halves (a wrong carrier equation leaves an O(1) drift). */
static void free_system_drift(double dt, double *dP, double *dE) {
  sqSegmentDef s1[3], s2[3];
  sqBodyDef d[2] = {rod(s1, 3, 12.0, 80.0), rod(s2, 3, 12.0, -60.0)};
  for (int b = 0; b < 2; b++) {
    d[b].carrier = 0;
    d[b].base_stiffness_Nmm_per_rad = 2.0;
  }
  d[1].path.x0_mm = 5.0;
  sqCarrierDef c = sq_default_carrier_def();
  c.mass_kg = 2e-4;
  c.free_x = c.free_y = 1;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2;
  w.bodies = d;
  w.carrier_count = 1;
  w.carriers = &c;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  int n = sq_model_state_size(m);
  CHECK(n == 2 * (6 + 2), "state size %d", n);
  double *y = calloc((size_t)n, sizeof(double));
  sq_state_get(m, s, y);
  for (int i = 0; i < 6; i++) y[n / 2 + i] = 30.0 * (i % 2 ? 1 : -1) + 5.0 * i; /* rates */
  y[2] += 0.3;
  y[n / 2 + 6] = 40.0; /* the carrier moves too */
  CHECK(sq_state_set(m, s, 0.0, y) == SQ_OK, "set");
  sqSegmentProps p;
  double seg_mass[3];
  for (int j = 0; j < 3; j++) {
    sq_model_segment(m, 0, j + 1, &p);
    seg_mass[j] = p.mass_kg * 1e-3;
  }
  double P0[2], P1[2], Mc = 2e-7, vx, vy;
  momentum(m, s, seg_mass, P0);
  sq_state_carrier(m, s, 0, NULL, NULL, &vx, &vy);
  P0[0] += Mc * vx;
  P0[1] += Mc * vy;
  sqEnergy e0 = sq_state_energy(m, s);
  CHECK(e0.kinetic_mJ > 0.5 * Mc * 40.0 * 40.0, "the carrier's kinetic energy is counted");
  sqIntegrator *in = integ(m, dt);
  CHECK(sq_advance(m, s, in, 0.02) == SQ_OK, "advance");
  momentum(m, s, seg_mass, P1);
  sq_state_carrier(m, s, 0, NULL, NULL, &vx, &vy);
  P1[0] += Mc * vx;
  P1[1] += Mc * vy;
  sqEnergy e1 = sq_state_energy(m, s);
  double E0 = e0.kinetic_mJ + e0.spring_mJ, E1 = e1.kinetic_mJ + e1.spring_mJ;
  *dP = hypot(P1[0] - P0[0], P1[1] - P0[1]) / hypot(P0[0], P0[1]);
  *dE = fabs(E1 - E0) / E0;
  free(y);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
}

static void test_free_system_conserves(void) {
  double p1, e1, p2, e2;
  free_system_drift(4e-6, &p1, &e1);
  free_system_drift(2e-6, &p2, &e2);
  CHECK(p1 < 1e-5 && e1 < 1e-5, "drift at 4 us: momentum %.3g, energy %.3g (relative)", p1, e1);
  printf("drift: momentum %.3g -> %.3g, energy %.3g -> %.3g\n", p1, p2, e1, e2);
  CHECK(p2 < p1 / 10 && e2 < e1 / 10,
        "fourth order: momentum drift %.3g -> %.3g, energy %.3g -> %.3g when dt halves", p1, p2,
        e1, e2);
}

/* A chain on a carrier whose coordinates follow a path moves exactly as the
 * same chain on that path of its own. */
static void test_prescribed_carrier_is_a_path(void) {
  sqSegmentDef s1[4], s2[4];
  sqBodyDef own = rod(s1, 4, 10.0, 60.0), ride = rod(s2, 4, 10.0, 60.0);
  own.base_stiffness_Nmm_per_rad = ride.base_stiffness_Nmm_per_rad = 3.0;
  own.path.kind = SQ_PATH_CONSTANT_VELOCITY;
  own.path.x0_mm = 1.0;
  own.path.vx_mm_s = 50.0;
  own.path.vy_mm_s = -20.0;
  ride.carrier = 0;
  ride.path.x0_mm = 0.5; /* the offset from the carrier */
  sqCarrierDef c = sq_default_carrier_def();
  c.path = own.path;
  c.path.x0_mm = 0.5;
  double ang[2][4];
  for (int k = 0; k < 2; k++) {
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = k ? &ride : &own;
    w.carrier_count = k;
    w.carriers = &c;
    w.gravity_mm_s2[1] = -G;
    sqModel *m = build(&w);
    sqState *s;
    sq_state_new(m, &s);
    sqIntegrator *in = integ(m, 1e-6);
    CHECK(sq_advance(m, s, in, 0.01) == SQ_OK, "advance");
    for (int j = 0; j < 4; j++) ang[k][j] = sq_state_angle_rad(m, s, 0, j + 1);
    double x, y;
    sq_state_node(m, s, 0, 0, &x, &y);
    CHECK(fabs(x - (1.0 + 50.0 * 0.01)) < 1e-12 && fabs(y + 0.2) < 1e-12, "base at (%g, %g)", x, y);
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(m);
  }
  for (int j = 0; j < 4; j++)
    CHECK(fabs(ang[0][j] - ang[1][j]) < 1e-13, "segment %d: %.17g on its path, %.17g on the carrier",
          j + 1, ang[0][j], ang[1][j]);
}

typedef struct {
  double last[8];
} Rows;

static int keep_row(void *u, const sqRow *r) {
  Rows *o = u;
  for (int i = 0; i < r->count && i < 8; i++) o->last[i] = r->values[i];
  return 0;
}

/* A chain hanging at rest from a held carrier pulls it down with its weight;
 * then released in x under a pull F with no gravity, the whole system's
 * momentum grows as F t (here measured through the carrier's velocity of a
 * rigid-enough chain: v = F t / (M + m)). */
static void test_weight_and_pull(void) {
  sqSegmentDef seg[4];
  sqBodyDef d = rod(seg, 4, 16.0, -90.0);
  d.base_stiffness_Nmm_per_rad = 50.0;
  d.damping_ratio = 0.5;
  d.carrier = 0;
  sqCarrierDef c = sq_default_carrier_def();
  c.mass_kg = 0.01;
  double mass = 7800e-12 * 0.5 * 16.0; /* t */
  sqObserverDef obs[3];
  for (int i = 0; i < 3; i++) obs[i] = sq_default_observer_def();
  obs[0].name = "fx_N";
  obs[0].kind = SQ_OBSERVE_CARRIER_FX;
  obs[1].name = "fy_N";
  obs[1].kind = SQ_OBSERVE_CARRIER_FY;
  obs[2].name = "vx_mm_s";
  obs[2].kind = SQ_OBSERVE_CARRIER_VX;
  for (int pull = 0; pull < 2; pull++) {
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = &d;
    w.carrier_count = 1;
    c.free_x = pull;
    c.fx_N = pull ? 0.02 : 0.0;
    c.release_s = pull ? 0.01 : 0.0;
    w.carriers = &c;
    if (!pull) w.gravity_mm_s2[1] = -G;
    sqModel *m = build(&w);
    sqState *s;
    sq_state_new(m, &s);
    sqDriveDef dd = sq_default_drive_def();
    dd.t_end_s = 0.05;
    dd.integrator.dt_s = 1e-6;
    dd.observer_count = 3;
    dd.observers = obs;
    Rows rows;
    sqDriveCallbacks cb = {.sample = keep_row, .user = &rows};
    sqDriveResult res;
    res.engagements = NULL;
    char err[256];
    CHECK(sq_drive(m, s, &dd, &cb, &res, err, sizeof err) == SQ_OK, "drive: %s", err);
    if (!pull) {
      CHECK(fabs(rows.last[0]) < 1e-12, "hanging chain: no x force (%g)", rows.last[0]);
      CHECK_CLOSE(rows.last[1], -mass * G, 1e-9, "hanging chain: its weight on the carrier");
    } else {
      double v = 0.02 * (0.05 - 0.01) / (mass + 1e-5);
      /* the chain sways behind, so the carrier's own velocity is close to the mean */
      CHECK_CLOSE(rows.last[2], v, 0.05, "pulled carrier: velocity F t / (M + m)");
      double x;
      sq_state_carrier(m, s, 0, &x, NULL, NULL, NULL);
      CHECK(x > 0.0, "it moved after release");
    }
    sq_state_free(s);
    sq_model_free(m);
  }
}

/* A rigid plate riding a carrier, pushed by a force F into a pillar: at
 * rest the pillar holds it, so the contact forces on the plate, which act
 * on the carrier, add up to -F. */
static void test_kinematic_rider(void) {
  sqSegmentDef ps[8], plate_seg = {2.0, 0.2, 5.0, 0.0, SQ_SECTION_RECT};
  char err[256];
  sqBodyDef b[2];
  CHECK(sq_pillar_def(&b[0], ps, 8, 0.0, err, sizeof err) == SQ_OK, "%s", err);
  b[0].damping_ratio = 1.0;
  b[1] = sq_default_body_def();
  b[1].name = "plate";
  b[1].segment_count = 1;
  b[1].segments = &plate_seg;
  b[1].youngs_modulus_MPa = 1e4;
  b[1].density_kg_m3 = 1000;
  b[1].kinematic = 1;
  b[1].group = 3;
  b[1].initial_direction_deg = b[1].rest_direction_deg = -90.0;
  b[1].carrier = 0;
  sqCarrierDef c = sq_default_carrier_def();
  c.mass_kg = 1e-4;
  c.free_x = 1;
  c.fx_N = 0.05;
  c.force_ramp_s = 0.01;
  c.path.x0_mm = -0.02; /* the plate's face 0.02 mm from the pillar, x = -0.02 */
  c.path.y0_mm = 3.5;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2;
  w.bodies = b;
  w.carrier_count = 1;
  w.carriers = &c;
  sqModel *m = build(&w);
  sqState *s;
  sq_state_new(m, &s);
  sqObserverDef obs[2] = {sq_default_observer_def(), sq_default_observer_def()};
  obs[0].name = "fx_N";
  obs[0].kind = SQ_OBSERVE_CARRIER_FX;
  obs[1].name = "on_pillar_N";
  obs[1].kind = SQ_OBSERVE_PAIR_FX;
  obs[1].body = 1;
  obs[1].other = 0;
  sqDriveDef dd = sq_default_drive_def();
  dd.t_end_s = 0.3;
  dd.integrator.dt_s = 5e-7;
  dd.observer_count = 2;
  dd.observers = obs;
  Rows rows;
  sqDriveCallbacks cb = {.sample = keep_row, .user = &rows};
  sqDriveResult res;
  res.engagements = NULL;
  CHECK(sq_drive(m, s, &dd, &cb, &res, err, sizeof err) == SQ_OK, "drive: %s (%s)", err,
        res.end_reason);
  CHECK_CLOSE(rows.last[0], -0.05, 0.01, "the pillar's reaction reaches the carrier");
  CHECK_CLOSE(rows.last[1], 0.05, 0.01, "the plate pushes the pillar with F");
  sq_state_free(s);
  sq_model_free(m);
}

/* Bad carrier definitions are refused, naming what is wrong. */
static void test_bad_definitions(void) {
  sqSegmentDef seg[2];
  sqBodyDef d = rod(seg, 2, 10.0, 90.0);
  sqCarrierDef c = sq_default_carrier_def();
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &d;
  w.carrier_count = 1;
  w.carriers = &c;
  char err[512];
  sqModel *m = NULL;
  d.carrier = 1;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "carrier 1"),
        "a carrier that does not exist: %s", err);
  d.carrier = 0;
  d.path.kind = SQ_PATH_CONSTANT_VELOCITY;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "SQ_PATH_FIXED"),
        "a rider with a path of its own: %s", err);
  d.path.kind = SQ_PATH_FIXED;
  c.mass_kg = 0.0;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "mass"),
        "a massless carrier: %s", err);
  c.mass_kg = 1.0;
  c.free_x = 2;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_ERR_INPUT, "free_x = 2");
  c.free_x = 1;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_OK, "a good carrier: %s", err);
  CHECK(sq_model_body_carrier(m, 0) == 0 && sq_model_carrier_count(m) == 1, "accessors");
  /* the same two materials twice, in either order: which mu holds is nowhere said */
  sqMaterialDef mats[2] = {{"a"}, {"b"}};
  sqContactPairDef pairs[2] = {sq_default_contact_pair(0, 1, 0.1), sq_default_contact_pair(1, 0, 0.2)};
  sqWorldDef w2 = w;
  w2.material_count = 2;
  w2.materials = mats;
  w2.pair_count = 2;
  w2.pairs = pairs;
  sqModel *m2 = NULL;
  CHECK(sq_model_build(&w2, &m2, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "pairs 0 and 1"),
        "a pair given twice: %s", err);
  sqIntegratorDef id = sq_default_integrator_def();
  sqIntegrator *in = NULL;
  id.contact_events = 2;
  CHECK(sq_integrator_new(m, &id, &in, err, sizeof err) == SQ_ERR_INPUT && !in &&
            strstr(err, "contact_events = 2"),
        "contact_events = 2: %s", err);
  sq_model_free(m);
}

int main(void) {
  test_pendulum_on_cart();
  test_free_system_conserves();
  test_prescribed_carrier_is_a_path();
  test_weight_and_pull();
  test_kinematic_rider();
  test_bad_definitions();
  return check_done("test_carrier");
}
