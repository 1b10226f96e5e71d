/* fuzz_csvlog.c - libFuzzer harness for the CSV log reader (csvlog.h) and
 * the measured-log analysis behind it (measured.h).
 *
 * Input: the bytes of a log file.  They are written to a temporary file
 * (the reader takes paths: it streams) and read three ways: csvlog with the
 * measured columns, with and without CSVLOG_UNIFORM, and measured_analyse
 * for the bundled unladen example on a 4-point grid.
 *
 * Besides "no crash, no leak, no UB", the harness checks the reader's
 * promises and abort()s when one is broken:
 *  - every error is "FILE:LINE:..." with a message after it;
 *  - a column the header has reads finite, one it lacks NAN;
 *  - time increases strictly (and, with UNIFORM, within 1 % of the first
 *    interval); csvlog_count counts the samples returned;
 *  - csvlog_read_all agrees with the streaming reader, sample for sample;
 *  - an analysis that succeeds has finite gain and phase where valid and
 *    coherence in [0, 1], flagged exactly below 0.8.
 *
 * Built by "make fuzz" (clang -fsanitize=fuzzer,address,undefined); the
 * same file is linked into tests/test_fuzz_csvlog (gcc, make check), which
 * replays tests/fuzz/regress-csvlog, tests/fuzz/seeds-csvlog and the
 * bad-log catalogue tests/data/bad/log.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/config/config.h"
#include "core/measured/csvlog.h"
#include "core/measured/measured.h"
#include "core/analysis/sweep.h"

#include "fuzz_common.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The measured path's columns (src/core/measured/measured.c), in its order. */
static const csvlog_column cols[] = {
	{ "time", ZMP_Q_TIME, 1.0 }, { "steer", ZMP_Q_ANGLE, ZMP_DEG },
	{ "handwheel", ZMP_Q_ANGLE, ZMP_DEG }, { "y_zmp", ZMP_Q_LENGTH, 1.0 },
	{ "roll", ZMP_Q_ANGLE, ZMP_DEG }, { "roll_rate", ZMP_Q_ANGULAR_RATE, 0 },
	{ "yaw_rate", ZMP_Q_ANGULAR_RATE, 0 }, { "ay", ZMP_Q_ACCEL, 0 },
	{ "roll_accel", ZMP_Q_ANGULAR_ACCEL, 0 }, { "yaw_accel", ZMP_Q_ANGULAR_ACCEL, 0 },
	{ "pitch", ZMP_Q_ANGLE, ZMP_DEG }, { "pitch_rate", ZMP_Q_ANGULAR_RATE, 0 },
	{ "az", ZMP_Q_ACCEL, 0 }, { "fz_fl", ZMP_Q_FORCE, 0 }, { "fz_fr", ZMP_Q_FORCE, 0 },
	{ "fz_rl", ZMP_Q_FORCE, 0 }, { "fz_rr", ZMP_Q_FORCE, 0 },
};
#define NCOLS ((int)(sizeof cols / sizeof cols[0]))

static char path[4096];
static zmp_config *cfg;

static void
cleanup(void)
{
	unlink(path);
	config_free(cfg);
}

static void
die(const char *what, const char *detail)
{
	fprintf(stderr, "fuzz_csvlog: BROKEN PROMISE: %s%s%s\n", what,
	        detail ? ": " : "", detail ? detail : "");
	abort();
}

/* ERR is "PATH:LINE:..." with a message, or "PATH: ..." (I/O). */
static void
check_message(const char *err)
{
	size_t n = strlen(path);
	const char *p = err + n;

	if (strncmp(err, path, n) != 0 || *p != ':')
		die("a message without the file", err);
	if (p[1] != ' ') {
		if (!(p[1] >= '1' && p[1] <= '9'))
			die("a message without the line", err);
		p += 2;
		while (*p >= '0' && *p <= '9')
			p++;
		if (*p != ':')
			die("a message's line not followed by ':'", err);
	}
	if (strlen(p) < 4)
		die("a message with nothing after the place", err);
}

/* Stream the file; the samples into *V (N of them) for comparison. */
static int
stream(unsigned opts, double **v, size_t *n)
{
	char err[1024];
	double row[NCOLS], prev = 0, dt = 0;
	csvlog *r;
	int rc, j;

	*v = NULL;
	*n = 0;
	if (csvlog_open(path, cols, NCOLS, opts, &r, err, sizeof err) != 0) {
		check_message(err);
		return -1;
	}
	while ((rc = csvlog_next(r, row, err, sizeof err)) == 1) {
		double *nv = realloc(*v, (*n + 1) * NCOLS * sizeof **v);
		if (nv == NULL)
			abort();
		*v = nv;
		for (j = 0; j < NCOLS; j++) {
			if (csvlog_has(r, cols[j].name) ? !isfinite(row[j]) : !isnan(row[j]))
				die("a value neither finite nor the NAN of a missing column", cols[j].name);
		}
		if (*n >= 1 && !(row[0] > prev))
			die("time not increasing", NULL);
		if (*n == 1)
			dt = row[0] - prev;
		if ((opts & CSVLOG_UNIFORM) && *n >= 2 && fabs(row[0] - prev - dt) > 0.01 * dt * (1 + 1e-9))
			die("an interval off by more than 1 %", NULL);
		prev = row[0];
		memcpy(*v + *n * NCOLS, row, sizeof row);
		(*n)++;
		if (csvlog_count(r) != *n)
			die("csvlog_count", NULL);
	}
	if (rc < 0)
		check_message(err);
	csvlog_close(r);
	return rc;
}

static void
check_read_all(unsigned opts, int rc, const double *v, size_t n)
{
	csvlog_data d;
	char err[1024];
	int ra = csvlog_read_all(path, cols, NCOLS, opts, &d, err, sizeof err);

	if ((ra == 0) != (rc == 0))
		die("csvlog_read_all and the stream disagree on success", NULL);
	if (ra == 0) {
		if (d.n != n || (n && memcmp(d.v, v, n * NCOLS * sizeof *v) != 0)) {
			/* NANs compare unequal bytewise only if their bits differ: fine */
			size_t i;
			for (i = 0; i < n * NCOLS && d.n == n; i++)
				if (!(d.v[i] == v[i] || (isnan(d.v[i]) && isnan(v[i]))))
					die("csvlog_read_all's samples differ from the stream's", NULL);
			if (d.n != n)
				die("csvlog_read_all's count differs from the stream's", NULL);
		}
		csvlog_data_free(&d);
	} else {
		check_message(err);
		if (d.v != NULL || d.n != 0)
			die("a failed csvlog_read_all left data", NULL);
	}
}

static void
check_measured(void)
{
	static const double f[4] = { 0.1, 0.5, 1, 3 };
	zmp_measured m;
	zmp_err err;
	int i;

	if (cfg == NULL)
		return;
	if (measured_analyse(path, config_vehicle(cfg), config_test(cfg), f, 4, &m, &err) != 0) {
		if (err.msg[0] == '\0')
			die("measured_analyse failed without a message", NULL);
		if (m.points != NULL || m.npoints != 0)
			die("a failed analysis left points", NULL);
		return;
	}
	if (m.npoints != 4)
		die("measured_analyse: not the grid's points", NULL);
	for (i = 0; i < m.npoints; i++) {
		const zmp_measured_point *p = &m.points[i];
		if (!(p->coherence >= 0 && p->coherence <= 1))
			die("coherence outside [0, 1]", NULL);
		if (p->low_coherence != (!p->valid || p->coherence < ZMP_MEASURED_COHERENCE_MIN))
			die("the low-coherence flag", NULL);
		if (p->valid && (!isfinite(p->gain_db) || !isfinite(p->phase_deg)))
			die("a valid point that is not finite", NULL);
		if (p->cop_valid && (!m.has_cop || !isfinite(p->cop_gain_db)
		                     || !(p->cop_coherence >= 0 && p->cop_coherence <= 1)))
			die("a y_cop estimate without loads, or not finite", NULL);
	}
	measured_free(&m);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	double *v;
	size_t n;
	int rc, k;

	if (!ready) {
		zmp_err err;
		fuzz_tmpfile(path, sizeof path, "csvlog");
		atexit(cleanup);
		zmp_core_init();
		cfg = config_load(ZMP_SRCDIR "/share/zmptui/examples/gmc2500-unladen.cfg", &err);
		ready = 1;
	}
	fuzz_put(path, data, size);
	for (k = 0; k < 2; k++) {
		unsigned opts = k ? CSVLOG_UNIFORM : 0;
		rc = stream(opts, &v, &n);
		check_read_all(opts, rc, v, n);
		free(v);
	}
	check_measured();
	return 0;
}
