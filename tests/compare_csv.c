/* compare_csv.c: an answer-file check (as SUNDIALS ships expected outputs):
 * compare_csv EXPECTED.csv ACTUAL.csv [REL [ABS]] compares two CSV files
 * column by column, by name: the same columns and rows; text and whole
 * numbers equal; real numbers within ABS + REL |expected| (defaults 1e-6
 * relative, 1e-9 absolute, in the column's unit); empty cells empty.
 * Prints the worst difference and exits 1 on a mismatch, 2 on bad input. */
#include <math.h>
#include <squama/squama.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int is_whole(const char *s) {
  if (*s == '-') s++;
  if (!*s) return 0;
  for (; *s; s++)
    if (*s < '0' || *s > '9') return 0;
  return 1;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: compare_csv EXPECTED ACTUAL [REL [ABS]]\n");
    return 2;
  }
  double rel = argc > 3 ? atof(argv[3]) : 1e-6, abs_tol = argc > 4 ? atof(argv[4]) : 1e-9;
  sqTableDef d = sq_default_table_def();
  d.delimiter = ',';
  d.max_rows = 10000000;
  d.max_line_bytes = 1 << 16;
  sqTable *e, *a;
  char err[1024];
  if (sq_table_read(argv[1], &d, &e, err, sizeof err) != SQ_OK ||
      sq_table_read(argv[2], &d, &a, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "compare_csv: %s\n", err);
    return 2;
  }
  int bad = 0;
  if (sq_table_columns(e) != sq_table_columns(a) || sq_table_rows(e) != sq_table_rows(a)) {
    fprintf(stderr, "%s: %d x %d, expected %d x %d (%s)\n", argv[2], sq_table_rows(a),
            sq_table_columns(a), sq_table_rows(e), sq_table_columns(e), argv[1]);
    return 1;
  }
  double worst = 0.0;
  char where[256] = "";
  for (int c = 0; c < sq_table_columns(e); c++) {
    const char *name = sq_table_name(e, c);
    int ca = sq_table_column(a, name);
    if (ca < 0) {
      fprintf(stderr, "%s: no column %s\n", argv[2], name);
      return 1;
    }
    for (int r = 0; r < sq_table_rows(e); r++) {
      const char *te = sq_table_text(e, r, c), *ta = sq_table_text(a, r, ca);
      double ve, va;
      int ne = sq_parse_number(te, &ve), na = sq_parse_number(ta, &va);
      if (ne && na && !(is_whole(te) && is_whole(ta))) {
        double lim = abs_tol + rel * fabs(ve), diff = fabs(va - ve);
        if (diff / lim > worst) {
          worst = diff / lim;
          snprintf(where, sizeof where, "%s row %d: %s vs expected %s", name, r + 1, ta, te);
        }
        if (diff > lim) bad++;
      } else if (strcmp(te, ta) != 0) {
        if (bad++ < 5) fprintf(stderr, "%s: %s row %d: '%s', expected '%s'\n", argv[2], name, r + 1, ta, te);
      }
    }
  }
  if (where[0]) printf("%s: worst difference %.3g of the tolerance (%s)\n", argv[2], worst, where);
  if (bad) fprintf(stderr, "%s: %d cells outside the tolerance of %s\n", argv[2], bad, argv[1]);
  sq_table_free(e);
  sq_table_free(a);
  return bad ? 1 : 0;
}
