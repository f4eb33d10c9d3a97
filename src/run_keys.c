/*
 * run_keys.c: the table of run-file keys, the kinds' defaults, and setting,
 * reading, checking and writing a run's keys.
 */
#include "runcfg.h"

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

typedef enum { K_DOUBLE, K_INT, K_BOOL, K_ENUM, K_STRING, K_ANGLE_OR_INITIAL, K_SHA256 } KeyType;

enum { KE = 1 << SQ_KIND_ENGAGEMENT, KG = 1 << SQ_KIND_GLASS_ARM, KL = 1 << SQ_KIND_LOAD_CELL,
       KB = 1 << SQ_KIND_BELLY, KALL = KE | KG | KL | KB };

typedef struct {
  const char *section, *name;
  KeyType type;
  size_t off;
  double lo, hi;      /* inclusive range for numbers */
  const char *unit;
  const char *doc;
  const char *const *choices; /* K_ENUM: NULL-terminated names, value = index */
  unsigned kinds;     /* the kinds that have this key */
} Key;

static const char *const kinds[] = {"engagement", "glass_arm", "load_cell", "belly", NULL};
static const char *const methods[] = {"rk4", "rkf45", "rk8pd", NULL};
static const char *const path_kinds[] = {"constant_velocity", "table", NULL};
static const char *const geometries[] = {"centerline", "surface", NULL};
static const char *const normals[] = {"held", "free", NULL};
static const char *const drive_kinds[] = {"velocity", "force", NULL};
static const char *const directions[] = {"backward", "forward", NULL};

#define F(field) offsetof(sqRunParams, field)
static const Key keys[] = {
    {"run", "kind", K_ENUM, F(kind), 0, 0, "", "engagement, glass_arm, load_cell or belly", kinds, KALL},
    {"run", "t_end_s", K_DOUBLE, F(t_end_s), 1e-9, 100, "s", "simulated time limit", NULL, KALL},
    {"run", "output_interval_s", K_DOUBLE, F(output_interval_s), 1e-9, 100, "s", "timeseries row interval", NULL, KALL},
    {"run", "frame_interval_s", K_DOUBLE, F(frame_interval_s), 1e-9, 100, "s", "frames.csv interval", NULL, KALL},
    {"run", "stop_on_lost_contact", K_BOOL, F(stop_on_lost_contact), 0, 1, "", "end when the engagement is over", NULL, KE | KG | KL},
    {"run", "lost_contact_hold_s", K_DOUBLE, F(lost_contact_hold_s), 0, 10, "s", "contact must stay lost this long", NULL, KALL},
    {"run", "anchor_force_N", K_DOUBLE, F(anchor_force_N), 0, 1e3, "N", "anchored: force held throughout the window, 0 = off", NULL, KALL},
    {"run", "anchor_travel_mm", K_DOUBLE, F(anchor_travel_mm), 1e-6, 100, "mm", "anchored: base travel of the window", NULL, KALL},
    {"run", "anchor_slide_mm", K_DOUBLE, F(anchor_slide_mm), 0, 100, "mm", "anchored: the contact moved at most this along the target", NULL, KALL},
    {"run", "max_wall_s", K_DOUBLE, F(max_wall_s), 0, 1e7, "s", "wall-time budget, 0 = none", NULL, KALL},
    {"run", "max_steps", K_DOUBLE, F(max_steps), 0, 1e15, "", "step budget (default 1e8; RK4 runs beyond it are refused before they start), 0 = none", NULL, KALL},
    {"run", "replicas", K_INT, F(replicas), 1, 500, "", "engagement: identical scale-pillar pairs", NULL, KE},
    {"run", "replica_spacing_mm", K_DOUBLE, F(replica_spacing_mm), 15, 1e5, "mm", "spacing of the pairs", NULL, KE},
    {"integrator", "method", K_ENUM, F(method), 0, 0, "", "rk4 (fixed step), rkf45 or rk8pd (adaptive)", methods, KALL},
    {"integrator", "dt_s", K_DOUBLE, F(dt_s), 1e-12, 1e-2, "s", "RK4 step, or first adaptive step", NULL, KALL},
    {"integrator", "abs_tol", K_DOUBLE, F(abs_tol), 1e-16, 1, "", "adaptive absolute tolerance (rad, rad/s)", NULL, KALL},
    {"integrator", "rel_tol", K_DOUBLE, F(rel_tol), 0, 1, "", "adaptive relative tolerance", NULL, KALL},
    {"integrator", "check_every", K_INT, F(check_every), 0, 1e9, "", "RK4 stability and energy checks every N steps, 0 = off", NULL, KALL},
    {"contact", "Kn_N_per_mm", K_DOUBLE, F(Kn_N_per_mm), 1e-6, 1e9, "N/mm", "normal penalty stiffness", NULL, KALL},
    {"contact", "d_ref_mm", K_DOUBLE, F(d_ref_mm), 1e-9, 1, "mm", "distance at which contact begins", NULL, KALL},
    {"contact", "Ks_N_per_mm", K_DOUBLE, F(Ks_N_per_mm), 0, 1e9, "N/mm", "tangential stick stiffness", NULL, KALL},
    {"contact", "damping_Ns_per_mm", K_DOUBLE, F(damping_Ns_per_mm), 0, 1e3, "N*s/mm", "optional normal dashpot", NULL, KALL},
    {"contact", "band_mm", K_DOUBLE, F(band_mm), 1e-9, 10, "mm", "tracking band (side memory)", NULL, KALL},
    {"contact", "penetration_limit_mm", K_DOUBLE, F(penetration_limit_mm), 1e-9, 10, "mm", "overlap that fails a run", NULL, KALL},
    {"contact", "mu_scale_plastic", K_DOUBLE, F(mu_scale_plastic), 0, 10, "", "friction, scale on pillar", NULL, KE | KB},
    {"contact", "mu_scale_glass", K_DOUBLE, F(mu_scale_glass), 0, 10, "", "friction, scale on glass", NULL, KL},
    {"contact", "mu_glass_plastic", K_DOUBLE, F(mu_glass_plastic), 0, 10, "", "friction, glass on pillar", NULL, KG},
    {"contact", "mu_scale_wood", K_DOUBLE, F(mu_scale_wood), 0, 10, "", "friction, scale on the floor", NULL, KE | KB},
    {"contact", "floor", K_BOOL, F(floor), 0, 1, "", "the block the pillars stand in, at y = 0", NULL, KE | KB},
    {"contact", "end_caps", K_BOOL, F(end_caps), 0, 1, "", "rounded body ends of radius d_ref", NULL, KALL},
    {"contact", "geometry", K_ENUM, F(contact_geometry), 0, 0, "", "centerline (the paper's rule) or surface (capsules of half the thickness)", geometries, KALL},
    {"contact", "joint_radius_mm", K_DOUBLE, F(joint_radius_mm), 0, 10, "mm", "rounded joints: arc radius, 0 = sharp", NULL, KALL},
    {"scale", "segments", K_INT, F(scale_segments), 2, 256, "", "even: half walled, half tip", NULL, KE | KL | KB},
    {"scale", "k_base_Nmm_per_rad", K_DOUBLE, F(k_base_Nmm_per_rad), 1e-6, 1e6, "N*mm/rad", "base spring", NULL, KE | KL | KB},
    {"scale", "theta0_deg", K_DOUBLE, F(theta0_deg), -60, 85, "deg", "initial base angle below the horizontal", NULL, KE | KB},
    {"scale", "theta_free_deg", K_ANGLE_OR_INITIAL, F(theta_free_deg), -60, 89, "deg", "free opening angle from the belly, or 'initial'", NULL, KE | KL | KB},
    {"scale", "belly_angle_deg", K_DOUBLE, F(belly_angle_deg), -45, 45, "deg", "belly line, + head side lower", NULL, KE | KL},
    {"scale", "youngs_modulus_MPa", K_DOUBLE, F(scale_E_MPa), 1e-3, 1e6, "MPa", "scale modulus", NULL, KE | KL | KB},
    {"scale", "density_kg_m3", K_DOUBLE, F(scale_density_kg_m3), 1, 1e5, "kg/m^3", "scale density", NULL, KE | KL | KB},
    {"scale", "damping_ratio", K_DOUBLE, F(scale_damping_ratio), 0, 10, "", "scale joints' damping ratio", NULL, KE | KL | KB},
    {"scale", "walled_length_mm", K_DOUBLE, F(scale_shape.walled_length_mm), 0.01, 1000, "mm", "length of the walled (U-section) part", NULL, KE | KL | KB},
    {"scale", "tip_length_mm", K_DOUBLE, F(scale_shape.tip_length_mm), 0.01, 1000, "mm", "length of the flat tip part", NULL, KE | KL | KB},
    {"scale", "width_mm", K_DOUBLE, F(scale_shape.width_mm), 0.01, 1000, "mm", "scale width", NULL, KE | KL | KB},
    {"scale", "wall_height_mm", K_DOUBLE, F(scale_shape.wall_height_mm), 0.001, 100, "mm", "wall height at the base", NULL, KE | KL | KB},
    {"scale", "base_thickness_mm", K_DOUBLE, F(scale_shape.base_thickness_mm), 0.001, 100, "mm", "thickness at the base", NULL, KE | KL | KB},
    {"scale", "tip_thickness_mm", K_DOUBLE, F(scale_shape.tip_thickness_mm), 0.001, 100, "mm", "thickness at the tip", NULL, KE | KL | KB},
    {"pillar", "segments", K_INT, F(pillar_segments), 2, 256, "", "pillar segments", NULL, KE | KG},
    {"pillar", "youngs_modulus_MPa", K_DOUBLE, F(pillar_E_MPa), 1e-3, 1e6, "MPa", "pillar modulus", NULL, KE | KG | KB},
    {"pillar", "density_kg_m3", K_DOUBLE, F(pillar_density_kg_m3), 1, 1e5, "kg/m^3", "pillar density", NULL, KE | KG | KB},
    {"pillar", "damping_ratio", K_DOUBLE, F(pillar_damping_ratio), 0, 10, "", "pillar joints' damping ratio", NULL, KE | KG | KB},
    {"pillar", "length_mm", K_DOUBLE, F(pillar_shape.length_mm), 0.5, 1000, "mm", "free length (height)", NULL, KE | KG},
    {"pillar", "width_mm", K_DOUBLE, F(pillar_shape.width_mm), 0.01, 1000, "mm", "pillar width", NULL, KE | KG | KB},
    {"pillar", "thickness_mm", K_DOUBLE, F(pillar_shape.thickness_mm), 0.001, 100, "mm", "pillar thickness", NULL, KE | KG | KB},
    {"start", "F0_N", K_DOUBLE, F(F0_N), 0, 10, "N", "first-frame contact force", NULL, KE},
    {"start", "overlap_mm", K_DOUBLE, F(overlap_mm), 0, 3.9, "mm", "first-frame contact depth below the pillar top", NULL, KE},
    {"path", "kind", K_ENUM, F(path_kind), 0, 0, "", "constant_velocity or table", path_kinds, KE},
    {"path", "vx_mm_s", K_DOUBLE, F(vx_mm_s), -1e4, 1e4, "mm/s", "base velocity, x", NULL, KE},
    {"path", "vy_mm_s", K_DOUBLE, F(vy_mm_s), -1e4, 1e4, "mm/s", "base velocity, y", NULL, KE},
    {"path", "file", K_STRING, F(path_file), 0, 0, "", "t x y table or Tracker export", NULL, KE},
    {"path", "sha256", K_SHA256, F(path_sha256), 0, 0, "", "SHA-256 the file must have (squama's run.ini), empty = any", NULL, KE},
    {"path", "time_unit_s", K_DOUBLE, F(path_time_unit_s), 0, 1e3, "s", "seconds per time unit of the file; 0: its header's (t (ms)), else s", NULL, KE},
    {"path", "length_unit_mm", K_DOUBLE, F(path_length_unit_mm), 0, 1e6, "mm", "mm per length unit of the file; 0: its header's (x (m)), else mm", NULL, KE},
    {"glass_arm", "contact_height_mm", K_DOUBLE, F(arm_contact_height_mm), 0.05, 3.99, "mm", "height a of the arm's tip", NULL, KG},
    {"glass_arm", "speed_mm_s", K_DOUBLE, F(arm_speed_mm_s), 1e-6, 1e4, "mm/s", "arm speed, +x", NULL, KG},
    {"glass_arm", "gap_mm", K_DOUBLE, F(arm_gap_mm), 0, 10, "mm", "initial gap to the pillar face", NULL, KG},
    {"glass_arm", "length_mm", K_DOUBLE, F(arm_length_mm), 0.1, 100, "mm", "arm length above its tip", NULL, KG},
    {"load_cell", "k_Nmm_per_rad", K_DOUBLE, F(lc_k_Nmm_per_rad), 1e-3, 1e9, "N*mm/rad", "arm base spring", NULL, KL},
    {"load_cell", "length_mm", K_DOUBLE, F(lc_length_mm), 1, 1000, "mm", "arm length", NULL, KL},
    {"load_cell", "width_mm", K_DOUBLE, F(lc_width_mm), 0.01, 100, "mm", "arm width", NULL, KL},
    {"load_cell", "thickness_mm", K_DOUBLE, F(lc_thickness_mm), 0.01, 100, "mm", "arm thickness", NULL, KL},
    {"load_cell", "density_kg_m3", K_DOUBLE, F(lc_density_kg_m3), 1, 1e5, "kg/m^3", "arm density", NULL, KL},
    {"load_cell", "scale_base_x_mm", K_DOUBLE, F(lc_scale_base_x_mm), -9.39, -0.01, "mm", "final scale base x from the arm's base", NULL, KL},
    {"load_cell", "scale_base_y_mm", K_DOUBLE, F(lc_scale_base_y_mm), 0, 1000, "mm", "scale base y from the arm's base", NULL, KL},
    {"load_cell", "initial_opening_deg", K_DOUBLE, F(lc_initial_opening_deg), 0, 80, "deg", "opening when the tip first touches the arm", NULL, KL},
    {"load_cell", "approach_speed_mm_s", K_DOUBLE, F(lc_approach_speed_mm_s), 1e-3, 1e4, "mm/s", "base speed toward the arm", NULL, KL},
    {"belly", "mass_kg", K_DOUBLE, F(belly_mass_kg), 1e-6, 1000, "kg", "the rigid body the scales ride", NULL, KB},
    {"belly", "length_mm", K_DOUBLE, F(belly_length_mm), 1, 1e5, "mm", "its length: the scales must fit", NULL, KB},
    {"belly", "scales", K_INT, F(belly_scales), 1, 2000, "", "how many scales, head to tail", NULL, KB},
    {"belly", "pitch_mm", K_DOUBLE, F(belly_pitch_mm), 0.1, 1000, "mm", "their spacing along the body", NULL, KB},
    {"belly", "x0_mm", K_DOUBLE, F(belly_x0_mm), -1e5, 1e5, "mm", "head-most scale's tip x at the start (straight, at theta0)", NULL, KB},
    {"belly", "height_mm", K_DOUBLE, F(belly_height_mm), 0.01, 1000, "mm", "the belly line's height above the surface", NULL, KB},
    {"belly", "lift_mm", K_DOUBLE, F(belly_lift_mm), 0, 1000, "mm", "it starts this much higher and is lowered", NULL, KB},
    {"belly", "lower_s", K_DOUBLE, F(belly_lower_s), 1e-6, 100, "s", "the lowering's time, before the drive", NULL, KB},
    {"belly", "normal", K_ENUM, F(belly_normal), 0, 0, "", "held at its height, or free under its weight", normals, KB},
    {"surface", "pillars", K_INT, F(surface_pillars), 0, 20000, "", "how many pillars", NULL, KB},
    {"surface", "pitch_mm", K_DOUBLE, F(surface_pitch_mm), 0.1, 1000, "mm", "their spacing", NULL, KB},
    {"surface", "x0_mm", K_DOUBLE, F(surface_x0_mm), -1e5, 1e5, "mm", "the first pillar's x", NULL, KB},
    {"surface", "height_mm", K_DOUBLE, F(surface_height_mm), 0.5, 1000, "mm", "the pillars' free length", NULL, KB},
    {"surface", "segment_mm", K_DOUBLE, F(surface_segment_mm), 0.01, 100, "mm", "pillars' segment length: round(height / this) segments each", NULL, KB},
    {"surface", "height_spread_mm", K_DOUBLE, F(surface_height_spread_mm), 0, 1000, "mm", "heights uniform in height +- this", NULL, KB},
    {"surface", "position_spread_mm", K_DOUBLE, F(surface_position_spread_mm), 0, 1000, "mm", "positions uniform in x +- this", NULL, KB},
    {"surface", "seed", K_INT, F(surface_seed), 0, 2147483647, "", "seed of the spreads' random numbers", NULL, KB},
    {"surface", "incline_deg", K_DOUBLE, F(surface_incline_deg), -90, 90, "deg", "surface angle: 0 level, 90 a vertical wall (tail down)", NULL, KB},
    {"drive", "kind", K_ENUM, F(drive_kind), 0, 0, "", "velocity (dragged) or force (free under gravity and pull)", drive_kinds, KB},
    {"drive", "direction", K_ENUM, F(drive_direction), 0, 0, "", "velocity: backward (tail first, +x) or forward", directions, KB},
    {"drive", "speed_mm_s", K_DOUBLE, F(drive_speed_mm_s), 1e-6, 1e4, "mm/s", "velocity: the body's speed", NULL, KB},
    {"drive", "pull_N", K_DOUBLE, F(drive_pull_N), -1e4, 1e4, "N", "force: a pull on the body along +x (tail-ward)", NULL, KB},
    {"drive", "ramp_s", K_DOUBLE, F(drive_ramp_s), 0, 100, "s", "the speed or the pull rises over this time", NULL, KB},
    {"drive", "sliding_speed_mm_s", K_DOUBLE, F(drive_sliding_speed_mm_s), 1e-9, 1e4, "mm/s", "force: rows this fast count as sliding (mu_eff)", NULL, KB},
    {"drive", "slide_limit_mm", K_DOUBLE, F(drive_slide_limit_mm), 0.01, 1e6, "mm", "force: the run ends (slid, not held) once the body has slid this far", NULL, KB},
    {"drive", "hold_tolerance_mm", K_DOUBLE, F(drive_hold_tolerance_mm), 0, 1e4, "mm", "force: held if its reach in the second half grows less than this", NULL, KB},
};
#undef F
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

/* Keys a file must give, per kind: the ones that define the experiment. */
static const char *const required_common[] = {"run.kind", "run.t_end_s", "integrator.dt_s", NULL};
static const char *const required_kind[SQ_KIND_COUNT][5] = {
    {"scale.k_base_Nmm_per_rad", "scale.theta0_deg", "scale.theta_free_deg", NULL},
    {"glass_arm.contact_height_mm", "glass_arm.speed_mm_s", NULL},
    {"scale.k_base_Nmm_per_rad", "scale.belly_angle_deg", "load_cell.scale_base_x_mm",
     "load_cell.scale_base_y_mm", NULL},
    {"belly.scales", "surface.pillars", "drive.kind", NULL}};

const char *sq__kind_name(int kind) {
  return kind >= 0 && kind < SQ_KIND_COUNT ? kinds[kind] : "unknown";
}

int sq__kind_index(const char *name) {
  for (int i = 0; kinds[i]; i++)
    if (strcmp(kinds[i], name) == 0) return i;
  return -1;
}

/* --- the table ----------------------------------------------------------- */

static void *field(sqRunParams *d, const Key *k) { return (void *)((char *)d + k->off); }
static const void *cfield(const sqRunParams *d, const Key *k) {
  return (const void *)((const char *)d + k->off);
}
static double get_double(const sqRunParams *d, const Key *k) { return *(const double *)cfield(d, k); }
static int get_int(const sqRunParams *d, const Key *k) { return *(const int *)cfield(d, k); }
static int applies(const Key *k, int kind) { return (k->kinds >> kind) & 1u; }

static const Key *find_key(const char *section, const char *name) {
  for (int i = 0; i < NKEYS; i++)
    if (strcmp(keys[i].section, section) == 0 && strcmp(keys[i].name, name) == 0) return &keys[i];
  return NULL;
}

/* Levenshtein distance, for "did you mean" suggestions. */
static int edit_distance(const char *a, const char *b) {
  int la = (int)strlen(a), lb = (int)strlen(b);
  if (la > 63 || lb > 63) return 99;
  int row[64];
  for (int j = 0; j <= lb; j++) row[j] = j;
  for (int i = 1; i <= la; i++) {
    int prev = row[0];
    row[0] = i;
    for (int j = 1; j <= lb; j++) {
      int cur = row[j];
      int sub = prev + (a[i - 1] != b[j - 1]);
      int del = row[j] + 1, ins = row[j - 1] + 1;
      row[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
      prev = cur;
    }
  }
  return row[lb];
}

/* lower case without underscores: "K_base" -> "kbase" */
static void squash(const char *in, char *out, size_t n) {
  size_t k = 0;
  for (; *in && k + 1 < n; in++)
    if (*in != '_') out[k++] = (char)tolower((unsigned char)*in);
  out[k] = '\0';
}

static void suggest(const char *section, const char *name, int kind, char *out, size_t n) {
  char full[160], best[160] = "", sq[160];
  int bd = 99;
  snprintf(full, sizeof full, "%s.%s", section, name);
  squash(name, sq, sizeof sq);
  for (int i = 0; i < NKEYS; i++) {
    if (!applies(&keys[i], kind)) continue;
    char k[160], ks[160];
    snprintf(k, sizeof k, "%s.%s", keys[i].section, keys[i].name);
    squash(keys[i].name, ks, sizeof ks);
    /* a name that starts a key of its section, units left out, counts as close */
    int d = (strcmp(section, keys[i].section) == 0 && strlen(sq) >= 3 && strncmp(ks, sq, strlen(sq)) == 0)
                ? 1
                : edit_distance(full, k);
    if (d < bd) {
      bd = d;
      snprintf(best, sizeof best, "%s", k);
    }
  }
  if (bd <= 6)
    snprintf(out, n, "; did you mean %s?", best);
  else
    snprintf(out, n, "; see docs/run-files.md for the keys");
}

/* The kinds a key belongs to, as text ("glass_arm"). */
static void kinds_of(const Key *k, char *out, size_t n) {
  out[0] = '\0';
  for (int i = 0; kinds[i]; i++)
    if (applies(k, i))
      snprintf(out + strlen(out), n - strlen(out), "%s%s", out[0] ? ", " : "", kinds[i]);
}

/* The key a "section.key" name means for a run of `kind`; NULL with err
 * (unknown, with a suggestion; or of another kind). */
const void *sq__run_key_lookup(const char *section, const char *name, int kind, char *err,
                               size_t err_sz) {
  const Key *k = find_key(section, name);
  if (!k) {
    char hint[200];
    suggest(section, name, kind, hint, sizeof hint);
    sq__err(err, err_sz, "%s.%s: unknown key%s", section, name, hint);
    return NULL;
  }
  if (!applies(k, kind)) {
    char list[64];
    kinds_of(k, list, sizeof list);
    sq__err(err, err_sz, "%s.%s: not a key of kind %s (it belongs to %s)", section, name,
            kinds[kind], list);
    return NULL;
  }
  return k;
}

static sqStatus set_key(sqRunParams *d, const Key *k, const char *value, char *err, size_t err_sz) {
  void *base = field(d, k);
  double x;
  switch (k->type) {
  case K_DOUBLE:
  case K_INT:
    if (!sq_parse_number(value, &x)) {
      sq__err(err, err_sz, "%s.%s: '%s' is not a finite number%s%s", k->section, k->name, value,
              *k->unit ? " in " : "", k->unit);
      return SQ_ERR_INPUT;
    }
    if (x < k->lo || x > k->hi) {
      sq__err(err, err_sz, "%s.%s: %s %s is out of range: allowed %g to %g %s", k->section,
              k->name, value, k->unit, k->lo, k->hi, k->unit);
      return SQ_ERR_INPUT;
    }
    if (k->type == K_INT) {
      if (x != floor(x)) {
        sq__err(err, err_sz, "%s.%s: '%s' is not a whole number", k->section, k->name, value);
        return SQ_ERR_INPUT;
      }
      *(int *)base = (int)x;
    } else {
      *(double *)base = x;
    }
    return SQ_OK;
  case K_BOOL:
    if (!strcmp(value, "true") || !strcmp(value, "1") || !strcmp(value, "yes")) {
      *(int *)base = 1;
    } else if (!strcmp(value, "false") || !strcmp(value, "0") || !strcmp(value, "no")) {
      *(int *)base = 0;
    } else {
      sq__err(err, err_sz, "%s.%s: '%s' is not true or false", k->section, k->name, value);
      return SQ_ERR_INPUT;
    }
    return SQ_OK;
  case K_ENUM:
    for (int i = 0; k->choices[i]; i++)
      if (!strcmp(value, k->choices[i])) {
        *(int *)base = i;
        return SQ_OK;
      }
    {
      char list[256] = "";
      for (int i = 0; k->choices[i]; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "",
                 k->choices[i]);
      sq__err(err, err_sz, "%s.%s: '%s' is not one of %s", k->section, k->name, value, list);
    }
    return SQ_ERR_INPUT;
  case K_STRING:
    if (strlen(value) >= sizeof d->path_file) {
      sq__err(err, err_sz, "%s.%s: value is too long (at most %zu characters)", k->section,
              k->name, sizeof d->path_file - 1);
      return SQ_ERR_INPUT;
    }
    snprintf(base, sizeof d->path_file, "%s", value);
    return SQ_OK;
  case K_SHA256: {
    size_t n = strlen(value);
    int hex = n == 64;
    for (size_t i = 0; i < n && hex; i++) hex = isxdigit((unsigned char)value[i]) != 0;
    if (n != 0 && !hex) {
      sq__err(err, err_sz, "%s.%s: '%.80s' is not 64 hexadecimal digits (a SHA-256) or empty",
              k->section, k->name, value);
      return SQ_ERR_INPUT;
    }
    for (size_t i = 0; i <= n; i++) ((char *)base)[i] = (char)tolower((unsigned char)value[i]);
    return SQ_OK;
  }
  case K_ANGLE_OR_INITIAL:
    if (!strcmp(value, "initial")) {
      d->theta_free_initial = 1;
      return SQ_OK;
    }
    if (!sq_parse_number(value, &x) || x < k->lo || x > k->hi) {
      sq__err(err, err_sz, "%s.%s: '%s' must be 'initial' or an angle from %g to %g deg",
              k->section, k->name, value, k->lo, k->hi);
      return SQ_ERR_INPUT;
    }
    *(double *)base = x;
    d->theta_free_initial = 0;
    return SQ_OK;
  }
  return SQ_ERR_INPUT;
}

/* Set key k (from sq__run_key_lookup) of run r. */
sqStatus sq__run_key_set(sqRun *r, const void *k, const char *value, char *err, size_t err_sz) {
  return set_key(&r->p, k, value, err, err_sz);
}

/* 1 if key k is run.kind. */
int sq__run_key_is_kind(const void *k) { return ((const Key *)k)->off == offsetof(sqRunParams, kind); }

static int split_key(const char *key, char *section, size_t ns, const char **name) {
  const char *dot = strchr(key, '.');
  if (!dot || (size_t)(dot - key) >= ns) return 0;
  memcpy(section, key, (size_t)(dot - key));
  section[dot - key] = '\0';
  *name = dot + 1;
  return 1;
}

static const Key *lookup_full(const sqRun *r, const char *key, char *err, size_t err_sz) {
  char section[64];
  const char *name;
  if (!split_key(key, section, sizeof section, &name)) {
    sq__err(err, err_sz, "'%s' is not a section.key name", key);
    return NULL;
  }
  return sq__run_key_lookup(section, name, r->p.kind, err, err_sz);
}

sqStatus sq_run_set(sqRun *r, const char *key, const char *value, char *err, size_t err_sz) {
  const Key *k = lookup_full(r, key, err, err_sz);
  if (!k) return SQ_ERR_INPUT;
  if (sq__run_key_is_kind(k)) {
    sq__err(err, err_sz,
            "run.kind: cannot be changed once a run is made: it selects the keys and their "
            "defaults (use a run file of kind %s)",
            value);
    return SQ_ERR_INPUT;
  }
  return set_key(&r->p, k, value, err, err_sz);
}

void sq__run_key_hint(const sqRun *r, const char *key, char *hint, size_t n) {
  if (!lookup_full(r, key, hint, n)) return;
  snprintf(hint, n, "%s is not a real number", key);
}

sqStatus sq_run_get(const sqRun *r, const char *key, double *value) {
  const Key *k = lookup_full(r, key, NULL, 0);
  if (!k) return SQ_ERR_INPUT;
  switch (k->type) {
  case K_DOUBLE:
  case K_ANGLE_OR_INITIAL: *value = get_double(&r->p, k); return SQ_OK;
  case K_INT:
  case K_BOOL:
  case K_ENUM: *value = get_int(&r->p, k); return SQ_OK;
  default: return SQ_ERR_INPUT;
  }
}

int sq_run_key_is_real(const sqRun *r, const char *key) {
  const Key *k = lookup_full(r, key, NULL, 0);
  return k && (k->type == K_DOUBLE || k->type == K_ANGLE_OR_INITIAL);
}

int sq_run_key(const char *kind, int i, char *name, size_t name_sz, const char **unit,
               const char **doc) {
  int want = kind ? sq__kind_index(kind) : -1;
  for (int j = 0, seen = 0; j < NKEYS; j++) {
    if (want >= 0 && !applies(&keys[j], want)) continue;
    if (seen++ != i) continue;
    if (unit) *unit = keys[j].unit;
    if (doc) *doc = keys[j].doc;
    if (name) snprintf(name, name_sz, "%s.%s", keys[j].section, keys[j].name);
    return 1;
  }
  return 0;
}

/* The required keys of a kind: common ones, then the kind's. */
const char *sq__run_required(int kind, int i) {
  int nc = 0;
  while (required_common[nc]) nc++;
  if (i < nc) return required_common[i];
  return kind >= 0 && kind < SQ_KIND_COUNT ? required_kind[kind][i - nc] : NULL;
}

/* Index of key k in the table (for the loader's seen flags), and the count. */
int sq__run_key_index(const void *k) { return (int)((const Key *)k - keys); }
int sq__run_key_count(void) { return NKEYS; }

/* Defaults of a kind into p (the loader's reset when run.kind is read). */

sqStatus sq_run_validate(const sqRun *r, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  /* every value in range (a --set or a program may have bypassed a file) */
  for (int i = 0; i < NKEYS; i++) {
    const Key *k = &keys[i];
    if (k->type != K_DOUBLE && k->type != K_INT) continue;
    double v = k->type == K_DOUBLE ? get_double(d, k) : get_int(d, k);
    if (!isfinite(v) || v < k->lo || v > k->hi) {
      sq__err(err, err_sz, "%s.%s: %g %s is out of range: allowed %g to %g %s", k->section,
              k->name, v, k->unit, k->lo, k->hi, k->unit);
      return SQ_ERR_INPUT;
    }
  }
  if (d->scale_segments % 2 != 0) {
    sq__err(err, err_sz, "scale.segments: %d must be even (half walled, half tip)",
            d->scale_segments);
    return SQ_ERR_INPUT;
  }
  if (d->output_interval_s > d->t_end_s || d->dt_s > d->output_interval_s) {
    sq__err(err, err_sz,
            "run.output_interval_s = %g s must lie between integrator.dt_s = %g s and run.t_end_s "
            "= %g s",
            d->output_interval_s, d->dt_s, d->t_end_s);
    return SQ_ERR_INPUT;
  }
  /* the step budget, before anything runs: a fixed step's count is known */
  double steps = d->t_end_s / d->dt_s;
  if (d->method == SQ_INTEGRATOR_RK4 && d->max_steps > 0 && steps > d->max_steps) {
    sq__err(err, err_sz,
            "run.max_steps: run.t_end_s / integrator.dt_s = %g s / %g s = %.3g steps, more than "
            "the budget run.max_steps = %.3g%s: raise run.max_steps (0 = no budget), or use a "
            "larger integrator.dt_s or a shorter run.t_end_s",
            d->t_end_s, d->dt_s, steps, d->max_steps,
            d->max_steps == SQ_RUN_DEFAULT_MAX_STEPS ? " (the default)" : "");
    return SQ_ERR_INPUT;
  }
  if (d->band_mm < d->d_ref_mm) {
    sq__err(err, err_sz, "contact.band_mm = %g must be at least contact.d_ref_mm = %g", d->band_mm,
            d->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  if (d->kind == SQ_KIND_ENGAGEMENT && d->F0_N >= d->Kn_N_per_mm * d->d_ref_mm * 0.999) {
    sq__err(err, err_sz,
            "start.F0_N = %g N needs an initial penetration past d = 0 (Kn d_ref = %g N): lower "
            "F0 or raise Kn or d_ref",
            d->F0_N, d->Kn_N_per_mm * d->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  const sqScaleShape *sh = &d->scale_shape;
  if (sh->wall_height_mm < sh->base_thickness_mm || sh->width_mm <= 2.0 * sh->base_thickness_mm) {
    sq__err(err, err_sz,
            "scale.wall_height_mm = %g must be at least scale.base_thickness_mm = %g, and "
            "scale.width_mm = %g more than twice it",
            sh->wall_height_mm, sh->base_thickness_mm, sh->width_mm);
    return SQ_ERR_INPUT;
  }
  if (d->kind == SQ_KIND_BELLY) {
    double L = sh->walled_length_mm + sh->tip_length_mm;
    if ((d->belly_scales - 1) * d->belly_pitch_mm + L > d->belly_length_mm) {
      sq__err(err, err_sz,
              "belly.length_mm = %g mm: %d scales at belly.pitch_mm = %g mm and %g mm long need "
              "%g mm",
              d->belly_length_mm, d->belly_scales, d->belly_pitch_mm, L,
              (d->belly_scales - 1) * d->belly_pitch_mm + L);
      return SQ_ERR_INPUT;
    }
    if (d->surface_height_mm - d->surface_height_spread_mm < 0.5) {
      sq__err(err, err_sz,
              "surface.height_spread_mm = %g mm: the lowest pillar, surface.height_mm - spread = "
              "%g mm, must be at least 0.5 mm",
              d->surface_height_spread_mm, d->surface_height_mm - d->surface_height_spread_mm);
      return SQ_ERR_INPUT;
    }
    if (d->surface_pillars > 1 && 2.0 * d->surface_position_spread_mm >= d->surface_pitch_mm - 0.1) {
      sq__err(err, err_sz,
              "surface.position_spread_mm = %g mm: pillars %g mm apart would touch; it must be "
              "below half the pitch minus 0.05 mm",
              d->surface_position_spread_mm, d->surface_pitch_mm);
      return SQ_ERR_INPUT;
    }
    if (d->belly_lower_s + (d->drive_kind == SQ_DRIVE_VELOCITY ? d->drive_ramp_s : 0.0) >= d->t_end_s) {
      sq__err(err, err_sz,
              "run.t_end_s = %g s ends before the drive is under way: belly.lower_s = %g s%s",
              d->t_end_s, d->belly_lower_s,
              d->drive_kind == SQ_DRIVE_VELOCITY ? " plus drive.ramp_s" : "");
      return SQ_ERR_INPUT;
    }
  }
  if (d->kind == SQ_KIND_ENGAGEMENT && d->path_kind == SQ_RUNPATH_TABLE && !d->path_file[0]) {
    sq__err(err, err_sz, "path.file: missing; path.kind = table needs it");
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

char *sq_run_to_ini(const sqRun *r) {
  const sqRunParams *d = &r->p;
  size_t cap = 8192, len = 0;
  char *out = malloc(cap);
  if (!out) return NULL;
  out[0] = '\0';
  const char *sec = "";
  for (int i = 0; i < NKEYS; i++) {
    const Key *k = &keys[i];
    if (!applies(k, d->kind)) continue;
    char val[1100];
    switch (k->type) {
    case K_DOUBLE: sq__format_exact(val, sizeof val, get_double(d, k)); break;
    case K_INT: snprintf(val, sizeof val, "%d", get_int(d, k)); break;
    case K_BOOL: snprintf(val, sizeof val, "%s", get_int(d, k) ? "true" : "false"); break;
    case K_ENUM: snprintf(val, sizeof val, "%s", k->choices[get_int(d, k)]); break;
    case K_STRING:
    case K_SHA256: snprintf(val, sizeof val, "%s", (const char *)cfield(d, k)); break;
    case K_ANGLE_OR_INITIAL:
      if (d->theta_free_initial)
        snprintf(val, sizeof val, "initial");
      else
        sq__format_exact(val, sizeof val, get_double(d, k));
      break;
    }
    char line[1400];
    int n = 0;
    if (strcmp(sec, k->section) != 0) {
      n = snprintf(line, sizeof line, "%s[%s]\n", len ? "\n" : "", k->section);
      sec = k->section;
    }
    n += snprintf(line + n, sizeof line - (size_t)n, "%s = %s%s%s\n", k->name, val,
                  *k->unit ? "    ; " : "", k->unit);
    if (len + (size_t)n + 1 > cap) {
      cap = 2 * (len + (size_t)n + 1);
      char *o = realloc(out, cap);
      if (!o) {
        free(out);
        return NULL;
      }
      out = o;
    }
    memcpy(out + len, line, (size_t)n + 1);
    len += (size_t)n;
  }
  return out;
}
