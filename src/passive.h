/*
 * passive.h: the forces that need no contact (passive.c): torsional
 * springs and viscous moments, dead loads and gravity, as generalised
 * forces of the chains; and their static form and exact Jacobian for the
 * direct static solve.  The pipeline's second stage.
 */
#ifndef SQUAMA_PASSIVE_H
#define SQUAMA_PASSIVE_H

#include "kinematics.h"

/* Smooth ramp factor of a dead load at time t. */
double sq__load_factor(const sqLoadDef *l, double t);

/* Smoothstep from 0 at t = 0 to 1 at t = ramp_s (1 throughout if ramp_s <= 0
 * and t >= 0). */
double sq__ramp(double t, double ramp_s);

/* The applied force on carrier c at time t (N): off before its release,
 * then raised over its ramp. */
void sq__carrier_force(const sqCarrierModel *c, double t, double f[2]);

/* Dead loads (times `scale`, or their ramp at t if scale < 0) and gravity
 * into the per-segment accumulators (cs/sn must be current). */
void sq__external_forces(const sqModel *m, double t, double scale, sqScratch *w);

/* Generalised forces at rest (springs, dead loads times load_scale,
 * gravity; no damping, no base-motion inertia), for statics: q has dof
 * entries. */
void sq__static_forces(const sqModel *m, const double *angles, double load_scale, double *q,
                       sqScratch *w);
/* dQ/dphi of sq__static_forces (dof x dof, row-major, into jac): exact for
 * dead loads and gravity, which is all that statics carries. */
void sq__static_jacobian(const sqModel *m, const double *angles, double load_scale, double *jac,
                         sqScratch *w);

#endif
