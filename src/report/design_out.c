/* design_out.c - see design_out.h. */
#include "report/design_out.h"

#include <math.h>

#include "report/json.h"
#include "report/number.h"
#include "report/table.h"

/* V, or null where it is not finite. */
static void
jnum(FILE *fp, double v)
{
	if (isfinite(v))
		report_num(fp, v);
	else
		fputs("null", fp);
}

static void
jkey(FILE *fp, const char *k)
{
	report_json_string(fp, k);
	fputs(": ", fp);
}

static void
json_sensitivity(FILE *fp, const zmp_sensitivity *s)
{
	int i, j;

	fprintf(fp, ",\n \"sensitivity\": {\"method\": \"%s\", \"step_percent\": ",
	        s->simulated ? "simulated" : "analytic");
	report_num(fp, s->step_percent);
	fputs(", \"rows\": [", fp);
	for (i = 0; i < s->nrows; i++) {
		const design_sens_row *r = &s->rows[i];
		fputs(i ? ",\n    {" : "\n    {", fp);
		jkey(fp, "key");
		report_json_string(fp, r->key);
		fputs(", \"value\": ", fp);
		jnum(fp, r->value);
		fputs(", \"unit\": ", fp);
		report_json_string(fp, r->unit);
		fputs(", \"difference\": ", fp);
		report_json_string(fp, r->difference);
		fputs(", \"effects\": {", fp);
		for (j = 0; j < DESIGN_NHEAD; j++) {
			fputs(j ? ", " : "", fp);
			jkey(fp, design_metric_name(design_head[j]));
			jnum(fp, r->effects[j]);
		}
		fputs("}}", fp);
	}
	fputs("], \"skipped\": [", fp);
	for (i = 0; i < s->nskipped; i++) {
		fputs(i ? ", {\"key\": " : "{\"key\": ", fp);
		report_json_string(fp, s->skipped[i].key);
		fputs(", \"reason\": ", fp);
		report_json_string(fp, s->skipped[i].reason);
		fputc('}', fp);
	}
	fputs("]}", fp);
}

/* {KEY: V[i], ...} over the free keys. */
static void
json_keyvals(FILE *fp, const design_freekey *f, const double *v, int n)
{
	int i;

	fputc('{', fp);
	for (i = 0; i < n; i++) {
		fputs(i ? ", " : "", fp);
		jkey(fp, f[i].key);
		jnum(fp, v[i]);
	}
	fputc('}', fp);
}

static void
json_optimisation(FILE *fp, const zmp_optimisation *o)
{
	int i;

	fputs(",\n \"optimisation\": {\"objective\": ", fp);
	report_json_string(fp, o->objective);
	fputs(", \"band_hz\": ", fp);
	if (o->has_band)
		fprintf(fp, "[%s, %s]", report_n(o->band[0]).s, report_n(o->band[1]).s);
	else
		fputs("null", fp);
	fputs(", \"start\": ", fp);
	json_keyvals(fp, o->free, o->start, o->nfree);
	fputs(", \"optimum\": ", fp);
	json_keyvals(fp, o->free, o->optimum, o->nfree);
	fputs(", \"objective_start\": ", fp);
	jnum(fp, o->objective_start);
	fputs(", \"objective_value\": ", fp);
	jnum(fp, o->objective_value);
	fputs(", \"constraints\": [", fp);
	for (i = 0; i < o->ncons; i++) {
		fputs(i ? ", {\"expr\": " : "{\"expr\": ", fp);
		report_json_string(fp, o->cons[i].expr);
		fputs(", \"value\": ", fp);
		jnum(fp, o->cons[i].value);
		fprintf(fp, ", \"active\": %s}", o->cons[i].active ? "true" : "false");
	}
	fprintf(fp, "], \"evaluations\": %d, \"converged\": %s, \"variant_file\": ",
	        o->evaluations, o->converged ? "true" : "false");
	if (o->variant_file[0])
		report_json_string(fp, o->variant_file);
	else
		fputs("null", fp);
	fputc('}', fp);
}

static void
json_fit(FILE *fp, const zmp_fit *f)
{
	int i;

	fputs(",\n \"fit\": {\"estimates\": {", fp);
	for (i = 0; i < f->nkeys; i++) {
		fputs(i ? ", " : "", fp);
		jkey(fp, f->keys[i]);
		fputs("{\"value\": ", fp);
		jnum(fp, f->value[i]);
		fputs(", \"stderr\": ", fp);
		jnum(fp, f->stderr_[i]);
		fputc('}', fp);
	}
	fputs("}, \"start\": {", fp);
	for (i = 0; i < f->nkeys; i++) {
		fputs(i ? ", " : "", fp);
		jkey(fp, f->keys[i]);
		jnum(fp, f->start[i]);
	}
	fputs("}, \"residual\": ", fp);
	jnum(fp, f->residual);
	fprintf(fp, ", \"iterations\": %d, \"converged\": %s}", f->iterations,
	        f->converged ? "true" : "false");
}

void
report_design_json(FILE *fp, const zmp_design *d)
{
	if (d == NULL)
		return;
	if (d->sens)
		json_sensitivity(fp, d->sens);
	if (d->opt)
		json_optimisation(fp, d->opt);
	if (d->fit)
		json_fit(fp, d->fit);
}

/* ---- tables ---------------------------------------------------------- */

static void
cell_text(FILE *fp, char sep, int first, const char *s)
{
	if (!first)
		fputc(sep, fp);
	fputs(s, fp);
}

static void
table_sensitivity(FILE *fp, char sep, const zmp_sensitivity *s)
{
	int i, j;

	fprintf(fp, "key%cvalue%cunit%cdifference", sep, sep, sep);
	for (j = 0; j < DESIGN_NHEAD; j++)
		fprintf(fp, "%c%s", sep, design_metric_name(design_head[j]));
	fputc('\n', fp);
	for (i = 0; i < s->nrows; i++) {
		const design_sens_row *r = &s->rows[i];
		cell_text(fp, sep, 1, r->key);
		report_table_cell(fp, sep, 0, r->value);
		cell_text(fp, sep, 0, r->unit);
		cell_text(fp, sep, 0, r->difference);
		for (j = 0; j < DESIGN_NHEAD; j++)
			report_table_cell(fp, sep, 0, r->effects[j]);
		fputc('\n', fp);
	}
}

/* One "item, start, value" row. */
static void
row3(FILE *fp, char sep, const char *item, double start, double value)
{
	cell_text(fp, sep, 1, item);
	report_table_cell(fp, sep, 0, start);
	report_table_cell(fp, sep, 0, value);
	fputc('\n', fp);
}

static void
table_optimisation(FILE *fp, char sep, const zmp_optimisation *o)
{
	int i;

	fprintf(fp, "item%cstart%cvalue\n", sep, sep);
	row3(fp, sep, o->objective, o->objective_start, o->objective_value);
	for (i = 0; i < o->nfree; i++)
		row3(fp, sep, o->free[i].key, o->start[i], o->optimum[i]);
	for (i = 0; i < o->ncons; i++)
		row3(fp, sep, o->cons[i].expr, NAN, o->cons[i].value);
	row3(fp, sep, "evaluations", NAN, o->evaluations);
	row3(fp, sep, "converged", NAN, o->converged);
}

static void
table_fit(FILE *fp, char sep, const zmp_fit *f)
{
	int i;

	fprintf(fp, "key%cstart%cvalue%cstderr\n", sep, sep, sep);
	for (i = 0; i < f->nkeys; i++) {
		cell_text(fp, sep, 1, f->keys[i]);
		report_table_cell(fp, sep, 0, f->start[i]);
		report_table_cell(fp, sep, 0, f->value[i]);
		report_table_cell(fp, sep, 0, f->stderr_[i]);
		fputc('\n', fp);
	}
	cell_text(fp, sep, 1, "residual");
	report_table_empty(fp, sep);
	report_table_cell(fp, sep, 0, f->residual);
	report_table_empty(fp, sep);
	fputc('\n', fp);
	cell_text(fp, sep, 1, "iterations");
	report_table_empty(fp, sep);
	report_table_cell(fp, sep, 0, f->iterations);
	report_table_empty(fp, sep);
	fputc('\n', fp);
	cell_text(fp, sep, 1, "converged");
	report_table_empty(fp, sep);
	report_table_cell(fp, sep, 0, f->converged);
	report_table_empty(fp, sep);
	fputc('\n', fp);
}

int
report_design_table(FILE *fp, zmp_format fmt, const zmp_design *d)
{
	char sep = REPORT_SEP(fmt == ZMP_FMT_CSV);

	if (d->sens)
		table_sensitivity(fp, sep, d->sens);
	if (d->opt)
		table_optimisation(fp, sep, d->opt);
	if (d->fit)
		table_fit(fp, sep, d->fit);
	return ferror(fp) ? -1 : 0;
}
