/* traceout.c - --trace output (see traceout.h). */
#include "batch/traceout.h"

#include <math.h>

#include "report/columns.h"
#include "report/json.h"
#include "report/number.h"
#include "report/table.h"
#include "report/version.h"

static int
finite_trace(const zmp_trace *tr)
{
	int i, k;

	for (k = 0; k < REPORT_NTRACE; k++)
		for (i = 0; i < tr->n; i++)
			if (!isfinite(report_trace_column(tr, k)[i]))
				return 0;
	return isfinite(tr->half_track) && isfinite(tr->t_start) && isfinite(tr->t_end);
}

static void
json_trace(FILE *fp, const zmp_vehicle_result *v, const zmp_trace *tr)
{
	int i, k;

	fputs("{\"name\": ", fp);
	report_json_string(fp, v->name);
	fputs(", \"file\": ", fp);
	report_json_string(fp, v->file);
	fprintf(fp, ", \"half_track\": %s, \"t_start\": %s, \"t_end\": %s, \"samples\": %d",
	        report_n(tr->half_track).s, report_n(tr->t_start).s, report_n(tr->t_end).s, tr->n);
	for (k = 0; k < REPORT_NTRACE; k++) {
		const double *a = report_trace_column(tr, k);
		fprintf(fp, ",\n    \"%s\": [", report_trace_name(k));
		for (i = 0; i < tr->n; i++) {
			fputs(i ? (i % 8 ? ", " : ",\n      ") : "", fp);
			report_num(fp, a[i]);
		}
		fputc(']', fp);
	}
	fputc('}', fp);
}

static void
json_write(FILE *fp, const zmp_results *r, const zmp_trace *base, const zmp_trace *var)
{
	fprintf(fp, "{\"zmptui\": {\"version\": \"%s\"},\n \"trace\": {\"freq_hz\": %s"
	        ",\n  \"baseline\": ", report_version(), report_n(base->freq_hz).s);
	json_trace(fp, &r->baseline, base);
	if (var) {
		fputs(",\n  \"variant\": ", fp);
		json_trace(fp, &r->variant, var);
	}
	fputs("}}\n", fp);
}

/* Columns 1.. of TR at sample I, each after a separator; empty past its end. */
static void
row_cells(FILE *fp, char sep, const zmp_trace *tr, int i)
{
	int k;

	for (k = 1; k < REPORT_NTRACE; k++) {
		if (i < tr->n)
			report_table_cell(fp, sep, 0, report_trace_column(tr, k)[i]);
		else
			report_table_empty(fp, sep);
	}
}

static void
table_write(FILE *fp, char sep, const zmp_trace *base, const zmp_trace *var)
{
	int i, n;

	report_table_header(fp, sep, NULL, report_trace_name, 0, REPORT_NTRACE, 0);
	if (var)
		report_table_header(fp, sep, "variant_", report_trace_name, 1, REPORT_NTRACE, 1);
	fputc('\n', fp);
	n = base->n;
	if (var && var->n > n)
		n = var->n;
	for (i = 0; i < n; i++) {
		/* the same instants k dt from the trim in both: t from either */
		const zmp_trace *tt = i < base->n ? base : var;
		report_num(fp, tt->t[i]);
		row_cells(fp, sep, base, i);
		if (var)
			row_cells(fp, sep, var, i);
		fputc('\n', fp);
	}
}

int
traceout_write(FILE *fp, zmp_format fmt, const zmp_results *r, const zmp_trace *base,
               const zmp_trace *var)
{
	if (!finite_trace(base) || (var && !finite_trace(var)))
		return -1;
	if (fmt == ZMP_FMT_JSON)
		json_write(fp, r, base, var);
	else
		table_write(fp, REPORT_SEP(fmt == ZMP_FMT_CSV), base, var);
	return ferror(fp) ? -1 : 0;
}
