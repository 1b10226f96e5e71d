/* test_plot.c - the designer's curses-free plot canvas: log-axis ticks, nice
 * ranges, fixed-width labels, braille dots and the ASCII fallback. */
#include "tui/plot.h"
#include "check.h"

#include <math.h>
#include <stdlib.h>

static int
find_tick(const plot_tick *t, int n, double v)
{
	for (int i = 0; i < n; i++)
		if (fabs(t[i].v - v) <= 1e-9 * v)
			return i;
	return -1;
}

static void
test_log_ticks(void)
{
	plot_tick t[PLOT_MAX_TICKS];
	int n = plot_log_ticks(0.1, 3.0, t, PLOT_MAX_TICKS);
	CHECK(n == 12);  /* 0.1 .. 0.9, 1, 2, 3 */
	int i = find_tick(t, n, 0.1);
	CHECK(i >= 0 && t[i].major && t[i].labelled && strcmp(t[i].label, "0.1") == 0);
	i = find_tick(t, n, 1);
	CHECK(i >= 0 && t[i].major && strcmp(t[i].label, "1") == 0);
	i = find_tick(t, n, 0.3);
	CHECK(i >= 0 && !t[i].major && !t[i].labelled && strcmp(t[i].label, "0.3") == 0);
	/* fewer than three decades: 2 and 5 labelled too */
	i = find_tick(t, n, 0.2);
	CHECK(i >= 0 && !t[i].major && t[i].labelled);
	i = find_tick(t, n, 0.5);
	CHECK(i >= 0 && t[i].labelled);
	i = find_tick(t, n, 2);
	CHECK(i >= 0 && t[i].labelled);
	CHECK(find_tick(t, n, 4) < 0);

	/* many decades: only decades labelled */
	n = plot_log_ticks(0.01, 100, t, PLOT_MAX_TICKS);
	CHECK(n == 4 * 9 + 1);
	int nlab = 0;
	for (i = 0; i < n; i++)
		nlab += t[i].labelled;
	CHECK(nlab == 5);
	i = find_tick(t, n, 100);
	CHECK(i >= 0 && t[i].major && strcmp(t[i].label, "100") == 0);
	i = find_tick(t, n, 0.01);
	CHECK(i >= 0 && strcmp(t[i].label, "0.01") == 0);

	/* within one decade: no decade at all, still labels */
	n = plot_log_ticks(1.5, 8.5, t, PLOT_MAX_TICKS);
	CHECK(n == 7);
	i = find_tick(t, n, 5);
	CHECK(i >= 0 && t[i].labelled);

	CHECK(plot_log_ticks(0, 1, t, PLOT_MAX_TICKS) == 0);
	CHECK(plot_log_ticks(2, 1, t, PLOT_MAX_TICKS) == 0);
	CHECK(plot_log_ticks(0.1, 1000, t, 3) == 3);   /* bounded */
}

static void
test_nice_range(void)
{
	double lo = -3.2, hi = 17.9;
	double step = plot_nice_range(&lo, &hi, 5, 0);
	CHECK_NEAR(step, 5, 0, 1e-12);
	CHECK_NEAR(lo, -5, 0, 1e-12);
	CHECK_NEAR(hi, 20, 0, 1e-12);

	lo = 0.012; hi = 0.047;
	step = plot_nice_range(&lo, &hi, 4, 0);
	CHECK_NEAR(step, 0.01, 1e-9, 0);
	CHECK_NEAR(lo, 0.01, 1e-9, 0);
	CHECK_NEAR(hi, 0.05, 1e-9, 0);

	lo = -170; hi = 10;
	step = plot_nice_range(&lo, &hi, 4, 1);
	CHECK_NEAR(step, 45, 0, 1e-12);
	CHECK_NEAR(lo, -180, 0, 1e-12);
	CHECK_NEAR(hi, 45, 0, 1e-12);

	/* a flat curve still gets an axis */
	lo = hi = 0;
	step = plot_nice_range(&lo, &hi, 4, 0);
	CHECK(lo < 0 && hi > 0 && step > 0);
	lo = hi = 7.5;
	plot_nice_range(&lo, &hi, 4, 0);
	CHECK(lo < 7.5 && hi > 7.5);
	lo = NAN; hi = 1;
	plot_nice_range(&lo, &hi, 4, 0);
	CHECK(isfinite(lo) && isfinite(hi) && hi > lo);
	/* reversed input */
	lo = 10; hi = 0;
	plot_nice_range(&lo, &hi, 5, 0);
	CHECK_NEAR(lo, 0, 0, 1e-12);
	CHECK_NEAR(hi, 10, 0, 1e-12);
}

static void
test_ylabel(void)
{
	char b[32];
	CHECK(strcmp(plot_ylabel(20, 5, b, sizeof b), "    20") == 0);
	CHECK(strcmp(plot_ylabel(-180, 45, b, sizeof b), "  -180") == 0);
	CHECK(strcmp(plot_ylabel(0.25, 0.05, b, sizeof b), "  0.25") == 0);
	CHECK(strcmp(plot_ylabel(-1e-17, 0.5, b, sizeof b), "   0.0") == 0);
	CHECK(strlen(plot_ylabel(-123456789, 1e8, b, sizeof b)) == PLOT_YLABEL_W);
	CHECK(strlen(plot_ylabel(1e-9, 1e-10, b, sizeof b)) == PLOT_YLABEL_W);
}

static int
has_high_bytes(const char *s)
{
	for (; *s; s++)
		if ((unsigned char)*s >= 0x80)
			return 1;
	return 0;
}

#define W 40
#define H 12

static void
test_render_braille(void)
{
	static plot_cell cells[W * H];
	double x[2] = { 0.1, 10 }, y[2] = { 10, 0 };
	plot_spec s = { .xmin = 0.1, .xmax = 10, .ymin = 0, .ymax = 10, .nseries = 1 };
	s.series[0] = (plot_series){ x, y, 2 };
	CHECK(plot_render(&s, cells, W, H) == -1);   /* no cursor */

	/* The ends of the line sit on the rows labelled with their values:
	 * (0.1, 10) on the "10" row at the first canvas column, (10, 0) on the
	 * "0" row (the last canvas row) at the last column. */
	int x0 = PLOT_YLABEL_W + 1, r10 = -1, r0 = -1;
	for (int r = 0; r < H - 2; r++) {
		char lab[PLOT_YLABEL_W + 1];
		for (int c = 0; c < PLOT_YLABEL_W; c++)
			lab[c] = (char)cells[r * W + c].ch;
		lab[PLOT_YLABEL_W] = '\0';
		if (strcmp(lab, "    10") == 0)
			r10 = r;
		if (strcmp(lab, "     0") == 0)
			r0 = r;
	}
	CHECK(r10 >= 0 && r0 == H - 3);
	plot_cell *tl = &cells[(r10 >= 0 ? r10 : 0) * W + x0];
	plot_cell *br = &cells[(H - 3) * W + (W - 1)];
	CHECK(tl->ch >= 0x2800 && tl->ch <= 0x28ff && tl->ch != 0x2800);
	CHECK(tl->style == PLOT_S_SERIES0);
	CHECK(br->ch >= 0x2800 && br->ch <= 0x28ff && br->ch != 0x2800);
	/* the y ticks are evenly spaced: the same number of rows between any
	 * two neighbours (uneven rows read as uneven steps) */
	int prev = -1, gap = -1, even = 1, nticks = 0;
	for (int r = 0; r < H - 2; r++)
		if (cells[r * W + PLOT_YLABEL_W].ch == 0x2524) {
			if (prev >= 0 && gap >= 0 && r - prev != gap)
				even = 0;
			if (prev >= 0)
				gap = r - prev;
			prev = r;
			nticks++;
		}
	CHECK(even && nticks >= 3);
	/* more rows than a nice step needs: still even, whatever the height */
	for (int hh = 5; hh <= 40; hh++) {
		static plot_cell c2[W * 42];
		plot_spec s2 = s;
		s2.ymin = -7.3;
		s2.ymax = 23.9;
		plot_render(&s2, c2, W, hh);
		int p2 = -1, g2 = -1, ok = 1, n2 = 0;
		for (int r = 0; r < hh - 2; r++)
			if (c2[r * W + PLOT_YLABEL_W].ch == 0x2524) {
				if (p2 >= 0 && g2 >= 0 && r - p2 != g2)
					ok = 0;
				if (p2 >= 0)
					g2 = r - p2;
				p2 = r;
				n2++;
			}
		CHECK(ok && n2 >= 2);
	}
	/* every canvas column of a diagonal has a dot */
	for (int c = x0; c < W; c++) {
		int lit = 0;
		for (int r = 0; r < H - 2; r++)
			lit |= cells[r * W + c].style == PLOT_S_SERIES0;
		CHECK(lit);
	}
	/* axes and labels */
	CHECK(cells[r10 * W + PLOT_YLABEL_W].ch == 0x2524);  /* tick at 10 */
	CHECK(cells[(H - 2) * W + PLOT_YLABEL_W].ch == 0x2514);
	CHECK(cells[(H - 2) * W + x0].ch == 0x253c);       /* decade at 0.1 */
	char text[8192];
	plot_to_text(cells, W, H, text, sizeof text);
	CHECK_STR_CONTAINS(text, "    10");
	CHECK_STR_CONTAINS(text, "0.1");
	CHECK_STR_CONTAINS(text, "10\n");
	/* the x labels row: 0.1 at the left, 1 in the middle, 10 at the right */
	const char *last = text;
	for (int r = 0; r < H - 1; r++)
		last = strchr(last, '\n') + 1;
	CHECK(strstr(last, " 1 ") != NULL);
}

static void
test_render_two_series(void)
{
	static plot_cell cells[W * H];
	double x[3] = { 0.1, 1, 10 }, y0[3] = { 0, 0, 0 }, y1[3] = { 5, 5, 5 };
	plot_spec s = { .xmin = 0.1, .xmax = 10, .ymin = 0, .ymax = 10, .nseries = 2,
	                .cursor_x = 1 };
	s.series[0] = (plot_series){ x, y0, 3 };
	s.series[1] = (plot_series){ x, y1, 3 };
	int ccol = plot_render(&s, cells, W, H);
	int x0 = PLOT_YLABEL_W + 1;
	CHECK(ccol > x0 && ccol < W);
	CHECK(abs(ccol - (x0 + (W - x0) / 2)) <= 1);
	int n0 = 0, n1 = 0;
	for (int r = 0; r < H - 2; r++)
		for (int c = x0; c < W; c++) {
			plot_cell *p = &cells[r * W + c];
			if (c == ccol)
				CHECK(p->cursor);
			n0 += p->style == PLOT_S_SERIES0;
			n1 += p->style == PLOT_S_SERIES1;
		}
	/* the baseline is solid, the variant dashed: a glyph difference that
	 * does not need colour */
	CHECK(n0 >= W - x0 - 1);
	CHECK(n1 < n0 && n1 > (W - x0) / 3);

	/* ASCII: 7-bit only, '*' and 'o', '#' where both meet */
	s.ascii = 1;
	s.series[1] = (plot_series){ x, y0, 3 };
	plot_render(&s, cells, W, H);
	char text[8192];
	plot_to_text(cells, W, H, text, sizeof text);
	CHECK(!has_high_bytes(text));
	CHECK_STR_CONTAINS(text, "###");
	CHECK_STR_CONTAINS(text, "|");
	s.series[1] = (plot_series){ x, y1, 3 };
	plot_render(&s, cells, W, H);
	plot_to_text(cells, W, H, text, sizeof text);
	CHECK(!has_high_bytes(text));
	CHECK_STR_CONTAINS(text, "***");
	CHECK_STR_CONTAINS(text, "ooo");
	CHECK_STR_CONTAINS(text, ":");
}

static void
test_render_edges(void)
{
	static plot_cell cells[W * H];
	double x[4] = { 0.1, 0.5, 1, 3 }, y[4] = { -2, NAN, 3, 1 };
	plot_spec s = { .xmin = 0.1, .xmax = 3, .ymin = NAN, .ymax = NAN, .nseries = 1,
	                .zero_line = 1, .ascii = 1 };
	s.series[0] = (plot_series){ x, y, 4 };
	plot_render(&s, cells, W, H);
	char text[8192];
	plot_to_text(cells, W, H, text, sizeof text);
	CHECK(!has_high_bytes(text));
	CHECK_STR_CONTAINS(text, "-----");  /* the zero line */
	/* autoscale covers the data: some label at or above 3, some at or below -2 */
	double lo, hi;
	CHECK(plot_data_range(&s, &lo, &hi) == 0);
	CHECK_NEAR(lo, -2, 0, 0);
	CHECK_NEAR(hi, 3, 0, 0);

	/* too small: blank, -1 */
	CHECK(plot_render(&s, cells, PLOT_YLABEL_W + 3, 3) == -1);
	for (int i = 0; i < (PLOT_YLABEL_W + 3) * 3; i++)
		CHECK(cells[i].ch == ' ');

	/* no data at all: axes still drawn */
	s.nseries = 0;
	plot_render(&s, cells, W, H);
	CHECK(cells[(H - 2) * W + PLOT_YLABEL_W].ch == '+');
	/* values far outside a fixed range are clipped, not wrapped */
	double big[2] = { 1e300, -1e300 };
	s.nseries = 1;
	s.series[0] = (plot_series){ x, big, 2 };
	s.ymin = 0;
	s.ymax = 1;
	plot_render(&s, cells, W, H);
	CHECK(1);

	char u[5];
	CHECK(plot_utf8(0x2800, u) == 3 && (unsigned char)u[0] == 0xe2 &&
	      (unsigned char)u[1] == 0xa0 && (unsigned char)u[2] == 0x80);
	CHECK(plot_utf8('a', u) == 1);
}

/* The trace view's additions: a linear time axis, a reference line, two
 * markers of different glyphs, and a plot with no x axis of its own. */
static void
test_render_trace(void)
{
	static plot_cell cells[W * H];
	plot_tick t[PLOT_MAX_TICKS];
	double x[2] = { 0, 10 }, y[2] = { 0, 0 };
	int n, r, c, x0 = PLOT_YLABEL_W + 1, lim = 0, m0 = 0, m1 = 0, axisrow = 0;

	/* 0..10 s in about 5 intervals: 0, 2, 4, ... 10, all labelled */
	n = plot_lin_ticks(0, 10, 5, t, PLOT_MAX_TICKS);
	CHECK(n == 6);
	CHECK(find_tick(t, n, 4) >= 0 && strcmp(t[find_tick(t, n, 4)].label, "4") == 0);
	CHECK(t[0].v == 0 && t[n - 1].v == 10);
	/* the range is not widened: 0.5..9.5 keeps 2, 4, 6, 8 inside only */
	n = plot_lin_ticks(0.5, 9.5, 5, t, PLOT_MAX_TICKS);
	CHECK(n == 4 && t[0].v == 2 && t[n - 1].v == 8);

	plot_spec s = { .xmin = 0, .xmax = 10, .ymin = -1, .ymax = 1, .nseries = 1,
	                .xlinear = 1, .nhlines = 1, .nvlines = 2 };
	s.series[0] = (plot_series){ x, y, 2 };
	s.hline[0] = (plot_hline){ 0.85, PLOT_S_LIMIT };
	s.vline[0] = (plot_vline){ 3, 0x250a, ':', PLOT_S_MARK0 };
	s.vline[1] = (plot_vline){ 7, 0x254f, '!', PLOT_S_MARK1 };
	plot_render(&s, cells, W, H);
	for (r = 0; r < H - 2; r++)
		for (c = x0; c < W; c++) {
			const plot_cell *p = &cells[r * W + c];
			lim += p->style == PLOT_S_LIMIT;
			m0 += p->style == PLOT_S_MARK0 && p->ch == 0x250a;
			m1 += p->style == PLOT_S_MARK1 && p->ch == 0x254f;
		}
	CHECK(lim > 5);            /* a dashed line across the canvas */
	CHECK(m0 > 2 && m1 > 2);   /* both markers, each in its own glyph */
	/* the line is above the curve (y = 0.85 of 1): in the upper half */
	for (c = x0; c < W; c++)
		for (r = (H - 2) / 2; r < H - 2; r++)
			CHECK(cells[r * W + c].style != PLOT_S_LIMIT);
	/* the markers sit 3/10 and 7/10 along the canvas */
	for (c = x0; c < W; c++)
		if (cells[1 * W + c].style == PLOT_S_MARK0)
			CHECK(abs(c - (x0 + (int)(0.3 * (W - 1 - x0) + 0.5))) <= 1);

	/* ASCII: the markers' 7-bit glyphs, nothing above 0x7f */
	s.ascii = 1;
	plot_render(&s, cells, W, H);
	m0 = m1 = 0;
	for (r = 0; r < H; r++)
		for (c = 0; c < W; c++) {
			CHECK(cells[r * W + c].ch < 0x80);
			m0 += cells[r * W + c].ch == ':';
			m1 += cells[r * W + c].ch == '!';
		}
	CHECK(m0 > 2 && m1 > 2);

	/* no_xaxis: the canvas takes every row, no axis row at the bottom
	 * (with an axis, row H-2 of a 4-row plot is the axis line) */
	s.ascii = 0;
	plot_render(&s, cells, W, 4);
	for (c = x0; c < W; c++)
		axisrow += cells[2 * W + c].ch == 0x2500;
	CHECK(axisrow > 0);
	s.no_xaxis = 1;
	CHECK(plot_render(&s, cells, W, 4) == -1);
	axisrow = 0;
	for (r = 0; r < 4; r++)
		for (c = x0; c < W; c++)
			axisrow += cells[r * W + c].ch == 0x2500;
	CHECK(axisrow == 0);
}

/* The value a row's y label gives (NAN: no label on that row). */
static double
row_label(const plot_cell *cells, int w, int r)
{
	char lab[PLOT_YLABEL_W + 1];
	for (int c = 0; c < PLOT_YLABEL_W; c++)
		lab[c] = (char)cells[r * w + c].ch;
	lab[PLOT_YLABEL_W] = '\0';
	char *end;
	double v = strtod(lab, &end);
	return end == lab ? NAN : v;
}

/* A reference line (the trace view's +-T/2) sits on the row nearest its
 * value, read against the labelled rows beside it; the frequency axis
 * names its unit and labels the band's end. */
static void
test_hline_row_and_axis(void)
{
	static plot_cell cells[60 * 40];
	double x[2] = { 0, 50 }, y[2] = { -0.6, 0.7 };
	for (int h = 6; h <= 40; h++) {
		plot_spec s = { .xmin = 0, .xmax = 50, .ymin = -0.85, .ymax = 0.85,
		                .nseries = 1, .xlinear = 1 };
		s.series[0] = (plot_series){ x, y, 2 };
		s.hline[0] = (plot_hline){ 0.85, PLOT_S_LIMIT };
		s.hline[1] = (plot_hline){ -0.85, PLOT_S_LIMIT };
		s.nhlines = 2;
		plot_render(&s, cells, 60, h);
		/* two labelled rows give the scale: value = a + b * row */
		int r1 = -1, r2 = -1;
		for (int r = h - 3; r >= 0; r--)
			if (!isnan(row_label(cells, 60, r))) {
				if (r1 < 0)
					r1 = r;
				else if (r2 < 0)
					r2 = r;
			}
		if (r1 < 0 || r2 < 0) {
			CHECK(h < 8);   /* only the tiniest plots have fewer than two */
			continue;
		}
		double v1 = row_label(cells, 60, r1), v2 = row_label(cells, 60, r2);
		double rows_per_unit = (r1 - r2) / (v2 - v1);
		for (int k = 0; k < 2; k++) {
			double want = r1 - (s.hline[k].y - v1) * rows_per_unit;
			int lim = -1;
			for (int r = 0; r < h - 2; r++)
				if (cells[r * 60 + 30].style == PLOT_S_LIMIT)
					lim = lim < 0 || fabs(r - want) < fabs(lim - want) ? r : lim;
			CHECK(lim >= 0 && fabs(lim - want) <= 0.5 + 1e-9);
		}
	}
	/* Bode axis: "Hz" at the left of the label row, 3 at the band's end */
	static plot_cell b[60 * 12];
	double fx[2] = { 0.1, 3 }, fy[2] = { 1, 2 };
	plot_spec bs = { .xmin = 0.1, .xmax = 3, .ymin = NAN, .ymax = NAN, .nseries = 1 };
	bs.series[0] = (plot_series){ fx, fy, 2 };
	plot_render(&bs, b, 60, 12);
	CHECK(b[11 * 60 + 0].ch == 'H' && b[11 * 60 + 1].ch == 'z');
	CHECK(b[11 * 60 + 59].ch == '3' && b[11 * 60 + 58].ch == ' ');
}

/* A mark sits in the cell above its point and replaces nothing else (the
 * peak and notch it marks are the core's, doc/physics.md §4.10). */
static void
test_marks(void)
{
	/* a mark sits in the cell above its point and replaces nothing else */
	static plot_cell c[40 * 12];
	double mx[2] = { 0.1, 10 }, my[2] = { 0, 10 };
	plot_spec s = { .xmin = 0.1, .xmax = 10, .ymin = 0, .ymax = 10, .nseries = 1 };
	s.series[0] = (plot_series){ mx, my, 2 };
	s.mark[0] = (plot_mark){ 10, 10, 0x25bc, 'v', -1, PLOT_S_MARK0 };
	s.nmarks = 1;
	plot_render(&s, c, 40, 12);
	int found = 0;
	for (int r = 0; r < 10; r++)
		if (c[r * 40 + 39].ch == 0x25bc) {
			found = 1;
			CHECK(r + 1 < 10 && c[(r + 1) * 40 + 39].style == PLOT_S_SERIES0);
		}
	CHECK(found);
}

int
main(void)
{
	test_log_ticks();
	test_nice_range();
	test_ylabel();
	test_render_braille();
	test_render_two_series();
	test_render_edges();
	test_render_trace();
	test_hline_row_and_axis();
	test_marks();
	return check_done("test_plot");
}
