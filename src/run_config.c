/*
 * run_config.c: run files.  One table describes every key: its section,
 * name, type, unit, range and field.  The INI loader (libinih), the CLI's
 * --set, the resolved run.ini writer, and sweeps and fits (which address
 * parameters by "section.key") all go through it, so a key exists in one
 * place only.
 */
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { K_DOUBLE, K_INT, K_BOOL, K_ENUM, K_STRING, K_ANGLE_OR_INITIAL } KeyType;

typedef struct {
  const char *section, *name;
  KeyType type;
  size_t off;
  double lo, hi;      /* inclusive range for numbers */
  const char *unit;
  const char *doc;
  const char *const *choices; /* K_ENUM: NULL-terminated names, value = index */
} Key;

static const char *const kinds[] = {"engagement", "glass_arm", "load_cell", NULL};
static const char *const methods[] = {"rk4", "rkf45", "rk8pd", NULL};
static const char *const path_kinds[] = {"constant_velocity", "table", NULL};

#define F(field) offsetof(sqRunDef, field)
static const Key keys[] = {
    {"run", "kind", K_ENUM, F(kind), 0, 0, "", "engagement, glass_arm or load_cell", kinds},
    {"run", "t_end_s", K_DOUBLE, F(t_end_s), 1e-9, 100, "s", "simulated time limit", NULL},
    {"run", "output_interval_s", K_DOUBLE, F(output_interval_s), 1e-9, 100, "s", "timeseries row interval", NULL},
    {"run", "frame_interval_s", K_DOUBLE, F(frame_interval_s), 1e-9, 100, "s", "frames.csv interval", NULL},
    {"run", "stop_on_lost_contact", K_BOOL, F(stop_on_lost_contact), 0, 1, "", "end when the engagement is over", NULL},
    {"run", "lost_contact_hold_s", K_DOUBLE, F(lost_contact_hold_s), 0, 10, "s", "contact must stay lost this long", NULL},
    {"run", "max_wall_s", K_DOUBLE, F(max_wall_s), 0, 1e7, "s", "wall-time budget, 0 = none", NULL},
    {"run", "max_steps", K_DOUBLE, F(max_steps), 0, 1e15, "", "step budget, 0 = none", NULL},
    {"run", "replicas", K_INT, F(replicas), 1, 500, "", "engagement: identical scale-pillar pairs", NULL},
    {"run", "replica_spacing_mm", K_DOUBLE, F(replica_spacing_mm), 15, 1e5, "mm", "spacing of the pairs", NULL},
    {"integrator", "method", K_ENUM, F(method), 0, 0, "", "rk4 (fixed step), rkf45 or rk8pd (adaptive)", methods},
    {"integrator", "dt_s", K_DOUBLE, F(dt_s), 1e-12, 1e-2, "s", "RK4 step, or first adaptive step", NULL},
    {"integrator", "abs_tol", K_DOUBLE, F(abs_tol), 1e-16, 1, "", "adaptive absolute tolerance (rad, rad/s)", NULL},
    {"integrator", "rel_tol", K_DOUBLE, F(rel_tol), 0, 1, "", "adaptive relative tolerance", NULL},
    {"integrator", "check_every", K_INT, F(check_every), 0, 1e9, "", "RK4 stability and energy checks every N steps, 0 = off", NULL},
    {"contact", "Kn_N_per_mm", K_DOUBLE, F(Kn_N_per_mm), 1e-6, 1e9, "N/mm", "normal penalty stiffness", NULL},
    {"contact", "d_ref_mm", K_DOUBLE, F(d_ref_mm), 1e-9, 1, "mm", "distance at which contact begins", NULL},
    {"contact", "Ks_N_per_mm", K_DOUBLE, F(Ks_N_per_mm), 0, 1e9, "N/mm", "tangential stick stiffness", NULL},
    {"contact", "damping_Ns_per_mm", K_DOUBLE, F(damping_Ns_per_mm), 0, 1e3, "N*s/mm", "optional normal dashpot", NULL},
    {"contact", "band_mm", K_DOUBLE, F(band_mm), 1e-9, 10, "mm", "tracking band (side memory)", NULL},
    {"contact", "penetration_limit_mm", K_DOUBLE, F(penetration_limit_mm), 1e-9, 10, "mm", "overlap that fails a run", NULL},
    {"contact", "mu_scale_plastic", K_DOUBLE, F(mu_scale_plastic), 0, 10, "", "friction, scale on pillar", NULL},
    {"contact", "mu_scale_glass", K_DOUBLE, F(mu_scale_glass), 0, 10, "", "friction, scale on glass", NULL},
    {"contact", "mu_glass_plastic", K_DOUBLE, F(mu_glass_plastic), 0, 10, "", "friction, glass on pillar", NULL},
    {"contact", "mu_scale_wood", K_DOUBLE, F(mu_scale_wood), 0, 10, "", "friction, scale on the floor", NULL},
    {"contact", "floor", K_BOOL, F(floor), 0, 1, "", "the block the pillars stand in, at y = 0", NULL},
    {"contact", "end_caps", K_BOOL, F(end_caps), 0, 1, "", "rounded body ends of radius d_ref", NULL},
    {"scale", "segments", K_INT, F(scale_segments), 2, 256, "", "even: half walled, half tip", NULL},
    {"scale", "k_base_Nmm_per_rad", K_DOUBLE, F(k_base_Nmm_per_rad), 1e-6, 1e6, "N*mm/rad", "base spring", NULL},
    {"scale", "theta0_deg", K_DOUBLE, F(theta0_deg), -60, 85, "deg", "initial base angle below the horizontal", NULL},
    {"scale", "theta_free_deg", K_ANGLE_OR_INITIAL, F(theta_free_deg), -60, 89, "deg", "free opening angle from the belly, or 'initial'", NULL},
    {"scale", "belly_angle_deg", K_DOUBLE, F(belly_angle_deg), -45, 45, "deg", "belly line, + head side lower", NULL},
    {"scale", "youngs_modulus_MPa", K_DOUBLE, F(scale_E_MPa), 1e-3, 1e6, "MPa", "scale modulus", NULL},
    {"scale", "density_kg_m3", K_DOUBLE, F(scale_density_kg_m3), 1, 1e5, "kg/m^3", "scale density", NULL},
    {"scale", "damping_ratio", K_DOUBLE, F(scale_damping_ratio), 0, 10, "", "scale joints' damping ratio", NULL},
    {"pillar", "segments", K_INT, F(pillar_segments), 2, 256, "", "pillar segments", NULL},
    {"pillar", "youngs_modulus_MPa", K_DOUBLE, F(pillar_E_MPa), 1e-3, 1e6, "MPa", "pillar modulus", NULL},
    {"pillar", "density_kg_m3", K_DOUBLE, F(pillar_density_kg_m3), 1, 1e5, "kg/m^3", "pillar density", NULL},
    {"pillar", "damping_ratio", K_DOUBLE, F(pillar_damping_ratio), 0, 10, "", "pillar joints' damping ratio", NULL},
    {"start", "F0_N", K_DOUBLE, F(F0_N), 0, 10, "N", "first-frame contact force", NULL},
    {"start", "overlap_mm", K_DOUBLE, F(overlap_mm), 0, 3.9, "mm", "first-frame contact depth below the pillar top", NULL},
    {"path", "kind", K_ENUM, F(path_kind), 0, 0, "", "constant_velocity or table", path_kinds},
    {"path", "vx_mm_s", K_DOUBLE, F(vx_mm_s), -1e4, 1e4, "mm/s", "base velocity, x", NULL},
    {"path", "vy_mm_s", K_DOUBLE, F(vy_mm_s), -1e4, 1e4, "mm/s", "base velocity, y", NULL},
    {"path", "file", K_STRING, F(path_file), 0, 0, "", "t x y table or Tracker export", NULL},
    {"path", "time_unit_s", K_DOUBLE, F(path_time_unit_s), 1e-9, 1e3, "s", "seconds per time unit of the file", NULL},
    {"path", "length_unit_mm", K_DOUBLE, F(path_length_unit_mm), 1e-9, 1e6, "mm", "mm per length unit of the file", NULL},
    {"glass_arm", "contact_height_mm", K_DOUBLE, F(arm_contact_height_mm), 0.05, 3.99, "mm", "height a of the arm's tip", NULL},
    {"glass_arm", "speed_mm_s", K_DOUBLE, F(arm_speed_mm_s), 1e-6, 1e4, "mm/s", "arm speed, +x", NULL},
    {"glass_arm", "gap_mm", K_DOUBLE, F(arm_gap_mm), 0, 10, "mm", "initial gap to the pillar face", NULL},
    {"glass_arm", "length_mm", K_DOUBLE, F(arm_length_mm), 0.1, 100, "mm", "arm length above its tip", NULL},
    {"load_cell", "k_Nmm_per_rad", K_DOUBLE, F(lc_k_Nmm_per_rad), 1e-3, 1e9, "N*mm/rad", "arm base spring", NULL},
    {"load_cell", "length_mm", K_DOUBLE, F(lc_length_mm), 1, 1000, "mm", "arm length", NULL},
    {"load_cell", "width_mm", K_DOUBLE, F(lc_width_mm), 0.01, 100, "mm", "arm width", NULL},
    {"load_cell", "thickness_mm", K_DOUBLE, F(lc_thickness_mm), 0.01, 100, "mm", "arm thickness", NULL},
    {"load_cell", "density_kg_m3", K_DOUBLE, F(lc_density_kg_m3), 1, 1e5, "kg/m^3", "arm density", NULL},
    {"load_cell", "scale_base_x_mm", K_DOUBLE, F(lc_scale_base_x_mm), -9.39, -0.01, "mm", "final scale base x from the arm's base", NULL},
    {"load_cell", "scale_base_y_mm", K_DOUBLE, F(lc_scale_base_y_mm), 0, 1000, "mm", "scale base y from the arm's base", NULL},
    {"load_cell", "initial_opening_deg", K_DOUBLE, F(lc_initial_opening_deg), 0, 80, "deg", "opening when the tip first touches the arm", NULL},
    {"load_cell", "approach_speed_mm_s", K_DOUBLE, F(lc_approach_speed_mm_s), 1e-3, 1e4, "mm/s", "base speed toward the arm", NULL},
};
#undef F
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

/* Keys a file must give, per kind: the ones that define the experiment. */
static const char *const required_common[] = {"run.kind", "run.t_end_s", "integrator.dt_s", NULL};
static const char *const required_engagement[] = {"scale.k_base_Nmm_per_rad", "scale.theta0_deg",
                                                  "scale.theta_free_deg", NULL};
static const char *const required_glass[] = {"glass_arm.contact_height_mm", "glass_arm.speed_mm_s",
                                             NULL};
static const char *const required_load_cell[] = {
    "scale.k_base_Nmm_per_rad", "scale.belly_angle_deg", "load_cell.scale_base_x_mm",
    "load_cell.scale_base_y_mm", NULL};

sqRunDef sq_default_run_def(sqRunKind kind) {
  sqRunDef d;
  memset(&d, 0, sizeof d);
  sqContactDef c = sq_default_contact_def();
  d.kind = kind;
  d.t_end_s = 0.2;
  d.output_interval_s = 2e-4;
  d.frame_interval_s = 2e-3;
  d.stop_on_lost_contact = 1;
  d.lost_contact_hold_s = 2e-3;
  d.replicas = 1;
  d.replica_spacing_mm = 30.0;
  d.method = SQ_INTEGRATOR_RK4;
  d.dt_s = 5e-7;
  d.abs_tol = 1e-9;
  d.rel_tol = 1e-9;
  d.check_every = 500;
  d.Kn_N_per_mm = c.Kn_N_per_mm;
  d.d_ref_mm = c.d_ref_mm;
  d.Ks_N_per_mm = c.Ks_N_per_mm;
  d.damping_Ns_per_mm = c.damping_Ns_per_mm;
  d.band_mm = c.band_mm;
  d.penetration_limit_mm = c.penetration_limit_mm;
  d.mu_scale_plastic = 0.13;
  d.mu_scale_glass = 0.29;
  d.mu_glass_plastic = 0.3;
  d.mu_scale_wood = 0.13;
  d.floor = kind == SQ_RUN_ENGAGEMENT;
  d.end_caps = 1;
  d.scale_segments = 8;
  d.k_base_Nmm_per_rad = 4.0;
  d.theta0_deg = 5.0;
  d.theta_free_deg = 14.0;
  d.theta_free_initial = 0;
  d.belly_angle_deg = 0.0;
  d.scale_E_MPa = 400.0;
  d.scale_density_kg_m3 = 4900.0;
  d.scale_damping_ratio = 0.01;
  d.pillar_segments = 8;
  d.pillar_E_MPa = 2280.0;
  d.pillar_density_kg_m3 = 1390.0;
  d.pillar_damping_ratio = 0.1;
  d.F0_N = 0.16;
  d.overlap_mm = 0.2;
  d.path_kind = SQ_RUNPATH_CONSTANT_VELOCITY;
  d.vx_mm_s = 26.2; /* paper section 4: 3.4 mm in 0.13 s */
  d.vy_mm_s = 0.0;
  d.path_time_unit_s = 1.0;
  d.path_length_unit_mm = 1.0;
  d.arm_contact_height_mm = 3.0;
  d.arm_speed_mm_s = 20.0;
  d.arm_gap_mm = 0.02;
  d.arm_length_mm = 5.0;
  d.lc_k_Nmm_per_rad = 1250.0;
  d.lc_length_mm = 40.0;
  d.lc_width_mm = 5.0;
  d.lc_thickness_mm = 1.0;
  d.lc_density_kg_m3 = 2500.0;
  d.lc_scale_base_x_mm = -7.0;
  d.lc_scale_base_y_mm = 36.0;
  d.lc_initial_opening_deg = 10.0;
  d.lc_approach_speed_mm_s = 20.0;
  if (kind == SQ_RUN_GLASS_ARM) {
    d.t_end_s = 0.3;
    d.output_interval_s = 5e-4;
    d.frame_interval_s = 1e-2;
  } else if (kind == SQ_RUN_LOAD_CELL) {
    d.t_end_s = 1.0; /* the run ends when the base arrives */
    d.output_interval_s = 5e-4;
    d.frame_interval_s = 1e-2;
    d.stop_on_lost_contact = 0;
    d.k_base_Nmm_per_rad = 8.0;
    d.theta_free_deg = 0.0; /* passive: rest flush with the belly */
    d.vx_mm_s = 0.0;
  }
  return d;
}

/* The field of key k in a definition (the table holds offsetof values). */
static void *field(sqRunDef *d, const Key *k) { return (void *)((char *)d + k->off); }
static const void *cfield(const sqRunDef *d, const Key *k) {
  return (const void *)((const char *)d + k->off);
}
static double get_double(const sqRunDef *d, const Key *k) { return *(const double *)cfield(d, k); }
static int get_int(const sqRunDef *d, const Key *k) { return *(const int *)cfield(d, k); }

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

static void suggest(const char *section, const char *name, char *out, size_t n) {
  char full[160], best[160] = "", sq[160];
  int bd = 99;
  snprintf(full, sizeof full, "%s.%s", section, name);
  squash(name, sq, sizeof sq);
  for (int i = 0; i < NKEYS; i++) {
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

static int parse_number(const char *v, double *out) {
  while (isspace((unsigned char)*v)) v++;
  if (!*v) return 0;
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  while (isspace((unsigned char)*end)) end++;
  if (*end || errno == ERANGE || !isfinite(x)) return 0;
  *out = x;
  return 1;
}

static sqStatus set_key(sqRunDef *d, const Key *k, const char *value, char *err, size_t err_sz) {
  void *base = field(d, k);
  double x;
  switch (k->type) {
  case K_DOUBLE:
  case K_INT:
    if (!parse_number(value, &x)) {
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
      for (int i = 0; k->choices[i]; i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, k->choices[i], sizeof list - strlen(list) - 1);
      }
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
  case K_ANGLE_OR_INITIAL:
    if (!strcmp(value, "initial")) {
      d->theta_free_initial = 1;
      return SQ_OK;
    }
    if (!parse_number(value, &x) || x < k->lo || x > k->hi) {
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

static int split_key(const char *key, char *section, size_t ns, const char **name) {
  const char *dot = strchr(key, '.');
  if (!dot || (size_t)(dot - key) >= ns) return 0;
  memcpy(section, key, (size_t)(dot - key));
  section[dot - key] = '\0';
  *name = dot + 1;
  return 1;
}

sqStatus sq_run_set(sqRunDef *d, const char *key, const char *value, char *err, size_t err_sz) {
  char section[64];
  const char *name;
  if (!split_key(key, section, sizeof section, &name)) {
    sq__err(err, err_sz, "'%s' is not a section.key name", key);
    return SQ_ERR_INPUT;
  }
  const Key *k = find_key(section, name);
  if (!k) {
    char hint[200];
    suggest(section, name, hint, sizeof hint);
    sq__err(err, err_sz, "%s: unknown key%s", key, hint);
    return SQ_ERR_INPUT;
  }
  return set_key(d, k, value, err, err_sz);
}

sqStatus sq_run_get(const sqRunDef *d, const char *key, double *value) {
  char section[64];
  const char *name;
  if (!split_key(key, section, sizeof section, &name)) return SQ_ERR_INPUT;
  const Key *k = find_key(section, name);
  if (!k) return SQ_ERR_INPUT;
  switch (k->type) {
  case K_DOUBLE:
  case K_ANGLE_OR_INITIAL: *value = get_double(d, k); return SQ_OK;
  case K_INT:
  case K_BOOL:
  case K_ENUM: *value = get_int(d, k); return SQ_OK;
  default: return SQ_ERR_INPUT;
  }
}

int sq_run_key(int i, char *name, size_t name_sz, const char **unit, const char **doc) {
  if (i < 0 || i >= NKEYS) return 0;
  if (unit) *unit = keys[i].unit;
  if (doc) *doc = keys[i].doc;
  if (name) snprintf(name, name_sz, "%s.%s", keys[i].section, keys[i].name);
  return 1;
}

/* --- the INI loader ---------------------------------------------------- */

typedef struct {
  sqRunDef *def;
  const char *path;
  char seen[sizeof keys / sizeof keys[0]];
  int seen_kind;
  char kind_value[64];
  char *err;
  size_t err_sz;
  int failed;
  int line; /* updated by the reader */
  FILE *f;
  const char *extra;
  sqExtraKeyFn fn;
  void *fn_user;
} LoadCtx;

/* A line reader that counts lines, so messages name the line at fault;
 * it also refuses NUL bytes and lines longer than the buffer. */
static char *reader(char *str, int num, void *stream) {
  LoadCtx *c = stream;
  if (!fgets(str, num, c->f)) return NULL;
  c->line++;
  size_t n = strlen(str);
  if (n == (size_t)num - 1 && str[n - 1] != '\n' && !feof(c->f)) {
    if (!c->failed) {
      sq__err(c->err, c->err_sz, "%s:%d: line is longer than %d characters", c->path, c->line,
              num - 2);
      c->failed = 1;
    }
    return NULL;
  }
  return str;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  LoadCtx *c = user;
  if (c->failed) return 0;
  /* the provenance block of a written run.ini is a record, not input */
  if (strcmp(section, "provenance") == 0) return 1;
  if (c->extra && c->fn && strcmp(section, c->extra) == 0) {
    char msg[512] = "";
    if (c->fn(c->fn_user, name, value, msg, sizeof msg) != SQ_OK) {
      sq__err(c->err, c->err_sz, "%s:%d: %s.%s: %s", c->path, c->line, section, name, msg);
      c->failed = 1;
      return 0;
    }
    return 1;
  }
  const Key *k = find_key(section, name);
  if (!k) {
    char hint[200];
    suggest(section, name, hint, sizeof hint);
    sq__err(c->err, c->err_sz, "%s:%d: %s.%s: unknown key%s", c->path, c->line, section, name,
            hint);
    c->failed = 1;
    return 0;
  }
  int idx = (int)(k - keys);
  if (c->seen[idx]) {
    sq__err(c->err, c->err_sz, "%s:%d: %s.%s: given twice", c->path, c->line, section, name);
    c->failed = 1;
    return 0;
  }
  c->seen[idx] = 1;
  if (k->off == offsetof(sqRunDef, kind)) {
    /* the kind sets the defaults: it must come first */
    int n = 0;
    for (int i = 0; i < NKEYS; i++) n += c->seen[i];
    if (n != 1) {
      sq__err(c->err, c->err_sz, "%s:%d: run.kind must be the first key of the file", c->path,
              c->line);
      c->failed = 1;
      return 0;
    }
  }
  char msg[512];
  if (set_key(c->def, k, value, msg, sizeof msg) != SQ_OK) {
    sq__err(c->err, c->err_sz, "%s:%d: %s", c->path, c->line, msg);
    c->failed = 1;
    return 0;
  }
  if (k->off == offsetof(sqRunDef, kind)) {
    sqRunKind kind = c->def->kind;
    char dir[sizeof c->def->base_dir];
    memcpy(dir, c->def->base_dir, sizeof dir);
    *c->def = sq_default_run_def(kind);
    memcpy(c->def->base_dir, dir, sizeof dir);
  }
  return 1;
}

static int was_seen(const LoadCtx *c, const char *full) {
  char section[64];
  const char *name;
  if (!split_key(full, section, sizeof section, &name)) return 0;
  const Key *k = find_key(section, name);
  return k && c->seen[k - keys];
}

sqStatus sq_run_load(const char *path, sqRunDef *def, char *err, size_t err_sz) {
  return sq_run_load_with(path, def, NULL, NULL, NULL, err, err_sz);
}

sqStatus sq_run_load_with(const char *path, sqRunDef *def, const char *extra, sqExtraKeyFn fn,
                          void *user, char *err, size_t err_sz) {
  LoadCtx c;
  memset(&c, 0, sizeof c);
  c.extra = extra;
  c.fn = fn;
  c.fn_user = user;
  *def = sq_default_run_def(SQ_RUN_ENGAGEMENT);
  const char *slash = strrchr(path, '/');
  if (slash) {
    size_t n = (size_t)(slash - path);
    if (n >= sizeof def->base_dir) n = sizeof def->base_dir - 1;
    memcpy(def->base_dir, path, n);
    def->base_dir[n] = '\0';
  } else {
    snprintf(def->base_dir, sizeof def->base_dir, ".");
  }
  c.def = def;
  c.path = path;
  c.err = err;
  c.err_sz = err_sz;
  c.f = fopen(path, "r");
  if (!c.f) {
    sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return SQ_ERR_IO;
  }
  /* binary junk: a NUL byte anywhere */
  int ch, nul_line = 1, has_nul = 0, any = 0;
  while ((ch = fgetc(c.f)) != EOF) {
    any = 1;
    if (ch == '\n') nul_line++;
    if (ch == 0) {
      has_nul = 1;
      break;
    }
  }
  if (has_nul) {
    fclose(c.f);
    sq__err(err, err_sz, "%s:%d: the file holds a NUL byte: not a text run file", path, nul_line);
    return SQ_ERR_INPUT;
  }
  if (!any) {
    fclose(c.f);
    sq__err(err, err_sz, "%s:1: the file is empty: a run file needs at least run.kind", path);
    return SQ_ERR_INPUT;
  }
  rewind(c.f);
  int r = ini_parse_stream(reader, &c, handler, &c);
  fclose(c.f);
  if (c.failed) return SQ_ERR_INPUT;
  if (r != 0) {
    sq__err(err, err_sz, "%s:%d: not an INI line (expected [section] or key = value)", path,
            r > 0 ? r : c.line);
    return SQ_ERR_INPUT;
  }
  const char *const *lists[3] = {required_common, NULL, NULL};
  lists[1] = def->kind == SQ_RUN_ENGAGEMENT  ? required_engagement
             : def->kind == SQ_RUN_GLASS_ARM ? required_glass
                                             : required_load_cell;
  for (int l = 0; l < 2; l++)
    for (int i = 0; lists[l][i]; i++)
      if (!was_seen(&c, lists[l][i])) {
        sq__err(err, err_sz, "%s: %s: missing; a run file of kind %s must give it", path,
                lists[l][i], kinds[def->kind]);
        return SQ_ERR_INPUT;
      }
  if (def->path_kind == SQ_RUNPATH_TABLE && !was_seen(&c, "path.file")) {
    sq__err(err, err_sz, "%s: path.file: missing; path.kind = table needs it", path);
    return SQ_ERR_INPUT;
  }
  char msg[512];
  if (sq_run_validate(def, msg, sizeof msg) != SQ_OK) {
    sq__err(err, err_sz, "%s: %s", path, msg);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

sqStatus sq_run_validate(const sqRunDef *d, char *err, size_t err_sz) {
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
  if (d->band_mm < d->d_ref_mm) {
    sq__err(err, err_sz, "contact.band_mm = %g must be at least contact.d_ref_mm = %g", d->band_mm,
            d->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  if (d->kind == SQ_RUN_ENGAGEMENT && d->F0_N >= d->Kn_N_per_mm * d->d_ref_mm * 0.999) {
    sq__err(err, err_sz,
            "start.F0_N = %g N needs an initial penetration past d = 0 (Kn d_ref = %g N): lower "
            "F0 or raise Kn or d_ref",
            d->F0_N, d->Kn_N_per_mm * d->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

/* The shortest decimal that reads back to exactly v. */
static void print_exact(FILE *f, double v) {
  char buf[40];
  for (int prec = 6; prec <= 17; prec++) {
    snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  fputs(buf, f);
}

void sq_run_write_ini(const sqRunDef *d, void *file) {
  FILE *f = file;
  const char *sec = "";
  for (int i = 0; i < NKEYS; i++) {
    const Key *k = &keys[i];
    if (strcmp(sec, k->section) != 0) {
      fprintf(f, "%s[%s]\n", i ? "\n" : "", k->section);
      sec = k->section;
    }
    fprintf(f, "%s = ", k->name);
    switch (k->type) {
    case K_DOUBLE: print_exact(f, get_double(d, k)); break;
    case K_INT: fprintf(f, "%d", get_int(d, k)); break;
    case K_BOOL: fprintf(f, "%s", get_int(d, k) ? "true" : "false"); break;
    case K_ENUM: fprintf(f, "%s", k->choices[get_int(d, k)]); break;
    case K_STRING: fprintf(f, "%s", (const char *)cfield(d, k)); break;
    case K_ANGLE_OR_INITIAL:
      if (d->theta_free_initial)
        fprintf(f, "initial");
      else
        print_exact(f, get_double(d, k));
      break;
    }
    if (*k->unit) fprintf(f, "    ; %s", k->unit);
    fprintf(f, "\n");
  }
}
