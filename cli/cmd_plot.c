/*
 * cmd_plot.c: `squama plot`, `squama draw` and `squama animate`: figures
 * from the CSV files of an earlier run, sweep, cantilever or reproduce.
 */
#include "cli.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char plot_help[] =
    "usage: squama plot DIR [--metric COLUMN] [--quiet]\n"
    "\n"
    "Draws every figure the CSV files in DIR (and in its sub-folders, two levels\n"
    "down) allow, as DIR/NAME.png and DIR/NAME.svg:\n"
    "  cantilever_profile.csv            fig3a: deflection vs height, four models, per load\n"
    "  glass-arm run folders             fig3b: force vs arm travel, slide-off marked\n"
    "  engagement run folders            fig5: base angle, overlap, pillar tip vs travel\n"
    "  load-cell run folders             load_cell: force and opening vs time\n"
    "  sweep.csv                         fig7: heat map of a 2-parameter sweep (a line\n"
    "                                    for 1), colour bar, failed points grey with x\n"
    "A folder whose sub-folders hold runs of one kind gets one figure of them all.\n"
    "\n"
    "  --metric COLUMN  the sweep.csv column to map (default max_horizontal_disp_mm)\n"
    "  --quiet          do not list the figures written\n";

static const char draw_help[] =
    "usage: squama draw DIR [--at T1,T2,...] [--name NAME] [--quiet]\n"
    "\n"
    "Draws the bodies of the run in DIR (frames.csv, timeseries.csv) to scale at\n"
    "the frames nearest the given times (s), with the contact force on the pillar\n"
    "(or arm) as an arrow, into DIR/NAME.png and .svg (Fig. 4). Without --at:\n"
    "first contact, deepest engagement (lowest contact on the pillar) and last\n"
    "contact.\n"
    "\n"
    "  --at T1,T2,...  up to 16 times (s)\n"
    "  --name NAME     file name without extension (default fig4)\n"
    "  --quiet         do not list the figure written\n";

static const char animate_help[] =
    "usage: squama animate DIR [--fps F] [--max-frames N] [--gif] [--quiet]\n"
    "\n"
    "Draws every frame of the run in DIR (frames.csv) and joins them with ffmpeg\n"
    "into DIR/engagement.mp4 (H.264), or DIR/engagement.gif with --gif. Without\n"
    "ffmpeg on PATH the frames are kept in DIR/animation_frames/ and the command\n"
    "says so and exits 1.\n"
    "\n"
    "  --fps F          frames per second of the animation (default 25)\n"
    "  --max-frames N   at most N frames, evenly spaced in the run (default 400)\n"
    "  --gif            an animated GIF instead of MP4\n"
    "  --quiet          no progress display\n";

static int is_dir(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* the positional DIR and the common flags; returns -1 on error */
static int want_dir(const char *cmd, const char *dir, const char *help) {
  if (!dir) {
    fprintf(stderr, "squama %s: DIR is required\n%s", cmd, help);
    return -1;
  }
  if (!is_dir(dir)) {
    fprintf(stderr, "squama %s: %s: no such folder\n", cmd, dir);
    return -1;
  }
  return 0;
}

int cmd_plot(int argc, char **argv) {
  Args a = {argc, argv, 2, "plot"};
  const char *v, *dir = NULL, *metric = NULL;
  int quiet = 0, bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(plot_help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--metric", &v, &bad)) {
      metric = v;
    } else if (arg_flag(&a, "--quiet")) {
      quiet = 1;
    } else if (argv[a.i][0] != '-' && !dir) {
      dir = argv[a.i++];
    } else {
      fprintf(stderr, "squama plot: unknown option '%s'\n%s", argv[a.i], plot_help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (want_dir("plot", dir, plot_help) != 0) return EXIT_INPUT;
  int n = plot_dir(dir, metric, quiet);
  if (n < 0) return EXIT_INPUT;
  if (n == 0) {
    fprintf(stderr, "squama plot: %s holds no results squama can draw (cantilever_profile.csv, "
                    "sweep.csv, or run folders with timeseries.csv and run.ini)\n", dir);
    return EXIT_INPUT;
  }
  return EXIT_OK;
}

int cmd_draw(int argc, char **argv) {
  Args a = {argc, argv, 2, "draw"};
  const char *v, *dir = NULL, *name = "fig4";
  double t[16];
  int nt = 0, quiet = 0, bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(draw_help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--at", &v, &bad)) {
      if (!bad && (nt = parse_double_list(v, t, 16)) < 1) {
        fprintf(stderr, "squama draw: --at '%s': give 1 to 16 times in s, comma separated\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--name", &v, &bad)) {
      if (!bad && (!*v || strchr(v, '/') || strlen(v) > 64)) {
        fprintf(stderr, "squama draw: --name '%s': a file name without folders, 1-64 characters\n", v);
        return EXIT_INPUT;
      }
      name = v;
    } else if (arg_flag(&a, "--quiet")) {
      quiet = 1;
    } else if (argv[a.i][0] != '-' && !dir) {
      dir = argv[a.i++];
    } else {
      fprintf(stderr, "squama draw: unknown option '%s'\n%s", argv[a.i], draw_help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (want_dir("draw", dir, draw_help) != 0) return EXIT_INPUT;
  return draw_frames(dir, t, nt, name, quiet);
}

int cmd_animate(int argc, char **argv) {
  Args a = {argc, argv, 2, "animate"};
  const char *v, *dir = NULL;
  double fps = 25;
  int maxf = 400, gif = 0, quiet = 0, bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(animate_help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--fps", &v, &bad)) {
      if (!bad && (!parse_double(v, &fps) || fps < 1 || fps > 120)) {
        fprintf(stderr, "squama animate: --fps '%s': a number from 1 to 120\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--max-frames", &v, &bad)) {
      if (!bad && (!parse_int(v, &maxf) || maxf < 1 || maxf > 100000)) {
        fprintf(stderr, "squama animate: --max-frames '%s': an integer from 1 to 100000\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_flag(&a, "--gif")) {
      gif = 1;
    } else if (arg_flag(&a, "--quiet")) {
      quiet = 1;
    } else if (argv[a.i][0] != '-' && !dir) {
      dir = argv[a.i++];
    } else {
      fprintf(stderr, "squama animate: unknown option '%s'\n%s", argv[a.i], animate_help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (want_dir("animate", dir, animate_help) != 0) return EXIT_INPUT;
  return animate_frames(dir, fps, maxf, gif, quiet);
}
