/* fuzz_csv.c: the CSV reader behind squama plot, draw and animate
 * (cli/csvtab.c): squama's own result files, read back. */
#include "fuzz_common.h"

#include "cli.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *p = fuzz_file(data, size, ".csv");
  char err[1024];
  CsvTable t;
  if (csv_read(p, &t, err, sizeof err) == 0) {
    /* every cell of every row is reachable, and numbers parse or are NaN */
    for (int r = 0; r < t.nrow; r++)
      for (int c = 0; c < t.ncol; c++) {
        (void)csv_str(&t, r, c)[0];
        double v = csv_num_at(&t, r, c);
        if (isinf(v)) abort(); /* the reader maps Inf to NaN */
      }
    (void)csv_col(&t, "t_s");
    csv_free(&t);
  }
  return 0;
}
