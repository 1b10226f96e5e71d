/* tui_int.h - the designer's own state, shared by its modules.
 *
 *   tui.c       main loop, signals, modes (normal/edit/command/confirm/help)
 *   keys.c      the keys of normal mode
 *   draw*.c     panels: title, parameter editor, plots, status and command line
 *               (draw_int.h)
 *   cmdline.c   GNU Readline glue (callback interface), completion, history
 *   commands.c  the ':' commands
 *   jobs.c      background threads: the trace view's traces, ':export'
 * and, in libdesigner.a (no terminal code; unit-tested on their own):
 *   session.c   configs, sweeps, undo/redo, recovery
 *   plot.c      the plot canvas
 *   cmdparse.c  the ':' line cut into words, what a word completes to
 *
 * Owns: one struct tui per tui_run(), on its stack; it owns the session and
 * the self-pipe.  Only curses and readline are process-global; the single
 * static pointer to the struct lives in cmdline.c (readline's callbacks
 * take no context), and what the signal handlers need (flags, the saved
 * terminal modes and restore strings) in tui.c (see there for why).
 */
#ifndef ZMP_TUI_INT_H
#define ZMP_TUI_INT_H

/* ncursesw's wide-character API (add_wch, cchar_t) is declared only when
 * these are defined before <curses.h>: every file that draws includes this
 * header first. */
#ifndef _XOPEN_SOURCE_EXTENDED
#define _XOPEN_SOURCE_EXTENDED 1
#endif
#ifndef NCURSES_WIDECHAR
#define NCURSES_WIDECHAR 1
#endif

#include <limits.h>
#include <signal.h>

#include "tui/session.h"
#include "tui/tui.h"

typedef enum {
	MODE_NORMAL = 0,
	MODE_EDIT,      /* a value edited in place, via readline */
	MODE_COMMAND,   /* the ':' line, via readline */
	MODE_CONFIRM,   /* a y/n question on the command line */
	MODE_HELP
} tui_mode;

typedef enum {
	CONFIRM_NONE = 0,
	CONFIRM_QUIT,
	CONFIRM_RECOVER,
	CONFIRM_OVERWRITE,  /* ':w' over a file changed on disk (commands.c) */
	CONFIRM_LOAD        /* ':load'/':variant' over unsaved edits (commands.c) */
} tui_confirm;

enum { PANEL_EDITOR = 0, PANEL_PLOT = 1 };
enum { LOWER_PHASE = 0, LOWER_DELTA = 1 };

typedef struct tui_recovery {
	int which;                 /* SES_BASE / SES_VAR */
	char path[PATH_MAX + 64];  /* the recovery file */
	char of[PATH_MAX];         /* the file it recovers */
} tui_recovery;

/* The time histories the trace view shows (jobs.c fills it, draw.c reads
 * it).  Kept while the next one is computed, so the view never blanks;
 * trace_current() says whether it is of the cursor's frequency and the
 * current parameters. */
typedef struct tui_trace {
	zmp_trace tr[2];          /* baseline, variant (n == 0: none) */
	int have;                 /* tr[] hold the traces of FREQ_HZ, GEN */
	char error[ZMP_ERR_MAX];  /* or why they could not be computed */
	double freq_hz;           /* the frequency of tr[] or of the error */
	unsigned gen;             /* the session generation (ses.gen) */
	double ms;                /* how long the trace took */
} tui_trace;

struct tui_jobs;

/* A ':w' / ':wq' under way (commands.c).  It stops at a file that changed
 * on disk to ask, and carries on from the answer. */
typedef struct tui_saving {
	int todo[2];               /* SES_BASE / SES_VAR still to write */
	int force[2];              /* the user said "overwrite" for it */
	int asking;                /* the file the question is about */
	int then_quit;             /* ':wq' */
	char path[PATH_MAX];       /* ':w FILE', else "" (own files) */
	char done[600];            /* names written so far, for the message */
} tui_saving;

typedef struct tui {
	session ses;
	const zmp_tui_options *opt;
	tui_mode mode;
	tui_confirm confirm;
	char question[1024];
	tui_recovery recover[2];
	int nrecover;
	tui_saving saving;
	int load_which;            /* CONFIRM_LOAD: SES_BASE / SES_VAR ... */
	char load_path[PATH_MAX];  /* ... and the file (tilde-expanded) */

	int panel;                 /* PANEL_* with the focus */
	int shown;                 /* whose parameters the editor shows */
	int sel;                   /* selected key (index of config_key_at) */
	int top;                   /* first editor row shown */
	int fcur;                  /* frequency cursor: baseline point index */
	int lower;                 /* LOWER_*: the second plot when only two fit */
	int lower_set;             /* the user chose it (else it follows the variant) */
	int help_top;

	int trace_view;            /* 't': time histories instead of the Bode plots */
	tui_trace trace;
	struct tui_jobs *jobs;     /* jobs.c's own state */

	int ascii;                 /* 7-bit glyphs only */
	int color;
	int too_small;

	char msg[ZMP_ERR_MAX + 256];
	int msg_err;
	char edit_key[ZMP_NAME_MAX + 32];
	int edit_y, edit_x, edit_w;  /* where draw.c put the edit field */
	int cur_y, cur_x;            /* where the terminal cursor goes (-1: hidden) */

	int quit;
	int status;
	int selfpipe[2];
	int eof_count;
	int dirty_screen;
} tui;

/* draw.c */
/* The message takes the status row too (too long for one line at width W);
 * the next key in normal mode gives the row back to the sweep status. */
int draw_msg_two_lines(const tui *t, int w);
void draw_init_colors(tui *t);
void draw_screen(tui *t);
int draw_min_ok(int rows, int cols);

/* cmdline.c */
void cmdline_init(tui *t);
void cmdline_fini(tui *t);
void cmdline_begin(tui *t, tui_mode mode, const char *prefill);
void cmdline_key(tui *t, int ch);
void cmdline_abort(tui *t);
const char *cmdline_prompt(void);
const char *cmdline_buffer(void);
int cmdline_point(void);        /* display column of the cursor in the buffer */
void cmdline_history_add(const char *line);

/* commands.c */
void cmd_execute(tui *t, const char *line);
void cmd_save_answer(tui *t, int yes);   /* the CONFIRM_OVERWRITE answer */
void cmd_load_answer(tui *t, int yes);   /* the CONFIRM_LOAD answer */
const char *const *help_lines(int *n);

/* jobs.c: traces and exports on threads of their own, reporting through a
 * pipe the main loop polls (jobs_fd).  jobs_fini() waits for running jobs. */
int jobs_init(tui *t);          /* 0, or -1 with errno */
void jobs_fini(tui *t);
int jobs_fd(const tui *t);
void jobs_poll(tui *t);         /* collect finished jobs, start the trace wanted */
int jobs_timeout_ms(const tui *t);   /* poll() timeout the debounce needs; -1 none */
void jobs_export(tui *t, const char *dir, int force);   /* reports in t->msg */
const char *jobs_exporting(const tui *t);   /* the DIR being exported, or NULL */
int jobs_tracing(const tui *t);
int trace_current(const tui *t);
double tui_cursor_freq(const tui *t);   /* Hz; 0 without results */

/* keys.c */
void keys_normal(tui *t, int ch);   /* a key in MODE_NORMAL */

/* tui.c */
void tui_message(tui *t, int is_error, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
void tui_request_quit(tui *t, int force);
void tui_ask(tui *t, tui_confirm what, const char *question);   /* MODE_CONFIRM */
/* A fatal error found by the program: recovery file, endwin(), then
 * "zmptui: fatal: MESSAGE" on stderr; the loop ends and tui_run returns 2. */
void tui_fatal(tui *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void tui_after_edit(tui *t);
const zmp_config *tui_shown_config(const tui *t);

#endif
