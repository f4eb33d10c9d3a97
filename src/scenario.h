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
#define SQ_SCENE_MAX_ENGAGEMENTS 4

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
  /* what the driver watches */
  int nobs, neng;
  sqObserverDef obs[SQ_SCENE_MAX_OBSERVERS];
  sqEngagementDef eng[SQ_SCENE_MAX_ENGAGEMENTS];
  double t_end_s;
  /* storage that must outlive the world definition */
  double *path_block;            /* a table path's t, x, y (one block) */
  double lc_path[3][2];          /* the load cell's two-point approach */
  /* for the result */
  int scale;                     /* the scale's body, or -1 */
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

sqStatus sq__scene_engagement(const sqRun *r, sqScene *sc, char *err, size_t err_sz);
sqStatus sq__scene_glass_arm(const sqRun *r, sqScene *sc, char *err, size_t err_sz);
sqStatus sq__scene_load_cell(const sqRun *r, sqScene *sc, char *err, size_t err_sz);

#endif
