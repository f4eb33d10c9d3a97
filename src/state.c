/* state.c: the mutable state of a run: data, and its plain accessors. */
#include "state.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sqStatus sq_state_new(const sqModel *m, sqState **out) {
  *out = NULL;
  sqState *s = calloc(1, sizeof *s);
  if (!s) return SQ_ERR_NOMEM;
  s->shape = m->shape;
  s->dim = 2 * m->dof;
  s->y = calloc((size_t)(s->dim > 0 ? s->dim : 1), sizeof(double));
  s->capcon = 16;
  s->con = calloc((size_t)s->capcon, sizeof(sqContact));
  s->con_next = calloc((size_t)s->capcon, sizeof(sqContact));
  s->aabb = calloc((size_t)(4 * m->body_count), sizeof(double));
  s->order = calloc((size_t)m->body_count, sizeof(int));
  if (!s->y || !s->con || !s->con_next || !s->aabb || !s->order) {
    sq_state_free(s);
    return SQ_ERR_NOMEM;
  }
  sq_state_reset(m, s);
  *out = s;
  return SQ_OK;
}

void sq_state_free(sqState *s) {
  if (!s) return;
  free(s->y);
  free(s->con);
  free(s->con_next);
  free(s->aabb);
  free(s->order);
  free(s->pairs);
  free(s);
}

void sq_state_reset(const sqModel *m, sqState *s) {
  if (!sq__state_of(m, s)) return; /* another model's: left as it is */
  s->t = 0.0;
  memset(s->y, 0, sizeof(double) * (size_t)s->dim);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    for (int j = 0; j < bm->n; j++) s->y[bm->dof0 + j] = bm->init_dir;
  }
  for (int c = 0; c < m->carrier_count; c++) { /* free coordinates: on the path at t = 0 */
    const sqCarrierModel *cm = &m->carriers[c];
    double p[2], v[2], a[2];
    sq__path_eval(&cm->path, 0.0, p, v, a);
    for (int k = 0, i = cm->dof0; k < 2; k++)
      if (cm->free[k]) {
        s->y[i] = p[k];
        s->y[m->dof + i] = v[k];
        i++;
      }
  }
  memset(&s->stats, 0, sizeof s->stats);
  memset(&s->work, 0, sizeof s->work);
  s->ncon = 0;
  s->contacts_dirty = 1;
  s->max_overlap = 0.0;
  for (int b = 0; b < m->body_count; b++) s->order[b] = b;
  sq__state_forget(s);
}

void sq__state_forget(sqState *s) {
  s->mem.gen++;
  s->mem.fresh = 1;
}

sqStatus sq__state_reserve_tracks(sqState *s, int n) {
  if (n <= s->capcon) return SQ_OK;
  int cap = s->capcon;
  while (cap < n) cap *= 2;
  sqContact *a = realloc(s->con, sizeof(sqContact) * (size_t)cap);
  if (!a) return SQ_ERR_NOMEM;
  s->con = a;
  sqContact *b = realloc(s->con_next, sizeof(sqContact) * (size_t)cap);
  if (!b) return SQ_ERR_NOMEM;
  s->con_next = b;
  s->capcon = cap;
  return SQ_OK;
}

sqStatus sq_state_copy(const sqModel *m, sqState *dst, const sqState *src) {
  if (!sq__state_of(m, dst) || !sq__state_of(m, src)) return SQ_ERR_INPUT;
  if (sq__state_reserve_tracks(dst, src->ncon) != SQ_OK) return SQ_ERR_NOMEM;
  if (src->cappairs > dst->cappairs) {
    int *p = realloc(dst->pairs, sizeof(int) * 2 * (size_t)src->cappairs);
    if (!p) return SQ_ERR_NOMEM;
    dst->pairs = p;
    dst->cappairs = src->cappairs;
  }
  dst->t = src->t;
  memcpy(dst->y, src->y, sizeof(double) * (size_t)src->dim);
  dst->stats = src->stats;
  dst->work = src->work;
  dst->ncon = src->ncon;
  memcpy(dst->con, src->con, sizeof(sqContact) * (size_t)src->ncon);
  dst->contacts_dirty = src->contacts_dirty;
  memcpy(dst->aabb, src->aabb, sizeof(double) * 4 * (size_t)m->body_count);
  memcpy(dst->order, src->order, sizeof(int) * (size_t)m->body_count);
  dst->npairs = src->npairs;
  if (src->npairs) memcpy(dst->pairs, src->pairs, sizeof(int) * 2 * (size_t)src->npairs);
  dst->max_overlap = src->max_overlap;
  /* a copy goes on with the run it copies, as another state */
  uint64_t gen = dst->mem.gen;
  dst->mem = src->mem;
  dst->mem.gen = gen + 1;
  return SQ_OK;
}

double sq_state_time_s(const sqState *s) { return s->t; }
sqStats sq_state_stats(const sqState *s) { return s->stats; }

void sq_state_get(const sqModel *m, const sqState *s, double *y) {
  if (!sq__state_of(m, s)) { /* y holds m's state size: NaN, and no more */
    for (int i = 0; i < 2 * m->dof; i++) y[i] = NAN;
    return;
  }
  memcpy(y, s->y, sizeof(double) * (size_t)s->dim);
}

sqStatus sq_state_set(const sqModel *m, sqState *s, double t, const double *y) {
  if (!sq__state_of(m, s) || !isfinite(t)) return SQ_ERR_INPUT;
  for (int i = 0; i < s->dim; i++)
    if (!isfinite(y[i])) return SQ_ERR_INPUT;
  s->t = t;
  memcpy(s->y, y, sizeof(double) * (size_t)s->dim);
  s->ncon = 0; /* a new configuration: no contact history carries over */
  s->contacts_dirty = 1;
  sq__state_forget(s);
  return SQ_OK;
}

sqStatus sq_state_set_angles(const sqModel *m, sqState *s, int body, const double *a) {
  if (!sq__state_of(m, s) || body < 0 || body >= m->body_count || m->bodies[body].kinematic)
    return SQ_ERR_INPUT;
  const sqBodyModel *bm = &m->bodies[body];
  for (int j = 0; j < bm->n; j++)
    if (!isfinite(a[j]) || (bm->rigid && a[j] != a[0])) return SQ_ERR_INPUT; /* one angle */
  for (int j = 0; j < bm->n; j++) s->y[bm->dof0 + j] = a[j];
  s->ncon = 0; /* a new configuration: no contact history carries over */
  s->contacts_dirty = 1;
  sq__state_forget(s);
  return SQ_OK;
}

/* body and segment seg (1..n) exist in m, and s is a state of m's shape */
static int has_segment(const sqModel *m, const sqState *s, int body, int seg) {
  return sq__state_of(m, s) && body >= 0 && body < m->body_count && seg >= 1 &&
         seg <= m->bodies[body].n;
}

double sq_state_angle_rad(const sqModel *m, const sqState *s, int body, int seg) {
  if (!has_segment(m, s, body, seg)) return NAN;
  const sqBodyModel *bm = &m->bodies[body];
  return bm->kinematic ? bm->init_dir : s->y[bm->dof0 + seg - 1];
}

double sq_state_rate_rad_s(const sqModel *m, const sqState *s, int body, int seg) {
  if (!has_segment(m, s, body, seg)) return NAN;
  const sqBodyModel *bm = &m->bodies[body];
  return bm->kinematic ? 0.0 : s->y[m->dof + bm->dof0 + seg - 1];
}

int sq_state_contact_count(const sqState *s) { return s->ncon; }
double sq_state_max_overlap_mm(const sqState *s) { return s->max_overlap; }

sqStatus sq_state_contact(const sqState *s, int i, sqContactInfo *o) {
  if (i < 0 || i >= s->ncon) return SQ_ERR_INPUT;
  const sqContact *c = &s->con[i];
  o->node_body = c->a;
  o->node = c->node;
  o->seg_body = c->b;
  o->segment = c->seg + 1;
  o->active = c->active;
  o->slipping = c->slipping;
  o->s_mm = c->arc;
  o->overlap_mm = c->overlap;
  o->normal_N = c->fn;
  o->tangential_N = c->ft;
  o->fx_N = c->fx;
  o->fy_N = c->fy;
  o->x_mm = c->px;
  o->y_mm = c->py;
  return SQ_OK;
}
