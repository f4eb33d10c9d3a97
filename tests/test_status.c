/* test_status.c: the statuses are what the docs say they are.  Every status
 * the library can return is in the table of docs/robustness.md, and every
 * status that table names exists (so neither can drift from the other);
 * each has a sentence that is not just its name; out-of-range codes get a
 * name, not a crash. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  char *buf = malloc((size_t)n + 1);
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) n = 0;
  if (buf) buf[n] = '\0';
  fclose(f);
  return buf;
}

int main(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/docs/robustness.md", SQUAMA_SOURCE_DIR);
  char *doc = slurp(path);
  CHECK(doc != NULL, "read %s", path);
  if (!doc) return check_done("test_status");
  for (int i = 0; i < SQ_STATUS_COUNT; i++) {
    const char *n = sq_status_name((sqStatus)i), *m = sq_status_message((sqStatus)i);
    char cell[96];
    snprintf(cell, sizeof cell, "| `%s` |", n);
    CHECK(strstr(doc, cell) != NULL, "docs/robustness.md has a row for %s", n);
    CHECK(strlen(m) > 5 && strstr(m, n) == NULL, "%s has a sentence: '%s'", n, m);
  }
  /* every status row of the doc's table names a real status */
  int rows = 0;
  for (const char *p = strstr(doc, "| `SQ_"); p; p = strstr(p + 1, "| `SQ_")) {
    char name[64];
    if (sscanf(p, "| `%63[A-Z_]`", name) != 1) continue;
    int found = 0;
    for (int i = 0; i < SQ_STATUS_COUNT; i++) found |= strcmp(name, sq_status_name((sqStatus)i)) == 0;
    CHECK(found, "docs/robustness.md names %s, which the library does not have", name);
    rows++;
  }
  CHECK(rows >= SQ_STATUS_COUNT, "the doc's table has %d status rows", rows);
  CHECK(strcmp(sq_status_name((sqStatus)999), "SQ_STATUS_UNKNOWN") == 0, "out of range");
  CHECK(strlen(sq_version()) > 0 && strlen(sq_git_revision()) > 0, "version");
  free(doc);
  return check_done("test_status");
}
