/* test_belly.c: the belly kind (docs/model.md#the-belly) against what must
 * hold whatever the details: N independent scale-pillar pairs resist N
 * times one pair; on the bare floor the belly slides at the floor's mu;
 * on a level surface without a pull the body stays put; on a wall a light
 * body holds and a heavy one slides; a scale or pillar given its own values
 * ([scale.N], [pillar.N]) is the single pair with those values; dragged
 * on a prescribed path, a belly whose scale anchors ends there. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  int n;
  double row[64][5];
} Scales;

static int keep_scale(void *u, const char *table, const sqRow *r) {
  Scales *s = u;
  CHECK(strcmp(table, "scales") == 0 && r->count == 5, "table %s with %d columns", table, r->count);
  CHECK(strcmp(r->names[0], "scale") == 0 && strcmp(r->names[4], "anchored") == 0, "header");
  if (s->n < 64) memcpy(s->row[s->n++], r->values, sizeof(double) * 5);
  return 0;
}

/* A belly run: the kind's defaults, then key = value pairs (NULL-ended). */
static sqRunResult run(Scales *sc, const char *const *kv) {
  char err[1024] = "";
  sqRun *r = NULL;
  CHECK(sq_run_new("belly", ".", &r, err, sizeof err) == SQ_OK, "%s", err);
  CHECK(sq_run_set(r, "integrator.dt_s", "1e-6", err, sizeof err) == SQ_OK, "%s", err);
  for (int i = 0; kv[i]; i += 2)
    CHECK(sq_run_set(r, kv[i], kv[i + 1], err, sizeof err) == SQ_OK, "%s = %s: %s", kv[i],
          kv[i + 1], err);
  sqRunCallbacks cb;
  memset(&cb, 0, sizeof cb);
  cb.table = sc ? keep_scale : NULL;
  cb.user = sc;
  if (sc) sc->n = 0;
  sqRunResult res;
  sqStatus st = sq_run_execute(r, &cb, &res, err, sizeof err);
  CHECK(st == SQ_OK, "belly run: %s %s %s", sq_status_name(st), err, res.message);
  sq_run_free(r);
  return res;
}

/* Scales 30 mm apart, each 0.5 mm short of its own pillar, pillars 30 mm
 * apart: a held belly dragged backward at constant speed is N copies of one
 * pair (the floor, rigid, couples nothing). */
static void test_independent_pairs(void) {
  static const char *const one[] = {"belly.scales", "1", "surface.pillars", "1",
                                    "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                    "belly.x0_mm", "-0.5", "run.t_end_s", "0.1", NULL};
  static const char *const three[] = {"belly.scales", "3", "surface.pillars", "3",
                                      "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                      "belly.x0_mm", "-0.5", "run.t_end_s", "0.1", NULL};
  Scales s1, s3;
  sqRunResult a = run(&s1, one), b = run(&s3, three);
  double F1 = sq_result_number(&a, "mean_resisting_F_N"), F3 = sq_result_number(&b, "mean_resisting_F_N");
  double P1 = sq_result_number(&a, "peak_resisting_F_N"), P3 = sq_result_number(&b, "peak_resisting_F_N");
  CHECK(F1 > 0.05, "one pair resists (%g N)", F1);
  CHECK_CLOSE(F3, 3.0 * F1, 1e-9, "three pairs' mean resisting force");
  CHECK_CLOSE(P3, 3.0 * P1, 1e-9, "three pairs' peak resisting force");
  CHECK(sq_result_number(&b, "max_engaged_scales") == 3, "three engaged");
  CHECK(s1.n == 1 && s3.n == 3, "scales.csv rows %d, %d", s1.n, s3.n);
  for (int i = 0; i < s3.n; i++)
    for (int k = 1; k < 5; k++)
      CHECK(fabs(s3.row[i][k] - s1.row[0][k]) <= 1e-9 * fabs(s1.row[0][k]),
            "scale %d column %d: %.12g vs one pair's %.12g", i + 1, k, s3.row[i][k], s1.row[0][k]);
}

/* No pillars: scales pressed on the floor, dragged forward (tips
 * trailing), slide at the floor's mu: every contact slips, so the surface's
 * force along the drag is mu times its normal force. */
static void test_bare_floor(void) {
  const char *mus[2] = {"0.13", "0.3"};
  for (int i = 0; i < 2; i++) {
    const char *kv[] = {"belly.scales", "3", "surface.pillars", "0", "belly.height_mm", "0.5",
                        "drive.direction", "forward", "contact.mu_scale_wood", mus[i],
                        "run.t_end_s", "0.1", NULL};
    sqRunResult r = run(NULL, kv);
    double mu = atof(mus[i]);
    CHECK(sq_result_number(&r, "mean_normal_W_N") > 0.05, "the scales press on the floor (%g N)",
          sq_result_number(&r, "mean_normal_W_N"));
    CHECK_CLOSE(sq_result_number(&r, "mu_eff"), mu, 0.005, "mu_eff on the bare floor");
    CHECK(sq_result_number(&r, "max_engaged_scales") == 0, "no pillar, no engagement");
  }
}

/* Level surface, no pull, the body free along it.  Held at its height
 * over the pillars, nothing touches: it stays but for the recoil of its
 * scales still swinging open (their 0.5 g against its 730 g).  Free,
 * sinking onto its scales on the bare floor under its weight, it rocks on
 * them and stays (its weight is carried, and nothing pushes it along). */
static void test_level_stays(void) {
  static const char *const held[] = {"belly.scales", "3", "surface.pillars", "4",
                                     "belly.x0_mm", "-0.6", "drive.kind", "force",
                                     "run.t_end_s", "0.06", NULL};
  sqRunResult r = run(NULL, held);
  CHECK(fabs(sq_result_number(&r, "slide_mm")) < 0.01, "held over the pillars: slide %g mm",
        sq_result_number(&r, "slide_mm"));
  CHECK(sq_result_number(&r, "max_engaged_scales") == 0, "nothing touched");
  CHECK(sq_result_number(&r, "held") == 1, "held");
  static const char *const free_[] = {"belly.scales", "3", "surface.pillars", "0",
                                      "belly.mass_kg", "0.02", "belly.normal", "free",
                                      "belly.height_mm", "1", "drive.kind", "force",
                                      "run.t_end_s", "0.15", NULL};
  r = run(NULL, free_);
  CHECK(fabs(sq_result_number(&r, "slide_mm")) < 0.1, "on its scales: slide %g mm",
        sq_result_number(&r, "slide_mm"));
  CHECK(sq_result_number(&r, "held") == 1, "on its scales: held");
  CHECK_CLOSE(sq_result_number(&r, "mean_normal_W_N"), 0.02 * 9.80665, 0.3,
              "on its scales: the floor carries its weight");
}

/* A vertical wall, passive scales each 0.3 mm short of a pillar: a light
 * body (1 g) holds, a heavy one (0.5 kg) slides down through the pillars. */
static void test_wall(void) {
  const char *mass[2] = {"0.001", "0.5"};
  for (int i = 0; i < 2; i++) {
    const char *kv[] = {"belly.scales", "2", "surface.pillars", "3", "belly.x0_mm", "-0.3",
                        "surface.incline_deg", "90", "drive.kind", "force",
                        "scale.theta_free_deg", "initial", "scale.k_base_Nmm_per_rad", "5.12",
                        "belly.mass_kg", mass[i], "run.t_end_s", "0.12", NULL};
    sqRunResult r = run(NULL, kv);
    double slide = sq_result_number(&r, "slide_mm");
    if (i == 0) {
      CHECK(sq_result_number(&r, "held") == 1, "1 g holds (slide %g mm)", slide);
      CHECK(slide < 0.5, "1 g: slide %g mm", slide);
    } else {
      CHECK(sq_result_number(&r, "held") == 0, "0.5 kg slides (slide %g mm)", slide);
      CHECK(slide > 10.0, "0.5 kg: slide %g mm", slide);
      CHECK(sq_result_number(&r, "max_engaged_scales") >= 1, "it caught on the way");
    }
  }
}

/* Four independent pairs, each with its own values: scale 2 opening less
 * (11 deg) on a stiffer base spring, pillar 3 shorter, scale 4 and pillar 4 moved to 95 mm.
 * Each scale's row is the single pair with its values (superposition: the
 * pairs do not interact), and the belly resists the sum of the four. */
static void test_own_values(void) {
  static const char *const base[] = {"belly.scales", "1", "surface.pillars", "1",
                                     "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                     "belly.x0_mm", "-0.5", "run.t_end_s", "0.08", NULL};
  static const char *const own_spring[] = {"belly.scales", "1", "surface.pillars", "1",
                                        "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                        "belly.x0_mm", "-0.5", "run.t_end_s", "0.08",
                                        "scale.theta_free_deg", "11", "scale.k_base_Nmm_per_rad", "6", NULL};
  static const char *const short_[] = {"belly.scales", "1", "surface.pillars", "1",
                                       "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                       "belly.x0_mm", "-0.5", "run.t_end_s", "0.08",
                                       "surface.height_mm", "3", NULL};
  static const char *const mixed[] = {"belly.scales", "4", "surface.pillars", "4",
                                      "belly.length_mm", "120",
                                      "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                      "belly.x0_mm", "-0.5", "run.t_end_s", "0.08",
                                      "scale.2.theta_free_deg", "11", "scale.2.k_base_Nmm_per_rad", "6",
                                      "pillar.3.height_mm", "3",
                                      "scale.4.position_mm", "95", "pillar.4.x_mm", "95", NULL};
  Scales sb, sp, ss, sm;
  sqRunResult a = run(&sb, base), p = run(&sp, own_spring), h = run(&ss, short_), m = run(&sm, mixed);
  const Scales *want[4] = {&sb, &sp, &ss, &sb};
  CHECK(sm.n == 4, "scales.csv rows %d", sm.n);
  for (int i = 0; i < sm.n && i < 4; i++)
    for (int k = 1; k < 5; k++)
      CHECK(fabs(sm.row[i][k] - want[i]->row[0][k]) <= 1e-9 * fabs(want[i]->row[0][k]),
            "scale %d column %d: %.12g vs its single pair's %.12g", i + 1, k, sm.row[i][k],
            want[i]->row[0][k]);
  double sum = 2.0 * sq_result_number(&a, "mean_resisting_F_N") +
               sq_result_number(&p, "mean_resisting_F_N") + sq_result_number(&h, "mean_resisting_F_N");
  CHECK_CLOSE(sq_result_number(&m, "mean_resisting_F_N"), sum, 1e-9, "the pairs' mean forces add");
  CHECK(fabs(sp.row[0][3] - sb.row[0][3]) > 1e-3 * sb.row[0][3], "scale 2 with its own values differs (%g vs %g N)",
        sp.row[0][3], sb.row[0][3]);
}

/* One pair, held, dragged backward on its prescribed path until the scale
 * wedges at its pillar's root: the belly is held (docs/model.md#anchoring),
 * so the run ends there, anchored, status ok; with anchoring off the same
 * drag goes on past that time, through the same states. */
static void test_velocity_anchors(void) {
  static const char *const pair[] = {"belly.scales", "1", "surface.pillars", "1",
                                     "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                     "belly.x0_mm", "-0.5", "run.t_end_s", "0.18", NULL};
  static const char *const on[] = {"belly.scales", "1", "surface.pillars", "1",
                                   "belly.pitch_mm", "30", "surface.pitch_mm", "30",
                                   "belly.x0_mm", "-0.5", "run.t_end_s", "0.16",
                                   "run.anchor_force_N", "0", NULL};
  Scales sa, so;
  sqRunResult a = run(&sa, pair), o = run(&so, on);
  double slide = sq_result_number(&a, "slide_mm"), slide_on = sq_result_number(&o, "slide_mm");
  CHECK(strcmp(a.end_reason, "anchored") == 0, "anchored pair: end_reason %s", a.end_reason);
  CHECK(sq_result_number(&a, "held") == 1 && sq_result_number(&a, "anchored_scales") == 1,
        "anchored pair: held, one scale anchored");
  CHECK(sa.n == 1 && sa.row[0][4] == 1, "scales.csv: the scale anchored");
  /* it stopped short of t_end, at 26.2 mm/s: 0.18 s would be 4.2 mm */
  CHECK(slide > 1.0 && slide < 26.2 * 0.16 - 0.5, "anchored pair: slide %g mm", slide);
  CHECK(strcmp(o.end_reason, "t_end") == 0, "anchoring off: end_reason %s", o.end_reason);
  CHECK(sq_result_number(&o, "held") == 0 && sq_result_number(&o, "anchored_scales") == 0,
        "anchoring off: not held");
  CHECK(slide_on > slide + 0.1, "anchoring off: the drag went on (%g mm against %g)", slide_on, slide);
  CHECK(sq_result_number(&o, "peak_resisting_F_N") >= sq_result_number(&a, "peak_resisting_F_N"),
        "anchoring off: the same drag, on to a larger force (%g N against %g)",
        sq_result_number(&o, "peak_resisting_F_N"), sq_result_number(&a, "peak_resisting_F_N"));
}

int main(void) {
  test_velocity_anchors();
  test_independent_pairs();
  test_own_values();
  test_bare_floor();
  test_level_stays();
  test_wall();
  return check_done("test_belly");
}
