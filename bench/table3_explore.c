/*
 * table3_explore.c: the load-cell run (paper 3.8, Table 3) at many base
 * positions and base stiffnesses, for the maps of docs/model.md's *Table 3*
 * (bench/table3_explore.sh drives it).
 *
 *   table3_explore RUN.ini [KEY=VALUE ...] < POINTS > OUT.csv
 *
 * RUN.ini is a load-cell run file, the KEY=VALUEs change it (as --set
 * does), and each line of POINTS is "x_mm y_mm k_Nmm_per_rad": the final
 * base position and the base spring.  One CSV row per point: the point,
 * the run's status and end, its final state (opening, F, W, contact height
 * along the arm) and what the scale's shape was then: fold_deg, the
 * direction of its tip segment relative to its base segment (+ turned
 * toward the belly, i.e. folded up along the arm), and the wall time.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <squama/squama.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct {
  int scale;
  double fold;
} Shape;

/* the last frame: the scale's tip segment against its base segment */
static int frame(void *user, const sqModel *m, const sqState *s) {
  Shape *sh = user;
  if (sh->scale < 0) sh->scale = sq_model_find_body(m, "scale");
  if (sh->scale < 0) return 0;
  int n = sq_model_segment_count(m, sh->scale);
  sh->fold = (sq_state_angle_rad(m, s, sh->scale, n) - sq_state_angle_rad(m, s, sh->scale, 1)) *
             180.0 / 3.14159265358979323846;
  return 0;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: table3_explore RUN.ini [KEY=VALUE ...] < POINTS > OUT.csv\n");
    return 2;
  }
  char err[1024];
  sqRun *base;
  if (sq_run_load(argv[1], &base, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "table3_explore: %s\n", err);
    return 2;
  }
  for (int i = 2; i < argc; i++) {
    char key[256];
    const char *eq = strchr(argv[i], '=');
    if (!eq || (size_t)(eq - argv[i]) >= sizeof key) {
      fprintf(stderr, "table3_explore: '%s' is not KEY=VALUE\n", argv[i]);
      return 2;
    }
    memcpy(key, argv[i], (size_t)(eq - argv[i]));
    key[eq - argv[i]] = '\0';
    if (sq_run_set(base, key, eq + 1, err, sizeof err) != SQ_OK) {
      fprintf(stderr, "table3_explore: %s\n", err);
      return 2;
    }
  }
  printf("x_mm,y_mm,k_Nmm_per_rad,status,end_reason,opening_deg,F_N,W_N,contact_mm,fold_deg,"
         "min_contact_mm,peak_F_N,wall_s\n");
  double x, y, k;
  while (scanf("%lf %lf %lf", &x, &y, &k) == 3) {
    sqRun *r = sq_run_copy(base);
    char v[64];
    snprintf(v, sizeof v, "%.17g", x);
    sqStatus st = sq_run_set(r, "load_cell.scale_base_x_mm", v, err, sizeof err);
    snprintf(v, sizeof v, "%.17g", y);
    if (st == SQ_OK) st = sq_run_set(r, "load_cell.scale_base_y_mm", v, err, sizeof err);
    snprintf(v, sizeof v, "%.17g", k);
    if (st == SQ_OK) st = sq_run_set(r, "scale.k_base_Nmm_per_rad", v, err, sizeof err);
    Shape sh = {-1, NAN};
    sqRunCallbacks cb;
    memset(&cb, 0, sizeof cb);
    cb.frame = frame;
    cb.user = &sh;
    sqRunResult res;
    memset(&res, 0, sizeof res);
    double t0 = now();
    if (st == SQ_OK) st = sq_run_execute(r, &cb, &res, err, sizeof err);
    double wall = now() - t0;
    sq_run_free(r);
    if (st == SQ_ERR_INPUT) { /* a base the protocol cannot start from: no row's worth */
      printf("%.6g,%.6g,%.6g,SQ_ERR_INPUT,,,,,,,,,\n", x, y, k);
      continue;
    }
    printf("%.6g,%.6g,%.6g,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3f\n", x, y, k,
           sq_status_name(st), res.end_reason, sq_result_number(&res, "final_opening_deg"),
           sq_result_number(&res, "final_F_N"), sq_result_number(&res, "final_W_N"),
           sq_result_number(&res, "final_contact_s_mm"), sh.fold,
           sq_result_number(&res, "min_contact_s_mm"), sq_result_number(&res, "peak_F_N"), wall);
    fflush(stdout);
  }
  sq_run_free(base);
  return 0;
}
