/* plot.c - curses-free plot rendering (see plot.h). */
#include "tui/plot.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

/* Unicode glyphs of the braille/UTF-8 mode; ASCII mode never uses these. */
#define U_HLINE   0x2500u
#define U_VLINE   0x2502u
#define U_CORNER  0x2514u
#define U_YTICK   0x2524u
#define U_XMAJOR  0x253cu
#define U_XMINOR  0x2534u
#define U_DASH    0x2504u   /* zero line */
#define U_CURSOR  0x250au
#define U_BRAILLE 0x2800u
#define U_LIMIT   0x254cu   /* reference line: a longer dash than the zero line */

/* Dot bits of a braille cell, indexed [dx][dy] (dx 0..1, dy 0..3). */
static const uint8_t braille_bit[2][4] = {
	{ 0x01, 0x02, 0x04, 0x40 },
	{ 0x08, 0x10, 0x20, 0x80 },
};

int
plot_log_ticks(double lo, double hi, plot_tick *ticks, int max)
{
	int n = 0, nmajor = 0;

	if (!(lo > 0) || !(hi > lo) || max <= 0)
		return 0;
	int d0 = (int)floor(log10(lo)), d1 = (int)ceil(log10(hi));
	/* A relative slack, so that an end exactly on a decade (0.1, 1000)
	 * counts as inside despite rounding in log10/pow. */
	double elo = lo * (1 - 1e-9), ehi = hi * (1 + 1e-9);
	for (int d = d0; d <= d1; d++) {
		double dec = pow(10.0, d);
		for (int m = 1; m <= 9; m++) {
			double v = m * dec;
			if (v < elo || v > ehi || n >= max)
				continue;
			plot_tick *t = &ticks[n++];
			t->v = v;
			t->major = (m == 1);
			t->labelled = t->major;
			snprintf(t->label, sizeof t->label, "%g", v);
			nmajor += t->major;
		}
	}
	/* A band of two decades or less (the default 0.1-3 Hz) would get two
	 * labels or fewer: add the 2 and 5 multiples so it can still be read. */
	if (nmajor < 3)
		for (int i = 0; i < n; i++) {
			double m = ticks[i].v / pow(10.0, floor(log10(ticks[i].v) + 1e-9));
			if (fabs(m - 2) < 1e-6 || fabs(m - 5) < 1e-6)
				ticks[i].labelled = 1;
		}
	return n;
}

int
plot_lin_ticks(double lo, double hi, int target, plot_tick *ticks, int max)
{
	int n = 0;

	if (!isfinite(lo) || !isfinite(hi) || !(hi > lo) || max <= 0)
		return 0;
	double a = lo, b = hi;
	double step = plot_nice_range(&a, &b, target, 0);
	for (double v = a; v <= hi + step * 1e-6 && n < max; v += step) {
		if (v < lo - step * 1e-6)
			continue;
		plot_tick *t = &ticks[n++];
		t->v = fabs(v) < step * 1e-6 ? 0 : v;   /* no "-0" */
		t->major = t->labelled = 1;
		snprintf(t->label, sizeof t->label, "%g", t->v);
	}
	return n;
}

double
plot_nice_range(double *lo, double *hi, int target, int degrees)
{
	double a = *lo, b = *hi;

	if (!isfinite(a) || !isfinite(b)) {
		a = -1;
		b = 1;
	}
	if (a > b) {
		double t = a;
		a = b;
		b = t;
	}
	/* A flat curve (variant == baseline gives delta 0 to the last bit)
	 * still gets a readable axis around its value. */
	if (b - a < 1e-9 * (1 + fabs(a) + fabs(b))) {
		a -= 1;
		b += 1;
	}
	if (target < 1)
		target = 1;
	double raw = (b - a) / target;
	double step = 0;
	if (degrees) {
		static const double deg[] = { 15, 30, 45, 90, 180, 360 };
		for (size_t i = 0; i < sizeof deg / sizeof deg[0]; i++)
			if (raw >= 7.5 && deg[i] >= raw * 0.999) {
				step = deg[i];
				break;
			}
	}
	if (step == 0) {
		double p = pow(10.0, floor(log10(raw)));
		static const double mant[] = { 1, 2, 5, 10 };
		for (size_t i = 0; i < 4; i++)
			if (mant[i] * p >= raw * 0.999) {
				step = mant[i] * p;
				break;
			}
	}
	*lo = floor(a / step + 1e-9) * step;
	*hi = ceil(b / step - 1e-9) * step;
	if (*hi <= *lo)
		*hi = *lo + step;
	return step;
}

char *
plot_ylabel(double v, double step, char *buf, size_t len)
{
	int dec = 0;

	if (step > 0 && step < 1)
		dec = (int)ceil(-log10(step) - 1e-9);
	if (dec > 3)
		dec = 3;
	if (fabs(v) < step * 1e-6)
		v = 0;   /* no "-0" */
	snprintf(buf, len, "%*.*f", PLOT_YLABEL_W, dec, v);
	if (strlen(buf) > PLOT_YLABEL_W)
		snprintf(buf, len, "%*.2g", PLOT_YLABEL_W, v);
	if (strlen(buf) > PLOT_YLABEL_W)
		buf[PLOT_YLABEL_W] = '\0';
	return buf;
}

int
plot_data_range(const plot_spec *spec, double *lo, double *hi)
{
	int any = 0;
	double a = INFINITY, b = -INFINITY;

	for (int s = 0; s < spec->nseries; s++) {
		const plot_series *ps = &spec->series[s];
		for (int i = 0; i < ps->n; i++) {
			double x = ps->x[i], y = ps->y[i];
			if (!isfinite(y) || x < spec->xmin * (1 - 1e-9) ||
			    x > spec->xmax * (1 + 1e-9))
				continue;
			if (y < a)
				a = y;
			if (y > b)
				b = y;
			any = 1;
		}
	}
	for (int i = 0; i < spec->npoints; i++) {
		double x = spec->points[i].x, y = spec->points[i].y;
		if (!isfinite(y) || x < spec->xmin * (1 - 1e-9) || x > spec->xmax * (1 + 1e-9))
			continue;
		a = y < a ? y : a;
		b = y > b ? y : b;
		any = 1;
	}
	if (!any)
		return -1;
	*lo = a;
	*hi = b;
	return 0;
}

static void
put(plot_cell *cells, int w, int h, int x, int y, uint32_t ch, int style)
{
	if (x < 0 || y < 0 || x >= w || y >= h)
		return;
	cells[y * w + x].ch = ch;
	cells[y * w + x].style = (uint8_t)style;
}

static void
put_text(plot_cell *cells, int w, int h, int x, int y, const char *s, int style)
{
	for (; *s; s++, x++)
		put(cells, w, h, x, y, (unsigned char)*s, style);
}

/* The pixel geometry of one render. */
typedef struct geom {
	int x0, ncols, nrows;   /* canvas origin column, size in cells */
	int dx, dy;             /* pixels per cell */
	int px, py;             /* pixels */
	int lin;                /* linear x: lx0, lx1 are the values themselves */
	double lx0, lx1, ylo, yhi;
	int rows_per_step;      /* y ticks this many rows apart, all of them */
} geom;

static int
px_of_x(const geom *g, double f)
{
	double t = ((g->lin ? f : log10(f)) - g->lx0) / (g->lx1 - g->lx0);
	double p = floor(t * (g->px - 1) + 0.5);
	if (p < -g->px) p = -g->px;       /* keep Bresenham loops bounded */
	if (p > 2 * g->px) p = 2 * g->px;
	return (int)p;
}

/* ylo at the centre of the last row, yhi at the centre of the first: a
 * value on a tick lands on the tick's row, and a value between two ticks
 * on the row nearest to it (the +-T/2 line with the labels beside it). */
static int
py_of_y(const geom *g, double y)
{
	double t = (g->yhi - y) / (g->yhi - g->ylo);
	double p = floor(t * (g->nrows - 1) * g->dy + g->dy / 2.0);
	if (p < -g->py) p = -g->py;
	if (p > 2 * g->py) p = 2 * g->py;
	return (int)p;
}

/* Canvas accumulation: while drawing, a canvas cell's ch holds its dot mask
 * (braille) and style holds which series touch it (bit 0, bit 1). */
static void
dot(plot_cell *cells, int w, const geom *g, int px, int py, int series)
{
	if (px < 0 || py < 0 || px >= g->px || py >= g->py)
		return;
	int cx = px / g->dx, cy = py / g->dy;
	plot_cell *c = &cells[cy * w + g->x0 + cx];
	if (g->dx == 2)
		c->ch |= braille_bit[px % 2][py % 4];
	else
		c->ch = 1;
	c->style |= (uint8_t)(1u << series);
}

static void
line(plot_cell *cells, int w, const geom *g, int x0, int y0, int x1, int y1,
     int series, int dashed, int *phase)
{
	int ddx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
	int ddy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
	int e = ddx + ddy;

	for (;;) {
		/* Dashes run along the curve (4 dots on, 3 off), so the
		 * variant reads as dashed whatever its slope. */
		if (!dashed || *phase % 7 < 4)
			dot(cells, w, g, x0, y0, series);
		(*phase)++;
		if (x0 == x1 && y0 == y1)
			break;
		int e2 = 2 * e;
		if (e2 >= ddy) {
			e += ddy;
			x0 += sx;
		}
		if (e2 <= ddx) {
			e += ddx;
			y0 += sy;
		}
	}
}

/* One render: the caller's cells, the spec and the geometry worked out
 * from them, shared by the steps plot_render() takes in turn. */
typedef struct canvas {
	const plot_spec *spec;
	plot_cell *cells;
	int w, h;
	int asc;                /* 7-bit glyphs */
	geom g;
	double step;            /* y tick step */
} canvas;

/* The geometry and the y range (autoscaled when the spec gives none). */
static void
setup_geom(canvas *k)
{
	const plot_spec *spec = k->spec;
	geom *g = &k->g;
	const int lin = spec->xlinear;

	g->x0 = PLOT_YLABEL_W + 1;
	g->ncols = k->w - g->x0;
	g->nrows = spec->no_xaxis ? k->h : k->h - 2;
	g->dx = k->asc ? 1 : 2;
	g->dy = k->asc ? 1 : 4;
	g->px = g->ncols * g->dx;
	g->py = g->nrows * g->dy;
	g->lin = lin;
	g->lx0 = lin ? spec->xmin : log10(spec->xmin);
	g->lx1 = lin ? spec->xmax : log10(spec->xmax);

	double lo = spec->ymin, hi = spec->ymax;
	if (!(isfinite(lo) && isfinite(hi) && hi > lo)) {
		if (plot_data_range(spec, &lo, &hi) < 0) {
			lo = -1;
			hi = 1;
		}
	}
	if (spec->exact_y && isfinite(spec->ymin) && isfinite(spec->ymax) &&
	    spec->ymax > spec->ymin && g->nrows > 1) {
		k->step = (hi - lo) / (g->nrows - 1);
		g->rows_per_step = 1;
		g->ylo = lo;
		g->yhi = hi;
		return;
	}
	/* Every tick the same number of rows apart: the range is widened at
	 * the top to a whole number of rows per step, so no two labels sit
	 * closer than the others.  Of the "nice" steps for one labelled tick
	 * every other row down to two labels, the one that wastes the fewest
	 * rows (at least 3/4 of the height used), the finest among equals. */
	int span = g->nrows > 1 ? g->nrows - 1 : 1;
	double best_lo = lo, best_hi = hi, best_step = 0;
	int best_s = 1, best_steps = 0;
	double best_fill = -1;
	for (int target = g->nrows / 2 > 1 ? g->nrows / 2 : 1; target >= 1; target--) {
		double a = lo, b = hi;
		double step = plot_nice_range(&a, &b, target, spec->degrees);
		int steps = (int)floor((b - a) / step + 0.5);
		if (steps < 1)
			steps = 1;
		int s = span / steps;
		if (s < 1)
			continue;
		double fill = (double)(steps * s) / span;
		int better = best_step == 0 ||
		             (fill >= 0.75 && (best_fill < 0.75 || steps > best_steps)) ||
		             (best_fill < 0.75 && fill > best_fill);
		if (better) {
			best_lo = a;
			best_hi = b;
			best_step = step;
			best_s = s;
			best_steps = steps;
			best_fill = fill;
		}
	}
	if (best_step == 0)   /* fewer rows than steps: one step, all rows */
		best_step = plot_nice_range(&best_lo, &best_hi, 1, spec->degrees);
	k->step = best_step;
	g->rows_per_step = best_s;
	g->ylo = best_lo;
	g->yhi = g->nrows > 1 ? best_lo + best_step * (double)span / best_s : best_hi;
}

/* Axes (put() drops the x axis row when there is none). */
static void
draw_axes(canvas *k)
{
	const int asc = k->asc, lw = PLOT_YLABEL_W;
	for (int r = 0; r < k->g.nrows; r++)
		put(k->cells, k->w, k->h, lw, r, asc ? '|' : U_VLINE, PLOT_S_AXIS);
	put(k->cells, k->w, k->h, lw, k->g.nrows, asc ? '+' : U_CORNER, PLOT_S_AXIS);
	for (int c = k->g.x0; c < k->w; c++)
		put(k->cells, k->w, k->h, c, k->g.nrows, asc ? '-' : U_HLINE, PLOT_S_AXIS);
}

/* y ticks and labels: from the bottom row up, rows_per_step apart. */
static void
draw_yticks(canvas *k)
{
	const double lo = k->g.ylo, step = k->step;
	for (int j = 0;; j++) {
		int r = k->g.nrows - 1 - j * k->g.rows_per_step;
		if (r < 0)
			break;
		char lab[32];
		plot_ylabel(lo + j * step, step, lab, sizeof lab);
		put_text(k->cells, k->w, k->h, 0, r, lab, PLOT_S_LABEL);
		put(k->cells, k->w, k->h, PLOT_YLABEL_W, r, k->asc ? '+' : U_YTICK, PLOT_S_AXIS);
	}
}

/* x labels on the last row: decades and the band's ends first, so a 2 or
 * 5 label never crowds out theirs; one blank column between labels.  A log
 * (frequency) axis says its unit under the y labels. */
static void
draw_xlabels(canvas *k, const plot_tick *ticks, int nt)
{
	const int w = k->w, h = k->h;
	if (!k->spec->xlinear)
		put_text(k->cells, w, h, 0, h - 1, "Hz", PLOT_S_LABEL);
	for (int pass = 0; pass < 2; pass++)
		for (int i = 0; i < nt; i++) {
			if (!ticks[i].labelled || ticks[i].major != (pass == 0))
				continue;
			int c = k->g.x0 + px_of_x(&k->g, ticks[i].v) / k->g.dx;
			int len = (int)strlen(ticks[i].label);
			int start = c - len / 2;
			if (start < k->g.x0 - 1)
				start = k->g.x0 - 1;
			if (start + len > w)
				start = w - len;
			int ok = 1;
			for (int j = start - 1; j <= start + len; j++)
				if (j >= 0 && j < w && k->cells[(h - 1) * w + j].ch != ' ')
					ok = 0;
			if (ok)
				put_text(k->cells, w, h, start, h - 1, ticks[i].label, PLOT_S_LABEL);
		}
}

/* x ticks on the axis row, then their labels. */
static void
draw_xticks(canvas *k)
{
	const plot_spec *spec = k->spec;
	const int asc = k->asc;
	plot_tick ticks[PLOT_MAX_TICKS];
	/* a linear label every 10 columns or so: "52.5" needs room */
	int nt = spec->no_xaxis ? 0
	         : spec->xlinear ? plot_lin_ticks(spec->xmin, spec->xmax, k->g.ncols / 10 > 1 ?
	                                          k->g.ncols / 10 : 1, ticks, PLOT_MAX_TICKS)
	                         : plot_log_ticks(spec->xmin, spec->xmax, ticks, PLOT_MAX_TICKS);
	/* the band's ends labelled too (0.1 .. 3 Hz: "3" at the right), as
	 * major labels but without a tick mark of their own */
	int nmarked = nt;
	if (!spec->no_xaxis && !spec->xlinear)
		for (int e = 0; e < 2 && nt < PLOT_MAX_TICKS; e++) {
			double v = e == 0 ? spec->xmin : spec->xmax;
			int dup = 0;
			for (int i = 0; i < nmarked; i++)
				if (ticks[i].labelled && fabs(ticks[i].v / v - 1) < 1e-6)
					dup = 1;
			if (dup)
				continue;
			plot_tick *t = &ticks[nt++];
			t->v = v;
			t->major = t->labelled = 1;
			snprintf(t->label, sizeof t->label, "%.3g", v);
		}
	for (int i = 0; i < nmarked; i++) {
		int c = k->g.x0 + px_of_x(&k->g, ticks[i].v) / k->g.dx;
		if (c >= k->g.x0 && c < k->w)
			put(k->cells, k->w, k->h, c, k->g.nrows,
			    ticks[i].major ? (asc ? '+' : U_XMAJOR) : (asc ? '\'' : U_XMINOR),
			    PLOT_S_AXIS);
	}
	draw_xlabels(k, ticks, nt);
}

/* Curves into the accumulation state (see dot()). */
static void
draw_series(canvas *k)
{
	const plot_spec *spec = k->spec;
	for (int r = 0; r < k->g.nrows; r++)
		for (int c = k->g.x0; c < k->w; c++) {
			k->cells[r * k->w + c].ch = 0;
			k->cells[r * k->w + c].style = 0;
		}
	for (int s = 0; s < spec->nseries && s < PLOT_MAX_SERIES; s++) {
		const plot_series *ps = &spec->series[s];
		int have = 0, lx = 0, ly = 0, phase = 0;
		for (int i = 0; i < ps->n; i++) {
			if (!(spec->xlinear || ps->x[i] > 0) || !isfinite(ps->x[i]) ||
			    !isfinite(ps->y[i])) {
				have = 0;
				continue;
			}
			int x = px_of_x(&k->g, ps->x[i]), y = py_of_y(&k->g, ps->y[i]);
			if (have)
				line(k->cells, k->w, &k->g, lx, ly, x, y, s, !k->asc && s == 1, &phase);
			else if (ps->n == 1 || i + 1 >= ps->n || !isfinite(ps->y[i + 1]))
				dot(k->cells, k->w, &k->g, x, y, s);
			lx = x;
			ly = y;
			have = 1;
		}
	}
}

/* Where the zero line, the reference lines and the markers fall (-1: out of
 * range). */
typedef struct guides {
	int zrow;
	int nh, nv;
	int hrow[PLOT_MAX_LINES], vcol[PLOT_MAX_LINES];
} guides;

static void
place_guides(const canvas *k, guides *gd)
{
	const plot_spec *spec = k->spec;
	const double lo = k->g.ylo, hi = k->g.yhi;
	gd->zrow = -1;
	if (spec->zero_line && lo < 0 && hi > 0)
		gd->zrow = py_of_y(&k->g, 0) / k->g.dy;
	gd->nh = spec->nhlines < PLOT_MAX_LINES ? spec->nhlines : PLOT_MAX_LINES;
	gd->nv = spec->nvlines < PLOT_MAX_LINES ? spec->nvlines : PLOT_MAX_LINES;
	for (int i = 0; i < gd->nh; i++) {
		double y = spec->hline[i].y;
		gd->hrow[i] = isfinite(y) && y >= lo && y <= hi ? py_of_y(&k->g, y) / k->g.dy : -1;
	}
	for (int i = 0; i < gd->nv; i++) {
		double x = spec->vline[i].x;
		gd->vcol[i] = isfinite(x) && x >= spec->xmin && x <= spec->xmax &&
		              (spec->xlinear || x > 0) ? k->g.x0 + px_of_x(&k->g, x) / k->g.dx : -1;
	}
}

/* A canvas cell no curve touched: blank, or the zero line, a reference
 * line or a marker.  Reference lines and markers go only where no curve
 * is: a curve crossing the +-T/2 line must stay visible (that is what the
 * line is for). */
static void
guide_cell(const canvas *k, const guides *gd, plot_cell *cell, int r, int c)
{
	const plot_spec *spec = k->spec;
	const int asc = k->asc;
	cell->ch = ' ';
	cell->style = PLOT_S_NONE;
	if (r == gd->zrow) {
		cell->ch = asc ? '-' : U_DASH;
		cell->style = PLOT_S_AXIS;
	}
	for (int i = 0; i < gd->nh; i++)
		if (r == gd->hrow[i]) {
			cell->ch = asc ? '-' : U_LIMIT;
			cell->style = spec->hline[i].style;
		}
	for (int i = 0; i < gd->nv; i++)
		if (c == gd->vcol[i]) {
			unsigned char a = (unsigned char)spec->vline[i].ach;
			/* ASCII mode stays 7-bit whatever the caller says */
			cell->ch = !asc ? spec->vline[i].ch : a > ' ' && a < 0x7f ? a : ':';
			cell->style = spec->vline[i].style;
		}
}

/* The accumulated dots become glyphs: braille, or '*' / 'o' / '#'. */
static void
finish_canvas(canvas *k)
{
	guides gd;
	place_guides(k, &gd);
	for (int r = 0; r < k->g.nrows; r++)
		for (int c = k->g.x0; c < k->w; c++) {
			plot_cell *cell = &k->cells[r * k->w + c];
			unsigned bits = cell->style, mask = cell->ch;
			if (bits == 0) {
				guide_cell(k, &gd, cell, r, c);
				continue;
			}
			cell->style = bits == 3 ? PLOT_S_BOTH :
			              bits == 1 ? PLOT_S_SERIES0 : PLOT_S_SERIES1;
			if (k->asc)
				cell->ch = bits == 3 ? '#' : bits == 1 ? '*' : 'o';
			else
				cell->ch = U_BRAILLE + mask;
		}
}

/* The cursor's column (log axis only); returns it, or -1. */
static int
draw_cursor(canvas *k)
{
	const plot_spec *spec = k->spec;
	if (spec->xlinear || !(spec->cursor_x > 0) ||
	    !(spec->cursor_x >= spec->xmin * (1 - 1e-9) &&
	      spec->cursor_x <= spec->xmax * (1 + 1e-9)))
		return -1;
	int ccol = k->g.x0 + px_of_x(&k->g, spec->cursor_x) / k->g.dx;
	if (ccol >= k->w)
		ccol = k->w - 1;
	for (int r = 0; r < k->g.nrows; r++) {
		plot_cell *cell = &k->cells[r * k->w + ccol];
		cell->cursor = 1;
		if (cell->style == PLOT_S_NONE || cell->style == PLOT_S_AXIS) {
			cell->ch = k->asc ? ':' : U_CURSOR;
			cell->style = PLOT_S_CURSOR;
		}
	}
	return ccol;
}

/* The marks, over whatever is in their cells (the curves' dots are in the
 * cell beside, rows_off away). */
static void
draw_marks(canvas *k)
{
	const plot_spec *spec = k->spec;
	int nm = spec->nmarks < PLOT_MAX_LINES ? spec->nmarks : PLOT_MAX_LINES;
	for (int i = 0; i < nm + spec->npoints; i++) {
		const plot_mark *m = i < nm ? &spec->mark[i] : &spec->points[i - nm];
		if (!isfinite(m->x) || !isfinite(m->y) || m->x < spec->xmin * (1 - 1e-9) ||
		    m->x > spec->xmax * (1 + 1e-9) || m->y < k->g.ylo || m->y > k->g.yhi)
			continue;
		int c = k->g.x0 + px_of_x(&k->g, m->x) / k->g.dx;
		int r = py_of_y(&k->g, m->y) / k->g.dy + m->rows_off;
		if (c < k->g.x0 || c >= k->w || r < 0 || r >= k->g.nrows)
			continue;
		unsigned char a = (unsigned char)m->ach;
		put(k->cells, k->w, k->h, c, r,
		    !k->asc ? m->ch : a > ' ' && a < 0x7f ? a : '*', m->style);
	}
}

int
plot_render(const plot_spec *spec, plot_cell *cells, int w, int h)
{
	for (int i = 0; i < w * h; i++) {
		cells[i].ch = ' ';
		cells[i].style = PLOT_S_NONE;
		cells[i].cursor = 0;
	}
	if (w < PLOT_YLABEL_W + 4 || h < (spec->no_xaxis ? 2 : 4) ||
	    !(spec->xlinear || spec->xmin > 0) || !(spec->xmax > spec->xmin) ||
	    !isfinite(spec->xmin) || !isfinite(spec->xmax))
		return -1;

	canvas k = { .spec = spec, .cells = cells, .w = w, .h = h, .asc = spec->ascii };
	setup_geom(&k);
	draw_axes(&k);
	draw_yticks(&k);
	draw_xticks(&k);
	draw_series(&k);
	finish_canvas(&k);
	int cc = draw_cursor(&k);
	draw_marks(&k);
	return cc;
}

int
plot_utf8(uint32_t cp, char *buf)
{
	if (cp < 0x80) {
		buf[0] = (char)cp;
		return 1;
	}
	if (cp < 0x800) {
		buf[0] = (char)(0xc0 | (cp >> 6));
		buf[1] = (char)(0x80 | (cp & 0x3f));
		return 2;
	}
	if (cp < 0x10000) {
		buf[0] = (char)(0xe0 | (cp >> 12));
		buf[1] = (char)(0x80 | ((cp >> 6) & 0x3f));
		buf[2] = (char)(0x80 | (cp & 0x3f));
		return 3;
	}
	buf[0] = (char)(0xf0 | (cp >> 18));
	buf[1] = (char)(0x80 | ((cp >> 12) & 0x3f));
	buf[2] = (char)(0x80 | ((cp >> 6) & 0x3f));
	buf[3] = (char)(0x80 | (cp & 0x3f));
	return 4;
}

size_t
plot_to_text(const plot_cell *cells, int w, int h, char *buf, size_t len)
{
	size_t n = 0;

	if (len == 0)
		return 0;
	for (int r = 0; r < h; r++) {
		for (int c = 0; c < w; c++) {
			char u[5];
			int k = plot_utf8(cells[r * w + c].ch, u);
			if (n + (size_t)k + 2 > len)
				goto out;
			memcpy(buf + n, u, (size_t)k);
			n += (size_t)k;
		}
		buf[n++] = '\n';
	}
out:
	buf[n] = '\0';
	return n;
}
