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
 * - History.  Inside the right-hand side the tracks are read-only: the
 *   force is computed from the side, segment hint and anchor of the last
 *   accepted step.  After each accepted step sq__contact_update updates or
 *   creates tracks, drags the anchor of a slipping contact so that
 *   K_s |s - s0| = mu N (an elastic-plastic spring), resets it when a
 *   contact opens, and records the reported forces.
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
  if (!bb->kinematic) {
    if (f->wedge)
      sq__add_force(bb, w, f->seg, 0.0, -F->fx, -F->fy);
    else
      sq__add_force(bb, w, f->seg, f->s, -F->fx, -F->fy);
  } else if (bb->carrier >= 0) {
    sq__add_carrier_force(w, bb->carrier, -F->fx, -F->fy);
  }
}

void sq__contact_forces(const sqModel *m, sqScratch *w, const sqState *hist) {
  for (int i = 0; i < hist->ncon; i++) {
    const sqContact *c = &hist->con[i];
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    int ka = ba->node0 + c->node;
    sqFeature f;
    if (!sq__find_feature(bb, w, c->seg, w->nx[ka], w->ny[ka], m->end_caps, &f)) continue;
    sqForce F;
    if (!sq__contact_force(m, w, c, &f, c->active ? c->anchor : f.arc, &F)) continue;
    apply(m, w, c, &f, &F);
  }
}

/* Update or create the track of node k of body a against body b. */
static sqStatus track_node(const sqModel *m, sqState *s, const sqScratch *w, int a, int b, int k,
                           int *nnext) {
  const sqBodyModel *ba = &m->bodies[a], *bb = &m->bodies[b];
  const sqPairParams *pp = sq__pair(m, a, b);
  int ka = ba->node0 + k;
  double px = w->nx[ka], py = w->ny[ka];
  const double *box = &s->aabb[4 * b];
  const sqContact *old = find_track(s->con, s->ncon, a, b, k);
  if (!old && (px < box[0] || px > box[2] || py < box[1] || py > box[3])) return SQ_OK;
  sqFeature f;
  int hint = old ? old->seg : sq__nearest_segment(bb, w, px, py);
  if (!sq__find_feature(bb, w, hint, px, py, m->end_caps, &f)) return SQ_OK; /* slid off an end */
  /* an end cap only carries a contact on past the end; a node arriving from
   * beyond an end starts nothing there (it would double a contact that the
   * end node itself already makes with this node's body) */
  if (f.cap && !old) return SQ_OK;
  double dx = px - f.qx, dy = py - f.qy;
  if (dx * dx + dy * dy > m->band * m->band) return SQ_OK; /* left the band */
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
  if (f.cap) {
    c.side = f.conv >= 0.0 ? 1 : -1; /* outside the body: the side may change */
  } else if (old) {
    c.side = old->side;
  } else if (f.wedge) {
    c.side = f.conv >= 0.0 ? 1 : -1;
  } else {
    c.side = f.d >= 0.0 ? 1 : -1;
  }
  sqForce F;
  double anchor = (old && old->active) ? old->anchor : f.arc;
  if (sq__contact_force(m, w, &c, &f, anchor, &F)) {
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
  return SQ_OK;
}

sqStatus sq__contact_ensure(const sqModel *m, sqState *s, sqScratch *w) {
  return s->contacts_dirty ? sq__contact_update(m, s, w) : SQ_OK;
}

sqStatus sq_state_refresh_contacts(const sqModel *m, sqState *s) {
  sqScratch w;
  if (sq__scratch_init(&w, m) != SQ_OK) return SQ_ERR_NOMEM;
  sqStatus st = sq__contact_update(m, s, &w);
  sq__scratch_free(&w);
  return st;
}
