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

/* The same for two chains at once, with bit for bit the results of two
 * calls of sq__chain_accelerations, in about the time of one: the two
 * recursions are interleaved (w->q holds both chains' moments). */
int sq__chain_accelerations2(const sqBodyModel *b0, const sqBodyModel *b1, double t,
                             const double *ang0, const double *om0, const double *ang1,
                             const double *om1, sqScratch *w, double *acc0, double *acc1);

/* The two passes of that recursion, for a chain whose base acceleration is
 * not known beforehand (a chain riding a free carrier): the backward pass
 * stores its per-segment terms in w (at the body's segments) and returns
 * the base's articulated inertia A (A00, A01, A11, t) and bias force B (N):
 * the base exerts A a + B on the chain when node 0 accelerates at a.  The
 * forward pass then gives the angular accelerations for a.  Returns 0, or
 * 1 if a result is not finite. */
void sq__chain_backward(const sqBodyModel *bm, const double *ang, const double *om, sqScratch *w,
                        double A[3], double B[2]);
int sq__chain_forward(const sqBodyModel *bm, const double *om, const sqScratch *w, double a0x,
                      double a0y, double *acc);

/* The same passes for the response of a chain at rest, without springs
 * and dampers, to point forces fx, fy on each segment and moments T about
 * each segment's proximal node (n values each; the stability bound's unit
 * loads), with the work in `work` (4 n values). */
void sq__chain_response_backward(const sqBodyModel *bm, const double *fx, const double *fy,
                                 const double *T, const sqScratch *w, double *work, double A[3],
                                 double B[2]);
int sq__chain_response_forward(const sqBodyModel *bm, const sqScratch *w, const double *work,
                               double a0x, double a0y, double *alpha);

/* The free coordinates of a carrier's acceleration a from (M I + sum A_i) a
 * = R, S = (S00, S01, S11) the left side; a prescribed coordinate keeps the
 * value a already holds. */
static inline void sq__carrier_solve(int free_x, int free_y, const double S[3], const double R[2],
                                     double a[2]) {
  if (free_x && free_y) {
    double det = S[0] * S[2] - S[1] * S[1];
    a[0] = (S[2] * R[0] - S[1] * R[1]) / det;
    a[1] = (S[0] * R[1] - S[1] * R[0]) / det;
  } else if (free_x) {
    a[0] = (R[0] - S[1] * a[1]) / S[0];
  } else if (free_y) {
    a[1] = (R[1] - S[1] * a[0]) / S[2];
  }
}

/* Inverse effective mass of body bm along unit direction (ux, uy) at the
 * point r along segment j: q^T M^-1 q with q the generalised force of a
 * unit force there (cs/sn must be current in w). */
double sq__inverse_mass(const sqBodyModel *bm, int j, double r, double ux, double uy,
                        sqScratch *w);

#endif
