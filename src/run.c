/*
 * run.c: the paper's experiments as runs: build the world of a run kind,
 * place its bodies, integrate, observe, and decide when it is over.
 *
 * engagement  scale + pillar (+ floor) from the first video frame
 *             (docs/model.md#first-frame): the pillar in static equilibrium
 *             under F0 normal to its face at `overlap` below its top, the
 *             straight scale at theta0 with its tip on that point at the
 *             penetration that carries F0; then the base moves.
 * glass_arm   a rigid vertical arm whose lower tip, at height a, is pushed
 *             into the pillar at constant speed until it slides past the tip.
 * load_cell   a passive scale whose tip rests on the face of a rigid arm on
 *             a torsional spring; the scale's spring, released, presses the
 *             tip onto the arm until equilibrium (paper 3.8).
 * The driver is the body whose base is driven (the scale, or the glass
 * arm); the target is the body it engages (the pillar, or the load-cell arm).
 */
#define _POSIX_C_SOURCE 199309L
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct {
  sqBodyDef *bodies; /* nb used of a block sized for the run's bodies */
  int nb;
  int *pillars, npillars; /* every pillar body (replicas share the first-frame shape) */
  int scale, pillar, floor, arm, driver, target, driver_node;
  double pillar_angles[SQ_MAX_SEGMENTS];
  int have_pillar_angles;
  double pillar_base_x;
  double *pt, *px, *py;
  int pn;
  double t_stop; /* > 0: the run ends here (load cell: the base arrives) */
  double lc_path[3][2];
} Scene;

const char *sq_contact_state_name(int st) {
  return st == 1 ? "stick" : st == 2 ? "slip" : "none";
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sqContactDef contact_of(const sqRunDef *d) {
  sqContactDef c = sq_default_contact_def();
  c.Kn_N_per_mm = d->Kn_N_per_mm;
  c.d_ref_mm = d->d_ref_mm;
  c.Ks_N_per_mm = d->Ks_N_per_mm;
  c.damping_Ns_per_mm = d->damping_Ns_per_mm;
  c.band_mm = d->band_mm;
  c.penetration_limit_mm = d->penetration_limit_mm;
  c.end_caps = d->end_caps;
  double sp = d->mu_scale_plastic, sg = d->mu_scale_glass, gp = d->mu_glass_plastic,
         sw = d->mu_scale_wood;
  c.mu[SQ_MAT_SCALE][SQ_MAT_PLASTIC] = c.mu[SQ_MAT_PLASTIC][SQ_MAT_SCALE] = sp;
  c.mu[SQ_MAT_SCALE][SQ_MAT_GLASS] = c.mu[SQ_MAT_GLASS][SQ_MAT_SCALE] = sg;
  c.mu[SQ_MAT_GLASS][SQ_MAT_PLASTIC] = c.mu[SQ_MAT_PLASTIC][SQ_MAT_GLASS] = gp;
  c.mu[SQ_MAT_SCALE][SQ_MAT_WOOD] = c.mu[SQ_MAT_WOOD][SQ_MAT_SCALE] = sw;
  return c;
}

static sqStatus pillar_of(const sqRunDef *d, sqBodyDef *b, char *err, size_t err_sz) {
  sqStatus st = sq_pillar_def(b, d->pillar_segments, 0.0, err, err_sz);
  b->youngs_modulus_MPa = d->pillar_E_MPa;
  b->density_kg_m3 = d->pillar_density_kg_m3;
  b->damping_ratio = d->pillar_damping_ratio;
  return st;
}

/* The scale with its base at (bx, by), initial angle theta below the
 * horizontal, base spring about the free opening angle. */
static sqStatus scale_of(const sqRunDef *d, double theta_deg, double bx, double by, sqBodyDef *b,
                         char *err, size_t err_sz) {
  sqStatus st = sq_scale_def(b, d->scale_segments, theta_deg, d->k_base_Nmm_per_rad, err, err_sz);
  if (st != SQ_OK) return st;
  b->youngs_modulus_MPa = d->scale_E_MPa;
  b->density_kg_m3 = d->scale_density_kg_m3;
  b->damping_ratio = d->scale_damping_ratio;
  /* opening theta_o = theta + theta_b; the spring rests at theta_o = theta_free */
  double free_open = d->theta_free_initial ? theta_deg + d->belly_angle_deg : d->theta_free_deg;
  b->rest_direction_deg = d->belly_angle_deg - free_open;
  b->initial_direction_deg = -theta_deg;
  b->path.x0_mm = bx;
  b->path.y0_mm = by;
  return SQ_OK;
}

static void drive(const sqRunDef *d, Scene *sc, sqPathDef *p) {
  if (d->path_kind == SQ_RUNPATH_TABLE) {
    p->kind = SQ_PATH_TABLE;
    p->table.count = sc->pn;
    p->table.t_s = sc->pt;
    p->table.dx_mm = sc->px;
    p->table.dy_mm = sc->py;
  } else if (d->vx_mm_s != 0.0 || d->vy_mm_s != 0.0) {
    p->kind = SQ_PATH_CONSTANT_VELOCITY;
    p->vx_mm_s = d->vx_mm_s;
    p->vy_mm_s = d->vy_mm_s;
  } else {
    p->kind = SQ_PATH_FIXED;
  }
}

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
 * position and direction, each pass a full nonlinear static solve. */
static sqStatus first_frame(const sqRunDef *d, const sqBodyDef *pillar, Scene *sc, double *qx,
                            double *qy, double *ux, double *uy, char *err, size_t err_sz) {
  int n = pillar->segment_count;
  double ds[SQ_MAX_SEGMENTS], L = 0.0;
  for (int j = 0; j < n; j++) L += (ds[j] = pillar->segments[j].length_mm);
  double s_c = L - d->overlap_mm, fx = d->F0_N, fy = 0.0;
  double nx[SQ_MAX_SEGMENTS + 1], ny[SQ_MAX_SEGMENTS + 1];
  sqStatus st = SQ_OK;
  int converged = 0;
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
    w.load_count = d->F0_N > 0.0 ? 1 : 0;
    w.loads[0] = (sqLoadDef){0, j + 1, r, fx, fy, 0.0};
    sqModel *m = NULL;
    sqState *s = NULL;
    if ((st = sq_model_build(&w, &m, err, err_sz)) != SQ_OK) return st;
    if ((st = sq_state_new(m, &s)) == SQ_OK) {
      if (sc->have_pillar_angles) sq_state_set_angles(m, s, 0, sc->pillar_angles);
      st = sq_static_solve(m, s, 1e-13, 500);
      for (int k = 0; k < n; k++) sc->pillar_angles[k] = sq_state_angle_rad(m, s, 0, k + 1);
      sc->have_pillar_angles = 1;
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

static void scene_free(Scene *sc) {
  free(sc->bodies);
  free(sc->pillars);
  free(sc->pt);
  free(sc->px);
  free(sc->py);
  sc->bodies = NULL;
  sc->pillars = NULL;
  sc->pt = sc->px = sc->py = NULL;
}

static sqStatus build_scene(const sqRunDef *d, Scene *sc, char *err, size_t err_sz) {
  memset(sc, 0, sizeof *sc);
  sc->scale = sc->pillar = sc->floor = sc->arm = -1;
  int maxb = 3 + 2 * (d->replicas > 1 ? d->replicas - 1 : 0);
  sc->bodies = calloc((size_t)maxb, sizeof(sqBodyDef));
  sc->pillars = calloc((size_t)maxb, sizeof(int));
  if (!sc->bodies || !sc->pillars) return SQ_ERR_NOMEM;
  sqStatus st;
  if (d->path_kind == SQ_RUNPATH_TABLE) {
    char path[2200];
    if (d->path_file[0] == '/' || !d->base_dir[0])
      snprintf(path, sizeof path, "%s", d->path_file);
    else
      snprintf(path, sizeof path, "%s/%s", d->base_dir, d->path_file);
    st = sq_path_read(path, d->path_time_unit_s, d->path_length_unit_mm, &sc->pn, &sc->pt, &sc->px,
                      &sc->py, err, err_sz);
    if (st != SQ_OK) return st;
  }
  if (d->kind == SQ_RUN_ENGAGEMENT) {
    if (d->floor) {
      sqBodyDef *f = &sc->bodies[sc->floor = sc->nb++];
      *f = sq_default_body_def();
      f->name = "floor";
      f->segment_count = 1;
      double span = 200.0 + (d->replicas - 1) * d->replica_spacing_mm;
      f->segments[0] = (sqSegmentDef){span, 10.0, 30.0, 0.0, SQ_SECTION_RECT};
      f->youngs_modulus_MPa = 1e4;
      f->density_kg_m3 = 700;
      f->kinematic = 1;
      f->group = 1;
      f->material = SQ_MAT_WOOD;
      f->initial_direction_deg = f->rest_direction_deg = 0.0;
      f->path.x0_mm = -100.0;
    }
    sqBodyDef *p = &sc->bodies[sc->pillar = sc->nb++];
    if ((st = pillar_of(d, p, err, err_sz)) != SQ_OK) return st;
    double qx, qy, ux, uy;
    if ((st = first_frame(d, p, sc, &qx, &qy, &ux, &uy, err, err_sz)) != SQ_OK) return st;
    double d0 = d->d_ref_mm - d->F0_N / d->Kn_N_per_mm;
    double tipx = qx + d0 * ux, tipy = qy + d0 * uy, th = d->theta0_deg * SQ_DEG, L = 9.4;
    sqBodyDef *s = &sc->bodies[sc->scale = sc->nb++];
    st = scale_of(d, d->theta0_deg, tipx - L * cos(th), tipy + L * sin(th), s, err, err_sz);
    if (st != SQ_OK) return st;
    drive(d, sc, &s->path);
    sc->driver = sc->scale;
    sc->target = sc->pillar;
    sc->driver_node = d->scale_segments;
    sc->pillar_base_x = 0.0;
    sc->pillars[sc->npillars++] = sc->pillar;
    /* identical scale-pillar pairs side by side (for scaling studies);
     * observations are of the first pair */
    for (int r = 1; r < d->replicas; r++) {
      double off = r * d->replica_spacing_mm;
      sqBodyDef *pr = &sc->bodies[sc->nb];
      *pr = sc->bodies[sc->pillar];
      pr->path.x0_mm += off;
      sc->pillars[sc->npillars++] = sc->nb++;
      sqBodyDef *srep = &sc->bodies[sc->nb++];
      *srep = sc->bodies[sc->scale];
      srep->path.x0_mm += off;
    }
  } else if (d->kind == SQ_RUN_GLASS_ARM) {
    sqBodyDef *p = &sc->bodies[sc->pillar = sc->nb++];
    if ((st = pillar_of(d, p, err, err_sz)) != SQ_OK) return st;
    sqBodyDef *a = &sc->bodies[sc->arm = sc->nb++];
    *a = sq_default_body_def();
    a->name = "glass_arm";
    a->segment_count = 1;
    a->segments[0] = (sqSegmentDef){d->arm_length_mm, 1.0, 5.0, 0.0, SQ_SECTION_RECT};
    a->youngs_modulus_MPa = 70000;
    a->density_kg_m3 = 2500;
    a->kinematic = 1;
    a->group = 3;
    a->material = SQ_MAT_GLASS;
    a->initial_direction_deg = a->rest_direction_deg = 90.0;
    a->path.kind = SQ_PATH_CONSTANT_VELOCITY;
    a->path.x0_mm = -(d->arm_gap_mm + d->d_ref_mm);
    a->path.y0_mm = d->arm_contact_height_mm;
    a->path.vx_mm_s = d->arm_speed_mm_s;
    sc->driver = sc->arm;
    sc->target = sc->pillar;
    sc->driver_node = 0;
  } else {
    sqBodyDef *a = &sc->bodies[sc->arm = sc->nb++];
    *a = sq_default_body_def();
    a->name = "load_cell_arm";
    a->segment_count = 1;
    a->segments[0] = (sqSegmentDef){d->lc_length_mm, d->lc_thickness_mm, d->lc_width_mm, 0.0,
                                    SQ_SECTION_RECT};
    a->youngs_modulus_MPa = 70000;
    a->density_kg_m3 = d->lc_density_kg_m3;
    a->damping_ratio = 0.1;
    a->base_stiffness_Nmm_per_rad = d->lc_k_Nmm_per_rad;
    a->group = 3;
    a->material = SQ_MAT_GLASS;
    a->initial_direction_deg = a->rest_direction_deg = 90.0;
    /* The tip first touches the arm's face (x = 0, at d = d_ref) with the
     * scale open by initial_opening; the base then approaches at constant
     * speed and height, which opens the scale against its spring while the
     * tip slides on the arm, and the run ends when the base arrives at the
     * final position (the frame the load-cell measurement describes). */
    double L = 9.4, th0 = d->lc_initial_opening_deg - d->belly_angle_deg;
    double x0 = -d->d_ref_mm - L * cos(th0 * SQ_DEG), x1 = d->lc_scale_base_x_mm;
    if (!(x1 > x0 + 1e-6)) {
      sq__err(err, err_sz,
              "load_cell.scale_base_x_mm = %g mm is not past the start x0 = %g mm where the tip "
              "first touches the arm at load_cell.initial_opening_deg = %g: raise it or lower "
              "the initial opening",
              x1, x0, d->lc_initial_opening_deg);
      return SQ_ERR_INPUT;
    }
    double y = d->lc_scale_base_y_mm;
    if (y - L * sin(th0 * SQ_DEG) > d->lc_length_mm || y - L > d->lc_length_mm) {
      sq__err(err, err_sz, "load_cell.scale_base_y_mm = %g mm puts the contact above the arm's top",
              y);
      return SQ_ERR_INPUT;
    }
    sqBodyDef *s = &sc->bodies[sc->scale = sc->nb++];
    st = scale_of(d, th0, x0, y, s, err, err_sz);
    if (st != SQ_OK) return st;
    sc->t_stop = (x1 - x0) / d->lc_approach_speed_mm_s;
    sc->lc_path[0][0] = 0.0;
    sc->lc_path[0][1] = sc->t_stop;
    sc->lc_path[1][0] = 0.0;
    sc->lc_path[1][1] = x1 - x0;
    sc->lc_path[2][0] = sc->lc_path[2][1] = 0.0;
    s->path.kind = SQ_PATH_TABLE;
    s->path.table.count = 2;
    s->path.table.t_s = sc->lc_path[0];
    s->path.table.dx_mm = sc->lc_path[1];
    s->path.table.dy_mm = sc->lc_path[2];
    sc->driver = sc->scale;
    sc->target = sc->arm;
    sc->driver_node = d->scale_segments;
  }
  return SQ_OK;
}

typedef struct {
  double F, W, s_target, fn;
  int any, state;
} Engagement;

/* The driver-target contact, as of the last accepted step. */
static void engagement(const sqModel *m, const sqState *s, const Scene *sc, Engagement *e) {
  memset(e, 0, sizeof *e);
  e->s_target = NAN;
  const sqBodyModel *tb = &m->bodies[sc->target];
  for (int i = 0; i < s->ncon; i++) {
    const sqContact *c = &s->con[i];
    if (!c->active) continue;
    double sgn, arc;
    if (c->a == sc->driver && c->b == sc->target) {
      sgn = -1.0; /* the record holds the force on the driver's node */
      arc = c->arc;
    } else if (c->a == sc->target && c->b == sc->driver) {
      sgn = 1.0;
      arc = 0.0;
      for (int j = 0; j < c->node; j++) arc += tb->ds[j];
    } else {
      continue;
    }
    e->F += sgn * c->fx;
    e->W += sgn * c->fy;
    if (!e->any || c->fn > e->fn) {
      e->fn = c->fn;
      e->s_target = arc;
      e->state = c->slipping ? 2 : 1;
    }
    e->any = 1;
  }
}

/* Engaged: in contact, and (with a pillar as target) the driver's tip not
 * yet past the pillar's tip: once a scale has slid over the top, the
 * released pillar brushing its underside is not an engagement. */
static int engaged_now(const sqModel *m, const sqState *s, const Scene *sc, const Engagement *e) {
  if (!e->any) return 0;
  if (sc->pillar < 0 || sc->target != sc->pillar) return 1;
  double dx, dy, px, py;
  sq_state_node(m, s, sc->driver, sc->driver_node, &dx, &dy);
  sq_state_node(m, s, sc->pillar, sq_model_segment_count(m, sc->pillar), &px, &py);
  return dx < px;
}

static int active_count(const sqState *s) {
  int n = 0;
  for (int i = 0; i < s->ncon; i++) n += s->con[i].active;
  return n;
}

static void sample(const sqModel *m, const sqState *s, const Scene *sc, const sqRunDef *d,
                   double disp0_x, int engaged, sqSample *r) {
  double nan = NAN, x, y;
  Engagement e;
  engagement(m, s, sc, &e);
  r->t_s = s->t;
  sq_state_node(m, s, sc->driver, 0, &r->base_x_mm, &r->base_y_mm);
  r->base_disp_mm = engaged ? r->base_x_mm - disp0_x : nan;
  r->base_angle_deg = r->scale_tip_x_mm = r->scale_tip_y_mm = nan;
  r->pillar_tip_dx_mm = r->overlap_mm = nan;
  if (sc->scale >= 0) {
    r->base_angle_deg = -sq_state_angle_rad(m, s, sc->scale, 1) / SQ_DEG;
    sq_state_node(m, s, sc->scale, d->scale_segments, &r->scale_tip_x_mm, &r->scale_tip_y_mm);
  }
  if (sc->pillar >= 0) {
    sq_state_node(m, s, sc->pillar, d->pillar_segments, &x, &y);
    r->pillar_tip_dx_mm = x - sc->pillar_base_x;
    if (sc->scale >= 0) r->overlap_mm = y - r->scale_tip_y_mm;
  }
  r->F_N = e.any ? e.F : 0.0;
  r->W_N = e.any ? e.W : 0.0;
  r->contact_s_mm = e.any ? e.s_target : nan;
  r->n_contacts = active_count(s);
  r->state = e.any ? e.state : 0;
}

static void advise(sqRunSummary *sum, sqStatus st, double t, const sqRunDef *d, double stable_dt) {
  switch (st) {
  case SQ_ERR_UNSTABLE:
    snprintf(sum->message, sizeof sum->message,
             "at t = %.9g s the step %.3g s is beyond RK4's stability limit for the stiffest "
             "mode then (springs and contacts): the largest stable step there is %.3g s; use "
             "integrator.dt_s = %.2g or less",
             t, d->dt_s, stable_dt, 0.5 * stable_dt);
    break;
  case SQ_ERR_ENERGY:
    snprintf(sum->message, sizeof sum->message,
             "at t = %.9g s the energy grew although nothing drives the system: the step %.3g s "
             "is unstable; try integrator.dt_s = %.3g",
             t, d->dt_s, d->dt_s / 4);
    break;
  case SQ_ERR_NONFINITE:
  case SQ_ERR_SOLVE:
    snprintf(sum->message, sizeof sum->message,
             "at t = %.9g s the state became non-finite (NaN or Inf): the step %.3g s is above "
             "the stable limit for these stiffnesses; try integrator.dt_s = %.3g",
             t, d->dt_s, d->dt_s / 4);
    break;
  case SQ_ERR_PENETRATION:
    snprintf(sum->message, sizeof sum->message,
             "at t = %.9g s a contact overlap passed contact.penetration_limit_mm = %g mm (a "
             "contact force above %.3g N), where the penalty model stops meaning anything. If a "
             "smaller integrator.dt_s (e.g. %.3g) fails at the same time, the bodies are jammed: "
             "a larger contact.Kn_N_per_mm only postpones it",
             t, d->penetration_limit_mm,
             d->Kn_N_per_mm * (d->penetration_limit_mm), d->dt_s / 4);
    break;
  case SQ_ERR_STEP_COLLAPSE:
    snprintf(sum->message, sizeof sum->message,
             "at t = %.9g s the adaptive step collapsed: loosen integrator.abs_tol/rel_tol or use "
             "rk4 with a small integrator.dt_s",
             t);
    break;
  case SQ_ERR_BUDGET:
    snprintf(sum->message, sizeof sum->message,
             "at t = %.9g s the step or wall-time budget was spent (run.max_steps, "
             "run.max_wall_s): raise it or shorten run.t_end_s",
             t);
    break;
  case SQ_ERR_INTERRUPTED:
    snprintf(sum->message, sizeof sum->message, "interrupted at t = %.9g s", t);
    break;
  default:
    snprintf(sum->message, sizeof sum->message, "at t = %.9g s: %s", t, sq_status_message(st));
  }
}

/* The initial world of a run: its scene, model and state at t = 0 with the
 * contacts found. On failure nothing is left allocated. */
static sqStatus run_setup(const sqRunDef *d, Scene *sc, sqModel **mp, sqState **sp, char *err,
                          size_t err_sz) {
  *mp = NULL;
  *sp = NULL;
  sqStatus st = build_scene(d, sc, err, err_sz);
  if (st != SQ_OK) {
    scene_free(sc);
    return st;
  }
  sqWorldDef w = sq_default_world_def();
  w.body_count = sc->nb;
  w.bodies = sc->bodies;
  w.contact = contact_of(d);
  sqModel *m = NULL;
  sqState *s = NULL;
  if ((st = sq_model_build(&w, &m, err, err_sz)) != SQ_OK) goto fail;
  if ((st = sq_state_new(m, &s)) != SQ_OK) goto fail;
  if (sc->have_pillar_angles)
    for (int i = 0; i < sc->npillars; i++) sq_state_set_angles(m, s, sc->pillars[i], sc->pillar_angles);
  free(sc->pt); /* the model holds its own copy of the path */
  free(sc->px);
  free(sc->py);
  sc->pt = sc->px = sc->py = NULL;
  if (sq_state_refresh_contacts(m, s) != SQ_OK) {
    sq__err(err, err_sz,
            "contact.penetration_limit_mm: the bodies already overlap by %.3g mm at t = 0, more "
            "than the limit %g mm; start them apart (the path's first point, the pillar's "
            "position) or raise the limit",
            s->max_overlap, d->penetration_limit_mm);
    st = SQ_ERR_INPUT;
    goto fail;
  }
  *mp = m;
  *sp = s;
  return SQ_OK;
fail:
  sq_state_free(s);
  sq_model_free(m);
  scene_free(sc);
  return st;
}

static void integrator_def_of(const sqRunDef *d, sqIntegratorDef *id) {
  *id = sq_default_integrator_def();
  id->kind = (sqIntegratorKind)d->method;
  id->dt_s = d->dt_s;
  id->abs_tol = d->abs_tol;
  id->rel_tol = d->rel_tol;
  id->check_every = d->check_every;
}

sqStatus sq_run_check(const sqRunDef *d, char *err, size_t err_sz) {
  sqStatus st = sq_run_validate(d, err, err_sz);
  if (st != SQ_OK) return st;
  Scene sc;
  sqModel *m;
  sqState *s;
  st = run_setup(d, &sc, &m, &s, err, err_sz);
  if (st == SQ_OK) {
    sqIntegratorDef id;
    integrator_def_of(d, &id);
    sqIntegrator *in = NULL;
    st = sq_integrator_new(m, &id, &in, err, err_sz);
    sq_integrator_free(in);
    sq_state_free(s);
    sq_model_free(m);
    scene_free(&sc);
  }
  return st == SQ_ERR_IO ? SQ_ERR_INPUT : st; /* an unreadable input file is bad input */
}

sqStatus sq_run_execute(const sqRunDef *d, const sqRunCallbacks *cb, sqRunSummary *sum, char *err,
                        size_t err_sz) {
  memset(sum, 0, sizeof *sum);
  sum->first_contact_t_s = sum->lost_contact_t_s = sum->max_horizontal_disp_mm = NAN;
  sum->min_contact_s_mm = NAN;
  sum->final_opening_deg = sum->final_F_N = sum->final_contact_s_mm = NAN;
  sum->fail_t_s = NAN;
  sqStatus st = sq_run_validate(d, err, err_sz);
  if (st != SQ_OK) return st;
  Scene sc;
  sqModel *m = NULL;
  sqState *s = NULL;
  sqIntegrator *in = NULL;
  if ((st = run_setup(d, &sc, &m, &s, err, err_sz)) != SQ_OK) return st;
  double t_end = d->t_end_s;
  if (sc.t_stop > 0.0 && sc.t_stop < t_end) t_end = sc.t_stop;
  sqIntegratorDef id;
  integrator_def_of(d, &id);
  if ((st = sq_integrator_new(m, &id, &in, err, err_sz)) != SQ_OK) goto out;
  sum->dt_s = d->dt_s;

  double wall0 = now_s(), disp0 = 0.0, last_contact = -1.0;
  double next_out = 0.0, next_frame = 0.0, next_prog = 0.0;
  int engaged = 0, disengaged = 0, stop = 0;
  long k_out = 0, k_frame = 0;
  sqStatus run_st = SQ_OK;
  snprintf(sum->end_reason, sizeof sum->end_reason, "t_end");
  for (;;) {
    /* observe the accepted state; a run measures one engagement */
    Engagement e;
    engagement(m, s, &sc, &e);
    int on = engaged_now(m, s, &sc, &e);
    if (on && !engaged && !disengaged) {
      engaged = 1;
      sum->engaged = 1;
      sum->first_contact_t_s = s->t;
      double y0;
      sq_state_node(m, s, sc.driver, 0, &disp0, &y0);
    }
    if (on && engaged && !disengaged) {
      last_contact = s->t;
      double bx, by;
      sq_state_node(m, s, sc.driver, 0, &bx, &by);
      double disp = bx - disp0;
      if (!(disp <= sum->max_horizontal_disp_mm)) sum->max_horizontal_disp_mm = disp;
      if (!(e.F <= sum->peak_F_N)) sum->peak_F_N = e.F;
      if (!(e.s_target >= sum->min_contact_s_mm)) sum->min_contact_s_mm = e.s_target;
    }
    if (engaged && !disengaged && !on && s->t - last_contact >= d->lost_contact_hold_s) {
      disengaged = 1;
      sum->lost_contact_t_s = last_contact;
      if (d->stop_on_lost_contact) {
        snprintf(sum->end_reason, sizeof sum->end_reason, "lost_contact");
        stop = 1;
      }
    }
    int at_end = s->t >= t_end || run_st != SQ_OK || stop;
    if (cb && cb->sample && (s->t >= next_out - 1e-9 * d->output_interval_s || at_end)) {
      sqSample row;
      sample(m, s, &sc, d, disp0, engaged, &row);
      if (cb->sample(cb->user, &row)) {
        run_st = SQ_ERR_INTERRUPTED;
        at_end = 1;
      }
      next_out = (double)(++k_out) * d->output_interval_s;
    }
    if (cb && cb->frame && (s->t >= next_frame - 1e-9 * d->frame_interval_s || at_end)) {
      if (cb->frame(cb->user, m, s)) {
        run_st = SQ_ERR_INTERRUPTED;
        at_end = 1;
      }
      next_frame = (double)(++k_frame) * d->frame_interval_s;
    }
    if (cb && cb->progress && (s->t >= next_prog || at_end)) {
      cb->progress(cb->user, s->t, t_end);
      next_prog = s->t + t_end / 200.0;
    }
    if (at_end) break;
    if (cb && cb->interrupt && *cb->interrupt) {
      run_st = SQ_ERR_INTERRUPTED;
      continue;
    }
    if (d->max_steps > 0 && (double)s->stats.steps >= d->max_steps) {
      run_st = SQ_ERR_BUDGET;
      continue;
    }
    if (d->max_wall_s > 0 && (s->stats.steps & 1023) == 0 && now_s() - wall0 > d->max_wall_s) {
      run_st = SQ_ERR_BUDGET;
      continue;
    }
    double tprev = s->t;
    sqStatus sst = sq_step(m, s, in, t_end);
    if (sst != SQ_OK) {
      run_st = sst;
      sum->fail_t_s = sst == SQ_ERR_PENETRATION ? s->t : tprev;
    }
  }
  if (run_st != SQ_OK) {
    sum->status = run_st;
    snprintf(sum->end_reason, sizeof sum->end_reason, "%s", sq_status_name(run_st));
    if (!isfinite(sum->fail_t_s)) sum->fail_t_s = s->t;
    advise(sum, run_st, sum->fail_t_s, d, sq_integrator_stable_dt_s(in));
  }
  {
    Engagement e;
    engagement(m, s, &sc, &e);
    sum->final_F_N = e.any ? e.F : 0.0;
    sum->final_contact_s_mm = e.s_target;
    if (sc.scale >= 0)
      sum->final_opening_deg = -sq_state_angle_rad(m, s, sc.scale, 1) / SQ_DEG + d->belly_angle_deg;
    if (engaged && !disengaged && !engaged_now(m, s, &sc, &e)) sum->lost_contact_t_s = last_contact;
  }
  if (!engaged) sum->peak_F_N = NAN;
  sum->steps = s->stats.steps;
  sum->rhs_evals = s->stats.rhs_evals;
  sum->wall_s = now_s() - wall0;
  st = run_st;
out:
  scene_free(&sc);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
  return st;
}
