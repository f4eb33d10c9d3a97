/* state.c: the mutable state of a run, and quantities read off it. */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sqStatus sq_state_new(const sqModel *m, sqState **out) {
  *out = NULL;
  sqState *s = calloc(1, sizeof *s);
  if (!s) return SQ_ERR_NOMEM;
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
  s->t = 0.0;
  memset(s->y, 0, sizeof(double) * (size_t)s->dim);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    for (int j = 0; j < bm->n; j++) s->y[bm->dof0 + j] = bm->init_dir;
  }
  memset(&s->stats, 0, sizeof s->stats);
  s->ncon = 0;
  s->contacts_dirty = 1;
  s->max_overlap = 0.0;
  for (int b = 0; b < m->body_count; b++) s->order[b] = b;
}

double sq_state_time_s(const sqState *s) { return s->t; }
sqStats sq_state_stats(const sqState *s) { return s->stats; }

sqStatus sq_state_set_angles(const sqModel *m, sqState *s, int body, const double *a) {
  if (body < 0 || body >= m->body_count || m->bodies[body].kinematic) return SQ_ERR_INPUT;
  const sqBodyModel *bm = &m->bodies[body];
  for (int j = 0; j < bm->n; j++) {
    if (!isfinite(a[j])) return SQ_ERR_INPUT;
    s->y[bm->dof0 + j] = a[j];
  }
  s->ncon = 0; /* a new configuration: no contact history carries over */
  s->contacts_dirty = 1;
  return SQ_OK;
}

double sq__angle(const sqModel *m, const double *y, int b, int j) {
  const sqBodyModel *bm = &m->bodies[b];
  return bm->kinematic ? bm->init_dir : y[bm->dof0 + j];
}

double sq_state_angle_rad(const sqModel *m, const sqState *s, int body, int seg) {
  return sq__angle(m, s->y, body, seg - 1);
}

double sq_state_rate_rad_s(const sqModel *m, const sqState *s, int body, int seg) {
  const sqBodyModel *bm = &m->bodies[body];
  return bm->kinematic ? 0.0 : s->y[m->dof + bm->dof0 + seg - 1];
}

void sq__path_eval(const sqBodyModel *bm, double t, double pos[2], double vel[2], double acc[2]) {
  const sqPathDef *p = &bm->path;
  pos[0] = p->x0_mm;
  pos[1] = p->y0_mm;
  vel[0] = vel[1] = acc[0] = acc[1] = 0.0;
  if (p->kind == SQ_PATH_CONSTANT_VELOCITY) {
    pos[0] += p->vx_mm_s * t;
    pos[1] += p->vy_mm_s * t;
    vel[0] = p->vx_mm_s;
    vel[1] = p->vy_mm_s;
  } else if (p->kind == SQ_PATH_TABLE) {
    int n = p->table.count;
    const double *tt = bm->tab_t;
    if (t <= tt[0]) {
      pos[0] += bm->tab_x[0];
      pos[1] += bm->tab_y[0];
    } else if (t >= tt[n - 1]) {
      pos[0] += bm->tab_x[n - 1];
      pos[1] += bm->tab_y[n - 1];
    } else {
      /* a NULL accelerator makes GSL bisect: no mutable cache in the model */
      pos[0] += gsl_interp_eval(bm->interp_x, tt, bm->tab_x, t, NULL);
      pos[1] += gsl_interp_eval(bm->interp_y, tt, bm->tab_y, t, NULL);
      vel[0] = gsl_interp_eval_deriv(bm->interp_x, tt, bm->tab_x, t, NULL);
      vel[1] = gsl_interp_eval_deriv(bm->interp_y, tt, bm->tab_y, t, NULL);
      if (n > 2) {
        acc[0] = gsl_interp_eval_deriv2(bm->interp_x, tt, bm->tab_x, t, NULL);
        acc[1] = gsl_interp_eval_deriv2(bm->interp_y, tt, bm->tab_y, t, NULL);
      }
    }
  }
}

void sq__node(const sqModel *m, const double *y, double t, int b, int node, double *x,
              double *yy) {
  const sqBodyModel *bm = &m->bodies[b];
  double p[2], v[2], a[2];
  sq__path_eval(bm, t, p, v, a);
  for (int j = 0; j < node && j < bm->n; j++) {
    double ang = sq__angle(m, y, b, j);
    p[0] += bm->ds[j] * cos(ang);
    p[1] += bm->ds[j] * sin(ang);
  }
  *x = p[0];
  *yy = p[1];
}

void sq_state_node(const sqModel *m, const sqState *s, int body, int node, double *x, double *y) {
  sq__node(m, s->y, s->t, body, node, x, y);
}

double sq__load_factor(const sqLoadDef *l, double t) {
  if (l->ramp_s <= 0.0 || t >= l->ramp_s) return 1.0;
  if (t <= 0.0) return 0.0;
  double u = t / l->ramp_s;
  return u * u * (3.0 - 2.0 * u); /* smoothstep: no jerk at either end of the ramp */
}

sqEnergy sq_state_energy(const sqModel *m, const sqState *s) {
  sqEnergy e = {0, 0, 0, 0, 0};
  e.contact_mJ = sq__contact_energy(m, s);
  const double *w = s->y + m->dof;
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    double p[2], v[2], a[2];
    sq__path_eval(bm, s->t, p, v, a);
    double prev = bm->rest0;
    for (int j = 0; j < bm->n; j++) {
      double ang = s->y[bm->dof0 + j], om = w[bm->dof0 + j];
      double c = cos(ang), sn = sin(ang), h = 0.5 * bm->ds[j];
      /* centre of mass velocity */
      double cy = p[1] + h * sn; /* centre of mass height */
      double vx = v[0] - h * om * sn, vy = v[1] + h * om * c;
      e.kinetic_mJ += 0.5 * bm->mass[j] * (vx * vx + vy * vy) + 0.5 * bm->icm[j] * om * om;
      e.gravity_mJ += bm->mass[j] * m->gravity * cy;
      double rel = ang - prev;
      e.spring_mJ += 0.5 * bm->k[j] * rel * rel;
      prev = ang;
      p[0] += 2.0 * h * c;
      p[1] += 2.0 * h * sn;
      v[0] -= 2.0 * h * om * sn;
      v[1] += 2.0 * h * om * c;
    }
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

int sq_state_contact_count(const sqState *s) { return s->ncon; }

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

sqStatus sq_state_refresh_contacts(const sqModel *m, sqState *s) {
  sqScratch w;
  if (sq__scratch_init(&w, m) != SQ_OK) return SQ_ERR_NOMEM;
  sqStatus st = sq__contact_update(m, s, &w);
  sq__scratch_free(&w);
  s->contacts_dirty = 0;
  return st;
}
