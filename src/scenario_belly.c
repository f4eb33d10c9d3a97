/*
 * scenario_belly.c: a whole belly on a textured surface (docs/model.md#the-belly).
 *
 * The frame is the surface's: x along it, toward the snake's tail (the way
 * the scales' tips point), y away from it; an incline turns gravity,
 * g (sin a, -cos a), so that 90 degrees is a vertical wall with the tail
 * down.  A rigid body (a carrier) of belly.mass_kg carries belly.scales
 * scales at belly.pitch_mm, each the run's scale (shape, base spring, free
 * angle) with its base on the belly line.  The surface is a floor at y = 0
 * (the block of the paper's experiment) with surface.pillars pillars
 * standing in it at surface.pitch_mm, their heights and positions spread
 * at random (GSL's MT19937 from surface.seed).
 *
 * The run: the belly starts belly.lift_mm above its height (higher if its
 * straight scales would not clear the tallest pillar), scales
 * straight at theta0, and is lowered (a quintic ease, still at both ends)
 * over belly.lower_s with its x held; then the drive starts.  drive.kind =
 * velocity drags the body at drive.speed_mm_s (raised over drive.ramp_s),
 * backward (+x, tail first) or forward; drive.kind = force frees x, under
 * gravity and drive.pull_N (raised over drive.ramp_s).  belly.normal =
 * held keeps the belly line at its height (the paper's experiment: the
 * snake held with its belly grazing the pillars' tops); free lets the
 * body settle on its scales under its weight from the release on.
 */
#include "scenario.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Smooth rest-to-rest move from 0 to 1 over u in [0, 1]. */
static double ease(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

/* Distance travelled from rest by a speed raised as a smoothstep to 1 over
 * ramp, at time t after the start. */
static double ramped_travel(double t, double ramp) {
  if (t <= 0.0) return 0.0;
  if (ramp <= 0.0) return t;
  if (t >= ramp) return t - 0.5 * ramp;
  double u = t / ramp;
  return ramp * u * u * u * (1.0 - 0.5 * u);
}

/* The carrier's path as a table: y lowered over lower_s; x held, then (a
 * velocity drive) dragged.  Dense where the motion changes, then straight
 * (the Steffen spline is exact on collinear points). */
static sqStatus carrier_path(const sqRunParams *d, sqScene *sc, double x0, double lift, double v,
                             sqPathDef *p) {
  double y0 = d->belly_height_mm + lift;
  enum { NL = 64, NR = 64 };
  double tl = d->belly_lower_s, ramp = d->drive_kind == SQ_DRIVE_VELOCITY ? d->drive_ramp_s : 0.0;
  int n = NL + 1 + (ramp > 0.0 ? NR : 0) + 3;
  double *blk = malloc(sizeof(double) * 3 * (size_t)n);
  if (!blk) return SQ_ERR_NOMEM;
  double *t = blk, *x = blk + n, *y = blk + 2 * n;
  int k = 0;
  for (int i = 0; i <= NL; i++, k++) {
    t[k] = tl * i / NL;
    x[k] = 0.0;
    y[k] = -lift * ease((double)i / NL);
  }
  for (int i = 1; ramp > 0.0 && i <= NR; i++, k++) {
    t[k] = tl + ramp * i / NR;
    x[k] = v * ramped_travel(t[k] - tl, ramp);
    y[k] = -lift;
  }
  /* then straight on: three more points on the line, so that every piece
   * after the first step past the ramp has the line's slope at both ends
   * (Steffen's slope at a point between two equal secants is theirs) and
   * the speed is exactly the drive's */
  double t_on = tl + (ramp > 0.0 ? ramp : 0.0), h = ramp > 0.0 ? ramp / NR : 1e-3;
  const double tail[3] = {t_on + h, d->t_end_s + 1.0, d->t_end_s + 2.0};
  for (int i = 0; i < 3; i++, k++) {
    t[k] = tail[i];
    x[k] = d->drive_kind == SQ_DRIVE_VELOCITY ? v * ramped_travel(t[k] - tl, ramp) : 0.0;
    y[k] = -lift;
  }
  sc->path_block = blk;
  p->kind = SQ_PATH_TABLE;
  p->x0_mm = x0;
  p->y0_mm = y0;
  p->table = (sqPathTable){k, t, x, y};
  return SQ_OK;
}

enum { SURFACE = 1, SCALES = 2 }; /* the groups: the floor and pillars; the scales */

static sqObserverDef *observe(sqScene *sc, const char *name, sqObserveKind kind, int body) {
  sqObserverDef *o = &sc->obs[sc->nobs++];
  *o = sq_default_observer_def();
  o->name = name;
  o->kind = kind;
  o->body = body;
  return o;
}

sqStatus sq__scene_belly(const sqRun *r, sqScene *sc, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  int N = d->belly_scales, P = d->surface_pillars;
  sqStatus st = sq__scene_init(sc, 1 + N + P);
  if (st != SQ_OK) return st;
  sq__scene_contact(d, sc);
  sc->t_end_s = d->t_end_s;
  double a = d->surface_incline_deg * SQ_DEG, g = 9806.65;
  sc->gravity[0] = g * sin(a);
  sc->gravity[1] = -g * cos(a);
  double L = sq__scene_scale_length(d), th = d->theta0_deg * SQ_DEG;
  double x_first = d->belly_x0_mm - L * cos(th); /* scale 0's base */
  double v = d->drive_direction == SQ_DRIVE_FORWARD ? -d->drive_speed_mm_s : d->drive_speed_mm_s;
  /* the surface: pillars first (their x spread and heights drawn in order) */
  double span_lo = d->surface_x0_mm, span_hi = d->surface_x0_mm + (P > 0 ? (P - 1) * d->surface_pitch_mm : 0.0);
  int first_pillar = -1;
  double top = 0.0; /* the tallest pillar (mm) */
  if (P > 0) {
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng) return SQ_ERR_NOMEM;
    gsl_rng_set(rng, (unsigned long)d->surface_seed);
    for (int j = 0; j < P && st == SQ_OK; j++) {
      double h = d->surface_height_mm + d->surface_height_spread_mm * (2.0 * gsl_rng_uniform(rng) - 1.0);
      double x = d->surface_x0_mm + j * d->surface_pitch_mm +
                 d->surface_position_spread_mm * (2.0 * gsl_rng_uniform(rng) - 1.0);
      int ip;
      /* its own values ([pillar.N]), its position and height if given
       * (the spreads are drawn all the same, so a seed names a surface) */
      sqRunParams dp;
      double own[SQ_ITEM_EXTRAS];
      sq__run_item_params(r, "pillar", j + 1, &dp, own);
      if (!isnan(own[SQ_ITEM_X])) {
        x = own[SQ_ITEM_X];
        span_lo = fmin(span_lo, x), span_hi = fmax(span_hi, x);
      }
      if (!isnan(own[SQ_ITEM_HEIGHT])) h = own[SQ_ITEM_HEIGHT];
      /* segments of surface.segment_mm whatever the height, so that a
       * shorter pillar is not a chain of shorter, stiffer links */
      dp.pillar_segments = (int)lround(h / d->surface_segment_mm);
      if (dp.pillar_segments < 2) dp.pillar_segments = 2;
      if (dp.pillar_segments > SQ_MAX_SEGMENTS) dp.pillar_segments = SQ_MAX_SEGMENTS;
      st = sq__scene_pillar_length(&dp, sc, x, h, &ip, err, err_sz);
      if (h > top) top = h;
      if (j == 0) first_pillar = ip;
    }
    gsl_rng_free(rng);
    if (st != SQ_OK) return st;
  }
  /* the floor, under everything the run can reach */
  double body_span = (N - 1) * d->belly_pitch_mm; /* scale 1's base to the last's */
  for (int i = 0; i < N && r->nitems > 0; i++) {
    double at = sq__run_item_extra(r, "scale", i + 1, SQ_ITEM_POSITION);
    if (!isnan(at)) body_span = fmax(body_span, at);
  }
  double reach = fabs(v) * d->t_end_s + body_span + 2.0 * L;
  double lo = fmin(span_lo, x_first) - reach - 50.0, hi = fmax(span_hi, x_first) + reach + 50.0;
  if (d->floor) {
    int floor;
    sqBodyDef *f = sq__scene_rod(sc, &floor, "floor",
                                 (sqSegmentDef){hi - lo, 10.0, 30.0, 0.0, SQ_SECTION_RECT}, 1e4,
                                 700, SQ_MAT_WOOD, 1, 0.0);
    if (!f) return SQ_ERR_NOMEM;
    f->path.x0_mm = lo;
    f->one_sided = 1; /* its centre line is its top face */
  }
  /* the body, and its scales */
  sc->ncarriers = 1;
  sqCarrierDef *c = &sc->carriers[0];
  *c = sq_default_carrier_def();
  c->name = "belly";
  c->mass_kg = d->belly_mass_kg;
  c->free_x = d->drive_kind == SQ_DRIVE_FORCE;
  c->free_y = d->belly_normal == SQ_BELLY_NORMAL_FREE;
  c->release_s = d->belly_lower_s;
  c->fx_N = d->drive_kind == SQ_DRIVE_FORCE ? d->drive_pull_N : 0.0;
  c->force_ramp_s = d->drive_ramp_s;
  /* it starts lift_mm above its height, and at least so high that its
   * straight scales clear the tallest pillar by the tracking band */
  double lift = d->belly_lift_mm, clear = top + L * sin(th) + 2.0 * d->band_mm;
  if (P > 0 && d->belly_height_mm + lift < clear) lift = clear - d->belly_height_mm;
  if ((st = carrier_path(d, sc, x_first, lift, v, &c->path)) != SQ_OK) return st;
  sc->first_scale = sc->nb;
  sc->nscales = N;
  for (int i = 0; i < N; i++) {
    int is;
    sqRunParams dp; /* its own values ([scale.N]), its place on the body */
    double own[SQ_ITEM_EXTRAS];
    sq__run_item_params(r, "scale", i + 1, &dp, own);
    double at = isnan(own[SQ_ITEM_POSITION]) ? i * d->belly_pitch_mm : own[SQ_ITEM_POSITION];
    if ((st = sq__scene_scale(&dp, sc, dp.theta0_deg, at, 0.0, &is, err, err_sz)) != SQ_OK)
      return st;
    sc->bodies[is].carrier = 0;
  }
  sc->scale = -1;
  /* the direction that resists: the drag's, or the load's */
  double load = (d->belly_mass_kg) * 1e-3 * sc->gravity[0] + (d->drive_kind == SQ_DRIVE_FORCE ? d->drive_pull_N : 0.0);
  sc->direction = d->drive_kind == SQ_DRIVE_VELOCITY ? (v >= 0.0 ? 1.0 : -1.0) : (load >= 0.0 ? 1.0 : -1.0);
  sc->release_s = d->belly_lower_s;
  sc->sliding_from_s = d->belly_lower_s + (d->drive_kind == SQ_DRIVE_VELOCITY ? d->drive_ramp_s : 0.0);
  /* the time series (docs/formats.md#belly) */
  sc->nobs = 0;
  observe(sc, "t_s", SQ_OBSERVE_TIME, 0);
  observe(sc, "body_x_mm", SQ_OBSERVE_CARRIER_X, 0);
  if (d->drive_kind == SQ_DRIVE_FORCE) { /* one that has slid this far is not held */
    sc->stop_observer = 1;
    sc->stop_below = sc->direction < 0.0;
    sc->stop_at = x_first + sc->direction * d->drive_slide_limit_mm;
    sc->stop_reason = "slid";
  }
  observe(sc, "body_v_mm_s", SQ_OBSERVE_CARRIER_VX, 0);
  /* the surface's contact forces on the scales: against the drive or the
   * load, and away from the surface */
  sqObserverDef *o = observe(sc, "resisting_F_N", SQ_OBSERVE_GROUP_FX, SCALES);
  o->other = SURFACE;
  o->scale = -sc->direction;
  observe(sc, "normal_W_N", SQ_OBSERVE_GROUP_FY, SCALES)->other = SURFACE;
  observe(sc, "engaged_scales", SQ_OBSERVE_ENGAGED, 0);
  observe(sc, "anchored_scales", SQ_OBSERVE_ANCHORED, 0);
  /* one monitor per scale, against any pillar, engagement after engagement */
  sc->neng = 0;
  for (int i = 0; i < N && first_pillar >= 0; i++) {
    sqEngagementDef *e = &sc->eng[sc->neng++];
    memset(e, 0, sizeof *e);
    e->driver = sc->first_scale + i;
    e->target = first_pillar;
    e->target_any = 1;
    e->repeat = 1;
    e->driver_tip = e->target_tip = -1;
    e->hold_s = d->lost_contact_hold_s;
    e->reverse = sc->direction < 0.0;
    e->anchor_force_N = d->anchor_force_N; /* a scale that holds (docs/model.md#anchoring) */
    e->anchor_travel_mm = d->anchor_travel_mm;
    e->anchor_slide_mm = d->anchor_slide_mm;
    /* dragged on a prescribed path, a belly whose scale holds could go no
     * farther: the run ends there, as an engagement's does, rather than
     * drive the held scale into its pillar until the contact fails */
    e->stop_when_anchored = d->drive_kind == SQ_DRIVE_VELOCITY;
  }
  return SQ_OK;
}

/* --- the result --------------------------------------------------------- */

enum { R_T, R_X, R_V, R_F, R_W, R_ENG, R_ANC, R_N };

int sq__belly_rows_add(sqBellyRows *b, const sqRow *row) {
  if (row->count < R_N) return 0;
  if (b->n == b->cap) {
    int cap = b->cap ? 2 * b->cap : 1024;
    double *v = realloc(b->v, sizeof(double) * R_N * (size_t)cap);
    if (!v) return -1;
    b->v = v;
    b->cap = cap;
  }
  memcpy(b->v + R_N * b->n, row->values, sizeof(double) * R_N);
  b->n++;
  return 0;
}

void sq__belly_rows_free(sqBellyRows *b) {
  free(b->v);
  memset(b, 0, sizeof *b);
}

int sq__belly_result(const sqRun *r, const sqScene *sc, const sqBellyRows *rows,
                     const sqDriveResult *dr, sqRunResult *res,
                     int (*table)(void *user, const char *name, const sqRow *row), void *user) {
  const sqRunParams *d = &r->p;
  int force = d->drive_kind == SQ_DRIVE_FORCE;
  double dir = sc->direction, vslide = d->drive_sliding_speed_mm_s;
  double sumF = 0.0, sumW = 0.0, peak = NAN, x_rel = NAN;
  int nslide = 0, max_eng = 0;
  const double *last = rows->n > 0 ? rows->v + R_N * (rows->n - 1) : NULL;
  for (int i = 0; i < rows->n; i++) {
    const double *v = rows->v + R_N * i;
    if (v[R_ENG] > max_eng) max_eng = (int)v[R_ENG];
    if (v[R_T] < sc->release_s) continue;
    if (!isfinite(x_rel)) x_rel = v[R_X];
    if (!(v[R_F] <= peak)) peak = v[R_F];
    int sliding = force ? fabs(v[R_V]) >= vslide : v[R_T] >= sc->sliding_from_s;
    if (sliding) {
      sumF += v[R_F];
      sumW += v[R_W];
      nslide++;
    }
  }
  int anchored = last ? (int)last[R_ANC] : 0, held;
  if (force) {
    /* held: in the second half of the time since release the body reaches
     * no farther along the load than in the first half, give or take the
     * tolerance: a body caught by its scales may bounce on them, a sliding
     * one keeps going */
    double tm = last ? 0.5 * (sc->release_s + last[R_T]) : 0.0, reach1 = -INFINITY,
           reach2 = -INFINITY;
    for (int i = 0; i < rows->n; i++) {
      const double *v = rows->v + R_N * i;
      if (v[R_T] < sc->release_s) continue;
      double p = dir * v[R_X];
      if (v[R_T] < tm && p > reach1) reach1 = p;
      if (v[R_T] >= tm && p > reach2) reach2 = p;
    }
    held = last && isfinite(reach1) && isfinite(reach2) &&
           reach2 <= reach1 + d->drive_hold_tolerance_mm && strcmp(dr->end_reason, "slid") != 0;
  } else {
    held = anchored > 0; /* the drag could not go on */
  }
  double meanF = nslide ? sumF / nslide : NAN, meanW = nslide ? sumW / nslide : NAN;
  sq__result_add(res, "held", SQ_VALUE_BOOL, held);
  sq__result_add(res, "mu_eff", SQ_VALUE_NUMBER, nslide && meanW > 0.0 ? meanF / meanW : NAN);
  sq__result_add(res, "peak_resisting_F_N", SQ_VALUE_NUMBER, peak);
  sq__result_add(res, "mean_resisting_F_N", SQ_VALUE_NUMBER, meanF);
  sq__result_add(res, "mean_normal_W_N", SQ_VALUE_NUMBER, meanW);
  sq__result_add(res, "max_engaged_scales", SQ_VALUE_COUNT, max_eng);
  sq__result_add(res, "anchored_scales", SQ_VALUE_COUNT, anchored);
  sq__result_add(res, "slide_mm", SQ_VALUE_NUMBER,
                 last && isfinite(x_rel) ? dir * (last[R_X] - x_rel) : NAN);
  sq__result_add(res, "final_speed_mm_s", SQ_VALUE_NUMBER, last ? dir * last[R_V] : NAN);
  if (!table) return 0;
  /* the scales table: one row a scale, head to tail */
  static const char *const names[5] = {"scale", "engaged_time_s", "max_horizontal_disp_mm",
                                       "peak_F_N", "anchored"};
  static const sqValueKind kinds[5] = {SQ_VALUE_COUNT, SQ_VALUE_NUMBER, SQ_VALUE_NUMBER,
                                       SQ_VALUE_NUMBER, SQ_VALUE_BOOL};
  const char *texts[5] = {NULL, NULL, NULL, NULL, NULL};
  for (int i = 0; i < sc->nscales; i++) {
    double val[5] = {i + 1, 0.0, NAN, NAN, 0.0};
    if (i < sc->neng) {
      const sqEngagementResult *e = &dr->engagements[i];
      val[1] = e->engaged_time_s;
      val[2] = e->max_horizontal_disp_mm;
      val[3] = e->peak_F_N;
      val[4] = e->anchored;
    }
    sqRow row = {5, names, kinds, val, texts};
    if (table(user, "scales", &row) != 0) return 1;
  }
  return 0;
}
