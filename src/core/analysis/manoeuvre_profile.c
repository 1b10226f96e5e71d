/* manoeuvre_profile.c - a steer profile from a CSV log (doc/physics.md
 * §16.1, doc/config.md §7): "time [s], steer [deg]" (or "handwheel"),
 * read with the shared reader (csvlog.h), linear between samples. */
#include "core/analysis/manoeuvre_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/measured/csvlog.h"
#include "core/base/units.h"

/* Longest profile: the same 600 s as every manoeuvre duration. */
#define PROFILE_MAX_S 600.0

enum { PC_TIME, PC_STEER, PC_HANDWHEEL, PC_N };

static const csvlog_column profile_cols[PC_N] = {
	{ "time", ZMP_Q_TIME, 1.0 },
	{ "steer", ZMP_Q_ANGLE, ZMP_DEG },       /* road wheel, above the trim */
	{ "handwheel", ZMP_Q_ANGLE, ZMP_DEG },   /* over [vehicle] steering_ratio */
};

void
man_plan_free(man_plan *pl)
{
	if (pl->seg != pl->fixed)
		free(pl->seg);
	if (pl->seg_end != pl->fixed_end)
		free(pl->seg_end);
	pl->seg = pl->fixed;
	pl->seg_end = pl->fixed_end;
	pl->n = 0;
}

/* Sample I of D (column COL, road wheel after RATIO) is within LIMIT and
 * its ramp to the next has a finite slope; else ERR names FILE:LINE (the
 * header is line 1 and the reader refuses blank lines, so sample I is on
 * line I + 2).  Checked before anything runs, so an overflowing steer
 * never reaches the integrator (doc/physics.md §16.1). */
static int
profile_sample_ok(const char *file, const csvlog_data *d, size_t i, int col, double ratio,
                  double limit, zmp_err *err)
{
	double s = d->v[i * PC_N + col] / (col == PC_HANDWHEEL ? ratio : 1.0), slope;
	const char *what = col == PC_HANDWHEEL ? "handwheel" : "steer";

	if (!isfinite(s) || fabs(s) > limit) {
		/* the file's value in degrees, or in radians where degrees overflow */
		double raw = d->v[i * PC_N + col], rd = raw / ZMP_DEG;
		const char *u = isfinite(rd) ? "deg" : "rad";
		if (!isfinite(rd))
			rd = raw;
		if (!isfinite(s))
			return zmp_err_set(err, ZMP_EINPUT, "profile: %s:%zu: %s %.6g %s is not a "
			                   "finite road-wheel angle (steering_ratio %.6g)", file, i + 2,
			                   what, rd, u, ratio);
		if (col == PC_HANDWHEEL) {
			int deg = isfinite(s / ZMP_DEG);
			return zmp_err_set(err, ZMP_EINPUT, "profile: %s:%zu: handwheel %.6g %s is "
			                   "%.6g %s of road-wheel steer (steering_ratio %.6g), past "
			                   "steer_limit %.6g deg", file, i + 2, rd, u,
			                   deg ? s / ZMP_DEG : s, deg ? "deg" : "rad", ratio,
			                   limit / ZMP_DEG);
		}
		return zmp_err_set(err, ZMP_EINPUT, "profile: %s:%zu: steer %.6g %s is past "
		                   "steer_limit %.6g deg", file, i + 2, rd, u, limit / ZMP_DEG);
	}
	if (i + 1 < d->n) {
		double s1 = d->v[(i + 1) * PC_N + col] / (col == PC_HANDWHEEL ? ratio : 1.0);
		double dt = d->v[(i + 1) * PC_N] - d->v[i * PC_N];
		slope = (s1 - s) / dt;
		if (isfinite(s1) && !isfinite(slope))
			return zmp_err_set(err, ZMP_EINPUT, "profile: %s:%zu: the %s's rate from "
			                   "line %zu is not finite (%.6g s between the samples)", file,
			                   i + 3, what, i + 2, dt);
	}
	return 0;
}

int
man_profile_plan(const char *file, double ratio, double limit, man_plan *pl, double *peak,
                 zmp_err *err)
{
	csvlog_data d;
	char msg[ZMP_ERR_MAX - 64];
	size_t i;
	int col;

	memset(pl, 0, sizeof *pl);
	pl->seg = pl->fixed;
	pl->seg_end = pl->fixed_end;
	pl->event_steer = NAN;
	if (csvlog_read_all(file, profile_cols, PC_N, 0, &d, msg, sizeof msg) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "profile: %s", msg);
	if (d.has[PC_STEER] == d.has[PC_HANDWHEEL]) {
		int both = d.has[PC_STEER];
		csvlog_data_free(&d);
		return zmp_err_set(err, ZMP_EINPUT, "profile: %s:1: needs one steer column: "
		                   "steer (road wheel) or handwheel, %s", file,
		                   both ? "not both" : "neither is there");
	}
	if (d.n < 2 || d.v[(d.n - 1) * PC_N] - d.v[0] > PROFILE_MAX_S) {
		int few = d.n < 2;
		double span = few ? 0 : d.v[(d.n - 1) * PC_N] - d.v[0];
		csvlog_data_free(&d);
		return few ? zmp_err_set(err, ZMP_EINPUT, "profile: %s: needs two samples at "
		                         "least", file)
		           : zmp_err_set(err, ZMP_EINPUT, "profile: %s: %.6g s long, more than "
		                         "%g s", file, span, PROFILE_MAX_S);
	}
	col = d.has[PC_STEER] ? PC_STEER : PC_HANDWHEEL;
	for (i = 0; i < d.n; i++)
		if (profile_sample_ok(file, &d, i, col, ratio, limit, err) != 0) {
			csvlog_data_free(&d);
			return -1;
		}
	pl->seg = calloc(d.n - 1, sizeof *pl->seg);
	pl->seg_end = calloc(d.n - 1, sizeof *pl->seg_end);
	if (pl->seg == NULL || pl->seg_end == NULL) {
		csvlog_data_free(&d);
		man_plan_free(pl);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	/* times from the first sample; a ramp from each sample to the next */
	*peak = 0;
	for (i = 0; i + 1 < d.n; i++) {
		double t0 = d.v[i * PC_N], t1 = d.v[(i + 1) * PC_N];
		double s0 = d.v[i * PC_N + col], s1 = d.v[(i + 1) * PC_N + col];
		man_seg *s = &pl->seg[pl->n++];
		if (col == PC_HANDWHEEL) {
			s0 /= ratio;
			s1 /= ratio;
		}
		s->type = SEG_LIN;
		s->s0 = s0;
		s->slope = (s1 - s0) / (t1 - t0);
		s->dur = t1 - t0;
		*peak = fmax(*peak, fmax(fabs(s0), fabs(s1)));
	}
	csvlog_data_free(&d);
	return 0;
}
