/* csvlog.h - time-series CSV files with units in the header: measured
 * logs and steer profiles (doc/config.md §7).
 *
 * A file is one header line naming each column with its unit in brackets,
 * "time [s], steer [deg], roll [deg], ay [m/s^2]", then one line of numbers
 * per sample.  The caller says which column names it knows and what kind of
 * quantity each is; the reader checks the file against that and converts
 * every value to SI as it reads.
 *
 * The reader streams: it holds one line at a time, so a 2 GB log costs a
 * line buffer, not the file (measured logs are analysed as they are read).
 * csvlog_read_all() is the convenience for short files (profiles).
 *
 * Every error is one message "FILE:LINE:COLUMN: what" (COLUMN 1-based,
 * the column's name in the text), and the functions then return -1; a
 * caller that gets -1 has nothing to undo but csvlog_close().
 *
 * Owns: a csvlog (csvlog_open .. csvlog_close) owns its FILE and line
 * buffer; a csvlog_data owns its values array (csvlog_data_free).
 */
#ifndef ZMP_CSVLOG_H
#define ZMP_CSVLOG_H

#include <stddef.h>

#include "core/base/units.h"

/* One column a caller knows.  The name matches the header's field before
 * the bracket exactly (case matters, surrounding white space ignored). */
typedef struct csvlog_column {
	const char *name;        /* "time", "steer", "roll_rate", ... */
	zmp_quantity q;          /* the kind its unit must be */
	double default_factor;   /* SI per number when the header gives no
	                          * unit (1; pi/180 for angles that default to
	                          * degrees); 0: a unit is required */
} csvlog_column;

/* Options bits for csvlog_open. */
#define CSVLOG_UNIFORM 1u    /* time must be uniform within 1 % of the first
                              * interval (measured logs); without it, time
                              * need only increase strictly (profiles) */

typedef struct csvlog csvlog;   /* opaque */

/* Open PATH and read its header.  Every header field must name a column of
 * KNOWN (NKNOWN entries) at most once, with a unit of that column's kind;
 * the column named "time" is required and is checked to increase strictly
 * (and uniformly with CSVLOG_UNIFORM).  Returns 0 and *OUT, or -1 with the
 * message in ERR (unknown column, duplicate column, missing time, unit of
 * the wrong kind, unknown unit, empty file, non-UTF-8 bytes). */
int csvlog_open(const char *path, const csvlog_column *known, int nknown,
                unsigned options, csvlog **out, char *err, size_t errlen);

/* 1 if the file has the known column NAME, else 0. */
int csvlog_has(const csvlog *r, const char *name);

/* Read the next sample into ROW[0..nknown-1] in SI, in KNOWN's order
 * (NAN for a known column the file lacks).  Returns 1 for a sample, 0 at
 * the end of the file, -1 with the message in ERR: a field that is not a
 * number (NaN, inf and hex are refused), too few or too many fields, a
 * blank line, non-UTF-8 bytes, time not increasing, a gap or non-uniform
 * interval (with CSVLOG_UNIFORM).  After -1 the reader is spent. */
int csvlog_next(csvlog *r, double *row, char *err, size_t errlen);

/* The sample interval of the first two samples, s (0 before them). */
double csvlog_dt(const csvlog *r);

/* Samples read so far. */
size_t csvlog_count(const csvlog *r);

void csvlog_close(csvlog *r);

/* A whole file in memory: N samples of NKNOWN values each, row-major, SI,
 * NAN where the file lacks a column; HAS[j] says whether it has column j. */
typedef struct csvlog_data {
	int nknown;
	size_t n;
	double *v;     /* v[i * nknown + j] */
	int *has;      /* nknown flags */
} csvlog_data;

/* Read PATH whole (csvlog_open + csvlog_next).  Returns 0, or -1 with the
 * message in ERR and OUT left empty. */
int csvlog_read_all(const char *path, const csvlog_column *known, int nknown,
                    unsigned options, csvlog_data *out, char *err, size_t errlen);
void csvlog_data_free(csvlog_data *d);

#endif
