/* manoeuvre_out.h - manoeuvres and the tip-up sequence as programs read
 * them (doc/output.md §7): the JSON blocks, and the history (or the tip-up
 * runs) as TSV/CSV columns.  Batch prints them; the designer's view and
 * the export take the columns' names, units and scales from here.
 *
 * Owns: nothing; writes to the caller's FILE.
 */
#ifndef ZMP_REPORT_MANOEUVRE_OUT_H
#define ZMP_REPORT_MANOEUVRE_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "core/analysis/manoeuvre.h"
#include "core/analysis/results.h"
#include "report/results_out.h"

/* The history's columns: "time_s", then one a ZMP_MH_* channel, each a
 * name (TSV header and JSON key) and the scale from SI into its unit. */
#define REPORT_NMAN (1 + ZMP_MH_N)
typedef struct report_man_col {
	const char *name;     /* "roll_rate_deg_s" */
	int channel;          /* ZMP_MH_*; -1: the time */
	double scale;         /* value in the column = SI value * scale */
	const char *label;    /* for plots: "roll rate (deg/s)" */
} report_man_col;
extern const report_man_col report_man_cols[REPORT_NMAN];
const char *report_man_name(int k);
/* Column K of R at sample I, in the column's unit. */
double report_man_value(const zmp_manoeuvre_result *r, int k, int i);

/* What --manoeuvre and --tip-up print: R's manoeuvre set with the vehicles'
 * names and files.  0, or -1 (write error). */
int report_manoeuvre(FILE *fp, zmp_format fmt, const zmp_results *r);

/* The manoeuvre's JSON block ("name" ... "history") and the tip-up's, as
 * they appear under "manoeuvre" and "tip_up" of a vehicle. */
void report_manoeuvre_json(FILE *fp, const zmp_manoeuvre_result *m, int with_history);
void report_tipup_json(FILE *fp, const zmp_tipup_result *t);
/* ', "manoeuvre": {...}, "tip_up": {...}' of vehicle I (0 baseline, 1
 * variant) of S, as they close a vehicle block; nothing when S is NULL.
 * report_results() calls it, so a sweep's JSON carries them too. */
void report_manoeuvre_vehicle_keys(FILE *fp, const zmp_manoeuvre_set *s, int i);

/* The sentence of every result of a linear model (doc/physics.md §16). */
extern const char report_linear_tyre_note[];

/* 1 if every number it would print is finite; else 0 and WHAT says where. */
int report_manoeuvre_finite(const zmp_results *r, char *what, size_t len);

#endif
