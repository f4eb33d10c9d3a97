/*
 * kinematics.h: where everything is (kinematics.c): base paths, segment
 * directions and their cosines, node positions and velocities, and the
 * scratch buffers one evaluation of the pipeline writes into.  The first
 * stage of the pipeline: it reads the model and a state vector only.
 */
#ifndef SQUAMA_KINEMATICS_H
#define SQUAMA_KINEMATICS_H

#include "model.h"

/* Scratch of one right-hand-side evaluation (owned by its caller: an
 * integrator, a static solve, an observer pass). */
typedef struct {
  int max_n, total_segments, ncarriers;
  double *fx, *fy, *tau;   /* per-segment (all bodies) force sums and torques */
  double *rfx, *rfy;       /* per-segment sums of r * force (for the static Jacobian) */
  double *M;               /* the chain recursion's work: 4 per segment (all bodies) */
  double *cf;              /* per carrier: the force its riders exert on it (N), 2 values */
  double *cext;            /* per carrier: contact forces on its kinematic riders and on its
                              riders' base nodes, which act on it directly (N), 2 values */
  double *q;               /* moments per segment (2 max_n: two chains at once) */
  double *acc;             /* 4 x max_n: the inverse mass's unit load and result */
  double *cs, *sn;         /* cos, sin of segment directions */
  double *nx, *ny;         /* node positions (all bodies) */
  double *nvx, *nvy;       /* node velocities (all bodies) */
  int frozen;              /* 1: the contact law keeps each track's mode (the right-hand side
                              of the implicit method and of RK4 with contact events,
                              contact_events.c); 0: the regular law */
  /* The state the directions and nodes above were computed at (sq__nodes):
   * a call at the same model, time and state bits reuses them.  RK4 takes
   * its first stage at the state the last contact update saw, so this
   * saves one of every five passes.  sq__trig alone clears it. */
  const sqModel *key_model;
  double key_t;
  double *key_y;           /* 2 dof values */
  int key_dim, key_valid;
} sqScratch;

sqStatus sq__scratch_init(sqScratch *w, const sqModel *m);
void sq__scratch_free(sqScratch *w);

/* Carrier c's reference point from state vector y at time t: position,
 * velocity, and the acceleration of its prescribed coordinates (0 for the
 * free ones, which the dynamics solves for). */
void sq__carrier_eval(const sqModel *m, int c, double t, const double *y, double pos[2],
                      double vel[2], double acc[2]);

/* Body b's base node from state vector y at time t: on its own path or on
 * its carrier (acceleration as sq__carrier_eval). */
void sq__base_eval(const sqModel *m, int b, double t, const double *y, double pos[2],
                   double vel[2], double acc[2]);

/* Cosines and sines of every segment's direction into w. */
void sq__trig(const sqModel *m, const double *y, sqScratch *w);

/* Directions (sq__trig), then every node's position and velocity into w:
 * the one place where nodes are computed. */
void sq__nodes(const sqModel *m, double t, const double *y, sqScratch *w);

/* Position of node `node` of body b from state vector y at time t. */
void sq__node(const sqModel *m, const double *y, double t, int b, int node, double *x,
              double *yy);

/* The same, read from w's nodes when sq__nodes last computed them at exactly
 * this model, time and state (the same bits: the same recursion), else
 * computed as sq__node; w may be NULL. */
void sq__node_from(const sqModel *m, const sqScratch *w, const double *y, double t, int b,
                   int node, double *x, double *yy);

/* A force (N) on segment j (0-based) of body bm at r (mm) from its
 * proximal node, into the per-segment accumulators (cs/sn must be current). */
static inline void sq__add_force(const sqBodyModel *bm, sqScratch *w, int j, double r, double fx,
                                 double fy) {
  int g = bm->seg0 + j;
  w->fx[g] += fx;
  w->fy[g] += fy;
  w->tau[g] += r * (-w->sn[g] * fx + w->cs[g] * fy);
  w->rfx[g] += r * fx;
  w->rfy[g] += r * fy;
}

/* A force (N) that acts on carrier c directly. */
static inline void sq__add_carrier_force(sqScratch *w, int c, double fx, double fy) {
  w->cext[2 * c] += fx;
  w->cext[2 * c + 1] += fy;
}

/* Clear the per-segment force accumulators. */
void sq__clear_forces(const sqModel *m, sqScratch *w);

#endif
