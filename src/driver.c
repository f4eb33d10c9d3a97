/*
 * driver.c: runs any world to its end (sq_drive).
 *
 * Each pass of the loop looks at the accepted state: the engagement
 * monitors are updated, then (when due) a row of observers is sampled, a
 * frame handed on and progress reported; then the stop conditions are
 * tested (end time, a failure, every stopping monitor over or one of them
 * anchored, an interrupt, a budget) and otherwise one step is taken.  So
 * the last row always shows the state the run ended in.  Nothing here knows what the bodies are: the
 * scenarios say what to watch (observers) and what an engagement is
 * (monitors).
 */
#define _POSIX_C_SOURCE 199309L
#include "dynamics.h"
#include "observe.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

sqDriveDef sq_default_drive_def(void) {
  sqDriveDef d;
  memset(&d, 0, sizeof d);
  d.t_end_s = 0.2;
  d.output_interval_s = 2e-4;
  d.frame_interval_s = 2e-3;
  d.integrator = sq_default_integrator_def();
  d.stop_observer = -1;
  return d;
}

/* The recent history of an engagement for the anchoring test: (travel,
 * place, force) points, the first step in each cell of anchor_travel_mm / 32
 * of travel (cells counted from the engagement's start, so the points do
 * not drift with the step), in a ring (head: the oldest); and the travel of
 * the latest step whose force was below anchor_force_N.  The points rise in
 * travel: a travel that goes back by more than a cell (a force-driven
 * carrier may) starts the window again. */
#define ANCHOR_CELLS 32
#define ANCHOR_POINTS 40 /* > ANCHOR_CELLS + 2: the window and the point before it */
typedef struct {
  double x[ANCHOR_POINTS], s[ANCHOR_POINTS], F[ANCHOR_POINTS];
  double below; /* mm of travel; -inf: none since the window was emptied */
  int n, head;
} AnchorWindow;

static void window_clear(AnchorWindow *a) {
  a->n = a->head = 0;
  a->below = -INFINITY;
}

/* A monitor's working state beside its public result. */
typedef struct {
  double disp0, last_contact, start;
  int on, in;  /* touching now; inside an engagement (not yet over) */
  int held;    /* the last engagement anchored and the contact has not been lost since */
  AnchorWindow aw;
} Monitor;

/* Add the point (travel x, contact place s, force F) to the window if the
 * driver entered a new cell, and decide: over the last anchor_travel_mm the
 * place moved at most anchor_slide_mm, the force stayed at or above
 * anchor_force_N at every step, and it is above its value at the window's
 * start (docs/model.md#anchoring).  The window starts exactly
 * anchor_travel_mm back, its place and force there interpolated between the
 * points around it, so the travel at which a scale anchors converges as the
 * step shrinks. */
static int anchored_now(AnchorWindow *a, const sqEngagementDef *e, double x, double s, double F) {
  if (!isfinite(s) || !isfinite(x)) {
    window_clear(a);
    return 0;
  }
  double cell = e->anchor_travel_mm / ANCHOR_CELLS;
  int last = (a->head + a->n - 1) % ANCHOR_POINTS;
  if (a->n > 0 && x < a->x[last] - cell) window_clear(a); /* the travel went back */
  if (a->n == 0 || floor(x / cell) > floor(a->x[last] / cell)) {
    int k;
    if (a->n < ANCHOR_POINTS) {
      k = (a->head + a->n) % ANCHOR_POINTS;
      a->n++;
    } else {
      k = a->head;
      a->head = (a->head + 1) % ANCHOR_POINTS;
    }
    a->x[k] = x;
    a->s[k] = s;
    a->F[k] = F;
  }
  if (!(F >= e->anchor_force_N)) {
    a->below = x;
    return 0;
  }
  double x0 = x - e->anchor_travel_mm; /* the window's start */
  if (!(a->below < x0)) return 0;
  /* the newest point at or before x0; none: the contact is younger */
  int start = -1;
  for (int i = a->n - 1; i >= 0 && start < 0; i--)
    if (a->x[(a->head + i) % ANCHOR_POINTS] <= x0) start = i;
  if (start < 0) return 0;
  int k0 = (a->head + start) % ANCHOR_POINTS, k1 = (k0 + 1) % ANCHOR_POINTS;
  double x1 = x, s1 = s, F1 = F; /* the point after x0: the next one, or now */
  if (start + 1 < a->n) {
    x1 = a->x[k1];
    s1 = a->s[k1];
    F1 = a->F[k1];
  }
  double w = x1 > a->x[k0] ? (x0 - a->x[k0]) / (x1 - a->x[k0]) : 0.0;
  double s0 = a->s[k0] + w * (s1 - a->s[k0]), F0 = a->F[k0] + w * (F1 - a->F[k0]);
  double lo = fmin(s, s0), hi = fmax(s, s0);
  for (int i = start + 1; i < a->n; i++) {
    int k = (a->head + i) % ANCHOR_POINTS;
    if (a->s[k] < lo) lo = a->s[k];
    if (a->s[k] > hi) hi = a->s[k];
  }
  return hi - lo <= e->anchor_slide_mm && F > F0;
}

/* The monitors' pair sums at the state: each monitor against its target,
 * the target_any ones against their target's group in one pass. */
typedef struct {
  int n_any;
  int *driver_of;  /* per body: index of its target_any monitor, -1 */
  int *group;      /* per monitor: the target group */
  sqPairSum *ps;   /* per monitor */
} Sums;

static int sums_alloc(Sums *u, const sqModel *m, const sqDriveDef *d) {
  memset(u, 0, sizeof *u);
  int n = d->engagement_count > 0 ? d->engagement_count : 1;
  u->driver_of = malloc(sizeof(int) * (size_t)(m->body_count + n));
  u->ps = calloc((size_t)n, sizeof(sqPairSum));
  if (!u->driver_of || !u->ps) return -1;
  u->group = u->driver_of + m->body_count;
  for (int b = 0; b < m->body_count; b++) u->driver_of[b] = -1;
  for (int i = 0; i < d->engagement_count; i++) {
    const sqEngagementDef *e = &d->engagements[i];
    u->group[i] = m->bodies[e->target].group;
    if (e->target_any) {
      u->driver_of[e->driver] = i;
      u->n_any++;
    }
  }
  return 0;
}

static void sums_free(Sums *u) {
  free(u->driver_of);
  free(u->ps);
}

static void sums_update(const sqModel *m, const sqState *s, const sqDriveDef *d, Sums *u) {
  if (u->n_any > 0) sq__group_sums(m, s, u->driver_of, u->group, d->engagement_count, u->ps);
  for (int i = 0; i < d->engagement_count; i++) {
    const sqEngagementDef *e = &d->engagements[i];
    if (!e->target_any) sq__pair_sum(m, s, e->driver, e->target, &u->ps[i]);
  }
}

/* The engagement test of monitor e now, from its pair sum. */
static int engaged_now(const sqModel *m, const sqState *s, const sqScratch *w,
                       const sqEngagementDef *e, const sqPairSum *ps) {
  if (!ps->any) return 0;
  if (e->driver_tip < 0 || e->target_tip < 0) return 1;
  int target = e->target_any ? ps->other : e->target;
  double dx, dy, px, py;
  sq__node_from(m, w, s->y, s->t, e->driver, e->driver_tip, &dx, &dy);
  sq__node_from(m, w, s->y, s->t, target, e->target_tip, &px, &py);
  return dx < px;
}

/* Update every monitor at the accepted state; returns 1 if the run should
 * stop because every stopping monitor is over, 2 because a stopping monitor
 * anchored. */
static int watch(const sqModel *m, const sqState *s, const sqScratch *w, const sqDriveDef *d,
                 Monitor *mon, sqEngagementResult *res, Sums *u) {
  int stoppers = 0, over = 0, anchored = 0;
  sums_update(m, s, d, u);
  for (int i = 0; i < d->engagement_count; i++) {
    const sqEngagementDef *e = &d->engagements[i];
    sqEngagementResult *r = &res[i];
    const sqPairSum *ps = &u->ps[i];
    int on = engaged_now(m, s, w, e, ps);
    mon[i].on = on;
    if (!on) mon[i].held = 0;
    if (on && !mon[i].in && !mon[i].held && (!r->over || e->repeat)) { /* an engagement starts */
      if (!r->engaged) r->first_contact_t_s = s->t;
      r->engaged = 1;
      r->over = 0;
      r->engagements++;
      mon[i].in = 1;
      mon[i].start = s->t;
      double y0;
      sq_state_node(m, s, e->driver, 0, &mon[i].disp0, &y0);
    }
    if (on && mon[i].in) {
      mon[i].last_contact = s->t;
      double bx, by;
      sq_state_node(m, s, e->driver, 0, &bx, &by);
      double sgn = e->reverse ? -1.0 : 1.0, disp = sgn * (bx - mon[i].disp0), F = sgn * ps->fx;
      if (!(disp <= r->max_horizontal_disp_mm)) r->max_horizontal_disp_mm = disp;
      if (!(F <= r->peak_F_N)) r->peak_F_N = F;
      if (!(ps->arc >= r->min_contact_s_mm)) r->min_contact_s_mm = ps->arc;
      if (e->anchor_force_N > 0.0 && anchored_now(&mon[i].aw, e, disp, ps->arc_mean, F)) {
        /* the driver holds: an outcome, not a failure; this engagement is
         * over (another may start, with repeat, once the contact is lost) */
        mon[i].in = 0;
        mon[i].held = 1;
        r->over = r->anchored = 1;
        r->anchor_t_s = s->t;
        r->anchor_s_mm = ps->arc_mean;
        r->anchor_F_N = F;
        r->engaged_time_s += s->t - mon[i].start;
        anchored += e->stop_when_over || e->stop_when_anchored;
      }
    } else {
      window_clear(&mon[i].aw); /* the window holds only an unbroken contact */
    }
    if (mon[i].in && !on && s->t - mon[i].last_contact >= e->hold_s) { /* it is over */
      mon[i].in = 0;
      r->over = 1;
      r->lost_contact_t_s = mon[i].last_contact;
      r->engaged_time_s += mon[i].last_contact - mon[i].start;
    }
    if (e->stop_when_over) {
      stoppers++;
      over += r->over;
    }
  }
  return anchored ? 2 : stoppers > 0 && over == stoppers;
}

/* Every flexible segment turning slower than the drive's rest rate. */
static int at_rest(const sqModel *m, const sqState *s, const sqDriveDef *d) {
  for (int b = 0; b < m->body_count; b++)
    for (int j = 1; j <= m->bodies[b].n && !m->bodies[b].kinematic; j++)
      if (!(fabs(sq_state_rate_rad_s(m, s, b, j)) < d->rest_rate_rad_s)) return 0;
  return 1;
}

static sqStatus check_def(const sqModel *m, const sqDriveDef *d, char *err, size_t err_sz) {
  /* each field refused by name, with its value */
  if (!(d->t_end_s > 0.0) || !isfinite(d->t_end_s) || !(d->output_interval_s > 0.0) ||
      !(d->frame_interval_s > 0.0)) {
    sq__err(err, err_sz,
            "drive: t_end %g s, output interval %g s and frame interval %g s must be > 0 "
            "(t_end finite)",
            d->t_end_s, d->output_interval_s, d->frame_interval_s);
    return SQ_ERR_INPUT;
  }
  if (!(d->max_wall_s >= 0.0) || !(d->max_steps >= 0.0)) {
    sq__err(err, err_sz, "drive: budgets max_wall %g s and max_steps %g must be >= 0 (0: none)",
            d->max_wall_s, d->max_steps);
    return SQ_ERR_INPUT;
  }
  if (!(d->rest_rate_rad_s >= 0.0) || !isfinite(d->rest_after_s)) {
    sq__err(err, err_sz,
            "drive: rest rate %g rad/s must be >= 0 (0: off) and rest_after %g s finite",
            d->rest_rate_rad_s, d->rest_after_s);
    return SQ_ERR_INPUT;
  }
  if (d->observer_count < 0 || (d->observer_count > 0 && !d->observers) ||
      d->engagement_count < 0 || (d->engagement_count > 0 && !d->engagements)) {
    sq__err(err, err_sz, "drive: %d observers and %d engagements: a count must be >= 0, with its table",
            d->observer_count, d->engagement_count);
    return SQ_ERR_INPUT;
  }
  if (d->stop_observer >= d->observer_count || d->stop_observer < -1) {
    sq__err(err, err_sz, "drive: stop_observer %d: must be -1 (none) or an observer, 0 to %d",
            d->stop_observer, d->observer_count - 1);
    return SQ_ERR_INPUT;
  }
  if (d->stop_observer >= 0 && d->observers[d->stop_observer].kind == SQ_OBSERVE_PAIR_STATE) {
    sq__err(err, err_sz, "drive: stop_observer %d (%s): a label, not a value to stop at",
            d->stop_observer,
            d->observers[d->stop_observer].name ? d->observers[d->stop_observer].name : "(unnamed)");
    return SQ_ERR_INPUT;
  }
  if (d->stop_observer >= 0 && !isfinite(d->stop_at)) {
    sq__err(err, err_sz, "drive: stop_at %g: must be finite", d->stop_at);
    return SQ_ERR_INPUT;
  }
  for (int i = 0; i < d->observer_count; i++) {
    sqStatus st = sq__observer_check(m, &d->observers[i], i, d->engagement_count, err, err_sz);
    if (st != SQ_OK) return st;
  }
  for (int i = 0; i < d->engagement_count; i++) {
    const sqEngagementDef *e = &d->engagements[i];
    int nb = m->body_count;
    if (e->driver < 0 || e->driver >= nb || e->target < 0 || e->target >= nb ||
        e->driver_tip > (e->driver >= 0 && e->driver < nb ? m->bodies[e->driver].n : 0) ||
        e->target_tip > (e->target >= 0 && e->target < nb ? m->bodies[e->target].n : 0) ||
        !(e->hold_s >= 0.0)) {
      sq__err(err, err_sz, "engagement %d: driver %d, target %d, tips %d, %d, hold %g s: out of "
                           "range for this world", i, e->driver, e->target, e->driver_tip,
              e->target_tip, e->hold_s);
      return SQ_ERR_INPUT;
    }
    if (!(isfinite(e->anchor_force_N) && e->anchor_force_N >= 0.0) ||
        (e->anchor_force_N > 0.0 &&
         !(isfinite(e->anchor_travel_mm) && e->anchor_travel_mm > 0.0 &&
           isfinite(e->anchor_slide_mm) && e->anchor_slide_mm >= 0.0))) {
      sq__err(err, err_sz,
              "engagement %d: anchoring force %g N must be >= 0 (0: off), and then its travel "
              "%g mm > 0 and slide %g mm >= 0",
              i, e->anchor_force_N, e->anchor_travel_mm, e->anchor_slide_mm);
      return SQ_ERR_INPUT;
    }
  }
  return SQ_OK;
}

typedef struct {
  int n;
  const char **names;
  sqValueKind *kinds;
  double *values, *raw;
  const char **texts;
  double *start;   /* per observer: its raw value when its monitor started */
  int *have_start;
  int needs_rhs;   /* some observer reads forces a right-hand side computes */
  sqScratch w;     /* for that right-hand side */
  double *dydt;
} RowBuf;

static int row_alloc(RowBuf *b, const sqModel *m, const sqDriveDef *d) {
  int n = d->observer_count > 0 ? d->observer_count : 1;
  for (int i = 0; i < d->observer_count; i++) b->needs_rhs |= sq__observer_needs_rhs(&d->observers[i]);
  if (b->needs_rhs) {
    if (sq__scratch_init(&b->w, m) != SQ_OK) return -1;
    b->dydt = calloc((size_t)(2 * m->dof + 1), sizeof(double));
    if (!b->dydt) return -1;
  }
  b->n = d->observer_count;
  b->names = calloc((size_t)n, sizeof(char *));
  b->texts = calloc((size_t)n, sizeof(char *));
  b->kinds = calloc((size_t)n, sizeof(sqValueKind));
  b->values = calloc((size_t)n * 3, sizeof(double));
  b->have_start = calloc((size_t)n, sizeof(int));
  if (!b->names || !b->texts || !b->kinds || !b->values || !b->have_start) return -1;
  b->raw = b->values + n;
  b->start = b->raw + n;
  for (int i = 0; i < b->n; i++) {
    const sqObserverDef *o = &d->observers[i];
    b->names[i] = o->name;
    b->kinds[i] = o->kind == SQ_OBSERVE_PAIR_STATE          ? SQ_VALUE_TEXT
                  : o->kind == SQ_OBSERVE_ACTIVE_CONTACTS ||
                          o->kind == SQ_OBSERVE_ENGAGED     ? SQ_VALUE_COUNT
                                                            : SQ_VALUE_NUMBER;
  }
  return 0;
}

static void row_free(RowBuf *b) {
  if (b->needs_rhs) sq__scratch_free(&b->w);
  free(b->dydt);
  free(b->names);
  free(b->texts);
  free(b->kinds);
  free(b->values);
  free(b->have_start);
}

/* The carriers' forces at the state, if an observer reads them: one
 * right-hand side (not counted in the state's statistics). */
static const double *row_forces(const sqModel *m, sqState *s, RowBuf *b) {
  if (!b->needs_rhs) return NULL;
  if (sq__contact_ensure(m, s, &b->w) != SQ_OK) return NULL;
  return sq__rhs(m, s->t, s->y, b->dydt, &b->w, s) == 0 ? b->w.cf : NULL;
}

/* Take each since_engagement observer's start value when its monitor has
 * just started. */
static void take_starts(const sqModel *m, sqState *s, const sqDriveDef *d, RowBuf *b,
                        const sqEngagementResult *res, int engaged_count, int anchored_count) {
  const double *cf = NULL;
  int have_cf = 0;
  for (int i = 0; i < b->n; i++) {
    const sqObserverDef *o = &d->observers[i];
    if (o->since_engagement < 0 || b->have_start[i] || !res[o->since_engagement].engaged) continue;
    const char *label;
    if (!have_cf && sq__observer_needs_rhs(o)) {
      cf = row_forces(m, s, b);
      have_cf = 1;
    }
    b->start[i] = sq__observe_raw(m, s, o, engaged_count, anchored_count, cf, &label);
    b->have_start[i] = 1;
  }
}

static void row_fill(const sqModel *m, sqState *s, const sqDriveDef *d, RowBuf *b,
                     int engaged_count, int anchored_count) {
  const double *cf = row_forces(m, s, b);
  for (int i = 0; i < b->n; i++) {
    const sqObserverDef *o = &d->observers[i];
    const char *label;
    double v = sq__observe_raw(m, s, o, engaged_count, anchored_count, cf, &label);
    b->raw[i] = v;
    if (o->scale != 1.0) v = o->scale * v;
    if (o->offset != 0.0) v += o->offset;
    if (o->minus >= 0) v -= b->values[o->minus];
    if (o->since_engagement >= 0) v = b->have_start[i] ? v - b->start[i] : NAN;
    b->values[i] = v;
    b->texts[i] = label;
  }
}

sqStatus sq_drive(const sqModel *m, sqState *s, const sqDriveDef *d, const sqDriveCallbacks *cb,
                  sqDriveResult *res, char *err, size_t err_sz) {
  sqEngagementResult *eng = res->engagements;
  memset(res, 0, sizeof *res);
  res->engagements = eng;
  res->fail_t_s = NAN;
  res->stable_dt_s = res->min_stable_dt_s = INFINITY;
  snprintf(res->end_reason, sizeof res->end_reason, "t_end");
  sqStatus st = check_def(m, d, err, err_sz);
  if (st == SQ_OK && !sq__state_of(m, s)) {
    sq__err(err, err_sz, "drive: the state was made for another model (sq_state_new)");
    st = SQ_ERR_INPUT;
  }
  if (st == SQ_OK && d->engagement_count > 0 && !eng) {
    sq__err(err, err_sz, "drive: the result needs room for %d engagements", d->engagement_count);
    st = SQ_ERR_INPUT;
  }
  if (st != SQ_OK) return res->status = st;
  for (int i = 0; i < d->engagement_count; i++) {
    memset(&eng[i], 0, sizeof eng[i]);
    eng[i].first_contact_t_s = eng[i].lost_contact_t_s = eng[i].max_horizontal_disp_mm = NAN;
    eng[i].min_contact_s_mm = eng[i].final_contact_s_mm = eng[i].final_F_N = NAN;
    eng[i].anchor_t_s = eng[i].anchor_s_mm = eng[i].anchor_F_N = NAN;
  }
  res->max_overlap_mm = s->max_overlap;
  sqIntegrator *in = NULL;
  if ((st = sq_integrator_new(m, &d->integrator, &in, err, err_sz)) != SQ_OK)
    return res->status = st;
  Monitor *mon = calloc((size_t)(d->engagement_count + 1), sizeof *mon);
  RowBuf row;
  memset(&row, 0, sizeof row);
  Sums sums;
  if (sums_alloc(&sums, m, d) != 0 || !mon || row_alloc(&row, m, d) != 0) {
    st = SQ_ERR_NOMEM;
    goto out;
  }
  for (int i = 0; i < d->engagement_count; i++) {
    mon[i].last_contact = -1.0;
    window_clear(&mon[i].aw);
  }

  double t_end = d->t_end_s, wall0 = now_s();
  double next_out = 0.0, next_frame = 0.0, next_prog = 0.0;
  long k_out = 0, k_frame = 0;
  sqStatus run_st = SQ_OK;
  /* the state of the last row and frame: a step that failed without moving
   * the state (e.g. SQ_ERR_UNSTABLE) ends the run at a state already
   * written, which is not written again */
  uint64_t row_steps = UINT64_MAX, frame_steps = UINT64_MAX;
  double row_t = NAN, frame_t = NAN;
  for (;;) {
    int stop = watch(m, s, sq__integrator_scratch(in), d, mon, eng, &sums);
    int engaged_count = 0, anchored_count = 0;
    for (int i = 0; i < d->engagement_count; i++) {
      engaged_count += mon[i].on;
      anchored_count += eng[i].anchored;
    }
    take_starts(m, s, d, &row, eng, engaged_count, anchored_count);
    if (stop && strcmp(res->end_reason, "t_end") == 0)
      snprintf(res->end_reason, sizeof res->end_reason, stop == 2 ? "anchored" : "lost_contact");
    int mid = sq__integrator_mid_step(in, s); /* rows and frames wait for the grid point */
    int due = s->t >= next_out - 1e-9 * d->output_interval_s && !mid;
    if (due && d->rest_rate_rad_s > 0.0 && s->t >= d->rest_after_s && at_rest(m, s, d)) {
      stop = 1;
      snprintf(res->end_reason, sizeof res->end_reason, "at_rest");
    }
    if (due && d->stop_observer >= 0 && !stop) { /* an observer's limit */
      const sqObserverDef *o = &d->observers[d->stop_observer];
      const char *label;
      double v = sq__observe_raw(m, s, o, engaged_count, anchored_count, row_forces(m, s, &row),
                                 &label) * o->scale + o->offset;
      if (d->stop_below ? v <= d->stop_at : v >= d->stop_at) {
        stop = 1;
        snprintf(res->end_reason, sizeof res->end_reason, "%s",
                 d->stop_reason ? d->stop_reason : "limit");
      }
    }
    int at_end = s->t >= t_end || run_st != SQ_OK || stop;
    int sampled = 0;
    int moved_row = s->stats.steps != row_steps || !(s->t == row_t),
        moved_frame = s->stats.steps != frame_steps || !(s->t == frame_t);
    if (cb && cb->sample && (due || at_end) && moved_row) {
      row_steps = s->stats.steps;
      row_t = s->t;
      row_fill(m, s, d, &row, engaged_count, anchored_count);
      sqRow r = {row.n, row.names, row.kinds, row.values, row.texts};
      if (cb->sample(cb->user, &r)) {
        run_st = SQ_ERR_INTERRUPTED;
        at_end = 1;
      }
      sampled = 1;
    }
    if (d->exact_outputs) {
      if (due) next_out += d->output_interval_s; /* the times of stepping to each in turn */
    } else if (sampled) {
      next_out = (double)(++k_out) * d->output_interval_s;
    }
    if (cb && cb->frame && ((s->t >= next_frame - 1e-9 * d->frame_interval_s && !mid) || at_end) &&
        moved_frame) {
      frame_steps = s->stats.steps;
      frame_t = s->t;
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
    double tprev = s->t, target = d->exact_outputs && next_out < t_end ? next_out : t_end;
    sqStatus sst = sq_step(m, s, in, target);
    if (s->max_overlap > res->max_overlap_mm) res->max_overlap_mm = s->max_overlap;
    if (sst != SQ_OK) {
      run_st = sst;
      /* the contact checks look at the accepted step; the others refuse it */
      res->fail_t_s = sst == SQ_ERR_PENETRATION || sst == SQ_ERR_CROSSING ? s->t : tprev;
    }
  }
  if (run_st != SQ_OK) {
    snprintf(res->end_reason, sizeof res->end_reason, "%s", sq_status_name(run_st));
    if (!isfinite(res->fail_t_s)) res->fail_t_s = s->t;
  }
  sums_update(m, s, d, &sums);
  for (int i = 0; i < d->engagement_count; i++) {
    const sqEngagementDef *e = &d->engagements[i];
    sqEngagementResult *r = &eng[i];
    const sqPairSum *ps = &sums.ps[i];
    int on = engaged_now(m, s, sq__integrator_scratch(in), e, ps);
    r->final_F_N = ps->any ? (e->reverse ? -ps->fx : ps->fx) : 0.0;
    r->final_contact_s_mm = ps->arc;
    if (mon[i].in) { /* still inside one: it counts to its last contact */
      if (!on) r->lost_contact_t_s = mon[i].last_contact;
      r->engaged_time_s += mon[i].last_contact - mon[i].start;
    }
    if (!r->engaged) r->peak_F_N = NAN;
  }
  res->status = run_st;
  res->t_end_s = s->t;
  res->stable_dt_s = sq_integrator_stable_dt_s(in);
  res->min_stable_dt_s = sq_integrator_min_stable_dt_s(in);
  res->stats = s->stats;
  res->wall_s = now_s() - wall0;
  st = run_st;
out:
  sums_free(&sums);
  row_free(&row);
  free(mon);
  sq_integrator_free(in);
  return res->status = st;
}
