/* test_study.c - study files (doc/studies.md §1-§2, §6): the case order
 * worked out by hand, the lhs strata, the generator against splitmix64's
 * published first output, every error path, the canonical text's hash, and
 * the effects of a made-up linear metric whose answer is known. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "core/config/config.h"
#include "core/study/study.h"

#define EX ZMP_SRCDIR "/share/zmptui/examples/"

static zmp_config *base;

static zmp_study *
load(const char *text, zmp_err *err)
{
	zmp_study *s = study_load_string(text, strlen(text), "t.study", EX, err);

	if (s != NULL && study_resolve(s, base, err) != 0) {
		study_free(s);
		return NULL;
	}
	return s;
}

/* TEXT is refused with a message containing WANT. */
static void
refused(const char *text, const char *want, int line)
{
	zmp_err err;
	zmp_study *s;

	zmp_err_clear(&err);
	s = load(text, &err);
	check_count++;
	if (s != NULL || strstr(err.msg, want) == NULL) {
		check_failures++;
		fprintf(stderr, "%s:%d: want an error with \"%s\", got %s\"%s\"\n", __FILE__, line,
		        want, s ? "a study; " : "", err.msg);
	}
	study_free(s);
}
#define REFUSED(text, want) refused(text, want, __LINE__)

#define HEAD "[study]\nbase = gmc2500-unladen.cfg\n"
#define TWO "[vary mass]\nvalues = 2500 2600 kg\n[vary speed]\nrange = 20 .. 30 m/s\nsteps = 3\n"

static void
test_full(void)
{
	zmp_err err;
	zmp_study *s = load(HEAD "design = full\n" TWO, &err);
	const double mass[2] = { 2500, 2600 }, speed[3] = { 20, 25, 30 };
	char text[96];
	long k;
	double v;
	zmp_config *c;

	CHECK(s != NULL);
	if (s == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	CHECK(study_ncases(s) == 6);
	/* last key fastest: case k = 3 i + j has mass[i], speed[j] */
	for (k = 0; k < 6; k++) {
		CHECK_NEAR(study_case_si(s, k, 0), mass[k / 3], 0, 0);
		CHECK_NEAR(study_case_si(s, k, 1), speed[k % 3], 0, 0);
	}
	CHECK(study_case_text(s, 4, 0, text, sizeof text) == 1 && strcmp(text, "2600 kg") == 0);
	CHECK(study_case_text(s, 4, 1, text, sizeof text) == 1 && strcmp(text, "25 m/s") == 0);
	CHECK(study_case_text(s, 6, 0, text, sizeof text) == -1);
	/* applied through config_set: the config holds the case's values */
	c = config_dup(base);
	CHECK(study_apply(s, 5, c, &err) == 0);
	CHECK(config_get(c, "mass", &v) == 0 && v == 2600);
	CHECK(config_get(c, "speed", &v) == 0 && v == 30);
	config_free(c);
	study_free(s);
}

static void
test_oat(void)
{
	zmp_err err;
	zmp_study *s = load(HEAD "design = oat\n" TWO, &err);
	char text[96];

	CHECK(s != NULL);
	if (s == NULL)
		return;
	/* mass at each value (speed at the base), then speed at each */
	CHECK(study_ncases(s) == 5);
	CHECK(study_case_si(s, 0, 0) == 2500 && isnan(study_case_si(s, 0, 1)));
	CHECK(study_case_si(s, 1, 0) == 2600 && isnan(study_case_si(s, 1, 1)));
	CHECK(isnan(study_case_si(s, 2, 0)) && study_case_si(s, 2, 1) == 20);
	CHECK(study_case_si(s, 3, 1) == 25 && study_case_si(s, 4, 1) == 30);
	CHECK(study_case_text(s, 2, 0, text, sizeof text) == 0);
	study_free(s);
}

/* Units: a bare number means what it means in a config file. */
static void
test_units(void)
{
	zmp_err err;
	zmp_study *s = load(HEAD "[vary steer_amplitude]\nvalues = 1 2\n"
	                         "[vary payload.rack.height]\nvalues = 150 cm\n", &err);

	/* the unladen base has no rack: that key is refused */
	CHECK(s == NULL);
	CHECK_STR_CONTAINS(err.msg, "payload.rack.height");
	s = load(HEAD "[vary steer_amplitude]\nvalues = 1 2\n[vary cg_height]\nvalues = 80cm\n",
	         &err);
	CHECK(s != NULL);
	if (s == NULL)
		return;
	CHECK_NEAR(study_case_si(s, 1, 0), 2 * 3.14159265358979323846 / 180, 1e-15, 0);
	CHECK_NEAR(study_case_si(s, 0, 1), 0.8, 1e-15, 0);
	study_free(s);
}

static void
test_lhs(void)
{
	zmp_err err;
	zmp_study *s = load(HEAD "design = lhs\nsamples = 10\nseed = 1\n"
	                         "[vary mass]\nrange = 2400 .. 2900 kg\n"
	                         "[vary speed]\nrange = 20 .. 30 m/s\nsteps = 4\n"
	                         "[vary roll_damping]\nvalues = 6000 7000\n", &err);
	int seen[2][10], k, n6000 = 0;
	long i;

	CHECK(s != NULL);
	if (s == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	CHECK(study_ncases(s) == 10);
	memset(seen, 0, sizeof seen);
	for (i = 0; i < 10; i++) {
		double m = study_case_si(s, i, 0), u = study_case_si(s, i, 1);
		int a = (int)floor((m - 2400) / 500 * 10), b = (int)floor((u - 20) / 10 * 10);
		CHECK(m >= 2400 && m < 2900 && u >= 20 && u < 30);
		if (a >= 0 && a < 10)
			seen[0][a]++;
		if (b >= 0 && b < 10)
			seen[1][b]++;
		n6000 += study_case_si(s, i, 2) == 6000;
	}
	/* one case per stratum, for each key */
	for (k = 0; k < 10; k++)
		CHECK(seen[0][k] == 1 && seen[1][k] == 1);
	CHECK(n6000 == 5);   /* a listed key: each value in an equal share */
	for (k = 0; k < 2; k++)
		for (i = 0; i < 10; i++)
			CHECK(study_lhs_stratum(1, k, i, 10) >= 0);
	study_free(s);
}

static void
test_generator(void)
{
	/* splitmix64 from state 0: its first output (Vigna's reference code) */
	CHECK(study_mix64(0) == 0xe220a8397b1dcdafULL);
	CHECK(study_mix64(0x9e3779b97f4a7c15ULL) == 0x6e789e6aa1b965f4ULL);
}

static void
test_errors(void)
{
	char big[4096];
	int k;

	REFUSED("[vary mass]\nvalues = 1 kg\n", "t.study:1: no [study] section");
	REFUSED("mass = 1\n[study]\n", "t.study:1: mass: outside a section");
	REFUSED("[study]\n[vary mass]\nvalues = 2500\n", "t.study:1: [study]: base: required");
	REFUSED(HEAD "design = big\n", "t.study:3: design: 'big' is not one of full, oat, lhs");
	REFUSED(HEAD "samples = 1000001\n", "t.study:3: samples:");
	REFUSED(HEAD "samples = 0\n", "t.study:3: samples:");
	REFUSED(HEAD "design = lhs\n[vary mass]\nrange = 1 .. 2 t\n",
	        "t.study:1: [study]: samples: required by design = lhs");
	REFUSED(HEAD "seed = -1\n", "t.study:3: seed:");
	REFUSED(HEAD "colour = red\n", "t.study:3: unknown key 'colour' in [study]");
	REFUSED(HEAD "base = x.cfg\n", "t.study:3: base: given twice (line 2)");
	REFUSED(HEAD, "t.study:1: no [vary KEY] section");
	REFUSED(HEAD "[vary mass]\nvalues =\n", "t.study:4: mass: values: empty");
	REFUSED(HEAD "[vary mass]\nvalues = 1 x 2\n", "t.study:4: mass: values: 'x' is not a number");
	REFUSED(HEAD "[vary mass]\nvalues = 1 2 furlongs\n", "t.study:4: mass: values: unknown unit 'furlongs'");
	REFUSED(HEAD "[vary mass]\nrange = 2500 .. 2600 kg\nsteps = 1\n",
	        "t.study:5: mass: steps: '1' is not a whole number from 2 to 1000000");
	REFUSED(HEAD "[vary mass]\nrange = 2500 .. 2600 kg\nsteps = 2.5\n", "t.study:5: mass: steps:");
	REFUSED(HEAD "[vary mass]\nrange = 2500 .. 2600 kg\n",
	        "t.study:3: mass: steps: required with range (design = full)");
	REFUSED(HEAD "[vary mass]\nvalues = 2500\nsteps = 3\n",
	        "t.study:5: mass: steps: goes with range, not values");
	REFUSED(HEAD "[vary mass]\nvalues = 2500\nrange = 1 .. 2\n",
	        "t.study:5: mass: range: the section already has values (line 4)");
	REFUSED(HEAD "[vary mass]\nrange = 2500 to 2600\nsteps = 2\n", "t.study:4: mass: range: expected A .. B");
	REFUSED(HEAD "[vary mass]\nrange = 2500 .. 2500\nsteps = 2\n", "t.study:4: mass: range: both ends are equal");
	REFUSED(HEAD "[vary mass]\nrange = 2 t .. 2600 kg\nsteps = 2\n", "t.study:4: mass: range: two units");
	REFUSED(HEAD "[vary mass]\n", "t.study:3: mass: values or range: required");
	REFUSED(HEAD "[vary mass]\nvalues = 1\n[vary mass]\nvalues = 2\n",
	        "t.study:5: [vary mass] given twice (line 3)");
	REFUSED(HEAD "[vary mass]\nlevels = 3\n", "t.study:4: mass: unknown key 'levels' in [vary]");
	REFUSED(HEAD "[vary]\n", "t.study:3: unknown section [vary]");
	REFUSED(HEAD "[vary a b]\n", "t.study:3: [vary KEY]: expected one config key");
	REFUSED(HEAD "[vehicle]\n", "t.study:3: unknown section [vehicle]");
	REFUSED(HEAD "[vary mass\n", "t.study:3: bad section header");
	REFUSED(HEAD "just words\n", "t.study:3: expected 'key = value'");
	REFUSED(HEAD "base = \"x.cfg\n", "t.study:3: base: unterminated quote");
	/* against the base config */
	REFUSED(HEAD "[vary mas]\nvalues = 1\n", "t.study:3: [vary mas]: no such key");
	REFUSED(HEAD "[vary spacing]\nvalues = 1 2\n", "t.study:3: [vary spacing]: takes a word");
	REFUSED(HEAD "[vary name]\nvalues = 1 2\n", "t.study:3: [vary name]: takes a word");
	REFUSED(HEAD "[vary speed]\nvalues = 20 30 kg\n", "t.study:4: speed: unit 'kg' is a mass, not a speed");
	REFUSED(HEAD "[vary points]\nvalues = 10 20 Hz\n", "t.study:4: points: a whole number, without a unit");
	REFUSED(HEAD "[vary points]\nvalues = 10 20.5\n", "t.study:4: points: 20.5 is not a whole number");
	{
		zmp_err e;
		zmp_study *ok = load(HEAD "[vary points]\nrange = 10 .. 20\nsteps = 3\n", &e);
		CHECK(ok != NULL && study_case_si(ok, 1, 0) == 15);   /* 10 15 20: fine */
		study_free(ok);
	}
	REFUSED(HEAD "[vary points]\nrange = 10 .. 20\nsteps = 4\n",
	        "t.study:4: points: the range's steps give 13.3333333333333, not a whole number");
	REFUSED(HEAD "[vary mass]\nvalues = 2500 -5 kg\n", "t.study:4: mass:");
	REFUSED(HEAD "[vary sprung_mass]\nrange = 2000 .. 3000 kg\nsteps = 2\n",
	        "t.study:4: sprung_mass:");
	/* the case count: 7 keys of 10 values is 1e7 cases; 6 would be the bound */
	strcpy(big, HEAD);
	for (k = 0; k < 7; k++)
		snprintf(big + strlen(big), sizeof big - strlen(big),
		         "[vary %s]\nvalues = 1 2 3 4 5 6 7 8 9 10\n",
		         (const char *[]){ "mass", "sprung_mass", "cg_height", "speed", "roll_inertia",
		                           "yaw_inertia", "roll_stiffness" }[k]);
	REFUSED(big, "t.study:1: [study]: design = full: more than 1000000 cases (at [vary roll_stiffness])");
}

/* The folder's copy parses back to the same study: same hash, same cases. */
static void
test_canonical(void)
{
	zmp_err err;
	zmp_study *s = load(HEAD "design = lhs\nsamples = 7\nseed = 42\n"
	                         "[vary mass]\nrange = 2400 .. 2900 kg\n"
	                         "[vary steer_amplitude]\nvalues = 1 2\n", &err), *t;
	char *text;
	long i;

	CHECK(s != NULL);
	if (s == NULL)
		return;
	text = study_canonical(s);
	CHECK(text != NULL);
	CHECK_STR_CONTAINS(text, "values = 1 2 deg");
	t = study_load_string(text, strlen(text), "canon", NULL, &err);
	CHECK(t != NULL);
	if (t) {
		CHECK(study_hash(t) == study_hash(s));
		for (i = 0; i < 7; i++)
			CHECK(study_case_si(t, i, 0) == study_case_si(s, i, 0) &&
			      study_case_si(t, i, 1) == study_case_si(s, i, 1));
	}
	free(text);
	study_free(t);
	study_free(s);
}

static void
test_effects(void)
{
	zmp_err err;
	zmp_study *s = load(HEAD "design = full\n" TWO, &err), *l;
	double y[64], e[3], lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
	unsigned char ok[64];
	long i;
	int k;

	CHECK(s != NULL);
	if (s == NULL)
		return;
	for (i = 0; i < 6; i++) {
		y[i] = 2 * study_case_si(s, i, 0) + 0.5 * study_case_si(s, i, 1);
		ok[i] = 1;
	}
	CHECK(study_effects(s, y, ok, e, &err) == 0);
	CHECK_NEAR(e[0], 2 * 100, 1e-12, 0);
	CHECK_NEAR(e[1], 0.5 * 10, 1e-12, 0);
	/* without case 0: mass 2500 is seen at speeds 25, 30 only */
	ok[0] = 0;
	CHECK(study_effects(s, y, ok, e, &err) == 0);
	CHECK_NEAR(e[0], 2 * 100 + 0.5 * (25 - 27.5), 1e-12, 0);
	study_free(s);

	l = load(HEAD "design = lhs\nsamples = 40\nseed = 3\n"
	              "[vary mass]\nrange = 2400 .. 2900 kg\n[vary speed]\nrange = 20 .. 30 m/s\n",
	         &err);
	CHECK(l != NULL);
	if (l == NULL)
		return;
	for (i = 0; i < 40; i++) {
		y[i] = 1 + 2 * study_case_si(l, i, 0) - 3 * study_case_si(l, i, 1);
		ok[i] = 1;
		for (k = 0; k < 2; k++) {
			lo[k] = fmin(lo[k], study_case_si(l, i, k));
			hi[k] = fmax(hi[k], study_case_si(l, i, k));
		}
	}
	CHECK(study_effects(l, y, ok, e, &err) == 0);
	CHECK_NEAR(e[0], 2 * (hi[0] - lo[0]), 1e-8, 0);
	CHECK_NEAR(e[1], -3 * (hi[1] - lo[1]), 1e-8, 0);
	study_free(l);
}

int
main(void)
{
	zmp_err err;

	base = config_load(EX "gmc2500-unladen.cfg", &err);
	if (base == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	test_full();
	test_oat();
	test_units();
	test_lhs();
	test_generator();
	test_errors();
	test_canonical();
	test_effects();
	config_free(base);
	return check_done("test_study");
}
