/*
 * core.h: what every module of the library shares: the public header,
 * internal units and constants, the error-buffer helper and the text
 * toolkit (util.c).  Nothing here knows about bodies or contacts.
 *
 * Internal units: mm, N, s, tonne (t), rad.  1 kg = 1e-3 t, so masses in
 * kg are multiplied by SQ_KG_TO_T on the way in and divided on the way out;
 * density kg/m^3 -> t/mm^3 is a factor 1e-12.
 */
#ifndef SQUAMA_CORE_H
#define SQUAMA_CORE_H

#include "squama/squama.h"

#include <stdarg.h>
#include <stdio.h>

#define SQ_KG_TO_T 1e-3
#define SQ_KGM3_TO_TMM3 1e-12
#define SQ_PI 3.14159265358979323846
#define SQ_DEG (SQ_PI / 180.0)

/* GSL's error handler off, once for the process (util.c). */
void sq__gsl_quiet(void);
/* Error-buffer helper: snprintf into err if err is non-NULL. */
void sq__err(char *err, size_t err_sz, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The offset of s's first control character (below 0x20 or 0x7f; tab and
 * carriage return are text, a newline too if allow_newline), or -1: text
 * with one is refused, never echoed to a terminal in a message. */
long sq__control_char(const char *s, size_t n, int allow_newline);
/* 1 if the number text s (blanks before it skipped) is hexadecimal, which
 * strtod reads (0x10 is 16) and no squama input means. */
int sq__hex_number(const char *s);

/* s without its leading and trailing white space (trailing cut in place). */
char *sq__trim(char *s);

/* Split s in place at commas into at most max trimmed items; returns the
 * count, or -1 if there are more than max. */
int sq__split_list(char *s, char **items, int max);

/* The shortest decimal text that reads back to exactly v (%.17g at most). */
void sq__format_exact(char *buf, size_t n, double v);

/* One item of a comma list in a written run file ("key =" first, its
 * column in *col): past SQ__INI_WIDTH characters the list goes on in an
 * indented line, which the loader joins ([sweep] and [fit] lists), so no
 * line passes libinih's 200. */
#define SQ__INI_WIDTH 100
void sq__ini_item(FILE *f, int *col, int first, const char *item);

#endif
