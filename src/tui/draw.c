/* draw.c - the designer's panels, drawn from the session's results.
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
#include "tui/plot.h"

#define MIN_COLS 80
#define MIN_ROWS 24

enum { PAIR_BASE = 1, PAIR_VAR, PAIR_BOTH, PAIR_ERR, PAIR_DIM };

void
draw_init_colors(tui *t)
{
	const char *nc = getenv("NO_COLOR");
	/* https://no-color.org: present and not empty means no colour */
	t->color = has_colors() && !(nc && *nc);
	if (!t->color)
		return;
	start_color();
	use_default_colors();
	init_pair(PAIR_BASE, COLOR_CYAN, -1);
	init_pair(PAIR_VAR, COLOR_YELLOW, -1);
	init_pair(PAIR_BOTH, COLOR_GREEN, -1);
	init_pair(PAIR_ERR, COLOR_RED, -1);
	init_pair(PAIR_DIM, COLOR_BLUE, -1);
}

int
draw_min_ok(int rows, int cols)
{
	return rows >= MIN_ROWS && cols >= MIN_COLS;
}

static attr_t
pair_attr(const tui *t, int pair)
{
	return t->color && pair ? COLOR_PAIR(pair) : 0;
}

/* One cell: a Unicode glyph in UTF-8 mode, its ASCII stand-in otherwise. */
static void
put_cp(const tui *t, int y, int x, uint32_t cp, attr_t attr, int pair)
{
	cchar_t cc;
	wchar_t wc[2] = { (wchar_t)cp, 0 };
	if (t->ascii && cp >= 0x80)
		wc[0] = '?';
	setcchar(&cc, wc, attr, (short)(t->color ? pair : 0), NULL);
	mvadd_wch(y, x, &cc);
}

static uint32_t
box_glyph(const tui *t, uint32_t u, char a)
{
	return t->ascii ? (uint32_t)a : u;
}

/* UTF-8 text at (y, x), cut to W columns; returns the columns used.  In
 * ASCII mode anything outside 7-bit shows as '?', so no byte >= 0x80 of
 * ours (or of a file's text) reaches a non-UTF-8 terminal. */
static int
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
		size_t k = t->ascii ? 1 : mbrtowc(&wc, s, strlen(s), &st);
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

static void
fill(int y, int x, int w, attr_t attr)
{
	attrset(attr);
	mvhline(y, x, ' ', w);
	attrset(A_NORMAL);
}

static const char *
base_name(const char *path)
{
	const char *s = path ? strrchr(path, '/') : NULL;
	return s ? s + 1 : path ? path : "";
}

/* ---- title ------------------------------------------------------------ */

static void
draw_title(tui *t, int w)
{
	char buf[1024];
	const session *s = &t->ses;
	const zmp_config *b = s->c[SES_BASE].cfg, *v = s->c[SES_VAR].cfg;
	int n = snprintf(buf, sizeof buf, " zmptui - baseline: %s%s", base_name(config_path(b)),
	                 config_dirty(b) ? " [+]" : "");
	if (v && n >= 0 && (size_t)n < sizeof buf)
		snprintf(buf + n, sizeof buf - (size_t)n, "  variant: %s%s",
		         base_name(config_path(v)), config_dirty(v) ? " [+]" : "");
	fill(0, 0, w, A_REVERSE);
	put_str(t, 0, 0, w, buf, A_REVERSE);
}

/* ---- parameter editor ------------------------------------------------- */

typedef struct erow {
	int key;                   /* index for config_key_at, -1 for a header */
	char label[ZMP_NAME_MAX + 48];
} erow;

static int
editor_rows(const zmp_config *c, erow **out)
{
	int nk = config_nkeys(c), n = 0;
	erow *r = calloc((size_t)(2 * nk + 4), sizeof *r);
	char group[ZMP_NAME_MAX + 48] = "";
	if (r == NULL)
		return 0;
	for (int i = 0; i < nk; i++) {
		zmp_keyinfo ki;
		char g[ZMP_NAME_MAX + 48];
		if (config_key_at(c, i, &ki) < 0)
			continue;
		const char *label = ki.key;
		if (strcmp(ki.section, "payload") == 0) {
			/* "payload.rack.mass": group "[payload rack]", label "mass" */
			const char *name = ki.key + strlen("payload.");
			const char *dot = strrchr(name, '.');
			int len = dot ? (int)(dot - name) : (int)strlen(name);
			snprintf(g, sizeof g, "[payload %.*s]", len, name);
			label = dot ? dot + 1 : name;
		} else
			snprintf(g, sizeof g, "[%s]", ki.section);
		if (strcmp(g, group) != 0) {
			snprintf(group, sizeof group, "%s", g);
			r[n].key = -1;
			snprintf(r[n].label, sizeof r[n].label, "%s", g);
			n++;
		}
		r[n].key = i;
		snprintf(r[n].label, sizeof r[n].label, "%.*s", (int)sizeof r[n].label - 1, label);
		n++;
	}
	*out = r;
	return n;
}

static int
editor_info_lines(const tui *t, char lines[][128], int max)
{
	const session *s = &t->ses;
	const ses_curve *c = &s->c[t->shown];
	int n = 0;

	if (c->cfg == NULL)
		return 0;
	if (!c->have_res) {
		if (c->error[0]) {
			/* wrap the engine's message over the lines we have */
			const char *m = c->error;
			while (*m && n < max) {
				snprintf(lines[n++], 128, "%.34s", m);
				m += strlen(m) < 34 ? strlen(m) : 34;
			}
		}
		return n;
	}
	const zmp_vehicle_result *r = &c->res;
	const zmp_derived *d = &r->derived;
	const zmp_metrics *m = &r->metrics;
	const char *deg = t->ascii ? " deg" : "\xc2\xb0";
	snprintf(lines[n++], 128, "m %.0f kg  m_s %.0f kg  h %.3f m", d->m, d->ms, d->h);
	snprintf(lines[n++], 128, "h_s %.3f m  SSF %.3f  a %.3f m", d->hs, d->ssf, d->a);
	snprintf(lines[n++], 128, "roll mode %.2f Hz  zeta %.2f", m->roll_freq_hz,
	         m->roll_damping_ratio);
	snprintf(lines[n++], 128, "dc %.1f dB  peak %.1f dB @%.2g Hz", m->dc_gain_db,
	         m->peak_gain_db, m->peak_freq_hz);
	snprintf(lines[n++], 128, "notch %.1f dB @%.3g Hz", m->notch_gain_db, m->notch_freq_hz);
	snprintf(lines[n++], 128, "critical steer %.2f%s @%.3g Hz", m->critical_steer_deg,
	         deg, m->critical_freq_hz);
	if (s->have_delta && n < max && s->c[SES_BASE].have_res && s->c[SES_VAR].have_res) {
		const zmp_metrics *mb = &s->c[SES_BASE].res.metrics, *mv = &s->c[SES_VAR].res.metrics;
		snprintf(lines[n++], 128, "delta dc %+.1f dB, notch %.3g%s%.3g Hz",
		         s->delta.metrics.dc_gain_db, mb->notch_freq_hz,
		         t->ascii ? "->" : "\xe2\x86\x92", mv->notch_freq_hz);
	}
	if (c->error[0] && n < max)
		snprintf(lines[n++], 128, "! %.120s", c->error);
	return n < max ? n : max;
}

static void
draw_editor(tui *t, int y0, int x0, int h, int w)
{
	session *s = &t->ses;
	const zmp_config *c = tui_shown_config(t);
	int focus = t->panel == PANEL_EDITOR && t->mode != MODE_HELP;

	/* header: whose parameters; brackets, not only reverse video, say which */
	char hdr[128];
	int has_var = s->c[SES_VAR].cfg != NULL;
	snprintf(hdr, sizeof hdr, " %s  %s", t->shown == SES_BASE ? "[Baseline]" : "Baseline",
	         has_var ? (t->shown == SES_VAR ? "[Variant]" : "Variant") : "(no variant)");
	put_str(t, y0, x0, w, hdr, focus ? A_BOLD : A_NORMAL);
	if (has_var)
		put_str(t, y0, x0 + w - 4, 4, " (v)", A_DIM);

	char info[10][128];
	int ninfo = editor_info_lines(t, info, 8);
	int list_h = h - 1 - (ninfo + 1);
	if (list_h < 3) {
		ninfo = 0;
		list_h = h - 1;
	}

	erow *rows = NULL;
	int nrows = c ? editor_rows(c, &rows) : 0;
	int nk = c ? config_nkeys(c) : 0;
	if (t->sel >= nk)
		t->sel = nk - 1;
	if (t->sel < 0)
		t->sel = 0;
	int selrow = 0;
	for (int i = 0; i < nrows; i++)
		if (rows[i].key == t->sel)
			selrow = i;
	/* keep the selection visible, with its group header when it fits */
	if (selrow - 1 < t->top)
		t->top = selrow > 0 && rows[selrow - 1].key < 0 ? selrow - 1 : selrow;
	if (selrow >= t->top + list_h)
		t->top = selrow - list_h + 1;
	if (t->top > nrows - list_h)
		t->top = nrows - list_h;
	if (t->top < 0)
		t->top = 0;

	int vw = 15;                         /* value column */
	int kw = w - vw - 3;                 /* marker, key, edited mark */
	for (int i = 0; i < list_h && t->top + i < nrows; i++) {
		const erow *r = &rows[t->top + i];
		int y = y0 + 1 + i;
		if (r->key < 0) {
			put_str(t, y, x0 + 1, w - 1, r->label, A_BOLD);
			continue;
		}
		zmp_keyinfo ki;
		char val[256] = "";
		if (config_key_at(c, r->key, &ki) < 0)
			continue;
		config_get_text(c, ki.key, val, sizeof val);
		int sel = r->key == t->sel;
		attr_t a = sel && focus ? A_REVERSE : A_NORMAL;
		if (sel)
			fill(y, x0, w, a);
		put_str(t, y, x0, 1, sel ? ">" : " ", a);
		char label[ZMP_NAME_MAX + 64];
		size_t ll = strlen(r->label);
		if ((int)ll > kw - 1 && kw > 8) {
			/* cut in the middle, visibly: the ends tell keys apart
			 * (cornering_stiffness_front / _rear) */
			int head = (kw - 2) / 2, tail = kw - 2 - head;
			snprintf(label, sizeof label, "%.*s~%s", head, r->label,
			         r->label + ll - tail);
		} else
			snprintf(label, sizeof label, "%s", r->label);
		put_str(t, y, x0 + 1 + (strncmp(ki.key, "payload.", 8) == 0), kw, label, a);
		if (ki.edited)
			put_str(t, y, x0 + w - vw - 2, 1, "*", a | A_BOLD);
		if (sel && t->mode == MODE_EDIT) {
			t->edit_y = y;
			t->edit_x = x0 + w - vw - 1;
			t->edit_w = vw + 1;
		} else
			put_str(t, y, x0 + w - vw - 1, vw + 1, val,
			        a | (ki.from_include && !ki.edited ? A_DIM : 0));
	}
	free(rows);

	if (ninfo > 0) {
		int y = y0 + h - ninfo - 1;
		for (int x = x0; x < x0 + w; x++)
			put_cp(t, y, x, box_glyph(t, 0x2500, '-'), A_DIM, 0);
		put_str(t, y, x0 + 1, w - 2, t->ses.c[t->shown].have_res ? " derived, metrics " : " ",
		        A_DIM);
		for (int i = 0; i < ninfo; i++)
			put_str(t, y + 1 + i, x0 + 1, w - 1, info[i],
			        info[i][0] == '!' ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
	}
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
	default: break;
	}
	if (c->cursor && (c->style == PLOT_S_SERIES0 || c->style == PLOT_S_SERIES1 ||
	                  c->style == PLOT_S_BOTH))
		a |= A_REVERSE;
	(void)t;
	return a;
}

static void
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

typedef enum { PLOT_GAIN, PLOT_PHASE, PLOT_DELTA } plot_kind;

static void
draw_one_plot(tui *t, plot_kind kind, int y0, int x0, int h, int w)
{
	const session *s = &t->ses;
	const ses_curve *b = &s->c[SES_BASE], *v = &s->c[SES_VAR];
	static const char *const titles[] = {
		"gain dB re 1 m/rad", "phase deg", "delta gain dB (variant - baseline)"
	};
	put_str(t, y0, x0 + 1, w - 1, titles[kind], A_BOLD);
	if (kind == PLOT_GAIN) {
		/* legend: glyph and colour, so either alone tells them apart */
		const char *lb = t->ascii ? "* baseline" : "\xe2\xa0\x92\xe2\xa0\x92 baseline";
		const char *lv = t->ascii ? "o variant" : "\xe2\xa0\x92 \xe2\xa0\x82variant";
		int lx = x0 + w - 11 - (v->have_res ? 12 : 0);
		if (lx > x0 + 20) {
			put_str(t, y0, lx, 11, lb, pair_attr(t, PAIR_BASE));
			if (v->have_res)
				put_str(t, y0, lx + 12, 11, lv, A_BOLD | pair_attr(t, PAIR_VAR));
		}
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
	if (b->have_res && t->fcur >= 0 && t->fcur < b->res.npoints)
		spec.cursor_x = b->res.points[t->fcur].freq_hz;

	plot_cell *cells = malloc((size_t)(w * ph) * sizeof *cells);
	if (cells) {
		plot_render(&spec, cells, w, ph);
		blit(t, cells, y0 + 1, x0, w, ph);
		free(cells);
	}
	for (int k = 0; k < 2; k++) {
		free(xs[k]);
		free(ys[k]);
	}
}

static int
nearest_point(const zmp_vehicle_result *r, double f)
{
	int best = -1;
	double bd = INFINITY;
	for (int i = 0; i < r->npoints; i++) {
		double d = fabs(log(r->points[i].freq_hz / f));
		if (d < bd) {
			bd = d;
			best = i;
		}
	}
	return best;
}

static void
draw_readout(tui *t, int y, int x0, int w, int nlines)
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
	if (t->fcur >= b->res.npoints)
		t->fcur = b->res.npoints - 1;
	if (t->fcur < 0)
		t->fcur = 0;
	const zmp_point *p = &b->res.points[t->fcur];
	snprintf(l1, sizeof l1, "%s %.3g Hz  base %.2f dB %.1f%s %s", t->ascii ? "@" : "\xe2\x96\xb8",
	         p->freq_hz, p->gain_db, p->phase_deg, deg,
	         p->state == ZMP_PT_SIMULATED ? "(sim)" : p->state == ZMP_PT_FAILED ?
	         "(failed)" : "(analytic)");
	put_str(t, y, x0 + 1, w - 1, l1, pair_attr(t, PAIR_BASE));
	if (nlines < 2 || !v->have_res)
		return;
	int j = nearest_point(&v->res, p->freq_hz);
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

static void
draw_plots(tui *t, int y0, int x0, int h, int w)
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
	if (has_var && ph >= 3 * 9) {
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

/* One of the four stacked plots: a title row, then the canvas; only the
 * LAST has the time axis and its labels. */
static void
draw_trace_plot(tui *t, trace_qty q, int y0, int x0, int h, int w, int last, double tmax)
{
	const zmp_trace *tr = t->trace.tr;
	const char *pm = t->ascii ? "+-" : "\xc2\xb1";
	char title[160];
	double t2 = 0;
	int ntr = 0;

	for (int k = 0; k < 2; k++)
		if (tr[k].n > 0) {
			ntr++;
			if (tr[k].half_track > t2)
				t2 = tr[k].half_track;
		}
	int tn = snprintf(title, sizeof title, "%s %s", report_trace_cols[q].name,
	                  report_trace_cols[q].shown_unit);
	if (q == TQ_YZMP) {
		if (ntr == 2 && fabs(tr[0].half_track - tr[1].half_track) > 1e-9)
			snprintf(title + tn, sizeof title - (size_t)tn, "  %s%s %sT/2 = %.3g / %.3g m: wheel lift",
			         t->ascii ? "-" : "\xe2\x95\x8c", t->ascii ? "-" : "\xe2\x95\x8c", pm,
			         tr[0].half_track, tr[1].half_track);
		else
			snprintf(title + tn, sizeof title - (size_t)tn, "  %s%s %sT/2 = %.3g m: wheel lift",
			         t->ascii ? "-" : "\xe2\x95\x8c", t->ascii ? "-" : "\xe2\x95\x8c", pm, t2);
	}
	put_str(t, y0, x0 + 1, w - 1, title, A_BOLD);
	if (q == TQ_STEER && ntr > 0) {
		/* the legend on the shortest title's row: glyph, colour and window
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

	int ph = h - 1;
	plot_spec spec;
	memset(&spec, 0, sizeof spec);
	spec.ymin = spec.ymax = NAN;
	spec.ascii = t->ascii;
	spec.xlinear = 1;
	spec.no_xaxis = !last;
	spec.xmin = 0;
	spec.xmax = tmax;
	/* a zero line helps a tall plot only; in two rows it hides the curve */
	spec.zero_line = ph - (last ? 2 : 0) >= 4;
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
		/* +-T/2 always in range: the distance to the lines is the point */
		double lo, hi;
		if (plot_data_range(&spec, &lo, &hi) < 0)
			lo = hi = 0;
		for (int k = 0; k < 2 && spec.nhlines + 2 <= PLOT_MAX_LINES; k++) {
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
	plot_cell *cells = ph > 0 ? malloc((size_t)(w * ph) * sizeof *cells) : NULL;
	if (cells) {
		plot_render(&spec, cells, w, ph);
		blit(t, cells, y0 + 1, x0, w, ph);
		free(cells);
		if (last)
			put_str(t, y0 + ph, x0, PLOT_YLABEL_W - 1, "  t s", A_DIM);
	}
	free(ys[0]);
	free(ys[1]);
}

static void
draw_trace_readout(tui *t, int y, int x0, int w, int nlines)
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

static void
draw_trace_view(tui *t, int y0, int x0, int h, int w)
{
	const session *s = &t->ses;
	const tui_trace *tv = &t->trace;
	int has_var = s->c[SES_VAR].cfg != NULL && s->c[SES_VAR].have_res;
	int nread = has_var ? 2 : 1;
	char hdr[256];
	int n;

	n = snprintf(hdr, sizeof hdr, "time history");
	if (tv->have && n > 0)
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, " at %.4g Hz", tv->freq_hz);
	if (!trace_current(t) && n > 0)
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, "%scomputing %.4g Hz...",
		              tv->have ? "  " : " ", tui_cursor_freq(t));
	else if (tv->have && n > 0)
		n += snprintf(hdr + n, sizeof hdr - (size_t)n, "  (t: Bode plots)");
	put_str(t, y0, x0 + 1, w - 1, hdr, A_BOLD);
	draw_trace_readout(t, y0 + h - nread, x0, w, nread);
	if (!tv->have) {
		if (tv->error[0] && trace_current(t)) {
			put_str(t, y0 + 2, x0 + 1, w - 1, "no trace:", A_BOLD);
			put_str(t, y0 + 3, x0 + 1, w - 1, tv->error, A_BOLD | pair_attr(t, PAIR_ERR));
		}
		return;
	}
	/* rows: the header, four titles, the shared time axis and its labels;
	 * y_zmp, the one the view is for, gets the rest after the others' share */
	int canvas = h - 1 - nread - 4 - 2;
	int other = canvas * 2 / 9 > 2 ? canvas * 2 / 9 : 2;
	int yz = canvas - 3 * other;
	if (yz < 2) {
		put_str(t, y0 + 2, x0 + 1, w - 1, "(window too small for the trace view)", A_DIM);
		return;
	}
	double tmax = 0;
	for (int k = 0; k < 2; k++)
		if (tv->tr[k].n > 0 && tv->tr[k].t[tv->tr[k].n - 1] > tmax)
			tmax = tv->tr[k].t[tv->tr[k].n - 1];
	if (!(tmax > 0))
		tmax = 1;
	int y = y0 + 1;
	draw_trace_plot(t, TQ_STEER, y, x0, 1 + other, w, 0, tmax);
	y += 1 + other;
	draw_trace_plot(t, TQ_YZMP, y, x0, 1 + yz, w, 0, tmax);
	y += 1 + yz;
	draw_trace_plot(t, TQ_ROLL, y, x0, 1 + other, w, 0, tmax);
	y += 1 + other;
	draw_trace_plot(t, TQ_AY, y, x0, 1 + other + 2, w, 1, tmax);
}

/* A message too long for the bottom line (the engine's explanations often
 * are, at 80 columns) takes the status row too: the byte offset where its
 * second line starts - at a space in the second half of the first W bytes,
 * never inside a UTF-8 character - or 0 when it fits on one line. */
static size_t
msg_split(const char *msg, int w)
{
	size_t n = strlen(msg), cut;

	if (w < 20 || n <= (size_t)w - 1)
		return 0;
	cut = (size_t)w - 1;
	while (cut > (size_t)w / 2 && msg[cut] != ' ')
		cut--;
	if (msg[cut] != ' ') {
		cut = (size_t)w - 1;
		while (cut > 0 && (msg[cut] & 0xC0) == 0x80)
			cut--;
	}
	return cut;
}

int
draw_msg_two_lines(const tui *t, int w)
{
	return t->mode != MODE_COMMAND && t->mode != MODE_CONFIRM && t->msg[0] &&
	       msg_split(t->msg, w) > 0;
}

/* ---- status and command line ------------------------------------------ */

static void
curve_state(const ses_curve *c, char *buf, size_t len)
{
	if (c->cfg == NULL)
		snprintf(buf, len, "-");
	else if (!c->have_res)
		snprintf(buf, len, "error");
	else if (c->error[0] && c->res.nfailed)
		snprintf(buf, len, "%d failed", c->res.nfailed);
	else if (c->res.nsimulated == c->res.npoints)
		snprintf(buf, len, "simulated");
	else if (c->cancelled)
		snprintf(buf, len, "analytic (cancelled %d/%d)", c->res.nsimulated, c->res.npoints);
	else
		snprintf(buf, len, "analytic %d/%d", c->res.nsimulated, c->res.npoints);
}

static void
draw_status(tui *t, int y, int w)
{
	const session *s = &t->ses;
	char left[512], sb[64], sv[64], right[256] = "";
	int done, total;
	session_progress(s, &done, &total);
	char bar[32];
	int bw = 16, k = total ? done * bw / total : 0;
	for (int i = 0; i < bw; i++)
		bar[i] = i < k ? '#' : '.';
	bar[bw] = '\0';
	curve_state(&s->c[SES_BASE], sb, sizeof sb);
	curve_state(&s->c[SES_VAR], sv, sizeof sv);
	if (s->c[SES_VAR].cfg)
		snprintf(left, sizeof left, " sweep [%s] %d/%d  baseline %s, variant %s", bar,
		         done, total, sb, sv);
	else
		snprintf(left, sizeof left, " sweep [%s] %d/%d  baseline %s", bar, done, total, sb);
	if (jobs_exporting(t))
		/* the export's own words: it is what the user waits for */
		snprintf(right, sizeof right, "exporting... ");
	else if (session_dirty(s))
		snprintf(right, sizeof right, "edited: %s (unsaved) ", s->last_edit);
	if (draw_msg_two_lines(t, w)) {
		char head[sizeof t->msg];
		size_t cut = msg_split(t->msg, w);
		memcpy(head, t->msg, cut);
		head[cut] = '\0';
		fill(y, 0, w, A_NORMAL);
		put_str(t, y, 0, w, head,
		        t->msg_err ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
		return;
	}
	fill(y, 0, w, A_REVERSE);
	if (t->mode == MODE_COMMAND && t->msg[0]) {
		/* completions and hints while the command line is in use */
		put_str(t, y, 0, w, t->msg, A_REVERSE | (t->msg_err ? A_BOLD : 0));
		return;
	}
	int used = put_str(t, y, 0, w, left, A_REVERSE);
	int rl = (int)strlen(right);
	if (rl && used + 2 + rl <= w)
		put_str(t, y, w - rl, rl, right, A_REVERSE | A_BOLD);
	else if (rl)
		put_str(t, y, w - 10, 10, " unsaved ", A_REVERSE | A_BOLD);
}

/* Draw PROMPT + the readline buffer in W columns at (y, x), scrolled so the
 * cursor stays visible; returns the cursor's column. */
static int
draw_field(tui *t, int y, int x, int w, const char *prompt, attr_t attr)
{
	const char *buf = cmdline_buffer();
	int pl = put_str(t, y, x, w, prompt, attr);
	int room = w - pl - 1, pc = cmdline_point();
	if (room < 1)
		return x + pl;
	fill(y, x + pl, w - pl, attr);
	/* skip whole characters until the cursor fits */
	int skip = pc > room ? pc - room : 0, col = 0;
	const char *p = buf;
	mbstate_t st;
	memset(&st, 0, sizeof st);
	while (*p && col < skip) {
		wchar_t wc;
		size_t k = mbrtowc(&wc, p, strlen(p), &st);
		if (k == (size_t)-1 || k == (size_t)-2 || k == 0) {
			memset(&st, 0, sizeof st);
			k = 1;
			wc = '?';
		}
		int cw = wcwidth(wc);
		col += cw > 0 ? cw : 1;
		p += k;
	}
	put_str(t, y, x + pl, room + 1, p, attr);
	return x + pl + (pc - col);
}

static void
draw_cmdline(tui *t, int y, int w)
{
	fill(y, 0, w, A_NORMAL);
	switch (t->mode) {
	case MODE_COMMAND:
		t->cur_y = y;
		t->cur_x = draw_field(t, y, 0, w, cmdline_prompt(), A_NORMAL);
		break;
	case MODE_CONFIRM: {
		/* Too long for the line (a long file name, a narrow terminal): keep
		 * the end, where the "(y/n)" is, rather than the start. */
		const char *q = t->question;
		size_t n = strlen(q);
		char buf[sizeof t->question + 8];
		if (w > 8 && n > (size_t)w - 1) {
			const char *tail = q + n - ((size_t)w - 4);
			while ((*tail & 0xC0) == 0x80)   /* not inside a UTF-8 character */
				tail++;
			snprintf(buf, sizeof buf, "...%s", tail);
			q = buf;
		}
		put_str(t, y, 0, w, q, A_BOLD);
		t->cur_y = y;
		t->cur_x = (int)strlen(q) < w ? (int)strlen(q) : w - 1;
		break;
	}
	default:
		if (t->msg[0]) {
			/* the rest of a two-line message (see msg_split), cut with
			 * "..." if even two lines are not enough */
			const char *rest = t->msg + msg_split(t->msg, w);
			char buf[sizeof t->msg + 4];
			while (*rest == ' ')
				rest++;
			if (strlen(rest) > (size_t)w - 1 && w > 8) {
				size_t k = (size_t)w - 4;
				while (k > 0 && (rest[k] & 0xC0) == 0x80)
					k--;
				snprintf(buf, sizeof buf, "%.*s...", (int)k, rest);
				rest = buf;
			}
			put_str(t, y, 0, w, rest,
			        t->msg_err ? A_BOLD | pair_attr(t, PAIR_ERR) : A_NORMAL);
		}
		else
			put_str(t, y, 0, w, "? help  : command  Enter edit  +/- nudge  "
			        "v baseline/variant  u undo  q quit", A_DIM);
		break;
	}
}

static void
draw_help(tui *t, int rows, int cols)
{
	int n;
	const char *const *lines = help_lines(&n);
	int w = cols - 4 < 82 ? cols - 4 : 82, h = rows - 2 < n + 3 ? rows - 2 : n + 3;
	int x0 = (cols - w) / 2, y0 = (rows - h) / 2;
	int body = h - 3;
	if (t->help_top > n - body)
		t->help_top = n - body;
	if (t->help_top < 0)
		t->help_top = 0;
	for (int y = y0; y < y0 + h; y++)
		fill(y, x0, w, A_NORMAL);
	for (int x = x0; x < x0 + w; x++) {
		put_cp(t, y0, x, box_glyph(t, 0x2500, '-'), A_NORMAL, 0);
		put_cp(t, y0 + h - 1, x, box_glyph(t, 0x2500, '-'), A_NORMAL, 0);
	}
	for (int y = y0; y < y0 + h; y++) {
		put_cp(t, y, x0, box_glyph(t, 0x2502, '|'), A_NORMAL, 0);
		put_cp(t, y, x0 + w - 1, box_glyph(t, 0x2502, '|'), A_NORMAL, 0);
	}
	put_cp(t, y0, x0, box_glyph(t, 0x250c, '+'), A_NORMAL, 0);
	put_cp(t, y0, x0 + w - 1, box_glyph(t, 0x2510, '+'), A_NORMAL, 0);
	put_cp(t, y0 + h - 1, x0, box_glyph(t, 0x2514, '+'), A_NORMAL, 0);
	put_cp(t, y0 + h - 1, x0 + w - 1, box_glyph(t, 0x2518, '+'), A_NORMAL, 0);
	for (int i = 0; i < body && t->help_top + i < n; i++)
		put_str(t, y0 + 1 + i, x0 + 2, w - 4, lines[t->help_top + i],
		        t->help_top + i == 0 ? A_BOLD : A_NORMAL);
	put_str(t, y0 + h - 2, x0 + 2, w - 4,
	        n > body ? "j/k scroll, any other key closes" : "any key closes", A_DIM);
}

void
draw_screen(tui *t)
{
	int rows = LINES, cols = COLS;

	erase();
	t->cur_y = -1;
	t->too_small = !draw_min_ok(rows, cols);
	if (t->too_small) {
		char a[64], b[64];
		snprintf(a, sizeof a, "terminal too small: %dx%d", cols, rows);
		snprintf(b, sizeof b, "zmptui needs %dx%d", MIN_COLS, MIN_ROWS);
		int y = rows / 2 - 1;
		put_str(t, y < 0 ? 0 : y, 0, cols, a, A_BOLD);
		if (rows > 1)
			put_str(t, y + 1 < rows ? y + 1 : 0, 0, cols, b, A_NORMAL);
		if (rows > 2)
			put_str(t, y + 2 < rows ? y + 2 : 0, 0, cols, "(q quits)", A_DIM);
		curs_set(0);
		refresh();
		return;
	}
	int ew = cols * 2 / 5;
	if (ew < 34)
		ew = 34;
	if (ew > 46)
		ew = 46;
	int mh = rows - 3;
	draw_title(t, cols);
	draw_editor(t, 1, 0, mh, ew);
	for (int y = 1; y <= mh; y++)
		put_cp(t, y, ew, box_glyph(t, 0x2502, '|'), A_DIM, 0);
	if (t->trace_view && t->ses.c[SES_BASE].have_res)
		draw_trace_view(t, 1, ew + 1, mh, cols - ew - 1);
	else
		draw_plots(t, 1, ew + 1, mh, cols - ew - 1);
	draw_status(t, rows - 2, cols);
	draw_cmdline(t, rows - 1, cols);
	if (t->mode == MODE_EDIT && t->edit_w > 0) {
		t->cur_y = t->edit_y;
		t->cur_x = draw_field(t, t->edit_y, t->edit_x, t->edit_w, "", A_UNDERLINE);
	}
	if (t->mode == MODE_HELP)
		draw_help(t, rows, cols);
	if (t->cur_y >= 0) {
		move(t->cur_y, t->cur_x < cols ? t->cur_x : cols - 1);
		curs_set(1);
	} else
		curs_set(0);
	refresh();
}
