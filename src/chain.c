/*
 * chain.c: a chain's accelerations in O(n), the articulated-body recursion
 * of a planar chain with a prescribed base (after Featherstone), in place
 * of assembling M(phi) and factorising it: 2x2 algebra per segment, no
 * matrix, no allocation.
 *
 * Let P_k be the force that segment k-1 (or the base) exerts on segment k
 * at node k-1.  It is affine in that node's acceleration a: P_k = A_k a +
 * B_k, A_k a symmetric 2x2.  For segment k with h = ds/2, e = (cos, sin)
 * phi, n = (-sin, cos) phi, J = I + m h^2 (inertia about the proximal node),
 * F the applied force and T the applied moment about the proximal node
 * (point forces, springs, dampers):
 *   moment about node k-1:  J alpha + m h n.a = T - ds n.P_{k+1}
 *   force:                  P_k = m a_c + P_{k+1} - F,  a_c = a + h (alpha n - w^2 e)
 *   node k:                 a' = a + ds (alpha n - w^2 e)
 * Backward, tip to base, from A = B = 0:
 *   D = J + ds^2 n.A n,  v = m h n + ds A n,  g = (T - ds n.B + ds^2 w^2 n.A e) / D
 *   A <- m I + A - v v^T / D,  B <- B + v g - w^2 (m h e + ds A e) - F
 * Forward, base to tip, from a = p0'':  alpha = g - v.a / D,  a <- a + ds (alpha n - w^2 e).
 * These are Lagrange's equations M phi'' = Q of docs/model.md, solved
 * without M; tests/test_dynamics.c checks them against that dense form.
 *
 * A rigid body (sqBodyDef.rigid) is one link: its segments' masses, moments
 * about node 0 and forces summed into one segment of mass m, centre of mass
 * r_c from node 0 and inertia J about node 0, for which the same formulas
 * hold with m h n -> m k x r_c, m h e -> m r_c and J = J_0:
 *   D = J_0, v = m k x r_c, g = T_0 / D, A = m I - v v^T / D,
 *   B = v g - w^2 m r_c - F,   alpha = g - v.a / D for every segment.
 * Its terms sit in segment 0's place of the work.
 */
#include "chain.h"

#include <math.h>

/* The backward pass, tip to base, with the moments T[0..n-1] given: the
 * per-segment terms into work (4 n values) and the base's articulated
 * inertia A (A00, A01, A11) and bias B: the base exerts A a + B on segment 0
 * when node 0 accelerates at a. */
static void rigid_backward(const sqBodyModel *bm, const double *om, const double *fx,
                           const double *fy, const double *T, const double *cs, const double *sn,
                           double *work, double A[3], double B[2]) {
  double px = 0.0, py = 0.0, m = 0.0, mx = 0.0, my = 0.0, J = 0.0, Fx = 0.0, Fy = 0.0, T0 = 0.0;
  for (int j = 0; j < bm->n; j++) {
    double h = 0.5 * bm->ds[j], rx = px + h * cs[j], ry = py + h * sn[j];
    m += bm->mass[j];
    mx += bm->mass[j] * rx;
    my += bm->mass[j] * ry;
    J += bm->icm[j] + bm->mass[j] * (rx * rx + ry * ry);
    Fx += fx[j];
    Fy += fy[j];
    T0 += T[j] + px * fy[j] - py * fx[j]; /* about node 0 */
    px += bm->ds[j] * cs[j];
    py += bm->ds[j] * sn[j];
  }
  double w2 = om ? om[0] * om[0] : 0.0, vx = -my, vy = mx, g = T0 / J;
  work[0] = J;
  work[1] = vx;
  work[2] = vy;
  work[3] = g;
  A[0] = m - vx * vx / J;
  A[1] = -vx * vy / J;
  A[2] = m - vy * vy / J;
  B[0] = vx * g - w2 * mx - Fx;
  B[1] = vy * g - w2 * my - Fy;
}

/* The articulated inertia A (A00, A01, A11) and bias B of the part of a
 * chain beyond the segment being added, carried tip to base. */
typedef struct {
  double A00, A01, A11, B0, B1;
} Articulated;

/* Segment j of the backward pass: its terms into work[4 j..], r from the
 * segments beyond it to the segments from j on. */
static inline void backward_segment(const sqBodyModel *bm, int j, const double *om,
                                    const double *fx, const double *fy, const double *T,
                                    const double *cs, const double *sn, double *work,
                                    Articulated *r) {
  double A00 = r->A00, A01 = r->A01, A11 = r->A11, B0 = r->B0, B1 = r->B1;
  double ex = cs[j], ey = sn[j], nx = -ey, ny = ex;
  double m = bm->mass[j], ds = bm->ds[j], h = 0.5 * ds, w2 = om ? om[j] * om[j] : 0.0;
  double Anx = A00 * nx + A01 * ny, Any = A01 * nx + A11 * ny;
  double Aex = A00 * ex + A01 * ey, Aey = A01 * ex + A11 * ey;
  double D = bm->icm[j] + m * h * h + ds * ds * (nx * Anx + ny * Any);
  double vx = m * h * nx + ds * Anx, vy = m * h * ny + ds * Any;
  double g = (T[j] - ds * (nx * B0 + ny * B1) + ds * ds * w2 * (nx * Aex + ny * Aey)) / D;
  double *s = work + 4 * j;
  s[0] = D;
  s[1] = vx;
  s[2] = vy;
  s[3] = g;
  r->B0 = B0 + (vx * g - w2 * (m * h * ex + ds * Aex) - fx[j]);
  r->B1 = B1 + (vy * g - w2 * (m * h * ey + ds * Aey) - fy[j]);
  r->A00 = A00 + (m - vx * vx / D);
  r->A01 = A01 - vx * vy / D;
  r->A11 = A11 + (m - vy * vy / D);
}

static void articulated_out(const Articulated *r, double A[3], double B[2]) {
  A[0] = r->A00;
  A[1] = r->A01;
  A[2] = r->A11;
  B[0] = r->B0;
  B[1] = r->B1;
}

static void backward(const sqBodyModel *bm, const double *om, const double *fx, const double *fy,
                     const double *T, const double *cs, const double *sn, double *work,
                     double A[3], double B[2]) {
  if (bm->rigid) {
    rigid_backward(bm, om, fx, fy, T, cs, sn, work, A, B);
    return;
  }
  Articulated r = {0.0, 0.0, 0.0, 0.0, 0.0};
  for (int j = bm->n - 1; j >= 0; j--) backward_segment(bm, j, om, fx, fy, T, cs, sn, work, &r);
  articulated_out(&r, A, B);
}

/* Segment j of the forward pass: its angular acceleration into acc[j] and
 * (ax, ay) from node j's acceleration to node j+1's.  Returns 1 if it is
 * not finite. */
static inline int forward_segment(const sqBodyModel *bm, int j, const double *om,
                                  const double *cs, const double *sn, const double *work,
                                  double *ax, double *ay, double *acc) {
  const double *s = work + 4 * j;
  double al = s[3] - (s[1] * *ax + s[2] * *ay) / s[0];
  if (!isfinite(al)) return 1;
  acc[j] = al;
  double w2 = om ? om[j] * om[j] : 0.0;
  *ax += bm->ds[j] * (-al * sn[j] - w2 * cs[j]);
  *ay += bm->ds[j] * (al * cs[j] - w2 * sn[j]);
  return 0;
}

/* The forward pass, base to tip, from node 0's acceleration (a0x, a0y). */
static int forward(const sqBodyModel *bm, const double *om, const double *cs, const double *sn,
                   double a0x, double a0y, const double *work, double *acc) {
  if (bm->rigid) {
    double al = work[3] - (work[1] * a0x + work[2] * a0y) / work[0];
    if (!isfinite(al)) return 1;
    for (int j = 0; j < bm->n; j++) acc[j] = al;
    return 0;
  }
  double ax = a0x, ay = a0y;
  for (int j = 0; j < bm->n; j++)
    if (forward_segment(bm, j, om, cs, sn, work, &ax, &ay, acc)) return 1;
  return 0;
}

/* The moments about each segment's proximal node: point forces, the spring
 * of joint j (own), of joint j+1 (reaction), the damper; into T. */
static void moments(const sqBodyModel *bm, const double *ang, const double *om, const sqScratch *w,
                    double *T) {
  int n = bm->n, g0 = bm->seg0;
  for (int j = 0; j < n; j++) {
    double mom = w->tau[g0 + j] - bm->k[j] * (ang[j] - (j > 0 ? ang[j - 1] : bm->rest0));
    if (j + 1 < n) mom += bm->k[j + 1] * (ang[j + 1] - ang[j]);
    T[j] = mom - bm->c[j] * om[j];
  }
}

void sq__chain_backward(const sqBodyModel *bm, const double *ang, const double *om, sqScratch *w,
                        double A[3], double B[2]) {
  int g0 = bm->seg0;
  moments(bm, ang, om, w, w->q);
  backward(bm, om, w->fx + g0, w->fy + g0, w->q, w->cs + g0, w->sn + g0, w->M + 4 * g0, A, B);
}

int sq__chain_forward(const sqBodyModel *bm, const double *om, const sqScratch *w, double a0x,
                      double a0y, double *acc) {
  int g0 = bm->seg0;
  return forward(bm, om, w->cs + g0, w->sn + g0, a0x, a0y, w->M + 4 * g0, acc);
}

int sq__chain_accelerations(const sqBodyModel *bm, double t, const double *ang, const double *om,
                            sqScratch *w, double *acc) {
  double A[3], B[2], p[2], v[2], a[2];
  sq__chain_backward(bm, ang, om, w, A, B);
  sq__path_eval(&bm->path, t, p, v, a);
  return sq__chain_forward(bm, om, w, a[0], a[1], acc);
}

int sq__chain_accelerations2(const sqBodyModel *b0, const sqBodyModel *b1, double t,
                             const double *ang0, const double *om0, const double *ang1,
                             const double *om1, sqScratch *w, double *acc0, double *acc1) {
  if (b0->rigid || b1->rigid)
    return sq__chain_accelerations(b0, t, ang0, om0, w, acc0) ||
           sq__chain_accelerations(b1, t, ang1, om1, w, acc1);
  /* the same operations as one chain at a time, in the same order for
   * each chain, so the same bits; the two recursions are independent
   * chains of dependent divisions, which the processor overlaps */
  const int g0 = b0->seg0, g1 = b1->seg0;
  const double *cs0 = w->cs + g0, *sn0 = w->sn + g0, *cs1 = w->cs + g1, *sn1 = w->sn + g1;
  double *T0 = w->q, *T1 = w->q + w->max_n, *work0 = w->M + 4 * g0, *work1 = w->M + 4 * g1;
  moments(b0, ang0, om0, w, T0);
  moments(b1, ang1, om1, w, T1);
  Articulated r0 = {0.0, 0.0, 0.0, 0.0, 0.0}, r1 = r0;
  int i0 = b0->n - 1, i1 = b1->n - 1;
  for (; i0 > i1; i0--)
    backward_segment(b0, i0, om0, w->fx + g0, w->fy + g0, T0, cs0, sn0, work0, &r0);
  for (; i1 > i0; i1--)
    backward_segment(b1, i1, om1, w->fx + g1, w->fy + g1, T1, cs1, sn1, work1, &r1);
  for (; i0 >= 0; i0--, i1--) {
    backward_segment(b0, i0, om0, w->fx + g0, w->fy + g0, T0, cs0, sn0, work0, &r0);
    backward_segment(b1, i1, om1, w->fx + g1, w->fy + g1, T1, cs1, sn1, work1, &r1);
  }
  double p[2], v[2], a0[2], a1[2];
  sq__path_eval(&b0->path, t, p, v, a0);
  sq__path_eval(&b1->path, t, p, v, a1);
  int n = b0->n < b1->n ? b0->n : b1->n, j = 0;
  for (; j < n; j++)
    if (forward_segment(b0, j, om0, cs0, sn0, work0, &a0[0], &a0[1], acc0) ||
        forward_segment(b1, j, om1, cs1, sn1, work1, &a1[0], &a1[1], acc1))
      return 1;
  for (int k = j; k < b0->n; k++)
    if (forward_segment(b0, k, om0, cs0, sn0, work0, &a0[0], &a0[1], acc0)) return 1;
  for (int k = j; k < b1->n; k++)
    if (forward_segment(b1, k, om1, cs1, sn1, work1, &a1[0], &a1[1], acc1)) return 1;
  return 0;
}

double sq__inverse_mass(const sqBodyModel *bm, int j, double r, double ux, double uy,
                        sqScratch *w) {
  int n = bm->n, g0 = bm->seg0;
  /* a unit force at r on segment j, at rest, the base still: acc = M^-1 q */
  double *T = w->q, *fx = w->acc, *fy = w->acc + n, *q = w->acc + 2 * n, *acc = w->acc + 3 * n;
  for (int k = 0; k < n; k++) {
    double nu = -w->sn[g0 + k] * ux + w->cs[g0 + k] * uy; /* n_k . u */
    fx[k] = k == j ? ux : 0.0;
    fy[k] = k == j ? uy : 0.0;
    T[k] = k == j ? r * nu : 0.0;
    q[k] = k < j ? bm->ds[k] * nu : k == j ? r * nu : 0.0;
  }
  double A[3], B[2], *work = w->M + 4 * g0;
  backward(bm, NULL, fx, fy, T, w->cs + g0, w->sn + g0, work, A, B);
  if (forward(bm, NULL, w->cs + g0, w->sn + g0, 0.0, 0.0, work, acc) != 0) return 0.0;
  double v = 0.0;
  for (int k = 0; k < n; k++) v += q[k] * acc[k];
  return v;
}

void sq__chain_response_backward(const sqBodyModel *bm, const double *fx, const double *fy,
                                 const double *T, const sqScratch *w, double *work, double A[3],
                                 double B[2]) {
  int g0 = bm->seg0;
  backward(bm, NULL, fx, fy, T, w->cs + g0, w->sn + g0, work, A, B);
}

int sq__chain_response_forward(const sqBodyModel *bm, const sqScratch *w, const double *work,
                               double a0x, double a0y, double *alpha) {
  int g0 = bm->seg0;
  return forward(bm, NULL, w->cs + g0, w->sn + g0, a0x, a0y, work, alpha);
}
