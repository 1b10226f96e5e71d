/* manjob.c - the designer's manoeuvre view (':manoeuvre NAME',
 * doc/designer.md): both vehicles' runs of one manoeuvre on a worker
 * thread, recomputed whenever the parameters change.
 *
 * As jobs.c does for traces, the UI thread copies what the run needs (the
 * vehicles, tests and manoeuvre parameters of the current configs) into the
 * job, so the worker touches nothing the UI owns.  A parameter change while
 * a run is going raises its cancel flag (the core checks it at every step)
 * and the next poll starts the run of the new parameters; the shown result
 * stays until the new one replaces it, so the view never blanks.  The
 * worker wakes the main loop through the self-pipe, which poll() watches
 * already; jobs_poll() calls manjob_poll() after every wake.
 *
 * Owns: struct tui_man (t->man) and the result set it shows (freed by
 * manjob_fini, which joins a running job first).
 */
#include "tui/tui_int.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/manoeuvre.h"

typedef struct man_work {
	int kind, n;
	unsigned gen;
	zmp_vehicle v[2];
	zmp_test tst[2];
	zmp_manoeuvres mp[2];
	zmp_manoeuvre_set *set;   /* the output, handed to the UI after the join */
	int rc;
	zmp_err err;
	double t0, seconds;
	atomic_int cancel, done;
	int wfd;
	pthread_t th;
} man_work;

struct tui_man {
	int kind;                 /* ZMP_MAN_* shown, -1 none */
	zmp_manoeuvre_set *set;   /* the last result (NULL none), of KIND and GEN */
	unsigned gen;
	int set_kind;
	char error[ZMP_ERR_MAX];  /* or why the last run failed ("" none) */
	double ms;
	man_work *w;              /* running (or done, not joined) */
};

static void *
work_main(void *arg)
{
	man_work *w = arg;
	zmp_manoeuvre_opts o = { 0, 0, &w->cancel };

	w->rc = 0;
	for (int i = 0; i < w->n && w->rc == 0; i++) {
		if (w->kind == MANJOB_FMVSS126)   /* the series, its final run kept */
			w->rc = manoeuvre_fmvss126(&w->v[i], &w->tst[i], &w->mp[i], &w->cancel,
			                           &w->set->fmvss126[i], &w->set->m[i], &w->err);
		else
			w->rc = manoeuvre_run(&w->v[i], &w->tst[i], &w->mp[i],
			                      (zmp_manoeuvre_kind)w->kind, &o, &w->set->m[i], &w->err);
		if (w->rc != 0)
			zmp_err_prefix(&w->err, "%s", i == 0 ? "baseline" : "variant");
	}
	w->seconds = session_now() - w->t0;
	atomic_store(&w->done, 1);
	char c = 1;
	ssize_t r = write(w->wfd, &c, 1);   /* the flag first, then the wake */
	(void)r;
	return NULL;
}

static void
work_free(man_work *w)
{
	if (w == NULL)
		return;
	manoeuvre_set_free(w->set);
	free(w);
}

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
	sigset_t all, old;
	int rc;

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
	w->wfd = t->selfpipe[1];
	w->t0 = session_now();
	atomic_init(&w->cancel, 0);
	atomic_init(&w->done, 0);
	sigfillset(&all);
	pthread_sigmask(SIG_SETMASK, &all, &old);
	rc = pthread_create(&w->th, NULL, work_main, w);
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (rc != 0) {
		work_free(w);
		return zmp_err_set(err, ZMP_ESYSTEM, "cannot start a thread: %s", strerror(rc));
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
		t->man_view = !t->man_view;
		return t->man_view ? manjob_poll(t) | TR_REDRAW : TR_REDRAW;
	}
	k = manoeuvre_find(name);
	if (k < 0)
		return tui_message(t, 1, ":manoeuvre: '%s' is not one of sis, j-turn, fishhook, "
		                   "sine-dwell, step, profile", name);
	m->kind = k;
	t->man_view = 1;
	t->trace_view = 0;
	t->study_view = 0;
	tui_message(t, 0, "manoeuvre view: %s, recomputed after every edit; Esc returns "
	            "to the plots", name);
	return manjob_poll(t) | TR_REDRAW;
}

tui_react
manjob_fmvss126(tui *t)
{
	tui_man *m = man_state(t);

	if (m == NULL)
		return tui_message(t, 1, "out of memory");
	m->kind = MANJOB_FMVSS126;
	t->man_view = 1;
	t->trace_view = 0;
	t->study_view = 0;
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
	if (m->w && atomic_load(&m->w->done)) {
		man_work *w = m->w;
		pthread_join(w->th, NULL);
		m->w = NULL;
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
		work_free(w);
		r |= TR_REDRAW;
	}
	if (!t->man_view || m->kind < 0)
		return r;
	int stale = m->gen != t->ses.gen || m->set_kind != m->kind
	            || (m->set == NULL && m->error[0] == '\0');
	if (m->w) {
		/* an edit since it started: stop it, the next poll starts anew */
		if (m->w->gen != t->ses.gen || m->w->kind != m->kind)
			atomic_store(&m->w->cancel, 1);
		return r;
	}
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
	if (m->w) {
		atomic_store(&m->w->cancel, 1);
		pthread_join(m->w->th, NULL);
		work_free(m->w);
	}
	manoeuvre_set_free(m->set);
	free(m);
	t->man = NULL;
}

const zmp_manoeuvre_set *
manjob_result(const tui *t, const char **error, int *current, int *running, double *ms)
{
	const tui_man *m = t->man;

	*error = m && m->error[0] ? m->error : NULL;
	*current = m && m->gen == t->ses.gen && m->set_kind == m->kind;
	*running = m && m->w != NULL;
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
