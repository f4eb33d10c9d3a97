/* cli.h: shared pieces of the squama command-line tool. */
#ifndef SQUAMA_CLI_H
#define SQUAMA_CLI_H

#include <squama/squama.h>
#include <math.h>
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

/* One command's options: a table read by getopt_long (options.c). */
typedef struct {
  const char *name;    /* long name without "--": "out" */
  const char *arg;     /* its value's name ("DIR"), or NULL for a flag */
  const char *help;    /* one line */
  int repeat;          /* 1: may be given many times (--set) */
} CliOption;

typedef struct {
  const char *cmd;     /* "run" */
  const char *usage;   /* "FILE.ini --out DIR [options]" */
  const char *about;   /* paragraphs after the usage line */
  const CliOption *opts;
  int nopts;
  int max_positional;  /* positional arguments allowed */
} CliCommand;

typedef struct {
  const char **value;  /* per option: its (last) value, "" for a given flag, NULL if absent */
  const char ***list;  /* per repeatable option: every value */
  int *count;          /* per option: times given */
  const char **pos;    /* positional arguments */
  int npos;
  int help;            /* --help or -h was given */
} CliArgs;

/* Parse argv[2..] (argv[1] is the command) by the table; prints the error
 * (an unknown option, a missing value) and returns EXIT_INPUT, or EXIT_OK.
 * With --help it prints the help and sets a->help. */
int cli_parse(const CliCommand *c, int argc, char **argv, CliArgs *a);
void cli_args_free(CliArgs *a);
/* The value of option `name`, NULL if absent. */
const char *cli_opt(const CliCommand *c, const CliArgs *a, const char *name);
/* All values of a repeatable option; *n gets their count. */
const char **cli_opts(const CliCommand *c, const CliArgs *a, const char *name, int *n);
/* The command's help: usage, about, options, exit statuses. */
void cli_help(const CliCommand *c, FILE *f);
/* Strict number parsing of an option value; prints the error and returns 0
 * if it is not a number (in [lo, hi] for the int form). */
int cli_number(const CliCommand *c, const char *opt, const char *v, double *out);
int cli_int(const CliCommand *c, const char *opt, const char *v, int lo, int hi, int *out);

/* The command being run ("sweep"), set once by main, for the messages of
 * shared code: cli_err("%s: ...", cli_prefix()) reads "squama sweep: ..."
 * ("squama: ..." before any command). */
void cli_set_command(const char *name);
const char *cli_prefix(void);
/* A message on stderr, as fprintf(stderr, ...) would write it, except
 * that a control byte other than a newline or a tab, a C1 control
 * (U+0080-U+009F) or a byte that is not valid UTF-8 (from a path, a file
 * name or a value the user gave) is written as \xNN: a message never puts
 * an escape sequence on the terminal (docs/robustness.md). */
void cli_err(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* A progress display on stderr.  On a terminal it is one line, redrawn
 * with a carriage return; cli_progress_done() ends that line (a newline)
 * if one is open, so that whatever is printed next (the result, a warning,
 * "interrupted") starts on a line of its own.  Call it before any message
 * that may follow a progress line (options.c). */
void cli_progress_line(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
void cli_progress_done(void);
/* For a progress display drawn by hand with \r: whether it left its line
 * open (cli_progress_done then ends it). */
void cli_progress_open(int open);

/* ---- output that is never half-written (out.c) ---- */

/* An output file: written to .NAME.tmp.PID beside it, flushed to disk and
 * renamed when complete. */
typedef struct {
  FILE *f;
  char tmp[4096];
  char path[4096];
  char shown[8400]; /* its name in messages */
  void *sink;
} OutFile;

/* An output folder written as a whole: files go into a hidden sibling
 * folder that replaces the folder at out_dir_commit (docs/robustness.md). */
typedef struct {
  char cmd[32];
  char dir[4096];    /* as the user named it */
  char real[4096];   /* its absolute path */
  char parent[4096];
  char base[1024];
  char tmp[5200];    /* PARENT/.BASE.tmp.PID, where the files are written */
  int open;
} OutDir;

/* Start writing folder dir for `squama cmd`.  dir may be missing, empty,
 * or hold only names matching the patterns (fnmatch) of what cmd writes:
 * an earlier output, replaced as a whole.  A file, or a folder holding
 * anything else, is refused (EXIT_INPUT, with a message); leftovers of
 * killed processes beside it are removed.  Returns an exit status. */
int out_dir_begin(OutDir *d, const char *dir, const char *cmd, const char *const *names);
/* An existing folder DIR may hold only the names (fnmatch patterns) CMD
 * writes there, and leftovers of a killed command; else a message naming
 * the first other file and why (EXIT_INPUT), EXIT_RUNTIME if unreadable. */
int out_refuse_foreign(const char *dir, const char *cmd, const char *const *names,
                       const char *why);
/* Open NAME inside the folder being written. */
int out_dir_file(const OutDir *d, OutFile *o, const char *name);
/* Put the folder in place (everything in it appears at once); on failure
 * the earlier folder stays as it was; 0 or -1 after a message. */
int out_dir_commit(OutDir *d);
/* Drop what was written; the earlier folder stays. */
void out_dir_abort(OutDir *d);
/* Copy a file into the folder being written as NAME; 0 or -1 with err. */
int out_copy(const char *from, OutDir *d, const char *name, char *err, size_t err_sz);
/* rename(2) and fsync(2) of a path, as the output files' own (each one
 * output operation, SQUAMA_FAIL_IO's to fail): for the figures. */
int out_rename(const char *from, const char *to);
int out_fsync_path(const char *path);
/* The same into folder dir (named `shown` in messages), written whole or
 * not at all. */
int out_copy_into(const char *from, const char *dir, const char *shown, const char *name,
                  char *err, size_t err_sz);
/* Remove leftovers of killed processes (.NAME.tmp.PID) in dir. */
void out_clean_stale(const char *dir);

int out_mkdir_p(const char *dir);
/* Why the last out_mkdir_p failed (strerror). */
const char *out_reason(void);
/* 1, after saying so, if dir exists and is not a folder. */
int out_refuse_file(const char *dir, const char *cmd);
/* 1 if DIR/NAME is a regular file */
int out_exists(const char *dir, const char *name);
int out_open(OutFile *o, const char *dir, const char *name);
/* The same, its messages naming the file as in shown_dir (the output
 * folder the user named, not the temporary one it is written in). */
int out_open_as(OutFile *o, const char *dir, const char *name, const char *shown_dir);
/* Flush to disk, close and rename; returns 0 on success (else -1 after a
 * message naming the file and the reason). */
int out_commit(OutFile *o);
void out_abort(OutFile *o);
/* write(2) all of buf, through the fault point; 0 or -1 with errno. */
int out_write_all(int fd, const void *buf, size_t n);
/* Every output operation passes here: 0, or -1 with errno when a test
 * injects a fault (SQUAMA_FAIL_IO, SQUAMA_KILL_IO; docs/robustness.md). */
int out_fault(void);
/* Print a CSV number: empty for NaN, else %.10g. */
void csv_num(FILE *f, double v);
/* The provenance block: version, revision, command line. */
void out_provenance(FILE *f, int argc, char **argv);
/* "command = ..." in lines of at most OUT_INI_LINE characters (INI
 * continuation lines), so squama reads it back. */
#define OUT_INI_LINE 120
void out_command(FILE *f, int argc, char **argv);
/* "key = a, b, ..." in the shortest forms that read back, folded likewise. */
void out_numbers(FILE *f, const char *key, const double *v, int n);


int cmd_describe(int argc, char **argv);
int cmd_cantilever(int argc, char **argv);
int cmd_reproduce(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_estimate_k(int argc, char **argv);
int cmd_scales_needed(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_sensitivity(int argc, char **argv);

/* ---- the runner of sweeps and sensitivity designs (cmd_sweep.c) ---- */
/* MPI under a launcher (mpirun, srun): 1 if it was started; rank and size. */
int cli_mpi_begin(int *argc, char ***argv, int *rank, int *size);
void cli_mpi_end(int mpi);
/* The text of a folder's spec: provenance, the resolved run, then `grid`
 * (an extra section's text, which it frees with sq_free); NULL if out of
 * memory. */
char *sweep_spec_text(const sqRun *base, char *grid);
typedef struct {
  const char *cmd;       /* "sweep": in messages */
  const char *what;      /* "sweep": "holds a different sweep" */
  const char *file;      /* the user's file, in messages */
  const char *out;       /* the folder */
  sqSweep *sw;           /* its points (refined level by level) */
  const sqRun *base;
  const char *spec_name; /* "sweep_spec.ini": the folder's spec file */
  const char *spec;      /* its text (sweep_spec_text) */
  int threads, quiet;
  int rank, size, mpi;   /* cli_mpi_begin's */
  /* rank 0, once every point has its row: write the results from the
   * header and the rows in index order; an exit status */
  int (*finish)(void *user, const char *header, char **rows, long n);
  void *user;
  const char *const *writes; /* the files it writes, NULL-ended: each must be a file if there */
} SweepJob;
/* Run every point (docs/robustness.md: logs, resume, lock, levels) into
 * j->out, then j->finish on rank 0; an exit status, the same on every
 * rank. */
int sweep_run(const SweepJob *j);

/* The first of the --set overrides that assigns one of keys ("key=..."):
 * its index, with the key's index in *which; -1 if none does. */
int set_assigning(const char **sets, int nsets, const char *const *keys, int nkeys, int *which);
/* A run that reads a path table and does not pin it: path.sha256 set to
 * the table's, so that its points (a sweep's, a fit's) all read that
 * table and a resume with another is refused; an exit status (said on
 * stderr if say). */
int pin_path_table(sqRun *run, const char *cmd, int say);
/* A folder's copy of the run's path table, so that what the folder records
 * reruns there alone: the table's file and the copy's name (path_table.EXT);
 * 1, or 0 if the run reads no table. */
int path_table_copy(const sqRun *run, char *file, size_t fn, char *name, size_t nn);
/* run's text as the folder od records it (run.ini, fit.ini): a path table
 * copied into od (path_table.EXT) and named there with its SHA-256, so the
 * text reruns in the folder alone; NULL after a message (squama CMD: ...). */
char *run_ini_recorded(const sqRun *run, OutDir *od, const char *cmd);
/* 1 if the run's kind shows the value `name` in summary.csv
 * (SQ_SHOW_SUMMARY) or sweep.csv (SQ_SHOW_SWEEP). */
int run_shows(const sqRun *run, unsigned which, const char *name);
/* Apply --set overrides (section.key=value) to a run; prints the error. */
int apply_sets(sqRun *r, const char **sets, int nsets, const char *cmd);
/* A run file that did not load: its error, or, for the run.ini record of
 * cantilever, estimate-k or scales-needed, that it is one. */
void cli_load_error(const char *cmd, const char *file, const char *err);
/* Load a run file and apply --set overrides; prints the error itself. */
int load_run_with_sets(const char *file, const char **sets, int nsets, sqRun **run,
                       const char *cmd);
/* Run into dir: timeseries.csv, frames.csv, summary.csv, timing.csv,
 * run.ini, and the run's figures; flags is a set of RUN_ flags; messages
 * begin "squama CMD:" (run, fit, reproduce). */
enum { RUN_QUIET = 1, RUN_NO_FIGURES = 2 };
int run_to_dir(const sqRun *run, const char *dir, int flags, int argc, char **argv,
               sqRunResult *res_out, const char *cmd);
/* A result value as a CSV cell (empty where it does not apply). */
void csv_value(FILE *f, const sqValue *v);

/* Run the cantilever study for loads into dir (used by reproduce too);
 * prints a table to `table` if non-NULL; draws fig3a if `figures`. */
int cantilever_study(const double *loads, int nloads, int segments, sqIntegratorDef integ,
                     const char *dir, FILE *table, int figures, int argc, char **argv,
                     sqCantileverResult ***results_out);

/* ---- squama's own CSV files read back (options.c) ---- */
int cli_table_read(const char *path, sqTable **t, char *err, size_t err_sz);
/* The columns cols[0..n-1] hold numbers or nothing (sq_table_check_numbers); -1 with err. */
int cli_table_numbers(const sqTable *t, const int *cols, int n, char *err, size_t err_sz);
int cli_table_require(const sqTable *t, const char *const *names, int *cols, int n, char *err,
                      size_t err_sz);
/* The frames of a frames.csv (path, for messages) whose times are in
 * column t_col: *times the n frame times, *start the first row of each
 * (start[n] = the row count), both malloc'd; -1 with err (no rows, a time
 * that is not a number, no memory). */
int cli_frames_index(const sqTable *fr, int t_col, const char *path, double **times, int **start,
                     int *n, char *err, size_t err_sz);

/* The kind of a run (its run.ini), for the figures. */
enum {
  CLI_KIND_ENGAGEMENT = 0,
  CLI_KIND_GLASS_ARM = 1,
  CLI_KIND_LOAD_CELL = 2,
  CLI_KIND_BELLY = 3,
  CLI_KIND_OTHER = 4
};
int cli_kind(const sqRun *r);

/* ---- figures over PLplot (fig.c) ---- */
enum {
  FIG_WHITE = 0, FIG_BLACK, FIG_BLUE, FIG_VERMILLION, FIG_GREEN, FIG_PURPLE, FIG_ORANGE, FIG_SKY,
  FIG_GREY, FIG_LIGHTGREY, FIG_NCOLORS
};
/* The colours of series 0..FIG_NSERIES-1 in one panel, in order (fig.c). */
enum { FIG_NSERIES = 8 };
extern const int fig_series_color[FIG_NSERIES];
/* Their line styles (PLplot's pllsty: 1 solid, then dashes), so that the
 * series stay apart in a greyscale print too. */
extern const int fig_series_style[FIG_NSERIES];
/* legend positions, all outside the data: one row above the viewport, a
 * column to its right, or one row at the top of a viewport of its own */
enum { FIG_ABOVE = 1, FIG_RIGHT = 2, FIG_STRIP = 3 };
typedef void (*FigDrawFn)(void *ctx);
/* A figure that could not be read or drawn: "squama: figures: ERR" on
 * stderr.  The figure functions serve run, sweep, cantilever, reproduce
 * and plot alike, so the line names what failed rather than a command. */
void cli_figure_error(const char *err);
/* How many times a figure's file could not be written (made, flushed,
 * renamed) in this process, as against a figure that could not be drawn:
 * a caller compares the count before and after its figures. */
long fig_io_failures(void);
/* Messages name figures drawn under dir as under shown (NULL, NULL: as
 * they are): a command's temporary folder as the folder it becomes. */
void fig_shown_as(const char *dir, const char *shown);
/* DIR/NAME.png, .svg and .pdf, w x h pixels (points for the vector
 * formats); 0 or -1 with err. */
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
#define FIG_STAR "\u2605"
void fig_points(const double *x, const double *y, int n, int color, const char *glyph);
/* symbol NULL: none; style 0: no line.  Returns the legend's height in
 * character heights (to place a title above a FIG_ABOVE legend). */
/* The rows fig_legend(FIG_ABOVE) gives n entries over the current viewport
 * at the current text size, and a row's height in px on a page page_w_px
 * wide: to leave a head tall enough for them. */
int fig_legend_rows(int n, const char *const *text, double page_w_px, double *row_px);
/* Text at most px pixels high on a page page_w_px wide (PLplot's default
 * grows with the page; a smaller default is kept); after fig_next. */
double fig_char_px(double px, double page_w_px); /* returns the scale it set */
double fig_legend(int n, const char *const *text, const int *color, const int *style,
                  const char *const *symbol, int position);
void fig_text(double x, double y, const char *s, int color, double just);
void fig_colorbar(double lo, double hi, const char *label);
/* The colour map of fig_fill_rect and fig_colorbar from here on: a
 * diverging one, white at 0.5, for a value with a neutral middle (else
 * viridis). */
void fig_cmap1_diverging(void);
void fig_subpage(int nx, int ny);
void fig_next(int page);
void fig_viewport(double x0, double x1, double y0, double y1);
void fig_window(double x0, double x1, double y0, double y1);
/* Axes with as many tick labels as fit, and their labels. */
void fig_box(const char *xlab, const char *ylab, const char *title);
/* The same without numbers on the x side (categories). */
void fig_box_y(const char *ylab, const char *title);
/* A title disp character heights above the viewport. */
void fig_title(const char *title, double disp);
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
/* An axis label from a column or key name, as a symbol with its unit
 * (plots.c): "scale.theta_free_deg" -> "θ_free (deg)" (subscript),
 * "max_horizontal_disp_mm" -> "engaged travel (mm)". */
void label_of(const char *name, char *out, size_t sz);
/* 1 if time a is strictly nearer t than time b: by distance, and where the
 * distances round to the same (a t far beyond both, 1e300) by side, so
 * that the latest time is the nearest to a t after them all. */
static inline int cli_nearer(double a, double b, double t) {
  double da = fabs(a - t), db = fabs(b - t);
  if (da != db) return da < db;
  return (t > a && t > b && a > b) || (t < a && t < b && a < b);
}

/* Fig. 7 of DIR/sweep.csv (plot_sweep.c), its title naming the folder
 * `label`: 1 drawn, 0 nothing to draw, -1 error. */
int plot_sweep(const char *dir, const char *label, const char *metric, int quiet);
/* The Sobol indices' bars of DIR/sobol.csv (plot_sobol.c): 1 drawn, 0 nothing, -1 error. */
int plot_sobol(const char *dir, int quiet);
/* Fig. 4: the bodies at times t (n of them; n = 0: first contact, deepest
 * engagement, last contact; n < 0: the same, and nothing if the bodies never
 * touch) into DIR/NAME.png/.svg. */
int draw_frames(const char *dir, const double *t, int n, const char *name, int quiet);
/* The belly's figures (plot_belly.c): "belly" of the belly runs in paths
 * (n, labelled) into DIR: 1 drawn, -1 error; and the belly on the surface
 * at times t (n; n <= 0: the drive's start, the most scales engaged, the
 * peak resisting force, the end) into DIR/NAME: an exit status. */
int plot_belly(const char *dir, char labels[][128], char paths[][4096], int n, int quiet);
int draw_belly(const char *dir, const double *t, int n, const char *name, int quiet);
/* The belly's frames one at a time, for animate: open (every frame of
 * DIR/frames.csv, a page of w x h px, one box for all), select frame k,
 * draw it (a fig_write callback on the BellyAnim), close. */
typedef struct BellyAnim BellyAnim;
BellyAnim *belly_anim_open(const char *dir, int *nframes, int *w, int *h, char *err, size_t err_sz);
void belly_anim_select(BellyAnim *a, int k);
void belly_anim_draw(void *vp);
void belly_anim_close(BellyAnim *a);
/* The kind of the run folder DIR (CLI_KIND_*), from its run.ini; -1 if none. */
int cli_dir_kind(const char *dir);
/* The whole run as an animation, DIR/engagement.mp4 (a belly's
 * DIR/belly.mp4; or .gif), at most max_frames frames; an exit status. */
int animate_frames(const char *dir, double fps, int max_frames, int gif, int quiet);

/* ---- the paper's printed numbers (paper.c) and its studies (studies.c) ---- */
typedef struct {
  sqTable *claims, *table2, *table3; /* the CSV files of examples/paper */
} Paper;
/* The examples folder: SQUAMA_EXAMPLES, else the source tree's. */
const char *examples_dir(void);
int paper_load(Paper *p, char *err, size_t err_sz);
void paper_free(Paper *p);
/* A claim (claims.csv) by study and quantity; NaN if the paper has none. */
double paper_claim(const Paper *p, const char *study, const char *quantity);
/* A numeric cell of a paper table by column name (NaN if absent). */
double paper_cell(const sqTable *t, int row, const char *column);

/* One study of `squama reproduce`: runs into DIR/NAME, appends its section
 * to md, returns an exit status. */
typedef int (*StudyFn)(const char *dir, int quick, FILE *md, const Paper *paper, int argc,
                       char **argv);
int study_cantilever(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_glass_arm(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_engagement(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_load_cell(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_table2(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_table3(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_fig7(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_scales(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_belly_wall(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_anisotropy(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_fig7_refined(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
int study_unprinted(const char *dir, int quick, FILE *md, const Paper *p, int argc, char **argv);
/* Run `squama av[1] ...` (av[0] the program, NULL-ended) as a child
 * process and wait for it; its exit status. */
int study_spawn(char *const *av);

/* DIR/report.html from the markdown text (report_html.c); 0 or -1. */
int report_html(const char *dir, const char *md_text, size_t len);

/* A command's own figures of its output folder dir (plot_dir, and Fig. 4
 * for a run), its curves labelled by the folder's name `shown` (dir may be
 * the temporary folder it is written in); a failure is a warning: the CSV
 * files are the result. */
void figures_for(const char *dir, const char *shown, int is_run, int quiet);

int cmd_plot(int argc, char **argv);
int cmd_draw(int argc, char **argv);
int cmd_animate(int argc, char **argv);

#endif
