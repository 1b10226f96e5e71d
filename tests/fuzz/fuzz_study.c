/* fuzz_study.c - libFuzzer harness for study files (core/study/study.h).
 *
 * Input: the bytes of a study file, parsed by study_load_string() with the
 * bundled examples' folder as its own (so "base = gmc2500-loaded.cfg"
 * resolves).  A study that parses is resolved against the bundled loaded
 * example (whatever base it names: the [vary] keys are what is checked),
 * and then, besides "no crash, no leak, no UB", the harness abort()s when
 * one of the study layer's promises is broken:
 *  - every error names the file ("fuzz.study:...") and says something, and
 *    no "nan" or "inf" reaches a message;
 *  - a study has 1 to STUDY_MAX_CASES cases and 1 to STUDY_MAX_KEYS keys;
 *  - a case sets a key (text, finite SI value) or leaves it at the base
 *    (NaN); cases out of range are refused;
 *  - the canonical text parses and resolves again to the same hash and the
 *    same cases, setting for setting (a run folder written by one process
 *    is recognised by another);
 *  - a case's config file, as the study writes it, loads when applying the
 *    case to the base succeeds, and gives the same value of every varied key
 *    (for studies whose base is that example).
 * At most 24 cases are looked at per input (the first, the last and a
 * spread), so an input of a million cases costs no more than a small one.
 *
 * Built by "make fuzz" (clang -fsanitize=fuzzer,address,undefined); the
 * same file is linked into tests/test_fuzz_study (gcc, make check), which
 * replays tests/fuzz/regress-study and tests/fuzz/seeds-study.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE   /* realpath */
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config.h"
#include "core/study/study.h"
#include "core/analysis/sweep.h"

#include "fuzz_common.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif
#define EXAMPLES ZMP_SRCDIR "/share/zmptui/examples"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);


static zmp_config *base;
static int echoes;   /* the input itself says nan or inf: a message may quote it */

static void
cleanup(void)
{
	config_free(base);
}

static void
die(const char *what, const char *detail)
{
	fprintf(stderr, "fuzz_study: BROKEN PROMISE: %s%s%s\n", what, detail ? ": " : "",
	        detail ? detail : "");
	abort();
}

/* A message names the file, says something, and carries no NaN or inf
 * (a word of its own: "inflation" is fine; the file's own text given back
 * in quotes is the file's). */
static void
check_message(const zmp_err *e, const char *name)
{
	const char *p;

	if (strncmp(e->msg, name, strlen(name)) != 0 && strncmp(e->msg, EXAMPLES, strlen(EXAMPLES)) != 0)
		die("a message that does not name the file", e->msg);
	if (strlen(e->msg) < strlen(name) + 4)
		die("a message with nothing after the place", e->msg);
	if (echoes)
		return;
	for (p = e->msg; *p; p++) {
		if (*p == '\'') {   /* the file's own text, given back in quotes */
			const char *q = strchr(p + 1, '\'');
			if (q == NULL)
				break;
			p = q;
			continue;
		}
		int word_start = p == e->msg || !((p[-1] >= 'a' && p[-1] <= 'z') ||
		                                  (p[-1] >= 'A' && p[-1] <= 'Z') || p[-1] == '_');
		if (word_start && (strncmp(p, "nan", 3) == 0 || strncmp(p, "-nan", 4) == 0 ||
		                   strncmp(p, "inf", 3) == 0) &&
		    !((p[3] >= 'a' && p[3] <= 'z') || p[3] == '_'))
			die("a NaN or inf in a message", e->msg);
	}
}

/* The cases to look at: the first, the last and up to 22 spread between. */
static int
sample_cases(long n, long *out)
{
	int k = 0;
	long step = n > 22 ? n / 22 : 1, i;

	for (i = 0; i < n && k < 23; i += step)
		out[k++] = i;
	if (out[k - 1] != n - 1)
		out[k++] = n - 1;
	return k;
}

/* Case I's config as the study writes it loads, with the same varied values
 * as study_apply() gives. */
static void
check_case_config(const zmp_study *s, long i, const zmp_config *applied)
{
	char *text = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&text, &len);
	zmp_config *c;
	zmp_err e;
	int k;

	if (fp == NULL)
		abort();
	study_write_case_config(fp, s, base, i);
	if (fclose(fp) != 0)
		abort();
	c = config_load_string(text, len, "case.cfg", EXAMPLES, &e);
	if (c == NULL)
		die("a case that applies writes a config that does not load", e.msg);
	for (k = 0; k < study_nkeys(s); k++) {
		double a, b;
		if (config_get(applied, study_key(s, k), &a) != 0 ||
		    config_get(c, study_key(s, k), &b) != 0)
			die("a varied key that cannot be read back", study_key(s, k));
		if (!(a == b || fabs(a - b) <= 1e-12 * fabs(a)))
			die("a case config that does not give the case's value", study_key(s, k));
	}
	config_free(c);
	free(text);
}

static void
check_cases(const zmp_study *s, const zmp_study *again)
{
	/* a case's config includes the study's own base: it is compared only
	 * when that is the base the study was resolved against */
	char rb[PATH_MAX], rs[PATH_MAX];
	int same_base = realpath(EXAMPLES "/gmc2500-loaded.cfg", rb) != NULL &&
	                realpath(study_base_path(s), rs) != NULL && strcmp(rb, rs) == 0;
	long n = study_ncases(s), pick[24];
	int np, j, k, nk = study_nkeys(s);
	char buf[256], buf2[256];

	np = sample_cases(n, pick);
	if (study_case_text(s, n, 0, buf, sizeof buf) != -1 ||
	    study_case_text(s, -1, 0, buf, sizeof buf) != -1 ||
	    study_case_text(s, 0, nk, buf, sizeof buf) != -1)
		die("a case or key out of range is not refused", NULL);
	for (j = 0; j < np; j++) {
		long i = pick[j];
		zmp_config *c;
		zmp_err e;
		for (k = 0; k < nk; k++) {
			int set = study_case_text(s, i, k, buf, sizeof buf);
			double si = study_case_si(s, i, k);
			if (set < 0 || set > 1)
				die("study_case_text out of its range", NULL);
			if (set ? !isfinite(si) : !isnan(si))
				die("a setting's SI value neither finite nor the NaN of 'at the base'",
				    study_key(s, k));
			if (again != NULL) {
				int set2 = study_case_text(again, i, k, buf2, sizeof buf2);
				double si2 = study_case_si(again, i, k);
				if (set2 != set || (set && si2 != si && fabs(si2 - si) > 1e-12 * fabs(si)))
					die("the canonical text gives other cases", study_key(s, k));
			}
		}
		if ((c = config_dup(base)) == NULL)
			abort();
		memset(&e, 0, sizeof e);
		if (study_apply(s, i, c, &e) == 0) {
			if (same_base)
				check_case_config(s, i, c);
		} else if (e.msg[0] == '\0') {
			die("study_apply failed without a message", NULL);
		}
		config_free(c);
	}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	zmp_study *s, *again = NULL;
	char *canon;
	zmp_err e;

	if (!ready) {
		zmp_core_init();
		base = config_load(EXAMPLES "/gmc2500-loaded.cfg", &e);
		if (base == NULL)
			die("the bundled example does not load", e.msg);
		atexit(cleanup);
		ready = 1;
	}
	echoes = mentions_nonfinite(data, size);
	s = study_load_string((const char *)data, size, "fuzz.study", EXAMPLES, &e);
	if (s == NULL) {
		check_message(&e, "fuzz.study");
		return 0;
	}
	if (study_ncases(s) < 1 || study_ncases(s) > STUDY_MAX_CASES || study_nkeys(s) < 1 ||
	    study_nkeys(s) > STUDY_MAX_KEYS)
		die("a study's case or key count out of its bounds", NULL);
	if (study_resolve(s, base, &e) != 0) {
		check_message(&e, "fuzz.study");
		study_free(s);
		return 0;
	}
	if ((canon = study_canonical(s)) == NULL)
		abort();
	again = study_load_string(canon, strlen(canon), "canonical.study", EXAMPLES, &e);
	if (again == NULL)
		die("the canonical text does not parse", e.msg);
	if (study_resolve(again, base, &e) != 0)
		die("the canonical text does not resolve", e.msg);
	if (study_hash(again) != study_hash(s) || study_ncases(again) != study_ncases(s) ||
	    study_nkeys(again) != study_nkeys(s))
		die("the canonical text is another study", canon);
	check_cases(s, again);
	free(canon);
	study_free(again);
	study_free(s);
	return 0;
}
