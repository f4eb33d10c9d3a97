#define _POSIX_C_SOURCE 200809L
/*
 * run_file.c: reading a run file (INI, through libinih).
 *
 * run.kind must be the first key: it selects the kind's keys and defaults.
 * Every later key must exist, belong to that kind and be given once; a
 * [provenance] section (the record at the top of a run.ini squama wrote) is
 * not input, and in such a file keys of other kinds (older versions wrote
 * them all) are passed over.  An extra section ([sweep], [fit]) goes to its
 * handler.  Messages name FILE:LINE: section.key.
 */
#include "runcfg.h"

#include <errno.h>
#include <ini.h>
#include <sys/stat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  sqRun *run;
  const char *path;
  char *seen;        /* per key of the table */
  int seen_kind, any_key, from_squama;
  char *err;
  size_t err_sz;
  int failed;
  int line;          /* updated by the reader */
  FILE *f;
  const char *extra;
  sqExtraKeyFn fn;
  void *fn_user;
} LoadCtx;

/* A line reader that counts lines, so messages name the line at fault;
 * it also refuses lines longer than the buffer. */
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

/* Record the first error, at the current line; stops the parse. */
static int fail(LoadCtx *c, const char *msg) {
  sq__err(c->err, c->err_sz, "%s:%d: %s", c->path, c->line, msg);
  c->failed = 1;
  return 0;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  LoadCtx *c = user;
  if (c->failed) return 0;
  if (strcmp(section, "provenance") == 0) {
    c->from_squama = 1;
    return 1;
  }
  int is_kind = strcmp(section, "run") == 0 && strcmp(name, "kind") == 0;
  if (!c->seen_kind && !is_kind)
    return fail(c, "run.kind must be the first key of the file: it selects the keys and their "
                   "defaults");
  char msg[512] = "";
  if (c->extra && c->fn && strcmp(section, c->extra) == 0) {
    if (c->fn(c->fn_user, c->run, name, value, msg, sizeof msg) != SQ_OK) {
      sq__err(c->err, c->err_sz, "%s:%d: %s.%s: %s", c->path, c->line, section, name, msg);
      c->failed = 1;
      return 0;
    }
    return 1;
  }
  const void *k = sq__run_key_lookup(section, name, c->run->p.kind, msg, sizeof msg);
  if (!k) {
    /* a run.ini of an earlier version lists every kind's keys */
    if (c->from_squama && strstr(msg, ": not a key of kind ")) return 1;
    return fail(c, msg);
  }
  int idx = sq__run_key_index(k);
  if (c->seen[idx]) {
    snprintf(msg, sizeof msg, "%s.%s: given twice", section, name);
    return fail(c, msg);
  }
  c->seen[idx] = 1;
  if (is_kind) {
    int kind = sq__kind_index(value);
    if (kind < 0) {
      snprintf(msg, sizeof msg, "run.kind: '%.80s' is not one of engagement, glass_arm, load_cell, belly",
               value);
      return fail(c, msg);
    }
    sq__run_defaults(&c->run->p, kind);
    c->seen_kind = 1;
    return 1;
  }
  if (sq__run_key_set(c->run, k, value, msg, sizeof msg) != SQ_OK) return fail(c, msg);
  return 1;
}

static int was_seen(const LoadCtx *c, const char *full) {
  char section[64];
  const char *dot = strchr(full, '.');
  if (!dot || (size_t)(dot - full) >= sizeof section) return 0;
  memcpy(section, full, (size_t)(dot - full));
  section[dot - full] = '\0';
  const void *k = sq__run_key_lookup(section, dot + 1, c->run->p.kind, NULL, 0);
  return k && c->seen[sq__run_key_index(k)];
}

/* The file's first NUL byte, by line, or 0 if none; -1 if it is empty. */
static int nul_line(FILE *f) {
  int ch, line = 1, any = 0;
  while ((ch = fgetc(f)) != EOF) {
    any = 1;
    if (ch == '\n') line++;
    if (ch == 0) return line;
  }
  rewind(f);
  return any ? 0 : -1;
}

sqStatus sq_run_load(const char *path, sqRun **out, char *err, size_t err_sz) {
  return sq_run_load_with(path, out, NULL, NULL, NULL, err, err_sz);
}

sqStatus sq_run_load_with(const char *path, sqRun **out, const char *extra, sqExtraKeyFn fn,
                          void *user, char *err, size_t err_sz) {
  *out = NULL;
  char dir[1024] = ".";
  const char *slash = strrchr(path, '/');
  if (slash) {
    size_t n = (size_t)(slash - path);
    if (n >= sizeof dir) n = sizeof dir - 1;
    memcpy(dir, path, n);
    dir[n] = '\0';
  }
  sqRun *run;
  sqStatus st = sq_run_new("engagement", dir, &run, err, err_sz);
  if (st != SQ_OK) return st;
  LoadCtx c;
  memset(&c, 0, sizeof c);
  c.run = run;
  c.path = path;
  c.err = err;
  c.err_sz = err_sz;
  c.extra = extra;
  c.fn = fn;
  c.fn_user = user;
  c.seen = calloc((size_t)sq__run_key_count(), 1);
  c.f = fopen(path, "r");
  if (!c.seen || !c.f) {
    if (!c.f) sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    st = c.seen ? SQ_ERR_IO : SQ_ERR_NOMEM;
    goto done;
  }
  struct stat sb;
  if (fstat(fileno(c.f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
    sq__err(err, err_sz, "%s: is a folder, not a run file", path);
    st = SQ_ERR_INPUT;
    goto done;
  }
  int nl = nul_line(c.f);
  if (nl > 0) {
    sq__err(err, err_sz, "%s:%d: the file holds a NUL byte: not a text run file", path, nl);
    st = SQ_ERR_INPUT;
    goto done;
  }
  if (nl < 0) {
    sq__err(err, err_sz, "%s:1: the file is empty: a run file needs at least run.kind", path);
    st = SQ_ERR_INPUT;
    goto done;
  }
  int r = ini_parse_stream(reader, &c, handler, &c);
  st = SQ_ERR_INPUT;
  if (c.failed) goto done;
  if (r != 0) {
    sq__err(err, err_sz, "%s:%d: not an INI line (expected [section] or key = value)", path,
            r > 0 ? r : c.line);
    goto done;
  }
  for (int i = 0; sq__run_required(run->p.kind, i); i++) {
    const char *key = sq__run_required(run->p.kind, i);
    if (!was_seen(&c, key)) {
      sq__err(err, err_sz, "%s: %s: missing; a run file of kind %s must give it", path, key,
              sq__kind_name(run->p.kind));
      goto done;
    }
  }
  char msg[512];
  if (sq_run_validate(run, msg, sizeof msg) != SQ_OK) {
    sq__err(err, err_sz, "%s: %s", path, msg);
    goto done;
  }
  st = SQ_OK;
done:
  if (c.f) fclose(c.f);
  free(c.seen);
  if (st != SQ_OK)
    sq_run_free(run);
  else
    *out = run;
  return st;
}
