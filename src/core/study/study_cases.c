/* study_cases.c - a study's cases: their count and order, the settings of
 * each (doc/studies.md §2), the check against the base config, the
 * canonical text and hash (doc/studies.md §4), and the effects of each key
 * (doc/studies.md §6).
 */
#include "core/study/study_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_multifit.h>

/* Levels of key K: its values, or its range's steps (lhs draws instead). */
static long
levels(const st_key *k)
{
	return k->is_range ? k->steps : k->nvals;
}

int
st_count_cases(zmp_study *s, const char *file, int line, zmp_err *err)
{
	long n = s->design == STUDY_FULL ? 1 : 0;
	int k;

	if (s->design == STUDY_LHS) {
		s->ncases = s->samples;
		return 0;
	}
	for (k = 0; k < s->nkeys; k++) {
		long l = levels(&s->keys[k]);
		/* bounded before the product can overflow a long */
		if (s->design == STUDY_FULL ? n > STUDY_MAX_CASES / l : n > STUDY_MAX_CASES - l)
			return st_err(err, file, line,
			              "[study]: design = %s: more than %ld cases (at [vary %s])",
			              study_design_name(s->design), STUDY_MAX_CASES, s->keys[k].key);
		n = s->design == STUDY_FULL ? n * l : n + l;
	}
	s->ncases = n;
	return 0;
}

int
st_join_base(zmp_study *s, const char *dir, zmp_err *err)
{
	size_t n;

	free(s->base_path);
	if (s->base[0] == '/' || dir == NULL || *dir == '\0') {
		s->base_path = strdup(s->base);
	} else {
		n = strlen(dir) + strlen(s->base) + 2;
		if ((s->base_path = malloc(n)) != NULL)
			snprintf(s->base_path, n, "%s%s%s", dir,
			         dir[strlen(dir) - 1] == '/' ? "" : "/", s->base);
	}
	return s->base_path ? 0 : zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
}

/* ---- accessors ----------------------------------------------------------- */

const char *study_path(const zmp_study *s) { return s->path; }
const char *study_base_path(const zmp_study *s) { return s->base_path; }
study_design study_get_design(const zmp_study *s) { return s->design; }
int study_keep_full(const zmp_study *s) { return s->keep_full; }
long study_ncases(const zmp_study *s) { return s->ncases; }
int study_nkeys(const zmp_study *s) { return s->nkeys; }

const char *
study_key(const zmp_study *s, int k)
{
	return k >= 0 && k < s->nkeys ? s->keys[k].key : "";
}

const char *
study_design_name(study_design d)
{
	return d == STUDY_OAT ? "oat" : d == STUDY_LHS ? "lhs" : "full";
}

/* ---- the generator (doc/studies.md §2.3) --------------------------------- */

uint64_t
study_mix64(uint64_t x)
{
	x += 0x9e3779b97f4a7c15ULL;
	x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
	x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
	return x ^ (x >> 31);
}

/* Key K's stream: every draw for K starts from this. */
static uint64_t
key_stream(uint64_t seed, int k)
{
	return study_mix64(seed ^ study_mix64((uint64_t)k));
}

/* A bijection of 0..N-1: a four-round Feistel network on the smallest even
 * number of bits that holds N, walked until it lands below N.  Counter
 * based, so case I's stratum needs no table of the others. */
long
study_lhs_stratum(uint64_t seed, int k, long i, long n)
{
	uint64_t h = key_stream(seed, k), x = (uint64_t)i, mask;
	int half = 1, r;

	while (((uint64_t)1 << (2 * half)) < (uint64_t)n)
		half++;
	mask = ((uint64_t)1 << half) - 1;
	do {
		for (r = 0; r < 4; r++) {
			uint64_t L = x >> half, R = x & mask;
			uint64_t f = study_mix64(h ^ study_mix64(((uint64_t)r << 32) | R));
			x = (R << half) | (L ^ (f & mask));
		}
	} while (x >= (uint64_t)n);
	return (long)x;
}

/* Case I's position in its stratum for key K, uniform in [0, 1). */
static double
lhs_jitter(uint64_t seed, int k, long i)
{
	uint64_t z = study_mix64(key_stream(seed, k) + 2 * (uint64_t)i + 1);

	return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* ---- case settings --------------------------------------------------------- */

/* Case I's number for key K, as text in the key's unit, into BUF: 1, or 0
 * when the case leaves K at the base (oat). */
static int
case_number(const zmp_study *s, long i, int k, char *buf, size_t len)
{
	const st_key *key = &s->keys[k];
	long j = 0;
	double x;
	int m;

	if (s->design == STUDY_FULL) {
		long div = 1;
		for (m = s->nkeys - 1; m > k; m--)
			div *= levels(&s->keys[m]);     /* last key fastest */
		j = (i / div) % levels(key);
	} else if (s->design == STUDY_OAT) {
		for (m = 0; m < k; m++)
			i -= levels(&s->keys[m]);
		if (i < 0 || i >= levels(key))
			return 0;
		j = i;
	} else {
		long st = study_lhs_stratum(s->seed, k, i, s->ncases);
		if (!key->is_range) {
			/* each listed value in an equal share of the strata */
			snprintf(buf, len, "%s", key->tok[(long)((double)st * key->nvals / s->ncases)]);
			return 1;
		}
		x = key->lo + (key->hi - key->lo) * ((double)st + lhs_jitter(s->seed, k, i)) /
		    (double)s->ncases;
		snprintf(buf, len, "%.15g", key->is_integer ? nearbyint(x) : x);
		return 1;
	}
	if (!key->is_range) {
		snprintf(buf, len, "%s", key->tok[j]);
		return 1;
	}
	x = j == key->steps - 1 ? key->hi
	  : key->lo + (key->hi - key->lo) * (double)j / (double)(key->steps - 1);
	snprintf(buf, len, "%.15g", x);
	return 1;
}

int
study_case_text(const zmp_study *s, long i, int k, char *buf, size_t len)
{
	char num[64];

	if (i < 0 || i >= s->ncases || k < 0 || k >= s->nkeys)
		return -1;
	if (!case_number(s, i, k, num, sizeof num))
		return 0;
	if (s->keys[k].unit[0])
		snprintf(buf, len, "%s %s", num, s->keys[k].unit);
	else
		snprintf(buf, len, "%s", num);
	return 1;
}

double
study_case_si(const zmp_study *s, long i, int k)
{
	char num[64];
	double v;

	if (i < 0 || i >= s->ncases || k < 0 || k >= s->nkeys ||
	    !case_number(s, i, k, num, sizeof num) || units_strtod(num, &v) != 0)
		return NAN;
	return v * s->keys[k].factor;
}

int
study_apply(const zmp_study *s, long i, zmp_config *c, zmp_err *err)
{
	const char *keys[STUDY_MAX_KEYS], *texts[STUDY_MAX_KEYS];
	char buf[STUDY_MAX_KEYS][96];
	int k, n = 0;

	for (k = 0; k < s->nkeys; k++)
		if (study_case_text(s, i, k, buf[n], sizeof buf[n]) == 1) {
			keys[n] = s->keys[k].key;
			texts[n] = buf[n];
			n++;
		}
	if (n > 0 && config_set_many(c, keys, texts, n, err) != 0)
		return zmp_err_prefix(err, "case %ld", i);
	return 0;
}

/* A case's config file (study.h). */
void
study_write_case_config(FILE *fp, const zmp_study *s, const zmp_config *base, long i)
{
	static const char *const secs[] = { "vehicle", "payload", "test" };
	char text[128], prev[ZMP_NAME_MAX + 32] = "";
	const char *p;
	int pass, k;

	fprintf(fp, "# case %ld of %s, written by zmptui: the base with the case's "
	        "settings\ninclude = \"", i, study_path(s));
	for (p = study_base_path(s); *p; p++)   /* absolute (study_resolve) */
		fprintf(fp, "%s%c", *p == '"' || *p == '\\' ? "\\" : "", *p);
	fputs("\"\n", fp);
	for (pass = 0; pass < 3; pass++)
		for (k = 0; k < study_nkeys(s); k++) {
			zmp_keyinfo ki;
			const char *key = study_key(s, k);
			if (study_case_text(s, i, k, text, sizeof text) != 1 ||
			    config_key_info(base, key, &ki) != 0 || strcmp(ki.section, secs[pass]))
				continue;
			if (pass == 1) {
				/* "payload.NAME.KEY": a [payload NAME] per name */
				const char *name = ki.key + 8, *dot = strrchr(name, '.');
				char hdr[ZMP_NAME_MAX + 32];
				snprintf(hdr, sizeof hdr, "[payload %.*s]", (int)(dot - name), name);
				if (strcmp(hdr, prev) != 0)
					fprintf(fp, "%s\n", hdr);
				snprintf(prev, sizeof prev, "%s", hdr);
				fprintf(fp, "%s = %s\n", dot + 1, text);
				continue;
			}
			if (strcmp(prev, secs[pass]) != 0)
				fprintf(fp, "[%s]\n", secs[pass]);
			snprintf(prev, sizeof prev, "%s", secs[pass]);
			fprintf(fp, "%s = %s\n", ki.key, text);
		}
}

/* ---- resolution against the base --------------------------------------- */

/* The unit KEY's numbers are in, made explicit, and its factor. */
static int
resolve_unit(const zmp_study *s, st_key *key, const zmp_keyinfo *ki, zmp_err *err)
{
	const char *kind = NULL;

	if (ki->is_integer && key->unit[0])
		return st_err(err, s->path, key->vline, "%s: a whole number, without a unit",
		              key->key);
	if (key->unit[0] == '\0') {
		/* the config files' rule for a bare number: SI, or deg for angles */
		snprintf(key->unit, sizeof key->unit, "%s",
		         ki->quantity == ZMP_Q_ANGLE ? "deg" : units_si_name(ki->quantity));
	}
	if (key->unit[0] == '\0') {
		key->factor = 1.0;
		return 0;
	}
	if (units_factor(ki->quantity, key->unit, &key->factor, &kind) != 0)
		return st_err(err, s->path, key->vline, "%s: unit '%s' is %s, not %s", key->key,
		              key->unit, kind ? kind : "unknown", units_kind(ki->quantity));
	return 0;
}

/* Every value of KEY that a case can take alone, offered to config_set on
 * a copy of BASE: a value the config refuses is the study's error. */
static int
try_values(const zmp_study *s, const st_key *key, const zmp_config *base, zmp_err *err)
{
	zmp_config *c = config_dup(base);
	char text[96], num[64];
	long j, n = key->is_range ? 2 : key->nvals;
	int rc = 0;

	if (c == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (j = 0; rc == 0 && j < n; j++) {
		double v;
		if (key->is_range)
			snprintf(num, sizeof num, "%.15g", j ? key->hi : key->lo);
		else
			snprintf(num, sizeof num, "%s", key->tok[j]);
		units_strtod(num, &v);
		if (key->is_integer && v != floor(v))
			rc = st_err(err, s->path, key->vline, "%s: %s is not a whole number",
			            key->key, num);
		snprintf(text, sizeof text, "%s%s%s", num, key->unit[0] ? " " : "", key->unit);
		if (rc == 0 && config_set(c, key->key, text, err) != 0) {
			char msg[ZMP_ERR_MAX];
			snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
			rc = st_err(err, s->path, key->vline, "%s (value %s)", msg, text);
		}
	}
	config_free(c);
	return rc;
}

/* Range grids of whole-number keys must fall on whole numbers. */
static int
check_grid(const zmp_study *s, const st_key *key, zmp_err *err)
{
	char num[64];
	long i;
	double v;

	if (!key->is_integer || !key->is_range || s->design == STUDY_LHS)
		return 0;
	for (i = 0; i < s->ncases; i++)
		if (case_number(s, i, (int)(key - s->keys), num, sizeof num) &&
		    (units_strtod(num, &v) != 0 || v != floor(v)))
			return st_err(err, s->path, key->vline,
			              "%s: the range's steps give %s, not a whole number", key->key, num);
	return 0;
}

int
study_resolve(zmp_study *s, const zmp_config *base, zmp_err *err)
{
	char *real;
	int k;

	for (k = 0; k < s->nkeys; k++) {
		st_key *key = &s->keys[k];
		zmp_keyinfo ki;
		if (config_key_info(base, key->key, &ki) != 0)
			return st_err(err, s->path, key->line, "[vary %s]: no such key in %s",
			              key->key, config_path(base));
		if (ki.is_text)
			return st_err(err, s->path, key->line,
			              "[vary %s]: takes a word, not a number: it cannot be varied",
			              key->key);
		key->is_integer = ki.is_integer;
		if (resolve_unit(s, key, &ki, err) != 0 || try_values(s, key, base, err) != 0 ||
		    check_grid(s, key, err) != 0)
			return -1;
	}
	/* the same base named from another folder is the same study */
	real = realpath(s->base_path, NULL);
	if (real != NULL) {
		free(s->base_path);
		s->base_path = real;
	}
	return 0;
}

/* ---- canonical text, hash ------------------------------------------------- */

static void
put_quoted(FILE *fp, const char *v)
{
	fputc('"', fp);
	for (; *v; v++) {
		if (*v == '"' || *v == '\\')
			fputc('\\', fp);
		fputc(*v, fp);
	}
	fputc('"', fp);
}

char *
study_canonical(const zmp_study *s)
{
	char *text = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&text, &len);
	int k, j;

	if (fp == NULL)
		return NULL;
	fputs("# zmptui study, canonical form: the cases of this folder\n[study]\nbase = ", fp);
	put_quoted(fp, s->base_path);
	fprintf(fp, "\ndesign = %s\n", study_design_name(s->design));
	if (s->design == STUDY_LHS)
		fprintf(fp, "samples = %ld\nseed = %llu\n", s->samples,
		        (unsigned long long)s->seed);
	for (k = 0; k < s->nkeys; k++) {
		const st_key *key = &s->keys[k];
		fprintf(fp, "\n[vary %s]\n", key->key);
		if (key->is_range) {
			fprintf(fp, "range = %.17g .. %.17g %s\n", key->lo, key->hi, key->unit);
			if (s->design != STUDY_LHS)
				fprintf(fp, "steps = %ld\n", key->steps);
		} else {
			fputs("values =", fp);
			for (j = 0; j < key->nvals; j++)
				fprintf(fp, " %s", key->tok[j]);
			fprintf(fp, " %s\n", key->unit);
		}
	}
	if (fclose(fp) != 0) {
		free(text);
		return NULL;
	}
	return text;
}

uint64_t
study_hash(const zmp_study *s)
{
	char *text = study_canonical(s);
	uint64_t h = 0xcbf29ce484222325ULL;
	const char *p;

	for (p = text ? text : ""; *p; p++)
		h = (h ^ (unsigned char)*p) * 0x100000001b3ULL;
	free(text);
	return h;
}

/* ---- effects ----------------------------------------------------------------- */

/* full and oat: the mean metric at K's largest value minus at its smallest. */
static double
level_effect(const zmp_study *s, int k, const double *y, const unsigned char *ok)
{
	long nl = levels(&s->keys[k]), jlo = 0, jhi = 0, j, i, n[2] = { 0, 0 };
	double vlo = INFINITY, vhi = -INFINITY, sum[2] = { 0, 0 };
	int m;

	/* the levels' SI values: the first cases that take them */
	for (j = 0; j < nl; j++) {
		double v;
		const st_key *key = &s->keys[k];
		if (key->is_range)
			v = j == key->steps - 1 ? key->hi
			  : key->lo + (key->hi - key->lo) * (double)j / (double)(key->steps - 1);
		else
			units_strtod(key->tok[j], &v);
		if (v < vlo)
			vlo = v, jlo = j;
		if (v > vhi)
			vhi = v, jhi = j;
	}
	if (jlo == jhi)
		return NAN;
	for (i = 0; i < s->ncases; i++) {
		long lv = -1;
		if (!ok[i])
			continue;
		if (s->design == STUDY_OAT) {
			long off = 0;
			for (m = 0; m < k; m++)
				off += levels(&s->keys[m]);
			if (i >= off && i < off + nl)
				lv = i - off;
		} else {
			long div = 1;
			for (m = s->nkeys - 1; m > k; m--)
				div *= levels(&s->keys[m]);
			lv = (i / div) % nl;
		}
		if (lv == jlo)
			sum[0] += y[i], n[0]++;
		else if (lv == jhi)
			sum[1] += y[i], n[1]++;
	}
	return n[0] && n[1] ? sum[1] / (double)n[1] - sum[0] / (double)n[0] : NAN;
}

/* lhs: y = b0 + sum b_k x_k by least squares; effect b_k times K's span. */
static int
regression_effects(const zmp_study *s, const double *y, const unsigned char *ok,
                   double *effect, zmp_err *err)
{
	long i, n = 0, r = 0;
	int k, p = s->nkeys + 1;
	gsl_matrix *X = NULL, *cov = NULL;
	gsl_vector *Y = NULL, *b = NULL;
	gsl_multifit_linear_workspace *w = NULL;
	double chisq;

	for (k = 0; k < s->nkeys; k++)
		effect[k] = NAN;
	for (i = 0; i < s->ncases; i++)
		n += ok[i] != 0;
	if (n <= p)
		return 0;
	X = gsl_matrix_alloc((size_t)n, (size_t)p);
	Y = gsl_vector_alloc((size_t)n);
	b = gsl_vector_alloc((size_t)p);
	cov = gsl_matrix_alloc((size_t)p, (size_t)p);
	w = gsl_multifit_linear_alloc((size_t)n, (size_t)p);
	if (!X || !Y || !b || !cov || !w) {
		r = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	for (i = 0; i < s->ncases; i++) {
		if (!ok[i])
			continue;
		gsl_matrix_set(X, (size_t)r, 0, 1.0);
		for (k = 0; k < s->nkeys; k++)
			gsl_matrix_set(X, (size_t)r, (size_t)k + 1, study_case_si(s, i, k));
		gsl_vector_set(Y, (size_t)r, y[i]);
		r++;
	}
	r = 0;
	if (gsl_multifit_linear(X, Y, b, cov, &chisq, w) == 0)
		for (k = 0; k < s->nkeys; k++) {
			/* the span the sampled values cover, in SI */
			double lo = INFINITY, hi = -INFINITY;
			for (i = 0; i < s->ncases; i++) {
				double v = study_case_si(s, i, k);
				lo = v < lo ? v : lo;
				hi = v > hi ? v : hi;
			}
			effect[k] = gsl_vector_get(b, (size_t)k + 1) * (hi - lo);
		}
out:
	gsl_multifit_linear_free(w);
	gsl_matrix_free(cov);
	gsl_vector_free(b);
	gsl_vector_free(Y);
	gsl_matrix_free(X);
	return (int)r;
}

int
study_effects(const zmp_study *s, const double *y, const unsigned char *ok,
              double *effect, zmp_err *err)
{
	int k;

	if (s->design == STUDY_LHS)
		return regression_effects(s, y, ok, effect, err);
	for (k = 0; k < s->nkeys; k++)
		effect[k] = level_effect(s, k, y, ok);
	return 0;
}
