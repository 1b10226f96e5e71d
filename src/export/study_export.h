/* study_export.h - the study exports (doc/studies.md §6): a gnuplot carpet
 * (a contour map) of one metric over two varied keys, and the ranked table
 * of every key's effect on every metric.
 *
 * Writes into a new folder DIR (refused when it exists and is not empty,
 * unless FORCE), through a temporary folder renamed into place, like the
 * design-review export (export.h): carpet.dat, carpet.gp, effects.tsv, and
 * carpet.png / carpet.svg when gnuplot is found.  An oat study varies one
 * key at a time, so it has no carpet: only the effects.
 *
 * Owns: nothing; reads the caller's collected table.
 */
#ifndef ZMP_STUDY_EXPORT_H
#define ZMP_STUDY_EXPORT_H

#include <stddef.h>

#include "core/analysis/results.h"
#include "core/study/study.h"

/* A study's collected metrics, as --collect read them. */
typedef struct study_collected {
	const zmp_study *s;
	long n;                   /* study_ncases */
	const unsigned char *ok;  /* case I has metrics */
	const double *metrics;    /* n x ZMP_NMETRICS, row I: case I */
} study_collected;

typedef struct study_export_options {
	const char *dir;
	int force;
	int metric;               /* index into zmp_metric_names: carpet and ranking */
	int k1, k2;               /* the carpet's keys (x, y) */
} study_export_options;

/* 0 (NOTE says what was not done: no gnuplot, no carpet for oat); -1
 * refused, nothing written (ERR); 1 failed while being written (a file could
 * not be written, rendering failed or left an image torn: ERR names the file
 * and why), nothing put in place and an existing folder untouched. */
int study_export_write(const study_export_options *o, const study_collected *c,
                       char *note, size_t notelen, zmp_err *err);

/* The effects of every key on metric M, ranked by size: ORDER[r] is the
 * key of rank r, EFFECT (nkeys x ZMP_NMETRICS) every key's effect on every
 * metric.  0 or -1 (ERR). */
int study_export_effects(const study_collected *c, int m, int *order, double *effect,
                         zmp_err *err);

#endif
