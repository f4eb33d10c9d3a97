/*
 * io_path.c: base paths from text tables, including exports of the
 * Tracker video-analysis tool.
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
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LINE 65536
#define MAX_COLS 64

/* Split line into fields by delimiter (0: runs of blanks). Returns count. */
static int split(char *line, char delim, char **f, int max) {
  int n = 0;
  char *p = line;
  if (delim == 0) {
    while (*p && n < max) {
      while (*p == ' ' || *p == '\t') p++;
      if (!*p) break;
      f[n++] = p;
      while (*p && *p != ' ' && *p != '\t') p++;
      if (*p) *p++ = '\0';
    }
    return n;
  }
  f[n++] = p;
  for (; *p && n < max; p++)
    if (*p == delim) {
      *p = '\0';
      f[n++] = p + 1;
    }
  return n;
}

/* Column name -> 't', 'x', 'y' or 0: "t", "t_s", "t (s)", "T". */
static char col_kind(const char *name) {
  char c = (char)tolower((unsigned char)name[0]);
  if (c != 't' && c != 'x' && c != 'y') return 0;
  char n = name[1];
  if (n == '\0' || n == '_' || n == ' ' || n == '(' || n == '[') return c;
  return 0;
}

static int is_blank(const char *s) {
  for (; *s; s++)
    if (!isspace((unsigned char)*s)) return 0;
  return 1;
}

static int is_number_text(const char *s) {
  char *end;
  if (!*s) return 0;
  strtod(s, &end);
  return *sq__trim(end) == '\0';
}

sqStatus sq_path_read(const char *path, double tu, double lu, int *count, double **t_out,
                      double **x_out, double **y_out, char *err, size_t err_sz) {
  *count = 0;
  *t_out = *x_out = *y_out = NULL;
  if (!(tu > 0.0) || !(lu > 0.0) || !isfinite(tu) || !isfinite(lu)) {
    sq__err(err, err_sz, "%s: time and length units must be positive", path);
    return SQ_ERR_INPUT;
  }
  FILE *f = fopen(path, "rb");
  if (!f) {
    sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return SQ_ERR_IO;
  }
  char *line = malloc(MAX_LINE);
  int cap = 256, n = 0;
  double *t = malloc(sizeof(double) * (size_t)cap), *x = malloc(sizeof(double) * (size_t)cap),
         *y = malloc(sizeof(double) * (size_t)cap);
  sqStatus st = SQ_OK;
  if (!line || !t || !x || !y) {
    st = SQ_ERR_NOMEM;
    goto done;
  }
  int lineno = 0, have_header = 0, it = -1, ix = -1, iy = -1, ncols = 0, skipped = 0;
  int name_lines = 0, name_line_no = 0;
  char name_text[64] = "";
  char delim = 0;
  long got;
  while ((got = sq__read_line(f, line, MAX_LINE)) != 0) {
    lineno++;
    if (got == -1) {
      sq__err(err, err_sz, "%s:%d: line is longer than %d characters", path, lineno, MAX_LINE - 2);
      st = SQ_ERR_INPUT;
      goto done;
    }
    if (got == -2) {
      sq__err(err, err_sz, "%s:%d: binary data (a NUL byte): not a text table", path, lineno);
      st = SQ_ERR_INPUT;
      goto done;
    }
    size_t len = (size_t)got;
    for (size_t i = 0; i < len; i++) {
      unsigned char ch = (unsigned char)line[i];
      if (ch < 32 && ch != '\t' && ch != '\n' && ch != '\r') {
        sq__err(err, err_sz, "%s:%d: control character 0x%02x: not a text table", path, lineno, ch);
        st = SQ_ERR_INPUT;
        goto done;
      }
    }
    /* only the line end is stripped here: trailing tabs are empty cells */
    while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
    char *s = line;
    while (*s == ' ') s++;
    if (is_blank(s) || *s == '#') continue;
    if (!have_header) {
      delim = strchr(s, '\t') ? '\t' : strchr(s, ';') ? ';' : strchr(s, ',') ? ',' : 0;
      char buf[MAX_LINE];
      snprintf(buf, sizeof buf, "%s", s);
      char *fld[MAX_COLS];
      int nf = split(buf, delim, fld, MAX_COLS);
      it = ix = iy = -1;
      for (int i = 0; i < nf; i++) {
        char k = col_kind(sq__trim(fld[i]));
        if (k == 't' && it < 0) it = i;
        if (k == 'x' && ix < 0) ix = i;
        if (k == 'y' && iy < 0) iy = i;
      }
      if (it >= 0 && ix >= 0 && iy >= 0) {
        have_header = 1;
        ncols = nf;
        continue;
      }
      /* a track-name line (Tracker) may come first; numbers may not */
      if (name_lines == 0 && !is_number_text(fld[0])) {
        name_lines++;
        name_line_no = lineno;
        snprintf(name_text, sizeof name_text, "%s", s);
        continue;
      }
      char note[160] = "";
      if (name_lines)
        snprintf(note, sizeof note, "; line %d ('%.40s') was read as a track name", name_line_no,
                 name_text);
      sq__err(err, err_sz,
              "%s:%d: expected a header naming the columns t, x and y (e.g. 't x y' or Tracker's "
              "'t<TAB>x<TAB>y'), got '%.60s'%s",
              path, lineno, s, note);
      st = SQ_ERR_INPUT;
      goto done;
    }
    char *fld[MAX_COLS];
    int nf = split(s, delim, fld, MAX_COLS);
    int need = it > ix ? it : ix;
    if (iy > need) need = iy;
    if (nf <= need) {
      sq__err(err, err_sz, "%s:%d: %d fields, the header has %d (wrong delimiter?)", path, lineno,
              nf, ncols);
      st = SQ_ERR_INPUT;
      goto done;
    }
    double v[3];
    int idx[3] = {it, ix, iy}, empty = 0;
    for (int c = 0; c < 3; c++) {
      char *tok = sq__trim(fld[idx[c]]);
      if (!*tok) {
        empty = 1;
        break;
      }
      if (delim != ',')
        for (char *p = tok; *p; p++)
          if (*p == ',') *p = '.';
      char *end;
      errno = 0;
      v[c] = strtod(tok, &end);
      if (*end || errno == ERANGE || !isfinite(v[c])) {
        sq__err(err, err_sz, "%s:%d: column %d ('%c'): '%.40s' is not a finite number", path,
                lineno, idx[c] + 1, "txy"[c], tok);
        st = SQ_ERR_INPUT;
        goto done;
      }
    }
    if (empty) {
      skipped++;
      continue;
    }
    if (n > 0 && !(v[0] * tu > t[n - 1])) {
      sq__err(err, err_sz, "%s:%d: time %g does not increase (previous row had %g)", path, lineno,
              v[0], t[n - 1] / tu);
      st = SQ_ERR_INPUT;
      goto done;
    }
    if (n == cap) {
      if (cap >= 10000000) {
        sq__err(err, err_sz, "%s:%d: more than %d rows", path, lineno, cap);
        st = SQ_ERR_INPUT;
        goto done;
      }
      cap *= 2;
      double *a = realloc(t, sizeof(double) * (size_t)cap);
      if (a) t = a;
      double *b = realloc(x, sizeof(double) * (size_t)cap);
      if (b) x = b;
      double *c2 = realloc(y, sizeof(double) * (size_t)cap);
      if (c2) y = c2;
      if (!a || !b || !c2) {
        st = SQ_ERR_NOMEM;
        goto done;
      }
    }
    t[n] = v[0] * tu;
    x[n] = v[1] * lu;
    y[n] = v[2] * lu;
    n++;
  }
  if (ferror(f)) {
    sq__err(err, err_sz, "%s: read error", path);
    st = SQ_ERR_IO;
    goto done;
  }
  if (!have_header) {
    sq__err(err, err_sz, "%s:%d: no header naming the columns t, x and y", path, lineno);
    st = SQ_ERR_INPUT;
    goto done;
  }
  if (n < 2) {
    sq__err(err, err_sz, "%s:%d: a path needs at least 2 rows with t, x and y, found %d%s", path,
            lineno, n, skipped ? " (rows with empty cells are skipped)" : "");
    st = SQ_ERR_INPUT;
    goto done;
  }
  for (int i = n - 1; i >= 0; i--) {
    t[i] -= t[0];
    x[i] -= x[0];
    y[i] -= y[0];
  }
done:
  fclose(f);
  free(line);
  if (st != SQ_OK) {
    free(t);
    free(x);
    free(y);
    return st;
  }
  *count = n;
  *t_out = t;
  *x_out = x;
  *y_out = y;
  return SQ_OK;
}
