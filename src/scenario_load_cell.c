/*
 * scenario_load_cell.c: a passive scale on the load-cell arm (paper 3.8,
 * Table 3).  The arm is a rigid member on a torsional spring at its base
 * (x = 0, y = 0).  The scale's tip first touches the arm's face (x = 0, at
 * d = d_ref) with the scale open by load_cell.initial_opening_deg; the base
 * is then brought to its final position (load_cell.scale_base_x_mm, _y_mm)
 * along the path load_cell.approach names, at load_cell.approach_speed_mm_s,
 * held there for load_cell.settle_s, and the run ends: the frame the
 * load-cell measurement describes.  The scale is the driver, the arm the
 * target.
 *
 * The paths (docs/run-files.md#load_cell), for a straight scale of length L
 * at theta = opening - belly angle below the horizontal, gap g between the
 * tip and the arm's face at first touch:
 *   line      from the start S on the line through the final base F with
 *             direction load_cell.approach_angle_deg (0: toward the arm at
 *             F's height, + rising), S where the tip touches at the initial
 *             opening: S_x = -g - L cos(theta_i);
 *   x_then_y  from S to (F_x, S_y), then up or down to F;
 *   y_then_x  from S to (S_x, F_y), then toward the arm to F;
 *   pivot     the base on the circle of radius L about the final contact
 *             point C = (-g, F_y - L sin theta_f), cos theta_f = (-g - F_x)/L,
 *             from theta_i to theta_f: the straight scale's tip stays at C.
 */
#include "scenario.h"

#include "model.h"

#include <math.h>
#include <stdlib.h>

/* x rounded up to `digits` significant digits: a bound that, given back
 * as printed, holds. */
static double ceil_sig(double x, int digits) {
  if (!(x > 0.0)) return x;
  double p = pow(10.0, digits - 1 - (int)floor(log10(x)));
  double y = ceil(x * p) / p;
  return y >= x ? y : nextafter(y, INFINITY);
}

/* Points of a table path (the pivot's arc, the legs' dense points). */
#define LC_PATH_POINTS 257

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
  double L = sq__scene_scale_length(d), thb = d->belly_angle_deg;
  double thi = (d->lc_initial_opening_deg - thb) * SQ_DEG; /* theta at first touch */
  double x1 = d->lc_scale_base_x_mm, y1 = d->lc_scale_base_y_mm;
  if ((st = sq__scene_scale(d, sc, thi / SQ_DEG, 0.0, 0.0, &scale, err, err_sz)) != SQ_OK)
    return st;
  double gap = d->d_ref_mm; /* between the tip and the arm's face at first touch */
  if (d->contact_geometry == SQ_CONTACT_SURFACE) { /* the tip's face touches the arm's face */
    const sqBodyDef *sb = &sc->bodies[scale];
    gap += sq__contact_radius(&sc->bodies[arm], 0) + sq__contact_radius(sb, sb->segment_count);
  }
  /* a balanced start: the arm turned by the moment of the force F_i that holds a straight,
   * frictionless scale at the initial opening (eq. 8 with W = 0: k theta_o = F_i L sin theta),
   * the tip pressed into its face by the overlap that carries F_i */
  double Fi = 0.0, phi = 0.0, k_arm = d->lc_k_Nmm_per_rad;
  if (d->lc_start == SQ_LC_START_BALANCED) {
    if (!(sin(thi) > 1e-3)) {
      sq__err(err, err_sz,
              "load_cell.start = balanced: at load_cell.initial_opening_deg = %g the scale is not "
              "below the horizontal (theta = %g deg), where no horizontal force holds it open",
              d->lc_initial_opening_deg, thi / SQ_DEG);
      return SQ_ERR_INPUT;
    }
    Fi = d->k_base_Nmm_per_rad * d->lc_initial_opening_deg * SQ_DEG / (L * sin(thi));
    gap -= Fi / d->Kn_N_per_mm; /* the tip pressed in to carry F_i at t = 0 */
  }
  int kind = d->lc_approach;
  double beta = d->lc_approach_angle_deg * SQ_DEG, x0, y0, thf, yc = 0.0, cx = -gap;
  /* x of a tip touching the arm's face at height y, the arm turned by phi (top toward +x) */
#define LC_FACE_X(y, phi) ((y) * tan(phi) - gap / cos(phi))
  if (kind == SQ_LC_APPROACH_PIVOT) { /* the centre C = (cx, yc) and the final theta */
    thf = acos(fmin(1.0, fmax(-1.0, (-gap - x1) / L)));
    for (int it = 0; it < 30; it++) {
      yc = y1 - L * sin(thf);
      phi = Fi * yc / k_arm;
      cx = LC_FACE_X(yc, phi);
      thf = acos(fmin(1.0, fmax(-1.0, (cx - x1) / L)));
    }
    yc = y1 - L * sin(thf);
    if (!(thf > thi + 1e-6)) {
      sq__err(err, err_sz,
              "load_cell.approach = pivot: the final base (%g, %g) mm puts a straight scale at "
              "an opening of %g deg, not past load_cell.initial_opening_deg = %g: the pivot "
              "opens the scale; lower the initial opening",
              x1, y1, thf / SQ_DEG + thb, d->lc_initial_opening_deg);
      return SQ_ERR_INPUT;
    }
    x0 = cx - L * cos(thi);
    y0 = yc + L * sin(thi);
  } else { /* the start on the line through the final base, the tip touching */
    x0 = -gap - L * cos(thi);
    y0 = y1;
    for (int it = 0; it < 30; it++) {
      double ytip = y0 - L * sin(thi);
      phi = Fi * ytip / k_arm;
      x0 = LC_FACE_X(ytip, phi) - L * cos(thi);
      y0 = y1 - (x1 - x0) * tan(beta);
    }
    thf = acos(fmin(1.0, fmax(-1.0, (-gap - x1) / L)));
  }
#undef LC_FACE_X
  sc->bodies[arm].initial_direction_deg = 90.0 - phi / SQ_DEG;
  if ((kind == SQ_LC_APPROACH_X_THEN_Y || kind == SQ_LC_APPROACH_Y_THEN_X) &&
      fabs(y1 - y0) < 1e-9)
    kind = SQ_LC_APPROACH_LINE; /* a level approach has one leg */
  /* a straight scale's contact on the (unturned) arm at the path's start, corner (if any) and
   * end: it moves monotonically in between */
  static const char *const names[] = {"line", "pivot", "x_then_y", "y_then_x"};
  double px[3] = {x0, kind == SQ_LC_APPROACH_X_THEN_Y ? x1 : x0, x1};
  double py[3] = {y0, kind == SQ_LC_APPROACH_Y_THEN_X ? y1 : y0, y1};
  for (int i = 0; i < 3; i++) {
    double th = acos(fmin(1.0, fmax(-1.0, (-gap - px[i]) / L))), h = py[i] - L * sin(th);
    if (h > d->lc_length_mm || py[i] - L > d->lc_length_mm) {
      sq__err(err, err_sz,
              "load_cell.scale_base_y_mm = %g mm (approach %s) puts the contact above the arm's "
              "top",
              y1, names[kind]);
      return SQ_ERR_INPUT;
    }
    if (h < 0.0) {
      sq__err(err, err_sz,
              "load_cell: the approach (%s, load_cell.approach_angle_deg = %g) puts the contact "
              "below the arm's base",
              names[kind], d->lc_approach_angle_deg);
      return SQ_ERR_INPUT;
    }
  }
  /* after the heights: a base above the arm moves the start x0 too, and
   * the height is then what to change */
  if (!(x1 > x0 + 1e-6)) {
    sq__err(err, err_sz,
            "load_cell.scale_base_x_mm = %g mm is not past the start x0 = %g mm where the tip "
            "first touches the arm at load_cell.initial_opening_deg = %g: raise it or lower "
            "the initial opening",
            x1, x0, d->lc_initial_opening_deg);
    return SQ_ERR_INPUT;
  }
  sqBodyDef *sb = &sc->bodies[scale];
  sb->path.x0_mm = x0;
  sb->path.y0_mm = y0;
  /* the path, relative to the start, at the approach speed */
  double v = d->lc_approach_speed_mm_s, t_stop;
  int n;
  if (kind == SQ_LC_APPROACH_LINE) {
    n = 2;
  } else {
    n = LC_PATH_POINTS;
  }
  double *blk = malloc(sizeof(double) * 3 * (size_t)n);
  if (!blk) return SQ_ERR_NOMEM;
  sc->path_block = blk;
  double *tt = blk, *tx = blk + n, *ty = blk + 2 * n;
  if (kind == SQ_LC_APPROACH_LINE) {
    t_stop = hypot(x1 - x0, y1 - y0) / v;
    tt[0] = 0.0, tt[1] = t_stop;
    tx[0] = 0.0, tx[1] = x1 - x0;
    ty[0] = 0.0, ty[1] = y1 - y0;
  } else if (kind == SQ_LC_APPROACH_PIVOT) {
    t_stop = L * (thf - thi) / v;
    for (int i = 0; i < n; i++) {
      double u = (double)i / (n - 1), th = thi + u * (thf - thi);
      tt[i] = u * t_stop;
      tx[i] = (cx - L * cos(th)) - x0;
      ty[i] = (yc + L * sin(th)) - y0;
    }
  } else { /* two legs at the speed, the points shared between them by length, one at the corner */
    double xm = kind == SQ_LC_APPROACH_X_THEN_Y ? x1 : x0;
    double ym = kind == SQ_LC_APPROACH_X_THEN_Y ? y0 : y1;
    double l1 = hypot(xm - x0, ym - y0), l2 = hypot(x1 - xm, y1 - ym), len = l1 + l2;
    int n1 = (int)lround((n - 1) * l1 / len);
    n1 = n1 < 1 ? 1 : n1 > n - 2 ? n - 2 : n1;
    t_stop = len / v;
    for (int i = 0; i < n; i++) {
      double u = i <= n1 ? (double)i / n1 : (double)(i - n1) / (n - 1 - n1);
      double s = i <= n1 ? u * l1 : l1 + u * l2;
      tt[i] = s / v;
      tx[i] = i <= n1 ? (xm - x0) * u : (xm - x0) + (x1 - xm) * u;
      ty[i] = i <= n1 ? (ym - y0) * u : (ym - y0) + (y1 - ym) * u;
    }
  }
  /* the run ends at the measurement's frame: a run.t_end_s before it would
   * give final_* values of a scale still on its way, under the name of
   * the measurement */
  double t_end = t_stop + d->lc_settle_s;
  if (d->t_end_s < t_end) {
    sq__err(err, err_sz,
            "run.t_end_s = %g s ends before the load-cell measurement: the approach takes %.6g s "
            "and load_cell.settle_s = %g s, so the run needs run.t_end_s >= %.9g s (it ends "
            "there by itself; the shipped files give 1 s)",
            d->t_end_s, t_stop, d->lc_settle_s, ceil_sig(t_end, 6));
    return SQ_ERR_INPUT;
  }
  sc->t_end_s = t_end;
  sqPathDef *p = &sb->path;
  p->kind = SQ_PATH_TABLE;
  p->table = (sqPathTable){n, tt, tx, ty};
  sq__scene_watch(d, sc, scale, arm, d->scale_segments, scale, -1);
  return SQ_OK;
}
