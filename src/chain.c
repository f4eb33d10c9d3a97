/* chain.c: solves with a chain's mass matrix (dense Cholesky, GSL) at the
 * directions of an evaluation. */
#include "chain.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

int sq__chain_solve(const sqBodyModel *bm, sqScratch *w, const double *q, double *acc) {
  size_t n = (size_t)bm->n;
  sq__mass_matrix(bm, w->cs + bm->seg0, w->sn + bm->seg0, w->M);
  gsl_matrix_view Mv = gsl_matrix_view_array(w->M, n, n);
  gsl_vector_const_view qv = gsl_vector_const_view_array(q, n);
  gsl_vector_view av = gsl_vector_view_array(acc, n);
  if (gsl_linalg_cholesky_decomp1(&Mv.matrix) != GSL_SUCCESS) return -1;
  if (gsl_linalg_cholesky_solve(&Mv.matrix, &qv.vector, &av.vector) != GSL_SUCCESS) return -1;
  return 0;
}

double sq__inverse_mass(const sqBodyModel *bm, int j, double r, double ux, double uy,
                        sqScratch *w) {
  int n = bm->n;
  for (int k = 0; k < n; k++) {
    int g = bm->seg0 + k;
    /* only the unit force: Q_k = ds_k n_k.u for k < j, r n_j.u for k = j */
    w->q[k] = k < j ? bm->ds[k] * (-w->sn[g] * ux + w->cs[g] * uy)
                    : k == j ? r * (-w->sn[g] * ux + w->cs[g] * uy) : 0.0;
  }
  if (sq__chain_solve(bm, w, w->q, w->acc) != 0) return 0.0;
  double v = 0.0;
  for (int k = 0; k < n; k++) v += w->q[k] * w->acc[k];
  return v;
}
