/*
 * contact_events.c: the contact law as the implicit integrator, and RK4
 * with integrator.contact_events, see it (docs/model.md#the-implicit-method,
 * docs/model.md#integration).
 *
 * Plain RK4 evaluates the force law of friction.c as it is: a penalty that
 * switches on at d = d_ref, a stick spring capped at mu N.  Inside a step
 * of an error-controlled implicit method such kinks are poison: the Newton
 * iteration and the error estimate assume a smooth right-hand side; inside
 * an RK4 step they cost the method its order.  So between two events these
 * integrators freeze every track's mode as the last update left it
 * (friction.c, with sqScratch.frozen set):
 *   open   no force, whatever the gap;
 *   stick  N = K_n (d_ref - d) and T = -K_s (s - s0), neither cut nor capped;
 *   slip   N as above and T = sigma mu N, sigma the sign of the last update.
 * Each law is extended smoothly past its switch, and the switches are
 * located by root functions, two per track (sq__contact_roots):
 *   g0 = d_ref - d              touch (open -> in force) and release
 *                               (in force -> open); -1 for a track that
 *                               cannot start a force (a mirrored cap, a cap
 *                               on centre lines) or whose foot left the body
 *   g1 = mu N - |T|             stick -> slip, for a sticking track;
 *   g1 = -sigma K_s ds/dt + mu K_n dd/dt
 *                               slip -> stick, for a slipping one: the rate
 *                               at which the frozen anchor's spring would
 *                               load, less the rate at which the cap grows;
 *                               slip goes on while it is >= 0, the criterion
 *                               the update after each step applies
 *   g1 = 1                      an open track.
 * The rates come from the kinematics at t + eps along the current rates (a
 * directional difference of d and s, exact for every feature: segments,
 * roundings, caps).  At a root the integrator stops, the update after the
 * step reclassifies the tracks with the regular law, and the integration
 * restarts; at a slip -> stick root the anchor is first put on the stick
 * side of the cap (sq__contact_restick), since the anchor of the last
 * update lags the slip that went on up to the root.
 */
#include "contact.h"

#include <math.h>

/* The gap of track c at feature f (centre lines or surfaces), and the
 * direction of its normal force. */
static double gap(const sqModel *m, const sqContact *c, const sqFeature *f) {
  double nx, ny, d = sq__side_distance(f, c->side, &nx, &ny);
  if (m->surface) d -= m->bodies[c->a].hr[c->node] + f->radius;
  return d;
}

/* The feature of track c at the nodes in w; 0 if it cannot carry a force
 * (its foot left the body, a mirrored cap, a cap on centre lines that was
 * not in force). */
static int track_feature(const sqModel *m, const sqScratch *w, const sqContact *c, sqFeature *f) {
  if (c->dup) return 0;
  const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
  int ka = ba->node0 + c->node;
  if (!sq__find_feature(bb, w, c->seg, w->nx[ka], w->ny[ka], m->end_caps, m->joint_radius, f))
    return 0;
  return !(f->kind == SQ_FEAT_CAP && !c->active && !m->surface);
}

int sq__contact_slipping(const sqState *s) {
  for (int i = 0; i < s->ncon; i++)
    if (s->con[i].active && s->con[i].slipping) return 1;
  return 0;
}

void sq__contact_roots(const sqModel *m, double t, const double *y, sqScratch *w, sqScratch *w2,
                       double *y2, const sqState *hist, double *g) {
  sq__nodes(m, t, y, w);
  /* the kinematics a moment later, for the rates of slipping tracks */
  const double eps = 1e-9;
  int rates = sq__contact_slipping(hist);
  if (rates) {
    for (int i = 0; i < m->dof; i++) y2[i] = y[i] + eps * y[m->dof + i];
    for (int i = m->dof; i < 2 * m->dof; i++) y2[i] = y[i];
    sq__nodes(m, t + eps, y2, w2);
  }
  for (int i = 0; i < hist->ncon; i++) {
    const sqContact *c = &hist->con[i];
    const sqPairParams *pp = sq__pair(m, c->a, c->b);
    sqFeature f;
    g[2 * i + 1] = 1.0;
    if (!track_feature(m, w, c, &f)) {
      g[2 * i] = -1.0; /* open, or opening now if it was in force */
      continue;
    }
    double d = gap(m, c, &f);
    g[2 * i] = pp->d_ref - d;
    if (!c->active) continue;
    double N = pp->Kn * (pp->d_ref - d);
    if (!c->slipping) {
      g[2 * i + 1] = pp->mu * N - fabs(pp->Ks * (f.arc - c->anchor));
      continue;
    }
    sqFeature f2;
    if (!track_feature(m, w2, c, &f2)) continue; /* leaving the body: g0 takes it */
    double dd = (gap(m, c, &f2) - d) / eps, ds = (f2.arc - f.arc) / eps;
    double sigma = c->ft >= 0.0 ? 1.0 : -1.0;
    g[2 * i + 1] = -sigma * pp->Ks * ds + pp->mu * pp->Kn * dd;
  }
}

void sq__contact_restick(const sqModel *m, const sqScratch *w, sqState *s, int i) {
  sqContact *c = &s->con[i];
  const sqPairParams *pp = sq__pair(m, c->a, c->b);
  if (!c->active || !c->slipping || !(pp->Ks > 0.0)) return;
  sqFeature f;
  if (!track_feature(m, w, c, &f)) return;
  double N = pp->Kn * (pp->d_ref - gap(m, c, &f)), sigma = c->ft >= 0.0 ? 1.0 : -1.0;
  /* T = -Ks (s - s0) = sigma mu N (1 - 1e-9): just inside the cap */
  c->anchor = f.arc + sigma * pp->mu * N * (1.0 - 1e-9) / pp->Ks;
}

int sq__contact_modes_differ(const sqContact *a, int na, const sqContact *b, int nb) {
  if (na != nb) return 1;
  for (int i = 0; i < na; i++) {
    if (a[i].a != b[i].a || a[i].b != b[i].b || a[i].node != b[i].node || a[i].dup != b[i].dup ||
        a[i].active != b[i].active || a[i].slipping != b[i].slipping)
      return 1;
    if (a[i].slipping && (a[i].ft >= 0.0) != (b[i].ft >= 0.0)) return 1;
  }
  return 0;
}

static int key_cmp(const sqContact *x, const sqContact *y) {
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  if (x->b != y->b) return x->b < y->b ? -1 : 1;
  return (x->node > y->node) - (x->node < y->node);
}

int sq__contact_unlocated(const sqContact *old, int na, const sqContact *now, int n) {
  int count = 0;
  for (int i = 0, j = 0; j < n; j++) {
    const sqContact *c = &now[j];
    while (i < na && key_cmp(&old[i], c) < 0) i++;
    const sqContact *o = i < na && key_cmp(&old[i], c) == 0 ? &old[i] : NULL;
    if (o ? o->active != c->active || (c->active && o->slipping != c->slipping) : c->active)
      count++;
  }
  return count;
}
