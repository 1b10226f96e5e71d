/* manjob.c - the designer's manoeuvre view (':manoeuvre NAME',
 * doc/designer.md): both vehicles' runs of one manoeuvre on a worker
 * thread, recomputed whenever the parameters change.
 *
 * As jobs.c does for traces, the UI thread copies what the run needs (the
 * vehicles, tests and manoeuvre parameters of the current configs) into the
 * job, so the worker touches nothing the UI owns.  A parameter change while
 * a run is going raises its cancel flag (the core checks it at every step)
 * and the next poll starts the run of the new parameters; the shown result
 * stays until the new one replaces it, so the view never blanks.  job.c
 * runs it and hands the result to work_done() on the main loop (a run of
 * parameters edited since is dropped by its generation stamp);
 * jobs_poll() calls manjob_poll() after every wake.
 *
 * Owns: struct tui_man (t->man) and the result set it shows (freed by
 * manjob_fini, which cancels a running job; the runner frees its work).
 */
#include "tui/tui_int.h"
#include "tui/job.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <errno.h>

#include "core/analysis/manoeuvre.h"

typedef struct man_work {
	int kind, n;
	unsigned gen;
	zmp_vehicle v[2];
	zmp_test tst[2];
	zmp_manoeuvres mp[2];
	zmp_manoeuvre_set *set;   /* the output, handed to the UI when done */
	int rc;
	zmp_err err;
	double t0, seconds;
} man_work;

struct tui_man {
	int kind;                 /* ZMP_MAN_* shown, -1 none */
	zmp_manoeuvre_set *set;   /* the last result (NULL none), of KIND and GEN */
	unsigned gen;
	int set_kind;
	char error[ZMP_ERR_MAX];  /* or why the last run failed ("" none) */
	double ms;
	job *job;                 /* running (job.h), or NULL */
	const man_work *w;        /* its work, valid while JOB is set */
};

static void
work_main(job *j, void *arg)
{
	man_work *w = arg;
	zmp_manoeuvre_opts o = { 0, 0, job_cancel_flag(j) };

	w->rc = 0;
	for (int i = 0; i < w->n && w->rc == 0; i++) {
		if (w->kind == MANJOB_FMVSS126)   /* the series, its final run kept */
			w->rc = manoeuvre_fmvss126(&w->v[i], &w->tst[i], &w->mp[i], job_cancel_flag(j),
			                           &w->set->fmvss126[i], &w->set->m[i], &w->err);
		else
			w->rc = manoeuvre_run(&w->v[i], &w->tst[i], &w->mp[i],
			                      (zmp_manoeuvre_kind)w->kind, &o, &w->set->m[i], &w->err);
		if (w->rc != 0)
			zmp_err_prefix(&w->err, "%s", i == 0 ? "baseline" : "variant");
	}
	w->seconds = session_now() - w->t0;
}

static void
work_free(void *p)
{
	man_work *w = p;
	if (w == NULL)
		return;
	manoeuvre_set_free(w->set);
	free(w);
}

/* A finished run of the current parameters (the runner drops stale ones). */
static unsigned
work_done(void *ctx, void *arg)
{
	tui *t = ctx;
	tui_man *m = t->man;
	man_work *w = arg;
	if (w->rc == 0) {
		manoeuvre_set_free(m->set);
		m->set = w->set;
		w->set = NULL;
		m->gen = w->gen;
		m->set_kind = w->kind;
		m->error[0] = '\0';
		m->ms = w->seconds * 1e3;
	} else if (w->err.cls != ZMP_ECANCEL) {
		snprintf(m->error, sizeof m->error, "%s", w->err.msg);
		m->gen = w->gen;
		m->set_kind = w->kind;
	}
	return TR_REDRAW;
}

static const job_fns man_fns = { work_main, work_done, NULL, NULL, work_free };

static tui_man *
man_state(tui *t)
{
	if (t->man == NULL && (t->man = calloc(1, sizeof *t->man)) != NULL)
		t->man->kind = t->man->set_kind = -1;
	return t->man;
}

/* A job of the current parameters, started; -1 with ERR. */
static int
work_start(tui *t, tui_man *m, zmp_err *err)
{
	man_work *w = calloc(1, sizeof *w);

	if (w == NULL || (w->set = calloc(1, sizeof *w->set)) == NULL) {
		free(w);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	w->kind = m->kind;
	w->gen = t->ses.gen;
	for (int i = 0; i < 2; i++) {
		const zmp_config *c = t->ses.c[i].cfg;
		if (c == NULL)
			continue;
		w->v[w->n] = *config_vehicle(c);
		w->tst[w->n] = *config_test(c);
		config_manoeuvres(c, &w->mp[w->n]);
		w->n++;
	}
	w->set->nvehicles = w->n;
	w->set->has_manoeuvre = w->kind != MANJOB_FMVSS126;
	w->set->has_fmvss126 = w->kind == MANJOB_FMVSS126;
	w->t0 = session_now();
	if (job_start(t->runner, &man_fns, w, t, &t->ses.gen, &m->job) != 0) {
		int e = errno;
		work_free(w);
		return zmp_err_set(err, ZMP_ESYSTEM, "cannot start a thread: %s", strerror(e));
	}
	m->w = w;
	return 0;
}

tui_react
manjob_start(tui *t, const char *name)
{
	tui_man *m = man_state(t);
	int k;

	if (m == NULL)
		return tui_message(t, 1, "out of memory");
	if (name[0] == '\0') {
		if (m->kind < 0)
			return tui_message(t, 1, "usage: :manoeuvre NAME (sis, j-turn, fishhook, "
			                   "sine-dwell, step, profile)");
		/* ':manoeuvre' alone: the view again (the series' after
		 * ':fmvss126'), or back to the plots */
		tui_view_id mv = m->kind == MANJOB_FMVSS126 ? VIEW_FMVSS126 : VIEW_MANOEUVRE;
		return tui_set_view(t, t->view == mv ? VIEW_BODE : mv) | manjob_poll(t);
	}
	k = manoeuvre_find(name);
	if (k < 0)
		return tui_message(t, 1, ":manoeuvre: '%s' is not one of sis, j-turn, fishhook, "
		                   "sine-dwell, step, profile", name);
	m->kind = k;
	tui_set_view(t, VIEW_MANOEUVRE);
	tui_message(t, 0, "manoeuvre view: %s, recomputed after every edit; Esc returns "
	            "to the plots", name);
	return manjob_poll(t) | TR_REDRAW;
}

/* Start the run the view needs, if it has not got it; a run of older
 * parameters (or another manoeuvre) is cancelled and forgotten. */
tui_react
manjob_fmvss126(tui *t)
{
	tui_man *m = man_state(t);

	if (m == NULL)
		return tui_message(t, 1, "out of memory");
	m->kind = MANJOB_FMVSS126;
	tui_set_view(t, VIEW_FMVSS126);
	tui_message(t, 0, "FMVSS 126 view: the sine-with-dwell series, recomputed after every "
	            "edit; Esc returns to the plots");
	return manjob_poll(t) | TR_REDRAW;
}

tui_react
manjob_poll(tui *t)
{
	tui_man *m = t->man;
	tui_react r = TR_NONE;
	zmp_err e;

	if (m == NULL)
		return TR_NONE;
	if (m->job && (m->w->gen != t->ses.gen || m->w->kind != m->kind)) {
		job_cancel(m->job);   /* dropped, and m->job cleared; its thread ends soon */
	}
	if ((t->view != VIEW_MANOEUVRE && t->view != VIEW_FMVSS126) || m->kind < 0 || m->job)
		return r;
	int stale = m->gen != t->ses.gen || m->set_kind != m->kind
	            || (m->set == NULL && m->error[0] == '\0');
	if (stale && t->ses.c[SES_BASE].cfg != NULL) {
		if (work_start(t, m, &e) != 0) {
			snprintf(m->error, sizeof m->error, "%s", e.msg);
			m->gen = t->ses.gen;
			m->set_kind = m->kind;
		}
		r |= TR_REDRAW;
	}
	return r;
}

void
manjob_fini(tui *t)
{
	tui_man *m = t->man;

	if (m == NULL)
		return;
	job_cancel(m->job);   /* the runner frees its work when it ends */
	manoeuvre_set_free(m->set);
	free(m);
	t->man = NULL;
}

const char *
manjob_ready(const tui *t)
{
	return t->man && t->man->kind >= 0 && t->man->kind != MANJOB_FMVSS126 ? NULL
	       : "no manoeuvre chosen (:manoeuvre NAME: sis, j-turn, fishhook, sine-dwell, "
	         "step, profile)";
}

const char *
manjob_ready_fmvss126(const tui *t)
{
	return t->man && t->man->kind == MANJOB_FMVSS126 ? NULL
	       : "no series run yet (:fmvss126 runs it)";
}

const zmp_manoeuvre_set *
manjob_result(const tui *t, const char **error, int *current, int *running, double *ms)
{
	const tui_man *m = t->man;

	*error = m && m->error[0] ? m->error : NULL;
	*current = m && m->gen == t->ses.gen && m->set_kind == m->kind;
	*running = m && m->job != NULL;
	*ms = m ? m->ms : 0;
	return m && m->set_kind == m->kind ? m->set : NULL;
}

int
manjob_kind(const tui *t)
{
	return t->man ? t->man->kind : -1;
}

int
manjob_copy(const tui *t, zmp_manoeuvre_set **out)
{
	const tui_man *m = t->man;

	*out = NULL;
	/* the series is not exported (its runs keep no histories but the last) */
	if (m == NULL || m->set == NULL || m->gen != t->ses.gen || m->set_kind != m->kind ||
	    m->kind == MANJOB_FMVSS126)
		return 0;
	*out = manoeuvre_set_copy(m->set);
	return *out == NULL ? -1 : 0;
}
