/*
 * run_keys.c: setting, reading, checking and writing a run's keys, by the
 * table of run_key_table.c.
 */
#include "runcfg.h"

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "run_key_table.h"

#define keys sq__run_keys
#define NKEYS sq__run_nkeys

/* Keys a file must give, per kind: the ones that define the experiment. */
static const char *const required_common[] = {"run.kind", "run.t_end_s", "integrator.dt_s", NULL};
static const char *const required_kind[SQ_KIND_COUNT][5] = {
    {"scale.k_base_Nmm_per_rad", "scale.theta0_deg", "scale.theta_free_deg", NULL},
    {"glass_arm.contact_height_mm", "glass_arm.speed_mm_s", NULL},
    {"scale.k_base_Nmm_per_rad", "scale.belly_angle_deg", "load_cell.scale_base_x_mm",
     "load_cell.scale_base_y_mm", NULL},
    {"belly.scales", "surface.pillars", "drive.kind", NULL}};

const char *sq__kind_name(int kind) {
  return kind >= 0 && kind < SQ_KIND_COUNT ? sq__run_kinds[kind] : "unknown";
}

int sq__kind_index(const char *name) {
  for (int i = 0; sq__run_kinds[i]; i++)
    if (strcmp(sq__run_kinds[i], name) == 0) return i;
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
  /* the sections of the files that add to a run file: not keys of a run
   * (said for a file given to `run` and for --set alike) */
  static const char *const studies[][2] = {{"sweep", "a sweep (squama sweep)"},
                                           {"fit", "a fit (squama fit)"},
                                           {"sensitivity", "a sensitivity study (squama sensitivity)"}};
  for (size_t i = 0; i < sizeof studies / sizeof studies[0]; i++)
    if (!strcmp(section, studies[i][0])) {
      snprintf(out, n,
               "; a [%s] section makes a file %s, not a single run, and its keys are set in "
               "that file",
               section, studies[i][1]);
      return;
    }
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
  for (int i = 0; sq__run_kinds[i]; i++)
    if (applies(k, i))
      snprintf(out + strlen(out), n - strlen(out), "%s%s", out[0] ? ", " : "", sq__run_kinds[i]);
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
            sq__run_kinds[kind], list);
    return NULL;
  }
  return k;
}

static sqStatus set_value(sqRunParams *d, const Key *k, const char *value, char *err,
                          size_t err_sz) {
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
      const char *sp = *k->unit ? " " : ""; /* a key without a unit: no blank */
      sq__err(err, err_sz, "%s.%s: %s%s%s is out of range: allowed %g to %g%s%s", k->section,
              k->name, value, sp, k->unit, k->lo, k->hi, sp, k->unit);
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
      sq__err(err, err_sz, "%s.%s: '%s' is not true or false (true, yes or 1; false, no or 0)",
              k->section, k->name, value);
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

/* integrator.abs_tol and rel_tol, where not given, follow the method:
 * sq__run_default_tol (a key given once keeps its value whatever the
 * method is set to after it). */
static sqStatus set_key(sqRunParams *d, const Key *k, const char *value, char *err, size_t err_sz) {
  sqStatus st = set_value(d, k, value, err, err_sz);
  if (st != SQ_OK) return st;
  if (k->off == offsetof(sqRunParams, abs_tol))
    d->tol_given |= 1;
  else if (k->off == offsetof(sqRunParams, rel_tol))
    d->tol_given |= 2;
  else if (k->off != offsetof(sqRunParams, method))
    return SQ_OK;
  double tol = sq__run_default_tol(d->method);
  if (!(d->tol_given & 1)) d->abs_tol = tol;
  if (!(d->tol_given & 2)) d->rel_tol = tol;
  return SQ_OK;
}

sqStatus sq__run_params_set(sqRunParams *p, const void *k, const char *value, char *err,
                            size_t err_sz) {
  return set_key(p, k, value, err, err_sz);
}

sqStatus sq__run_params_get(const sqRunParams *p, const void *key, double *value) {
  const Key *k = key;
  switch (k->type) {
  case K_DOUBLE:
  case K_ANGLE_OR_INITIAL: *value = get_double(p, k); return SQ_OK;
  case K_INT:
  case K_BOOL:
  case K_ENUM: *value = get_int(p, k); return SQ_OK;
  default: return SQ_ERR_INPUT;
  }
}

const char *sq__run_key_unit(const void *k) { return ((const Key *)k)->unit; }
const char *sq__run_key_name(const void *k) { return ((const Key *)k)->name; }

int sq__run_key_real(const void *key) {
  const Key *k = key;
  return k->type == K_DOUBLE || k->type == K_ANGLE_OR_INITIAL;
}

int sq__run_key_whole(const void *key) { return ((const Key *)key)->type == K_INT; }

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

/* "scale.3.theta_free_deg": 1 with "scale", 3 and the key's name. */
static int item_key(const char *key, char *section, size_t ns, int *index, const char **name) {
  const char *dot = strchr(key, '.');
  if (!dot || !isdigit((unsigned char)dot[1])) return 0;
  const char *dot2 = strchr(dot + 1, '.');
  if (!dot2) return 0;
  char sec[64];
  if ((size_t)(dot2 - key) >= sizeof sec) return 0;
  memcpy(sec, key, (size_t)(dot2 - key));
  sec[dot2 - key] = '\0';
  if (!sq__run_item_section(sec, section, ns, index)) return 0;
  *name = dot2 + 1;
  return 1;
}

sqStatus sq_run_set(sqRun *r, const char *key, const char *value, char *err, size_t err_sz) {
  long bad = sq__control_char(key, strlen(key), 0);
  if (bad >= 0) {
    sq__err(err, err_sz, "a key with control character 0x%02x at character %ld: keys are text",
            (unsigned char)key[bad], bad + 1);
    return SQ_ERR_INPUT;
  }
  if ((bad = sq__control_char(value, strlen(value), 0)) >= 0) {
    sq__err(err, err_sz, "%s: control character 0x%02x at character %ld of the value: values are text",
            key, (unsigned char)value[bad], bad + 1);
    return SQ_ERR_INPUT;
  }
  char isec[8];
  int idx;
  const char *iname;
  if (item_key(key, isec, sizeof isec, &idx, &iname))
    return sq__run_item_set(r, isec, idx, iname, value, 1, err, err_sz);
  const Key *k = lookup_full(r, key, err, err_sz);
  if (!k) return SQ_ERR_INPUT;
  if (sq__run_key_is_kind(k)) {
    if (sq__kind_index(value) >= 0) {
      sq__err(err, err_sz,
              "run.kind: cannot be changed once a run is made: it selects the keys and their "
              "defaults (use a run file of kind %s)",
              value);
    } else {
      char kinds[256];
      kinds_of(k, kinds, sizeof kinds); /* run.kind belongs to every kind */
      sq__err(err, err_sz,
              "run.kind: cannot be changed once a run is made, and '%.60s' is no kind (the kinds: "
              "%s)",
              value, kinds);
    }
    return SQ_ERR_INPUT;
  }
  return set_key(&r->p, k, value, err, err_sz);
}

void sq__run_key_hint(const sqRun *r, const char *key, char *hint, size_t n) {
  char isec[8];
  int idx;
  const char *iname;
  if (item_key(key, isec, sizeof isec, &idx, &iname)) {
    snprintf(hint, n, "%s is not a real-valued key of [%s.N] (docs/run-files.md)", key, isec);
    return;
  }
  if (!lookup_full(r, key, hint, n)) return;
  snprintf(hint, n, "%s is not a real number", key);
}

sqStatus sq_run_get(const sqRun *r, const char *key, double *value) {
  char isec[8];
  int idx;
  const char *iname;
  if (item_key(key, isec, sizeof isec, &idx, &iname))
    return sq__run_item_get(r, isec, idx, iname, value);
  const Key *k = lookup_full(r, key, NULL, 0);
  if (!k) return SQ_ERR_INPUT;
  return sq__run_params_get(&r->p, k, value);
}

sqStatus sq_run_get_text(const sqRun *r, const char *key, char *buf, size_t n) {
  const Key *k = lookup_full(r, key, NULL, 0);
  if (!k || (k->type != K_STRING && k->type != K_SHA256) || n == 0) return SQ_ERR_INPUT;
  int w = snprintf(buf, n, "%s", (const char *)cfield(&r->p, k));
  return w >= 0 && (size_t)w < n ? SQ_OK : SQ_ERR_INPUT; /* cut short: buf too small */
}

/* key's table entry, or NULL; for an item key ("scale.3.x") NULL, with
 * *item from the item function (else *item = -1) */
static const Key *key_of(const sqRun *r, const char *key, int *item,
                         int (*item_fn)(const sqRun *, const char *, const char *)) {
  char isec[8];
  int idx;
  const char *iname;
  *item = -1;
  if (item_key(key, isec, sizeof isec, &idx, &iname)) {
    *item = item_fn(r, isec, iname);
    return NULL;
  }
  return lookup_full(r, key, NULL, 0);
}

int sq_run_key_is_real(const sqRun *r, const char *key) {
  int item;
  const Key *k = key_of(r, key, &item, sq__run_item_real);
  return item >= 0 ? item : k && sq__run_key_real(k);
}

int sq__run_key_numeric(const sqRun *r, const char *key) {
  int item;
  const Key *k = key_of(r, key, &item, sq__run_item_numeric);
  return item >= 0 ? item : k && (sq__run_key_real(k) || sq__run_key_whole(k));
}

int sq_run_key(const char *kind, int i, char *name, size_t name_sz, const char **unit,
               const char **doc) {
  int want = kind ? sq__kind_index(kind) : -1;
  if (kind && want < 0) return 0; /* a kind there is not has no keys (NULL: every key) */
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

int sq_run_key_range(const char *key, double *lo, double *hi) {
  char section[64];
  const char *name;
  int index;
  if (!key) return 0;
  /* a numbered scale's or pillar's key ("scale.3.theta_free_deg"): its own
   * (position_mm, x_mm, height_mm) or the section's key, with its range */
  if (item_key(key, section, sizeof section, &index, &name)) {
    if (sq__run_item_key_range(section, name, lo, hi)) return 1;
  } else if (!split_key(key, section, sizeof section, &name)) {
    return 0;
  }
  const Key *k = find_key(section, name);
  if (!k || !(sq__run_key_real(k) || sq__run_key_whole(k))) return 0;
  if (lo) *lo = k->lo;
  if (hi) *hi = k->hi;
  return 1;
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
      const char *sp = *k->unit ? " " : "";
      sq__err(err, err_sz, "%s.%s: %g%s%s is out of range: allowed %g to %g%s%s", k->section,
              k->name, v, sp, k->unit, k->lo, k->hi, sp, k->unit);
      return SQ_ERR_INPUT;
    }
  }
  sqStatus st = sq__run_check(d, err, err_sz);
  return st == SQ_OK ? sq__run_items_check(r, err, err_sz) : st;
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
  if (!sq__run_items_ini(r, &out, &len, &cap)) {
    free(out);
    return NULL;
  }
  return out;
}
