/* table.h - TSV and CSV rows: the tables of the batch contract
 * (doc/output.md §2).
 *
 * A table is a header line of column names, then rows of numbers; SEP is
 * '\t' or ','.  Names are ours (no quoting needed); an empty cell is a value
 * that does not exist there (outside a band, past the end of a trace).
 *
 * Owns: nothing; writes to the caller's FILE.
 */
#ifndef ZMP_REPORT_TABLE_H
#define ZMP_REPORT_TABLE_H

#include <stdio.h>

#include "report/columns.h"

/* The separator of a format: ',' for CSV, else '\t'. */
#define REPORT_SEP(is_csv) ((is_csv) ? ',' : '\t')

/* Columns FROM .. TO-1 of a list (NAME gives each), each written PREFIX
 * NAME (PREFIX may be NULL); LEAD: a separator before the first
 * (continuing a header already begun). */
void report_table_header(FILE *fp, char sep, const char *prefix, report_name_fn name,
                         int from, int to, int lead);

/* One cell: a separator first unless FIRST, then V (number.h; a V that is
 * not finite leaves the cell empty). */
void report_table_cell(FILE *fp, char sep, int first, double v);

/* One empty cell (its separator only). */
void report_table_empty(FILE *fp, char sep);

#endif
