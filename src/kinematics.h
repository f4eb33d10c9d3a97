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
  int max_n, total_segments;
  double *fx, *fy, *tau;   /* per-segment (all bodies) force sums and torques */
  double *rfx, *rfy;       /* per-segment sums of r * force (for the static Jacobian) */
  double *M;               /* the chain recursion's work: 4 per segment (max_n) */
  double *q;               /* moments per segment (max_n) */
  double *acc;             /* 4 x max_n: the inverse mass's unit load and result */
  double *cs, *sn;         /* cos, sin of segment directions */
  double *nx, *ny;         /* node positions (all bodies) */
  double *nvx, *nvy;       /* node velocities (all bodies) */
} sqScratch;

sqStatus sq__scratch_init(sqScratch *w, const sqModel *m);
void sq__scratch_free(sqScratch *w);

/* Base kinematics of a body at time t: position, velocity, acceleration. */
void sq__path_eval(const sqBodyModel *bm, double t, double pos[2], double vel[2], double acc[2]);

/* Angle of segment j (0-based) of body b in a state vector. */
double sq__angle(const sqModel *m, const double *y, int b, int j);

/* Cosines and sines of every segment's direction into w. */
void sq__trig(const sqModel *m, const double *y, sqScratch *w);

/* Directions (sq__trig), then every node's position and velocity into w:
 * the one place where nodes are computed. */
void sq__nodes(const sqModel *m, double t, const double *y, sqScratch *w);

/* Position of node `node` of body b from state vector y at time t. */
void sq__node(const sqModel *m, const double *y, double t, int b, int node, double *x,
              double *yy);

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

/* Clear the per-segment force accumulators. */
void sq__clear_forces(const sqModel *m, sqScratch *w);

#endif
