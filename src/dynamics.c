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
 * Lagrange's equations then read  M(phi) phi'' = Q, with Q the generalised
 * force of: springs (-dV/dphi), viscous moments -c_j w_j, dead loads,
 * gravity (passive.c), contact (contact.c), and the inertia of the moving
 * base and of the centripetal accelerations.  The point forces are
 * accumulated per segment (force and moment about its proximal node), and
 * each chain's accelerations follow from them, its springs and dampers and
 * its base's motion by an O(n) recursion (chain.c) that never forms M.
 */
#include "dynamics.h"

#include "chain.h"
#include "passive.h"

#include <math.h>

int sq__rhs(const sqModel *m, double t, const double *y, double *dydt, sqScratch *w,
            const sqState *hist) {
  const double *rates = y + m->dof;
  sq__clear_forces(m, w);
  sq__nodes(m, t, y, w);
  sq__external_forces(m, t, -1.0, w);
  if (hist && hist->ncon > 0) sq__contact_forces(m, w, hist);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    const double *om = rates + bm->dof0;
    if (sq__chain_accelerations(bm, t, y + bm->dof0, om, w, dydt + m->dof + bm->dof0) != 0) return 1;
    for (int j = 0; j < bm->n; j++) {
      if (!isfinite(om[j])) return 1;
      dydt[bm->dof0 + j] = om[j];
    }
  }
  return 0;
}
