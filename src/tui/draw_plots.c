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

/* 'c': the plot's y_zmp curves with each vehicle's y_cop (gain, or PHASE)
 * composed over them (draw_family.c), and their key on the title row. */
static void
cop_overlay(const tui *t, plot_spec *spec, int phase, int kx, int y0, int x0, int w, int ph)
{
	static const uint8_t sty[2] = { PLOT_S_EXTRA0, PLOT_S_EXTRA1 };
	static const char asc[2] = { 'c', 'C' };
	plot_series ex[2];
	uint8_t st[2];
	char as[2];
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
		as[n] = asc[k];
		n++;
	}
	/* the key at KX: left of the gain plot's legend, or of the edge */
	const char *key = t->ascii ? (n > 1 ? "c C y_cop" : "c y_cop")
	                           : (n > 1 ? "\xe2\xa0\x92\xe2\xa0\x92 y_cop" : "\xe2\xa0\x92 y_cop");
	if (kx > x0 + 22)
		put_str(t, y0, kx, 11, key, A_BOLD | pair_attr(t, PAIR_EXTRA0));
	draw_composite(t, spec, ex, n, st, as, y0 + 1, x0, w, ph);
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
	int cop_x = 0;   /* the y_cop key's column, left of the legend */
	if (t->cop_overlay && kind != PLOT_DELTA) {
		cop_x = (legend_x > 0 ? legend_x : x0 + w) - 12;
		if (legend_x > 0)
			legend_x = cop_x;   /* the gain notes stop before it */
	}
	int ph = h - 1;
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
		cop_overlay(t, &spec, kind == PLOT_PHASE, cop_x, y0, x0, w, ph);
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

static void
draw_readout(const tui *t, int y, int x0, int w, int nlines)
{
	const session *s = &t->ses;
	const ses_curve *b = &s->c[SES_BASE], *v = &s->c[SES_VAR];
	const char *deg = t->ascii ? " deg" : "\xc2\xb0";
	char l1[256], l2[256];

	if (!b->have_res || b->res.npoints == 0) {
		put_str(t, y, x0 + 1, w - 1, b->error[0] ? b->error : "(no results)",
		        A_BOLD | pair_attr(t, PAIR_ERR));
		return;
	}
	const zmp_point *p = &b->res.points[tui_cursor_index(t)];
	snprintf(l1, sizeof l1, "%s %.3g Hz  base %.2f dB %.1f%s %s", t->ascii ? "@" : "\xe2\x96\xb8",
	         p->freq_hz, p->gain_db, p->phase_deg, deg,
	         p->state == ZMP_PT_SIMULATED ? "(sim)" : p->state == ZMP_PT_FAILED ?
	         "(failed)" : "(analytic)");
	if (b->res.test.excitation == ZMP_EXC_CHIRP && p->state == ZMP_PT_SIMULATED)
		snprintf(l1 + strlen(l1), sizeof l1 - strlen(l1), "  coherence %.3f", p->coherence);
	measured_readout(t, p->freq_hz, l1, sizeof l1);
	put_str(t, y, x0 + 1, w - 1, l1, pair_attr(t, PAIR_BASE));
	if (nlines < 2 || !v->have_res)
		return;
	int j = results_nearest_point(&v->res, p->freq_hz);
	if (j < 0)
		return;
	const zmp_point *q = &v->res.points[j];
	int n = snprintf(l2, sizeof l2, "  var %.2f dB %.1f%s", q->gain_db, q->phase_deg, deg);
	if (fabs(log(q->freq_hz / p->freq_hz)) > 1e-6 && n > 0)
		n += snprintf(l2 + n, sizeof l2 - (size_t)n, " (%.3g Hz)", q->freq_hz);
	if (s->have_delta) {
		for (int i = 0; i < s->delta.npoints; i++)
			if (fabs(s->delta.points[i].freq_hz - p->freq_hz) <= 1e-9 * p->freq_hz) {
				snprintf(l2 + n, sizeof l2 - (size_t)n, "  delta %+.2f dB",
				         s->delta.points[i].delta_gain_db);
				break;
			}
	}
	put_str(t, y + 1, x0 + 1, w - 1, l2, A_BOLD | pair_attr(t, PAIR_VAR));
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
	int nread = has_var ? 2 : 1;
	int ph = h - nread;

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
	draw_readout(t, y0 + ph, x0, w, nread);
}
