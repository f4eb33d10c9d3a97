/* kinematics.c: paths, directions, nodes; the pipeline's first stage. */
#include "kinematics.h"
#include "state.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sqStatus sq__scratch_init(sqScratch *w, const sqModel *m) {
  memset(w, 0, sizeof *w);
  int n = m->max_n > 0 ? m->max_n : 1, ns = m->total_segments > 0 ? m->total_segments : 1;
  w->max_n = n;
  w->total_segments = ns;
  int nn = m->total_nodes > 0 ? m->total_nodes : 1, nc = m->carrier_count;
  /* M: 4 per segment for the chain recursion; acc: 4 per segment for the inverse mass */
  w->key_dim = 2 * m->dof;
  w->fx = calloc((size_t)(7 * ns + 4 * ns + 6 * n + 4 * nn + 4 * nc + w->key_dim), sizeof(double));
  if (!w->fx) return SQ_ERR_NOMEM;
  w->fy = w->fx + ns;
  w->tau = w->fy + ns;
  w->rfx = w->tau + ns;
  w->rfy = w->rfx + ns;
  w->cs = w->rfy + ns;
  w->sn = w->cs + ns;
  w->M = w->sn + ns;
  w->q = w->M + 4 * ns;
  w->acc = w->q + 2 * n;
  w->nx = w->acc + 4 * n;
  w->ny = w->nx + nn;
  w->nvx = w->ny + nn;
  w->nvy = w->nvx + nn;
  w->cf = w->nvy + nn;
  w->cext = w->cf + 2 * nc;
  w->key_y = w->cext + 2 * nc;
  w->ncarriers = nc;
  return SQ_OK;
}

void sq__scratch_free(sqScratch *w) {
  free(w->fx);
  memset(w, 0, sizeof *w);
}

void sq__clear_forces(const sqModel *m, sqScratch *w) {
  memset(w->fx, 0, 5 * (size_t)m->total_segments * sizeof(double));
  if (m->carrier_count > 0) memset(w->cext, 0, 2 * (size_t)m->carrier_count * sizeof(double));
}

void sq__carrier_eval(const sqModel *m, int c, double t, const double *y, double pos[2],
                      double vel[2], double acc[2]) {
  const sqCarrierModel *cm = &m->carriers[c];
  sq__path_eval(&cm->path, t, pos, vel, acc);
  for (int k = 0, i = cm->dof0; k < 2; k++) {
    if (!cm->free[k]) continue;
    pos[k] = y[i];
    vel[k] = y[m->dof + i];
    if (t >= cm->release) acc[k] = 0.0; /* the dynamics solves for it; before, it follows the path */
    i++;
  }
}

void sq__base_eval(const sqModel *m, int b, double t, const double *y, double pos[2],
                   double vel[2], double acc[2]) {
  const sqBodyModel *bm = &m->bodies[b];
  if (bm->carrier < 0) {
    sq__path_eval(&bm->path, t, pos, vel, acc);
    return;
  }
  sq__carrier_eval(m, bm->carrier, t, y, pos, vel, acc);
  pos[0] += bm->path.def.x0_mm;
  pos[1] += bm->path.def.y0_mm;
}

/* The cosines and sines of body bm's first n segment directions: a
 * kinematic body's fixed ones (computed at model build), or the state's. */
static void directions(const sqBodyModel *bm, const double *y, int n, double *cs, double *sn) {
  for (int j = 0; j < n; j++) {
    if (bm->kinematic) {
      cs[j] = bm->init_cos;
      sn[j] = bm->init_sin;
    } else {
      double a = y[bm->dof0 + j];
      cs[j] = cos(a);
      sn[j] = sin(a);
    }
  }
}

void sq__trig(const sqModel *m, const double *y, sqScratch *w) {
  w->key_valid = 0;
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    directions(bm, y, bm->n, w->cs + bm->seg0, w->sn + bm->seg0);
  }
}

/* Nodes of one body from its base kinematics and directions. */
static void body_nodes(const sqBodyModel *bm, int n, const double p[2], const double v[2],
                       const double *rates, const double *cs, const double *sn, double *nx,
                       double *ny, double *nvx, double *nvy) {
  nx[0] = p[0];
  ny[0] = p[1];
  if (nvx) {
    nvx[0] = v[0];
    nvy[0] = v[1];
  }
  for (int j = 0; j < n; j++) {
    nx[j + 1] = nx[j] + bm->ds[j] * cs[j];
    ny[j + 1] = ny[j] + bm->ds[j] * sn[j];
    if (nvx) {
      double om = rates ? rates[j] : 0.0;
      nvx[j + 1] = nvx[j] - bm->ds[j] * om * sn[j];
      nvy[j + 1] = nvy[j] + bm->ds[j] * om * cs[j];
    }
  }
}

/* w's nodes were computed at exactly this model, time and state. */
static int nodes_current(const sqModel *m, const sqScratch *w, double t, const double *y) {
  return 2 * m->dof <= w->key_dim && w->key_valid && w->key_model == m &&
         memcmp(&w->key_t, &t, sizeof t) == 0 &&
         memcmp(w->key_y, y, sizeof(double) * (size_t)(2 * m->dof)) == 0;
}

void sq__nodes(const sqModel *m, double t, const double *y, sqScratch *w) {
  size_t ysz = sizeof(double) * (size_t)(2 * m->dof);
  int keyed = 2 * m->dof <= w->key_dim; /* the key has room for this model's state */
  if (nodes_current(m, w, t, y)) return;
  sq__trig(m, y, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    double p[2], v[2], a[2];
    sq__base_eval(m, b, t, y, p, v, a);
    int k = bm->node0, g = bm->seg0;
    body_nodes(bm, bm->n, p, v, bm->kinematic ? NULL : y + m->dof + bm->dof0, w->cs + g, w->sn + g,
               w->nx + k, w->ny + k, w->nvx + k, w->nvy + k);
  }
  if (keyed) {
    memcpy(w->key_y, y, ysz);
    w->key_model = m;
    w->key_t = t;
    w->key_valid = 1;
  }
}

void sq__node(const sqModel *m, const double *y, double t, int b, int node, double *x,
              double *yy) {
  const sqBodyModel *bm = &m->bodies[b];
  double p[2], v[2], a[2], cs[SQ_MAX_SEGMENTS], sn[SQ_MAX_SEGMENTS];
  double nx[SQ_MAX_SEGMENTS + 1], ny[SQ_MAX_SEGMENTS + 1];
  sq__base_eval(m, b, t, y, p, v, a);
  if (node < 0) node = 0;
  if (node > bm->n) node = bm->n;
  directions(bm, y, node, cs, sn);
  body_nodes(bm, node, p, v, NULL, cs, sn, nx, ny, NULL, NULL); /* up to the node asked for */
  *x = nx[node];
  *yy = ny[node];
}

void sq__node_from(const sqModel *m, const sqScratch *w, const double *y, double t, int b,
                   int node, double *x, double *yy) {
  if (w && nodes_current(m, w, t, y)) {
    const sqBodyModel *bm = &m->bodies[b];
    int k = bm->node0 + (node < 0 ? 0 : node > bm->n ? bm->n : node);
    *x = w->nx[k];
    *yy = w->ny[k];
    return;
  }
  sq__node(m, y, t, b, node, x, yy);
}

void sq_state_node(const sqModel *m, const sqState *s, int body, int node, double *x, double *y) {
  if (!sq__state_of(m, s) || body < 0 || body >= m->body_count || node < 0 ||
      node > m->bodies[body].n) { /* another model's state, or no such node */
    *x = *y = NAN;
    return;
  }
  sq__node(m, s->y, s->t, body, node, x, y);
}

void sq_state_carrier(const sqModel *m, const sqState *s, int c, double *x, double *y, double *vx,
                      double *vy) {
  double p[2] = {NAN, NAN}, v[2] = {NAN, NAN}, a[2];
  if (sq__state_of(m, s) && c >= 0 && c < m->carrier_count)
    sq__carrier_eval(m, c, s->t, s->y, p, v, a);
  if (x) *x = p[0];
  if (y) *y = p[1];
  if (vx) *vx = v[0];
  if (vy) *vy = v[1];
}
