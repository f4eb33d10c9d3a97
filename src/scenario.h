/*
 * scenario.h: the scenes of the run kinds (scenario_*.c).  A scenario reads
 * a run's parameters and fills a scene: the world's bodies, materials and
 * contact pairs, the angles some bodies start at, the observers (columns
 * of timeseries.csv) and the engagement monitors, and the end time.  The
 * run layer (run.c) turns a scene into a model and a state and drives it;
 * a new kind is a new scenario, with no change to the driver.
 */
#ifndef SQUAMA_SCENARIO_H
#define SQUAMA_SCENARIO_H

#include "runcfg.h"

#define SQ_SCENE_MAX_OBSERVERS 32

typedef struct {
  int nb, cap;
  sqBodyDef *bodies;
  sqSegmentDef *segs;            /* SQ_MAX_SEGMENTS per body */
  int npairs;
  sqContactPairDef pairs[8];
  sqContactDef contact;
  /* bodies that start bent: all at the same angles (first-frame pillars) */
  int nbent, *bent;
  double bent_angles[SQ_MAX_SEGMENTS];
  /* carriers (the belly's trunk) */
  int ncarriers;
  sqCarrierDef carriers[1];
  /* what the driver watches */
  int nobs, neng;
  sqObserverDef obs[SQ_SCENE_MAX_OBSERVERS];
  sqEngagementDef *eng;          /* one per body at most */
  double gravity[2];             /* mm/s^2 */
  int stop_observer, stop_below; /* a limit on an observer that ends the run, or -1 */
  double stop_at;
  const char *stop_reason;
  double t_end_s;
  /* storage that must outlive the world definition */
  double *path_block;            /* a table path's t, x, y (one block) */
  double lc_path[3][2];          /* the load cell's two-point approach */
  /* for the result */
  int scale;                     /* the scale's body, or -1 */
  int first_scale, nscales;      /* belly: the scales' bodies, consecutive */
  double direction;              /* belly: +1 the drive or load points +x (tail-ward), -1 -x */
  double release_s;              /* belly: the drive starts */
  double sliding_from_s;         /* belly: rows from here on may count as sliding */
} sqScene;

sqStatus sq__scene_init(sqScene *sc, int max_bodies);
void sq__scene_free(sqScene *sc);
/* A new body slot pointing at its own segment storage; *index = its index. */
sqBodyDef *sq__scene_add(sqScene *sc, int *index);
/* A one-segment body (a floor, an arm): name, segment, modulus (MPa),
 * density (kg/m^3), material, group and direction (deg); kinematic unless
 * given a base spring later. */
sqBodyDef *sq__scene_rod(sqScene *sc, int *index, const char *name, sqSegmentDef seg, double E_MPa,
                         double density_kg_m3, int material, int group, double direction_deg);
/* The materials' pairs and the contact settings from the run's keys. */
void sq__scene_contact(const sqRunParams *p, sqScene *sc);
/* The paper's pillar with the run's material keys, at base x (mm). */
sqStatus sq__scene_pillar(const sqRunParams *p, sqScene *sc, double base_x_mm, int *index,
                          char *err, size_t err_sz);
/* The paper's scale: base at (bx, by), initial angle theta below the
 * horizontal, base spring about the free opening angle. */
sqStatus sq__scene_scale(const sqRunParams *p, sqScene *sc, double theta_deg, double bx,
                         double by, int *index, char *err, size_t err_sz);
/* The time series of a driver engaging a target (timeseries.csv columns,
 * docs/formats.md), and its engagement monitor; scale and pillar may be -1. */
void sq__scene_watch(const sqRunParams *p, sqScene *sc, int driver, int target, int driver_node,
                     int scale, int pillar);

/* The scale's length from the run's shape keys (mm). */
double sq__scene_scale_length(const sqRunParams *p);
/* A pillar of free length `length_mm` (the shape's if <= 0) at base x. */
sqStatus sq__scene_pillar_length(const sqRunParams *p, sqScene *sc, double base_x_mm,
                                 double length_mm, int *index, char *err, size_t err_sz);

sqStatus sq__scene_engagement(const sqRun *r, sqScene *sc, char *err, size_t err_sz);
sqStatus sq__scene_belly(const sqRun *r, sqScene *sc, char *err, size_t err_sz);

/* A named value appended to a run's result (NULL if it is full). */
sqValue *sq__result_add(sqRunResult *r, const char *name, sqValueKind kind, double x);
void sq__result_add_text(sqRunResult *r, const char *name, const char *text);

/* The belly's time series as it is sampled: t, x, v, resisting, normal,
 * engaged, anchored per row (the observers' order in sq__scene_belly). */
typedef struct {
  int n, cap;
  double *v; /* 7 per row */
} sqBellyRows;

/* Keep a row; -1 if out of memory. */
int sq__belly_rows_add(sqBellyRows *b, const sqRow *row);
void sq__belly_rows_free(sqBellyRows *b);
/* The belly's result values from its rows and monitors, and its scales
 * table through table() (user passed on); non-zero if table() stopped it. */
int sq__belly_result(const sqRun *r, const sqScene *sc, const sqBellyRows *rows,
                     const sqDriveResult *dr, sqRunResult *res,
                     int (*table)(void *user, const char *name, const sqRow *row), void *user);
sqStatus sq__scene_glass_arm(const sqRun *r, sqScene *sc, char *err, size_t err_sz);
sqStatus sq__scene_load_cell(const sqRun *r, sqScene *sc, char *err, size_t err_sz);

#endif
