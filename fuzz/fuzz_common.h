/* fuzz_common.h: libFuzzer harnesses feed bytes to squama's file readers,
 * which take paths: each input is written to one temporary file. */
#ifndef SQ_FUZZ_COMMON_H
#define SQ_FUZZ_COMMON_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *fuzz_file(const uint8_t *data, size_t size, const char *suffix) {
  static char path[256];
  if (!path[0]) snprintf(path, sizeof path, "/tmp/squama_fuzz_%ld%s", (long)getpid(), suffix);
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  if (size && fwrite(data, 1, size, f) != size) abort();
  fclose(f);
  return path;
}
#endif
