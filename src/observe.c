/* observe.c: energy, the frequency bound, and contact sums of a state. */
#include "observe.h"

#include "chain.h"
#include "passive.h"

#include <math.h>
#include <string.h>

/* Contact penalty energy of the tracked contacts. */
static double contact_energy(const sqModel *m, const sqState *s) {
  double e = 0.0;
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active) continue;
    const sqPairParams *pp = sq__pair(m, c->a, c->b);
    e += 0.5 * pp->Kn * c->overlap * c->overlap;
    if (pp->Ks > 0.0) e += 0.5 * c->ft * c->ft / pp->Ks;
  }
  return e;
}

sqEnergy sq_state_energy(const sqModel *m, const sqState *s) {
  sqEnergy e = {0, 0, 0, 0, 0};
  if (!sq__state_of(m, s)) {
    e.kinetic_mJ = e.spring_mJ = e.gravity_mJ = e.load_mJ = e.contact_mJ = NAN;
    return e;
  }
  e.contact_mJ = contact_energy(m, s);
  const double *w = s->y + m->dof;
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    double p[2], v[2], a[2];
    sq__base_eval(m, b, s->t, s->y, p, v, a);
    double prev = bm->rest0;
    for (int j = 0; j < bm->n; j++) {
      double ang = s->y[bm->dof0 + j], om = w[bm->dof0 + j];
      double c = cos(ang), sn = sin(ang), h = 0.5 * bm->ds[j];
      /* centre of mass position and velocity */
      double cx = p[0] + h * c, cy = p[1] + h * sn;
      double vx = v[0] - h * om * sn, vy = v[1] + h * om * c;
      e.kinetic_mJ += 0.5 * bm->mass[j] * (vx * vx + vy * vy) + 0.5 * bm->icm[j] * om * om;
      e.gravity_mJ -= bm->mass[j] * (m->gravity[0] * cx + m->gravity[1] * cy);
      double rel = ang - prev;
      e.spring_mJ += 0.5 * bm->k[j] * rel * rel;
      prev = ang;
      p[0] += 2.0 * h * c;
      p[1] += 2.0 * h * sn;
      v[0] -= 2.0 * h * om * sn;
      v[1] += 2.0 * h * om * c;
    }
  }
  for (int c = 0; c < m->carrier_count; c++) {
    const sqCarrierModel *cm = &m->carriers[c];
    double p[2], v[2], a[2];
    sq__carrier_eval(m, c, s->t, s->y, p, v, a);
    e.kinetic_mJ += 0.5 * cm->mass * (v[0] * v[0] + v[1] * v[1]);
    e.gravity_mJ -= cm->mass * (m->gravity[0] * p[0] + m->gravity[1] * p[1]);
  }
  for (int l = 0; l < m->load_count; l++) {
    const sqLoadDef *ld = &m->loads[l];
    double x0, y0, x1, y1;
    sq__node(m, s->y, s->t, ld->body, ld->segment - 1, &x0, &y0);
    sq__node(m, s->y, s->t, ld->body, ld->segment, &x1, &y1);
    double f = ld->r_mm / m->bodies[ld->body].ds[ld->segment - 1];
    double px = x0 + f * (x1 - x0), py = y0 + f * (y1 - y0);
    e.load_mJ -= sq__load_factor(ld, s->t) * (ld->fx_N * px + ld->fy_N * py);
  }
  return e;
}

/* Add contact c to e: sgn -1 if its node is on the driver, +1 if on the target. */
static void pair_add(sqPairSum *e, const sqContact *c, double sgn, double arc, int on) {
  e->fx += sgn * c->fx;
  e->fy += sgn * c->fy;
  e->arc_mean += c->fn * arc; /* a sum until pair_done */
  e->fn_sum += c->fn;
  if (!e->any || c->fn > e->fn) {
    e->fn = c->fn;
    e->arc = arc;
    e->state = c->slipping ? 2 : 1;
    e->other = on;
  }
  e->any = 1;
}

/* The mean place: the normal-force-weighted mean of the arcs added. */
static void pair_done(sqPairSum *e) {
  e->arc_mean = e->fn_sum > 0.0 ? e->arc_mean / e->fn_sum : e->arc;
}

static void pair_clear(sqPairSum *e) {
  memset(e, 0, sizeof *e);
  e->arc = NAN;
  e->other = -1;
}

void sq__group_sums(const sqModel *m, const sqState *s, const int *driver_of, const int *group,
                    int n, sqPairSum *out) {
  for (int i = 0; i < n; i++) pair_clear(&out[i]);
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active) continue;
    int ia = driver_of[c->a], ib = driver_of[c->b];
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    if (ia >= 0 && bb->group == group[ia] && !bb->kinematic) /* the node is on the driver */
      pair_add(&out[ia], c, -1.0, c->arc, c->b);
    if (ib >= 0 && ba->group == group[ib] && !ba->kinematic)
      pair_add(&out[ib], c, 1.0, ba->arc0[c->node], c->a);
  }
  for (int i = 0; i < n; i++) pair_done(&out[i]);
}

void sq__pair_sum(const sqModel *m, const sqState *s, int by, int on, sqPairSum *e) {
  pair_clear(e);
  const sqBodyModel *tb = &m->bodies[on];
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active) continue;
    double sgn, arc;
    if (c->a == by && c->b == on) {
      sgn = -1.0; /* the track holds the force on its node: by's */
      arc = c->arc;
    } else if (c->a == on && c->b == by) {
      sgn = 1.0;
      arc = tb->arc0[c->node];
    } else {
      continue;
    }
    pair_add(e, c, sgn, arc, on);
  }
  pair_done(e);
}

int sq__active_contacts(const sqState *s) {
  int n = 0;
  for (int i = 0; i < s->ncon; i++) n += s->con[i].active;
  return n;
}

sqObserverDef sq_default_observer_def(void) {
  sqObserverDef o;
  memset(&o, 0, sizeof o);
  o.kind = SQ_OBSERVE_EMPTY;
  o.scale = 1.0;
  o.minus = -1;
  o.since_engagement = -1;
  return o;
}

static const char *const state_labels[3] = {"none", "stick", "slip"};

double sq__observe_raw(const sqModel *m, const sqState *s, const sqObserverDef *o, int engaged_now,
                       int anchored, const double *carrier_f, const char **label) {
  double x, y, v[2];
  sqPairSum e;
  *label = NULL;
  switch (o->kind) {
  case SQ_OBSERVE_EMPTY: return NAN;
  case SQ_OBSERVE_TIME: return s->t;
  case SQ_OBSERVE_NODE_X:
  case SQ_OBSERVE_NODE_Y:
    sq__node(m, s->y, s->t, o->body, o->index, &x, &y);
    return o->kind == SQ_OBSERVE_NODE_X ? x : y;
  case SQ_OBSERVE_SEGMENT_ANGLE: return sq_state_angle_rad(m, s, o->body, o->index) / SQ_DEG;
  case SQ_OBSERVE_PAIR_FX:
  case SQ_OBSERVE_PAIR_FY:
  case SQ_OBSERVE_PAIR_ARC:
  case SQ_OBSERVE_PAIR_STATE:
    sq__pair_sum(m, s, o->body, o->other, &e);
    if (o->kind == SQ_OBSERVE_PAIR_FX) return e.any ? e.fx : 0.0;
    if (o->kind == SQ_OBSERVE_PAIR_FY) return e.any ? e.fy : 0.0;
    if (o->kind == SQ_OBSERVE_PAIR_ARC) return e.any ? e.arc : NAN;
    *label = state_labels[e.any ? e.state : 0];
    return e.any ? e.state : 0;
  case SQ_OBSERVE_ACTIVE_CONTACTS: return sq__active_contacts(s);
  case SQ_OBSERVE_ENGAGED: return engaged_now;
  case SQ_OBSERVE_ANCHORED: return anchored;
  case SQ_OBSERVE_BODY_FX:
  case SQ_OBSERVE_BODY_FY: {
    double f = 0.0;
    for (int i = 0; i < s->ncon; i++) {
      const sqContact *c = &s->con[i];
      if (!c->active || (c->a != o->body && c->b != o->body)) continue;
      double v = o->kind == SQ_OBSERVE_BODY_FX ? c->fx : c->fy; /* the force on the node */
      f += c->a == o->body ? v : -v;
    }
    return f;
  }
  case SQ_OBSERVE_CARRIER_X:
  case SQ_OBSERVE_CARRIER_Y:
  case SQ_OBSERVE_CARRIER_VX:
  case SQ_OBSERVE_CARRIER_VY:
    sq_state_carrier(m, s, o->body, &x, &y, &v[0], &v[1]);
    return o->kind == SQ_OBSERVE_CARRIER_X   ? x
           : o->kind == SQ_OBSERVE_CARRIER_Y ? y
           : o->kind == SQ_OBSERVE_CARRIER_VX ? v[0]
                                              : v[1];
  case SQ_OBSERVE_GROUP_FX:
  case SQ_OBSERVE_GROUP_FY: {
    double f = 0.0;
    for (int i = 0; i < s->ncon; i++) {
      const sqContact *c = &s->con[i];
      if (!c->active) continue;
      int ga = m->bodies[c->a].group, gb = m->bodies[c->b].group;
      double v = o->kind == SQ_OBSERVE_GROUP_FX ? c->fx : c->fy; /* the force on the node */
      if (ga == o->body && gb == o->other) f += v;
      if (gb == o->body && ga == o->other) f -= v;
    }
    return f;
  }
  case SQ_OBSERVE_CARRIER_FX:
  case SQ_OBSERVE_CARRIER_FY:
    return carrier_f ? carrier_f[2 * o->body + (o->kind == SQ_OBSERVE_CARRIER_FY)] : NAN;
  }
  return NAN;
}

int sq__observer_needs_rhs(const sqObserverDef *o) {
  return o->kind == SQ_OBSERVE_CARRIER_FX || o->kind == SQ_OBSERVE_CARRIER_FY;
}

sqStatus sq__observer_check(const sqModel *m, const sqObserverDef *o, int i, int engagements,
                            char *err, size_t err_sz) {
  const char *nm = o->name ? o->name : "(unnamed)";
  int nb = m->body_count;
  int needs_body = (o->kind >= SQ_OBSERVE_NODE_X && o->kind <= SQ_OBSERVE_PAIR_STATE) ||
                   o->kind == SQ_OBSERVE_BODY_FX || o->kind == SQ_OBSERVE_BODY_FY;
  int pair = o->kind >= SQ_OBSERVE_PAIR_FX && o->kind <= SQ_OBSERVE_PAIR_STATE;
  if ((int)o->kind < SQ_OBSERVE_EMPTY || o->kind > SQ_OBSERVE_GROUP_FY || !o->name) {
    sq__err(err, err_sz, "observer %d (%s): unknown kind %d or no name", i, nm, (int)o->kind);
    return SQ_ERR_INPUT;
  }
  if (o->kind >= SQ_OBSERVE_CARRIER_X && o->kind <= SQ_OBSERVE_CARRIER_FY &&
      (o->body < 0 || o->body >= m->carrier_count)) {
    sq__err(err, err_sz, "observer %d (%s): carrier %d: the world has %d carriers", i, nm,
            o->body, m->carrier_count);
    return SQ_ERR_INPUT;
  }
  if (needs_body && (o->body < 0 || o->body >= nb || (pair && (o->other < 0 || o->other >= nb)))) {
    sq__err(err, err_sz, "observer %d (%s): body %d / other %d: the world has bodies 0 to %d", i,
            nm, o->body, o->other, nb - 1);
    return SQ_ERR_INPUT;
  }
  int n = needs_body ? m->bodies[o->body].n : 0;
  if ((o->kind == SQ_OBSERVE_NODE_X || o->kind == SQ_OBSERVE_NODE_Y) && (o->index < 0 || o->index > n)) {
    sq__err(err, err_sz, "observer %d (%s): node %d: must be from 0 to %d", i, nm, o->index, n);
    return SQ_ERR_INPUT;
  }
  if (o->kind == SQ_OBSERVE_SEGMENT_ANGLE && (o->index < 1 || o->index > n)) {
    sq__err(err, err_sz, "observer %d (%s): segment %d: must be from 1 to %d", i, nm, o->index, n);
    return SQ_ERR_INPUT;
  }
  if (o->minus >= i || o->minus < -1 || o->since_engagement >= engagements ||
      o->since_engagement < -1 || !isfinite(o->scale) || !isfinite(o->offset)) {
    sq__err(err, err_sz,
            "observer %d (%s): minus %d must name an earlier observer, since_engagement %d a "
            "monitor, scale %g and offset %g be finite",
            i, nm, o->minus, o->since_engagement, o->scale, o->offset);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}
