/*
 * runcfg.h: run files (run_key_table.c, run_keys.c, run_items.c, run_validate.c, run_file.c).  One table describes every
 * key: its section, name, type, unit, range, the kinds it belongs to and
 * its field in the parameters; the INI loader (libinih), sq_run_set and
 * sq_run_get, the resolved run.ini writer, and sweeps and fits (which
 * address parameters by "section.key") all go through it, so a key exists
 * in one place only.  The scenarios (scenario_*.c) read the parameters.
 */
#ifndef SQUAMA_RUNCFG_H
#define SQUAMA_RUNCFG_H

#include "core.h"

/* The run kinds, in the order of run.kind's choices. */
typedef enum {
  SQ_KIND_ENGAGEMENT = 0,
  SQ_KIND_GLASS_ARM = 1,
  SQ_KIND_LOAD_CELL = 2,
  SQ_KIND_BELLY = 3,
  SQ_KIND_COUNT
} sqKindId;

enum { SQ_RUNPATH_CONSTANT_VELOCITY = 0, SQ_RUNPATH_TABLE = 1 };
enum { SQ_BELLY_NORMAL_HELD = 0, SQ_BELLY_NORMAL_FREE = 1 };
enum { SQ_DRIVE_VELOCITY = 0, SQ_DRIVE_FORCE = 1 };
enum { SQ_DRIVE_BACKWARD = 0, SQ_DRIVE_FORWARD = 1 };

/* Every parameter of every kind: one field per run-file key. */
typedef struct {
  int kind;
  /* [run] */
  double t_end_s;             /* simulated time limit (s) */
  double output_interval_s;   /* timeseries.csv row interval (s) */
  double frame_interval_s;    /* frames.csv interval (s) */
  int stop_on_lost_contact;   /* end when the engagement is over */
  double lost_contact_hold_s; /* contact must stay lost this long to end (s) */
  double anchor_force_N;      /* anchoring: x force held throughout the window (N); 0 = off */
  double anchor_travel_mm;    /* anchoring: the driver's travel the window spans (mm) */
  double anchor_slide_mm;     /* anchoring: the contact moved at most this along the target (mm) */
  double max_wall_s;          /* wall-time budget (s); 0 = none */
  double max_steps;           /* step budget; 0 = none (default SQ_RUN_DEFAULT_MAX_STEPS) */
  int replicas;               /* engagement: identical scale-pillar pairs side by side */
  double replica_spacing_mm;  /* their spacing along x (mm) */
  /* [integrator] */
  int method;                 /* sqIntegratorKind */
  double dt_s, abs_tol, rel_tol;
  int tol_given;              /* 1: abs_tol given, 2: rel_tol given (else the method's default) */
  int check_every;
  int contact_events;         /* RK4: stop each step at the contact law's switches */
  double switch_ratio;        /* auto: RK4 where the implicit step < switch_ratio dt_s */
  /* [contact] */
  double Kn_N_per_mm, d_ref_mm, Ks_N_per_mm, damping_Ns_per_mm, band_mm, penetration_limit_mm;
  double mu_scale_plastic, mu_scale_glass, mu_glass_plastic, mu_scale_wood;
  int floor;                  /* the wooden block the pillars stand in, at y = 0 */
  int end_caps;               /* rounded body ends */
  int contact_geometry;       /* sqContactGeometry: centerline or surface */
  double joint_radius_mm;     /* rounded joints: arc radius (mm), 0 = sharp */
  /* [scale] */
  int scale_segments;
  double k_base_Nmm_per_rad;
  double theta0_deg;          /* initial base angle below the horizontal (engagement) */
  double theta_free_deg;      /* free opening angle of the base spring, from the belly line */
  int theta_free_initial;     /* 1: theta_free = the initial opening (a passive scale) */
  double belly_angle_deg;     /* theta_b: belly line, + when the head side is lower */
  double scale_E_MPa, scale_density_kg_m3, scale_damping_ratio;
  int scale_rigid;            /* 1: one rigid body on its base spring (sqBodyDef.rigid) */
  sqScaleShape scale_shape;   /* walled and tip lengths, width, wall height, thicknesses (mm) */
  /* [pillar] */
  int pillar_segments;
  double pillar_E_MPa, pillar_density_kg_m3, pillar_damping_ratio;
  sqPillarShape pillar_shape; /* length (engagement, glass arm), width, thickness (mm) */
  /* [belly] */
  double belly_mass_kg;       /* the rigid body the scales ride (kg) */
  double belly_length_mm;     /* its length; the scales must fit (mm) */
  int belly_scales;           /* how many scales */
  double belly_pitch_mm;      /* their spacing along the body (mm) */
  double belly_x0_mm;         /* the first (head-most) scale's base x at the start (mm) */
  double belly_height_mm;     /* the belly line's height above the surface (mm) */
  double belly_lift_mm;       /* it starts this much higher and is lowered (mm) */
  double belly_lower_s;       /* over this time, before the drive starts (s) */
  int belly_normal;           /* SQ_BELLY_NORMAL_*: height held, or free under its weight */
  /* [surface] */
  int surface_pillars;        /* how many pillars */
  double surface_pitch_mm;    /* their spacing (mm) */
  double surface_x0_mm;       /* the first pillar's x (mm) */
  double surface_height_mm;   /* their free length (mm) */
  double surface_segment_mm;  /* a pillar's segment length: round(height / this) segments (mm) */
  double surface_height_spread_mm;   /* heights uniform in height +- this (mm) */
  double surface_position_spread_mm; /* positions uniform in x +- this (mm) */
  int surface_seed;           /* of the spreads' random numbers */
  double surface_incline_deg; /* the surface's angle: 0 level, 90 a vertical wall */
  /* [drive] */
  int drive_kind;             /* SQ_DRIVE_VELOCITY or SQ_DRIVE_FORCE */
  int drive_direction;        /* velocity: SQ_DRIVE_BACKWARD (tail first, +x) or FORWARD */
  double drive_speed_mm_s;    /* velocity: the body's speed (mm/s) */
  double drive_pull_N;        /* force: a pull along +x (tail-ward) on the body (N) */
  double drive_ramp_s;        /* the speed or the pull rises over this time (s) */
  double drive_sliding_speed_mm_s; /* force: faster than this the body slides (mm/s) */
  double drive_hold_tolerance_mm;  /* force: held if its reach grows less than this (mm) */
  double drive_slide_limit_mm;     /* force: the run ends ("slid") after this slide (mm) */
  /* [start] (engagement) */
  double F0_N;                /* first-frame contact force on the pillar (N) */
  double overlap_mm;          /* first-frame depth of the contact below the pillar top (mm) */
  /* [path] (the driven base) */
  int path_kind;
  double vx_mm_s, vy_mm_s;
  char path_file[1024];       /* relative to the run file's folder */
  char path_sha256[65];       /* the file's SHA-256 (hex), or "": not checked */
  double path_time_unit_s;    /* seconds per time unit of the file; 0: its header's */
  double path_length_unit_mm; /* mm per length unit of the file; 0: its header's */
  /* [glass_arm] */
  double arm_contact_height_mm, arm_speed_mm_s, arm_gap_mm, arm_length_mm;
  /* [load_cell] */
  double lc_k_Nmm_per_rad, lc_length_mm, lc_width_mm, lc_thickness_mm, lc_density_kg_m3;
  double lc_scale_base_x_mm, lc_scale_base_y_mm; /* final scale base, from the arm's base (mm) */
  double lc_initial_opening_deg; /* opening theta_o at which the tip first touches the arm */
  double lc_approach_speed_mm_s; /* base speed along its approach path (mm/s) */
  int lc_approach;               /* SQ_LC_APPROACH_*: the path from first touch to the final base */
  double lc_approach_angle_deg;  /* the line's direction: 0 toward the arm, + rising (deg) */
  double lc_settle_s;            /* held at the final base this long before the end (s) */
  int lc_start;                  /* SQ_LC_START_*: the arm unloaded at first touch, or balanced */
} sqRunParams;

/* One value of one scale or pillar of a belly ([scale.N], [pillar.N] in a
 * run file; run_items.c): a key of [scale] or [pillar], or an item key. */
enum { SQ_RUN_MAX_ITEMS = 256 };
enum { SQ_ITEM_POSITION, SQ_ITEM_X, SQ_ITEM_HEIGHT, SQ_ITEM_EXTRAS }; /* the item keys */
typedef struct {
  char section[8];  /* "scale" or "pillar" */
  int index;        /* 1-based: scale 1 is the head-most, pillar 1 the first */
  const void *key;  /* a key of [section], or NULL: the item key `extra` */
  int extra;
  char value[64];   /* as given (a number, a bool, an angle or 'initial') */
} sqRunItem;

/* load_cell.approach: how the base is brought from first touch to its final
 * position (docs/run-files.md#load_cell). */
enum { SQ_LC_APPROACH_LINE, SQ_LC_APPROACH_PIVOT, SQ_LC_APPROACH_X_THEN_Y, SQ_LC_APPROACH_Y_THEN_X };
/* load_cell.start: the arm at first touch. */
enum { SQ_LC_START_TOUCH, SQ_LC_START_BALANCED };

struct sqRun {
  sqRunParams p;
  char base_dir[1024];        /* where relative file names are resolved */
  int nitems;                 /* per-scale and per-pillar values, in the order given */
  sqRunItem items[SQ_RUN_MAX_ITEMS];
};

/* The kind's name ("engagement") and its index by name (-1). */
const char *sq__kind_name(int kind);
int sq__kind_index(const char *name);

/* The key a "section.key" name means for a run of `kind` (opaque), or NULL
 * with err: unknown (with a suggestion), or a key of another kind. */
const void *sq__run_key_lookup(const char *section, const char *name, int kind, char *err,
                               size_t err_sz);
/* 1 if key k is run.kind. */
int sq__run_key_is_kind(const void *k);
/* Index of key k in the table, and the number of keys (the loader's flags). */
int sq__run_key_index(const void *k);
int sq__run_key_count(void);
/* Required key i of a kind ("run.t_end_s"), NULL past the last. */
const char *sq__run_required(int kind, int i);
/* Key k of params p from text, with its range (run_keys.c); its value as a
 * number (SQ_ERR_INPUT for text keys); its unit; 1 if it is a real number. */
sqStatus sq__run_params_set(sqRunParams *p, const void *k, const char *value, char *err,
                            size_t err_sz);
sqStatus sq__run_params_get(const sqRunParams *p, const void *k, double *value);
const char *sq__run_key_unit(const void *k);
const char *sq__run_key_name(const void *k); /* after its section: "theta_free_deg" */
int sq__run_key_real(const void *k);
int sq__run_key_whole(const void *k); /* a whole number (K_INT) */
/* 1 if key is a number a sweep can step: real or whole (not a switch or a choice). */
int sq__run_key_numeric(const sqRun *r, const char *key);

/* Per-scale and per-pillar values (run_items.c).  "scale.N" / "pillar.N":
 * 1 with its section ("scale") and N, else 0. */
int sq__run_item_section(const char *name, char *section, size_t n, int *index);
/* An item section's own key (scale: position_mm; pillar: x_mm, height_mm):
 * 1 and its range, or 0 if `name` is not one. */
int sq__run_item_key_range(const char *section, const char *name, double *lo, double *hi);
/* Set key `name` of item (section, index) in r; replace = 0: an error if it
 * is given already (a file), 1: the new value replaces it (--set). */
sqStatus sq__run_item_set(sqRun *r, const char *section, int index, const char *name,
                          const char *value, int replace, char *err, size_t err_sz);
/* Its value as a number: the item's own, else the whole run's. */
sqStatus sq__run_item_get(const sqRun *r, const char *section, int index, const char *name,
                          double *value);
/* 1 if key `name` of an item section is a real number. */
int sq__run_item_real(const sqRun *r, const char *section, const char *name);
/* ... or a whole number (what a sweep can step) */
int sq__run_item_numeric(const sqRun *r, const char *section, const char *name);
/* Item (section, index)'s parameters: r's with its values applied; its item
 * keys into extra[] (NAN where not given). */
void sq__run_item_params(const sqRun *r, const char *section, int index, sqRunParams *out,
                         double extra[SQ_ITEM_EXTRAS]);
/* Item key `extra` (SQ_ITEM_*) of item (section, index), NAN if not given. */
double sq__run_item_extra(const sqRun *r, const char *section, int index, int extra);
/* Every item within its belly's counts and sound with the whole run. */
sqStatus sq__run_items_check(const sqRun *r, char *err, size_t err_sz);
/* The items as run-file sections, appended to *out (malloc'd, grown); 0 on
 * out of memory. */
int sq__run_items_ini(const sqRun *r, char **out, size_t *len, size_t *cap);

/* The checks that involve more than one key (run_validate.c), after each
 * key's range: SQ_OK or SQ_ERR_INPUT naming the keys and values. */
sqStatus sq__run_check(const sqRunParams *d, char *err, size_t err_sz);
/* A kind's defaults into p (run_defaults.c). */
void sq__run_defaults(sqRunParams *p, int kind);
/* integrator.abs_tol and rel_tol where a run does not give them: 1e-6 for
 * the implicit and automatic methods (what an engagement needs,
 * docs/model.md), 1e-9 for the others (rkf45, rk8pd; RK4 has none). */
#define SQ_RUN_TOL_ADAPTIVE 1e-9
#define SQ_RUN_TOL_IMPLICIT 1e-6
double sq__run_default_tol(int method);
/* Why `key` cannot be set or fitted in run r (unknown, of another kind, or
 * not a real number), into hint. */
void sq__run_key_hint(const sqRun *r, const char *key, char *hint, size_t n);

/* A path relative to the run's folder (absolute paths unchanged). */
void sq__run_path(const sqRun *r, const char *file, char *out, size_t n);

#endif
