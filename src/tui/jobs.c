/* jobs.c - the designer's background work: the trace view's time histories
 * and ':export', each on a thread of its own.
 *
 * Why threads: a trace simulates from the trim to the end of the correlation
 * window - about 70 s of vehicle time at 0.1 Hz, and up to the engine's
 * settling limit for a lightly damped edit - and an export runs gnuplot for
 * about half a second.  Neither may freeze the keyboard or the redraws.
 *
 * Why fresh sweeps: every edit frees the session's zmp_sweeps (and undo may
 * free configs), so a job never borrows them.  The UI thread makes the job
 * its own sweeps with sweep_new() from the current configs (it copies the
 * vehicle and test, and takes well under a millisecond) and, for an export,
 * deep copies of the result snapshots; the worker thread then touches
 * nothing the UI thread owns.  job.c runs it and hands the outputs back on
 * the main loop (trace_done, export_done); a trace of parameters edited
 * since is dropped by the runner's generation stamp.
 *
 * One trace and one export at most run at a time.  A trace asked for while
 * one runs waits for it (the newest request wins; older ones are dropped),
 * and new traces start at most every TRACE_DEBOUNCE_S, so holding an arrow
 * key does not queue dozens of them.  An export asked for while one runs
 * is made ready at once (what the screen shows then) and waits in a queue
 * of up to EXPORT_QUEUE_MAX; each starts when the one before is done.
 *
 * No terminal code here: results are left in t->trace and t->msg for draw.c,
 * and jobs_poll() returns TR_REDRAW when there is something new to draw.
 */
#include "tui/tui_int.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "export/export.h"
#include "tui/ampjob.h"
#include "tui/job.h"
#include "tui/measured_view.h"

/* Samples a period in the trace view: the plot is at most a few hundred
 * braille dots wide, and fewer samples mean fewer integrator steps. */
#define TRACE_VIEW_SAMPLES 32
#define TRACE_DEBOUNCE_S 0.05
#define EXPORT_QUEUE_MAX 8

typedef enum { WORK_TRACE, WORK_EXPORT } work_kind;

typedef struct work {
	work_kind kind;
	/* inputs: the job's own (see the top) */
	zmp_sweep *sw[2];          /* [1] NULL without a variant */
	double freq_hz;
	unsigned gen;              /* the session generation the sweeps were made from */
	zmp_results res;           /* export: snapshot copies and their delta */
	zmp_config *cfg[2];        /* export: copies of the configs (config_dup) */
	int nanalytic;             /* export: points still at the analytic preview */
	char dir[PATH_MAX];
	int force;
	/* outputs, read when done */
	int rc;
	zmp_err err;
	zmp_trace tr[2];
	export_report rep;
	double t0, seconds;
} work;

typedef struct tui_jobs {
	job *trace, *export;       /* running (job.h), or NULL */
	work *export_work;         /* the running export's, while EXPORT is set */
	work *queue[EXPORT_QUEUE_MAX];   /* exports ready, waiting for EXPORT */
	int nqueue;
	double last_start;         /* when the last trace started */
} tui_jobs;

/* ---- the worker side ---------------------------------------------------- */

static void
work_free(void *p)
{
	work *j = p;
	if (j == NULL)
		return;
	for (int i = 0; i < 2; i++) {
		sweep_free(j->sw[i]);
		results_trace_free(&j->tr[i]);
	}
	results_free(&j->res);
	for (int i = 0; i < 2; i++)
		config_free(j->cfg[i]);
	free(j);
}

/* The trace view of a chirp test is its whole record (doc/designer.md §2),
 * whatever the cursor's frequency; an export's trace stays at one. */
static int
trace_one(work *j, int i, int samples)
{
	if (j->kind == WORK_TRACE && sweep_test(j->sw[i])->excitation == ZMP_EXC_CHIRP)
		return sweep_chirp_trace(j->sw[i], &j->tr[i], &j->err);
	return sweep_trace(j->sw[i], j->freq_hz, samples, &j->tr[i], &j->err);
}

static int
trace_both(work *j, int samples)
{
	for (int i = 0; i < 2; i++)
		if (j->sw[i] && trace_one(j, i, samples) != 0) {
			zmp_err_prefix(&j->err, "%s trace", i == 0 ? "baseline" : "variant");
			return -1;
		}
	return 0;
}

static void
work_main(job *jb, void *arg)
{
	work *j = arg;
	(void)jb;   /* a trace is short, an export must not be cut: no cancel */
	if (j->kind == WORK_TRACE)
		j->rc = trace_both(j, TRACE_VIEW_SAMPLES);
	else {
		j->rc = trace_both(j, EXPORT_TRACE_SAMPLES);
		if (j->rc == 0) {
			export_options o;
			memset(&o, 0, sizeof o);
			o.dir = j->dir;
			o.force = j->force;
			o.render = 1;
			o.config[0] = j->cfg[0];
			o.config[1] = j->cfg[1];
			j->rc = export_write(&o, &j->res, &j->tr[0], j->sw[1] ? &j->tr[1] : NULL,
			                     &j->rep, &j->err);
		}
	}
	j->seconds = session_now() - j->t0;
}

static unsigned trace_done(void *ctx, void *arg);
static unsigned export_done(void *ctx, void *arg);
static const job_fns trace_fns = { work_main, trace_done, NULL, NULL, work_free };
static const job_fns export_fns = { work_main, export_done, NULL, NULL, work_free };

/* Start an export's work; -1 with ERR. */
static int
export_start(tui *t, work *j, zmp_err *err)
{
	j->t0 = session_now();
	if (job_start(t->runner, &export_fns, j, t, NULL, &t->jobs->export) != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "cannot start a thread: %s", strerror(errno));
	t->jobs->export_work = j;
	return 0;
}

/* ---- the UI side ------------------------------------------------------ */

int
tui_cursor_index(const tui *t)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	if (!b->have_res || b->res.npoints == 0)
		return -1;
	/* nearest on a log axis: the grid is log-spaced */
	int best = 0;
	double bd = INFINITY, f = t->fcur_hz > 0 ? t->fcur_hz : b->res.points[0].freq_hz;
	for (int i = 0; i < b->res.npoints; i++) {
		double d = fabs(log(b->res.points[i].freq_hz / f));
		if (d < bd) {
			bd = d;
			best = i;
		}
	}
	return best;
}

double
tui_cursor_freq(const tui *t)
{
	int i = tui_cursor_index(t);
	return i < 0 ? 0 : t->ses.c[SES_BASE].res.points[i].freq_hz;
}

/* Fresh sweeps of the current parameters for a job (see the top).  A curve
 * the session could not sweep (a loaded file that is unstable: its error is
 * on the screen already) gets none, so the other one is still traced. */
static int
job_sweeps(tui *t, work *j, zmp_err *err)
{
	for (int i = 0; i < 2; i++) {
		const zmp_config *c = t->ses.c[i].cfg;
		if (c == NULL || !t->ses.c[i].have_res)
			continue;
		j->sw[i] = sweep_new(config_vehicle(c), config_test(c), config_path(c), err);
		if (j->sw[i] == NULL)
			return zmp_err_prefix(err, "%s", i == 0 ? "baseline" : "variant");
	}
	j->gen = t->ses.gen;
	return 0;
}

int
jobs_init(tui *t)
{
	tui_jobs *js = calloc(1, sizeof *js);
	if (js == NULL)
		return -1;
	t->jobs = js;
	return 0;
}

void
jobs_cancel(tui *t)
{
	if (t->jobs)
		job_cancel(t->jobs->trace);   /* clears the handle */
}

/* After the runner's fini: it has waited for the running export, whose
 * end started the queued ones in turn (export_done), so nothing waits. */
void
jobs_fini(tui *t)
{
	tui_jobs *js = t->jobs;
	if (js == NULL)
		return;
	for (int i = 0; i < js->nqueue; i++)
		work_free(js->queue[i]);
	free(js);
	t->jobs = NULL;
	for (int i = 0; i < 2; i++)
		results_trace_free(&t->trace.tr[i]);
	t->trace.have = 0;
}

const char *
jobs_exporting(const tui *t)
{
	return t->jobs && t->jobs->export ? t->jobs->export_work->dir : NULL;
}

int
jobs_queued(const tui *t)
{
	return t->jobs ? t->jobs->nqueue : 0;
}

int
jobs_tracing(const tui *t)
{
	return t->jobs && t->jobs->trace != NULL;
}

/* Messages are one line: the export's notes may hold gnuplot's output over
 * several. */
static void
one_line(char *s)
{
	for (; *s; s++)
		if (*s == '\n' || *s == '\t')
			*s = ' ';
}

static tui_react export_next(tui *t);

static unsigned
export_done(void *ctx, void *arg)
{
	tui *t = ctx;
	work *j = arg;
	char f[64] = "";
	if (j->rc != 0) {
		tui_message(t, 1, "export: %s (nothing written)", j->err.msg);
		return TR_REDRAW | export_next(t);
	}
	export_report *r = &j->rep;
	one_line(r->note);
	snprintf(f, sizeof f, ", trace at %.4g Hz", j->freq_hz);
	if (r->render_failed)
		tui_message(t, 1, "exported to %s (scripts and data), rendering failed: %s",
		            r->dir, r->note);
	else if (r->note[0])
		tui_message(t, 0, "exported to %s (scripts and data%s): %s", r->dir, f, r->note);
	else if (j->nanalytic)
		tui_message(t, 0, "exported to %s (%s)%s; %d points were still analytic",
		            r->dir, r->formats, f, j->nanalytic);
	else
		tui_message(t, 0, "exported to %s (%s)%s", r->dir, r->formats, f);
	session_log(&t->ses, "export to %s: %.1f ms", r->dir, j->seconds * 1e3);
	return TR_REDRAW | export_next(t);
}

/* A trace of the current parameters (the runner drops older ones). */
static unsigned
trace_done(void *ctx, void *arg)
{
	tui *t = ctx;
	work *j = arg;
	tui_trace *tv = &t->trace;
	for (int i = 0; i < 2; i++) {
		results_trace_free(&tv->tr[i]);
		tv->tr[i] = j->tr[i];
		memset(&j->tr[i], 0, sizeof j->tr[i]);   /* moved: the work frees none */
	}
	tv->have = j->rc == 0;
	tv->freq_hz = j->freq_hz;
	tv->gen = j->gen;
	tv->ms = j->seconds * 1e3;
	snprintf(tv->error, sizeof tv->error, "%s", j->rc == 0 ? "" : j->err.msg);
	session_log(&t->ses, "trace at %g Hz: %.2f ms", j->freq_hz, tv->ms);
	return TR_REDRAW;
}

/* The trace the view needs now, if it is not the one shown (and not on
 * its way): started unless one runs or the last started too recently. */
static tui_react
trace_want(tui *t)
{
	tui_jobs *js = t->jobs;
	tui_trace *tv = &t->trace;
	double f = tui_cursor_freq(t);
	zmp_err e;

	if (t->view != VIEW_TRACE || f <= 0 || js->trace || trace_current(t) ||
	    session_now() < js->last_start + TRACE_DEBOUNCE_S)
		return TR_NONE;
	work *j = calloc(1, sizeof *j);
	if (j == NULL)
		return TR_NONE;
	j->kind = WORK_TRACE;
	j->freq_hz = f;
	j->t0 = session_now();
	int rc = job_sweeps(t, j, &e);
	if (rc == 0 && job_start(t->runner, &trace_fns, j, t, &t->ses.gen, &js->trace) != 0)
		rc = zmp_err_set(&e, ZMP_ESYSTEM, "cannot start a thread: %s", strerror(errno));
	if (rc != 0) {
		/* shown as the view's error for this frequency and these
		 * parameters (so it is not retried until they change) */
		for (int i = 0; i < 2; i++)
			results_trace_free(&tv->tr[i]);
		snprintf(tv->error, sizeof tv->error, "%s", e.msg);
		tv->freq_hz = f;
		tv->gen = t->ses.gen;
		tv->have = 0;
		work_free(j);
		return TR_REDRAW;
	}
	js->last_start = session_now();
	return TR_NONE;
}

/* The next queued export, now that none runs. */
static tui_react
export_next(tui *t)
{
	tui_jobs *js = t->jobs;
	zmp_err e;
	while (js->export == NULL && js->nqueue > 0) {
		work *j = js->queue[0];
		memmove(js->queue, js->queue + 1, (size_t)(js->nqueue - 1) * sizeof js->queue[0]);
		js->nqueue--;
		if (export_start(t, j, &e) != 0) {
			tui_message(t, 1, "export to %s: %s", j->dir, e.msg);
			work_free(j);
			continue;
		}
		return TR_REDRAW;
	}
	return TR_NONE;
}

tui_react
jobs_poll(tui *t)
{
	if (t->jobs == NULL)
		return TR_NONE;
	return trace_want(t) | manjob_poll(t);
}

int
tui_trace_chirp(const tui *t)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	return b->have_res && b->res.test.excitation == ZMP_EXC_CHIRP;
}

int
trace_current(const tui *t)
{
	const tui_trace *tv = &t->trace;
	double f = tui_cursor_freq(t);
	/* a chirp's record does not depend on the cursor */
	return (tv->have || tv->error[0]) && f > 0 && (tv->freq_hz == f || tui_trace_chirp(t))
	       && tv->gen == t->ses.gen;
}

int
jobs_timeout_ms(const tui *t)
{
	const tui_jobs *js = t->jobs;
	if (js == NULL || t->view != VIEW_TRACE || js->trace || trace_current(t) ||
	    tui_cursor_freq(t) <= 0)
		return -1;
	double left = js->last_start + TRACE_DEBOUNCE_S - session_now();
	return left <= 0 ? 0 : (int)ceil(left * 1e3);
}

tui_react
jobs_export(tui *t, const char *dir, int force)
{
	tui_jobs *js = t->jobs;
	const session *s = &t->ses;
	zmp_err e;

	if (js->export && js->nqueue >= EXPORT_QUEUE_MAX)
		return tui_message(t, 1, "%d exports are waiting already: try again when "
		                   "one is done", js->nqueue);
	/* refused at once, before any work, with export's own words */
	if (export_check_target(dir, force, &e) != 0)
		return tui_message(t, 1, "%s", e.msg);
	for (int i = 0; i < js->nqueue; i++)
		if (strcmp(js->queue[i]->dir, dir) == 0)
			return tui_message(t, 1, "an export to %s is waiting already", dir);
	for (int i = 0; i < 2; i++)
		if (s->c[i].cfg && !s->c[i].have_res)
			return tui_message(t, 1, "cannot export: the %s has no results: %s",
			                   i == 0 ? "baseline" : "variant", s->c[i].error);
	double f = tui_cursor_freq(t);
	work *j = calloc(1, sizeof *j);
	if (j == NULL || f <= 0) {
		free(j);
		return tui_message(t, 1, "cannot export: no results");
	}
	j->kind = WORK_EXPORT;
	j->freq_hz = f;
	j->force = force;
	snprintf(j->dir, sizeof j->dir, "%s", dir);
	/* what the screen shows: the snapshots as they stand, and their delta */
	int bad = results_vehicle_copy(&j->res.baseline, &s->c[SES_BASE].res) != 0;
	if (!bad && s->c[SES_VAR].cfg) {
		j->res.has_variant = 1;
		bad = results_vehicle_copy(&j->res.variant, &s->c[SES_VAR].res) != 0 ||
		      results_delta(&j->res.baseline, &j->res.variant, &j->res.delta) != 0;
	}
	/* the amplitude views' family and critical steer, when computed */
	bad = bad || ampjob_export_add(t, &j->res) != 0;
	if (!bad)   /* the measured log drawn, if one is (results.json/.csv) */
		bad = measured_attach(t, &j->res) != 0;
	/* the manoeuvre view's result when it is of these parameters
	 * (manoeuvre.gp, manoeuvre.dat, the summary's event table) */
	if (!bad)
		bad = manjob_copy(t, &j->res.manoeuvre) != 0;
	/* the design analysis shown last: its plots too (doc/designer.md §3.3) */
	if (!bad)
		bad = designjob_results(t, &j->res.design) != 0;
	/* the parameters as shown, unsaved edits included and marked
	 * (baseline.cfg, variant.cfg): copies, an edit may free the originals */
	for (int i = 0; i < 2 && !bad; i++)
		if (s->c[i].cfg && (j->cfg[i] = config_dup(s->c[i].cfg)) == NULL)
			bad = 1;
	if (bad) {
		work_free(j);
		return tui_message(t, 1, "export: out of memory");
	}
	for (int i = 0; i < 2; i++)
		if (s->c[i].cfg)
			j->nanalytic += s->c[i].res.npoints - s->c[i].res.nsimulated -
			                s->c[i].res.nfailed;
	if (job_sweeps(t, j, &e) != 0) {
		work_free(j);
		return tui_message(t, 1, "export: %s", e.msg);
	}
	if (js->export) {
		/* made ready now, from what the screen shows now; started later */
		js->queue[js->nqueue++] = j;
		return tui_message(t, 0, "export to %s waits for the one to %s (%d waiting)",
		                   dir, js->export_work->dir, js->nqueue);
	}
	if (export_start(t, j, &e) != 0) {
		work_free(j);
		return tui_message(t, 1, "export: %s", e.msg);
	}
	return tui_message(t, 0, "exporting to %s ...", dir);
}
