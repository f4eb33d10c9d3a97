/* test_search.c: the fit's search (fit.c, sq__search) on problems whose
 * answers are known, so that a global method is shown to find a global
 * optimum where a local one stops in the nearest valley:
 * - Rastrigin's function in 3 dimensions, shifted so that its minimum (0)
 *   is at an arbitrary point of the box, about 10^3 local minima;
 * - Branin's function (three global minima of 0.397887 at known points);
 * - a planted optimum beside a region where every evaluation "fails"
 *   (scores 1e12, as a failed run does in a fit).
 * Every method gives the same answer twice.  White-box: it calls the
 * library's internal search. */
#include "check.h"

#include "fit.h"

#include <string.h>

#define PI 3.14159265358979323846

static const double shift[3] = {1.2345, -2.4321, 0.7712};
static int calls;

static double rastrigin(void *user, const double *x, int eval) {
  (void)user;
  (void)eval;
  calls++;
  double f = 30.0;
  for (int i = 0; i < 3; i++) {
    double z = x[i] - shift[i];
    f += z * z - 10.0 * cos(2 * PI * z);
  }
  return f;
}

static double branin(void *user, const double *x, int eval) {
  (void)user;
  (void)eval;
  double a = 1, b = 5.1 / (4 * PI * PI), c = 5 / PI, r = 6, s = 10, t = 1 / (8 * PI);
  double u = x[1] - b * x[0] * x[0] + c * x[0] - r;
  return a * u * u + s * (1 - t) * cos(x[0]) + s;
}

/* a bowl with its minimum (0) at (0.62, 0.31), beside a band x0 in [0.65, 0.8]
 * where every evaluation fails */
static double planted(void *user, const double *x, int eval) {
  (void)user;
  (void)eval;
  if (x[0] > 0.65 && x[0] < 0.8) return 1e12;
  double a = x[0] - 0.62, b = x[1] - 0.31;
  return 50 * a * a + 20 * b * b + 0.3 * (1 - cos(40 * a)) ;
}

static sqFitDef box(int n, double lo, double hi, int algorithm, int evals, int polish) {
  sqFitDef f;
  memset(&f, 0, sizeof f);
  f.nparam = n;
  for (int i = 0; i < n; i++) f.lower[i] = lo, f.upper[i] = hi;
  f.algorithm = algorithm;
  f.starts = 1;
  f.xtol_rel = 1e-8;
  f.max_evals = evals;
  f.local = 0; /* sbplx */
  f.local_evals = polish;
  return f;
}

static const char *const names[] = {"sbplx", "neldermead", "bobyqa", "cobyla", "direct",
                                    "direct_l", "crs2", "isres", "mlsl"};

static void test_rastrigin(void) {
  char err[256];
  sqSearchResult r, r2;
  /* a local method from the box's centre stops in a valley near it */
  sqFitDef f = box(3, -5.12, 5.12, 0, 2000, 0);
  CHECK(sq__search(&f, rastrigin, NULL, NULL, &r, err, sizeof err) == SQ_OK, "%s", err);
  printf("rastrigin, sbplx from the centre: f = %.4g at (%.3f, %.3f, %.3f)\n", r.best_f,
         r.best_x[0], r.best_x[1], r.best_x[2]);
  CHECK(r.best_f > 0.9, "the local method should stop in a local minimum: %.3g", r.best_f);
  /* the global methods, 3000 evaluations with a 300-evaluation polish */
  for (int a = 4; a < 9; a++) {
    f = box(3, -5.12, 5.12, a, 3000, 300);
    calls = 0;
    CHECK(sq__search(&f, rastrigin, NULL, NULL, &r, err, sizeof err) == SQ_OK, "%s", err);
    double d = 0;
    for (int i = 0; i < 3; i++) d = fmax(d, fabs(r.best_x[i] - shift[i]));
    printf("rastrigin, %s: f = %.3g at %.2g from the optimum, %d evaluations\n", names[a],
           r.best_f, d, r.evals);
    CHECK(r.evals <= 3000 && calls == r.evals, "%s: budget %d, calls %d", names[a], r.evals, calls);
    if (a == 4 || a == 8) { /* direct and mlsl must find it (direct_l, locally biased, and
                               crs2 and isres at this budget stop in a neighbouring valley) */
      CHECK(r.best_f < 1e-6 && d < 1e-4, "%s: f = %.3g, %.3g from the optimum", names[a], r.best_f, d);
    }
    CHECK(sq__search(&f, rastrigin, NULL, NULL, &r2, err, sizeof err) == SQ_OK, "%s", err);
    CHECK(r2.best_f == r.best_f && r2.evals == r.evals && r2.best_x[0] == r.best_x[0],
          "%s: the same answer twice", names[a]);
  }
}

static void test_branin(void) {
  char err[256];
  sqSearchResult r;
  static const double opt[3][2] = {{-PI, 12.275}, {PI, 2.275}, {9.42478, 2.475}};
  sqFitDef f = box(2, 0, 0, 4, 400, 100);
  f.lower[0] = -5, f.upper[0] = 10, f.lower[1] = 0, f.upper[1] = 15;
  CHECK(sq__search(&f, branin, NULL, NULL, &r, err, sizeof err) == SQ_OK, "%s", err);
  double d = INFINITY;
  for (int k = 0; k < 3; k++) d = fmin(d, hypot(r.best_x[0] - opt[k][0], r.best_x[1] - opt[k][1]));
  printf("branin, direct: f = %.8f, %.2g from the nearest of its three minima\n", r.best_f, d);
  CHECK(fabs(r.best_f - 0.397887357729739) < 1e-7 && d < 1e-3, "branin: f = %.9f, d = %.3g",
        r.best_f, d);
}

static void test_planted(void) {
  char err[256];
  sqSearchResult r;
  sqFitDef f = box(2, 0, 1, 4, 300, 100);
  CHECK(sq__search(&f, planted, NULL, NULL, &r, err, sizeof err) == SQ_OK, "%s", err);
  printf("planted beside a failing band, direct: f = %.3g at (%.5f, %.5f)\n", r.best_f,
         r.best_x[0], r.best_x[1]);
  CHECK(r.best_f < 1e-8 && fabs(r.best_x[0] - 0.62) < 1e-4 && fabs(r.best_x[1] - 0.31) < 1e-4,
        "planted optimum: f = %.3g at (%.6f, %.6f)", r.best_f, r.best_x[0], r.best_x[1]);
}

/* an interrupt stops the search between evaluations */
static double stopper(void *user, const double *x, int eval) {
  (void)x;
  if (eval == 25) *(volatile int *)user = 1;
  return 1.0;
}

static void test_interrupt(void) {
  char err[256];
  volatile int flag = 0;
  sqSearchResult r;
  sqFitDef f = box(2, 0, 1, 4, 300, 50);
  CHECK(sq__search(&f, stopper, (void *)&flag, &flag, &r, err, sizeof err) == SQ_OK, "%s", err);
  CHECK(r.stopped && r.evals == 25, "stopped after %d evaluations", r.evals);
}

/* several starts without a given start: the first at the centre, the
 * second elsewhere (the Halton sequence's first point is the centre too,
 * and the second start repeated the first, evaluation for evaluation) */
static double first_points[4][2];
static int npoints;
static double recorder(void *user, const double *x, int eval) {
  (void)user;
  (void)eval;
  if (npoints < 4 && eval == 1 + npoints * 40) /* each start's first evaluation */
    first_points[npoints][0] = x[0], first_points[npoints][1] = x[1], npoints++;
  return (x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7);
}

static void test_starts(void) {
  char err[256];
  sqSearchResult r;
  sqFitDef f = box(2, 0, 1, 0, 80, 0);
  f.starts = 2;
  f.xtol_rel = 1e-300; /* each start spends its 40 evaluations */
  CHECK(sq__search(&f, recorder, NULL, NULL, &r, err, sizeof err) == SQ_OK, "%s", err);
  CHECK(npoints == 2 && first_points[0][0] == 0.5 && first_points[0][1] == 0.5 &&
            first_points[1][0] != 0.5 && first_points[1][1] != 0.5,
        "two starts from (%g, %g) and (%g, %g)", first_points[0][0], first_points[0][1],
        first_points[1][0], first_points[1][1]);
}

/* max_evals is the user's budget: no method runs more evaluations than it
 * (NLopt's DIRECT asked for 2 at a budget of 1, CRS2 for 301 at 300; an
 * evaluation is a whole simulation), and a budget spent is NLopt's
 * "maxeval reached", not a forced stop. */
static void test_budget_is_kept(void) {
  char err[256];
  static const int budgets[] = {1, 2, 37, 300};
  for (int a = 0; a < 9; a++)
    for (int b = 0; b < 4; b++) {
      sqFitDef f = box(3, -5.12, 5.12, a, budgets[b], 0);
      f.xtol_rel = 1e-12; /* no early convergence: the budget ends it */
      sqSearchResult r;
      calls = 0;
      CHECK(sq__search(&f, rastrigin, NULL, NULL, &r, err, sizeof err) == SQ_OK, "%s", err);
      CHECK(r.evals <= budgets[b] && calls == r.evals, "%s at max_evals %d: %d evaluations (%d calls)",
            names[a], budgets[b], r.evals, calls);
      CHECK(r.nlopt_result != -5, "%s at %d: NLopt result %d, not a forced stop", names[a],
            budgets[b], r.nlopt_result);
    }
}

int main(void) {
  test_budget_is_kept();
  test_starts();
  test_rastrigin();
  test_branin();
  test_planted();
  test_interrupt();
  return check_done("test_search");
}
