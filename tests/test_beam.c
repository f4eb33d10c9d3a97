/* test_beam.c: the derived segment table against hand-computed values,
 * and the zero-slope factor. */
#include "check.h"

#include <squama/squama.h>
#include <string.h>

static sqModel *one(const sqBodyDef *d) {
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = d;
  sqModel *m = NULL;
  char err[256];
  sqStatus st = sq_model_build(&w, &m, err, sizeof err);
  CHECK(st == SQ_OK, "build: %s", err);
  return m;
}

int main(void) {
  char err[256];
  sqBodyDef d;
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  CHECK(sq_scale_def(&d, seg, 8, 5.0, 4.0, err, sizeof err) == SQ_OK, "%s", err);
  sqModel *m = one(&d);
  sqSegmentProps p;

  /* Scale segment 1, by hand (paper 3.4 as read in docs/model.md):
   * ds = 7/4 = 1.75 mm; h = 3.6 mm; t at s = 0.875 mm:
   * t = 0.7 - 0.63 * 0.875 / 9.4 = 0.641356383 mm; b = 25 mm.
   * A = 2 h t + t (b - 2t) = 19.82899951 mm^2; centroid 0.66518180 mm above
   * the plate's underside; I_A = 13.26072728 mm^4 (own + parallel-axis
   * terms); k_2 would be E I / ds = 3031.02 N mm/rad.  (Numbers worked
   * separately, outside squama, and pasted here as literals.) */
  {
    double t = 0.7 - 0.63 * 0.875 / 9.4, h = 3.6, b = 25.0, ds = 1.75;
    double aw = t * h, ap = t * (b - 2 * t), A = 2 * aw + ap;
    double yc = (2 * aw * h / 2 + ap * t / 2) / A;
    double I = 2 * (t * h * h * h / 12 + aw * (h / 2 - yc) * (h / 2 - yc)) +
               (b - 2 * t) * t * t * t / 12 + ap * (t / 2 - yc) * (t / 2 - yc);
    double mass = 4900e-9 * A * ds; /* kg, rho in kg/mm^3 */
    CHECK(sq_model_segment(m, 0, 1, &p) == SQ_OK, "segment 1");
    CHECK_CLOSE(p.length_mm, 1.75, 1e-14, "seg1 length");
    CHECK_CLOSE(p.thickness_mm, 0.641356383, 1e-9, "seg1 thickness");
    CHECK_CLOSE(p.wall_height_mm, 3.6, 1e-14, "seg1 wall height");
    CHECK_CLOSE(p.area_mm2, 19.82899951, 1e-8, "seg1 area (hand: 19.82899951 mm^2)");
    CHECK_CLOSE(p.I_area_mm4, I, 1e-12, "seg1 area moment");
    CHECK_CLOSE(p.I_area_mm4, 13.26072728, 1e-8, "seg1 I_A (hand 13.26072728 mm^4)");
    CHECK_CLOSE(p.mass_kg, mass, 1e-12, "seg1 mass");
    CHECK_CLOSE(p.inertia_kg_mm2, mass * ds * ds / 12 + 4900e-9 * ds * I, 1e-12, "seg1 inertia");
    CHECK_CLOSE(p.k_joint_Nmm_per_rad, 4.0, 1e-15, "seg1 joint = base spring");
  }
  {
    /* joint 2 stiffness: segment 2's own E I / ds, h = 3.6 sqrt(1 - 1/16) */
    CHECK(sq_model_segment(m, 0, 2, &p) == SQ_OK, "segment 2");
    CHECK_CLOSE(p.wall_height_mm, 3.6 * sqrt(15.0 / 16.0), 1e-14, "seg2 wall height");
    CHECK_CLOSE(p.k_joint_Nmm_per_rad, 400.0 * p.I_area_mm4 / 1.75, 1e-14, "seg2 k");
  }
  {
    /* Scale segment 8 (last tip segment): ds = 0.6 mm, midpoint s = 9.1 mm,
     * t = 0.7 - 0.63 * 9.1 / 9.4 = 0.09010638 mm, width b (1 - 3/4) = 6.25 mm;
     * A = 0.5631648936 mm^2, I = b t^3 / 12 = 3.810355017e-4 mm^4,
     * k = E I / ds = 0.2540236678 N mm/rad. */
    double t = 0.7 - 0.63 * 9.1 / 9.4, b = 6.25, ds = 0.6;
    CHECK(sq_model_segment(m, 0, 8, &p) == SQ_OK, "segment 8");
    CHECK_CLOSE(p.length_mm, 0.6, 1e-14, "seg8 length");
    CHECK_CLOSE(p.thickness_mm, 0.0901063830, 1e-9, "seg8 thickness");
    CHECK_CLOSE(p.width_mm, 6.25, 1e-14, "seg8 width");
    CHECK(p.wall_height_mm == 0.0, "seg8 has no walls");
    CHECK_CLOSE(p.area_mm2, 0.5631648936, 1e-9, "seg8 area");
    CHECK_CLOSE(p.I_area_mm4, b * t * t * t / 12, 1e-12, "seg8 I");
    CHECK_CLOSE(p.I_area_mm4, 3.810355017e-4, 1e-9, "seg8 I (hand 3.810355017e-4 mm^4)");
    CHECK_CLOSE(p.k_joint_Nmm_per_rad, 0.2540236678, 1e-9, "seg8 k (hand 0.2540236678 N mm/rad)");
    CHECK_CLOSE(p.mass_kg, 4900e-9 * 0.5631648936 * ds, 1e-9, "seg8 mass");
    double J = p.inertia_kg_mm2 + p.mass_kg * ds * ds / 4; /* kg mm^2 */
    /* c = 2 zeta sqrt(k J): k in N mm = t mm^3/s^2 -> J in t mm^2 = 1e-3 kg mm^2 */
    CHECK_CLOSE(p.damping_Nmms_per_rad, 2 * 0.01 * sqrt(p.k_joint_Nmm_per_rad * J * 1e-3), 1e-12,
                "seg8 damping");
  }
  {
    /* total scale length and mass are sums */
    CHECK_CLOSE(sq_model_body_length_mm(m, 0), 9.4, 1e-14, "scale length");
  }
  sq_model_free(m);

  /* pillar: uniform; zero-slope base factor 2n/(n-1) */
  CHECK(sq_pillar_def(&d, seg, 8, 0.0, err, sizeof err) == SQ_OK, "%s", err);
  m = one(&d);
  sqSegmentProps p1, p2;
  sq_model_segment(m, 0, 1, &p1);
  sq_model_segment(m, 0, 2, &p2);
  double k = 2280.0 * 24.2 * 0.12 * 0.12 * 0.12 / 12.0 / 0.5;
  CHECK_CLOSE(p2.k_joint_Nmm_per_rad, k, 1e-13, "pillar joint k = E b h^3 / (12 ds)");
  CHECK_CLOSE(p1.k_joint_Nmm_per_rad, 16.0 / 7.0 * k, 1e-13, "pillar base = 16/7 k for n = 8");
  CHECK_CLOSE(p2.mass_kg, 1390e-9 * 24.2 * 0.12 * 0.5, 1e-13, "pillar segment mass");
  sq_model_free(m);
  CHECK(sq_zero_slope_factor(2) == 4.0, "factor n=2");
  CHECK(sq_zero_slope_factor(1) == 0.0, "factor n=1 undefined");

  /* bad definitions are refused with the field named */
  CHECK(sq_scale_def(&d, seg, 7, 5.0, 4.0, err, sizeof err) == SQ_ERR_INPUT, "odd scale segments");
  CHECK(strstr(err, "segments") != NULL, "message names segments: %s", err);
  CHECK(sq_pillar_def(&d, seg, 1, 0.0, err, sizeof err) == SQ_ERR_INPUT, "pillar n = 1");
  CHECK(sq_scale_def(&d, seg, 8, 5.0, -1.0, err, sizeof err) == SQ_ERR_INPUT, "negative k");
  sq_pillar_def(&d, seg, 8, 0.0, err, sizeof err);
  d.youngs_modulus_MPa = -5;
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &d;
  sqModel *bad = NULL;
  CHECK(sq_model_build(&w, &bad, err, sizeof err) == SQ_ERR_INPUT && !bad, "negative E refused");
  CHECK(strstr(err, "E = -5") != NULL, "message names E: %s", err);
  d.youngs_modulus_MPa = 2280;
  seg[3].thickness_mm = NAN;
  CHECK(sq_model_build(&w, &bad, err, sizeof err) == SQ_ERR_INPUT, "NaN thickness refused");
  CHECK(strstr(err, "segment 4") != NULL, "message names the segment: %s", err);
  return check_done("test_beam");
}
