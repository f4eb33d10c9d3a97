/* test_run_config.c: run files and path tables: every bad input is refused
 * with file:line and the key; good input round-trips through run.ini. */
#include "check.h"

#include <squama/squama.h>
#include <stdlib.h>
#include <string.h>

static char dir[] = "/tmp/squama_test_cfg_XXXXXX";

static const char *write_file(const char *name, const char *text, size_t len) {
  static char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "wb");
  fwrite(text, 1, len ? len : strlen(text), f);
  fclose(f);
  return path;
}

static const char good[] = "[run]\nkind = engagement\nt_end_s = 0.1\n[integrator]\ndt_s = 5e-7\n"
                           "[scale]\nk_base_Nmm_per_rad = 4\ntheta0_deg = 5\ntheta_free_deg = 14\n";

/* load text; expect failure whose message contains every needle */
static void refuse(const char *text, size_t len, const char *n1, const char *n2) {
  const char *p = write_file("bad.ini", text, len);
  sqRun *d = NULL;
  char err[1024] = "";
  sqStatus st = sq_run_load(p, &d, err, sizeof err);
  CHECK(st == SQ_ERR_INPUT && !d, "refused (%s): %s", n1, err);
  CHECK(strstr(err, n1) != NULL, "message has '%s': %s", n1, err);
  if (n2) CHECK(strstr(err, n2) != NULL, "message has '%s': %s", n2, err);
}

static double get(const sqRun *r, const char *key) {
  double v = NAN;
  CHECK(sq_run_get(r, key, &v) == SQ_OK, "get %s", key);
  return v;
}

static void test_run_files(void) {
  sqRun *d;
  char err[1024] = "", buf[4096], p[512];
  snprintf(p, sizeof p, "%s", write_file("good.ini", good, 0)); /* write_file reuses its buffer */
  CHECK(sq_run_load(p, &d, err, sizeof err) == SQ_OK, "good file: %s", err);
  CHECK(!strcmp(sq_run_kind(d), "engagement") && get(d, "scale.k_base_Nmm_per_rad") == 4.0 &&
            get(d, "scale.theta_free_deg") == 14.0,
        "values read");
  CHECK(get(d, "path.vx_mm_s") == 26.2 && get(d, "contact.mu_scale_plastic") == 0.13,
        "defaults are the paper's");
  /* keys of another kind, and the kind itself, are refused */
  CHECK(sq_run_set(d, "glass_arm.speed_mm_s", "5", err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "not a key of kind engagement"),
        "another kind's key: %s", err);
  CHECK(sq_run_set(d, "run.kind", "glass_arm", err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "cannot be changed"),
        "run.kind by --set: %s", err);
  snprintf(buf, sizeof buf, "%s[glass_arm]\nspeed_mm_s = 3\n", good);
  refuse(buf, 0, "bad.ini:11: glass_arm.speed_mm_s: not a key of kind engagement", "glass_arm");

  snprintf(buf, sizeof buf, "%s[scale]\nk_bas_Nmm_per_rad = 3\n", good);
  refuse(buf, 0, "bad.ini:11: scale.k_bas_Nmm_per_rad: unknown key", "did you mean scale.k_base_Nmm_per_rad");
  snprintf(buf, sizeof buf, "%stheta0_deg = 6\n", good);
  refuse(buf, 0, "bad.ini:10: scale.theta0_deg: given twice", NULL);
  refuse("[run]\nkind = engagement\nt_end_s = 0.1\n[integrator]\ndt_s = 5e-7\n", 0,
         "scale.k_base_Nmm_per_rad: missing", NULL);
  snprintf(buf, sizeof buf, "%s[contact]\nKn_N_per_mm = 9x3\n", good);
  refuse(buf, 0, "bad.ini:11: contact.Kn_N_per_mm: '9x3' is not a finite number", NULL);
  snprintf(buf, sizeof buf, "%s[contact]\nmu_scale_plastic = -0.1\n", good);
  refuse(buf, 0, "bad.ini:11: contact.mu_scale_plastic", "out of range");
  snprintf(buf, sizeof buf, "%s[contact]\nd_ref_mm = nan\n", good);
  refuse(buf, 0, "bad.ini:11: contact.d_ref_mm", "not a finite number");
  snprintf(buf, sizeof buf, "%s[pillar]\nsegments = 2.5\n", good);
  refuse(buf, 0, "bad.ini:11: pillar.segments", "whole number");
  snprintf(buf, sizeof buf, "%s[scale]\n", good);
  refuse("", 0, "bad.ini:1: the file is empty", NULL);
  refuse("[run]\nkind = flight\n", 0, "bad.ini:2: run.kind: 'flight' is not one of", "engagement");
  refuse("[run]\nt_end_s = 1\nkind = engagement\n", 0, "run.kind must be the first key", NULL);
  refuse("[run]\nkind = engagement\nthis is not ini\n", 0, "bad.ini:3", "not an INI line");
  refuse("[run]\nkind = eng\0agement\n", 25, "NUL byte", NULL);
  {
    size_t n = 70000;
    char *big = malloc(n + 64);
    strcpy(big, "[run]\nkind = engagement\n; ");
    size_t k = strlen(big);
    memset(big + k, 'x', n - k);
    big[n] = '\n';
    big[n + 1] = '\0';
    refuse(big, 0, "bad.ini:3: line is longer than", NULL);
    free(big);
  }
  /* --set goes through the same table */
  CHECK(sq_run_set(d, "scale.k_base_Nmm_per_rad", "5.12", err, sizeof err) == SQ_OK, "set");
  CHECK(get(d, "scale.k_base_Nmm_per_rad") == 5.12, "set value");
  CHECK(sq_run_set(d, "scale.kbase", "5", err, sizeof err) == SQ_ERR_INPUT && strstr(err, "did you mean"),
        "unknown --set key: %s", err);
  CHECK(sq_run_set(d, "noseparator", "5", err, sizeof err) == SQ_ERR_INPUT, "no dot");
  CHECK(get(d, "pillar.segments") == 8, "get");
  CHECK(sq_run_key_is_real(d, "scale.k_base_Nmm_per_rad") && !sq_run_key_is_real(d, "pillar.segments"),
        "real and whole-number keys");
  sq_run_free(d);

  /* the resolved run.ini loads back to the same definition; its numbers are
   * the shortest that read back to the same double */
  CHECK(sq_run_load(p, &d, err, sizeof err) == SQ_OK, "%s", err);
  sq_run_set(d, "contact.Ks_N_per_mm", "123.456789012345678", err, sizeof err);
  char *text = sq_run_to_ini(d);
  CHECK(text && strstr(text, "penetration_limit_mm = 0.027 ") && strstr(text, "dt_s = 5e-07 "),
        "shortest round-trip numbers: %s", text ? text : "");
  CHECK(text && !strstr(text, "[glass_arm]"), "only the kind's own keys");
  const char *rp = write_file("resolved.ini", text ? text : "", 0);
  sq_free(text);
  sqRun *d2;
  CHECK(sq_run_load(rp, &d2, err, sizeof err) == SQ_OK, "resolved loads: %s", err);
  char name[128];
  for (int i = 0; sq_run_key("engagement", i, name, sizeof name, NULL, NULL); i++) {
    double a, b;
    if (sq_run_get(d, name, &a) != SQ_OK) continue; /* strings */
    sq_run_get(d2, name, &b);
    CHECK(a == b, "round trip of %s: %.17g vs %.17g", name, a, b);
  }
  sq_run_free(d);
  sq_run_free(d2);
}

static void test_paths(void) {
  int n;
  double *t, *x, *y;
  char err[1024] = "";
  /* squama's own table */
  const char *p = write_file("p1.txt", "# base path\nt x y\n0 1 2\n0.01 1.5 2\n0.02 2.0 2.1\n", 0);
  CHECK(sq_path_read(p, 1.0, 1.0, &n, &t, &x, &y, err, sizeof err) == SQ_OK, "own: %s", err);
  CHECK(n == 3 && t[0] == 0 && x[2] == 1.0 && fabs(y[2] - 0.1) < 1e-12, "relative to the first point");
  sq_free(t);
  /* Tracker: track-name line, tab separated, decimal commas, an unmarked frame */
  p = write_file("p2.txt", "mass A\nt\tx\ty\n0,000\t0,10\t5,00\n0,033\t\t\n0,067\t0,20\t5,00\n0,100\t0,30\t5,01\n", 0);
  CHECK(sq_path_read(p, 1.0, 10.0, &n, &t, &x, &y, err, sizeof err) == SQ_OK, "tracker: %s", err);
  CHECK(n == 3, "the empty row is skipped: %d rows", n);
  CHECK(fabs(t[1] - 0.067) < 1e-12 && fabs(x[2] - 2.0) < 1e-12 && fabs(y[2] - 0.1) < 1e-12,
        "decimal commas and the cm -> mm unit");
  sq_free(t);
  /* semicolons, ms, extra columns in another order */
  p = write_file("p3.csv", "frame;y;t;x\n1;0;0;0\n2;0;10;1,5\n", 0);
  CHECK(sq_path_read(p, 1e-3, 1.0, &n, &t, &x, &y, err, sizeof err) == SQ_OK, "semicolons: %s", err);
  CHECK(n == 2 && fabs(t[1] - 0.01) < 1e-15 && x[1] == 1.5, "columns found by name");
  sq_free(t);
  /* refusals, with the line */
  p = write_file("b1.txt", "t x y\n0 0 0\n0.01 0 0\n0.01 1 0\n", 0);
  CHECK(sq_path_read(p, 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "b1.txt:4") &&
            strstr(err, "does not increase"),
        "non-increasing time: %s", err);
  p = write_file("b2.txt", "0 0 0\n1 1 1\n", 0);
  CHECK(sq_path_read(p, 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "header"),
        "no header: %s", err);
  p = write_file("b3.txt", "t,x,y\n0,0,zero\n", 0);
  CHECK(sq_path_read(p, 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "b3.txt:2") &&
            strstr(err, "'zero'"),
        "non-number: %s", err);
  p = write_file("b4.txt", "t x y\n0 0 0\n", 0);
  CHECK(sq_path_read(p, 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "at least 2"),
        "one row: %s", err);
  p = write_file("b5.txt", "t x y\n0 0\n", 0);
  CHECK(sq_path_read(p, 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "fields"),
        "short row: %s", err);
  p = write_file("b6.txt", "t x y\n0 0 0\n\x01\x02\x03\n", 0);
  CHECK(sq_path_read(p, 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "b6.txt:3"),
        "control bytes: %s", err);
  CHECK(sq_path_read("/nonexistent/path.txt", 1, 1, &n, &t, &x, &y, err, sizeof err) == SQ_ERR_IO,
        "missing file");
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  test_run_files();
  test_paths();
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) return 1;
  return check_done("test_run_config");
}
