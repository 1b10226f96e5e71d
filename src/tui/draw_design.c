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

/* The headline metrics' column titles: whole where the columns are wide
 * enough, else two letters each with a legend below the rows (so no title
 * is cut, doc/designer.md §3.3). */
static const char *const head_title[DESIGN_NHEAD] = {
	"peak dB", "notch Hz", "roll Hz", "crit deg", "ssf", "cop dB"
};
static const char *const head_abbr[DESIGN_NHEAD] = { "pk", "nt", "rl", "cr", "ss", "cp" };

/* The key column: the longest key and a space, within 18..32 columns, and
 * leaving the bars at least 3 columns each. */
static int
key_width(const zmp_sensitivity *s, int w)
{
	int kw = 10;
	for (int i = 0; i < s->nrows; i++)
		if ((int)strlen(s->rows[i].key) + 2 > kw)
			kw = (int)strlen(s->rows[i].key) + 2;
	if (kw > 32)
		kw = 32;
	if (kw > w - 1 - 3 * DESIGN_NHEAD)
		kw = w - 1 - 3 * DESIGN_NHEAD;
	return kw < 12 ? 12 : kw;
}

/* KEY in W columns: whole, or cut in the middle with '~' (both ends read;
 * the whole name is in the selected row's line). */
static void
key_fit(const char *key, int w, char *out, size_t len)
{
	int n = (int)strlen(key);
	if (n <= w || w < 5) {
		snprintf(out, len, "%s", key);
		return;
	}
	int head = (w - 1) / 2, tail = w - 1 - head;
	snprintf(out, len, "%.*s~%s", head, key, key + n - tail);
}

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
	char line[1024], legend[512], key[320];
	int kw = key_width(s, w), cw = (w - kw - 1) / DESIGN_NHEAD, whole = 1;

	if (cw < 3)
		cw = 3;
	for (int j = 0; j < DESIGN_NHEAD; j++)
		whole &= (int)strlen(head_title[j]) <= cw - 1;
	for (int i = 0; i < s->nrows; i++)
		for (int j = 0; j < DESIGN_NHEAD; j++)
			if (isfinite(s->rows[i].effects[j]) && fabs(s->rows[i].effects[j]) > top[j])
				top[j] = fabs(s->rows[i].effects[j]);
	/* below the rows: the legend (abbreviated titles), the selected row's
	 * numbers and the skipped keys, each wrapped to the view's width */
	int n = 0;
	legend[0] = '\0';
	for (int j = 0; !whole && j < DESIGN_NHEAD; j++)
		n += snprintf(legend + n, sizeof legend - (size_t)n, "%s%s %s", j ? ", " : "",
		              head_abbr[j], design_metric_name(design_head[j]));
	line[0] = '\0';
	if (st->sel < s->nrows) {
		const design_sens_row *row = &s->rows[st->sel];
		n = snprintf(line, sizeof line, "%s = %.6g %s (%s):", row->key, row->value,
		             row->unit, row->difference);
		for (int j = 0; j < DESIGN_NHEAD && n > 0 && (size_t)n < sizeof line; j++) {
			if (isfinite(row->effects[j]))
				n += snprintf(line + n, sizeof line - (size_t)n, " %s %+.3g",
				              design_metric_name(design_head[j]), row->effects[j]);
			else
				n += snprintf(line + n, sizeof line - (size_t)n, " %s n/a",
				              design_metric_name(design_head[j]));
		}
	}
	char skipped[96];
	snprintf(skipped, sizeof skipped, "%d keys skipped (value 0 or out of bounds)",
	         s->nskipped);
	int nl = legend[0] ? draw_wrap_rows(legend, w - 2) : 0;
	int ne = draw_wrap_rows(line, w - 2), ns = s->nskipped ? draw_wrap_rows(skipped, w - 2) : 0;
	int rows = h - 2 - nl - ne - ns - 1;

	put_str(t, y0 + 1, x0 + 1, kw, "key (+1 %)", A_UNDERLINE);
	for (int j = 0; j < DESIGN_NHEAD; j++)
		put_str(t, y0 + 1, x0 + 1 + kw + j * cw, cw - 1, whole ? head_title[j] : head_abbr[j],
		        A_UNDERLINE);
	if (rows < 1)
		return;
	int first = st->sel < rows ? 0 : st->sel - rows + 1;
	for (int r = 0; r < rows && first + r < s->nrows; r++) {
		const design_sens_row *row = &s->rows[first + r];
		attr_t a = first + r == st->sel ? A_REVERSE : A_NORMAL;
		if (a != A_NORMAL)
			fill(y0 + 2 + r, x0 + 1, kw - 1, a);
		key_fit(row->key, kw - 1, key, sizeof key);
		put_str(t, y0 + 2 + r, x0 + 1, kw - 1, key, a);
		for (int j = 0; j < DESIGN_NHEAD; j++)
			bar(t, y0 + 2 + r, x0 + 1 + kw + j * cw, cw, row->effects[j], top[j], 0);
	}
	int y = y0 + h - nl - ne - ns;
	if (nl)
		y += draw_wrap(t, y, x0 + 1, w - 2, nl, legend, A_DIM);
	y += draw_wrap(t, y, x0 + 1, w - 2, ne, line, A_NORMAL);
	if (ns)
		draw_wrap(t, y, x0 + 1, w - 2, ns, skipped, A_DIM);
}

/* The objective after each evaluation: one column per evaluation (or per
 * group of them, their least), where the constraints were met, over a
 * labelled axis: the objective's value at the top, middle and bottom rows
 * (the value that row stands for), the evaluations below, 1 to N. */
static void
draw_history(const tui *t, const zmp_optimisation *o, int y0, int x0, int h, int w)
{
	double lo = HUGE_VAL, hi = -HUGE_VAL;
	int n = o->nhistory, ph = h - 2;
	char lab[3][32], buf[64];

	for (int i = 0; i < n; i++)
		if (isfinite(o->history[i])) {
			lo = fmin(lo, o->history[i]);
			hi = fmax(hi, o->history[i]);
		}
	if (n == 0 || ph < 2 || w < 16 || !(hi >= lo))
		return;
	if (hi == lo)
		hi = lo + 1;
	int mid = (ph - 1) / 2;   /* rows from the bottom */
	snprintf(lab[0], sizeof lab[0], "%.4g", hi);
	snprintf(lab[1], sizeof lab[1], "%.4g", lo + mid * (hi - lo) / (ph - 1));
	snprintf(lab[2], sizeof lab[2], "%.4g", lo);
	int gw = 0;
	for (int k = 0; k < 3; k++)
		if ((int)strlen(lab[k]) > gw)
			gw = (int)strlen(lab[k]);
	int px = x0 + gw + 1, pw = w - gw - 1;
	for (int r = 0; r < ph; r++) {
		int from_bottom = ph - 1 - r;
		const char *l = r == 0 ? lab[0] : from_bottom == 0 ? lab[2]
		              : from_bottom == mid && ph >= 5 ? lab[1] : NULL;
		if (l)
			put_str(t, y0 + r, x0 + gw - (int)strlen(l), (int)strlen(l), l, A_NORMAL);
		put_cp(t, y0 + r, px - 1, box_glyph(t, l ? 0x2524 : 0x2502, l ? '+' : '|'), A_DIM, 0);
	}
	put_cp(t, y0 + ph, px - 1, box_glyph(t, 0x2514, '+'), A_DIM, 0);
	for (int c = 0; c < pw; c++)
		put_cp(t, y0 + ph, px + c, box_glyph(t, 0x2500, '-'), A_DIM, 0);
	if (pw > n)
		pw = n;   /* one column an evaluation at most */
	for (int c = 0; c < pw; c++) {
		int a = c * n / pw, b = (c + 1) * n / pw;
		double v = NAN;
		for (int i = a; i < b || i == a; i++)
			if (i < n && isfinite(o->history[i]))
				v = isnan(v) ? o->history[i] : fmin(v, o->history[i]);
		if (isnan(v))
			continue;
		int rows = 1 + (int)lround((v - lo) / (hi - lo) * (ph - 1));
		for (int r = 0; r < rows; r++)
			put_cp(t, y0 + ph - 1 - r, px + c, box_glyph(t, 0x2588, '#'), 0, PAIR_BASE);
	}
	/* the evaluations: 1 under the first column, N under the last */
	put_str(t, y0 + ph + 1, px, 1, "1", A_NORMAL);
	snprintf(buf, sizeof buf, "%d", n);
	put_str(t, y0 + ph + 1, px + pw - (int)strlen(buf), (int)strlen(buf), buf, A_NORMAL);
	const char *name = "evaluation";
	if ((int)strlen(name) + 2 * (int)strlen(buf) + 4 <= pw)
		put_str(t, y0 + ph + 1, px + (pw - (int)strlen(name)) / 2, (int)strlen(name), name,
		        A_DIM);
}

static void
draw_optimum(const tui *t, const tui_design *st, int y0, int x0, int h, int w)
{
	const zmp_optimisation *o = st->opt;
	char line[512];
	int y = y0 + 1;

	/* every line wrapped to the view, never cut (80 columns) */
	snprintf(line, sizeof line, "%s%s: %.6g -> %.6g, %d evaluations, %s%s", o->objective,
	         o->has_band ? " (band)" : "", o->objective_start, o->objective_value,
	         o->evaluations, o->converged ? "converged" : "not converged",
	         o->feasible ? "" : ", INFEASIBLE");
	y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y, line, A_BOLD);
	for (int i = 0; i < o->nfree && y < y0 + h; i++) {
		snprintf(line, sizeof line, "  %s: %.6g -> %.6g  [%.6g, %.6g]", o->free[i].key,
		         o->start[i], o->optimum[i], o->free[i].lo, o->free[i].hi);
		y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y, line, A_NORMAL);
	}
	for (int i = 0; i < o->ncons && y < y0 + h; i++) {
		snprintf(line, sizeof line, "  %s: %.6g%s", o->cons[i].expr, o->cons[i].value,
		         o->cons[i].active ? " (active)" : "");
		y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y, line, A_NORMAL);
	}
	if (!st->opened && st->best && y < y0 + h)
		y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y,
		               "Enter: open the optimum as the variant", A_DIM);
	snprintf(line, sizeof line, "%s after each evaluation (constraints met):",
	         o->objective);
	if (y < y0 + h)
		y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y, line, A_DIM);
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
	y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y, line, A_BOLD);
	for (int i = 0; i < f->nkeys && y < y0 + h; i++) {
		snprintf(line, sizeof line, "  %s: %.6g -> %.6g +- %.3g", f->keys[i], f->start[i],
		         f->value[i], f->stderr_[i]);
		y += draw_wrap(t, y, x0 + 1, w - 2, y0 + h - y, line, A_NORMAL);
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
		draw_wrap(t, y0, x0 + 1, w - 2, h, line, A_BOLD);
		return;
	}
	if (st->sens) {
		snprintf(line, sizeof line, "sensitivity of the %s (%s, +-1 %%): b/v vehicle, "
		         "j/k, Esc", tui_vehicle_name(t, st->which),
		         st->simulated ? "simulated" : "analytic");
		if ((int)strlen(line) > w - 2)   /* the keys are in the message too */
			snprintf(line, sizeof line, "sensitivity of the %s (%s)",
			         tui_vehicle_name(t, st->which), st->simulated ? "simulated" : "analytic");
		put_str(t, y0, x0 + 1, w - 1, line, A_BOLD);
		draw_tornado(t, st, y0, x0, h, w);
	} else if (st->opt) {
		put_str(t, y0, x0 + 1, w - 1, "optimisation: Esc the plots", A_BOLD);
		draw_optimum(t, st, y0, x0, h, w);
	} else if (st->fit) {
		put_str(t, y0, x0 + 1, w - 1, "fit: Esc the plots (the curves: the variant)", A_BOLD);
		draw_fit(t, st, y0, x0, h, w);
	} else {
		draw_wrap(t, y0, x0 + 1, w - 2, h, st->ended && st->rc ? st->err.msg
		          : "no design analysis yet", A_NORMAL);
	}
}
