/*
 * model.h: the immutable model (model.c, model_validate.c, beam.c, modal.c): bodies with
 * their derived segment properties, the resolved contact parameters of
 * every material pair, dead loads and gravity.  Arrays of a body are
 * indexed by segment 0..n-1 (segment j here is the paper's segment j+1).
 */
#ifndef SQUAMA_MODEL_H
#define SQUAMA_MODEL_H

#include "core.h"

#include <gsl/gsl_interp.h>
#include <stdint.h>

/* A prescribed motion: the definition and its copied, interpolated table. */
typedef struct {
  sqPathDef def;    /* def.table points into tab_* below */
  double *tab_t, *tab_x, *tab_y;  /* copied path table (NULL if none) */
  gsl_interp *interp_x, *interp_y;
} sqPath;

/* A carrier (docs/model.md#carriers): a translating rigid body. */
typedef struct {
  char name[64];
  double mass;        /* t */
  int free[2];        /* x, y: 1 if free */
  int dof0;           /* state index of its first free coordinate */
  double release;     /* free coordinates held still until then (s) */
  double force[2];    /* applied force (N) */
  double ramp;        /* its smoothstep ramp after release (s) */
  sqPath path;
  int nriders, *riders; /* the bodies on it, in body order */
} sqCarrierModel;

typedef struct {
  char name[64];
  int n;            /* segments */
  int kinematic;    /* 1: no degrees of freedom */
  int rigid;        /* 1: one straight rigid body on its base spring (all angles equal) */
  double J0;        /* rigid: moment of inertia about node 0, straight (t*mm^2) */
  int dof0;         /* index of this body's first angle in the state vector */
  int seg0;         /* index of this body's first segment in per-segment scratch */
  int group;
  int material;
  int node0;        /* index of this body's node 0 in per-node scratch */
  double omega_max; /* highest natural frequency of its springs (rad/s), 0 if rigid */
  int carrier;      /* the carrier its base rides (offset path.def.x0/y0), or -1 */
  sqPath path;
  double rest0;     /* rest direction of segment 0 (rad) */
  double init_dir;  /* initial direction (rad) */
  double init_cos, init_sin; /* its cosine and sine: a kinematic body's, for every evaluation */
  double length;    /* total length (mm) */
  double *ds;       /* segment length (mm) */
  double *arc0;     /* arc length of node j from the base (mm), n + 1 values */
  double *mass;     /* t */
  double *icm;      /* t*mm^2, about the centre of mass */
  double *k;        /* joint j spring at node j (N*mm/rad); k[0] = base */
  double *c;        /* viscous moment coefficient (N*mm*s/rad) */
  double *mu_off;   /* m_j/2 + sum_{k>j} m_k: off-diagonal mass-matrix weight */
  double *mu_diag;  /* m_j/4 + sum_{k>j} m_k: diagonal weight */
  double *hr;       /* contact radius of node j (mm), n + 1 values: in surface geometry half
                       the thickness (the mean of the two segments at an inner node), 0 for a
                       one-sided body and on centre lines */
  double hr_max;    /* the largest of them */
  sqSegmentProps *props; /* the describe table, in user units */
} sqBodyModel;

/* The contact law's parameters of one material pair. */
typedef struct {
  double mu, Kn, d_ref, Ks, damping;
} sqPairParams;

struct sqModel {
  int body_count;
  sqBodyModel *bodies;
  int carrier_count;
  sqCarrierModel *carriers;
  int dof;            /* coordinates: the angles, then the carriers' free coordinates */
  int angle_dof;      /* the angles alone (the first angle_dof coordinates) */
  int max_n;          /* largest segment count of a flexible body */
  int total_segments; /* all bodies' segments */
  int total_nodes;    /* all bodies' nodes */
  /* contact */
  int contact_enabled, end_caps;
  int surface;        /* contact.geometry = surface: gaps between capsules */
  double band, penetration_limit;
  double joint_radius; /* rounded joints: arc radius (mm), 0 = sharp */
  int material_count;
  sqPairParams *pair; /* material_count x material_count, symmetric */
  int load_count;
  sqLoadDef *loads;
  double gravity[2];  /* mm/s^2 */
  /* what a state's arrays and indices depend on (bodies, their segments
   * and places in the state, carriers, degrees of freedom), hashed: a
   * state made for one model may be used with another of this shape */
  uint64_t shape;
};

/* The contact parameters between bodies a and b. */
static inline const sqPairParams *sq__pair(const sqModel *m, int a, int b) {
  return &m->pair[m->bodies[a].material * m->material_count + m->bodies[b].material];
}

/* Every check on a world definition before it is built (model_validate.c):
 * SQ_OK, or SQ_ERR_INPUT with a message naming what and its value. */
sqStatus sq__validate_world(const sqWorldDef *def, char *err, size_t err_sz);

/* A prescribed motion at time t: position, velocity, acceleration (model.c). */
void sq__path_eval(const sqPath *p, double t, double pos[2], double vel[2], double acc[2]);

/* The contact radius of node `node` (0..n) of a body in surface geometry
 * (model.c): half the thickness, the mean of the two segments at an inner
 * node; 0 for a one-sided body. */
double sq__contact_radius(const sqBodyDef *d, int node);

/* Area (mm^2) and centroidal area moment (mm^4) of a section (beam.c). */
void sq__section(const sqSegmentDef *s, double *area_mm2, double *I_mm4);

/* The mass matrix M of body bm (n x n, row-major, both triangles) for
 * directions with cosines cs[0..n-1] and sines sn[0..n-1] (modal.c). */
void sq__mass_matrix(const sqBodyModel *bm, const double *cs, const double *sn, double *M);

/* Lowest and highest natural frequency (rad/s) of one flexible body's
 * springs, linearised about the straight chain (modal.c). */
sqStatus sq__body_frequencies(const sqBodyModel *bm, double *wmin, double *wmax);

#endif
