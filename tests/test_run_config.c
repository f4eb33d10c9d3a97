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


/* Units in a path file's header, and what video exports get wrong. */
static void test_path_units(void) {
  int n;
  double *t, *x, *y;
  char err[1024] = "";
  sqPathInfo in;
  const char *trk = "mass A\nt (s)\tx (m)\ty (m)\n0,000\t0,0100\t0,0050\n0,033\t0,0110\t0,0050\n"
                    "0,067\t0,0125\t0,0040\n";
  const char *p = write_file("u1.txt", trk, 0);
  /* no unit given: the header's, m -> 1000 mm per unit */
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK, "header units: %s", err);
  CHECK(n == 3 && fabs(x[1] - 1.0) < 1e-9 && fabs(x[2] - 2.5) < 1e-9 && fabs(y[2] + 1.0) < 1e-9,
        "x (m) read as metres: x = %g, %g mm", n > 1 ? x[1] : NAN, n > 2 ? x[2] : NAN);
  CHECK(in.length_unit_mm == 1000 && in.length_unit_from_header && !strcmp(in.length_unit, "m") &&
            in.time_unit_s == 1 && in.time_unit_from_header,
        "the units applied are reported: %g %d '%s'", in.length_unit_mm, in.length_unit_from_header,
        in.length_unit);
  sq_free(t);
  /* the same unit given agrees; another contradicts, naming both */
  CHECK(sq_path_read_info(p, 1, 1000, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK &&
            !in.length_unit_from_header, "agreeing unit: %s", err);
  sq_free(t);
  CHECK(sq_path_read_info(p, 0, 1, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "u1.txt:2") && strstr(err, "'x (m)'") && strstr(err, "length_unit_mm = 1"),
        "contradicting length unit: %s", err);
  CHECK(sq_path_read_info(p, 1e-3, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "'t (s)'") && strstr(err, "time_unit_s = 0.001"),
        "contradicting time unit: %s", err);
  /* suffix forms, ms */
  p = write_file("u2.txt", "t_ms x_mm y_mm\n0 0 0\n10 1 2\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK &&
            fabs(t[1] - 0.01) < 1e-15 && x[1] == 1.0 && in.time_unit_s == 1e-3,
        "t_ms: %s", err);
  sq_free(t);
  p = write_file("u3.txt", "t [ms]\tx (cm)\ty\n0\t0\t0\n10\t1\t2\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK && x[1] == 10.0 &&
            y[1] == 20.0,
        "cm for x applies to y: %s", err);
  sq_free(t);
  p = write_file("u4.txt", "t x (m) y (mm)\n0 0 0\n1 1 1\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "x in m but y in mm"),
        "x and y in different units: %s", err);
  p = write_file("u5.txt", "t\tx (px)\ty (px)\n0\t0\t0\n1\t10\t0\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "unknown length unit 'px'") && strstr(err, "length_unit_mm"),
        "pixels without a scale: %s", err);
  CHECK(sq_path_read_info(p, 0, 0.05, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK && x[1] == 0.5,
        "pixels with a given scale: %s", err);
  sq_free(t);
  /* decimal commas in a comma-separated file: said so, not "does not increase" */
  p = write_file("c1.csv", "t,x,y\n0,000,0,10,5,00\n0,033,0,11,5,00\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "c1.csv:2") && strstr(err, "decimal commas"),
        "decimal commas in a CSV: %s", err);
  /* a separator mix-up: tab in the header, semicolons in the rows */
  p = write_file("c2.txt", "t\tx\ty\n0;0,1;5\n1;0,2;5\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "c2.txt:2") && strstr(err, "separator mix-up") && strstr(err, "tab") &&
            strstr(err, "semicolon"),
        "separator mix-up: %s", err);
  /* empty trailing cells are not extra fields */
  p = write_file("c3.txt", "t\tx\ty\n0\t0\t0\t\n1\t1\t1\t\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK && n == 2,
        "trailing tabs: %s", err);
  sq_free(t);
  /* a duplicated frame is dropped and counted; the same time elsewhere is refused */
  p = write_file("d1.txt", "t x y\n0 0 0\n0.1 1 0\n0.1 1 0\n0.2 2 0\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK && n == 3 &&
            in.duplicate_rows == 1 && in.first_duplicate_line == 4,
        "duplicated frame: %s (n %d, dup %d at %d)", err, n, in.duplicate_rows, in.first_duplicate_line);
  sq_free(t);
  p = write_file("d2.txt", "t x y\n0 0 0\n0.1 1 0\n0.1 1.5 0\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_ERR_INPUT &&
            strstr(err, "d2.txt:4") && strstr(err, "line 3") && strstr(err, "duplicated frame"),
        "same time, another position: %s", err);
  /* 30 frames per second, times printed to the ms: frame 5 unmarked (a
   * skipped row), frames 9 and 10 missing from the file */
  char buf[2048];
  size_t k = (size_t)snprintf(buf, sizeof buf, "t\tx\ty\n");
  for (int f = 0; f <= 20; f++) {
    if (f == 9 || f == 10) continue;
    if (f == 5)
      k += (size_t)snprintf(buf + k, sizeof buf - k, "%.3f\t\t\n", f / 30.0);
    else
      k += (size_t)snprintf(buf + k, sizeof buf - k, "%.3f\t%.3f\t0\n", f / 30.0, 0.1 * f);
  }
  p = write_file("g1.txt", buf, 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK && n == 18 &&
            in.skipped_rows == 1 && in.first_skipped_line == 7 && in.missing_frames == 2 &&
            in.first_gap_line == 11 && fabs(in.frame_interval_s - 1 / 30.0) < 1.5e-3,
        "gaps: %s n %d skipped %d@%d missing %d@%d (%g s)", err, n, in.skipped_rows,
        in.first_skipped_line, in.missing_frames, in.first_gap_line, in.frame_interval_s);
  sq_free(t);
  /* a table that is not evenly sampled has no "missing frames" */
  p = write_file("g2.txt", "t x y\n0 0 0\n0.01 1 0\n0.1 2 0\n0.2 3 0\n0.5 4 0\n0.6 5 0\n", 0);
  CHECK(sq_path_read_info(p, 0, 0, &n, &t, &x, &y, &in, err, sizeof err) == SQ_OK &&
            in.missing_frames == 0 && in.frame_interval_s == 0,
        "uneven table: missing %d", in.missing_frames);
  sq_free(t);

  /* the run layer: header units apply when the run file gives none, are
   * checked against one it gives, and are reported as notes */
  write_file("track.txt", trk, 0);
  char ini[1024];
  snprintf(ini, sizeof ini, "%s[path]\nkind = table\nfile = track.txt\n", good);
  p = write_file("trk.ini", ini, 0);
  sqRun *r;
  CHECK(sq_run_load(p, &r, err, sizeof err) == SQ_OK, "%s", err);
  char notes[2048];
  int nn = sq_run_notes(r, notes, sizeof notes);
  CHECK(nn == 1 && strstr(notes, "track.txt: units from its header") &&
            strstr(notes, "path.length_unit_mm = 1000"),
        "notes (%d): %s", nn, notes);
  CHECK(sq_run_check(r, err, sizeof err) == SQ_OK, "header units run: %s", err);
  CHECK(sq_run_set(r, "path.length_unit_mm", "1", err, sizeof err) == SQ_OK, "%s", err);
  CHECK(sq_run_check(r, err, sizeof err) == SQ_ERR_INPUT && strstr(err, "track.txt:2") &&
            strstr(err, "path.length_unit_mm = 1"),
        "a run file contradicting the header: %s", err);
  CHECK(sq_run_notes(r, notes, sizeof notes) == 0 && notes[0] == '\0', "no notes for a refused path");
  sq_run_free(r);
  write_file("track2.txt", buf, 0);
  snprintf(ini, sizeof ini, "%s[path]\nkind = table\nfile = track2.txt\n", good);
  p = write_file("trk2.ini", ini, 0);
  CHECK(sq_run_load(p, &r, err, sizeof err) == SQ_OK, "%s", err);
  nn = sq_run_notes(r, notes, sizeof notes);
  CHECK(nn == 2 && strstr(notes, "track2.txt:7: 1 row with an empty") &&
            strstr(notes, "track2.txt:11: 2 frames missing"),
        "notes (%d): %s", nn, notes);
  sq_run_free(r);
}

/* A sweep steps real and whole-numbered keys, of the file and of a
 * numbered scale, and refuses a switch or a choice at its paramD line. */
static void test_sweep_keys(void) {
  static const char *const ok[] = {"scale.3.segments", "scale.3.theta_free_deg", "belly.scales",
                                   "belly.pitch_mm"};
  static const char *const no[] = {"contact.geometry", "belly.normal", "drive.kind"};
  char text[2048], err[512];
  for (int pass = 0; pass < 2; pass++)
    for (int i = 0; i < (pass ? 3 : 4); i++) {
      const char *key = pass ? no[i] : ok[i];
      snprintf(text, sizeof text,
               "[run]\nkind = belly\nt_end_s = 0.1\n[integrator]\ndt_s = 1e-6\n[sweep]\nparam1 = "
               "%s\nvalues1 = 4, 6\n",
               key);
      const char *p = write_file("sweepkey.ini", text, 0);
      sqRun *b = NULL;
      sqSweep *sw = NULL;
      sqStatus st = sq_sweep_load(p, &b, &sw, err, sizeof err);
      int refused_as_choice = st != SQ_OK && strstr(err, "is a switch or a choice");
      CHECK(pass ? refused_as_choice : !refused_as_choice, "sweep of %s: %s", key,
            st == SQ_OK ? "loaded" : err);
      sq_sweep_free(sw);
      sq_run_free(b);
    }
}

/* The (buf, n) writers write nothing into n = 0 and say when a name does
 * not fit: sq_run_table_file gives -1 with a cut name, not 1. */
static void test_short_buffers(void) {
  char err[512], buf[8];
  write_file("tbl_long_name.csv", "t,x,y\n0,0,0\n1,1,0\n", 0);
  char ini[1024];
  snprintf(ini, sizeof ini,
           "%s[path]\nkind = table\nfile = tbl_long_name.csv\n[sweep]\nparam1 = "
           "scale.theta_free_deg\nvalues1 = 10, 12\nparam2 = scale.k_base_Nmm_per_rad\n"
           "values2 = 4, 5\n",
           good);
  const char *p = write_file("tbl.ini", ini, 0);
  sqRun *b = NULL;
  sqSweep *sw = NULL;
  CHECK(sq_sweep_load(p, &b, &sw, err, sizeof err) == SQ_OK, "%s", err);
  if (!b || !sw) return;
  char full[2200];
  CHECK(sq_run_table_file(b, full, sizeof full) == 1 && strstr(full, "tbl_long_name.csv"), "%s", full);
  memset(buf, 'x', sizeof buf);
  CHECK(sq_run_table_file(b, buf, 5) == -1 && strlen(buf) == 4 && buf[5] == 'x',
        "a name cut to 4 bytes is -1: '%s'", buf);
  memset(buf, 'x', sizeof buf);
  sq_sweep_crest_header(sw, b, buf, 0);
  sq_sweep_header(sw, b, buf, 0);
  CHECK(buf[0] == 'x', "n = 0: nothing written");
  sq_sweep_crest_header(sw, b, buf, sizeof buf);
  CHECK(strlen(buf) == sizeof buf - 1, "a crest header cut to its buffer");
  sq_sweep_free(sw);
  sq_run_free(b);
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  test_short_buffers();
  test_sweep_keys();
  test_run_files();
  test_paths();
  test_path_units();
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) return 1;
  return check_done("test_run_config");
}
