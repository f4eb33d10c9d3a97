/* scenario_common.c: what the scenes of the paper share: bodies from the
 * run's keys, the contact pairs, and the engagement's time series. */
#include "scenario.h"

#include "model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sqStatus sq__scene_init(sqScene *sc, int max_bodies) {
  memset(sc, 0, sizeof *sc);
  sc->scale = -1;
  sc->cap = max_bodies;
  sc->bodies = calloc((size_t)max_bodies, sizeof(sqBodyDef));
  sc->segs = calloc((size_t)max_bodies * SQ_MAX_SEGMENTS, sizeof(sqSegmentDef));
  sc->bent = calloc((size_t)max_bodies, sizeof(int));
  sc->eng = calloc((size_t)max_bodies, sizeof(sqEngagementDef));
  sc->direction = 1.0;
  sc->stop_observer = -1;
  if (!sc->bodies || !sc->segs || !sc->bent || !sc->eng) {
    sq__scene_free(sc);
    return SQ_ERR_NOMEM;
  }
  sc->contact = sq_default_contact_def();
  return SQ_OK;
}

void sq__scene_free(sqScene *sc) {
  free(sc->bodies);
  free(sc->segs);
  free(sc->bent);
  free(sc->eng);
  free(sc->path_block);
  memset(sc, 0, sizeof *sc);
}

sqBodyDef *sq__scene_add(sqScene *sc, int *index) {
  if (sc->nb >= sc->cap) return NULL;
  *index = sc->nb;
  sqBodyDef *b = &sc->bodies[sc->nb];
  *b = sq_default_body_def();
  b->segments = sc->segs + (size_t)sc->nb * SQ_MAX_SEGMENTS;
  sc->nb++;
  return b;
}

sqBodyDef *sq__scene_rod(sqScene *sc, int *index, const char *name, sqSegmentDef seg, double E_MPa,
                         double density_kg_m3, int material, int group, double direction_deg) {
  sqBodyDef *b = sq__scene_add(sc, index);
  if (!b) return NULL;
  b->name = name;
  b->segment_count = 1;
  ((sqSegmentDef *)b->segments)[0] = seg;
  b->youngs_modulus_MPa = E_MPa;
  b->density_kg_m3 = density_kg_m3;
  b->kinematic = 1;
  b->group = group;
  b->material = material;
  b->initial_direction_deg = b->rest_direction_deg = direction_deg;
  return b;
}

void sq__scene_contact(const sqRunParams *p, sqScene *sc) {
  sqContactDef *c = &sc->contact;
  *c = sq_default_contact_def();
  c->other.Kn_N_per_mm = p->Kn_N_per_mm;
  c->other.d_ref_mm = p->d_ref_mm;
  c->other.Ks_N_per_mm = p->Ks_N_per_mm;
  c->other.damping_Ns_per_mm = p->damping_Ns_per_mm;
  c->band_mm = p->band_mm;
  c->penetration_limit_mm = p->penetration_limit_mm;
  c->end_caps = p->end_caps;
  c->geometry = (sqContactGeometry)p->contact_geometry;
  c->joint_radius_mm = p->joint_radius_mm;
  static const int ab[5][2] = {{SQ_MAT_SCALE, SQ_MAT_SCALE},
                               {SQ_MAT_SCALE, SQ_MAT_PLASTIC},
                               {SQ_MAT_SCALE, SQ_MAT_GLASS},
                               {SQ_MAT_GLASS, SQ_MAT_PLASTIC},
                               {SQ_MAT_SCALE, SQ_MAT_WOOD}};
  double mu[5] = {0.13, p->mu_scale_plastic, p->mu_scale_glass, p->mu_glass_plastic,
                  p->mu_scale_wood};
  sc->npairs = 5;
  for (int i = 0; i < 5; i++) {
    sqContactPairDef *q = &sc->pairs[i];
    *q = c->other;
    q->material_a = ab[i][0];
    q->material_b = ab[i][1];
    q->mu = mu[i];
  }
}

double sq__scene_scale_length(const sqRunParams *p) {
  return p->scale_shape.walled_length_mm + p->scale_shape.tip_length_mm;
}

sqStatus sq__scene_pillar(const sqRunParams *p, sqScene *sc, double base_x_mm, int *index,
                          char *err, size_t err_sz) {
  return sq__scene_pillar_length(p, sc, base_x_mm, 0.0, index, err, err_sz);
}

sqStatus sq__scene_pillar_length(const sqRunParams *p, sqScene *sc, double base_x_mm,
                                 double length_mm, int *index, char *err, size_t err_sz) {
  sqBodyDef *b = sq__scene_add(sc, index);
  if (!b) return SQ_ERR_NOMEM;
  sqPillarShape h = p->pillar_shape;
  if (length_mm > 0.0) h.length_mm = length_mm;
  sqStatus st = sq_pillar_shape_def(b, (sqSegmentDef *)b->segments, p->pillar_segments, &h,
                                    base_x_mm, err, err_sz);
  b->youngs_modulus_MPa = p->pillar_E_MPa;
  b->density_kg_m3 = p->pillar_density_kg_m3;
  b->damping_ratio = p->pillar_damping_ratio;
  return st;
}

sqStatus sq__scene_scale(const sqRunParams *p, sqScene *sc, double theta_deg, double bx,
                         double by, int *index, char *err, size_t err_sz) {
  sqBodyDef *b = sq__scene_add(sc, index);
  if (!b) return SQ_ERR_NOMEM;
  sqStatus st = sq_scale_shape_def(b, (sqSegmentDef *)b->segments, p->scale_segments,
                                  &p->scale_shape, theta_deg, p->k_base_Nmm_per_rad, err, err_sz);
  if (st != SQ_OK) return st;
  b->youngs_modulus_MPa = p->scale_E_MPa;
  b->density_kg_m3 = p->scale_density_kg_m3;
  b->damping_ratio = p->scale_damping_ratio;
  /* opening theta_o = theta + theta_b; the spring rests at theta_o = theta_free */
  double free_open = p->theta_free_initial ? theta_deg + p->belly_angle_deg : p->theta_free_deg;
  b->rest_direction_deg = p->belly_angle_deg - free_open;
  b->initial_direction_deg = -theta_deg;
  b->path.x0_mm = bx;
  b->path.y0_mm = by;
  sc->scale = *index;
  return SQ_OK;
}

static sqObserverDef *observe(sqScene *sc, const char *name, sqObserveKind kind, int body,
                              int index) {
  sqObserverDef *o = &sc->obs[sc->nobs++];
  *o = sq_default_observer_def();
  o->name = name;
  o->kind = body < 0 ? SQ_OBSERVE_EMPTY : kind;
  o->body = body;
  o->index = index;
  return o;
}

void sq__scene_watch(const sqRunParams *p, sqScene *sc, int driver, int target, int driver_node,
                     int scale, int pillar) {
  int ns = scale >= 0 ? sc->bodies[scale].segment_count : 0;
  int np = pillar >= 0 ? sc->bodies[pillar].segment_count : 0;
  sc->nobs = 0;
  observe(sc, "t_s", SQ_OBSERVE_TIME, 0, 0);
  observe(sc, "base_x_mm", SQ_OBSERVE_NODE_X, driver, 0);
  observe(sc, "base_y_mm", SQ_OBSERVE_NODE_Y, driver, 0);
  observe(sc, "base_disp_mm", SQ_OBSERVE_NODE_X, driver, 0)->since_engagement = 0;
  observe(sc, "base_angle_deg", SQ_OBSERVE_SEGMENT_ANGLE, scale, 1)->scale = -1.0;
  observe(sc, "scale_tip_x_mm", SQ_OBSERVE_NODE_X, scale, ns);
  int tip_y = sc->nobs;
  observe(sc, "scale_tip_y_mm", SQ_OBSERVE_NODE_Y, scale, ns);
  observe(sc, "pillar_tip_dx_mm", SQ_OBSERVE_NODE_X, pillar, np);
  observe(sc, "overlap_mm", SQ_OBSERVE_NODE_Y, scale >= 0 ? pillar : -1, np)->minus = tip_y;
  sqObserverDef *o = observe(sc, "F_N", SQ_OBSERVE_PAIR_FX, driver, 0);
  o->other = target;
  o = observe(sc, "W_N", SQ_OBSERVE_PAIR_FY, driver, 0);
  o->other = target;
  o = observe(sc, "contact_s_mm", SQ_OBSERVE_PAIR_ARC, driver, 0);
  o->other = target;
  observe(sc, "n_contacts", SQ_OBSERVE_ACTIVE_CONTACTS, 0, 0);
  o = observe(sc, "state", SQ_OBSERVE_PAIR_STATE, driver, 0);
  o->other = target;
  sqEngagementDef *e = &sc->eng[0];
  sc->neng = 1;
  e->driver = driver;
  e->target = target;
  /* once the driver's tip has passed a pillar's tip, the released pillar
   * brushing its underside is not an engagement */
  e->driver_tip = target == pillar ? driver_node : -1;
  e->target_tip = target == pillar ? np : -1;
  e->hold_s = p->lost_contact_hold_s;
  e->stop_when_over = p->stop_on_lost_contact;
  e->anchor_force_N = p->anchor_force_N;
  e->anchor_travel_mm = p->anchor_travel_mm;
  e->anchor_slide_mm = p->anchor_slide_mm;
}

sqValue *sq__result_add(sqRunResult *r, const char *name, sqValueKind kind, double x) {
  if (r->count >= SQ_RESULT_MAX_VALUES) return NULL;
  sqValue *v = &r->values[r->count++];
  memset(v, 0, sizeof *v);
  snprintf(v->name, sizeof v->name, "%s", name);
  v->kind = kind;
  v->number = x;
  return v;
}

void sq__result_add_text(sqRunResult *r, const char *name, const char *text) {
  sqValue *v = sq__result_add(r, name, SQ_VALUE_TEXT, NAN);
  if (v) snprintf(v->text, sizeof v->text, "%s", text);
}
