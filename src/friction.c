/*
 * friction.c: the contact force law of one node-feature contact.
 *
 * Normal: N = K_n (d_ref - d) while the gap d < d_ref (paper eq. 1), plus
 * an optional dashpot on the approach speed; d is measured between centre
 * lines, or, in surface geometry, between the capsules' surfaces.  Tangential: the stick spring
 * T = -K_s (s - s0) along the opposing body, s the arc length of the
 * contact point along it (a material coordinate, continuous across
 * segments) and s0 the anchor (the paper's d_so), capped at mu N (slip,
 * eq. 3); static and kinetic mu are the same (paper).  The parameters are
 * those of the two bodies' material pair.  With the scratch's `frozen` set
 * (the implicit method, RK4 with contact events) the mode of the track
 * holds instead (contact_events.c).
 */
#include "contact.h"

int sq__contact_force(const sqModel *m, const sqScratch *w, const sqContact *c,
                      const sqFeature *f, double anchor, sqForce *out) {
  const sqPairParams *pp = sq__pair(m, c->a, c->b);
  double nx, ny;
  /* the gap: on centre lines the signed distance; in surface geometry less
   * the two capsules' radii (docs/model.md#surface-geometry) */
  double d = sq__side_distance(f, c->side, &nx, &ny);
  if (m->surface) d -= m->bodies[c->a].hr[c->node] + f->radius;
  /* frozen modes (the implicit method, RK4 with contact events;
   * contact_events.c): the track's mode of the last update holds, the law
   * extended past its switches */
  if (w->frozen ? !c->active || c->dup : d >= pp->d_ref) return 0;
  double N = pp->Kn * (pp->d_ref - d);
  if (pp->damping > 0.0) {
    /* normal dashpot on the approach speed of the node and the contact point */
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    int ka = ba->node0 + c->node;
    double vqx, vqy;
    if (f->kind == SQ_FEAT_ROUNDING) { /* the joint node */
      vqx = w->nvx[bb->node0 + f->seg];
      vqy = w->nvy[bb->node0 + f->seg];
    } else {
      int kb = bb->node0 + f->seg;
      double f1 = f->s / bb->ds[f->seg];
      vqx = (1.0 - f1) * w->nvx[kb] + f1 * w->nvx[kb + 1];
      vqy = (1.0 - f1) * w->nvy[kb] + f1 * w->nvy[kb + 1];
    }
    double vn = (w->nvx[ka] - vqx) * nx + (w->nvy[ka] - vqy) * ny;
    N -= pp->damping * vn;
    if (N < 0.0) N = 0.0;
  }
  double T = -pp->Ks * (f->arc - anchor), cap = pp->mu * N;
  out->slipping = 0;
  if (w->frozen) {
    out->slipping = c->slipping;
    if (c->slipping) T = c->ft >= 0.0 ? cap : -cap;
  } else if (T > cap) {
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
  out->overlap = pp->d_ref - d;
  return 1;
}
