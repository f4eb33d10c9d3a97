/* cmd_run.c: `squama run FILE --out DIR [--set section.key=value ...]`. */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char help[] =
    "usage: squama run FILE.ini --out DIR [--set section.key=value ...] [--quiet] [--no-figures]\n"
    "\n"
    "Runs a run file (docs/run-files.md): an engagement of a scale with a pillar,\n"
    "a glass arm pushing a pillar, or a scale on the load-cell arm.  Writes\n"
    "  DIR/timeseries.csv  one row per output interval\n"
    "  DIR/summary.csv     one row: engagement, forces, end reason, cost\n"
    "  DIR/frames.csv      every body's nodes at each frame time (for drawing)\n"
    "  DIR/run.ini         the fully resolved parameters, version and revision\n"
    "\n"
    "  --set K=V   override a key, e.g. --set scale.k_base_Nmm_per_rad=5.12\n"
    "  --quiet     no progress display\n"
    "  --no-figures  do not draw fig4/fig5 (or fig3b, load_cell) PNG and SVG\n"
    "  --keys      list every run-file key with its unit and meaning\n"
    "exit status: 0 done, 2 bad input (nothing written), 3 numerical failure\n"
    "(the files are still written, ending where the failure happened)\n";

/* set by SIGINT/SIGTERM; the run stops at its next step and keeps its rows
 * (int is sig_atomic_t on the platforms squama supports) */

typedef struct {
  FILE *ts, *fr;
  const char *names[SQ_MAX_BODIES];
  int tty, quiet;
  double last_print;
} RunOut;

static int on_sample(void *user, const sqSample *r) {
  RunOut *o = user;
  FILE *f = o->ts;
  double v[] = {r->t_s, r->base_x_mm, r->base_y_mm, r->base_disp_mm, r->base_angle_deg,
                r->scale_tip_x_mm, r->scale_tip_y_mm, r->pillar_tip_dx_mm, r->overlap_mm,
                r->F_N, r->W_N, r->contact_s_mm};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
    if (i) fputc(',', f);
    csv_num(f, v[i]);
  }
  fprintf(f, ",%d,%s\n", r->n_contacts, sq_contact_state_name(r->state));
  return ferror(f) ? 1 : 0;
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
  } else if (f - o->last_print >= 0.1 || f >= 1) {
    fprintf(stderr, "  %3.0f%%  t = %.4f s\n", 100 * f, t);
    o->last_print = f;
  }
}

/* Write the summary row; shared with other commands through cli.h. */
void write_summary(FILE *f, const sqRunSummary *s) {
  fprintf(f, "engaged,first_contact_t_s,lost_contact_t_s,max_horizontal_disp_mm,peak_F_N,"
             "min_contact_s_mm,end_reason,steps,rhs_evals,wall_s\n");
  fprintf(f, "%s,", s->engaged ? "true" : "false");
  csv_num(f, s->first_contact_t_s);
  fputc(',', f);
  csv_num(f, s->lost_contact_t_s);
  fputc(',', f);
  csv_num(f, s->max_horizontal_disp_mm);
  fputc(',', f);
  csv_num(f, s->peak_F_N);
  fputc(',', f);
  csv_num(f, s->min_contact_s_mm);
  fprintf(f, ",%s,%llu,%llu,%.3f\n", s->end_reason, (unsigned long long)s->steps,
          (unsigned long long)s->rhs_evals, s->wall_s);
}

int load_run_with_sets(const char *file, const char **sets, int nsets, sqRunDef *def,
                       const char *cmd) {
  char err[1024] = "";
  sqStatus st = sq_run_load(file, def, err, sizeof err);
  if (st != SQ_OK) {
    fprintf(stderr, "squama %s: %s\n", cmd, err);
    return st == SQ_ERR_IO ? EXIT_INPUT : cli_exit_for(st); /* an unreadable input is bad input */
  }
  for (int i = 0; i < nsets; i++) {
    char key[256];
    const char *eq = strchr(sets[i], '=');
    if (!eq || eq == sets[i] || (size_t)(eq - sets[i]) >= sizeof key) {
      fprintf(stderr, "squama %s: --set '%s': expected section.key=value\n", cmd, sets[i]);
      return EXIT_INPUT;
    }
    memcpy(key, sets[i], (size_t)(eq - sets[i]));
    key[eq - sets[i]] = '\0';
    if (sq_run_set(def, key, eq + 1, err, sizeof err) != SQ_OK) {
      fprintf(stderr, "squama %s: --set: %s\n", cmd, err);
      return EXIT_INPUT;
    }
  }
  if (sq_run_validate(def, err, sizeof err) != SQ_OK) {
    fprintf(stderr, "squama %s: %s: %s\n", cmd, file, err);
    return EXIT_INPUT;
  }
  return EXIT_OK;
}

int run_to_dir(const sqRunDef *def, const char *dir, int flags, int argc, char **argv,
               sqRunSummary *sum_out) {
  char cerr[1024] = "";
  sqStatus cst = sq_run_check(def, cerr, sizeof cerr);
  if (cst != SQ_OK) { /* refused before anything is written */
    fprintf(stderr, "squama run: %s\n", cerr);
    return cli_exit_for(cst);
  }
  if (out_mkdir_p(dir) != 0) {
    fprintf(stderr, "squama run: cannot create folder %s\n", dir);
    return EXIT_RUNTIME;
  }
  OutFile ts, fr, sm, ini;
  if (out_open(&ts, dir, "timeseries.csv") != 0) return EXIT_RUNTIME;
  if (out_open(&fr, dir, "frames.csv") != 0) {
    out_abort(&ts);
    return EXIT_RUNTIME;
  }
  fprintf(ts.f, "t_s,base_x_mm,base_y_mm,base_disp_mm,base_angle_deg,scale_tip_x_mm,"
                "scale_tip_y_mm,pillar_tip_dx_mm,overlap_mm,F_N,W_N,contact_s_mm,n_contacts,"
                "state\n");
  fprintf(fr.f, "t_s,body,node,x_mm,y_mm\n");
  RunOut o = {ts.f, fr.f, {0}, isatty(2), flags & RUN_QUIET, -1.0};
  sqRunCallbacks cb = {on_sample, on_frame, on_progress, &o, &cli_interrupted};
  cli_signals_catch();
  sqRunSummary sum;
  char err[1024] = "";
  sqStatus st = sq_run_execute(def, &cb, &sum, err, sizeof err);
  cli_signals_release();
  if (st == SQ_ERR_INPUT || st == SQ_ERR_IO || st == SQ_ERR_NOMEM) {
    out_abort(&ts);
    out_abort(&fr);
    fprintf(stderr, "squama run: %s\n", err);
    return cli_exit_for(st);
  }
  if (out_open(&sm, dir, "summary.csv") != 0 || out_open(&ini, dir, "run.ini") != 0) {
    out_abort(&ts);
    out_abort(&fr);
    return EXIT_RUNTIME;
  }
  write_summary(sm.f, &sum);
  fprintf(ini.f, "# squama run: the fully resolved parameters of this folder\n");
  out_provenance(ini.f, argc, argv);
  fprintf(ini.f, "\n");
  sq_run_write_ini(def, ini.f);
  if (out_commit(&ts) || out_commit(&fr) || out_commit(&sm) || out_commit(&ini)) return EXIT_RUNTIME;
  if (sum_out) *sum_out = sum;
  if (st != SQ_ERR_INTERRUPTED && !(flags & RUN_NO_FIGURES)) figures_for(dir, 1, flags & RUN_QUIET);
  if (st != SQ_OK) {
    fprintf(stderr, "squama run: %s: %s\n", sq_status_name(st), sum.message);
    return st == SQ_ERR_INTERRUPTED ? EXIT_RUNTIME : EXIT_NUMERICAL;
  }
  return EXIT_OK;
}

int cmd_run(int argc, char **argv) {
  Args a = {argc, argv, 2, "run"};
  const char *v, *out = NULL, *file = NULL;
  const char *sets[256];
  int nsets = 0, flags = 0, bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--out", &v, &bad)) {
      out = v;
    } else if (arg_take(&a, "--set", &v, &bad)) {
      if (!bad && nsets < 256) sets[nsets++] = v;
    } else if (arg_flag(&a, "--quiet")) {
      flags |= RUN_QUIET;
    } else if (arg_flag(&a, "--no-figures")) {
      flags |= RUN_NO_FIGURES;
    } else if (arg_flag(&a, "--keys")) {
      char name[128];
      const char *unit, *doc;
      printf("%-34s %-10s %s\n", "key", "unit", "meaning");
      for (int i = 0; sq_run_key(i, name, sizeof name, &unit, &doc); i++)
        printf("%-34s %-10s %s\n", name, *unit ? unit : "-", doc);
      return EXIT_OK;
    } else if (argv[a.i][0] != '-' && !file) {
      file = argv[a.i++];
    } else {
      fprintf(stderr, "squama run: unknown option '%s'\n%s", argv[a.i], help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (!file || !out) {
    fprintf(stderr, "squama run: a run file and --out are required\n%s", help);
    return EXIT_INPUT;
  }
  sqRunDef def;
  int rc = load_run_with_sets(file, sets, nsets, &def, "run");
  if (rc != EXIT_OK) return rc;
  sqRunSummary sum;
  rc = run_to_dir(&def, out, flags, argc, argv, &sum);
  if (rc == EXIT_OK && !(flags & RUN_QUIET))
    fprintf(stderr,
            "engaged %s, max horizontal displacement %.4g mm, peak F %.4g N, end: %s "
            "(%llu steps, %.2f s)\n",
            sum.engaged ? "yes" : "no", sum.max_horizontal_disp_mm, sum.peak_F_N, sum.end_reason,
            (unsigned long long)sum.steps, sum.wall_s);
  return rc;
}
