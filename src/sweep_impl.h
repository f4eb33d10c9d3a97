/*
 * sweep_impl.h: a sweep's data and its lattice, shared by sweep.c (grids,
 * points, rows) and sweep_refine.c (outcomes, refinement, crests).
 */
#ifndef SQUAMA_SWEEP_IMPL_H
#define SQUAMA_SWEEP_IMPL_H

#include "studies.h"

#define MAXD SQ__LIST_MAX_DIMS
#define METRIC "max_horizontal_disp_mm"
#define MAX_LEVELS 12
#define MAX_POINTS 10000000L

struct sqSweep {
  int dims;
  char param[MAXD][96];
  int count[MAXD];
  double *values[MAXD];
  /* a list of points (a sensitivity design): nlist x dims values */
  double *list;
  long nlist;
  /* refinement */
  int levels;               /* refine_levels: 0 none */
  double tol_mm;            /* refine_tol_mm */
  unsigned mask;            /* bit d: param d+1 is refined */
  int level;                /* levels added so far */
  long long mult[MAXD];     /* lattice steps per grid step: 2^L refined, 1 otherwise */
  long long size[MAXD];     /* lattice points along each parameter */
  long nbase, npoints, cap;
  long long *key;           /* lattice key of every point (refined sweeps) */
  unsigned char *lev;       /* level of every point */
  long long *skey;          /* the points past the grid, sorted by key ... */
  long *sidx;               /* ... and their indexes */
  long long *cells;         /* lower-corner keys of the cells of the last level added */
  long ncells;
};

/* the lattice (sweep.c) */
int sq__sweep_refined(const sqSweep *sw, int d);
long long sq__sweep_key_of(const sqSweep *sw, const long long *c);
void sq__sweep_coords_of(const sqSweep *sw, long long key, long long *c);
void sq__sweep_grid_indexes(const sqSweep *sw, long index, long long *b);
double sq__sweep_lattice_value(const sqSweep *sw, int d, long long c);
long sq__sweep_find_key(const sqSweep *sw, long long key);
void sq__sweep_point_values(const sqSweep *sw, long index, double *v);

#endif
