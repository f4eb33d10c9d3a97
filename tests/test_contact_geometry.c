/* test_contact_geometry.c: the shape contact sees (docs/model.md#contact).
 *
 * - Rounded joints: a point probe moved over a joint of a two-segment chain
 *   that turns by 20 deg, at a constant gap from the chain's contact
 *   surface, feels a constant normal force (within 0.5 %) whose direction
 *   turns smoothly, on the convex and on the concave side, on centre lines
 *   and on capsules.  The surface is built here from its definition (an arc
 *   of radius R tangent to both segments), not from the library's walk.
 *   With sharp joints (radius 0) the concave side jumps, which is why the
 *   joints are rounded.
 * - Crossings: a bar swept through a pillar faster than the tracking band
 *   crosses it with no node in contact; the run ends with SQ_ERR_CROSSING,
 *   in both geometries.  The same bar, slow, is seen: its tip node is
 *   pushed back, past the pillar's centre line within the penetration
 *   limit, and nothing is reported. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* A rigid one-segment body (seg) of group `group` with its base at (x, y),
 * pointing along direction_deg. */
static sqBodyDef rod(const char *name, const sqSegmentDef *seg, int group, double x, double y,
                     double direction_deg) {
  sqBodyDef b = sq_default_body_def();
  b.name = name;
  b.segment_count = 1;
  b.segments = seg;
  b.youngs_modulus_MPa = 1e4;
  b.density_kg_m3 = 1000;
  b.kinematic = 1;
  b.group = group;
  b.path.x0_mm = x;
  b.path.y0_mm = y;
  b.initial_direction_deg = b.rest_direction_deg = direction_deg;
  return b;
}

/* ---------------------------------------------------------- joints -- */

/* The chain: 2 segments of 1 mm from (-1, 0), the first along +x, the
 * second turned by alpha (rad), thickness 0.1 mm.  The probe: a rigid
 * one-segment, one-sided body (a point in either geometry) whose node 0
 * sits at (px, py), pointing along (ux, uy) away from the chain.  Returns
 * 1 and the probe node's normal force and force vector if it is in
 * contact. */
static int probe(double alpha, double r, sqContactGeometry geometry, double px, double py,
                 double ux, double uy, double *N, double *fx, double *fy) {
  sqSegmentDef cs[2] = {{1.0, 0.1, 5.0, 0.0, SQ_SECTION_RECT}, {1.0, 0.1, 5.0, 0.0, SQ_SECTION_RECT}};
  sqSegmentDef ps = {0.5, 0.01, 5.0, 0.0, SQ_SECTION_RECT};
  sqBodyDef b[2];
  b[0] = sq_default_body_def();
  b[0].name = "chain";
  b[0].segment_count = 2;
  b[0].segments = cs;
  b[0].youngs_modulus_MPa = 1e4;
  b[0].density_kg_m3 = 1000;
  b[0].base_stiffness_Nmm_per_rad = 100;
  b[0].group = 1;
  b[0].path.x0_mm = -1.0;
  b[0].initial_direction_deg = b[0].rest_direction_deg = 0.0;
  b[1] = rod("probe", &ps, 2, px, py, atan2(uy, ux) * 180 / PI);
  b[1].one_sided = 1;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2;
  w.bodies = b;
  w.contact.joint_radius_mm = r;
  w.contact.geometry = geometry;
  sqModel *m = NULL;
  char err[256];
  if (sq_model_build(&w, &m, err, sizeof err) != SQ_OK) {
    CHECK(0, "build: %s", err);
    return 0;
  }
  sqState *s;
  sq_state_new(m, &s);
  double a[2] = {0.0, alpha};
  sq_state_set_angles(m, s, 0, a);
  sq_state_refresh_contacts(m, s);
  int found = 0;
  for (int i = 0; i < sq_state_contact_count(s); i++) {
    sqContactInfo c;
    sq_state_contact(s, i, &c);
    if (c.node_body == 1 && c.node == 0 && c.active) {
      *N = c.normal_N;
      *fx = c.fx_N;
      *fy = c.fy_N;
      found = 1;
    }
  }
  sq_state_free(s);
  sq_model_free(m);
  return found;
}

/* Slide the probe along the offset at distance D of the rounded line of
 * radius R (tangent length L = R tan(|alpha|/2)), on side +1 (left: the
 * concave side of a left turn) or -1, over 401 positions 1.5 um apart.
 * The largest relative deviation of N from Nexp, the largest turn of the
 * force between neighbouring positions (rad), and the positions where the
 * probe was not in contact. */
static void slide(double alpha, double R, double r_key, sqContactGeometry geometry, int side,
                  double D, double Nexp, double *dev, double *turn, int *missing) {
  double L = R * tan(0.5 * fabs(alpha)), sg = alpha >= 0 ? 1.0 : -1.0;
  double cx = -L, cy = sg * R; /* the arc's centre, R from its first tangent point (-L, 0) */
  double t1x = cos(alpha), t1y = sin(alpha), arc = fabs(alpha) * R;
  *dev = *turn = 0.0;
  *missing = 0;
  double pfx = NAN, pfy = NAN;
  for (int i = 0; i <= 400; i++) {
    double u = -0.3 + (0.6 + 2 * L) * i / 400.0; /* arc length along the rounded line */
    double qx, qy, nx, ny;                       /* the point and the line's left normal */
    if (u < -L) {
      qx = u, qy = 0.0, nx = 0.0, ny = 1.0;
    } else if (u < -L + arc) {
      double th = (u + L) / R * sg; /* turned so far */
      nx = -sin(th), ny = cos(th);
      qx = cx - sg * R * nx, qy = cy - sg * R * ny;
    } else {
      double v = u - (-L + arc) + L; /* from the joint node along segment 2 */
      qx = v * t1x, qy = v * t1y, nx = -t1y, ny = t1x;
    }
    double N, fx, fy;
    if (!probe(alpha, r_key, geometry, qx + side * D * nx, qy + side * D * ny, side * nx,
               side * ny, &N, &fx, &fy)) {
      (*missing)++;
      continue;
    }
    double e = fabs(N - Nexp) / Nexp;
    if (e > *dev) *dev = e;
    if (isfinite(pfx)) {
      double c = (fx * pfx + fy * pfy) / sqrt((fx * fx + fy * fy) * (pfx * pfx + pfy * pfy));
      double t = acos(c > 1 ? 1 : c);
      if (t > *turn) *turn = t;
    }
    pfx = fx;
    pfy = fy;
  }
}

static void test_joint_slide(void) {
  double Kn = 930.0, dref = 0.009, g = 0.5 * dref, Nexp = Kn * (dref - g);
  double alpha = 20.0 * PI / 180.0, r = 3 * dref, h = 0.05; /* h: the chain's half thickness */
  /* the normal of the offset line turns by 20 deg over (R +- g) 20 deg of
   * path, 7 to 12 positions: a smooth turn is a few degrees per position */
  for (int geo = 0; geo <= 1; geo++)
    for (int side = -1; side <= 1; side += 2) {
      double dev, turn, R = geo ? r + h : r, D = geo ? g + h : g;
      int miss;
      slide(alpha, R, r, geo ? SQ_CONTACT_SURFACE : SQ_CONTACT_CENTERLINE, side, D, Nexp, &dev,
            &turn, &miss);
      printf("%s, %s side: |N - Kn (d_ref - gap)| / N <= %.2e, largest turn %.2f deg per "
             "1.5 um, %d positions out of contact\n",
             geo ? "surface" : "centerline", side > 0 ? "concave" : "convex", dev,
             turn * 180 / PI, miss);
      CHECK(miss == 0, "the probe lost contact at %d positions", miss);
      CHECK(dev < 5e-3, "constant force over the rounded joint within 0.5 %%: %.3g", dev);
      CHECK(turn < 6.0 * PI / 180, "the normal turns continuously: %.2f deg in one position",
            turn * 180 / PI);
    }
  /* sharp joints, the concave side along the polyline's own constant-gap
   * path (its corner): the walk measures the wrong segment past the corner */
  double dev, turn;
  int miss;
  slide(alpha, 0.0, 0.0, SQ_CONTACT_CENTERLINE, +1, g, Nexp, &dev, &turn, &miss);
  printf("centerline, sharp joint, concave side: deviation %.2e, largest turn %.2f deg\n", dev,
         turn * 180 / PI);
  CHECK(dev > 0.05, "a sharp concave joint jumps (the reason for rounding): %.3g", dev);
}

/* ------------------------------------------------------- crossings -- */

/* A rigid 1 mm bar, its tip at x0 and moving tip first along +x at height
 * 2.25 mm, toward a flexible 4 mm pillar standing at x = 0; returns the
 * status of 20 us of RK4 at 1 us and whether any contact was in force. */
static sqStatus sweep_bar(sqContactGeometry geometry, double x0_mm, double speed_mm_s,
                          int *touched, double *tip_x) {
  sqSegmentDef pseg[8], bseg = {1.0, 0.05, 5.0, 0.0, SQ_SECTION_RECT};
  sqBodyDef b[2];
  char err[256];
  sq_pillar_def(&b[0], pseg, 8, 0.0, err, sizeof err);
  b[1] = rod("bar", &bseg, 3, x0_mm, 2.25, 180.0);
  b[1].path.kind = SQ_PATH_CONSTANT_VELOCITY;
  b[1].path.vx_mm_s = speed_mm_s;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 2;
  w.bodies = b;
  w.contact.geometry = geometry;
  sqModel *m = NULL;
  CHECK(sq_model_build(&w, &m, err, sizeof err) == SQ_OK, "build: %s", err);
  sqState *s;
  sq_state_new(m, &s);
  sqIntegratorDef id = sq_default_integrator_def();
  id.dt_s = 1e-6;
  id.check_every = 0;
  sqIntegrator *in = NULL;
  sq_integrator_new(m, &id, &in, err, sizeof err);
  sqStatus st = SQ_OK;
  *touched = 0;
  while (st == SQ_OK && sq_state_time_s(s) < 2e-5 - 1e-12) {
    st = sq_step(m, s, in, 1.0);
    for (int i = 0; i < sq_state_contact_count(s); i++) {
      sqContactInfo c;
      sq_state_contact(s, i, &c);
      *touched |= c.active;
    }
  }
  double y;
  sq_state_node(m, s, 1, 0, tip_x, &y);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
  return st;
}

static void test_crossing(void) {
  for (int geo = 0; geo <= 1; geo++) {
    sqContactGeometry g = geo ? SQ_CONTACT_SURFACE : SQ_CONTACT_CENTERLINE;
    int touched;
    double tip;
    /* from x = -0.52 at 300 m/s the tip node is at x = -0.22 after one step
     * and +0.08 after the next: in the band, but on the far side, with no
     * force; the pillar's nodes are 0.25 mm off the bar's line */
    sqStatus st = sweep_bar(g, -0.52, 3e5, &touched, &tip);
    printf("bar through the pillar at 300 m/s (%s): %s, contact in force: %d\n",
           geo ? "surface" : "centerline", sq_status_name(st), touched);
    CHECK(st == SQ_ERR_CROSSING, "the unseen crossing is named: %s", sq_status_name(st));
    /* at 1.5 m/s, from 15 um off the pillar's face, the tip moves 30 um in:
     * it is seen and pushed back, and on centre lines it ends 15 um past
     * the pillar's centre line, a crossing the node resists (overlap 24 um,
     * within the 27 um limit): not reported */
    st = sweep_bar(g, geo ? -0.1 : -0.015, 1.5e3, &touched, &tip);
    printf("the same bar at 1.5 m/s: %s, contact in force: %d, its tip at x = %.4f mm\n",
           sq_status_name(st), touched, tip);
    CHECK(st == SQ_OK && touched, "a crossing a node resists is not reported: %s, touched %d",
          sq_status_name(st), touched);
    if (!geo) CHECK(tip > 0.0, "the tip ended past the pillar's centre line: x = %g mm", tip);
  }
}

int main(void) {
  test_joint_slide();
  test_crossing();
  return check_done("test_contact_geometry");
}
