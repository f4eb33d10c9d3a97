/*
 * paper.c: the paper's printed numbers, read from the CSV files of examples/paper
 * (claims.csv, table2.csv, table3.csv): the one place they live, for
 * `squama reproduce` and the tests.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *examples_dir(void) {
  const char *ex = getenv("SQUAMA_EXAMPLES");
  return ex && *ex ? ex : SQUAMA_EXAMPLES_DIR;
}

int paper_load(Paper *p, char *err, size_t err_sz) {
  memset(p, 0, sizeof *p);
  static const char *const names[3] = {"claims", "table2", "table3"};
  sqTable **t[3] = {&p->claims, &p->table2, &p->table3};
  for (int i = 0; i < 3; i++) {
    char path[4096];
    snprintf(path, sizeof path, "%s/paper/%s.csv", examples_dir(), names[i]);
    if (cli_table_read(path, t[i], err, err_sz) != 0) {
      paper_free(p);
      return -1;
    }
  }
  static const char *const need[3] = {"study", "quantity", "value"};
  int c[3];
  if (cli_table_require(p->claims, need, c, 3, err, err_sz) != 0) {
    paper_free(p);
    return -1;
  }
  return 0;
}

void paper_free(Paper *p) {
  sq_table_free(p->claims);
  sq_table_free(p->table2);
  sq_table_free(p->table3);
  memset(p, 0, sizeof *p);
}

double paper_claim(const Paper *p, const char *study, const char *quantity) {
  int cs = sq_table_column(p->claims, "study"), cq = sq_table_column(p->claims, "quantity");
  int cv = sq_table_column(p->claims, "value");
  for (int r = 0; r < sq_table_rows(p->claims); r++)
    if (!strcmp(sq_table_text(p->claims, r, cs), study) &&
        !strcmp(sq_table_text(p->claims, r, cq), quantity))
      return sq_table_value(p->claims, r, cv);
  return NAN;
}

double paper_cell(const sqTable *t, int row, const char *column) {
  return sq_table_value(t, row, sq_table_column(t, column));
}
