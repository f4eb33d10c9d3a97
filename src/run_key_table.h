/*
 * run_key_table.h: the table of run-file keys (run_key_table.c), read by
 * run_keys.c: each key's section, name, type, field, range, unit, meaning,
 * choices and kinds.
 */
#ifndef SQUAMA_RUN_KEY_TABLE_H
#define SQUAMA_RUN_KEY_TABLE_H

#include "runcfg.h"

#include <stddef.h>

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

extern const Key sq__run_keys[];
extern const int sq__run_nkeys;
extern const char *const sq__run_kinds[]; /* the kinds' names, by SQ_KIND_*, NULL-ended */

#endif
