/* draw_manoeuvre.c - the manoeuvre view (':manoeuvre NAME'): baseline and
 * variant histories stacked like the trace view's (steer, y_zmp against
 * +-T/2 with the first lifts marked, roll), and the events below.  It draws
 * what manjob.c computed; names, units and scales are the output's
 * (report/manoeuvre_out.h).
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/manoeuvre.h"
#include "report/manoeuvre_out.h"
#include "tui/draw_int.h"
#include "tui/plot.h"

/* The plotted columns of report_man_cols. */
static const int man_plots[] = { 1 /* steer_deg */, 2 /* y_zmp_m */, 5 /* roll_deg */ };
#define NPLOTS 3

/* One stacked plot of column COL for the set's vehicles; the lifts are
 * vertical marks in the vehicle's style, the y_zmp plot has +-T/2. */
static void
man_plot(const tui *t, const zmp_manoeuvre_set *s, int col, int y0, int x0, int h, int w,
         int last, double tmax)
{
	const report_man_col *c = &report_man_cols[col];
	const char *pm = t->ascii ? "+-" : "\xc2\xb1";
	char title[160];
	double *ys[2] = { NULL, NULL };
	plot_spec spec;
	int ph = h - 1;

	if (col == 2) {
		snprintf(title, sizeof title, "%s  %sT/2 = %.3g m: wheel lift; | first lift",
		         c->label, pm, s->m[0].half_track);
		/* narrow: the marks' legend goes before the number is cut */
		if ((int)strlen(title) - (t->ascii ? 0 : 1) > w - 1)
			snprintf(title, sizeof title, "%s  %sT/2 = %.3g m: lift", c->label, pm,
			         s->m[0].half_track);
	} else
		snprintf(title, sizeof title, "%s", c->label);
	put_str(t, y0, x0 + 1, w - 1, title, A_BOLD);
	if (ph < 2)
		return;
	time_plot_spec(t, &spec, tmax, ph, last);
	for (int k = s->nvehicles - 1; k >= 0; k--) {
		const zmp_manoeuvre_result *r = &s->m[k];
		if (r->n <= 0 || (ys[k] = malloc((size_t)r->n * sizeof(double))) == NULL)
			continue;
		for (int i = 0; i < r->n; i++)
			ys[k][i] = report_man_value(r, col, i);
		spec.series[k] = (plot_series){ r->t, ys[k], r->n };
		if (r->lift.by != ZMP_LIFT_NONE && spec.nvlines < PLOT_MAX_LINES)
			spec.vline[spec.nvlines++] = (plot_vline){ r->lift.time_s,
				k == 0 ? 0x250a : 0x254f, k == 0 ? ':' : '!',
				k == 0 ? PLOT_S_MARK0 : PLOT_S_MARK1 };
	}
	spec.nseries = spec.series[1].n > 0 ? 2 : spec.series[0].n > 0 ? 1 : 0;
	if (col == 2) {
		double lo, hi;
		if (plot_data_range(&spec, &lo, &hi) < 0)
			lo = hi = 0;
		for (int k = 0; k < s->nvehicles && spec.nhlines + 2 <= PLOT_MAX_LINES; k++) {
			double h2 = s->m[k].half_track;
			spec.hline[spec.nhlines++] = (plot_hline){ h2, PLOT_S_LIMIT };
			spec.hline[spec.nhlines++] = (plot_hline){ -h2, PLOT_S_LIMIT };
			lo = fmin(lo, -h2);
			hi = fmax(hi, h2);
		}
		spec.ymin = lo;
		spec.ymax = hi;
		spec.zero_line = 0;
	}
	time_plot_draw(t, &spec, y0, x0, w, ph, last);
	free(ys[0]);
	free(ys[1]);
}

static int
lift_text(char *buf, size_t len, const char *what, const zmp_man_lift *l)
{
	if (l->by == ZMP_LIFT_NONE)
		return snprintf(buf, len, "%s none", what);
	return snprintf(buf, len, "%s %.3f s %s", what, l->time_s, zmp_lift_wheel_words[l->wheel]);
}

/* One vehicle's events in its colour, wrapped to W (ROWS at most; Y < 0:
 * only count them); returns the rows it takes. */
static int
man_readout(const tui *t, const zmp_manoeuvre_result *r, int k, int y, int x0, int w,
            int rows)
{
	char l[512], a[96], b[96];
	lift_text(a, sizeof a, "zmp", &r->lift_zmp);
	lift_text(b, sizeof b, "load", &r->lift_load);
	char m[96] = "";
	/* a number on screen is right or absent: no nan */
	if (isfinite(r->min_zmp_margin) && isfinite(r->min_zmp_margin_time_s))
		snprintf(m, sizeof m, "; min margin %.3f at %.2f s", r->min_zmp_margin,
		         r->min_zmp_margin_time_s);
	snprintf(l, sizeof l, "%s  lift %s, %s%s%s", k ? "var " : "base",
	         a, b, m, r->spin_s >= 0 ? "; spun" : "");
	if (y < 0)
		return draw_wrap_rows(l, w - 2);
	return draw_wrap(t, y, x0 + 1, w - 2, rows, l,
	                 (k ? A_BOLD : 0) | pair_attr(t, k ? PAIR_VAR : PAIR_BASE));
}

void
draw_manoeuvre_view(const tui *t, int y0, int x0, int h, int w)
{
	const char *error = NULL;
	int current, running, kind = manjob_kind(t);
	double ms;
	const zmp_manoeuvre_set *s = manjob_result(t, &error, &current, &running, &ms);
	char head[512];
	int nread, linear = 0;

	if (t->panel == PANEL_PLOT && t->mode != MODE_HELP)
		put_str(t, y0, x0 + w - 1, 1, "*", A_BOLD);
	if (s) {
		linear = s->m[0].linear_tyres || (s->nvehicles > 1 && s->m[1].linear_tyres);
		/* delta_03g is n/a where the manoeuvre does not scale by it (a
		 * step or a profile gives its steer): said so, never "nan" */
		char d03[48];
		if (isfinite(s->m[0].delta_03g))
			snprintf(d03, sizeof d03, "%.3g deg", s->m[0].delta_03g * 180 / M_PI);
		else
			snprintf(d03, sizeof d03, "n/a");
		snprintf(head, sizeof head, "%s at %.4g mph, %s: delta_03g %s%s",
		         kind >= 0 ? zmp_manoeuvre_words[kind] : "", s->m[0].speed / 0.44704,
		         s->m[0].model, d03,
		         running ? "  (recomputing)" : current ? "" : "  (stale)");
	} else {
		snprintf(head, sizeof head, "%s: %s", kind >= 0 ? zmp_manoeuvre_words[kind] : "",
		         running ? "computing..." : "no result");
	}
	put_str(t, y0, x0 + 1, w - 2, head, A_BOLD);
	if (error && current && !running) {
		draw_wrap(t, y0 + 1, x0 + 1, w - 2, h - 1, error, A_BOLD | pair_attr(t, PAIR_ERR));
		return;
	}
	if (s == NULL)
		return;
	/* the readouts and the note wrapped, never cut (80 columns) */
	int rr[2] = { 0, 0 }, nnote = linear ? draw_wrap_rows(report_linear_tyre_note, w - 2) : 0;
	nread = nnote;
	for (int k = 0; k < s->nvehicles && k < 2; k++)
		nread += rr[k] = man_readout(t, &s->m[k], k, -1, x0, w, 0);
	if (linear)
		draw_wrap(t, y0 + h - nnote, x0 + 1, w - 2, nnote, report_linear_tyre_note, A_DIM);
	for (int k = 0, y = y0 + h - nread; k < s->nvehicles && k < 2; y += rr[k], k++)
		man_readout(t, &s->m[k], k, y, x0, w, rr[k]);

	int ph = h - 1 - nread, each = ph / NPLOTS;
	if (each < 3) {
		put_str(t, y0 + 2, x0 + 1, w - 1, "(window too small for the manoeuvre view)", A_DIM);
		return;
	}
	double tmax = 0;
	for (int k = 0; k < s->nvehicles; k++)
		if (s->m[k].n > 0)
			tmax = fmax(tmax, s->m[k].t[s->m[k].n - 1]);
	if (!(tmax > 0))
		tmax = 1;
	for (int i = 0; i < NPLOTS; i++) {
		int last = i == NPLOTS - 1, hh = last ? ph - each * (NPLOTS - 1) : each;
		man_plot(t, s, man_plots[i], y0 + 1 + i * each, x0, hh, w, last, tmax);
	}
}
