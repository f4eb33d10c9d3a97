/* fuzz_table.c: load-cell measurement tables (estimate-k). */
#include "fuzz_common.h"

#include <math.h>
#include <squama/squama.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *p = fuzz_file(data, size, ".csv");
  char err[1024];
  sqLoadCellRow *rows;
  int n;
  if (sq_read_load_cell_table(p, &rows, &n, err, sizeof err) == SQ_OK) {
    sqStiffnessEstimate *k = malloc(sizeof *k * (size_t)n);
    double lo, hi;
    int ok;
    if (sq_estimate_k(rows, n, 0.29, k, &lo, &hi, &ok, err, sizeof err) == SQ_OK)
      for (int i = 0; i < n; i++)
        if (!isfinite(k[i].k_up_Nmm_per_rad)) abort(); /* validated inputs give finite k */
    free(k);
    sq_free(rows);
  }
  return 0;
}
