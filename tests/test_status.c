/* test_status.c: every status has a distinct name and a sentence. */
#include "check.h"

#include <squama/squama.h>
#include <string.h>

int main(void) {
  for (int i = 0; i < SQ_STATUS_COUNT; i++) {
    const char *n = sq_status_name((sqStatus)i);
    CHECK(strncmp(n, "SQ_", 3) == 0, "name %s", n);
    CHECK(strlen(sq_status_message((sqStatus)i)) > 5, "message of %s", n);
    for (int j = 0; j < i; j++) CHECK(strcmp(n, sq_status_name((sqStatus)j)) != 0, "dup %s", n);
  }
  CHECK(strcmp(sq_status_name(SQ_ERR_INPUT), "SQ_ERR_INPUT") == 0, "input");
  CHECK(strcmp(sq_status_name((sqStatus)999), "SQ_STATUS_UNKNOWN") == 0, "out of range");
  CHECK(strlen(sq_version()) > 0 && strlen(sq_git_revision()) > 0, "version");
  return check_done("test_status");
}
