/* output.h - batch output: TSV, CSV and JSON writers of a zmp_results
 * (the contract of SPEC section 7).
 *
 * Owns: nothing; writes to the caller's FILE.  Numbers are printed in the C
 * locale with 12 significant digits; the caller checks beforehand that no
 * number is NaN or infinite (output_results_finite).
 */
#ifndef ZMP_OUTPUT_H
#define ZMP_OUTPUT_H

#include <stdio.h>

#include "core/results.h"

typedef enum { ZMP_FMT_TSV, ZMP_FMT_CSV, ZMP_FMT_JSON } zmp_format;

int output_parse_format(const char *s, zmp_format *f);

/* Full results: points, metrics, delta.  Returns 0 or -1 (write error). */
int output_results(FILE *fp, zmp_format fmt, const zmp_results *r);

/* --check: test conditions, derived values and eigenvalues only. */
int output_check(FILE *fp, zmp_format fmt, const zmp_results *r);

/* 1 if every number output_results would print is finite; otherwise 0 and
 * WHAT names the first offender ("baseline f = 1.2 Hz gain_db"). */
int output_results_finite(const zmp_results *r, char *what, size_t len);

/* V, with -0 turned into 0: "-0" reads as a sign where there is none. */
double output_nz(double v);

/* S as a JSON string literal (quotes, backslash and control characters
 * escaped; UTF-8 passed through). */
void output_json_string(FILE *fp, const char *s);

#endif
