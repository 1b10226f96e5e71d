/* fuzz_profile.c - libFuzzer harness for manoeuvre steer profiles
 * ([manoeuvre profile] file = PATH, doc/config.md §7, doc/physics.md §16.1).
 *
 * Input: the bytes of a profile CSV ("time [s], steer [deg]" or
 * "handwheel").  They are written to a temporary file and run as the
 * profile manoeuvre of the bundled unladen example (linear model, 10 Hz
 * histories to keep a 600 s profile cheap).  Besides "no crash, no leak, no
 * UB", the harness abort()s when a promise is broken:
 *  - a refusal says something and carries no NaN or inf outside the quotes
 *    that give back the file's own text: a value that is not finite never
 *    reaches a message;
 *  - a run that succeeds has every history sample finite, a margin that is
 *    finite and at most 1, and a lift only at a time inside the run.
 *
 * Built by "make fuzz" (clang -fsanitize=fuzzer,address,undefined); the
 * same file is linked into tests/test_fuzz_profile (gcc, make check), which
 * replays tests/fuzz/regress-profile and tests/fuzz/seeds-profile.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/config/config.h"
#include "core/analysis/manoeuvre.h"
#include "core/analysis/sweep.h"

#include "fuzz_common.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);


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
	fprintf(stderr, "fuzz_profile: BROKEN PROMISE: %s%s%s\n", what, detail ? ": " : "",
	        detail ? detail : "");
	abort();
}

/* "nan", "-nan" or "inf" as a word of its own, outside the quotes that
 * give back what the file said ('time [inf': its own header) */
static int
has_nonfinite_word(const char *s)
{
	const char *p;
	int quoted = 0;

	for (p = s; *p; p++) {
		if (*p == '\'')
			quoted = !quoted;
		if (quoted)
			continue;
		int start = p == s || !((p[-1] >= 'a' && p[-1] <= 'z') || p[-1] == '_');
		if (start && (strncmp(p, "nan", 3) == 0 || strncmp(p, "inf", 3) == 0) &&
		    !((p[3] >= 'a' && p[3] <= 'z') || p[3] == '_'))
			return 1;
	}
	return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	zmp_manoeuvre_opts o = { 10, 0, NULL };
	zmp_manoeuvre_result r;
	zmp_manoeuvres mp;
	zmp_err e;
	int k, i;

	if (!ready) {
		fuzz_tmpfile(path, sizeof path, "profile");
		zmp_core_init();
		cfg = config_load(ZMP_SRCDIR "/share/zmptui/examples/gmc2500-unladen.cfg", &e);
		if (cfg == NULL)
			die("the bundled example does not load", e.msg);
		atexit(cleanup);
		ready = 1;
	}
	fuzz_put(path, data, size);
	config_manoeuvres(cfg, &mp);
	snprintf(mp.profile.file, sizeof mp.profile.file, "%s", path);
	memset(&r, 0, sizeof r);
	if (manoeuvre_run(config_vehicle(cfg), config_test(cfg), &mp, ZMP_MAN_PROFILE, &o, &r,
	                  &e) != 0) {
		if (strlen(e.msg) < 8)
			die("a refusal that says nothing", e.msg);
		if (!mentions_nonfinite(data, size) && has_nonfinite_word(e.msg))
			die("a NaN or inf in a message", e.msg);
		manoeuvre_result_free(&r);
		return 0;
	}
	if (!isfinite(r.min_zmp_margin) || r.min_zmp_margin > 1)
		die("a margin that is not finite or past 1", NULL);
	if (r.lift.time_s > r.end_s + 1e-9)
		die("a lift after the run's end", NULL);
	for (i = 0; i < r.n; i++) {
		if (!isfinite(r.t[i]))
			die("a history time that is not finite", NULL);
		for (k = 0; k < ZMP_MH_N; k++)
			if (r.h[k] != NULL && !isfinite(r.h[k][i]))
				die("a history sample that is not finite", NULL);
	}
	manoeuvre_result_free(&r);
	return 0;
}
