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

#include "core/analysis/analysis.h"
#include "tui/ampjob.h"
#include "tui/draw_int.h"
#include "tui/plot.h"

void
draw_composite(const tui *t, plot_spec *spec, const plot_series *extra, int nextra,
               const uint8_t *style, const char *ascii, int y0, int x0, int w, int h)
{
	draw_composite_glyphs(t, spec, extra, nextra, style, ascii, NULL, 0, y0, x0, w, h);
}

void
draw_composite_glyphs(const tui *t, plot_spec *spec, const plot_series *extra, int nextra,
                      const uint8_t *style, const char *ascii, const uint32_t *glyph,
                      int share_cells, int y0, int x0, int w, int h)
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
			/* a peak or notch marker of the plot's own stays (doc/designer.md §1) */
			int marker = (st == PLOT_S_MARK0 || st == PLOT_S_MARK1) && cells[i].ch != ' ';
			int free_cell = (st == PLOT_S_NONE || st == PLOT_S_AXIS || st == PLOT_S_CURSOR ||
			                 st == PLOT_S_LIMIT || st == PLOT_S_MARK0 || st == PLOT_S_MARK1)
			                && !(marker && spec->nmarks > 0);
			/* curves drawn as glyphs (the y_cop overlay) share the plot's
			 * own curves' cells: curve k takes every fourth column from
			 * 2k, so one lying on another still shows, and the plot's own
			 * keep every other column */
			int curve = st == PLOT_S_SERIES0 || st == PLOT_S_SERIES1 || st == PLOT_S_BOTH;
			int share = share_cells && curve && (int)(i % (size_t)w) % 4 == 2 * (k % 2);
			if (tmp[i].style != PLOT_S_SERIES0 || !(free_cell || share))
				continue;
			/* the axis row and the labels are the same in both renders */
			cells[i].ch = spec->ascii ? (uint32_t)(unsigned char)ascii[k]
			            : glyph ? glyph[k] : tmp[i].ch;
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
	/* the long form, else a short one: the progress's numbers never cut
	 * (80 columns); the title gives way to its first words */
	for (int pass = 0; pass < 3; pass++) {
		if (st.error[0])
			snprintf(line, sizeof line, "  %s", st.error);
		else if (st.running && pass < 2)
			snprintf(line, sizeof line, "  computing: %d of %d points%s", st.done, st.total,
			         st.current || pass == 1 ? "" : " (shown: the last parameters')");
		else if (st.running)
			snprintf(line, sizeof line, "  %d/%d points", st.done, st.total);
		else if (!st.current)
			snprintf(line, sizeof line, "  waiting to start");
		else
			snprintf(line, sizeof line, pass == 0 ? "  (a: next view)" : "  (a: next)");
		if ((int)(strlen(title) + strlen(line)) <= w - 2)
			break;
	}
	char tshort[128];
	snprintf(tshort, sizeof tshort, "%s", title);
	if ((int)(strlen(tshort) + strlen(line)) > w - 2) {
		char *paren = strchr(tshort, '(');
		if (paren && paren > tshort)
			paren[-1] = '\0';   /* "critical steer (deg to lift a wheel)" -> "critical steer" */
	}
	int used = put_str(t, y, x0 + 1, w - 1, tshort, A_BOLD);
	if (st.error[0])   /* a message: wrapped would take the plot's rows; the title row has it */
		put_str(t, y, x0 + 1 + used, w - 1 - used, line, A_BOLD | pair_attr(t, PAIR_ERR));
	else
		put_str(t, y, x0 + 1 + used, w - 1 - used, line, A_DIM);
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
		/* without colour (NO_COLOR) the curves after the first are their
		 * digits, as in ASCII: colour is never the only difference */
		uint32_t gl[64];
		for (int k = 1; k < m && k < 64; k++)
			gl[k - 1] = (uint32_t)(unsigned char)asc[k];
		draw_composite_glyphs(t, &spec, ser + 1, m - 1, sty + 1, asc + 1,
		                      t->color || t->ascii ? NULL : gl, 0, y0 + 1, x0, w, h - 1);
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
	/* the legend: each steer in its curve's colour (and glyph); short
	 * ("deg: 1 2 4 8") where the long one does not fit, never cut */
	int glyphs = t->ascii || !t->color;   /* the curves told apart by glyph */
	int longw = 6;
	for (int k = 0; k < n; k++)
		longw += glyphs ? snprintf(line, sizeof line, " %c=%.3g deg", fam_glyph(k), deg[k])
		                : snprintf(line, sizeof line, " %.3g deg", deg[k]);
	int shortl = longw > w - 2;
	int x = x0 + 1, ly = y0 + 1;
	x += put_str(t, ly, x, w - 1, shortl ? "deg:" : "steer:", A_DIM);
	for (int k = 0; k < n; k++) {
		if (glyphs && k == 0)   /* the first curve is the plot's own: '*' or a line */
			snprintf(line, sizeof line, shortl ? " %s=%.3g" : " %s=%.3g deg",
			         t->ascii ? "*" : "\xe2\xa0\x92", deg[k]);
		else if (glyphs)
			snprintf(line, sizeof line, shortl ? " %c=%.3g" : " %c=%.3g deg", fam_glyph(k),
			         deg[k]);
		else
			snprintf(line, sizeof line, shortl ? " %.3g" : " %.3g deg", deg[k]);
		if (x + (int)strlen(line) > x0 + w - 1)
			break;   /* more steers than fit a row: the readout names them all */
		x += put_str(t, ly, x, x0 + w - x, line, A_BOLD | pair_attr(t, fam_pair(k)));
	}
	/* the readout at the cursor: each amplitude's gain there, wrapped to as
	 * many rows as it takes (80 columns: two) */
	double f = tui_cursor_freq(t);
	int i = results_nearest_point(&fam[0], f), used, nr = 0;
	line[0] = '\0';
	if (i >= 0) {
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
				used += snprintf(line + used, sizeof line - (size_t)used,
				                 "  %.3g deg %.2f dB", deg[k], p->gain_db);
		}
		nr = draw_wrap_rows(line, w - 2);
	}
	int ph = h - 2 - (nr > 0 ? nr : 1), h1 = ph / 2;
	family_plot(t, fam, n, 0, y0 + 2, x0, h1, w);
	family_plot(t, fam, n, 1, y0 + 2 + h1, x0, ph - h1, w);
	if (nr > 0)
		draw_wrap(t, y0 + h - nr, x0 + 1, w - 2, nr, line, A_NORMAL);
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

/* "runs spin from 2.91 deg (the spin curve) at 0.1-0.734 Hz": the smallest
 * scan amplitude whose run spun, over the frequencies where one did (0:
 * none did). */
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

/* The critical-steer view's legend: glyph and colour per curve, a segment
 * at a time, onto a second row when the first is full (80 columns); Y < 0
 * only counts.  Returns the rows it takes. */
static int
crit_legend(const tui *t, int y, int x0, int w, int has_var)
{
	char seg[6][64];
	/* baseline ZMP, baseline load, baseline spin, variant ZMP, load, spin */
	const int pair[6] = { PAIR_BASE, PAIR_EXTRA0, PAIR_EXTRA0 + 2, PAIR_VAR, PAIR_EXTRA0 + 1,
	                      PAIR_EXTRA0 + 3 };
	const attr_t bold[6] = { 0, A_BOLD, A_BOLD, A_BOLD, A_BOLD, A_BOLD };
	const char *g = "\xe2\xa0\x92";
	int gl = t->ascii || !t->color;   /* no colour: the curves' letters */
	snprintf(seg[0], sizeof seg[0], "%s ZMP at T/2", t->ascii ? "*" : g);
	snprintf(seg[1], sizeof seg[1], "%s wheel load 0", gl ? "l" : g);
	snprintf(seg[2], sizeof seg[2], "%s spins (baseline)", gl ? "s" : g);
	snprintf(seg[3], sizeof seg[3], "%s ZMP", gl ? "o" : g);
	snprintf(seg[4], sizeof seg[4], "%s load", gl ? "L" : g);
	snprintf(seg[5], sizeof seg[5], "%s spins (variant)", gl ? "S" : g);
	if (has_var && 2 + 6 * 2 + 9 + 15 + 18 + 5 + 6 + 17 > w - 2) {
		/* narrow: the short names */
		snprintf(seg[0], sizeof seg[0], "%s ZMP", t->ascii ? "*" : g);
		snprintf(seg[1], sizeof seg[1], "%s load", gl ? "l" : g);
		snprintf(seg[2], sizeof seg[2], "%s spin (base)", gl ? "s" : g);
		snprintf(seg[5], sizeof seg[5], "%s spin (var)", gl ? "S" : g);
	}
	int rows = 1, x = 0, nseg = has_var ? 6 : 3;
	for (int k = 0; k < nseg; k++) {
		int len = (int)strlen(seg[k]) - ((unsigned char)seg[k][0] >= 0x80 ? 2 : 0)
		          + (x > 0 ? 2 : 0);
		if (x > 0 && x + len > w - 2) {
			rows++;
			x = 0;
			len -= 2;
		}
		if (y >= 0)
			put_str(t, y + rows - 1, x0 + 1 + x + (x > 0 ? 2 : 0), w - 1 - x - (x > 0 ? 2 : 0),
			        seg[k], bold[k] | pair_attr(t, pair[k]));
		x += len;
	}
	return rows;
}

/* The cursor's frequency: both criteria of each vehicle, a vehicle a line
 * (wrapped when narrow), from row Y; Y < 0 only counts.  The rows. */
static int
crit_readout(const tui *t, const zmp_vehicle_result *const *r, int y, int x0, int w)
{
	char line[512];
	double f = tui_cursor_freq(t);
	int rows = 0;
	for (int v = 0; v < 2; v++) {
		int i = r[v] ? results_nearest_point(r[v], f) : -1;
		char a[64], b[64];
		if (i < 0)
			continue;
		char c[64] = "";
		crit_value(r[v], &r[v]->points[i], 0, a, sizeof a);
		crit_value(r[v], &r[v]->points[i], 1, b, sizeof b);
		if (!isnan(r[v]->points[i].crit_spin_deg))
			snprintf(c, sizeof c, ", spins from %.3g deg", r[v]->points[i].crit_spin_deg);
		snprintf(line, sizeof line, "%s%s %.3g Hz: ZMP %s, load %s%s",
		         v ? "  " : (t->ascii ? "@ " : "\xe2\x96\xb8 "),
		         v ? "var" : "base", r[v]->points[i].freq_hz, a, b, c);
		if (y >= 0)
			draw_wrap(t, y + rows, x0 + 1, w - 2, 8, line, A_NORMAL);
		rows += draw_wrap_rows(line, w - 2);
	}
	return rows;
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
	char spins[2][200];
	double lo = INFINITY, hi = -INFINITY, lim = 0;

	status_line(t, AMP_VIEW_CRITICAL, y0, x0, w, "critical steer (deg to lift a wheel)");
	if (r[0] == NULL) {
		put_str(t, y0 + 2, x0 + 2, w - 2, "(no critical steer yet)", A_DIM);
		return;
	}
	int nleg = crit_legend(t, y0 + 1, x0, w, r[1] != NULL);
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
	char gaps[4][600], g[4][512];
	for (int s = 0; s < 4; s++) {
		g[s][0] = gaps[s][0] = '\0';
		if (have[s])
			gaps_text(r[s % 2], s >= 2, g[s], sizeof g[s]);
	}
	for (int s = 0; s < 4; s++) {
		if (!g[s][0] || (s >= 2 && strcmp(g[s], g[s - 2]) == 0))
			continue;   /* none, or said with the ZMP's */
		int both = s < 2 && strcmp(g[s], g[s + 2]) == 0;
		snprintf(gaps[s], sizeof gaps[s], "%s, %s: %.500s", who[s % 2],
		         both ? "ZMP and load" : s < 2 ? "ZMP" : "load", g[s]);
		nrows += draw_wrap_rows(gaps[s], w - 2);
	}
	/* where runs spin, a line a vehicle (the spin curve's words) */
	for (int v = 0; v < 2; v++) {
		char sp[160];
		spins[v][0] = '\0';
		if (have[v] && spin_text(r[v], sp, sizeof sp) > 0) {
			snprintf(spins[v], sizeof spins[v], "%s: %s", who[v], sp);
			nrows += draw_wrap_rows(spins[v], w - 2);
		}
	}
	int nread = crit_readout(t, r, -1, x0, w);
	/* the plot keeps 8 rows: the words that do not fit then end in a
	 * note, not in a cut number */
	int room = h - 1 - nleg - nread - 8, more = 0;
	if (nrows > room) {
		nrows = room > 1 ? room : 1;
		more = 1;
	}
	int ph = h - 1 - nleg - nrows - nread;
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
		uint32_t xg[NS - 1];
		for (int k = 0; k < ne; k++)
			xg[k] = (uint32_t)(unsigned char)xa[k];
		draw_composite_glyphs(t, &spec, extra, ne, xs, xa, t->color || t->ascii ? NULL : xg,
		                      0, y0 + 1 + nleg, x0, w, ph);
	}
	/* the gaps in words, wrapped (never cut), then the cursor's readout */
	int y = y0 + 1 + nleg + (ph > 0 ? ph : 0), yend = y + nrows - more;
	for (int s = 0; s < 4; s++)
		if (gaps[s][0] && y < yend) {
			if (draw_wrap_rows(gaps[s], w - 2) > yend - y) {
				more = 1;
				break;
			}
			y += draw_wrap(t, y, x0 + 1, w - 2, yend - y, gaps[s], A_DIM);
		}
	for (int v = 0; v < 2 && !more; v++)
		if (spins[v][0] && y < yend) {
			if (draw_wrap_rows(spins[v], w - 2) > yend - y) {
				more = 1;
				break;
			}
			y += draw_wrap(t, y, x0 + 1, w - 2, yend - y, spins[v], A_DIM);
		}
	if (more)
		put_str(t, y, x0 + 1, w - 2, "(more about the gaps in a taller window)", A_DIM);
	crit_readout(t, r, y0 + h - nread, x0, w);
	for (int s = 0; s < NS; s++) {
		free(buf[s][0]);
		free(buf[s][1]);
	}
}

void
draw_amp_view(const tui *t, int y0, int x0, int h, int w)
{
	if (t->view == VIEW_FAMILY)
		draw_family_view(t, y0, x0, h, w);
	else
		draw_critical_view(t, y0, x0, h, w);
}
