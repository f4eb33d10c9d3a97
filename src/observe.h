/*
 * observe.h: quantities read off a state (observe.c, observers.c): energy,
 * a bound on the highest frequency for the stability check, and the
 * driver's observers and engagement monitors.  The last stage: it reads
 * the model, the state and its contact tracks, and writes nothing to them.
 */
#ifndef SQUAMA_OBSERVE_H
#define SQUAMA_OBSERVE_H

#include "kinematics.h"
#include "state.h"

/* An upper bound (rad/s) on the highest frequency of the linearised
 * system at the state (stability.c): per group of coupled bodies, its
 * springs' highest frequency and a Gershgorin bound on its contacts'
 * stiffness over its mass; the largest over the groups.  INFINITY if its
 * work space cannot be allocated. */
double sq__omega_bound(const sqModel *m, const sqState *s, sqScratch *w);

/* The contacts between bodies `by` and `on` (both directions) as of the
 * last accepted step: the force `by` exerts on `on`, their strongest
 * contact (largest normal force): its arc length along `on` and state, and
 * their mean place along `on`. */
typedef struct {
  int any;          /* an active contact between them */
  double fx, fy;    /* force by -> on (N) */
  double arc;       /* strongest contact's arc along `on` (mm), NaN if none */
  double arc_mean;  /* the contacts' normal-force-weighted mean arc along `on` (mm; with many
                       target bodies, along each its own), NaN if none */
  double fn;        /* its normal force */
  double fn_sum;    /* the normal forces of all of them */
  int state;        /* 0 none, 1 stick, 2 slip */
  int other;        /* the `on` body of the strongest contact, -1 if none */
} sqPairSum;

void sq__pair_sum(const sqModel *m, const sqState *s, int by, int on, sqPairSum *out);

/* The same for many drivers at once, each against every body of one group:
 * driver_of[b] = the index into out of body b as a driver (or -1), and
 * group[i] the target group of out[i] (n of them); one pass over the
 * contacts. */
void sq__group_sums(const sqModel *m, const sqState *s, const int *driver_of, const int *group,
                    int n, sqPairSum *out);

/* Active contacts in the world. */
int sq__active_contacts(const sqState *s);

/* The raw value of observer o at the state (before its scale, offset,
 * minus and since_engagement); its label for a PAIR_STATE observer.
 * carrier_f: the scratch's cf after a right-hand side at the state (for
 * the CARRIER_F* observers; NULL if none was evaluated). */
double sq__observe_raw(const sqModel *m, const sqState *s, const sqObserverDef *o, int engaged_now,
                       int anchored, const double *carrier_f, const char **label);

/* 1 if observer o reads forces that only a right-hand side computes. */
int sq__observer_needs_rhs(const sqObserverDef *o);

/* Check an observer against the model: SQ_ERR_INPUT with err naming it. */
sqStatus sq__observer_check(const sqModel *m, const sqObserverDef *o, int index, int engagements,
                            char *err, size_t err_sz);

#endif
