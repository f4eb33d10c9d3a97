/* cli.h: shared pieces of the squama command-line tool. */
#ifndef SQUAMA_CLI_H
#define SQUAMA_CLI_H

#include <squama/squama.h>
#include <stdio.h>

/* SIGINT/SIGTERM: set by the handler that cli_signals_catch installs; long
 * commands pass it to the library as their interrupt flag (int is
 * sig_atomic_t on the platforms squama supports). */
extern volatile int cli_interrupted;
void cli_signals_catch(void);
void cli_signals_release(void);

/* Exit statuses (docs/cli.md). */
enum { EXIT_OK = 0, EXIT_RUNTIME = 1, EXIT_INPUT = 2, EXIT_NUMERICAL = 3 };

/* Map a library status to an exit status. */
int cli_exit_for(sqStatus st);

/* Option parsing: --name value or --name=value. */
typedef struct {
  int argc;
  char **argv;
  int i;            /* next argument */
  const char *cmd;  /* subcommand, for messages */
} Args;

/* Returns 1 and sets *val if argv[i] is --name (consuming its value). */
int arg_take(Args *a, const char *name, const char **val, int *bad);
int arg_flag(Args *a, const char *name);
/* Strict number parsing: the whole string, finite. */
int parse_double(const char *s, double *out);
int parse_int(const char *s, int *out);
/* Comma list of numbers; returns count or -1. */
int parse_double_list(const char *s, double *out, int max);

/* An output file written to a temporary name and renamed when complete. */
typedef struct {
  FILE *f;
  char tmp[4096];
  char path[4096];
} OutFile;

int out_mkdir_p(const char *dir);
/* 1 if DIR/NAME is a regular file */
int out_exists(const char *dir, const char *name);
int out_open(OutFile *o, const char *dir, const char *name);
/* Close and rename; returns 0 on success. */
int out_commit(OutFile *o);
void out_abort(OutFile *o);
/* Print a CSV number: empty for NaN, else %.10g. */
void csv_num(FILE *f, double v);
/* The provenance block: version, revision, command line. */
void out_provenance(FILE *f, int argc, char **argv);

int cmd_describe(int argc, char **argv);
int cmd_cantilever(int argc, char **argv);
int cmd_reproduce(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_estimate_k(int argc, char **argv);
int cmd_scales_needed(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_fit(int argc, char **argv);

/* Load a run file and apply --set overrides; prints the error itself. */
int load_run_with_sets(const char *file, const char **sets, int nsets, sqRunDef *def,
                       const char *cmd);
/* Run into dir: timeseries.csv, frames.csv, summary.csv, run.ini, and the
 * run's figures; flags is a set of RUN_ flags. */
enum { RUN_QUIET = 1, RUN_NO_FIGURES = 2 };
int run_to_dir(const sqRunDef *def, const char *dir, int flags, int argc, char **argv,
               sqRunSummary *sum_out);
void write_summary(FILE *f, const sqRunSummary *s);

/* Run the cantilever study for loads into dir (used by reproduce too);
 * prints a table to `table` if non-NULL. */
int cantilever_study(const double *loads, int nloads, int segments, sqIntegratorDef integ,
                     const char *dir, FILE *table, int argc, char **argv,
                     sqCantileverResult **results_out);

/* ---- CSV files read back (csvtab.c) ---- */
typedef struct {
  char *buf;   /* the file, split in place */
  char **cell; /* (nrow + 1) x ncol: row 0 is the header */
  int ncol, nrow;
} CsvTable;
int csv_read(const char *path, CsvTable *t, char *err, size_t err_sz);
void csv_free(CsvTable *t);
int csv_col(const CsvTable *t, const char *name); /* -1 if absent */
const char *csv_str(const CsvTable *t, int row, int col);
double csv_num_at(const CsvTable *t, int row, int col); /* NaN if empty or not a number */
int csv_require(const CsvTable *t, const char *path, const char *const *names, int *cols, int n,
                char *err, size_t err_sz);

/* ---- figures over PLplot (fig.c) ---- */
enum {
  FIG_WHITE = 0, FIG_BLACK, FIG_BLUE, FIG_VERMILLION, FIG_GREEN, FIG_PURPLE, FIG_ORANGE, FIG_SKY,
  FIG_GREY, FIG_LIGHTGREY, FIG_NCOLORS
};
enum { FIG_TOP_LEFT = 1, FIG_TOP_RIGHT = 2, FIG_BOTTOM_RIGHT = 3 }; /* legend positions, inside the axes */
typedef void (*FigDrawFn)(void *ctx);
/* DIR/NAME.png and DIR/NAME.svg, w x h pixels; 0 or -1 with err. */
int fig_write(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx, char *err,
              size_t err_sz);
/* DIR/NAME.png only (animation frames) */
int fig_write_png(const char *dir, const char *name, int w, int h, FigDrawFn draw, void *ctx,
                  char *err, size_t err_sz);
void fig_range(const double *v, int n, double *lo, double *hi); /* widen [lo, hi] to v */
void fig_pad(double *lo, double *hi, double frac);
void fig_line(const double *x, const double *y, int n, int color, int style, double width);
/* glyphs: UTF-8 strings drawn centred on the points */
#define FIG_CIRCLE "\u25CB"
#define FIG_PLUS "+"
#define FIG_CROSS "\u00D7"
#define FIG_DOT "\u2022"
void fig_points(const double *x, const double *y, int n, int color, const char *glyph);
/* symbol NULL: none; style 0: no line */
void fig_legend(int n, const char *const *text, const int *color, const int *style,
                const char *const *symbol, int position);
void fig_text(double x, double y, const char *s, int color, double just);
void fig_colorbar(double lo, double hi, const char *label);
void fig_subpage(int nx, int ny);
void fig_next(int page);
void fig_viewport(double x0, double x1, double y0, double y1);
void fig_window(double x0, double x1, double y0, double y1);
void fig_box(const char *xlab, const char *ylab, const char *title);
/* color0 >= 0: that palette colour; else cmap1 at cmap1_value in [0, 1] */
void fig_fill_rect(double x0, double x1, double y0, double y1, double cmap1_value, int color0);
void fig_arrow(double x, double y, double dx, double dy, int color);
void fig_char_scale(double s);
void fig_mtex(const char *side, double disp, double pos, double just, const char *s);

/* ---- the paper's figures from a folder of results (plots.c) ---- */
/* Every figure DIR's files allow (and its sub-folders', recursively two
 * levels); prints what it wrote unless quiet. Returns the figure count, or
 * -1 after printing an error. */
int plot_dir(const char *dir, const char *metric, int quiet);
/* Only the figure of the runs in DIR's sub-folders drawn together (what
 * plot_dir adds to the sub-folders' own figures); the count, or -1. */
int plot_runs_together(const char *dir, int quiet);
/* Fig. 4: the bodies at times t (n of them; n = 0: first contact, deepest
 * engagement, last contact; n < 0: the same, and nothing if the bodies never
 * touch) into DIR/NAME.png/.svg. */
int draw_frames(const char *dir, const double *t, int n, const char *name, int quiet);
/* The whole run as an animation, DIR/engagement.mp4 (or .gif), at most
 * max_frames frames; returns an exit status. */
int animate_frames(const char *dir, double fps, int max_frames, int gif, int quiet);

/* DIR/report.html from the markdown text (report_html.c); 0 or -1. */
int report_html(const char *dir, const char *md_text, size_t len);

/* A command's own figures of its output folder (plot_dir, and Fig. 4 for a
 * run); a failure is a warning: the CSV files are the result. */
void figures_for(const char *dir, int is_run, int quiet);

int cmd_plot(int argc, char **argv);
int cmd_draw(int argc, char **argv);
int cmd_animate(int argc, char **argv);

#endif
