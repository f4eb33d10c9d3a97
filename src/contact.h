/*
 * contact.h: node-to-segment penalty contact with stick-slip friction
 * (paper 3.2, read as docs/model.md#contact), in four parts:
 *   broadphase.c   bodies' boxes, sorted and swept -> candidate body pairs
 *   narrowphase.c  the feature of a body under a node (segment, rounded
 *                  joint, end cap), the signed distance on the tracked
 *                  side, and whether two segments cross
 *   friction.c     the force law: normal penalty, stick spring, slip cap
 *   contact.c      the tracks (history) and their update after an
 *                  accepted step; the forces inside the right-hand side
 *   contact_events.c  the implicit method's frozen modes: root functions
 *                  at every switch of the law, the restick at slip -> stick
 * The pipeline's third stage: it reads kinematics (node positions in the
 * scratch) and the state's tracks, and writes forces into the scratch.
 */
#ifndef SQUAMA_CONTACT_H
#define SQUAMA_CONTACT_H

#include "kinematics.h"
#include "state.h"

/* What the node faces. */
typedef enum {
  SQ_FEAT_SEGMENT = 0,  /* the straight part of a segment */
  SQ_FEAT_ROUNDING = 1, /* the rounded joint (an arc tangent to both segments; radius 0: the
                           joint node itself, on the convex side) */
  SQ_FEAT_CAP = 2       /* beyond a free end: point contact with the end node */
} sqFeatureKind;

/* The closest feature of a body to a node. */
typedef struct {
  int kind;       /* sqFeatureKind */
  int seg;        /* SEGMENT, CAP: segment of the opposing body (0-based); ROUNDING: the joint
                     node J, between segments J-1 and J */
  double s;       /* SEGMENT, CAP: local coordinate along seg (mm), in [0, ds] */
  double lam;     /* ROUNDING: place on the arc, 0 at segment J-1's tangent point, 1 at J's */
  double sa, sb;  /* ROUNDING: the contact point's projections on segments J-1 and J (mm) */
  double arc;     /* arc length from the body's base (mm) */
  double qx, qy;  /* closest point on the body's centre line */
  double ux, uy;  /* unit normal: the centre line's +n (SEGMENT, ROUNDING), or from the end
                     node toward the node (CAP) */
  double tx, ty;  /* unit tangent along the body, toward its tip */
  double d;       /* signed distance along (ux, uy) */
  double conv;    /* CAP: the node's side of the end segment's line (+1: its +n side) */
  double radius;  /* the body's contact radius at q (surface geometry; 0 on centre lines) */
} sqFeature;

/* The force of one contact on its node. */
typedef struct {
  double fn, ft, fx, fy, overlap;
  int slipping;
} sqForce;

/* --- narrowphase.c --- */

/* Walk from segment `hint` to the feature of bm under (px, py); joints are
 * rounded with radius r + the body's contact radius there.  Returns 0 if
 * the foot lies beyond the body's base or free end and caps are off. */
int sq__find_feature(const sqBodyModel *bm, const sqScratch *w, int hint, double px, double py,
                     int caps, double r, sqFeature *f);
/* The segment of bm nearest to (px, py), by a full scan. */
int sq__nearest_segment(const sqBodyModel *bm, const sqScratch *w, double px, double py);
/* Signed distance of the node's centre line point on the tracked side, and
 * the direction of the normal force on the node. */
double sq__side_distance(const sqFeature *f, int side, double *nx, double *ny);
/* 1 if segment i of body A and segment j of body B cross properly (each
 * one's ends strictly on the two sides of the other's line). */
int sq__segments_cross(const sqBodyModel *A, int i, const sqBodyModel *B, int j,
                       const sqScratch *w);

/* --- friction.c --- */

/* The contact force on the node of track c at feature f with friction
 * anchor `anchor`.  Returns 0 if the contact is open. */
int sq__contact_force(const sqModel *m, const sqScratch *w, const sqContact *c,
                      const sqFeature *f, double anchor, sqForce *out);

/* --- broadphase.c --- */

/* Bodies' boxes (inflated by the band and their contact radii) into s->aabb, and the pairs whose
 * boxes overlap into s->pairs, in key order (a, b), both directions. */
sqStatus sq__broadphase(const sqModel *m, sqState *s, const sqScratch *w);

/* --- contact.c --- */

/* Contact forces from the tracks in `hist` at the configuration whose
 * nodes are in w, added to w's per-segment accumulators. */
void sq__contact_forces(const sqModel *m, sqScratch *w, const sqState *hist);

/* After an accepted step (or a reset): update tracks, anchors, stick/slip,
 * and the reported forces.  Returns SQ_ERR_PENETRATION if an overlap went
 * past the limit, SQ_ERR_CROSSING if two bodies' centre lines cross where
 * no node is in force, SQ_ERR_NOMEM if the track buffer cannot grow. */
sqStatus sq__contact_update(const sqModel *m, sqState *s, sqScratch *w);

/* Update the tracks if the state's configuration was set since. */
sqStatus sq__contact_ensure(const sqModel *m, sqState *s, sqScratch *w);

/* --- contact_events.c: the implicit method's frozen modes and their events --- */

/* Two root functions per track of `hist` at (t, y) into g (2 ncon values):
 * g[2i] = d_ref - gap (touch, release), g[2i+1] = mu N - |T| (a sticking
 * track: stick -> slip) or the slip-continuation rate (a slipping one: slip
 * -> stick), 1 for an open track.  w gets the nodes at (t, y); w2 and y2
 * (2 dof values) are work space for the rates. */
void sq__contact_roots(const sqModel *m, double t, const double *y, sqScratch *w, sqScratch *w2,
                       double *y2, const sqState *hist, double *g);
/* 1 if some track is in force and slipping. */
int sq__contact_slipping(const sqState *s);
/* At a slip -> stick root of track i (nodes current in w): the anchor just
 * inside the friction cap, so the update after the step finds it sticking. */
void sq__contact_restick(const sqModel *m, const sqScratch *w, sqState *s, int i);

/* The tracks of now (n, sorted) whose force mode differs from the same
 * track in old (na): one that came into force, left it, or switched
 * between stick and slip.  A track that only entered or left the band
 * without force does not count.  The integrators count these as unlocated
 * events when no root stopped the step. */
int sq__contact_unlocated(const sqContact *old, int na, const sqContact *now, int n);
/* 1 if two track lists differ in what the frozen law reads: the tracks,
 * their modes (open, stick, slip and its sign). */
int sq__contact_modes_differ(const sqContact *a, int na, const sqContact *b, int nb);

#endif
