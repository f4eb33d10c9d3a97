/*
 * modal.c: a chain's mass matrix, the one routine that dynamics (through
 * chain.c), the stability bound and modal analysis share, and its natural
 * frequencies linearised about the straight configuration: K v = w^2 M v
 * (GSL's generalised symmetric eigensolver).
 *
 *   M_ij = I_i delta_ij + ds_i ds_j cos(phi_i - phi_j) mu_max(i,j),
 *   mu_j = m_j/2 + sum_{k>j} m_k off the diagonal, m_j/4 + ... on it.
 */
#include "model.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdlib.h>

void sq__mass_matrix(const sqBodyModel *bm, const double *cs, const double *sn, double *M) {
  int n = bm->n;
  for (int i = 0; i < n; i++) {
    M[i * n + i] = bm->icm[i] + bm->ds[i] * bm->ds[i] * bm->mu_diag[i];
    for (int j = 0; j < i; j++) {
      double c = cs[i] * cs[j] + sn[i] * sn[j]; /* cos(phi_i - phi_j) */
      double v = bm->ds[i] * bm->ds[j] * c * bm->mu_off[i];
      M[i * n + j] = v;
      M[j * n + i] = v;
    }
  }
}

sqStatus sq__body_frequencies(const sqBodyModel *bm, double *wmin, double *wmax) {
  int n = bm->n;
  if (bm->rigid) { /* one mode: the body swinging on its base spring */
    *wmin = *wmax = sqrt(bm->k[0] / bm->J0);
    return SQ_OK;
  }
  gsl_matrix *K = gsl_matrix_calloc((size_t)n, (size_t)n);
  gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_vector *ev = gsl_vector_alloc((size_t)n);
  gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc((size_t)n);
  double *cs = calloc(2 * (size_t)n, sizeof(double));
  sqStatus st = SQ_OK;
  if (!K || !M || !ev || !ws || !cs) {
    st = SQ_ERR_NOMEM;
    goto done;
  }
  /* the straight chain: every relative angle zero, cos(phi_i - phi_j) = 1 */
  double *sn = cs + n;
  for (int j = 0; j < n; j++) cs[j] = 1.0, sn[j] = 0.0;
  sq__mass_matrix(bm, cs, sn, M->data);
  for (int j = 0; j < n; j++) {
    /* V = 1/2 k_0 phi_0^2 + sum_{j>=1} 1/2 k_j (phi_j - phi_{j-1})^2 */
    *gsl_matrix_ptr(K, (size_t)j, (size_t)j) += bm->k[j];
    if (j > 0) {
      *gsl_matrix_ptr(K, (size_t)(j - 1), (size_t)(j - 1)) += bm->k[j];
      *gsl_matrix_ptr(K, (size_t)j, (size_t)(j - 1)) -= bm->k[j];
      *gsl_matrix_ptr(K, (size_t)(j - 1), (size_t)j) -= bm->k[j];
    }
  }
  if (gsl_eigen_gensymm(K, M, ev, ws) != GSL_SUCCESS) {
    st = SQ_ERR_SOLVE;
    goto done;
  }
  *wmin = INFINITY;
  *wmax = 0.0;
  for (int j = 0; j < n; j++) {
    double w = sqrt(fabs(gsl_vector_get(ev, (size_t)j)));
    if (w > *wmax) *wmax = w;
    if (w < *wmin) *wmin = w;
  }
done:
  free(cs);
  gsl_eigen_gensymm_free(ws);
  gsl_vector_free(ev);
  gsl_matrix_free(M);
  gsl_matrix_free(K);
  return st;
}
