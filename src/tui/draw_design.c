/* draw_design.c - the design view (':sensitivity', ':optimise'): the
 * sensitivity as a tornado, keys ranked by effect, one bar per headline
 * metric scaled to that metric's largest effect (right: the metric rises
 * with +1 % of the key; left: it falls), the selected row's numbers below;
 * the optimisation's result and its history, the objective after each
 * evaluation (doc/designer.md §3.3).  Reads the state (designjob.h: the
 * results only once the worker is joined), never writes.
 */
#include "tui/tui_int.h"
#include "tui/draw_int.h"
#include "tui/designjob.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The headline metrics' column titles, short. */
static const char *const head_title[DESIGN_NHEAD] = {
	"peak dB", "notch Hz", "roll Hz", "crit deg", "ssf", "cop dB"
};

#define KEYW 24

/* One bar in a cell of CW columns at (y, x): |v| / top of half the cell,
 * from the middle. */
static void
bar(const tui *t, int y, int x, int cw, double v, double top, attr_t a)
{
	int half = (cw - 1) / 2, mid = x + half, n;

	put_cp(t, y, mid, box_glyph(t, 0x2502, '|'), A_DIM | a, 0);
	if (!(top > 0) || !isfinite(v))
		return;
	n = (int)lround(fabs(v) / top * half);
	for (int k = 1; k <= n && k <= half; k++)
		put_cp(t, y, v > 0 ? mid + k : mid - k, box_glyph(t, 0x2588, '#'), a,
		       v > 0 ? PAIR_BASE : PAIR_VAR);
}

static void
draw_tornado(const tui *t, const tui_design *st, int y0, int x0, int h, int w)
{
	const zmp_sensitivity *s = st->sens;
	double top[DESIGN_NHEAD] = { 0 };
	char line[512];
	int cw = (w - KEYW - 1) / DESIGN_NHEAD, rows = h - 5;

	if (cw < 3)
		cw = 3;
	for (int i = 0; i < s->nrows; i++)
		for (int j = 0; j < DESIGN_NHEAD; j++)
			if (isfinite(s->rows[i].effects[j]) && fabs(s->rows[i].effects[j]) > top[j])
				top[j] = fabs(s->rows[i].effects[j]);
	put_str(t, y0 + 1, x0 + 1, KEYW, "key (+1 %)", A_UNDERLINE);
	for (int j = 0; j < DESIGN_NHEAD; j++)
		put_str(t, y0 + 1, x0 + 1 + KEYW + j * cw, cw - 1, head_title[j], A_UNDERLINE);
	if (rows < 1)
		return;
	int first = st->sel < rows ? 0 : st->sel - rows + 1;
	for (int r = 0; r < rows && first + r < s->nrows; r++) {
		const design_sens_row *row = &s->rows[first + r];
		attr_t a = first + r == st->sel ? A_REVERSE : A_NORMAL;
		if (a != A_NORMAL)
			fill(y0 + 2 + r, x0 + 1, KEYW - 1, a);
		put_str(t, y0 + 2 + r, x0 + 1, KEYW - 1, row->key, a);
		for (int j = 0; j < DESIGN_NHEAD; j++)
			bar(t, y0 + 2 + r, x0 + 1 + KEYW + j * cw, cw, row->effects[j], top[j], 0);
	}
	if (st->sel < s->nrows) {
		const design_sens_row *row = &s->rows[st->sel];
		int n = snprintf(line, sizeof line, "%s = %.6g %s (%s):", row->key, row->value,
		                 row->unit, row->difference);
		for (int j = 0; j < DESIGN_NHEAD && n > 0 && (size_t)n < sizeof line; j++)
			n += snprintf(line + n, sizeof line - (size_t)n, " %s %+.3g",
			              design_metric_name(design_head[j]), row->effects[j]);
		put_str(t, y0 + h - 2, x0 + 1, w - 1, line, A_NORMAL);
	}
	snprintf(line, sizeof line, "%d keys skipped (value 0 or out of bounds)", s->nskipped);
	put_str(t, y0 + h - 1, x0 + 1, w - 1, s->nskipped ? line : "", A_DIM);
}

/* The objective after each evaluation: one column per evaluation (or per
 * group of them, their least), where the constraints were met. */
static void
draw_history(const tui *t, const zmp_optimisation *o, int y0, int x0, int h, int w)
{
	double lo = HUGE_VAL, hi = -HUGE_VAL;
	int n = o->nhistory;

	for (int i = 0; i < n; i++)
		if (isfinite(o->history[i])) {
			lo = fmin(lo, o->history[i]);
			hi = fmax(hi, o->history[i]);
		}
	if (n == 0 || h < 2 || w < 8 || !(hi >= lo))
		return;
	if (hi == lo)
		hi = lo + 1;
	for (int c = 0; c < w; c++) {
		int a = c * n / w, b = (c + 1) * n / w;
		double v = NAN;
		for (int i = a; i < b || i == a; i++)
			if (i < n && isfinite(o->history[i]))
				v = isnan(v) ? o->history[i] : fmin(v, o->history[i]);
		if (isnan(v))
			continue;
		int rows = 1 + (int)lround((v - lo) / (hi - lo) * (h - 1));
		for (int r = 0; r < rows; r++)
			put_cp(t, y0 + h - 1 - r, x0 + c, box_glyph(t, 0x2588, '#'), 0, PAIR_BASE);
	}
}

static void
draw_optimum(const tui *t, const tui_design *st, int y0, int x0, int h, int w)
{
	const zmp_optimisation *o = st->opt;
	char line[512];
	int y = y0 + 1;

	snprintf(line, sizeof line, "%s%s: %.6g -> %.6g, %d evaluations, %s%s", o->objective,
	         o->has_band ? " (band)" : "", o->objective_start, o->objective_value,
	         o->evaluations, o->converged ? "converged" : "not converged",
	         o->feasible ? "" : ", INFEASIBLE");
	put_str(t, y++, x0 + 1, w - 1, line, A_BOLD);
	for (int i = 0; i < o->nfree && y < y0 + h; i++) {
		snprintf(line, sizeof line, "  %s: %.6g -> %.6g  [%.6g, %.6g]", o->free[i].key,
		         o->start[i], o->optimum[i], o->free[i].lo, o->free[i].hi);
		put_str(t, y++, x0 + 1, w - 1, line, A_NORMAL);
	}
	for (int i = 0; i < o->ncons && y < y0 + h; i++) {
		snprintf(line, sizeof line, "  %s: %.6g%s", o->cons[i].expr, o->cons[i].value,
		         o->cons[i].active ? " (active)" : "");
		put_str(t, y++, x0 + 1, w - 1, line, A_NORMAL);
	}
	if (!st->opened && st->best)
		put_str(t, y++, x0 + 1, w - 1, "Enter: open the optimum as the variant", A_DIM);
	put_str(t, y++, x0 + 1, w - 1, "objective vs evaluation (constraints met):", A_DIM);
	draw_history(t, o, y, x0 + 1, y0 + h - y, w - 2);
}

static void
draw_fit(const tui *t, const tui_design *st, int y0, int x0, int h, int w)
{
	const zmp_fit *f = st->fit;
	char line[512];
	int y = y0 + 1;

	snprintf(line, sizeof line, "fit to %s: %d iteration%s, %s, residual %.4g m/rad",
	         base_name(st->log), f->iterations, f->iterations == 1 ? "" : "s",
	         f->converged ? "converged" : "NOT converged",
	         f->residual);
	put_str(t, y++, x0 + 1, w - 1, line, A_BOLD);
	for (int i = 0; i < f->nkeys && y < y0 + h; i++) {
		snprintf(line, sizeof line, "  %s: %.6g -> %.6g +- %.3g", f->keys[i], f->start[i],
		         f->value[i], f->stderr_[i]);
		put_str(t, y++, x0 + 1, w - 1, line, A_NORMAL);
	}
	if (!st->opened && st->best && f->converged)
		put_str(t, y++, x0 + 1, w - 1, "Enter: open the fitted model as the variant", A_DIM);
}

void
draw_design_view(const tui *t, int y0, int x0, int h, int w)
{
	const tui_design *st = t->design;
	char line[512];
	int done, total;

	if (designjob_progress(t, &done, &total)) {
		snprintf(line, sizeof line, "%s of the %s: %d/%d evaluations... (an edit "
		         "cancels)", st->kind == DJ_SENS ? "sensitivity"
		         : st->kind == DJ_OPT ? "optimisation" : "fit",
		         tui_vehicle_name(t, st->which), done, total > 0 ? total : done);
		put_str(t, y0, x0 + 1, w - 1, line, A_BOLD);
		return;
	}
	if (st->sens) {
		snprintf(line, sizeof line, "sensitivity of the %s (%s, +-1 %%): b/v vehicle, "
		         "j/k, Esc", tui_vehicle_name(t, st->which),
		         st->simulated ? "simulated" : "analytic");
		put_str(t, y0, x0 + 1, w - 1, line, A_BOLD);
		draw_tornado(t, st, y0, x0, h, w);
	} else if (st->opt) {
		put_str(t, y0, x0 + 1, w - 1, "optimisation: Esc the plots", A_BOLD);
		draw_optimum(t, st, y0, x0, h, w);
	} else if (st->fit) {
		put_str(t, y0, x0 + 1, w - 1, "fit: Esc the plots (the curves: the variant)", A_BOLD);
		draw_fit(t, st, y0, x0, h, w);
	} else {
		put_str(t, y0, x0 + 1, w - 1, st->ended && st->rc ? st->err.msg
		        : "no design analysis yet", A_NORMAL);
	}
}
