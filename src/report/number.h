/* number.h - how every number meant for a program is written: batch output,
 * the export's data, scripts and results files (doc/output.md §1, §2).
 *
 * One rule: "%.12g" (12 significant digits, enough to round-trip what the
 * model resolves), the C locale whatever the caller's (the designer runs
 * under setlocale(LC_ALL, "")), and -0 written as 0 ("-0" reads as a sign
 * where there is none).  NaN and infinities are refused, never written:
 * the contract promises finite numbers, and a writer that wants a marker for
 * a missing value (gnuplot's NaN, an empty cell) says so itself.
 *
 * Owns: nothing; strings are the caller's buffers or returned by value.
 * Thread-safe: the C locale is made once and switched per thread.
 */
#ifndef ZMP_REPORT_NUMBER_H
#define ZMP_REPORT_NUMBER_H

#include <stddef.h>
#include <stdio.h>

/* The one number format.  Only number.c formats with it. */
#define REPORT_NUM "%.12g"

/* Room for any number REPORT_NUM writes, with its NUL. */
#define REPORT_NUM_LEN 32

/* V, with -0 turned into 0. */
double report_nz(double v);

/* V as text into BUF (at least REPORT_NUM_LEN bytes is always enough).
 * Returns 0, or -1 with BUF "" when V is NaN or infinite. */
int report_num_str(char *buf, size_t len, double v);

/* V written to FP; returns 0, or -1 (nothing written) when V is not finite. */
int report_num(FILE *fp, double v);

/* V as text by value, for printf argument lists:
 *     fprintf(fp, "set xrange [%s:%s]\n", report_n(a).s, report_n(b).s);
 * "" when V is not finite. */
typedef struct report_numstr { char s[REPORT_NUM_LEN]; } report_numstr;
report_numstr report_n(double v);

#endif
