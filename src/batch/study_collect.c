/* study_collect.c - --collect DIR: every case folder of a study into one
 * table in case order, each case's status (ok, failed, missing), and the
 * study exports over it (doc/studies.md §5-§6).
 *
 * The cases' settings come from DIR/study.cfg (the canonical study the run
 * wrote), their metrics from each case's results.json, so the table needs
 * neither the original study file nor the base config.
 */
#include "batch/study_run.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/atomicfile.h"
#include "core/results.h"
#include "core/units.h"
#include "export/study_export.h"
#include "report/json.h"
#include "report/number.h"
#include "report/table.h"
#include "report/version.h"

enum { ST_OK, ST_FAILED, ST_MISSING };
static const char *const status_word[] = { "ok", "failed", "missing" };

typedef struct collected {
	zmp_study *s;
	char hash[20];
	long n;
	unsigned char *status, *ok;
	double *metrics;          /* n x ZMP_NMETRICS */
	char **error;             /* failed cases' messages */
} collected;

/* A whole file, NUL-terminated (NULL if it cannot be read). */
static char *
slurp(const char *path)
{
	FILE *fp = fopen(path, "r");
	char *buf = NULL;
	size_t cap = 0;

	if (fp == NULL)
		return NULL;
	if (getdelim(&buf, &cap, '\0', fp) < 0) {
		free(buf);
		buf = NULL;
	}
	fclose(fp);
	return buf;
}

/* The baseline's metrics from a results JSON (our own writer's layout,
 * doc/output.md §2): 0, or -1 if one is missing or no number (null is
 * NAN: a nullable metric, doc/output.md §5). */
static int
read_metrics(const char *json, double *m)
{
	const char *p = strstr(json, "\"baseline\""), *end;
	char key[64], num[64];
	int i;

	if (p == NULL || (p = strstr(p, "\"metrics\": {")) == NULL ||
	    (end = strchr(p, '}')) == NULL)
		return -1;
	for (i = 0; i < ZMP_NMETRICS; i++) {
		const char *v;
		size_t n = 0;
		snprintf(key, sizeof key, "\"%s\": ", zmp_metric_names[i]);
		v = strstr(p, key);
		if (v == NULL || v > end)
			return -1;
		v += strlen(key);
		if (strncmp(v, "null", 4) == 0) {   /* a metric that does not exist there */
			m[i] = NAN;
			continue;
		}
		while (v[n] && strchr("0123456789+-.eE", v[n]) && n + 1 < sizeof num)
			n++;
		memcpy(num, v, n);
		num[n] = '\0';
		if (units_strtod(num, &m[i]) != 0)
			return -1;
	}
	return 0;
}

/* Case I's status, metrics or error, from its folder. */
static void
read_case(collected *c, const char *dir, long i)
{
	char cdir[PATH_MAX], path[PATH_MAX + 16], want[64];
	char *text;

	c->status[i] = ST_MISSING;
	study_case_dir(cdir, sizeof cdir, dir, i);
	snprintf(path, sizeof path, "%s/done", cdir);
	if ((text = slurp(path)) == NULL)
		return;
	snprintf(want, sizeof want, "ok %s\n", c->hash);
	if (strcmp(text, want) == 0) {
		free(text);
		snprintf(path, sizeof path, "%s/results.json", cdir);
		text = slurp(path);
		if (text && read_metrics(text, &c->metrics[i * ZMP_NMETRICS]) == 0)
			c->status[i] = ST_OK, c->ok[i] = 1;
		free(text);
		return;
	}
	snprintf(want, sizeof want, "failed %s\n", c->hash);
	if (strcmp(text, want) == 0) {
		free(text);
		snprintf(path, sizeof path, "%s/error.txt", cdir);
		text = slurp(path);
		c->status[i] = ST_FAILED;
		if (text && *text && text[strlen(text) - 1] == '\n')
			text[strlen(text) - 1] = '\0';
		c->error[i] = text ? text : strdup("(no error.txt)");
		return;
	}
	free(text);
}

/* ---- the table --------------------------------------------------------- */

static void
write_table(FILE *fp, const collected *c, char sep)
{
	int k, m, nk = study_nkeys(c->s);
	long i;

	fputs("case", fp);
	for (k = 0; k < nk; k++)
		fprintf(fp, "%c%s", sep, study_key(c->s, k));
	report_table_header(fp, sep, NULL, report_metric_key, 0, ZMP_NMETRICS, 1);
	fprintf(fp, "%cstatus\n", sep);
	for (i = 0; i < c->n; i++) {
		fprintf(fp, "%ld", i);
		for (k = 0; k < nk; k++)
			report_table_cell(fp, sep, 0, study_case_si(c->s, i, k));
		for (m = 0; m < ZMP_NMETRICS; m++)
			if (c->ok[i])
				report_table_cell(fp, sep, 0, c->metrics[i * ZMP_NMETRICS + m]);
			else
				report_table_empty(fp, sep);
		fprintf(fp, "%c%s\n", sep, status_word[c->status[i]]);
	}
}

static void
json_list(FILE *fp, const collected *c, const char *name, int st)
{
	long i;
	int first = 1;

	fprintf(fp, ",\n \"%s\": [", name);
	for (i = 0; i < c->n; i++)
		if (c->status[i] == st) {
			fprintf(fp, "%s%ld", first ? "" : ", ", i);
			first = 0;
		}
	fputc(']', fp);
}

static void
write_json(FILE *fp, const collected *c, const char *dir)
{
	int k, m, nk = study_nkeys(c->s), first;
	long i;

	fputs("{\"zmptui\": {\"version\": ", fp);
	report_json_string(fp, report_version());
	fputs("},\n \"study\": {\"folder\": ", fp);
	report_json_string(fp, dir);
	fprintf(fp, ", \"design\": \"%s\", \"cases\": %ld, \"keys\": [",
	        study_design_name(study_get_design(c->s)), c->n);
	for (k = 0; k < nk; k++) {
		fputs(k ? ", " : "", fp);
		report_json_string(fp, study_key(c->s, k));
	}
	fputs("]},\n \"cases\": [", fp);
	for (i = 0; i < c->n; i++) {
		fprintf(fp, "%s\n    {\"case\": %ld, \"status\": \"%s\", \"settings\": {",
		        i ? "," : "", i, status_word[c->status[i]]);
		for (k = 0, first = 1; k < nk; k++) {
			double v = study_case_si(c->s, i, k);
			if (!isfinite(v))
				continue;   /* oat: the key stays at the base */
			fputs(first ? "" : ", ", fp);
			report_json_string(fp, study_key(c->s, k));
			fputs(": ", fp);
			fprintf(fp, "%s", report_n(v).s);
			first = 0;
		}
		fputc('}', fp);
		if (c->ok[i]) {
			fputs(", \"metrics\": {", fp);
			for (m = 0; m < ZMP_NMETRICS; m++) {
				fputs(m ? ", " : "", fp);
				double x = c->metrics[i * ZMP_NMETRICS + m];
				if (isfinite(x))
					report_json_pair(fp, report_metric_key(m), x);
				else   /* a nullable metric (doc/output.md §5) */
					fprintf(fp, "\"%s\": null", report_metric_key(m));
			}
			fputc('}', fp);
		} else if (c->error[i]) {
			fputs(", \"error\": ", fp);
			report_json_string(fp, c->error[i]);
		}
		fputc('}', fp);
	}
	fputs("]", fp);
	json_list(fp, c, "missing", ST_MISSING);
	json_list(fp, c, "failed", ST_FAILED);
	fputs("}\n", fp);
}

static int
write_out(FILE *fp, const collected *c, const study_options *o)
{
	if (o->format == ZMP_FMT_JSON)
		write_json(fp, c, o->collect);
	else
		write_table(fp, c, REPORT_SEP(o->format == ZMP_FMT_CSV));
	return fflush(fp) != 0 || ferror(fp) ? -1 : 0;
}

static int
print_table(const collected *c, const study_options *o)
{
	zmp_err err;
	atomic_file *af;

	if (o->output == NULL) {
		if (write_out(stdout, c, o) != 0) {
			fprintf(stderr, "zmptui: standard output: cannot write: %s\n", strerror(errno));
			return 2;
		}
		return 0;
	}
	zmp_err_clear(&err);
	if ((af = atomic_open(o->output, &err)) == NULL) {
		fprintf(stderr, "zmptui: %s\n", err.msg);
		return 2;
	}
	if (write_out(atomic_stream(af), c, o) != 0) {
		atomic_abort(af);
		fprintf(stderr, "zmptui: %s: cannot write: %s\n", o->output, strerror(errno));
		return 2;
	}
	if (atomic_commit(af, &err) != 0) {
		fprintf(stderr, "zmptui: %s\n", err.msg);
		return 2;
	}
	return 0;
}

/* Missing and failed cases named on stderr; 1 if there are any. */
static int
report_gaps(const collected *c, const char *dir)
{
	long i, nmiss = 0, nfail = 0, shown = 0;

	for (i = 0; i < c->n; i++) {
		if (c->status[i] == ST_FAILED) {
			nfail++;
			if (shown++ < 20)
				fprintf(stderr, "zmptui: %s: case %ld failed: %s\n", dir, i, c->error[i]);
		}
		nmiss += c->status[i] == ST_MISSING;
	}
	if (nmiss) {
		fprintf(stderr, "zmptui: %s: %ld of %ld cases missing:", dir, nmiss, c->n);
		for (i = 0, shown = 0; i < c->n && shown < 20; i++)
			if (c->status[i] == ST_MISSING)
				fprintf(stderr, " %ld", i), shown++;
		fputs(nmiss > 20 ? " ...\n" : "\n", stderr);
	}
	return nmiss || nfail ? 1 : 0;
}

/* ---- the exports --------------------------------------------------------- */

static int
key_index(const zmp_study *s, const char *name, size_t len)
{
	int k;

	for (k = 0; k < study_nkeys(s); k++)
		if (strlen(study_key(s, k)) == len && strncmp(study_key(s, k), name, len) == 0)
			return k;
	return -1;
}

static int
metric_index(const char *name)
{
	int m;

	for (m = 0; m < ZMP_NMETRICS; m++)
		if (strcmp(zmp_metric_names[m], name) == 0)
			return m;
	return -1;
}

/* --metric and --over: 0, or the exit status of a bad one. */
static int
export_choices(const study_options *o, const zmp_study *s, study_export_options *eo)
{
	const char *comma;

	eo->metric = metric_index(o->metric ? o->metric : "peak_gain_db");
	if (eo->metric < 0) {
		fprintf(stderr, "zmptui: --metric: '%s' is not a metric (dc_gain_db, "
		        "peak_gain_db, ... as in the results' \"metrics\")\n", o->metric);
		return 2;
	}
	eo->k1 = 0;
	eo->k2 = study_nkeys(s) > 1 ? 1 : -1;
	if (o->over) {
		comma = strchr(o->over, ',');
		eo->k1 = comma ? key_index(s, o->over, (size_t)(comma - o->over)) : -1;
		eo->k2 = comma ? key_index(s, comma + 1, strlen(comma + 1)) : -1;
		if (eo->k1 < 0 || eo->k2 < 0 || eo->k1 == eo->k2) {
			fprintf(stderr, "zmptui: --over: '%s' is not two different varied keys "
			        "KEY1,KEY2\n", o->over);
			return 2;
		}
	}
	return 0;
}

static int
write_exports(const study_options *o, const collected *c)
{
	study_export_options eo;
	study_collected sc;
	char note[2048] = "";
	zmp_err err;
	int rc;

	memset(&eo, 0, sizeof eo);
	if ((rc = export_choices(o, c->s, &eo)) != 0)
		return rc;
	eo.dir = o->export_dir;
	eo.force = o->force;
	sc.s = c->s;
	sc.n = c->n;
	sc.ok = c->ok;
	sc.metrics = c->metrics;
	zmp_err_clear(&err);
	rc = study_export_write(&eo, &sc, note, sizeof note, &err);
	if (rc < 0) {
		fprintf(stderr, "zmptui: %s\n", err.msg);
		return 2;
	}
	if (note[0])
		fprintf(stderr, "zmptui: %s: %s\n", o->export_dir, note);
	return rc;
}

int
study_collect(const study_options *o)
{
	char path[PATH_MAX + 32];
	collected c;
	zmp_err err;
	long i;
	int status = 2, gaps;

	memset(&c, 0, sizeof c);
	zmp_err_clear(&err);
	snprintf(path, sizeof path, "%s/study.cfg", o->collect);
	if ((c.s = study_load(path, &err)) == NULL) {
		fprintf(stderr, "zmptui: %s%s\n", err.msg,
		        access(path, F_OK) != 0 ? " (not a study folder?)" : "");
		return 2;
	}
	c.n = study_ncases(c.s);
	snprintf(c.hash, sizeof c.hash, "%016llx", (unsigned long long)study_hash(c.s));
	c.status = calloc((size_t)c.n, 1);
	c.ok = calloc((size_t)c.n, 1);
	c.metrics = calloc((size_t)c.n * ZMP_NMETRICS, sizeof *c.metrics);
	c.error = calloc((size_t)c.n, sizeof *c.error);
	if (!c.status || !c.ok || !c.metrics || !c.error) {
		fputs("zmptui: out of memory\n", stderr);
		goto out;
	}
	for (i = 0; i < c.n; i++)
		read_case(&c, o->collect, i);
	if (o->export_dir && (status = write_exports(o, &c)) == 2)
		goto out;
	gaps = report_gaps(&c, o->collect);
	if (!o->export_dir || o->output)
		status = print_table(&c, o);
	if (status == 0)
		status = gaps;
out:
	for (i = 0; c.error && i < c.n; i++)
		free(c.error[i]);
	free(c.error);
	free(c.metrics);
	free(c.ok);
	free(c.status);
	study_free(c.s);
	return status;
}
