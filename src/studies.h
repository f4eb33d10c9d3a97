/*
 * studies.h: what the studies module's files share (sweep.c,
 * sensitivity.c): a sweep over an explicit list of points, which is how a
 * sensitivity design is run by the sweep runner, and the fields of the
 * rows sq_sweep_row writes.
 */
#ifndef SQUAMA_STUDIES_H
#define SQUAMA_STUDIES_H

#include "runcfg.h"

/* The most parameters of a list of points (a sensitivity design: GSL's
 * Sobol sequence has 40 dimensions, two per parameter). */
#define SQ__LIST_MAX_DIMS 20

/* A sweep over n points given by value: point i sets key names[d] to
 * values[i * dims + d]; it has no refinement.  NULL if out of memory. */
sqSweep *sq__sweep_list(int dims, const char (*names)[96], long n, const double *values);

/* The field of a sweep row (as sq_sweep_row writes it) that holds result
 * value `name` of the run's kind, or -1 if the kind's rows have none. */
int sq__sweep_field(const sqSweep *sw, const sqRun *base, const char *name);
/* Field k of a row (0: index) into buf; NULL if the row has fewer. */
const char *sq__row_field(const char *row, int k, char *buf, size_t n);

#endif
