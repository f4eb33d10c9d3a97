/*
 * state.h: the mutable state of a run (state.c): time, angles and rates,
 * the contact tracks (history), the broad phase's order, and counters.
 * Data only: the stages of the pipeline read and write it.
 */
#ifndef SQUAMA_STATE_H
#define SQUAMA_STATE_H

#include "model.h"

/* One tracked contact: node `node` of body a against the segments of body
 * b.  History (side, anchor, stick/slip) changes only after an accepted
 * step (contact.c). */
typedef struct {
  int a, node, b;
  int seg;          /* segment of b (0-based) under the node; the joint node for a rounding */
  int feat;         /* sqFeatureKind of that feature (contact.h) */
  int side;         /* +1: the node is on the +normal side of b */
  int active;       /* in force (gap < d_ref) */
  int dup;          /* surface geometry: a cap contact mirroring the end node's own contact
                       with this node's neighbourhood, tracked but not in force */
  int slipping;
  double anchor;    /* d_so: stick anchor, arc length along b (mm) */
  double arc;       /* contact point, arc length along b (mm) */
  double overlap, fn, ft, fx, fy, px, py;
} sqContact;

/* What the implicit and the automatic methods did to a state (implicit.c,
 * integrate.c), beside sqStats. */
typedef struct {
  uint64_t jac_evals;    /* Jacobians (their right-hand sides are in stats.rhs_evals) */
  uint64_t events;       /* root-found contact events: touch, release, stick <-> slip */
  uint64_t restarts;     /* events, changes of the track set, time breakpoints, and (auto)
                            every resumption after an RK4 stint */
  uint64_t unlocated;    /* mode changes the update found with no root in the step */
  uint64_t newton_iters; /* Newton iterations over every stage */
  uint64_t rk4_steps;    /* integrator.method = auto: the steps RK4 took */
  uint64_t switches;     /* integrator.method = auto: hand-overs to RK4 */
} sqSolverWork;

/* What an integrator remembers of a state's run from one step to the next
 * (integrate.c, implicit.c): kept with the state, so that one integrator
 * can step several states in turn, each as if alone (but for the solvers'
 * own memory: GSL's and ARKODE's start again on a change of state), and
 * made fresh by every setter (sq__state_forget). */
typedef struct {
  uint64_t gen;          /* bumped by every setter and sq_state_refresh_contacts */
  int fresh;             /* set from outside since the last step: start afresh */
  const void *owner;     /* the integrator whose run this is, its method and step */
  int kind;
  double dt_s;
  double e_min, e_max;   /* RK4's energy check: the extremes seen (mJ) */
  int e_seen;
  int check_next;        /* check the next RK4 step whatever check_every says */
  double h;              /* rkf45, rk8pd: the next step (s) */
  double h_imp;          /* implicit: the step to start from at a restart (s); 0 = dt_s */
  double h_next;         /* implicit: the step ARKODE would have taken next (s); 0 = dt_s */
  int auto_left, auto_len, auto_probe; /* auto: RK4 steps left, the stint, long steps */
  double grid_t, cut_t;  /* contact_events: a cut step's rest (integrate.c) */
  int located;           /* contact_events: the last step ended at a located switch */
} sqRunMemory;

struct sqState {
  uint64_t shape;   /* its model's sqModel.shape: every call takes a model of that shape */
  double t;
  int dim;          /* 2 * dof */
  double *y;        /* angles (dof) then rates (dof) */
  sqStats stats;
  sqSolverWork work;
  int ncon, capcon; /* tracked contacts */
  sqContact *con, *con_next;
  int contacts_dirty; /* the configuration was set: rebuild before stepping */
  double *aabb;     /* 4 per body: xmin, ymin, xmax, ymax */
  int *order;       /* broad-phase order of bodies by box xmin, body_count */
  int *pairs, npairs, cappairs; /* broad-phase pairs (a, b) */
  double max_overlap; /* largest overlap at the last update (mm) */
  sqRunMemory mem;
};

/* s was made for m or a model of its shape (sq_state_new): its arrays fit
 * m's bodies, segments and carriers.  A state of another model, even one
 * of the same size, is refused (SQ_ERR_INPUT) or read as NaN, never
 * indexed by m. */
static inline int sq__state_of(const sqModel *m, const sqState *s) {
  return s && s->shape == m->shape;
}

/* The state was set from outside: its run starts afresh at the next step. */
void sq__state_forget(sqState *s);

/* Make room for at least n tracks in con and con_next. */
sqStatus sq__state_reserve_tracks(sqState *s, int n);

#endif
