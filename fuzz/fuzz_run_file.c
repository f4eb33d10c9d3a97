/* fuzz_run_file.c: run files, with their [sweep] and [fit] extensions. */
#include "fuzz_common.h"

#include <squama/squama.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *p = fuzz_file(data, size, ".ini");
  char err[1024];
  sqRunDef d;
  if (sq_run_load(p, &d, err, sizeof err) == SQ_OK) {
    FILE *f = fopen("/dev/null", "w");
    sq_run_write_ini(&d, f);
    fclose(f);
  }
  static sqSweepDef sw;
  if (sq_sweep_load(p, &d, &sw, err, sizeof err) == SQ_OK && sq_sweep_points(&sw) > 0) {
    sqRunDef pt;
    sq_sweep_point_def(&sw, &d, sq_sweep_points(&sw) - 1, &pt, err, sizeof err);
  }
  sqFitDef fit;
  sq_fit_load(p, &d, &fit, err, sizeof err);
  return 0;
}
