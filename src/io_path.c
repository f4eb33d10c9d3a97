/*
 * io_path.c: base paths from text tables, including exports of the
 * Tracker video-analysis tool, read through the one table reader.
 *
 * Accepted layout: blank lines and lines starting with '#' are skipped; an
 * optional track-name line (Tracker writes e.g. "mass A"); a header line
 * naming the columns, which must include t, x and y (names may carry a
 * unit: "t_s", "x (mm)"); then one row per frame.  The delimiter is taken
 * from the header: a tab if it has one, else ';', else ',', else blanks.
 * With a tab, ';' or blank delimiter a ',' inside a number is a decimal
 * comma (locales that write 0,125).  Tracker leaves a cell empty where a
 * point was not marked: such rows are skipped.  Times must increase.
 */
#include "io_table.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LINE 65536
#define MAX_ROWS 10000000L

/* Column name -> 't', 'x', 'y' or 0: "t", "t_s", "t (s)", "T". */
static char col_kind(const char *name) {
  char c = (char)tolower((unsigned char)name[0]);
  if (c != 't' && c != 'x' && c != 'y') return 0;
  char n = name[1];
  if (n == '\0' || n == '_' || n == ' ' || n == '(' || n == '[') return c;
  return 0;
}

typedef struct {
  const char *path;
  double tu, lu;
  int have_header, it, ix, iy, ncols, skipped, name_line;
  char name_text[64];
  int last_line;
  long n, cap;
  double *blk; /* t[cap], x[cap], y[cap] in one block */
} PathCtx;

static int grow(PathCtx *c) {
  long cap = c->cap ? 2 * c->cap : 256;
  double *b = realloc(c->blk, sizeof(double) * 3 * (size_t)cap);
  if (!b) return -1;
  /* move y, then x, to their places in the larger block */
  memmove(b + 2 * cap, b + 2 * c->cap, sizeof(double) * (size_t)c->n);
  memmove(b + cap, b + c->cap, sizeof(double) * (size_t)c->n);
  c->blk = b;
  c->cap = cap;
  return 0;
}

static int path_row(void *user, const sqTableLine *L, char *err, size_t err_sz) {
  PathCtx *c = user;
  c->last_line = L->line;
  if (!c->have_header) {
    c->it = c->ix = c->iy = -1;
    for (int i = 0; i < L->count; i++) {
      char k = col_kind(L->field[i]);
      if (k == 't' && c->it < 0) c->it = i;
      if (k == 'x' && c->ix < 0) c->ix = i;
      if (k == 'y' && c->iy < 0) c->iy = i;
    }
    if (c->it >= 0 && c->ix >= 0 && c->iy >= 0) {
      c->have_header = 1;
      c->ncols = L->count;
      return SQ__TABLE_LOCK;
    }
    double v;
    /* a track-name line (Tracker) may come first; numbers may not */
    if (!c->name_line && L->count > 0 && !sq_parse_number(L->field[0], &v)) {
      c->name_line = L->line;
      size_t k = 0;
      for (int i = 0; i < L->count && k + 2 < sizeof c->name_text; i++)
        k += (size_t)snprintf(c->name_text + k, sizeof c->name_text - k, "%s%s", i ? " " : "",
                              L->field[i]);
      return 0;
    }
    char got[64] = "", note[160] = "";
    size_t k = 0;
    for (int i = 0; i < L->count && k + 2 < sizeof got; i++)
      k += (size_t)snprintf(got + k, sizeof got - k, "%s%s", i ? " " : "", L->field[i]);
    if (c->name_line)
      snprintf(note, sizeof note, "; line %d ('%.40s') was read as a track name", c->name_line,
               c->name_text);
    sq__err(err, err_sz,
            "%s:%d: expected a header naming the columns t, x and y (e.g. 't x y' or Tracker's "
            "'t<TAB>x<TAB>y'), got '%.60s'%s",
            c->path, L->line, got, note);
    return -1;
  }
  int need = c->it > c->ix ? c->it : c->ix;
  if (c->iy > need) need = c->iy;
  if (L->count <= need) {
    sq__err(err, err_sz, "%s:%d: %d fields, the header has %d (wrong delimiter?)", c->path, L->line,
            L->count, c->ncols);
    return -1;
  }
  double v[3];
  int idx[3] = {c->it, c->ix, c->iy};
  for (int k = 0; k < 3; k++) {
    char *tok = L->field[idx[k]];
    if (!*tok) {
      c->skipped++; /* an unmarked frame */
      return 0;
    }
    if (L->delimiter != ',')
      for (char *p = tok; *p; p++)
        if (*p == ',') *p = '.';
    if (!sq_parse_number(tok, &v[k])) {
      sq__err(err, err_sz, "%s:%d: column %d ('%c'): '%.40s' is not a finite number", c->path,
              L->line, idx[k] + 1, "txy"[k], tok);
      return -1;
    }
  }
  double *t = c->blk;
  if (c->n > 0 && !(v[0] * c->tu > t[c->n - 1])) {
    sq__err(err, err_sz, "%s:%d: time %g does not increase (previous row had %g)", c->path, L->line,
            v[0], t[c->n - 1] / c->tu);
    return -1;
  }
  if (c->n == c->cap && grow(c) != 0) {
    sq__err(err, err_sz, "%s:%d: out of memory", c->path, L->line);
    return -1;
  }
  c->blk[c->n] = v[0] * c->tu;
  c->blk[c->cap + c->n] = v[1] * c->lu;
  c->blk[2 * c->cap + c->n] = v[2] * c->lu;
  c->n++;
  return 0;
}

sqStatus sq_path_read(const char *path, double tu, double lu, int *count, double **t_out,
                      double **x_out, double **y_out, char *err, size_t err_sz) {
  *count = 0;
  *t_out = *x_out = *y_out = NULL;
  if (!(tu > 0.0) || !(lu > 0.0) || !isfinite(tu) || !isfinite(lu)) {
    sq__err(err, err_sz, "%s: time and length units must be positive", path);
    return SQ_ERR_INPUT;
  }
  PathCtx c;
  memset(&c, 0, sizeof c);
  c.path = path;
  c.tu = tu;
  c.lu = lu;
  sqTableDef d = sq_default_table_def();
  d.max_line_bytes = MAX_LINE;
  d.max_rows = MAX_ROWS;
  d.max_bytes = 1LL << 34;
  sqStatus st = sq_table_scan(path, &d, path_row, &c, err, err_sz);
  if (st == SQ_OK && !c.have_header) {
    sq__err(err, err_sz, "%s:%d: no header naming the columns t, x and y", path,
            c.last_line > 0 ? c.last_line : 1);
    st = SQ_ERR_INPUT;
  }
  if (st == SQ_OK && c.n < 2) {
    sq__err(err, err_sz, "%s:%d: a path needs at least 2 rows with t, x and y, found %ld%s", path,
            c.last_line, c.n, c.skipped ? " (rows with empty cells are skipped)" : "");
    st = SQ_ERR_INPUT;
  }
  if (st != SQ_OK) {
    free(c.blk);
    return st;
  }
  /* pack t, x, y next to each other, relative to the first row */
  double *t = c.blk, *x = c.blk + c.n, *y = c.blk + 2 * c.n;
  memmove(x, c.blk + c.cap, sizeof(double) * (size_t)c.n);
  memmove(y, c.blk + 2 * c.cap, sizeof(double) * (size_t)c.n);
  for (long i = c.n - 1; i >= 0; i--) {
    t[i] -= t[0];
    x[i] -= x[0];
    y[i] -= y[0];
  }
  *count = (int)c.n;
  *t_out = t;
  *x_out = x;
  *y_out = y;
  return SQ_OK;
}
