/* studyjob.c - ':study FILE': load a study, run its cases on worker
 * threads, keep each case's headline metrics for the study view, open a
 * case as the variant (studyjob.h says why in memory, and who owns what).
 *
 * The study is one job (job.c) whose compute function starts the case
 * workers and joins them.  Cancelling (the next edit, or the next
 * ':study'): the flag stops the workers between cases, sweep_cancel()
 * stops the cases they are in (the job's cancel function), and the UI
 * thread waits for the job - a case's sweep checks the flag between
 * points, so the wait is short.  Cases not run are shown as cancelled.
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

#include <sys/stat.h>

#include "core/analysis/results.h"
#include "tui/job.h"
#include "report/results_out.h"
#include "report/study_merge.h"

static const char *const view_metrics[STUDY_VIEW_NMETRICS] = {
	"peak_gain_refined_db", "peak_freq_refined_hz", "critical_steer_deg"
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
		job_wake(st->self);   /* the view's progress */
	}
	return NULL;
}

/* The job: the case workers, started and joined. */
static void
study_compute(job *j, void *arg)
{
	tui_study *st = arg;
	int started = 0;
	st->self = j;
	for (int k = 0; k < st->nth; k++) {
		st->warg[k].st = st;
		st->warg[k].slot = k;
		if (pthread_create(&st->th[k], NULL, worker, &st->warg[k]) != 0)
			break;
		started++;
	}
	if (started == 0)
		worker(&st->warg[0]);   /* no thread to spare: this one runs them */
	for (int k = 0; k < started; k++)
		pthread_join(st->th[k], NULL);
	st->seconds = session_now() - st->t0;
	for (long i = 0; i < st->n; i++)
		if (atomic_load(&st->rows[i].status) < SC_OK)
			atomic_store(&st->rows[i].status, SC_CANCELLED);
}

/* On the main thread, while the workers run: the flag, and the cases
 * running now stopped. */
static void
study_stop(void *arg)
{
	tui_study *st = arg;
	atomic_store(&st->cancel, 1);
	pthread_mutex_lock(&st->lock);
	for (int k = 0; k < STUDY_VIEW_THREADS; k++)
		if (st->cur[k])
			sweep_cancel(st->cur[k]);
	pthread_mutex_unlock(&st->lock);
}

static unsigned study_done(void *ctx, void *arg);

static unsigned
study_progress(void *ctx, void *arg)
{
	(void)ctx;
	(void)arg;
	return TR_REDRAW;
}

/* The state is t->study's: no free function (a cancel waits for the job). */
static const job_fns study_fns = { study_compute, study_done, study_progress, study_stop,
                                   NULL };

/* Stop a running study and wait for it. */
static void
study_halt(tui_study *st)
{
	if (st == NULL || st->job == NULL)
		return;
	job *j = st->job;
	job_cancel(j);   /* clears st->job */
	job_wait(j);
	st->ended = 1;
}

static void
study_free_all(tui_study *st)
{
	if (st == NULL)
		return;
	study_halt(st);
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
	return t->study && t->study->job;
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
	if (!studyjob_running(t))
		return 0;
	study_halt(t->study);
	return 1;
}

void
studyjob_fini(tui *t)
{
	study_free_all(t->study);
	t->study = NULL;
}

const char *
studyjob_ready(const tui *t)
{
	return t->study ? NULL : "no study loaded (:study FILE)";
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

/* One case of a folder's shards into its row (study_merge.h). */
static int
folder_row(void *ctx, long i, int status, const shard_rec *r, const char *broken)
{
	tui_study *st = ctx;
	study_row *row = &st->rows[i];

	(void)broken;
	if (status == STUDY_OK)
		for (int m = 0; m < STUDY_VIEW_NMETRICS; m++)
			row->m[m] = st->metric[m] >= 0 ? r->metrics[st->metric[m]] : NAN;
	if (status == STUDY_FAILED)
		row->error = strdup(r->error);
	atomic_store(&row->status, status == STUDY_OK ? SC_OK
	             : status == STUDY_FAILED ? SC_FAILED : SC_MISSING);
	if (status != STUDY_MISSING)
		atomic_fetch_add(&st->finished, 1);
	return 0;
}

/* ':study DIR' on a study folder: its study.cfg, and its cases as the
 * shards hold them (what --collect DIR shows); nothing is run. */
static tui_react
study_open_folder(tui *t, const char *dir)
{
	char path[4096];
	zmp_err e;
	tui_study *st;
	study_shards *sh;

	snprintf(path, sizeof path, "%s/study.cfg", dir);
	if (access(path, F_OK) != 0)
		return tui_message(t, 1, "%s: a folder, but not a study folder (no study.cfg)", dir);
	if ((st = study_prepare(path, &e)) == NULL)
		return tui_message(t, 1, "%s", e.msg);
	if ((sh = study_shards_open(dir, st->s, NULL, &e)) == NULL ||
	    study_shards_merge(sh, folder_row, st, &e) != 0) {
		study_shards_close(sh);
		study_free_all(st);
		return tui_message(t, 1, "%s", e.msg);
	}
	study_shards_close(sh);
	studyjob_cancel(t);
	study_free_all(t->study);
	t->study = st;
	snprintf(st->name, sizeof st->name, "%s", dir);
	st->folder = st->ended = 1;
	long failed = 0, missing = 0;
	for (long i = 0; i < st->n; i++) {
		int s = atomic_load(&st->rows[i].status);
		failed += s == SC_FAILED;
		missing += s == SC_MISSING;
	}
	tui_set_view(t, VIEW_STUDY);
	return tui_message(t, failed + missing > 0, "study folder %s: %ld cases, %ld failed, "
	                   "%ld missing (j/k select, Enter opens a case as the variant)",
	                   dir, st->n, failed, missing);
}

tui_react
studyjob_start(tui *t, const char *path)
{
	zmp_err e;
	tui_study *st;
	struct stat sb;

	if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
		return study_open_folder(t, path);

	if ((st = study_prepare(path, &e)) == NULL)
		return tui_message(t, 1, "%s", e.msg);
	studyjob_cancel(t);
	study_free_all(t->study);
	t->study = st;
	snprintf(st->name, sizeof st->name, "%s", path);
	st->t0 = session_now();
	int nth = t->ses.nthreads > 0 ? t->ses.nthreads : 2;
	if (nth > STUDY_VIEW_THREADS)
		nth = STUDY_VIEW_THREADS;
	if (nth > st->n)
		nth = (int)st->n;
	st->nth = nth;
	if (nth == 0 || job_start(t->runner, &study_fns, st, t, NULL, &st->job) != 0) {
		st->ended = 1;
		return tui_message(t, 1, "%s: cannot start a thread", path);
	}
	tui_set_view(t, VIEW_STUDY);
	return tui_message(t, 0, "study %s: %ld cases running (j/k select, Enter opens "
	                   "a case as the variant, Esc the plots)", path, st->n);
}

/* The summary once all are done. */
static unsigned
study_done(void *ctx, void *arg)
{
	tui *t = ctx;
	tui_study *st = arg;
	long failed = 0;
	st->ended = 1;
	for (long i = 0; i < st->n; i++)
		failed += atomic_load(&st->rows[i].status) == SC_FAILED;
	return tui_message(t, failed > 0, "study %s: %ld cases done, %ld failed, "
	                   "in %.2f s", st->name, st->n, failed, st->seconds);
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
	tui_set_view(t, VIEW_BODE);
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
	if (st == NULL)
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
	default:
		*known = 0;
		return TR_NONE;
	}
}
