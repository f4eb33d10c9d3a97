/* fuzz_csv.c: the CSV reader behind squama plot, draw and animate
 * (cli/options.c over the library's table reader): squama's own result files, read back. */
#include "fuzz_common.h"

#include "cli.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *p = fuzz_file(data, size, ".csv");
  char err[1024];
  sqTable *t = NULL;
  if (cli_table_read(p, &t, err, sizeof err) == 0) {
    /* every cell of every row is reachable, and numbers parse or are NaN */
    for (int r = 0; r < sq_table_rows(t); r++)
      for (int c = 0; c < sq_table_columns(t); c++) {
        (void)sq_table_text(t, r, c)[0];
        double v = sq_table_value(t, r, c);
        if (isinf(v)) abort(); /* the reader maps Inf to NaN */
      }
    (void)sq_table_column(t, "t_s");
    sq_table_free(t);
  }
  return 0;
}
