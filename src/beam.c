/*
 * beam.c: geometry and material -> segment lengths, masses, inertias and
 * joint stiffnesses (paper 3.4), and the paper's two bodies.
 *
 * Section properties are about the section's own centroidal axis, the axis
 * along the width about which the chain bends.  A U-section is a base plate
 * of width b - 2t and thickness t between two walls of thickness t and
 * height h (paper: A = 2ht + t(b - 2t)); its centroid sits above the plate,
 * and the parallel-axis terms are included.
 */
#include "model.h"

#include <math.h>
#include <string.h>

/* Paper 3.4 and Table 1. */
#define SCALE_WALLED_MM 7.0
#define SCALE_TIP_MM 2.4
#define SCALE_WIDTH_MM 25.0
#define SCALE_WALL_H1_MM 3.6
#define SCALE_T_BASE_MM 0.7
#define SCALE_T_TIP_MM 0.07
#define SCALE_E_MPA 400.0
#define SCALE_RHO 4900.0
#define SCALE_ZETA 0.01
#define PILLAR_LENGTH_MM 4.0
#define PILLAR_WIDTH_MM 24.2
#define PILLAR_T_MM 0.12
#define PILLAR_E_MPA 2280.0
#define PILLAR_RHO 1390.0 /* PET film: not printed in the paper */
#define PILLAR_ZETA 0.1

void sq__section(const sqSegmentDef *s, double *area_mm2, double *I_mm4) {
  double t = s->thickness_mm, b = s->width_mm;
  if (s->kind == SQ_SECTION_U) {
    double h = s->wall_height_mm;
    double aw = t * h;            /* one wall */
    double ap = t * (b - 2.0 * t);/* base plate */
    double A = 2.0 * aw + ap;
    double yc = (2.0 * aw * 0.5 * h + ap * 0.5 * t) / A;
    double Iw = t * h * h * h / 12.0 + aw * (0.5 * h - yc) * (0.5 * h - yc);
    double Ip = (b - 2.0 * t) * t * t * t / 12.0 + ap * (0.5 * t - yc) * (0.5 * t - yc);
    *area_mm2 = A;
    *I_mm4 = 2.0 * Iw + Ip;
  } else {
    *area_mm2 = b * t;
    *I_mm4 = b * t * t * t / 12.0;
  }
}

double sq_zero_slope_factor(int n) {
  if (n < 2) return 0.0;
  return 2.0 * (double)n / (double)(n - 1);
}


sqBodyDef sq_default_body_def(void) {
  sqBodyDef d;
  memset(&d, 0, sizeof d);
  d.name = "body";
  d.base_rule = SQ_BASE_SPRING_GIVEN;
  d.rest_direction_deg = 90.0;
  d.initial_direction_deg = 90.0;
  d.path.kind = SQ_PATH_FIXED;
  d.material = SQ_MAT_PLASTIC;
  d.carrier = -1;
  return d;
}

sqScaleShape sq_paper_scale_shape(void) {
  sqScaleShape h = {SCALE_WALLED_MM, SCALE_TIP_MM, SCALE_WIDTH_MM, SCALE_WALL_H1_MM,
                    SCALE_T_BASE_MM, SCALE_T_TIP_MM};
  return h;
}

sqPillarShape sq_paper_pillar_shape(void) {
  sqPillarShape h = {PILLAR_LENGTH_MM, PILLAR_WIDTH_MM, PILLAR_T_MM};
  return h;
}

static int pos(double x) { return isfinite(x) && x > 0.0; }

sqStatus sq_scale_shape_def(sqBodyDef *def, sqSegmentDef *seg, int segments,
                            const sqScaleShape *h, double theta0_deg,
                            double base_stiffness_Nmm_per_rad, char *err, size_t err_sz) {
  if (segments < 2 || segments % 2 != 0 || segments > SQ_MAX_SEGMENTS) {
    sq__err(err, err_sz, "scale segments = %d: must be even, from 2 to %d (half walled, half tip)",
            segments, SQ_MAX_SEGMENTS);
    return SQ_ERR_INPUT;
  }
  if (!(base_stiffness_Nmm_per_rad > 0.0) || !isfinite(base_stiffness_Nmm_per_rad)) {
    sq__err(err, err_sz, "scale base stiffness = %g N*mm/rad: must be > 0", base_stiffness_Nmm_per_rad);
    return SQ_ERR_INPUT;
  }
  if (!isfinite(theta0_deg) || fabs(theta0_deg) >= 90.0) {
    sq__err(err, err_sz, "scale initial angle = %g deg: must be in (-90, 90)", theta0_deg);
    return SQ_ERR_INPUT;
  }
  if (!pos(h->walled_length_mm) || !pos(h->tip_length_mm) || !pos(h->width_mm) ||
      !pos(h->wall_height_mm) || !pos(h->base_thickness_mm) || !pos(h->tip_thickness_mm) ||
      h->wall_height_mm < h->base_thickness_mm || h->width_mm <= 2.0 * h->base_thickness_mm) {
    sq__err(err, err_sz,
            "scale shape: lengths %g + %g mm, width %g mm, wall height %g mm, thickness %g to "
            "%g mm: all must be > 0, the wall at least the base thickness, the width more than "
            "twice it",
            h->walled_length_mm, h->tip_length_mm, h->width_mm, h->wall_height_mm,
            h->base_thickness_mm, h->tip_thickness_mm);
    return SQ_ERR_INPUT;
  }
  *def = sq_default_body_def();
  def->name = "scale";
  def->segment_count = segments;
  def->youngs_modulus_MPa = SCALE_E_MPA;
  def->density_kg_m3 = SCALE_RHO;
  def->damping_ratio = SCALE_ZETA;
  def->base_rule = SQ_BASE_SPRING_GIVEN;
  def->base_stiffness_Nmm_per_rad = base_stiffness_Nmm_per_rad;
  def->rest_direction_deg = -theta0_deg;
  def->initial_direction_deg = -theta0_deg;
  def->group = 2;
  def->material = SQ_MAT_SCALE;
  def->segments = seg;
  int nw = segments / 2, nt = nw; /* as many tip segments as walled ones */
  double L = h->walled_length_mm + h->tip_length_mm;
  double dsw = h->walled_length_mm / nw, dst = h->tip_length_mm / nt;
  for (int j = 0; j < segments; j++) {
    sqSegmentDef *s = &seg[j];
    double s_mid;
    if (j < nw) {
      double f = (double)j / nw; /* paper: (i-1)/4 at segment i */
      s->kind = SQ_SECTION_U;
      s->length_mm = dsw;
      s->width_mm = h->width_mm;
      s->wall_height_mm = h->wall_height_mm * sqrt(1.0 - f * f);
      s_mid = (j + 0.5) * dsw;
    } else {
      int i = j - nw;
      s->kind = SQ_SECTION_RECT;
      s->length_mm = dst;
      s->width_mm = (1.0 - (double)i / nt) * h->width_mm; /* paper: [1 - (i-5)/4] b */
      s->wall_height_mm = 0.0;
      s_mid = h->walled_length_mm + (i + 0.5) * dst;
    }
    s->thickness_mm =
        h->base_thickness_mm + (h->tip_thickness_mm - h->base_thickness_mm) * s_mid / L;
  }
  return SQ_OK;
}

sqStatus sq_scale_def(sqBodyDef *def, sqSegmentDef *seg, int segments, double theta0_deg,
                      double base_stiffness_Nmm_per_rad, char *err, size_t err_sz) {
  sqScaleShape h = sq_paper_scale_shape();
  return sq_scale_shape_def(def, seg, segments, &h, theta0_deg, base_stiffness_Nmm_per_rad, err,
                            err_sz);
}

sqStatus sq_pillar_shape_def(sqBodyDef *def, sqSegmentDef *seg, int segments,
                             const sqPillarShape *h, double base_x_mm, char *err, size_t err_sz) {
  if (segments < 2 || segments > SQ_MAX_SEGMENTS) {
    sq__err(err, err_sz,
            "pillar segments = %d: must be from 2 to %d (the zero-slope base rule needs 3 nodes)",
            segments, SQ_MAX_SEGMENTS);
    return SQ_ERR_INPUT;
  }
  if (!pos(h->length_mm) || !pos(h->width_mm) || !pos(h->thickness_mm)) {
    sq__err(err, err_sz, "pillar shape: length %g, width %g, thickness %g mm: all must be > 0",
            h->length_mm, h->width_mm, h->thickness_mm);
    return SQ_ERR_INPUT;
  }
  if (!isfinite(base_x_mm)) {
    sq__err(err, err_sz, "pillar base x = %g mm: must be finite", base_x_mm);
    return SQ_ERR_INPUT;
  }
  *def = sq_default_body_def();
  def->name = "pillar";
  def->segment_count = segments;
  def->youngs_modulus_MPa = PILLAR_E_MPA;
  def->density_kg_m3 = PILLAR_RHO;
  def->damping_ratio = PILLAR_ZETA;
  def->base_rule = SQ_BASE_SPRING_ZERO_SLOPE;
  def->rest_direction_deg = 90.0;
  def->initial_direction_deg = 90.0;
  def->group = 1;
  def->path.x0_mm = base_x_mm;
  def->segments = seg;
  for (int j = 0; j < segments; j++) {
    sqSegmentDef *s = &seg[j];
    s->kind = SQ_SECTION_RECT;
    s->length_mm = h->length_mm / segments;
    s->width_mm = h->width_mm;
    s->thickness_mm = h->thickness_mm;
  }
  return SQ_OK;
}

sqStatus sq_pillar_def(sqBodyDef *def, sqSegmentDef *seg, int segments, double base_x_mm,
                       char *err, size_t err_sz) {
  sqPillarShape h = sq_paper_pillar_shape();
  return sq_pillar_shape_def(def, seg, segments, &h, base_x_mm, err, err_sz);
}
