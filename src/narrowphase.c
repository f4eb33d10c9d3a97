/*
 * narrowphase.c: which feature of a body lies under a node, and how far.
 *
 * The closest feature is found by walking from the remembered segment to
 * its neighbours, so a contact whose foot moves onto the next segment
 * continues without a jump.  On the convex side of a joint the node may
 * lie beyond both segments' ends: it then touches the joint itself, with
 * the normal along the line from the joint to the node.  A foot beyond a
 * body's end means the node has slid off; with end caps a contact already
 * made carries on around the end node as a rounded end of radius d_ref,
 * so its force fades instead of vanishing in one step (contact.c decides
 * that no contact starts there).
 */
#include "contact.h"

#include <math.h>

static void segment_feature(const sqBodyModel *bm, const sqScratch *w, int j, double s, double px,
                            double py, sqFeature *f) {
  int g = bm->seg0 + j, k = bm->node0 + j;
  double c = w->cs[g], sn = w->sn[g];
  if (s < 0.0) s = 0.0;
  if (s > bm->ds[j]) s = bm->ds[j];
  f->seg = j;
  f->wedge = 0;
  f->cap = 0;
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
}

/* Point contact with q: the normal runs from q to the node (or along
 * (fx, fy) if they coincide), the tangent is normal to it, oriented along
 * the body's direction (bx, by). */
static void point_contact(sqFeature *f, double qx, double qy, double px, double py, double fx,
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
                          sqFeature *f) {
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
  f->arc = bm->arc0[J];
  point_contact(f, qx, qy, px, py, -ty, tx, tx, ty);
  /* the wedge lies on the convex side: which side of segment J is that? */
  f->conv = (dx * (-w->sn[g0] - w->sn[g1]) + dy * (w->cs[g0] + w->cs[g1])) >= 0.0 ? 1.0 : -1.0;
}

/* The node lies beyond the base (end = 0) or the free end (end = 1) of the
 * body: a rounded end cap of radius d_ref, i.e. point contact with the end
 * node (docs/model.md#end-caps). */
static void cap_feature(const sqBodyModel *bm, const sqScratch *w, int end, double px, double py,
                        sqFeature *f) {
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

int sq__find_feature(const sqBodyModel *bm, const sqScratch *w, int hint, double px, double py,
                     int caps, sqFeature *f) {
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
