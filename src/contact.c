/*
 * contact.c: contact tracks, their update after each accepted step, and the
 * contact forces inside the right-hand side.
 *
 * Every node of one body is tested against the segments of every other
 * body of another group that the broad phase pairs it with, in both
 * directions (a scale node against the pillar's segments, a pillar node
 * against the scale's).
 * - Tracks.  A node within band_mm of a body, with its perpendicular foot
 *   on that body, is tracked: the track remembers the side of the body the
 *   node is on, the segment under it, and the friction anchor.  The side is
 *   fixed when tracking starts and kept while the node stays in the band, so
 *   the signed distance d keeps its meaning past d = 0: the normal force
 *   K_n (d_ref - d) keeps growing instead of flipping, and a node cannot
 *   tunnel through a thin pillar.
 * - Caps.  On centre lines a cap never starts a force: only a contact in
 *   force when its foot passed a body's end carries on around the end
 *   node.  In surface geometry caps may start contacts, and a cap contact
 *   that mirrors the end node's own contact is tracked but not in force.
 * - History.  Inside the right-hand side the tracks are read-only: the
 *   force is computed from the side, segment hint and anchor of the last
 *   accepted step.  After each accepted step sq__contact_update updates or
 *   creates tracks, drags the anchor of a slipping contact so that
 *   K_s |s - s0| = mu N (an elastic-plastic spring), resets it when a
 *   contact opens, and records the reported forces; then it checks the
 *   step: no overlap past the penetration limit, no crossing of centre
 *   lines that no node in force resists.
 */
#include "contact.h"

#include <math.h>
#include <string.h>

static int key_cmp(int a1, int b1, int n1, const sqContact *c) {
  if (a1 != c->a) return a1 < c->a ? -1 : 1;
  if (b1 != c->b) return b1 < c->b ? -1 : 1;
  if (n1 != c->node) return n1 < c->node ? -1 : 1;
  return 0;
}

static const sqContact *find_track(const sqContact *v, int n, int a, int b, int node) {
  int lo = 0, hi = n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2, c = key_cmp(a, b, node, &v[mid]);
    if (c == 0) return &v[mid];
    if (c < 0)
      hi = mid - 1;
    else
      lo = mid + 1;
  }
  return NULL;
}

/* Surface geometry: the share of a couple on body bb that goes to segment
 * J (the rest to J-1) when the contact point lies u (mm, along the arc)
 * from joint J: linear within a quarter segment of the joint, half and half
 * at it, so the generalised force does not jump as the foot crosses it. */
static double couple_share(const sqBodyModel *bm, int J, double u) {
  if (J <= 0 || J >= bm->n) return J <= 0 ? 1.0 : 0.0;
  double W = 0.25 * bm->ds[u < 0.0 ? J - 1 : J];
  if (u <= -W) return 0.0;
  if (u >= W) return 1.0;
  return 0.5 * (1.0 + u / W);
}

/* A couple M (N*mm) on body bm at arc length arc, shared near joints. */
static void add_couple(const sqBodyModel *bm, sqScratch *w, int j, double arc, double M) {
  /* the joint nearer to the contact point: j (the segment's start) or j+1 */
  int J = arc - bm->arc0[j] < 0.5 * bm->ds[j] ? j : j + 1;
  double share = couple_share(bm, J, arc - bm->arc0[J]);
  if (J > 0) w->tau[bm->seg0 + J - 1] += (1.0 - share) * M;
  if (J < bm->n) w->tau[bm->seg0 + J] += share * M;
}

/* Apply the force on node `node` of body a and its opposite on body b. */
static void apply(const sqModel *m, sqScratch *w, const sqContact *c, const sqFeature *f,
                  const sqForce *F) {
  const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
  /* a force on a base node, or on a kinematic body, is carried by its path,
   * or by the carrier it rides */
  if (!ba->kinematic && c->node > 0)
    sq__add_force(ba, w, c->node - 1, ba->ds[c->node - 1], F->fx, F->fy);
  else if (ba->carrier >= 0)
    sq__add_carrier_force(w, ba->carrier, F->fx, F->fy);
  if (bb->kinematic) {
    if (bb->carrier >= 0) sq__add_carrier_force(w, bb->carrier, -F->fx, -F->fy);
    return; /* a carrier translates: a couple on it does nothing */
  }
  if (f->kind == SQ_FEAT_ROUNDING) {
    /* the rounding belongs to both segments: the force is shared by the
     * place on the arc, so the split moves continuously from one to the
     * other */
    double l = f->lam;
    sq__add_force(bb, w, f->seg - 1, f->sa, -(1.0 - l) * F->fx, -(1.0 - l) * F->fy);
    sq__add_force(bb, w, f->seg, f->sb, -l * F->fx, -l * F->fy);
  } else {
    sq__add_force(bb, w, f->seg, f->s, -F->fx, -F->fy);
  }
  if (m->surface) {
    /* The node stands h_a + h_b + gap off b's centre line.  The friction
     * coordinate is the node's foot on b, so the stick spring's consistent
     * force on b acts at the node's own place, carried rigidly by b: the
     * force at the foot plus the couple (p - q) x (-F).  Without it the
     * spring acts through a lever it does not feel, a non-conservative
     * stiffness K_s D^2 that flutters (docs/model.md#surface-geometry). On
     * centre lines the lever is below d_ref: omitted. */
    int ka = ba->node0 + c->node;
    double ox = w->nx[ka] - f->qx, oy = w->ny[ka] - f->qy;
    add_couple(bb, w, f->seg, f->arc, -(ox * F->fy - oy * F->fx)); /* a rounding's seg: J */
  }
}

void sq__contact_forces(const sqModel *m, sqScratch *w, const sqState *hist) {
  for (int i = 0; i < hist->ncon; i++) {
    const sqContact *c = &hist->con[i];
    if (c->dup) continue;
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    int ka = ba->node0 + c->node;
    sqFeature f;
    if (!sq__find_feature(bb, w, c->seg, w->nx[ka], w->ny[ka], m->end_caps, m->joint_radius, &f))
      continue;
    /* centre lines: a cap carries on only a contact that was in force (track_node) */
    if (f.kind == SQ_FEAT_CAP && !c->active && !m->surface) continue;
    sqForce F;
    if (!sq__contact_force(m, w, c, &f, c->active ? c->anchor : f.arc, &F)) continue;
    apply(m, w, c, &f, &F);
  }
}

/* Surface geometry: node k of body a meets the end cap of body b (at end
 * node e) in f.  That is the same touch as e's own contact with a, seen
 * from the other side, if e is in force against a feature of a next to
 * node k: then this contact is tracked but not in force.  Of two caps
 * facing each other, the one in force keeps the force (the other mirrors
 * it); if both were, the track whose node body has the smaller index. */
static int mirrors(const sqModel *m, const sqState *s, int a, int b, int k, const sqFeature *f,
                   const sqContact *old) {
  const sqBodyModel *ba = &m->bodies[a], *bb = &m->bodies[b];
  int e = f->s > 0.0 ? bb->n : 0;
  const sqContact *P = find_track(s->con, s->ncon, b, a, e);
  if (!P || !P->active || P->dup) return 0;
  switch (P->feat) {
  case SQ_FEAT_SEGMENT: return P->seg == k || P->seg == k - 1;
  case SQ_FEAT_ROUNDING: return P->seg == k;
  default:
    return (P->arc > 0.5 * ba->length ? ba->n : 0) == k &&
           (!(old && old->active && !old->dup) || b < a);
  }
}

/* Update or create the track of node k of body a against body b. */
static sqStatus track_node(const sqModel *m, sqState *s, const sqScratch *w, int a, int b, int k,
                           int *nnext) {
  const sqBodyModel *ba = &m->bodies[a], *bb = &m->bodies[b];
  const sqPairParams *pp = sq__pair(m, a, b);
  int ka = ba->node0 + k;
  double px = w->nx[ka], py = w->ny[ka], hn = ba->hr[k];
  /* outside b's box (inflated by the band and b's radii) the node is
   * farther than the band from every point of b: no track, old or new */
  const double *box = &s->aabb[4 * b];
  if (px < box[0] - hn || px > box[2] + hn || py < box[1] - hn || py > box[3] + hn) return SQ_OK;
  const sqContact *old = find_track(s->con, s->ncon, a, b, k);
  sqFeature f;
  int hint = old ? old->seg : sq__nearest_segment(bb, w, px, py);
  if (!sq__find_feature(bb, w, hint, px, py, m->end_caps, m->joint_radius, &f))
    return SQ_OK; /* slid off an end */
  /* On centre lines an end cap only carries a contact on past the end: a
   * cap never starts a force.  A node arriving from beyond an end, or one
   * that was only tracked (in the band, not touching) when its foot passed
   * the end, would double the contact that the end node itself already
   * makes with this node's body.  (In the glass-arm run at a = 3 mm the
   * pillar's joint node, tracked against the arm's face, would touch the
   * arm's lower end node as a frictionless point contact and take half the
   * load the arm's end node carries: a 12 % dip of the force curve;
   * docs/model.md#end-caps.)  In surface geometry caps may start contacts,
   * so that two free ends meeting tip to tip cannot pass, and the mirror
   * rule keeps one touch from counting twice. */
  if (f.kind == SQ_FEAT_CAP && !m->surface && !(old && old->active)) return SQ_OK;
  int dup = m->surface && f.kind == SQ_FEAT_CAP && mirrors(m, s, a, b, k, &f, old);
  double dx = px - f.qx, dy = py - f.qy, reach = m->band + hn + f.radius;
  if (dx * dx + dy * dy > reach * reach) return SQ_OK; /* left the band */
  if (*nnext >= s->capcon) {
    sqStatus st = sq__state_reserve_tracks(s, *nnext + 1);
    if (st != SQ_OK) return st;
    old = find_track(s->con, s->ncon, a, b, k);
  }
  sqContact c;
  memset(&c, 0, sizeof c);
  c.a = a;
  c.b = b;
  c.node = k;
  c.seg = f.seg;
  c.feat = f.kind;
  c.dup = dup;
  if (f.kind == SQ_FEAT_CAP) {
    c.side = f.conv >= 0.0 ? 1 : -1; /* outside the body: the side may change */
  } else if (old) {
    c.side = old->side;
  } else {
    c.side = f.d >= 0.0 ? 1 : -1;
  }
  sqForce F;
  double anchor = (old && old->active) ? old->anchor : f.arc;
  if (!dup && sq__contact_force(m, w, &c, &f, anchor, &F)) {
    c.active = 1;
    c.slipping = F.slipping;
    /* a slipping contact drags its anchor so that Ks |s - s0| = mu N */
    if (F.slipping && pp->Ks > 0.0) anchor = f.arc + F.ft / pp->Ks;
    c.anchor = anchor;
    c.fn = F.fn;
    c.ft = F.ft;
    c.fx = F.fx;
    c.fy = F.fy;
    c.overlap = F.overlap;
    if (F.overlap > s->max_overlap) s->max_overlap = F.overlap;
  } else {
    c.anchor = f.arc; /* an open contact forgets its stick point */
  }
  c.arc = f.arc;
  c.px = f.qx;
  c.py = f.qy;
  s->con_next[(*nnext)++] = c;
  return SQ_OK;
}

/* Node k of body a is in force against body b. */
static int in_force(const sqState *s, int a, int b, int k) {
  const sqContact *c = find_track(s->con, s->ncon, a, b, k);
  return c && c->active;
}

/* Segment j of body bm has a point in the box (xmin, ymin, xmax, ymax)'s
 * reach: its own box overlaps it. */
static int segment_in_box(const sqBodyModel *bm, int j, const sqScratch *w, const double *box) {
  int k = bm->node0 + j;
  double x0 = w->nx[k], y0 = w->ny[k], x1 = w->nx[k + 1], y1 = w->ny[k + 1];
  return !((x0 < box[0] && x1 < box[0]) || (x0 > box[2] && x1 > box[2]) ||
           (y0 < box[1] && y1 < box[1]) || (y0 > box[3] && y1 > box[3]));
}

/* Crossings (docs/model.md#crossings).  The node-to-segment rule only sees
 * nodes: two segments can cross with no node inside the other body (a
 * node that jumped the tracking band in one step, or one that entered a
 * segment's reach already on its far side).  Every pair of segments of two
 * bodies that may touch is tested for a proper crossing of their centre
 * lines; one where none of the four end nodes is in force against the
 * other body is a crossing the contact law cannot see.  A crossing that a
 * tracked node resists (past the centre line within the penetration limit)
 * is the penalty at work and is left alone. */
static int crossed_unseen(const sqModel *m, const sqState *s, const sqScratch *w, int a, int b) {
  const sqBodyModel *A = &m->bodies[a], *B = &m->bodies[b];
  /* only segments that reach into the other body's box can cross it */
  int cand[SQ_MAX_SEGMENTS], nc = 0;
  for (int j = 0; j < B->n; j++)
    if (segment_in_box(B, j, w, &s->aabb[4 * a])) cand[nc++] = j;
  for (int i = 0; i < A->n && nc > 0; i++) {
    if (!segment_in_box(A, i, w, &s->aabb[4 * b])) continue;
    for (int c = 0; c < nc; c++) {
      int j = cand[c];
      if (sq__segments_cross(A, i, B, j, w) && !in_force(s, a, b, i) &&
          !in_force(s, a, b, i + 1) && !in_force(s, b, a, j) && !in_force(s, b, a, j + 1))
        return 1;
    }
  }
  return 0;
}

sqStatus sq__contact_update(const sqModel *m, sqState *s, sqScratch *w) {
  s->max_overlap = 0.0;
  s->contacts_dirty = 0;
  if (!m->contact_enabled) {
    s->ncon = 0;
    return SQ_OK;
  }
  sq__nodes(m, s->t, s->y, w);
  sqStatus st = sq__broadphase(m, s, w);
  if (st != SQ_OK) return st;
  int nnext = 0;
  for (int p = 0; p < s->npairs; p++) {
    int a = s->pairs[2 * p], b = s->pairs[2 * p + 1];
    for (int k = 0; k <= m->bodies[a].n; k++) {
      st = track_node(m, s, w, a, b, k, &nnext);
      if (st != SQ_OK) return st;
    }
  }
  sqContact *t = s->con;
  s->con = s->con_next;
  s->con_next = t;
  s->ncon = nnext;
  if (s->max_overlap > m->penetration_limit) return SQ_ERR_PENETRATION;
  for (int p = 0; p < s->npairs; p++) {
    int a = s->pairs[2 * p], b = s->pairs[2 * p + 1];
    if (a < b && crossed_unseen(m, s, w, a, b)) return SQ_ERR_CROSSING;
  }
  return SQ_OK;
}

sqStatus sq__contact_ensure(const sqModel *m, sqState *s, sqScratch *w) {
  return s->contacts_dirty ? sq__contact_update(m, s, w) : SQ_OK;
}

sqStatus sq_state_refresh_contacts(const sqModel *m, sqState *s) {
  if (!sq__state_of(m, s)) return SQ_ERR_INPUT;
  sqScratch w;
  if (sq__scratch_init(&w, m) != SQ_OK) return SQ_ERR_NOMEM;
  sqStatus st = sq__contact_update(m, s, &w);
  sq__scratch_free(&w);
  s->mem.gen++; /* new tracks: an integrator's solver starts again on them */
  return st;
}
