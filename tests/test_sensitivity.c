/* test_sensitivity.c: the Sobol estimators against the Ishigami function,
 * whose indices are known in closed form (Ishigami & Homma 1990; Saltelli
 * et al., Global Sensitivity Analysis: The Primer, 2008, 4.8):
 *   f = sin x1 + a sin^2 x2 + b x3^4 sin x1,  x_i uniform on [-pi, pi],
 *   V1 = (1 + b pi^4 / 5)^2 / 2,  V2 = a^2 / 8,  V3 = 0,
 *   V13 = b^2 pi^8 (1/18 - 1/50) = 8 b^2 pi^8 / 225,
 *   V = V1 + V2 + V13,  S_i = V_i / V,  ST1 = (V1 + V13) / V,  ST2 = S2,
 *   ST3 = V13 / V.
 * With a = 7, b = 0.1: S = (0.314, 0.442, 0), ST = (0.558, 0.442, 0.244).
 * - The estimates converge to them (within 0.03 at 8192 base samples,
 *   closer than at 512), and the 95 % bootstrap intervals hold them.
 * - An additive function (no interactions) has S1 = ST: f = x1 + 2 x2 on
 *   [0, 1]^2 gives S = ST = (1/5, 4/5).
 * - A base sample with a failed run (NaN) is left out; a constant output has
 *   no indices (NaN); the design is the same every time and lies in [0, 1). */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static double ishigami(const double *u) {
  double x1 = -PI + 2 * PI * u[0], x2 = -PI + 2 * PI * u[1], x3 = -PI + 2 * PI * u[2];
  return sin(x1) + 7 * sin(x2) * sin(x2) + 0.1 * pow(x3, 4) * sin(x1);
}

/* the indices of f over n base samples */
static void indices(int k, long n, double (*f)(const double *), int nboot, sqSobolIndex *out,
                    long *used) {
  double *x = malloc(sizeof *x * (size_t)n * (size_t)(k + 2) * (size_t)k);
  double *y = malloc(sizeof *y * (size_t)n * (size_t)(k + 2));
  char err[256] = "";
  CHECK(sq_sobol_design(k, n, x, err, sizeof err) == SQ_OK, "%s", err);
  for (long p = 0; p < n * (k + 2); p++) y[p] = f(x + p * k);
  CHECK(sq_sobol_indices(k, n, y, nboot, 0.95, out, used, err, sizeof err) == SQ_OK, "%s", err);
  free(x);
  free(y);
}

static double additive(const double *u) { return u[0] + 2 * u[1]; }
static double constant(const double *u) { (void)u; return 3; }
static double with_nan(const double *u) { return u[0] < 0.25 && u[1] < 0.25 ? NAN : additive(u); }

int main(void) {
  const double a = 7, b = 0.1, p4 = pow(PI, 4), p8 = pow(PI, 8);
  double V1 = 0.5 * (1 + b * p4 / 5) * (1 + b * p4 / 5), V2 = a * a / 8, V13 = 8 * b * b * p8 / 225;
  double V = V1 + V2 + V13;
  double S[3] = {V1 / V, V2 / V, 0}, ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  CHECK(fabs(V - (a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5)) < 1e-12, "V %g", V);

  sqSobolIndex fine[3], coarse[3];
  long used = 0;
  indices(3, 8192, ishigami, 200, fine, &used);
  CHECK(used == 8192, "used %ld", used);
  indices(3, 512, ishigami, 0, coarse, &used);
  double err_fine = 0, err_coarse = 0;
  for (int i = 0; i < 3; i++) {
    printf("x%d: S1 %.4f [%.4f, %.4f] (exact %.4f)  ST %.4f [%.4f, %.4f] (exact %.4f)\n", i + 1,
           fine[i].S1, fine[i].S1_lo, fine[i].S1_hi, S[i], fine[i].ST, fine[i].ST_lo, fine[i].ST_hi,
           ST[i]);
    CHECK(fabs(fine[i].S1 - S[i]) < 0.03, "S1 of x%d: %.4f, exact %.4f", i + 1, fine[i].S1, S[i]);
    CHECK(fabs(fine[i].ST - ST[i]) < 0.03, "ST of x%d: %.4f, exact %.4f", i + 1, fine[i].ST, ST[i]);
    CHECK(fine[i].S1_lo <= S[i] && S[i] <= fine[i].S1_hi, "x%d: S1 %.4f outside [%.4f, %.4f]", i + 1,
          S[i], fine[i].S1_lo, fine[i].S1_hi);
    CHECK(fine[i].ST_lo <= ST[i] && ST[i] <= fine[i].ST_hi, "x%d: ST %.4f outside [%.4f, %.4f]",
          i + 1, ST[i], fine[i].ST_lo, fine[i].ST_hi);
    CHECK(fine[i].S1_lo < fine[i].S1_hi && fine[i].ST_lo < fine[i].ST_hi, "x%d: empty intervals", i + 1);
    err_fine += fabs(fine[i].S1 - S[i]) + fabs(fine[i].ST - ST[i]);
    err_coarse += fabs(coarse[i].S1 - S[i]) + fabs(coarse[i].ST - ST[i]);
  }
  CHECK(err_fine < err_coarse, "more samples, closer: %g at 8192 vs %g at 512", err_fine, err_coarse);
  /* interaction: x1 and x3 act together, so ST1 > S1 and ST3 > S3 = 0 */
  CHECK(fine[0].ST_lo > fine[0].S1_hi && fine[2].ST_lo > 0.15, "interactions of x1 and x3");

  /* additive: S1 = ST = (1/5, 4/5) */
  sqSobolIndex ad[2];
  indices(2, 4096, additive, 100, ad, &used);
  CHECK(fabs(ad[0].S1 - 0.2) < 0.01 && fabs(ad[0].ST - 0.2) < 0.01, "additive x1: %g %g", ad[0].S1, ad[0].ST);
  CHECK(fabs(ad[1].S1 - 0.8) < 0.01 && fabs(ad[1].ST - 0.8) < 0.01, "additive x2: %g %g", ad[1].S1, ad[1].ST);

  /* a failed run drops its base sample; the rest still estimate the indices */
  sqSobolIndex nn[2];
  indices(2, 4096, with_nan, 0, nn, &used);
  CHECK(used > 3000 && used < 4096, "base samples kept: %ld of 4096", used);
  CHECK(isfinite(nn[0].S1) && isfinite(nn[1].ST), "indices from the rest");

  /* a constant output has no indices */
  sqSobolIndex cst[2];
  indices(2, 64, constant, 20, cst, &used);
  CHECK(isnan(cst[0].S1) && isnan(cst[1].ST) && isnan(cst[0].S1_lo), "constant: NaN");

  /* the design: in [0, 1), the same every time, A and B differ, AB^i = A but column i from B */
  int k = 4;
  long n = 16;
  double *x1 = malloc(sizeof(double) * (size_t)(n * (k + 2) * k)), *x2 = malloc(sizeof(double) * (size_t)(n * (k + 2) * k));
  char err[256];
  CHECK(sq_sobol_design(k, n, x1, err, sizeof err) == SQ_OK && sq_sobol_design(k, n, x2, err, sizeof err) == SQ_OK, "%s", err);
  CHECK(memcmp(x1, x2, sizeof(double) * (size_t)(n * (k + 2) * k)) == 0, "the same design twice");
  int in = 1, ab = 1;
  for (long j = 0; j < n; j++) {
    const double *r = x1 + j * (k + 2) * k;
    for (int c = 0; c < (k + 2) * k; c++) in &= r[c] >= 0 && r[c] < 1;
    for (int i = 0; i < k; i++)
      for (int c = 0; c < k; c++) ab &= r[(2 + i) * k + c] == (c == i ? r[k + c] : r[c]);
  }
  CHECK(in && ab, "design in [0, 1) (%d), AB^i from A and B (%d)", in, ab);
  CHECK(sq_sobol_design(21, n, x1, err, sizeof err) == SQ_ERR_INPUT, "21 parameters refused");
  free(x1);
  free(x2);
  return check_done("sensitivity");
}
