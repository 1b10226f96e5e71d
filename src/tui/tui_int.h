/* tui_int.h - the designer's own state, shared by its modules.
 *
 *   tui.c       the main loop and the one owner of modes and prompts: key
 *               and command handlers return a tui_react saying what should
 *               happen, and only tui.c changes the mode, opens the command
 *               line or a question, and decides to redraw or quit
 *   term.c      curses' life cycle, signals, crash restore, Ctrl-Z
 *   keys.c      the keys of normal mode
 *   draw*.c     panels: title, parameter editor, plots, status and command
 *               line (draw_int.h); they read the state and never write it
 *   cmdline.c   GNU Readline glue (callback interface), completion, history
 *   commands.c  the ':' commands, their table (dispatch and help)
 *   views.c     the table of right-hand views (TUI_VIEWS below): names,
 *               drawing, keys, help; tui_set_view() in tui.c shows one
 *   jobs.c      the trace view's traces, ':export'
 *   studyjob.c  ':study': a study's cases, the study view's keys
 *   ampjob.c    the amplitude views' family and critical steer
 *   manjob.c    ':manoeuvre NAME': the manoeuvre view's runs
 *   designjob.c ':sensitivity', ':optimise', ':fit'
 *               (each of these five keeps only its compute function and
 *               how it takes the result: job.c runs them)
 * and, in libdesigner.a (no terminal code; unit-tested on their own):
 *   job.c       the one background-job runner and its wake pipe
 *   session.c   configs, sweeps, undo/redo (recovery.c: recovery files)
 *   plot.c      the plot canvas
 *   cmdparse.c  the ':' line cut into words, what a word completes to
 *
 * Owns: one struct tui per tui_run(), on its stack; it owns the session,
 * the self-pipe and the open question's data (tui_prompt: freed by its
 * free function when answered or at the end).  Only curses and readline
 * are process-global; the single static pointer to the struct lives in
 * cmdline.c (readline's callbacks take no context), and what the signal
 * handlers need (flags, the saved terminal modes and restore strings) in
 * term.c (see there for why).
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
	MODE_CONFIRM,   /* a y/n question (tui_prompt) on the command line */
	MODE_HELP,
	MODE_FIND       /* '/': a key name typed to select it, via readline */
} tui_mode;

/* What a key or command handler wants to happen; only tui.c acts on it
 * (tui_apply), so the mode has one owner.  A bitmask: TR_ASK with TR_QUIT
 * cannot both be meant, tui_apply takes them in the order listed. */
typedef unsigned tui_react;
enum {
	TR_NONE = 0,
	TR_REDRAW = 1u << 0,    /* the screen is stale */
	TR_NORMAL = 1u << 1,    /* leave the line or the help */
	TR_COMMAND = 1u << 2,   /* open the ':' line */
	TR_EDIT = 1u << 3,      /* edit t->edit_key in place */
	TR_FIND = 1u << 4,      /* open the '/' line */
	TR_HELP = 1u << 5,      /* the help screen */
	TR_ASK = 1u << 6,       /* t->prompt holds a question (tui_ask) */
	TR_SUSPEND = 1u << 7,   /* Ctrl-Z: stop until 'fg' */
	TR_CLEAR = 1u << 8,     /* Ctrl-L: repaint every cell */
	TR_QUIT = 1u << 9
};

struct tui;
/* A y/n question carries its own continuation (the way tmux's
 * confirm-before does): FN gets the answer (1 yes, 0 no) and DATA, and
 * returns what should happen next (it may ask again); FREE_FN (may be NULL)
 * frees DATA once the question is gone, answered or not.  With YN_ONLY
 * only y and n (and EXTRA, if set) answer, other keys are ignored; else
 * anything but y (or EXTRA) is no, the safe answer.  FN's YES is 1 for y,
 * 0 for no, 2 for EXTRA. */
typedef tui_react (*tui_answer_fn)(struct tui *t, int yes, void *data);
typedef struct tui_prompt {
	char question[1024];
	tui_answer_fn fn;          /* NULL: no question */
	void (*free_fn)(void *data);
	void *data;
	int yn_only;
	int extra;                 /* a third answer's key ('m'), or 0 */
} tui_prompt;

enum { PANEL_EDITOR = 0, PANEL_PLOT = 1 };

struct tui;
/* The right-hand views (doc/designer.md §2.2).  Exactly one is shown,
 * t->view, and only tui_set_view() (tui.c) changes it: a view asked for is
 * the view shown.  A view is one row here, in the order ':view' lists them:
 *   ID       its enum name (VIEW_ID)
 *   NAME     its ':view NAME'
 *   HOTKEY   the key that shows it (0: none); the rows sharing a key are
 *            cycled in order by it, and after the last it returns to the
 *            Bode plots ('a': family, critical steer, Bode)
 *   DRAW     its drawing: void DRAW(const tui *, int y0, int x0, int h, int w)
 *   KEY      its own keys, tried first in normal mode (NULL: none):
 *            tui_react KEY(tui *, int ch, int *known)
 *   READY    what it needs before it can be shown (NULL: nothing):
 *            const char *READY(const tui *) says why not, or NULL
 *   HELP     the line the status row shows when it opens ("": clear),
 *            also listed by ':view' and the help screen
 * views.c holds the table made from these rows; the functions named are
 * declared in draw_int.h, views.c or the module's header. */
#define TUI_VIEWS(X) \
	X(BODE, "bode", 0, draw_plots, NULL, NULL, "") \
	X(TRACE, "trace", 't', draw_trace_view, keys_trace, view_needs_sweep, \
	  "trace view: Left/Right change the frequency, t returns to the Bode plots") \
	X(FAMILY, "family", 'a', draw_amp_view, NULL, view_needs_sweep, \
	  "family view: the baseline at each steer of [test] amplitudes; a: critical steer") \
	X(CRITICAL, "critical", 'a', draw_amp_view, NULL, view_needs_sweep, \
	  "critical-steer view: the steer that lifts a wheel; a: Bode plots") \
	X(MANOEUVRE, "manoeuvre", 0, draw_manoeuvre_view, NULL, manjob_ready, \
	  "manoeuvre view: recomputed after every edit; Esc returns to the plots") \
	X(STUDY, "study", 0, draw_study_view, studyjob_key, studyjob_ready, \
	  "study view: j/k select a case, Enter opens it as the variant, Esc the plots") \
	X(ANALYSIS, "design", 0, draw_design_view, designjob_key, designjob_ready, \
	  "design view: j/k select, b/v the vehicle, Esc the plots") \
	X(FMVSS126, "fmvss126", 0, draw_fmvss126_view, NULL, manjob_ready_fmvss126, \
	  "FMVSS 126 view: the sine-with-dwell series, recomputed after every edit; Esc returns to the plots") \
	X(TYRE, "tyre", 0, draw_tyre_view, NULL, NULL, \
	  "tyre view: each axle's tyre at its static load; :tyre or Esc returns")

#define TUI_VIEW_ENUM(id, name, hotkey, draw, key, ready, help) VIEW_##id,
typedef enum { TUI_VIEWS(TUI_VIEW_ENUM) VIEW_COUNT } tui_view_id;
#undef TUI_VIEW_ENUM

typedef struct tui_view {
	const char *name;
	int hotkey;
	void (*draw)(const struct tui *t, int y0, int x0, int h, int w);
	unsigned (*key)(struct tui *t, int ch, int *known);
	const char *(*ready)(const struct tui *t);
	const char *help;
} tui_view;

/* views.c: the table, indexed by tui_view_id */
extern const tui_view tui_views[VIEW_COUNT];
int view_lookup(const char *name);       /* tui_view_id, or -1 */
/* The view HOTKEY shows from view CUR (see TUI_VIEWS), or -1: not a view key. */
int view_for_hotkey(int cur, int hotkey);
/* A READY function: the baseline must have been swept. */
const char *view_needs_sweep(const struct tui *t);
enum { LOWER_PHASE = 0, LOWER_DELTA = 1 };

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
struct tui_study;
struct tui_amp;
struct tui_measured;
typedef struct tui_man tui_man;

typedef struct tui {
	session ses;
	const zmp_tui_options *opt;
	tui_mode mode;             /* tui.c's only (tui_apply) */
	tui_prompt prompt;         /* the question of MODE_CONFIRM */

	int panel;                 /* PANEL_* with the focus */
	int shown;                 /* whose parameters the editor shows */
	int sel;                   /* selected key (index of config_key_at) */
	int top;                   /* first editor row shown */
	double fcur_hz;            /* frequency cursor: the frequency, kept
	                              across grid changes (tui_cursor_index) */
	int lower;                 /* LOWER_*: the second plot when only two fit */
	int lower_set;             /* the user chose it (else it follows the variant) */
	int help_top;

	tui_view_id view;          /* the right-hand view: tui.c's only (tui_set_view) */
	struct job_runner *runner; /* job.h: every background job, one wake pipe */
	int trace_top;             /* the first trace plot shown when not all fit */
	tui_trace trace;
	struct tui_jobs *jobs;     /* jobs.c's own state */
	struct tui_study *study;   /* studyjob.c's: the loaded study, or NULL */
	struct tui_design *design; /* designjob.c's, or NULL before the first */
	int cop_overlay;           /* 'c': y_cop over y_zmp in the Bode plots */
	struct tui_amp *amp;       /* ampjob.c's own state */
	tui_man *man;              /* manjob.c's: the runs and the shown result */

	int ascii;                 /* 7-bit glyphs only */
	int color;
	int too_small;             /* tui_settle(), before each frame */

	char msg[ZMP_ERR_MAX + 256];
	int msg_err;
	char edit_key[ZMP_NAME_MAX + 32];
	char find_last[ZMP_NAME_MAX + 32];  /* the last '/' text, for 'n' */

	int quit;
	int status;
	int selfpipe[2];
	int eof_count;
	int dirty_screen;
	struct tui_measured *measured;   /* ':measured FILE' (measured_view.h), or NULL */
} tui;

/* draw.c: every frame whole from the state, which it only reads (what
 * moves with the window - the editor's scroll, the help's - is settled by
 * tui_settle() before, with draw_editor_top() and draw_help_top()). */
/* The message takes the status row too (too long for one line at width W);
 * the next key in normal mode gives the row back to the sweep status. */
int draw_msg_two_lines(const tui *t, int w);
int draw_init_colors(void);     /* 1 when colours are used */
void draw_screen(const tui *t);
int draw_min_ok(int rows, int cols);
/* The editor's first row for a screen of ROWS x COLS: T->top moved just
 * enough to show the selection (with its group header when it fits). */
int draw_editor_top(const tui *t, int rows, int cols);
int draw_help_top(const tui *t, int rows, int cols);   /* T->help_top, clamped */
/* The Bode view shows gain, phase and delta at once on ROWS lines (else
 * two: gain and t->lower's). */
int draw_plots_three(const tui *t, int rows);

/* term.c: the terminal and the signals (see there) */
int term_check(char *why, size_t len);   /* 0: curses can draw on $TERM */
int term_start(void);
void term_restore(void);        /* endwin() once; safe to call again (atexit) */
int term_active(void);
int term_signals_install(int selfpipe[2]);
void term_signals_uninstall(int selfpipe[2]);
int term_pending(void);         /* SIGHUP/SIGTERM/SIGINT raised, or 0 */
int term_take_winch(void);      /* a resize (or SIGCONT) since the last call */
int term_take_tstp(void);       /* a SIGTSTP from kill since the last call */
void term_resize(void);
void term_suspend(void);        /* give the terminal back and stop; on 'fg' take it */

/* cmdline.c */
void cmdline_init(tui *t);
void cmdline_fini(tui *t);
/* Readline on the bottom line (MODE_COMMAND, MODE_FIND) or in the edit
 * field (MODE_EDIT).  tui.c calls these when it changes the mode. */
void cmdline_begin(tui_mode mode, const char *prefill);
/* A key for readline; when it ends the line, what the line's handler
 * wants, with TR_NORMAL. */
tui_react cmdline_key(tui *t, int ch);
void cmdline_abort(void);
const char *cmdline_prompt(void);
const char *cmdline_buffer(void);
int cmdline_point(void);        /* display column of the cursor in the buffer */
void cmdline_history_add(const char *line);

/* commands.c */
tui_react cmd_execute(tui *t, const char *line);
/* The in-place edit's Enter: KEY of the shown config set to TEXT. */
tui_react cmd_set_value(tui *t, const char *key, const char *text);
/* After an edit of KEY went through: the message naming the vehicle. */
tui_react cmd_edited(tui *t, const char *key);
/* The help screen's lines, generated from the keys and the command table
 * and the view table, wrapped at W columns, naming the glyphs as drawn: *N
 * lines in a buffer the caller frees. */
char **help_build(int w, int ascii, int *n);   /* ASCII: the 7-bit glyphs */
void help_free(char **lines, int n);

/* jobs.c: traces and exports, run by job.c.  jobs_cancel() stops the
 * trace; the runner's fini waits for the exports (and runs the queued
 * ones); jobs_fini() then frees what is left. */
int jobs_init(tui *t);          /* 0, or -1 with errno */
void jobs_cancel(tui *t);
void jobs_fini(tui *t);
tui_react jobs_poll(tui *t);    /* start the trace the view wants */
int jobs_timeout_ms(const tui *t);   /* poll() timeout the debounce needs; -1 none */
/* An export of what the screen shows now; one runs at a time, the next
 * waits (queued) and starts when it is done.  Reports in t->msg. */
tui_react jobs_export(tui *t, const char *dir, int force);
const char *jobs_exporting(const tui *t);   /* the DIR being exported, or NULL */
int jobs_queued(const tui *t);  /* exports waiting for the running one */
int jobs_tracing(const tui *t);
int trace_current(const tui *t);
/* 1 if the baseline's test is a chirp: the trace view shows its record. */
int tui_trace_chirp(const tui *t);
/* The frequency cursor on the baseline's grid: the point nearest
 * t->fcur_hz (-1 without results), and its frequency (0 without). */
int tui_cursor_index(const tui *t);
double tui_cursor_freq(const tui *t);

/* studyjob.c (studyjob.h): ':study FILE' loads and runs a study (errors
 * in t->msg), studyjob_cancel() stops a running one (1 if one ran),
 * studyjob_poll() takes what the workers published; studyjob_key() is the
 * study view's keys (*KNOWN 0: not one of them). */
tui_react studyjob_start(tui *t, const char *path);
int studyjob_running(const tui *t);
/* A running study's cases done and in all: 1, or 0 when none runs. */
int studyjob_progress(const tui *t, long *done, long *total);
int studyjob_cancel(tui *t);
void studyjob_fini(tui *t);
tui_react studyjob_key(tui *t, int ch, int *known);
const char *studyjob_ready(const tui *t);   /* NULL, or why no study view */

/* manjob.c: ':manoeuvre NAME' opens the manoeuvre view (NAME "": toggles
 * it); manjob_poll() takes a finished run and starts the one the current
 * parameters need (jobs_poll calls it); manjob_result() is what the view
 * draws (NULL: nothing yet) with the last error, whether it is of the
 * current parameters, whether a run is going and how long the last took. */
struct zmp_manoeuvre_set;
tui_react manjob_start(tui *t, const char *name);
tui_react manjob_poll(tui *t);
void manjob_fini(tui *t);
const char *manjob_ready(const tui *t);     /* NULL, or why no manoeuvre view */
const char *manjob_ready_fmvss126(const tui *t);   /* NULL, or why no FMVSS 126 view */
const struct zmp_manoeuvre_set *manjob_result(const tui *t, const char **error, int *current,
                                             int *running, double *ms);
int manjob_kind(const tui *t);
/* ':fmvss126': the same job running FMVSS 126's series instead of one
 * manoeuvre (manjob_kind() is then MANJOB_FMVSS126), shown by the view of
 * its own (VIEW_FMVSS126) that draw_fmvss.c draws. */
#define MANJOB_FMVSS126 ZMP_MAN_N
tui_react manjob_fmvss126(tui *t);
void draw_fmvss126_view(const tui *t, int y0, int x0, int h, int w);
/* A copy of the view's result for an export into *OUT (NULL when there is
 * none of the current parameters); -1: no memory. */
int manjob_copy(const tui *t, struct zmp_manoeuvre_set **out);
/* designjob.c (designjob.h): ':sensitivity', ':optimise', ':fit' (KIND:
 * DJ_*) on a worker thread; designjob_cancel() stops a running one (1 if
 * one ran); designjob_key() is the design view's keys. */
tui_react designjob_start(tui *t, int kind, char *args);
int designjob_running(const tui *t);
int designjob_progress(const tui *t, int *done, int *total);
int designjob_cancel(tui *t);
void designjob_fini(tui *t);
tui_react designjob_key(tui *t, int ch, int *known);
const char *designjob_ready(const tui *t);  /* NULL, or why no design view */
/* The finished analysis's block (a copy, the caller's; NULL when none), for
 * ':export' (its tornado, history or fit plot).  0 or -1 (no memory). */
int designjob_results(const tui *t, struct zmp_design **out);

/* keys.c */
tui_react keys_normal(tui *t, int ch);   /* a key in MODE_NORMAL */
tui_react keys_trace(tui *t, int ch, int *known);   /* the trace view's ] and [ */
/* '/': select the first key (from the row after the selection, wrapping)
 * that holds TEXT as a whole word ('_' and '.' part words), else the first
 * that holds it at all; 0, or -1 when none does. */
int keys_find(tui *t, const char *text, int from_next);

/* tui.c */
tui_react tui_message(tui *t, int is_error, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
tui_react tui_request_quit(tui *t, int force);
/* Ask QUESTION (y/n); FN carries on with the answer (see tui_prompt). */
tui_react tui_ask(tui *t, const char *question, tui_answer_fn fn, void *data,
                  void (*free_fn)(void *), int yn_only);
/* A fatal error found by the program: recovery file, endwin(), then
 * "zmptui: fatal: MESSAGE" on stderr; the loop ends and tui_run returns 2. */
void tui_fatal(tui *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
tui_react tui_after_edit(tui *t);
/* The one setter of t->view: V shown from now on (its READY refusing: the
 * view stays and the message says why), its HELP as the message.  A view
 * that is no longer there to show (its study closed...) is left with
 * tui_set_view(t, VIEW_BODE). */
tui_react tui_set_view(tui *t, tui_view_id v);
const zmp_config *tui_shown_config(const tui *t);
const char *tui_vehicle_name(const tui *t, int which);   /* "baseline"/"variant" */

#endif
