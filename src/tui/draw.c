/* draw.c - the designer's screen: the drawing primitives the panels share
 * (draw_int.h), the title, the trace view and draw_screen(), which lays the
 * panels out (editor: draw_editor.c, Bode plots: draw_plots.c, status and
 * command line, help: draw_status.c).
 *
 * Every frame is drawn whole from the state (erase, draw, refresh: curses
 * sends only what changed), so a resize or a new snapshot needs no special
 * path.  Nothing here computes physics: gains, phases, deltas and metrics
 * are read from the zmp_vehicle_result snapshots and the zmp_delta.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "report/columns.h"
#include "tui/draw_int.h"
#include "tui/plot.h"

#define MIN_COLS 80
#define MIN_ROWS 24

int
draw_init_colors(void)
{
	const char *nc = getenv("NO_COLOR");
	/* https://no-color.org: present and not empty means no colour */
	if (!has_colors() || (nc && *nc))
		return 0;
	start_color();
	use_default_colors();
	init_pair(PAIR_BASE, COLOR_CYAN, -1);
	init_pair(PAIR_VAR, COLOR_YELLOW, -1);
	init_pair(PAIR_BOTH, COLOR_GREEN, -1);
	init_pair(PAIR_ERR, COLOR_RED, -1);
	init_pair(PAIR_DIM, COLOR_BLUE, -1);
	{
		/* the extra curves' colours (PLOT_S_EXTRA*) */
		static const short xc[PLOT_NEXTRA] = { COLOR_MAGENTA, COLOR_RED, COLOR_GREEN,
		                                       COLOR_BLUE, COLOR_WHITE, COLOR_CYAN };
		for (int i = 0; i < PLOT_NEXTRA; i++)
			init_pair((short)(PAIR_EXTRA0 + i), xc[i], -1);
	}
	return 1;
}

int
draw_min_ok(int rows, int cols)
{
	return rows >= MIN_ROWS && cols >= MIN_COLS;
}

attr_t
pair_attr(const tui *t, int pair)
{
	return t->color && pair ? COLOR_PAIR(pair) : 0;
}

/* One cell: a Unicode glyph in UTF-8 mode, its ASCII stand-in otherwise. */
void
put_cp(const tui *t, int y, int x, uint32_t cp, attr_t attr, int pair)
{
	cchar_t cc;
	wchar_t wc[2] = { (wchar_t)cp, 0 };
	if (t->ascii && cp >= 0x80)
		wc[0] = '?';
	setcchar(&cc, wc, attr, (short)(t->color ? pair : 0), NULL);
	mvadd_wch(y, x, &cc);
}

uint32_t
box_glyph(const tui *t, uint32_t u, char a)
{
	return t->ascii ? (uint32_t)a : u;
}

/* The bytes of the UTF-8 character at S (1 for a byte that starts none):
 * in ASCII mode a name written in UTF-8 (a config is UTF-8 whatever the
 * locale) shows one '?' per character, not one per byte. */
static size_t
utf8_len(const char *s)
{
	const unsigned char *u = (const unsigned char *)s;
	size_t n = u[0] >= 0xf0 && u[0] < 0xf8 ? 4 : u[0] >= 0xe0 ? 3 : u[0] >= 0xc2 ? 2 : 1;
	if (u[0] < 0x80 || u[0] >= 0xf8)
		return 1;
	for (size_t i = 1; i < n; i++)
		if ((u[i] & 0xc0) != 0x80)
			return 1;
	return n;
}

/* UTF-8 text at (y, x), cut to W columns; returns the columns used.  In
 * ASCII mode anything outside 7-bit shows as '?', so no byte >= 0x80 of
 * ours (or of a file's text) reaches a non-UTF-8 terminal. */
int
put_str(const tui *t, int y, int x, int w, const char *s, attr_t attr)
{
	wchar_t buf[1024];
	int n = 0, col = 0;
	mbstate_t st;
	memset(&st, 0, sizeof st);
	if (w <= 0)
		return 0;
	while (*s && n < (int)(sizeof buf / sizeof buf[0]) - 1) {
		wchar_t wc;
		size_t k = t->ascii ? utf8_len(s) : mbrtowc(&wc, s, strlen(s), &st);
		if (t->ascii)
			wc = (unsigned char)*s < 0x80 ? (wchar_t)*s : L'?';
		else if (k == (size_t)-1 || k == (size_t)-2 || k == 0) {
			memset(&st, 0, sizeof st);
			wc = L'?';
			k = 1;
		}
		int cw = wcwidth(wc);
		if (cw < 0) {
			wc = L'?';
			cw = 1;
		}
		if (col + cw > w)
			break;
		buf[n++] = wc;
		col += cw;
		s += k;
	}
	buf[n] = 0;
	attr_t old;
	short op;
	attr_get(&old, &op, NULL);
	attrset(attr);
	mvaddnwstr(y, x, buf, n);
	attrset(old);
	(void)op;
	return col;
}

void
fill(int y, int x, int w, attr_t attr)
{
	attrset(attr);
	mvhline(y, x, ' ', w);
	attrset(A_NORMAL);
}

const char *
base_name(const char *path)
{
	const char *s = path ? strrchr(path, '/') : NULL;
	return s ? s + 1 : path ? path : "";
}

/* ---- title ------------------------------------------------------------ */

/* The name PATH goes by in the title: its file name, or with its folder
 * when OTHER has the same file name (two truck.cfg from two folders). */
static void
title_name(const char *path, const char *other, char *out, size_t len)
{
	const char *bn = base_name(path);
	if (other == NULL || strcmp(bn, base_name(other)) != 0 || bn == path) {
		snprintf(out, len, "%s", bn);
		return;
	}
	/* the last folder's name before the file's */
	const char *end = bn - 1, *p = end;
	while (p > path && p[-1] != '/')
		p--;
	snprintf(out, len, "%.*s/%s", (int)(end - p), p, bn);
}

static void
draw_title(const tui *t, int w)
{
	char buf[2048], bn[512], vn[512], bshort[512];
	const session *s = &t->ses;
	const zmp_config *b = s->c[SES_BASE].cfg, *v = s->c[SES_VAR].cfg;
	const char *bp = config_path(b), *vp = v ? config_path(v) : NULL;
	title_name(bp, vp, bn, sizeof bn);
	if (v)
		title_name(vp, bp, vn, sizeof vn);
	const char *bd = config_dirty(b) ? " [+]" : "", *vd = v && config_dirty(v) ? " [+]" : "";
	snprintf(bshort, sizeof bshort, "%s", bn);
	const char *pre = " zmptui - ";
	for (int pass = 0; pass < 3; pass++) {
		if (v)
			snprintf(buf, sizeof buf, "%sbaseline: %s%s  variant: %s%s", pre, bshort, bd,
			         vn, vd);
		else
			snprintf(buf, sizeof buf, "%sbaseline: %s%s", pre, bshort, bd);
		int over = (int)strlen(buf) - w;
		if (over <= 0 || !v)
			break;
		if (pass == 1) {
			/* still too long: the program's name goes before the files' */
			pre = " ";
			continue;
		}
		/* too long: the baseline's name gives way (cut in the middle), so
		 * the variant's stays in sight */
		int keep = (int)strlen(bn) - over - 1;
		if (keep < 6)
			keep = 6;
		if (keep >= (int)strlen(bn))
			continue;
		int head = keep / 2, tail = keep - head;
		snprintf(bshort, sizeof bshort, "%.*s~%s", head, bn, bn + strlen(bn) - tail);
	}
	fill(0, 0, w, A_REVERSE);
	put_str(t, 0, 0, w, buf, A_REVERSE);
}

/* ---- plots ------------------------------------------------------------ */

static attr_t
cell_attr(const tui *t, const plot_cell *c, int *pair)
{
	attr_t a = A_NORMAL;
	*pair = 0;
	switch (c->style) {
	case PLOT_S_SERIES0: *pair = PAIR_BASE; break;
	case PLOT_S_SERIES1: *pair = PAIR_VAR; a = A_BOLD; break;
	case PLOT_S_BOTH: *pair = PAIR_BOTH; a = A_BOLD; break;
	case PLOT_S_AXIS: a = A_DIM; break;
	case PLOT_S_CURSOR: a = A_DIM; break;
	case PLOT_S_LIMIT: *pair = PAIR_ERR; a = A_BOLD; break;
	case PLOT_S_MARK0: *pair = PAIR_BASE; break;
	case PLOT_S_MARK1: *pair = PAIR_VAR; break;
	case PLOT_S_MEASURED: *pair = PAIR_BOTH; a = A_BOLD; break;
	case PLOT_S_MEASURED_LOW: a = A_DIM; break;
	default:
		if (c->style >= PLOT_S_EXTRA0 && c->style < PLOT_S_EXTRA0 + PLOT_NEXTRA) {
			*pair = PAIR_EXTRA0 + (c->style - PLOT_S_EXTRA0);
			a = A_BOLD;
		}
		break;
	}
	if (c->cursor && (c->style == PLOT_S_SERIES0 || c->style == PLOT_S_SERIES1 ||
	                  c->style == PLOT_S_BOTH))
		a |= A_REVERSE;
	(void)t;
	return a;
}

void
blit(const tui *t, const plot_cell *cells, int y0, int x0, int w, int h)
{
	for (int r = 0; r < h; r++)
		for (int c = 0; c < w; c++) {
			const plot_cell *p = &cells[r * w + c];
			int pair;
			attr_t a = cell_attr(t, p, &pair);
			put_cp(t, y0 + r, x0 + c, p->ch, a | pair_attr(t, pair), pair);
		}
}

/* ---- the trace view ---------------------------------------------------- */

/* The time histories at the cursor's frequency, as sweep_trace() returned
 * them (jobs.c computes them off this thread); only units change here, to
 * the trace columns' shown units (report/columns.h; column 0 is t). */
typedef enum { TQ_STEER = 1, TQ_YZMP, TQ_ROLL, TQ_AY } trace_qty;

static double
trace_value(const zmp_trace *tr, trace_qty q, int i)
{
	return report_trace_column(tr, q)[i] * report_trace_cols[q].shown_scale;
}

/* A trace plot's title row: the quantity and unit (for y_zmp, the +-T/2
 * lines or, when they are off its scale, its size against T/2) and, with
 * LEGEND, the vehicles' legend.  Returns whether the +-T/2 lines go in. */
static int
draw_trace_title(const tui *t, trace_qty q, int y0, int x0, int w, int legend, int roomy)
{
	const zmp_trace *tr = t->trace.tr;
	const char *pm = t->ascii ? "+-" : "\xc2\xb1";
	const char *dash = t->ascii ? "-" : "\xe2\x95\x8c";
	char title[160];
	double t2 = 0;
	int ntr = 0;

	for (int k = 0; k < 2; k++)
		if (tr[k].n > 0) {
			ntr++;
			if (tr[k].half_track > t2)
				t2 = tr[k].half_track;
		}
	/* y_zmp's peak against T/2: the +-T/2 lines are drawn (and kept in
	 * range) when the signal comes within half of them or the window is
	 * tall enough for all four plots (ROOMY); else y_zmp is scaled
	 * to the signal (a 0.1 m signal between +-0.85 m lines in 7 rows is a
	 * flat line) and the title gives its size against T/2 */
	double peak = 0;
	for (int k = 0; k < 2; k++)
		for (int i = 0; i < tr[k].n; i++)
			if (fabs(tr[k].y_zmp[i]) > peak)
				peak = fabs(tr[k].y_zmp[i]);
	int lines_in = t2 > 0 && (peak >= 0.5 * t2 || roomy);
	int tn = snprintf(title, sizeof title, "%s %s", report_trace_cols[q].name,
	                  report_trace_cols[q].shown_unit);
	size_t room = sizeof title - (size_t)tn;
	if (q == TQ_YZMP && !lines_in && t2 > 0)
		snprintf(title + tn, room, "  max %.0f%% of T/2", 100 * peak / t2);
	else if (q == TQ_YZMP && ntr == 2 && fabs(tr[0].half_track - tr[1].half_track) > 1e-9)
		snprintf(title + tn, room, "  %s%s %sT/2 = %.3g / %.3g m: wheel lift", dash, dash, pm,
		         tr[0].half_track, tr[1].half_track);
	else if (q == TQ_YZMP)
		snprintf(title + tn, room, "  %s%s %sT/2 = %.3g m: wheel lift", dash, dash, pm, t2);
	put_str(t, y0, x0 + 1, w - 1, title, A_BOLD);
	if (legend && ntr > 0) {
		/* the legend on the first title's row: glyph, colour and window
		 * marker, so any one of them tells the vehicles apart */
		const char *lb = t->ascii ? "* : baseline" : "\xe2\xa0\x92\xe2\xa0\x92\xe2\x94\x8a baseline";
		const char *lv = t->ascii ? "o ! variant" : "\xe2\xa0\x92 \xe2\xa0\x82\xe2\x95\x8f variant";
		int nb = 12, nv = tr[1].n > 0 ? 12 : 0;
		int lx = x0 + w - nb - (nv ? nv + 1 : 0) - 1;
		if (lx > x0 + 12) {
			put_str(t, y0, lx, nb, lb, pair_attr(t, PAIR_BASE));
			if (nv)
				put_str(t, y0, lx + nb + 1, nv, lv, A_BOLD | pair_attr(t, PAIR_VAR));
		}
	}
	return lines_in;
}

void
time_plot_spec(const tui *t, plot_spec *spec, double tmax, int ph, int last)
{
	memset(spec, 0, sizeof *spec);
	spec->ymin = spec->ymax = NAN;
	spec->ascii = t->ascii;
	spec->xlinear = 1;
	spec->no_xaxis = !last;
	spec->xmin = 0;
	spec->xmax = tmax;
	/* a zero line helps a tall plot only; in two rows it hides the curve */
	spec->zero_line = ph - (last ? 2 : 0) >= 4;
}

void
time_plot_draw(const tui *t, const plot_spec *spec, int y0, int x0, int w, int ph, int last)
{
	plot_cell *cells = ph > 0 && w > 0 ? malloc((size_t)(w * ph) * sizeof *cells) : NULL;

	if (cells == NULL)
		return;
	plot_render(spec, cells, w, ph);
	blit(t, cells, y0 + 1, x0, w, ph);
	free(cells);
	if (last)
		put_str(t, y0 + ph, x0, PLOT_YLABEL_W - 1, "  t s", A_DIM);
}

/* One of the stacked plots: a title row, then the canvas; only the LAST
 * has the time axis and its labels. */
static void
draw_trace_plot(const tui *t, trace_qty q, int y0, int x0, int h, int w, int last, double tmax,
                int legend, int roomy)
{
	const zmp_trace *tr = t->trace.tr;
	int lines_in = draw_trace_title(t, q, y0, x0, w, legend, roomy);

	int ph = h - 1;
	plot_spec spec;
	time_plot_spec(t, &spec, tmax, ph, last);
	double *ys[2] = { NULL, NULL };
	/* the variant first: where the two windows coincide (they often do),
	 * the baseline's markers, drawn later, stay visible */
	for (int k = 1; k >= 0; k--) {
		if (tr[k].n <= 0 || (ys[k] = malloc((size_t)tr[k].n * sizeof(double))) == NULL)
			continue;
		for (int i = 0; i < tr[k].n; i++)
			ys[k][i] = trace_value(&tr[k], q, i);
		/* series slot = curve: glyph and colour follow the vehicle */
		spec.series[k] = (plot_series){ tr[k].t, ys[k], tr[k].n };
		/* the correlation window, in the vehicle's colour and glyph */
		if (spec.nvlines + 2 <= PLOT_MAX_LINES) {
			uint32_t ch = k == 0 ? 0x250a : 0x254f;   /* dashed light / heavy */
			char ach = k == 0 ? ':' : '!';
			uint8_t st = k == 0 ? PLOT_S_MARK0 : PLOT_S_MARK1;
			spec.vline[spec.nvlines++] = (plot_vline){ tr[k].t_start, ch, ach, st };
			spec.vline[spec.nvlines++] = (plot_vline){ tr[k].t_end, ch, ach, st };
		}
	}
	spec.nseries = spec.series[1].n > 0 ? 2 : spec.series[0].n > 0 ? 1 : 0;
	if (q == TQ_YZMP) {
		/* Scaled to the signal; the +-T/2 lines (wheel lift) in range
		 * when the signal comes within half of them, else the title says
		 * they are off the scale: a 0.1 m signal against +-0.85 m lines
		 * was a flat line. */
		double lo, hi;
		if (plot_data_range(&spec, &lo, &hi) < 0)
			lo = hi = 0;
		for (int k = 0; lines_in && k < 2 && spec.nhlines + 2 <= PLOT_MAX_LINES; k++) {
			if (tr[k].n <= 0 || (k == 1 && tr[0].n > 0 &&
			                     fabs(tr[0].half_track - tr[1].half_track) <= 1e-9))
				continue;
			double h2 = tr[k].half_track;
			spec.hline[spec.nhlines++] = (plot_hline){ h2, PLOT_S_LIMIT };
			spec.hline[spec.nhlines++] = (plot_hline){ -h2, PLOT_S_LIMIT };
			if (-h2 < lo) lo = -h2;
			if (h2 > hi) hi = h2;
		}
		spec.ymin = lo;
		spec.ymax = hi;
		spec.zero_line = 0;   /* the lines are the reference; 0 would clutter */
	}
	time_plot_draw(t, &spec, y0, x0, w, ph, last);
	free(ys[0]);
	free(ys[1]);
}

static void
draw_trace_readout(const tui *t, int y, int x0, int w, int nlines)
{
	const session *s = &t->ses;
	const ses_curve *b = &s->c[SES_BASE], *v = &s->c[SES_VAR];
	char l[256];
	double f = tui_cursor_freq(t);
	zmp_point p;

	/* "peak" is the engine's peak_margin, 2 max|y_zmp| / T over the
	 * correlation window (1: wheel lift) */
	if (f <= 0 || results_point_at(&b->res, f, &p) != 0)
		return;
	snprintf(l, sizeof l, "%s %.3g Hz  base peak %.0f%% of T/2  %.2f dB%s",
	         t->ascii ? "@" : "\xe2\x96\xb8", f, p.peak_margin * 100, p.gain_db,
	         p.state == ZMP_PT_SIMULATED ? "" : p.state == ZMP_PT_FAILED ?
	         " (failed)" : " (analytic)");
	put_str(t, y, x0 + 1, w - 1, l, pair_attr(t, PAIR_BASE));
	if (nlines < 2 || !v->have_res)
		return;
	if (results_point_at(&v->res, f, &p) != 0)
		snprintf(l, sizeof l, "  var: %.3g Hz is outside its band", f);
	else
		snprintf(l, sizeof l, "  var  peak %.0f%% of T/2  %.2f dB%s",
		         p.peak_margin * 100, p.gain_db,
		         p.state == ZMP_PT_SIMULATED ? "" : " (analytic)");
	put_str(t, y + 1, x0 + 1, w - 1, l, A_BOLD | pair_attr(t, PAIR_VAR));
}

enum { TRACE_MIN_ROWS = 4 };

/* How many of the four plots fit in H rows (a title and TRACE_MIN_ROWS
 * each, after the header, the readout and the time axis). */
static int
trace_fit(int h, int has_var)
{
	int canvas = h - 1 - (has_var ? 2 : 1) - 2;
	int n = canvas / (1 + TRACE_MIN_ROWS);
	return n > 4 ? 4 : n;
}

static int
trace_all_fit(int h, int has_var)
{
	return trace_fit(h, has_var) >= 4;
}

static void
draw_trace_view(const tui *t, int y0, int x0, int h, int w)
{
	const session *s = &t->ses;
	const tui_trace *tv = &t->trace;
	int has_var = s->c[SES_VAR].cfg != NULL && s->c[SES_VAR].have_res;
	int nread = has_var ? 2 : 1;
	char hdr[256];
	int n;

	n = snprintf(hdr, sizeof hdr, "time history");
	if (tv->have && n > 0 && tui_trace_chirp(t)) {
		const zmp_test *ct = &s->c[SES_BASE].res.test;
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, " of the chirp, %.4g-%.4g Hz in %.4g s",
		              ct->f_min / 2, 2 * ct->f_max, ct->sweep_time);
	} else if (tv->have && n > 0)
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, " at %.4g Hz", tv->freq_hz);
	int all = trace_all_fit(h, has_var);
	if (!trace_current(t) && n > 0)
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, "%scomputing %.4g Hz...",
		              tv->have ? "  " : " ", tui_cursor_freq(t));
	else if (tv->have && n > 0)
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, all ? "  (t: Bode plots)" :
		              " (t: Bode; ]: more)");
	put_str(t, y0, x0 + 1, w - 1, hdr, A_BOLD);
	draw_trace_readout(t, y0 + h - nread, x0, w, nread);
	if (!tv->have) {
		if (tv->error[0] && trace_current(t)) {
			put_str(t, y0 + 2, x0 + 1, w - 1, "no trace:", A_BOLD);
			put_str(t, y0 + 3, x0 + 1, w - 1, tv->error, A_BOLD | pair_attr(t, PAIR_ERR));
		}
		return;
	}
	/* Rows: the header, the readout, the shared time axis and its labels,
	 * then per plot a title and at least TRACE_MIN_ROWS of canvas.  When
	 * not all four fit (80x24), y_zmp - the one the view is for - and as
	 * many of the others as fit, ']' / '[' cycling which. */
	int canvas = h - 1 - nread - 2;
	int nfit = trace_fit(h, has_var);
	if (nfit < 1) {
		put_str(t, y0 + 2, x0 + 1, w - 1, "(window too small for the trace view)", A_DIM);
		return;
	}
	trace_qty shown[4];
	int ns = 0, first = ((t->trace_top % 3) + 3) % 3;
	if (nfit == 4) {
		shown[ns++] = TQ_STEER;
		shown[ns++] = TQ_YZMP;
		shown[ns++] = TQ_ROLL;
		shown[ns++] = TQ_AY;
	} else {
		/* in their usual order: y_zmp after steer, before roll and a_y */
		int pick[3] = { 0, 0, 0 };
		for (int i = 0; i < nfit - 1; i++)
			pick[(first + i) % 3] = 1;
		if (pick[0])
			shown[ns++] = TQ_STEER;
		shown[ns++] = TQ_YZMP;
		if (pick[1])
			shown[ns++] = TQ_ROLL;
		if (pick[2])
			shown[ns++] = TQ_AY;
	}
	int rows = canvas - ns;
	int other = ns > 1 ? rows * 2 / (3 * ns - 1) : 0;   /* y_zmp: 2.5 shares */
	if (nfit == 4)
		other = rows * 2 / 9;
	if (other < 2)
		other = 2;
	int yz = rows - other * (ns - 1);
	double tmax = 0;
	for (int k = 0; k < 2; k++)
		if (tv->tr[k].n > 0 && tv->tr[k].t[tv->tr[k].n - 1] > tmax)
			tmax = tv->tr[k].t[tv->tr[k].n - 1];
	if (!(tmax > 0))
		tmax = 1;
	int y = y0 + 1;
	for (int i = 0; i < ns; i++) {
		int ch = shown[i] == TQ_YZMP ? yz : other;
		int last = i == ns - 1;
		draw_trace_plot(t, shown[i], y, x0, 1 + ch + (last ? 2 : 0), w, last, tmax, i == 0,
		                nfit == 4);
		y += 1 + ch;
	}
}

/* Below MIN_COLS x MIN_ROWS: say so - and still show a question that
 * waits for its answer, or the message, so y/n is never typed blind. */
static void
draw_too_small(const tui *t, int rows, int cols)
{
	char a[64], b[64];
	snprintf(a, sizeof a, "terminal too small: %dx%d", cols, rows);
	snprintf(b, sizeof b, "zmptui needs %dx%d", MIN_COLS, MIN_ROWS);
	int y = rows / 2 - 1;
	put_str(t, y < 0 ? 0 : y, 0, cols, a, A_BOLD);
	if (rows > 1)
		put_str(t, y + 1 < rows ? y + 1 : 0, 0, cols, b, A_NORMAL);
	if (rows > 2)
		put_str(t, y + 2 < rows ? y + 2 : 0, 0, cols,
		        t->mode == MODE_CONFIRM ? "(answer y or n below)" : "(q quits)", A_DIM);
	if (t->mode == MODE_CONFIRM && rows > 4) {
		/* the question over the last rows, whole, wrapped at blanks */
		const char *q = t->prompt.question;
		int first = y + 3, n = 0;
		const char *line[16];
		int len[16];
		while (*q && n < 16) {
			int k = (int)strlen(q);
			if (k > cols) {
				k = cols;
				while (k > cols / 2 && q[k] != ' ')
					k--;
				if (q[k] != ' ')
					k = cols;
			}
			line[n] = q;
			len[n++] = k;
			q += k;
			while (*q == ' ')
				q++;
		}
		if (n > rows - first)
			n = rows - first;
		for (int i = 0; i < n; i++) {
			char buf[sizeof t->prompt.question];
			snprintf(buf, sizeof buf, "%.*s", len[i], line[i]);
			put_str(t, rows - n + i, 0, cols, buf, A_BOLD);
		}
	}
	curs_set(0);
	refresh();
}

void
draw_screen(const tui *t)
{
	int rows = LINES, cols = COLS;
	draw_cursor cur = { -1, -1 };

	erase();
	if (t->too_small) {
		draw_too_small(t, rows, cols);
		return;
	}
	int ew = draw_editor_width(cols);
	int mh = rows - 3;
	draw_title(t, cols);
	draw_editor(t, 1, 0, mh, ew, &cur);
	for (int y = 1; y <= mh; y++)
		put_cp(t, y, ew, box_glyph(t, 0x2502, '|'), A_DIM, 0);
	if (t->design_view && t->design)
		draw_design_view(t, 1, ew + 1, mh, cols - ew - 1);
	else if (t->study_view && t->study)
		draw_study_view(t, 1, ew + 1, mh, cols - ew - 1);
	else if (t->man_view && manjob_kind(t) == MANJOB_FMVSS126)
		draw_fmvss126_view(t, 1, ew + 1, mh, cols - ew - 1);
	else if (t->man_view)
		draw_manoeuvre_view(t, 1, ew + 1, mh, cols - ew - 1);
	else if (t->amp_view && t->ses.c[SES_BASE].have_res)
		draw_amp_view(t, 1, ew + 1, mh, cols - ew - 1);
	else if (t->trace_view && t->ses.c[SES_BASE].have_res)
		draw_trace_view(t, 1, ew + 1, mh, cols - ew - 1);
	else
		draw_plots(t, 1, ew + 1, mh, cols - ew - 1);
	draw_status(t, rows - 2, cols);
	draw_cmdline(t, rows - 1, cols, &cur);
	if (t->mode == MODE_HELP)
		draw_help(t, rows, cols);
	if (cur.y >= 0 && t->mode != MODE_HELP) {
		move(cur.y, cur.x < cols ? cur.x : cols - 1);
		curs_set(1);
	} else
		curs_set(0);
	refresh();
}
