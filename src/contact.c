/*
 * contact.c: node-to-segment penalty contact with stick-slip friction
 * (paper 3.2, read as docs/model.md#contact).
 *
 * How it works.  Every node of one body is tested against the segments of
 * every other body of another group, in both directions (a scale node
 * against the pillar's segments, a pillar node against the scale's).
 *
 * - Tracks.  A node within band_mm of a body, with its perpendicular foot
 *   on that body, is *tracked*: the track remembers the side of the body the
 *   node is on, the segment under it, and the friction anchor.  The side is
 *   fixed when tracking starts and kept while the node stays in the band, so
 *   the signed distance d keeps its meaning past d = 0: the normal force
 *   K_n (d_ref - d) keeps growing instead of flipping, and a node cannot
 *   tunnel through a thin pillar.
 * - Features.  The closest feature is found by walking from the remembered
 *   segment to its neighbours, so a contact whose foot moves onto the next
 *   segment continues without a jump.  On the convex side of a joint the
 *   node may lie beyond both segments' ends: it then touches the joint
 *   itself, with the normal along the line from the joint to the node.
 *   A foot beyond a body's end means the node has slid off; with end caps
 *   (default) a contact already made carries on around the end node as a
 *   rounded end of radius d_ref, so its force fades instead of vanishing in
 *   one step, but no contact starts there.
 * - Friction.  The tangential spring T = -K_s (s - s0) acts along the
 *   opposing body, where s is the arc length along it from its base to the
 *   contact point (a material coordinate, continuous across segments) and
 *   s0 the anchor (the paper's d_so); |T| is capped at mu N (slip).
 * - History.  Inside the right-hand side the tracks are read-only: the
 *   force is computed from the side, segment hint and anchor of the last
 *   accepted step.  After each accepted step sq__contact_update walks the
 *   broad phase, updates or creates tracks, drags the anchor of a slipping
 *   contact so that K_s |s - s0| = mu N (an elastic-plastic spring),
 *   resets it when a contact opens, and records the reported forces.
 * - Broad phase: bodies' boxes (inflated by the band) sorted by x and
 *   swept, so the cost grows with the number of touching pairs, not with
 *   the square of the number of bodies.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  int seg;        /* segment of the opposing body (0-based) */
  int wedge;      /* 1: the node faces the joint at node `seg` (between seg-1 and seg) */
  int cap;        /* 1: the node is beyond a free end: it touches the end node (seg, s) */
  double s;       /* local coordinate along seg (mm), in [0, ds] */
  double arc;     /* arc length from the body's base (mm) */
  double qx, qy;  /* closest point on the body */
  double ux, uy;  /* unit normal of the feature, on the node's geometric side or seg's +n */
  double tx, ty;  /* unit tangent along the body, toward its tip */
  double d;       /* signed distance along (ux, uy) */
  double conv;    /* wedge only: sign of the convex side w.r.t. seg's normal */
} Feature;

/* Arc length of node j of body b. */
static double node_arc(const sqBodyModel *bm, int j) {
  double a = 0.0;
  for (int i = 0; i < j; i++) a += bm->ds[i];
  return a;
}

static void segment_feature(const sqBodyModel *bm, const sqScratch *w, int j, double s, double px,
                            double py, Feature *f) {
  int g = bm->seg0 + j, k = bm->node0 + j;
  double c = w->cs[g], sn = w->sn[g];
  if (s < 0.0) s = 0.0;
  if (s > bm->ds[j]) s = bm->ds[j];
  f->seg = j;
  f->wedge = 0;
  f->cap = 0;
  f->s = s;
  f->arc = node_arc(bm, j) + s;
  f->qx = w->nx[k] + s * c;
  f->qy = w->ny[k] + s * sn;
  f->tx = c;
  f->ty = sn;
  f->ux = -sn;
  f->uy = c;
  f->d = (px - w->nx[k]) * f->ux + (py - w->ny[k]) * f->uy;
  f->conv = 0.0;
}

/* Point contact with q: the normal runs from q to the node (or along
 * (fx, fy) if they coincide), the tangent is normal to it, oriented along
 * the body's direction (bx, by). */
static void point_contact(Feature *f, double qx, double qy, double px, double py, double fx,
                          double fy, double bx, double by) {
  double dx = px - qx, dy = py - qy, r = sqrt(dx * dx + dy * dy);
  f->qx = qx;
  f->qy = qy;
  f->ux = r > 0.0 ? dx / r : fx;
  f->uy = r > 0.0 ? dy / r : fy;
  f->tx = f->uy;
  f->ty = -f->ux;
  if (f->tx * bx + f->ty * by < 0.0) {
    f->tx = -f->tx;
    f->ty = -f->ty;
  }
  f->d = r;
}

/* The node faces joint J (node J of the body, J = 1..n-1) from outside. */
static void wedge_feature(const sqBodyModel *bm, const sqScratch *w, int J, double px, double py,
                          Feature *f) {
  int k = bm->node0 + J, g0 = bm->seg0 + J - 1, g1 = bm->seg0 + J;
  double qx = w->nx[k], qy = w->ny[k];
  double dx = px - qx, dy = py - qy;
  /* mean tangent and normal of the two segments meeting at the joint */
  double tx = w->cs[g0] + w->cs[g1], ty = w->sn[g0] + w->sn[g1];
  double tl = sqrt(tx * tx + ty * ty);
  tx /= tl;
  ty /= tl;
  f->seg = J;
  f->wedge = 1;
  f->cap = 0;
  f->s = 0.0;
  f->arc = node_arc(bm, J);
  point_contact(f, qx, qy, px, py, -ty, tx, tx, ty);
  /* the wedge lies on the convex side: which side of segment J is that? */
  f->conv = (dx * (-w->sn[g0] - w->sn[g1]) + dy * (w->cs[g0] + w->cs[g1])) >= 0.0 ? 1.0 : -1.0;
}

/* The node lies beyond the base (end = 0) or the free end (end = 1) of the
 * body: a rounded end cap of radius d_ref, i.e. point contact with the end
 * node, so the force falls off continuously as a node slides past an end
 * instead of dropping to zero (docs/model.md#end-caps). */
static void cap_feature(const sqBodyModel *bm, const sqScratch *w, int end, double px, double py,
                        Feature *f) {
  int j = end ? bm->n - 1 : 0, g = bm->seg0 + j, k = bm->node0 + (end ? bm->n : 0);
  double qx = w->nx[k], qy = w->ny[k], dx = px - qx, dy = py - qy;
  f->seg = j;
  f->wedge = 0;
  f->cap = 1;
  f->s = end ? bm->ds[j] : 0.0;
  f->arc = end ? bm->length : 0.0;
  double c = w->cs[g], sn = w->sn[g];
  point_contact(f, qx, qy, px, py, end ? c : -c, end ? sn : -sn, c, sn);
  /* the geometric side of the end segment's line, for re-entering it */
  f->conv = (dx * -w->sn[g] + dy * w->cs[g]) >= 0.0 ? 1.0 : -1.0;
}

static double local_s(const sqBodyModel *bm, const sqScratch *w, int j, double px, double py) {
  int g = bm->seg0 + j, k = bm->node0 + j;
  return (px - w->nx[k]) * w->cs[g] + (py - w->ny[k]) * w->sn[g];
}

/* Walk from segment `hint` to the feature under (px, py).  Returns 0 if
 * the foot lies beyond the body's base or free end and end caps are off. */
static int find_feature(const sqBodyModel *bm, const sqScratch *w, int hint, double px, double py,
                        int caps, Feature *f) {
  int n = bm->n, j = hint < 0 ? 0 : (hint >= n ? n - 1 : hint);
  for (int guard = 0; guard <= n; guard++) {
    double s = local_s(bm, w, j, px, py);
    if (s < 0.0) {
      if (j == 0) {
        if (!caps) return 0;
        cap_feature(bm, w, 0, px, py, f);
        return 1;
      }
      if (local_s(bm, w, j - 1, px, py) <= bm->ds[j - 1]) {
        j--;
        continue;
      }
      wedge_feature(bm, w, j, px, py, f);
      return 1;
    }
    if (s > bm->ds[j]) {
      if (j == n - 1) {
        if (!caps) return 0;
        cap_feature(bm, w, 1, px, py, f);
        return 1;
      }
      if (local_s(bm, w, j + 1, px, py) >= 0.0) {
        j++;
        continue;
      }
      wedge_feature(bm, w, j + 1, px, py, f);
      return 1;
    }
    segment_feature(bm, w, j, s, px, py, f);
    return 1;
  }
  segment_feature(bm, w, j, local_s(bm, w, j, px, py), px, py, f);
  return 1;
}

/* The segment of body bm nearest to (px, py), by a full scan. */
static int nearest_segment(const sqBodyModel *bm, const sqScratch *w, double px, double py) {
  int best = 0;
  double bd = INFINITY;
  for (int j = 0; j < bm->n; j++) {
    double s = local_s(bm, w, j, px, py);
    if (s < 0.0) s = 0.0;
    if (s > bm->ds[j]) s = bm->ds[j];
    int g = bm->seg0 + j, k = bm->node0 + j;
    double qx = w->nx[k] + s * w->cs[g] - px, qy = w->ny[k] + s * w->sn[g] - py;
    double d2 = qx * qx + qy * qy;
    if (d2 < bd) {
      bd = d2;
      best = j;
    }
  }
  return best;
}

/* Signed distance on the tracked side, and the direction of the normal
 * force on the node. */
static double side_distance(const Feature *f, int side, double *nx, double *ny) {
  if (f->cap) { /* beyond an end the node is outside, whatever its side */
    *nx = f->ux;
    *ny = f->uy;
    return f->d;
  }
  if (!f->wedge) {
    *nx = side * f->ux;
    *ny = side * f->uy;
    return side * f->d;
  }
  /* on the convex side the node is outside (d > 0); a node tracked on the
   * other side that shows up here has passed through the joint */
  double sg = side * f->conv >= 0.0 ? 1.0 : -1.0;
  *nx = sg * f->ux;
  *ny = sg * f->uy;
  return sg * f->d;
}

typedef struct {
  double fn, ft, fx, fy, overlap;
  int slipping;
} Force;

/* The contact force on the node for a track with `anchor`, at feature f.
 * Returns 0 if the contact is open. */
static int contact_force(const sqModel *m, const sqScratch *w, const sqContact *c, const Feature *f,
                         double anchor, Force *out) {
  const sqContactDef *cd = &m->contact;
  double nx, ny;
  double d = side_distance(f, c->side, &nx, &ny);
  if (d >= cd->d_ref_mm) return 0;
  double N = cd->Kn_N_per_mm * (cd->d_ref_mm - d);
  if (cd->damping_Ns_per_mm > 0.0) {
    /* normal dashpot on the approach speed of the node and the contact point */
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    int ka = ba->node0 + c->node;
    double vqx, vqy;
    if (f->wedge) {
      vqx = w->nvx[bb->node0 + f->seg];
      vqy = w->nvy[bb->node0 + f->seg];
    } else {
      int kb = bb->node0 + f->seg;
      double f1 = f->s / bb->ds[f->seg];
      vqx = (1.0 - f1) * w->nvx[kb] + f1 * w->nvx[kb + 1];
      vqy = (1.0 - f1) * w->nvy[kb] + f1 * w->nvy[kb + 1];
    }
    double vn = (w->nvx[ka] - vqx) * nx + (w->nvy[ka] - vqy) * ny;
    N -= cd->damping_Ns_per_mm * vn;
    if (N < 0.0) N = 0.0;
  }
  double mu = cd->mu[m->bodies[c->a].material][m->bodies[c->b].material];
  double T = -cd->Ks_N_per_mm * (f->arc - anchor), cap = mu * N;
  out->slipping = 0;
  if (T > cap) {
    T = cap;
    out->slipping = 1;
  } else if (T < -cap) {
    T = -cap;
    out->slipping = 1;
  }
  out->fn = N;
  out->ft = T;
  out->fx = N * nx + T * f->tx;
  out->fy = N * ny + T * f->ty;
  out->overlap = cd->d_ref_mm - d;
  return 1;
}

/* Apply the force on node `node` of body a and its opposite on body b. */
static void apply(const sqModel *m, sqScratch *w, const sqContact *c, const Feature *f,
                  const Force *F) {
  const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
  /* a force on a base node is carried by the prescribed path */
  if (!ba->kinematic && c->node > 0)
    sq__add_force(ba, w, c->node - 1, ba->ds[c->node - 1], F->fx, F->fy);
  if (!bb->kinematic) {
    if (f->wedge)
      sq__add_force(bb, w, f->seg, 0.0, -F->fx, -F->fy);
    else
      sq__add_force(bb, w, f->seg, f->s, -F->fx, -F->fy);
  }
}

void sq__contact_forces(const sqModel *m, const double *y, sqScratch *w, const sqState *hist) {
  (void)y;
  for (int i = 0; i < hist->ncon; i++) {
    const sqContact *c = &hist->con[i];
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    int ka = ba->node0 + c->node;
    Feature f;
    if (!find_feature(bb, w, c->seg, w->nx[ka], w->ny[ka], m->contact.end_caps, &f)) continue;
    Force F;
    if (!contact_force(m, w, c, &f, c->active ? c->anchor : f.arc, &F)) continue;
    apply(m, w, c, &f, &F);
  }
}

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

static sqStatus grow(sqState *s) {
  int cap = s->capcon * 2;
  sqContact *a = realloc(s->con, sizeof(sqContact) * (size_t)cap);
  if (!a) return SQ_ERR_NOMEM;
  s->con = a;
  sqContact *b = realloc(s->con_next, sizeof(sqContact) * (size_t)cap);
  if (!b) return SQ_ERR_NOMEM;
  s->con_next = b;
  s->capcon = cap;
  return SQ_OK;
}

/* Update or create the track of node k of body a against body b. */
static sqStatus track_node(const sqModel *m, sqState *s, const sqScratch *w, int a, int b, int k,
                           int *nnext) {
  const sqContactDef *cd = &m->contact;
  const sqBodyModel *ba = &m->bodies[a], *bb = &m->bodies[b];
  int ka = ba->node0 + k;
  double px = w->nx[ka], py = w->ny[ka];
  const double *box = &s->aabb[4 * b];
  const sqContact *old = find_track(s->con, s->ncon, a, b, k);
  if (!old && (px < box[0] || px > box[2] || py < box[1] || py > box[3])) return SQ_OK;
  Feature f;
  int hint = old ? old->seg : nearest_segment(bb, w, px, py);
  if (!find_feature(bb, w, hint, px, py, cd->end_caps, &f)) return SQ_OK; /* slid off an end */
  /* an end cap only carries a contact on past the end; a node arriving from
   * beyond an end starts nothing there (it would double a contact that the
   * end node itself already makes with this node's body) */
  if (f.cap && !old) return SQ_OK;
  double dx = px - f.qx, dy = py - f.qy;
  if (dx * dx + dy * dy > cd->band_mm * cd->band_mm) return SQ_OK; /* left the band */
  if (*nnext >= s->capcon) {
    sqStatus st = grow(s);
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
  Force F;
  double anchor = (old && old->active) ? old->anchor : f.arc;
  if (contact_force(m, w, &c, &f, anchor, &F)) {
    c.active = 1;
    c.slipping = F.slipping;
    /* a slipping contact drags its anchor so that Ks |s - s0| = mu N */
    if (F.slipping && cd->Ks_N_per_mm > 0.0) anchor = f.arc + F.ft / cd->Ks_N_per_mm;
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

/* Insertion sort of body indices by box xmin (ties by index): stable,
 * deterministic, and nearly linear when the order changes little between
 * steps, which it does. */
static void sort_bodies(int *order, int n, const double *aabb) {
  for (int i = 1; i < n; i++) {
    int v = order[i], j = i - 1;
    while (j >= 0 && (aabb[4 * order[j]] > aabb[4 * v] ||
                      (aabb[4 * order[j]] == aabb[4 * v] && order[j] > v))) {
      order[j + 1] = order[j];
      j--;
    }
    order[j + 1] = v;
  }
}

static int cmp_pair(const void *x, const void *y) {
  const int *p = x, *q = y;
  if (p[0] != q[0]) return p[0] < q[0] ? -1 : 1;
  if (p[1] != q[1]) return p[1] < q[1] ? -1 : 1;
  return 0;
}

static sqStatus add_pair(sqState *s, int a, int b) {
  if (s->npairs >= s->cappairs) {
    int cap = s->cappairs ? 2 * s->cappairs : 64;
    int *p = realloc(s->pairs, sizeof(int) * 2 * (size_t)cap);
    if (!p) return SQ_ERR_NOMEM;
    s->pairs = p;
    s->cappairs = cap;
  }
  s->pairs[2 * s->npairs] = a;
  s->pairs[2 * s->npairs + 1] = b;
  s->npairs++;
  return SQ_OK;
}

static int can_touch(const sqModel *m, int a, int b) {
  const sqBodyModel *ba = &m->bodies[a], *bb = &m->bodies[b];
  return a != b && ba->group != bb->group && !(ba->kinematic && bb->kinematic);
}

sqStatus sq__contact_update(const sqModel *m, sqState *s, sqScratch *w) {
  s->max_overlap = 0.0;
  if (!m->contact.enabled) {
    s->ncon = 0;
    return SQ_OK;
  }
  sq__nodes(m, s->t, s->y, w);
  double band = m->contact.band_mm;
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    double *box = &s->aabb[4 * b];
    box[0] = box[2] = w->nx[bm->node0];
    box[1] = box[3] = w->ny[bm->node0];
    for (int k = 1; k <= bm->n; k++) {
      double x = w->nx[bm->node0 + k], y = w->ny[bm->node0 + k];
      if (x < box[0]) box[0] = x;
      if (x > box[2]) box[2] = x;
      if (y < box[1]) box[1] = y;
      if (y > box[3]) box[3] = y;
    }
    box[0] -= band;
    box[1] -= band;
    box[2] += band;
    box[3] += band;
  }
  /* sort and sweep along x; the previous order is the starting point */
  sort_bodies(s->order, m->body_count, s->aabb);
  s->npairs = 0;
  for (int i = 0; i < m->body_count; i++) {
    int a = s->order[i];
    const double *ba = &s->aabb[4 * a];
    for (int j = i + 1; j < m->body_count; j++) {
      int b = s->order[j];
      const double *bb = &s->aabb[4 * b];
      if (bb[0] > ba[2]) break;
      if (ba[1] > bb[3] || bb[1] > ba[3] || !can_touch(m, a, b)) continue;
      sqStatus st = add_pair(s, a, b);
      if (st == SQ_OK) st = add_pair(s, b, a);
      if (st != SQ_OK) return st;
    }
  }
  /* tracks are kept in key order (node body, opposing body, node) */
  if (s->npairs > 1) qsort(s->pairs, (size_t)s->npairs, 2 * sizeof(int), cmp_pair);
  int nnext = 0;
  for (int p = 0; p < s->npairs; p++) {
    int a = s->pairs[2 * p], b = s->pairs[2 * p + 1];
    for (int k = 0; k <= m->bodies[a].n; k++) {
      sqStatus st = track_node(m, s, w, a, b, k, &nnext);
      if (st != SQ_OK) return st;
    }
  }
  sqContact *t = s->con;
  s->con = s->con_next;
  s->con_next = t;
  s->ncon = nnext;
  if (s->max_overlap > m->contact.penetration_limit_mm) return SQ_ERR_PENETRATION;
  return SQ_OK;
}

double sq__contact_energy(const sqModel *m, const sqState *s) {
  double e = 0.0;
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active) continue;
    e += 0.5 * m->contact.Kn_N_per_mm * c->overlap * c->overlap;
    if (m->contact.Ks_N_per_mm > 0.0) e += 0.5 * c->ft * c->ft / m->contact.Ks_N_per_mm;
  }
  return e;
}
