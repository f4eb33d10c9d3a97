/*
 * scenario_glass_arm.c: the pillar calibration of paper 3.6 (Fig. 3b): a
 * rigid vertical glass arm, its lower tip at the contact height a, starts
 * a small gap clear of the pillar's face and moves +x at constant speed
 * until it slides past the pillar's tip.  The arm is the driver (its tip
 * is node 0) and the pillar the target.
 */
#include "scenario.h"

#include "model.h"

sqStatus sq__scene_glass_arm(const sqRun *r, sqScene *sc, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  sqStatus st = sq__scene_init(sc, 2);
  if (st != SQ_OK) return st;
  sq__scene_contact(d, sc);
  sc->t_end_s = d->t_end_s;
  int pillar, arm;
  if ((st = sq__scene_pillar(d, sc, 0.0, &pillar, err, err_sz)) != SQ_OK) return st;
  sqBodyDef *a = sq__scene_rod(sc, &arm, "glass_arm",
                               (sqSegmentDef){d->arm_length_mm, 1.0, 5.0, 0.0, SQ_SECTION_RECT},
                               70000, 2500, SQ_MAT_GLASS, 3, 90.0);
  if (!a) return SQ_ERR_NOMEM;
  a->path.kind = SQ_PATH_CONSTANT_VELOCITY;
  a->one_sided = 1; /* surface geometry: its face is its centre line, its edge sharp */
  a->path.x0_mm = -(d->arm_gap_mm + d->d_ref_mm);
  if (d->contact_geometry == SQ_CONTACT_SURFACE) /* the gap between faces */
    a->path.x0_mm -= sq__contact_radius(&sc->bodies[pillar], 0);
  a->path.y0_mm = d->arm_contact_height_mm;
  a->path.vx_mm_s = d->arm_speed_mm_s;
  sq__scene_watch(d, sc, arm, pillar, 0, -1, pillar);
  return SQ_OK;
}
