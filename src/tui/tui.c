/* tui.c - the designer's main loop: signals, modes and keys.
 *
 * One thread draws and reads keys; the engine's worker threads reach it only
 * through the session's notify pipe, which poll() watches beside the
 * keyboard and a self-pipe for signals.  Modes form a small state machine:
 *
 *   NORMAL --Enter--> EDIT --Enter/Esc/^C--> NORMAL
 *   NORMAL --':'----> COMMAND --Enter/Esc/^C--> NORMAL (or HELP, CONFIRM)
 *   NORMAL --q/:q---> CONFIRM (unsaved edits) --y--> quit, else NORMAL
 *   NORMAL --:w-----> CONFIRM (file changed on disk) --y--> saved, else NORMAL
 *   NORMAL --:load--> CONFIRM (unsaved edits) --y--> loaded, else NORMAL
 *   start  ---------> CONFIRM (recovery file found) --y/n--> NORMAL
 *   NORMAL --?------> HELP --any key--> NORMAL
 *
 * The trace view ('t') is not a mode: it only changes what the plot area
 * shows, and every key works the same in it.  Traces and exports run on
 * threads of their own (jobs.c) whose pipe poll() watches as well.
 *
 * Signals (keep README "Files" and zmptui.1 SIGNALS in step).  In raw mode
 * Ctrl-C, Ctrl-\ and Ctrl-Z are keys, so these come from kill or a hang-up:
 *   SIGHUP, SIGTERM, SIGINT  the handler raises a flag; the main loop writes
 *            the recovery file (unsaved edits), restores the terminal with
 *            endwin() and tui_run returns 128+N (129, 143, 130);
 *   SIGQUIT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT  the handler itself
 *            puts the terminal back (async-signal-safe: write() of strings
 *            captured at start-up, tcsetattr() of the modes saved before
 *            curses started) and dies of the signal with its default action
 *            (a core dump where enabled); no recovery file - that would need
 *            malloc and stdio in a process in an unknown state;
 *   SIGWINCH  a flag: resize and redraw;  SIGPIPE  ignored.
 * Fatal errors the program itself finds go through tui_fatal(): recovery
 * file, endwin(), then the message, status 2.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "core/datadir.h"

/* Signal handlers cannot take a context argument: they only raise these
 * flags and poke the self-pipe whose write end is kept here.  Everything
 * else (saving the recovery file, redrawing) happens in the main loop. */
static volatile sig_atomic_t sig_winch, sig_hup, sig_term;
static int sig_pipe_wr = -1;
/* For the atexit() terminal restore, so that any exit path leaves a usable
 * terminal before its message. */
static int curses_active;

/* What a fatal-signal handler needs to give the terminal back without
 * curses (endwin() allocates and writes through curses' own buffers, which
 * may be what broke): the modes the shell left, read before curses started,
 * and the bytes that leave the alternate screen, show the cursor, reset
 * attributes and the keypad, taken from terminfo once curses is up.  Only
 * read by the handler; crash_armed says they are valid and wanted (set while
 * curses owns the terminal). */
static struct termios crash_tty;
static int crash_tty_ok;
static char crash_seq[512];
static size_t crash_len;
static volatile sig_atomic_t crash_armed;
/* A stack of its own, so a stack overflow's SIGSEGV still runs the handler
 * (main thread only; sigaltstack is per thread). */
static char crash_stack[64 * 1024];

static const int fatal_signals[] = { SIGQUIT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT };

static void
on_signal(int sig)
{
	int saved = errno;
	if (sig == SIGWINCH)
		sig_winch = 1;
	else if (sig == SIGHUP)
		sig_hup = 1;
	else
		sig_term = sig;
	if (sig_pipe_wr >= 0) {
		char c = 1;
		ssize_t r = write(sig_pipe_wr, &c, 1);
		(void)r;
	}
	errno = saved;
}

static void
put_raw(const char *s, size_t n)
{
	while (n > 0) {
		ssize_t r = write(STDERR_FILENO, s, n);
		if (r <= 0)
			return;
		s += r;
		n -= (size_t)r;
	}
}

/* SIGQUIT and the crashes.  Async-signal-safe calls only: write(),
 * tcsetattr(), sigaction(), raise().  Installed with SA_RESETHAND and
 * SA_NODEFER, so the raise() at the end meets the default action at once
 * (and a crash inside this handler cannot loop). */
static void
on_fatal(int sig)
{
	if (crash_armed) {
		crash_armed = 0;
		ssize_t r = write(STDOUT_FILENO, crash_seq, crash_len);
		(void)r;
		if (crash_tty_ok)
			tcsetattr(STDIN_FILENO, TCSANOW, &crash_tty);   /* TCSA*DRAIN could block */
		const char *name = sig == SIGQUIT ? "SIGQUIT" : sig == SIGSEGV ? "SIGSEGV" :
		                   sig == SIGBUS ? "SIGBUS" : sig == SIGFPE ? "SIGFPE" :
		                   sig == SIGILL ? "SIGILL" : sig == SIGABRT ? "SIGABRT" : "a signal";
		static const char pre[] = "zmptui: ", quit[] = ": quitting at once "
		    "(unsaved edits are not kept)\n", crash[] = ": crashed (unsaved edits are lost)\n";
		put_raw(pre, sizeof pre - 1);
		put_raw(name, strlen(name));   /* strlen is async-signal-safe */
		if (sig == SIGQUIT)
			put_raw(quit, sizeof quit - 1);
		else
			put_raw(crash, sizeof crash - 1);
	}
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	sigemptyset(&sa.sa_mask);
	sigaction(sig, &sa, NULL);
	raise(sig);
}

/* Append terminfo capability CAP to crash_seq, without its padding
 * ("$<5>"), which only a tputs() would honour. */
static void
crash_add_cap(const char *cap)
{
	const char *v = tigetstr(cap);
	if (v == NULL || v == (char *)-1)
		return;
	for (; *v && crash_len + 1 < sizeof crash_seq; v++) {
		if (v[0] == '$' && v[1] == '<') {
			const char *e = strchr(v, '>');
			if (e != NULL) {
				v = e;
				continue;
			}
		}
		crash_seq[crash_len++] = *v;
	}
}

/* Once curses is up: what on_fatal() writes. */
static void
crash_arm(void)
{
	crash_len = 0;
	crash_add_cap("sgr0");
	crash_add_cap("rmkx");
	crash_add_cap("cnorm");
	crash_add_cap("rmcup");
	/* without an alternate screen the cursor may be mid-screen */
	if (tigetstr("rmcup") == NULL || tigetstr("rmcup") == (char *)-1)
		crash_add_cap("nel");
	crash_armed = 1;
}

static void
restore_terminal(void)
{
	crash_armed = 0;
	if (curses_active) {
		curses_active = 0;
		endwin();
	}
}

void
tui_message(tui *t, int is_error, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(t->msg, sizeof t->msg, fmt, ap);
	va_end(ap);
	t->msg_err = is_error;
	t->dirty_screen = 1;
}

const zmp_config *
tui_shown_config(const tui *t)
{
	const zmp_config *c = t->ses.c[t->shown].cfg;
	return c ? c : t->ses.c[SES_BASE].cfg;
}

void
tui_after_edit(tui *t)
{
	if (t->ses.c[SES_VAR].cfg == NULL)
		t->shown = SES_BASE;
	t->dirty_screen = 1;
}

void
tui_ask(tui *t, tui_confirm what, const char *q)
{
	t->mode = MODE_CONFIRM;
	t->confirm = what;
	snprintf(t->question, sizeof t->question, "%s", q);
	t->dirty_screen = 1;
}

void
tui_request_quit(tui *t, int force)
{
	if (force || !session_dirty(&t->ses)) {
		t->quit = 1;
		return;
	}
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
	tui_ask(t, CONFIRM_QUIT, q);
}

/* ---- recovery --------------------------------------------------------- */

static void
offer_next_recovery(tui *t)
{
	if (t->nrecover == 0)
		return;
	const tui_recovery *r = &t->recover[0];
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
	char q[1024];
	snprintf(q, sizeof q, "Unsaved edits of %.400s%s were recovered%s. Restore them? (y/n) ",
	         name, when, since);
	tui_ask(t, CONFIRM_RECOVER, q);
}

static void
find_recoveries(tui *t)
{
	t->nrecover = 0;
	for (int i = 0; i < 2; i++) {
		const zmp_config *c = t->ses.c[i].cfg;
		tui_recovery *r = &t->recover[t->nrecover];
		if (c == NULL || session_recovery_path(config_path(c), r->path, sizeof r->path) < 0)
			continue;
		if (access(r->path, R_OK) != 0)
			continue;
		r->which = i;
		snprintf(r->of, sizeof r->of, "%s", config_path(c));
		t->nrecover++;
	}
	offer_next_recovery(t);
}

static void
answer_recovery(tui *t, int yes)
{
	tui_recovery r = t->recover[0];
	zmp_err e;
	memmove(&t->recover[0], &t->recover[1], sizeof t->recover[0]);
	t->nrecover--;
	t->mode = MODE_NORMAL;
	if (yes) {
		if (session_recover(&t->ses, r.which, r.path, &e) < 0)
			tui_message(t, 1, "recovery failed (kept in %s): %s", r.path, e.msg);
		else {
			unlink(r.path);
			tui_message(t, 0, "edits restored (unsaved; :w saves, u undoes)");
			tui_after_edit(t);
		}
	} else {
		unlink(r.path);
		tui_message(t, 0, "recovered edits discarded");
	}
	offer_next_recovery(t);
}

/* The recovery file, then the terminal, then the words: a message printed
 * while curses still owns the screen would vanish with it. */
static void
save_and_restore(tui *t)
{
	int n = session_write_recovery(&t->ses);
	restore_terminal();
	if (n > 0)
		fprintf(stderr, "zmptui: unsaved edits written to the recovery folder; "
		        "the next start offers them\n");
	else if (n < 0)
		fprintf(stderr, "zmptui: could not write the recovery file\n");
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

static void
handle_key(tui *t, int ch)
{
	if (ch == KEY_RESIZE)
		return;   /* our SIGWINCH handling has done the resize */
	t->dirty_screen = 1;
	switch (t->mode) {
	case MODE_EDIT:
	case MODE_COMMAND:
		if (ch == 3 || ch == 27) {   /* Ctrl-C or Esc: drop the line */
			int was_edit = t->mode == MODE_EDIT;
			cmdline_abort(t);
			if (was_edit)
				tui_message(t, 0, "%s: unchanged", t->edit_key);
			else
				t->msg[0] = '\0';
			return;
		}
		cmdline_key(t, ch);
		return;
	case MODE_CONFIRM:
		if (t->confirm == CONFIRM_QUIT) {
			t->mode = MODE_NORMAL;
			if (ch == 'y' || ch == 'Y')
				t->quit = 1;
			else
				tui_message(t, 0, "not quitting");
		} else if (t->confirm == CONFIRM_OVERWRITE) {
			/* anything but y keeps the file on disk (the safe answer) */
			cmd_save_answer(t, ch == 'y' || ch == 'Y');
		} else if (t->confirm == CONFIRM_LOAD) {
			/* anything but y keeps the edits (the safe answer) */
			cmd_load_answer(t, ch == 'y' || ch == 'Y');
		} else if (t->confirm == CONFIRM_RECOVER) {
			if (ch == 'y' || ch == 'Y')
				answer_recovery(t, 1);
			else if (ch == 'n' || ch == 'N')
				answer_recovery(t, 0);
		}
		return;
	case MODE_HELP:
		if (ch == 'j' || ch == KEY_DOWN)
			t->help_top++;
		else if (ch == 'k' || ch == KEY_UP)
			t->help_top--;
		else
			t->mode = MODE_NORMAL;
		return;
	case MODE_NORMAL:
		keys_normal(t, ch);
		return;
	}
}

/* ---- set-up and the loop ---------------------------------------------- */

static void
resize(void)
{
	struct winsize ws;
	if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0)
		resizeterm(ws.ws_row, ws.ws_col);
	clearok(curscr, TRUE);
}

static int
install_signals(tui *t)
{
	if (pipe(t->selfpipe) < 0)
		return -1;
	for (int i = 0; i < 2; i++) {
		fcntl(t->selfpipe[i], F_SETFL, fcntl(t->selfpipe[i], F_GETFL) | O_NONBLOCK);
		fcntl(t->selfpipe[i], F_SETFD, FD_CLOEXEC);
	}
	sig_pipe_wr = t->selfpipe[1];
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sa.sa_flags = SA_RESTART;
	/* installed before initscr(), so curses keeps its hands off them */
	sigaction(SIGWINCH, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGINT, &sa, NULL);   /* Ctrl-C is a key here: this is kill -INT */
	sa.sa_handler = SIG_IGN;
	sigaction(SIGPIPE, &sa, NULL);

	stack_t ss;
	memset(&ss, 0, sizeof ss);
	ss.ss_sp = crash_stack;
	ss.ss_size = sizeof crash_stack;
	int alt = sigaltstack(&ss, NULL) == 0;
	sa.sa_handler = on_fatal;
	sa.sa_flags = SA_RESETHAND | SA_NODEFER | (alt ? SA_ONSTACK : 0);
	for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
		sigaction(fatal_signals[i], &sa, NULL);
	return 0;
}

static void
uninstall_signals(tui *t)
{
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGWINCH, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGINT, &sa, NULL);
	for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
		sigaction(fatal_signals[i], &sa, NULL);
	stack_t ss;
	memset(&ss, 0, sizeof ss);
	ss.ss_flags = SS_DISABLE;
	sigaltstack(&ss, NULL);
	sig_pipe_wr = -1;
	close(t->selfpipe[0]);
	close(t->selfpipe[1]);
}

static int
start_curses(tui *t)
{
	crash_tty_ok = tcgetattr(STDIN_FILENO, &crash_tty) == 0;
	if (newterm(NULL, stdout, stdin) == NULL)
		return -1;
	curses_active = 1;
	raw();       /* Ctrl-C and Ctrl-Z arrive as keys */
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	nodelay(stdscr, TRUE);
	set_escdelay(25);
	draw_init_colors(t);
	curs_set(0);
	crash_arm();
	return 0;
}

static void
loop(tui *t)
{
	int drawn = 0;
	t->dirty_screen = 1;
	while (!t->quit) {
		if (sig_hup || sig_term) {
			hangup(t, sig_hup ? SIGHUP : (int)sig_term);
			break;
		}
		if (sig_winch) {
			sig_winch = 0;
			resize();
			t->dirty_screen = 1;
		}
		if (t->dirty_screen) {
			t->dirty_screen = 0;
			draw_screen(t);
			session_drawn(&t->ses);
			if (!drawn++) {
				test_crash_hook(t);
				if (t->quit)
					break;
			}
		}
		struct pollfd fds[4] = {
			{ .fd = STDIN_FILENO, .events = POLLIN },
			{ .fd = t->selfpipe[0], .events = POLLIN },
			{ .fd = session_notify_fd(&t->ses), .events = POLLIN },
			{ .fd = jobs_fd(t), .events = POLLIN },
		};
		/* While a sweep runs, wake now and then even without a byte: the
		 * last point's byte can come before the workers are done.  A
		 * debounced trace wakes the loop when it is due. */
		int timeout = session_busy(&t->ses) ? 100 : -1;
		int jt = jobs_timeout_ms(t);
		if (jt >= 0 && (timeout < 0 || jt < timeout))
			timeout = jt;
		int n = poll(fds, 4, timeout);
		if (n < 0) {
			if (errno == EINTR)
				continue;
			tui_fatal(t, "poll: %s", strerror(errno));
			break;
		}
		if (fds[1].revents & POLLIN) {
			char buf[64];
			while (read(t->selfpipe[0], buf, sizeof buf) > 0)
				;
		}
		if (session_busy(&t->ses) || (fds[2].revents & POLLIN))
			if (session_poll(&t->ses))
				t->dirty_screen = 1;
		if (fds[0].revents & (POLLHUP | POLLERR | POLLNVAL)) {
			hangup(t, SIGHUP);   /* the terminal went away */
			break;
		}
		if (fds[0].revents & POLLIN) {
			int ch, got = 0;
			while (!t->quit && (ch = getch()) != ERR) {
				got = 1;
				handle_key(t, ch);
			}
			/* readable yet nothing to read, again and again: end of file */
			t->eof_count = got ? 0 : t->eof_count + 1;
			if (t->eof_count > 50) {
				hangup(t, SIGHUP);
				break;
			}
		}
		/* after the keys: a cursor move or an edit asks for a new trace */
		jobs_poll(t);
	}
}

int
tui_run(const zmp_tui_options *o)
{
	tui t;
	zmp_err e;
	char base[4096], var[4096];
	const char *bp = o->load, *vp = o->variant;

	memset(&t, 0, sizeof t);
	t.opt = o;
	t.selfpipe[0] = t.selfpipe[1] = -1;
	setlocale(LC_ALL, "");
	/* numbers are formatted and parsed C-style whatever the locale;
	 * curses needs only LC_CTYPE */
	setlocale(LC_NUMERIC, "C");
	t.ascii = o->ascii || strcmp(nl_langinfo(CODESET), "UTF-8") != 0;
	zmp_core_init();

	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
		fprintf(stderr, "zmptui: the designer needs a terminal (use --batch for scripts)\n");
		return 2;
	}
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
	if (session_init(&t.ses, o->nthreads, &e) < 0 || session_open(&t.ses, bp, vp, &e) < 0) {
		fprintf(stderr, "zmptui: %s\n", e.msg);
		session_fini(&t.ses);
		return 2;
	}
	t.shown = SES_BASE;
	t.lower = t.ses.c[SES_VAR].cfg ? LOWER_DELTA : LOWER_PHASE;
	if (t.ses.c[SES_BASE].have_res)
		t.fcur = t.ses.c[SES_BASE].res.npoints / 2;
	if (install_signals(&t) < 0) {
		fprintf(stderr, "zmptui: pipe: %s\n", strerror(errno));
		session_fini(&t.ses);
		return 2;
	}
	atexit(restore_terminal);
	if (start_curses(&t) < 0) {
		fprintf(stderr, "zmptui: cannot initialise the terminal (TERM=%s)\n",
		        getenv("TERM") ? getenv("TERM") : "");
		uninstall_signals(&t);
		session_fini(&t.ses);
		return 2;
	}
	if (jobs_init(&t) < 0) {
		restore_terminal();
		fprintf(stderr, "zmptui: pipe: %s\n", strerror(errno));
		uninstall_signals(&t);
		session_fini(&t.ses);
		return 2;
	}
	cmdline_init(&t);
	session_log(&t.ses, "designer started: %s%s%s", bp, vp ? " vs " : "", vp ? vp : "");
	find_recoveries(&t);
	loop(&t);
	if (jobs_exporting(&t) && curses_active) {
		/* jobs_fini() waits for it; say why quitting takes a moment */
		tui_message(&t, 0, "finishing the export to %s ...", jobs_exporting(&t));
		t.mode = MODE_NORMAL;
		draw_screen(&t);
	}
	jobs_fini(&t);
	cmdline_fini(&t);
	restore_terminal();
	uninstall_signals(&t);
	session_fini(&t.ses);
	return t.status;
}
