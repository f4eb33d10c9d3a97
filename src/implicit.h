/*
 * implicit.h: integrator.method = implicit (implicit.c), the stiff,
 * error-controlled integrator behind sq_step: SUNDIALS ARKODE's ARKStep
 * with an L-stable ESDIRK, frozen contact modes between events and root
 * functions at every switch of the contact law (contact_events.c).
 */
#ifndef SQUAMA_IMPLICIT_H
#define SQUAMA_IMPLICIT_H

#include "dynamics.h"

typedef struct sqImplicit sqImplicit;

sqStatus sq__implicit_new(const sqModel *m, const sqIntegratorDef *def, sqImplicit **out);
void sq__implicit_free(sqImplicit *im);

/* One internal step of at most t_max - t (to a root, a time breakpoint or
 * t_max at most); the contact history is not touched except for the
 * restick at a slip -> stick root; its counters go to s->work. */
sqStatus sq__implicit_step(sqImplicit *im, const sqModel *m, sqState *s, double t_max);

/* After the contact update that followed a step: the old tracks (na) and
 * the new; restarts at the next step if the modes changed. */
void sq__implicit_tracks_updated(sqImplicit *im, const sqContact *old, int na, sqState *s);

/* The last step if ARKODE's error control chose it, else 0 (s): not cut
 * short by a root, a breakpoint or t_max, and not the first step after a
 * (re)start or after such a cut, which start from the start or the cut
 * size. */
double sq__implicit_full_step(const sqImplicit *im);

/* The first step (s) to try when the method starts again on s, at its
 * next step (it restarts there, whatever the state). */
void sq__implicit_hint_step(sqImplicit *im, sqState *s, double h);

/* Another state, or one set since the last step: restart on it at its next
 * step, from its own step (sqRunMemory.h_imp), counting Newton iterations
 * on from its own. */
void sq__implicit_switch(sqImplicit *im, const sqState *s);

#endif
