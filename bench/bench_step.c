#define _POSIX_C_SOURCE 199309L
/*
 * bench_step.c: cost of the right-hand side and of RK4 steps.
 *   - the pillar and the scale + pillar system: 200 000 RK4 steps at
 *     dt = 1/w_max (no contact);
 *   - one right-hand side of a pillar of 8, 16, 32 and 64 segments (the
 *     O(n) chain recursion: the cost should double with n).
 * usage: bench_step [OUT.csv] ; writes CSV (stdout if no file):
 *   system,segments,dof,dt_s,steps,wall_s,steps_per_s,rhs_evals,ns_per_rhs
 */
#include <squama/squama.h>
#include <stdio.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int bench(FILE *out, const char *name, const sqBodyDef *bodies, int nb, long steps) {
  sqWorldDef w = sq_default_world_def();
  w.body_count = nb;
  w.bodies = bodies;
  sqModel *m;
  char err[256];
  if (sq_model_build(&w, &m, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  double wmax;
  sq_model_max_frequency(m, &wmax);
  sqIntegratorDef id = sq_default_integrator_def();
  id.dt_s = 1.0 / wmax;
  sqState *s;
  sqIntegrator *in;
  sq_state_new(m, &s);
  sq_integrator_new(m, &id, &in, err, sizeof err);
  int segs = 0;
  for (int b = 0; b < nb; b++) segs += bodies[b].segment_count;
  double t0 = now(), wall;
  if (steps > 0) {
    for (long k = 0; k < steps; k++) sq_step(m, s, in, 1e9);
    wall = now() - t0;
  } else {
    /* right-hand sides alone, at two bent states in turn: the library
     * reuses the directions and nodes of a state it has just seen, so the
     * same state twice would not measure them; the cost of setting the
     * state, timed alone, is taken off */
    double y[2][2 * SQ_MAX_SEGMENTS * 2], dy[2 * SQ_MAX_SEGMENTS * 2];
    int dof = sq_model_dof(m);
    long reps = 1000000 / segs;
    sq_state_get(m, s, y[0]);
    for (int j = 0; j < dof; j++) y[0][j] += 0.01 * j, y[0][dof + j] = 1.0;
    for (int j = 0; j < 2 * dof; j++) y[1][j] = y[0][j] + (j < dof ? 1e-3 : 0.0);
    for (long k = 0; k < reps; k++) {
      sq_state_set(m, s, 0.0, y[k & 1]);
      sq_eval_rhs(m, s, in, dy);
    }
    double t1 = now();
    for (long k = 0; k < reps; k++) sq_state_set(m, s, 0.0, y[k & 1]);
    wall = (t1 - t0) - (now() - t1);
  }
  sqStats st = sq_state_stats(s);
  fprintf(out, "%s,%d,%d,%.3g,%llu,%.4f,%.0f,%llu,%.1f\n", name, segs, sq_model_dof(m), id.dt_s,
          (unsigned long long)st.steps, wall, st.steps / wall, (unsigned long long)st.rhs_evals,
          1e9 * wall / st.rhs_evals);
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
  return 0;
}

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  if (!out) return 1;
  fprintf(out, "system,segments,dof,dt_s,steps,wall_s,steps_per_s,rhs_evals,ns_per_rhs\n");
  sqBodyDef b[2];
  sqSegmentDef s0[SQ_MAX_SEGMENTS], s1[SQ_MAX_SEGMENTS];
  char err[256];
  sq_pillar_def(&b[0], s0, 8, 0.0, err, sizeof err);
  int rc = bench(out, "pillar", b, 1, 200000);
  sq_scale_def(&b[0], s0, 8, 5.0, 4.0, err, sizeof err);
  sq_pillar_def(&b[1], s1, 8, 9.0, err, sizeof err);
  rc |= bench(out, "scale+pillar", b, 2, 200000);
  int ns[4] = {8, 16, 32, 64};
  for (int i = 0; i < 4; i++) {
    sq_pillar_def(&b[0], s0, ns[i], 0.0, err, sizeof err);
    rc |= bench(out, "rhs_pillar", b, 1, 0);
  }
  if (out != stdout) fclose(out);
  return rc;
}
