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
  int continued;     /* the line read starts with white space: it continues a value */
  const char *text;  /* the whole file */
  size_t len, pos;
  const char *extra;
  sqExtraKeyFn fn;
  void *fn_user;
  char *pend_name, *pend_value; /* a key of the extra section, until its continuation lines are in */
  int pend_line;
} LoadCtx;

/* A line reader over the file's text that counts lines, so messages name
 * the line at fault; it also refuses lines longer than libinih's buffer. */
static char *reader(char *str, int num, void *stream) {
  LoadCtx *c = stream;
  if (c->pos >= c->len || c->failed) return NULL;
  const char *p = c->text + c->pos, *nl = memchr(p, '\n', c->len - c->pos);
  size_t n = nl ? (size_t)(nl - p) + 1 : c->len - c->pos;
  c->line++;
  if (n > (size_t)num - 1) {
    sq__err(c->err, c->err_sz, "%s:%d: line is longer than %d characters", c->path, c->line,
            num - 2);
    c->failed = 1;
    return NULL;
  }
  long bad = sq__control_char(p, n, 1);
  if (bad >= 0) {
    sq__err(c->err, c->err_sz, "%s:%d: control character 0x%02x at column %ld: not a text run file",
            c->path, c->line, (unsigned char)p[bad], bad + 1);
    c->failed = 1;
    return NULL;
  }
  memcpy(str, p, n);
  str[n] = '\0';
  c->pos += n;
  c->continued = 0;
  if (str[0] == ' ' || str[0] == '\t')
    for (const char *q = str; *q && !c->continued; q++) c->continued = !strchr(" \t\r\n", *q);
  return str;
}

static char *dup_text(const char *s, size_t extra) {
  size_t n = strlen(s);
  char *d = malloc(n + extra + 1);
  if (d) memcpy(d, s, n + 1);
  return d;
}

/* Give the pending key of the extra section to its handler. */
static int flush_pending(LoadCtx *c) {
  if (!c->pend_name) return 1;
  char msg[512] = "";
  sqStatus st = c->fn(c->fn_user, c->run, c->pend_name, c->pend_value, msg, sizeof msg);
  if (st != SQ_OK && !c->failed) {
    sq__err(c->err, c->err_sz, "%s:%d: %s.%s: %s", c->path, c->pend_line, c->extra, c->pend_name,
            msg);
    c->failed = 1;
  }
  free(c->pend_name);
  free(c->pend_value);
  c->pend_name = c->pend_value = NULL;
  return !c->failed;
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
  if (strcmp(section, "provenance") == 0) { /* a record, not input (command = may go on for lines) */
    c->from_squama = 1;
    return 1;
  }
  if (c->continued) { /* libinih's multi-line value: a line indented under a key */
    if (c->pend_name && strcmp(name, c->pend_name) == 0) {
      char *v = realloc(c->pend_value, strlen(c->pend_value) + strlen(value) + 2);
      if (!v) return fail(c, "out of memory");
      strcat(strcat(v, " "), value);
      c->pend_value = v;
      return 1;
    }
    char msg[300];
    snprintf(msg, sizeof msg,
             "this line starts with white space, so it would go on with the value of %.60s.%.60s "
             "on the line before (only lists in [sweep] and [fit] may): remove the indent",
             section, name);
    return fail(c, msg);
  }
  if (!flush_pending(c)) return 0;
  int is_kind = strcmp(section, "run") == 0 && strcmp(name, "kind") == 0;
  if (!c->seen_kind && !is_kind && section[0] == '\0') {
    char msg[300];
    snprintf(msg, sizeof msg,
             "%.60s: a key before any section header: a run file starts with [run] and "
             "kind = ... (docs/run-files.md)",
             name);
    return fail(c, msg);
  }
  if (!c->seen_kind && !is_kind)
    return fail(c, "run.kind must be the first key of the file: it selects the keys and their "
                   "defaults");
  char msg[512] = "";
  if (c->extra && c->fn && strcmp(section, c->extra) == 0) { /* handled once its lines are in */
    c->pend_name = dup_text(name, 0);
    c->pend_value = dup_text(value, 0);
    c->pend_line = c->line;
    if (!c->pend_name || !c->pend_value) return fail(c, "out of memory");
    return 1;
  }
  char isec[8];
  int iidx;
  if (sq__run_item_section(section, isec, sizeof isec, &iidx)) { /* [scale.N], [pillar.N] */
    if (sq__run_item_set(c->run, isec, iidx, name, value, 0, msg, sizeof msg) != SQ_OK)
      return fail(c, msg);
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
  if (sq__run_params_set(&c->run->p, k, value, msg, sizeof msg) != SQ_OK) return fail(c, msg);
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

/* The whole file into *text (NUL-terminated), at most SQ_RUN_FILE_MAX_BYTES
 * (an endless input, /dev/zero or a pipe that never ends, is refused as
 * soon as it passes that), with no NUL byte. */
static sqStatus read_whole(const char *path, char **text, size_t *len, char *err, size_t err_sz) {
  *text = NULL;
  FILE *f = fopen(path, "rb");
  if (!f) {
    sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return SQ_ERR_IO;
  }
  struct stat sb;
  if (fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
    fclose(f);
    sq__err(err, err_sz, "%s: is a folder, not a run file", path);
    return SQ_ERR_INPUT;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap + 1);
  sqStatus st = SQ_OK;
  while (buf) {
    if (n == cap) {
      if (cap > SQ_RUN_FILE_MAX_BYTES) {
        sq__err(err, err_sz, "%s: more than %d bytes: not a run file", path, SQ_RUN_FILE_MAX_BYTES);
        st = SQ_ERR_INPUT;
        break;
      }
      char *b = realloc(buf, 2 * cap + 1);
      if (!b) break;
      buf = b;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    const char *nul = memchr(buf + n, '\0', got);
    if (nul) {
      int line = 1;
      for (const char *q = buf; q < nul; q++) line += *q == '\n';
      sq__err(err, err_sz, "%s:%d: the file holds a NUL byte: not a text run file", path, line);
      st = SQ_ERR_INPUT;
      break;
    }
    n += got;
    if (got == 0) break;
  }
  if (!buf) st = SQ_ERR_NOMEM;
  if (st == SQ_OK && ferror(f)) {
    sq__err(err, err_sz, "%s: read error: %s", path, strerror(errno));
    st = SQ_ERR_IO;
  }
  if (st == SQ_OK && n > SQ_RUN_FILE_MAX_BYTES) {
    sq__err(err, err_sz, "%s: more than %d bytes: not a run file", path, SQ_RUN_FILE_MAX_BYTES);
    st = SQ_ERR_INPUT;
  }
  fclose(f);
  if (st != SQ_OK) {
    free(buf);
    return st;
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return SQ_OK;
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
  char *text = NULL;
  if (!c.seen) {
    st = SQ_ERR_NOMEM;
    goto done;
  }
  if ((st = read_whole(path, &text, &c.len, err, err_sz)) != SQ_OK) goto done;
  c.text = text;
  if (c.len == 0) {
    sq__err(err, err_sz, "%s:1: the file is empty: a run file needs at least run.kind", path);
    st = SQ_ERR_INPUT;
    goto done;
  }
  int r = ini_parse_stream(reader, &c, handler, &c);
  if (!c.failed) flush_pending(&c);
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
  free(c.pend_name);
  free(c.pend_value);
  free(text);
  free(c.seen);
  if (st != SQ_OK)
    sq_run_free(run);
  else
    *out = run;
  return st;
}
