/*
 * dynamics.c: the single right-hand side.
 *
 * Each flexible body is a chain in reduced coordinates: the absolute
 * directions phi_j of its segments (CCW from +x) with the base node on a
 * prescribed path p0(t).  This is equivalent to the paper's 3-unknowns-per-
 * segment formulation (angular acceleration and two joint-force components,
 * paper 3.3-3.5): the joint forces are eliminated by writing the centre of
 * mass of segment k as
 *     c_k = p0 + sum_{i<k} ds_i e_i + (ds_k / 2) e_k,  e_i = (cos, sin) phi_i.
 * Lagrange's equations then read  M(phi) phi'' = Q  (chain.h), with Q the
 * generalised force of: springs (-dV/dphi), viscous moments -c_j w_j, dead
 * loads, gravity (passive.c), contact (contact.c), and the inertia of the
 * moving base and of the centripetal accelerations, -m_k a_k applied at c_k
 * with
 *     a_k = p0'' - sum_{i<k} ds_i w_i^2 e_i - (ds_k/2) w_k^2 e_k.
 * A point force F on segment k at distance r from its proximal node
 * contributes  r n_k.F  to Q_k and  ds_j n_j.F  to every Q_j, j < k
 * (n = (-sin, cos)); these are accumulated per segment and summed from the
 * tip down, so forces cost O(n) per body.
 */
#include "dynamics.h"

#include "chain.h"
#include "passive.h"

#include <math.h>

/* The inertial forces of the moving base and the centripetal terms, at
 * each flexible segment's centre of mass. */
static void inertial_forces(const sqModel *m, double t, const double *rates, sqScratch *w) {
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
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
}

int sq__rhs(const sqModel *m, double t, const double *y, double *dydt, sqScratch *w,
            const sqState *hist) {
  const double *rates = y + m->dof;
  sq__clear_forces(m, w);
  sq__nodes(m, t, y, w);
  sq__external_forces(m, t, -1.0, w);
  if (hist && hist->ncon > 0) sq__contact_forces(m, w, hist);
  inertial_forces(m, t, rates, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    const double *om = rates + bm->dof0;
    sq__generalised(bm, y + bm->dof0, om, w, w->q);
    if (sq__chain_solve(bm, w, w->q, w->acc) != 0) return -1;
    for (int j = 0; j < bm->n; j++) {
      double acc = w->acc[j];
      if (!isfinite(acc) || !isfinite(om[j])) return 1;
      dydt[bm->dof0 + j] = om[j];
      dydt[m->dof + bm->dof0 + j] = acc;
    }
  }
  return 0;
}
