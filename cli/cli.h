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
/* Run into dir: timeseries.csv, frames.csv, summary.csv, run.ini. */
int run_to_dir(const sqRunDef *def, const char *dir, int quiet, int argc, char **argv,
               sqRunSummary *sum_out);
void write_summary(FILE *f, const sqRunSummary *s);

/* Run the cantilever study for loads into dir (used by reproduce too);
 * prints a table to `table` if non-NULL. */
int cantilever_study(const double *loads, int nloads, int segments, sqIntegratorDef integ,
                     const char *dir, FILE *table, int argc, char **argv,
                     sqCantileverResult **results_out);

#endif
