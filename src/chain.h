/*
 * chain.h: solves with one chain's mass matrix (chain.c; the matrix itself
 * is sq__mass_matrix, model.h) at the directions of an evaluation.
 */
#ifndef SQUAMA_CHAIN_H
#define SQUAMA_CHAIN_H

#include "kinematics.h"

/* Solve M(phi) acc = q for body bm at the directions in w (cs/sn of its
 * segments); M is assembled and factorised in w->M.  Returns 0, or -1 if
 * the factorisation fails. */
int sq__chain_solve(const sqBodyModel *bm, sqScratch *w, const double *q, double *acc);

/* Inverse effective mass of body bm along unit direction (ux, uy) at the
 * point r along segment j: q^T M^-1 q with q the generalised force of a
 * unit force there (cs/sn must be current in w).  Uses w->q and w->acc. */
double sq__inverse_mass(const sqBodyModel *bm, int j, double r, double ux, double uy,
                        sqScratch *w);

#endif
