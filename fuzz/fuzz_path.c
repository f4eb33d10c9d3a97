/* fuzz_path.c: base-path tables and Tracker exports. */
#include "fuzz_common.h"

#include <squama/squama.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *p = fuzz_file(data, size, ".txt");
  char err[1024];
  int n;
  double *t, *x, *y;
  if (sq_path_read(p, 1.0, 1.0, &n, &t, &x, &y, err, sizeof err) == SQ_OK) {
    for (int i = 1; i < n; i++)
      if (!(t[i] > t[i - 1])) abort(); /* the reader promises increasing times */
    sq_free(t);
  }
  return 0;
}
