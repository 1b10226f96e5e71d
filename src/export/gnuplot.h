/* gnuplot.h - gnuplot as a child process, and the escaping of every string
 * that goes into a gnuplot script.
 *
 * Escaping: a gnuplot script is a program, and a vehicle name comes from a
 * config file someone else may have written.  gp_put_string() is the only way
 * export.c puts text into a script: it writes a single-quoted gnuplot string
 * (in which gnuplot does no backslash, backquote or macro processing) with
 * no single quote inside at all: a ' becomes U+2019 and a backquote U+2018
 * (gnuplot's own doubled-quote escape is not reliable: 5.4 parses three
 * quotes at the start of a string as an empty string and a new one), and
 * control characters (a newline would end the command) become spaces.  So
 * no text can leave the string, and "Bob's truck" still reads right.
 * Scripts never carry user text in comments (a trailing backslash would
 * continue a comment onto the next line), and no command is ever built from
 * user text.
 *
 * Child process: gp_spawn() forks and execs gnuplot with an argument vector
 * (never a shell) in a folder of the caller's choosing, stdin from
 * /dev/null, stdout and stderr into one pipe; gp_wait() collects that output
 * for several children at once, reaps them, and kills (SIGKILL, the child's
 * own process group) any still running at the deadline, so a hung gnuplot
 * cannot hang zmptui.  Only async-signal-safe calls run between fork and
 * exec (the program's path is resolved beforehand), so this is safe from
 * the multi-threaded designer too.
 *
 * Owns: a gp_child is the caller's (stack or array); gp_wait() leaves it
 * with no descriptors open and the process reaped.
 */
#ifndef ZMP_GNUPLOT_H
#define ZMP_GNUPLOT_H

#include <stdio.h>
#include <sys/types.h>

#include "core/base/err.h"

#define GP_OUTPUT_MAX 8192

typedef struct gp_child {
	pid_t pid;             /* -1: not running (spawn failed or reaped) */
	int fd;                /* read end of its stdout+stderr pipe, or -1 */
	char out[GP_OUTPUT_MAX];
	size_t len;            /* bytes of OUT used (NUL-terminated) */
	int truncated;         /* more output than OUT holds */
	int status;            /* waitpid() status, valid when reaped */
	int reaped;
	int timed_out;         /* killed at the deadline */
} gp_child;

/* Resolve the gnuplot program: NAME if non-NULL, else $ZMPTUI_GNUPLOT if
 * set, else "gnuplot"; a name without '/' is searched in $PATH.  Returns 0
 * with the path in BUF, 1 when rendering is switched off (ZMPTUI_GNUPLOT set
 * but empty), or -1 when no such executable exists (BUF then holds the name
 * looked for, for messages). */
int gp_find(const char *name, char *buf, size_t len);

/* Start PATH with ARGV (argv[0] included, NULL-terminated) in folder CWD.
 * Returns 0, or -1 with ERR (ZMP_ESYSTEM) when it could not be started
 * (including an exec failure, reported with its errno). */
int gp_spawn(gp_child *c, const char *path, char *const argv[], const char *cwd,
             zmp_err *err);

/* Collect the output of the N children and reap them, killing any still
 * running TIMEOUT_MS after the call. */
void gp_wait(gp_child *cs, int n, int timeout_ms);

/* 1 if the child ran and exited with status 0. */
int gp_succeeded(const gp_child *c);

/* Write S as a single-quoted gnuplot string (see above).  Returns 0 or -1. */
int gp_put_string(FILE *fp, const char *s);

/* Copy SRC to DST (LEN bytes, always NUL-terminated) with every control
 * character replaced by a space: for one-line text outside scripts
 * (summaries, data-file headers). */
void gp_clean_text(char *dst, size_t len, const char *src);

#endif
