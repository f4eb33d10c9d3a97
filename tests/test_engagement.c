/* test_engagement.c: the paper's engagement experiments, from the shipped
 * example files (Figs. 3b, 4, 5).
 * - the glass arm's initial slope equals 3EI/a^3 and falls as a rises;
 * - the active scale first slides down the pillar, then up, engaged over
 *   more than 1 mm of base displacement;
 * - the passive scale only slides up and loses contact far sooner, for
 *   k_base from 2 to 12 N*mm/rad;
 * - the shipped examples keep the distances they had before rounded joints
 *   and the cap rule (issue 9) within 2 %;
 * - the glass arm's force curve has no dip: no sample more than 2 % below
 *   the mean of its two neighbours;
 * - a scale whose tip slides into the corner between the floor and the
 *   pillar's root, and wedges there while its base keeps coming, anchors:
 *   end_reason anchored, status ok, every contact within the penalty range;
 * - in a world built in C, a stopping monitor's anchoring ends the run at
 *   once, a monitor that does not stop it records its anchoring;
 * - results converge as the time step halves;
 * - the automatic method hands over to RK4 and back, and meets issue 11's
 *   summary bounds against RK4 with fewer right-hand sides. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

#define MAXS 4000

typedef struct {
  int n;
  double disp[MAXS], F[MAXS], s[MAXS];
} Rows;

static int column(const sqRow *r, const char *name) {
  for (int i = 0; i < r->count; i++)
    if (!strcmp(r->names[i], name)) return i;
  return -1;
}

static int keep(void *user, const sqRow *r) {
  Rows *rw = user;
  int cd = column(r, "base_disp_mm"), cf = column(r, "F_N"), cs = column(r, "contact_s_mm");
  if (rw->n < MAXS && isfinite(r->values[cd])) {
    rw->disp[rw->n] = r->values[cd];
    rw->F[rw->n] = r->values[cf];
    rw->s[rw->n] = r->values[cs];
    rw->n++;
  }
  return 0;
}

typedef struct {
  double disp, peak, min_s;
  char end[64];
} Summary;

static Summary run_def(const sqRun *d, const char *what, Rows *rows) {
  char err[1024] = "";
  sqRunCallbacks cb;
  memset(&cb, 0, sizeof cb);
  cb.sample = keep;
  cb.user = rows;
  if (rows) rows->n = 0;
  sqRunResult res;
  sqStatus st = sq_run_execute(d, rows ? &cb : NULL, &res, err, sizeof err);
  CHECK(st == SQ_OK, "%s: %s %s %s", what, sq_status_name(st), err, res.message);
  Summary s = {sq_result_number(&res, "max_horizontal_disp_mm"), sq_result_number(&res, "peak_F_N"),
               sq_result_number(&res, "min_contact_s_mm"), ""};
  snprintf(s.end, sizeof s.end, "%s", res.end_reason);
  return s;
}

static Summary run(const char *example, const char *k1, const char *v1, const char *k2,
                   const char *v2, Rows *rows) {
  char path[1024], err[1024] = "";
  snprintf(path, sizeof path, "%s/examples/%s", SQUAMA_SOURCE_DIR, example);
  sqRun *d;
  CHECK(sq_run_load(path, &d, err, sizeof err) == SQ_OK, "load %s: %s", example, err);
  if (k1) CHECK(sq_run_set(d, k1, v1, err, sizeof err) == SQ_OK, "set: %s", err);
  if (k2) CHECK(sq_run_set(d, k2, v2, err, sizeof err) == SQ_OK, "set: %s", err);
  Summary s = run_def(d, example, rows);
  sq_run_free(d);
  return s;
}

/* least-squares slope of F against displacement near zero: over
 * 0.002 < disp < 0.03 mm the face tilts by < 1 deg, so friction (which adds
 * about mu * tilt to F) stays below 0.5 % */
static double initial_slope(const Rows *r) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int i = 0; i < r->n; i++) {
    if (r->disp[i] <= 0.002 || r->disp[i] > 0.03) continue;
    sx += r->disp[i];
    sy += r->F[i];
    sxx += r->disp[i] * r->disp[i];
    sxy += r->disp[i] * r->F[i];
    n++;
  }
  CHECK(n >= 5, "%d points for the slope", n);
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* the glass arm at 2 mm/s (quasi-static: the pillar's first period is
 * 0.65 ms) over its first 0.04 mm, finely sampled */
static double slow_slope(const char *example, const char *segments, const char *dt, Rows *rows) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/examples/%s", SQUAMA_SOURCE_DIR, example);
  sqRun *d;
  CHECK(sq_run_load(path, &d, err, sizeof err) == SQ_OK, "%s", err);
  sq_run_set(d, "pillar.segments", segments, err, sizeof err);
  sq_run_set(d, "integrator.dt_s", dt, err, sizeof err);
  sq_run_set(d, "glass_arm.speed_mm_s", "2", err, sizeof err);
  sq_run_set(d, "run.output_interval_s", "2e-4", err, sizeof err);
  sq_run_set(d, "run.t_end_s", "0.03", err, sizeof err);
  run_def(d, example, rows);
  sq_run_free(d);
  return initial_slope(rows);
}

/* Samples of a force curve more than 2 % below the mean of their two
 * neighbours, among the interior samples in contact (F > 0, both
 * neighbours too) above 2 % of the peak; the deepest departure into *worst. */
static int dips(const Rows *r, double *worst) {
  double peak = 0.0;
  for (int i = 0; i < r->n; i++)
    if (r->F[i] > peak) peak = r->F[i];
  int n = 0;
  *worst = 0.0;
  for (int i = 1; i + 1 < r->n; i++) {
    if (!(r->F[i - 1] > 0 && r->F[i + 1] > 0) || r->F[i] < 0.02 * peak) continue;
    double rel = r->F[i] / (0.5 * (r->F[i - 1] + r->F[i + 1])) - 1.0;
    if (rel < *worst) *worst = rel;
    n += rel < -0.02;
  }
  return n;
}

/* The corner: theta_free 11 deg, k 9 N*mm/rad (a point of Fig. 7's band). */
static void test_corner_anchors(void) {
  char path[1024], err[1024] = "";
  snprintf(path, sizeof path, "%s/examples/engagement_active.ini", SQUAMA_SOURCE_DIR);
  for (int anchoring = 1; anchoring >= 0; anchoring--) {
    sqRun *d;
    CHECK(sq_run_load(path, &d, err, sizeof err) == SQ_OK, "load: %s", err);
    sq_run_set(d, "scale.theta_free_deg", "11", err, sizeof err);
    sq_run_set(d, "scale.k_base_Nmm_per_rad", "9", err, sizeof err);
    sq_run_set(d, "run.t_end_s", "0.2", err, sizeof err);
    if (!anchoring) sq_run_set(d, "run.anchor_force_N", "0", err, sizeof err);
    sqRunResult res;
    sqStatus st = sq_run_execute(d, NULL, &res, err, sizeof err);
    double limit;
    sq_run_get(d, "contact.penetration_limit_mm", &limit);
    sq_run_free(d);
    double as = sq_result_number(&res, "anchor_s_mm"), aF = sq_result_number(&res, "anchor_F_N");
    double ov = sq_result_number(&res, "max_overlap_mm");
    double travel = sq_result_number(&res, "max_horizontal_disp_mm");
    double peak = sq_result_number(&res, "peak_F_N"), smin = sq_result_number(&res, "min_contact_s_mm");
    printf("corner, anchoring %s: %s, %s after %.3f mm of travel; anchored %.3f mm up the pillar "
           "at %.2f N; lowest contact %.4f mm; largest overlap %.4f mm (limit %g); peak %.2f N\n",
           anchoring ? "on" : "off", sq_status_name(st), res.end_reason, travel, as, aF, smin, ov,
           limit, peak);
    if (anchoring) {
      CHECK(st == SQ_OK && strcmp(res.end_reason, "anchored") == 0,
            "the scale anchors in the corner: %s, %s", sq_status_name(st), res.end_reason);
      CHECK(smin < 0.05 && as < 1.0, "in the corner at the pillar's root: lowest contact %.4f mm, "
            "anchored %.3f mm up", smin, as);
      CHECK(aF >= 3.0 && isfinite(travel) && travel > 1.0,
            "anchored at %.2f N (>= run.anchor_force_N) after %.3f mm", aF, travel);
      CHECK(ov < limit, "the corner contacts stay within the penalty range: %.4f < %g mm", ov,
            limit);
      CHECK(!isfinite(sq_result_number(&res, "lost_contact_t_s")), "an anchored scale never lost "
            "contact");
    } else {
      /* without anchoring the jammed scale is pushed on until the pillar
       * folds under it: forces past 10 N (before issue 9 this ended in
       * SQ_ERR_PENETRATION) */
      CHECK(strcmp(res.end_reason, "anchored") != 0 && peak > 10.0,
            "without anchoring the jam goes on: %s, peak %.2f N", res.end_reason, peak);
    }
  }
}

/* Drives the two bars with the first monitor stopping the run or not, the
 * anchoring window anchor_travel_mm long, at step dt_s, to t_end_s; the
 * first bar on the path table path0 (displacements from its start) if not
 * NULL, else at 10 mm/s like the second. */
static sqStatus drive_bars(int stop0, double travel_mm, double dt_s, const sqPathTable *path0,
                           double t_end_s, sqEngagementResult er[2], sqDriveResult *res,
                           char *err, size_t err_sz) {
  sqSegmentDef ps[2][8], bar = {2.0, 0.2, 5.0, 0.0, SQ_SECTION_RECT};
  sqBodyDef b[4];
  memset(er, 0, 2 * sizeof *er); /* a failed build leaves them empty, not undefined */
  memset(res, 0, sizeof *res);
  for (int i = 0; i < 2; i++) {
    sq_pillar_def(&b[i], ps[i], 8, 20.0 * i, err, err_sz);
    b[i].group = 1;
    b[2 + i] = sq_default_body_def();
    b[2 + i].segment_count = 1;
    b[2 + i].segments = &bar;
    b[2 + i].youngs_modulus_MPa = 7e4;
    b[2 + i].density_kg_m3 = 2500;
    b[2 + i].kinematic = 1;
    b[2 + i].group = 2;
    b[2 + i].initial_direction_deg = b[2 + i].rest_direction_deg = 180.0; /* node 0 leads */
    b[2 + i].path = (sqPathDef){SQ_PATH_CONSTANT_VELOCITY, 20.0 * i - 0.06 - 5.0 * i, 1.0, 10.0, 0.0,
                                {0, NULL, NULL, NULL}};
  }
  if (path0) {
    b[2].path.kind = SQ_PATH_TABLE;
    b[2].path.vx_mm_s = 0.0;
    b[2].path.table = *path0;
  }
  sqWorldDef w = sq_default_world_def();
  w.body_count = 4;
  w.bodies = b;
  sqModel *m = NULL;
  sqStatus st = sq_model_build(&w, &m, err, err_sz);
  if (st != SQ_OK) return st;
  sqState *s;
  if ((st = sq_state_new(m, &s)) != SQ_OK) {
    sq_model_free(m);
    return st;
  }
  sqEngagementDef e[2];
  memset(e, 0, sizeof e);
  for (int i = 0; i < 2; i++) {
    e[i].driver = 2 + i;
    e[i].target = i;
    e[i].driver_tip = e[i].target_tip = -1;
    e[i].hold_s = 2e-3;
    e[i].stop_when_over = i == 0 ? stop0 : 1;
    e[i].anchor_force_N = 1.0;
    e[i].anchor_travel_mm = travel_mm;
    e[i].anchor_slide_mm = 0.1;
  }
  sqDriveDef dd = sq_default_drive_def();
  dd.t_end_s = t_end_s;
  dd.integrator.dt_s = dt_s;
  dd.engagement_count = 2;
  dd.engagements = e;
  res->engagements = er;
  st = sq_drive(m, s, &dd, NULL, res, err, err_sz);
  sq_state_free(s);
  sq_model_free(m);
  return st;
}

/* Anchoring in any world, through sq_drive: two bars, each pushing a pillar
 * low down (1 mm up), where the stiff pillar gives little and the contact
 * does not slide; the second bar is 5 mm short of its pillar and never
 * touches it within the run.  With both monitors stopping the run, the
 * first one's anchoring ends it (the second has not even engaged); with
 * the first not stopping, it records its anchoring and the run goes on to
 * its end. */
static void test_anchor_monitors(void) {
  char err[256] = "";
  for (int stop0 = 1; stop0 >= 0; stop0--) {
    sqEngagementResult er[2];
    sqDriveResult res;
    sqStatus st = drive_bars(stop0, 0.2, 5e-7, NULL, 0.04, er, &res, err, sizeof err);
    printf("two monitors, the first %s: %s, %s at t = %.4f s; first: anchored %d at t = %.4f s, "
           "%.3f mm travel, %.2f N, %.3f mm up the pillar; second engaged %d; largest overlap "
           "%.4f mm\n",
           stop0 ? "stopping" : "not stopping", sq_status_name(st), res.end_reason, res.t_end_s,
           er[0].anchored, er[0].anchor_t_s, er[0].max_horizontal_disp_mm, er[0].anchor_F_N,
           er[0].anchor_s_mm, er[1].engaged, res.max_overlap_mm);
    CHECK(st == SQ_OK && er[0].anchored && er[0].over && !er[1].engaged,
          "the first bar anchors, the second never touches: %s, %d, %d %s", sq_status_name(st),
          er[0].anchored, er[1].engaged, err);
    /* anchored: held >= 1 N over the last 0.2 mm, the contact ~1 mm up */
    CHECK(er[0].anchor_F_N >= 1.0 && fabs(er[0].anchor_s_mm - 1.0) < 0.1 &&
              er[0].max_horizontal_disp_mm > 0.2 && !isfinite(er[0].lost_contact_t_s),
          "anchored at %.3f N, %.3f mm up, after %.3f mm", er[0].anchor_F_N, er[0].anchor_s_mm,
          er[0].max_horizontal_disp_mm);
    if (stop0)
      CHECK(strcmp(res.end_reason, "anchored") == 0 && res.t_end_s == er[0].anchor_t_s,
            "a stopping monitor's anchoring ends the run then: %s at %g s", res.end_reason,
            res.t_end_s);
    else
      CHECK(strcmp(res.end_reason, "t_end") == 0 && res.t_end_s > er[0].anchor_t_s + 0.005,
            "a monitor that does not stop the run only records its anchoring: %s at %g s",
            res.end_reason, res.t_end_s);
  }
}

/* The window is measured in travel, not in samples: the force rises through
 * anchor_force_N and stays above it, so the bar anchors anchor_travel_mm
 * after the force first held, and a window longer by a fraction of its
 * sampling cell (travel / 32) anchors later by that fraction, within a few
 * steps' travel (a sampled window moved by a whole cell or not at all).
 * Halving the step moves the anchoring travel by less than two steps'
 * travel (the sampled window: 4). */
static void test_anchor_window_continuous(void) {
  char err[256] = "";
  double L = 0.2, cell = L / 32.0, step_mm = 10.0 * 5e-7; /* the bar's travel in a step */
  double x[3];
  const double travel[3] = {L, L + 0.3 * cell, L}, dt[3] = {5e-7, 5e-7, 2.5e-7};
  for (int k = 0; k < 3; k++) {
    sqEngagementResult er[2];
    sqDriveResult res;
    sqStatus st = drive_bars(1, travel[k], dt[k], NULL, 0.04, er, &res, err, sizeof err);
    CHECK(st == SQ_OK && er[0].anchored, "window %g mm, dt %g s: %s, anchored %d: %s", travel[k],
          dt[k], sq_status_name(st), er[0].anchored, err);
    if (st != SQ_OK) return;
    x[k] = er[0].max_horizontal_disp_mm;
  }
  printf("anchoring travel: %.6f mm (window %g mm), %.6f mm (window + 0.3 cell), %.6f mm (half "
         "the step); one cell %.6f mm, one step %.1e mm\n",
         x[0], L, x[1], x[2], cell, step_mm);
  CHECK(fabs((x[1] - x[0]) - 0.3 * cell) < 4.0 * step_mm,
        "a window longer by 0.3 cell anchors %.6f mm later, not %.6f", x[1] - x[0], 0.3 * cell);
  CHECK(fabs(x[2] - x[0]) < 2.0 * step_mm, "half the step moves the anchoring by %.2e mm",
        x[2] - x[0]);
}

/* A driver that goes back: the first bar pushes its pillar at 10 mm/s to
 * 0.2 mm of path (about 0.14 mm of travel since touch, about 3 N), backs off
 * 0.02 mm (three cells of the 0.2 mm window, the force staying above 1 N)
 * and comes on again.  Going back by more than a cell starts the window
 * again, so the bar anchors a whole window after it turned, not at the
 * 0.244 mm of travel of the bar that never turns (a window kept through the
 * turn would anchor there). */
static void test_anchor_window_goes_back(void) {
  char err[256] = "";
  const double t[4] = {0.0, 0.02, 0.024, 0.06}, dx[4] = {0.0, 0.2, 0.18, 0.56}, dy[4] = {0};
  sqPathTable back = {4, t, dx, dy};
  sqEngagementResult er[2];
  sqDriveResult res;
  sqStatus st = drive_bars(1, 0.2, 5e-7, &back, 0.06, er, &res, err, sizeof err);
  printf("a bar that backs off 0.02 mm at 0.2 mm of path: %s, %s at t = %.4f s, anchored %d after "
         "%.4f mm of travel, at %.2f N\n",
         sq_status_name(st), res.end_reason, res.t_end_s, er[0].anchored, er[0].max_horizontal_disp_mm,
         er[0].anchor_F_N);
  CHECK(st == SQ_OK && er[0].anchored, "the bar anchors after backing off: %s, %d %s",
        sq_status_name(st), er[0].anchored, err);
  if (st != SQ_OK) return;
  /* the turn is at about 0.14 mm of travel: anchoring a 0.2 mm window later */
  CHECK(er[0].max_horizontal_disp_mm > 0.3, "anchored after %.4f mm of travel, not a window after "
        "the turn", er[0].max_horizontal_disp_mm);
}

/* The last value of column `name` that a run samples, and its event count. */
typedef struct {
  const char *name;
  double last;
} Last;

static int keep_last(void *user, const sqRow *r) {
  Last *l = user;
  int c = column(r, l->name);
  if (c >= 0) l->last = r->values[c];
  return 0;
}

static double tip_after_impact(const char *dt, int events, double *nevents) {
  char path[1024], err[1024] = "";
  snprintf(path, sizeof path, "%s/examples/engagement_active.ini", SQUAMA_SOURCE_DIR);
  sqRun *d;
  CHECK(sq_run_load(path, &d, err, sizeof err) == SQ_OK, "load: %s", err);
  const char *kv[][2] = {{"scale.theta_free_deg", "21"},     {"scale.k_base_Nmm_per_rad", "10.9"},
                         {"run.t_end_s", "0.0015"},          {"run.output_interval_s", "1e-4"},
                         {"integrator.dt_s", dt},
                         {"integrator.contact_events", events ? "true" : "false"}};
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
    CHECK(sq_run_set(d, kv[i][0], kv[i][1], err, sizeof err) == SQ_OK, "set %s: %s", kv[i][0], err);
  Last l = {"scale_tip_y_mm", NAN};
  sqRunCallbacks cb;
  memset(&cb, 0, sizeof cb);
  cb.sample = keep_last;
  cb.user = &l;
  sqRunResult res;
  sqStatus st = sq_run_execute(d, &cb, &res, err, sizeof err);
  CHECK(st == SQ_OK, "dt %s, events %d: %s %s", dt, events, sq_status_name(st), err);
  *nevents = sq_result_number(&res, "events");
  sq_run_free(d);
  return l.last;
}

/* integrator.contact_events restores RK4's order across the contact law's
 * kinks.  At (21 deg, 10.9 N mm/rad) the scale slips and the pillar strikes
 * it once more, a 5 us impact at 1.18 ms; the tip's height at 1.5 ms.
 * Plain RK4 straddles the impact's onset and the stick-slip switches: its
 * error falls less than 4x from 0.4 to 0.2 us (measured 1.7x).  With the
 * switches located it falls more than 8x and is 20x smaller at 0.2 us; both
 * converge to the same height (plain RK4 at 0.025 us within 1e-6 mm). */
static void test_contact_events_order(void) {
  double n, ne, ref = tip_after_impact("2.5e-8", 1, &ne);
  double p4 = tip_after_impact("4e-7", 0, &n), p2 = tip_after_impact("2e-7", 0, &n);
  double pr = tip_after_impact("2.5e-8", 0, &n);
  double e4 = tip_after_impact("4e-7", 1, &n), e2 = tip_after_impact("2e-7", 1, &n);
  printf("contact events: tip height errors against %.10f mm: plain RK4 %.2e (0.4 us), %.2e (0.2 us); "
         "with events %.2e, %.2e (%g events at 0.025 us)\n",
         ref, fabs(p4 - ref), fabs(p2 - ref), fabs(e4 - ref), fabs(e2 - ref), ne);
  CHECK(ne > 0, "the run located no switch");
  CHECK(fabs(pr - ref) < 1e-6, "plain RK4 at 0.025 us %.10f against %.10f with events", pr, ref);
  CHECK(fabs(p4 - ref) < 4.0 * fabs(p2 - ref), "plain RK4 converges faster than expected here: %.2e, %.2e",
        fabs(p4 - ref), fabs(p2 - ref));
  CHECK(fabs(e4 - ref) > 8.0 * fabs(e2 - ref), "with events the error falls < 8x: %.2e, %.2e",
        fabs(e4 - ref), fabs(e2 - ref));
  CHECK(20.0 * fabs(e2 - ref) < fabs(p2 - ref), "at 0.2 us events %.2e against plain %.2e",
        fabs(e2 - ref), fabs(p2 - ref));
}

/* One Fig. 7 point from the active start, with the result values the
 * automatic method's test reads. */
typedef struct {
  double disp, peak, steps, rhs, rk4_steps, switches;
  char end[64];
} Point;

static Point fig7_point(const char *method, const char *tol) {
  char path[1024], err[1024] = "";
  snprintf(path, sizeof path, "%s/examples/engagement_active.ini", SQUAMA_SOURCE_DIR);
  sqRun *d;
  CHECK(sq_run_load(path, &d, err, sizeof err) == SQ_OK, "load: %s", err);
  const char *kv[][2] = {{"scale.theta_free_deg", "12.75"}, {"scale.k_base_Nmm_per_rad", "4.025"},
                         {"integrator.method", method},     {"integrator.abs_tol", tol},
                         {"integrator.rel_tol", tol}};
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
    CHECK(sq_run_set(d, kv[i][0], kv[i][1], err, sizeof err) == SQ_OK, "set %s: %s", kv[i][0], err);
  sqRunResult res;
  sqStatus st = sq_run_execute(d, NULL, &res, err, sizeof err);
  CHECK(st == SQ_OK, "%s: %s %s", method, sq_status_name(st), err);
  Point p = {sq_result_number(&res, "max_horizontal_disp_mm"), sq_result_number(&res, "peak_F_N"),
             sq_result_number(&res, "steps"), sq_result_number(&res, "rhs_evals"),
             sq_result_number(&res, "rk4_steps"), sq_result_number(&res, "switches"), ""};
  snprintf(p.end, sizeof p.end, "%s", res.end_reason);
  sq_run_free(d);
  return p;
}

/* integrator.method = auto.  At (12.75 deg, 4.025 N mm/rad) the scale
 * slides off after 0.82 mm; the impacts of its first milliseconds and the
 * slide-off want microsecond steps, the loading between them does not.  The
 * automatic method at 1e-6 takes both kinds of step (at least one hand-over
 * to RK4, RK4 steps fewer than all), meets issue 11's summary bounds
 * against RK4 at the same 0.5 us (the same end, max_horizontal_disp_mm
 * within 0.5 %, peak_F_N within 2 %; RK4 at 0.5 us meets them against
 * RK4 at 0.25 us here, docs/benchmarks.md) and needs fewer right-hand
 * sides (measured: 105 048 against 267 344). */
static void test_auto_method(void) {
  Point r = fig7_point("rk4", "1e-6"), a = fig7_point("auto", "1e-6");
  printf("auto at (12.75, 4.025): %s %.6f mm %.5f N, %g steps (%g RK4, %g hand-overs), %g "
         "right-hand sides; RK4 0.5 us: %s %.6f mm %.5f N, %g right-hand sides\n",
         a.end, a.disp, a.peak, a.steps, a.rk4_steps, a.switches, a.rhs, r.end, r.disp, r.peak, r.rhs);
  CHECK(strcmp(a.end, r.end) == 0, "end: auto %s, RK4 %s", a.end, r.end);
  CHECK(fabs(a.disp - r.disp) <= fmax(0.005 * fabs(r.disp), 0.002), "disp %.6f against %.6f",
        a.disp, r.disp);
  CHECK(fabs(a.peak - r.peak) <= 0.02 * fabs(r.peak), "peak %.5f against %.5f", a.peak, r.peak);
  CHECK(a.switches >= 1 && a.rk4_steps > 0 && a.rk4_steps < a.steps,
        "auto took %g RK4 steps of %g, %g hand-overs", a.rk4_steps, a.steps, a.switches);
  CHECK(a.rhs < r.rhs, "auto: %g right-hand sides, RK4 %g", a.rhs, r.rhs);
}

int main(void) {
  static Rows rows;
  test_auto_method();
  test_contact_events_order();
  test_anchor_monitors();
  test_anchor_window_continuous();
  test_anchor_window_goes_back();
  double EI = 2280.0 * 24.2 * 0.12 * 0.12 * 0.12 / 12.0;

  /* Fig. 3b: the initial slope, then the whole push at the example's speed */
  double k3 = slow_slope("glass_arm_a3.ini", "8", "5e-7", &rows);
  double k35 = slow_slope("glass_arm_a3.5.ini", "8", "5e-7", &rows);
  double k3_16 = slow_slope("glass_arm_a3.ini", "16", "1.25e-7", &rows);
  printf("glass arm slopes: a=3: %.4f N/mm (3EI/a^3 %.4f), a=3.5: %.4f (%.4f); a=3, 16 segments: "
         "%.4f\n",
         k3, 3 * EI / 27.0, k35, 3 * EI / 42.875, k3_16);
  CHECK_CLOSE(k3, 3 * EI / 27.0, 0.03, "a = 3 mm initial slope vs 3EI/a^3");
  CHECK_CLOSE(k35, 3 * EI / 42.875, 0.03, "a = 3.5 mm initial slope vs 3EI/a^3");
  CHECK(k35 < k3, "the slope falls as a rises");
  /* the 8-segment chain is a little stiff (linear error ~1/n^2): with 16
   * segments the slope closes on beam theory */
  CHECK(fabs(k3_16 - 3 * EI / 27.0) < 0.5 * fabs(k3 - 3 * EI / 27.0),
        "16 segments halve the error at least: %.4f vs %.4f", k3_16, k3);
  CHECK_CLOSE(k3_16, 3 * EI / 27.0, 0.01, "a = 3 mm, 16 segments, vs 3EI/a^3");
  const char *arms[2] = {"glass_arm_a3.ini", "glass_arm_a3.5.ini"};
  for (int i = 0; i < 2; i++) {
    Summary g = run(arms[i], NULL, NULL, NULL, NULL, &rows);
    CHECK(strcmp(g.end, "lost_contact") == 0, "the arm slides past the tip: %s", g.end);
    double worst;
    int nd = dips(&rows, &worst);
    printf("%s: %d samples, %d dips > 2 %%, deepest %+.3f %%\n", arms[i], rows.n, nd, 100 * worst);
    CHECK(rows.n > 100 && nd == 0, "%s: the force curve has no dip: %d (deepest %+.2f %%)", arms[i],
          nd, 100 * worst);
  }

  /* Figs. 4b, 5b: active */
  Summary act = run("engagement_active.ini", NULL, NULL, NULL, NULL, &rows);
  double s0 = rows.s[0], smin = s0, s_after = -1;
  int imin = 0;
  for (int i = 0; i < rows.n; i++)
    if (isfinite(rows.s[i]) && rows.s[i] < smin) smin = rows.s[i], imin = i;
  for (int i = imin; i < rows.n; i++)
    if (isfinite(rows.s[i]) && rows.s[i] > s_after) s_after = rows.s[i];
  printf("active: contact from %.3f mm down to %.3f, back up to %.3f; engaged over %.3f mm\n", s0,
         smin, s_after, act.disp);
  CHECK(smin < s0 - 0.5, "the active scale slides down the pillar: %.3f -> %.3f mm", s0, smin);
  CHECK(s_after > smin + 0.5, "then up: %.3f -> %.3f mm", smin, s_after);
  CHECK(act.disp > 1.0, "engaged over %.3f mm > 1 mm", act.disp);
  CHECK(strcmp(act.end, "lost_contact") == 0, "active ends by losing contact: %s", act.end);
  /* before rounded joints and the cap rule (issue 9): 1.3094 mm */
  CHECK_CLOSE(act.disp, 1.3094, 0.02, "the active distance within 2 % of 1.3094 mm");

  /* Figs. 4c, 5c: passive, whatever its stiffness */
  const char *ks[] = {"2", "4", "5.12", "8", "10", "12"};
  for (int i = 0; i < 6; i++) {
    Summary p = run("engagement_passive.ini", "scale.k_base_Nmm_per_rad", ks[i], NULL, NULL, &rows);
    double lo = rows.s[0];
    for (int j = 0; j < rows.n; j++)
      if (isfinite(rows.s[j]) && rows.s[j] < lo) lo = rows.s[j];
    printf("passive k = %s: engaged over %.4f mm, lowest contact %.5f (start %.5f)\n", ks[i],
           p.disp, lo, rows.s[0]);
    CHECK(lo > rows.s[0] - 1e-4, "k = %s: the passive scale never slides down (%.5f < %.5f)", ks[i],
          lo, rows.s[0]);
    CHECK(p.disp < act.disp / 3, "k = %s: loses contact far sooner",
          ks[i]);
    CHECK(strcmp(p.end, "lost_contact") == 0, "k = %s: %s", ks[i], p.end);
    /* the shipped passive example (k = 5.12): 0.2586 mm before issue 9 */
    if (i == 2) CHECK_CLOSE(p.disp, 0.2586, 0.02, "the passive distance within 2 % of 0.2586 mm");
  }

  test_corner_anchors();

  /* time-step convergence of the active engagement */
  Summary half = run("engagement_active.ini", "integrator.dt_s", "2.5e-7", NULL, NULL, NULL);
  printf("dt 5e-7: %.5f mm, dt 2.5e-7: %.5f mm\n", act.disp,
         half.disp);
  CHECK_CLOSE(half.disp, act.disp, 0.01,
              "engaged distance converges as dt halves");
  CHECK_CLOSE(half.peak, act.peak, 0.02, "peak force converges as dt halves");
  return check_done("test_engagement");
}
