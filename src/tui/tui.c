/* tui.c - the designer's main loop and the one owner of its modes.
 *
 * One thread draws and reads keys; the engine's worker threads reach it only
 * through the session's notify pipe, which poll() watches beside the
 * keyboard and a self-pipe for signals (term.c).  Modes form a small state
 * machine, and only this file moves it: key and command handlers return a
 * tui_react (what should happen) and tui_apply() does it.
 *
 *   NORMAL --Enter--> EDIT --Enter/Esc/^C--> NORMAL
 *   NORMAL --':'----> COMMAND --Enter/Esc/^C--> NORMAL (or HELP, CONFIRM)
 *   NORMAL --'/'----> FIND --Enter/Esc/^C--> NORMAL (the key found selected)
 *   NORMAL --q/:q---> CONFIRM (unsaved edits) --y--> quit, else NORMAL
 *   NORMAL --:w-----> CONFIRM (file changed on disk) --y--> saved, else NORMAL
 *   NORMAL --:load--> CONFIRM (unsaved edits) --y--> loaded, else NORMAL
 *   start  ---------> CONFIRM (recovery file found) --y/n--> NORMAL
 *   NORMAL --?------> HELP --any key--> NORMAL
 *
 * A question (CONFIRM) carries its own continuation (tui_prompt): the
 * answer goes to the function that asked, with its own data, and what it
 * returns is applied like any key's reaction - so a ':wq' that stops at a
 * file changed on disk, or two recovery files in a row, need no parked
 * state here.
 *
 * The right-hand view (Bode, trace, family, ... : the table in tui_int.h)
 * is not a mode: it only changes what the plot area shows and which keys
 * are tried first; tui_set_view() below is the one place it changes.
 * Background work (traces, exports, the amplitude views, manoeuvres,
 * studies, design analyses) runs on job.c's runner, whose one wake pipe
 * poll() watches as well.
 * Signals and the terminal's life cycle are term.c's.  Fatal errors the
 * program itself finds go through tui_fatal(): recovery file, endwin(),
 * then the message, status 2.
 */
#include "tui/tui_int.h"
#include "tui/measured_view.h"

#include <curses.h>
#include <errno.h>
#include <langinfo.h>
#include <locale.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/base/datadir.h"
#include "tui/ampjob.h"
#include "tui/job.h"

tui_react
tui_message(tui *t, int is_error, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(t->msg, sizeof t->msg, fmt, ap);
	va_end(ap);
	t->msg_err = is_error;
	return TR_REDRAW;
}

const zmp_config *
tui_shown_config(const tui *t)
{
	const zmp_config *c = t->ses.c[t->shown].cfg;
	return c ? c : t->ses.c[SES_BASE].cfg;
}

const char *
tui_vehicle_name(const tui *t, int which)
{
	(void)t;
	return which == SES_BASE ? "baseline" : "variant";
}

tui_react
tui_after_edit(tui *t)
{
	if (t->ses.c[SES_VAR].cfg == NULL)
		t->shown = SES_BASE;
	measured_refresh(t);   /* eq. 3 and the grid are the baseline's */
	/* the study's cases are of the parameters before the edit */
	if (studyjob_cancel(t)) {
		size_t n = strlen(t->msg);
		snprintf(t->msg + n, sizeof t->msg - n, "%s(study cancelled: :study shows it)",
		         n ? "; " : "");
	}
	if (designjob_cancel(t)) {   /* of the parameters before the edit too */
		size_t n = strlen(t->msg);
		snprintf(t->msg + n, sizeof t->msg - n, "%s(design analysis cancelled)",
		         n ? "; " : "");
	}
	return TR_REDRAW;
}

tui_react
tui_set_view(tui *t, tui_view_id v)
{
	if (v < 0 || v >= VIEW_COUNT)
		return TR_NONE;
	const tui_view *tv = &tui_views[v];
	const char *why = tv->ready ? tv->ready(t) : NULL;
	if (why)
		return tui_message(t, 1, "%s view: %s", tv->name, why);
	if (v != t->view)
		t->trace_top = 0;
	t->view = v;
	if (tv->help[0])
		return tui_message(t, 0, "%s", tv->help);
	t->msg[0] = '\0';
	return TR_REDRAW;
}

static void
prompt_drop(tui *t)
{
	tui_prompt *p = &t->prompt;
	if (p->free_fn && p->data)
		p->free_fn(p->data);
	memset(p, 0, sizeof *p);
}

tui_react
tui_ask(tui *t, const char *q, tui_answer_fn fn, void *data, void (*free_fn)(void *),
        int yn_only)
{
	prompt_drop(t);
	snprintf(t->prompt.question, sizeof t->prompt.question, "%s", q);
	t->prompt.fn = fn;
	t->prompt.data = data;
	t->prompt.free_fn = free_fn;
	t->prompt.yn_only = yn_only;
	return TR_ASK | TR_REDRAW;
}

static tui_react
answer_quit(tui *t, int yes, void *data)
{
	(void)data;
	return yes ? TR_QUIT : tui_message(t, 0, "not quitting");
}

tui_react
tui_request_quit(tui *t, int force)
{
	if (force || !session_dirty(&t->ses))
		return TR_QUIT;
	char q[1024], names[600] = "";
	for (int i = 0; i < 2; i++) {
		const zmp_config *c = t->ses.c[i].cfg;
		if (c && config_dirty(c)) {
			const char *p = strrchr(config_path(c), '/');
			size_t n = strlen(names);
			snprintf(names + n, sizeof names - n, "%s%s", n ? ", " : "",
			         p ? p + 1 : config_path(c));
		}
	}
	snprintf(q, sizeof q, "Unsaved edits in %s. Quit without saving? (y/n) ", names);
	return tui_ask(t, q, answer_quit, NULL, NULL, 0);
}

/* ---- recovery --------------------------------------------------------- */

typedef struct tui_recovery {
	int which;                 /* SES_BASE / SES_VAR */
	char path[PATH_MAX + 64];  /* the recovery file */
	char of[PATH_MAX];         /* the file it recovers */
} tui_recovery;

/* The recovery files still to offer: the question's data. */
typedef struct recovery_list {
	tui_recovery r[2];
	int n;
} recovery_list;

static tui_react answer_recovery(tui *t, int yes, void *data);

static tui_react
offer_next_recovery(tui *t, recovery_list *rl)
{
	if (rl->n == 0)
		return TR_REDRAW;   /* the last answer's caller frees RL */
	const tui_recovery *r = &rl->r[0];
	struct stat st, of;
	char when[64] = "";
	const char *p = strrchr(r->of, '/');
	const char *name = p ? p + 1 : r->of;
	const char *since = "";
	if (stat(r->path, &st) == 0) {
		struct tm tm;
		localtime_r(&st.st_mtime, &tm);
		strftime(when, sizeof when, " from %Y-%m-%d %H:%M", &tm);
		/* The recovery file holds every value, not only the edits: restoring
		 * it over a file changed since would undo those changes.  Say so
		 * (cheap: two stats) and let the user choose. */
		if (stat(r->of, &of) == 0 &&
		    (of.st_mtim.tv_sec > st.st_mtim.tv_sec ||
		     (of.st_mtim.tv_sec == st.st_mtim.tv_sec && of.st_mtim.tv_nsec > st.st_mtim.tv_nsec)))
			since = " (the file changed on disk since)";
	}
	char q[1024], keys[PATH_MAX + 80];
	snprintf(keys, sizeof keys, "%s.keys", r->path);
	/* changed since: the lost session's edits alone can be put over the
	 * newer file, keeping what was saved to it meanwhile */
	int mine = since[0] && access(keys, R_OK) == 0;
	snprintf(q, sizeof q, "Unsaved edits of %.400s%s were recovered%s. Restore them? %s",
	         name, when, since, mine ? "(y: all values, m: my edits only, n: discard) "
	         : "(y/n) ");
	tui_react re = tui_ask(t, q, answer_recovery, rl, free, 1);
	t->prompt.extra = mine ? 'm' : 0;
	return re;
}

static tui_react
answer_recovery(tui *t, int yes, void *data)
{
	recovery_list *rl = data;
	tui_recovery r = rl->r[0];
	tui_react re = TR_REDRAW;
	zmp_err e;
	rl->r[0] = rl->r[1];
	rl->n--;
	if (yes) {
		int rc = yes == 2 ? session_recover_mine(&t->ses, r.which, r.path, &e)
		                  : session_recover(&t->ses, r.which, r.path, &e);
		if (rc < 0)
			re = tui_message(t, 1, "recovery failed (kept in %s): %s", r.path, e.msg);
		else {
			session_recovery_remove(r.path);
			tui_message(t, 0, "%s: %s restored (unsaved; :w saves, u undoes)",
			            tui_vehicle_name(t, r.which), yes == 2 ?
			            "your edits (the file's newer values kept)" : "edits");
			re = tui_after_edit(t);
		}
	} else {
		session_recovery_remove(r.path);
		re = tui_message(t, 0, "recovered edits discarded");
	}
	/* the same list asked again: key_confirm() frees it after the last */
	return re | offer_next_recovery(t, rl);
}

static tui_react
find_recoveries(tui *t)
{
	recovery_list *rl = calloc(1, sizeof *rl);
	if (rl == NULL)
		return TR_NONE;
	for (int i = 0; i < 2; i++) {
		const zmp_config *c = t->ses.c[i].cfg;
		tui_recovery *r = &rl->r[rl->n];
		if (c == NULL || session_recovery_path(config_path(c), r->path, sizeof r->path) < 0)
			continue;
		if (access(r->path, R_OK) != 0)
			continue;
		r->which = i;
		snprintf(r->of, sizeof r->of, "%s", config_path(c));
		rl->n++;
	}
	if (rl->n == 0) {
		free(rl);
		return TR_NONE;
	}
	return offer_next_recovery(t, rl);
}

/* The recovery file, then the terminal, then the words: a message printed
 * while curses still owns the screen would vanish with it.  The words name
 * each file written, so the edits can be found by hand too. */
static void
save_and_restore(tui *t)
{
	char paths[2][PATH_MAX + 64];
	int np = 0;
	for (int i = 0; i < 2; i++) {
		const zmp_config *c = t->ses.c[i].cfg;
		if (c && config_dirty(c) &&
		    session_recovery_path(config_path(c), paths[np], sizeof paths[np]) == 0)
			np++;
	}
	int n = session_write_recovery(&t->ses);
	term_restore();
	if (n < 0)
		fprintf(stderr, "zmptui: could not write the recovery file %s: %s\n",
		        np ? paths[0] : "(no state folder)", strerror(errno));
	for (int i = 0; n > 0 && i < np; i++)
		fprintf(stderr, "zmptui: unsaved edits written to the recovery folder: %s; "
		        "the next start offers them\n", paths[i]);
}

/* SIGHUP/SIGTERM/SIGINT: the link dropped or someone wants us gone.  Runs
 * in the main loop (not in the handler), so config_save may allocate and do
 * I/O. */
static void
hangup(tui *t, int sig)
{
	save_and_restore(t);
	t->quit = 1;
	t->status = 128 + sig;
}

void
tui_fatal(tui *t, const char *fmt, ...)
{
	char msg[ZMP_ERR_MAX];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	save_and_restore(t);
	fprintf(stderr, "zmptui: fatal: %s\n", msg);
	t->quit = 1;
	t->status = 2;
}

/* ZMPTUI_TEST_CRASH=segv|abort|fatal: a test hook (tests/tui.sh), not a
 * feature.  Fires once, after the first screen is drawn, to show that each
 * way of dying gives the terminal back. */
static void
test_crash_hook(tui *t)
{
	const char *how = getenv("ZMPTUI_TEST_CRASH");
	if (how == NULL || *how == '\0')
		return;
	if (strcmp(how, "segv") == 0) {
		/* A real fault: volatile both ways, or the compiler may drop the
		 * store (undefined behaviour) or turn it into a trap (SIGILL). */
		volatile int *volatile p = NULL;
		*p = 1;
	} else if (strcmp(how, "abort") == 0) {
		abort();
	} else if (strcmp(how, "fatal") == 0) {
		tui_fatal(t, "ZMPTUI_TEST_CRASH=fatal (test hook)");
	}
}

/* ---- the one owner of the mode ----------------------------------------- */

/* Do what a handler asked for, in a fixed order: leave the line, open
 * another, ask, quit. */
static void
tui_apply(tui *t, tui_react r)
{
	if (r == TR_NONE)
		return;
	t->dirty_screen = 1;
	if (r & TR_NORMAL)
		t->mode = MODE_NORMAL;
	if (r & TR_COMMAND) {
		t->mode = MODE_COMMAND;
		cmdline_begin(MODE_COMMAND, NULL);
	}
	if (r & TR_FIND) {
		t->mode = MODE_FIND;
		cmdline_begin(MODE_FIND, NULL);
	}
	if (r & TR_EDIT) {
		const zmp_config *c = tui_shown_config(t);
		char val[512];
		if (c == NULL || config_get_text(c, t->edit_key, val, sizeof val) < 0)
			val[0] = '\0';
		t->mode = MODE_EDIT;
		cmdline_begin(MODE_EDIT, val);
	}
	if (r & TR_HELP) {
		t->mode = MODE_HELP;
		t->help_top = 0;
	}
	if ((r & TR_ASK) && t->prompt.fn)
		t->mode = MODE_CONFIRM;
	if (r & TR_CLEAR)
		clearok(curscr, TRUE);
	if (r & TR_SUSPEND) {
		term_suspend();
		tui_message(t, 0, "welcome back (suspended with Ctrl-Z)");
	}
	if (r & TR_QUIT)
		t->quit = 1;
}

static tui_react
key_confirm(tui *t, int ch)
{
	int yes = ch == 'y' || ch == 'Y', no = ch == 'n' || ch == 'N';
	if (t->prompt.extra && ch == t->prompt.extra)
		yes = 2;
	if (t->prompt.yn_only && !yes && !no)
		return TR_NONE;
	/* the question goes before the answer runs: it may ask the next one */
	tui_prompt p = t->prompt;
	memset(&t->prompt, 0, sizeof t->prompt);
	tui_react r = TR_NORMAL | TR_REDRAW;
	if (p.fn)
		r |= p.fn(t, yes, p.data);
	if (p.free_fn && p.data && p.data != t->prompt.data)
		p.free_fn(p.data);
	return r;
}

static tui_react
handle_key(tui *t, int ch)
{
	if (ch == KEY_RESIZE)
		return TR_NONE;   /* our SIGWINCH handling has done the resize */
	switch (t->mode) {
	case MODE_EDIT:
	case MODE_COMMAND:
	case MODE_FIND:
		if (ch == 3 || ch == 27) {   /* Ctrl-C or Esc: drop the line */
			cmdline_abort();
			if (t->mode == MODE_EDIT)
				return TR_NORMAL | tui_message(t, 0, "%s: unchanged", t->edit_key);
			t->msg[0] = '\0';
			return TR_NORMAL | TR_REDRAW;
		}
		return cmdline_key(t, ch);
	case MODE_CONFIRM:
		return key_confirm(t, ch);
	case MODE_HELP:
		if (ch == 'j' || ch == KEY_DOWN)
			t->help_top++;
		else if (ch == 'k' || ch == KEY_UP)
			t->help_top--;
		else
			return TR_NORMAL | TR_REDRAW;
		return TR_REDRAW;
	case MODE_NORMAL:
		return keys_normal(t, ch);
	}
	return TR_NONE;
}

/* What moves with the window or the results, settled before each frame so
 * that drawing only reads: the too-small flag, the selection within the
 * shown keys, the editor's and the help's scroll. */
static void
tui_settle(tui *t)
{
	const zmp_config *c = tui_shown_config(t);
	int nk = c ? config_nkeys(c) : 0;
	t->too_small = !draw_min_ok(LINES, COLS);
	if (t->sel >= nk)
		t->sel = nk - 1;
	if (t->sel < 0)
		t->sel = 0;
	if (!t->too_small) {
		t->top = draw_editor_top(t, LINES, COLS);
		if (t->mode == MODE_HELP)   /* the help is generated: only when shown */
			t->help_top = draw_help_top(t, LINES, COLS);
	}
}

/* ---- the loop -------------------------------------------------------- */

/* The cursor's frequency before the first frame: the middle of the
 * baseline's band (then kept by frequency, whatever the grid does). */
static void
cursor_init(tui *t)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	if (b->have_res && b->res.npoints > 0)
		t->fcur_hz = b->res.points[b->res.npoints / 2].freq_hz;
}

static void
loop(tui *t)
{
	int drawn = 0;
	t->dirty_screen = 1;
	while (!t->quit) {
		int sig = term_pending();
		if (sig) {
			hangup(t, sig);
			break;
		}
		if (term_take_tstp())
			tui_apply(t, TR_SUSPEND);
		if (term_take_winch()) {
			term_resize();
			t->dirty_screen = 1;
		}
		if (t->dirty_screen) {
			t->dirty_screen = 0;
			if (t->fcur_hz <= 0)
				cursor_init(t);
			tui_settle(t);
			draw_screen(t);
			session_drawn(&t->ses);
			if (!drawn++) {
				test_crash_hook(t);
				if (t->quit)
					break;
			}
		}
		/* the poll set by name: the keyboard, the signals' self-pipe, the
		 * session's sweeps, the job runner's wake pipe */
		enum { PFD_KEYS, PFD_SIGNALS, PFD_SWEEPS, PFD_JOBS, PFD_COUNT };
		struct pollfd fds[PFD_COUNT] = {
			[PFD_KEYS] = { .fd = STDIN_FILENO, .events = POLLIN },
			[PFD_SIGNALS] = { .fd = t->selfpipe[0], .events = POLLIN },
			[PFD_SWEEPS] = { .fd = session_notify_fd(&t->ses), .events = POLLIN },
			[PFD_JOBS] = { .fd = job_runner_fd(t->runner), .events = POLLIN },
		};
		/* While a sweep runs, wake now and then even without a byte: the
		 * last point's byte can come before the workers are done.  A
		 * debounced trace wakes the loop when it is due. */
		int timeout = session_busy(&t->ses) ? 100 : -1;
		int jt = jobs_timeout_ms(t);
		if (jt >= 0 && (timeout < 0 || jt < timeout))
			timeout = jt;
		int n = poll(fds, PFD_COUNT, timeout);
		if (n < 0) {
			if (errno == EINTR)
				continue;
			tui_fatal(t, "poll: %s", strerror(errno));
			break;
		}
		if (fds[PFD_SIGNALS].revents & POLLIN) {
			char buf[64];
			while (read(t->selfpipe[0], buf, sizeof buf) > 0)
				;
		}
		if (session_busy(&t->ses) || (fds[PFD_SWEEPS].revents & POLLIN))
			if (session_poll(&t->ses))
				t->dirty_screen = 1;
		if (fds[PFD_KEYS].revents & (POLLHUP | POLLERR | POLLNVAL)) {
			hangup(t, SIGHUP);   /* the terminal went away */
			break;
		}
		if (fds[PFD_KEYS].revents & POLLIN) {
			int ch, got = 0;
			while (!t->quit && (ch = getch()) != ERR) {
				got = 1;
				tui_apply(t, handle_key(t, ch));
			}
			/* readable yet nothing to read, again and again: end of file */
			t->eof_count = got ? 0 : t->eof_count + 1;
			if (t->eof_count > 50) {
				hangup(t, SIGHUP);
				break;
			}
		}
		/* finished jobs' results, then what the views want now (after
		 * the keys: a cursor move or an edit asks for a new trace, a new
		 * family...; an edit cancels the jobs of the old parameters) */
		tui_apply(t, job_runner_poll(t->runner));
		tui_apply(t, jobs_poll(t));
		tui_apply(t, ampjob_poll(t));
	}
}

/* Refused before curses starts, with what to do instead. */
static int
refuse(const char *why)
{
	fprintf(stderr, "zmptui: %s\nzmptui: the designer needs a full-screen terminal "
	        "(use --batch for scripts)\n", why);
	return 2;
}

static int
tui_start(tui *t, const zmp_tui_options *o)
{
	zmp_err e;
	char base[4096], var[4096], why[256];
	const char *bp = o->load, *vp = o->variant;

	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO))
		return refuse("not a terminal");
	if (term_check(why, sizeof why) < 0)
		return refuse(why);
	if (bp == NULL) {
		if (zmp_example_path("gmc2500-unladen.cfg", base, sizeof base) < 0) {
			fprintf(stderr, "zmptui: the bundled example is not installed "
			        "(give --load FILE)\n");
			return 2;
		}
		bp = base;
		if (vp == NULL && !o->no_variant_default &&
		    zmp_example_path("gmc2500-loaded.cfg", var, sizeof var) == 0)
			vp = var;
	}
	if (session_init(&t->ses, o->nthreads, &e) < 0 || session_open(&t->ses, bp, vp, &e) < 0) {
		fprintf(stderr, "zmptui: %s\n", e.msg);
		session_fini(&t->ses);
		return 2;
	}
	t->shown = SES_BASE;
	t->lower = t->ses.c[SES_VAR].cfg ? LOWER_DELTA : LOWER_PHASE;
	cursor_init(t);
	if (term_signals_install(t->selfpipe) < 0) {
		fprintf(stderr, "zmptui: pipe: %s\n", strerror(errno));
		session_fini(&t->ses);
		return 2;
	}
	atexit(term_restore);
	if (term_start() < 0) {
		fprintf(stderr, "zmptui: cannot initialise the terminal (TERM=%s)\n",
		        getenv("TERM") ? getenv("TERM") : "");
		term_signals_uninstall(t->selfpipe);
		session_fini(&t->ses);
		return 2;
	}
	t->color = draw_init_colors();
	if (job_runner_new(&t->runner) < 0 || jobs_init(t) < 0 || ampjob_init(t) < 0) {
		ampjob_fini(t);
		jobs_fini(t);
		job_runner_fini(t->runner);
		t->runner = NULL;
		term_restore();
		fprintf(stderr, "zmptui: pipe: %s\n", strerror(errno));
		term_signals_uninstall(t->selfpipe);
		session_fini(&t->ses);
		return 2;
	}
	cmdline_init(t);
	session_log(&t->ses, "designer started: %s%s%s", bp, vp ? " vs " : "", vp ? vp : "");
	return 0;
}

int
tui_run(const zmp_tui_options *o)
{
	tui t;

	memset(&t, 0, sizeof t);
	t.opt = o;
	t.selfpipe[0] = t.selfpipe[1] = -1;
	setlocale(LC_ALL, "");
	/* numbers are formatted and parsed C-style whatever the locale;
	 * curses needs only LC_CTYPE */
	setlocale(LC_NUMERIC, "C");
	t.ascii = o->ascii || strcmp(nl_langinfo(CODESET), "UTF-8") != 0;
	zmp_core_init();
	if (tui_start(&t, o) != 0)
		return 2;
	tui_apply(&t, find_recoveries(&t));
	loop(&t);
	if (jobs_exporting(&t) && term_active()) {
		/* jobs_fini() waits for it; say why quitting takes a moment */
		tui_message(&t, 0, "finishing the export to %s ...", jobs_exporting(&t));
		t.mode = MODE_NORMAL;
		tui_settle(&t);
		draw_screen(&t);
	}
	/* what need not finish is cancelled, its module's state freed (a
	 * cancelled job's result is never taken); the runner then waits for
	 * the rest - the exports, and the queued ones it starts - and frees
	 * every job's work */
	jobs_cancel(&t);
	manjob_fini(&t);
	ampjob_fini(&t);
	studyjob_fini(&t);
	designjob_fini(&t);
	job_runner_fini(t.runner);
	t.runner = NULL;
	jobs_fini(&t);
	measured_fini(&t);
	cmdline_fini(&t);
	prompt_drop(&t);
	term_restore();
	term_signals_uninstall(t.selfpipe);
	session_fini(&t.ses);
	return t.status;
}
