/* summary.c - summary.txt and summary.md: what a reviewer reads first (see
 * export.h). */
#include "export/export_int.h"

#include "core/config/config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "export/gnuplot.h"
#include "report/columns.h"
#include "report/number.h"
#include "report/version.h"

/* ---- summaries -------------------------------------------------------- */

typedef struct row {
	const char *key, *unit;
	double b, v;
} row;

/* The summaries' tables: one row per key, from the lists of
 * report/columns.h. */
static int
derived_rows(const zmp_vehicle_result *b, const zmp_vehicle_result *v, row *rw)
{
	int k, n = 0;

	for (k = 0; k < REPORT_NDERIVED; k++)
		if (report_derived_in_summary(k)
		    && (report_derived_applies(b, k) || (v != NULL && report_derived_applies(v, k))))
			rw[n++] = (row){ report_derived_key(k), report_derived_unit(k),
			                 report_derived_value(b, k), report_derived_value(v ? v : b, k) };
	return n;
}

static int
test_rows(const zmp_test *a, const zmp_test *b, row *rw)
{
	int k;

	for (k = 0; k < REPORT_NTEST; k++)
		rw[k] = (row){ report_test_key(k), report_test_shown_unit(k), report_test_shown(a, k),
		               report_test_shown(b, k) };
	return REPORT_NTEST;
}

static int
metric_rows(const zmp_results *r, row *rw)
{
	int i;

	for (i = 0; i < ZMP_NMETRICS; i++)
		rw[i] = (row){ report_metric_key(i), report_metric_unit(i),
		               zmp_metric_get(&r->baseline.metrics, i),
		               r->has_variant ? zmp_metric_get(&r->variant.metrics, i) : 0 };
	return ZMP_NMETRICS;
}

/* Markdown: a name must render as text (no emphasis, no table break, no
 * HTML: a viewer of the summary must not run anything either). */
static void
md_text(FILE *fp, const char *s)
{
	const unsigned char *p = (const unsigned char *)s;

	for (; *p; p++) {
		if (*p == '<')
			fputs("&lt;", fp);
		else if (*p == '>')
			fputs("&gt;", fp);
		else if (*p == '&')
			fputs("&amp;", fp);
		else if (*p < 0x20 || *p == 0x7f)
			fputc(' ', fp);
		else if (strchr("\\`*_{}[]()#+-.!|~", *p))
			fprintf(fp, "\\%c", *p);
		else
			fputc(*p, fp);
	}
}

static void
fmt_num(char *buf, size_t len, double v)
{
	if (isfinite(v))
		snprintf(buf, len, "%.6g", report_nz(v));
	else
		snprintf(buf, len, "-");
}

static void
table(FILE *fp, int md, const row *rw, int n, int has_var, int with_delta)
{
	char b[32], v[32], d[32];
	int i;

	if (md) {
		fprintf(fp, "| key | unit | baseline |%s%s\n", has_var ? " variant |" : "",
		        has_var && with_delta ? " delta |" : "");
		fprintf(fp, "|---|---|--:|%s%s\n", has_var ? "--:|" : "",
		        has_var && with_delta ? "--:|" : "");
	} else {
		fprintf(fp, "  %-22s %-8s %14s", "key", "unit", "baseline");
		if (has_var)
			fprintf(fp, " %14s%s", "variant", with_delta ? "          delta" : "");
		fputc('\n', fp);
	}
	for (i = 0; i < n; i++) {
		fmt_num(b, sizeof b, rw[i].b);
		fmt_num(v, sizeof v, rw[i].v);
		fmt_num(d, sizeof d, rw[i].v - rw[i].b);
		if (md) {
			fprintf(fp, "| `%s` | %s | %s |", rw[i].key, rw[i].unit, b);
			if (has_var)
				fprintf(fp, " %s |", v);
			if (has_var && with_delta)
				fprintf(fp, " %s |", d);
			fputc('\n', fp);
		} else {
			fprintf(fp, "  %-22s %-8s %14s", rw[i].key, rw[i].unit, b);
			if (has_var)
				fprintf(fp, " %14s", v);
			if (has_var && with_delta)
				fprintf(fp, " %14s", d);
			fputc('\n', fp);
		}
	}
}

static void
heading(FILE *fp, int md, const char *h)
{
	if (md)
		fprintf(fp, "\n## %s\n\n", h);
	else
		fprintf(fp, "\n%s\n", h);
}

static void
text_line(FILE *fp, int md, const char *label, const char *s)
{
	char clean[4096];

	if (md) {
		fprintf(fp, "- %s: ", label);
		md_text(fp, s);
		fputc('\n', fp);
	} else {
		gp_clean_text(clean, sizeof clean, s);
		fprintf(fp, "  %-10s %s\n", label, clean);
	}
}

static void
eigen_lines(FILE *fp, int md, const char *who, const zmp_vehicle_result *v)
{
	int i;

	fprintf(fp, md ? "- %s:" : "  %-10s", who);
	for (i = 0; i < v->neig; i++) {
		fprintf(fp, "%s%.6g", i ? ", " : " ", report_nz(v->eig_re[i]));
		if (v->eig_im[i] != 0)
			fprintf(fp, " %c %.6gj", v->eig_im[i] < 0 ? '-' : '+', fabs(v->eig_im[i]));
		if (i == v->roll_mode)
			fputs(" (roll)", fp);
	}
	fputc('\n', fp);
}

static void
trace_lines(FILE *fp, int md, const char *who, const zmp_trace *tr)
{
	double pk = ex_trace_peak(tr);

	fprintf(fp, md ? "- %s: " : "  %-10s ", who);
	fprintf(fp, "window %.6g .. %.6g s; max |y_zmp| there %.4g m = %.1f %% of T/2 = %.4g m\n",
	        tr->t_start, tr->t_end, pk, 100 * pk / tr->half_track, tr->half_track);
}

void
ex_write_summary(ex *x, int md)
{
	const zmp_results *r = x->r;
	const char *file = md ? "summary.md" : "summary.txt";
	FILE *fp = ex_open(x, file);
	row rw[32];
	int n, hv = r->has_variant, k;
	const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };

	if (fp == NULL)
		return;
	if (md)
		fprintf(fp, "# zmptui design-review export\n\nWritten by zmptui %s. "
		        "Rollover propensity by the Zero-Moment Point in the frequency domain "
		        "(Lapapong & Brennan, eq. 3): the gain of steer -> y_zmp; a wheel lifts when "
		        "|y_zmp| reaches half the track.\n", report_version());
	else
		fprintf(fp, "zmptui design-review export (zmptui %s)\n\nRollover propensity by the "
		        "Zero-Moment Point in the frequency domain\n(Lapapong & Brennan, eq. 3): the "
		        "gain of steer -> y_zmp; a wheel lifts when\n|y_zmp| reaches half the track.\n",
		        report_version());
	heading(fp, md, "Vehicles");
	for (k = 0; k < (hv ? 2 : 1); k++) {
		text_line(fp, md, k ? "variant" : "baseline", vs[k]->name);
		text_line(fp, md, "file", vs[k]->file[0] ? vs[k]->file : "(not saved)");
		{
			char ty[400];
			text_line(fp, md, "model", vs[k]->model);
			ex_tyre_text(vs[k], ty, sizeof ty);
			text_line(fp, md, "tyre", ty);
		}
		if (vs[k]->nsimulated < vs[k]->npoints) {
			char buf[160];
			snprintf(buf, sizeof buf, "only %d of %d points simulated; the others are the "
			         "analytic preview (state 0 in the .dat files)", vs[k]->nsimulated,
			         vs[k]->npoints);
			text_line(fp, md, "NOTE", buf);
		}
		if (vs[k]->error[0])
			text_line(fp, md, "error", vs[k]->error);
		if (x->cfg[k] && config_dirty(x->cfg[k]))
			text_line(fp, md, "UNSAVED EDITS", k ? "the file above does not hold the values "
			          "used; variant.cfg does (keys marked * under Parameters)"
			          : "the file above does not hold the values used; baseline.cfg does "
			          "(keys marked * under Parameters)");
	}
	heading(fp, md, "Test conditions");
	n = test_rows(&r->baseline.test, hv ? &r->variant.test : &r->baseline.test, rw);
	table(fp, md, rw, n, hv, 0);
	fputs(md ? "\nSpacing: " : "  spacing: ", fp);
	fputs(report_spacing_name(r->baseline.test.spacing), fp);
	if (hv)
		fprintf(fp, " / %s", report_spacing_name(r->variant.test.spacing));
	fputc('\n', fp);
	if (x->cfg[0]) {
		heading(fp, md, hv ? "Parameters (baseline, variant)" : "Parameters");
		ex_params_table(x, fp, md);
	}
	heading(fp, md, "Derived values (payloads folded in; SI)");
	n = derived_rows(&r->baseline, hv ? &r->variant : NULL, rw);
	table(fp, md, rw, n, hv, 1);
	heading(fp, md, "Eigenvalues of M^-1 A (1/s)");
	eigen_lines(fp, md, "baseline", &r->baseline);
	if (hv)
		eigen_lines(fp, md, "variant", &r->variant);
	heading(fp, md, hv ? "Metrics (delta = variant - baseline)" : "Metrics");
	n = metric_rows(r, rw);
	table(fp, md, rw, n, hv, 1);
	if (x->bt) {
		char h[96];
		snprintf(h, sizeof h, "Time trace at %.6g Hz", x->bt->freq_hz);
		heading(fp, md, h);
		trace_lines(fp, md, "baseline", x->bt);
		if (x->vt)
			trace_lines(fp, md, "variant", x->vt);
	}
	ex_manoeuvre_summary(x, fp, md);
	heading(fp, md, "Files");
	fprintf(fp, "%sgain.gp, phase.gp%s%s: gnuplot scripts; baseline.dat%s%s%s: their data "
	        "(columns in the headers)\n", md ? "- " : "  ", hv && r->delta.npoints ? ", delta.gp" : "",
	        x->bt ? ", trace.gp" : "", hv ? ", variant.dat" : "",
	        hv && r->delta.npoints ? ", delta.dat" : "", x->bt ? ", trace.dat" : "");
	fprintf(fp, "%scop.gp, cop.dat: y_cop over y_zmp (gain and phase)%s%s\n",
	        md ? "- " : "  ", r->nfamily > 0 ? "; family.gp, family.dat: the amplitude family" : "",
	        r->baseline.has_critical ? "; critical.gp, critical.dat: the critical steer" : "");
	fprintf(fp, "%sresults.csv, results.json: the full results, as zmptui --batch prints them\n",
	        md ? "- " : "  ");
	if (r->manoeuvre && r->manoeuvre->has_manoeuvre)
		fprintf(fp, "%smanoeuvre.gp: the manoeuvre's histories; manoeuvre.dat: their data\n",
		        md ? "- " : "  ");
	if (x->cfg[0])
		fprintf(fp, "%s%s: the parameters used, every key (zmptui --batch --load "
		        "baseline.cfg reproduces the baseline)\n", md ? "- " : "  ",
		        hv && x->cfg[1] ? "baseline.cfg, variant.cfg" : "baseline.cfg");
	fprintf(fp, "%sTo render (in this folder): gnuplot gain.gp -> gain.png; "
	        "gnuplot -e \"term='svg'\" gain.gp -> gain.svg (or 'pdf')\n", md ? "- " : "  ");
	ex_close(x, fp, file);
}
