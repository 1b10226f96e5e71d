/* ampplots.c - the export's tyre-load and amplitude plots (doc/output.md
 * §4): cop.gp with cop.dat (y_cop over y_zmp, gain and phase), family.gp with family.dat (the amplitude family, one
 * curve per steer), critical.gp with critical.dat (the critical steer
 * against frequency, both criteria, both vehicles), and the summaries'
 * lines on the model and its tyre.  The numbers are the results'; this
 * file chooses columns and draws.
 */
#include "export/export_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/base/units.h"
#include "export/gnuplot.h"
#include "report/columns.h"
#include "report/version.h"

/* scripts.c's preamble (the terminal from -e "term='svg'", png by default,
 * the output named after the stem), then a log frequency axis with a grid */
static void
preamble(FILE *fp, const char *stem, const char *what, const char *data)
{
	gp_preamble(fp, stem, what, data, 1000, 760);
	fputs("set logscale x\n"
	      "set format x '%g'\n"
	      "set grid xtics mxtics ytics lc rgb '#d8d8d8'\n"
	      "set mxtics 10\n", fp);
}

/* Okabe-Ito: blue, vermillion; sky blue and orange for y_cop. */
#define COL_BASE "#0072b2"
#define COL_VAR "#d55e00"
#define COL_BASE_COP "#56b4e9"
#define COL_VAR_COP "#e69f00"

/* cop.dat: each vehicle's y_zmp and y_cop responses, a block each
 * (baseline index 0, variant 1); baseline.dat holds y_zmp's alone. */
static void
write_cop_data(ex *x)
{
	const zmp_results *r = x->r;
	FILE *fp = ex_open(x, "cop.dat");

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - y_zmp and y_cop (the wheel loads' centre of pressure,\n"
	        "# doc/physics.md §10) re steer, simulated; baseline block, then the variant's\n"
	        "# columns: 1 freq_hz  2 gain_db  3 phase_deg  4 cop_gain_db  5 cop_phase_deg\n",
	        report_version());
	for (int k = 0; k < (r->has_variant ? 2 : 1); k++) {
		const zmp_vehicle_result *v = k ? &r->variant : &r->baseline;
		fprintf(fp, "%s# %s\n", k ? "\n\n" : "", k ? "variant" : "baseline");
		for (int i = 0; i < v->npoints; i++) {
			const zmp_point *p = &v->points[i];
			int ok = p->state != ZMP_PT_FAILED;
			fprintf(fp, "%s\t", gp_n(p->freq_hz).s);
			fprintf(fp, "%s\t", gp_n(ok ? p->gain_db : NAN).s);
			fprintf(fp, "%s\t", gp_n(ok ? p->phase_deg : NAN).s);
			fprintf(fp, "%s\t", gp_n(ok ? p->cop_gain_db : NAN).s);
			fprintf(fp, "%s\n", gp_n(ok ? p->cop_phase_deg : NAN).s);
		}
	}
	ex_close(x, fp, "cop.dat");
}

void
ex_write_cop_plot(ex *x)
{
	const zmp_results *r = x->r;
	FILE *fp;
	char t[1200];

	write_cop_data(x);
	if (x->failed || (fp = ex_open(x, "cop.gp")) == NULL)
		return;
	preamble(fp, "cop", "y_cop (the wheel loads' centre of pressure) over y_zmp", "cop.dat");
	fprintf(fp, "set xrange [%s:", gp_n(r->baseline.test.f_min).s);
	fprintf(fp, "%s]\n", gp_n(r->baseline.test.f_max).s);
	fputs("set multiplot layout 2,1 title ", fp);
	snprintf(t, sizeof t, "y_zmp and y_cop re steer: %s%s%s", r->baseline.name,
	         r->has_variant ? " vs " : "", r->has_variant ? r->variant.name : "");
	gp_put_string(fp, t);
	fputs("\nset key below maxrows 2\n", fp);
	for (int ph = 0; ph < 2; ph++) {
		fprintf(fp, "set ylabel '%s'\n", ph ? "phase re steer, deg" : "gain, dB re 1 m/rad");
		fprintf(fp, "%s\n", ph ? "set xlabel 'frequency, Hz'" : "unset xlabel");
		for (int k = 0; k < (r->has_variant ? 2 : 1); k++) {
			const zmp_vehicle_result *v = k ? &r->variant : &r->baseline;
			fprintf(fp, "%s 'cop.dat' index %d using 1:%d with linespoints lw 2 pt 7 ps 0.6 "
			        "lc rgb '%s' title ", k ? ", \\\n    " : "plot", k, ph ? 3 : 2,
			        k ? COL_VAR : COL_BASE);
			snprintf(t, sizeof t, "%s y_zmp", v->name);
			gp_put_string(fp, t);
			fprintf(fp, ", \\\n    'cop.dat' index %d using 1:%d with linespoints lw 2 dt 2 "
			        "pt 6 ps 0.6 lc rgb '%s' title ", k, ph ? 5 : 4, k ? COL_VAR_COP : COL_BASE_COP);
			snprintf(t, sizeof t, "%s y_cop", v->name);
			gp_put_string(fp, t);
		}
		fputc('\n', fp);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "cop.gp");
}

/* family.dat: one block per steer (gnuplot index K), frequency, gain,
 * phase, state; a point that spun or did not settle has NaN values
 * (doc/physics.md §11: not a value of the response). */
static void
write_family_data(ex *x)
{
	const zmp_results *r = x->r;
	FILE *fp = ex_open(x, "family.dat");

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - the baseline's amplitude family (doc/physics.md §12): one\n"
	        "# block per steer amplitude (gnuplot index 0, 1, ...), blocks apart by two\n"
	        "# empty lines; NaN where the run spun or did not settle\n"
	        "# columns: 1 freq_hz  2 gain_db  3 phase_deg  4 cop_gain_db  5 state\n",
	        report_version());
	for (int k = 0; k < r->nfamily; k++) {
		const zmp_vehicle_result *v = &r->family[k];
		fprintf(fp, "%s# amplitude_deg %s\n", k ? "\n\n" : "",
		        gp_n(v->test.steer_amplitude / ZMP_DEG).s);
		for (int i = 0; i < v->npoints; i++) {
			const zmp_point *p = &v->points[i];
			int in = results_point_included(p) && p->state != ZMP_PT_FAILED;
			fprintf(fp, "%s\t", gp_n(p->freq_hz).s);
			fprintf(fp, "%s\t", gp_n(in ? p->gain_db : NAN).s);
			fprintf(fp, "%s\t", gp_n(in ? p->phase_deg : NAN).s);
			fprintf(fp, "%s\t%d\n", gp_n(in ? p->cop_gain_db : NAN).s, (int)p->state);
		}
	}
	ex_close(x, fp, "family.dat");
}

void
ex_write_family(ex *x)
{
	const zmp_results *r = x->r;
	FILE *fp;
	char t[600];

	write_family_data(x);
	if (x->failed || (fp = ex_open(x, "family.gp")) == NULL)
		return;
	preamble(fp, "family", "the amplitude family: gain and phase at each steer amplitude",
	         "family.dat");
	fprintf(fp, "set xrange [%s:", gp_n(r->family[0].test.f_min).s);
	fprintf(fp, "%s]\n", gp_n(r->family[0].test.f_max).s);
	fputs("set multiplot layout 2,1 title ", fp);
	snprintf(t, sizeof t, "%s: y_zmp re steer at each steer amplitude", r->family[0].name);
	gp_put_string(fp, t);
	fputs("\nset key below maxrows 2\n", fp);
	for (int ph = 0; ph < 2; ph++) {
		fprintf(fp, "set ylabel '%s'\n", ph ? "phase, deg" : "gain, dB re 1 m/rad");
		fprintf(fp, "%s\n", ph ? "set xlabel 'frequency, Hz'" : "unset xlabel");
		for (int k = 0; k < r->nfamily; k++) {
			fprintf(fp, "%s 'family.dat' index %d using 1:%d with linespoints lw 2 pt %d "
			        "ps 0.6 title '%s deg'", k ? ", \\\n    " : "plot", k, ph ? 3 : 2, 4 + k % 10,
			        gp_n(r->family[k].test.steer_amplitude / ZMP_DEG).s);
		}
		fputc('\n', fp);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "family.gp");
}

/* critical.dat: per frequency, each vehicle's critical steer by both
 * criteria (NaN: none), and where a criterion has none the smallest scan
 * steer whose run spun (NaN: none spun, so NaN in both says "no lift
 * below steer_limit"). */
static void
write_critical_data(ex *x)
{
	const zmp_results *r = x->r;
	const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };
	FILE *fp = ex_open(x, "critical.dat");

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - the critical steer (doc/physics.md §12): the smallest steer\n"
	        "# amplitude whose run lifts a wheel, by the ZMP criterion (|y_zmp| = T/2) and the\n"
	        "# wheel-load criterion (a load at 0), deg; NaN where none does; *_spin_deg: where\n"
	        "# that criterion has none, the smallest scan steer whose run spun (a spin is no\n"
	        "# lift; NaN: none spun either)\n", report_version());
	for (int k = 0; k < (r->has_variant && r->variant.has_critical ? 2 : 1); k++) {
		const zmp_vehicle_result *v = vs[k];
		fprintf(fp, "%s# %s, steer_limit %s deg\n# columns: 1 freq_hz  2 zmp_deg  3 load_deg  "
		        "4 zmp_spin_deg  5 load_spin_deg\n", k ? "\n\n" : "", k ? "variant" : "baseline",
		        gp_n(v->test.steer_limit / ZMP_DEG).s);
		for (int i = 0; i < v->npoints; i++) {
			const zmp_point *p = &v->points[i];
			fprintf(fp, "%s\t", gp_n(p->freq_hz).s);
			fprintf(fp, "%s\t", gp_n(p->crit_zmp_deg).s);
			fprintf(fp, "%s\t", gp_n(p->crit_load_deg).s);
			fprintf(fp, "%s\t", gp_n(p->crit_zmp_spin_deg).s);
			fprintf(fp, "%s\n", gp_n(p->crit_load_spin_deg).s);
		}
	}
	ex_close(x, fp, "critical.dat");
}

/* The frequencies where criterion LOAD of V has no value, in words, as
 * labels at the top of the plot ("no lift below 30 deg", "spins from
 * 2.91 deg"): a gap in a curve is said, not left to be guessed. */
static int
gap_labels(FILE *fp, const zmp_vehicle_result *v, int load, int tag, double ypos,
           const char *col)
{
	char t[160];
	int i = 0, n = v->npoints;
	while (i < n) {
		const zmp_point *p = &v->points[i];
		double val = load ? p->crit_load_deg : p->crit_zmp_deg;
		double sp = load ? p->crit_load_spin_deg : p->crit_zmp_spin_deg;
		if (!isnan(val)) {
			i++;
			continue;
		}
		int spin = !isnan(sp), j = i;
		while (j + 1 < n) {
			const zmp_point *q = &v->points[j + 1];
			double v2 = load ? q->crit_load_deg : q->crit_zmp_deg;
			double s2 = load ? q->crit_load_spin_deg : q->crit_zmp_spin_deg;
			if (!isnan(v2) || (!isnan(s2)) != spin)
				break;
			j++;
		}
		if (spin)
			snprintf(t, sizeof t, "%s: no lift below %.3g deg; spins from %.3g deg",
			         load ? "load" : "ZMP", v->test.steer_limit / ZMP_DEG, sp);
		else
			snprintf(t, sizeof t, "%s: no lift below %.3g deg", load ? "load" : "ZMP",
			         v->test.steer_limit / ZMP_DEG);
		fprintf(fp, "set arrow %d from %s, graph %g to ", tag, gp_n(v->points[i].freq_hz).s, ypos);
		fprintf(fp, "%s, graph %g heads size screen 0.005,90 lc rgb '%s'\n",
		        gp_n(v->points[j].freq_hz).s, ypos, col);
		fprintf(fp, "set label %d ", tag);
		gp_put_string(fp, t);
		fprintf(fp, " at %s, graph %g left offset char 0.5,0.6 tc rgb '%s' front\n",
		        gp_n(v->points[i].freq_hz).s, ypos, col);
		tag++;
		i = j + 1;
	}
	return tag;
}

void
ex_write_critical(ex *x)
{
	const zmp_results *r = x->r;
	int hv = r->has_variant && r->variant.has_critical, tag = 1;
	double lim = r->baseline.test.steer_limit / ZMP_DEG;
	FILE *fp;
	char t[1200];

	write_critical_data(x);
	if (x->failed || (fp = ex_open(x, "critical.gp")) == NULL)
		return;
	preamble(fp, "critical", "the critical steer against frequency, both criteria",
	         "critical.dat");
	if (hv && r->variant.test.steer_limit / ZMP_DEG > lim)
		lim = r->variant.test.steer_limit / ZMP_DEG;
	fprintf(fp, "set xrange [%s:", gp_n(r->baseline.test.f_min).s);
	fprintf(fp, "%s]\n", gp_n(r->baseline.test.f_max).s);
	fprintf(fp, "set yrange [0:%s]\n", gp_n(lim * 1.12).s);
	fputs("set title ", fp);
	snprintf(t, sizeof t, "Critical steer (deg of steer that lifts a wheel): %s%s%s",
	         r->baseline.name, hv ? " vs " : "", hv ? r->variant.name : "");
	gp_put_string(fp, t);
	fputs("\nset xlabel 'frequency, Hz'\nset ylabel 'steer amplitude, deg'\n"
	      "set key below maxrows 2\n", fp);
	fprintf(fp, "set arrow 90 from graph 0, first %s to graph 1, first ", gp_n(lim).s);
	fprintf(fp, "%s nohead dt 3 lc rgb '#808080'\n", gp_n(lim).s);
	for (int k = 0; k < (hv ? 2 : 1); k++) {
		const zmp_vehicle_result *v = k ? &r->variant : &r->baseline;
		tag = gap_labels(fp, v, 0, tag, 0.97 - 0.05 * (2 * k), k ? COL_VAR : COL_BASE);
		tag = gap_labels(fp, v, 1, tag, 0.97 - 0.05 * (2 * k + 1), k ? COL_VAR_COP : COL_BASE_COP);
	}
	for (int k = 0; k < (hv ? 2 : 1); k++) {
		const zmp_vehicle_result *v = k ? &r->variant : &r->baseline;
		fprintf(fp, "%s 'critical.dat' index %d using 1:2 with linespoints lw 2 pt 7 ps 0.7 "
		        "lc rgb '%s' title ", k ? ", \\\n    " : "plot", k, k ? COL_VAR : COL_BASE);
		snprintf(t, sizeof t, "%s, ZMP at T/2", v->name);
		gp_put_string(fp, t);
		fprintf(fp, ", \\\n    'critical.dat' index %d using 1:3 with linespoints lw 2 dt 2 "
		        "pt 6 ps 0.7 lc rgb '%s' title ", k, k ? COL_VAR_COP : COL_BASE_COP);
		snprintf(t, sizeof t, "%s, wheel load 0", v->name);
		gp_put_string(fp, t);
	}
	fputc('\n', fp);
	gp_epilogue(fp);
	ex_close(x, fp, "critical.gp");
}

/* The summaries' model and tyre line of vehicle V: the tyre's values are
 * listed whatever the model, and said unused where the model reads none. */
void
ex_tyre_text(const zmp_vehicle_result *v, char *buf, size_t len)
{
	const zmp_tyre *y = &v->derived.tyre;
	snprintf(buf, len, "friction %.4g, friction_load_sensitivity %.4g, shape_factor %.4g, "
	         "curvature_factor %.4g, stiffness_peak_load %.4g%s", y->friction,
	         y->friction_load_sensitivity, y->shape_factor, y->curvature_factor,
	         y->stiffness_peak_load,
	         strcmp(v->model, "yawroll-mf") == 0 ? "" : " (unused by this model)");
}
