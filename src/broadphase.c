/*
 * broadphase.c: which bodies may touch.  Every body's box, inflated by the
 * tracking band and its largest contact radius, is sorted along x
 * (insertion sort from the last order: nearly linear, since the order
 * changes little between steps) and swept, so the cost grows with the number of overlapping pairs, not with the
 * square of the number of bodies.  Bodies of one group, and two kinematic
 * bodies, never touch.
 */
#include "contact.h"

#include <stdlib.h>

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

sqStatus sq__broadphase(const sqModel *m, sqState *s, const sqScratch *w) {
  double band = m->band;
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
    double reach = band + bm->hr_max; /* surface geometry: the capsules reach further */
    box[0] -= reach;
    box[1] -= reach;
    box[2] += reach;
    box[3] += reach;
  }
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
  return SQ_OK;
}
