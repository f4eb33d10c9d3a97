/*
 * scenario_load_cell.c: a passive scale on the load-cell arm (paper 3.8,
 * Table 3).  The arm is a rigid member on a torsional spring at its base
 * (x = 0, y = 0).  The scale's tip first touches the arm's face (x = 0, at
 * d = d_ref) with the scale open by load_cell.initial_opening_deg; the base
 * then approaches at constant speed and height, which opens the scale
 * against its spring while the tip slides on the arm, and the run ends when
 * the base arrives at its final position: the frame the load-cell
 * measurement describes.  The scale is the driver, the arm the target.
 */
#include "scenario.h"

#include "model.h"

#include <math.h>

sqStatus sq__scene_load_cell(const sqRun *r, sqScene *sc, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  sqStatus st = sq__scene_init(sc, 2);
  if (st != SQ_OK) return st;
  sq__scene_contact(d, sc);
  int arm, scale;
  /* a rigid member on a torsional spring at its base */
  sqBodyDef *a = sq__scene_rod(
      sc, &arm, "load_cell_arm",
      (sqSegmentDef){d->lc_length_mm, d->lc_thickness_mm, d->lc_width_mm, 0.0, SQ_SECTION_RECT},
      70000, d->lc_density_kg_m3, SQ_MAT_GLASS, 3, 90.0);
  if (!a) return SQ_ERR_NOMEM;
  a->kinematic = 0;
  a->damping_ratio = 0.1;
  a->base_stiffness_Nmm_per_rad = d->lc_k_Nmm_per_rad;
  double L = sq__scene_scale_length(d), th0 = d->lc_initial_opening_deg - d->belly_angle_deg;
  double y = d->lc_scale_base_y_mm;
  if ((st = sq__scene_scale(d, sc, th0, 0.0, y, &scale, err, err_sz)) != SQ_OK) return st;
  double x0 = -d->d_ref_mm - L * cos(th0 * SQ_DEG), x1 = d->lc_scale_base_x_mm;
  if (d->contact_geometry == SQ_CONTACT_SURFACE) { /* the tip's face touches the arm's face */
    const sqBodyDef *sb = &sc->bodies[scale];
    x0 -= sq__contact_radius(&sc->bodies[arm], 0) + sq__contact_radius(sb, sb->segment_count);
  }
  sc->bodies[scale].path.x0_mm = x0;
  if (!(x1 > x0 + 1e-6)) {
    sq__err(err, err_sz,
            "load_cell.scale_base_x_mm = %g mm is not past the start x0 = %g mm where the tip "
            "first touches the arm at load_cell.initial_opening_deg = %g: raise it or lower "
            "the initial opening",
            x1, x0, d->lc_initial_opening_deg);
    return SQ_ERR_INPUT;
  }
  if (y - L * sin(th0 * SQ_DEG) > d->lc_length_mm || y - L > d->lc_length_mm) {
    sq__err(err, err_sz, "load_cell.scale_base_y_mm = %g mm puts the contact above the arm's top",
            y);
    return SQ_ERR_INPUT;
  }
  double t_stop = (x1 - x0) / d->lc_approach_speed_mm_s;
  sc->t_end_s = t_stop < d->t_end_s ? t_stop : d->t_end_s;
  sc->lc_path[0][0] = 0.0;
  sc->lc_path[0][1] = t_stop;
  sc->lc_path[1][0] = 0.0;
  sc->lc_path[1][1] = x1 - x0;
  sc->lc_path[2][0] = sc->lc_path[2][1] = 0.0;
  sqPathDef *p = &sc->bodies[scale].path;
  p->kind = SQ_PATH_TABLE;
  p->table = (sqPathTable){2, sc->lc_path[0], sc->lc_path[1], sc->lc_path[2]};
  sq__scene_watch(d, sc, scale, arm, d->scale_segments, scale, -1);
  return SQ_OK;
}
