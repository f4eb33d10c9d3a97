/*
 * squama.h: the one header users of libsquama include.
 *
 * squama simulates planar chains of rigid segments joined by torsional
 * springs (a snake's ventral scale, a plastic pillar, rigid probes), after
 * Marvi, Cook, Streator and Hu, "Snakes move their scales to increase
 * friction".  The conventions are in docs/model.md, the layout of the
 * library in docs/architecture.md.
 *
 * Units at this interface are the paper's: mm, N, s, N*mm/rad, MPa (N/mm^2),
 * kg for masses, kg*mm^2 for mass moments of inertia, degrees for angles a
 * person reads (radians where a field says _rad).  Internally the library
 * works in mm-N-s-tonne, which is consistent (1 N = 1 t*mm/s^2).
 *
 * Frames: x horizontal (the direction the snake is dragged), y up.  A
 * body's "direction" angles are measured counter-clockwise from +x
 * (math convention).  The scale's base angle theta of the paper is measured
 * clockwise below the horizontal: direction = -theta.
 *
 * Shape of the API (after Box2D v3 and MuJoCo):
 *   - definitions: plain structs with sq_default_*() initialisers; arrays
 *     are a pointer and a count, read (and copied) when the model is built,
 *   - sq_model_build(): definitions -> validated, immutable sqModel,
 *   - sqState: everything that changes during a run, contact history too,
 *   - sqIntegrator: a stepper and its buffers; every call takes the model,
 *   - sq_drive(): runs any world to its end with observers (columns of a
 *     time series) and engagement monitors,
 *   - runs: a run file (sqRun, opaque, keys "section.key") -> a scenario's
 *     world and observers -> sq_drive -> a result of named values,
 *   - every fallible call returns an sqStatus; loaders and builders fill a
 *     caller's error buffer with the file, line, field or key and the value
 *     at fault.  Memory the library allocates for the caller is released
 *     with sq_free() unless a *_free() function is named.  Pointer
 *     arguments must not be NULL unless the comment says so (every
 *     *_free() takes NULL; an error buffer may be NULL with err_sz 0;
 *     callbacks and their tables may be NULL); a (buf, n) writer writes
 *     nothing into n = 0.
 * The library keeps no global mutable state and never exits the process.
 * Note: sq_model_build() switches off GSL's default abort-on-error handler
 * (gsl_set_error_handler_off), because every GSL status is checked here.
 */
#ifndef SQUAMA_H
#define SQUAMA_H

#include <stddef.h>
#include <stdint.h>

/* SQ_API marks the library's interface.  libsquama is compiled with
 * -fvisibility=hidden, so the shared library exports these functions and
 * nothing else (its internal sq__* functions stay private). */
#if defined(__GNUC__) || defined(__clang__)
#define SQ_API __attribute__((visibility("default")))
#else
#define SQ_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** @defgroup status Status codes @{ */

/* X-macro: name, sentence.  Values > SQ_ERR_IO are numerical failures of a
 * run (the CLI exits 3); input errors are SQ_ERR_INPUT (exit 2). */
#define SQ_STATUS_LIST(X)                                                        \
  X(SQ_OK, "success")                                                            \
  X(SQ_ERR_INPUT, "invalid input: a definition, option or file value is wrong")  \
  X(SQ_ERR_NOMEM, "out of memory")                                               \
  X(SQ_ERR_IO, "a file could not be read or written")                            \
  X(SQ_ERR_NONFINITE, "NaN or Inf appeared in the state")                        \
  X(SQ_ERR_PENETRATION, "contact overlap went past the contact range")           \
  X(SQ_ERR_ENERGY, "energy grew without input: the step is unstable")           \
  X(SQ_ERR_UNSTABLE, "the step is beyond the integrator's stability limit")      \
  X(SQ_ERR_STEP_COLLAPSE, "the adaptive step size collapsed")                    \
  X(SQ_ERR_BUDGET, "the step or wall-time budget was exceeded")                  \
  X(SQ_ERR_SOLVE, "a linear or nonlinear solve failed")                          \
  X(SQ_ERR_NO_CONVERGENCE, "an iteration did not converge")                      \
  X(SQ_ERR_INTERRUPTED, "the run was interrupted")                              \
  X(SQ_ERR_CROSSING, "two bodies' centre lines crossed where no node was in contact")

typedef enum {
#define SQ_X_ENUM(name, msg) name,
  SQ_STATUS_LIST(SQ_X_ENUM)
#undef SQ_X_ENUM
  SQ_STATUS_COUNT
} sqStatus;

/** Name of a status ("SQ_ERR_INPUT"). */
SQ_API const char *sq_status_name(sqStatus s);
/** A sentence describing a status. */
SQ_API const char *sq_status_message(sqStatus s);

/** squama's version ("0.2.0") and the git revision it was built from. */
SQ_API const char *sq_version(void);
SQ_API const char *sq_git_revision(void);

/** Release memory the library allocated for the caller. */
SQ_API void sq_free(void *p);

/** @} */

/** @defgroup toolkit Text: numbers and tables @{ */

/**
 * The whole of `text` as one finite decimal number (blanks around it
 * allowed).  Returns 1 and sets *out, or 0 (empty, trailing junk, past
 * double's range, NaN, infinity, hexadecimal such as 0x10).  A value below
 * double's smallest reads as the subnormal or 0 strtod gives (the caller's
 * range then judges it).
 */
SQ_API int sq_parse_number(const char *text, double *out);
/** A comma-separated list of at most `max` numbers; returns the count, or
 * -1 if an item is not a number, is empty, or there are more than `max`. */
SQ_API int sq_parse_number_list(const char *text, double *out, int max);

/**
 * A delimited text table (CSV, or Tracker's tab- or semicolon-separated
 * exports): read as a stream of rows, each a list of trimmed fields.  The
 * reader is bounded: a line longer than max_line_bytes, a NUL or control
 * byte, more than max_rows rows, more than 2 max_rows + 1024 lines (blank
 * and comment lines included) or more than max_bytes bytes end it with an
 * error naming FILE:LINE, before the rest of the input is read.
 */
typedef struct {
  char delimiter;          /**< ',' '\t' ';' ' '; 0: from the header line (tab, ';', ',', blanks) */
  int comments;            /**< 1: lines starting with '#' are skipped (default 1) */
  size_t max_line_bytes;   /**< longest line accepted (default 4096) */
  long max_rows;           /**< most rows after the header (default 100000) */
  long long max_bytes;     /**< most bytes read (default 1 GiB) */
} sqTableDef;

SQ_API sqTableDef sq_default_table_def(void);

/** One line of a table as the reader hands it on. */
typedef struct {
  int line;                /**< line number in the file, from 1 */
  int count;               /**< number of fields */
  char *const *field;      /**< trimmed fields (writable; valid during the call) */
  char delimiter;          /**< the delimiter in use */
  long long offset;        /**< byte offset of the line's start in the file */
  size_t length;           /**< its bytes, without the newline */
  int ended;               /**< 1 if a newline ends it (0: the file's cut last line) */
} sqTableLine;

/**
 * Read `path` and call row() for every line that is not blank or a comment,
 * in order.  row() returns 0 to go on, 1 to stop early (success), or -1
 * after filling err (the reader adds nothing).  Returns SQ_OK, SQ_ERR_IO if
 * the file cannot be opened, or SQ_ERR_INPUT with err "FILE:LINE: ...".
 */
SQ_API sqStatus sq_table_scan(const char *path, const sqTableDef *def,
                              int (*row)(void *user, const sqTableLine *line, char *err,
                                         size_t err_sz),
                              void *user, char *err, size_t err_sz);

/** A whole table in memory: the first line read is the header. */
typedef struct sqTable sqTable;

/** Read a table whose first non-comment line names its columns; every row
 * must have as many fields as the header. */
SQ_API sqStatus sq_table_read(const char *path, const sqTableDef *def, sqTable **out, char *err,
                              size_t err_sz);
SQ_API void sq_table_free(sqTable *t);
SQ_API int sq_table_rows(const sqTable *t);
SQ_API int sq_table_columns(const sqTable *t);
/** Column index by exact name, or -1. */
SQ_API int sq_table_column(const sqTable *t, const char *name);
SQ_API const char *sq_table_name(const sqTable *t, int col);
/** Field text ("" outside the table). */
SQ_API const char *sq_table_text(const sqTable *t, int row, int col);
/** Field as a number: NaN if empty or not a number. */
SQ_API double sq_table_value(const sqTable *t, int row, int col);
/** The file line of row `row`, for messages. */
SQ_API int sq_table_line(const sqTable *t, int row);
/** The columns `names` (n of them) into cols, or SQ_ERR_INPUT with err
 * "FILE: no column 'NAME'". */
SQ_API sqStatus sq_table_require(const sqTable *t, const char *const *names, int *cols, int n,
                                 char *err, size_t err_sz);
/** Every field of the columns cols[0..n-1] is a number or empty (no
 * value), or SQ_ERR_INPUT with err "FILE:LINE: NAME: 'TEXT' is not a
 * number": sq_table_value reads NaN for both, this tells them apart. */
SQ_API sqStatus sq_table_check_numbers(const sqTable *t, const int *cols, int n, char *err,
                                       size_t err_sz);

/** SHA-256 of n bytes as 64 lowercase hexadecimal digits. */
SQ_API void sq_sha256_hex(const void *data, size_t n, char hex[65]);
/** The most bytes sq_file_sha256 reads (1 GiB, the table reader's limit). */
#define SQ_FILE_HASH_MAX_BYTES (1LL << 30)
/** SHA-256 of a file's bytes into hex; SQ_ERR_IO if it cannot be read,
 * SQ_ERR_INPUT past SQ_FILE_HASH_MAX_BYTES (an endless input). */
SQ_API sqStatus sq_file_sha256(const char *path, char hex[65], char *err, size_t err_sz);

/** @} */

/** @defgroup body Bodies: geometry and material @{ */

#define SQ_MAX_SEGMENTS 256

typedef enum {
  SQ_SECTION_RECT = 0, /**< solid rectangle width_mm x thickness_mm */
  SQ_SECTION_U = 1     /**< U: base plate (width - 2t) x t, two walls t x wall_height */
} sqSectionKind;

/** One segment's geometry. The bending axis is along the width. */
typedef struct {
  double length_mm;      /**< segment length ds (mm), e.g. 1.75 */
  double thickness_mm;   /**< t: thickness, or wall and base thickness of a U (mm) */
  double width_mm;       /**< b: overall width (mm), e.g. 25 */
  double wall_height_mm; /**< h: U-section wall height (mm); ignored for RECT */
  sqSectionKind kind;
} sqSegmentDef;

typedef enum {
  SQ_BASE_SPRING_GIVEN = 0,     /**< base_stiffness_Nmm_per_rad as given */
  SQ_BASE_SPRING_ZERO_SLOPE = 1 /**< cantilever rule of paper 3.6: k_base = 2n/(n-1) * k_1 */
} sqBaseRule;

typedef enum {
  SQ_PATH_FIXED = 0,             /**< base stays at (x0, y0) */
  SQ_PATH_CONSTANT_VELOCITY = 1, /**< base at (x0 + vx t, y0 + vy t) */
  SQ_PATH_TABLE = 2              /**< base at (x0 + dx(t), y0 + dy(t)) from a table */
} sqPathKind;

/**
 * A tabulated displacement of the base: times strictly increasing (s),
 * displacements (mm) relative to the path's (x0, y0).  Interpolated with
 * GSL's Steffen spline (monotone, C1: continuous velocity, bounded
 * acceleration) for 3 or more points, linearly for 2.  Before the first
 * time and after the last the base holds still at the end values.
 */
typedef struct {
  int count;
  const double *t_s, *dx_mm, *dy_mm; /**< count values each; copied by sq_model_build */
} sqPathTable;

/** The prescribed motion of a body's base node. */
typedef struct {
  sqPathKind kind;
  double x0_mm, y0_mm;      /**< base position at t = 0 (mm) */
  double vx_mm_s, vy_mm_s;  /**< velocity for CONSTANT_VELOCITY (mm/s), e.g. 26.2 */
  sqPathTable table;        /**< for SQ_PATH_TABLE */
} sqPathDef;

/**
 * A chain body: node 0 at the base, node n at the tip; joint i (i = 1..n)
 * sits at node i-1 and carries a torsional spring on the relative angle of
 * segment i to segment i-1 (joint 1: to the base frame).
 */
typedef struct {
  const char *name;            /**< for messages and output ("scale", "pillar"); copied */
  int segment_count;           /**< n, 1..SQ_MAX_SEGMENTS */
  const sqSegmentDef *segments;/**< n segments, base to tip; copied by sq_model_build */
  double youngs_modulus_MPa;   /**< E (N/mm^2), e.g. 400 (scale), 2280 (pillar) */
  double density_kg_m3;        /**< rho, e.g. 4900 (scale), 1390 (pillar) */
  double damping_ratio;        /**< zeta per joint, c_i = 2 zeta sqrt(k_i J_i); 0.01 scale, 0.1 pillar */
  sqBaseRule base_rule;
  double base_stiffness_Nmm_per_rad; /**< used with SQ_BASE_SPRING_GIVEN, e.g. 4 */
  double rest_direction_deg;   /**< base spring's rest: direction of segment 1 (deg, CCW from +x) */
  double initial_direction_deg;/**< initial direction of the (straight) chain (deg, CCW from +x) */
  int kinematic;               /**< 1: rigid, moved only by its path (a glass arm, the floor) */
  int group;                   /**< bodies of one group do not touch each other */
  int material;                /**< index into the world's materials (default 1, plastic) */
  int one_sided;               /**< contact.geometry = surface: 1 = the centre line is the body's
                                    contact face (a floor, a glass edge); 0 (default) = every
                                    segment is a capsule of half its thickness */
  int carrier;                 /**< -1 (default): the base follows `path`; k >= 0: the base rides
                                    carrier k, at (path.x0_mm, path.y0_mm) from its reference
                                    point (path.kind must be SQ_PATH_FIXED) */
  sqPathDef path;
  int rigid;                   /**< 1: the joints after the base are locked: the chain turns as
                                    one straight rigid body (its mass and moment of inertia about
                                    the base) on its base spring, with one angle (every segment's,
                                    in the state); its contact geometry is still its n segments.
                                    Damping: c = 2 zeta sqrt(k_base J_base). 0 (default): flexible */
} sqBodyDef;

/** Defaults: an empty flexible body at the origin pointing up, clamped,
 * on its own (fixed) path. */
SQ_API sqBodyDef sq_default_body_def(void);

/**
 * The paper's scale (paper 3.4 as read in docs/model.md): 9.4 mm long,
 * a walled U-section of `segments/2` segments over 7 mm and a tip section
 * of `segments/2` over 2.4 mm; `segments` even, default 8.  The segment
 * geometry is written to seg[0..segments-1], which def then points to.
 * theta0_deg: initial base angle below the horizontal; the base spring's
 * free angle is set equal to it (a passive scale).
 */
SQ_API sqStatus sq_scale_def(sqBodyDef *def, sqSegmentDef *seg, int segments, double theta0_deg,
                             double base_stiffness_Nmm_per_rad, char *err, size_t err_sz);

/** The paper's pillar: 4 mm free length, 24.2 x 0.12 mm, E = 2280 MPa,
 * uniform; segment geometry into seg[0..segments-1]. */
SQ_API sqStatus sq_pillar_def(sqBodyDef *def, sqSegmentDef *seg, int segments, double base_x_mm,
                              char *err, size_t err_sz);

/** A scale's shape: a walled U-section part from the base, then a flat tip
 * part whose width falls to zero; the thickness falls linearly from base
 * to tip, the wall height as sqrt(1 - f^2) over the walled part. */
typedef struct {
  double walled_length_mm;   /**< walled part, e.g. 7 */
  double tip_length_mm;      /**< tip part, e.g. 2.4 */
  double width_mm;           /**< overall width b, e.g. 25 */
  double wall_height_mm;     /**< wall height at the base, e.g. 3.6 */
  double base_thickness_mm;  /**< thickness at the base, e.g. 0.7 */
  double tip_thickness_mm;   /**< thickness at the tip, e.g. 0.07 */
} sqScaleShape;

/** The paper's scale shape (Table 1 as read in docs/model.md#the-scale). */
SQ_API sqScaleShape sq_paper_scale_shape(void);

/** sq_scale_def with a shape of one's own. */
SQ_API sqStatus sq_scale_shape_def(sqBodyDef *def, sqSegmentDef *seg, int segments,
                            const sqScaleShape *shape, double theta0_deg,
                            double base_stiffness_Nmm_per_rad, char *err, size_t err_sz);

/** A pillar's shape: a uniform strip. */
typedef struct {
  double length_mm;          /**< free length (height), e.g. 4 */
  double width_mm;           /**< e.g. 24.2 */
  double thickness_mm;       /**< e.g. 0.12 */
} sqPillarShape;

/** The paper's pillar shape. */
SQ_API sqPillarShape sq_paper_pillar_shape(void);

/** sq_pillar_def with a shape of one's own. */
SQ_API sqStatus sq_pillar_shape_def(sqBodyDef *def, sqSegmentDef *seg, int segments,
                             const sqPillarShape *shape, double base_x_mm, char *err,
                             size_t err_sz);

/** Derived properties of one segment (the `squama describe` table). */
typedef struct {
  double length_mm;
  double thickness_mm;
  double width_mm;
  double wall_height_mm;      /**< 0 for a rectangular section */
  double area_mm2;
  double mass_kg;
  double inertia_kg_mm2;      /**< mass moment of inertia about the centre of mass, in-plane */
  double I_area_mm4;          /**< area moment about the section's own centroidal axis */
  double k_joint_Nmm_per_rad; /**< spring of the joint at this segment's proximal node */
  double damping_Nmms_per_rad;/**< viscous moment coefficient of this segment */
} sqSegmentProps;

/** @} */

/** @defgroup world World and model @{ */

#define SQ_MAX_BODIES 4096
#define SQ_MAX_CARRIERS 64

/**
 * A carrier: a rigid body that translates without turning (a snake's
 * trunk, a sled), on which the bases of chains ride.  Each of its two
 * coordinates either follows `path` (prescribed, like a chain's base) or is
 * free: it then moves under gravity, the applied force and the forces its
 * chains exert on it at their bases (docs/model.md#carriers).  A free
 * coordinate follows the path too until release_s (from the path's position
 * and velocity at t = 0), then moves freely on from where it is.
 */
typedef struct {
  const char *name;            /**< for messages ("belly"); copied */
  double mass_kg;              /**< its own mass, without the chains it carries (kg), > 0 */
  int free_x, free_y;          /**< 1: the coordinate is free (after release_s); 0: it follows path */
  double release_s;            /**< free coordinates follow the path until this time (s), >= 0 */
  double fx_N, fy_N;           /**< an applied force (a pull) from release_s on (N) */
  double force_ramp_s;         /**< the force rises as a smoothstep over this time after release (s) */
  sqPathDef path;              /**< the reference point at t = 0 (x0, y0) and, for the coordinates
                                    that are not free, their motion */
} sqCarrierDef;

/** Defaults: a 1 kg carrier at the origin, both coordinates on a fixed path. */
SQ_API sqCarrierDef sq_default_carrier_def(void);

/** A dead point force (fixed direction) on a body, ramped in smoothly. */
typedef struct {
  int body;              /**< body index */
  int segment;           /**< 1..n */
  double r_mm;           /**< distance from the segment's proximal node (mm); ds = at its distal node */
  double fx_N, fy_N;     /**< force (N) */
  double ramp_s;         /**< 0: on at t = 0; else raised as smoothstep over ramp_s (s) */
} sqLoadDef;

/** A material, for the contact parameters of each pair. */
typedef struct {
  const char *name;      /**< "scale", "plastic", ... */
} sqMaterialDef;

/** The paper's materials: the default table of sq_default_world_def(). */
enum { SQ_MAT_SCALE = 0, SQ_MAT_PLASTIC = 1, SQ_MAT_GLASS = 2, SQ_MAT_WOOD = 3 };

/**
 * Penalty contact between the nodes of one body and the segments of
 * another (paper 3.2), with stick-slip friction (docs/model.md#contact):
 * the parameters of one pair of materials.
 */
typedef struct {
  int material_a, material_b;  /**< material indices; the order does not matter */
  double mu;                   /**< friction coefficient (static = kinetic), e.g. 0.13 */
  double Kn_N_per_mm;          /**< normal penalty stiffness, paper's "0.93 MPa" read as 930 N/mm */
  double d_ref_mm;             /**< distance at which contact begins (mm), paper 0.009 */
  double Ks_N_per_mm;          /**< tangential (stick) stiffness; not printed: default = Kn */
  double damping_Ns_per_mm;    /**< optional normal dashpot (N*s/mm); default 0, as the paper */
} sqContactPairDef;

/** What the contact law measures its gap between. */
typedef enum {
  SQ_CONTACT_CENTERLINE = 0, /**< nodes against centre lines (paper 3.2); bodies have no thickness */
  SQ_CONTACT_SURFACE = 1     /**< every segment a capsule of half its thickness (one_sided bodies:
                                  their centre line); the gap is between surfaces */
} sqContactGeometry;

/** World-wide contact settings, and the parameters of every material
 * pair that the world's pair table does not list. */
typedef struct {
  int enabled;                 /**< 0: bodies pass through each other (default 1) */
  sqContactPairDef other;      /**< for unlisted pairs (its material fields are ignored) */
  double band_mm;              /**< nodes closer than this are tracked (side memory), default 10 d_ref */
  double penetration_limit_mm; /**< overlap d_ref - d beyond which a run fails, default 3 d_ref */
  int end_caps;                /**< 1 (default): a node past a body's end touches the end node
                                    (a rounded end of radius d_ref); 0: the paper's literal rule */
  sqContactGeometry geometry;  /**< what touches: centre lines (default, the paper's rule) or
                                    capsules of half the thickness (docs/model.md#surface-geometry) */
  double joint_radius_mm;      /**< rounded joints: for contact every joint of a chain is an arc of
                                    this radius (mm) tangent to both segments, so gap and normal
                                    are continuous over it; default 0.027 (3 d_ref), 0 = sharp */
} sqContactDef;

/** Defaults: the paper's K_n, d_ref, K_s = K_n; mu 0.3 for unlisted pairs. */
SQ_API sqContactDef sq_default_contact_def(void);
/** A pair of materials with the paper's contact parameters and friction mu. */
SQ_API sqContactPairDef sq_default_contact_pair(int material_a, int material_b, double mu);

typedef struct {
  int body_count;
  const sqBodyDef *bodies;     /**< body_count definitions; copied by sq_model_build */
  int load_count;
  const sqLoadDef *loads;      /**< load_count dead loads; copied */
  double gravity_mm_s2[2];     /**< gravity vector (mm/s^2), e.g. {0, -9806.65}; default {0, 0} */
  int material_count;
  const sqMaterialDef *materials; /**< default: the paper's four (scale, plastic, glass, wood) */
  int pair_count;
  const sqContactPairDef *pairs;  /**< default: the paper's pairs (scale-plastic 0.13,
                                       scale-glass 0.29, scale-wood 0.13, scale-scale 0.13);
                                       two for the same materials (either order) are refused */
  sqContactDef contact;
  int carrier_count;
  const sqCarrierDef *carriers;   /**< carrier_count carriers (default none); copied */
} sqWorldDef;

SQ_API sqWorldDef sq_default_world_def(void);

typedef struct sqModel sqModel;

/** Validate definitions and derive the immutable model. */
SQ_API sqStatus sq_model_build(const sqWorldDef *def, sqModel **out, char *err, size_t err_sz);
SQ_API void sq_model_free(sqModel *m);

SQ_API int sq_model_body_count(const sqModel *m);
SQ_API int sq_model_segment_count(const sqModel *m, int body);
/** Total number of degrees of freedom: every flexible body's segment
 * angles, then every carrier's free coordinates. */
SQ_API int sq_model_dof(const sqModel *m);
/** Length of the state vector: the coordinates (dof: angles in rad, then
 * carrier coordinates in mm), then their rates (rad/s, mm/s). */
SQ_API int sq_model_state_size(const sqModel *m);
SQ_API int sq_model_carrier_count(const sqModel *m);
SQ_API const char *sq_model_carrier_name(const sqModel *m, int carrier);
/** The carrier body `body` rides, or -1 (also for a body the model lacks). */
SQ_API int sq_model_body_carrier(const sqModel *m, int body);
SQ_API const char *sq_model_body_name(const sqModel *m, int body);
/** Index of the body named `name` (the first, if several have it), or -1. */
SQ_API int sq_model_find_body(const sqModel *m, const char *name);
/** Whether a body is kinematic (moved only by its path); 0 for a body the
 * model lacks. */
SQ_API int sq_model_body_kinematic(const sqModel *m, int body);
/** Total length of a body (mm); NaN for a body the model lacks. */
SQ_API double sq_model_body_length_mm(const sqModel *m, int body);
/** Derived properties of segment `seg` (1..n) of `body`. */
SQ_API sqStatus sq_model_segment(const sqModel *m, int body, int seg, sqSegmentProps *out);

/**
 * Zero-slope base-spring factor of paper 3.6 for n segments: k_base/k_1 =
 * 2n/(n-1), so that the 2nd-order one-sided difference slope at the base
 * node vanishes under a small tip load (derivation in docs/model.md).
 * Returns 0 for n < 2, where the 3-node stencil does not exist.
 */
SQ_API double sq_zero_slope_factor(int n);

/**
 * Highest natural angular frequency (rad/s) of the model linearised about
 * its initial configuration (springs only), from the generalised symmetric
 * eigenproblem K v = w^2 M v.  Used to choose a stable fixed step.
 */
SQ_API sqStatus sq_model_max_frequency(const sqModel *m, double *omega_max_rad_s);
/** Lowest natural angular frequency (rad/s), as above. */
SQ_API sqStatus sq_model_min_frequency(const sqModel *m, double *omega_min_rad_s);

/** @} */

/** @defgroup state State @{ */

typedef struct sqState sqState;

/** A state of model m.  It may be used with m or with any model of the
 * same shape (the same bodies, segment counts and carriers, e.g. m rebuilt
 * with other stiffnesses); a function given a model of another shape,
 * even one with as many degrees of freedom, refuses the state
 * (SQ_ERR_INPUT), reads it as NaN, or (sq_state_reset) leaves it as it
 * is. */
SQ_API sqStatus sq_state_new(const sqModel *m, sqState **out);
SQ_API void sq_state_free(sqState *s);
/** Back to t = 0: straight bodies at their initial directions, at rest. */
SQ_API void sq_state_reset(const sqModel *m, sqState *s);
/** Copy everything (time, angles, rates, contact history, counters) from
 * src to dst; both made for the same model. */
SQ_API sqStatus sq_state_copy(const sqModel *m, sqState *dst, const sqState *src);
SQ_API double sq_state_time_s(const sqState *s);
/** The state vector (sq_model_state_size values: the coordinates, angles
 * in rad then carrier coordinates in mm, then their rates in rad/s and
 * mm/s) into y. */
SQ_API void sq_state_get(const sqModel *m, const sqState *s, double *y);
/** Set time and state vector; the contact history is cleared and rebuilt
 * before the next step. */
SQ_API sqStatus sq_state_set(const sqModel *m, sqState *s, double t_s, const double *y);
/** Set a body's segment directions (rad, CCW from +x), n values; clears
 * the contact history.  A rigid body has one angle: all n must be equal
 * (SQ_ERR_INPUT otherwise).  sq_state_set leaves that to its caller: a rigid
 * body's angles and rates must be equal among its segments. */
SQ_API sqStatus sq_state_set_angles(const sqModel *m, sqState *s, int body,
                                    const double *angles_rad);
/** Segment direction (rad, CCW from +x), seg 1..n; NaN for a body or
 * segment the model does not have. */
SQ_API double sq_state_angle_rad(const sqModel *m, const sqState *s, int body, int seg);
/** Segment angular velocity (rad/s), seg 1..n; NaN as above. */
SQ_API double sq_state_rate_rad_s(const sqModel *m, const sqState *s, int body, int seg);
/** Position of node 0..n of a body (mm) at the state's time; NaN for a
 * body or node the model does not have. */
SQ_API void sq_state_node(const sqModel *m, const sqState *s, int body, int node,
                   double *x_mm, double *y_mm);
/** Position (mm) and velocity (mm/s) of a carrier's reference point. */
SQ_API void sq_state_carrier(const sqModel *m, const sqState *s, int carrier, double *x_mm,
                      double *y_mm, double *vx_mm_s, double *vy_mm_s);

typedef struct {
  double kinetic_mJ;   /**< kinetic energy (N*mm = mJ) */
  double spring_mJ;    /**< torsional spring energy */
  double gravity_mJ;   /**< gravitational potential (0 at the origin) */
  double load_mJ;      /**< potential of the dead loads, -F.x at full load */
  double contact_mJ;   /**< penalty energy: 1/2 Kn overlap^2 + 1/2 Ks (stick stretch)^2 */
} sqEnergy;

/** One tracked node-segment contact, as of the last accepted step. */
typedef struct {
  int node_body, node;     /**< the node: body index and node index 0..n */
  int seg_body, segment;   /**< the opposing body and its segment 1..n under the node */
  int active;              /**< 1: in contact (d < d_ref) */
  int slipping;            /**< 1: slipping at mu N; 0: sticking */
  double s_mm;             /**< arc length along seg_body from its base to the contact point */
  double overlap_mm;       /**< d_ref - d (> 0 when active) */
  double normal_N;         /**< normal force magnitude */
  double tangential_N;     /**< friction force along seg_body (+ toward its tip), on the node */
  double fx_N, fy_N;       /**< total contact force on the node; the opposite acts on seg_body */
  double x_mm, y_mm;       /**< contact point */
} sqContactInfo;

/** Number of tracked contacts (active or within the tracking band). */
SQ_API int sq_state_contact_count(const sqState *s);
/** Contact i, 0 <= i < count, in a fixed order (node body, opposing body, node). */
SQ_API sqStatus sq_state_contact(const sqState *s, int i, sqContactInfo *out);
/** Recompute the contact set from the state's configuration (sq_step does
 * it itself after sq_state_set or sq_state_set_angles). */
SQ_API sqStatus sq_state_refresh_contacts(const sqModel *m, sqState *s);

SQ_API sqEnergy sq_state_energy(const sqModel *m, const sqState *s);
/** The largest contact overlap d_ref - d at the last contact update (mm). */
SQ_API double sq_state_max_overlap_mm(const sqState *s);

/** Counters of the work done on a state. */
typedef struct {
  uint64_t steps;      /**< accepted steps */
  uint64_t rejected;   /**< rejected steps (adaptive steppers) */
  uint64_t rhs_evals;  /**< right-hand-side evaluations */
} sqStats;

SQ_API sqStats sq_state_stats(const sqState *s);

/** @} */

/** @defgroup integrate Integration @{ */

typedef enum {
  SQ_INTEGRATOR_RK4 = 0,   /**< classical fixed-step RK4 (the paper's) */
  SQ_INTEGRATOR_RKF45 = 1, /**< GSL embedded Runge-Kutta-Fehlberg 4(5), adaptive */
  SQ_INTEGRATOR_RK8PD = 2, /**< GSL embedded Prince-Dormand 8(9), adaptive */
  SQ_INTEGRATOR_IMPLICIT = 3, /**< SUNDIALS ARKODE ESDIRK, error-controlled and stiff, with
                                  frozen contact modes and events at every contact change */
  SQ_INTEGRATOR_AUTO = 4 /**< the implicit method where its steps are long, RK4 at dt_s (on
                              its grid) where they would be short or where an implicit step
                              fails, switched by the implicit method's step
                              (sqIntegratorDef.switch_ratio) */
} sqIntegratorKind;

/** The most state variables (2 x the degrees of freedom) the implicit and
 * automatic methods take: they keep a dense Jacobian (8 n^2 bytes, n
 * right-hand sides to build); a larger model is refused (SQ_ERR_INPUT). */
#define SQ_IMPLICIT_MAX_STATES 4096

typedef struct {
  sqIntegratorKind kind;
  double dt_s;           /**< fixed step (RK4), or first step (adaptive, implicit) (s), e.g. 1e-6 */
  double abs_tol;        /**< adaptive: absolute tolerance on angles (rad) and rates (rad/s);
                              implicit: on angles (rad) and carrier coordinates (mm), and
                              1e3 abs_tol on their rates (per s); default 1e-10 (run files:
                              1e-9, and 1e-6 for implicit and auto, what an engagement needs) */
  double rel_tol;        /**< adaptive, implicit, auto: relative tolerance (default as abs_tol) */
  double min_dt_s;       /**< adaptive, implicit: step below this is a collapse (s); above
                              dt_s (the first step) it is refused (SQ_ERR_INPUT) but for
                              auto, whose RK4 takes such a step over */
  int check_every;       /**< RK4: every this many steps (default 500; 0 = never) check that
                              dt is within RK4's stability limit 2.785 / w for a bound w on
                              the highest frequency, springs and active contacts included
                              (SQ_ERR_UNSTABLE), and, in a world without input, that energy
                              does not grow (SQ_ERR_ENERGY). The checks only read: results
                              are the same bits with or without them. */
  int check_stability;   /**< 1 (default): the stability-limit check; 0: energy check only */
  int contact_events;    /**< RK4: 1 = no step straddles a switch of the contact law: inside
                              a step every track keeps its mode (frozen, as the implicit
                              method's), a step that crosses a touch, release or stick-slip
                              switch is cut back to it (to 1e-4 of the step) and the rest of
                              the step taken after the update, so the steps (and sq_drive's
                              rows and frames) stay on the dt_s grid; restores RK4's order
                              across the law's kinks at practical steps.
                              0 (default): the paper's RK4, the law as it is. The implicit
                              method always locates them; rkf45 and rk8pd refuse 1; auto
                              applies it to its RK4 stints. */
  double switch_ratio;   /**< auto: a step of the implicit method that its error control
                              chose (not cut short by a root, a breakpoint or an output time,
                              nor the first after a restart or a cut) shorter than
                              switch_ratio dt_s hands over to RK4 at dt_s, on its grid, for a
                              stint of 64 steps (doubled, up to 4096, while the implicit
                              method comes back short before 4 long steps; RK4's stability
                              check on each stint's first step), after which the implicit
                              method resumes with a first step of 2 switch_ratio dt_s;
                              dimensionless, >= 1 (default 16) */
} sqIntegratorDef;

SQ_API sqIntegratorDef sq_default_integrator_def(void);
/** The tolerance (abs_tol = rel_tol) that run files give a method where
 * none is set: 1e-6 for implicit and auto (what an engagement needs,
 * docs/model.md), 1e-9 for rkf45 and rk8pd (and for RK4, which has none).
 * The Python world API's implicit and auto integrators take it too;
 * sq_default_integrator_def's 1e-10 is the library's own. */
SQ_API double sq_default_tolerance(sqIntegratorKind kind);
/** Parse "rk4", "rkf45", "rk8pd", "implicit", "auto". Returns -1 if unknown. */
SQ_API int sq_integrator_kind_from_name(const char *name);
SQ_API const char *sq_integrator_kind_name(sqIntegratorKind k);

typedef struct sqIntegrator sqIntegrator;

/**
 * An integrator for states of model m (or of any model of the same size).
 * What it remembers of a run between steps (RK4's energy check, the
 * adaptive step, the automatic method's stint, a cut step's rest, the
 * implicit method's step) is kept with each state, so one integrator may
 * step several states, in turn or one after another.  A state set from
 * outside (sq_state_set, sq_state_set_angles, sq_state_reset,
 * sq_static_solve; even to the values it had), or last stepped by another
 * integrator, starts its run as with a new integrator.  RK4 and rkf45 /
 * rk8pd give a state the same bits however the integrator was used for
 * others; the implicit method (and auto) restarts ARKODE on every change
 * of state, from the state's own step, so states stepped in turn cost it
 * more and agree with a state stepped alone to its tolerance, not bit for
 * bit.  An integrator's buffers serve one call at a time: two threads may
 * share a model, but each needs its own integrator (or a lock around it).
 */
SQ_API sqStatus sq_integrator_new(const sqModel *m, const sqIntegratorDef *def, sqIntegrator **out,
                                  char *err, size_t err_sz);
SQ_API void sq_integrator_free(sqIntegrator *in);

/**
 * Advance the state by one step (RK4: dt, or t_max - t if that is shorter;
 * adaptive: one accepted step of at most t_max - t), then update the
 * contact history at the accepted state.  t_max_s = +Inf sets no limit; a
 * t_max_s at or before the state's time takes no step and returns SQ_OK
 * (a loop of sq_step must move t_max_s on); NaN is SQ_ERR_INPUT.  If the
 * step itself fails, the state is left at the last good step; a check of
 * the new state (RK4's energy check, the contact's penetration limit)
 * that fails leaves it at that state, where it failed.
 */
SQ_API sqStatus sq_step(const sqModel *m, sqState *s, sqIntegrator *in, double t_max_s);

/** Advance to t_end_s exactly (the last fixed step is shortened); a
 * t_end_s that is not finite is SQ_ERR_INPUT (infinity would never end),
 * and one at or before the state's time returns SQ_OK without moving. */
SQ_API sqStatus sq_advance(const sqModel *m, sqState *s, sqIntegrator *in, double t_end_s);

/** sq_advance in parts: the same steps toward t_end_s, but at most
 * max_steps of them (max_steps <= 0: no limit), so that a caller can
 * return to its own loop between calls (a Python interpreter its signals,
 * Ctrl-C; a GUI its events).  Each step is sq_step(.., t_end_s), as in
 * sq_advance, so calls that reach t_end_s leave the state bit for bit as
 * one sq_advance does.  *done (if not NULL) is 1 when the state is at
 * t_end_s, else 0; the input checks are sq_advance's. */
SQ_API sqStatus sq_advance_steps(const sqModel *m, sqState *s, sqIntegrator *in, double t_end_s,
                                 long max_steps, int *done);

/** The largest stable RK4 step at the integrator's last check (s); Inf
 * before any.  Unlike the rest of a run's memory these two belong to the
 * integrator, not to a state: an integrator that steps several states
 * reports the last check of any of them. */
SQ_API double sq_integrator_stable_dt_s(const sqIntegrator *in);
/** The smallest of those over every check so far (s), over every state the
 * integrator stepped: how close the runs' step came to RK4's limit. */
SQ_API double sq_integrator_min_stable_dt_s(const sqIntegrator *in);

/**
 * The right-hand side at the state's time and configuration: dydt gets
 * sq_model_state_size values (the rates, rad/s and mm/s, then the angular
 * accelerations in rad/s^2 and the carriers' in mm/s^2), in the state
 * vector's order.  dydt NULL evaluates into the integrator's own scratch.
 * Counts as one evaluation in the state's statistics.
 */
SQ_API sqStatus sq_eval_rhs(const sqModel *m, sqState *s, sqIntegrator *in, double *dydt);

/** @} */

/** @defgroup drive Driving a world: observers, engagements, the run loop @{ */

/** What an observer reads off the state; one observer is one column. */
typedef enum {
  SQ_OBSERVE_EMPTY = 0,       /**< always empty (a column that does not apply) */
  SQ_OBSERVE_TIME,            /**< simulated time (s) */
  SQ_OBSERVE_NODE_X,          /**< x of node `index` of `body` (mm) */
  SQ_OBSERVE_NODE_Y,          /**< y of node `index` of `body` (mm) */
  SQ_OBSERVE_SEGMENT_ANGLE,   /**< direction of segment `index` (1..n) of `body` (deg, CCW) */
  SQ_OBSERVE_PAIR_FX,         /**< x force that `body` exerts on `other` over their contacts (N) */
  SQ_OBSERVE_PAIR_FY,         /**< y force, as above (N) */
  SQ_OBSERVE_PAIR_ARC,        /**< arc length along `other` of their strongest contact (mm) */
  SQ_OBSERVE_PAIR_STATE,      /**< their strongest contact: "none", "stick" or "slip" (a label) */
  SQ_OBSERVE_ACTIVE_CONTACTS, /**< active contacts in the whole world (a count) */
  SQ_OBSERVE_ENGAGED,         /**< engagement monitors engaged now (a count) */
  SQ_OBSERVE_BODY_FX,         /**< x force of every contact on `body` (N) */
  SQ_OBSERVE_BODY_FY,         /**< y force of every contact on `body` (N) */
  SQ_OBSERVE_CARRIER_X,       /**< x of carrier `body`'s reference point (mm) */
  SQ_OBSERVE_CARRIER_Y,       /**< y of carrier `body` (mm) */
  SQ_OBSERVE_CARRIER_VX,      /**< x velocity of carrier `body` (mm/s) */
  SQ_OBSERVE_CARRIER_VY,      /**< y velocity of carrier `body` (mm/s) */
  SQ_OBSERVE_CARRIER_FX,      /**< x force the chains riding carrier `body` exert on it at their
                                   bases, and the contacts on its kinematic riders (N) */
  SQ_OBSERVE_CARRIER_FY,      /**< y force, as above (N) */
  SQ_OBSERVE_ANCHORED,        /**< engagement monitors that have anchored (a count) */
  SQ_OBSERVE_GROUP_FX,        /**< x force on the bodies of group `body` from those of group
                                   `other`, over their contacts (N) */
  SQ_OBSERVE_GROUP_FY         /**< y force, as above (N) */
} sqObserveKind;

/**
 * One column of a time series: value = scale * raw + offset, minus the
 * value of observer `minus` (>= 0) of the same row, and, with
 * since_engagement >= 0, minus its own value at that monitor's first
 * contact (empty before it).
 */
typedef struct {
  const char *name;     /**< the column's name, ending in its unit: "scale_tip_x_mm" */
  sqObserveKind kind;
  int body, index;      /**< the body, and the node or segment (see the kind) */
  int other;            /**< PAIR_*: the opposing body */
  double scale;         /**< default 1 */
  double offset;        /**< default 0 */
  int minus;            /**< index of an earlier observer to subtract, or -1 */
  int since_engagement; /**< engagement monitor index, or -1 */
} sqObserverDef;

SQ_API sqObserverDef sq_default_observer_def(void);

/** How a value of a row or a result is typed. */
typedef enum {
  SQ_VALUE_NUMBER = 0, /**< a real number; NaN = empty (does not apply) */
  SQ_VALUE_COUNT = 1,  /**< a whole number */
  SQ_VALUE_BOOL = 2,   /**< true or false */
  SQ_VALUE_TEXT = 3    /**< a word ("lost_contact", "stick") */
} sqValueKind;

/** One row of a time series, handed to the sample callback. */
typedef struct {
  int count;                    /**< columns */
  const char *const *names;     /**< their names */
  const sqValueKind *kinds;     /**< NUMBER, COUNT or TEXT */
  const double *values;         /**< NUMBER and COUNT values (NaN: empty) */
  const char *const *texts;     /**< TEXT values (NULL for other columns) */
} sqRow;

/**
 * An engagement: `driver` touching `target` (any of their contacts), and,
 * if both tip nodes are >= 0, the driver's tip not yet past the target's
 * tip in x.  It starts at the first such moment and is over once it has
 * not been so for hold_s.  Its displacement is the x travel of node 0 of
 * `driver` since it started.
 *
 * Anchoring (anchor_force_N > 0; docs/model.md#anchoring): the engagement
 * is also over, *anchored*, when over the last anchor_travel_mm of the
 * driver's travel the contact (its normal-force-weighted mean place along
 * the target) moved at most anchor_slide_mm, the x force on the target
 * stayed at or above anchor_force_N throughout, and it is now above its
 * value at the window's start: the driver has stopped following the target
 * while it keeps coming and the holding force keeps rising.  An anchored
 * monitor with stop_when_over or stop_when_anchored ends the run at once
 * (end_reason "anchored", status SQ_OK): a driver on a prescribed path keeps
 * coming, so what the world does after it is held is not the physics of a
 * held body.  The
 * window is measured in travel: a travel that goes back by more than
 * anchor_travel_mm / 32 (a force-driven carrier may) starts it again.
 */
typedef struct {
  int driver, target;           /**< bodies */
  int driver_tip, target_tip;   /**< nodes for the pass test, or -1 */
  double hold_s;                /**< contact must stay lost this long to end it (s), e.g. 2e-3 */
  int stop_when_over;           /**< 1: the run ends when every such monitor is over, or when
                                     one of them anchors */
  int target_any;               /**< 1: any flexible body of `target`'s group is a target (a
                                     scale on a field of pillars; the floor they stand in is
                                     not); the pass test then uses the tip of the one its
                                     strongest contact is with */
  int repeat;                   /**< 1: after an engagement is over another may start (after an
                                     anchoring, once the contact was lost); the result then sums
                                     and maximises over all of them */
  int reverse;                  /**< 1: displacement and force count along -x (a drive that
                                     moves the driver toward -x) */
  double anchor_force_N;        /**< anchoring: the x force held throughout the window (N), e.g. 3;
                                     0 (default) = never anchors */
  double anchor_travel_mm;      /**< anchoring: the driver's x travel the window spans (mm), e.g. 0.5 */
  double anchor_slide_mm;       /**< anchoring: the contact moved at most this along the target in
                                     the window (mm), e.g. 0.25 */
  int stop_when_anchored;       /**< 1: the run ends when this monitor anchors, whether or not
                                     it has stop_when_over (a belly dragged on a prescribed path:
                                     the drag cannot go on once a scale holds) */
} sqEngagementDef;

/** What one engagement monitor saw. */
typedef struct {
  int engaged;                  /**< it started */
  int over;                     /**< it ended, by lost contact or anchoring (with repeat: the
                                     last one ended) */
  int anchored;                 /**< it ended by anchoring (with repeat: one of them did) */
  int engagements;              /**< how many engagements started (1 at most without repeat) */
  double engaged_time_s;        /**< total time from first to last contact of each engagement (s) */
  double first_contact_t_s, lost_contact_t_s; /**< NaN where not reached */
  double max_horizontal_disp_mm;/**< largest displacement while engaged (up to anchoring) */
  double peak_F_N;              /**< largest x force on the target while engaged */
  double min_contact_s_mm;      /**< lowest arc of the contact along the target */
  double final_F_N;             /**< x force on the target at the end */
  double final_contact_s_mm;    /**< arc of the strongest contact at the end */
  double anchor_t_s;            /**< when it anchored (s); NaN if it did not */
  double anchor_s_mm;           /**< the contact's mean place along the target then (mm); NaN */
  double anchor_F_N;            /**< the x force on the target then (N); NaN */
} sqEngagementResult;

typedef struct {
  double t_end_s;               /**< simulated time limit (s) */
  double output_interval_s;     /**< time series row interval (s) */
  double frame_interval_s;      /**< frame callback interval (s) */
  double max_wall_s;            /**< wall-time budget (s); 0 = none */
  double max_steps;             /**< step budget; 0 = none */
  sqIntegratorDef integrator;
  int observer_count;
  const sqObserverDef *observers;
  int engagement_count;
  const sqEngagementDef *engagements;
  int exact_outputs;            /**< 1: steps are shortened to land on every output time (the
                                     default 0 samples at the first step at or past it) */
  double rest_rate_rad_s;       /**< > 0: stop ("at_rest") at an output time after rest_after_s
                                     when every flexible segment turns slower than this (rad/s) */
  double rest_after_s;          /**< see rest_rate_rad_s (s) */
  int stop_observer;            /**< >= 0: stop at an output time once this observer's value
                                     (scale and offset applied) reaches stop_at; -1 (default) none;
                                     a label (SQ_OBSERVE_PAIR_STATE) is refused */
  double stop_at;               /**< see stop_observer, in the observer's unit */
  int stop_below;               /**< 1: stop when the value falls to stop_at or below instead */
  const char *stop_reason;      /**< the end_reason then (default "limit"); copied */
} sqDriveDef;

SQ_API sqDriveDef sq_default_drive_def(void);

typedef struct {
  /** every output interval (and at the end); return non-zero to stop */
  int (*sample)(void *user, const sqRow *row);
  /** every frame interval (and at the end); return non-zero to stop */
  int (*frame)(void *user, const sqModel *m, const sqState *s);
  /** now and then: simulated time reached, and the end time */
  void (*progress)(void *user, double t_s, double t_end_s);
  void *user;
  /** if non-NULL and set non-zero (e.g. by a signal handler), the run stops */
  volatile int *interrupt;
  /** runs only: at the end, every row of the kind's extra tables in order
   * (the belly's "scales": one row a scale); row->names is the header.
   * Return non-zero to stop. */
  int (*table)(void *user, const char *table, const sqRow *row);
} sqDriveCallbacks;

typedef struct {
  sqStatus status;              /**< SQ_OK, or why the run stopped early */
  char end_reason[64];          /**< t_end, lost_contact, anchored, at_rest, or the status name */
  double t_end_s;               /**< the time reached */
  double fail_t_s;              /**< when a failure happened (NaN if none) */
  double stable_dt_s;           /**< the integrator's largest stable step at its last check */
  double max_overlap_mm;        /**< the largest contact overlap d_ref - gap over every accepted
                                     step (mm); the penetration limit bounds it */
  double min_stable_dt_s;       /**< the smallest such step over the run's checks (s) */
  sqStats stats;                /**< steps and right-hand sides */
  double wall_s;                /**< wall time of the integration (s) */
  sqEngagementResult *engagements; /**< the caller's array, engagement_count of them */
} sqDriveResult;

/**
 * Run the state of model m to the drive's end: integrate, sample the
 * observers every output interval, call the frame callback, watch the
 * engagements, stop on budgets, interrupts and the engagements' end.
 * Returns SQ_ERR_INPUT before integrating if the definition is wrong;
 * otherwise the run's status (also in res->status).
 */
SQ_API sqStatus sq_drive(const sqModel *m, sqState *s, const sqDriveDef *def,
                         const sqDriveCallbacks *cb, sqDriveResult *res, char *err, size_t err_sz);

/** @} */

/** @defgroup statics Static equilibrium @{ */

/**
 * Solve the full nonlinear static equilibrium of every flexible body under
 * springs, dead loads (at full magnitude) and gravity, starting from the
 * state's angles; the state's angles are replaced by the solution and its
 * rates set to zero.  tol: residual on the generalised forces (N*mm).
 */
SQ_API sqStatus sq_static_solve(const sqModel *m, sqState *s, double tol_Nmm, int max_iter);

/**
 * The exact large-deflection elastica of a uniform clamped cantilever of
 * length L and bending stiffness EI under a dead tip force P normal to its
 * undeformed axis.  Fills n_points points (x along the load, y along the
 * undeformed axis, from the base) at equal arc length, and the tip.
 */
typedef struct {
  double tip_dx_mm;   /**< tip displacement along the load (mm) */
  double tip_dy_mm;   /**< tip displacement along the axis, <= 0 (mm) */
  double tip_angle_rad; /**< tip slope from the undeformed axis */
} sqElasticaTip;

SQ_API sqStatus sq_elastica(double length_mm, double EI_Nmm2, double load_N, int n_points,
                            double *x_mm, double *y_mm, sqElasticaTip *tip);

/** Position (mm) along the load of the elastica at height y (mm, 0..tip). */
SQ_API sqStatus sq_elastica_x_at_height(double length_mm, double EI_Nmm2, double load_N,
                                        double y_mm, double *x_mm);

/** The same at n heights y_mm[0..n-1] (mm, each 0..tip), into x_mm[0..n-1]:
 * the beam is solved once for all of them.  SQ_ERR_INPUT for a height
 * outside the beam (x_mm then holds the heights before it). */
SQ_API sqStatus sq_elastica_x_at_heights(double length_mm, double EI_Nmm2, double load_N, int n,
                                         const double *y_mm, double *x_mm);

/** Linear Euler-Bernoulli deflection x(y) of that cantilever (mm). */
SQ_API double sq_euler_bernoulli_x(double length_mm, double EI_Nmm2, double load_N, double y_mm);

/** @} */

/** @defgroup cantilever The cantilever validation of paper 3.6 (Fig. 3a) @{ */

typedef enum {
  SQ_CANT_DYNAMIC = 0,
  SQ_CANT_DISCRETE_STATIC = 1,
  SQ_CANT_EULER_BERNOULLI = 2,
  SQ_CANT_ELASTICA = 3,
  SQ_CANT_MODEL_COUNT = 4
} sqCantileverModel;

SQ_API const char *sq_cantilever_model_name(sqCantileverModel k);

#define SQ_CANT_DENSE_POINTS 41

typedef struct {
  double load_N;              /**< horizontal tip load P (N), e.g. 0.01 */
  int segments;               /**< pillar segments, default 8 */
  sqIntegratorDef integrator; /**< for the dynamic relaxation; dt_s <= 0: choose a stable step */
  double relax_tol_rel;       /**< stop when velocities are this small relative to rest (default 1e-9) */
  double t_max_s;             /**< give up relaxing after this (s), default 1 */
  double load_ramp_s;         /**< load raised smoothly over this (s), default 2e-3 */
  double max_steps;           /**< step budget of the relaxation, default SQ_RUN_DEFAULT_MAX_STEPS
                                   (then SQ_ERR_BUDGET); 0 = none */
  volatile int *interrupt;    /**< if set, a nonzero value stops the relaxation
                                   (SQ_ERR_INTERRUPTED), e.g. from a signal handler */
} sqCantileverDef;

SQ_API sqCantileverDef sq_default_cantilever_def(void);

/** One model's answer: the tip, and profiles (x along the load, y height). */
typedef struct {
  double tip_dx_mm, tip_dy_mm;
  double *node_x_mm, *node_y_mm;   /**< at the discrete-static nodes' heights, `nodes` values */
  double *dense_x_mm, *dense_y_mm; /**< a dense curve, SQ_CANT_DENSE_POINTS values (continuous models) */
} sqCantileverCurve;

typedef struct {
  int nodes;                   /**< n + 1 */
  sqCantileverCurve model[SQ_CANT_MODEL_COUNT];
  double base_fd_slope;        /**< 2nd-order one-sided slope dx/dy at the base (discrete static) */
  double dt_s;                 /**< step used by the dynamic run */
  double t_relaxed_s;          /**< simulated time to reach rest */
  sqStats stats;               /**< work of the dynamic run */
} sqCantileverResult;

/** Run all four models of Fig. 3a for one load; *out is one block
 * (release it with sq_free). */
SQ_API sqStatus sq_cantilever_run(const sqCantileverDef *def, sqCantileverResult **out, char *err,
                                  size_t err_sz);

/** @} */


/** @defgroup run Runs: the paper's experiments from a run file @{ */

/**
 * A run: a kind (engagement, glass_arm, load_cell, ...) and the value of
 * every key that kind has, addressed as "section.key" (docs/run-files.md).
 */
typedef struct sqRun sqRun;

/**
 * Read a run file (INI, parsed with libinih).  run.kind comes first and
 * selects the kind's keys and defaults.  Unknown, duplicate and missing
 * keys, keys of another kind, bad numbers and out-of-range values are
 * errors: err gets "FILE:LINE: section.key: what is wrong and what is
 * allowed".  Relative file names in it are resolved from its folder.
 */
SQ_API sqStatus sq_run_load(const char *path, sqRun **out, char *err, size_t err_sz);
/** The largest run file read (1 MiB); lines are at most 200 characters. */
#define SQ_RUN_FILE_MAX_BYTES 1048576
/** A handler for the keys of one extra section of a run file ([sweep],
 * [fit]), given the run as read so far (its kind is known: run.kind comes
 * first): return SQ_OK or fill err (without file and line: the loader adds
 * them) and return SQ_ERR_INPUT. */
typedef sqStatus (*sqExtraKeyFn)(void *user, const sqRun *run, const char *key, const char *value,
                                 char *err, size_t err_sz);
/** sq_run_load, with the keys of section `extra` given to fn. */
SQ_API sqStatus sq_run_load_with(const char *path, sqRun **out, const char *extra, sqExtraKeyFn fn,
                                 void *user, char *err, size_t err_sz);
/** A run of a kind with its defaults ("engagement"); base_dir resolves
 * relative file names ("." if NULL). */
SQ_API sqStatus sq_run_new(const char *kind, const char *base_dir, sqRun **out, char *err,
                           size_t err_sz);
SQ_API sqRun *sq_run_copy(const sqRun *r);
SQ_API void sq_run_free(sqRun *r);
/** The run's kind ("engagement"). */
SQ_API const char *sq_run_kind(const sqRun *r);
/** The name of kind i (0, 1, ...: "engagement", "glass_arm", "load_cell",
 * "belly"); NULL past the last. */
SQ_API const char *sq_run_kind_name(int i);

/** Set one key ("scale.k_base_Nmm_per_rad") from text, with validation;
 * run.kind cannot be set (it selects the keys). */
SQ_API sqStatus sq_run_set(sqRun *r, const char *key, const char *value, char *err, size_t err_sz);
/** Read a numeric key (numbers, whole numbers, booleans as 0/1, choices as
 * their index).  SQ_ERR_INPUT if the kind has no such numeric key. */
SQ_API sqStatus sq_run_get(const sqRun *r, const char *key, double *value);
/** Read a text key (path.file, path.sha256) into buf (n bytes).
 * SQ_ERR_INPUT if the kind has no such text key, or if the text does not
 * fit in n bytes (buf then holds its first n - 1). */
SQ_API sqStatus sq_run_get_text(const sqRun *r, const char *key, char *buf, size_t n);
/** 1 if the key is continuous (a real number), 0 otherwise (whole numbers,
 * booleans, choices, text) or unknown. */
SQ_API int sq_run_key_is_real(const sqRun *r, const char *key);
/** The default of run.max_steps: 50 times the longest shipped example's
 * 2 million steps, about 10 minutes of the paper's engagement on one core. */
#define SQ_RUN_DEFAULT_MAX_STEPS 1e8
/** 1 if the run reads its base path from a table file (path.kind =
 * table), with that file's name resolved from the run file's folder in
 * path; 0 if it does not; -1 if the name does not fit in n bytes (path then
 * holds its first n - 1). */
SQ_API int sq_run_table_file(const sqRun *r, char *path, size_t n);
/** Cross-key checks (after all keys are set), and the step budget: a
 * fixed-step run of more than run.max_steps steps (t_end_s / dt_s) is
 * refused before it starts. */
SQ_API sqStatus sq_run_validate(const sqRun *r, char *err, size_t err_sz);
/** Every key of the run's kind with its resolved value, as the text of a
 * run file (free with sq_free); numbers in the shortest form that reads
 * back to the same double. */
SQ_API char *sq_run_to_ini(const sqRun *r);
/** Key i of the table ("section.key" into name) with unit and meaning;
 * returns 0 past the last key.  kind NULL: every kind's keys; a kind there
 * is not has none. */
SQ_API int sq_run_key(const char *kind, int i, char *name, size_t name_sz, const char **unit,
                      const char **doc);
/** The inclusive range of a numeric key ("section.key", or a numbered
 * scale's or pillar's "scale.3.theta_free_deg", "pillar.2.height_mm", in
 * its unit) into lo and hi; returns 1, or 0 for a switch, a choice, a text
 * or no such key.  Keys may also be bounded by each other (e.g. an arm below the
 * pillar's top): sq_run_validate checks those. */
SQ_API int sq_run_key_range(const char *key, double *lo, double *hi);

/** The result of a run: its status and named values (docs/formats.md). */
#define SQ_RESULT_MAX_VALUES 32

typedef struct {
  char name[48];       /**< with its unit: "max_horizontal_disp_mm" */
  sqValueKind kind;
  double number;       /**< NUMBER (NaN: does not apply), COUNT, BOOL (0 or 1) */
  char text[64];       /**< TEXT */
} sqValue;

typedef struct {
  sqStatus status;     /**< SQ_OK, or the numerical failure that ended the run */
  char end_reason[64]; /**< t_end, lost_contact, anchored, at_rest, or the status name */
  char message[512];   /**< what happened and what to change, for failures */
  double fail_t_s;     /**< when a failure happened (NaN if none) */
  double wall_s;       /**< wall time of the run (s) */
  int count;
  sqValue values[SQ_RESULT_MAX_VALUES];
} sqRunResult;

/** The value named `name`, or NULL. */
SQ_API const sqValue *sq_result_find(const sqRunResult *r, const char *name);

enum { SQ_SHOW_SUMMARY = 1, SQ_SHOW_SWEEP = 2 };
/** The result values a run's kind shows in summary.csv (SQ_SHOW_SUMMARY)
 * or in the metric columns of sweep.csv (SQ_SHOW_SWEEP), in order; returns
 * their count and points *names at them. */
SQ_API int sq_run_columns(const sqRun *r, unsigned which, const char *const **names);
/** A value as a number (COUNT and BOOL too); NaN if absent or text. */
SQ_API double sq_result_number(const sqRunResult *r, const char *name);

/** A run's callbacks are the driver's. */
typedef sqDriveCallbacks sqRunCallbacks;

/** Everything sq_run_execute checks before it integrates (the path file,
 * the start geometry, the model), without integrating: for callers that
 * must refuse bad input before they write anything. */
SQ_API sqStatus sq_run_check(const sqRun *r, char *err, size_t err_sz);

/**
 * Remarks on a run's inputs that are not errors, for the caller to show
 * before it runs, one line each ("FILE:LINE: ..."): units taken from a
 * path file's header, rows with empty cells skipped, duplicated frames
 * dropped, frames missing from a video's track.  buf gets "" if there are
 * none (or the inputs are wrong: sq_run_check says why).  Returns the
 * number of lines.
 */
SQ_API int sq_run_notes(const sqRun *r, char *buf, size_t n);

/**
 * Build the run's world and initial state, integrate, and report.  Input
 * errors return SQ_ERR_INPUT before anything is simulated; a numerical
 * failure ends the run with its status in the result (the callbacks have
 * seen every row up to it) and is returned.
 */
SQ_API sqStatus sq_run_execute(const sqRun *r, const sqRunCallbacks *cb, sqRunResult *res,
                               char *err, size_t err_sz);

/**
 * Read a base path: squama's own `t x y` table or a Tracker export
 * (tab, comma or semicolon separated, optional track-name line, `t x y`
 * header, comma decimals).  Times are scaled by time_unit_s and lengths by
 * length_unit_mm; 0 takes the unit from the header's column names
 * ("t (ms)", "x (m)", "x_mm"; s and mm if it names none), and a header
 * unit that contradicts a given one is an error naming both.  The table is
 * made relative to its first point.  *t, *x and *y share one block:
 * release it with sq_free(*t_s).  err: "FILE:LINE: ...", which names
 * decimal commas in a comma-separated file and separator mix-ups as such.
 */
SQ_API sqStatus sq_path_read(const char *path, double time_unit_s, double length_unit_mm,
                             int *count, double **t_s, double **x_mm, double **y_mm, char *err,
                             size_t err_sz);

/** What reading a path found besides its rows (sq_path_read_info). */
typedef struct {
  double time_unit_s;         /**< the time unit applied (s per unit of the file) */
  double length_unit_mm;      /**< the length unit applied (mm per unit of the file) */
  char time_unit[16];         /**< the time unit the header names ("ms"), or "" */
  char length_unit[16];       /**< the length unit the header names ("m"), or "" */
  int time_unit_from_header;  /**< 1: time_unit_s was taken from the header */
  int length_unit_from_header;/**< 1: length_unit_mm was taken from the header */
  int skipped_rows;           /**< rows with an empty t, x or y cell (unmarked frames), left out */
  int first_skipped_line;     /**< file line of the first of them (0: none) */
  int duplicate_rows;         /**< rows repeating the row before exactly (duplicated
                                   frames), dropped */
  int first_duplicate_line;   /**< file line of the first of them (0: none) */
  int missing_frames;         /**< frames missing from a uniformly sampled table (steps of 1.5
                                   frame intervals or more), 0 otherwise */
  int first_gap_line;         /**< file line of the row after the first gap (0: none) */
  double first_gap_s;         /**< the time step there (s) */
  double frame_interval_s;    /**< the table's frame interval, if uniformly sampled (else 0) */
} sqPathInfo;

/** sq_path_read, and what it found: info may be NULL. */
SQ_API sqStatus sq_path_read_info(const char *path, double time_unit_s, double length_unit_mm,
                                  int *count, double **t_s, double **x_mm, double **y_mm,
                                  sqPathInfo *info, char *err, size_t err_sz);

/** @} */

/** @defgroup analysis The paper's analyses (paper 3.7, section 4) @{ */

/** One load-cell measurement (a row of Table 2). */
typedef struct {
  char scale[32];        /**< the scale's label */
  double theta_b_deg;    /**< belly angle, + head side lower */
  double theta_o_deg;    /**< opening angle from the belly */
  double F_N;            /**< horizontal contact force from the load cell */
  double d2_mm;          /**< moment arm of F about the scale's base */
  double d1_mm;          /**< moment arm of the vertical force W */
} sqLoadCellRow;

/** Base stiffness from eq. 8, k = (F d2 -/+ W d1) / theta_o with |W| = mu F. */
typedef struct {
  double k_up_Nmm_per_rad;   /**< sliding up: friction adds to the opening moment */
  double k_down_Nmm_per_rad; /**< sliding down: friction opposes it */
} sqStiffnessEstimate;

/**
 * Eq. 8 for each row, and the interval consistent with all of them:
 * [max of the downs and 0, min of the ups] (N*mm/rad; a down below 0, where
 * friction's moment passes the force's, bounds nothing); *consistent = 0
 * if it is empty.
 * The angle is theta_o (from the belly), in radians: the paper's printed
 * numbers are reproduced with it (docs/model.md#table-2).
 */
SQ_API sqStatus sq_estimate_k(const sqLoadCellRow *rows, int n, double mu, sqStiffnessEstimate *out,
                              double *k_min, double *k_max, int *consistent, char *err,
                              size_t err_sz);

/** Read a measurement table: CSV with the header
 * scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm (any order).  *rows is
 * allocated (sq_free).  err: "FILE:LINE: column: what is wrong". */
SQ_API sqStatus sq_read_load_cell_table(const char *path, sqLoadCellRow **rows, int *n, char *err,
                                        size_t err_sz);

/** Section 4: how many engaged scales hold a snake of mass m on an incline. */
typedef struct {
  double weight_N;        /**< m g */
  double load_N;          /**< the load the scales must carry: m g (sin a - mu_body cos a), >= 0 */
  double share_of_weight; /**< F / (m g) of one scale */
  int scales_needed;      /**< ceil(load / F); 0 if no load */
} sqScalesNeeded;

/** SQ_ERR_INPUT for a force or mass not finite and > 0, an incline outside
 * [0, 90] deg, a mu_body not finite and >= 0, or a count beyond INT_MAX. */
SQ_API sqStatus sq_scales_needed(double force_N, double mass_kg, double incline_deg, double mu_body,
                                 sqScalesNeeded *out);

/** @} */

/** @defgroup sweep Parameter sweeps (Fig. 7) over any run @{ */

#define SQ_SWEEP_MAX_DIMS 3
#define SQ_SWEEP_MAX_VALUES 4096

typedef struct sqSweep sqSweep;

/**
 * Read a sweep file: a run file of any kind with a [sweep] section holding,
 * for d = 1..3, `paramD = section.key` (a numeric key of that kind) and
 * either `fromD`, `toD`, `countD` (evenly spaced, both ends included) or
 * `valuesD = v1, v2, ...`.  Every grid value is checked against its key's
 * range and the run's cross-key rules.  err: "FILE:LINE: key: what is wrong".
 */
SQ_API sqStatus sq_sweep_load(const char *path, sqRun **base, sqSweep **out, char *err,
                              size_t err_sz);
SQ_API void sq_sweep_free(sqSweep *sw);
SQ_API int sq_sweep_dims(const sqSweep *sw);
SQ_API const char *sq_sweep_param(const sqSweep *sw, int d);
SQ_API int sq_sweep_count(const sqSweep *sw, int d);
SQ_API double sq_sweep_value(const sqSweep *sw, int d, int i);
/** Number of points so far: the grid's (the last dimension varies
 * fastest), then those that sq_sweep_refine added, level by level. */
SQ_API long sq_sweep_points(const sqSweep *sw);
/** The grid's points (level 0). */
SQ_API long sq_sweep_grid_points(const sqSweep *sw);
/** refine_levels (0: a plain grid). */
SQ_API int sq_sweep_refine_levels(const sqSweep *sw);
/** 1 if parameter d is refined (refine_params). */
SQ_API int sq_sweep_refined(const sqSweep *sw, int d);
/** The refinement level of point `index` (0: the grid's). */
SQ_API int sq_sweep_level(const sqSweep *sw, long index);
/**
 * Add the points of the next refinement level (docs/run-files.md#sweeps),
 * once every point so far has its row: rows[i] is point i's row as
 * sq_sweep_row wrote it.  A cell of the last level is split when its
 * corners' end_reason or status differ, their max_horizontal_disp_mm
 * differ by more than refine_tol_mm, or one of them is the crest of its
 * row; the new points follow the old ones in lattice order.  *added gets
 * their count: 0 when the last level is done or nothing was split.
 */
SQ_API sqStatus sq_sweep_refine(sqSweep *sw, const sqRun *base, const char *const *rows,
                                long *added, char *err, size_t err_sz);

/** The crest of one row of a sweep: along param1, at grid values of the
 * other parameters, the point with the largest max_horizontal_disp_mm
 * among those that ended normally (status ok, not anchored). */
typedef struct {
  double at[SQ_SWEEP_MAX_DIMS]; /**< the row: at[d] is param d+1's value (d >= 1; at[0] NaN) */
  long index;                   /**< the crest point's index, -1 if no point of the row ended normally */
  double crest;                 /**< param1 at the crest (NaN if none) */
  double value_mm;              /**< max_horizontal_disp_mm there */
  double step;                  /**< param1's distance to the farther of the crest's neighbours on
                                     the row: the crest is located within it */
  long anchored;                /**< points of the row that anchored */
  double anchored_from, anchored_to; /**< the least and largest param1 among them (NaN if none) */
} sqSweepCrest;
/** The crest of every row (up to max of them, in the order of the grid);
 * returns the number of rows, or -1 with err. */
SQ_API long sq_sweep_crests(const sqSweep *sw, const sqRun *base, const char *const *rows,
                            sqSweepCrest *out, long max, char *err, size_t err_sz);
/** crest.csv's header: the other parameters' key names, then
 * WORD_crest_UNIT of param1 (theta_crest_deg for scale.theta_free_deg),
 * max_horizontal_disp_mm, WORD_step_UNIT, index, anchored_points,
 * anchored_from_UNIT, anchored_to_UNIT. */
SQ_API void sq_sweep_crest_header(const sqSweep *sw, const sqRun *base, char *buf, size_t n);
/** The run of point `index`: a copy of base with the point's values set. */
SQ_API sqStatus sq_sweep_point(const sqSweep *sw, const sqRun *base, long index, sqRun **out,
                               char *err, size_t err_sz);
/** The sweep.csv header: index, the parameters, status, level, then the
 * run's values marked SQ_SHOW_SWEEP (of base's kind). */
SQ_API void sq_sweep_header(const sqSweep *sw, const sqRun *base, char *buf, size_t n);
/** One sweep.csv row (with its newline) for a point's outcome; res may be
 * NULL when st is SQ_ERR_INPUT (nothing was simulated). */
SQ_API void sq_sweep_row(const sqSweep *sw, const sqRun *base, long index, sqStatus st,
                         const sqRunResult *res, char *buf, size_t n);
/** The [sweep] section that sq_sweep_load reads (sq_free). */
SQ_API char *sq_sweep_to_ini(const sqSweep *sw);
/** Check every value, and every point of grids up to 100 000 points, of a
 * sweep over base (as sq_sweep_load does; again after base has changed,
 * e.g. by --set); err names `path`. */
SQ_API sqStatus sq_sweep_check(const sqSweep *sw, const sqRun *base, const char *path, char *err,
                        size_t err_sz);

/** @} */

/** @defgroup sensitivity Global sensitivity: Sobol indices over a parameter box @{ */

/** The most parameters of a sensitivity design (GSL's Sobol sequence has
 * 40 dimensions; the design takes two per parameter). */
#define SQ_SOBOL_MAX_PARAMS 20

/**
 * Saltelli's design in the unit cube on GSL's Sobol sequence (gsl_qrng_sobol
 * in 2k dimensions; its first point, the origin, passed over): n base
 * samples, k + 2 runs each.  Run r of base sample j is row j*(k+2)+r of x
 * (k values a row, n*(k+2)*k in all): r = 0 is A_j (the point's first k
 * coordinates), r = 1 is B_j (its last k), r = 2+i is A_j with coordinate
 * i taken from B_j.
 */
SQ_API sqStatus sq_sobol_design(int k, long n, double *x, char *err, size_t err_sz);

/** One parameter's Sobol indices of one output, with bootstrap intervals. */
typedef struct {
  double S1, S1_lo, S1_hi; /**< first order (Saltelli 2010) and its interval */
  double ST, ST_lo, ST_hi; /**< total (Jansen 1999) and its interval */
} sqSobolIndex;

/**
 * The first-order and total indices of k parameters from y, the outputs
 * of sq_sobol_design's runs in its order (n*(k+2) values).  A base sample
 * with a non-finite output among its k + 2 is left out; *used gets how
 * many were kept.  Intervals: nboot bootstrap resamples of the base
 * samples (0: none; a fixed seed, so the same every time), percentile at
 * confidence conf (0.95).  Indices are NaN when the output does not vary.
 */
SQ_API sqStatus sq_sobol_indices(int k, long n, const double *y, int nboot, double conf,
                                 sqSobolIndex *out, long *used, char *err, size_t err_sz);

typedef struct sqSensitivity sqSensitivity;

/**
 * Read a sensitivity file: a run file with a [sensitivity] section
 * (docs/run-files.md#sensitivity): `parameters` (real-valued keys),
 * `lower`, `upper` (their ranges, in the keys' units), `samples` (base
 * samples n: n (k + 2) runs), `bootstrap` (default 200), `confidence`
 * (default 0.95); at most a million runs.  Both bounds, and every run of a
 * design of up to 100 000 runs, are checked against the keys' ranges and
 * the run's rules.
 */
SQ_API sqStatus sq_sensitivity_load(const char *path, sqRun **base, sqSensitivity **out, char *err,
                                    size_t err_sz);
SQ_API void sq_sensitivity_free(sqSensitivity *s);
/** Check the design against base again (after base changed, e.g. --set). */
SQ_API sqStatus sq_sensitivity_check(const sqSensitivity *s, const sqRun *base, const char *path,
                                     char *err, size_t err_sz);
SQ_API int sq_sensitivity_params(const sqSensitivity *s);
SQ_API const char *sq_sensitivity_param(const sqSensitivity *s, int i);
/** The base samples n. */
SQ_API long sq_sensitivity_samples(const sqSensitivity *s);
/** The design's n (k + 2) runs as a sweep over a list of points (run them
 * as a sweep's: sq_sweep_point, sq_sweep_row; sq_sweep_free); NULL if out
 * of memory. */
SQ_API sqSweep *sq_sensitivity_points(const sqSensitivity *s);
/** The [sensitivity] section that sq_sensitivity_load reads (sq_free). */
SQ_API char *sq_sensitivity_to_ini(const sqSensitivity *s);
/** The outputs a run of base's kind has, of max_horizontal_disp_mm,
 * peak_F_N and engaged (1 if the run engaged, else 0: its mean is the
 * share of runs that engage); returns their count. */
SQ_API int sq_sensitivity_outputs(const sqRun *base, const char **names, int max);

/** What an output did over the design. */
typedef struct {
  long runs;       /**< the design's runs */
  long finite;     /**< runs that ended ok with a value */
  long used;       /**< base samples kept by the estimator */
  double mean, min, max; /**< over the runs with a value (output's unit) */
} sqSensitivityStats;

/** The indices (out: one per parameter) of `output` from the rows of the
 * design's points (rows[p]: point p's sweep row, sq_sweep_row's). */
SQ_API sqStatus sq_sensitivity_analyse(const sqSensitivity *s, const sqSweep *points,
                                       const sqRun *base, const char *const *rows,
                                       const char *output, sqSobolIndex *out,
                                       sqSensitivityStats *stats, char *err, size_t err_sz);

/** @} */

/** @defgroup fit Fitting run parameters to measurements (Table 3) @{ */

#define SQ_FIT_MAX 8

/** A fit: run keys to vary within bounds, targets (result values) to match.
 * One filled by hand rather than by sq_fit_load is checked by sq_fit_run
 * (and sq_fit_objective, sq_fit_apply, for what they read) as a file's:
 * a count, choice, bound, budget or name out of range is SQ_ERR_INPUT naming
 * the field, before any run. */
typedef struct {
  int nparam;
  char param[SQ_FIT_MAX][96];      /**< real-valued run keys, each once */
  double lower[SQ_FIT_MAX], upper[SQ_FIT_MAX], start[SQ_FIT_MAX];
  int have_start;
  int ntarget;
  char target[SQ_FIT_MAX][48];     /**< result value names, or opening_deg, F_N, contact_height_mm */
  double measured[SQ_FIT_MAX];
  double tolerance[SQ_FIT_MAX];    /**< residual scale, in the target's unit */
  int algorithm;                   /**< local, multi-start: 0 sbplx, 1 neldermead, 2 bobyqa,
                                        3 cobyla (NLopt LN_*); global over the box: 4 direct
                                        (GN_DIRECT), 5 direct_l (GN_DIRECT_L), 6 crs2
                                        (GN_CRS2_LM, fixed seed), 7 isres (GN_ISRES, fixed
                                        seed), 8 mlsl (G_MLSL_LDS with `local`) */
  int starts;                      /**< local: starts sharing the budget (first: start or centre) */
  double xtol_rel;                 /**< NLopt relative tolerance on the (unit-box) parameters */
  int max_evals;                   /**< total run budget (a global search's polish included) */
  int local;                       /**< 0..3: the local method of mlsl and of the polish */
  int local_evals;                 /**< global: of max_evals, this many polish the best point
                                        with `local` (0: no polish) */
} sqFitDef;

typedef struct {
  double x[SQ_FIT_MAX];            /**< best parameters */
  double simulated[SQ_FIT_MAX];    /**< the targets there */
  double objective;                /**< sum of ((sim - measured) / tolerance)^2 */
  int evals, failed_evals, starts_done, nlopt_result, interrupted;
  sqRunResult best;                /**< the best run's result */
} sqFitResult;

typedef void (*sqFitProgress)(void *user, int evals, int budget, double objective, double best,
                              const double *x);

/** The result value a fit target names (opening_deg, F_N and
 * contact_height_mm are the final state's final_opening_deg, final_F_N and
 * final_contact_s_mm); NaN if the result has none. */
SQ_API double sq_fit_target_value(const char *target, const sqRunResult *r);
/** Read a fit file: a run file with a [fit] section (docs/run-files.md#fits). */
SQ_API sqStatus sq_fit_load(const char *path, sqRun **base, sqFitDef *fit, char *err, size_t err_sz);
/** The [fit] section that sq_fit_load reads, every setting resolved (sq_free). */
SQ_API char *sq_fit_to_ini(const sqFitDef *fit);
/** The run of parameters x: base with the fit's keys set to x. */
SQ_API sqStatus sq_fit_apply(const sqFitDef *fit, const double *x, sqRun *run, char *err,
                             size_t err_sz);
/** One evaluation: run base with parameters x; returns the objective. */
SQ_API double sq_fit_objective(const sqFitDef *fit, const sqRun *base, const double *x, double *sim,
                               sqRunResult *res, sqStatus *st);
/** Search: NLopt within the bounds: several deterministic starts of a local
 * method, or a global search of the box (then a local polish); the same
 * answer every time. */
SQ_API sqStatus sq_fit_run(const sqFitDef *fit, const sqRun *base, sqFitProgress progress,
                           void *user, volatile int *interrupt, sqFitResult *res, char *err,
                           size_t err_sz);

/** @} */

#ifdef __cplusplus
}
#endif
#endif /* SQUAMA_H */
