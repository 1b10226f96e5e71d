/* ampjob.c - the amplitude views' background work (ampjob.h).
 *
 * Why a job of its own: a family is four or more whole sweeps, and the
 * critical steer some forty full simulations a frequency (doc/physics.md
 * §12) - seconds with saturating tyres.  The pattern is jobs.c's: the UI
 * thread gives the job its own sweeps and configs' values, the job touches
 * nothing the UI owns; job.c runs it, wakes the main loop at each point
 * (progress) and hands the results to take() there.
 */
#include "tui/ampjob.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/analysis.h"
#include "tui/job.h"

typedef struct amp_job {
	int kind;                   /* AMP_VIEW_FAMILY or AMP_VIEW_CRITICAL */
	unsigned gen;               /* the session generation it was made from */
	int nthreads;
	/* family: the baseline's values and steers */
	zmp_vehicle veh;
	zmp_test test;
	char file[1024];
	double amp[ZMP_MAX_AMPLITUDES];
	int namp;
	/* critical: sweeps of both vehicles ([1] NULL without a variant) */
	zmp_sweep *sw[2];
	/* outputs, read when done */
	zmp_vehicle_result *fam;
	zmp_vehicle_result crit[2];
	int have_crit[2];
	int rc;
	zmp_err err;
	atomic_int progress, total;
	job *self;                  /* its job, for the wakes (the job's thread only) */
} amp_job;

typedef struct tui_amp {
	job *job;                   /* running (job.h), or NULL */
	amp_job *aj;                /* its work, valid while JOB is set */
	/* the last results taken, and the generation they are of */
	zmp_vehicle_result *fam;
	int nfam;
	double fam_deg[ZMP_MAX_AMPLITUDES];
	unsigned fam_gen;
	int have_fam;
	zmp_vehicle_result crit[2];
	int have_crit[2];
	unsigned crit_gen;
	int have_critical;
	char error[2][ZMP_ERR_MAX];  /* by kind - 1 */
	unsigned err_gen[2];
} tui_amp;

/* The amplitude view shown, as AMP_VIEW_* (NONE for every other view). */
static int
view_kind(const tui *t)
{
	return t->view == VIEW_FAMILY ? AMP_VIEW_FAMILY
	     : t->view == VIEW_CRITICAL ? AMP_VIEW_CRITICAL : AMP_VIEW_NONE;
}

static void
free_family(zmp_vehicle_result *f, int n)
{
	for (int k = 0; f && k < n; k++)
		results_vehicle_free(&f[k]);
	free(f);
}

static void
job_free(void *p)
{
	amp_job *j = p;
	if (j == NULL)
		return;
	free_family(j->fam, j->namp);
	for (int i = 0; i < 2; i++) {
		sweep_free(j->sw[i]);
		results_vehicle_free(&j->crit[i]);
	}
	free(j);
}

/* ---- the worker side ---------------------------------------------------- */

static void
on_progress(void *ctx, int index, int done, int total)
{
	amp_job *j = ctx;
	(void)index;
	atomic_store(&j->progress, done);
	atomic_store(&j->total, total);
	job_wake(j->self);
}

/* The critical steer of both vehicles, one after the other, the progress
 * counted over both. */
struct crit_progress {
	amp_job *j;
	int before, total;
};

static void
crit_progress(void *ctx, int index, int done, int total)
{
	struct crit_progress *c = ctx;
	(void)total;
	on_progress(c->j, index, c->before + done, c->total);
}

static int
run_critical(amp_job *j)
{
	int n0 = j->sw[0] ? sweep_npoints(j->sw[0]) : 0;
	int n1 = j->sw[1] ? sweep_npoints(j->sw[1]) : 0;
	struct crit_progress cp = { j, 0, n0 + n1 };

	for (int i = 0; i < 2; i++) {
		if (j->sw[i] == NULL)
			continue;
		cp.before = i == 0 ? 0 : n0;
		if (analysis_critical(j->sw[i], j->nthreads, crit_progress, &cp,
		                      job_cancel_flag(j->self), &j->err) != 0)
			return zmp_err_prefix(&j->err, "%s", i == 0 ? "baseline" : "variant");
		if (sweep_snapshot(j->sw[i], &j->crit[i]) != 0)
			return zmp_err_set(&j->err, ZMP_ESYSTEM, "out of memory");
		j->have_crit[i] = 1;
	}
	return 0;
}

static void
job_main(job *self, void *arg)
{
	amp_job *j = arg;

	j->self = self;
	if (j->kind == AMP_VIEW_FAMILY) {
		j->fam = calloc((size_t)j->namp, sizeof *j->fam);
		j->rc = j->fam == NULL ? zmp_err_set(&j->err, ZMP_ESYSTEM, "out of memory")
		      : analysis_family(&j->veh, &j->test, j->file, j->amp, j->namp, j->nthreads,
		                        on_progress, j, job_cancel_flag(self), j->fam, &j->err);
	} else {
		j->rc = run_critical(j);
	}
}

/* ---- the UI side ------------------------------------------------------ */

int
ampjob_init(tui *t)
{
	tui_amp *a = calloc(1, sizeof *a);
	if (a == NULL)
		return -1;
	t->amp = a;
	return 0;
}

void
ampjob_fini(tui *t)
{
	tui_amp *a = t->amp;
	if (a == NULL)
		return;
	job_cancel(a->job);   /* the runner frees its work when it ends */
	free_family(a->fam, a->nfam);
	for (int i = 0; i < 2; i++)
		results_vehicle_free(&a->crit[i]);
	free(a);
	t->amp = NULL;
}

static const double dflt[AMP_DEFAULT_N] = { 1, 2, 4, 8 };   /* deg */

void
ampjob_default_steers(char *buf, size_t len)
{
	size_t n = 0;
	buf[0] = '\0';
	for (int k = 0; k < AMP_DEFAULT_N && n < len; k++)
		n += (size_t)snprintf(buf + n, len - n, "%s%g", k ? " " : "", dflt[k]);
	if (n < len)
		snprintf(buf + n, len - n, " deg");
}

/* The family's steers: the baseline's [test] amplitudes, else 1, 2, 4, 8. */
static int
family_steers(const zmp_test *te, double *amp)
{
	if (te->amplitudes.n > 0) {
		for (int k = 0; k < te->amplitudes.n; k++)
			amp[k] = te->amplitudes.v[k];
		return te->amplitudes.n;
	}
	for (int k = 0; k < AMP_DEFAULT_N; k++)
		amp[k] = dflt[k] * ZMP_DEG;
	return AMP_DEFAULT_N;
}

static amp_job *
make_job(tui *t, int kind, zmp_err *err)
{
	const zmp_config *b = t->ses.c[SES_BASE].cfg;
	amp_job *j = calloc(1, sizeof *j);
	if (j == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	j->kind = kind;
	j->gen = t->ses.gen;
	j->nthreads = t->ses.nthreads;
	atomic_init(&j->progress, 0);
	atomic_init(&j->total, 0);
	if (kind == AMP_VIEW_FAMILY) {
		j->veh = *config_vehicle(b);
		j->test = *config_test(b);
		snprintf(j->file, sizeof j->file, "%s", config_path(b));
		j->namp = family_steers(&j->test, j->amp);
		atomic_store(&j->total, j->namp * j->test.points);
		return j;
	}
	for (int i = 0; i < 2; i++) {
		const ses_curve *c = &t->ses.c[i];
		if (c->cfg == NULL || !c->have_res)
			continue;
		j->sw[i] = sweep_new(config_vehicle(c->cfg), config_test(c->cfg),
		                     config_path(c->cfg), err);
		if (j->sw[i] == NULL) {
			zmp_err_prefix(err, "%s", i == 0 ? "baseline" : "variant");
			job_free(j);
			return NULL;
		}
		atomic_fetch_add(&j->total, sweep_npoints(j->sw[i]));
	}
	return j;
}

/* A finished job's results become the shown ones (job.c drops a
 * cancelled or outdated job's: they leave nothing). */
static void
take(tui *t, amp_job *j)
{
	tui_amp *a = t->amp;
	int k = j->kind - 1;
	if (j->gen != t->ses.gen)
		return;
	if (j->rc != 0) {
		if (j->err.cls == ZMP_ECANCEL)
			return;
		snprintf(a->error[k], sizeof a->error[k], "%s", j->err.msg);
		a->err_gen[k] = j->gen;
		return;
	}
	a->error[k][0] = '\0';
	if (j->kind == AMP_VIEW_FAMILY) {
		free_family(a->fam, a->nfam);
		a->fam = j->fam;
		a->nfam = j->namp;
		for (int i = 0; i < j->namp; i++)
			a->fam_deg[i] = j->amp[i] / ZMP_DEG;
		j->fam = NULL;   /* moved */
		a->fam_gen = j->gen;
		a->have_fam = 1;
		session_log(&t->ses, "family of %d amplitudes", a->nfam);
		return;
	}
	for (int i = 0; i < 2; i++) {
		results_vehicle_free(&a->crit[i]);
		a->crit[i] = j->crit[i];
		a->have_crit[i] = j->have_crit[i];
		memset(&j->crit[i], 0, sizeof j->crit[i]);
	}
	a->crit_gen = j->gen;
	a->have_critical = 1;
	session_log(&t->ses, "critical steer");
}

static unsigned
job_done(void *ctx, void *arg)
{
	take(ctx, arg);
	return TR_REDRAW;
}

static unsigned
job_progress(void *ctx, void *arg)
{
	(void)ctx;
	(void)arg;
	return TR_REDRAW;   /* the view's progress */
}

static const job_fns amp_fns = { job_main, job_done, job_progress, NULL, job_free };

/* Does the view need a job for the current parameters? */
static int
wanted(const tui *t)
{
	const tui_amp *a = t->amp;
	int k = view_kind(t);
	if (k == AMP_VIEW_NONE || !t->ses.c[SES_BASE].have_res)
		return 0;
	if (a->error[k - 1][0] && a->err_gen[k - 1] == t->ses.gen)
		return 0;   /* it failed for these parameters: an edit retries */
	if (k == AMP_VIEW_FAMILY)
		return !a->have_fam || a->fam_gen != t->ses.gen;
	return !a->have_critical || a->crit_gen != t->ses.gen;
}

tui_react
ampjob_poll(tui *t)
{
	tui_amp *a = t->amp;
	tui_react r = TR_NONE;
	if (a == NULL)
		return TR_NONE;
	/* an edit since the job was made: it computes the old parameters */
	if (a->job && (a->aj->gen != t->ses.gen || a->aj->kind != view_kind(t))) {
		session_log(&t->ses, "%s job cancelled at %d of %d points: %s",
		            a->aj->kind == AMP_VIEW_FAMILY ? "family" : "critical-steer",
		            atomic_load(&a->aj->progress), atomic_load(&a->aj->total),
		            a->aj->gen != t->ses.gen ? "the parameters changed" : "the view changed");
		job_cancel(a->job);   /* a->job cleared: the runner frees it when it ends */
	}
	if (a->job == NULL && wanted(t)) {
		zmp_err e;
		int kind = view_kind(t);
		amp_job *j = make_job(t, kind, &e);
		if (j && job_start(t->runner, &amp_fns, j, t, &t->ses.gen, &a->job) != 0)
			zmp_err_set(&e, ZMP_ESYSTEM, "cannot start a thread: %s", strerror(errno));
		if (a->job == NULL) {
			job_free(j);
			int k = kind - 1;
			snprintf(a->error[k], sizeof a->error[k], "%s", e.msg);
			a->err_gen[k] = t->ses.gen;
		} else {
			a->aj = j;
		}
		r = TR_REDRAW;
	}
	return r;
}

void
ampjob_status(const tui *t, int kind, amp_status *st)
{
	const tui_amp *a = t->amp;
	memset(st, 0, sizeof *st);
	if (a == NULL)
		return;
	if (a->job && a->aj->kind == kind && a->aj->gen == t->ses.gen) {
		st->running = 1;
		st->done = atomic_load(&a->aj->progress);
		st->total = atomic_load(&a->aj->total);
	}
	st->current = kind == AMP_VIEW_FAMILY ? a->have_fam && a->fam_gen == t->ses.gen
	            : a->have_critical && a->crit_gen == t->ses.gen;
	if (kind > 0 && a->err_gen[kind - 1] == t->ses.gen)
		snprintf(st->error, sizeof st->error, "%s", a->error[kind - 1]);
}

const zmp_vehicle_result *
ampjob_family(const tui *t, int *n, const double **amp_deg)
{
	const tui_amp *a = t->amp;
	if (a == NULL || !a->have_fam) {
		*n = 0;
		return NULL;
	}
	*n = a->nfam;
	*amp_deg = a->fam_deg;
	return a->fam;
}

const zmp_vehicle_result *
ampjob_critical(const tui *t, int i)
{
	const tui_amp *a = t->amp;
	if (a == NULL || !a->have_critical || i < 0 || i > 1 || !a->have_crit[i])
		return NULL;
	return &a->crit[i];
}

/* Copy the critical steer of CRIT into DST's points (same grid: the same
 * parameters swept). */
static void
merge_critical(zmp_vehicle_result *dst, const zmp_vehicle_result *crit)
{
	if (crit->npoints != dst->npoints)
		return;
	for (int i = 0; i < dst->npoints; i++) {
		zmp_point *p = &dst->points[i];
		const zmp_point *q = &crit->points[i];
		p->crit_zmp_deg = q->crit_zmp_deg;
		p->crit_load_deg = q->crit_load_deg;
		p->crit_zmp_spin_deg = q->crit_zmp_spin_deg;
		p->crit_load_spin_deg = q->crit_load_spin_deg;
		p->crit_zmp_lo_deg = q->crit_zmp_lo_deg;
		p->crit_load_lo_deg = q->crit_load_lo_deg;
		p->crit_spin_deg = q->crit_spin_deg;
	}
	dst->has_critical = 1;
}

int
ampjob_export_add(const tui *t, zmp_results *r)
{
	const tui_amp *a = t->amp;
	if (a == NULL)
		return 0;
	if (a->have_critical && a->crit_gen == t->ses.gen) {
		if (a->have_crit[SES_BASE])
			merge_critical(&r->baseline, &a->crit[SES_BASE]);
		if (r->has_variant && a->have_crit[SES_VAR])
			merge_critical(&r->variant, &a->crit[SES_VAR]);
	}
	if (a->have_fam && a->fam_gen == t->ses.gen && a->nfam > 0 && r->family == NULL) {
		r->family = calloc((size_t)a->nfam, sizeof *r->family);
		if (r->family == NULL)
			return -1;
		r->nfamily = a->nfam;
		for (int k = 0; k < a->nfam; k++)
			if (results_vehicle_copy(&r->family[k], &a->fam[k]) != 0)
				return -1;   /* results_free() frees what was copied */
	}
	return 0;
}
