/*
 * csvtab.c: read back the CSV files squama writes (for `squama plot`, `draw`
 * and `animate`).  The whole file is kept in one buffer and split in place;
 * cells are looked up by column name.  Lines starting with '#' are comments.
 */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void csv_free(CsvTable *t) {
  if (!t) return;
  free(t->buf);
  free(t->cell);
  memset(t, 0, sizeof *t);
}

int csv_read(const char *path, CsvTable *t, char *err, size_t err_sz) {
  memset(t, 0, sizeof *t);
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, err_sz, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  size_t got;
  while (buf && (got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
    n += got;
    if (n + 1 >= cap) {
      char *nb = cap > ((size_t)1 << 31) ? NULL : realloc(buf, cap * 2);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
      cap *= 2;
    }
  }
  int rerr = ferror(f);
  fclose(f);
  if (!buf || rerr) {
    free(buf);
    snprintf(err, err_sz, "%s: cannot read (too large, or a read error)", path);
    return -1;
  }
  buf[n] = '\0';
  if (memchr(buf, '\0', n)) {
    free(buf);
    snprintf(err, err_sz, "%s: not a text file (a NUL byte)", path);
    return -1;
  }
  /* count lines and the header's columns */
  size_t lines = 0;
  for (size_t i = 0; i < n; i++)
    if (buf[i] == '\n') lines++;
  lines++;
  char *p = buf;
  while (*p == '#' || *p == '\n' || *p == '\r') { /* comments and blank lines before the header */
    char *nl = strchr(p, '\n');
    p = nl ? nl + 1 : buf + n;
  }
  if (!*p) {
    free(buf);
    snprintf(err, err_sz, "%s: no header line (an empty file, or only comments)", path);
    return -1;
  }
  int ncol = 1;
  for (char *q = p; *q && *q != '\n'; q++)
    if (*q == ',') ncol++;
  t->cell = malloc(sizeof(char *) * (size_t)ncol * lines);
  if (!t->cell) {
    free(buf);
    snprintf(err, err_sz, "%s: out of memory", path);
    return -1;
  }
  t->buf = buf;
  t->ncol = ncol;
  int row = -1, lineno = 0;
  while (*p) {
    char *nl = strchr(p, '\n');
    if (nl) *nl = '\0';
    lineno++;
    size_t len = strlen(p);
    if (len && p[len - 1] == '\r') p[--len] = '\0';
    if (len && p[0] != '#') {
      char **c = t->cell + (size_t)(row + 1) * (size_t)ncol;
      int k = 0;
      c[k++] = p;
      for (char *q = p; *q; q++)
        if (*q == ',') {
          *q = '\0';
          if (k < ncol) c[k] = q + 1;
          k++;
        }
      if (k != ncol) {
        snprintf(err, err_sz, "%s:%d: %d fields, the header has %d", path, lineno, k, ncol);
        csv_free(t);
        return -1;
      }
      row++;
    }
    if (!nl) break;
    p = nl + 1;
  }
  t->nrow = row; /* row 0 of cell is the header */
  return 0;
}

int csv_col(const CsvTable *t, const char *name) {
  for (int c = 0; c < t->ncol; c++)
    if (strcmp(t->cell[c], name) == 0) return c;
  return -1;
}

const char *csv_str(const CsvTable *t, int row, int col) {
  if (row < 0 || row >= t->nrow || col < 0 || col >= t->ncol) return "";
  return t->cell[(size_t)(row + 1) * (size_t)t->ncol + (size_t)col];
}

double csv_num_at(const CsvTable *t, int row, int col) {
  const char *s = csv_str(t, row, col);
  if (!*s) return NAN;
  char *e;
  double v = strtod(s, &e);
  return (*e == '\0' && isfinite(v)) ? v : NAN;
}

int csv_require(const CsvTable *t, const char *path, const char *const *names, int *cols, int n,
                char *err, size_t err_sz) {
  for (int i = 0; i < n; i++) {
    cols[i] = csv_col(t, names[i]);
    if (cols[i] < 0) {
      snprintf(err, err_sz, "%s: no column '%s' (is it a file squama wrote?)", path, names[i]);
      return -1;
    }
  }
  return 0;
}
