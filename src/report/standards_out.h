/* standards_out.h - the standards' blocks as programs read them
 * (doc/output.md §7.1): ISO 7401's "iso7401" and FMVSS 126's "fmvss126"
 * in a manoeuvre's JSON, the --fmvss126 series' JSON block and its
 * TSV/CSV rows (one per run).  Batch prints them, the export's summary and
 * the designer's view take the keys and sentences from here.
 *
 * Owns: nothing; writes to the caller's FILE.
 */
#ifndef ZMP_REPORT_STANDARDS_OUT_H
#define ZMP_REPORT_STANDARDS_OUT_H

#include <stdio.h>

#include "core/analysis/manoeuvre.h"
#include "core/analysis/standards.h"

/* The output's sentence that the verdict is the bare vehicle's. */
extern const char report_fmvss126_note[];

/* ISO 7401's channels: key prefix, unit suffix, SI-to-unit scale. */
typedef struct report_iso_col {
	const char *name;     /* "yaw_rate" */
	const char *unit;     /* "deg_s" */
	double scale;
} report_iso_col;
extern const report_iso_col report_iso_cols[ZMP_ISO_N];

/* ', "iso7401": {...}' of a step / ', "fmvss126": {...}' of a sine-dwell
 * run, as they go into the manoeuvre's block; nothing for other runs. */
void report_standards_manoeuvre_keys(FILE *fp, const zmp_manoeuvre_result *m);
/* The series block ({"a_deg": ..., "runs": [...], ...}). */
void report_fmvss126_json(FILE *fp, const zmp_fmvss126 *f);
/* The series as rows (one per run; a variant's runs beside the baseline's
 * with the prefix "variant_"). */
void report_fmvss126_table(FILE *fp, char sep, const zmp_fmvss126 *b, const zmp_fmvss126 *v);

#endif
