/* gnuplot.c - running gnuplot safely, and quoting for its scripts. */
#include "export/gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static int
is_executable(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && S_ISREG(st.st_mode) && access(path, X_OK) == 0;
}

int
gp_find(const char *name, char *buf, size_t len)
{
	const char *path, *p;

	if (name == NULL) {
		name = getenv("ZMPTUI_GNUPLOT");
		if (name != NULL && *name == '\0') {
			snprintf(buf, len, "%s", "");
			return 1;
		}
		if (name == NULL)
			name = "gnuplot";
	}
	snprintf(buf, len, "%s", name);
	if (strchr(name, '/') != NULL)
		return is_executable(name) ? 0 : -1;
	path = getenv("PATH");
	if (path == NULL || *path == '\0')
		path = "/usr/local/bin:/usr/bin:/bin";
	for (p = path;; p++) {
		const char *e = strchr(p, ':');
		size_t n = e ? (size_t)(e - p) : strlen(p);
		char cand[4096];
		/* an empty PATH entry means the current folder */
		if ((size_t)snprintf(cand, sizeof cand, "%.*s%s%s", (int)n, n ? p : ".",
		                     "/", name) < sizeof cand && is_executable(cand)) {
			snprintf(buf, len, "%s", cand);
			return 0;
		}
		if (e == NULL)
			break;
		p = e;
	}
	return -1;
}

/* The child's side, between fork and exec: async-signal-safe calls only.
 * An error is reported to the parent as an errno through REPORT. */
static void
child_exec(const char *path, char *const argv[], const char *cwd, int nullfd,
           int outfd, int report)
{
	struct sigaction sa;
	sigset_t none;
	int e, sig;

	/* its own process group, so a timeout kills gnuplot and anything it
	 * started, and the terminal's ^C in the designer does not reach it */
	setpgid(0, 0);
	/* the designer ignores or catches some signals; gnuplot should not
	 * inherit ignored dispositions or a blocked mask */
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	for (sig = 1; sig < 32; sig++)
		if (sig != SIGKILL && sig != SIGSTOP)
			sigaction(sig, &sa, NULL);
	sigemptyset(&none);
	sigprocmask(SIG_SETMASK, &none, NULL);
	if (chdir(cwd) != 0 || dup2(nullfd, 0) < 0 || dup2(outfd, 1) < 0 || dup2(outfd, 2) < 0)
		goto fail;
	execv(path, argv);
fail:
	e = errno;
	if (write(report, &e, sizeof e) < 0) {
		/* nothing more can be done: the parent sees the exit status */
	}
	_exit(127);
}

int
gp_spawn(gp_child *c, const char *path, char *const argv[], const char *cwd,
         zmp_err *err)
{
	int out[2], rep[2], nullfd, e = 0;
	ssize_t r;
	pid_t pid;

	memset(c, 0, sizeof *c);
	c->pid = -1;
	c->fd = -1;
	nullfd = open("/dev/null", O_RDONLY | O_CLOEXEC);
	if (nullfd < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "/dev/null: %s", strerror(errno));
	if (pipe2(out, O_CLOEXEC) != 0) {
		e = errno;
		close(nullfd);
		return zmp_err_set(err, ZMP_ESYSTEM, "pipe: %s", strerror(e));
	}
	if (pipe2(rep, O_CLOEXEC) != 0) {
		e = errno;
		close(nullfd);
		close(out[0]);
		close(out[1]);
		return zmp_err_set(err, ZMP_ESYSTEM, "pipe: %s", strerror(e));
	}
	pid = fork();
	if (pid == 0)
		child_exec(path, argv, cwd, nullfd, out[1], rep[1]);
	e = errno;
	close(nullfd);
	close(out[1]);
	close(rep[1]);
	if (pid < 0) {
		close(out[0]);
		close(rep[0]);
		return zmp_err_set(err, ZMP_ESYSTEM, "cannot start %s: fork: %s", path, strerror(e));
	}
	/* The report pipe closes on a successful exec (O_CLOEXEC) or carries
	 * the errno of what failed before it. */
	do
		r = read(rep[0], &e, sizeof e);
	while (r < 0 && errno == EINTR);
	close(rep[0]);
	if (r == (ssize_t)sizeof e) {
		close(out[0]);
		while (waitpid(pid, NULL, 0) < 0 && errno == EINTR)
			;
		return zmp_err_set(err, ZMP_ESYSTEM, "cannot run %s: %s", path, strerror(e));
	}
	c->pid = pid;
	c->fd = out[0];
	return 0;
}

static long
now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1000L + ts.tv_nsec / 1000000L;
}

static void
reap(gp_child *c, int options)
{
	pid_t r;

	if (c->pid < 0 || c->reaped)
		return;
	do
		r = waitpid(c->pid, &c->status, options);
	while (r < 0 && errno == EINTR);
	if (r == c->pid || (r < 0 && errno == ECHILD)) {
		/* ECHILD: someone else reaped it (SIGCHLD ignored); status unknown */
		if (r < 0)
			c->status = 0;
		c->reaped = 1;
	}
}

void
gp_wait(gp_child *cs, int n, int timeout_ms)
{
	long deadline = now_ms() + timeout_ms;
	struct pollfd pfd[64];
	int idx[64];
	int i, open_fds, running;

	for (;;) {
		int np = 0;
		long left = deadline - now_ms();

		for (i = 0; i < n; i++)
			reap(&cs[i], WNOHANG);
		open_fds = running = 0;
		for (i = 0; i < n && np < 64; i++) {
			if (cs[i].fd >= 0) {
				pfd[np].fd = cs[i].fd;
				pfd[np].events = POLLIN;
				pfd[np].revents = 0;
				idx[np++] = i;
				open_fds++;
			}
			if (cs[i].pid >= 0 && !cs[i].reaped)
				running++;
		}
		if (running == 0 && open_fds == 0)
			break;
		if (left <= 0) {
			for (i = 0; i < n; i++)
				if (cs[i].pid >= 0 && !cs[i].reaped) {
					kill(-cs[i].pid, SIGKILL);
					kill(cs[i].pid, SIGKILL);
					cs[i].timed_out = 1;
					reap(&cs[i], 0);
				}
			for (i = 0; i < n; i++)
				if (cs[i].fd >= 0) {
					close(cs[i].fd);
					cs[i].fd = -1;
				}
			break;
		}
		if (np == 0) {
			/* output closed but the process lingers: check back soon */
			struct timespec ts = { 0, 10 * 1000000L };
			nanosleep(&ts, NULL);
			continue;
		}
		if (poll(pfd, (nfds_t)np, (int)(left < 100 ? left : 100)) < 0 && errno != EINTR)
			continue;
		for (i = 0; i < np; i++) {
			gp_child *c = &cs[idx[i]];
			char tmp[1024];
			ssize_t r;
			if (pfd[i].revents == 0)
				continue;
			r = read(c->fd, tmp, sizeof tmp);
			if (r < 0 && (errno == EINTR || errno == EAGAIN))
				continue;
			if (r <= 0) {
				close(c->fd);
				c->fd = -1;
				continue;
			}
			if (c->len + (size_t)r < sizeof c->out) {
				memcpy(c->out + c->len, tmp, (size_t)r);
				c->len += (size_t)r;
			} else {
				size_t room = sizeof c->out - 1 - c->len;
				memcpy(c->out + c->len, tmp, room);
				c->len += room;
				c->truncated = 1;
			}
			c->out[c->len] = '\0';
		}
	}
}

int
gp_succeeded(const gp_child *c)
{
	return c->pid >= 0 && c->reaped && !c->timed_out && WIFEXITED(c->status) &&
	       WEXITSTATUS(c->status) == 0;
}

int
gp_put_string(FILE *fp, const char *s)
{
	const unsigned char *p = (const unsigned char *)s;

	fputc('\'', fp);
	for (; *p; p++) {
		/* Not the doubled quote: gnuplot 5.4 reads three quotes at the
		 * start of a string as an empty string followed by a new one,
		 * which would let the rest of a name be parsed as commands.  A
		 * typographic quote cannot end the string in any gnuplot. */
		if (*p == '\'')
			fputs("\xe2\x80\x99", fp);   /* U+2019 */
		else if (*p == '`')
			fputs("\xe2\x80\x98", fp);   /* U+2018 */
		else if (*p < 0x20 || *p == 0x7f)
			fputc(' ', fp);
		else
			fputc(*p, fp);
	}
	fputc('\'', fp);
	return ferror(fp) ? -1 : 0;
}

void
gp_clean_text(char *dst, size_t len, const char *src)
{
	size_t i;

	if (len == 0)
		return;
	for (i = 0; src[i] && i + 1 < len; i++) {
		unsigned char ch = (unsigned char)src[i];
		dst[i] = ch < 0x20 || ch == 0x7f ? ' ' : (char)ch;
	}
	dst[i] = '\0';
}
