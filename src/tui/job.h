/* job.h - the designer's one runner of background work (doc/designer.md
 * §5): a compute function on a thread of its own, its result taken on the
 * main loop.
 *
 * A job is started with a compute function, its argument and a free
 * function (the way tmux's job_run() takes its callbacks and data): the
 * compute function runs on a new thread with every signal blocked, reads
 * and writes only its argument, and may call job_wake() to say "progress"
 * and job_cancelled() to stop early.  Everything else runs on the main
 * loop, in job_runner_poll(), which the loop calls when the runner's one
 * wake pipe (job_runner_fd) is readable: the progress function after a
 * wake, then - once the thread has ended and been joined - the done
 * function, unless the job was cancelled or its generation stamp is stale,
 * and last the free function, exactly once whatever happened.
 *
 * The generation stamp: a job started with GEN (a pointer to a counter the
 * caller bumps when its inputs change, e.g. the session's generation)
 * records *GEN; if *GEN differs when the job ends, the result is of inputs
 * that are gone and is dropped (no done call).  GEN NULL: never stale.
 *
 * No terminal code (libdesigner.a; tests/test_job.c).
 *
 * Owns: the runner owns its jobs and the pipe; a job's argument is the
 * caller's until job_start() succeeds, then the job's, freed by the free
 * function (on the main loop, or in job_runner_fini()).  *HANDLE (when
 * given) points at the job while it runs and is set to NULL when it has
 * ended, before its done function (which may start the next job in it), or
 * at once by job_cancel(): a cancelled job is the runner's alone, so the
 * handle may hold the next job, or be freed with its owner, at once.
 */
#ifndef ZMP_TUI_JOB_H
#define ZMP_TUI_JOB_H

#include <stdatomic.h>

typedef struct job_runner job_runner;
typedef struct job job;

typedef struct job_fns {
	/* the work, on the job's thread; ARG is all it may touch */
	void (*compute)(job *j, void *arg);
	/* main loop: the result (not called when cancelled or stale); what it
	 * returns is OR-ed into job_runner_poll()'s value */
	unsigned (*done)(void *ctx, void *arg);
	/* main loop, optional: after a job_wake() while the job runs */
	unsigned (*progress)(void *ctx, void *arg);
	/* main loop, optional: job_cancel() calls it, to stop the work sooner
	 * than the flag alone would (a sweep_cancel()) */
	void (*cancel)(void *arg);
	/* exactly once per started job, after done or instead of it (may be
	 * NULL: nothing to free) */
	void (*free)(void *arg);
} job_fns;

/* A runner with its wake pipe: 0, or -1 with errno. */
int job_runner_new(job_runner **out);
/* Waits for every job still running (not cancelled: cancel first what
 * should not finish), takes each as job_runner_poll() would, frees them,
 * then the runner.  NULL is a no-op. */
void job_runner_fini(job_runner *r);
int job_runner_fd(const job_runner *r);      /* poll() it for POLLIN */
/* Drain the pipe; progress and done callbacks as above.  Returns the OR
 * of what they returned. */
unsigned job_runner_poll(job_runner *r);
int job_runner_count(const job_runner *r);   /* jobs not yet freed */

/* Start FNS->compute(j, ARG) on a thread.  CTX is handed to the main-loop
 * callbacks; GEN as above; HANDLE (may be NULL) as in the header.  0, or
 * -1 with errno (then nothing was started and ARG is still the caller's). */
int job_start(job_runner *r, const job_fns *fns, void *arg, void *ctx, const unsigned *gen,
              job **handle);
/* Ask J to stop: its handle cleared, its flag, then FNS->cancel.  Its
 * result will be dropped; its free function still runs once, when the
 * thread has ended.  (To wait for it too: keep the pointer, cancel, then
 * job_wait() it.) */
void job_cancel(job *j);
/* Wait for J's thread now and take it as job_runner_poll() would (done
 * unless cancelled or stale, then free); returns done's value. */
unsigned job_wait(job *j);
int job_is_cancelled(const job *j);

/* For the compute function, on the job's thread. */
int job_cancelled(const job *j);
/* The flag the core's cancellable loops take (sweep, analysis, manoeuvre). */
atomic_int *job_cancel_flag(job *j);
/* Wake the main loop: its progress callback runs there.  Safe to call
 * often (a full pipe already says "wake"). */
void job_wake(job *j);

#endif
