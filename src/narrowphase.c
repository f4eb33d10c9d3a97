/*
 * narrowphase.c: which feature of a body lies under a node, and how far;
 * and whether two segments cross.
 *
 * For contact a body's centre line is a G1 curve: its segments' straight
 * parts joined at every joint by an arc tangent to both (a rounded joint,
 * docs/model.md#rounded-joints), so the distance of a node and its normal
 * are continuous as the node slides over a joint, on either side.  The arc
 * of joint J has radius R = r + h_J (r = contact.joint_radius_mm; h_J the
 * body's contact radius there, 0 on centre lines, so in surface geometry
 * the capsules' inner corners keep the rounding r); its tangent points lie
 * L = R tan(|a|/2) from the joint node along each segment (a: the turning
 * angle), L at most half the shorter segment.  R = 0 is the sharp joint:
 * a node on its convex side, beyond both segments' ends, touches the joint
 * node itself.
 *
 * The feature is found by walking from the remembered segment to its
 * neighbours, so a contact whose foot moves onto the next segment
 * continues without a jump.  A foot beyond a body's end means the node has
 * slid off; with end caps a contact carries on around the end node (a
 * rounded end), so its force fades instead of vanishing in one step
 * (contact.c decides when a contact may start there).
 */
#include "contact.h"

#include <math.h>

/* The contact radius of bm along segment j at local s (linear between its
 * nodes' values). */
static double radius_at(const sqBodyModel *bm, int j, double s) {
  double l = s / bm->ds[j];
  return (1.0 - l) * bm->hr[j] + l * bm->hr[j + 1];
}

static double local_s(const sqBodyModel *bm, const sqScratch *w, int j, double px, double py) {
  int g = bm->seg0 + j, k = bm->node0 + j;
  return (px - w->nx[k]) * w->cs[g] + (py - w->ny[k]) * w->sn[g];
}

static void segment_feature(const sqBodyModel *bm, const sqScratch *w, int j, double s, double px,
                            double py, sqFeature *f) {
  int g = bm->seg0 + j, k = bm->node0 + j;
  double c = w->cs[g], sn = w->sn[g];
  if (s < 0.0) s = 0.0;
  if (s > bm->ds[j]) s = bm->ds[j];
  f->kind = SQ_FEAT_SEGMENT;
  f->seg = j;
  f->s = s;
  f->arc = bm->arc0[j] + s;
  f->qx = w->nx[k] + s * c;
  f->qy = w->ny[k] + s * sn;
  f->tx = c;
  f->ty = sn;
  f->ux = -sn;
  f->uy = c;
  f->d = (px - w->nx[k]) * f->ux + (py - w->ny[k]) * f->uy;
  f->conv = 0.0;
  f->radius = bm->hr_max > 0.0 ? radius_at(bm, j, s) : 0.0;
}

/* The rounding of joint J (1..n-1): tangent length L (0: none, a sharp
 * joint), radius R and turn sense sigma (+1: the chain turns left, the
 * centre lies on the segments' +n side).  tan(|a|/2) = |sin a| / (1 + cos a):
 * no trigonometric call, since the walk asks at every step of every track. */
static double rounding_length(const sqBodyModel *bm, const sqScratch *w, double r, int J,
                              double *R, double *sigma) {
  *R = 0.0;
  *sigma = 1.0;
  if (J <= 0 || J >= bm->n) return 0.0;
  double rad = r + bm->hr[J];
  int g0 = bm->seg0 + J - 1, g1 = bm->seg0 + J;
  double c0 = w->cs[g0], s0 = w->sn[g0], c1 = w->cs[g1], s1 = w->sn[g1];
  double cr = c0 * s1 - s0 * c1;
  *sigma = cr >= 0.0 ? 1.0 : -1.0;
  if (!(rad > 0.0)) return 0.0;
  double h = fabs(cr) / (1.0 + c0 * c1 + s0 * s1);
  if (!(h > 1e-12)) return 0.0;
  double L = rad * h, Lmax = 0.5 * (bm->ds[J - 1] < bm->ds[J] ? bm->ds[J - 1] : bm->ds[J]);
  if (L > Lmax) L = Lmax; /* a short segment: the radius shrinks with it */
  *R = L / h;
  return L;
}

/* The tangent length of joint J's rounding, if the local coordinate s on
 * the adjacent segment may fall short of it (0 otherwise: the node is on
 * the straight part whatever the length).  L = R tan(|a|/2) <= R while the
 * joint turns by at most 90 deg (cos a >= 0), so s >= R needs no more. */
static inline double tangent_length(const sqBodyModel *bm, const sqScratch *w, double r, int J,
                                    double s) {
  if (J <= 0 || J >= bm->n) return 0.0;
  int g0 = bm->seg0 + J - 1, g1 = bm->seg0 + J;
  if (s >= r + bm->hr[J] && w->cs[g0] * w->cs[g1] + w->sn[g0] * w->sn[g1] >= 0.0) return 0.0;
  double R, sigma;
  return rounding_length(bm, w, r, J, &R, &sigma);
}

/* The node faces the rounding of joint J: the closest point on its arc.
 * The normal (ux, uy) is the curve's +n there and d the signed distance
 * along it, as for a segment, so the side logic is the same. */
static void rounding_feature(const sqBodyModel *bm, const sqScratch *w, double r, int J, double px,
                             double py, sqFeature *f) {
  double R, sg;
  double L = rounding_length(bm, w, r, J, &R, &sg);
  int g0 = bm->seg0 + J - 1, g1 = bm->seg0 + J, k = bm->node0 + J;
  double c0 = w->cs[g0], s0 = w->sn[g0], c1 = w->cs[g1], s1 = w->sn[g1];
  /* centre: from the tangent point on segment J-1, R along its normal toward the turn */
  double cx = w->nx[k] - L * c0 - sg * R * s0, cy = w->ny[k] - L * s0 + sg * R * c0;
  double vx = px - cx, vy = py - cy, rho = sqrt(vx * vx + vy * vy);
  double ex, ey; /* unit vector from the centre toward the node */
  if (rho > 1e-15) {
    ex = vx / rho;
    ey = vy / rho;
  } else { /* at the centre: toward the convex side */
    ex = sg * (s0 + s1);
    ey = -sg * (c0 + c1);
    double l = sqrt(ex * ex + ey * ey);
    ex /= l;
    ey /= l;
  }
  f->kind = SQ_FEAT_ROUNDING;
  f->seg = J;
  f->s = 0.0;
  f->qx = cx + R * ex;
  f->qy = cy + R * ey;
  f->ux = -sg * ex; /* the +n side of a left turn is toward its centre */
  f->uy = -sg * ey;
  f->tx = f->uy;
  f->ty = -f->ux;
  f->d = sg * (R - rho);
  f->conv = 0.0;
  f->radius = bm->hr[J];
  /* place on the arc: the angle turned from the tangent point on J-1 */
  double e0x = sg * s0, e0y = -sg * c0; /* from the centre to that tangent point */
  double a = atan2(c0 * s1 - s0 * c1, c0 * c1 + s0 * s1);
  double lam = a != 0.0 ? atan2(e0x * ey - e0y * ex, e0x * ex + e0y * ey) / a : 0.5;
  if (!(lam >= 0.0)) lam = 0.0;
  if (lam > 1.0) lam = 1.0;
  f->lam = lam;
  f->arc = bm->arc0[J] + L * (2.0 * lam - 1.0);
  f->sa = local_s(bm, w, J - 1, f->qx, f->qy);
  f->sb = local_s(bm, w, J, f->qx, f->qy);
  if (f->sa > bm->ds[J - 1]) f->sa = bm->ds[J - 1];
  if (f->sa < 0.0) f->sa = 0.0;
  if (f->sb < 0.0) f->sb = 0.0;
  if (f->sb > bm->ds[J]) f->sb = bm->ds[J];
}

/* The node lies beyond the base (end = 0) or the free end (end = 1) of the
 * body: point contact with the end node, the normal along end node -> node
 * (or along the body if they coincide), the tangent normal to it, oriented
 * along the body (docs/model.md#end-caps). */
static void cap_feature(const sqBodyModel *bm, const sqScratch *w, int end, double px, double py,
                        sqFeature *f) {
  int j = end ? bm->n - 1 : 0, g = bm->seg0 + j, k = bm->node0 + (end ? bm->n : 0);
  double qx = w->nx[k], qy = w->ny[k], dx = px - qx, dy = py - qy, d = sqrt(dx * dx + dy * dy);
  double c = w->cs[g], sn = w->sn[g];
  f->kind = SQ_FEAT_CAP;
  f->seg = j;
  f->s = end ? bm->ds[j] : 0.0;
  f->arc = end ? bm->length : 0.0;
  f->qx = qx;
  f->qy = qy;
  f->ux = d > 0.0 ? dx / d : (end ? c : -c);
  f->uy = d > 0.0 ? dy / d : (end ? sn : -sn);
  f->tx = f->uy;
  f->ty = -f->ux;
  if (f->tx * c + f->ty * sn < 0.0) {
    f->tx = -f->tx;
    f->ty = -f->ty;
  }
  f->d = d;
  /* the geometric side of the end segment's line, for re-entering it */
  f->conv = (dx * -sn + dy * c) >= 0.0 ? 1.0 : -1.0;
  f->radius = bm->hr[end ? bm->n : 0];
}

/* Segment j's straight part is [a_j, b_j], between the tangent points of
 * the roundings at its two ends; a node past b_j and before a_{j+1} faces
 * the rounding of joint j+1. */
int sq__find_feature(const sqBodyModel *bm, const sqScratch *w, int hint, double px, double py,
                     int caps, double r, sqFeature *f) {
  int n = bm->n, j = hint < 0 ? 0 : (hint >= n ? n - 1 : hint);
  for (int guard = 0; guard <= n; guard++) {
    double s = local_s(bm, w, j, px, py), half = 0.5 * bm->ds[j];
    /* a tangent length is at most half the segment: only the nearer end's */
    double a = s < half ? tangent_length(bm, w, r, j, s) : 0.0;
    double b = s > half ? bm->ds[j] - tangent_length(bm, w, r, j + 1, bm->ds[j] - s) : bm->ds[j];
    if (s < a) {
      if (j == 0) {
        if (!caps) return 0;
        cap_feature(bm, w, 0, px, py, f);
        return 1;
      }
      if (local_s(bm, w, j - 1, px, py) <= bm->ds[j - 1] - a) {
        j--;
        continue;
      }
      rounding_feature(bm, w, r, j, px, py, f);
      return 1;
    }
    if (s > b) {
      if (j == n - 1) {
        if (!caps) return 0;
        cap_feature(bm, w, 1, px, py, f);
        return 1;
      }
      if (local_s(bm, w, j + 1, px, py) >= bm->ds[j] - b) {
        j++;
        continue;
      }
      rounding_feature(bm, w, r, j + 1, px, py, f);
      return 1;
    }
    segment_feature(bm, w, j, s, px, py, f);
    return 1;
  }
  segment_feature(bm, w, j, local_s(bm, w, j, px, py), px, py, f);
  return 1;
}

int sq__nearest_segment(const sqBodyModel *bm, const sqScratch *w, double px, double py) {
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

double sq__side_distance(const sqFeature *f, int side, double *nx, double *ny) {
  if (f->kind == SQ_FEAT_CAP) { /* beyond an end the node is outside, whatever its side */
    *nx = f->ux;
    *ny = f->uy;
    return f->d;
  }
  /* a segment or a rounding: signed along the curve's +n, so a node tracked
   * on one side keeps measuring from it past the centre line */
  *nx = side * f->ux;
  *ny = side * f->uy;
  return side * f->d;
}

/* Twice the signed area of (a, b, c): > 0 if c lies left of a -> b. */
static double orient(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

int sq__segments_cross(const sqBodyModel *A, int i, const sqBodyModel *B, int j,
                       const sqScratch *w) {
  int a0 = A->node0 + i, b0 = B->node0 + j;
  double ax0 = w->nx[a0], ay0 = w->ny[a0], ax1 = w->nx[a0 + 1], ay1 = w->ny[a0 + 1];
  double bx0 = w->nx[b0], by0 = w->ny[b0], bx1 = w->nx[b0 + 1], by1 = w->ny[b0 + 1];
  /* boxes first: most pairs are apart */
  if ((ax0 < bx0 && ax0 < bx1 && ax1 < bx0 && ax1 < bx1) ||
      (ax0 > bx0 && ax0 > bx1 && ax1 > bx0 && ax1 > bx1) ||
      (ay0 < by0 && ay0 < by1 && ay1 < by0 && ay1 < by1) ||
      (ay0 > by0 && ay0 > by1 && ay1 > by0 && ay1 > by1))
    return 0;
  double o1 = orient(ax0, ay0, ax1, ay1, bx0, by0), o2 = orient(ax0, ay0, ax1, ay1, bx1, by1);
  double o3 = orient(bx0, by0, bx1, by1, ax0, ay0), o4 = orient(bx0, by0, bx1, by1, ax1, ay1);
  return o1 * o2 < 0.0 && o3 * o4 < 0.0; /* touching at an end is no crossing */
}
