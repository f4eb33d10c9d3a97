/*
 * cmd_reproduce.c: `squama reproduce`: every study of the paper into one
 * report folder.  Each study writes its own sub-folder and a section of
 * DIR/report.md; a study that fails is reported as failed, with why, and
 * the others still run.
 */
#include "cli.h"

#include <dirent.h>
#include <sys/stat.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <unistd.h>

static const CliOption repro_opts[] = {
    {"out", "DIR", "report folder (created)", 0},
    {"quick", NULL, "coarser settings, for smoke tests (about 2 minutes on 2 cores)", 0},
    {"studies", "LIST", "only these studies, comma separated (names above)", 0},
};

static const CliCommand repro_cmd = {
    "reproduce", "--out DIR [--quick] [--studies LIST]",
    "Runs every study of the paper that squama implements and writes\n"
    "DIR/report.md and DIR/report.html: for each study the paper's claim,\n"
    "squama's number and the difference, with its figures (PNG, SVG and PDF in the\n"
    "study's folder), and the version and git revision; every run's parameters\n"
    "are in its run.ini. A study that fails is reported as failed, with why, and\n"
    "the others still run (exit status 3 then).\n"
    "\n"
    "studies: cantilever (Fig. 3a), glass_arm (Fig. 3b), engagement (Figs. 4, 5),\n"
    "load_cell (Table 3 at its k), table2, table3 (fits), fig7 (sweep), scales (section 4),\n"
    "belly_wall (section 4 by simulation), anisotropy (a belly's friction both ways),\n"
    "fig7_refined (Fig. 7 refined at its crests), unprinted (the claims over a box of\n"
    "the parameters the paper does not print: Sobol indices)\n"
    "SQUAMA_EXAMPLES names the folder of the example run files and of paper/, the\n"
    "paper's printed numbers (default: the source tree's examples/)\n",
    repro_opts, (int)(sizeof repro_opts / sizeof repro_opts[0]), 0};

typedef struct {
  const char *name; /* also its folder in the report */
  const char *title;
  StudyFn run;
  const char *figs[4]; /* "folder/name|caption" of its figures, in the report */
} Study;

static const Study studies[] = {
    {"cantilever", "Cantilever validation (paper 3.6, Fig. 3a)", study_cantilever,
     {"cantilever/fig3a|Fig. 3a: pillar shape under a dead tip load, for the four models at each load"}},
    {"glass_arm", "Pillar calibration with a glass arm (paper 3.6, Fig. 3b)", study_glass_arm,
     {"glass_arm/fig3b|Fig. 3b: horizontal force against arm travel at each contact height; x marks "
      "the slide-off"}},
    {"engagement", "Scale-pillar engagement with and without an opening moment (Figs. 4, 5)",
     study_engagement,
     {"engagement/fig5|Fig. 5: base angle, overlap and pillar tip deflection against base travel, "
      "with (active) and without (passive) the opening moment, between centre lines and (_surface) "
      "between bodies of thickness; x marks the loss of contact",
      "engagement/active/fig4|Fig. 4, active: first contact, deepest engagement and last contact, to "
      "scale, with the contact force on the pillar",
      "engagement/passive/fig4|Fig. 4, passive: the same three moments"}},
    {"load_cell", "Load-cell engagement (paper 3.8, Table 3, at Table 3's k)", study_load_cell,
     {"load_cell/load_cell|Force on the load-cell arm and base angle against time, scales 1-4, "
      "rigid frictionless scale at the reproducing reading's fitted base and Table 3's k",
      "load_cell/scale1/fig4|Scale 1 on the load-cell arm (rigid, frictionless): first contact, "
      "lowest contact, end",
      "load_cell_faithful/load_cell|The same bases and k, the faithful reading (flexible scale, "
      "mu = 0.29)"}},
    {"table2", "Base stiffness from load-cell data (paper 3.7, Table 2)", study_table2, {NULL}},
    {"table3", "Fitting the load-cell engagement (paper 3.8, Table 3)", study_table3,
     {"table3/load_cell|The best-fit runs of scales 1-4, reproducing reading (rigid, frictionless)",
      "table3_faithful/load_cell|The best-fit runs of scales 1-4, faithful reading (flexible, mu = "
      "0.29)"}},
    {"fig7", "Free angle x base stiffness sweep (Fig. 7)", study_fig7,
     {"fig7/fig7|Fig. 7: base travel while engaged over the free angle and the base stiffness "
      "(centre lines, the paper's rule); vermillion cells with o anchored, grey cells with x failed, + "
      "marks the largest, the star the paper's best point",
      "fig7/surface/fig7|Fig. 7 with bodies of thickness (contact.geometry = surface)"}},
    {"scales", "Scales needed to hold the snake (section 4)", study_scales, {NULL}},
    {"belly_wall", "Section 4 by simulation: a whole belly on a vertical wall", study_belly_wall,
     {NULL}},
    {"anisotropy", "Friction anisotropy of a belly over pillars: backward over forward",
     study_anisotropy,
     {"anisotropy/anisotropy|mu_eff backward over forward (log2) over the pillars' pitch and "
      "height, for active and passive scales; the circle marks the paper's pillars"}},
    {"fig7_refined", "Fig. 7 refined at its crests: the best free angle of every k",
     study_fig7_refined,
     {"fig7_refined/fig7|Fig. 7 refined where the map changes (cells at their own size); the white "
      "line joins the crests of crest.csv"}},
    {"unprinted", "What survives the unprinted parameters", study_unprinted,
     {"unprinted/active/sobol|Sobol indices of the active scale's engagement, peak force and "
      "engagement over the box",
      "unprinted/passive/sobol|The same for the passive scale"}},
};

#define NSTUDIES ((int)(sizeof studies / sizeof studies[0]))

/* Run a study with its stderr captured (and passed on), so that a failure's
 * reason can go into the report. */
static int run_captured(const Study *st, const char *out, int quick, FILE *md, const Paper *paper,
                        int argc, char **argv, char *why, size_t why_sz) {
  why[0] = '\0';
  FILE *cap = tmpfile();
  int saved = -1;
  fflush(stderr);
  if (cap && (saved = dup(2)) >= 0) dup2(fileno(cap), 2);
  int rc = st->run(out, quick, md, paper, argc, argv);
  fflush(stderr);
  if (saved >= 0) {
    dup2(saved, 2);
    close(saved);
  }
  if (cap) {
    rewind(cap);
    char line[2048];
    size_t used = 0;
    while (fgets(line, sizeof line, cap)) {
      fputs(line, stderr);
      if (strncmp(line, "squama", 6) == 0 && used + strlen(line) + 1 < why_sz) { /* the messages */
        memcpy(why + used, line, strlen(line) + 1);
        used += strlen(line);
      }
    }
    fclose(cap);
  }
  return rc;
}

/* Which integrator made a study's numbers: the [integrator] sections of the
 * run files its runs wrote (run.ini, sweep_spec.ini, fit.ini under the
 * study's folder; the cantilever's [cantilever] integrator and dt_s_at_*),
 * grouped by setting. */
typedef struct {
  char desc[256];
  char where[400];
  int count;
} MethodNote;

static void method_of_file(const char *path, const char *rel, MethodNote *notes, int *nn, int max) {
  FILE *f = fopen(path, "r");
  if (!f) return;
  char line[512], method[40] = "", dt[40] = "", atol[40] = "", rtol[40] = "";
  int in = 0; /* 1 in [integrator], 2 in [cantilever] */
  while (fgets(line, sizeof line, f)) {
    char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '[') {
      in = strncmp(p, "[integrator]", 12) == 0 ? 1 : strncmp(p, "[cantilever]", 12) == 0 ? 2 : 0;
      continue;
    }
    char key[40], val[40];
    if (!in || sscanf(p, "%39[a-zA-Z0-9_.] = %39s", key, val) != 2) continue;
    if (strcmp(key, in == 1 ? "method" : "integrator") == 0)
      snprintf(method, sizeof method, "%s", val);
    if (in == 2 && strncmp(key, "dt_s_at_", 8) == 0 && !dt[0]) snprintf(dt, sizeof dt, "%s", val);
    if (strcmp(key, "dt_s") == 0) snprintf(dt, sizeof dt, "%s", val);
    if (strcmp(key, "abs_tol") == 0) snprintf(atol, sizeof atol, "%s", val);
    if (strcmp(key, "rel_tol") == 0) snprintf(rtol, sizeof rtol, "%s", val);
  }
  fclose(f);
  if (!method[0]) return;
  char desc[256];
  if (strcmp(method, "rk4") == 0)
    snprintf(desc, sizeof desc, "RK4 at dt = %s s", dt);
  else if (strcmp(method, "implicit") == 0)
    snprintf(desc, sizeof desc, "implicit (ARKODE ESDIRK with contact events), abs_tol %s, rel_tol %s",
             atol, rtol);
  else if (strcmp(method, "auto") == 0)
    snprintf(desc, sizeof desc, "auto (implicit at abs_tol %s, rel_tol %s; RK4 at dt = %s s where its "
             "steps would be short)", atol, rtol, dt);
  else
    snprintf(desc, sizeof desc, "%s, abs_tol %s, rel_tol %s", method, atol, rtol);
  int k = 0;
  while (k < *nn && strcmp(notes[k].desc, desc) != 0) k++;
  if (k == *nn) {
    if (*nn == max) return;
    memset(&notes[k], 0, sizeof notes[k]);
    snprintf(notes[k].desc, sizeof notes[k].desc, "%s", desc);
    (*nn)++;
  }
  size_t used = strlen(notes[k].where);
  if (notes[k].count < 4 && used + strlen(rel) + 5 < sizeof notes[k].where)
    snprintf(notes[k].where + used, sizeof notes[k].where - used, "%s`%s`", used ? ", " : "", rel);
  notes[k].count++;
}

static void methods_walk(const char *dir, const char *rel, int depth, MethodNote *notes, int *nn,
                         int max) {
  struct dirent **list = NULL;
  int n = depth < 6 ? scandir(dir, &list, NULL, alphasort) : -1; /* sorted: the same report each time */
  for (int i = 0; i < n; i++) {
    const char *name = list[i]->d_name;
    char path[4400], r[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(r, sizeof r, "%s%s%s", rel, rel[0] ? "/" : "", name);
    struct stat sb;
    if (name[0] == '.')
      ;
    else if (strcmp(name, "run.ini") == 0 || strcmp(name, "sweep_spec.ini") == 0 ||
             strcmp(name, "fit.ini") == 0)
      method_of_file(path, r, notes, nn, max);
    else if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
      methods_walk(path, r, depth + 1, notes, nn, max);
  }
  for (int i = 0; i < n; i++) free(list[i]);
  free(list);
}

static void methods_note(FILE *md, const char *out, const char *study) {
  MethodNote notes[8];
  int nn = 0;
  char dir[4200];
  snprintf(dir, sizeof dir, "%s/%s", out, study);
  methods_walk(dir, study, 0, notes, &nn, 8);
  if (nn == 0) return;
  fprintf(md, "Integrator%s: ", nn > 1 ? "s" : "");
  for (int k = 0; k < nn; k++)
    fprintf(md, "%s%s (%s%s)", k ? "; " : "", notes[k].desc, notes[k].where,
            notes[k].count > 4 ? ", ..." : "");
  fprintf(md, ".\n\n");
}

int cmd_reproduce(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&repro_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&repro_cmd, &a, "out"), *only = cli_opt(&repro_cmd, &a, "studies");
  int quick = cli_opt(&repro_cmd, &a, "quick") != NULL;
  cli_args_free(&a);
  if (!out) {
    cli_err("squama reproduce: --out is required (squama reproduce --help)\n");
    return EXIT_INPUT;
  }
  if (out_refuse_file(out, "reproduce")) return EXIT_INPUT;
  Paper paper;
  char perr[1024];
  if (paper_load(&paper, perr, sizeof perr) != 0) {
    cli_err("squama reproduce: the paper's numbers: %s\n", perr);
    return EXIT_INPUT;
  }
  int want[NSTUDIES];
  for (int k = 0; k < NSTUDIES; k++) want[k] = only == NULL;
  if (only) {
    const char *p = only;
    int named = 0;
    while (*p) {
      while (*p == ' ' || *p == '\t') p++; /* "table2, scales" as "table2,scales" */
      const char *c = strchr(p, ',');
      size_t n = c ? (size_t)(c - p) : strlen(p);
      while (n > 0 && (p[n - 1] == ' ' || p[n - 1] == '\t')) n--;
      int found = 0;
      named++;
      for (int k = 0; k < NSTUDIES; k++)
        if (strlen(studies[k].name) == n && strncmp(studies[k].name, p, n) == 0) want[k] = found = 1;
      if (!found) {
        cli_err("squama reproduce: --studies: unknown study '%.*s'; the studies are", (int)n, p);
        for (int k = 0; k < NSTUDIES; k++) cli_err(" %s", studies[k].name);
        cli_err("\n");
        paper_free(&paper);
        return EXIT_INPUT;
      }
      if (!c) break;
      p = c + 1;
      if (!*p) { /* a trailing comma names an empty study, as a leading one does */
        cli_err("squama reproduce: --studies '%s': an empty name after the last comma\n", only);
        paper_free(&paper);
        return EXIT_INPUT;
      }
    }
    if (named == 0) {
      cli_err("squama reproduce: --studies '': no study named; give one or more of");
      for (int k = 0; k < NSTUDIES; k++) cli_err(" %s", studies[k].name);
      cli_err("\n");
      paper_free(&paper);
      return EXIT_INPUT;
    }
  }
  /* an earlier report may be there (its studies' folders are replaced
   * one by one), nothing else: not a run's folder, not the user's files */
  const char *own[NSTUDIES + 5];
  int nown = 0;
  own[nown++] = "report.md";
  own[nown++] = "report.html";
  own[nown++] = "*_faithful"; /* table3's and load_cell's second reading */
  for (int k = 0; k < NSTUDIES; k++) own[nown++] = studies[k].name;
  own[nown] = NULL;
  struct stat osb;
  if (stat(out, &osb) == 0 && S_ISDIR(osb.st_mode) &&
      (rc = out_refuse_foreign(out, "reproduce", own,
                               "a report folder holds report.md, report.html and its studies' "
                               "folders only")) != EXIT_OK) {
    paper_free(&paper);
    return rc;
  }
  char *mdtext = NULL;
  size_t mdlen = 0;
  FILE *md = NULL;
  if (out_mkdir_p(out) != 0) {
    cli_err("squama reproduce: cannot create folder %s: %s\n", out, out_reason());
  } else {
    out_clean_stale(out); /* the report's temporary files of a killed reproduce */
    if (!(md = open_memstream(&mdtext, &mdlen))) cli_err("squama reproduce: out of memory\n");
  }
  if (!md) {
    paper_free(&paper);
    return EXIT_RUNTIME;
  }
  fprintf(md, "# squama: reproduction of Marvi, Cook, Streator, Hu\n\n");
  fprintf(md, "*Snakes move their scales to increase friction*: every table and figure the paper's "
              "model makes, rebuilt by squama %s (git revision %s)%s, next to the paper's own numbers.\n\n",
          sq_version(), sq_git_revision(), quick ? " with the quick settings" : "");
  fprintf(md, "Command: `");
  for (int i = 0; i < argc; i++) fprintf(md, "%s%s", i ? " " : "", argv[i]);
  fprintf(md, "`. Every run's parameters are in its folder's `run.ini` (with the version, revision "
              "and command that made it); the model and its readings of the paper are in "
              "`docs/model.md`.\n\n");
  int nrun = 0, failed = 0;
  char failed_names[512] = "";
  for (int k = 0; k < NSTUDIES; k++) nrun += want[k];
  /* SIGINT/SIGTERM: the study running stops at its next step, the rest are
   * not started, and the report says so */
  cli_signals_catch();
  int interrupted = 0;
  for (int k = 0, i = 0; k < NSTUDIES; k++) {
    if (!want[k]) continue;
    const Study *st = &studies[k];
    if (cli_interrupted) {
      if (!interrupted) fprintf(md, "## Interrupted\n\nThe reproduction was interrupted (SIGINT or "
                                    "SIGTERM); these studies were not run:");
      fprintf(md, " %s", st->name);
      interrupted++;
      continue;
    }
    cli_err("[%d/%d] %s ...\n", ++i, nrun, st->title);
    fprintf(md, "## %s\n\n", st->title);
    char why[4096];
    rc = run_captured(st, out, quick, md, &paper, argc, argv, why, sizeof why);
    if (rc != EXIT_OK) {
      failed++;
      snprintf(failed_names + strlen(failed_names), sizeof failed_names - strlen(failed_names),
               "%s%s", failed > 1 ? ", " : "", st->name);
      fprintf(md, "\n\n**FAILED** (exit status %d: %s).%s\n\n", rc,
              rc == EXIT_INPUT ? "bad input" : rc == EXIT_NUMERICAL ? "numerical failure" : "runtime error",
              why[0] ? " Its messages:" : " It printed no message.");
      if (why[0]) fprintf(md, "```\n%s```\n\n", why);
      cli_err("[%d/%d] %s FAILED (exit %d)\n", i, nrun, st->name, rc);
      continue;
    }
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/%s", out, st->name);
    /* each run drew its own figures; add the one of the study's runs together */
    plot_runs_together(sub, 1);
    fprintf(md, "\n");
    methods_note(md, out, st->name);
    for (int j = 0; j < 4 && st->figs[j]; j++) {
      const char *bar = strchr(st->figs[j], '|');
      char rel[256], png[300];
      snprintf(rel, sizeof rel, "%.*s", (int)(bar - st->figs[j]), st->figs[j]);
      snprintf(png, sizeof png, "%s.png", rel);
      if (out_exists(out, png))
        fprintf(md, "![%s](%s.png)\n\n*%s* ([SVG](%s.svg), [PDF](%s.pdf))\n\n", bar + 1, rel, bar + 1,
                rel, rel);
      else
        fprintf(md, "*%s*: the figure %s.png could not be drawn.\n\n", bar + 1, rel);
    }
  }
  cli_signals_release();
  paper_free(&paper);
  if (interrupted) fprintf(md, ".\n\n");
  char not_run[64] = "";
  if (interrupted) snprintf(not_run, sizeof not_run, "; %d not run (interrupted)", interrupted);
  fprintf(md, "## Summary\n\n%d of %d studies ok%s%s%s.\n", nrun - failed - interrupted, nrun,
          failed ? "; failed: " : "; none failed", failed_names, not_run);
  if (fclose(md) != 0) {
    free(mdtext);
    return EXIT_RUNTIME;
  }
  OutFile o;
  int werr = out_open(&o, out, "report.md") != 0;
  if (!werr) {
    fwrite(mdtext, 1, mdlen, o.f);
    werr = out_commit(&o) != 0;
  }
  if (!werr) werr = report_html(out, mdtext, mdlen) != 0;
  free(mdtext);
  if (werr) return EXIT_RUNTIME;
  cli_err("report: %s/report.md, %s/report.html (%d of %d studies ok%s%s%s)\n", out, out,
          nrun - failed - interrupted, nrun, failed ? "; failed: " : "", failed_names, not_run);
  return interrupted || cli_interrupted ? EXIT_RUNTIME : failed ? EXIT_NUMERICAL : EXIT_OK;
}
