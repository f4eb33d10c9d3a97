#define _POSIX_C_SOURCE 200809L /* stat, S_ISSOCK */
/*
 * scenario_engagement.c: a scale catching on a pillar, from the first video
 * frame (docs/model.md#first-frame; Figs. 4, 5, 7).
 *
 * The pillar is put in static equilibrium under F0 normal to its face at
 * `overlap` below its (deflected) top; the straight scale at theta0 has its
 * tip on that point at the penetration that carries F0; then the scale's
 * base moves along its path.  The floor the pillars stand in is a rigid
 * body at y = 0.  run.replicas puts identical scale-pillar pairs side by
 * side (for cost studies); the time series describes the first pair.
 */
#include "scenario.h"

#include "model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Arc-length point of a chain from its nodes: position and segment normal. */
static void chain_point(const double *nx, const double *ny, const double *ds, int n, double s,
                        double *qx, double *qy, double *ux, double *uy) {
  int j = 0;
  while (j < n - 1 && s > ds[j]) {
    s -= ds[j];
    j++;
  }
  double tx = (nx[j + 1] - nx[j]) / ds[j], ty = (ny[j + 1] - ny[j]) / ds[j];
  *qx = nx[j] + s * tx;
  *qy = ny[j] + s * ty;
  *ux = -ty;
  *uy = tx;
}

/* First frame: the pillar's equilibrium under F0 normal to its face at
 * `overlap` below its (deflected) top.  A fixed point on the load's arc
 * position and direction, each pass a full nonlinear static solve; the
 * pillar's angles go to sc->bent_angles. */
static sqStatus first_frame(const sqRunParams *d, const sqBodyDef *pillar, sqScene *sc, double *qx,
                            double *qy, double *ux, double *uy, char *err, size_t err_sz) {
  int n = pillar->segment_count;
  double ds[SQ_MAX_SEGMENTS], L = 0.0;
  for (int j = 0; j < n; j++) L += (ds[j] = pillar->segments[j].length_mm);
  double s_c = L - d->overlap_mm, fx = d->F0_N, fy = 0.0;
  double nx[SQ_MAX_SEGMENTS + 1], ny[SQ_MAX_SEGMENTS + 1];
  sqStatus st = SQ_OK;
  int converged = 0, have_angles = 0;
  for (int it = 0; it < 60 && !converged; it++) {
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = pillar;
    w.contact.enabled = 0;
    int j = 0;
    double r = s_c;
    while (j < n - 1 && r > ds[j]) {
      r -= ds[j];
      j++;
    }
    sqLoadDef load = {0, j + 1, r, fx, fy, 0.0};
    w.load_count = d->F0_N > 0.0 ? 1 : 0;
    w.loads = &load;
    sqModel *m = NULL;
    sqState *s = NULL;
    if ((st = sq_model_build(&w, &m, err, err_sz)) != SQ_OK) return st;
    if ((st = sq_state_new(m, &s)) == SQ_OK) {
      if (have_angles) sq_state_set_angles(m, s, 0, sc->bent_angles);
      st = sq_static_solve(m, s, 1e-13, 500);
      for (int k = 0; k < n; k++) sc->bent_angles[k] = sq_state_angle_rad(m, s, 0, k + 1);
      have_angles = 1;
      for (int k = 0; k <= n; k++) sq_state_node(m, s, 0, k, &nx[k], &ny[k]);
    }
    sq_state_free(s);
    sq_model_free(m);
    if (st != SQ_OK) {
      sq__err(err, err_sz,
              "start: the pillar's first-frame equilibrium under F0 = %g N failed (%s): lower "
              "start.F0_N",
              d->F0_N, sq_status_message(st));
      return st;
    }
    /* the arc point `overlap` below the deflected top (y falls monotonically
     * from the tip while the pillar leans less than 90 degrees) */
    double ytop = ny[n], target = ytop - d->overlap_mm, s_new = 0.0;
    int k = n;
    while (k > 0 && ny[k - 1] > target) k--;
    if (k == 0) {
      sq__err(err, err_sz, "start.overlap_mm = %g mm is deeper than the bent pillar", d->overlap_mm);
      return SQ_ERR_INPUT;
    }
    for (int i = 0; i < k - 1; i++) s_new += ds[i];
    s_new += ds[k - 1] * (target - ny[k - 1]) / (ny[k] - ny[k - 1]);
    double px, py, vx, vy;
    chain_point(nx, ny, ds, n, s_new, &px, &py, &vx, &vy);
    double fx_new = -d->F0_N * vx, fy_new = -d->F0_N * vy; /* normal, into the pillar */
    converged = fabs(s_new - s_c) < 1e-11 && fabs(fx_new - fx) + fabs(fy_new - fy) < 1e-13;
    s_c = s_new;
    fx = fx_new;
    fy = fy_new;
    *qx = px;
    *qy = py;
    *ux = vx;
    *uy = vy;
  }
  if (!converged) {
    sq__err(err, err_sz, "start: the first-frame load position did not settle; check start.*");
    return SQ_ERR_NO_CONVERGENCE;
  }
  return SQ_OK;
}

/* The base's path from [path]: a table read from its file, or a constant
 * velocity (fixed if zero). */
static sqStatus drive_path(const sqRun *r, sqScene *sc, sqPathDef *p, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  if (d->path_kind == SQ_RUNPATH_TABLE) {
    char path[2200];
    sq__run_path(r, d->path_file, path, sizeof path);
    struct stat sb; /* a run reads its table more than once (check, run, copy) */
    if (stat(path, &sb) == 0 && (S_ISDIR(sb.st_mode) || S_ISFIFO(sb.st_mode) || S_ISSOCK(sb.st_mode))) {
      sq__err(err, err_sz, "path.file: %s is a %s, not a file: a path table is read more than once",
              path, S_ISDIR(sb.st_mode) ? "folder" : "pipe");
      return SQ_ERR_INPUT;
    }
    if (d->path_sha256[0]) { /* the table a run.ini was made with, and no other */
      char hex[65];
      sqStatus hs = sq_file_sha256(path, hex, err, err_sz);
      if (hs != SQ_OK) return hs;
      if (strcmp(hex, d->path_sha256) != 0) {
        sq__err(err, err_sz,
                "path.sha256: %s has SHA-256 %.12s..., not the %.12s... path.sha256 names: the "
                "table is not the one this run was made with",
                path, hex, d->path_sha256);
        return SQ_ERR_INPUT;
      }
    }
    int n;
    double *t, *x, *y;
    char why[1024] = "";
    sqStatus st = sq_path_read(path, d->path_time_unit_s, d->path_length_unit_mm, &n, &t, &x, &y,
                               why, sizeof why);
    if (st != SQ_OK) { /* the key that named the table, then the table's own message */
      sq__err(err, err_sz, "path.file = %s: %s", d->path_file, why);
      return st;
    }
    sc->path_block = t;
    p->kind = SQ_PATH_TABLE;
    p->table = (sqPathTable){n, t, x, y};
  } else if (d->vx_mm_s != 0.0 || d->vy_mm_s != 0.0) {
    p->kind = SQ_PATH_CONSTANT_VELOCITY;
    p->vx_mm_s = d->vx_mm_s;
    p->vy_mm_s = d->vy_mm_s;
  } else {
    p->kind = SQ_PATH_FIXED;
  }
  return SQ_OK;
}

sqStatus sq__scene_engagement(const sqRun *r, sqScene *sc, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  sqStatus st = sq__scene_init(sc, 2 + 2 * d->replicas);
  if (st != SQ_OK) return st;
  sq__scene_contact(d, sc);
  sc->t_end_s = d->t_end_s;
  int floor = -1, pillar, scale;
  if (d->floor) { /* the wooden block, its top face at y = 0 */
    double span = 200.0 + (d->replicas - 1) * d->replica_spacing_mm;
    sqBodyDef *f = sq__scene_rod(sc, &floor, "floor", (sqSegmentDef){span, 10.0, 30.0, 0.0, SQ_SECTION_RECT},
                                 1e4, 700, SQ_MAT_WOOD, 1, 0.0);
    if (!f) return SQ_ERR_NOMEM;
    f->path.x0_mm = -100.0;
    f->one_sided = 1; /* its centre line is its top face */
  }
  if ((st = sq__scene_pillar(d, sc, 0.0, &pillar, err, err_sz)) != SQ_OK) return st;
  double qx, qy, ux, uy;
  if ((st = first_frame(d, &sc->bodies[pillar], sc, &qx, &qy, &ux, &uy, err, err_sz)) != SQ_OK)
    return st;
  st = sq__scene_scale(d, sc, d->theta0_deg, 0.0, 0.0, &scale, err, err_sz);
  if (st != SQ_OK) return st;
  /* the tip at the gap that carries F0; in surface geometry the gap is
   * between the faces, so the centre lines lie the two radii further apart */
  double d0 = d->d_ref_mm - d->F0_N / d->Kn_N_per_mm;
  if (d->contact_geometry == SQ_CONTACT_SURFACE) {
    const sqBodyDef *sb = &sc->bodies[scale], *pb = &sc->bodies[pillar];
    d0 += sq__contact_radius(sb, sb->segment_count) + sq__contact_radius(pb, pb->segment_count);
  }
  double tipx = qx + d0 * ux, tipy = qy + d0 * uy, th = d->theta0_deg * SQ_DEG;
  double L = sq__scene_scale_length(d);
  sc->bodies[scale].path.x0_mm = tipx - L * cos(th);
  sc->bodies[scale].path.y0_mm = tipy + L * sin(th);
  if ((st = drive_path(r, sc, &sc->bodies[scale].path, err, err_sz)) != SQ_OK) return st;
  sc->bent[sc->nbent++] = pillar;
  /* identical scale-pillar pairs side by side */
  for (int k = 1; k < d->replicas; k++) {
    double off = k * d->replica_spacing_mm;
    int ip, is;
    sqBodyDef *pr = sq__scene_add(sc, &ip);
    const sqSegmentDef *keep = pr->segments;
    *pr = sc->bodies[pillar];
    pr->segments = keep;
    memcpy((sqSegmentDef *)keep, sc->bodies[pillar].segments,
           sizeof(sqSegmentDef) * (size_t)pr->segment_count);
    pr->path.x0_mm += off;
    sc->bent[sc->nbent++] = ip;
    sqBodyDef *sr = sq__scene_add(sc, &is);
    keep = sr->segments;
    *sr = sc->bodies[scale];
    sr->segments = keep;
    memcpy((sqSegmentDef *)keep, sc->bodies[scale].segments,
           sizeof(sqSegmentDef) * (size_t)sr->segment_count);
    sr->path.x0_mm += off;
  }
  sq__scene_watch(d, sc, scale, pillar, d->scale_segments, scale, pillar);
  return SQ_OK;
}
