/* study_export.c - the study exports (see study_export.h): the carpet's
 * data and script, the ranked effects table, rendering through the
 * design-review export's folder and gnuplot pieces (export_int.h).
 */
#include "export/study_export.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "export/export_int.h"
#include "export/gnuplot.h"
#include "report/columns.h"
#include "report/number.h"
#include "report/table.h"
#include "report/version.h"

/* ---- effects ---------------------------------------------------------- */

int
study_export_effects(const study_collected *c, int m, int *order, double *effect,
                     zmp_err *err)
{
	int nk = study_nkeys(c->s), k, j, mm;
	double *y = malloc((size_t)(c->n ? c->n : 1) * sizeof *y);
	double *e = malloc((size_t)nk * sizeof *e);
	long i;

	if (y == NULL || e == NULL) {
		free(y);
		free(e);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	for (mm = 0; mm < ZMP_NMETRICS; mm++) {
		for (i = 0; i < c->n; i++)
			y[i] = c->metrics[i * ZMP_NMETRICS + mm];
		if (study_effects(c->s, y, c->ok, e, err) != 0) {
			free(y);
			free(e);
			return -1;
		}
		for (k = 0; k < nk; k++)
			effect[k * ZMP_NMETRICS + mm] = e[k];
	}
	free(y);
	free(e);
	/* insertion sort by |effect on M|, largest first, unknown last; ties
	 * keep the file's order */
	for (k = 0; k < nk; k++) {
		double a = fabs(effect[k * ZMP_NMETRICS + m]);
		for (j = k; j > 0; j--) {
			double b = fabs(effect[order[j - 1] * ZMP_NMETRICS + m]);
			if (!(isnan(b) ? !isnan(a) : a > b))
				break;
			order[j] = order[j - 1];
		}
		order[j] = k;
	}
	return 0;
}

static void
write_effects(ex *x, const study_collected *c, const int *order, const double *effect)
{
	FILE *fp = ex_open(x, "effects.tsv");
	int r, mm, nk = study_nkeys(c->s);

	if (fp == NULL)
		return;
	/* a table for programs: the header is the only non-number line */
	fputs("rank\tkey", fp);
	report_table_header(fp, '\t', NULL, report_metric_key, 0, ZMP_NMETRICS, 1);
	fputc('\n', fp);
	for (r = 0; r < nk; r++) {
		char key[512];
		gp_clean_text(key, sizeof key, study_key(c->s, order[r]));
		fprintf(fp, "%d\t%s", r + 1, key);
		for (mm = 0; mm < ZMP_NMETRICS; mm++)
			report_table_cell(fp, '\t', 0, effect[order[r] * ZMP_NMETRICS + mm]);
		fputc('\n', fp);
	}
	ex_close(x, fp, "effects.tsv");
}

/* ---- the carpet --------------------------------------------------------- */

static int
cmp_double(const void *a, const void *b)
{
	double u = *(const double *)a, v = *(const double *)b;

	return u < v ? -1 : u > v;
}

/* The distinct values of key K over the cases, sorted, into *OUT. */
static long
distinct(const study_collected *c, int k, double **out)
{
	double *v = malloc((size_t)(c->n ? c->n : 1) * sizeof *v);
	long i, n = 0;

	if ((*out = v) == NULL)
		return -1;
	for (i = 0; i < c->n; i++)
		v[i] = study_case_si(c->s, i, k);
	qsort(v, (size_t)c->n, sizeof *v, cmp_double);
	for (i = 0; i < c->n; i++)
		if (n == 0 || v[i] != v[n - 1])
			v[n++] = v[i];
	return n;
}

static long
find(const double *v, long n, double x)
{
	const double *p = bsearch(&x, v, (size_t)n, sizeof *v, cmp_double);

	return p ? p - v : -1;
}

/* full: the metric's mean over the other keys at each (x, y) of the grid,
 * in gnuplot's grid layout (a blank line after each x); NaN where no case
 * has a result. */
static void
grid_data(ex *x, FILE *fp, const study_collected *c, const study_export_options *o)
{
	double *xs = NULL, *ys = NULL, *sum = NULL;
	long nx = distinct(c, o->k1, &xs), ny = distinct(c, o->k2, &ys), i, a, b, *cnt = NULL;

	if (nx > 0 && ny > 0) {
		sum = calloc((size_t)(nx * ny), sizeof *sum);
		cnt = calloc((size_t)(nx * ny), sizeof *cnt);
	}
	if (sum == NULL || cnt == NULL) {
		zmp_err_set(&x->err, ZMP_ESYSTEM, "out of memory");
		x->failed = 1;
		goto out;
	}
	for (i = 0; i < c->n; i++) {
		if (!c->ok[i])
			continue;
		a = find(xs, nx, study_case_si(c->s, i, o->k1));
		b = find(ys, ny, study_case_si(c->s, i, o->k2));
		sum[a * ny + b] += c->metrics[i * ZMP_NMETRICS + o->metric];
		cnt[a * ny + b]++;
	}
	for (a = 0; a < nx; a++) {
		for (b = 0; b < ny; b++) {
			fprintf(fp, "%s\t%s\t", report_n(xs[a]).s, report_n(ys[b]).s);
			if (cnt[a * ny + b])
				report_num(fp, sum[a * ny + b] / (double)cnt[a * ny + b]);
			else
				fputs("NaN", fp);   /* gnuplot's missing value */
			fputc('\n', fp);
		}
		fputc('\n', fp);
	}
out:
	free(cnt);
	free(sum);
	free(ys);
	free(xs);
}

static void
write_carpet_data(ex *x, const study_collected *c, const study_export_options *o)
{
	FILE *fp = ex_open(x, "carpet.dat");
	long i;

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s study carpet: columns x, y (SI) and %s\n# x\ty\t%s\n",
	        report_version(), report_metric_key(o->metric), report_metric_key(o->metric));
	if (study_get_design(c->s) == STUDY_FULL)
		grid_data(x, fp, c, o);
	else
		for (i = 0; i < c->n; i++)
			if (c->ok[i])
				fprintf(fp, "%s\t%s\t%s\n", report_n(study_case_si(c->s, i, o->k1)).s,
				        report_n(study_case_si(c->s, i, o->k2)).s,
				        report_n(c->metrics[i * ZMP_NMETRICS + o->metric]).s);
	ex_close(x, fp, "carpet.dat");
}

/* lhs: the samples onto a grid by a Gaussian-weighted mean whose widths
 * follow each axis's own span (a plain distance would mix a stiffness in
 * N*m/rad with a height in m), about one sample spacing wide. */
static void
scattered_grid(FILE *fp, const study_collected *c, const study_export_options *o)
{
	double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
	int keys[2] = { o->k1, o->k2 }, a;
	long i, n = 0;

	for (i = 0; i < c->n; i++) {
		if (!c->ok[i])
			continue;
		n++;
		for (a = 0; a < 2; a++) {
			double v = study_case_si(c->s, i, keys[a]);
			lo[a] = v < lo[a] ? v : lo[a];
			hi[a] = v > hi[a] ? v : hi[a];
		}
	}
	if (n < 2 || !(hi[0] > lo[0]) || !(hi[1] > lo[1]))
		return;
	fprintf(fp, "set dgrid3d 40,40 gauss %s,%s   # the samples, weighted onto a grid\n",
	        report_n((hi[0] - lo[0]) / sqrt((double)n)).s,
	        report_n((hi[1] - lo[1]) / sqrt((double)n)).s);
}

static void
write_carpet_script(ex *x, const study_collected *c, const study_export_options *o)
{
	FILE *fp = ex_open(x, "carpet.gp");

	if (fp == NULL)
		return;
	fprintf(fp,
"# carpet.gp - %s over two varied keys, written by zmptui %s.\n"
"#   gnuplot carpet.gp  -> carpet.png;  gnuplot -e \"term='svg'\" carpet.gp -> carpet.svg\n"
"#   (also 'pdf', or any gnuplot terminal name for a window)\n"
"reset\n"
"set encoding utf8\n"
"if (!exists('term')) term = 'png'\n"
"if (term eq 'png') {\n"
"    if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
"        set terminal pngcairo size 900,700 noenhanced font 'Sans,10'\n"
"    } else {\n"
"        set terminal png size 900,700 noenhanced\n"
"    }\n"
"    set output 'carpet.png'\n"
"} else {\n"
"    if (term eq 'svg') {\n"
"        set terminal svg size 900,700 dynamic noenhanced background '#ffffff'\n"
"        set output 'carpet.svg'\n"
"    } else {\n"
"        if (term eq 'pdf') {\n"
"            if (strstrt(GPVAL_TERMINALS, 'pdfcairo') > 0) {\n"
"                set terminal pdfcairo size 6in,4.67in noenhanced font 'Sans,9'\n"
"            } else {\n"
"                set terminal pdf size 6in,4.67in noenhanced\n"
"            }\n"
"            set output 'carpet.pdf'\n"
"        } else {\n"
"            eval('set terminal '.term)\n"
"        }\n"
"    }\n"
"}\n"
"set view map\n"
"set pm3d map interpolate 0,0   # smooth between the cases\n"
"set autoscale xfix\n"
"set autoscale yfix\n"
"set contour base\n"
"set cntrparam levels auto 8\n"
"set cntrlabel onecolor\n"
"unset key\n", report_metric_key(o->metric), report_version());
	if (study_get_design(c->s) != STUDY_FULL)
		scattered_grid(fp, c, o);
	fputs("set xlabel ", fp);
	gp_put_string(fp, study_key(c->s, o->k1));
	fputs("\nset ylabel ", fp);
	gp_put_string(fp, study_key(c->s, o->k2));
	fprintf(fp, "\nset cblabel '%s (%s)'\n", report_metric_key(o->metric),
	        report_metric_unit(o->metric));
	fprintf(fp, "set title '%s, SI units on the axes'\n", report_metric_key(o->metric));
	fputs("splot 'carpet.dat' using 1:2:3 with pm3d, "
	      "'carpet.dat' using 1:2:3 with lines nosurface lc 'black'\n"
	      "if (term eq 'png' || term eq 'svg' || term eq 'pdf') { set output }\n", fp);
	ex_close(x, fp, "carpet.gp");
}

/* ---- the folder ----------------------------------------------------------- */

int
study_export_write(const study_export_options *o, const study_collected *c,
                   char *note, size_t notelen, zmp_err *err)
{
	char path[PATH_MAX], parent[PATH_MAX];
	int nk = study_nkeys(c->s), *order = malloc((size_t)nk * sizeof *order);
	double *effect = malloc((size_t)nk * ZMP_NMETRICS * sizeof *effect);
	int carpet = study_get_design(c->s) != STUDY_OAT && o->k2 >= 0, rc = -1;
	const char *stems[1] = { "carpet" };
	export_options eo;
	export_report rep;
	ex x;

	memset(&x, 0, sizeof x);
	memset(&rep, 0, sizeof rep);
	memset(&eo, 0, sizeof eo);
	eo.dir = o->dir;
	eo.force = o->force;
	eo.render = 1;
	if (order == NULL || effect == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	if (ex_target_paths(o->dir, path, sizeof path, parent, sizeof parent, err) != 0 ||
	    ex_check_paths(o->dir, path, parent, o->force, err) < 0 ||
	    study_export_effects(c, o->metric, order, effect, err) != 0 ||
	    ex_make_tmp(&x, o->dir, path, err) != 0)
		goto out;
	write_effects(&x, c, order, effect);
	if (carpet) {
		write_carpet_data(&x, c, o);
		write_carpet_script(&x, c, o);
	}
	if (x.failed) {
		if (err)
			*err = x.err;
		ex_abort_tmp(&x);
		goto out;
	}
	if (carpet) {
		if (ex_render(&eo, &x, stems, 1, &rep, err) != 0) {
			ex_abort_tmp(&x);
			rc = 1;   /* the export's own failure, not a refusal */
			goto out;
		}
		if (rep.gnuplot_missing)   /* its hint names the design-review scripts */
			snprintf(rep.note, sizeof rep.note, "gnuplot not found or switched off "
			         "(ZMPTUI_GNUPLOT): to render, cd %s && gnuplot carpet.gp", o->dir);
	} else
		ex_note_add(&rep, "%s: effects.tsv only, no carpet",
		            o->k2 < 0 ? "one varied key"
		                      : "design = oat varies one key at a time");
	if (ex_seal_tmp(&x, err) != 0 ||
	    ex_commit(&x, o->dir, path, parent, o->force, err) != 0) {
		ex_abort_tmp(&x);
		rc = 1;
		goto out;
	}
	snprintf(note, notelen, "%s", rep.note);
	rc = 0;
out:
	free(effect);
	free(order);
	return rc;
}
