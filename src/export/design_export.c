/* design_export.c - the design analyses in an export (doc/output.md §4,
 * §8): the sensitivity's tornado (tornado.gp, tornado.dat), the
 * optimisation's history (history.gp, history.dat: the objective after
 * each evaluation) and the fit's measured-vs-model Bode plot (fit.gp,
 * fit.dat).  Numbers from the core's results, written through report. */
#include "export/export_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/analysis/design.h"
#include "export/gnuplot.h"
#include "report/version.h"

static void
put(FILE *fp, double v, int last)
{
	fputs(gp_n(v).s, fp);
	fputc(last ? '\n' : '\t', fp);
}

static void
tornado(ex *x, const zmp_sensitivity *s)
{
	FILE *fp = ex_open(x, "tornado.dat");
	int i, j;

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - sensitivity (%s, +-%g %%): the metrics' change for +1 %% of "
	        "each key, ranked\n# key\tvalue", report_version(),
	        s->simulated ? "simulated" : "analytic", s->step_percent);
	for (j = 0; j < DESIGN_NHEAD; j++)
		fprintf(fp, "\t%s", design_metric_name(design_head[j]));
	fputc('\n', fp);
	for (i = 0; i < s->nrows; i++) {
		fprintf(fp, "%s\t", s->rows[i].key);   /* names: letters, digits, _ - . */
		put(fp, s->rows[i].value, 0);
		for (j = 0; j < DESIGN_NHEAD; j++)
			put(fp, s->rows[i].effects[j], j + 1 == DESIGN_NHEAD);
	}
	ex_close(x, fp, "tornado.dat");
	if ((fp = ex_open(x, "tornado.gp")) == NULL)
		return;
	gp_preamble(fp, "tornado", "the sensitivity's tornado chart", "tornado.dat", 1500,
	            120 + 22 * (s->nrows > 10 ? s->nrows : 10));
	/* the key names take the left margin, the six panels share the rest */
	fprintf(fp, "set datafile separator '\\t'\nset multiplot layout 1,%d margins "
	        "0.16,0.98,0.12,0.9 spacing 0.015,0 title ", DESIGN_NHEAD);
	gp_put_string(fp, s->simulated ? "Sensitivity (simulated): change for +1 % of each key"
	                               : "Sensitivity (analytic): change for +1 % of each key");
	fprintf(fp, "\nset yrange [-%d.5:0.5]\nset style fill solid 0.8 noborder\n"
	        "set grid xtics lc rgb '#d8d8d8'\nset yzeroaxis lt -1\nunset key\n"
	        "set ytics scale 0 font ',8'\nset xtics rotate by -60 font ',7'\n", s->nrows);
	for (j = 0; j < DESIGN_NHEAD; j++) {
		int c = 3 + j;
		double top = 0;
		for (i = 0; i < s->nrows; i++)
			if (isfinite(s->rows[i].effects[j]) && fabs(s->rows[i].effects[j]) > top)
				top = fabs(s->rows[i].effects[j]);
		/* symmetric about 0; a metric no key moves (a grid frequency) gets a
		 * unit range, not gnuplot's empty-range warning */
		top = top > 0 ? 1.05 * top : 1;
		fprintf(fp, "set xrange [%s:%s]\nset title '%s'\n", gp_n(-top).s, gp_n(top).s,
		        design_metric_name(design_head[j]));
		if (j == 1)
			fputs("set format y ''\n", fp);
		/* right, blue: the metric rises with the key; left, vermillion: falls */
		fprintf(fp, "plot 'tornado.dat' using (column(%d)/2):(-$0):(column(%d) < 0 ? "
		        "column(%d) : 0):(column(%d) > 0 ? column(%d) : 0):(-$0-0.35):(-$0+0.35):"
		        "(column(%d) > 0 ? 0x0072b2 : 0xd55e00)%s with boxxyerror lc rgb variable\n",
		        c, c, c, c, c, c, j == 0 ? ":ytic(1)" : "");
		if (j == 0)
			fputs("set ytics format ''\n", fp);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "tornado.gp");
}

/* The objective after each evaluation, the optimum as a line. */
static void
history(ex *x, const zmp_optimisation *o)
{
	FILE *fp = ex_open(x, "history.dat");
	int i;

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - optimisation %s: the objective after each evaluation "
	        "(NaN: a constraint violated or the set refused)\n# evaluation\tobjective\n",
	        report_version(), o->objective);
	for (i = 0; i < o->nhistory; i++) {
		fprintf(fp, "%d\t", i + 1);
		put(fp, o->history[i], 1);
	}
	ex_close(x, fp, "history.dat");
	if ((fp = ex_open(x, "history.gp")) == NULL)
		return;
	gp_preamble(fp, "history", "the optimisation's history", "history.dat", 1000, 600);
	fputs("set title ", fp);
	gp_put_string(fp, o->objective);
	fprintf(fp, ".\"\\n\".'%d evaluations, %s: %s'\n", o->evaluations,
	        o->converged ? "converged" : "not converged", gp_n(o->objective_value).s);
	fputs("set xlabel 'evaluation'\nset ylabel 'objective'\n"
	      "set grid lc rgb '#d8d8d8'\nset key below\n", fp);
	fprintf(fp, "plot 'history.dat' using 1:2 with points pt 7 ps 0.6 lc rgb base_col "
	        "title 'evaluated (constraints met)', %s with lines dt 2 lc rgb var_col "
	        "title 'optimum'\n", gp_n(o->objective_value).s);
	gp_epilogue(fp);
	ex_close(x, fp, "history.gp");
}

static void
fit_plot(ex *x, const zmp_fit *f)
{
	FILE *fp = ex_open(x, "fit.dat");
	int i;

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - the fit: measured and fitted model responses\n"
	        "# freq_hz\tmeas_gain_db\tmeas_phase_deg\tmodel_gain_db\tmodel_phase_deg"
	        "\tcoherence\n", report_version());
	for (i = 0; i < f->n; i++) {
		put(fp, f->freq_hz[i], 0);
		put(fp, 20 * log10(hypot(f->meas_re[i], f->meas_im[i])), 0);
		put(fp, atan2(f->meas_im[i], f->meas_re[i]) * 180 / M_PI, 0);
		put(fp, 20 * log10(hypot(f->model_re[i], f->model_im[i])), 0);
		put(fp, atan2(f->model_im[i], f->model_re[i]) * 180 / M_PI, 0);
		put(fp, f->coherence[i], 1);
	}
	ex_close(x, fp, "fit.dat");
	if ((fp = ex_open(x, "fit.gp")) == NULL)
		return;
	gp_preamble(fp, "fit", "measured vs fitted model, gain and phase", "fit.dat", 1000, 800);
	if (f->n > 1)   /* the measured band is the x range */
		fprintf(fp, "set xrange [%s:%s]\n", gp_n(f->freq_hz[0]).s,
		        gp_n(f->freq_hz[f->n - 1]).s);
	fputs("set multiplot layout 2,1 title 'Fit: measured vs model'\nset logscale x\n"
	      "set format x '%g'\nset grid lc rgb '#d8d8d8'\nset key below\n"
	      "set ylabel 'gain, dB'\n"
	      "plot 'fit.dat' using 1:2 with points pt 7 lc rgb var_col title 'measured', "
	      "'' using 1:4 with lines lw 2 lc rgb base_col title 'model'\n"
	      "set ylabel 'phase, deg'\nset xlabel 'frequency, Hz'\n"
	      "plot 'fit.dat' using 1:3 with points pt 7 lc rgb var_col title 'measured', "
	      "'' using 1:5 with lines lw 2 lc rgb base_col title 'model'\n"
	      "unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "fit.gp");
}

int
ex_write_design(ex *x, const char **stems, int nstems)
{
	const zmp_design *d = x->r->design;

	if (d == NULL)
		return nstems;
	if (d->sens && d->sens->nrows > 0) {
		tornado(x, d->sens);
		stems[nstems++] = "tornado";
	}
	if (d->opt && !x->failed) {
		history(x, d->opt);
		stems[nstems++] = "history";
	}
	if (d->fit && !x->failed) {
		fit_plot(x, d->fit);
		stems[nstems++] = "fit";
	}
	return nstems;
}
