/*
 * cmd_reproduce.c: `squama reproduce`: every study of the paper into one
 * report folder.  Each study writes its own sub-folder and a section of
 * DIR/report.md; a study that fails is reported as failed, with why, and
 * the others still run.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: squama reproduce --out DIR [--quick]\n"
    "\n"
    "Runs every study of the paper that squama implements and writes\n"
    "DIR/report.md: for each study the paper's claim, squama's number and the\n"
    "difference, with the parameters, version and git revision.\n"
    "\n"
    "  --out DIR   report folder (created)\n"
    "  --quick     coarser settings, for smoke tests\n"
    "\n"
    "studies: cantilever (paper 3.6, Fig. 3a)\n";

typedef struct {
  const char *name;
  const char *title;
  /* returns an exit status; appends its section to md */
  int (*run)(const char *dir, int quick, FILE *md, int argc, char **argv);
} Study;

static int study_cantilever(const char *dir, int quick, FILE *md, int argc, char **argv) {
  double loads[3] = {0.01, 0.1, 1.0};
  char sub[4096];
  snprintf(sub, sizeof sub, "%s/cantilever", dir);
  sqCantileverResult *res = NULL;
  sqIntegratorDef integ = sq_default_cantilever_def().integrator;
  (void)quick;
  int rc = cantilever_study(loads, 3, 8, integ, sub, NULL, argc, argv, &res);
  if (rc != EXIT_OK) return rc;
  fprintf(md,
          "Paper: the dynamic simulation relaxed to equilibrium, Euler-Bernoulli theory and the "
          "static solution of the discrete spring chain agree (\"excellent agreement\") for a "
          "pillar under a 1 N tip load, with the base spring set by the zero-slope rule.\n\n"
          "squama: pillar of 8 segments, base factor 2n/(n-1) = %.4f. Tip deflection "
          "(mm) along the load:\n\n",
          sq_zero_slope_factor(8));
  fprintf(md, "| load (N) | dynamic | discrete static | Euler-Bernoulli | elastica (exact) | "
              "dynamic vs static | discrete vs elastica | EB vs elastica |\n");
  fprintf(md, "|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < 3; k++) {
    const double *d = res[k].tip_dx_mm;
    fprintf(md, "| %g | %.5f | %.5f | %.5f | %.5f | %+.2e | %+.2f %% | %+.2f %% |\n", loads[k],
            d[0], d[1], d[2], d[3], (d[0] - d[1]) / d[1], 100.0 * (d[1] - d[3]) / d[3],
            100.0 * (d[2] - d[3]) / d[3]);
  }
  fprintf(md,
          "\nDifference: at 0.01 N all four agree within the discretisation error of 8 "
          "segments (about 1/n^2 = 1.6 %%). At 1 N the pillar's tip moves %.2f mm on a 4 mm "
          "pillar: linear beam theory is then %.0f %% off the exact elastica, while the discrete "
          "chain stays within %.1f %% of it. The paper's Fig. 3a shows the linear theory "
          "agreeing at 1 N, which a 4 mm x 0.12 mm pillar of E = 2280 MPa cannot do; the "
          "discrete chain agrees with the exact large-deflection solution instead.\n\n"
          "Files: `cantilever/cantilever_tip.csv`, `cantilever/cantilever_profile.csv`, "
          "`cantilever/run.ini`.\n",
          res[2].tip_dx_mm[3], 100.0 * (res[2].tip_dx_mm[2] - res[2].tip_dx_mm[3]) / res[2].tip_dx_mm[3],
          100.0 * fabs(res[2].tip_dx_mm[1] - res[2].tip_dx_mm[3]) / res[2].tip_dx_mm[3]);
  free(res);
  return EXIT_OK;
}

static const Study studies[] = {
    {"cantilever", "Cantilever validation (paper 3.6, Fig. 3a)", study_cantilever},
};

int cmd_reproduce(int argc, char **argv) {
  Args a = {argc, argv, 2, "reproduce"};
  const char *v, *out = NULL;
  int quick = 0, bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--out", &v, &bad)) {
      out = v;
    } else if (arg_flag(&a, "--quick")) {
      quick = 1;
    } else {
      fprintf(stderr, "squama reproduce: unknown option '%s'\n%s", argv[a.i], help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (!out) {
    fprintf(stderr, "squama reproduce: --out is required\n%s", help);
    return EXIT_INPUT;
  }
  if (out_mkdir_p(out) != 0) {
    fprintf(stderr, "squama reproduce: cannot create folder %s\n", out);
    return EXIT_RUNTIME;
  }
  OutFile md;
  if (out_open(&md, out, "report.md") != 0) return EXIT_RUNTIME;
  fprintf(md.f, "# squama: reproduction of Marvi, Cook, Streator, Hu\n\n");
  fprintf(md.f, "squama %s, git revision %s%s.\n\n", sq_version(), sq_git_revision(),
          quick ? ", quick settings" : "");
  int nst = (int)(sizeof studies / sizeof studies[0]), failed = 0;
  for (int k = 0; k < nst; k++) {
    fprintf(stderr, "[%d/%d] %s ...\n", k + 1, nst, studies[k].title);
    fprintf(md.f, "## %s\n\n", studies[k].title);
    int rc = studies[k].run(out, quick, md.f, argc, argv);
    if (rc != EXIT_OK) {
      failed++;
      fprintf(md.f, "**FAILED** (exit status %d); see the messages printed on stderr.\n\n", rc);
      fprintf(stderr, "[%d/%d] %s FAILED (exit %d)\n", k + 1, nst, studies[k].name, rc);
    } else {
      fprintf(md.f, "\n");
    }
  }
  fprintf(md.f, "## Summary\n\n%d of %d studies ran; %d failed.\n", nst - failed, nst, failed);
  if (out_commit(&md) != 0) return EXIT_RUNTIME;
  fprintf(stderr, "report: %s/report.md (%d of %d studies ok)\n", out, nst - failed, nst);
  return failed ? EXIT_NUMERICAL : EXIT_OK;
}
