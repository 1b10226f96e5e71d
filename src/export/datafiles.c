/* datafiles.c - files in the export folder, and the data in them: the
 * scripts' .dat files and the results as batch prints them (see export.h). */
#include "export/export_int.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "export/gnuplot.h"
#include "report/columns.h"
#include "report/number.h"
#include "report/table.h"
#include "report/version.h"

/* ---- files ------------------------------------------------------------ */

FILE *
ex_open(ex *x, const char *name)
{
	char p[PATH_MAX + 64];
	FILE *fp;

	if (x->failed)
		return NULL;
	snprintf(p, sizeof p, "%s/%s", x->tmp, name);
	fp = fopen(p, "w");
	if (fp == NULL) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "%s/%s: cannot write: %s", x->dir, name,
		            strerror(errno));
		x->failed = 1;
	}
	return fp;
}

void
ex_close(ex *x, FILE *fp, const char *name)
{
	int bad, e = 0;

	if (fp == NULL)
		return;
	/* the first failure's errno: a full disk shows at the flush or the sync,
	 * and what fclose does next may change errno */
	errno = 0;
	bad = fflush(fp) != 0 || ferror(fp) || fsync(fileno(fp)) != 0;
	if (bad)
		e = errno ? errno : EIO;
	if (fclose(fp) != 0 && !bad) {
		bad = 1;
		e = errno ? errno : EIO;
	}
	if (bad && !x->failed) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "%s/%s: cannot write: %s", x->dir, name,
		            strerror(e));
		x->failed = 1;
	}
	if (!bad)
		x->nfiles++;
}

/* ---- data files ------------------------------------------------------- */

/* A number in a data file; a value that is not finite (only a partial
 * result has one) is gnuplot's NaN, which it skips. */
static void
put_num(FILE *fp, double v)
{
	if (report_num(fp, v) != 0)
		fputs("NaN", fp);
}

/* "# columns: 1 NAME  2 NAME ..." of columns 0 .. N-1 (no line end). */
static void
columns_line(FILE *fp, report_name_fn name, int n)
{
	int k;

	fputs("# columns:", fp);
	for (k = 0; k < n; k++)
		fprintf(fp, "%s%d %s", k ? "  " : " ", k + 1, name(k));
}

static void
dat_header(FILE *fp, const char *what, const zmp_vehicle_result *v)
{
	char name[ZMP_NAME_MAX];

	gp_clean_text(name, sizeof name, v->name);
	fprintf(fp, "# zmptui %s - %s: %s\n", report_version(), what, name);
}

void
ex_write_points(ex *x, const char *file, const char *what, const zmp_vehicle_result *v)
{
	FILE *fp = ex_open(x, file);
	int i, k;

	if (fp == NULL)
		return;
	dat_header(fp, what, v);
	columns_line(fp, report_point_key, REPORT_NPOINT);
	fprintf(fp, "  %d state (1 simulated, 0 analytic preview, 2 failed)\n", REPORT_NPOINT + 1);
	fputs("# ", fp);
	report_table_header(fp, '\t', NULL, report_point_key, 0, REPORT_NPOINT, 0);
	fputs("\tstate\n", fp);
	for (i = 0; i < v->npoints; i++) {
		const zmp_point *p = &v->points[i];
		for (k = 0; k < REPORT_NPOINT; k++) {
			put_num(fp, report_point_value(p, k));
			fputc('\t', fp);
		}
		fprintf(fp, "%d\n", (int)p->state);
	}
	ex_close(x, fp, file);
}

void
ex_write_delta(ex *x)
{
	const zmp_delta *d = &x->r->delta;
	FILE *fp = ex_open(x, "delta.dat");
	int i, k;

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - variant minus baseline, at the baseline's frequencies in the"
	        " overlap of the two bands\n", report_version());
	columns_line(fp, report_delta_key, REPORT_NDELTA);
	fputc('\n', fp);
	for (i = 0; i < d->npoints; i++)
		for (k = 0; k < REPORT_NDELTA; k++) {
			put_num(fp, report_delta_value(&d->points[i], k));
			fputc(k + 1 < REPORT_NDELTA ? '\t' : '\n', fp);
		}
	ex_close(x, fp, "delta.dat");
}

static void
trace_block(FILE *fp, const char *what, const zmp_vehicle_result *v, const zmp_trace *tr,
            int index)
{
	char label[64];
	int i, k;

	fprintf(fp, "# index %d: ", index);
	dat_header(fp, what, v);
	fprintf(fp, "# f = %s Hz, correlation window %s .. %s s, T/2 = %s m\n",
	        report_n(tr->freq_hz).s, report_n(tr->t_start).s, report_n(tr->t_end).s,
	        report_n(tr->half_track).s);
	for (k = 0; k < REPORT_NTRACE; k++) {
		report_trace_label(label, sizeof label, k);
		fprintf(fp, "%s%s", k ? "\t" : "# ", label);
	}
	fputc('\n', fp);
	for (i = 0; i < tr->n; i++)
		for (k = 0; k < REPORT_NTRACE; k++) {
			put_num(fp, report_trace_column(tr, k)[i]);
			fputc(k + 1 < REPORT_NTRACE ? '\t' : '\n', fp);
		}
}

void
ex_write_trace_data(ex *x)
{
	FILE *fp = ex_open(x, "trace.dat");
	char label[64];
	int k;

	if (fp == NULL)
		return;
	fputs("# columns:", fp);
	for (k = 0; k < REPORT_NTRACE; k++) {
		report_trace_label(label, sizeof label, k);
		fprintf(fp, "%s%d %s (%s)", k ? "  " : " ", k + 1, label, report_trace_cols[k].note);
	}
	fputc('\n', fp);
	trace_block(fp, "baseline time history", &x->r->baseline, x->bt, 0);
	if (x->vt) {
		/* two blank lines: gnuplot's next "index" */
		fputs("\n\n", fp);
		trace_block(fp, "variant time history", &x->r->variant, x->vt, 1);
	}
	ex_close(x, fp, "trace.dat");
}

void
ex_write_results(ex *x, const char *file, zmp_format fmt)
{
	FILE *fp = ex_open(x, file);

	if (fp == NULL)
		return;
	errno = 0;
	if (report_results(fp, fmt, x->r) != 0 && !x->failed) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "%s/%s: cannot write: %s", x->dir, file,
		            strerror(errno ? errno : EIO));
		x->failed = 1;
	}
	ex_close(x, fp, file);
}

double
ex_trace_peak(const zmp_trace *tr)
{
	double m = 0;
	int i;

	for (i = 0; i < tr->n; i++)
		if (tr->t[i] >= tr->t_start && fabs(tr->y_zmp[i]) > m)
			m = fabs(tr->y_zmp[i]);
	return m;
}
