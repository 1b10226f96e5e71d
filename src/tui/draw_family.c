/* draw_family.c - curves composed over a plot render, and the amplitude
 * views (doc/designer.md §2): 'a' cycles the Bode plots, the family view
 * (the baseline at each steer amplitude, gain and phase, one colour and
 * in ASCII one digit a curve) and the critical-steer view (the steer that
 * lifts a wheel, against frequency, by both criteria, baseline and
 * variant).  What they draw is ampjob.c's; this file only reads it.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis.h"
#include "tui/ampjob.h"
#include "tui/draw_int.h"
#include "tui/plot.h"

void
draw_composite(const tui *t, plot_spec *spec, const plot_series *extra, int nextra,
               const uint8_t *style, const char *ascii, int y0, int x0, int w, int h)
{
	if (w < PLOT_YLABEL_W + 4 || h < 4)
		return;
	/* one y range for all, so every render has the same axes */
	if (!(spec->ymin < spec->ymax)) {
		double lo = INFINITY, hi = -INFINITY, a, b;
		plot_spec all = *spec;
		if (plot_data_range(spec, &a, &b) == 0) {
			lo = a;
			hi = b;
		}
		for (int k = 0; k < nextra; k++) {
			all.nseries = 1;
			all.series[0] = extra[k];
			if (plot_data_range(&all, &a, &b) == 0) {
				lo = fmin(lo, a);
				hi = fmax(hi, b);
			}
		}
		if (lo <= hi) {
			spec->ymin = lo;
			spec->ymax = hi;
			if (!(lo < hi)) {   /* flat: give it a height */
				spec->ymin = lo - 1;
				spec->ymax = hi + 1;
			}
			plot_nice_range(&spec->ymin, &spec->ymax, 4, spec->degrees);
		}
	}
	size_t n = (size_t)w * (size_t)h;
	plot_cell *cells = malloc(n * sizeof *cells), *tmp = malloc(n * sizeof *tmp);
	if (cells == NULL || tmp == NULL) {
		free(cells);
		free(tmp);
		return;
	}
	plot_render(spec, cells, w, h);
	for (int k = 0; k < nextra; k++) {
		plot_spec one = *spec;
		one.nseries = 1;
		one.series[0] = extra[k];
		one.nmarks = one.nhlines = one.nvlines = 0;
		plot_render(&one, tmp, w, h);
		for (size_t i = 0; i < n; i++) {
			uint8_t st = cells[i].style;
			int free_cell = st == PLOT_S_NONE || st == PLOT_S_AXIS || st == PLOT_S_CURSOR ||
			                st == PLOT_S_LIMIT || st == PLOT_S_MARK0 || st == PLOT_S_MARK1;
			if (tmp[i].style != PLOT_S_SERIES0 || !free_cell)
				continue;
			/* the axis row and the labels are the same in both renders */
			cells[i].ch = spec->ascii ? (uint32_t)(unsigned char)ascii[k] : tmp[i].ch;
			cells[i].style = style[k];
		}
	}
	blit(t, cells, y0, x0, w, h);
	free(cells);
	free(tmp);
}

/* ---- the amplitude views ------------------------------------------------ */

/* Curve K's look: the first two as the baseline and variant curves, then
 * the extra colours; in ASCII a digit or letter per curve. */
static uint8_t
fam_style(int k)
{
	if (k == 0)
		return PLOT_S_SERIES0;
	if (k == 1)
		return PLOT_S_SERIES1;
	return (uint8_t)(PLOT_S_EXTRA0 + (k - 2) % PLOT_NEXTRA);
}

static int
fam_pair(int k)
{
	return k == 0 ? PAIR_BASE : k == 1 ? PAIR_VAR : PAIR_EXTRA0 + (k - 2) % PLOT_NEXTRA;
}

static char
fam_glyph(int k)
{
	return "123456789abcdefghijklmnopqrstuvwxyz"[k % 35];
}

/* What the job is doing, or why there is nothing: one line. */
static void
status_line(const tui *t, int kind, int y, int x0, int w, const char *title)
{
	amp_status st;
	char line[ZMP_ERR_MAX + 200];
	ampjob_status(t, kind, &st);
	int used = put_str(t, y, x0 + 1, w - 1, title, A_BOLD);
	if (st.error[0])
		snprintf(line, sizeof line, "  %s", st.error);
	else if (st.running)
		snprintf(line, sizeof line, "  computing: %d of %d points%s", st.done, st.total,
		         st.current ? "" : " (shown: the last parameters')");
	else if (!st.current)
		snprintf(line, sizeof line, "  waiting to start");
	else
		snprintf(line, sizeof line, "  (a: next view)");
	put_str(t, y, x0 + 1 + used, w - 1 - used, line,
	        st.error[0] ? (attr_t)(A_BOLD | pair_attr(t, PAIR_ERR)) : (attr_t)A_DIM);
}

/* One of the family's plots: gain (PHASE 0) or phase of every amplitude. */
static void
family_plot(const tui *t, const zmp_vehicle_result *fam, int n, int phase, int y0, int x0,
            int h, int w)
{
	plot_series ser[ZMP_MAX_AMPLITUDES];
	uint8_t sty[ZMP_MAX_AMPLITUDES];
	char asc[ZMP_MAX_AMPLITUDES];
	double *buf[ZMP_MAX_AMPLITUDES][2];
	int m = 0;
	double lo = INFINITY, hi = -INFINITY;

	put_str(t, y0, x0 + 1, w - 1, phase ? "phase deg" : "gain dB re 1 m/rad", A_BOLD);
	for (int k = 0; k < n && m < ZMP_MAX_AMPLITUDES; k++) {
		const zmp_vehicle_result *r = &fam[k];
		buf[m][0] = malloc((size_t)r->npoints * sizeof(double));
		buf[m][1] = malloc((size_t)r->npoints * sizeof(double));
		if (r->npoints == 0 || !buf[m][0] || !buf[m][1]) {
			free(buf[m][0]);
			free(buf[m][1]);
			continue;
		}
		for (int i = 0; i < r->npoints; i++) {
			const zmp_point *p = &r->points[i];
			buf[m][0][i] = p->freq_hz;
			/* a spun, unsettled or failed point is a gap, not a value */
			buf[m][1][i] = results_point_included(p) && p->state != ZMP_PT_FAILED
			             ? (phase ? p->phase_deg : p->gain_db) : NAN;
		}
		lo = fmin(lo, buf[m][0][0]);
		hi = fmax(hi, buf[m][0][r->npoints - 1]);
		ser[m] = (plot_series){ buf[m][0], buf[m][1], r->npoints };
		sty[m] = fam_style(k);
		asc[m] = fam_glyph(k);
		m++;
	}
	if (m > 0) {
		plot_spec spec;
		memset(&spec, 0, sizeof spec);
		spec.ymin = spec.ymax = NAN;
		spec.ascii = t->ascii;
		spec.xmin = lo;
		spec.xmax = hi > lo ? hi : lo * 10;
		spec.degrees = phase;
		spec.cursor_x = tui_cursor_freq(t);
		spec.nseries = 1;
		spec.series[0] = ser[0];
		draw_composite(t, &spec, ser + 1, m - 1, sty + 1, asc + 1, y0 + 1, x0, w, h - 1);
	}
	for (int k = 0; k < m; k++) {
		free(buf[k][0]);
		free(buf[k][1]);
	}
}

static void
draw_family_view(const tui *t, int y0, int x0, int h, int w)
{
	int n = 0;
	const double *deg = NULL;
	const zmp_vehicle_result *fam = ampjob_family(t, &n, &deg);
	char line[512];

	status_line(t, AMP_VIEW_FAMILY, y0, x0, w, "amplitude family (baseline)");
	if (fam == NULL || n == 0) {
		put_str(t, y0 + 2, x0 + 2, w - 2, "(no family yet)", A_DIM);
		return;
	}
	/* the legend: each steer in its curve's colour (and glyph) */
	int x = x0 + 1;
	x += put_str(t, y0 + 1, x, w - 1, "steer:", A_DIM);
	for (int k = 0; k < n && x < x0 + w - 8; k++) {
		if (t->ascii)
			snprintf(line, sizeof line, " %c=%.3g deg", fam_glyph(k), deg[k]);
		else
			snprintf(line, sizeof line, " %.3g deg", deg[k]);
		x += put_str(t, y0 + 1, x, x0 + w - x, line, A_BOLD | pair_attr(t, fam_pair(k)));
	}
	int ph = h - 3, h1 = ph / 2;
	family_plot(t, fam, n, 0, y0 + 2, x0, h1, w);
	family_plot(t, fam, n, 1, y0 + 2 + h1, x0, ph - h1, w);
	/* the readout at the cursor: each amplitude's gain there */
	double f = tui_cursor_freq(t);
	int i = results_nearest_point(&fam[0], f), used;
	if (i < 0)
		return;
	used = snprintf(line, sizeof line, "%s %.3g Hz:", t->ascii ? "@" : "\xe2\x96\xb8",
	                fam[0].points[i].freq_hz);
	for (int k = 0; k < n && used > 0 && (size_t)used < sizeof line; k++) {
		const zmp_point *p = i < fam[k].npoints ? &fam[k].points[i] : NULL;
		if (p == NULL)
			continue;
		if (!results_point_included(p))
			used += snprintf(line + used, sizeof line - (size_t)used, "  %.3g deg %s",
			                 deg[k], p->spun ? "spun" : "unsettled");
		else
			used += snprintf(line + used, sizeof line - (size_t)used, "  %.3g deg %.2f dB",
			                 deg[k], p->gain_db);
	}
	put_str(t, y0 + h - 1, x0 + 1, w - 1, line, A_NORMAL);
}

/* ---- the critical-steer view ----------------------------------------------- */

/* "no lift below 30 deg at 1.17-3 Hz", "load: spins from 2.91 deg at
 * 0.1-0.58 Hz": the frequencies where criterion LOAD has no value, by why. */
static int
gaps_text(const zmp_vehicle_result *r, int load, char *buf, size_t len)
{
	int used = 0, i = 0, n = r->npoints;
	double lim = r->test.steer_limit / ZMP_DEG;
	buf[0] = '\0';
	while (i < n) {
		const zmp_point *p = &r->points[i];
		double v = load ? p->crit_load_deg : p->crit_zmp_deg;
		double sp = load ? p->crit_load_spin_deg : p->crit_zmp_spin_deg;
		if (!isnan(v)) {
			i++;
			continue;
		}
		int spin = !isnan(sp), j = i;
		while (j + 1 < n) {
			const zmp_point *q = &r->points[j + 1];
			double v2 = load ? q->crit_load_deg : q->crit_zmp_deg;
			double s2 = load ? q->crit_load_spin_deg : q->crit_zmp_spin_deg;
			if (!isnan(v2) || (!isnan(s2)) != spin)
				break;
			j++;
		}
		int w = spin ? snprintf(buf + used, len - (size_t)used,
		                        "%sspins from %.3g deg at %.3g-%.3g Hz", used ? "; " : "", sp,
		                        r->points[i].freq_hz, r->points[j].freq_hz)
		             : snprintf(buf + used, len - (size_t)used,
		                        "%sno lift below %.3g deg at %.3g-%.3g Hz", used ? "; " : "",
		                        lim, r->points[i].freq_hz, r->points[j].freq_hz);
		if (w < 0 || (size_t)(used + w) >= len)
			break;
		used += w;
		i = j + 1;
	}
	return used;
}

/* A criterion's value at point P as text: "2.81 deg", "no lift below 30
 * deg" (the spin is said apart, crit_readout). */
static void
crit_value(const zmp_vehicle_result *r, const zmp_point *p, int load, char *buf, size_t len)
{
	double v = load ? p->crit_load_deg : p->crit_zmp_deg;
	if (!isnan(v))
		snprintf(buf, len, "%.3g deg", v);
	else
		snprintf(buf, len, "no lift below %.3g deg", r->test.steer_limit / ZMP_DEG);
}

/* "spins from 2.91 deg at 0.1-0.734 Hz": the smallest scan amplitude whose
 * run spun, over the frequencies where one did (0: none did). */
static int
spin_text(const zmp_vehicle_result *r, char *buf, size_t len)
{
	double lo = INFINITY, f0 = NAN, f1 = NAN;
	for (int i = 0; i < r->npoints; i++) {
		double sp = r->points[i].crit_spin_deg;
		if (isnan(sp))
			continue;
		lo = fmin(lo, sp);
		if (isnan(f0))
			f0 = r->points[i].freq_hz;
		f1 = r->points[i].freq_hz;
	}
	buf[0] = '\0';
	if (isnan(f0))
		return 0;
	return snprintf(buf, len, "runs spin from %.3g deg (the spin curve) at %.3g-%.3g Hz",
	                lo, f0, f1);
}

/* The critical-steer view's legend row: glyph and colour per curve. */
static void
crit_legend(const tui *t, int y, int x0, int w, int has_var)
{
	char line[128];
	snprintf(line, sizeof line, "%s ZMP at T/2", t->ascii ? "*" : "\xe2\xa0\x92");
	int x = x0 + 1 + put_str(t, y, x0 + 1, w - 1, line, pair_attr(t, PAIR_BASE));
	snprintf(line, sizeof line, "  %s wheel load 0 (baseline)", t->ascii ? "l" : "\xe2\xa0\x92");
	x += put_str(t, y, x, x0 + w - x, line, A_BOLD | pair_attr(t, PAIR_EXTRA0));
	snprintf(line, sizeof line, "  %s spins", t->ascii ? "s" : "\xe2\xa0\x92");
	x += put_str(t, y, x, x0 + w - x, line, A_BOLD | pair_attr(t, PAIR_EXTRA0 + 2));
	if (has_var) {
		snprintf(line, sizeof line, "  %s ZMP", t->ascii ? "o" : "\xe2\xa0\x92");
		x += put_str(t, y, x, x0 + w - x, line, A_BOLD | pair_attr(t, PAIR_VAR));
		snprintf(line, sizeof line, "  %s load", t->ascii ? "L" : "\xe2\xa0\x92");
		x += put_str(t, y, x, x0 + w - x, line, A_BOLD | pair_attr(t, PAIR_EXTRA0 + 1));
		snprintf(line, sizeof line, "  %s spins (variant)", t->ascii ? "S" : "\xe2\xa0\x92");
		put_str(t, y, x, x0 + w - x, line, A_BOLD | pair_attr(t, PAIR_EXTRA0 + 3));
	}
}

/* The cursor's frequency: both criteria of both vehicles, on row Y. */
static void
crit_readout(const tui *t, const zmp_vehicle_result *const *r, int y, int x0, int w)
{
	char line[1024];
	double f = tui_cursor_freq(t);
	int used = 0;
	line[0] = '\0';
	for (int v = 0; v < 2; v++) {
		int i = results_nearest_point(r[v], f);
		char a[64], b[64];
		if (i < 0)
			continue;
		char c[64] = "";
		crit_value(r[v], &r[v]->points[i], 0, a, sizeof a);
		crit_value(r[v], &r[v]->points[i], 1, b, sizeof b);
		if (!isnan(r[v]->points[i].crit_spin_deg))
			snprintf(c, sizeof c, ", spins from %.3g deg", r[v]->points[i].crit_spin_deg);
		int n = snprintf(line + used, sizeof line - (size_t)used, "%s%s %.3g Hz: ZMP %s, load %s%s",
		                 v ? "  |  " : (t->ascii ? "@ " : "\xe2\x96\xb8 "),
		                 v ? "var" : "base", r[v]->points[i].freq_hz, a, b, c);
		if (n < 0 || (size_t)(used + n) >= sizeof line)
			break;
		used += n;
	}
	put_str(t, y, x0 + 1, w - 1, line, A_NORMAL);
}

static void
draw_critical_view(const tui *t, int y0, int x0, int h, int w)
{
	static const char *const who[2] = { "baseline", "variant" };
	const zmp_vehicle_result *r[2] = { ampjob_critical(t, SES_BASE), ampjob_critical(t, SES_VAR) };
	/* baseline ZMP, variant ZMP (the render's two), then the load
	 * criterion, then the smallest scan amplitude that spun */
	enum { NS = 6 };
	const uint8_t sty[NS - 1] = { PLOT_S_SERIES1, PLOT_S_EXTRA0, PLOT_S_EXTRA1,
	                              PLOT_S_EXTRA2, PLOT_S_EXTRA3 };
	const char asc[NS - 1] = { 'o', 'l', 'L', 's', 'S' };
	plot_series ser[NS];
	double *buf[NS][2] = { { NULL, NULL } };
	int have[NS] = { 0 }, nrows = 0;
	char spins[2][160];
	double lo = INFINITY, hi = -INFINITY, lim = 0;
	char line[1024];

	status_line(t, AMP_VIEW_CRITICAL, y0, x0, w, "critical steer (deg to lift a wheel)");
	if (r[0] == NULL) {
		put_str(t, y0 + 2, x0 + 2, w - 2, "(no critical steer yet)", A_DIM);
		return;
	}
	crit_legend(t, y0 + 1, x0, w, r[1] != NULL);
	/* series: 0 base ZMP, 1 var ZMP, 2 base load, 3 var load, 4 base
	 * spin, 5 var spin */
	for (int s = 0; s < NS; s++) {
		const zmp_vehicle_result *v = r[s % 2];
		if (v == NULL || v->npoints == 0)
			continue;
		buf[s][0] = malloc((size_t)v->npoints * sizeof(double));
		buf[s][1] = malloc((size_t)v->npoints * sizeof(double));
		if (!buf[s][0] || !buf[s][1])
			continue;
		for (int i = 0; i < v->npoints; i++) {
			buf[s][0][i] = v->points[i].freq_hz;
			buf[s][1][i] = s < 2 ? v->points[i].crit_zmp_deg
			               : s < 4 ? v->points[i].crit_load_deg : v->points[i].crit_spin_deg;
		}
		lo = fmin(lo, buf[s][0][0]);
		hi = fmax(hi, buf[s][0][v->npoints - 1]);
		lim = fmax(lim, v->test.steer_limit / ZMP_DEG);
		ser[s] = (plot_series){ buf[s][0], buf[s][1], v->npoints };
		have[s] = 1;
	}
	/* below the plot: each vehicle's gaps, said in words, then the cursor */
	char gaps[4][512];
	for (int s = 0; s < 4; s++) {
		gaps[s][0] = '\0';
		if (have[s] && gaps_text(r[s % 2], s >= 2, gaps[s], sizeof gaps[s]) > 0)
			nrows++;
	}
	for (int v = 0; v < 2; v++) {
		spins[v][0] = '\0';
		if (have[v] && spin_text(r[v], spins[v], sizeof spins[v]) > 0)
			nrows++;
	}
	int ph = h - 2 - nrows - 1;
	if (ph >= 4 && have[0]) {
		plot_spec spec;
		plot_series extra[NS - 1];
		uint8_t xs[NS - 1];
		char xa[NS - 1];
		int ne = 0;
		memset(&spec, 0, sizeof spec);
		spec.ascii = t->ascii;
		spec.xmin = lo;
		spec.xmax = hi > lo ? hi : lo * 10;
		spec.ymin = 0;           /* 0 .. steer_limit: where the scan looks */
		spec.ymax = lim > 0 ? lim : 30;
		spec.cursor_x = tui_cursor_freq(t);
		spec.nseries = 1;
		spec.series[0] = ser[0];
		for (int s = 1; s < NS; s++)
			if (have[s]) {
				extra[ne] = ser[s];
				xs[ne] = sty[s - 1];
				xa[ne] = asc[s - 1];
				ne++;
			}
		draw_composite(t, &spec, extra, ne, xs, xa, y0 + 2, x0, w, ph);
	}
	int y = y0 + 2 + (ph > 0 ? ph : 0);
	for (int s = 0; s < 4; s++)
		if (gaps[s][0]) {
			snprintf(line, sizeof line, "%s, %s: %.500s", who[s % 2], s < 2 ? "ZMP" : "load",
			         gaps[s]);
			put_str(t, y++, x0 + 1, w - 1, line, A_DIM);
		}
	for (int v = 0; v < 2; v++)
		if (spins[v][0]) {
			snprintf(line, sizeof line, "%s: %s", who[v], spins[v]);
			put_str(t, y++, x0 + 1, w - 1, line, A_DIM);
		}
	crit_readout(t, r, y0 + h - 1, x0, w);
	for (int s = 0; s < NS; s++) {
		free(buf[s][0]);
		free(buf[s][1]);
	}
}

void
draw_amp_view(const tui *t, int y0, int x0, int h, int w)
{
	if (t->amp_view == AMP_VIEW_FAMILY)
		draw_family_view(t, y0, x0, h, w);
	else
		draw_critical_view(t, y0, x0, h, w);
}
