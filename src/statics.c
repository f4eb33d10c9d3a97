/*
 * statics.c: the direct static equilibrium of the discrete chains.
 *
 * Solves Q(phi) = 0 (springs, dead loads, gravity), the full nonlinear
 * equations, with GSL's scaled hybrid Powell solver
 * (gsl_multiroot_fdfsolver_hybridsj) and the exact Jacobian, which for
 * dead loads is the tridiagonal spring matrix plus a diagonal.  The dead loads are raised in a few
 * increments (load continuation), each solve starting from the last, so a
 * large-deflection equilibrium is found from the straight start.
 */
#include "passive.h"
#include "state.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <math.h>
#include <string.h>

typedef struct {
  const sqModel *m;
  sqScratch *w;
  double scale;
} StaticCtx;

static int static_f(const gsl_vector *x, void *params, gsl_vector *f) {
  StaticCtx *c = params;
  sq__static_forces(c->m, x->data, c->scale, f->data, c->w);
  for (size_t i = 0; i < f->size; i++)
    if (!isfinite(f->data[i])) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

static int static_df(const gsl_vector *x, void *params, gsl_matrix *J) {
  StaticCtx *c = params;
  /* J is dof x dof with tda == dof (allocated by GSL for this size) */
  if (J->tda != J->size2) return GSL_EBADFUNC;
  sq__static_jacobian(c->m, x->data, c->scale, J->data, c->w);
  return GSL_SUCCESS;
}

static int static_fdf(const gsl_vector *x, void *params, gsl_vector *f, gsl_matrix *J) {
  int g = static_f(x, params, f);
  return g != GSL_SUCCESS ? g : static_df(x, params, J);
}

sqStatus sq_static_solve(const sqModel *m, sqState *s, double tol, int max_iter) {
  if (!sq__state_of(m, s)) return SQ_ERR_INPUT;
  int n = m->angle_dof; /* the carriers stay where the state has them */
  if (n == 0) return SQ_OK;
  if (!(tol > 0.0) || max_iter < 1) return SQ_ERR_INPUT;
  sqScratch w;
  if (sq__scratch_init(&w, m) != SQ_OK) return SQ_ERR_NOMEM;
  gsl_multiroot_fdfsolver *slv =
      gsl_multiroot_fdfsolver_alloc(gsl_multiroot_fdfsolver_hybridsj, (size_t)n);
  gsl_vector *x = gsl_vector_alloc((size_t)n);
  sqStatus st = SQ_OK;
  if (!slv || !x) {
    st = SQ_ERR_NOMEM;
    goto done;
  }
  StaticCtx ctx = {m, &w, 0.0};
  gsl_multiroot_function_fdf fn = {static_f, static_df, static_fdf, (size_t)n, &ctx};
  memcpy(x->data, s->y, sizeof(double) * (size_t)n);
  const int increments = 10;
  for (int inc = 1; inc <= increments && st == SQ_OK; inc++) {
    ctx.scale = (double)inc / increments;
    if (gsl_multiroot_fdfsolver_set(slv, &fn, x) != GSL_SUCCESS) {
      st = SQ_ERR_SOLVE;
      break;
    }
    /* converged: residual below tol, or the Newton step at round-off level
     * (1e-13 relative) - with stiff springs (k ~ EI/ds grows with n) the
     * residual's round-off floor can sit above a tight tol */
    int it = 0, conv = 0;
    while (it++ < max_iter) {
      int g = gsl_multiroot_fdfsolver_iterate(slv);
      if (gsl_multiroot_test_residual(slv->f, tol) == GSL_SUCCESS ||
          (g == GSL_SUCCESS && gsl_multiroot_test_delta(slv->dx, slv->x, 0.0, 1e-13) == GSL_SUCCESS)) {
        conv = 1;
        break;
      }
      if (g != GSL_SUCCESS && g != GSL_ENOPROG && g != GSL_ENOPROGJ) break;
    }
    if (!conv) st = SQ_ERR_NO_CONVERGENCE;
    gsl_vector_memcpy(x, slv->x);
  }
  if (st == SQ_OK) {
    memcpy(s->y, x->data, sizeof(double) * (size_t)n);
    memset(s->y + m->dof, 0, sizeof(double) * (size_t)m->dof);
    sq__state_forget(s);
  }
done:
  gsl_vector_free(x);
  gsl_multiroot_fdfsolver_free(slv);
  sq__scratch_free(&w);
  return st;
}
