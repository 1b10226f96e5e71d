/* tui.h - the interactive designer (ncurses + GNU Readline).
 *
 * The designer drives the engine (config, sweep, results) and draws what it
 * returns; it computes no physics.  main.c parses options and calls tui_run().
 */
#ifndef ZMP_TUI_H
#define ZMP_TUI_H

typedef struct zmp_tui_options {
	const char *load;      /* baseline .cfg path (NULL: the bundled example) */
	const char *variant;   /* variant .cfg path, or NULL */
	int ascii;             /* --ascii: no braille or other non-ASCII glyphs */
	int nthreads;          /* -j N; <= 0: one per online processor */
	int no_variant_default;/* 1 when --load was given: no example variant */
} zmp_tui_options;

/* Runs until the user quits.  Returns the process exit status (0 normal;
 * 2 when the files given could not be loaded, with the message on stderr
 * after the terminal has been restored). */
int tui_run(const zmp_tui_options *o);

#endif
