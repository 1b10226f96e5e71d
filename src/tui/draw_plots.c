/* draw_plots.c - the Bode plots (gain, and phase or delta gain) and the
 * frequency cursor's readout, from the session's result snapshots.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui/draw_int.h"
#include "tui/measured_view.h"
#include "tui/plot.h"

typedef enum { PLOT_GAIN, PLOT_PHASE, PLOT_DELTA } plot_kind;

/* The peak and the notch of one curve as the core located them between
 * the grid points (the refined metrics, doc/output.md §1): NAN while they
 * are unknown; at_edge when the extreme is a grid end's own point. */
typedef struct gain_feature {
	double f, g;
	int at_edge;
} gain_feature;

static void
gain_features(const zmp_vehicle_result *r, gain_feature *peak, gain_feature *notch)
{
	const zmp_metrics *m = &r->metrics;
	peak->f = m->peak_freq_refined_hz;
	peak->g = m->peak_gain_refined_db;
	notch->f = m->notch_freq_refined_hz;
	notch->g = m->notch_gain_refined_db;
	gain_feature *fs[2] = { peak, notch };
	for (int k = 0; k < 2; k++)
		fs[k]->at_edge = r->npoints > 0 && (fs[k]->f == r->points[0].freq_hz ||
		                                    fs[k]->f == r->points[r->npoints - 1].freq_hz);
}

/* The gain plot's marks (peak: a down-pointing mark above it; notch: an
 * up-pointing one below) and, when there is room, what they say. */
static void
mark_gain(const tui *t, plot_spec *spec, int y0, int x0, int w, int used, int legend_x)
{
	char note[160] = "";
	int nn = 0;
	for (int k = 0; k < spec->nseries; k++) {
		const plot_series *ps = &spec->series[k];
		gain_feature pk, nt;
		if (ps->n < 1)
			continue;
		/* series slot k is curve k (draw_one_plot) */
		gain_features(&t->ses.c[k].res, &pk, &nt);
		uint8_t st = k == 0 ? PLOT_S_MARK0 : PLOT_S_MARK1;
		if (spec->nmarks + 2 <= PLOT_MAX_LINES) {
			spec->mark[spec->nmarks++] = (plot_mark){ pk.f, pk.g, 0x25bc, 'v', -1, st };
			spec->mark[spec->nmarks++] = (plot_mark){ nt.f, nt.g, 0x25b2, '^', 1, st };
		}
		if (k == 0 && isfinite(nt.f))
			nn = snprintf(note, sizeof note, "  notch %.3g Hz%s", nt.f,
			              nt.at_edge ? " (band edge)" : "");
		if (k == 0 && pk.at_edge && nn > 0 && (size_t)nn < sizeof note)
			snprintf(note + nn, sizeof note - (size_t)nn, ", peak at the band edge");
	}
	int room = (legend_x > 0 ? legend_x : x0 + w) - (x0 + 1 + used) - 1;
	if (note[0] && (int)strlen(note) <= room)
		put_str(t, y0, x0 + 1 + used, room, note, A_DIM);
}

/* The gain plot's legend at the right of its title row: glyph and colour,
 * so either alone tells the curves apart; with a variant (and room), the
 * glyph of the cells both curves share.  Returns its column (0: none). */
static int
gain_legend(const tui *t, int y0, int x0, int w)
{
	const ses_curve *v = &t->ses.c[SES_VAR];
	const char *lb = t->ascii ? "* baseline" : "\xe2\xa0\x92\xe2\xa0\x92 baseline";
	const char *lv = t->ascii ? "o variant" : "\xe2\xa0\x92 \xe2\xa0\x82variant";
	const char *lo = t->ascii ? "# both" : "\xe2\xa3\xbf both";
	int both = v->have_res && w >= 60;
	int lx = x0 + w - 11 - (v->have_res ? 12 : 0) - (both ? 7 : 0);
	if (lx <= x0 + 20)
		return 0;
	put_str(t, y0, lx, 11, lb, pair_attr(t, PAIR_BASE));
	if (v->have_res)
		put_str(t, y0, lx + 12, 11, lv, A_BOLD | pair_attr(t, PAIR_VAR));
	if (both)
		put_str(t, y0, lx + 24, 6, lo, A_BOLD | pair_attr(t, PAIR_BOTH));
	return lx;
}

/* The y_cop curves' looks: one glyph a cell, not braille, so that neither
 * colour nor the y_zmp curves' solid and dashed lines are the only
 * difference (NO_COLOR): the baseline's a bullet, the variant's a cross
 * ('c' and 'C' in ASCII). */
static const uint32_t cop_glyph[2] = { 0x2022, 0x00d7 };
static const char cop_ascii[2] = { 'c', 'C' };

/* The y_cop key: both curves named, in their colours and glyphs, on row Y
 * from column X (at most W columns).  Y < 0: only its width. */
static int
cop_key(const tui *t, int y, int x, int w, int has_var)
{
	char a[32], b[32];
	snprintf(a, sizeof a, "%s y_cop base", t->ascii ? "c" : "\xe2\x80\xa2");
	snprintf(b, sizeof b, "  %s y_cop var", t->ascii ? "C" : "\xc3\x97");
	int n = 12 + (has_var ? 13 : 0);
	if (y < 0 || n > w)
		return n;
	put_str(t, y, x, w, a, A_BOLD | pair_attr(t, PAIR_EXTRA0));
	if (has_var)
		put_str(t, y, x + 12, w - 12, b, A_BOLD | pair_attr(t, PAIR_EXTRA0 + 1));
	return n;
}

/* 'c': the plot's y_zmp curves with each vehicle's y_cop (gain, or PHASE)
 * composed over them (draw_family.c); the peak and notch marks stay. */
static void
cop_overlay(const tui *t, plot_spec *spec, int phase, int y0, int x0, int w, int ph)
{
	static const uint8_t sty[2] = { PLOT_S_EXTRA0, PLOT_S_EXTRA1 };
	plot_series ex[2];
	uint8_t st[2];
	char as[2];
	uint32_t gl[2];
	double *ys[2] = { NULL, NULL };
	int n = 0;
	for (int k = 0; k < 2; k++) {
		const ses_curve *c = &t->ses.c[k];
		if (!c->cfg || !c->have_res || c->res.npoints == 0 || spec->series[k].n == 0)
			continue;
		ys[k] = malloc((size_t)c->res.npoints * sizeof(double));
		if (ys[k] == NULL)
			continue;
		for (int i = 0; i < c->res.npoints; i++) {
			const zmp_point *p = &c->res.points[i];
			ys[k][i] = p->state == ZMP_PT_FAILED ? NAN
			         : phase ? p->cop_phase_deg : p->cop_gain_db;
		}
		ex[n] = (plot_series){ spec->series[k].x, ys[k], c->res.npoints };
		st[n] = sty[k];
		as[n] = cop_ascii[k];
		gl[n] = cop_glyph[k];
		n++;
	}
	draw_composite_glyphs(t, spec, ex, n, st, as, gl, 1, y0, x0, w, ph);
	for (int k = 0; k < 2; k++)
		free(ys[k]);
}

static void
draw_one_plot(const tui *t, plot_kind kind, int y0, int x0, int h, int w)
{
	const session *s = &t->ses;
	const ses_curve *b = &s->c[SES_BASE], *v = &s->c[SES_VAR];
	static const char *const titles[] = {
		"gain dB re 1 m/rad", "phase deg", "delta gain dB (variant - baseline)"
	};
	int used = put_str(t, y0, x0 + 1, w - 1, titles[kind], A_BOLD);
	int legend_x = kind == PLOT_GAIN ? gain_legend(t, y0, x0, w) : 0;
	int ph = h - 1, top = y0 + 1;
	if (t->cop_overlay && kind != PLOT_DELTA) {
		/* the y_cop key left of the legend when it fits there, else on a
		 * row of its own below the title (80 columns) */
		int has_var = v->have_res;
		int kw = cop_key(t, -1, 0, 0, has_var);
		int right = legend_x > 0 ? legend_x : x0 + w;
		if (right - 2 - kw >= x0 + 1 + used + 1) {
			cop_key(t, y0, right - 2 - kw, kw, has_var);
			if (legend_x > 0)
				legend_x = right - 2 - kw;   /* the gain notes stop before it */
		} else {
			cop_key(t, y0 + 1, x0 + 1, w - 1, has_var);
			ph--;
			top++;
		}
	}
	if (ph < 4 || w < PLOT_YLABEL_W + 4)
		return;

	plot_spec spec;
	memset(&spec, 0, sizeof spec);
	spec.ymin = spec.ymax = NAN;
	spec.ascii = t->ascii;
	double *xs[2] = { NULL, NULL }, *ys[2] = { NULL, NULL };
	double lo = INFINITY, hi = -INFINITY;

	if (kind == PLOT_DELTA) {
		if (!s->have_delta || s->delta.npoints == 0) {
			put_str(t, y0 + ph / 2, x0 + 2, w - 2, "(no overlap between the two bands)", A_DIM);
			return;
		}
		int n = s->delta.npoints;
		xs[0] = malloc((size_t)n * sizeof(double));
		ys[0] = malloc((size_t)n * sizeof(double));
		if (xs[0] && ys[0]) {
			for (int i = 0; i < n; i++) {
				xs[0][i] = s->delta.points[i].freq_hz;
				ys[0][i] = s->delta.points[i].delta_gain_db;
			}
			spec.series[0] = (plot_series){ xs[0], ys[0], n };
			spec.nseries = 1;
		}
		lo = xs[0] ? xs[0][0] : 0.1;
		hi = xs[0] ? xs[0][n - 1] : 1;
		spec.zero_line = 1;
	} else {
		const ses_curve *cv[2] = { b, v };
		for (int k = 0; k < 2; k++) {
			const ses_curve *c = cv[k];
			if (!c->cfg || !c->have_res || c->res.npoints == 0)
				continue;
			int n = c->res.npoints;
			xs[k] = malloc((size_t)n * sizeof(double));
			ys[k] = malloc((size_t)n * sizeof(double));
			if (!xs[k] || !ys[k])
				continue;
			for (int i = 0; i < n; i++) {
				const zmp_point *p = &c->res.points[i];
				xs[k][i] = p->freq_hz;
				ys[k][i] = kind == PLOT_GAIN ? p->gain_db : p->phase_deg;
				if (p->state == ZMP_PT_FAILED)
					ys[k][i] = NAN;   /* a gap, not a made-up value */
			}
			if (xs[k][0] < lo) lo = xs[k][0];
			if (xs[k][n - 1] > hi) hi = xs[k][n - 1];
			/* series slot = curve, so glyph and colour follow the curve */
			spec.series[k] = (plot_series){ xs[k], ys[k], n };
		}
		spec.nseries = spec.series[1].n > 0 ? 2 : spec.series[0].n > 0 ? 1 : 0;
		spec.degrees = kind == PLOT_PHASE;
	}
	if (!(lo > 0 && hi > lo)) {
		lo = 0.1;
		hi = 3;
	}
	spec.xmin = lo;
	spec.xmax = hi;
	spec.cursor_x = tui_cursor_freq(t);
	plot_mark *mpts = kind != PLOT_DELTA ? measured_points(t, kind == PLOT_PHASE, &spec.npoints) : NULL;
	spec.points = mpts;
	if (kind == PLOT_GAIN)
		mark_gain(t, &spec, y0, x0, w, used, legend_x);

	if (t->cop_overlay && kind != PLOT_DELTA) {
		cop_overlay(t, &spec, kind == PLOT_PHASE, top, x0, w, ph);
	} else {
		plot_cell *cells = malloc((size_t)(w * ph) * sizeof *cells);
		if (cells) {
			plot_render(&spec, cells, w, ph);
			blit(t, cells, y0 + 1, x0, w, ph);
			free(cells);
		}
	}
	for (int k = 0; k < 2; k++) {
		free(xs[k]);
		free(ys[k]);
	}
	free(mpts);
}

/* The cursor's readout: the baseline's line (L1, with a measured log's
 * and a chirp's additions) and the variant's (L2, "" without one). */
static void
readout_text(const tui *t, char *l1, size_t n1, char *l2, size_t n2)
{
	const session *s = &t->ses;
	const ses_curve *b = &s->c[SES_BASE], *v = &s->c[SES_VAR];
	const char *deg = t->ascii ? " deg" : "\xc2\xb0";

	l1[0] = l2[0] = '\0';
	if (!b->have_res || b->res.npoints == 0)
		return;
	const zmp_point *p = &b->res.points[tui_cursor_index(t)];
	snprintf(l1, n1, "%s %.3g Hz  base %.2f dB %.1f%s %s", t->ascii ? "@" : "\xe2\x96\xb8",
	         p->freq_hz, p->gain_db, p->phase_deg, deg,
	         p->state == ZMP_PT_SIMULATED ? "(sim)" : p->state == ZMP_PT_FAILED ?
	         "(failed)" : "(analytic)");
	if (b->res.test.excitation == ZMP_EXC_CHIRP && p->state == ZMP_PT_SIMULATED)
		snprintf(l1 + strlen(l1), n1 - strlen(l1), "  coherence %.3f", p->coherence);
	measured_readout(t, p->freq_hz, l1, n1);
	if (!v->have_res)
		return;
	int j = results_nearest_point(&v->res, p->freq_hz);
	if (j < 0)
		return;
	const zmp_point *q = &v->res.points[j];
	int n = snprintf(l2, n2, "  var %.2f dB %.1f%s", q->gain_db, q->phase_deg, deg);
	if (fabs(log(q->freq_hz / p->freq_hz)) > 1e-6 && n > 0)
		n += snprintf(l2 + n, n2 - (size_t)n, " (%.3g Hz)", q->freq_hz);
	if (s->have_delta) {
		for (int i = 0; i < s->delta.npoints; i++)
			if (fabs(s->delta.points[i].freq_hz - p->freq_hz) <= 1e-9 * p->freq_hz) {
				snprintf(l2 + n, n2 - (size_t)n, "  delta %+.2f dB",
				         s->delta.points[i].delta_gain_db);
				break;
			}
	}
}

/* The readout's rows at W: each line wrapped (a measured log's additions
 * take a second row at 80 columns rather than be cut). */
static int
readout_rows(const tui *t, int w, int *r1)
{
	char l1[512], l2[256];
	readout_text(t, l1, sizeof l1, l2, sizeof l2);
	*r1 = l1[0] ? draw_wrap_rows(l1, w - 2) : 1;
	return *r1 + (l2[0] ? draw_wrap_rows(l2, w - 2) : 0);
}

static void
draw_readout(const tui *t, int y, int x0, int w)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	char l1[512], l2[256];

	if (!b->have_res || b->res.npoints == 0) {
		put_str(t, y, x0 + 1, w - 1, b->error[0] ? b->error : "(no results)",
		        A_BOLD | pair_attr(t, PAIR_ERR));
		return;
	}
	readout_text(t, l1, sizeof l1, l2, sizeof l2);
	y += draw_wrap(t, y, x0 + 1, w - 2, 4, l1, pair_attr(t, PAIR_BASE));
	if (l2[0])
		draw_wrap(t, y, x0 + 1, w - 2, 4, l2, A_BOLD | pair_attr(t, PAIR_VAR));
}

/* With the y_cop overlay: each vehicle's y_cop at the cursor (gain and
 * phase), wrapped below the y_zmp readout; Y < 0 only counts the rows. */
static int
cop_readout(const tui *t, int y, int x0, int w)
{
	const session *s = &t->ses;
	const char *deg = t->ascii ? " deg" : "\xc2\xb0";
	char l[256];
	int n = 0;
	if (!t->cop_overlay || !s->c[SES_BASE].have_res || s->c[SES_BASE].res.npoints == 0)
		return 0;
	double f = s->c[SES_BASE].res.points[tui_cursor_index(t)].freq_hz;
	l[0] = '\0';
	for (int k = 0; k < 2; k++) {
		const ses_curve *c = &s->c[k];
		int i = c->cfg && c->have_res ? results_nearest_point(&c->res, f) : -1;
		if (i < 0)
			continue;
		const zmp_point *p = &c->res.points[i];
		if (p->state == ZMP_PT_FAILED || !isfinite(p->cop_gain_db))
			n += snprintf(l + n, sizeof l - (size_t)n, "%s%s n/a", k ? "  " : "  y_cop ",
			              k ? "var" : "base");
		else
			n += snprintf(l + n, sizeof l - (size_t)n, "%s%s %.2f dB %.1f%s",
			              k ? "  " : "  y_cop ", k ? "var" : "base", p->cop_gain_db,
			              p->cop_phase_deg, deg);
		if (n < 0 || (size_t)n >= sizeof l)
			break;
	}
	if (y < 0)
		return draw_wrap_rows(l, w - 2);
	return draw_wrap(t, y, x0 + 1, w - 2, 3, l, A_BOLD | pair_attr(t, PAIR_EXTRA0));
}

/* three plots when each gets 9 rows: the view's height (ROWS - 3, the
 * title, status and command rows) less the readout's */
static int
plots_three(const tui *t, int ph)
{
	const session *s = &t->ses;
	return s->c[SES_VAR].cfg != NULL && s->c[SES_VAR].have_res && ph >= 3 * 9;
}

int
draw_plots_three(const tui *t, int rows)
{
	const session *s = &t->ses;
	int has_var = s->c[SES_VAR].cfg != NULL && s->c[SES_VAR].have_res;
	return plots_three(t, rows - 3 - (has_var ? 2 : 1));
}

void
draw_plots(const tui *t, int y0, int x0, int h, int w)
{
	const session *s = &t->ses;
	int has_var = s->c[SES_VAR].cfg != NULL && s->c[SES_VAR].have_res;
	int ncop = cop_readout(t, -1, x0, w), r1;
	int nread = readout_rows(t, w, &r1);
	int ph = h - nread - ncop;

	if (t->panel == PANEL_PLOT && t->mode != MODE_HELP)
		put_str(t, y0, x0 + w - 1, 1, "*", A_BOLD);
	if (!s->c[SES_BASE].have_res) {
		put_str(t, y0 + 1, x0 + 1, w - 1, "no plot:", A_BOLD);
		put_str(t, y0 + 2, x0 + 1, w - 1, s->c[SES_BASE].error,
		        A_BOLD | pair_attr(t, PAIR_ERR));
		return;
	}
	if (plots_three(t, ph)) {
		int h1 = ph / 3 + ph % 3, h2 = ph / 3;
		draw_one_plot(t, PLOT_GAIN, y0, x0, h1, w);
		draw_one_plot(t, PLOT_PHASE, y0 + h1, x0, h2, w);
		draw_one_plot(t, PLOT_DELTA, y0 + h1 + h2, x0, h2, w);
	} else {
		int h1 = ph * 11 / 20;
		plot_kind lower = has_var && t->lower == LOWER_DELTA ? PLOT_DELTA : PLOT_PHASE;
		draw_one_plot(t, PLOT_GAIN, y0, x0, h1, w);
		draw_one_plot(t, lower, y0 + h1, x0, ph - h1, w);
	}
	draw_readout(t, y0 + ph, x0, w);
	if (ncop)
		cop_readout(t, y0 + ph + nread, x0, w);
}
