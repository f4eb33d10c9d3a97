/*
 * io_table.c: the one reader of delimited text tables: base paths and
 * Tracker exports (io_path.c), measurement tables (analysis.c), the paper's
 * numbers (the examples/paper CSV files), and the CSV files squama writes, read
 * back by the CLI's figures.
 *
 * How it works.  The file is read in blocks; a line is assembled in a
 * buffer of max_line_bytes and handed on as soon as its newline arrives,
 * so memory is bounded by the longest line allowed and nothing past a bad
 * line is read: a line that does not fit, a NUL or control byte (binary
 * data), more rows than max_rows, more lines than 2 max_rows + 1024 (blank
 * lines and comments included) or more bytes than max_bytes end the scan
 * at once with FILE:LINE.  A UTF-8 byte-order mark at the start is skipped.
 * Blank lines and, optionally, '#' comments are skipped; every other line
 * is split at the delimiter into trimmed fields ("blanks": runs of spaces
 * and tabs).  With delimiter 0 each line's delimiter is guessed (a tab,
 * else ';', else ',', else blanks) until the row callback returns
 * SQ__TABLE_LOCK for a line (its header), whose delimiter then holds.
 */
#include "io_table.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

sqTableDef sq_default_table_def(void) {
  sqTableDef d;
  d.delimiter = 0;
  d.comments = 1;
  d.max_line_bytes = 4096;
  d.max_rows = 100000;
  d.max_bytes = 1LL << 30;
  return d;
}

static char guess_delimiter(const char *s) {
  return strchr(s, '\t') ? '\t' : strchr(s, ';') ? ';' : strchr(s, ',') ? ',' : ' ';
}

/* Split line in place into trimmed fields; returns the count (at most
 * cap; the rest of the line stays in the last field). */
static int split(char *line, char delim, char **f, int cap) {
  int n = 0;
  char *p = line;
  if (delim == ' ') {
    while (*p && n < cap) {
      while (*p == ' ' || *p == '\t') p++;
      if (!*p) break;
      f[n++] = p;
      while (*p && *p != ' ' && *p != '\t') p++;
      if (*p) *p++ = '\0';
    }
    return n;
  }
  f[n++] = p;
  for (; *p && n < cap; p++)
    if (*p == delim) {
      *p = '\0';
      f[n++] = p + 1;
    }
  for (int i = 0; i < n; i++) f[i] = sq__trim(f[i]);
  return n;
}

typedef struct {
  const sqTableDef *def;
  const char *path;
  char *line;
  char **fields;
  int fcap;
  char locked;
  long rows;
  int (*row)(void *, const sqTableLine *, char *, size_t);
  void *user;
} Scan;

/* One complete line (without its newline): skip, split and hand on.
 * Returns 0 go on, 1 stop, -1 error. */
static int take_line(Scan *sc, int lineno, size_t len, long long offset, int ended, char *err,
                     size_t err_sz) {
  char *s = sc->line;
  size_t raw = len;
  /* blank and comment lines count too, so an endless stream of them ends */
  long long max_lines =
      sc->def->max_rows > LLONG_MAX / 4 ? LLONG_MAX : 2LL * sc->def->max_rows + 1024;
  if ((long long)lineno > max_lines) {
    sq__err(err, err_sz, "%s:%d: more than %lld lines (twice the rows allowed, and 1024)", sc->path,
            lineno, max_lines);
    return -1;
  }
  s[len] = '\0';
  long bad = sq__control_char(s, len, 0);
  if (bad >= 0) {
    sq__err(err, err_sz, "%s:%d: control character 0x%02x: not a text table", sc->path, lineno,
            (unsigned char)s[bad]);
    return -1;
  }
  while (len > 0 && s[len - 1] == '\r') s[--len] = '\0';
  char *t = s; /* leading tabs stay: in a tab-separated file they are empty cells */
  while (*t == ' ') t++;
  int blank = 1;
  for (const char *p = t; *p && blank; p++) blank = *p == ' ' || *p == '\t';
  if (blank || (sc->def->comments && *t == '#')) return 0;
  if (++sc->rows > sc->def->max_rows + 1) { /* the header is one more line */
    sq__err(err, err_sz, "%s:%d: more than %ld rows", sc->path, lineno, sc->def->max_rows);
    return -1;
  }
  char delim = sc->def->delimiter ? sc->def->delimiter : sc->locked ? sc->locked : guess_delimiter(t);
  /* fields: at most one per delimiter, and one more */
  int need = 1;
  for (const char *p = t; *p; p++) need += *p == delim || (delim == ' ' && *p == '\t');
  if (need > sc->fcap) {
    char **nf = realloc(sc->fields, sizeof(char *) * (size_t)need);
    if (!nf) {
      sq__err(err, err_sz, "%s:%d: out of memory", sc->path, lineno);
      return -1;
    }
    sc->fields = nf;
    sc->fcap = need;
  }
  sqTableLine L = {lineno, split(t, delim, sc->fields, need), sc->fields, delim, offset, raw, ended};
  err[0] = '\0';
  int r = sc->row(sc->user, &L, err, err_sz);
  if (r == SQ__TABLE_LOCK) {
    sc->locked = delim;
    return 0;
  }
  return r;
}

sqStatus sq_table_scan(const char *path, const sqTableDef *def,
                       int (*row)(void *user, const sqTableLine *line, char *err, size_t err_sz),
                       void *user, char *err, size_t err_sz) {
  char scratch[8];
  if (!err || err_sz == 0) {
    err = scratch;
    err_sz = sizeof scratch;
  }
  sqTableDef d = def ? *def : sq_default_table_def();
  if (d.max_line_bytes < 16) d.max_line_bytes = 16;
  FILE *f = fopen(path, "rb");
  if (!f) {
    sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return SQ_ERR_IO;
  }
  Scan sc = {&d, path, malloc(d.max_line_bytes + 1), NULL, 0, 0, 0, row, user};
  enum { BLOCK = 65536 };
  unsigned char *blk = malloc(BLOCK);
  sqStatus st = SQ_OK;
  if (!sc.line || !blk) {
    st = SQ_ERR_NOMEM;
    goto done;
  }
  size_t len = 0;
  long long total = 0, start = 0; /* bytes read; where the current line starts */
  int lineno = 1, first = 1, r = 0;
  size_t got;
  while (r == 0 && (got = fread(blk, 1, BLOCK, f)) > 0) {
    size_t i = 0;
    if (first) {
      first = 0;
      if (got >= 3 && blk[0] == 0xEF && blk[1] == 0xBB && blk[2] == 0xBF) i = start = 3; /* UTF-8 BOM */
    }
    total += (long long)got;
    if (total > d.max_bytes) {
      sq__err(err, err_sz, "%s:%d: more than %lld bytes", path, lineno, d.max_bytes);
      st = SQ_ERR_INPUT;
      goto done;
    }
    for (; i < got && r == 0; i++) {
      unsigned char ch = blk[i];
      if (ch == '\n') {
        r = take_line(&sc, lineno, len, start, 1, err, err_sz);
        lineno++;
        len = 0;
        start = total - (long long)got + (long long)i + 1;
        continue;
      }
      if (ch == 0) {
        sq__err(err, err_sz, "%s:%d: binary data (a NUL byte): not a text table", path, lineno);
        st = SQ_ERR_INPUT;
        goto done;
      }
      if (len >= d.max_line_bytes) {
        sq__err(err, err_sz, "%s:%d: line is longer than %zu characters", path, lineno,
                d.max_line_bytes);
        st = SQ_ERR_INPUT;
        goto done;
      }
      sc.line[len++] = (char)ch;
    }
  }
  if (r == 0 && ferror(f)) {
    sq__err(err, err_sz, "%s: read error: %s", path, strerror(errno));
    st = SQ_ERR_IO;
    goto done;
  }
  if (r == 0 && len > 0) r = take_line(&sc, lineno, len, start, 0, err, err_sz); /* no final newline */
  if (r < 0) st = SQ_ERR_INPUT;
done:
  fclose(f);
  free(sc.line);
  free(sc.fields);
  free(blk);
  return st;
}

/* --- a whole table in memory ------------------------------------------ */

struct sqTable {
  char *path;
  int ncol, nrow, cap;   /* rows after the header */
  char **names;          /* ncol */
  char **cell;           /* nrow x ncol */
  int *line;             /* nrow file lines */
};

typedef struct {
  sqTable *t;
} ReadCtx;

static char *dup_text(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

static int read_row(void *user, const sqTableLine *L, char *err, size_t err_sz) {
  sqTable *t = ((ReadCtx *)user)->t;
  if (!t->names) {
    t->names = calloc((size_t)L->count, sizeof(char *));
    if (!t->names) goto nomem;
    t->ncol = L->count;
    for (int i = 0; i < L->count; i++)
      if (!(t->names[i] = dup_text(L->field[i]))) goto nomem;
    return SQ__TABLE_LOCK;
  }
  if (L->count != t->ncol) {
    sq__err(err, err_sz, "%s:%d: %d fields, the header has %d", t->path, L->line, L->count, t->ncol);
    return -1;
  }
  if (t->nrow == t->cap) {
    int cap = t->cap ? 2 * t->cap : 64;
    char **c = realloc(t->cell, sizeof(char *) * (size_t)cap * (size_t)t->ncol);
    if (!c) goto nomem;
    t->cell = c;
    int *l = realloc(t->line, sizeof(int) * (size_t)cap);
    if (!l) goto nomem;
    t->line = l;
    t->cap = cap;
  }
  for (int i = 0; i < t->ncol; i++) {
    char *v = dup_text(L->field[i]);
    if (!v) {
      for (int k = 0; k < i; k++) free(t->cell[(size_t)t->nrow * (size_t)t->ncol + (size_t)k]);
      goto nomem;
    }
    t->cell[(size_t)t->nrow * (size_t)t->ncol + (size_t)i] = v;
  }
  t->line[t->nrow++] = L->line;
  return 0;
nomem:
  sq__err(err, err_sz, "%s:%d: out of memory", t->path, L->line);
  return -1;
}

void sq_table_free(sqTable *t) {
  if (!t) return;
  if (t->names)
    for (int i = 0; i < t->ncol; i++) free(t->names[i]);
  if (t->cell)
    for (size_t i = 0; i < (size_t)t->nrow * (size_t)t->ncol; i++) free(t->cell[i]);
  free(t->names);
  free(t->cell);
  free(t->line);
  free(t->path);
  free(t);
}

sqStatus sq_table_read(const char *path, const sqTableDef *def, sqTable **out, char *err,
                       size_t err_sz) {
  *out = NULL;
  sqTable *t = calloc(1, sizeof *t);
  if (!t || !(t->path = dup_text(path))) {
    free(t);
    return SQ_ERR_NOMEM;
  }
  ReadCtx c = {t};
  sqStatus st = sq_table_scan(path, def, read_row, &c, err, err_sz);
  if (st == SQ_OK && !t->names) {
    sq__err(err, err_sz, "%s: no header line (an empty file, or only comments)", path);
    st = SQ_ERR_INPUT;
  }
  if (st != SQ_OK) {
    sq_table_free(t);
    return st;
  }
  *out = t;
  return SQ_OK;
}

int sq_table_rows(const sqTable *t) { return t->nrow; }
int sq_table_columns(const sqTable *t) { return t->ncol; }

int sq_table_column(const sqTable *t, const char *name) {
  for (int c = 0; c < t->ncol; c++)
    if (strcmp(t->names[c], name) == 0) return c;
  return -1;
}

const char *sq_table_name(const sqTable *t, int col) {
  return col >= 0 && col < t->ncol ? t->names[col] : "";
}

const char *sq_table_text(const sqTable *t, int row, int col) {
  if (row < 0 || row >= t->nrow || col < 0 || col >= t->ncol) return "";
  return t->cell[(size_t)row * (size_t)t->ncol + (size_t)col];
}

double sq_table_value(const sqTable *t, int row, int col) {
  double v;
  return sq_parse_number(sq_table_text(t, row, col), &v) ? v : NAN;
}

int sq_table_line(const sqTable *t, int row) {
  return row >= 0 && row < t->nrow ? t->line[row] : 0;
}

sqStatus sq_table_check_numbers(const sqTable *t, const int *cols, int n, char *err,
                               size_t err_sz) {
  for (int r = 0; r < t->nrow; r++)
    for (int i = 0; i < n; i++) {
      const char *v = sq_table_text(t, r, cols[i]);
      char *end;
      if (!*v) continue; /* empty: no value (NaN) */
      strtod(v, &end);   /* any number, also one past double's range, or inf and nan, */
      if (end != v && *end == '\0' && !sq__hex_number(v)) continue; /* but decimal */
      sq__err(err, err_sz, "%s:%d: %s: '%.40s' is not a number", t->path, t->line[r],
              sq_table_name(t, cols[i]), v);
      return SQ_ERR_INPUT;
    }
  return SQ_OK;
}

sqStatus sq_table_require(const sqTable *t, const char *const *names, int *cols, int n, char *err,
                          size_t err_sz) {
  for (int i = 0; i < n; i++) {
    cols[i] = sq_table_column(t, names[i]);
    if (cols[i] < 0) {
      sq__err(err, err_sz, "%s: no column '%s' (is it a file squama wrote?)", t->path, names[i]);
      return SQ_ERR_INPUT;
    }
  }
  return SQ_OK;
}
