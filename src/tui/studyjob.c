/* studyjob.c - ':study FILE': load a study, run its cases on worker
 * threads, keep each case's headline metrics for the study view, open a
 * case as the variant (studyjob.h says why in memory, and who owns what).
 *
 * Cancelling (the next edit, or the next ':study'): the flag stops the
 * workers between cases, sweep_cancel() stops the cases they are in, and
 * the UI thread joins them - a case's sweep checks the flag between
 * points, so the join is short.  Cases not run are shown as cancelled.
 */
#include "tui/tui_int.h"
#include "tui/studyjob.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <curses.h>

#include "core/results.h"
#include "report/results_out.h"

static const char *const view_metrics[STUDY_VIEW_NMETRICS] = {
	"peak_gain_db", "peak_freq_hz", "critical_steer_deg"
};

/* Case I: the base with its settings, swept.  0, or -1 with ERR. */
static int
run_one(tui_study *st, int slot, long i, study_row *r, zmp_err *err)
{
	zmp_config *c = config_dup(st->base);
	zmp_vehicle_result vr;
	zmp_sweep *sw = NULL;
	int rc = -1;

	memset(&vr, 0, sizeof vr);
	if (c == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	if (study_apply(st->s, i, c, err) != 0 ||
	    (sw = sweep_new(config_vehicle(c), config_test(c), config_path(c), err)) == NULL)
		goto out;
	pthread_mutex_lock(&st->lock);
	st->cur[slot] = sw;
	pthread_mutex_unlock(&st->lock);
	if (atomic_load(&st->cancel))
		sweep_cancel(sw);
	rc = sweep_run(sw, 1, err);
	pthread_mutex_lock(&st->lock);
	st->cur[slot] = NULL;
	pthread_mutex_unlock(&st->lock);
	if (rc != 0)
		goto out;
	rc = -1;
	if (sweep_snapshot(sw, &vr) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	/* a case the batch front end would record as failed fails here too */
	zmp_results one;
	char what[256];
	memset(&one, 0, sizeof one);
	one.baseline = vr;   /* borrowed: freed once, below */
	if (!report_results_finite(&one, what, sizeof what)) {
		zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
		goto out;
	}
	for (int m = 0; m < STUDY_VIEW_NMETRICS; m++)
		r->m[m] = st->metric[m] >= 0 ? zmp_metric_get(&vr.metrics, st->metric[m]) : NAN;
	rc = 0;
out:
	results_vehicle_free(&vr);
	sweep_free(sw);
	config_free(c);
	return rc;
}

static void *
worker(void *arg)
{
	study_worker *wa = arg;
	tui_study *st = wa->st;
	long i;

	while (!atomic_load(&st->cancel) && (i = atomic_fetch_add(&st->next, 1)) < st->n) {
		study_row *r = &st->rows[i];
		zmp_err e;
		atomic_store(&r->status, SC_RUNNING);
		int rc = run_one(st, wa->slot, i, r, &e);
		if (rc != 0 && atomic_load(&st->cancel)) {
			atomic_store(&r->status, SC_CANCELLED);
			break;
		}
		if (rc != 0)
			r->error = strdup(e.msg);
		atomic_store(&r->status, rc == 0 ? SC_OK : SC_FAILED);
		atomic_fetch_add(&st->finished, 1);
		char b = 1;
		if (write(st->wfd, &b, 1) < 0) {
			/* full: the main loop has bytes to wake it already */
		}
	}
	char b = 1;
	if (write(st->wfd, &b, 1) < 0) {
		/* as above */
	}
	return NULL;
}

static void
join_all(tui_study *st)
{
	for (int k = 0; k < st->nth; k++)
		pthread_join(st->th[k], NULL);
	st->nth = 0;
	st->ended = 1;
	st->seconds = session_now() - st->t0;
	for (long i = 0; i < st->n; i++)
		if (atomic_load(&st->rows[i].status) < SC_OK)
			atomic_store(&st->rows[i].status, SC_CANCELLED);
}

static void
study_free_all(tui_study *st)
{
	if (st == NULL)
		return;
	if (st->nth) {
		atomic_store(&st->cancel, 1);
		join_all(st);
	}
	pthread_mutex_destroy(&st->lock);
	for (long i = 0; st->rows && i < st->n; i++)
		free(st->rows[i].error);
	study_free(st->s);
	config_free(st->base);
	free(st->rows);
	free(st);
}

int
studyjob_running(const tui *t)
{
	return t->study && t->study->nth > 0;
}

int
studyjob_progress(const tui *t, long *done, long *total)
{
	if (!studyjob_running(t))
		return 0;
	*done = atomic_load(&t->study->finished);
	*total = t->study->n;
	return 1;
}

int
studyjob_cancel(tui *t)
{
	tui_study *st = t->study;
	if (!studyjob_running(t))
		return 0;
	atomic_store(&st->cancel, 1);
	pthread_mutex_lock(&st->lock);
	for (int k = 0; k < STUDY_VIEW_THREADS; k++)
		if (st->cur[k])
			sweep_cancel(st->cur[k]);
	pthread_mutex_unlock(&st->lock);
	join_all(st);
	return 1;
}

void
studyjob_fini(tui *t)
{
	study_free_all(t->study);
	t->study = NULL;
	for (int k = 0; k < 2; k++)
		if (t->study_pipe[k] >= 0)
			close(t->study_pipe[k]);
	t->study_pipe[0] = t->study_pipe[1] = -1;
}

int
studyjob_fd(const tui *t)
{
	return t->study_pipe[0];
}

static int
make_pipe(tui *t)
{
	if (t->study_pipe[0] >= 0)
		return 0;
	if (pipe(t->study_pipe) < 0)
		return -1;
	for (int k = 0; k < 2; k++) {
		fcntl(t->study_pipe[k], F_SETFL, O_NONBLOCK);
		fcntl(t->study_pipe[k], F_SETFD, FD_CLOEXEC);
	}
	return 0;
}

/* The study and its base, resolved: the same checks as the batch front
 * end, errors as FILE:LINE: KEY: message. */
static tui_study *
study_prepare(const char *path, zmp_err *err)
{
	tui_study *st = calloc(1, sizeof *st);
	if (st == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	pthread_mutex_init(&st->lock, NULL);
	if ((st->s = study_load(path, err)) == NULL)
		goto fail;
	if ((st->base = config_load(study_base_path(st->s), err)) == NULL) {
		zmp_err_prefix(err, "%s: base", study_path(st->s));
		goto fail;
	}
	if (study_resolve(st->s, st->base, err) != 0)
		goto fail;
	st->n = study_ncases(st->s);
	if ((st->rows = calloc((size_t)st->n, sizeof *st->rows)) == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: %ld cases: out of memory", path, st->n);
		goto fail;
	}
	for (int m = 0; m < STUDY_VIEW_NMETRICS; m++) {
		st->metric[m] = -1;
		for (int j = 0; j < ZMP_NMETRICS; j++)
			if (strcmp(zmp_metric_names[j], view_metrics[m]) == 0)
				st->metric[m] = j;
	}
	return st;
fail:
	study_free_all(st);
	return NULL;
}

tui_react
studyjob_start(tui *t, const char *path)
{
	zmp_err e;
	tui_study *st;

	if (make_pipe(t) < 0)
		return tui_message(t, 1, "pipe: %s", strerror(errno));
	if ((st = study_prepare(path, &e)) == NULL)
		return tui_message(t, 1, "%s", e.msg);
	studyjob_cancel(t);
	study_free_all(t->study);
	t->study = st;
	snprintf(st->name, sizeof st->name, "%s", path);
	st->wfd = t->study_pipe[1];
	st->t0 = session_now();
	int nth = t->ses.nthreads > 0 ? t->ses.nthreads : 2;
	if (nth > STUDY_VIEW_THREADS)
		nth = STUDY_VIEW_THREADS;
	if (nth > st->n)
		nth = (int)st->n;
	for (int k = 0; k < nth; k++) {
		st->warg[k].st = st;
		st->warg[k].slot = k;
		if (pthread_create(&st->th[k], NULL, worker, &st->warg[k]) != 0)
			break;
		st->nth++;
	}
	if (st->nth == 0) {
		st->ended = 1;
		return tui_message(t, 1, "%s: cannot start a thread", path);
	}
	t->study_view = 1;
	return tui_message(t, 0, "study %s: %ld cases running (j/k select, Enter opens "
	                   "a case as the variant, Esc the plots)", path, st->n);
}

/* Collect what the workers published; the summary once all are done. */
tui_react
studyjob_poll(tui *t)
{
	tui_study *st = t->study;
	char buf[256];
	int got = 0;

	if (t->study_pipe[0] < 0)
		return TR_NONE;
	while (read(t->study_pipe[0], buf, sizeof buf) > 0)
		got = 1;
	if (!got || st == NULL)
		return TR_NONE;
	if (st->nth && atomic_load(&st->finished) >= st->n) {
		join_all(st);
		long failed = 0;
		for (long i = 0; i < st->n; i++)
			failed += atomic_load(&st->rows[i].status) == SC_FAILED;
		return tui_message(t, failed > 0, "study %s: %ld cases done, %ld failed, "
		                   "in %.2f s", st->name, st->n, failed, st->seconds);
	}
	return TR_REDRAW;
}

/* ---- opening a case as the variant --------------------------------------- */

typedef struct case_req { zmp_config *c; long i; } case_req;

static void
case_req_free(void *p)
{
	case_req *q = p;
	config_free(q->c);
	free(q);
}

static tui_react
case_open_now(tui *t, case_req *q)
{
	zmp_err e;
	char what[128];
	snprintf(what, sizeof what, "variant: study case %ld", q->i);
	zmp_config *c = q->c;
	q->c = NULL;   /* the session's now, whatever happens */
	if (session_load_config(&t->ses, SES_VAR, c, what, &e) < 0)
		return tui_message(t, 1, "%s", e.msg);
	if (!t->lower_set)
		t->lower = LOWER_DELTA;
	t->study_view = 0;
	if (t->ses.c[SES_VAR].error[0])
		tui_message(t, 1, "case %ld: %s", q->i, t->ses.c[SES_VAR].error);
	else
		tui_message(t, 0, "case %ld of %s is the variant (u undoes; :w FILE saves it; "
		            ":study returns to the study)", q->i, t->study->name);
	return tui_after_edit(t);
}

static tui_react
case_answer(tui *t, int yes, void *data)
{
	case_req *q = data;
	if (yes)
		return case_open_now(t, q);
	return tui_message(t, 0, "case %ld not opened (your edits are kept)", q->i);
}

/* Case I's config as a variant file would hold it (an include of the base,
 * the case's settings), parsed from memory: the variant has no file of its
 * own until ':w FILE'. */
static tui_react
case_open(tui *t, long i)
{
	tui_study *st = t->study;
	char *text = NULL, name[300];
	size_t len = 0;
	zmp_err e;
	FILE *fp = open_memstream(&text, &len);
	if (fp == NULL)
		return tui_message(t, 1, "out of memory");
	study_write_case_config(fp, st->s, st->base, i);
	if (fclose(fp) != 0 || text == NULL) {
		free(text);
		return tui_message(t, 1, "out of memory");
	}
	snprintf(name, sizeof name, "%.200s case %ld", st->name, i);
	zmp_config *c = config_load_string(text, len, name, NULL, &e);
	free(text);
	if (c == NULL)
		return tui_message(t, 1, "%s", e.msg);
	case_req *q = calloc(1, sizeof *q);
	if (q == NULL) {
		config_free(c);
		return tui_message(t, 1, "out of memory");
	}
	q->c = c;
	q->i = i;
	if (!session_load_drops(&t->ses, SES_VAR)) {
		tui_react r = case_open_now(t, q);
		case_req_free(q);
		return r;
	}
	char qs[1024];
	snprintf(qs, sizeof qs, "Unsaved edits in the variant. Drop them and open case %ld? (y/n) ",
	         i);
	return tui_ask(t, qs, case_answer, q, case_req_free, 0);
}

tui_react
studyjob_key(tui *t, int ch, int *known)
{
	tui_study *st = t->study;
	*known = 0;
	if (!t->study_view || st == NULL)
		return TR_NONE;
	*known = 1;
	switch (ch) {
	case 'j': case KEY_DOWN:
		st->sel += st->sel + 1 < st->n;
		return TR_REDRAW;
	case 'k': case KEY_UP:
		st->sel -= st->sel > 0;
		return TR_REDRAW;
	case KEY_NPAGE: case 6: /* Ctrl-F */
		st->sel = st->sel + 10 < st->n ? st->sel + 10 : st->n - 1;
		return TR_REDRAW;
	case KEY_PPAGE: case 2: /* Ctrl-B */
		st->sel = st->sel > 10 ? st->sel - 10 : 0;
		return TR_REDRAW;
	case 'g': case KEY_HOME:
		st->sel = 0;
		return TR_REDRAW;
	case 'G': case KEY_END:
		st->sel = st->n - 1;
		return TR_REDRAW;
	case '>': case '.':   /* the columns that do not fit: one on */
		if (st->hcol + 1 < study_nkeys(st->s) + STUDY_VIEW_NMETRICS + 1)
			st->hcol++;
		return TR_REDRAW;
	case '<': case ',':
		st->hcol -= st->hcol > 0;
		return TR_REDRAW;
	case '\n': case '\r': case KEY_ENTER:
		return case_open(t, st->sel);
	case 27: case 't':
		t->study_view = 0;
		t->msg[0] = '\0';
		return TR_REDRAW;
	default:
		*known = 0;
		return TR_NONE;
	}
}
