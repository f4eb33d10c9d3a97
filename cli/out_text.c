/*
 * out_text.c: the text every output carries (numbers in CSV, the command
 * that made a folder, its provenance) and the signal handlers that turn
 * Ctrl-C into a clean stop (cli_interrupted) so a folder is committed or
 * abandoned whole.
 */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- values and provenance --------------------------------------------- */

void csv_num(FILE *f, double v) {
  if (isnan(v)) return;
  fprintf(f, "%.10g", v == 0.0 ? 0.0 : v); /* a negative zero is written 0 */
}

void csv_value(FILE *f, const sqValue *v) {
  if (!v) return;
  switch (v->kind) {
  case SQ_VALUE_BOOL: fputs(v->number != 0.0 ? "true" : "false", f); break;
  case SQ_VALUE_COUNT: fprintf(f, "%llu", (unsigned long long)v->number); break;
  case SQ_VALUE_TEXT: fputs(v->text, f); break;
  default: csv_num(f, v->number);
  }
}

void out_provenance(FILE *f, int argc, char **argv) {
  fprintf(f, "[provenance]\nsquama_version = %s\ngit_revision = %s\n", sq_version(),
          sq_git_revision());
  out_command(f, argc, argv);
}

/* An argument as the shell would need it: bare if it is plain, in bash's
 * $'...' (control bytes as \xNN) if it holds a control byte, else in
 * single quotes. */
static int control_byte(unsigned char c) { return c < 0x20 || c == 0x7f; }

static void shell_word(const char *s, char *out, size_t n) {
  int plain = *s != '\0';
  for (const char *p = s; *p && plain; p++)
    plain = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
            strchr("_-+=.,/:@%", *p);
  if (plain) {
    snprintf(out, n, "%s", s);
    return;
  }
  int control = 0;
  for (const unsigned char *p = (const unsigned char *)s; *p && !control; p++)
    control = control_byte(*p);
  if (control) { /* bash's $'...', so the record holds no control byte (run files refuse them) */
    size_t k = 0;
    if (k + 2 < n) out[k++] = '$', out[k++] = '\'';
    for (const unsigned char *p = (const unsigned char *)s; *p && k + 6 < n; p++) {
      if (control_byte(*p))
        k += (size_t)snprintf(out + k, n - k, "\\x%02x", *p);
      else if (*p == '\\' || *p == '\'')
        out[k++] = '\\', out[k++] = (char)*p;
      else
        out[k++] = (char)*p;
    }
    if (k + 1 < n) out[k++] = '\'';
    out[k] = '\0';
    return;
  }
  size_t k = 0;
  if (k + 1 < n) out[k++] = '\'';
  for (const char *p = s; *p && k + 5 < n; p++) {
    if (*p == '\'') {
      memcpy(out + k, "'\\''", 4);
      k += 4;
    } else {
      out[k++] = *p;
    }
  }
  if (k + 1 < n) out[k++] = '\'';
  out[k] = '\0';
}

void out_command(FILE *f, int argc, char **argv) {
  /* "command = " then the words; a line that would pass OUT_INI_LINE goes on
   * in a continuation line (indented: libinih's multi-line values), an
   * option and its value kept together, and a word longer than a line is
   * cut into pieces, so squama reads every line back (run files: at most
   * 200 characters a line) */
  int col = fprintf(f, "command =");
  for (int i = 0; i < argc; i++) {
    char w[8192];
    shell_word(argv[i], w, sizeof w);
    size_t len = strlen(w), unit = len;
    if (argv[i][0] == '-' && i + 1 < argc && argv[i + 1][0] != '-') {
      char v[8192];
      shell_word(argv[i + 1], v, sizeof v);
      unit += 1 + strlen(v);
    }
    const char *p = w;
    if (col + 1 + (int)(unit < OUT_INI_LINE - 2 ? unit : len) > OUT_INI_LINE && col > 2) {
      fputs("\n ", f);
      col = 1;
    }
    while (col + 1 + (int)len > OUT_INI_LINE) {
      int take = OUT_INI_LINE - col - 1;
      while (take > 1 && (p[take] == ';' || p[take] == '#')) take--; /* not a comment line */
      fprintf(f, " %.*s\n ", take, p);
      p += take;
      len -= (size_t)take;
      col = 1;
    }
    col += fprintf(f, " %s", p);
  }
  fputc('\n', f);
}

void out_numbers(FILE *f, const char *key, const double *v, int n) {
  int col = fprintf(f, "%s =", key);
  for (int i = 0; i < n; i++) {
    char b[40];
    snprintf(b, sizeof b, "%.17g", v[i]);
    for (int prec = 6; prec < 17; prec++) { /* the shortest that reads back */
      char t[40];
      snprintf(t, sizeof t, "%.*g", prec, v[i]);
      if (strtod(t, NULL) == v[i]) {
        memcpy(b, t, sizeof t);
        break;
      }
    }
    int len = (int)strlen(b);
    if (i > 0 && col + 2 + len > OUT_INI_LINE) {
      fputs(",\n ", f);
      col = 1;
    } else if (i > 0) {
      fputc(',', f);
      col++;
    }
    col += fprintf(f, " %s", b);
  }
  fputc('\n', f);
}

/* ---- signals ------------------------------------------------------------ */

volatile int cli_interrupted = 0;
static struct sigaction old_int, old_term;

static void on_signal(int sig) {
  (void)sig;
  cli_interrupted = 1;
}

/* Nested catches (reproduce around its runs) install and restore once. */
static int catch_depth;

void cli_signals_catch(void) {
  if (catch_depth++ > 0) return;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

void cli_signals_release(void) {
  if (catch_depth == 0 || --catch_depth > 0) return;
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
}


