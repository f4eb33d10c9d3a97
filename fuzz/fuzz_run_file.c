/* fuzz_run_file.c: run files, with their [sweep] and [fit] extensions. */
#include "fuzz_common.h"

#include <squama/squama.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *p = fuzz_file(data, size, ".ini");
  char err[1024];
  sqRun *d = NULL;
  if (sq_run_load(p, &d, err, sizeof err) == SQ_OK) {
    char *text = sq_run_to_ini(d);
    if (!text) abort();
    sq_free(text);
    sq_run_free(d);
  }
  sqSweep *sw = NULL;
  if (sq_sweep_load(p, &d, &sw, err, sizeof err) == SQ_OK) {
    sqRun *pt = NULL;
    if (sq_sweep_points(sw) > 0 &&
        sq_sweep_point(sw, d, sq_sweep_points(sw) - 1, &pt, err, sizeof err) == SQ_OK)
      sq_run_free(pt);
    sq_sweep_free(sw);
    sq_run_free(d);
  }
  sqFitDef fit;
  if (sq_fit_load(p, &d, &fit, err, sizeof err) == SQ_OK) sq_run_free(d);
  return 0;
}
