/* measured_out.h - a measured log's block in the results outputs
 * (doc/output.md §6): the JSON "measured" object beside "baseline" and the
 * measured_ columns of TSV/CSV, from the column list of columns.h.
 *
 * Owns: nothing; writes to the caller's FILE.  A point without an estimate
 * is null in JSON and empty cells in a table, never NaN.
 */
#ifndef ZMP_REPORT_MEASURED_OUT_H
#define ZMP_REPORT_MEASURED_OUT_H

#include <stdio.h>

#include "core/measured/measured.h"

/* ',\n "measured": {...}' (the separator first: it follows another block). */
void report_measured_json(FILE *fp, const zmp_measured *m);

/* The measured_ column names, each after a separator (a header begun);
 * measured_cop_* too when M has the wheel loads. */
void report_measured_header(FILE *fp, char sep, const zmp_measured *m);

/* The cells of the row at frequency F: the measured point there (the grids
 * are the same config's), else empty cells. */
void report_measured_cells(FILE *fp, char sep, const zmp_measured *m, double f);

#endif
