/* pillar.c: libsquama from C.  The paper's pillar, its tip pushed by a
 * dead load of 0.1 N raised over 2 ms, integrated to t = 20 ms with RK4;
 * prints the tip's deflection against linear beam theory's.
 *   cc pillar.c $(pkg-config --cflags --libs squama) -o pillar && ./pillar */
#include <squama/squama.h>
#include <stdio.h>

int main(void) {
  char err[256];
  sqBodyDef pillar;
  sqSegmentDef seg[8];
  if (sq_pillar_def(&pillar, seg, 8, 0.0, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  sqLoadDef tip = {0, 8, seg[7].length_mm, 0.1, 0.0, 2e-3}; /* body, segment, r, fx, fy, ramp */
  sqWorldDef w = sq_default_world_def();
  w.body_count = 1;
  w.bodies = &pillar;
  w.load_count = 1;
  w.loads = &tip;
  sqModel *m = NULL;
  sqState *s = NULL;
  sqIntegrator *in = NULL;
  sqIntegratorDef id = sq_default_integrator_def(); /* RK4, dt = 1 us */
  sqStatus st = sq_model_build(&w, &m, err, sizeof err);
  if (st == SQ_OK) st = sq_state_new(m, &s);
  if (st == SQ_OK) st = sq_integrator_new(m, &id, &in, err, sizeof err);
  if (st == SQ_OK) st = sq_advance(m, s, in, 20e-3); /* to t = 20 ms */
  if (st == SQ_OK) {
    double x, y, EI = 2280.0 * 24.2 * 0.12 * 0.12 * 0.12 / 12.0;
    sq_state_node(m, s, 0, 8, &x, &y);
    printf("t = %.3f s: tip at x = %.5f mm (linear beam theory: %.5f mm), %llu RK4 steps\n",
           sq_state_time_s(s), x, sq_euler_bernoulli_x(4.0, EI, 0.1, 4.0),
           (unsigned long long)sq_state_stats(s).steps);
  } else {
    fprintf(stderr, "%s: %s\n", sq_status_name(st), err);
  }
  sq_integrator_free(in);
  sq_state_free(s);
  sq_model_free(m);
  return st == SQ_OK ? 0 : 3;
}
