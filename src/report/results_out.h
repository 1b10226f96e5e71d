/* results_out.h - the results as programs read them: TSV, CSV and JSON of a
 * zmp_results (the batch contract, doc/output.md §1-§2).  Batch prints
 * them; the export writes the same bytes into results.csv and results.json.
 *
 * Owns: nothing; writes to the caller's FILE.  Numbers as number.h says;
 * the caller checks beforehand that none is NaN or infinite
 * (report_results_finite).
 */
#ifndef ZMP_REPORT_RESULTS_OUT_H
#define ZMP_REPORT_RESULTS_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "core/analysis/results.h"

typedef enum { ZMP_FMT_TSV, ZMP_FMT_CSV, ZMP_FMT_JSON } zmp_format;

/* "tsv", "csv" or "json" into *F; 0, or -1 for anything else. */
int report_parse_format(const char *s, zmp_format *f);

/* Full results: points, metrics, delta.  Returns 0 or -1 (write error). */
int report_results(FILE *fp, zmp_format fmt, const zmp_results *r);

/* --check: test conditions, derived values and eigenvalues only. */
int report_check(FILE *fp, zmp_format fmt, const zmp_results *r);

/* 1 if every number report_results would print is finite; otherwise 0 and
 * WHAT names the first offender ("baseline f = 1.2 Hz: gain_db is not
 * finite"). */
int report_results_finite(const zmp_results *r, char *what, size_t len);

#endif
