/*
 * run.c: a run file's kind -> its scenario's scene -> model and state ->
 * sq_drive -> the run's result (named values) and, for a failure, what to
 * change.  The only place that knows both run-file keys and the driver.
 */
#include "observe.h"
#include "scenario.h"
#include "state.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef sqStatus (*SceneFn)(const sqRun *, sqScene *, char *, size_t);

/* The result values of the paper's kinds, and the columns of summary.csv
 * and sweep.csv that show them (docs/formats.md). */
static const char *const summary_cols[] = {"engaged", "first_contact_t_s", "lost_contact_t_s",
                                           "max_horizontal_disp_mm", "peak_F_N",
                                           "min_contact_s_mm", "end_reason", "steps",
                                           "rhs_evals", NULL};
static const char *const sweep_cols[] = {"engaged", "max_horizontal_disp_mm", "peak_F_N",
                                         "min_contact_s_mm", "first_contact_t_s",
                                         "lost_contact_t_s", "final_opening_deg", "final_F_N",
                                         "end_reason", "steps", NULL};
/* The load cell's: the final state is the measurement (Table 3). */
static const char *const lc_summary_cols[] = {
    "engaged", "first_contact_t_s", "lost_contact_t_s", "max_horizontal_disp_mm", "peak_F_N",
    "min_contact_s_mm", "final_opening_deg", "final_F_N", "final_W_N", "final_contact_s_mm",
    "end_reason", "steps", "rhs_evals", NULL};
static const char *const lc_sweep_cols[] = {
    "engaged", "final_opening_deg", "final_F_N", "final_W_N", "final_contact_s_mm", "peak_F_N",
    "min_contact_s_mm", "lost_contact_t_s", "end_reason", "steps", NULL};
/* The belly's (docs/formats.md#belly). */
static const char *const belly_summary_cols[] = {"held", "mu_eff", "peak_resisting_F_N",
                                                 "max_engaged_scales", "slide_mm", "end_reason",
                                                 "steps", "rhs_evals", NULL};
static const char *const belly_sweep_cols[] = {"held", "mu_eff", "peak_resisting_F_N",
                                               "mean_resisting_F_N", "mean_normal_W_N",
                                               "max_engaged_scales", "anchored_scales",
                                               "slide_mm", "end_reason", "steps", NULL};

typedef struct {
  SceneFn scene;
  const char *const *summary, *const *sweep;
} KindDef;

static const KindDef kinds[SQ_KIND_COUNT] = {
    {sq__scene_engagement, summary_cols, sweep_cols},
    {sq__scene_glass_arm, summary_cols, sweep_cols},
    {sq__scene_load_cell, lc_summary_cols, lc_sweep_cols},
    {sq__scene_belly, belly_summary_cols, belly_sweep_cols},
};

int sq_run_columns(const sqRun *r, unsigned which, const char *const **names) {
  const KindDef *k = &kinds[r->p.kind];
  const char *const *c = which == SQ_SHOW_SWEEP ? k->sweep : k->summary;
  int n = 0;
  while (c[n]) n++;
  *names = c;
  return n;
}

const sqValue *sq_result_find(const sqRunResult *r, const char *name) {
  for (int i = 0; i < r->count; i++)
    if (strcmp(r->values[i].name, name) == 0) return &r->values[i];
  return NULL;
}

double sq_result_number(const sqRunResult *r, const char *name) {
  const sqValue *v = sq_result_find(r, name);
  return v && v->kind != SQ_VALUE_TEXT ? v->number : NAN;
}

/* What went wrong and which key to change. */
static void advise(sqRunResult *res, sqStatus st, double t, const sqRunParams *d, double stable_dt) {
  char *m = res->message;
  size_t n = sizeof res->message;
  switch (st) {
  case SQ_ERR_UNSTABLE:
    snprintf(m, n,
             "at t = %.9g s the step %.3g s is beyond RK4's stability limit for the stiffest "
             "mode then (springs and contacts): the largest stable step there is %.3g s; use "
             "integrator.dt_s = %.2g or less",
             t, d->dt_s, stable_dt, 0.5 * stable_dt);
    break;
  case SQ_ERR_ENERGY:
    snprintf(m, n,
             "at t = %.9g s the energy grew although nothing drives the system: the step %.3g s "
             "is unstable; try integrator.dt_s = %.3g",
             t, d->dt_s, d->dt_s / 4);
    break;
  case SQ_ERR_NONFINITE:
  case SQ_ERR_SOLVE:
    snprintf(m, n,
             "at t = %.9g s the state became non-finite (NaN or Inf): the step %.3g s is above "
             "the stable limit for these stiffnesses; try integrator.dt_s = %.3g",
             t, d->dt_s, d->dt_s / 4);
    break;
  case SQ_ERR_PENETRATION:
    snprintf(m, n,
             "at t = %.9g s a contact overlap passed contact.penetration_limit_mm = %g mm (a "
             "contact force above %.3g N), where the penalty model stops meaning anything. If a "
             "smaller integrator.dt_s (e.g. %.3g) fails at the same time, the bodies are jammed: "
             "a larger contact.Kn_N_per_mm only postpones it",
             t, d->penetration_limit_mm, d->Kn_N_per_mm * (d->penetration_limit_mm), d->dt_s / 4);
    break;
  case SQ_ERR_CROSSING:
    snprintf(m, n,
             "at t = %.9g s two bodies' centre lines crossed where no node was in contact: the "
             "node-to-segment rule (contact.geometry = centerline) cannot see such a crossing; use "
             "contact.geometry = surface, or a smaller integrator.dt_s (e.g. %.3g) if a node "
             "jumped the tracking band in one step",
             t, d->dt_s / 4);
    break;
  case SQ_ERR_STEP_COLLAPSE:
    snprintf(m, n,
             "at t = %.9g s the adaptive step collapsed: loosen integrator.abs_tol/rel_tol or use "
             "rk4 with a small integrator.dt_s",
             t);
    break;
  case SQ_ERR_BUDGET:
    snprintf(m, n,
             "at t = %.9g s the step or wall-time budget was spent (run.max_steps, "
             "run.max_wall_s): raise it or shorten run.t_end_s",
             t);
    break;
  case SQ_ERR_INTERRUPTED: snprintf(m, n, "interrupted at t = %.9g s", t); break;
  default: snprintf(m, n, "at t = %.9g s: %s", t, sq_status_message(st));
  }
}

/* The scene, model and state of a run at t = 0, contacts found.  On
 * failure nothing is left allocated. */
static sqStatus setup(const sqRun *r, sqScene *sc, sqModel **mp, sqState **sp, char *err,
                      size_t err_sz) {
  *mp = NULL;
  *sp = NULL;
  sqStatus st = kinds[r->p.kind].scene(r, sc, err, err_sz);
  if (st != SQ_OK) {
    sq__scene_free(sc);
    return st == SQ_ERR_IO ? SQ_ERR_INPUT : st; /* an unreadable input file is bad input */
  }
  sqWorldDef w = sq_default_world_def();
  w.body_count = sc->nb;
  w.bodies = sc->bodies;
  w.pair_count = sc->npairs;
  w.pairs = sc->pairs;
  w.contact = sc->contact;
  w.carrier_count = sc->ncarriers;
  w.carriers = sc->carriers;
  w.gravity_mm_s2[0] = sc->gravity[0];
  w.gravity_mm_s2[1] = sc->gravity[1];
  sqModel *m = NULL;
  sqState *s = NULL;
  if ((st = sq_model_build(&w, &m, err, err_sz)) != SQ_OK) goto fail;
  if ((st = sq_state_new(m, &s)) != SQ_OK) goto fail;
  for (int i = 0; i < sc->nbent; i++) sq_state_set_angles(m, s, sc->bent[i], sc->bent_angles);
  if ((st = sq_state_refresh_contacts(m, s)) != SQ_OK && st != SQ_ERR_NOMEM) {
    if (st == SQ_ERR_CROSSING)
      sq__err(err, err_sz,
              "the bodies' centre lines already cross at t = 0 where no node is in contact; "
              "start them apart (the path's first point, the pillar's position)");
    else
      sq__err(err, err_sz,
              "contact.penetration_limit_mm: the bodies already overlap by %.3g mm at t = 0, more "
              "than the limit %g mm; start them apart (the path's first point, the pillar's "
              "position) or raise the limit",
              sq_state_max_overlap_mm(s), r->p.penetration_limit_mm);
    st = SQ_ERR_INPUT;
    goto fail;
  }
  if (st != SQ_OK) goto fail;
  *mp = m;
  *sp = s;
  return SQ_OK;
fail:
  sq_state_free(s);
  sq_model_free(m);
  sq__scene_free(sc);
  return st;
}

static void drive_def_of(const sqRun *r, const sqScene *sc, sqDriveDef *dd) {
  const sqRunParams *d = &r->p;
  *dd = sq_default_drive_def();
  dd->t_end_s = sc->t_end_s;
  dd->output_interval_s = d->output_interval_s;
  dd->frame_interval_s = d->frame_interval_s;
  dd->max_wall_s = d->max_wall_s;
  dd->max_steps = d->max_steps;
  dd->integrator.kind = (sqIntegratorKind)d->method;
  dd->integrator.dt_s = d->dt_s;
  dd->integrator.abs_tol = d->abs_tol;
  dd->integrator.rel_tol = d->rel_tol;
  dd->integrator.check_every = d->check_every;
  dd->integrator.contact_events = d->contact_events;
  dd->integrator.switch_ratio = d->switch_ratio;
  /* the implicit and automatic methods land on every output time (their steps are long) */
  dd->exact_outputs = d->method == SQ_INTEGRATOR_IMPLICIT || d->method == SQ_INTEGRATOR_AUTO;
  dd->observer_count = sc->nobs;
  dd->observers = sc->obs;
  dd->engagement_count = sc->neng;
  dd->engagements = sc->eng;
  dd->stop_observer = sc->stop_observer;
  dd->stop_below = sc->stop_below;
  dd->stop_at = sc->stop_at;
  dd->stop_reason = sc->stop_reason;
}

sqStatus sq_run_check(const sqRun *r, char *err, size_t err_sz) {
  sqStatus st = sq_run_validate(r, err, err_sz);
  if (st != SQ_OK) return st;
  sqScene sc;
  sqModel *m;
  sqState *s;
  if ((st = setup(r, &sc, &m, &s, err, err_sz)) != SQ_OK) return st;
  sqDriveDef dd;
  drive_def_of(r, &sc, &dd);
  sqIntegrator *in = NULL;
  st = sq_integrator_new(m, &dd.integrator, &in, err, err_sz);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
  sq__scene_free(&sc);
  return st;
}

/* The rows a run's result is computed from pass through here on their
 * way to the caller's sample callback. */
typedef struct {
  const sqRunCallbacks *user;
  sqBellyRows *rows;
} RunCtx;

static int run_sample(void *u, const sqRow *row) {
  RunCtx *c = u;
  if (c->rows && sq__belly_rows_add(c->rows, row) != 0) return 1;
  return c->user && c->user->sample ? c->user->sample(c->user->user, row) : 0;
}
static int run_frame(void *u, const sqModel *m, const sqState *s) {
  RunCtx *c = u;
  return c->user->frame(c->user->user, m, s);
}
static void run_progress(void *u, double t, double t_end) {
  RunCtx *c = u;
  c->user->progress(c->user->user, t, t_end);
}
static int run_table(void *u, const char *table, const sqRow *row) {
  const sqRunCallbacks *cb = u;
  return cb && cb->table ? cb->table(cb->user, table, row) : 0;
}

/* The values of the kinds that watch one engagement (the paper's). */
static void engagement_result(const sqRun *r, const sqScene *sc, const sqModel *m,
                              const sqState *s, const sqDriveResult *dr, sqRunResult *res) {
  const sqEngagementResult *e = &dr->engagements[0];
  sq__result_add(res, "engaged", SQ_VALUE_BOOL, e->engaged);
  sq__result_add(res, "first_contact_t_s", SQ_VALUE_NUMBER, e->first_contact_t_s);
  sq__result_add(res, "lost_contact_t_s", SQ_VALUE_NUMBER, e->lost_contact_t_s);
  sq__result_add(res, "max_horizontal_disp_mm", SQ_VALUE_NUMBER, e->max_horizontal_disp_mm);
  sq__result_add(res, "peak_F_N", SQ_VALUE_NUMBER, e->peak_F_N);
  sq__result_add(res, "min_contact_s_mm", SQ_VALUE_NUMBER, e->min_contact_s_mm);
  double opening = NAN;
  if (sc->scale >= 0)
    opening = -sq_state_angle_rad(m, s, sc->scale, 1) / SQ_DEG + r->p.belly_angle_deg;
  sq__result_add(res, "final_opening_deg", SQ_VALUE_NUMBER, opening);
  sq__result_add(res, "final_F_N", SQ_VALUE_NUMBER, e->final_F_N);
  /* the vertical force the driver exerts on the target at the end (the W_N
   * column's sign: on the load-cell arm, + up), for eq. 8's W */
  sqPairSum ps;
  sq__pair_sum(m, s, sc->eng[0].driver, sc->eng[0].target, &ps);
  sq__result_add(res, "final_W_N", SQ_VALUE_NUMBER, ps.any ? ps.fy : 0.0);
  sq__result_add(res, "final_contact_s_mm", SQ_VALUE_NUMBER, e->final_contact_s_mm);
  /* anchoring (docs/model.md#anchoring): when, where along the target, the force */
  sq__result_add(res, "anchor_t_s", SQ_VALUE_NUMBER, e->anchor_t_s);
  sq__result_add(res, "anchor_s_mm", SQ_VALUE_NUMBER, e->anchor_s_mm);
  sq__result_add(res, "anchor_F_N", SQ_VALUE_NUMBER, e->anchor_F_N);
}

/* Append one line to buf (n bytes, k used); returns the new length. */
static size_t note(char *buf, size_t n, size_t k, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static size_t note(char *buf, size_t n, size_t k, const char *fmt, ...) {
  if (k + 1 >= n) return k;
  va_list ap;
  va_start(ap, fmt);
  int w = vsnprintf(buf + k, n - k, fmt, ap);
  va_end(ap);
  if (w < 0) return k;
  k = k + (size_t)w < n ? k + (size_t)w : n - 1;
  if (k + 1 < n) buf[k++] = '\n', buf[k] = '\0';
  return k;
}

int sq_run_notes(const sqRun *r, char *buf, size_t n) {
  if (n == 0) return 0;
  buf[0] = '\0';
  double kind;
  const sqRunParams *d = &r->p;
  if (sq_run_get(r, "path.kind", &kind) != SQ_OK || (int)kind != SQ_RUNPATH_TABLE) return 0;
  char path[2200], err[1024];
  sq__run_path(r, d->path_file, path, sizeof path);
  int count, lines = 0;
  double *t, *x, *y;
  sqPathInfo in;
  if (sq_path_read_info(path, d->path_time_unit_s, d->path_length_unit_mm, &count, &t, &x, &y, &in,
                        err, sizeof err) != SQ_OK)
    return 0;
  sq_free(t);
  size_t k = 0;
  if (in.time_unit_from_header || in.length_unit_from_header) {
    char tu[96] = "", lu[96] = "";
    if (in.time_unit_from_header)
      snprintf(tu, sizeof tu, "t in %s (path.time_unit_s = %g)", in.time_unit, in.time_unit_s);
    if (in.length_unit_from_header)
      snprintf(lu, sizeof lu, "x and y in %s (path.length_unit_mm = %g)", in.length_unit,
               in.length_unit_mm);
    k = note(buf, n, k, "%s: units from its header: %s%s%s", path, tu, *tu && *lu ? ", " : "", lu);
    lines++;
  }
  if (in.skipped_rows) {
    k = note(buf, n, k, "%s:%d: %d row%s with an empty t, x or y cell (unmarked frames) skipped",
             path, in.first_skipped_line, in.skipped_rows, in.skipped_rows == 1 ? "" : "s");
    lines++;
  }
  if (in.duplicate_rows) {
    k = note(buf, n, k, "%s:%d: %d duplicated frame%s (a row repeating the row before) dropped",
             path, in.first_duplicate_line, in.duplicate_rows, in.duplicate_rows == 1 ? "" : "s");
    lines++;
  }
  if (in.missing_frames) {
    k = note(buf, n, k,
             "%s:%d: %d frame%s missing: the rows are %g s apart, this one comes %g s after the "
             "one before (the path is interpolated across)",
             path, in.first_gap_line, in.missing_frames, in.missing_frames == 1 ? "" : "s",
             in.frame_interval_s, in.first_gap_s);
    lines++;
  }
  return lines;
}

sqStatus sq_run_execute(const sqRun *r, const sqRunCallbacks *cb, sqRunResult *res, char *err,
                        size_t err_sz) {
  memset(res, 0, sizeof *res);
  res->fail_t_s = NAN;
  sqStatus st = sq_run_validate(r, err, err_sz);
  if (st != SQ_OK) return res->status = st;
  sqScene sc;
  sqModel *m;
  sqState *s;
  if ((st = setup(r, &sc, &m, &s, err, err_sz)) != SQ_OK) return res->status = st;
  sqDriveDef dd;
  drive_def_of(r, &sc, &dd);
  int belly = r->p.kind == SQ_KIND_BELLY;
  sqBellyRows rows;
  memset(&rows, 0, sizeof rows);
  RunCtx ctx = {cb, belly ? &rows : NULL};
  sqRunCallbacks own;
  memset(&own, 0, sizeof own);
  if (cb) own = *cb;
  if (belly) { /* its result needs the rows */
    own.sample = run_sample;
    own.frame = cb && cb->frame ? run_frame : NULL;
    own.progress = cb && cb->progress ? run_progress : NULL;
    own.user = &ctx;
  }
  sqEngagementResult *eng = calloc((size_t)(sc.neng > 0 ? sc.neng : 1), sizeof *eng);
  sqDriveResult dr;
  dr.engagements = eng;
  if (!eng) {
    st = SQ_ERR_NOMEM;
    goto out;
  }
  st = sq_drive(m, s, &dd, cb || belly ? &own : NULL, &dr, err, err_sz);
  if (st == SQ_ERR_INPUT || st == SQ_ERR_NOMEM) goto out;
  res->status = dr.status;
  snprintf(res->end_reason, sizeof res->end_reason, "%s", dr.end_reason);
  res->fail_t_s = dr.fail_t_s;
  res->wall_s = dr.wall_s;
  if (dr.status != SQ_OK) advise(res, dr.status, dr.fail_t_s, &r->p, dr.stable_dt_s);
  if (belly) {
    if (sq__belly_result(r, &sc, &rows, &dr, res, run_table, (void *)cb) != 0 && dr.status == SQ_OK)
      res->status = dr.status = SQ_ERR_INTERRUPTED;
  } else {
    engagement_result(r, &sc, m, s, &dr, res);
  }
  sq__result_add_text(res, "end_reason", dr.end_reason);
  sq__result_add(res, "steps", SQ_VALUE_COUNT, (double)dr.stats.steps);
  sq__result_add(res, "rhs_evals", SQ_VALUE_COUNT, (double)dr.stats.rhs_evals);
  sq__result_add(res, "dt_s", SQ_VALUE_NUMBER, r->p.dt_s);
  sq__result_add(res, "min_stable_dt_s", SQ_VALUE_NUMBER, dr.min_stable_dt_s);
  sq__result_add(res, "max_overlap_mm", SQ_VALUE_NUMBER, dr.max_overlap_mm);
  /* the implicit method's work (0 for the others): Jacobians, contact
   * events, restarts, mode changes no root located */
  sq__result_add(res, "jac_evals", SQ_VALUE_COUNT, (double)s->work.jac_evals);
  sq__result_add(res, "events", SQ_VALUE_COUNT, (double)s->work.events);
  sq__result_add(res, "restarts", SQ_VALUE_COUNT, (double)s->work.restarts);
  sq__result_add(res, "unlocated_events", SQ_VALUE_COUNT, (double)s->work.unlocated);
  /* the automatic method's split (0 for the others) */
  sq__result_add(res, "rk4_steps", SQ_VALUE_COUNT, (double)s->work.rk4_steps);
  sq__result_add(res, "switches", SQ_VALUE_COUNT, (double)s->work.switches);
  st = dr.status;
out:
  free(eng);
  sq__belly_rows_free(&rows);
  sq__scene_free(&sc);
  sq_state_free(s);
  sq_model_free(m);
  return res->status = st;
}
