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

static void backward(const sqBodyModel *bm, const double *om, const double *fx, const double *fy,
                     const double *T, const double *cs, const double *sn, double *work,
                     double A[3], double B[2]) {
  if (bm->rigid) {
    rigid_backward(bm, om, fx, fy, T, cs, sn, work, A, B);
    return;
  }
  int n = bm->n;
  double A00 = 0.0, A01 = 0.0, A11 = 0.0, B0 = 0.0, B1 = 0.0;
  for (int j = n - 1; j >= 0; j--) {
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
    B0 += vx * g - w2 * (m * h * ex + ds * Aex) - fx[j];
    B1 += vy * g - w2 * (m * h * ey + ds * Aey) - fy[j];
    A00 += m - vx * vx / D;
    A01 -= vx * vy / D;
    A11 += m - vy * vy / D;
  }
  A[0] = A00;
  A[1] = A01;
  A[2] = A11;
  B[0] = B0;
  B[1] = B1;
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
  for (int j = 0; j < bm->n; j++) {
    const double *s = work + 4 * j;
    double al = s[3] - (s[1] * ax + s[2] * ay) / s[0];
    if (!isfinite(al)) return 1;
    acc[j] = al;
    double w2 = om ? om[j] * om[j] : 0.0;
    ax += bm->ds[j] * (-al * sn[j] - w2 * cs[j]);
    ay += bm->ds[j] * (al * cs[j] - w2 * sn[j]);
  }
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
