/* scripts.c - the export's gnuplot scripts: gain, phase, delta, trace (see
 * export.h for what each draws and how to run it). */
#include "export/export_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/base/units.h"
#include "export/gnuplot.h"
#include "report/number.h"
#include "report/version.h"

/* Okabe-Ito blue and vermillion: told apart by colour-blind readers too;
 * the glyphs differ as well, so colour is never the only difference. */
#define COL_BASE "#0072b2"
#define COL_VAR  "#d55e00"

/* A number in a script; gnuplot's NaN (an undefined value) for one that
 * is not finite, which only a partial result has. */
report_numstr
gp_n(double v)
{
	report_numstr n = report_n(v);

	if (n.s[0] == '\0')
		snprintf(n.s, sizeof n.s, "NaN");
	return n;
}

/* ---- gnuplot scripts -------------------------------------------------- */

/* The test conditions in a line, for titles: numbers we format, no user
 * text (it still goes through gp_put_string as part of a title). */
static void
conditions(char *buf, size_t len, const zmp_test *t)
{
	snprintf(buf, len, "U = %.4g m/s (%.4g km/h), steer amplitude %.3g deg, bank %.3g deg, "
	         "%.3g-%.3g Hz", t->speed, t->speed * 3.6, t->steer_amplitude / ZMP_DEG,
	         t->bank_angle / ZMP_DEG, t->f_min, t->f_max);
}

static int
same_test(const zmp_test *a, const zmp_test *b)
{
	return a->speed == b->speed && a->steer_amplitude == b->steer_amplitude &&
	       a->bank_angle == b->bank_angle && a->f_min == b->f_min && a->f_max == b->f_max;
}

/* Preamble: how to run it, and the terminal chosen on the command line. */
void
gp_preamble(FILE *fp, const char *stem, const char *what, const char *data, int w, int h)
{
	fprintf(fp,
"# %s.gp - %s, written by zmptui %s for a design review.\n"
"#\n"
"# Render (in this folder; the data are read by relative path):\n"
"#   gnuplot %s.gp                      -> %s.png\n"
"#   gnuplot -e \"term='svg'\" %s.gp      -> %s.svg  (also 'pdf' and 'png')\n"
"#   gnuplot -e \"term='qt'\" %s.gp       -> a window (any gnuplot terminal name)\n"
"# Data: %s (columns named in their headers; SI units).\n"
"reset\n"
"set encoding utf8\n"
"if (!exists('term')) term = 'png'\n"
"if (term eq 'png') {\n"
"    if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
"        set terminal pngcairo size %d,%d noenhanced font 'Sans,10'\n"
"    } else {\n"
"        set terminal png size %d,%d noenhanced\n"
"    }\n"
"    set output '%s.png'\n"
"} else {\n"
"    if (term eq 'svg') {\n"
"        set terminal svg size %d,%d dynamic noenhanced font 'Sans,10' background '#ffffff'\n"
"        set output '%s.svg'\n"
"    } else {\n"
"        if (term eq 'pdf') {\n"
"            if (strstrt(GPVAL_TERMINALS, 'pdfcairo') > 0) {\n"
"                set terminal pdfcairo size %.2fin,%.2fin noenhanced font 'Sans,9'\n"
"            } else {\n"
"                set terminal pdf size %.2fin,%.2fin noenhanced\n"
"            }\n"
"            set output '%s.pdf'\n"
"        } else {\n"
"            eval('set terminal '.term)\n"
"            set termoption noenhanced\n"
"        }\n"
"    }\n"
"}\n"
"base_col = '" COL_BASE "'\n"
"var_col = '" COL_VAR "'\n",
	        stem, what, report_version(), stem, stem, stem, stem, stem, data,
	        w, h, w, h, stem, w, h, stem, w / 150.0, h / 150.0, w / 150.0, h / 150.0, stem);
}

void
gp_epilogue(FILE *fp)
{
	fputs("if (term eq 'png' || term eq 'svg' || term eq 'pdf') {\n"
	      "    set output\n"
	      "} else {\n"
	      "    if (term ne 'dumb') { pause mouse close }\n"
	      "}\n", fp);
}

/* CMD '<line 1>'."\n".'<line 2>'."\n".'<line 3>' (a title of up to three
 * lines; L2, L3 NULL or "" for fewer) */
static void
gp_title(FILE *fp, const char *cmd, const char *l1, const char *l2, const char *l3)
{
	fprintf(fp, "%s ", cmd);
	gp_put_string(fp, l1);
	if (l2 && *l2) {
		fputs(".\"\\n\".", fp);
		gp_put_string(fp, l2);
	}
	if (l3 && *l3) {
		fputs(".\"\\n\".", fp);
		gp_put_string(fp, l3);
	}
	fputc('\n', fp);
}

static void
vehicles_line(char *buf, size_t len, const zmp_results *r)
{
	if (r->has_variant)
		snprintf(buf, len, "baseline: %s   variant: %s", r->baseline.name, r->variant.name);
	else
		snprintf(buf, len, "%s", r->baseline.name);
}

static void
conditions_line(char *buf, size_t len, const zmp_results *r)
{
	char a[256], b[256];

	conditions(a, sizeof a, &r->baseline.test);
	if (r->has_variant && !same_test(&r->baseline.test, &r->variant.test)) {
		conditions(b, sizeof b, &r->variant.test);
		snprintf(buf, len, "baseline %s; variant %s", a, b);
	} else {
		snprintf(buf, len, "%s", a);
	}
}

/* Where along the log-frequency axis F lies, 0 (left) .. 1 (right). */
static double
axis_pos(double f, double fmin, double fmax)
{
	if (!(f > 0) || !(fmax > fmin) || !(fmin > 0))
		return 0.5;
	return log(f / fmin) / log(fmax / fmin);
}

/* A label beside X (our own text): to its right, or to its left near the
 * right-hand edge so it stays inside the plot. */
static void
gp_label_at(FILE *fp, int tag, const char *text, const char *at, double pos, double dy,
            const char *col, const char *extra)
{
	fprintf(fp, "set label %d ", tag);
	gp_put_string(fp, text);
	fprintf(fp, " at %s %s%s offset char %g,%g tc rgb %s front\n", at,
	        pos > 0.7 ? "right" : "left", extra, pos > 0.7 ? -1.2 : 1.2, dy, col);
}

/* A marked point: a ring at (F, G) and a label beside it. */
static void
gp_mark(FILE *fp, int tag, const char *text, double f, double g, const char *col, double dy,
        double pos)
{
	char at[96];

	snprintf(at, sizeof at, "%s,%s", gp_n(f).s, gp_n(g).s);
	fprintf(fp, "set object %d circle at %s size screen 0.008 front fillstyle "
	        "empty border lc rgb %s lw 1.5\n", tag, at, col);
	gp_label_at(fp, tag, text, at, pos, dy, col, "");
}

/* Frequency ticks over [FMIN, FMAX]: 1, 2 and 5 times each decade and the
 * band's ends, so a two-decade band is read off more than "0.1" and "1". */
static void
gp_freq_tics(FILE *fp, double fmin, double fmax)
{
	int first = 1;
	fputs("set xtics (", fp);
	if (fmin > 0 && fmax > fmin) {
		int d0 = (int)floor(log10(fmin)), d1 = (int)ceil(log10(fmax));
		static const double mant[] = { 1, 2, 5 };
		for (int d = d0; d <= d1; d++)
			for (int k = 0; k < 3; k++) {
				double v = mant[k] * pow(10.0, d);
				if (v < fmin * (1 - 1e-9) || v > fmax * (1 + 1e-9) ||
				    fabs(v / fmin - 1) < 0.05 || fabs(v / fmax - 1) < 0.05)
					continue;   /* the ends are labelled as they are */
				fprintf(fp, "%s%s", first ? "" : ", ", gp_n(v).s);
				first = 0;
			}
		fprintf(fp, "%s%s, %s", first ? "" : ", ", gp_n(fmin).s, gp_n(fmax).s);
	}
	fputs(")\n", fp);
}

/* Sweep plots: gain (column 2, analytic 4) or phase (3, analytic 5). */
void
ex_write_bode(ex *x, int phase)
{
	const zmp_results *r = x->r;
	const char *stem = phase ? "phase" : "gain";
	char l1[1400], l2[700], buf[128], file[32];
	FILE *fp;
	double fmin = r->baseline.test.f_min, fmax = r->baseline.test.f_max;
	int sim = phase ? 3 : 2, lin = phase ? 5 : 4;

	snprintf(file, sizeof file, "%s.gp", stem);
	fp = ex_open(x, file);
	if (fp == NULL)
		return;
	gp_preamble(fp, stem, phase ? "phase of y_zmp re steer over frequency"
	                            : "gain |y_zmp / steer| over frequency",
	            r->has_variant ? "baseline.dat, variant.dat" : "baseline.dat", 1000, 620);
	if (r->has_variant) {
		fmin = fmin < r->variant.test.f_min ? fmin : r->variant.test.f_min;
		fmax = fmax > r->variant.test.f_max ? fmax : r->variant.test.f_max;
	}
	/* three lines: what, who, under which conditions */
	fprintf(fp, "set title '%s'.\"\\n\".", phase ? "Phase of y_zmp / steer" :
	        "Rollover propensity: gain of y_zmp / steer");
	vehicles_line(l1, sizeof l1, r);
	conditions_line(l2, sizeof l2, r);
	gp_title(fp, "", l1, l2, NULL);
	fputs("set xlabel 'frequency, Hz'\n", fp);
	fprintf(fp, "set ylabel '%s'\n", phase ? "phase of y_zmp re steer, deg"
	                                     : "gain |y_zmp / steer|, dB re 1 m/rad");
	fprintf(fp, "set logscale x\nset xrange [%s:%s]\nset format x '%%g'\n", gp_n(fmin).s,
	        gp_n(fmax).s);
	gp_freq_tics(fp, fmin, fmax);
	fputs("set mxtics 10\nset grid xtics mxtics ytics lc rgb '#d8d8d8'\n", fp);
	fputs("set key below maxrows 2\n", fp);
	/* room above the highest curve and below the lowest for the peak's
	 * and the notch's rings and labels (a single vehicle's peak sat on
	 * the border, its label cut) */
	fputs("set offsets graph 0, graph 0, graph 0.15, graph 0.12\n", fp);
	if (phase)
		fputs("set ytics 45\n", fp);
	if (!phase) {
		/* the gain's features: notch and peak of each vehicle */
		const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };
		int k, tag = 1;
		for (k = 0; k < (r->has_variant ? 2 : 1); k++) {
			const zmp_metrics *m = &vs[k]->metrics;
			const char *col = k ? "var_col" : "base_col";
			snprintf(buf, sizeof buf, "notch %.3g Hz, %.1f dB", m->notch_freq_hz, m->notch_gain_db);
			gp_mark(fp, tag++, buf, m->notch_freq_hz, m->notch_gain_db, col, -1.2,
			        axis_pos(m->notch_freq_hz, fmin, fmax));
			snprintf(buf, sizeof buf, "peak %.3g Hz, %.1f dB", m->peak_freq_hz, m->peak_gain_db);
			gp_mark(fp, tag++, buf, m->peak_freq_hz, m->peak_gain_db, col, 1.2,
			        axis_pos(m->peak_freq_hz, fmin, fmax));
		}
	}
	if (x->bt) {
		/* where the trace was taken, so the two figures read together */
		fprintf(fp, "set arrow 1 from %s, graph 0 to %s, graph 1 nohead dt 2 lc rgb '#808080'\n",
		        gp_n(x->bt->freq_hz).s, gp_n(x->bt->freq_hz).s);
		/* its label runs up the line, at mid height: the notch and peak
		 * labels are horizontal and near the curves, so they cannot meet
		 * it ("trace 0.58notch 1.32 Hz" did at the bottom) */
		fputs("set label 20 ", fp);
		snprintf(buf, sizeof buf, "trace %.3g Hz", x->bt->freq_hz);
		gp_put_string(fp, buf);
		fprintf(fp, " at %s, graph 0.5 center rotate by 90 offset char -1,0 "
		        "tc rgb '#606060' front\n", gp_n(x->bt->freq_hz).s);
	}
	fprintf(fp, "plot 'baseline.dat' using 1:%d with linespoints lw 2 pt 7 ps 0.8 lc rgb base_col title ", sim);
	snprintf(l1, sizeof l1, "%s (simulated)", r->baseline.name);
	gp_put_string(fp, l1);
	fprintf(fp, ", \\\n     'baseline.dat' using 1:%d with lines dt 3 lw 1.5 lc rgb base_col title ", lin);
	snprintf(l1, sizeof l1, "%s (linear, analytic)", r->baseline.name);
	gp_put_string(fp, l1);
	if (r->has_variant) {
		fprintf(fp, ", \\\n     'variant.dat' using 1:%d with linespoints lw 2 pt 5 ps 0.8 lc rgb var_col title ", sim);
		snprintf(l1, sizeof l1, "%s (simulated)", r->variant.name);
		gp_put_string(fp, l1);
		fprintf(fp, ", \\\n     'variant.dat' using 1:%d with lines dt 3 lw 1.5 lc rgb var_col title ", lin);
		snprintf(l1, sizeof l1, "%s (linear, analytic)", r->variant.name);
		gp_put_string(fp, l1);
	}
	ex_plot_measured(x, fp, sim);
	fputc('\n', fp);
	gp_epilogue(fp);
	ex_close(x, fp, file);
}

void
ex_write_delta_plot(ex *x)
{
	const zmp_results *r = x->r;
	const zmp_delta *d = &r->delta;
	char l1[1400], l2[700], buf[128];
	FILE *fp = ex_open(x, "delta.gp");
	const zmp_vehicle_result *vs[2] = { &r->baseline, &r->variant };
	int k;

	if (fp == NULL)
		return;
	gp_preamble(fp, "delta", "gain difference variant - baseline over frequency",
	            "delta.dat", 1000, 620);
	vehicles_line(l1, sizeof l1, r);
	snprintf(l2, sizeof l2, "delta dc %+.2f dB, delta notch gain %+.2f dB, notch %.3g -> %.3g Hz",
	         d->metrics.dc_gain_db, d->metrics.notch_gain_db,
	         r->baseline.metrics.notch_freq_hz, r->variant.metrics.notch_freq_hz);
	fputs("set title 'Gain difference, variant - baseline'.\"\\n\".", fp);
	gp_title(fp, "", l1, l2, NULL);
	fputs("set xlabel 'frequency, Hz'\nset ylabel 'delta gain, dB (variant - baseline)'\n", fp);
	fprintf(fp, "set logscale x\nset xrange [%s:%s]\nset format x '%%g'\n",
	        gp_n(d->points[0].freq_hz).s, gp_n(d->points[d->npoints - 1].freq_hz).s);
	gp_freq_tics(fp, d->points[0].freq_hz, d->points[d->npoints - 1].freq_hz);
	fputs("set mxtics 10\nset grid xtics mxtics ytics lc rgb '#d8d8d8'\nset key below\n", fp);
	fputs("set xzeroaxis lt -1 lw 1\n", fp);
	for (k = 0; k < 2; k++) {
		const char *col = k ? "var_col" : "base_col";
		double f = vs[k]->metrics.notch_freq_hz;
		fprintf(fp, "set arrow %d from %s, graph 0 to %s, graph 1 nohead dt %d lw 1.5 lc rgb %s\n",
		        k + 1, gp_n(f).s, gp_n(f).s, k ? 4 : 2, col);
		char at[64];
		snprintf(buf, sizeof buf, "%s notch %.3g Hz", k ? "variant" : "baseline", f);
		snprintf(at, sizeof at, "%s, graph %s", gp_n(f).s, k ? "0.90" : "0.96");
		gp_label_at(fp, k + 1, buf, at, axis_pos(f, d->points[0].freq_hz,
		            d->points[d->npoints - 1].freq_hz), 0, col, "");
	}
	fputs("plot 'delta.dat' using 1:2 with linespoints lw 2 pt 9 ps 1 lc rgb '#000000' title ", fp);
	snprintf(l1, sizeof l1, "%s - %s", r->variant.name, r->baseline.name);
	gp_put_string(fp, l1);
	fputc('\n', fp);
	gp_epilogue(fp);
	ex_close(x, fp, "delta.gp");
}

/* The four panels of trace.gp, top to bottom: what each shows of trace.dat. */
static const struct { const char *ylabel, *using; } trace_panel[4] = {
	{ "steer (road wheel), deg", "1:($2*180/pi)" },
	{ "y_zmp, m (left +)", "1:3" },
	{ "roll angle, deg", "1:($4*180/pi)" },
	{ "lateral acceleration, m/s^2", "1:5" },
};

/* set multiplot ... title: the frequency, who, and how close to wheel lift */
static void
trace_title(FILE *fp, const zmp_results *r, const zmp_trace *bt, const zmp_trace *vt)
{
	char head[64], l1[1400], l2[700];

	snprintf(head, sizeof head, "Time histories at %.4g Hz", bt->freq_hz);
	vehicles_line(l1, sizeof l1, r);
	snprintf(l2, sizeof l2, "steer amplitude %.3g deg; shaded: %s correlation window; "
	         "max |y_zmp| there %.3g m = %.0f %% of T/2",
	         r->baseline.test.steer_amplitude / ZMP_DEG,
	         vt && (vt->t_start != bt->t_start || vt->t_end != bt->t_end) ? "the baseline's"
	                                                                        : "the",
	         ex_trace_peak(bt),
	         100 * ex_trace_peak(bt) / bt->half_track);
	if (vt) {
		size_t n = strlen(l2);
		snprintf(l2 + n, sizeof l2 - n, " (variant %.3g m = %.0f %%)", ex_trace_peak(vt),
		         100 * ex_trace_peak(vt) / vt->half_track);
	}
	/* fixed margins: the four panels line up whatever their keys */
	gp_title(fp, "set multiplot layout 4,1 margins 0.09,0.97,0.06,0.88 spacing 0,0.045 title",
	         head, l1, l2);
}

/* Panel K's key and y range: the vehicles' key once, above the panels; the
 * wheel-lift key in the y_zmp panel, with room above +-T/2 for it and all
 * of the signal. */
static void
trace_panel_setup(FILE *fp, int k, const zmp_trace *bt, const zmp_trace *vt)
{
	if (k == 0)
		fputs("set key at screen 0.5,0.915 center top horizontal\n", fp);
	else if (k == 1) {
		double ym = 1.35 * bt->half_track;
		int i;
		for (i = 0; i < bt->n; i++)
			ym = fmax(ym, 1.1 * fabs(bt->y_zmp[i]));
		for (i = 0; vt && i < vt->n; i++)
			ym = fmax(ym, 1.1 * fabs(vt->y_zmp[i]));
		fprintf(fp, "set key inside right top opaque box\nset yrange [%s:%s]\n",
		        gp_n(-ym).s, gp_n(ym).s);
	} else if (k == 2) {
		fputs("unset key\nset autoscale y\n", fp);
	}
	else
		fputs("unset key\n", fp);
}

/* Panel K's plot command: the baseline, the variant, and in the y_zmp panel
 * the wheel-lift lines |y_zmp| = T/2. */
static void
trace_panel_plot(FILE *fp, int k, const zmp_results *r, const zmp_trace *bt,
                 const zmp_trace *vt)
{
	fprintf(fp, "plot 'trace.dat' index 0 using %s with lines lw 2 lc rgb base_col ",
	        trace_panel[k].using);
	if (k == 0) {
		fputs("title ", fp);
		gp_put_string(fp, r->baseline.name);
	} else {
		fputs("notitle", fp);
	}
	if (vt) {
		fprintf(fp, ", \\\n     'trace.dat' index 1 using %s with lines lw 2 dt 2 lc rgb var_col ",
		        trace_panel[k].using);
		if (k == 0) {
			fputs("title ", fp);
			gp_put_string(fp, r->variant.name);
		} else {
			fputs("notitle", fp);
		}
	}
	if (k == 1) {
		fputs(", \\\n     half_track with lines lw 1.5 dt 4 lc rgb '#000000' title "
		      "'wheel lift, +-T/2', \\\n     -half_track with lines lw 1.5 dt 4 lc rgb "
		      "'#000000' notitle", fp);
		if (vt && vt->half_track != bt->half_track)
			fputs(", \\\n     var_half_track with lines lw 1 dt 4 lc rgb var_col title "
			      "'variant +-T/2', \\\n     -var_half_track with lines lw 1 dt 4 lc rgb "
			      "var_col notitle", fp);
	}
	fputc('\n', fp);
}

void
ex_write_trace_plot(ex *x)
{
	const zmp_results *r = x->r;
	const zmp_trace *bt = x->bt, *vt = x->vt;
	FILE *fp = ex_open(x, "trace.gp");
	int k;

	if (fp == NULL)
		return;
	gp_preamble(fp, "trace", "time histories at one frequency", "trace.dat (index 0 baseline,"
	            " index 1 variant)", 1000, 1100);
	trace_title(fp, r, bt, vt);
	fprintf(fp, "set object 1 rectangle from %s, graph 0 to %s, graph 1 behind "
	        "fillcolor rgb '#ebebeb' fillstyle solid 1.0 noborder\n", gp_n(bt->t_start).s,
	        gp_n(bt->t_end).s);
	fputs("set grid xtics ytics lc rgb '#d8d8d8'\n", fp);
	fprintf(fp, "half_track = %s\n", gp_n(bt->half_track).s);
	if (vt)
		fprintf(fp, "var_half_track = %s\n", gp_n(vt->half_track).s);
	for (k = 0; k < 4; k++) {
		trace_panel_setup(fp, k, bt, vt);
		fprintf(fp, "set ylabel '%s'\n", trace_panel[k].ylabel);
		fprintf(fp, "%s\n", k == 3 ? "set xlabel 'time from the trim, s'" : "unset xlabel");
		trace_panel_plot(fp, k, r, bt, vt);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "trace.gp");
}

/* ---- manoeuvre.gp (doc/output.md §7) -------------------------------------- */

/* The panels of manoeuvre.gp: columns of manoeuvre.dat (report_man_cols,
 * counted from 1) and their labels. */
static const int man_panel_col[3] = { 2, 3, 6 };   /* steer_deg, y_zmp_m, roll_deg */

void
ex_write_manoeuvre_plot(ex *x)
{
	const zmp_results *r = x->r;
	const zmp_manoeuvre_set *s = r->manoeuvre;
	FILE *fp = ex_open(x, "manoeuvre.gp");
	char head[256], l1[1400], l2[512];
	double ym;
	int k, i, v, nv = s->nvehicles;

	if (fp == NULL)
		return;
	gp_preamble(fp, "manoeuvre", "a steer manoeuvre's time histories",
	            "manoeuvre.dat (index 0 baseline, index 1 variant)", 1000, 1000);
	snprintf(head, sizeof head, "%s at %.4g mph: delta_03g %.3g deg, peak steer %.3g deg",
	         zmp_manoeuvre_words[s->m[0].kind], s->m[0].speed / 0.44704,
	         s->m[0].delta_03g * 180 / M_PI, s->m[0].amplitude * 180 / M_PI);
	vehicles_line(l1, sizeof l1, r);
	snprintf(l2, sizeof l2, "vertical lines: first wheel lift (either criterion)%s",
	         s->m[0].linear_tyres ? "; linear tyres never saturate: lift results are an "
	                                "upper bound on severity" : "");
	gp_title(fp, "set multiplot layout 3,1 margins 0.09,0.97,0.07,0.87 spacing 0,0.05 title",
	         head, l1, l2);
	fputs("set grid xtics ytics lc rgb '#d8d8d8'\n", fp);
	fprintf(fp, "half_track = %s\n", gp_n(s->m[0].half_track).s);
	for (v = 0; v < nv; v++)
		if (s->m[v].lift.by != ZMP_LIFT_NONE)
			fprintf(fp, "set arrow %d from %s, graph 0 to %s, graph 1 nohead lw 1.5 dt 3 "
			        "lc rgb %s\n", v + 1, gp_n(s->m[v].lift.time_s).s,
			        gp_n(s->m[v].lift.time_s).s, v ? "var_col" : "base_col");
	ym = 1.35 * s->m[0].half_track;
	for (v = 0; v < nv; v++)
		for (i = 0; i < s->m[v].n; i++)
			ym = fmax(ym, 1.1 * fabs(s->m[v].h[ZMP_MH_YZMP][i]));
	for (k = 0; k < 3; k++) {
		int c = man_panel_col[k];
		if (k == 0)
			fputs("set key at screen 0.5,0.905 center top horizontal\n", fp);
		else if (k == 1)
			fprintf(fp, "set key inside right top opaque box\nset yrange [%s:%s]\n",
			        gp_n(-ym).s, gp_n(ym).s);
		else
			fputs("unset key\nset autoscale y\n", fp);
		fprintf(fp, "set ylabel '%s'\n", report_man_cols[c - 1].label);
		fprintf(fp, "%s\n", k == 2 ? "set xlabel 'time from the start, s'" : "unset xlabel");
		fprintf(fp, "plot 'manoeuvre.dat' index 0 using 1:%d with lines lw 2 lc rgb base_col ",
		        c);
		if (k == 0) {
			fputs("title ", fp);
			gp_put_string(fp, r->baseline.name);
		} else {
			fputs("notitle", fp);
		}
		if (nv > 1) {
			fprintf(fp, ", \\\n     'manoeuvre.dat' index 1 using 1:%d with lines lw 2 dt 2 "
			        "lc rgb var_col ", c);
			if (k == 0) {
				fputs("title ", fp);
				gp_put_string(fp, r->variant.name);
			} else {
				fputs("notitle", fp);
			}
		}
		if (k == 1)
			fputs(", \\\n     half_track with lines lw 1.5 dt 4 lc rgb '#000000' title "
			      "'wheel lift, +-T/2', \\\n     -half_track with lines lw 1.5 dt 4 lc rgb "
			      "'#000000' notitle", fp);
		fputc('\n', fp);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "manoeuvre.gp");
}
