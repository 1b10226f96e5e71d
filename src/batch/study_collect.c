/* study_collect.c - --collect DIR: a study folder's shards into one table
 * in case order, each case's status (ok, failed, missing), and the study
 * exports over it (doc/studies.md §4-§6).
 *
 * The cases' settings come from DIR/study.cfg (the canonical study the run
 * wrote), their metrics from the shards' records (study_merge.h: streaming,
 * so the table of a million cases takes the memory of a few), so the table
 * needs neither the original study file nor the base config.
 */
#include "batch/study_run.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/base/atomicfile.h"
#include "core/analysis/results.h"
#include "report/study_merge.h"
#include "export/study_export.h"
#include "report/json.h"
#include "report/number.h"
#include "report/table.h"
#include "report/version.h"

static const char *const status_word[] = { "ok", "failed", "missing" };

/* What one pass of the merge does with each case (study_merge.h). */
typedef struct collect_ctx {
	const zmp_study *s;
	const char *dir;
	FILE *fp;                 /* the table */
	char sep;
	int json, list;           /* json: a case object each; list: the indices of LIST */
	int first;
	int gaps;                 /* this pass counts and names the gaps */
	long nmiss, nfail, shown, miss[20];
	unsigned char *ok;        /* exports: every case's metrics */
	double *metrics;
} collect_ctx;

static void
count_gap(collect_ctx *c, long i, int st, const shard_rec *r, const char *broken)
{
	if (!c->gaps)
		return;
	if (st == STUDY_FAILED) {
		c->nfail++;
		if (c->shown++ < 20)
			fprintf(stderr, "zmptui: %s: case %ld failed: %s\n", c->dir, i, r->error);
	} else if (st == STUDY_MISSING) {
		if (c->nmiss < 20) {
			c->miss[c->nmiss] = i;
			if (broken)   /* said, so that a case a record lies about is seen */
				fprintf(stderr, "zmptui: case %ld: %s: counted as missing\n", i, broken);
		}
		c->nmiss++;
	}
}

static int
table_row(void *ctx, long i, int st, const shard_rec *r, const char *broken)
{
	collect_ctx *c = ctx;
	int k, m, nk = study_nkeys(c->s);

	count_gap(c, i, st, r, broken);
	fprintf(c->fp, "%ld", i);
	for (k = 0; k < nk; k++)
		report_table_cell(c->fp, c->sep, 0, study_case_si(c->s, i, k));
	for (m = 0; m < ZMP_NMETRICS; m++)
		if (st != STUDY_OK || !isfinite(r->metrics[m]))
			report_table_empty(c->fp, c->sep);
		else if (r->text[m]) {
			/* the record's text is report_num's of the same number:
			 * copied, not parsed and printed again */
			fputc(c->sep, c->fp);
			fputs(r->text[m], c->fp);
		} else
			report_table_cell(c->fp, c->sep, 0, r->metrics[m]);
	fprintf(c->fp, "%c%s\n", c->sep, status_word[st]);
	return ferror(c->fp) ? -1 : 0;
}

static int
json_case(void *ctx, long i, int st, const shard_rec *r, const char *broken)
{
	collect_ctx *c = ctx;
	int k, m, nk = study_nkeys(c->s), first;
	FILE *fp = c->fp;

	count_gap(c, i, st, r, broken);
	fprintf(fp, "%s\n    {\"case\": %ld, \"status\": \"%s\", \"settings\": {",
	        i ? "," : "", i, status_word[st]);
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
	if (st == STUDY_OK) {
		fputs(", \"metrics\": {", fp);
		for (m = 0; m < ZMP_NMETRICS; m++) {
			fputs(m ? ", " : "", fp);
			if (isfinite(r->metrics[m]) && r->text[m])
				fprintf(fp, "\"%s\": %s", report_metric_key(m), r->text[m]);
			else if (isfinite(r->metrics[m]))
				report_json_pair(fp, report_metric_key(m), r->metrics[m]);
			else
				fprintf(fp, "\"%s\": null", report_metric_key(m));
		}
		fputc('}', fp);
	} else if (st == STUDY_FAILED) {
		fputs(", \"error\": ", fp);
		report_json_string(fp, r->error);
	}
	fputc('}', fp);
	return ferror(fp) ? -1 : 0;
}

static int
json_index(void *ctx, long i, int st, const shard_rec *r, const char *broken)
{
	collect_ctx *c = ctx;

	(void)r;
	(void)broken;
	if (st == c->list) {
		fprintf(c->fp, "%s%ld", c->first ? "" : ", ", i);
		c->first = 0;
	}
	return ferror(c->fp) ? -1 : 0;
}

static int
fill_case(void *ctx, long i, int st, const shard_rec *r, const char *broken)
{
	collect_ctx *c = ctx;
	int m;

	count_gap(c, i, st, r, broken);
	if (st == STUDY_OK) {
		c->ok[i] = 1;
		for (m = 0; m < ZMP_NMETRICS; m++)
			c->metrics[i * ZMP_NMETRICS + m] = r->metrics[m];
	}
	return 0;
}

/* ---- the table --------------------------------------------------------- */

static int
merge(study_shards *sh, study_case_fn fn, collect_ctx *c)
{
	zmp_err err;

	zmp_err_clear(&err);
	if (study_shards_merge(sh, fn, c, &err) == 0)
		return 0;
	if (err.msg[0])
		fprintf(stderr, "zmptui: %s\n", err.msg);
	return -1;
}

static int
write_out(FILE *fp, study_shards *sh, collect_ctx *c, const study_options *o)
{
	int k, nk = study_nkeys(c->s);

	c->fp = fp;
	if (o->format != ZMP_FMT_JSON) {
		c->sep = REPORT_SEP(o->format == ZMP_FMT_CSV);
		fputs("case", fp);
		for (k = 0; k < nk; k++)
			fprintf(fp, "%c%s", c->sep, study_key(c->s, k));
		report_table_header(fp, c->sep, NULL, report_metric_key, 0, ZMP_NMETRICS, 1);
		fprintf(fp, "%cstatus\n", c->sep);
		if (merge(sh, table_row, c) != 0)
			return -1;
	} else {
		fputs("{\"zmptui\": {\"version\": ", fp);
		report_json_string(fp, report_version());
		fputs("},\n \"study\": {\"folder\": ", fp);
		report_json_string(fp, o->collect);
		fprintf(fp, ", \"design\": \"%s\", \"cases\": %ld, \"keys\": [",
		        study_design_name(study_get_design(c->s)), study_ncases(c->s));
		for (k = 0; k < nk; k++) {
			fputs(k ? ", " : "", fp);
			report_json_string(fp, study_key(c->s, k));
		}
		fputs("]},\n \"cases\": [", fp);
		if (merge(sh, json_case, c) != 0)
			return -1;
		fputs("]", fp);
		/* the lists come after the cases: two more passes, not a list
		 * as long as the study in memory */
		c->gaps = 0;
		fputs(",\n \"missing\": [", fp);
		c->list = STUDY_MISSING;
		c->first = 1;
		if (merge(sh, json_index, c) != 0)
			return -1;
		fputs("],\n \"failed\": [", fp);
		c->list = STUDY_FAILED;
		c->first = 1;
		if (merge(sh, json_index, c) != 0)
			return -1;
		fputs("]}\n", fp);
	}
	return fflush(fp) != 0 || ferror(fp) ? -2 : 0;
}

static int
print_table(study_shards *sh, collect_ctx *c, const study_options *o)
{
	zmp_err err;
	atomic_file *af;
	int rc;

	if (o->output == NULL) {
		if ((rc = write_out(stdout, sh, c, o)) == -2) {
			fprintf(stderr, "zmptui: standard output: cannot write: %s\n", strerror(errno));
			return 2;
		}
		return rc ? 2 : 0;
	}
	zmp_err_clear(&err);
	if ((af = atomic_open(o->output, &err)) == NULL) {
		fprintf(stderr, "zmptui: %s\n", err.msg);
		return 2;
	}
	if ((rc = write_out(atomic_stream(af), sh, c, o)) != 0) {
		atomic_abort(af);
		if (rc == -2)
			fprintf(stderr, "zmptui: %s: cannot write: %s\n", o->output, strerror(errno));
		return 2;
	}
	if (atomic_commit(af, &err) != 0) {
		fprintf(stderr, "zmptui: %s\n", err.msg);
		return 2;
	}
	return 0;
}

/* The missing cases named on stderr; 1 if any case is missing or failed. */
static int
report_gaps(const collect_ctx *c)
{
	long k;

	if (c->nmiss) {
		fprintf(stderr, "zmptui: %s: %ld of %ld cases missing:", c->dir, c->nmiss,
		        study_ncases(c->s));
		for (k = 0; k < c->nmiss && k < 20; k++)
			fprintf(stderr, " %ld", c->miss[k]);
		fputs(c->nmiss > 20 ? " ...\n" : "\n", stderr);
	}
	return c->nmiss || c->nfail ? 1 : 0;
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
write_exports(const study_options *o, const collect_ctx *c)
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
	sc.n = study_ncases(c->s);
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
	collect_ctx c;
	study_shards *sh = NULL;
	zmp_study *s;
	zmp_err err;
	size_t n;
	int status = 2, ex = 0;

	memset(&c, 0, sizeof c);
	zmp_err_clear(&err);
	snprintf(path, sizeof path, "%s/study.cfg", o->collect);
	if ((s = study_load(path, &err)) == NULL) {
		fprintf(stderr, "zmptui: %s%s\n", err.msg,
		        access(path, F_OK) != 0 ? " (not a study folder?)" : "");
		return 2;
	}
	c.s = s;
	c.dir = o->collect;
	c.gaps = 1;
	if ((sh = study_shards_open(o->collect, s, stderr, &err)) == NULL) {
		fprintf(stderr, "zmptui: %s\n", err.msg);
		goto out;
	}
	snprintf(path, sizeof path, "%s/case-000000/done", o->collect);
	if (study_shards_count(sh) == 0 && access(path, F_OK) == 0)
		fprintf(stderr, "zmptui: %s: its case folders (done markers) are an earlier "
		        "zmptui's and are not read: run the study into the folder again to record "
		        "its cases (doc/studies.md §4)\n", o->collect);
	if (o->export_dir) {
		/* the effects and the carpet need every case at once */
		n = (size_t)study_ncases(s);
		c.ok = calloc(n, 1);
		c.metrics = calloc(n * ZMP_NMETRICS, sizeof *c.metrics);
		if (!c.ok || !c.metrics) {
			fputs("zmptui: out of memory\n", stderr);
			goto out;
		}
		if (merge(sh, fill_case, &c) != 0)
			goto out;
		c.gaps = 0;
		if ((ex = write_exports(o, &c)) == 2)
			goto out;
	}
	if ((!o->export_dir || o->output) && (status = print_table(sh, &c, o)) != 0)
		goto out;
	status = report_gaps(&c);
	if (ex)
		status = ex;
out:
	study_shards_close(sh);
	free(c.ok);
	free(c.metrics);
	study_free(s);
	return status;
}
