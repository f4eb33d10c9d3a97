/* check.h: a minimal test harness: CHECK() records failures and goes on. */
#ifndef SQ_CHECK_H
#define SQ_CHECK_H
#include <math.h>
#include <stdio.h>

static int check_failures = 0, check_count = 0;

#define CHECK(cond, ...)                                                  \
  do {                                                                    \
    check_count++;                                                        \
    if (!(cond)) {                                                        \
      check_failures++;                                                   \
      fprintf(stderr, "%s:%d: FAILED: %s: ", __FILE__, __LINE__, #cond);  \
      fprintf(stderr, __VA_ARGS__);                                       \
      fprintf(stderr, "\n");                                              \
    }                                                                     \
  } while (0)

#define CHECK_CLOSE(a, b, rel, what)                                              \
  CHECK(fabs((a) - (b)) <= (rel) * fabs(b), "%s: %.12g vs %.12g (rel %.3g > %.3g)", \
        what, (double)(a), (double)(b), fabs((a) - (b)) / fabs(b), (double)(rel))

static int check_done(const char *name) {
  printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
  return check_failures ? 1 : 0;
}
#endif
