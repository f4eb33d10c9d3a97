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
 *
 * A chain riding a carrier (docs/model.md#carriers) has its base on the
 * carrier's reference point.  The backward pass of every rider gives the
 * force its base exerts on it as A_i a + B_i for a carrier acceleration a;
 * the carrier's own equation M a = F + M g + C - sum_i (A_i a + B_i), C
 * the contact forces on its kinematic riders and on its riders' base nodes,
 * is then one 2 x 2 solve for its
 * free coordinates (the others follow its path, or are held still until
 * release), and the forward passes finish every rider.  So the whole is
 * still O(n): an articulated body whose root is the carrier.
 */
#include "dynamics.h"

#include "chain.h"
#include "passive.h"

#include <math.h>

/* Carrier c's acceleration and its riders' accelerations. */
static int carrier_step(const sqModel *m, int c, double t, const double *y, double *dydt,
                        sqScratch *w) {
  const sqCarrierModel *cm = &m->carriers[c];
  const double *rates = y + m->dof;
  double S[3] = {cm->mass, 0.0, cm->mass}, R[2], F[2], p[2], v[2], a[2];
  sq__carrier_force(cm, t, F);
  /* the contacts on its kinematic riders and its riders' base nodes act on it directly */
  R[0] = F[0] + cm->mass * m->gravity[0] + w->cext[2 * c];
  R[1] = F[1] + cm->mass * m->gravity[1] + w->cext[2 * c + 1];
  for (int i = 0; i < cm->nriders; i++) {
    const sqBodyModel *bm = &m->bodies[cm->riders[i]];
    if (bm->kinematic) continue;
    double A[3], B[2];
    sq__chain_backward(bm, y + bm->dof0, rates + bm->dof0, w, A, B);
    S[0] += A[0];
    S[1] += A[1];
    S[2] += A[2];
    R[0] -= B[0];
    R[1] -= B[1];
  }
  /* prescribed coordinates follow the path; free ones are solved for
   * (held still before release) */
  sq__carrier_eval(m, c, t, y, p, v, a);
  sq__carrier_solve(cm->free[0] && t >= cm->release, cm->free[1] && t >= cm->release, S, R, a);
  if (!isfinite(a[0]) || !isfinite(a[1])) return 1;
  /* what the riders exert on it: R - (applied + weight) - (S - M I) a */
  w->cf[2 * c] = R[0] - F[0] - cm->mass * m->gravity[0] - ((S[0] - cm->mass) * a[0] + S[1] * a[1]);
  w->cf[2 * c + 1] = R[1] - F[1] - cm->mass * m->gravity[1] - (S[1] * a[0] + (S[2] - cm->mass) * a[1]);
  for (int k = 0, i = cm->dof0; k < 2; k++) {
    if (!cm->free[k]) continue;
    dydt[i] = rates[i];
    dydt[m->dof + i] = a[k];
    i++;
  }
  for (int i = 0; i < cm->nriders; i++) {
    const sqBodyModel *bm = &m->bodies[cm->riders[i]];
    if (bm->kinematic) continue;
    if (sq__chain_forward(bm, rates + bm->dof0, w, a[0], a[1], dydt + m->dof + bm->dof0) != 0)
      return 1;
  }
  return 0;
}

int sq__rhs(const sqModel *m, double t, const double *y, double *dydt, sqScratch *w,
            const sqState *hist) {
  const double *rates = y + m->dof;
  sq__clear_forces(m, w);
  sq__nodes(m, t, y, w);
  sq__external_forces(m, t, -1.0, w);
  if (hist && hist->ncon > 0) sq__contact_forces(m, w, hist);
  /* the chains on their own paths, two at a time (chain.c) */
  int pending = -1;
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic || bm->carrier >= 0) continue;
    if (pending < 0) {
      pending = b;
      continue;
    }
    const sqBodyModel *bp = &m->bodies[pending];
    if (sq__chain_accelerations2(bp, bm, t, y + bp->dof0, rates + bp->dof0, y + bm->dof0,
                                 rates + bm->dof0, w, dydt + m->dof + bp->dof0,
                                 dydt + m->dof + bm->dof0) != 0)
      return 1;
    pending = -1;
  }
  if (pending >= 0) {
    const sqBodyModel *bp = &m->bodies[pending];
    if (sq__chain_accelerations(bp, t, y + bp->dof0, rates + bp->dof0, w,
                                dydt + m->dof + bp->dof0) != 0)
      return 1;
  }
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    const double *om = rates + bm->dof0;
    for (int j = 0; j < bm->n; j++) {
      if (!isfinite(om[j])) return 1;
      dydt[bm->dof0 + j] = om[j];
    }
  }
  for (int c = 0; c < m->carrier_count; c++)
    if (carrier_step(m, c, t, y, dydt, w) != 0) return 1;
  return 0;
}
