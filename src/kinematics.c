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
  int nn = m->total_nodes > 0 ? m->total_nodes : 1;
  /* M: 4 per segment for the chain recursion; acc: 4 per segment for the inverse mass */
  w->fx = calloc((size_t)(7 * ns + 4 * n + 5 * n + 4 * nn), sizeof(double));
  if (!w->fx) return SQ_ERR_NOMEM;
  w->fy = w->fx + ns;
  w->tau = w->fy + ns;
  w->rfx = w->tau + ns;
  w->rfy = w->rfx + ns;
  w->cs = w->rfy + ns;
  w->sn = w->cs + ns;
  w->M = w->sn + ns;
  w->q = w->M + 4 * n;
  w->acc = w->q + n;
  w->nx = w->acc + 4 * n;
  w->ny = w->nx + nn;
  w->nvx = w->ny + nn;
  w->nvy = w->nvx + nn;
  return SQ_OK;
}

void sq__scratch_free(sqScratch *w) {
  free(w->fx);
  memset(w, 0, sizeof *w);
}

void sq__clear_forces(const sqModel *m, sqScratch *w) {
  memset(w->fx, 0, 5 * (size_t)m->total_segments * sizeof(double));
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

double sq__angle(const sqModel *m, const double *y, int b, int j) {
  const sqBodyModel *bm = &m->bodies[b];
  return bm->kinematic ? bm->init_dir : y[bm->dof0 + j];
}

void sq__trig(const sqModel *m, const double *y, sqScratch *w) {
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    for (int j = 0; j < bm->n; j++) {
      double a = sq__angle(m, y, b, j);
      w->cs[bm->seg0 + j] = cos(a);
      w->sn[bm->seg0 + j] = sin(a);
    }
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

void sq__nodes(const sqModel *m, double t, const double *y, sqScratch *w) {
  sq__trig(m, y, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    double p[2], v[2], a[2];
    sq__path_eval(bm, t, p, v, a);
    int k = bm->node0, g = bm->seg0;
    body_nodes(bm, bm->n, p, v, bm->kinematic ? NULL : y + m->dof + bm->dof0, w->cs + g, w->sn + g,
               w->nx + k, w->ny + k, w->nvx + k, w->nvy + k);
  }
}

void sq__node(const sqModel *m, const double *y, double t, int b, int node, double *x,
              double *yy) {
  const sqBodyModel *bm = &m->bodies[b];
  double p[2], v[2], a[2], cs[SQ_MAX_SEGMENTS], sn[SQ_MAX_SEGMENTS];
  double nx[SQ_MAX_SEGMENTS + 1], ny[SQ_MAX_SEGMENTS + 1];
  sq__path_eval(bm, t, p, v, a);
  if (node < 0) node = 0;
  if (node > bm->n) node = bm->n;
  for (int j = 0; j < node; j++) {
    double ang = sq__angle(m, y, b, j);
    cs[j] = cos(ang);
    sn[j] = sin(ang);
  }
  body_nodes(bm, node, p, v, NULL, cs, sn, nx, ny, NULL, NULL); /* up to the node asked for */
  *x = nx[node];
  *yy = ny[node];
}

void sq_state_node(const sqModel *m, const sqState *s, int body, int node, double *x, double *y) {
  sq__node(m, s->y, s->t, body, node, x, y);
}
