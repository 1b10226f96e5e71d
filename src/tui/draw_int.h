/* draw_int.h - what the designer's drawing files share: colour pairs and
 * the primitives (draw.c) and each panel's entry point.
 *
 *   draw.c         primitives, title, trace view, draw_screen() (the layout)
 *   draw_editor.c  the parameter editor panel
 *   draw_plots.c   the Bode plots and the cursor's readout
 *   draw_status.c  status line, command line / question, help overlay
 *   draw_study.c   the study view (':study')
 *   draw_family.c  curves composed over a render (the y_cop overlay), the
 *                  amplitude views ('a': family, critical steer)
 *   draw_manoeuvre.c  the manoeuvre view (':manoeuvre NAME')
 *   draw_tyre.c    the tyre view (':tyre')
 *
 * Owns nothing: everything is drawn into curses' screen from struct tui
 * (tui_int.h), which every file includes first for the wide-character API.
 */
#ifndef ZMP_TUI_DRAW_INT_H
#define ZMP_TUI_DRAW_INT_H

#include <curses.h>
#include <stdint.h>

#include "tui/plot.h"
#include "tui/tui_int.h"

enum { PAIR_BASE = 1, PAIR_VAR, PAIR_BOTH, PAIR_ERR, PAIR_DIM,
       PAIR_EXTRA0 /* .. PAIR_EXTRA0 + PLOT_NEXTRA - 1: PLOT_S_EXTRA* */ };

/* Where the terminal cursor goes after a frame (y < 0: hidden): the
 * panels that hold an input field say so here, the state stays unwritten. */
typedef struct draw_cursor {
	int y, x;
} draw_cursor;

/* draw.c */
attr_t pair_attr(const tui *t, int pair);
/* One cell: a Unicode glyph in UTF-8 mode, '?' for it in ASCII mode. */
void put_cp(const tui *t, int y, int x, uint32_t cp, attr_t attr, int pair);
uint32_t box_glyph(const tui *t, uint32_t u, char a);   /* U, or A in ASCII mode */
/* UTF-8 text at (y, x), cut to W columns; returns the columns used. */
int put_str(const tui *t, int y, int x, int w, const char *s, attr_t attr);
void fill(int y, int x, int w, attr_t attr);
const char *base_name(const char *path);
/* W x H plot cells at (y0, x0), in the colours and attributes of their style. */
void blit(const tui *t, const plot_cell *cells, int y0, int x0, int w, int h);

/* The stacked time plots (trace and manoeuvre views): a plot_spec set up for the
 * time axis 0..TMAX on a canvas of PH rows (LAST: the bottom one, with the
 * axis); then drawn under its title row at Y0, with the "t s" label. */
void time_plot_spec(const tui *t, plot_spec *spec, double tmax, int ph, int last);
void time_plot_draw(const tui *t, const plot_spec *spec, int y0, int x0, int w, int ph,
                    int last);

/* the trace view (t) */
void draw_trace_view(const tui *t, int y0, int x0, int h, int w);

/* draw_editor.c */
int draw_editor_width(int cols);   /* the left panel's columns at COLS */
void draw_editor(const tui *t, int y0, int x0, int h, int w, draw_cursor *cur);
/* draw_plots.c */
void draw_plots(const tui *t, int y0, int x0, int h, int w);
/* draw_family.c */
/* The plot *SP rendered at (y0, x0), W x H, with NEXTRA more curves over it in the
 * same axes (the y range covers them all): curve k in STYLE[k]
 * (PLOT_S_*), as ASCII[k] in ASCII mode.  The extra curves go where the
 * render left a cell blank or a guide, so the plot's own curves stay on top. */
void draw_composite(const tui *t, plot_spec *sp, const plot_series *extra, int nextra,
                    const uint8_t *style, const char *ascii, int y0, int x0, int w, int h);
/* The same with curve k drawn as GLYPH[k] in each of its cells (not in
 * braille; NULL: braille) outside ASCII mode too: glyphs tell curves apart
 * without colour.  SHARE_CELLS: curve k also takes every fourth column
 * (from 2k) of the cells the plot's own curves hold, so both show. */
void draw_composite_glyphs(const tui *t, plot_spec *sp, const plot_series *extra, int nextra,
                           const uint8_t *style, const char *ascii, const uint32_t *glyph,
                           int share_cells, int y0, int x0, int w, int h);
void draw_amp_view(const tui *t, int y0, int x0, int h, int w);
/* draw_design.c */
void draw_design_view(const tui *t, int y0, int x0, int h, int w);
/* draw_study.c */
void draw_study_view(const tui *t, int y0, int x0, int h, int w);
/* draw_manoeuvre.c */
void draw_manoeuvre_view(const tui *t, int y0, int x0, int h, int w);
/* draw_tyre.c: the tyre view (':tyre') */
void draw_tyre_view(const tui *t, int y0, int x0, int h, int w);
/* draw_status.c */
void draw_status(const tui *t, int y, int w);
void draw_cmdline(const tui *t, int y, int w, draw_cursor *cur);
/* An input field of W columns at (y, x): PROMPT then readline's buffer;
 * returns the terminal cursor's column. */
int draw_field(const tui *t, int y, int x, int w, const char *prompt, attr_t attr);
/* A long text over the status row and the bottom row: where its second
 * line starts (0: it fits on one line of W). */
size_t draw_split(const char *msg, int w);
/* TEXT wrapped at its spaces to W columns, at most ROWS lines from (y, x):
 * the lines drawn.  draw_wrap_rows: how many lines it takes in W. */
int draw_wrap(const tui *t, int y, int x, int w, int rows, const char *text, attr_t attr);
int draw_wrap_rows(const char *text, int w);
void draw_help(const tui *t, int rows, int cols);

#endif
