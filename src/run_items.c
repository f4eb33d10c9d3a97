/*
 * run_items.c: the values of one scale or one pillar of a belly.
 *
 * A belly run's [scale] and [pillar] sections describe every scale and
 * every pillar; a section [scale.N] (N = 1 the head-most scale) or
 * [pillar.N] (N = 1 the first pillar) gives one of them its own values:
 * any key of [scale] / [pillar] that a belly has (its shape, modulus,
 * density, damping, base spring, angles), and the item keys
 *   [scale.N]  position_mm  its base along the body from scale 1's base
 *                           (default (N - 1) belly.pitch_mm)
 *   [pillar.N] x_mm         its x (default surface.x0_mm + (N - 1) pitch,
 *                           plus its spread)
 *              height_mm    its free length (default surface.height_mm plus
 *                           its spread)
 * --set and sweeps reach them as scale.N.KEY.  Each value is checked
 * against its key's range when it is set (on a copy of the run's
 * parameters), and again with the whole run by sq__run_items_check, once
 * the counts they refer to are known.
 */
#include "runcfg.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const char *section, *name, *unit, *doc;
  int extra;
  double lo, hi;
} ItemKey;

static const ItemKey item_keys[] = {
    {"scale", "position_mm", "mm", "its base along the body from scale 1's base", SQ_ITEM_POSITION, 0.0, 1e5},
    {"pillar", "x_mm", "mm", "its x", SQ_ITEM_X, -1e5, 1e5},
    {"pillar", "height_mm", "mm", "its free length", SQ_ITEM_HEIGHT, 0.5, 100.0},
};
enum { NITEMKEYS = sizeof item_keys / sizeof item_keys[0] };
_Static_assert((int)NITEMKEYS == (int)SQ_ITEM_EXTRAS, "one item key per SQ_ITEM_*, in that order");

int sq__run_item_section(const char *name, char *section, size_t n, int *index) {
  const char *dot = strchr(name, '.');
  if (!dot || dot == name || (size_t)(dot - name) >= n || !dot[1]) return 0;
  size_t len = (size_t)(dot - name);
  if (!((len == 5 && strncmp(name, "scale", 5) == 0) || (len == 6 && strncmp(name, "pillar", 6) == 0)))
    return 0;
  for (const char *c = dot + 1; *c; c++)
    if (!isdigit((unsigned char)*c)) return 0;
  char *end;
  long v = strtol(dot + 1, &end, 10);
  if (v < 1 || v > 100000) return 0;
  memcpy(section, name, len);
  section[len] = '\0';
  *index = (int)v;
  return 1;
}

static const ItemKey *find_item_key(const char *section, const char *name) {
  for (int i = 0; i < NITEMKEYS; i++)
    if (strcmp(item_keys[i].section, section) == 0 && strcmp(item_keys[i].name, name) == 0)
      return &item_keys[i];
  return NULL;
}

int sq__run_item_key_range(const char *section, const char *name, double *lo, double *hi) {
  const ItemKey *ik = find_item_key(section, name);
  if (!ik) return 0;
  if (lo) *lo = ik->lo;
  if (hi) *hi = ik->hi;
  return 1;
}

/* The key `name` of item sections of `section`: a run key (*k) or an item key. */
static sqStatus resolve(const sqRun *r, const char *section, int index, const char *name,
                        const void **k, const ItemKey **ik, char *err, size_t err_sz) {
  *k = NULL;
  *ik = NULL;
  if (r->p.kind != SQ_KIND_BELLY) {
    sq__err(err, err_sz, "[%s.%d]: sections of one %s are for run.kind = belly", section, index,
            section);
    return SQ_ERR_INPUT;
  }
  if ((*ik = find_item_key(section, name))) return SQ_OK;
  char msg[400];
  *k = sq__run_key_lookup(section, name, r->p.kind, msg, sizeof msg);
  if (!*k) {
    sq__err(err, err_sz, "[%s.%d] %s (a key of [%s], or %s)", section, index, msg, section,
            strcmp(section, "scale") == 0 ? "position_mm" : "x_mm or height_mm");
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

static sqRunItem *find_item(sqRun *r, const char *section, int index, const void *k, int extra) {
  for (int i = 0; i < r->nitems; i++) {
    sqRunItem *it = &r->items[i];
    if (it->index == index && strcmp(it->section, section) == 0 && it->key == k &&
        (k || it->extra == extra))
      return it;
  }
  return NULL;
}

/* Check an item key's value; *v its number. */
static sqStatus item_value(const ItemKey *ik, const char *section, int index, const char *value,
                           double *v, char *err, size_t err_sz) {
  if (!sq_parse_number(value, v) || *v < ik->lo || *v > ik->hi) {
    sq__err(err, err_sz, "[%s.%d] %s = '%s': must be a number from %g to %g %s", section, index,
            ik->name, value, ik->lo, ik->hi, ik->unit);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

sqStatus sq__run_item_set(sqRun *r, const char *section, int index, const char *name,
                          const char *value, int replace, char *err, size_t err_sz) {
  const void *k;
  const ItemKey *ik;
  sqStatus st = resolve(r, section, index, name, &k, &ik, err, err_sz);
  if (st != SQ_OK) return st;
  char text[64];
  if (strlen(value) >= sizeof text) {
    sq__err(err, err_sz, "[%s.%d] %s: value '%.40s...' is too long", section, index, name, value);
    return SQ_ERR_INPUT;
  }
  snprintf(text, sizeof text, "%s", value);
  sq__trim(text);
  if (ik) {
    double v;
    if ((st = item_value(ik, section, index, text, &v, err, err_sz)) != SQ_OK) return st;
  } else { /* its range, on a copy of the run's parameters */
    sqRunParams scratch = r->p;
    char msg[400];
    if (sq__run_params_set(&scratch, k, text, msg, sizeof msg) != SQ_OK) {
      sq__err(err, err_sz, "[%s.%d] %s", section, index, msg);
      return SQ_ERR_INPUT;
    }
  }
  sqRunItem *it = find_item(r, section, index, k, ik ? ik->extra : 0);
  if (it && !replace) {
    sq__err(err, err_sz, "[%s.%d] %s: given twice", section, index, name);
    return SQ_ERR_INPUT;
  }
  if (!it) {
    if (r->nitems >= SQ_RUN_MAX_ITEMS) {
      sq__err(err, err_sz, "[%s.%d] %s: more than %d values of single scales and pillars", section,
              index, name, SQ_RUN_MAX_ITEMS);
      return SQ_ERR_INPUT;
    }
    it = &r->items[r->nitems++];
    memset(it, 0, sizeof *it);
    snprintf(it->section, sizeof it->section, "%s", section);
    it->index = index;
    it->key = k;
    it->extra = ik ? ik->extra : 0;
  }
  snprintf(it->value, sizeof it->value, "%s", text);
  return SQ_OK;
}

void sq__run_item_params(const sqRun *r, const char *section, int index, sqRunParams *out,
                         double extra[SQ_ITEM_EXTRAS]) {
  *out = r->p;
  for (int e = 0; e < SQ_ITEM_EXTRAS; e++) extra[e] = NAN;
  for (int i = 0; i < r->nitems; i++) {
    const sqRunItem *it = &r->items[i];
    if (it->index != index || strcmp(it->section, section) != 0) continue;
    if (it->key)
      (void)sq__run_params_set(out, it->key, it->value, NULL, 0); /* checked when it was set */
    else
      extra[it->extra] = strtod(it->value, NULL);
  }
}

double sq__run_item_extra(const sqRun *r, const char *section, int index, int extra) {
  for (int i = 0; i < r->nitems; i++) { /* one entry per key: a new value replaces it */
    const sqRunItem *it = &r->items[i];
    if (!it->key && it->extra == extra && it->index == index && strcmp(it->section, section) == 0)
      return strtod(it->value, NULL);
  }
  return NAN;
}

sqStatus sq__run_item_get(const sqRun *r, const char *section, int index, const char *name,
                          double *value) {
  const void *k;
  const ItemKey *ik;
  if (resolve(r, section, index, name, &k, &ik, NULL, 0) != SQ_OK) return SQ_ERR_INPUT;
  if (!k) {
    *value = sq__run_item_extra(r, section, index, ik->extra);
    return isnan(*value) ? SQ_ERR_INPUT : SQ_OK; /* its default is drawn with the scene */
  }
  sqRunParams p;
  double extra[SQ_ITEM_EXTRAS];
  sq__run_item_params(r, section, index, &p, extra);
  return sq__run_params_get(&p, k, value);
}

int sq__run_item_real(const sqRun *r, const char *section, const char *name) {
  const void *k;
  const ItemKey *ik;
  if (resolve(r, section, 1, name, &k, &ik, NULL, 0) != SQ_OK) return 0;
  return ik ? 1 : sq__run_key_real(k);
}

int sq__run_item_numeric(const sqRun *r, const char *section, const char *name) {
  const void *k;
  const ItemKey *ik;
  if (resolve(r, section, 1, name, &k, &ik, NULL, 0) != SQ_OK) return 0;
  return ik ? 1 : sq__run_key_real(k) || sq__run_key_whole(k);
}

sqStatus sq__run_items_check(const sqRun *r, char *err, size_t err_sz) {
  const sqRunParams *d = &r->p;
  for (int i = 0; i < r->nitems; i++) {
    const sqRunItem *it = &r->items[i];
    int first = 1; /* each item once, at its first value */
    for (int j = 0; j < i && first; j++)
      first = !(r->items[j].index == it->index && strcmp(r->items[j].section, it->section) == 0);
    if (!first) continue;
    int scale = strcmp(it->section, "scale") == 0;
    int count = scale ? d->belly_scales : d->surface_pillars;
    if (d->kind != SQ_KIND_BELLY || it->index > count) {
      sq__err(err, err_sz, "[%s.%d]: the belly has %d %s%s (%s)", it->section, it->index, count,
              it->section, count == 1 ? "" : "s", scale ? "belly.scales" : "surface.pillars");
      return SQ_ERR_INPUT;
    }
    /* the item's parameters together, as the whole run's are */
    sqRunParams p;
    double extra[SQ_ITEM_EXTRAS];
    sq__run_item_params(r, it->section, it->index, &p, extra);
    char msg[600];
    if (sq__run_check(&p, msg, sizeof msg) != SQ_OK) {
      sq__err(err, err_sz, "[%s.%d]: %s", it->section, it->index, msg);
      return SQ_ERR_INPUT;
    }
    if (scale && !isnan(extra[SQ_ITEM_POSITION])) {
      double L = p.scale_shape.walled_length_mm + p.scale_shape.tip_length_mm;
      if (extra[SQ_ITEM_POSITION] + L > d->belly_length_mm) {
        sq__err(err, err_sz,
                "[scale.%d] position_mm = %g mm: the scale (%g mm long) would end past "
                "belly.length_mm = %g mm",
                it->index, extra[SQ_ITEM_POSITION], L, d->belly_length_mm);
        return SQ_ERR_INPUT;
      }
    }
  }
  return SQ_OK;
}

static int cmp_items(const void *a, const void *b) {
  const sqRunItem *x = *(const sqRunItem *const *)a, *y = *(const sqRunItem *const *)b;
  int c = strcmp(y->section, x->section); /* scale before pillar */
  if (c) return c;
  if (x->index != y->index) return x->index < y->index ? -1 : 1;
  return x < y ? -1 : x > y; /* then as given */
}

int sq__run_items_ini(const sqRun *r, char **out, size_t *len, size_t *cap) {
  if (r->nitems == 0) return 1;
  const sqRunItem *order[SQ_RUN_MAX_ITEMS] = {NULL};
  for (int i = 0; i < r->nitems; i++) order[i] = &r->items[i];
  qsort(order, (size_t)r->nitems, sizeof order[0], cmp_items);
  for (int i = 0; i < r->nitems; i++) {
    const sqRunItem *it = order[i];
    char line[400];
    int n = 0;
    if (i == 0 || it->index != order[i - 1]->index || strcmp(it->section, order[i - 1]->section))
      n = snprintf(line, sizeof line, "\n[%s.%d]\n", it->section, it->index);
    const char *name, *unit;
    if (it->key) {
      name = sq__run_key_name(it->key);
      unit = sq__run_key_unit(it->key);
      n += snprintf(line + n, sizeof line - (size_t)n, "%s = %s%s%s\n", name, it->value,
                    *unit ? "    ; " : "", unit);
    } else {
      const ItemKey *ik = &item_keys[it->extra]; /* the table is in SQ_ITEM_* order */
      n += snprintf(line + n, sizeof line - (size_t)n, "%s = %s    ; %s\n", ik->name, it->value,
                    ik->unit);
    }
    if (*len + (size_t)n + 1 > *cap) {
      size_t c = 2 * (*len + (size_t)n + 1);
      char *o = realloc(*out, c);
      if (!o) return 0;
      *out = o;
      *cap = c;
    }
    memcpy(*out + *len, line, (size_t)n + 1);
    *len += (size_t)n;
  }
  return 1;
}
