/*
 * dynamics.c: forces -> accelerations, the single right-hand side that
 * every integrator calls.
 *
 * Each flexible body is a chain in reduced coordinates: the absolute
 * directions phi_j of its segments (CCW from +x) with the base node on a
 * prescribed path p0(t).  This is equivalent to the paper's 3-unknowns-per-
 * segment formulation (angular acceleration and two joint-force components,
 * paper 3.3-3.5): the joint forces are eliminated by writing the centre of
 * mass of segment k as
 *     c_k = p0 + sum_{i<k} ds_i e_i + (ds_k / 2) e_k,  e_i = (cos, sin) phi_i.
 * Lagrange's equations then read  M(phi) phi'' = Q, with
 *     M_ij = I_i delta_ij + ds_i ds_j cos(phi_i - phi_j) mu_max(i,j)
 *     (mu_j = m_j/2 + sum_{k>j} m_k off the diagonal, m_j/4 + ... on it),
 * and Q the generalised force of: springs (-dV/dphi), viscous moments
 * -c_j w_j, dead loads, gravity, contact, and the inertia of the moving
 * base and of the centripetal accelerations, -m_k a_k applied at c_k with
 *     a_k = p0'' - sum_{i<k} ds_i w_i^2 e_i - (ds_k/2) w_k^2 e_k.
 * A point force F on segment k at distance r from its proximal node
 * contributes  r n_k.F  to Q_k and  ds_j n_j.F  to every Q_j, j < k
 * (n = (-sin, cos)); these are accumulated per segment and summed from the
 * tip down, so the cost is O(n) for forces and O(n^3) for the small dense
 * Cholesky solve (GSL) per body.
 */
#include "internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

sqStatus sq__scratch_init(sqScratch *w, const sqModel *m) {
  memset(w, 0, sizeof *w);
  int n = m->max_n > 0 ? m->max_n : 1, ns = m->total_segments > 0 ? m->total_segments : 1;
  w->max_n = n;
  w->total_segments = ns;
  int nn = m->total_nodes > 0 ? m->total_nodes : 1;
  w->fx = calloc((size_t)(7 * ns + n * n + 3 * n + 4 * nn), sizeof(double));
  if (!w->fx) return SQ_ERR_NOMEM;
  w->fy = w->fx + ns;
  w->tau = w->fy + ns;
  w->rfx = w->tau + ns;
  w->rfy = w->rfx + ns;
  w->cs = w->rfy + ns;
  w->sn = w->cs + ns;
  w->M = w->sn + ns;
  w->q = w->M + n * n;
  w->acc = w->q + n;
  w->nx = w->acc + n;
  w->ny = w->nx + nn;
  w->nvx = w->ny + nn;
  w->nvy = w->nvx + nn;
  return SQ_OK;
}

void sq__scratch_free(sqScratch *w) {
  free(w->fx);
  memset(w, 0, sizeof *w);
}

/* Directions' cosines and sines of every flexible body's segments. */
static void trig(const sqModel *m, const double *y, sqScratch *w) {
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    for (int j = 0; j < bm->n; j++) {
      double a = sq__angle(m, y, b, j);
      w->cs[bm->seg0 + j] = cos(a);
      w->sn[bm->seg0 + j] = sin(a);
    }
  }
}

/* Dead loads and gravity, into the per-segment accumulators. */
static void external_forces(const sqModel *m, double t, double scale, sqScratch *w) {
  for (int l = 0; l < m->load_count; l++) {
    const sqLoadDef *ld = &m->loads[l];
    double f = scale >= 0.0 ? scale : sq__load_factor(ld, t);
    sq__add_force(&m->bodies[ld->body], w, ld->segment - 1, ld->r_mm, f * ld->fx_N, f * ld->fy_N);
  }
  if (m->gravity != 0.0) {
    for (int b = 0; b < m->body_count; b++) {
      const sqBodyModel *bm = &m->bodies[b];
      if (bm->kinematic) continue;
      for (int j = 0; j < bm->n; j++)
        sq__add_force(bm, w, j, 0.5 * bm->ds[j], 0.0, -bm->mass[j] * m->gravity);
    }
  }
}

/* Q of body b from the accumulated point forces, springs and (if w_rates)
 * damping; written to q[0..n-1]. */
static void generalised(const sqBodyModel *bm, const double *ang, const double *rates,
                        const sqScratch *w, double *q) {
  int n = bm->n, g0 = bm->seg0;
  double sx = 0.0, sy = 0.0; /* sum of forces on segments beyond j */
  for (int j = n - 1; j >= 0; j--) {
    int g = g0 + j;
    q[j] = w->tau[g] + bm->ds[j] * (-w->sn[g] * sx + w->cs[g] * sy);
    sx += w->fx[g];
    sy += w->fy[g];
  }
  double prev = bm->rest0;
  for (int j = 0; j < n; j++) {
    double mom = bm->k[j] * (ang[j] - prev);
    q[j] -= mom;
    if (j > 0) q[j - 1] += mom;
    prev = ang[j];
  }
  if (rates)
    for (int j = 0; j < n; j++) q[j] -= bm->c[j] * rates[j];
}

void sq__nodes(const sqModel *m, double t, const double *y, sqScratch *w) {
  trig(m, y, w);
  const double *rates = y + m->dof;
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    double p[2], v[2], a[2];
    sq__path_eval(bm, t, p, v, a);
    int k = bm->node0;
    w->nx[k] = p[0];
    w->ny[k] = p[1];
    w->nvx[k] = v[0];
    w->nvy[k] = v[1];
    for (int j = 0; j < bm->n; j++) {
      int g = bm->seg0 + j;
      double om = bm->kinematic ? 0.0 : rates[bm->dof0 + j];
      w->nx[k + j + 1] = w->nx[k + j] + bm->ds[j] * w->cs[g];
      w->ny[k + j + 1] = w->ny[k + j] + bm->ds[j] * w->sn[g];
      w->nvx[k + j + 1] = w->nvx[k + j] - bm->ds[j] * om * w->sn[g];
      w->nvy[k + j + 1] = w->nvy[k + j] + bm->ds[j] * om * w->cs[g];
    }
  }
}

int sq__rhs(const sqModel *m, double t, const double *y, double *dydt, sqScratch *w,
            const sqState *hist) {
  const double *rates = y + m->dof;
  size_t ns = (size_t)m->total_segments;
  memset(w->fx, 0, 5 * ns * sizeof(double));
  sq__nodes(m, t, y, w);
  external_forces(m, t, -1.0, w);
  if (hist && hist->ncon > 0) sq__contact_forces(m, y, w, hist);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    /* inertia of the moving base and centripetal terms, at each centre of mass */
    double p[2], v[2], a[2];
    sq__path_eval(bm, t, p, v, a);
    double ax = a[0], ay = a[1];
    for (int j = 0; j < bm->n; j++) {
      int g = bm->seg0 + j;
      double om = rates[bm->dof0 + j], h = 0.5 * bm->ds[j];
      double cx = ax - h * om * om * w->cs[g], cy = ay - h * om * om * w->sn[g];
      sq__add_force(bm, w, j, h, -bm->mass[j] * cx, -bm->mass[j] * cy);
      ax -= bm->ds[j] * om * om * w->cs[g];
      ay -= bm->ds[j] * om * om * w->sn[g];
    }
  }
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    int n = bm->n;
    const double *ang = y + bm->dof0;
    const double *om = rates + bm->dof0;
    generalised(bm, ang, om, w, w->q);
    /* mass matrix (lower triangle is what Cholesky reads; fill both) */
    for (int i = 0; i < n; i++) {
      int gi = bm->seg0 + i;
      w->M[i * n + i] = bm->icm[i] + bm->ds[i] * bm->ds[i] * bm->mu_diag[i];
      for (int j = 0; j < i; j++) {
        int gj = bm->seg0 + j;
        double c = w->cs[gi] * w->cs[gj] + w->sn[gi] * w->sn[gj]; /* cos(phi_i - phi_j) */
        double v = bm->ds[i] * bm->ds[j] * c * bm->mu_off[i];
        w->M[i * n + j] = v;
        w->M[j * n + i] = v;
      }
    }
    gsl_matrix_view Mv = gsl_matrix_view_array(w->M, (size_t)n, (size_t)n);
    gsl_vector_view qv = gsl_vector_view_array(w->q, (size_t)n);
    gsl_vector_view av = gsl_vector_view_array(w->acc, (size_t)n);
    if (gsl_linalg_cholesky_decomp1(&Mv.matrix) != GSL_SUCCESS) return -1;
    if (gsl_linalg_cholesky_solve(&Mv.matrix, &qv.vector, &av.vector) != GSL_SUCCESS) return -1;
    for (int j = 0; j < n; j++) {
      double acc = w->acc[j];
      if (!isfinite(acc) || !isfinite(om[j])) return 1;
      dydt[bm->dof0 + j] = om[j];
      dydt[m->dof + bm->dof0 + j] = acc;
    }
  }
  return 0;
}

void sq__static_forces(const sqModel *m, const double *angles, double load_scale, double *q,
                       sqScratch *w) {
  size_t ns = (size_t)m->total_segments;
  memset(w->fx, 0, 5 * ns * sizeof(double));
  trig(m, angles, w);
  external_forces(m, 0.0, load_scale, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    generalised(bm, angles + bm->dof0, NULL, w, q + bm->dof0);
  }
}

void sq__static_jacobian(const sqModel *m, const double *angles, double load_scale, double *jac,
                         sqScratch *w) {
  int dof = m->dof;
  size_t ns = (size_t)m->total_segments;
  memset(jac, 0, sizeof(double) * (size_t)dof * (size_t)dof);
  memset(w->fx, 0, 5 * ns * sizeof(double));
  trig(m, angles, w);
  external_forces(m, 0.0, load_scale, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    int o = bm->dof0;
    double sx = 0.0, sy = 0.0;
    for (int j = bm->n - 1; j >= 0; j--) {
      int g = bm->seg0 + j;
      /* d(r n_j.F + ds_j n_j.S_j)/dphi_j = -(r e_j.F + ds_j e_j.S_j); dead forces */
      jac[(o + j) * dof + o + j] = -(w->cs[g] * (w->rfx[g] + bm->ds[j] * sx) +
                                     w->sn[g] * (w->rfy[g] + bm->ds[j] * sy));
      sx += w->fx[g];
      sy += w->fy[g];
    }
    for (int j = 0; j < bm->n; j++) {
      jac[(o + j) * dof + o + j] -= bm->k[j];
      if (j > 0) {
        jac[(o + j - 1) * dof + o + j - 1] -= bm->k[j];
        jac[(o + j) * dof + o + j - 1] += bm->k[j];
        jac[(o + j - 1) * dof + o + j] += bm->k[j];
      }
    }
  }
}

/* Inverse effective mass of body bm along unit direction (ux, uy) at the
 * point r along segment j: q^T M^-1 q with q the generalised force of a
 * unit force there (cs/sn must be current in w). */
static double inverse_mass(const sqBodyModel *bm, const double *ang, int j, double r, double ux,
                           double uy, sqScratch *w) {
  int n = bm->n;
  for (int k = 0; k < n; k++) {
    int g = bm->seg0 + k;
    /* only the unit force: Q_k = ds_k n_k.u for k < j, r n_j.u for k = j */
    w->q[k] = k < j ? bm->ds[k] * (-w->sn[g] * ux + w->cs[g] * uy)
                    : k == j ? r * (-w->sn[g] * ux + w->cs[g] * uy) : 0.0;
  }
  for (int i = 0; i < n; i++) {
    int gi = bm->seg0 + i;
    w->M[i * n + i] = bm->icm[i] + bm->ds[i] * bm->ds[i] * bm->mu_diag[i];
    for (int k = 0; k < i; k++) {
      int gk = bm->seg0 + k;
      double c = w->cs[gi] * w->cs[gk] + w->sn[gi] * w->sn[gk];
      w->M[i * n + k] = w->M[k * n + i] = bm->ds[i] * bm->ds[k] * c * bm->mu_off[i];
    }
  }
  (void)ang;
  gsl_matrix_view Mv = gsl_matrix_view_array(w->M, (size_t)n, (size_t)n);
  gsl_vector_view qv = gsl_vector_view_array(w->q, (size_t)n);
  gsl_vector_view av = gsl_vector_view_array(w->acc, (size_t)n);
  if (gsl_linalg_cholesky_decomp1(&Mv.matrix) != GSL_SUCCESS ||
      gsl_linalg_cholesky_solve(&Mv.matrix, &qv.vector, &av.vector) != GSL_SUCCESS)
    return 0.0;
  double v = 0.0;
  for (int k = 0; k < n; k++) v += w->q[k] * w->acc[k];
  return v;
}

double sq__omega_bound(const sqModel *m, const sqState *s, sqScratch *w) {
  double w2 = 0.0;
  for (int b = 0; b < m->body_count; b++)
    if (m->bodies[b].omega_max * m->bodies[b].omega_max > w2)
      w2 = m->bodies[b].omega_max * m->bodies[b].omega_max;
  sq__nodes(m, s->t, s->y, w);
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active || !(c->fn > 0.0)) continue;
    double ux = c->fx, uy = c->fy, nrm = sqrt(ux * ux + uy * uy);
    ux /= nrm;
    uy /= nrm;
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    double inv = 0.0;
    if (!ba->kinematic && c->node > 0)
      inv += inverse_mass(ba, s->y + ba->dof0, c->node - 1, ba->ds[c->node - 1], ux, uy, w);
    if (!bb->kinematic) {
      /* the contact point's segment and place along it */
      double acc = 0.0, r = c->arc;
      int j = 0;
      while (j < bb->n - 1 && r > bb->ds[j]) {
        r -= bb->ds[j];
        j++;
      }
      (void)acc;
      inv += inverse_mass(bb, s->y + bb->dof0, j, r, ux, uy, w);
    }
    w2 += m->contact.Kn_N_per_mm * inv;
  }
  return sqrt(w2);
}
