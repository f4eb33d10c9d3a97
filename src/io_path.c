/*
 * io_path.c: base paths from text tables, including exports of the
 * Tracker video-analysis tool, read through the one table reader.
 *
 * Accepted layout: blank lines and lines starting with '#' are skipped; an
 * optional track-name line (Tracker writes e.g. "mass A"); a header line
 * naming the columns, which must include t, x and y (names may carry a
 * unit: "t_s", "x (mm)", "t [ms]"); then one row per frame.  The delimiter
 * is taken from the header: a tab if it has one, else ';', else ',', else
 * blanks.  With a tab, ';' or blank delimiter a ',' inside a number is a
 * decimal comma (locales that write 0,125).
 *
 * Units: the caller's time and length units apply; 0 means "the header's"
 * (s and mm if it names none).  A header unit that contradicts the
 * caller's is an error naming both.
 *
 * What a video export gets wrong, and what is said about it:
 * - decimal commas in a comma-separated file (more fields than the header
 *   names) and a separator mix-up (a row without the header's separator
 *   but with another) are errors that say so;
 * - Tracker leaves a cell empty where a point was not marked: such rows
 *   are skipped and counted;
 * - a row repeating the previous one exactly (a duplicated frame) is
 *   dropped and counted; the same time at another position is an error;
 * - in a uniformly sampled table, a step of 1.5 frame intervals or more is
 *   counted as missing frames.
 * The counts go to the caller in sqPathInfo: the library prints nothing.
 */
#include "io_table.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LINE 65536
#define MAX_ROWS 10000000L

/* A column name's unit: "t (ms)" -> "ms", "x_mm" -> "mm", "t" -> "".
 * name[0] is the column's letter. */
static void col_unit(const char *name, char *unit, size_t n) {
  const char *p = name + 1;
  while (*p == ' ') p++;
  unit[0] = '\0';
  if (*p == '_') {
    snprintf(unit, n, "%s", p + 1);
  } else if (*p == '(' || *p == '[') {
    char close = *p == '(' ? ')' : ']';
    const char *e = strchr(p + 1, close);
    size_t len = e ? (size_t)(e - p - 1) : strlen(p + 1);
    snprintf(unit, n, "%.*s", (int)len, p + 1);
  }
  char *u = sq__trim(unit);
  memmove(unit, u, strlen(u) + 1);
}

/* Column name -> 't', 'x', 'y' or 0: "t", "t_s", "t (s)", "T". */
static char col_kind(const char *name) {
  char c = (char)tolower((unsigned char)name[0]);
  if (c != 't' && c != 'x' && c != 'y') return 0;
  char n = name[1];
  if (n == '\0' || n == '_' || n == ' ' || n == '(' || n == '[') return c;
  return 0;
}

typedef struct {
  const char *name;
  double factor; /* s or mm per unit */
} Unit;

static const Unit time_units[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"\xc2\xb5s", 1e-6},
                                  {"min", 60.0}, {NULL, 0}};
static const Unit length_units[] = {{"m", 1000.0}, {"cm", 10.0}, {"mm", 1.0}, {"um", 1e-3},
                                    {"\xc2\xb5m", 1e-3}, {NULL, 0}};

static double unit_factor(const Unit *u, const char *name) {
  for (; u->name; u++)
    if (strcmp(u->name, name) == 0) return u->factor;
  return 0.0;
}

static const char *delim_name(char d) {
  return d == '\t' ? "tab" : d == ';' ? "semicolon" : d == ',' ? "comma" : "blank";
}

typedef struct {
  const char *path;
  double tu, lu;       /* the caller's units; 0 = from the header */
  int have_header, it, ix, iy, ncols, name_line;
  char name_text[64], header_text[80];
  char delim;
  int last_line;
  long n, cap;
  double *blk;         /* t[cap], x[cap], y[cap] in one block */
  int *lines;          /* the file line of each row */
  int *skips;          /* the rows skipped (empty cells) just before each row */
  int pending_skips;
  sqPathInfo info;
} PathCtx;

static int grow(PathCtx *c) {
  long cap = c->cap ? 2 * c->cap : 256;
  double *b = realloc(c->blk, sizeof(double) * 3 * (size_t)cap);
  if (!b) return -1;
  /* move y, then x, to their places in the larger block */
  memmove(b + 2 * cap, b + 2 * c->cap, sizeof(double) * (size_t)c->n);
  memmove(b + cap, b + c->cap, sizeof(double) * (size_t)c->n);
  c->blk = b;
  int *l = realloc(c->lines, sizeof(int) * (size_t)cap);
  if (!l) return -1;
  c->lines = l;
  l = realloc(c->skips, sizeof(int) * (size_t)cap);
  if (!l) return -1;
  c->skips = l;
  c->cap = cap;
  return 0;
}

/* The header's units against the caller's; fills c->tu, c->lu and info. */
static int header_units(PathCtx *c, const sqTableLine *L, char *err, size_t err_sz) {
  char tu[16], xu[16], yu[16];
  col_unit(L->field[c->it], tu, sizeof tu);
  col_unit(L->field[c->ix], xu, sizeof xu);
  col_unit(L->field[c->iy], yu, sizeof yu);
  if (*xu && *yu && strcmp(xu, yu) != 0) {
    sq__err(err, err_sz, "%s:%d: the header gives x in %s but y in %s: give both in one unit",
            c->path, L->line, xu, yu);
    return -1;
  }
  const char *lu = *xu ? xu : yu;
  const char *lname = *xu ? L->field[c->ix] : L->field[c->iy];
  struct {
    const char *unit, *col, *what, *key, *known, *base;
    const Unit *table;
    double *given;
    double *applied;
    char *out;
    int *from_header;
  } q[2] = {{tu, L->field[c->it], "time", "path.time_unit_s", "s, ms, us, min", "s", time_units,
             &c->tu, &c->info.time_unit_s, c->info.time_unit, &c->info.time_unit_from_header},
            {lu, lname, "length", "path.length_unit_mm", "m, cm, mm, um", "mm", length_units,
             &c->lu, &c->info.length_unit_mm, c->info.length_unit,
             &c->info.length_unit_from_header}};
  for (int k = 0; k < 2; k++) {
    double f = *q[k].unit ? unit_factor(q[k].table, q[k].unit) : 0.0;
    snprintf(q[k].out, sizeof c->info.time_unit, "%s", q[k].unit);
    if (*q[k].given > 0.0) { /* the caller's unit; a header naming another is an error */
      if (f > 0.0 && fabs(f - *q[k].given) > 1e-9 * f) {
        sq__err(err, err_sz,
                "%s:%d: the header's '%s' gives the %s in %s (%g %s per unit), but %s = %g says "
                "%g %s: remove %s (the header's unit then applies) or make them agree",
                c->path, L->line, q[k].col, q[k].what, q[k].unit, f, q[k].base, q[k].key,
                *q[k].given, *q[k].given, q[k].base, q[k].key);
        return -1;
      }
      *q[k].applied = *q[k].given;
    } else if (*q[k].unit) { /* the header's unit */
      if (!(f > 0.0)) {
        sq__err(err, err_sz,
                "%s:%d: column '%s': unknown %s unit '%s' (known: %s); give the unit as %s",
                c->path, L->line, q[k].col, q[k].what, q[k].unit, q[k].known, q[k].key);
        return -1;
      }
      *q[k].applied = *q[k].given = f;
      *q[k].from_header = 1;
    } else { /* none anywhere: s and mm */
      *q[k].applied = *q[k].given = 1.0;
    }
  }
  return 0;
}

/* A row with fewer fields than the header: name a separator mix-up. */
static void short_row(const PathCtx *c, const sqTableLine *L, char *err, size_t err_sz) {
  static const char others[] = {'\t', ';', ',', ' '};
  char used = 0;
  for (int i = 0; i < L->count && !used; i++)
    for (int k = 0; k < 4 && !used; k++)
      if (others[k] != L->delimiter && strchr(L->field[i], others[k])) used = others[k];
  if (used && L->count < 3)
    sq__err(err, err_sz,
            "%s:%d: %d field%s where the header has %d: the header is %s-separated but this row "
            "is %s-separated (a separator mix-up); use one separator throughout",
            c->path, L->line, L->count, L->count == 1 ? "" : "s", c->ncols,
            delim_name(L->delimiter), delim_name(used));
  else
    sq__err(err, err_sz, "%s:%d: %d fields, the header has %d (wrong delimiter?)", c->path,
            L->line, L->count, c->ncols);
}

static int path_row(void *user, const sqTableLine *L, char *err, size_t err_sz) {
  PathCtx *c = user;
  c->last_line = L->line;
  if (!c->have_header) {
    /* blank-separated: "x (mm)" is one column name, split at its blank */
    char *merged[64];
    sqTableLine H = *L;
    if (L->delimiter == ' ' && L->count <= 64) {
      int m = 0;
      for (int i = 0; i < L->count; i++) {
        char *f = L->field[i];
        if (m > 0 && (f[0] == '(' || f[0] == '[')) {
          char *prev = merged[m - 1];
          prev[strlen(prev)] = ' '; /* the blank the splitter cut: only blanks lie between */
          continue;
        }
        merged[m++] = f;
      }
      H.count = m;
      H.field = merged;
    }
    L = &H;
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
      c->delim = L->delimiter;
      size_t k = 0;
      for (int i = 0; i < L->count && k + 2 < sizeof c->header_text; i++)
        k += (size_t)snprintf(c->header_text + k, sizeof c->header_text - k, "%s%s",
                              i ? (L->delimiter == '\t' ? "<TAB>" : (char[]){L->delimiter, 0}) : "",
                              L->field[i]);
      if (header_units(c, L, err, err_sz) != 0) return -1;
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
    short_row(c, L, err, err_sz);
    return -1;
  }
  /* more fields than the header names: decimal commas split by a comma
   * delimiter, or a broken row (empty trailing cells are fine) */
  for (int i = c->ncols; i < L->count; i++)
    if (*L->field[i]) {
      if (L->delimiter == ',')
        sq__err(err, err_sz,
                "%s:%d: %d fields where the header '%.60s' has %d: decimal commas in a "
                "comma-separated file? ('%s,%s'); export with '.' as the decimal mark, or with "
                "tab or ';' separators",
                c->path, L->line, L->count, c->header_text, c->ncols, L->field[0],
                L->count > 1 ? L->field[1] : "");
      else
        sq__err(err, err_sz, "%s:%d: %d fields where the header '%.60s' has %d", c->path,
                L->line, L->count, c->header_text, c->ncols);
      return -1;
    }
  double v[3];
  int idx[3] = {c->it, c->ix, c->iy};
  for (int k = 0; k < 3; k++) {
    char *tok = L->field[idx[k]];
    if (!*tok) { /* an unmarked frame */
      if (c->info.skipped_rows++ == 0) c->info.first_skipped_line = L->line;
      c->pending_skips++;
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
  double t = v[0] * c->tu, x = v[1] * c->lu, y = v[2] * c->lu;
  double *T = c->blk;
  if (c->n > 0 && !(t > T[c->n - 1])) {
    long j = c->n - 1;
    if (t == T[j] && x == c->blk[c->cap + j] && y == c->blk[2 * c->cap + j]) {
      if (c->info.duplicate_rows++ == 0) c->info.first_duplicate_line = L->line;
      return 0; /* a duplicated frame */
    }
    if (t == T[j])
      sq__err(err, err_sz,
              "%s:%d: time %g does not increase: line %d has the same time at another position "
              "(a duplicated frame with a different mark?); remove one of them",
              c->path, L->line, v[0], c->lines[j]);
    else
      sq__err(err, err_sz, "%s:%d: time %g does not increase (previous row had %g)", c->path,
              L->line, v[0], T[j] / c->tu);
    return -1;
  }
  if (c->n == c->cap && grow(c) != 0) {
    sq__err(err, err_sz, "%s:%d: out of memory", c->path, L->line);
    return -1;
  }
  c->blk[c->n] = t;
  c->blk[c->cap + c->n] = x;
  c->blk[2 * c->cap + c->n] = y;
  c->lines[c->n] = L->line;
  c->skips[c->n] = c->pending_skips;
  c->pending_skips = 0;
  c->n++;
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Missing frames: in a table whose steps are (nearly all) one frame
 * interval, give or take 10 % (times printed to a few digits), a step of
 * 1.5 intervals or more leaves out frames, less the skipped rows there. */
static void find_gaps(PathCtx *c) {
  long m = c->n - 1;
  if (m < 4) return;
  double *dt = malloc(sizeof(double) * (size_t)m);
  if (!dt) return;
  for (long i = 0; i < m; i++) dt[i] = c->blk[i + 1] - c->blk[i];
  qsort(dt, (size_t)m, sizeof *dt, cmp_double);
  double med = dt[m / 2];
  long uniform = 0;
  for (long i = 0; i < m; i++) uniform += fabs(dt[i] - med) <= 0.1 * med;
  free(dt);
  if (uniform < (m * 8) / 10) return; /* not a uniformly sampled table */
  c->info.frame_interval_s = med;
  for (long i = 1; i < c->n; i++) {
    double step = c->blk[i] - c->blk[i - 1];
    int missing = (int)floor(step / med + 0.5) - 1 - c->skips[i];
    if (step >= 1.5 * med && missing > 0) {
      if (c->info.missing_frames == 0) {
        c->info.first_gap_line = c->lines[i];
        c->info.first_gap_s = step;
      }
      c->info.missing_frames += missing;
    }
  }
}

sqStatus sq_path_read_info(const char *path, double tu, double lu, int *count, double **t_out,
                           double **x_out, double **y_out, sqPathInfo *info, char *err,
                           size_t err_sz) {
  *count = 0;
  *t_out = *x_out = *y_out = NULL;
  if (info) memset(info, 0, sizeof *info);
  if (!(tu >= 0.0) || !(lu >= 0.0) || !isfinite(tu) || !isfinite(lu)) {
    sq__err(err, err_sz, "%s: time and length units must be positive (or 0: the header's)", path);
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
            c.last_line, c.n, c.info.skipped_rows ? " (rows with empty cells are skipped)" : "");
    st = SQ_ERR_INPUT;
  }
  if (st != SQ_OK) {
    free(c.blk);
    free(c.lines);
    free(c.skips);
    return st;
  }
  find_gaps(&c);
  free(c.lines);
  free(c.skips);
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
  if (info) *info = c.info;
  return SQ_OK;
}

sqStatus sq_path_read(const char *path, double tu, double lu, int *count, double **t_out,
                      double **x_out, double **y_out, char *err, size_t err_sz) {
  return sq_path_read_info(path, tu, lu, count, t_out, x_out, y_out, NULL, err, err_sz);
}
