/* term.c - the designer's terminal: curses' life cycle, the signals, the
 * crash restore and job-control suspend.  The rest of the designer never
 * calls initscr/endwin or installs a handler; it asks this file.
 *
 * Signals (keep doc/designer.md §6 and zmptui.1 SIGNALS in step).  In raw mode
 * Ctrl-C, Ctrl-\ and Ctrl-Z are keys, so these come from kill or a hang-up:
 *   SIGHUP, SIGTERM, SIGINT  the handler raises a flag (term_pending());
 *            the main loop writes the recovery file, restores the terminal
 *            and tui_run returns 128+N (129, 143, 130);
 *   SIGQUIT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT  the handler itself
 *            puts the terminal back (async-signal-safe: write() of strings
 *            captured at start-up, tcsetattr() of the modes saved before
 *            curses started) and dies of the signal with its default action
 *            (a core dump where enabled); no recovery file - that would need
 *            malloc and stdio in a process in an unknown state;
 *   SIGTSTP  (kill -TSTP; the Ctrl-Z key comes as a key) a flag: the main
 *            loop gives the terminal back and stops (term_suspend());
 *   SIGCONT, SIGWINCH  a flag: resize and redraw;  SIGPIPE  ignored.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <term.h>

/* Signal handlers cannot take a context argument: they only raise these
 * flags and poke the self-pipe whose write end is kept here.  Everything
 * else (saving the recovery file, redrawing) happens in the main loop. */
static volatile sig_atomic_t sig_winch, sig_hup, sig_term, sig_tstp;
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
	if (sig == SIGWINCH || sig == SIGCONT)
		sig_winch = 1;
	else if (sig == SIGTSTP)
		sig_tstp = 1;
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

void
term_restore(void)
{
	crash_armed = 0;
	if (curses_active) {
		curses_active = 0;
		endwin();
	}
}

int
term_active(void)
{
	return curses_active;
}

int
term_pending(void)
{
	return sig_hup ? SIGHUP : (int)sig_term;
}

int
term_take_winch(void)
{
	int w = sig_winch;
	sig_winch = 0;
	return w;
}

int
term_take_tstp(void)
{
	int s = sig_tstp;
	sig_tstp = 0;
	return s;
}

void
term_resize(void)
{
	struct winsize ws;
	if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0)
		resizeterm(ws.ws_row, ws.ws_col);
	clearok(curscr, TRUE);
}

/* Ctrl-Z, as vim and less do it: the shell's terminal back, then stop
 * (the default SIGTSTP action, for this moment only); on 'fg' curses takes
 * the terminal again and the next frame is drawn whole (SIGCONT). */
void
term_suspend(void)
{
	struct sigaction sa, old;
	if (!curses_active)
		return;
	crash_armed = 0;
	endwin();
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGTSTP, &sa, &old);
	raise(SIGTSTP);
	/* here again after SIGCONT */
	sigaction(SIGTSTP, &old, NULL);
	reset_prog_mode();
	crash_armed = 1;
	term_resize();
	sig_winch = 0;
}

int
term_signals_install(int selfpipe[2])
{
	if (pipe2(selfpipe, O_NONBLOCK | O_CLOEXEC) < 0)
		return -1;
	sig_pipe_wr = selfpipe[1];
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sa.sa_flags = SA_RESTART;
	/* installed before initscr(), so curses keeps its hands off them */
	sigaction(SIGWINCH, &sa, NULL);
	sigaction(SIGCONT, &sa, NULL);
	sigaction(SIGTSTP, &sa, NULL);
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

void
term_signals_uninstall(int selfpipe[2])
{
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGWINCH, &sa, NULL);
	sigaction(SIGCONT, &sa, NULL);
	sigaction(SIGTSTP, &sa, NULL);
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
	close(selfpipe[0]);
	close(selfpipe[1]);
}

/* A terminal the designer cannot draw on: no terminfo entry, or one
 * without cursor addressing (TERM=dumb, an Emacs shell buffer).  curses
 * would start on it and write every frame onto one line.  0, or -1 with
 * the reason in WHY. */
int
term_check(char *why, size_t len)
{
	const char *name = getenv("TERM");
	int err = 0;
	if (name == NULL || *name == '\0') {
		snprintf(why, len, "TERM is not set");
		return -1;
	}
	if (setupterm(name, STDOUT_FILENO, &err) != OK) {
		snprintf(why, len, "TERM=%s is not a terminal type this system knows", name);
		return -1;
	}
	const char *cup = tigetstr("cup");
	int ok = cup != NULL && cup != (char *)-1;
	del_curterm(cur_term);
	if (!ok) {
		snprintf(why, len, "TERM=%s cannot move the cursor", name);
		return -1;
	}
	return 0;
}

int
term_start(void)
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
	curs_set(0);
	crash_arm();
	return 0;
}
