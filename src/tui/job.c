/* job.c - the designer's one background-job runner (job.h).
 *
 * Why one: the traces, exports, amplitude views, manoeuvre runs, design
 * analyses and studies each had their own pipe, thread start, cancel flag,
 * join and generation check; the main loop polled five pipes by number.
 * Here each is written once.  The worker's end is raise-the-flag-then-
 * write-a-byte: the byte may wake the main loop before the thread has
 * returned, and the loop joins only jobs whose flag is up, so a join never
 * waits for more than the thread's return.
 */
#include "tui/job.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct job {
	job_runner *r;
	job_fns fns;
	void *arg, *ctx;
	const unsigned *genp;      /* the caller's counter, or NULL */
	unsigned gen;              /* *genp when started */
	job **handle;
	atomic_int cancel;         /* job_cancel(): the compute function stops */
	atomic_int ended;          /* compute returned (then the byte) */
	atomic_int woke;           /* job_wake() since the last progress call */
	unsigned polled;           /* the poll pass that last looked at it */
	pthread_t th;
	struct job *next;
};

struct job_runner {
	int pipe[2];
	job *jobs;                 /* in the order started */
	int n;
	unsigned pass;
};

static void
poke(job_runner *r)
{
	char c = 1;
	ssize_t w = write(r->pipe[1], &c, 1);
	(void)w;   /* full: the main loop has a byte to read already */
}

int
job_runner_new(job_runner **out)
{
	job_runner *r = calloc(1, sizeof *r);
	*out = NULL;
	if (r == NULL)
		return -1;
	if (pipe(r->pipe) < 0) {
		free(r);
		return -1;
	}
	/* non-blocking both ways (drained until EAGAIN; a worker never waits
	 * on a full pipe), and closed in gnuplot's children */
	for (int i = 0; i < 2; i++) {
		fcntl(r->pipe[i], F_SETFL, fcntl(r->pipe[i], F_GETFL) | O_NONBLOCK);
		fcntl(r->pipe[i], F_SETFD, FD_CLOEXEC);
	}
	*out = r;
	return 0;
}

int
job_runner_fd(const job_runner *r)
{
	return r ? r->pipe[0] : -1;
}

int
job_runner_count(const job_runner *r)
{
	return r ? r->n : 0;
}

static void *
job_main(void *p)
{
	job *j = p;
	j->fns.compute(j, j->arg);
	atomic_store(&j->ended, 1);
	poke(j->r);   /* after the flag (see the top) */
	return NULL;
}

int
job_start(job_runner *r, const job_fns *fns, void *arg, void *ctx, const unsigned *gen,
          job **handle)
{
	job *j = calloc(1, sizeof *j);
	sigset_t all, old;
	if (j == NULL)
		return -1;
	j->r = r;
	j->fns = *fns;
	j->arg = arg;
	j->ctx = ctx;
	j->genp = gen;
	j->gen = gen ? *gen : 0;
	j->handle = handle;
	j->polled = r->pass;
	atomic_init(&j->cancel, 0);
	atomic_init(&j->ended, 0);
	atomic_init(&j->woke, 0);
	/* signals stay the main thread's: SIGWINCH, SIGHUP and SIGTERM keep
	 * going to its handlers and its poll() */
	sigfillset(&all);
	pthread_sigmask(SIG_SETMASK, &all, &old);
	int rc = pthread_create(&j->th, NULL, job_main, j);
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (rc != 0) {
		free(j);
		errno = rc;
		return -1;
	}
	/* appended: callbacks run in the order the jobs started */
	job **pp = &r->jobs;
	while (*pp)
		pp = &(*pp)->next;
	*pp = j;
	r->n++;
	if (handle)
		*handle = j;
	return 0;
}

void
job_cancel(job *j)
{
	if (j == NULL)
		return;
	/* the caller lets go of it now: its handle may be reused at once, or
	 * freed with the caller's state before the thread ends */
	if (j->handle && *j->handle == j)
		*j->handle = NULL;
	j->handle = NULL;
	if (atomic_exchange(&j->cancel, 1))
		return;
	if (j->fns.cancel)
		j->fns.cancel(j->arg);
}

int
job_is_cancelled(const job *j)
{
	return j && atomic_load(&j->cancel);
}

int
job_cancelled(const job *j)
{
	return atomic_load(&j->cancel);
}

atomic_int *
job_cancel_flag(job *j)
{
	return &j->cancel;
}

void
job_wake(job *j)
{
	atomic_store(&j->woke, 1);
	poke(j->r);
}

/* J's thread has ended (or is about to): join it, take its result unless
 * cancelled or stale, free it. */
static unsigned
take(job *j)
{
	job_runner *r = j->r;
	unsigned v = 0;
	pthread_join(j->th, NULL);
	for (job **pp = &r->jobs; *pp; pp = &(*pp)->next)
		if (*pp == j) {
			*pp = j->next;
			break;
		}
	r->n--;
	int stale = j->genp && *j->genp != j->gen;
	/* the handle first: done may start the next job in it, or ask
	 * whether one is running */
	if (j->handle && *j->handle == j)
		*j->handle = NULL;
	if (!atomic_load(&j->cancel) && !stale && j->fns.done)
		v = j->fns.done(j->ctx, j->arg);
	if (j->fns.free)
		j->fns.free(j->arg);
	free(j);
	return v;
}

unsigned
job_wait(job *j)
{
	return j ? take(j) : 0;
}

unsigned
job_runner_poll(job_runner *r)
{
	char buf[256];
	unsigned v = 0;
	if (r == NULL)
		return 0;
	while (read(r->pipe[0], buf, sizeof buf) > 0)
		;
	/* A callback may start, cancel or wait for jobs: after each, look
	 * again from the start, skipping the jobs this pass has seen. */
	unsigned pass = ++r->pass;
	for (;;) {
		job *j = r->jobs;
		while (j && j->polled == pass)
			j = j->next;
		if (j == NULL)
			break;
		j->polled = pass;
		int woke = atomic_exchange(&j->woke, 0);
		if (atomic_load(&j->ended))
			v |= take(j);
		else if (woke && j->fns.progress && !atomic_load(&j->cancel))
			v |= j->fns.progress(j->ctx, j->arg);
	}
	return v;
}

void
job_runner_fini(job_runner *r)
{
	if (r == NULL)
		return;
	while (r->jobs)
		take(r->jobs);
	close(r->pipe[0]);
	close(r->pipe[1]);
	free(r);
}
