/*
 * fit.h: the search behind sq_fit_run (fit.c), for any objective over a
 * fit's box: the local methods from several deterministic starts, or a
 * global method over the whole box and a local polish of its best point
 * (docs/run-files.md#fits).  tests/test_fit.c gives it problems whose
 * answers are known.
 */
#ifndef SQUAMA_FIT_H
#define SQUAMA_FIT_H

#include "runcfg.h"

/* The objective at x (the fit's units); eval counts the evaluations from 1. */
typedef double (*sqSearchFn)(void *user, const double *x, int eval);

typedef struct {
  int evals, starts_done, nlopt_result, stopped;
  double best_f;               /* the smallest objective seen */
  double best_u[SQ_FIT_MAX];   /* where, in the unit box */
  double best_x[SQ_FIT_MAX];   /* where, in the fit's units */
} sqSearchResult;

/* Minimise fn over f's box with f's algorithm, start, starts, budget,
 * tolerance and polish; *interrupt (may be NULL) stops it between
 * evaluations (res->stopped).  Returns SQ_OK or SQ_ERR_NOMEM. */
sqStatus sq__search(const sqFitDef *f, sqSearchFn fn, void *user, volatile int *interrupt,
                    sqSearchResult *res, char *err, size_t err_sz);

#endif
