/* plot.h - the designer's plot canvas: Bode-style plots rendered into a grid
 * of character cells, with no curses (so the unit test links with nothing).
 *
 * A plot is a log-frequency x axis with decade ticks, a linear y axis with
 * fixed-width labels, and up to PLOT_MAX_SERIES curves.  In braille mode each
 * cell carries a 2x4 dot matrix (U+2800 block); in ASCII mode a cell is one
 * dot and every glyph is 7-bit ASCII, so a non-UTF-8 console never sees a
 * byte >= 0x80 from us.  Curves differ in glyph as well as in colour (the
 * style each cell carries): baseline solid, variant dashed in braille; '*'
 * and 'o' in ASCII - colour is never the only difference.
 *
 * With xlinear the x axis is linear (the trace view's time axis, "nice"
 * ticks labelled "%g"), and reference lines (+-T/2) and markers (the
 * correlation window) can be laid under the curves.
 *
 * Owns: nothing on the heap.  plot_render() writes into a caller's array of
 * w*h plot_cell; series data stay the caller's.
 */
#ifndef ZMP_TUI_PLOT_H
#define ZMP_TUI_PLOT_H

#include <stddef.h>
#include <stdint.h>

#define PLOT_MAX_SERIES 2
#define PLOT_MAX_TICKS 64
#define PLOT_MAX_LINES 4     /* reference lines and markers of each kind */
#define PLOT_YLABEL_W 6     /* fixed width of the y labels ("-180.0") */

/* What a cell shows, so the front end can pick colours and attributes. */
typedef enum {
	PLOT_S_NONE = 0,   /* blank */
	PLOT_S_AXIS,       /* axis lines, ticks, zero line */
	PLOT_S_LABEL,      /* tick labels */
	PLOT_S_SERIES0,    /* baseline */
	PLOT_S_SERIES1,    /* variant */
	PLOT_S_BOTH,       /* both curves share the cell */
	PLOT_S_CURSOR,     /* the frequency cursor's column */
	PLOT_S_LIMIT,      /* a reference line (the trace view's +-T/2) */
	PLOT_S_MARK0,      /* a baseline marker (its correlation window) */
	PLOT_S_MARK1,      /* a variant marker */
	/* curves beyond the two a render draws, composed over it by the
	 * caller (draw_family.c: the y_cop overlay, the amplitude views) */
	PLOT_S_EXTRA0,
	PLOT_S_EXTRA1,
	PLOT_S_EXTRA2,
	PLOT_S_EXTRA3,
	PLOT_S_EXTRA4,
	PLOT_S_EXTRA5,
	PLOT_S_MEASURED,   /* a measured log's estimate (plot_spec.points) */
	PLOT_S_MEASURED_LOW  /* ... where its coherence is low: drawn apart */
} plot_style;
#define PLOT_NEXTRA 6

typedef struct plot_cell {
	uint32_t ch;       /* Unicode code point (ASCII only in ASCII mode) */
	uint8_t style;     /* plot_style */
	uint8_t cursor;    /* 1 in the cursor's column (draw reversed) */
} plot_cell;

typedef struct plot_series {
	const double *x;   /* frequencies, Hz, > 0 (times, s, with xlinear) */
	const double *y;
	int n;
} plot_series;

/* A dashed horizontal reference line at Y (drawn where no curve is). */
typedef struct plot_hline {
	double y;
	uint8_t style;             /* plot_style, e.g. PLOT_S_LIMIT */
} plot_hline;

/* A vertical marker at X in the cells no curve occupies; CH in braille
 * mode, ACH (7-bit) in ASCII mode, so markers differ in glyph too. */
typedef struct plot_vline {
	double x;
	uint32_t ch;
	char ach;
	uint8_t style;             /* PLOT_S_MARK0 / PLOT_S_MARK1 */
} plot_vline;

/* A point marked on the canvas (a peak, a notch): CH (ACH in ASCII mode)
 * in the cell ROWS_OFF rows above (-1) or below (+1) the point's own, so
 * the curve's dots stay visible. */
typedef struct plot_mark {
	double x, y;
	uint32_t ch;
	char ach;
	int rows_off;
	uint8_t style;
} plot_mark;

typedef struct plot_spec {
	double xmin, xmax;         /* Hz, xmin > 0 */
	double ymin, ymax;         /* NAN (or ymin >= ymax): autoscale */
	int ascii;                 /* 1: 7-bit glyphs only */
	int nseries;
	plot_series series[PLOT_MAX_SERIES];
	double cursor_x;           /* Hz; <= 0: no cursor */
	int zero_line;             /* draw y = 0 when in range (delta plots) */
	int degrees;               /* y ticks at multiples of 15/30/45/90/180 */
	/* The trace view's additions; all zero for a Bode plot. */
	int xlinear;               /* linear x axis (time, s; any xmin < xmax) */
	int no_xaxis;              /* no axis row or x labels: the canvas takes
	                              every row (stacked plots share the last
	                              one's time axis) */
	int exact_y;               /* ymin..ymax as given, a tick every row (not
	                              widened to nice steps: in a few ASCII rows
	                              a widened range puts a signal on one row) */
	int nhlines;
	plot_hline hline[PLOT_MAX_LINES];
	int nvlines;
	plot_vline vline[PLOT_MAX_LINES];
	int nmarks;
	plot_mark mark[PLOT_MAX_LINES];
	/* Points drawn one glyph each over the curves, in the y range with
	 * them (a measured log's estimates: rows_off 0); the caller's array. */
	int npoints;
	const plot_mark *points;
} plot_spec;

typedef struct plot_tick {
	double v;
	int major;                 /* x: a decade; y: labelled */
	int labelled;
	char label[16];
} plot_tick;

/* Ticks of a log axis over [lo, hi] (lo > 0): a major tick at every decade,
 * minor ticks at 2..9 times a decade; the decades are labelled, and when
 * fewer than three decades fall inside, 2 and 5 times a decade as well.
 * Labels are "%g"-style ("0.1", "1", "10").  Returns the count. */
int plot_log_ticks(double lo, double hi, plot_tick *ticks, int max);

/* Ticks of a linear axis over [lo, hi] about TARGET intervals apart
 * (steps 1, 2, 5 x 10^k; all major and labelled "%g"), without widening
 * the range.  Returns the count. */
int plot_lin_ticks(double lo, double hi, int target, plot_tick *ticks, int max);

/* A "nice" linear axis covering [*lo, *hi] with about TARGET intervals:
 * widens *lo and *hi to multiples of the step (1, 2, 5 x 10^k; with DEGREES
 * 15, 30, 45, 90, 180 as well) and returns the step.  An empty or
 * degenerate range is widened around its value. */
double plot_nice_range(double *lo, double *hi, int target, int degrees);

/* Format V into a label of exactly PLOT_YLABEL_W characters, right-aligned,
 * with as many decimals as STEP needs.  Returns BUF. */
char *plot_ylabel(double v, double step, char *buf, size_t len);

/* Autoscale: the y range of the finite data of the series of *spec within
 * [xmin, xmax]; 0, or -1 when there is none. */
int plot_data_range(const plot_spec *spec, double *lo, double *hi);

/* Render *spec into W x H cells (row-major): y labels, axes, ticks, x labels
 * on the last row, curves, cursor.  The canvas starts at column
 * PLOT_YLABEL_W + 1 and covers rows 0 .. H-3 (every row with no_xaxis).
 * Needs W >= PLOT_YLABEL_W + 4 and H >= 4 (2 with no_xaxis); smaller sizes
 * are filled blank and -1 is returned.  Otherwise
 * returns the cursor's cell column (-1 without a cursor). */
int plot_render(const plot_spec *spec, plot_cell *cells, int w, int h);

/* UTF-8 encode CP into BUF (>= 5 bytes); returns the length. */
int plot_utf8(uint32_t cp, char *buf);

/* Rows of CELLS as text (UTF-8), one line per row, for tests and debugging;
 * returns the length written (truncated to LEN - 1). */
size_t plot_to_text(const plot_cell *cells, int w, int h, char *buf, size_t len);

#endif
