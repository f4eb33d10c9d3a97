/*
 * dynamics.h: forces -> accelerations (dynamics.c), the single right-hand
 * side that every integrator calls.  It runs the pipeline in order:
 * kinematics, passive forces, contact forces, the inertia of the moving
 * bases and of the centripetal terms, then each chain's solve.
 */
#ifndef SQUAMA_DYNAMICS_H
#define SQUAMA_DYNAMICS_H

#include "contact.h"

/*
 * y = angles then rates; dydt likewise.  The contact tracks of `hist`
 * (may be NULL) are read, never written.  Returns 0 on success, > 0 if
 * recoverable (a non-finite value: a stepper may retry with a smaller
 * step), < 0 fatal (a solve failed).
 */
int sq__rhs(const sqModel *m, double t, const double *y, double *dydt, sqScratch *w,
            const sqState *hist);

/* The integrator's scratch: after sq_step its nodes are those of the
 * accepted state (the contact update's), for sq__node_from. */
const sqScratch *sq__integrator_scratch(const sqIntegrator *in);

/* RK4 with contact events is inside a step that a located switch cut (the
 * rest of it, to the dt_s grid, is still to come): the run driver takes
 * no output row there, so that rows sit where plain RK4's do. */
int sq__integrator_mid_step(const sqIntegrator *in, const sqState *s);

#endif
