/* cmd_run.c: `squama run FILE --out DIR [--set section.key=value ...]`. */
#include "cli.h"

#include <ctype.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const CliOption run_opts[] = {
    {"out", "DIR", "output folder (created)", 0},
    {"set", "K=V", "override a key, e.g. --set scale.k_base_Nmm_per_rad=5.12", 1},
    {"quiet", NULL, "no progress display", 0},
    {"no-figures", NULL, "do not draw the run's figures (fig4, fig5, fig3b, load_cell, belly, belly_frames)", 0},
    {"keys", NULL, "list every run-file key with its unit, range and meaning, and exit", 0},
    {"defaults", "KIND", "print a kind's defaults as a run file (every key), and exit", 0},
};

static const CliCommand run_cmd = {
    "run", "FILE.ini --out DIR [--set section.key=value ...] [--quiet] [--no-figures]\n"
           "       squama run --keys | --defaults KIND",
    "Runs a run file (docs/run-files.md): an engagement of a scale with a pillar,\n"
    "a glass arm pushing a pillar, a scale on the load-cell arm, or a belly of\n"
    "scales on a surface of pillars.  Writes\n"
    "  DIR/timeseries.csv  one row per output interval\n"
    "  DIR/summary.csv     one row: the run's outcome (engagement or the belly's\n"
    "                      hold and friction), forces, end reason, steps\n"
    "  DIR/scales.csv      a belly run: one row per scale\n"
    "  DIR/timing.csv      the wall time (the one thing that differs between reruns)\n"
    "  DIR/frames.csv      every body's nodes at each frame time (for drawing)\n"
    "  DIR/run.ini         the fully resolved parameters, version and revision\n"
    "A numerical failure still writes the files, ending where it happened.\n",
    run_opts, (int)(sizeof run_opts / sizeof run_opts[0]), 1};

#define RUN_MAX_TABLES 4

typedef struct {
  FILE *ts, *fr;
  int tty, quiet, header;
  double last_print;
  OutDir *od;                       /* the folder being written */
  int ntables;                      /* a kind's extra tables (the belly's scales.csv) */
  char table_name[RUN_MAX_TABLES][32];
  OutFile tables[RUN_MAX_TABLES];
} RunOut;

/* One CSV row of a row of values (and its header first if asked). */
static void write_row(FILE *f, const sqRow *r, int header) {
  if (header) {
    for (int i = 0; i < r->count; i++) fprintf(f, "%s%s", i ? "," : "", r->names[i]);
    fputc('\n', f);
  }
  for (int i = 0; i < r->count; i++) {
    if (i) fputc(',', f);
    if (r->kinds[i] == SQ_VALUE_TEXT)
      fputs(r->texts[i] ? r->texts[i] : "", f);
    else if (r->kinds[i] == SQ_VALUE_COUNT)
      fprintf(f, "%d", (int)r->values[i]);
    else if (r->kinds[i] == SQ_VALUE_BOOL)
      fputs(r->values[i] != 0.0 ? "true" : "false", f);
    else
      csv_num(f, r->values[i]);
  }
  fputc('\n', f);
}

static int on_sample(void *user, const sqRow *r) {
  RunOut *o = user;
  write_row(o->ts, r, !o->header);
  o->header = 1;
  return ferror(o->ts) ? 1 : 0;
}

/* Rows of DIR/NAME.csv, the file opened at its first row. */
static int on_table(void *user, const char *name, const sqRow *r) {
  RunOut *o = user;
  int k = 0;
  while (k < o->ntables && strcmp(o->table_name[k], name) != 0) k++;
  if (k == o->ntables) {
    char file[64];
    if (k == RUN_MAX_TABLES || strlen(name) >= sizeof o->table_name[k]) return 1;
    snprintf(file, sizeof file, "%s.csv", name);
    if (out_dir_file(o->od, &o->tables[k], file) != 0) return 1;
    snprintf(o->table_name[k], sizeof o->table_name[k], "%s", name);
    o->ntables++;
    write_row(o->tables[k].f, r, 1);
  } else {
    write_row(o->tables[k].f, r, 0);
  }
  return ferror(o->tables[k].f) ? 1 : 0;
}

static int on_frame(void *user, const sqModel *m, const sqState *s) {
  RunOut *o = user;
  double t = sq_state_time_s(s);
  for (int b = 0; b < sq_model_body_count(m); b++)
    for (int k = 0; k <= sq_model_segment_count(m, b); k++) {
      double x, y;
      sq_state_node(m, s, b, k, &x, &y);
      fprintf(o->fr, "%.10g,%s,%d,%.10g,%.10g\n", t, sq_model_body_name(m, b), k, x, y);
    }
  return ferror(o->fr) ? 1 : 0;
}

static void on_progress(void *user, double t, double t_end) {
  RunOut *o = user;
  if (o->quiet) return;
  double f = t_end > 0 ? t / t_end : 1;
  if (f > 1) f = 1;
  if (o->tty) {
    int w = 40, k = (int)(f * w);
    fprintf(stderr, "\r  [%.*s%*s] %5.1f%%  t = %.4f s", k,
            "########################################", w - k, "", 100 * f, t);
    if (f >= 1) fputc('\n', stderr);
    cli_progress_open(f < 1);
  } else if (f - o->last_print >= 0.1 || f >= 1) {
    cli_err("  %3.0f%%  t = %.4f s\n", 100 * f, t);
    o->last_print = f;
  }
}

/* One --set argument split at its first '=' into key and value, the
 * blanks around either dropped ("a.b = 5" is "a.b=5"); 0 if it has no
 * key or no '='. */
static int set_split(const char *arg, char *key, size_t key_sz, const char **value) {
  const char *eq = strchr(arg, '=');
  if (!eq) return 0;
  const char *k0 = arg, *k1 = eq;
  while (k0 < k1 && isspace((unsigned char)*k0)) k0++;
  while (k1 > k0 && isspace((unsigned char)k1[-1])) k1--;
  if (k1 == k0 || (size_t)(k1 - k0) >= key_sz) return 0;
  memcpy(key, k0, (size_t)(k1 - k0));
  key[k1 - k0] = '\0';
  const char *v = eq + 1;
  while (isspace((unsigned char)*v)) v++;
  *value = v;
  return 1;
}

int set_assigning(const char **sets, int nsets, const char *const *keys, int nkeys, int *which) {
  for (int i = 0; i < nsets; i++) {
    char key[256];
    const char *v;
    if (!set_split(sets[i], key, sizeof key, &v)) continue;
    for (int k = 0; k < nkeys; k++)
      if (!strcmp(key, keys[k])) {
        *which = k;
        return i;
      }
  }
  return -1;
}

int apply_sets(sqRun *r, const char **sets, int nsets, const char *cmd) {
  char err[1024] = "";
  for (int i = 0; i < nsets; i++) {
    char key[256], value[1024];
    const char *v;
    if (!set_split(sets[i], key, sizeof key, &v)) {
      cli_err("squama %s: --set '%s': expected section.key=value\n", cmd, sets[i]);
      return EXIT_INPUT;
    }
    size_t n = strlen(v);
    while (n > 0 && isspace((unsigned char)v[n - 1])) n--;
    if (n >= sizeof value) {
      cli_err("squama %s: --set %s: the value is longer than %zu characters\n", cmd, key,
              sizeof value - 1);
      return EXIT_INPUT;
    }
    snprintf(value, sizeof value, "%.*s", (int)n, v);
    if (sq_run_set(r, key, value, err, sizeof err) != SQ_OK) {
      cli_err("squama %s: --set: %s\n", cmd, err);
      return EXIT_INPUT;
    }
  }
  if (sq_run_validate(r, err, sizeof err) != SQ_OK) {
    cli_err("squama %s: %s\n", cmd, err);
    return EXIT_INPUT;
  }
  return EXIT_OK;
}

int pin_path_table(sqRun *run, const char *cmd, int say) {
  char file[4200], sha[65], err[1024], given[80] = "";
  int tf = sq_run_table_file(run, file, sizeof file);
  if (tf == 0) return EXIT_OK;
  if (tf < 0) {
    if (say) cli_err("squama %s: path.file: %s...: the name is too long\n", cmd, file);
    return EXIT_INPUT;
  }
  if (sq_file_sha256(file, sha, err, sizeof err) != SQ_OK) {
    if (say) cli_err("squama %s: path.file: %s\n", cmd, err);
    return EXIT_INPUT;
  }
  /* a given hash is checked now, not at every point: a table that is
   * missing or another is refused before anything is written */
  if (sq_run_get_text(run, "path.sha256", given, sizeof given) == SQ_OK && given[0]) {
    if (strcmp(given, sha) == 0) return EXIT_OK;
    if (say)
      cli_err("squama %s: path.sha256: %s has SHA-256 %.12s..., not the %.12s... path.sha256 "
              "names: the table changed since the run file was made\n",
              cmd, file, sha, given);
    return EXIT_INPUT;
  }
  if (sq_run_set(run, "path.sha256", sha, err, sizeof err) != SQ_OK) {
    if (say) cli_err("squama %s: path.file: %s\n", cmd, err);
    return EXIT_INPUT;
  }
  return EXIT_OK;
}

int path_table_copy(const sqRun *run, char *file, size_t fn, char *name, size_t nn) {
  if (sq_run_table_file(run, file, fn) <= 0) return 0;
  const char *base = strrchr(file, '/'), *dot;
  base = base ? base + 1 : file;
  dot = strrchr(base, '.');
  snprintf(name, nn, "path_table%.16s", dot && strlen(dot) <= 16 ? dot : "");
  return 1;
}

char *run_ini_recorded(const sqRun *run, OutDir *od, const char *cmd) {
  char file[4200], name[64], copied[8400], sha[65], err[1024] = "out of memory";
  if (!path_table_copy(run, file, sizeof file, name, sizeof name)) {
    char *text = sq_run_to_ini(run);
    if (!text) cli_err("squama %s: %s\n", cmd, err);
    return text;
  }
  snprintf(copied, sizeof copied, "%s/%s", od->tmp, name);
  sqRun *copy = NULL;
  char *text = NULL;
  if (out_copy(file, od, name, err, sizeof err) == 0 && (copy = sq_run_copy(run)) &&
      sq_file_sha256(copied, sha, err, sizeof err) == SQ_OK &&
      sq_run_set(copy, "path.file", name, err, sizeof err) == SQ_OK &&
      sq_run_set(copy, "path.sha256", sha, err, sizeof err) == SQ_OK)
    text = sq_run_to_ini(copy);
  sq_run_free(copy);
  if (!text && err[0]) cli_err("squama %s: %s\n", cmd, err); /* (a write failure was said) */
  return text;
}

/* 1 if file is the run.ini record of a command that writes no run file
 * (cantilever, estimate-k, scales-needed: "# squama CMD: ..."), its name
 * in name. */
static int record_of(const char *file, char *name, size_t n) {
  FILE *f = fopen(file, "r");
  char line[256] = "", word[32] = "";
  if (!f) return 0;
  int got = fgets(line, sizeof line, f) != NULL;
  fclose(f);
  if (!got || sscanf(line, "# squama %31[a-z-]", word) != 1) return 0;
  if (strcmp(word, "cantilever") && strcmp(word, "estimate-k") && strcmp(word, "scales-needed"))
    return 0;
  snprintf(name, n, "%s", word);
  return 1;
}

void cli_load_error(const char *cmd, const char *file, const char *err) {
  char rec[32];
  if (record_of(file, rec, sizeof rec))
    cli_err("squama %s: %s is the record of a squama %s folder (its options), not a run file: "
            "rerun it with its command line (command = ...)\n",
            cmd, file, rec);
  else
    cli_err("squama %s: %s\n", cmd, err);
}

int load_run_with_sets(const char *file, const char **sets, int nsets, sqRun **run,
                       const char *cmd) {
  char err[1024] = "";
  sqStatus st = sq_run_load(file, run, err, sizeof err);
  if (st != SQ_OK) {
    cli_load_error(cmd, file, err);
    return st == SQ_ERR_IO ? EXIT_INPUT : cli_exit_for(st); /* an unreadable input is bad input */
  }
  int rc = apply_sets(*run, sets, nsets, cmd);
  if (rc != EXIT_OK) {
    sq_run_free(*run);
    *run = NULL;
  }
  return rc;
}

static void write_summary(FILE *f, const sqRun *run, const sqRunResult *res) {
  const char *const *cols;
  int n = sq_run_columns(run, SQ_SHOW_SUMMARY, &cols);
  for (int i = 0; i < n; i++) fprintf(f, "%s%s", i ? "," : "", cols[i]);
  fputc('\n', f);
  for (int i = 0; i < n; i++) {
    if (i) fputc(',', f);
    csv_value(f, sq_result_find(res, cols[i]));
  }
  fputc('\n', f);
}

/* What a run folder may hold: what run_to_dir, plot, draw and animate write
 * there (an earlier run, replaced as a whole). */
static const char *const run_names[] = {"timeseries.csv", "frames.csv",  "summary.csv",
                                        "timing.csv",     "run.ini",     "path_table.*",
                                        "path_table", /* a table without extension */
                                        "scales.csv",     "*.png",       "*.svg",
                                        "*.pdf",          "*.mp4",       "*.gif",
                                        "animation_frames", NULL};

/* run.ini: provenance, then the run; a path table is copied beside it as
 * path_table.EXT and named by its sha256, so OUT/run.ini reruns alone. */
static int write_run_ini(const sqRun *run, OutDir *od, int argc, char **argv, const char *cmd) {
  OutFile ini;
  char *text = run_ini_recorded(run, od, cmd);
  if (!text || out_dir_file(od, &ini, "run.ini") != 0) {
    sq_free(text);
    return -1;
  }
  fprintf(ini.f, "# squama run: the fully resolved parameters of this folder\n");
  out_provenance(ini.f, argc, argv);
  fprintf(ini.f, "\n%s", text);
  sq_free(text);
  return out_commit(&ini);
}

int run_to_dir(const sqRun *run, const char *dir, int flags, int argc, char **argv,
               sqRunResult *res_out, const char *cmd) {
  char cerr[1024] = "";
  sqStatus cst = sq_run_check(run, cerr, sizeof cerr);
  if (cst != SQ_OK) { /* refused before anything is written */
    cli_err("squama %s: %s\n", cmd, cerr);
    return cli_exit_for(cst);
  }
  char notes[4096]; /* header units applied, frames skipped or dropped: said, not refused */
  if (sq_run_notes(run, notes, sizeof notes) > 0)
    for (char *l = strtok(notes, "\n"); l; l = strtok(NULL, "\n"))
      cli_err("squama %s: note: %s\n", cmd, l);
  OutDir od;
  int rc = out_dir_begin(&od, dir, cmd, run_names);
  if (rc != EXIT_OK) return rc;
  OutFile ts, fr, sm, tm;
  if (out_dir_file(&od, &ts, "timeseries.csv") != 0) goto fail;
  if (out_dir_file(&od, &fr, "frames.csv") != 0) {
    out_abort(&ts);
    goto fail;
  }
  fprintf(fr.f, "t_s,body,node,x_mm,y_mm\n");
  RunOut o;
  memset(&o, 0, sizeof o);
  o.ts = ts.f;
  o.fr = fr.f;
  o.tty = isatty(2);
  o.quiet = flags & RUN_QUIET;
  o.last_print = -1.0;
  o.od = &od;
  sqRunCallbacks cb = {on_sample, on_frame, on_progress, &o, &cli_interrupted, on_table};
  cli_signals_catch();
  sqRunResult res;
  char err[1024] = "";
  sqStatus st = sq_run_execute(run, &cb, &res, err, sizeof err);
  cli_signals_release();
  cli_progress_done();
  if (st == SQ_ERR_INPUT || st == SQ_ERR_IO || st == SQ_ERR_NOMEM) {
    out_abort(&ts);
    out_abort(&fr);
    for (int k = 0; k < o.ntables; k++) out_abort(&o.tables[k]);
    out_dir_abort(&od);
    cli_err("squama %s: %s\n", cmd, err);
    return cli_exit_for(st);
  }
  /* a failed write stopped the run (the callbacks said so): nothing of it is kept */
  int bad = 0;
  if (out_commit(&ts) != 0) bad = 1;
  if (out_commit(&fr) != 0) bad = 1;
  for (int k = 0; k < o.ntables; k++)
    if (bad) out_abort(&o.tables[k]); else if (out_commit(&o.tables[k]) != 0) bad = 1;
  if (bad) goto fail;
  if (out_dir_file(&od, &sm, "summary.csv") != 0) goto fail;
  write_summary(sm.f, run, &res);
  if (out_commit(&sm) != 0) goto fail;
  if (out_dir_file(&od, &tm, "timing.csv") != 0) goto fail;
  fprintf(tm.f, "wall_s\n%.3f\n", res.wall_s);
  if (out_commit(&tm) != 0 || write_run_ini(run, &od, argc, argv, cmd) != 0) goto fail;
  int figs = st != SQ_ERR_INTERRUPTED && !(flags & RUN_NO_FIGURES);
  long io0 = fig_io_failures();
  if (figs) figures_for(od.tmp, od.dir, 1, 1); /* into the new folder, which appears with them */
  if (fig_io_failures() != io0) goto fail; /* a figure not written, as any file: as it was */
  if (out_dir_commit(&od) != 0) return EXIT_RUNTIME;
  if (figs && !(flags & RUN_QUIET)) cli_err("figures: %s/*.png, *.svg, *.pdf\n", dir);
  if (res_out) *res_out = res;
  if (st != SQ_OK) {
    cli_err("squama %s: %s: %s\n", cmd, sq_status_name(st), res.message);
    return st == SQ_ERR_INTERRUPTED ? EXIT_RUNTIME : EXIT_NUMERICAL;
  }
  return EXIT_OK;
fail: /* (a fit's or a study's run folder is inside a temporary one of its own) */
  if (!strcmp(cmd, "run")) cli_err("squama %s: %s is as it was before this run\n", cmd, dir);
  out_dir_abort(&od);
  return EXIT_RUNTIME;
}

int run_shows(const sqRun *run, unsigned which, const char *name) {
  const char *const *cols;
  int nc = sq_run_columns(run, which, &cols);
  for (int i = 0; i < nc; i++)
    if (!strcmp(cols[i], name)) return 1;
  return 0;
}

/* The run's outcome in one line on stderr: the paper's engagement values,
 * or, for a kind without them (the belly), its summary values up to
 * end_reason as they are named in summary.csv. */
static void closing_line(const sqRun *run, const sqRunResult *res) {
  const char *const *cols;
  int nc = sq_run_columns(run, SQ_SHOW_SUMMARY, &cols);
  if (run_shows(run, SQ_SHOW_SUMMARY, "max_horizontal_disp_mm")) {
    double dx = sq_result_number(res, "max_horizontal_disp_mm"), pf = sq_result_number(res, "peak_F_N");
    if (isnan(dx) && isnan(pf)) /* no contact: nothing to give (not 'nan mm') */
      cli_err("engaged %s, no contact, ", sq_result_number(res, "engaged") != 0.0 ? "yes" : "no");
    else
      cli_err("engaged %s, max horizontal displacement %.4g mm, peak F %.4g N, ",
              sq_result_number(res, "engaged") != 0.0 ? "yes" : "no", dx, pf);
  } else {
    for (int i = 0; i < nc && strcmp(cols[i], "end_reason"); i++) {
      const sqValue *v = sq_result_find(res, cols[i]);
      if (!v) continue;
      if (v->kind == SQ_VALUE_BOOL)
        cli_err("%s %s, ", cols[i], v->number != 0.0 ? "yes" : "no");
      else if (v->kind == SQ_VALUE_TEXT)
        cli_err("%s %s, ", cols[i], v->text);
      else
        cli_err("%s %.4g, ", cols[i], v->number);
    }
  }
  cli_err("end: %s (%.0f steps, %.2f s)\n", res->end_reason,
          sq_result_number(res, "steps"), res->wall_s);
}

int cmd_run(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&run_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  if (cli_opt(&run_cmd, &a, "keys")) {
    /* each kind by the upper-case first letter of its name */
    char name[128], other[128];
    const char *unit, *doc;
    printf("%-34s %-10s %-6s %-18s %s\n", "key", "unit", "kinds", "range", "meaning");
    for (int i = 0; sq_run_key(NULL, i, name, sizeof name, &unit, &doc); i++) {
      char in[16] = "";
      for (int k = 0; sq_run_kind_name(k) && k < 15; k++)
        for (int j = 0; sq_run_key(sq_run_kind_name(k), j, other, sizeof other, NULL, NULL); j++)
          if (!strcmp(name, other)) {
            in[strlen(in)] = (char)toupper((unsigned char)sq_run_kind_name(k)[0]);
            break;
          }
      char range[48] = "-";
      double lo, hi;
      if (sq_run_key_range(name, &lo, &hi)) snprintf(range, sizeof range, "%g..%g", lo, hi);
      printf("%-34s %-10s %-6s %-18s %s\n", name, *unit ? unit : "-", in, range, doc);
    }
    printf("kinds:");
    for (int k = 0; sq_run_kind_name(k); k++)
      printf("%s %c %s", k ? "," : "", toupper((unsigned char)sq_run_kind_name(k)[0]),
             sq_run_kind_name(k));
    printf("\n");
    cli_args_free(&a);
    return EXIT_OK;
  }
  const char *dk = cli_opt(&run_cmd, &a, "defaults");
  if (dk) { /* a kind's defaults, as sq_run_new makes them */
    sqRun *r = NULL;
    char err[512];
    if (sq_run_new(dk, ".", &r, err, sizeof err) != SQ_OK) {
      cli_err("squama run: --defaults: %s\n", err);
      cli_args_free(&a);
      return EXIT_INPUT;
    }
    char *ini = sq_run_to_ini(r);
    if (ini) fputs(ini, stdout);
    sq_free(ini);
    sq_run_free(r);
    cli_args_free(&a);
    return ini ? EXIT_OK : EXIT_RUNTIME;
  }
  const char *out = cli_opt(&run_cmd, &a, "out");
  int flags = (cli_opt(&run_cmd, &a, "quiet") ? RUN_QUIET : 0) |
              (cli_opt(&run_cmd, &a, "no-figures") ? RUN_NO_FIGURES : 0);
  if (a.npos != 1 || !out) {
    cli_err("squama run: a run file and --out are required (squama run --help)\n");
    cli_args_free(&a);
    return EXIT_INPUT;
  }
  int nsets;
  const char **sets = cli_opts(&run_cmd, &a, "set", &nsets);
  sqRun *run;
  rc = load_run_with_sets(a.pos[0], sets, nsets, &run, "run");
  if (rc == EXIT_OK) {
    sqRunResult res;
    rc = run_to_dir(run, out, flags, argc, argv, &res, "run");
    if (rc == EXIT_OK && !(flags & RUN_QUIET)) closing_line(run, &res);
    sq_run_free(run);
  }
  cli_args_free(&a);
  return rc;
}
