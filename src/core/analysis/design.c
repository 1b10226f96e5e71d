/* design.c - what the design analyses share: the metric space, one
 * evaluation of a config, values with units, the problem's words, the
 * variant file (design.h, doc/physics.md §17). */
#include "core/analysis/design.h"

#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/sweep.h"
#include "core/base/units.h"

/* The sensitivity's headline metrics (doc/physics.md §17.1), as metric-space indexes. */
const int design_head[DESIGN_NHEAD] = { 14, 17, 5, 8, DESIGN_METRIC_SSF, 11 };

int
design_metric_index(const char *name)
{
	int i;

	for (i = 0; i < ZMP_NMETRICS; i++)
		if (strcmp(name, zmp_metric_names[i]) == 0)
			return i;
	return strcmp(name, "ssf") == 0 ? DESIGN_METRIC_SSF : -1;
}

const char *
design_metric_name(int id)
{
	if (id >= 0 && id < ZMP_NMETRICS)
		return zmp_metric_names[id];
	return id == DESIGN_METRIC_SSF ? "ssf" : "";
}

int
design_metric_banded(int id)
{
	/* dc, peak gain/freq, notch gain/freq, critical steer/freq, cop dc/peak,
	 * critical_steer_lin_deg: the ones read off grid points; the refined
	 * peak and notch: located from the grid's (doc/physics.md §4.10) */
	static const int banded[] = { 0, 1, 2, 3, 4, 8, 9, 10, 11, 13, 14, 15, 16, 17 };
	size_t i;

	for (i = 0; i < sizeof banded / sizeof banded[0]; i++)
		if (banded[i] == id)
			return 1;
	return 0;
}

double
design_metric(const zmp_vehicle_result *r, int id, const double *band)
{
	zmp_vehicle_result sub;
	double v;
	int i, n = 0;

	if (id == DESIGN_METRIC_SSF)
		return r->derived.ssf;
	if (id < 0 || id >= ZMP_NMETRICS)
		return NAN;
	if (band == NULL || !design_metric_banded(id))
		return zmp_metric_get(&r->metrics, id);
	/* The metrics of the grid points inside the band: the same definitions
	 * (results_finish) over fewer points. */
	sub = *r;
	sub.points = malloc((size_t)(r->npoints > 0 ? r->npoints : 1) * sizeof *sub.points);
	if (sub.points == NULL)
		return NAN;
	for (i = 0; i < r->npoints; i++)
		if (r->points[i].freq_hz >= band[0] && r->points[i].freq_hz <= band[1])
			sub.points[n++] = r->points[i];
	sub.npoints = n;
	v = NAN;
	if (n > 0) {
		results_finish(&sub);
		v = zmp_metric_get(&sub.metrics, id);
	}
	free(sub.points);
	return v;
}

int
design_evaluate(const zmp_config *c, const design_ctl *ctl, zmp_vehicle_result *out,
                zmp_err *err)
{
	return design_evaluate_band(c, ctl, NULL, out, err);
}

int
design_evaluate_band(const zmp_config *c, const design_ctl *ctl, const double *band,
                     zmp_vehicle_result *out, zmp_err *err)
{
	zmp_sweep *s = sweep_new(config_vehicle(c), config_test(c), config_path(c), err);
	int rc = 0;

	memset(out, 0, sizeof *out);
	if (s == NULL)
		return -1;
	if (ctl && ctl->simulated)
		rc = sweep_run(s, ctl->nthreads, err);
	/* the band's own peak and notch between its grid points (§4.10) */
	if (rc == 0 && band != NULL)
		rc = sweep_refine(s, band, err);
	if (rc == 0 && sweep_snapshot(s, out) != 0)
		rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	sweep_free(s);
	return rc;
}

/* The SI factor of the unit KEY shows (a bare number is in it). */
static int
shown_factor(const zmp_keyinfo *ki, double *f)
{
	*f = 1.0;
	if (ki->unit == NULL || ki->unit[0] == '\0')
		return 0;
	return units_factor(ki->quantity, ki->unit, f, NULL);
}

/* KEY of C as a numeric key the analyses may change. */
static int
numeric_key(const zmp_config *c, const char *key, zmp_keyinfo *ki, zmp_err *err)
{
	if (config_key_info(c, key, ki) != 0) {
		char hint[ZMP_NAME_MAX + 64];
		config_key_hint(c, key, hint, sizeof hint);
		if (hint[0])
			return zmp_err_set(err, ZMP_EINPUT, "%s: unknown key%s", key, hint);
		return zmp_err_set(err, ZMP_EINPUT, "%s: unknown key (zmptui --list-keys "
		                   "--load FILE lists them)", key);
	}
	if (ki->is_text || ki->is_integer)
		return zmp_err_set(err, ZMP_EINPUT, "%s: not a real-valued key", key);
	return 0;
}

int
design_parse_value(const zmp_config *c, const char *key, const char *text, double *si,
                   zmp_err *err)
{
	zmp_keyinfo ki;
	char unit[ZMP_UNIT_MAX], msg[256];
	double f;

	if (numeric_key(c, key, &ki, err) != 0)
		return -1;
	if (shown_factor(&ki, &f) != 0)
		f = 1.0;
	if (units_parse(text, ki.quantity, f, si, unit, sizeof unit, msg, sizeof msg) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s: '%s': %s", key, text, msg);
	return 0;
}

int
design_set_si(zmp_config *c, const char *key, double si, zmp_err *err)
{
	zmp_keyinfo ki;
	char num[64], text[96];

	if (numeric_key(c, key, &ki, err) != 0)
		return -1;
	if (units_format(si, ki.quantity, ki.unit ? ki.unit : "", 1.0, num, sizeof num) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s: cannot write %g", key, si);
	snprintf(text, sizeof text, "%s%s%s", num, ki.unit && ki.unit[0] ? " " : "",
	         ki.unit ? ki.unit : "");
	return config_set(c, key, text, err);
}

/* ---- the problem's words --------------------------------------------- */

/* TEXT without its white space into BUF. */
static void
squeeze(const char *text, char *buf, size_t len)
{
	size_t n = 0;

	for (; *text && n + 1 < len; text++)
		if (*text != ' ' && *text != '\t')
			buf[n++] = *text;
	buf[n] = '\0';
}

int
design_parse_objective(design_problem *p, const char *text, zmp_err *err)
{
	char buf[128];
	int id;

	squeeze(text, buf, sizeof buf);
	if (strncmp(buf, "min:", 4) != 0 && strncmp(buf, "max:", 4) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "--optimise: '%s' is not min:METRIC or "
		                   "max:METRIC", text);
	id = design_metric_index(buf + 4);
	if (id < 0)
		return zmp_err_set(err, ZMP_EINPUT, "--optimise: '%s': unknown metric (one of "
		                   "the metrics keys, or ssf)", buf + 4);
	p->metric = id;
	p->maximise = buf[1] == 'a';
	return 0;
}

int
design_parse_free(design_problem *p, const zmp_config *c, const char *text, zmp_err *err)
{
	const char *eq = strchr(text, '='), *dots = eq ? strstr(eq, "..") : NULL;
	design_freekey *f = &p->free[p->nfree];
	char lo[128], hi[128];
	int i;

	if (p->nfree >= DESIGN_MAX_FREE)
		return zmp_err_set(err, ZMP_EINPUT, "--free: at most %d free keys", DESIGN_MAX_FREE);
	if (eq == NULL || eq == text || dots == NULL || (size_t)(eq - text) >= sizeof f->key ||
	    (size_t)(dots - eq - 1) >= sizeof lo || strlen(dots + 2) >= sizeof hi)
		return zmp_err_set(err, ZMP_EINPUT, "--free %s: expected KEY=LO..HI", text);
	memcpy(f->key, text, (size_t)(eq - text));
	f->key[eq - text] = '\0';
	memcpy(lo, eq + 1, (size_t)(dots - eq - 1));
	lo[dots - eq - 1] = '\0';
	strcpy(hi, dots + 2);
	for (i = 0; i < p->nfree; i++)
		if (strcmp(p->free[i].key, f->key) == 0)
			return zmp_err_set(err, ZMP_EINPUT, "--free %s: %s is free already", text,
			                   f->key);
	if (design_parse_value(c, f->key, lo, &f->lo, err) != 0 ||
	    design_parse_value(c, f->key, hi, &f->hi, err) != 0)
		return zmp_err_prefix(err, "--free");
	if (!(f->lo < f->hi))
		return zmp_err_set(err, ZMP_EINPUT, "--free %s: LO must be below HI", text);
	p->nfree++;
	return 0;
}

int
design_parse_constraint(design_problem *p, const char *text, zmp_err *err)
{
	design_constraint *k = &p->cons[p->ncons];
	char buf[128], name[128];
	const char *op;

	if (p->ncons >= DESIGN_MAX_CONSTRAINTS)
		return zmp_err_set(err, ZMP_EINPUT, "--constraint: at most %d",
		                   DESIGN_MAX_CONSTRAINTS);
	squeeze(text, buf, sizeof buf);
	op = strstr(buf, ">=");
	if (op == NULL)
		op = strstr(buf, "<=");
	if (op == NULL || op == buf || units_strtod(op + 2, &k->bound) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "--constraint '%s': expected METRIC>=X or "
		                   "METRIC<=X (X a plain number in the metric's unit)", text);
	memcpy(name, buf, (size_t)(op - buf));
	name[op - buf] = '\0';
	k->metric = design_metric_index(name);
	if (k->metric < 0)
		return zmp_err_set(err, ZMP_EINPUT, "--constraint '%s': unknown metric '%s'", text,
		                   name);
	k->ge = op[0] == '>';
	snprintf(k->expr, sizeof k->expr, "%s", buf);
	p->ncons++;
	return 0;
}

int
design_parse_band(design_problem *p, const char *text, zmp_err *err)
{
	const char *dots = strstr(text, "..");
	char a[64], unit[ZMP_UNIT_MAX], msg[128];

	if (dots == NULL || (size_t)(dots - text) >= sizeof a)
		return zmp_err_set(err, ZMP_EINPUT, "--band %s: expected F1..F2 (Hz)", text);
	memcpy(a, text, (size_t)(dots - text));
	a[dots - text] = '\0';
	if (units_parse(a, ZMP_Q_FREQUENCY, 1.0, &p->band[0], unit, sizeof unit, msg,
	                sizeof msg) != 0 ||
	    units_parse(dots + 2, ZMP_Q_FREQUENCY, 1.0, &p->band[1], unit, sizeof unit, msg,
	                sizeof msg) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "--band %s: expected F1..F2 (Hz)", text);
	if (!(p->band[0] < p->band[1]) || !(p->band[0] > 0))
		return zmp_err_set(err, ZMP_EINPUT, "--band %s: need 0 < F1 < F2", text);
	p->has_band = 1;
	return 0;
}

int
design_parse_iterations(const char *text, int *n)
{
	char *end;
	long v;

	errno = 0;
	v = strtol(text, &end, 10);
	if (end == text || *end != '\0' || errno != 0 || v < 1 || v > DESIGN_MAX_ITER ||
	    !(text[0] >= '0' && text[0] <= '9'))
		return -1;
	if (n != NULL)
		*n = (int)v;
	return 0;
}

/* ---- freeing --------------------------------------------------------- */

void
design_sensitivity_free(zmp_sensitivity *s)
{
	if (s == NULL)
		return;
	free(s->rows);
	free(s->skipped);
	free(s);
}

void
design_optimisation_free(zmp_optimisation *o)
{
	if (o == NULL)
		return;
	free(o->history);
	free(o);
}

void
design_fit_free(zmp_fit *f)
{
	if (f == NULL)
		return;
	free(f->freq_hz);
	free(f);
}

void
design_free(zmp_design *d)
{
	if (d == NULL)
		return;
	design_sensitivity_free(d->sens);
	design_optimisation_free(d->opt);
	design_fit_free(d->fit);
	free(d);
}

/* N elements of SIZE from SRC into a new array (*DST; NULL for none). */
static int
dup_array(void **dst, const void *src, size_t n, size_t size)
{
	*dst = NULL;
	if (n == 0 || src == NULL)
		return 0;
	if ((*dst = malloc(n * size)) == NULL)
		return -1;
	memcpy(*dst, src, n * size);
	return 0;
}

int
design_copy(const zmp_design *d, zmp_design **out)
{
	zmp_design *c;
	int bad = 0;

	*out = NULL;
	if (d == NULL)
		return 0;
	if ((c = calloc(1, sizeof *c)) == NULL)
		return -1;
	if (d->sens && (c->sens = malloc(sizeof *c->sens)) != NULL) {
		*c->sens = *d->sens;
		bad |= dup_array((void **)&c->sens->rows, d->sens->rows, (size_t)d->sens->nrows,
		                 sizeof *d->sens->rows);
		bad |= dup_array((void **)&c->sens->skipped, d->sens->skipped,
		                 (size_t)d->sens->nskipped, sizeof *d->sens->skipped);
	}
	if (d->opt && (c->opt = malloc(sizeof *c->opt)) != NULL) {
		*c->opt = *d->opt;
		bad |= dup_array((void **)&c->opt->history, d->opt->history,
		                 (size_t)d->opt->nhistory, sizeof *d->opt->history);
	}
	if (d->fit && (c->fit = malloc(sizeof *c->fit)) != NULL) {
		zmp_fit *f = c->fit;
		size_t n = (size_t)d->fit->n;
		*f = *d->fit;
		/* the six arrays are one block (fit.c keep_curves) */
		bad |= dup_array((void **)&f->freq_hz, d->fit->freq_hz, 6 * n, sizeof *f->freq_hz);
		if (f->freq_hz) {
			f->meas_re = f->freq_hz + n;
			f->meas_im = f->meas_re + n;
			f->coherence = f->meas_im + n;
			f->model_re = f->coherence + n;
			f->model_im = f->model_re + n;
		}
	}
	if (bad || (d->sens && !c->sens) || (d->opt && !c->opt) || (d->fit && !c->fit)) {
		design_free(c);
		return -1;
	}
	*out = c;
	return 0;
}

/* ---- the variant file ------------------------------------------------ */

/* How the variant names BASE's file: its base name when both are in one
 * folder, else its absolute path (a relative path would depend on where
 * zmptui ran). */
static int
include_name(const char *base, const char *path, char *buf, size_t len)
{
	char rb[PATH_MAX], pd[PATH_MAX], tmp[PATH_MAX], rd[PATH_MAX];

	if (realpath(base, rb) == NULL)
		return -1;
	snprintf(tmp, sizeof tmp, "%s", path);
	snprintf(pd, sizeof pd, "%s", dirname(tmp));
	if (realpath(pd, rd) == NULL)
		return -1;
	snprintf(tmp, sizeof tmp, "%s", rb);
	if (strcmp(dirname(tmp), rd) == 0) {
		snprintf(tmp, sizeof tmp, "%s", rb);
		snprintf(buf, len, "%s", basename(tmp));
	} else {
		snprintf(buf, len, "%s", rb);
	}
	return 0;
}

/* Section of KEY: "vehicle", "tyre", "test" or "payload NAME". */
static void
key_section(const char *key, char *sec, size_t len, const char **bare)
{
	const char *dot;

	if (strncmp(key, "payload.", 8) == 0 && (dot = strchr(key + 8, '.')) != NULL) {
		snprintf(sec, len, "payload %.*s", (int)(dot - key - 8), key + 8);
		*bare = dot + 1;
	} else if (strncmp(key, "tyre.", 5) == 0) {
		snprintf(sec, len, "tyre");
		*bare = key + 5;
	} else {
		snprintf(sec, len, "?");
		*bare = key;
	}
}

/* S in double quotes, '"' and '\\' escaped: config_quote_value's rule
 * (doc/config.md §1), always quoted as a variant file has always written
 * them. */
static void
put_quoted(FILE *fp, const char *s)
{
	size_t len = 2 * strlen(s) + 3;
	char *q = malloc(len);

	if (q != NULL && config_quote_value(s, 1, q, len) == 0)
		fputs(q, fp);
	else
		fputs("\"\"", fp);   /* out of memory: the file fails its read-back */
	free(q);
}

/* The variant's name: the baseline's, saying it is a variant while there
 * is room for that. */
static void
variant_name(const zmp_config *base, char *buf, size_t len)
{
	snprintf(buf, len, "%s%s", config_vehicle(base)->name,
	         strlen(config_vehicle(base)->name) + 10 < ZMP_NAME_MAX ? " (variant)" : "");
}

/* The variant's text into a new buffer. */
static char *
variant_text(const zmp_config *base, const zmp_config *val, const char *const *keys,
             int nkeys, const char *how, const char *inc)
{
	char *text = NULL, sec[ZMP_NAME_MAX + 16], cur[ZMP_NAME_MAX + 16] = "", v[2 * 256 + 3];
	char name[ZMP_NAME_MAX + 16];
	size_t len = 0;
	FILE *fp = open_memstream(&text, &len);
	const char *l, *bare;
	int i, pass;

	if (fp == NULL)
		return NULL;
	for (l = how; l && *l; ) {
		const char *nl = strchr(l, '\n');
		int n = nl ? (int)(nl - l) : (int)strlen(l);
		fprintf(fp, "# %.*s\n", n, l);
		l += n + (nl != NULL);
	}
	fputs("include = ", fp);
	put_quoted(fp, inc);
	fputs("\n\n[vehicle]\nname = ", fp);
	variant_name(base, name, sizeof name);
	put_quoted(fp, name);
	fputc('\n', fp);
	/* [vehicle] and [test] keys first under their headers, then the rest */
	for (pass = 0; pass < 3; pass++)
		for (i = 0; i < nkeys; i++) {
			zmp_keyinfo ki;
			char raw[256];
			if (config_key_info(val, keys[i], &ki) != 0 ||
			    config_get_text(val, keys[i], raw, sizeof raw) != 0 ||
			    config_quote_value(raw, 0, v, sizeof v) != 0)
				continue;
			/* the name is written above, once (a --set name= too) */
			if (ki.is_text && ki.choices == NULL && strcmp(ki.section, "vehicle") == 0)
				continue;
			if (pass == 0 && strcmp(ki.section, "vehicle") == 0) {
				fprintf(fp, "%s = %s\n", keys[i], v);
			} else if (pass == 1 && strcmp(ki.section, "test") == 0) {
				if (strcmp(cur, "test") != 0)
					fputs("\n[test]\n", fp);
				snprintf(cur, sizeof cur, "test");
				fprintf(fp, "%s = %s\n", keys[i], v);
			} else if (pass == 2 && (strcmp(ki.section, "tyre") == 0 ||
			                         strcmp(ki.section, "payload") == 0)) {
				key_section(keys[i], sec, sizeof sec, &bare);
				if (strcmp(cur, sec) != 0)
					fprintf(fp, "\n[%s]\n", sec);
				snprintf(cur, sizeof cur, "%s", sec);
				fprintf(fp, "%s = %s\n", bare, v);
			}
		}
	if (fclose(fp) != 0) {
		free(text);
		return NULL;
	}
	return text;
}

int
design_write_variant(const zmp_config *base, const zmp_config *val,
                     const char *const *keys, int nkeys, const char *how,
                     const char *path, zmp_err *err)
{
	char inc[PATH_MAX], dir[PATH_MAX], tmp[PATH_MAX], name[ZMP_NAME_MAX + 16];
	char *text;
	zmp_config *c;
	int i, rc;

	if (config_path(base) == NULL || include_name(config_path(base), path, inc,
	                                              sizeof inc) != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot name the baseline's file from "
		                   "there", path);
	text = variant_text(base, val, keys, nkeys, how, inc);
	if (text == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	snprintf(tmp, sizeof tmp, "%s", path);
	snprintf(dir, sizeof dir, "%s", dirname(tmp));
	c = config_load_string(text, strlen(text), path, dir, err);
	free(text);
	if (c == NULL)
		return zmp_err_prefix(err, "%s: the variant does not load", path);
	/* loaded back, it must hold the values it was written for, and the
	 * name (whatever its quotes) */
	variant_name(base, name, sizeof name);
	if (strcmp(config_vehicle(c)->name, name) != 0) {
		config_free(c);
		return zmp_err_set(err, ZMP_ECOMPUTE, "%s: the name does not read back as written",
		                   path);
	}
	for (i = 0; i < nkeys; i++) {
		double a, b;
		zmp_keyinfo ki;
		if (config_key_info(val, keys[i], &ki) == 0 && ki.is_text && ki.choices == NULL
		    && strcmp(ki.section, "vehicle") == 0)
			continue;   /* the name: checked above */
		if (config_get(c, keys[i], &a) != 0 || config_get(val, keys[i], &b) != 0 ||
		    fabs(a - b) > 1e-12 * fabs(b)) {
			config_free(c);
			return zmp_err_set(err, ZMP_ECOMPUTE, "%s: %s does not read back as written",
			                   path, keys[i]);
		}
	}
	rc = config_save(c, path, err);
	config_free(c);
	return rc;
}
