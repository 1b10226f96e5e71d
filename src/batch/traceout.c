/* traceout.c - --trace output (see traceout.h). */
#include "batch/traceout.h"

#include <math.h>
#include <string.h>

#ifndef PACKAGE_VERSION
#define PACKAGE_VERSION "unknown"
#endif

#define NUM "%.12g"


static const char *const cols[] = { "t", "steer", "y_zmp", "roll", "a_y" };

static double *
col(const zmp_trace *tr, int k)
{
	double *a[] = { tr->t, tr->steer, tr->y_zmp, tr->roll, tr->a_y };
	return a[k];
}

static int
finite_trace(const zmp_trace *tr)
{
	int i, k;

	for (k = 0; k < 5; k++)
		for (i = 0; i < tr->n; i++)
			if (!isfinite(col(tr, k)[i]))
				return 0;
	return isfinite(tr->half_track) && isfinite(tr->t_start) && isfinite(tr->t_end);
}

static void
json_trace(FILE *fp, const zmp_vehicle_result *v, const zmp_trace *tr)
{
	int i, k;

	fputs("{\"name\": ", fp);
	output_json_string(fp, v->name);
	fputs(", \"file\": ", fp);
	output_json_string(fp, v->file);
	fprintf(fp, ", \"half_track\": " NUM ", \"t_start\": " NUM ", \"t_end\": " NUM
	        ", \"samples\": %d", tr->half_track, tr->t_start, tr->t_end, tr->n);
	for (k = 0; k < 5; k++) {
		const double *a = col(tr, k);
		fprintf(fp, ",\n    \"%s\": [", cols[k]);
		for (i = 0; i < tr->n; i++)
			fprintf(fp, "%s" NUM, i ? (i % 8 ? ", " : ",\n      ") : "", output_nz(a[i]));
		fputc(']', fp);
	}
	fputc('}', fp);
}

int
traceout_write(FILE *fp, zmp_format fmt, const zmp_results *r, const zmp_trace *base,
               const zmp_trace *var)
{
	int i, k, n;

	if (!finite_trace(base) || (var && !finite_trace(var)))
		return -1;
	if (fmt == ZMP_FMT_JSON) {
		fprintf(fp, "{\"zmptui\": {\"version\": \"%s\"},\n \"trace\": {\"freq_hz\": " NUM
		        ",\n  \"baseline\": ", PACKAGE_VERSION, base->freq_hz);
		json_trace(fp, &r->baseline, base);
		if (var) {
			fputs(",\n  \"variant\": ", fp);
			json_trace(fp, &r->variant, var);
		}
		fputs("}}\n", fp);
		return ferror(fp) ? -1 : 0;
	}
	char sep = fmt == ZMP_FMT_CSV ? ',' : '\t';
	for (k = 0; k < 5; k++)
		fprintf(fp, "%s%s", k ? (sep == ',' ? "," : "\t") : "", cols[k]);
	if (var)
		for (k = 1; k < 5; k++)
			fprintf(fp, "%cvariant_%s", sep, cols[k]);
	fputc('\n', fp);
	n = base->n;
	if (var && var->n > n)
		n = var->n;
	for (i = 0; i < n; i++) {
		/* the same instants k dt from the trim in both: t from either */
		const zmp_trace *tt = i < base->n ? base : var;
		fprintf(fp, NUM, output_nz(tt->t[i]));
		for (k = 1; k < 5; k++) {
			fputc(sep, fp);
			if (i < base->n)
				fprintf(fp, NUM, output_nz(col(base, k)[i]));
		}
		if (var)
			for (k = 1; k < 5; k++) {
				fputc(sep, fp);
				if (i < var->n)
					fprintf(fp, NUM, output_nz(col(var, k)[i]));
			}
		fputc('\n', fp);
	}
	return ferror(fp) ? -1 : 0;
}
