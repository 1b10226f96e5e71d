/* study_int.h - what study.c (parsing) and study_cases.c (case numbering,
 * resolution against the base, effects) share.  Not part of the API.
 */
#ifndef ZMP_STUDY_INT_H
#define ZMP_STUDY_INT_H

#include <limits.h>

#include "core/study/study.h"

typedef struct st_key {
	char key[ZMP_NAME_MAX + 32];
	int line;                 /* the [vary KEY] header */
	int vline, sline;         /* values/range line, steps line; 0: absent */
	int is_range;
	int nvals;                /* values: how many (tok[], as written) */
	char **tok;
	double lo, hi;            /* range ends, in UNIT */
	long steps;               /* range: grid points (0: none, lhs) */
	char unit[ZMP_UNIT_MAX];  /* as written; after study_resolve never "" unless
	                           * the key is a plain number */
	double factor;            /* UNIT to SI */
	int is_integer;           /* points, settle, cycles: whole numbers */
} st_key;

struct zmp_study {
	char *path;
	char base[PATH_MAX];      /* as written */
	char *base_path;          /* joined to the study's folder */
	study_design design;
	long samples;
	uint64_t seed;
	int keep_full;            /* keep = full: case folders beside the shards */
	int nkeys;
	st_key keys[STUDY_MAX_KEYS];
	long ncases;
};

int st_err(zmp_err *err, const char *file, int line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
/* The case count for the design, bounded by STUDY_MAX_CASES (an error at
 * FILE:LINE, the [study] header, past it). */
int st_count_cases(zmp_study *s, const char *file, int line, zmp_err *err);
/* s->base_path from s->base and DIR. */
int st_join_base(zmp_study *s, const char *dir, zmp_err *err);

#endif
