/*
 * internal.h: the library's private types.  Users see only squama.h.
 *
 * Internal units: mm, N, s, tonne (t), rad.  1 kg = 1e-3 t, so masses in
 * kg are multiplied by SQ_KG_TO_T on the way in and divided on the way out;
 * density kg/m^3 -> t/mm^3 is a factor 1e-12.
 */
#ifndef SQUAMA_INTERNAL_H
#define SQUAMA_INTERNAL_H

#include "squama/squama.h"

#include <gsl/gsl_interp.h>
#include <stdarg.h>
#include <stdio.h>

#define SQ_KG_TO_T 1e-3
#define SQ_KGM3_TO_TMM3 1e-12
#define SQ_PI 3.14159265358979323846
#define SQ_DEG (SQ_PI / 180.0)

/* One body of the immutable model. Arrays are indexed by segment 0..n-1
 * (segment j here is the paper's segment j+1). */
typedef struct {
  char name[64];
  int n;            /* segments */
  int kinematic;    /* 1: no degrees of freedom */
  int dof0;         /* index of this body's first angle in the state vector */
  int seg0;         /* index of this body's first segment in per-segment scratch */
  int group;
  int material;
  int node0;        /* index of this body's node 0 in per-node scratch */
  double omega_max; /* highest natural frequency of its springs (rad/s), 0 if rigid */
  sqPathDef path;   /* path.table points into tab_* below */
  double *tab_t, *tab_x, *tab_y;  /* copied path table (NULL if none) */
  gsl_interp *interp_x, *interp_y;
  double rest0;     /* rest direction of segment 0 (rad) */
  double init_dir;  /* initial direction (rad) */
  double length;    /* total length (mm) */
  double *ds;       /* segment length (mm) */
  double *mass;     /* t */
  double *icm;      /* t*mm^2, about the centre of mass */
  double *k;        /* joint j spring at node j (N*mm/rad); k[0] = base */
  double *c;        /* viscous moment coefficient (N*mm*s/rad) */
  double *mu_off;   /* m_j/2 + sum_{k>j} m_k: off-diagonal mass-matrix weight */
  double *mu_diag;  /* m_j/4 + sum_{k>j} m_k: diagonal weight */
  double *mass_beyond; /* sum_{k>j} m_k */
  sqSegmentProps *props; /* the describe table, in user units */
} sqBodyModel;

struct sqModel {
  int body_count;
  sqBodyModel *bodies;
  int dof;          /* total angles */
  int max_n;        /* largest segment count of a flexible body */
  int total_segments; /* all bodies' segments */
  int total_nodes;  /* all bodies' nodes */
  sqContactDef contact;
  int load_count;
  sqLoadDef loads[SQ_MAX_LOADS];
  double gravity;   /* mm/s^2 */
};

/* One tracked contact: node `node` of body a against the segments of body
 * b.  History (side, anchor, stick/slip) changes only after an accepted
 * step (contact.c). */
typedef struct {
  int a, node, b;
  int seg;          /* segment of b (0-based) under the node */
  int side;         /* +1: the node is on the +normal side of b */
  int active;
  int slipping;
  double anchor;    /* d_so: stick anchor, arc length along b (mm) */
  double arc;       /* contact point, arc length along b (mm) */
  double overlap, fn, ft, fx, fy, px, py;
} sqContact;

struct sqState {
  double t;
  int dim;          /* 2 * dof */
  double *y;        /* angles (dof) then rates (dof) */
  sqStats stats;
  int ncon, capcon; /* tracked contacts */
  sqContact *con, *con_next;
  int contacts_dirty; /* the configuration was set: rebuild before stepping */
  double *aabb;     /* 4 per body: xmin, ymin, xmax, ymax */
  int *order;       /* broad-phase order of bodies by box xmin, body_count */
  int *pairs, npairs, cappairs; /* broad-phase pairs (a, b) */
  double max_overlap; /* largest overlap at the last update (mm) */
};

/* Scratch buffers for one right-hand-side evaluation. */
typedef struct {
  int max_n, total_segments;
  double *fx, *fy, *tau;   /* per-segment (all bodies) force sums and torques */
  double *rfx, *rfy;       /* per-segment sums of r * force (for the static Jacobian) */
  double *M;               /* max_n x max_n mass matrix */
  double *q;               /* generalised force */
  double *acc;             /* solved accelerations */
  double *cs, *sn;         /* cos, sin of segment directions */
  double *nx, *ny;         /* node positions (all bodies) */
  double *nvx, *nvy;       /* node velocities (all bodies) */
} sqScratch;

sqStatus sq__scratch_init(sqScratch *w, const sqModel *m);
void sq__scratch_free(sqScratch *w);

/* Base kinematics of a body at time t: position, velocity, acceleration. */
void sq__path_eval(const sqBodyModel *bm, double t, double pos[2], double vel[2], double acc[2]);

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

/* Smooth ramp factor of a dead load at time t. */
double sq__load_factor(const sqLoadDef *l, double t);

/*
 * The single right-hand side: forces -> accelerations.  y = angles then
 * rates; dydt likewise.  Returns 0 on success, > 0 if recoverable (a
 * non-finite value: a stepper may retry with a smaller step), < 0 fatal.
 */
int sq__rhs(const sqModel *m, double t, const double *y, double *dydt, sqScratch *w,
            const sqState *hist);

/* Positions (and, if rates != NULL, velocities) of every node into w. */
void sq__nodes(const sqModel *m, double t, const double *y, sqScratch *w);

/* Contact forces from the history in `hist` at configuration y, added to
 * the per-segment accumulators of w (nodes must be current in w). */
void sq__contact_forces(const sqModel *m, const double *y, sqScratch *w, const sqState *hist);

/* After an accepted step (or a reset): update tracks, anchors, stick/slip,
 * and the reported forces.  Returns SQ_ERR_PENETRATION if an overlap went
 * past the limit, SQ_ERR_NOMEM if the track buffer cannot grow. */
sqStatus sq__contact_update(const sqModel *m, sqState *s, sqScratch *w);

/* An upper bound (rad/s) on the highest frequency of the linearised
 * system at the state: the largest body's spring frequency plus, for every
 * active contact, K_n over the effective mass at its two points (the
 * Rayleigh quotient of a sum is at most the sum of the maxima). */
double sq__omega_bound(const sqModel *m, const sqState *s, sqScratch *w);

/* Contact penalty energy of the tracked contacts. */
double sq__contact_energy(const sqModel *m, const sqState *s);

/* Generalised forces at rest (springs, dead loads times load_scale,
 * gravity; no damping, no base-motion inertia), for statics: q has dof
 * entries. */
void sq__static_forces(const sqModel *m, const double *angles, double load_scale, double *q,
                       sqScratch *w);
/* dQ/dphi of sq__static_forces (dof x dof, row-major, into jac): exact for
 * dead loads and gravity, which is all that statics carries. */
void sq__static_jacobian(const sqModel *m, const double *angles, double load_scale, double *jac,
                         sqScratch *w);

/* Node position of body b from angles, at time t. */
void sq__node(const sqModel *m, const double *y, double t, int b, int node, double *x,
              double *yy);

/* Angle of segment j (0-based) of body b in a state vector. */
double sq__angle(const sqModel *m, const double *y, int b, int j);

/* Error-buffer helper: snprintf into err if err is non-NULL. */
void sq__err(char *err, size_t err_sz, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

int sq__finite(double x);

/* s without its leading and trailing white space (trailing cut in place). */
char *sq__trim(char *s);

/* One line of a text file into buf (with its newline, NUL-terminated).
 * Returns the line's length, 0 at the end of the file, -1 if the line is
 * longer than cap - 2, -2 if it holds a NUL byte (binary data). */
long sq__read_line(FILE *f, char *buf, size_t cap);

/* Area (mm^2) and centroidal area moment (mm^4) of a section. */
void sq__section(const sqSegmentDef *s, double *area_mm2, double *I_mm4);

#endif
