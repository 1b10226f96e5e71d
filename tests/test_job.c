/* test_job.c - the designer's job runner (src/tui/job.h) without a
 * terminal: a result comes back on the main loop (the thread that polls),
 * progress too; a cancelled job and a job whose generation went stale give
 * no result; every job's free function runs exactly once, whatever
 * happened, and its handle is cleared (a cancelled job's at once, so its
 * owner may go before it ends); job_wait() and job_runner_fini()
 * take what is still running; a done callback may start the next job. */
#include "tui/job.h"
#include "check.h"

#include <poll.h>
#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

static pthread_t main_thread;

typedef struct work {
	int id;
	long n, sum;               /* compute: 1 + ... + n */
	atomic_int go;             /* the compute waits for it (0: go at once) */
	int wait_go;
	int wakes;                 /* job_wake() calls to make */
	int spin_until_cancel;
	int saw_cancel;
	/* counted on the main loop */
	int done_calls, free_calls, progress_calls, cancel_calls;
	int done_on_main, progress_on_main;
	long result;
} work;

static void
nap(void)
{
	struct timespec ts = { 0, 1000000 };
	nanosleep(&ts, NULL);
}

static void
compute(job *j, void *arg)
{
	work *w = arg;
	while (w->wait_go && !atomic_load(&w->go))
		nap();
	for (int k = 0; k < w->wakes; k++) {
		job_wake(j);
		nap();
	}
	if (w->spin_until_cancel) {
		while (!job_cancelled(j))
			nap();
		w->saw_cancel = 1;
		return;
	}
	for (long i = 1; i <= w->n; i++)
		w->sum += i;
}

static unsigned
done(void *ctx, void *arg)
{
	work *w = arg;
	(void)ctx;
	w->done_calls++;
	w->done_on_main = pthread_equal(pthread_self(), main_thread);
	w->result = w->sum;
	return 1u << w->id;
}

static unsigned
progress(void *ctx, void *arg)
{
	work *w = arg;
	(void)ctx;
	w->progress_calls++;
	w->progress_on_main = pthread_equal(pthread_self(), main_thread);
	return 0x100;
}

static void
on_cancel(void *arg)
{
	((work *)arg)->cancel_calls++;
}

/* Not free(): the test reads the counts afterwards. */
static void
release(void *arg)
{
	((work *)arg)->free_calls++;
}

static const job_fns fns = { compute, done, progress, on_cancel, release };

/* The main loop: poll() the runner's fd and take what it says, until no
 * job is left or about 10 s pass.  The OR of the callbacks' values. */
static unsigned
run_loop(job_runner *r)
{
	unsigned v = 0;
	for (int i = 0; i < 10000 && job_runner_count(r) > 0; i++) {
		struct pollfd p = { job_runner_fd(r), POLLIN, 0 };
		if (poll(&p, 1, 1) > 0)
			v |= job_runner_poll(r);
	}
	return v | job_runner_poll(r);
}

static work *
new_work(int id, long n)
{
	work *w = calloc(1, sizeof *w);
	if (w == NULL)
		exit(99);
	w->id = id;
	w->n = n;
	atomic_init(&w->go, 0);
	return w;
}

static void
test_result_on_main_loop(void)
{
	job_runner *r;
	CHECK(job_runner_new(&r) == 0);
	CHECK(job_runner_fd(r) >= 0);
	work *a = new_work(1, 1000), *b = new_work(2, 10);
	job *ha = NULL, *hb = NULL;
	CHECK(job_start(r, &fns, a, NULL, NULL, &ha) == 0);
	CHECK(job_start(r, &fns, b, NULL, NULL, &hb) == 0);
	CHECK(ha != NULL && hb != NULL && job_runner_count(r) == 2);
	unsigned v = run_loop(r);
	CHECK(v == ((1u << 1) | (1u << 2)));
	CHECK(a->done_calls == 1 && a->done_on_main && a->result == 500500);   /* n(n+1)/2 */
	CHECK(b->done_calls == 1 && b->result == 55);
	CHECK(a->free_calls == 1 && b->free_calls == 1);
	CHECK(a->cancel_calls == 0);
	CHECK(ha == NULL && hb == NULL && job_runner_count(r) == 0);
	job_runner_fini(r);
	CHECK(a->free_calls == 1 && b->free_calls == 1);
	free(a);
	free(b);
}

static void
test_cancel(void)
{
	job_runner *r;
	CHECK(job_runner_new(&r) == 0);
	work *w = new_work(3, 0);
	w->spin_until_cancel = 1;
	job *h = NULL;
	CHECK(job_start(r, &fns, w, NULL, NULL, &h) == 0);
	CHECK(job_runner_poll(r) == 0);   /* nothing yet */
	job *j = h;
	job_cancel(j);
	CHECK(h == NULL);                 /* let go of at once */
	job_cancel(j);                    /* twice: the hook once */
	CHECK(job_is_cancelled(j));
	CHECK(w->cancel_calls == 1);
	run_loop(r);
	CHECK(w->saw_cancel);
	CHECK(w->done_calls == 0);        /* dropped */
	CHECK(w->free_calls == 1);
	CHECK(h == NULL);
	job_runner_fini(r);
	CHECK(w->free_calls == 1);
	/* the owner of a cancelled job's handle may go before the job ends
	 * (a module's state freed at quit): the runner no longer touches it
	 * (a sanitizer build sees it if it did) */
	CHECK(job_runner_new(&r) == 0);
	w->spin_until_cancel = 1;
	w->free_calls = 0;
	job **hp = malloc(sizeof *hp);
	CHECK(hp != NULL && job_start(r, &fns, w, NULL, NULL, hp) == 0);
	job_cancel(*hp);
	free(hp);
	job_runner_fini(r);
	CHECK(w->free_calls == 1 && w->done_calls == 0);
	free(w);
}

static void
test_stale_generation(void)
{
	job_runner *r;
	unsigned gen = 7;
	CHECK(job_runner_new(&r) == 0);
	work *old = new_work(4, 100), *cur = new_work(5, 100), *never = new_work(6, 100);
	old->wait_go = 1;
	CHECK(job_start(r, &fns, old, NULL, &gen, NULL) == 0);
	gen++;                            /* the inputs changed while it ran */
	CHECK(job_start(r, &fns, cur, NULL, &gen, NULL) == 0);
	CHECK(job_start(r, &fns, never, NULL, NULL, NULL) == 0);   /* no stamp */
	atomic_store(&old->go, 1);
	unsigned v = run_loop(r);
	CHECK(old->done_calls == 0 && old->free_calls == 1);
	CHECK(cur->done_calls == 1 && cur->result == 5050 && cur->free_calls == 1);
	CHECK(never->done_calls == 1 && never->free_calls == 1);
	CHECK(v == ((1u << 5) | (1u << 6)));
	job_runner_fini(r);
	free(old);
	free(cur);
	free(never);
}

static void
test_progress(void)
{
	job_runner *r;
	CHECK(job_runner_new(&r) == 0);
	work *w = new_work(7, 3);
	w->wakes = 20;
	CHECK(job_start(r, &fns, w, NULL, NULL, NULL) == 0);
	unsigned v = run_loop(r);
	/* wakes coalesce: at least one progress call, never more than wakes */
	CHECK(w->progress_calls >= 1 && w->progress_calls <= 20);
	CHECK(w->progress_on_main);
	CHECK(v & 0x100);
	CHECK(w->done_calls == 1 && w->result == 6 && w->free_calls == 1);
	job_runner_fini(r);
	free(w);
}

static void
test_wait_and_fini(void)
{
	job_runner *r;
	CHECK(job_runner_new(&r) == 0);
	work *a = new_work(8, 4), *b = new_work(9, 5), *c = new_work(10, 0);
	job *ha = NULL;
	a->wait_go = 1;
	CHECK(job_start(r, &fns, a, NULL, NULL, &ha) == 0);
	atomic_store(&a->go, 1);
	CHECK(job_wait(ha) == (1u << 8));   /* taken at once, on this thread */
	CHECK(a->done_calls == 1 && a->done_on_main && a->free_calls == 1 && ha == NULL);
	CHECK(job_runner_count(r) == 0);
	/* fini: a running job is waited for and taken, a cancelled one freed */
	b->wait_go = 1;
	c->spin_until_cancel = 1;
	job *hc = NULL;
	CHECK(job_start(r, &fns, b, NULL, NULL, NULL) == 0);
	CHECK(job_start(r, &fns, c, NULL, NULL, &hc) == 0);
	job_cancel(hc);
	CHECK(hc == NULL);
	atomic_store(&b->go, 1);
	job_runner_fini(r);
	CHECK(b->done_calls == 1 && b->result == 15 && b->free_calls == 1);
	CHECK(c->done_calls == 0 && c->free_calls == 1);
	job_runner_fini(NULL);
	free(a);
	free(b);
	free(c);
}

/* A done callback that starts the next job (as the export queue does). */
typedef struct chain { job_runner *r; work *next; int started; } chain;

static unsigned
done_chain(void *ctx, void *arg)
{
	chain *ch = ctx;
	done(NULL, arg);
	if (ch->next && !ch->started)
		ch->started = job_start(ch->r, &fns, ch->next, NULL, NULL, NULL) == 0;
	return 0;
}

static void
test_chain(void)
{
	job_runner *r;
	CHECK(job_runner_new(&r) == 0);
	work *a = new_work(11, 2), *b = new_work(12, 3);
	chain ch = { r, b, 0 };
	job_fns f = fns;
	f.done = done_chain;
	CHECK(job_start(r, &f, a, &ch, NULL, NULL) == 0);
	run_loop(r);
	CHECK(ch.started);
	CHECK(a->done_calls == 1 && b->done_calls == 1 && b->result == 6);
	CHECK(a->free_calls == 1 && b->free_calls == 1);
	job_runner_fini(r);
	free(a);
	free(b);
}

int
main(void)
{
	main_thread = pthread_self();
	test_result_on_main_loop();
	test_cancel();
	test_stale_generation();
	test_progress();
	test_wait_and_fini();
	test_chain();
	return check_done("test_job");
}
