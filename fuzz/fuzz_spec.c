/* fuzz_spec.c: the [sweep], [fit] and [sensitivity] sections behind a
 * fixed, valid run, so every input reaches the spec readers (fuzz_run_file
 * mostly stops at the run part).  The first byte picks the section (mod 3).
 * A spec that loads is written back (sq_sweep_to_ini, sq_fit_to_ini,
 * sq_sensitivity_to_ini) and must load again to the same grid, fit or
 * design. */
#include "fuzz_common.h"

#include <squama/squama.h>

static const char run_part[] =
    "[run]\nkind = glass_arm\nt_end_s = 0.01\n[integrator]\ndt_s = 5e-7\n"
    "[glass_arm]\ncontact_height_mm = 3\nspeed_mm_s = 20\n";

/* run_part + section header + body into a file */
static const char *spec_file(const char *section, const uint8_t *body, size_t n, const char *pre) {
  size_t head = strlen(run_part) + strlen(section) + (pre ? strlen(pre) : 0);
  uint8_t *buf = malloc(head + n + 1);
  if (!buf) abort();
  int k = snprintf((char *)buf, head + 1, "%s%s%s", pre ? pre : "", run_part, section);
  memcpy(buf + k, body, n);
  const char *p = fuzz_file(buf, (size_t)k + n, ".ini");
  free(buf);
  return p;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  int fit = data[0] % 3 == 1, sens = data[0] % 3 == 2;
  const char *p = spec_file(sens ? "[sensitivity]\n" : fit ? "[fit]\n" : "[sweep]\n", data + 1,
                            size - 1, NULL);
  char err[1024];
  sqRun *base = NULL;
  if (sens) {
    sqSensitivity *s = NULL, *s2 = NULL;
    if (sq_sensitivity_load(p, &base, &s, err, sizeof err) != SQ_OK) return 0;
    sqSweep *pts = sq_sensitivity_points(s);
    if (!pts || sq_sweep_points(pts) != sq_sensitivity_samples(s) * (sq_sensitivity_params(s) + 2)) abort();
    char *text = sq_sensitivity_to_ini(s);
    if (!text) abort();
    const char *q = spec_file("", (const uint8_t *)text, strlen(text), NULL);
    sq_free(text);
    sqRun *b2 = NULL;
    if (sq_sensitivity_load(q, &b2, &s2, err, sizeof err) != SQ_OK) abort(); /* what it writes, it reads */
    sqSweep *pts2 = sq_sensitivity_points(s2);
    if (!pts2 || sq_sweep_points(pts2) != sq_sweep_points(pts)) abort();
    char r1[8192], r2[8192];
    for (long i = 0; i < sq_sweep_points(pts) && i < 8; i++) { /* the same design */
      sq_sweep_row(pts, base, i, SQ_ERR_INPUT, NULL, r1, sizeof r1);
      sq_sweep_row(pts2, b2, i, SQ_ERR_INPUT, NULL, r2, sizeof r2);
      if (strcmp(r1, r2) != 0) abort();
    }
    sq_sweep_free(pts);
    sq_sweep_free(pts2);
    sq_sensitivity_free(s);
    sq_sensitivity_free(s2);
    sq_run_free(b2);
  } else if (!fit) {
    sqSweep *sw = NULL;
    if (sq_sweep_load(p, &base, &sw, err, sizeof err) != SQ_OK) return 0;
    long n = sq_sweep_points(sw);
    char row[8192];
    for (long i = 0; i < n && i < 4; i++) {
      sqRun *pt = NULL;
      if (sq_sweep_point(sw, base, n - 1 - i, &pt, err, sizeof err) != SQ_OK) abort(); /* checked at load */
      sq_sweep_row(sw, base, n - 1 - i, SQ_ERR_INPUT, NULL, row, sizeof row);
      sq_run_free(pt);
    }
    char *text = sq_sweep_to_ini(sw);
    if (!text) abort();
    const char *q = spec_file("", (const uint8_t *)text, strlen(text), NULL);
    sq_free(text);
    sqRun *b2 = NULL;
    sqSweep *sw2 = NULL;
    if (sq_sweep_load(q, &b2, &sw2, err, sizeof err) != SQ_OK) abort(); /* what it writes, it reads */
    if (sq_sweep_points(sw2) != n || sq_sweep_dims(sw2) != sq_sweep_dims(sw)) abort();
    for (int d = 0; d < sq_sweep_dims(sw); d++)
      for (int i = 0; i < sq_sweep_count(sw, d); i++)
        if (sq_sweep_value(sw, d, i) != sq_sweep_value(sw2, d, i)) abort();
    sq_sweep_free(sw2);
    sq_run_free(b2);
    sq_sweep_free(sw);
  } else {
    sqFitDef f, f2;
    if (sq_fit_load(p, &base, &f, err, sizeof err) != SQ_OK) return 0;
    char *text = sq_fit_to_ini(&f);
    if (!text) abort();
    const char *q = spec_file("", (const uint8_t *)text, strlen(text), NULL);
    sq_free(text);
    sqRun *b2 = NULL;
    if (sq_fit_load(q, &b2, &f2, err, sizeof err) != SQ_OK) abort();
    if (memcmp(&f, &f2, sizeof f) != 0) abort(); /* the same fit, field by field */
    sq_run_free(b2);
  }
  sq_run_free(base);
  return 0;
}
