/*
 * cmd_plot.c: `squama plot`, `squama draw` and `squama animate`: figures
 * from the CSV files of an earlier run, sweep, cantilever or reproduce.
 */
#include "cli.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const CliOption plot_opts[] = {
    {"metric", "COLUMN", "the sweep.csv column to map (default max_horizontal_disp_mm, or for a "
                         "kind without it the first numeric result column: mu_eff, "
                         "final_opening_deg)", 0},
    {"quiet", NULL, "do not list the figures written", 0},
};

static const CliCommand plot_cmd = {
    "plot", "DIR [--metric COLUMN] [--quiet]",
    "Draws every figure the CSV files in DIR (and in its sub-folders, two levels\n"
    "down) allow, as DIR/NAME.png, DIR/NAME.svg and DIR/NAME.pdf:\n"
    "  cantilever_profile.csv            fig3a: deflection vs height, four models, per load\n"
    "  glass-arm run folders             fig3b: force vs arm travel, slide-off marked\n"
    "  engagement run folders            fig5: base angle, overlap, pillar tip vs travel\n"
    "  load-cell run folders             load_cell: force and opening vs time\n"
    "  belly run folders                 belly: resisting force, normal load, engaged\n"
    "                                    and anchored scales vs travel\n"
    "  sweep.csv                         fig7: heat map of a 2-parameter sweep (a line\n"
    "                                    for 1), colour bar, failed points grey with x\n"
    "  sobol.csv                         sobol: Sobol indices S1 and ST with intervals\n"
    "A folder whose sub-folders hold runs of one kind gets one figure of them all.\n",
    plot_opts, (int)(sizeof plot_opts / sizeof plot_opts[0]), 1};

static const CliOption draw_opts[] = {
    {"at", "T1,T2,...", "up to 16 times (s)", 0},
    {"name", "NAME", "file name without extension (default fig4)", 0},
    {"quiet", NULL, "do not list the figure written", 0},
};

static const CliCommand draw_cmd = {
    "draw", "DIR [--at T1,T2,...] [--name NAME] [--quiet]",
    "Draws the bodies of the run in DIR (frames.csv, timeseries.csv) to scale at\n"
    "the frames nearest the given times (s), with the contact force on the pillar\n"
    "(or arm) as an arrow, into DIR/NAME.png, .svg and .pdf (Fig. 4). Without --at:\n"
    "first contact, deepest engagement (lowest contact on the pillar) and last\n"
    "contact.  A belly run is drawn on its surface, one panel a time, into\n"
    "DIR/belly_frames (default name).\n",
    draw_opts, (int)(sizeof draw_opts / sizeof draw_opts[0]), 1};

static const CliOption animate_opts[] = {
    {"fps", "F", "frames per second of the animation (default 25)", 0},
    {"max-frames", "N", "at most N frames, evenly spaced in the run (default 400)", 0},
    {"gif", NULL, "an animated GIF instead of MP4", 0},
    {"quiet", NULL, "no progress display", 0},
};

static const CliCommand animate_cmd = {
    "animate", "DIR [--fps F] [--max-frames N] [--gif] [--quiet]",
    "Draws every frame of the run in DIR (frames.csv) and joins them with ffmpeg\n"
    "into DIR/engagement.mp4 (H.264; a belly run's DIR/belly.mp4), or .gif with\n"
    "--gif. Without\n"
    "ffmpeg on PATH the frames are kept in DIR/animation_frames/ and the command\n"
    "says so and exits 1.\n",
    animate_opts, (int)(sizeof animate_opts / sizeof animate_opts[0]), 1};

static int is_dir(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Parse the command's options and check its DIR; EXIT_OK to go on, else
 * the exit status (help printed: -1). */
static int start(const CliCommand *c, int argc, char **argv, CliArgs *a) {
  int rc = cli_parse(c, argc, argv, a);
  if (rc != EXIT_OK) return rc;
  if (a->help) {
    cli_args_free(a);
    return -1;
  }
  if (a->npos != 1) {
    cli_err("squama %s: DIR is required (squama %s --help)\n", c->cmd, c->cmd);
    rc = EXIT_INPUT;
  } else if (!is_dir(a->pos[0])) {
    cli_err("squama %s: %s: no such folder\n", c->cmd, a->pos[0]);
    rc = EXIT_INPUT;
  }
  if (rc != EXIT_OK) cli_args_free(a);
  return rc;
}

int cmd_plot(int argc, char **argv) {
  CliArgs a;
  int rc = start(&plot_cmd, argc, argv, &a);
  if (rc != EXIT_OK) return rc < 0 ? EXIT_OK : rc;
  const char *dir = a.pos[0];
  int n = plot_dir(dir, cli_opt(&plot_cmd, &a, "metric"), cli_opt(&plot_cmd, &a, "quiet") != NULL);
  rc = EXIT_OK;
  if (n < 0) rc = fig_io_failures() > 0 ? EXIT_RUNTIME : EXIT_INPUT; /* a file not written: 1 */
  if (n == 0) {
    cli_err("squama plot: nothing drawn from %s: squama draws cantilever_profile.csv, a "
            "sweep.csv of 1 or 2 parameters, a sobol.csv with rows, and run folders with "
            "timeseries.csv and run.ini\n",
            dir);
    rc = EXIT_INPUT;
  }
  cli_args_free(&a);
  return rc;
}

int cmd_draw(int argc, char **argv) {
  CliArgs a;
  int rc = start(&draw_cmd, argc, argv, &a);
  if (rc != EXIT_OK) return rc < 0 ? EXIT_OK : rc;
  const char *v, *name = "fig4";
  double t[16];
  int nt = 0;
  rc = EXIT_INPUT;
  if ((v = cli_opt(&draw_cmd, &a, "at")) && (nt = sq_parse_number_list(v, t, 16)) < 1) {
    cli_err("squama draw: --at '%s': give 1 to 16 times in s, comma separated\n", v);
    goto end;
  }
  if ((v = cli_opt(&draw_cmd, &a, "name"))) {
    if (!*v || strchr(v, '/') || strlen(v) > 64) {
      cli_err("squama draw: --name '%s': a file name without folders, 1-64 characters\n", v);
      goto end;
    }
    name = v;
  }
  rc = draw_frames(a.pos[0], t, nt, name, cli_opt(&draw_cmd, &a, "quiet") != NULL);
end:
  cli_args_free(&a);
  return rc;
}

int cmd_animate(int argc, char **argv) {
  CliArgs a;
  int rc = start(&animate_cmd, argc, argv, &a);
  if (rc != EXIT_OK) return rc < 0 ? EXIT_OK : rc;
  const char *v;
  double fps = 25;
  int maxf = 400;
  rc = EXIT_INPUT;
  if ((v = cli_opt(&animate_cmd, &a, "fps")) && (!sq_parse_number(v, &fps) || fps < 1 || fps > 120)) {
    cli_err("squama animate: --fps '%s': a number from 1 to 120\n", v);
    goto end;
  }
  if ((v = cli_opt(&animate_cmd, &a, "max-frames")) &&
      !cli_int(&animate_cmd, "max-frames", v, 1, 100000, &maxf))
    goto end;
  rc = animate_frames(a.pos[0], fps, maxf, cli_opt(&animate_cmd, &a, "gif") != NULL,
                      cli_opt(&animate_cmd, &a, "quiet") != NULL);
end:
  cli_args_free(&a);
  return rc;
}
