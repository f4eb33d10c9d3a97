/*
 * chain.h: the dynamics of one chain in reduced coordinates (chain.c): its
 * angular accelerations from the applied loads, by an O(n) articulated-body
 * recursion, and its inverse effective mass at a point.  The mass matrix
 * itself (for modal analysis and the tests) is sq__mass_matrix (model.h).
 */
#ifndef SQUAMA_CHAIN_H
#define SQUAMA_CHAIN_H

#include "kinematics.h"

/*
 * The angular accelerations acc[0..n-1] of body bm at time t, angles ang
 * and rates om (its own n values), under the point forces accumulated in
 * w (fx, fy and tau, the moments about each segment's proximal node: dead
 * loads, gravity, contact), its springs and dampers, the motion of its base
 * along its path and the centripetal terms.  cs/sn must be current in w.
 * Returns 0, or 1 if a result is not finite.
 */
int sq__chain_accelerations(const sqBodyModel *bm, double t, const double *ang, const double *om,
                            sqScratch *w, double *acc);

/* Inverse effective mass of body bm along unit direction (ux, uy) at the
 * point r along segment j: q^T M^-1 q with q the generalised force of a
 * unit force there (cs/sn must be current in w). */
double sq__inverse_mass(const sqBodyModel *bm, int j, double r, double ux, double uy,
                        sqScratch *w);

#endif
