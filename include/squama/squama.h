/*
 * squama.h: the one header users of libsquama include.
 *
 * squama simulates planar chains of rigid segments joined by torsional
 * springs (a snake's ventral scale, a plastic pillar, rigid probes), after
 * Marvi, Cook, Streator and Hu, "Snakes move their scales to increase
 * friction".  The conventions are in docs/model.md.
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
 *   - definitions (plain structs with sq_default_*() initialisers),
 *   - sq_model_build(): definitions -> validated, immutable sqModel,
 *   - sqState: everything that changes during a run,
 *   - sqIntegrator: a stepper and its buffers, bound to one model,
 *   - every fallible call returns an sqStatus; builders fill a caller's
 *     error buffer with the field and value at fault.
 * The library keeps no global mutable state and never exits the process.
 * Note: sq_model_build() switches off GSL's default abort-on-error handler
 * (gsl_set_error_handler_off), because every GSL status is checked here.
 */
#ifndef SQUAMA_H
#define SQUAMA_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** @defgroup status Status codes @{ */

/* X-macro: name, sentence. Values > 0 for numerical failures of a run
 * (the CLI exits 3), input errors are SQ_ERR_INPUT (exit 2). */
#define SQ_STATUS_LIST(X)                                                        \
  X(SQ_OK, "success")                                                            \
  X(SQ_ERR_INPUT, "invalid input: a definition, option or file value is wrong")  \
  X(SQ_ERR_NOMEM, "out of memory")                                               \
  X(SQ_ERR_IO, "a file could not be read or written")                            \
  X(SQ_ERR_NONFINITE, "NaN or Inf appeared in the state")                        \
  X(SQ_ERR_PENETRATION, "contact overlap went past the contact range")           \
  X(SQ_ERR_ENERGY, "energy grew without input: the step is unstable")           \
  X(SQ_ERR_UNSTABLE, "one step and two half steps disagree: the step is unstable") \
  X(SQ_ERR_STEP_COLLAPSE, "the adaptive step size collapsed")                    \
  X(SQ_ERR_BUDGET, "the step or wall-time budget was exceeded")                  \
  X(SQ_ERR_SOLVE, "a linear or nonlinear solve failed")                          \
  X(SQ_ERR_NO_CONVERGENCE, "an iteration did not converge")                      \
  X(SQ_ERR_INTERRUPTED, "the run was interrupted")

typedef enum {
#define SQ_X_ENUM(name, msg) name,
  SQ_STATUS_LIST(SQ_X_ENUM)
#undef SQ_X_ENUM
  SQ_STATUS_COUNT
} sqStatus;

/** Name of a status ("SQ_ERR_INPUT"). */
const char *sq_status_name(sqStatus s);
/** A sentence describing a status. */
const char *sq_status_message(sqStatus s);

/** squama's version ("0.1.0") and the git revision it was built from. */
const char *sq_version(void);
const char *sq_git_revision(void);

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
  SQ_PATH_FIXED = 0,     /**< base stays at (x0, y0) */
  SQ_PATH_CONSTANT_VELOCITY = 1, /**< base at (x0 + vx t, y0 + vy t) */
  SQ_PATH_TABLE = 2      /**< base at (x0 + dx(t), y0 + dy(t)) from a table */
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

/** Materials, for the friction coefficient of each pair. */
typedef enum {
  SQ_MAT_SCALE = 0,   /**< snake scale (keratin) */
  SQ_MAT_PLASTIC = 1, /**< the pillars' transparency film */
  SQ_MAT_GLASS = 2,   /**< the glass arm and the load-cell arm */
  SQ_MAT_WOOD = 3,    /**< the block the pillars stand in (the floor) */
  SQ_MAT_COUNT = 4
} sqMaterial;

/**
 * A chain body: node 0 at the base, node n at the tip; joint i (i = 1..n)
 * sits at node i-1 and carries a torsional spring on the relative angle of
 * segment i to segment i-1 (joint 1: to the base frame).
 */
typedef struct {
  const char *name;            /**< for messages and output ("scale", "pillar") */
  int segment_count;           /**< n, 1..SQ_MAX_SEGMENTS */
  sqSegmentDef segments[SQ_MAX_SEGMENTS];
  double youngs_modulus_MPa;   /**< E (N/mm^2), e.g. 400 (scale), 2280 (pillar) */
  double density_kg_m3;        /**< rho, e.g. 4900 (scale), 1390 (pillar) */
  double damping_ratio;        /**< zeta per joint, c_i = 2 zeta sqrt(k_i J_i); 0.01 scale, 0.1 pillar */
  sqBaseRule base_rule;
  double base_stiffness_Nmm_per_rad; /**< used with SQ_BASE_SPRING_GIVEN, e.g. 4 */
  double rest_direction_deg;   /**< base spring's rest: direction of segment 1 (deg, CCW from +x) */
  double initial_direction_deg;/**< initial direction of the (straight) chain (deg, CCW from +x) */
  int kinematic;               /**< 1: rigid, moved only by its path (a glass arm, the floor) */
  int group;                   /**< bodies of one group do not touch each other */
  sqMaterial material;         /**< for friction; default SQ_MAT_PLASTIC */
  sqPathDef path;
} sqBodyDef;

/** Defaults: an empty flexible body at the origin pointing up, clamped. */
sqBodyDef sq_default_body_def(void);

/**
 * The paper's scale (paper 3.4 as read in docs/model.md): 9.4 mm long,
 * a walled U-section of `segments/2` segments over 7 mm and a tip section
 * of `segments/2` over 2.4 mm; `segments` even, default 8.
 * theta0_deg: initial base angle below the horizontal; the base spring's
 * free angle is set equal to it (a passive scale).
 */
sqStatus sq_scale_def(sqBodyDef *def, int segments, double theta0_deg,
                      double base_stiffness_Nmm_per_rad, char *err, size_t err_sz);

/** The paper's pillar: 4 mm free length, 24.2 x 0.12 mm, E = 2280 MPa, uniform. */
sqStatus sq_pillar_def(sqBodyDef *def, int segments, double base_x_mm,
                       char *err, size_t err_sz);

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

#define SQ_MAX_BODIES 1024
#define SQ_MAX_LOADS 64

/** A dead point force (fixed direction) on a body, ramped in smoothly. */
typedef struct {
  int body;              /**< body index */
  int segment;           /**< 1..n */
  double r_mm;           /**< distance from the segment's proximal node (mm); ds = at its distal node */
  double fx_N, fy_N;     /**< force (N) */
  double ramp_s;         /**< 0: on at t = 0; else raised as smoothstep over ramp_s (s) */
} sqLoadDef;

/**
 * Penalty contact between the nodes of one body and the segments of
 * another (paper 3.2), with stick-slip friction.  docs/model.md#contact.
 */
typedef struct {
  int enabled;                 /**< 0: bodies pass through each other (default 1) */
  double Kn_N_per_mm;          /**< normal penalty stiffness, paper's "0.93 MPa" read as 930 N/mm */
  double d_ref_mm;             /**< distance at which contact begins (mm), paper 0.009 */
  double Ks_N_per_mm;          /**< tangential (stick) stiffness; not printed: default = Kn */
  double damping_Ns_per_mm;    /**< optional normal dashpot (N*s/mm); default 0, as the paper */
  double band_mm;              /**< nodes closer than this are tracked (side memory), default 10 d_ref */
  double penetration_limit_mm; /**< overlap d_ref - d beyond which a run fails, default 3 d_ref */
  int end_caps;                /**< 1 (default): a node past a body's end touches the end node
                                    (a rounded end of radius d_ref); 0: the paper's literal rule */
  double mu[SQ_MAT_COUNT][SQ_MAT_COUNT]; /**< friction coefficient of each material pair */
} sqContactDef;

/** Defaults: the paper's K_n, d_ref and mu (scale-plastic 0.13, scale-glass
 * 0.29), glass-plastic 0.3 (not printed), scale-wood 0.13 (not printed). */
sqContactDef sq_default_contact_def(void);

typedef struct {
  int body_count;
  const sqBodyDef *bodies;     /**< body_count definitions; copied by sq_model_build */
  int load_count;
  sqLoadDef loads[SQ_MAX_LOADS];
  double gravity_mm_s2;        /**< acceleration of gravity in -y (mm/s^2); 0 = off (default) */
  sqContactDef contact;
} sqWorldDef;

sqWorldDef sq_default_world_def(void);

typedef struct sqModel sqModel;

/** Validate definitions and derive the immutable model. */
sqStatus sq_model_build(const sqWorldDef *def, sqModel **out, char *err, size_t err_sz);
void sq_model_free(sqModel *m);

int sq_model_body_count(const sqModel *m);
int sq_model_segment_count(const sqModel *m, int body);
/** Total number of angular degrees of freedom. */
int sq_model_dof(const sqModel *m);
const char *sq_model_body_name(const sqModel *m, int body);
/** Total length of a body (mm). */
double sq_model_body_length_mm(const sqModel *m, int body);
/** Derived properties of segment `seg` (1..n) of `body`. */
sqStatus sq_model_segment(const sqModel *m, int body, int seg, sqSegmentProps *out);

/**
 * Zero-slope base-spring factor of paper 3.6 for n segments: k_base/k_1 =
 * 2n/(n-1), so that the 2nd-order one-sided difference slope at the base
 * node vanishes under a small tip load (derivation in docs/model.md).
 * Returns 0 for n < 2, where the 3-node stencil does not exist.
 */
double sq_zero_slope_factor(int n);

/**
 * Highest natural angular frequency (rad/s) of the model linearised about
 * its initial configuration (springs only), from the generalised symmetric
 * eigenproblem K v = w^2 M v.  Used to choose a stable fixed step.
 */
sqStatus sq_model_max_frequency(const sqModel *m, double *omega_max_rad_s);
/** Lowest natural angular frequency (rad/s), as above. */
sqStatus sq_model_min_frequency(const sqModel *m, double *omega_min_rad_s);

/** @} */

/** @defgroup state State @{ */

typedef struct sqState sqState;

sqStatus sq_state_new(const sqModel *m, sqState **out);
void sq_state_free(sqState *s);
/** Back to t = 0: straight bodies at their initial directions, at rest. */
void sq_state_reset(const sqModel *m, sqState *s);
double sq_state_time_s(const sqState *s);
/** Set a body's segment directions (rad, CCW from +x), n values. */
sqStatus sq_state_set_angles(const sqModel *m, sqState *s, int body, const double *angles_rad);
/** Segment direction (rad, CCW from +x), seg 1..n. */
double sq_state_angle_rad(const sqModel *m, const sqState *s, int body, int seg);
/** Segment angular velocity (rad/s), seg 1..n. */
double sq_state_rate_rad_s(const sqModel *m, const sqState *s, int body, int seg);
/** Position of node 0..n of a body (mm) at the state's time. */
void sq_state_node(const sqModel *m, const sqState *s, int body, int node,
                   double *x_mm, double *y_mm);

typedef struct {
  double kinetic_mJ;   /**< kinetic energy (N*mm = mJ) */
  double spring_mJ;    /**< torsional spring energy */
  double gravity_mJ;   /**< gravitational potential (0 at y = 0) */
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
int sq_state_contact_count(const sqState *s);
/** Contact i, 0 <= i < count, in a fixed order (node body, opposing body, node). */
sqStatus sq_state_contact(const sqState *s, int i, sqContactInfo *out);
/** Recompute the contact set from the state's configuration (call after
 * sq_state_set_angles; sq_step does it itself when needed). */
sqStatus sq_state_refresh_contacts(const sqModel *m, sqState *s);

sqEnergy sq_state_energy(const sqModel *m, const sqState *s);

/** Counters of the work done on a state. */
typedef struct {
  uint64_t steps;      /**< accepted steps */
  uint64_t rejected;   /**< rejected steps (adaptive steppers) */
  uint64_t rhs_evals;  /**< right-hand-side evaluations */
} sqStats;

sqStats sq_state_stats(const sqState *s);

/** @} */

/** @defgroup integrate Integration @{ */

typedef enum {
  SQ_INTEGRATOR_RK4 = 0,   /**< classical fixed-step RK4 (the paper's) */
  SQ_INTEGRATOR_RKF45 = 1, /**< GSL embedded Runge-Kutta-Fehlberg 4(5), adaptive */
  SQ_INTEGRATOR_RK8PD = 2  /**< GSL embedded Prince-Dormand 8(9), adaptive */
} sqIntegratorKind;

typedef struct {
  sqIntegratorKind kind;
  double dt_s;           /**< fixed step (RK4), or first step (adaptive) (s), e.g. 1e-6 */
  double abs_tol;        /**< adaptive: absolute tolerance on angles (rad) and rates (rad/s) */
  double rel_tol;        /**< adaptive: relative tolerance */
  double min_dt_s;       /**< adaptive: step below this is a collapse (s) */
  int check_every;       /**< RK4: every this many steps (default 500; 0 = never) check that
                              dt is within RK4's stability limit 2.785 / w for a bound w on
                              the highest frequency, springs and active contacts included
                              (SQ_ERR_UNSTABLE), and, in a world without input, that energy
                              does not grow (SQ_ERR_ENERGY). The checks only read: results
                              are the same bits with or without them. */
  int check_stability;   /**< 1 (default): the stability-limit check; 0: energy check only */
} sqIntegratorDef;

sqIntegratorDef sq_default_integrator_def(void);
/** Parse "rk4", "rkf45", "rk8pd". Returns -1 if unknown. */
int sq_integrator_kind_from_name(const char *name);
const char *sq_integrator_kind_name(sqIntegratorKind k);

typedef struct sqIntegrator sqIntegrator;

sqStatus sq_integrator_new(const sqModel *m, const sqIntegratorDef *def,
                           sqIntegrator **out, char *err, size_t err_sz);
void sq_integrator_free(sqIntegrator *in);

/**
 * Advance the state by one step (RK4: dt; adaptive: one accepted step of
 * at most t_max - t).  On failure the state is left at the last good step
 * and *fail_t_s (if non-NULL) holds the time of the failure.
 */
sqStatus sq_step(const sqModel *m, sqState *s, sqIntegrator *in, double t_max_s);

/** Advance to t_end_s exactly (the last fixed step is shortened). */
sqStatus sq_advance(const sqModel *m, sqState *s, sqIntegrator *in, double t_end_s);

/** The largest stable RK4 step at the last check (s); Inf before any. */
double sq_integrator_stable_dt_s(const sqIntegrator *in);

/** Evaluate the right-hand side once at the state's time (for benchmarks). */
sqStatus sq_eval_rhs(const sqModel *m, sqState *s, sqIntegrator *in);

/** @} */

/** @defgroup statics Static equilibrium @{ */

/**
 * Solve the full nonlinear static equilibrium of every flexible body under
 * springs, dead loads (at full magnitude) and gravity, starting from the
 * state's angles; the state's angles are replaced by the solution and its
 * rates set to zero.  tol: residual on the generalised forces (N*mm).
 */
sqStatus sq_static_solve(const sqModel *m, sqState *s, double tol_Nmm, int max_iter);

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

sqStatus sq_elastica(double length_mm, double EI_Nmm2, double load_N,
                     int n_points, double *x_mm, double *y_mm, sqElasticaTip *tip);

/** Position (mm) along the load of the elastica at height y (mm, 0..tip). */
sqStatus sq_elastica_x_at_height(double length_mm, double EI_Nmm2, double load_N,
                                 double y_mm, double *x_mm);

/** Linear Euler-Bernoulli deflection x(y) of that cantilever (mm). */
double sq_euler_bernoulli_x(double length_mm, double EI_Nmm2, double load_N, double y_mm);

/** @} */

/** @defgroup cantilever The cantilever validation of paper 3.6 (Fig. 3a) @{ */

typedef enum {
  SQ_CANT_DYNAMIC = 0,
  SQ_CANT_DISCRETE_STATIC = 1,
  SQ_CANT_EULER_BERNOULLI = 2,
  SQ_CANT_ELASTICA = 3,
  SQ_CANT_MODEL_COUNT = 4
} sqCantileverModel;

const char *sq_cantilever_model_name(sqCantileverModel k);

#define SQ_CANT_DENSE_POINTS 41

typedef struct {
  double load_N;              /**< horizontal tip load P (N), e.g. 0.01 */
  int segments;               /**< pillar segments, default 8 */
  sqIntegratorDef integrator; /**< for the dynamic relaxation; dt_s <= 0: choose a stable step */
  double relax_tol_rel;       /**< stop when velocities are this small relative to rest (default 1e-9) */
  double t_max_s;             /**< give up relaxing after this (s), default 1 */
  double load_ramp_s;         /**< load raised smoothly over this (s), default 2e-3 */
} sqCantileverDef;

sqCantileverDef sq_default_cantilever_def(void);

typedef struct {
  double tip_dx_mm[SQ_CANT_MODEL_COUNT];
  double tip_dy_mm[SQ_CANT_MODEL_COUNT];
  /* profiles: for each model, x at the heights of the discrete-static nodes
   * (node 0..n), and a dense curve of SQ_CANT_DENSE_POINTS points */
  int nodes;                                   /**< n + 1 */
  double node_y_mm[SQ_CANT_MODEL_COUNT][SQ_MAX_SEGMENTS + 1];
  double node_x_mm[SQ_CANT_MODEL_COUNT][SQ_MAX_SEGMENTS + 1];
  double dense_y_mm[SQ_CANT_MODEL_COUNT][SQ_CANT_DENSE_POINTS];
  double dense_x_mm[SQ_CANT_MODEL_COUNT][SQ_CANT_DENSE_POINTS];
  double base_fd_slope;        /**< 2nd-order one-sided slope dx/dy at the base (discrete static) */
  double dt_s;                 /**< step used by the dynamic run */
  double t_relaxed_s;          /**< simulated time to reach rest */
  sqStats stats;               /**< work of the dynamic run */
} sqCantileverResult;

/** Run all four models of Fig. 3a for one load. */
sqStatus sq_cantilever_run(const sqCantileverDef *def, sqCantileverResult *res,
                           char *err, size_t err_sz);

/** @} */


/** @defgroup run Runs: the paper's experiments from a run file @{ */

typedef enum {
  SQ_RUN_ENGAGEMENT = 0, /**< scale on a pillar from the first-frame start (Figs. 4, 5) */
  SQ_RUN_GLASS_ARM = 1,  /**< a rigid glass arm pushing a pillar (Fig. 3b) */
  SQ_RUN_LOAD_CELL = 2   /**< a passive scale on the load-cell arm (paper 3.8, Table 3) */
} sqRunKind;

typedef enum { SQ_RUNPATH_CONSTANT_VELOCITY = 0, SQ_RUNPATH_TABLE = 1 } sqRunPathKind;

/**
 * Everything a run needs, one field per run-file key (`section.key`);
 * docs/run-files.md lists them with units, defaults and ranges.
 */
typedef struct {
  sqRunKind kind;
  /* [run] */
  double t_end_s;             /**< simulated time limit (s) */
  double output_interval_s;   /**< timeseries.csv row interval (s) */
  double frame_interval_s;    /**< frames.csv interval (s) */
  int stop_on_lost_contact;   /**< end when the engagement is over */
  double lost_contact_hold_s; /**< contact must stay lost this long to end (s) */
  double max_wall_s;          /**< wall-time budget (s); 0 = none */
  double max_steps;           /**< step budget; 0 = none */
  int replicas;               /**< engagement: identical scale-pillar pairs side by side (1) */
  double replica_spacing_mm;  /**< their spacing along x (mm) */
  /* [integrator] */
  int method;                 /**< sqIntegratorKind */
  double dt_s, abs_tol, rel_tol;
  int check_every;            /**< see sqIntegratorDef.check_every */
  /* [contact] */
  double Kn_N_per_mm, d_ref_mm, Ks_N_per_mm, damping_Ns_per_mm, band_mm, penetration_limit_mm;
  double mu_scale_plastic, mu_scale_glass, mu_glass_plastic, mu_scale_wood;
  int floor;                  /**< the wooden block the pillars stand in, at y = 0 */
  int end_caps;               /**< rounded body ends (see sqContactDef) */
  /* [scale] */
  int scale_segments;
  double k_base_Nmm_per_rad;
  double theta0_deg;          /**< initial base angle below the horizontal (engagement) */
  double theta_free_deg;      /**< free opening angle of the base spring, from the belly line */
  int theta_free_initial;     /**< 1: theta_free = the initial opening (a passive scale) */
  double belly_angle_deg;     /**< theta_b: belly line, + when the head side is lower */
  double scale_E_MPa, scale_density_kg_m3, scale_damping_ratio;
  /* [pillar] */
  int pillar_segments;
  double pillar_E_MPa, pillar_density_kg_m3, pillar_damping_ratio;
  /* [start] (engagement) */
  double F0_N;                /**< first-frame contact force on the pillar (N) */
  double overlap_mm;          /**< first-frame depth of the contact below the pillar top (mm) */
  /* [path] (the driven base) */
  int path_kind;              /**< sqRunPathKind */
  double vx_mm_s, vy_mm_s;
  char path_file[1024];       /**< relative to the run file's folder */
  double path_time_unit_s;    /**< seconds per time unit of the file (1 or 1e-3) */
  double path_length_unit_mm; /**< mm per length unit of the file */
  /* [glass_arm] */
  double arm_contact_height_mm, arm_speed_mm_s, arm_gap_mm, arm_length_mm;
  /* [load_cell] */
  double lc_k_Nmm_per_rad, lc_length_mm, lc_width_mm, lc_thickness_mm, lc_density_kg_m3;
  double lc_scale_base_x_mm, lc_scale_base_y_mm; /**< final scale base, from the arm's base (mm) */
  double lc_initial_opening_deg; /**< opening theta_o at which the tip first touches the arm */
  double lc_approach_speed_mm_s; /**< base speed toward the arm (+x) until the final x */
  /* where relative file names are resolved (set by the loader) */
  char base_dir[1024];
} sqRunDef;

/** The defaults of a kind (the paper's values, docs/run-files.md). */
sqRunDef sq_default_run_def(sqRunKind kind);

/**
 * Read a run file (INI, parsed with libinih).  Unknown, duplicate and
 * missing keys, bad numbers and out-of-range values are errors: err gets
 * "FILE:LINE: section.key: what is wrong and what is allowed".
 */
sqStatus sq_run_load(const char *path, sqRunDef *def, char *err, size_t err_sz);
/** A handler for the keys of one extra section of a run file ([sweep],
 * [fit]): return SQ_OK or fill err (without file and line: the loader adds
 * them) and return SQ_ERR_INPUT. */
typedef sqStatus (*sqExtraKeyFn)(void *user, const char *key, const char *value, char *err,
                                 size_t err_sz);

/** sq_run_load, with the keys of section `extra` given to fn. */
sqStatus sq_run_load_with(const char *path, sqRunDef *def, const char *extra, sqExtraKeyFn fn,
                          void *user, char *err, size_t err_sz);

/** Set one key ("scale.k_base_Nmm_per_rad") from text, with validation. */
sqStatus sq_run_set(sqRunDef *def, const char *key, const char *value, char *err, size_t err_sz);
/** Read a key's value as a number (for sweeps and fits). */
sqStatus sq_run_get(const sqRunDef *def, const char *key, double *value);
/** Cross-key checks (after all keys are set). */
sqStatus sq_run_validate(const sqRunDef *def, char *err, size_t err_sz);
/** Write every key with its resolved value, as a run file. */
void sq_run_write_ini(const sqRunDef *def, void *file /* FILE* */);
/** Key i of the table ("section.key" into name), for help and docs;
 * returns 0 past the last key. */
int sq_run_key(int i, char *name, size_t name_sz, const char **unit, const char **doc);

/** One timeseries row; NaN where a column does not apply. */
typedef struct {
  double t_s, base_x_mm, base_y_mm, base_disp_mm, base_angle_deg;
  double scale_tip_x_mm, scale_tip_y_mm, pillar_tip_dx_mm, overlap_mm;
  double F_N, W_N, contact_s_mm;
  int n_contacts;
  int state;                  /**< 0 none, 1 stick, 2 slip */
} sqSample;

const char *sq_contact_state_name(int state);

typedef struct {
  int engaged;
  double first_contact_t_s, lost_contact_t_s, max_horizontal_disp_mm, peak_F_N, min_contact_s_mm;
  char end_reason[64];        /**< t_end, lost_contact, or a status name */
  sqStatus status;
  uint64_t steps, rhs_evals;
  double wall_s;
  double dt_s;                /**< the step used (RK4) */
  double final_opening_deg;   /**< theta_o = theta + theta_b at the end (scale runs) */
  double final_F_N, final_contact_s_mm;
  double fail_t_s;            /**< when a numerical failure happened */
  char message[512];          /**< what happened and what to change, for failures */
} sqRunSummary;

typedef struct {
  /** every output interval; return non-zero to stop the run */
  int (*sample)(void *user, const sqSample *row);
  /** every frame interval: all bodies' nodes */
  int (*frame)(void *user, const sqModel *m, const sqState *s);
  /** now and then: simulated time reached, and the end time */
  void (*progress)(void *user, double t_s, double t_end_s);
  void *user;
  /** if non-NULL and set non-zero (e.g. by a signal handler), the run stops */
  volatile int *interrupt;
} sqRunCallbacks;

/** Everything sq_run_execute checks before it integrates (the path file,
 * the start geometry, the model), without integrating: for callers that
 * must refuse bad input before they write anything. */
sqStatus sq_run_check(const sqRunDef *def, char *err, size_t err_sz);

/**
 * Build the run's world and initial state, integrate, and report.  Input
 * errors return SQ_ERR_INPUT before anything is simulated; a numerical
 * failure ends the run with its status in the summary (the callbacks have
 * seen every row up to it) and is returned.
 */
sqStatus sq_run_execute(const sqRunDef *def, const sqRunCallbacks *cb, sqRunSummary *sum,
                        char *err, size_t err_sz);

/**
 * Read a base path: squama's own `t x y` table or a Tracker export
 * (tab, comma or semicolon separated, optional track-name line, `t x y`
 * header, comma decimals).  Times are scaled by time_unit_s and lengths by
 * length_unit_mm; the table is made relative to its first point.  The
 * arrays are malloc'd into *t, *x, *y (free them).  err: "FILE:LINE: ...".
 */
sqStatus sq_path_read(const char *path, double time_unit_s, double length_unit_mm, int *count,
                      double **t_s, double **x_mm, double **y_mm, char *err, size_t err_sz);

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
 * [max of the downs, min of the ups]; *consistent = 0 if it is empty.
 * The angle is theta_o (from the belly), in radians: the paper's printed
 * numbers are reproduced with it (docs/model.md#table-2).
 */
sqStatus sq_estimate_k(const sqLoadCellRow *rows, int n, double mu, sqStiffnessEstimate *out,
                       double *k_min, double *k_max, int *consistent, char *err, size_t err_sz);

/** Read a measurement table: CSV with the header
 * scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm (any order).  *rows is
 * malloc'd.  err: "FILE:LINE: column: what is wrong". */
sqStatus sq_read_load_cell_table(const char *path, sqLoadCellRow **rows, int *n, char *err,
                                 size_t err_sz);

/** Section 4: how many engaged scales hold a snake of mass m on an incline. */
typedef struct {
  double weight_N;        /**< m g */
  double load_N;          /**< the load the scales must carry: m g (sin a - mu_body cos a), >= 0 */
  double share_of_weight; /**< F / (m g) of one scale */
  int scales_needed;      /**< ceil(load / F); 0 if no load */
} sqScalesNeeded;

sqStatus sq_scales_needed(double force_N, double mass_kg, double incline_deg, double mu_body,
                          sqScalesNeeded *out);

/** @} */

/** @defgroup sweep Parameter sweeps (Fig. 7) @{ */

#define SQ_SWEEP_MAX_DIMS 3
#define SQ_SWEEP_MAX_VALUES 4096

/** A grid over one, two or three run keys; the last dimension varies fastest. */
typedef struct {
  int dims;
  char param[SQ_SWEEP_MAX_DIMS][96];            /**< run keys, "scale.k_base_Nmm_per_rad" */
  int count[SQ_SWEEP_MAX_DIMS];
  double values[SQ_SWEEP_MAX_DIMS][SQ_SWEEP_MAX_VALUES];
} sqSweepDef;

/**
 * Read a sweep file: a run file with a [sweep] section holding, for d = 1..3,
 * `paramD = section.key` and either `fromD`, `toD`, `countD` (evenly spaced,
 * both ends included) or `valuesD = v1, v2, ...`.  Every grid value is
 * checked against its key's range.  err: "FILE:LINE: key: what is wrong".
 */
sqStatus sq_sweep_load(const char *path, sqRunDef *base, sqSweepDef *sw, char *err, size_t err_sz);
/** Number of grid points. */
long sq_sweep_points(const sqSweepDef *sw);
/** The run of point `index`: base with the point's values set. */
sqStatus sq_sweep_point_def(const sqSweepDef *sw, const sqRunDef *base, long index, sqRunDef *out,
                            char *err, size_t err_sz);
/** The sweep.csv header: index, the parameters, status, then the metrics. */
void sq_sweep_header(const sqSweepDef *sw, char *buf, size_t n);
/** One sweep.csv row (with its newline) for a point's outcome. */
void sq_sweep_row(const sqSweepDef *sw, long index, sqStatus st, const sqRunSummary *sum,
                  char *buf, size_t n);
/** Write the [sweep] section that sq_sweep_load reads. */
void sq_sweep_write_ini(const sqSweepDef *sw, void *file /* FILE* */);

/** @} */

/** @defgroup fit Fitting run parameters to measurements (Table 3) @{ */

#define SQ_FIT_MAX 8

/** What a fit can match: numbers read off a run's summary. */
typedef enum {
  SQ_TARGET_OPENING_DEG = 0,       /**< final opening theta_o (deg) */
  SQ_TARGET_F_N = 1,               /**< final horizontal force on the target (N) */
  SQ_TARGET_CONTACT_HEIGHT_MM = 2, /**< final contact point, arc length up the target (mm) */
  SQ_TARGET_MAX_DISP_MM = 3,       /**< base travel while engaged (mm) */
  SQ_TARGET_PEAK_F_N = 4,          /**< peak horizontal force while engaged (N) */
  SQ_TARGET_COUNT = 5
} sqFitTarget;

const char *sq_fit_target_name(int target);
const char *sq_fit_target_unit(int target);
double sq_fit_target_value(int target, const sqRunSummary *s);

/** A fit: run keys to vary within bounds, targets to match. */
typedef struct {
  int nparam;
  char param[SQ_FIT_MAX][96];
  double lower[SQ_FIT_MAX], upper[SQ_FIT_MAX], start[SQ_FIT_MAX];
  int have_start;
  int ntarget;
  int target[SQ_FIT_MAX];          /**< sqFitTarget */
  double measured[SQ_FIT_MAX];
  double tolerance[SQ_FIT_MAX];    /**< residual scale, in the target's unit */
  int algorithm;                   /**< 0 sbplx, 1 neldermead, 2 bobyqa, 3 cobyla (NLopt LN_*) */
  int starts;                      /**< starts sharing the budget (first: start or centre) */
  double xtol_rel;                 /**< NLopt relative tolerance on the (unit-box) parameters */
  int max_evals;                   /**< total run budget */
} sqFitDef;

typedef struct {
  double x[SQ_FIT_MAX];            /**< best parameters */
  double simulated[SQ_FIT_MAX];    /**< the targets there */
  double objective;                /**< sum of ((sim - measured) / tolerance)^2 */
  int evals, failed_evals, starts_done, nlopt_result, interrupted;
  sqRunSummary best;               /**< the best run's summary */
} sqFitResult;

typedef void (*sqFitProgress)(void *user, int evals, int budget, double objective, double best,
                              const double *x);

/** Read a fit file: a run file with a [fit] section (docs/run-files.md#fits). */
sqStatus sq_fit_load(const char *path, sqRunDef *base, sqFitDef *fit, char *err, size_t err_sz);
/** The run of parameters x: base with the fit's keys set to x. */
sqStatus sq_fit_apply(const sqFitDef *fit, const double *x, sqRunDef *def, char *err, size_t err_sz);
/** One evaluation: run base with parameters x; returns the objective. */
double sq_fit_objective(const sqFitDef *fit, const sqRunDef *base, const double *x, double *sim,
                        sqRunSummary *sum, sqStatus *st);
/** Search: NLopt within the bounds, several deterministic starts. */
sqStatus sq_fit_run(const sqFitDef *fit, const sqRunDef *base, sqFitProgress progress, void *user,
                    volatile int *interrupt, sqFitResult *res, char *err, size_t err_sz);

/** @} */

#ifdef __cplusplus
}
#endif
#endif /* SQUAMA_H */
