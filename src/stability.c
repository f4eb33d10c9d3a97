/*
 * stability.c: a bound on the highest natural frequency of the linearised
 * system at a state, for RK4's stability check (docs/model.md#stability).
 *
 * Linearised about the state, M q'' = -(K_s + K_c) q with K_s the springs
 * and K_c = sum_i k_i q_i q_i^T the contacts: per active contact a normal
 * term (k = K_n along the contact normal) and, while it sticks, a
 * tangential one (k = K_s along the opposing body).  Then
 *   w^2 <= lambda_max(M^-1 K_s) + lambda_max(M^-1 K_c),
 * the first bounded by the largest spring frequency of a body, the second
 * equal to the largest eigenvalue of the Gram matrix G_ij = sqrt(k_i k_j)
 * q_i^T M^-1 q_j, which Gershgorin's theorem bounds by its largest absolute
 * row sum.  q_i^T M^-1 q_j is the relative acceleration along contact i's
 * direction when a unit pair of forces acts at contact j on the system at
 * rest: one O(n) articulated-body pass per contact (chain.c), over the
 * bodies coupled to it.
 *
 * Bodies are coupled by active contacts between movable bodies and by a
 * carrier with a free coordinate; a body moved only by its path (a floor,
 * a held carrier's riders' base) couples nothing.  Each coupled group is
 * bounded on its own, so N independent scale-pillar pairs give the bound of
 * one, and within a group two contacts far apart on a heavy carrier add
 * only their small coupling term to each other's row, not their whole
 * stiffness as a plain sum of the K_n / m_eff would.  Unlike a few power
 * or Lanczos iterations (which approach lambda_max from below) this is a
 * bound, so the check never passes a step it should refuse.
 */
#include "contact.h"
#include "chain.h"
#include "observe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One rank-one stiffness term: +u on a point of body A, -u on a point of B. */
typedef struct {
  int body[2];
  int seg[2];     /* segment (0-based) the point is on; -1: body's node 0 */
  double r[2];    /* distance from that segment's proximal node (mm) */
  double ux, uy;
  double k;       /* N/mm */
  int group;
  double row;     /* Gershgorin row sum */
} Term;

/* Per-evaluation work, grown as needed and kept in the scratch. */
typedef struct {
  int nterms, capterms;
  Term *terms;
  int *parent;    /* union-find over bodies, then carriers */
  int *stamp;     /* per body: the load whose response its alpha holds, or -1 */
  double *alpha;  /* per segment: angular acceleration response */
  double *work0;  /* per segment: 4 values, the unloaded backward pass */
  double *S;      /* per carrier: 3 values, M I + sum A_i of its riders */
  double *ac;     /* per carrier: 2 values, its acceleration response */
  int *cstamp;    /* per carrier: the load its ac belongs to */
  double *fx, *fy, *T; /* one chain's loads (max_n) */
} Work;

static int find(int *p, int i) {
  while (p[i] != i) {
    p[i] = p[p[i]];
    i = p[i];
  }
  return i;
}

static void unite(int *p, int a, int b) {
  a = find(p, a);
  b = find(p, b);
  if (a != b) p[a < b ? b : a] = a < b ? a : b;
}

/* A carrier with a coordinate free now. */
static int carrier_free(const sqModel *m, int c, double t) {
  const sqCarrierModel *cm = &m->carriers[c];
  return (cm->free[0] || cm->free[1]) && t >= cm->release;
}

/* The union-find node of a body: its free carrier's, or its own; -1 if the
 * body moves only on a path (kinematic, not on a free carrier). */
static int coupling_node(const sqModel *m, int b, double t) {
  const sqBodyModel *bm = &m->bodies[b];
  if (bm->carrier >= 0 && carrier_free(m, bm->carrier, t)) return m->body_count + bm->carrier;
  return bm->kinematic ? -1 : b;
}

static void work_free(Work *k) {
  free(k->terms);
  free(k->parent);
  free(k->alpha);
}

static int work_init(Work *k, const sqModel *m) {
  memset(k, 0, sizeof *k);
  int nb = m->body_count, nc = m->carrier_count, ns = m->total_segments, n = m->max_n > 0 ? m->max_n : 1;
  k->parent = malloc(sizeof(int) * (size_t)(2 * nb + 2 * nc + 1));
  k->alpha = malloc(sizeof(double) * (size_t)(5 * ns + 5 * nc + 3 * n + 1));
  if (!k->parent || !k->alpha) return -1;
  k->stamp = k->parent + nb + nc;
  k->cstamp = k->stamp + nb;
  k->work0 = k->alpha + ns;
  k->S = k->work0 + 4 * ns;
  k->ac = k->S + 3 * nc;
  k->fx = k->ac + 2 * nc;
  k->fy = k->fx + n;
  k->T = k->fy + n;
  return 0;
}

static int add_term(Work *k, const Term *t) {
  if (k->nterms == k->capterms) {
    int cap = k->capterms ? 2 * k->capterms : 32;
    Term *v = realloc(k->terms, sizeof(Term) * (size_t)cap);
    if (!v) return -1;
    k->terms = v;
    k->capterms = cap;
  }
  k->terms[k->nterms++] = *t;
  return 0;
}

/* The terms of the active contacts at the configuration in w. */
static int collect(const sqModel *m, const sqState *s, const sqScratch *w, Work *k) {
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active || !(c->fn > 0.0)) continue;
    const sqBodyModel *ba = &m->bodies[c->a], *bb = &m->bodies[c->b];
    int ka = ba->node0 + c->node;
    sqFeature f;
    if (!sq__find_feature(bb, w, c->seg, w->nx[ka], w->ny[ka], m->end_caps, m->joint_radius, &f))
      continue;
    double nx, ny;
    sq__side_distance(&f, c->side, &nx, &ny);
    const sqPairParams *pp = sq__pair(m, c->a, c->b);
    Term t;
    t.body[0] = c->a;
    t.seg[0] = c->node > 0 ? c->node - 1 : -1;
    t.r[0] = c->node > 0 ? ba->ds[c->node - 1] : 0.0;
    t.body[1] = c->b;
    t.seg[1] = f.seg;
    t.r[1] = f.kind == SQ_FEAT_ROUNDING ? 0.0 : f.s; /* a rounding: at its joint node */
    t.row = 0.0;
    int na = coupling_node(m, c->a, s->t), nb = coupling_node(m, c->b, s->t);
    if (na < 0 && nb < 0) continue; /* nothing here can move */
    t.group = na >= 0 ? na : nb;
    if (na >= 0 && nb >= 0) unite(k->parent, na, nb);
    t.ux = nx;
    t.uy = ny;
    t.k = pp->Kn;
    if (add_term(k, &t) != 0) return -1;
    if (!c->slipping && pp->Ks > 0.0) {
      t.ux = f.tx;
      t.uy = f.ty;
      t.k = pp->Ks;
      if (add_term(k, &t) != 0) return -1;
    }
  }
  return 0;
}

/* Acceleration (response) of point (seg, r) of body b, whose base moves at
 * a0: a0 + sum_{j<seg} ds_j alpha_j n_j + r alpha_seg n_seg. */
static void point_acc(const sqBodyModel *bm, const sqScratch *w, const double *alpha, int seg,
                      double r, const double a0[2], double out[2]) {
  out[0] = a0[0];
  out[1] = a0[1];
  if (!alpha) return;
  for (int j = 0; j <= seg; j++) {
    double len = j < seg ? bm->ds[j] : r, al = alpha[bm->seg0 + j];
    out[0] -= len * al * w->sn[bm->seg0 + j];
    out[1] += len * al * w->cs[bm->seg0 + j];
  }
}

/* The loads that reach carriers directly, for one unit load. */
typedef struct {
  int n, c[SQ_MAX_CARRIERS];
  double f[SQ_MAX_CARRIERS][2];
} Touched;

/* Add force (fx, fy) of load j on carrier c. */
static void touch(Work *k, Touched *tc, int j, int c, double fx, double fy) {
  if (k->cstamp[c] != j) {
    k->cstamp[c] = j;
    tc->c[tc->n] = c;
    tc->f[tc->n][0] = tc->f[tc->n][1] = 0.0;
    tc->n++;
  }
  for (int i = 0; i < tc->n; i++)
    if (tc->c[i] == c) {
      tc->f[i][0] += fx;
      tc->f[i][1] += fy;
    }
}

/* The response at every term of load j's group to load j. */
static void respond(const sqModel *m, const sqState *s, sqScratch *w, Work *k, int j) {
  const Term *L = &k->terms[j];
  Touched tc;
  tc.n = 0;
  /* the two loaded points: each on a chain's segment, or straight to a carrier */
  for (int e = 0; e < 2; e++) {
    int b = L->body[e];
    const sqBodyModel *bm = &m->bodies[b];
    double ux = e ? -L->ux : L->ux, uy = e ? -L->uy : L->uy;
    int c = bm->carrier >= 0 && carrier_free(m, bm->carrier, s->t) ? bm->carrier : -1;
    if (bm->kinematic || L->seg[e] < 0) {
      if (c >= 0) touch(k, &tc, j, c, ux, uy); /* else carried by a path */
      continue;
    }
    int n = bm->n, g0 = bm->seg0, sg = L->seg[e];
    for (int i = 0; i < n; i++) k->fx[i] = k->fy[i] = k->T[i] = 0.0;
    k->fx[sg] = ux;
    k->fy[sg] = uy;
    k->T[sg] = L->r[e] * (-w->sn[g0 + sg] * ux + w->cs[g0 + sg] * uy);
    double A[3], B[2];
    sq__chain_response_backward(bm, k->fx, k->fy, k->T, w, k->work0 + 4 * g0, A, B);
    if (c >= 0) {
      touch(k, &tc, j, c, -B[0], -B[1]);
    } else { /* on a path: its base does not move */
      sq__chain_response_forward(bm, w, k->work0 + 4 * g0, 0.0, 0.0, k->alpha + g0);
      k->stamp[b] = j;
      for (int i = 0; i < n; i++) k->work0[4 * (g0 + i) + 3] = 0.0; /* unloaded again */
    }
  }
  /* the touched carriers: their acceleration, then every rider's */
  for (int i = 0; i < tc.n; i++) {
    int c = tc.c[i];
    const sqCarrierModel *cm = &m->carriers[c];
    double *a = k->ac + 2 * c;
    a[0] = a[1] = 0.0; /* a prescribed coordinate does not respond */
    sq__carrier_solve(cm->free[0], cm->free[1], k->S + 3 * c, tc.f[i], a);
    for (int r = 0; r < cm->nriders; r++) {
      int b = cm->riders[r];
      const sqBodyModel *bm = &m->bodies[b];
      k->stamp[b] = j;
      if (bm->kinematic) continue;
      sq__chain_response_forward(bm, w, k->work0 + 4 * bm->seg0, a[0], a[1], k->alpha + bm->seg0);
      for (int q = 0; q < bm->n; q++) k->work0[4 * (bm->seg0 + q) + 3] = 0.0;
    }
  }
  /* the relative acceleration along every term of the group */
  int gj = find(k->parent, L->group);
  double kj = L->k;
  for (int i = 0; i < k->nterms; i++) {
    Term *t = &k->terms[i];
    if (find(k->parent, t->group) != gj) continue;
    double acc[2][2];
    for (int e = 0; e < 2; e++) {
      int b = t->body[e];
      const sqBodyModel *bm = &m->bodies[b];
      double a0[2] = {0.0, 0.0};
      int live = k->stamp[b] == j;
      if (live && bm->carrier >= 0 && carrier_free(m, bm->carrier, s->t) &&
          k->cstamp[bm->carrier] == j) {
        a0[0] = k->ac[2 * bm->carrier];
        a0[1] = k->ac[2 * bm->carrier + 1];
      }
      if (!live) {
        acc[e][0] = acc[e][1] = 0.0;
      } else if (bm->kinematic || t->seg[e] < 0) {
        acc[e][0] = a0[0];
        acc[e][1] = a0[1];
      } else {
        point_acc(bm, w, k->alpha, t->seg[e], t->r[e], a0, acc[e]);
      }
    }
    double g = t->ux * (acc[0][0] - acc[1][0]) + t->uy * (acc[0][1] - acc[1][1]);
    t->row += sqrt(t->k * kj) * fabs(g);
  }
}

double sq__omega_bound(const sqModel *m, const sqState *s, sqScratch *w) {
  int nb = m->body_count, nc = m->carrier_count;
  sq__nodes(m, s->t, s->y, w);
  Work k;
  double w2max = 0.0;
  if (work_init(&k, m) != 0) {
    work_free(&k);
    return INFINITY; /* no room to bound it: refuse every step rather than guess */
  }
  for (int i = 0; i < nb + nc; i++) k.parent[i] = i;
  for (int b = 0; b < nb; b++) {
    int node = coupling_node(m, b, s->t);
    if (node >= nb) unite(k.parent, b, node);
    k.stamp[b] = -1;
  }
  for (int c = 0; c < nc; c++) k.cstamp[c] = -1;
  if (collect(m, s, w, &k) != 0) {
    work_free(&k);
    return INFINITY;
  }
  /* the unloaded backward pass of every chain (its D and v; g = 0), and
   * each free carrier's articulated inertia */
  for (int c = 0; c < nc; c++) {
    const sqCarrierModel *cm = &m->carriers[c];
    k.S[3 * c] = k.S[3 * c + 2] = cm->mass;
    k.S[3 * c + 1] = 0.0;
  }
  for (int b = 0; b < nb; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    for (int i = 0; i < bm->n; i++) k.fx[i] = k.fy[i] = k.T[i] = 0.0;
    double A[3], B[2];
    sq__chain_response_backward(bm, k.fx, k.fy, k.T, w, k.work0 + 4 * bm->seg0, A, B);
    if (bm->carrier >= 0) {
      k.S[3 * bm->carrier] += A[0];
      k.S[3 * bm->carrier + 1] += A[1];
      k.S[3 * bm->carrier + 2] += A[2];
    }
  }
  for (int j = 0; j < k.nterms; j++) respond(m, s, w, &k, j);
  /* per group: its springs' highest frequency plus its contacts' bound */
  double *gw = calloc((size_t)(nb + nc), sizeof(double));
  if (!gw) {
    work_free(&k);
    return INFINITY;
  }
  for (int b = 0; b < nb; b++) {
    int node = coupling_node(m, b, s->t);
    double o2 = m->bodies[b].omega_max * m->bodies[b].omega_max;
    if (o2 > w2max) w2max = o2; /* a body alone */
    if (node >= 0) {
      int g = find(k.parent, node);
      if (o2 > gw[g]) gw[g] = o2;
    }
  }
  double *gc = gw; /* reuse: add each group's largest row to its springs */
  double *rowmax = calloc((size_t)(nb + nc), sizeof(double));
  if (!rowmax) {
    free(gw);
    work_free(&k);
    return INFINITY;
  }
  for (int i = 0; i < k.nterms; i++) {
    int g = find(k.parent, k.terms[i].group);
    if (k.terms[i].row > rowmax[g]) rowmax[g] = k.terms[i].row;
  }
  for (int g = 0; g < nb + nc; g++)
    if (gc[g] + rowmax[g] > w2max) w2max = gc[g] + rowmax[g];
  free(rowmax);
  free(gw);
  work_free(&k);
  return sqrt(w2max);
}
