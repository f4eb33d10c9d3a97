/* main.c: the squama command-line tool: subcommand dispatch and help. */
#include "cli.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char usage[] =
    "squama: a snake's ventral scale catching on a flexible pillar\n"
    "        (Marvi, Cook, Streator, Hu: \"Snakes move their scales to increase friction\")\n"
    "\n"
    "usage: squama <command> [options]     squama <command> --help for its options\n"
    "\n"
    "commands:\n"
    "  reproduce   run every study of the paper into a report folder\n"
    "  describe    print a body's derived segment table (CSV, with units)\n"
    "  cantilever  the cantilever validation of paper 3.6 (Fig. 3a)\n"
    "  run         run a run file: engagement, glass arm, load cell or belly (Figs. 3b, 4, 5)\n"
    "  estimate-k  base stiffness from load-cell measurements (eq. 8, Table 2)\n"
    "  scales-needed  engaged scales that hold a snake (section 4)\n"
    "  sweep       a grid of runs over 1-3 parameters, threads and MPI (Fig. 7)\n"
    "  fit         fit run parameters to measured targets, NLopt (Table 3)\n"
    "  sensitivity Sobol indices of the engagement over a parameter box, threads and MPI\n"
    "  plot        draw the paper's figures from an earlier result folder (PNG, SVG, PDF)\n"
    "  draw        the bodies of a run at chosen times, with the contact force (Fig. 4)\n"
    "  animate     the whole run as an MP4 or GIF animation (ffmpeg)\n"
    "  version     print the version and git revision (also --version)\n"
    "  help CMD    the options of a command (also squama CMD --help)\n"
    "\n"
    "exit status: 0 success, 1 runtime (a file not written, the folder held by another sweep,\n"
    "interrupted), 2 bad input, 3 numerical failure\n"
    "docs: docs/cli.md, docs/model.md, docs/formats.md\n";

typedef struct {
  const char *name;
  int (*fn)(int, char **);
} Command;

static const Command commands[] = {
    {"describe", cmd_describe},   {"cantilever", cmd_cantilever}, {"reproduce", cmd_reproduce},
    {"run", cmd_run},             {"estimate-k", cmd_estimate_k}, {"scales-needed", cmd_scales_needed},
    {"sweep", cmd_sweep},         {"fit", cmd_fit},               {"plot", cmd_plot},
    {"draw", cmd_draw},           {"animate", cmd_animate},       {"sensitivity", cmd_sensitivity},
};
#define NCOMMANDS ((int)(sizeof commands / sizeof commands[0]))

static int version(void) {
  printf("squama %s (git %s)%s%s\n", sq_version(), sq_git_revision(),
#ifdef _OPENMP
         " openmp",
#else
         "",
#endif
#ifdef SQUAMA_HAVE_MPI
         " mpi"
#else
         ""
#endif
  );
  return EXIT_OK;
}

/* OMP_NUM_THREADS as OpenMP reads it (a count, or a list of counts per
 * nesting level), checked before OpenMP does: libgomp crashes on a count
 * it cannot start, libomp aborts on text.  0 if it is usable or unset. */
static int bad_thread_env(const char *cmd) {
  const char *v = getenv("OMP_NUM_THREADS");
  if (!v || !*v) return 0;
  const char *p = v;
  for (;;) {
    while (*p == ' ' || *p == '\t') p++;
    char *end;
    errno = 0;
    long n = strtol(p, &end, 10);
    if (end == p || errno || n < 1 || n > 1024) break;
    p = end;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '\0') return 0;
    if (*p++ != ',') break;
  }
  cli_err(
          "squama %s: OMP_NUM_THREADS = '%.60s': a whole number of threads from 1 to 1024 (or a "
          "list of them, one per nesting level); correct or unset it\n",
          cmd, v);
  return 1;
}

int main(int argc, char **argv) {
  /* The CLI's clock reads UTC: cairo stamps a PDF with the time in the
   * local zone's form (Z in UTC, +HH'MM elsewhere, another length), so only
   * in one zone does a figure have the same bytes on every machine; set
   * here, before any thread (OpenMP, MPI) exists, and read by nothing else. */
  setenv("TZ", "UTC0", 1);
  tzset();
  if (argc < 2) {
    fputs(usage, stderr);
    return EXIT_INPUT;
  }
  const char *c = argv[1];
  if (strcmp(c, "--help") == 0 || strcmp(c, "-h") == 0 || (strcmp(c, "help") == 0 && argc == 2)) {
    fputs(usage, stdout);
    return EXIT_OK;
  }
  if ((strcmp(c, "version") == 0 && argc > 2 &&
       (strcmp(argv[2], "--help") == 0 || strcmp(argv[2], "-h") == 0)) ||
      (strcmp(c, "help") == 0 && argc > 2 && strcmp(argv[2], "version") == 0)) {
    printf("usage: squama version\nPrints the version, the git revision and the features built "
           "in (openmp, mpi).\n");
    return EXIT_OK;
  }
  if (strcmp(c, "help") == 0 && argc > 2 && strcmp(argv[2], "help") == 0) {
    fputs(usage, stdout);
    return EXIT_OK;
  }
  if (strcmp(c, "version") == 0 || strcmp(c, "--version") == 0) return version();
  if (strcmp(c, "help") == 0) { /* squama help CMD: CMD --help */
    for (int i = 0; i < NCOMMANDS; i++)
      if (strcmp(argv[2], commands[i].name) == 0) {
        char *av[] = {argv[0], argv[2], "--help", NULL};
        return commands[i].fn(3, av);
      }
    cli_err("squama help: unknown command '%s' (squama --help lists them)\n", argv[2]);
    return EXIT_INPUT;
  }
  for (int i = 0; i < NCOMMANDS; i++)
    if (strcmp(c, commands[i].name) == 0) {
      /* the commands that run points on OpenMP threads */
      int threaded = !strcmp(c, "sweep") || !strcmp(c, "sensitivity") || !strcmp(c, "reproduce");
      for (int k = 2; k < argc; k++) /* --help reads no threads */
        if (!strcmp(argv[k], "--help") || !strcmp(argv[k], "-h")) threaded = 0;
      if (threaded && bad_thread_env(c)) return EXIT_INPUT;
      cli_set_command(commands[i].name);
      return commands[i].fn(argc, argv);
    }
  cli_err("squama: unknown command '%s' (squama --help lists them)\n", c);
  return EXIT_INPUT;
}
