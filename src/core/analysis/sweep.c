#include "core/analysis/sweep.h"

#include <complex.h>
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/response/exact.h"
#include "core/response/fra.h"
#include "core/model/model.h"
#include "core/model/vehicle.h"
#include "core/model/zmp.h"
#include "core/analysis/standards.h"
#include "core/analysis/sweep_int.h"

void
zmp_core_init(void)
{
	gsl_set_error_handler_off();
}

int
zmp_ncpus(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);

	return n >= 1 ? (int)n : 1;
}

/* ISO 4138's quantities and the static rollover thresholds into the
 * metrics, once: results_finish() leaves them as they are (doc/physics.md
 * §18.1-§18.2). */
static int
sweep_steady(zmp_sweep *s, zmp_err *err)
{
	zmp_steady st;
	zmp_metrics *m = &s->res.metrics;

	if (standards_steady(&s->model, &s->body, s->res.test.steer_limit, &st, err) != 0)
		return -1;
	m->understeer_gradient_deg_per_g = st.understeer_deg_per_g;
	m->roll_gradient_deg_per_g = st.roll_deg_per_g;
	m->sideslip_gradient_deg_per_g = st.sideslip_deg_per_g;
	m->yaw_rate_gain_1_s = st.yaw_rate_gain_1_s;
	m->characteristic_speed_m_s = st.characteristic_speed_m_s;
	m->critical_speed_m_s = st.critical_speed_m_s;
	m->srt_g = st.srt_g;
	m->srt_load_g = st.srt_load_g;
	s->res.slides_g = st.slides_g;
	return 0;
}

zmp_sweep *
sweep_new(const zmp_vehicle *v, const zmp_test *t, const char *file, zmp_err *err)
{
	zmp_sweep *s;
	zmp_derived d;
	zmp_kin kin;
	double dx[ZMP_MAX_STATE], share[ZMP_MAX_STATE];
	int n;

	zmp_core_init();
	if (vehicle_derive(v, &d, err) != 0)
		return NULL;
	if (t->points < 2 || !(t->f_min > 0) || !(t->f_max > t->f_min) ||
	    !(t->tolerance > 0) || t->cycles < 1 || t->settle < 0 ||
	    !(t->steer_amplitude > 0)) {
		zmp_err_set(err, ZMP_EINPUT, "test: invalid test conditions");
		return NULL;
	}
	s = calloc(1, sizeof *s);
	if (s == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	pthread_mutex_init(&s->lock, NULL);
	s->notify_fd = -1;
	s->fail_index = -1;
	snprintf(s->res.name, sizeof s->res.name, "%s", v->name);
	snprintf(s->res.file, sizeof s->res.file, "%s", file ? file : "");
	s->res.test = *t;
	s->res.derived = d;
	{
		const zmp_model_ops *ops = model_find(zmp_model_words[t->model == ZMP_MODEL_YAWROLL_MF]);
		snprintf(s->res.model, sizeof s->res.model, "%s", ops->name);
		if (model_init(&s->model, ops, &d, t, err) != 0)
			goto fail;
	}
	model_static_loads(&s->model, s->fz0);
	zmp_body_from_derived(&s->body, &d);
	zmp_eq3_gradient(&s->body, s->grad);
	s->res.delta_trim = s->model.delta_trim;
	n = model_eigen(&s->model, s->res.eig_re, s->res.eig_im, share, err);
	if (n < 0)
		goto fail;
	s->res.neig = n;
	if (sweep_check_modes(s, share, err) != 0)
		goto fail;
	if (sweep_steady(s, err) != 0)
		goto fail;
	sweep_choose_propagation(s);

	/* the static ZMP offset at the trim (zero on a flat road) */
	if (s->model.ops->rhs(&s->model, s->model.x_trim, s->model.delta_trim, dx, &kin,
	                      err) != 0 ||
	    zmp_eq3_checked(&s->body, &kin, &s->res.y0, err) != 0) {
		zmp_err_prefix(err, "trim");
		goto fail;
	}

	if (sweep_build_grid(s) != 0 || sweep_preview(s, err) != 0)
		goto fail;
	if (t->excitation == ZMP_EXC_CHIRP ? sweep_chirp_setup(s, err) != 0
	                                    : sweep_check_work(s, err) != 0)
		goto fail;
	results_finish(&s->res);
	/* the preview's peak and notch between the grid points (§4.10) */
	if (sweep_refine(s, NULL, err) != 0)
		goto fail;
	return s;
fail:
	sweep_free(s);
	return NULL;
}

void
sweep_set_progress(zmp_sweep *s, zmp_progress_fn fn, void *ctx)
{
	s->progress = fn;
	s->progress_ctx = ctx;
}

void
sweep_set_notify_fd(zmp_sweep *s, int fd)
{
	s->notify_fd = fd;
}


static int
vehicle_eval(void *ctx, double t, const double *x, double u, double *dxdt,
             double *y, zmp_err *err)
{
	const struct eval_ctx *c = ctx;
	zmp_kin kin;
	int i;

	if (c->m->ops->rhs(c->m, x, u, dxdt, y ? &kin : NULL, err) != 0)
		return zmp_err_prefix(err, "t = %.6g s", t);
	if (y == NULL)
		return 0;
	if (zmp_eq3_checked(c->body, &kin, &y[OUT_ZMP], err) != 0)
		return -1;
	y[OUT_COP] = model_y_cop(c->m, &kin);
	y[NCORR + W_ZMP_LEFT] = y[OUT_ZMP] / (c->body->T / 2);
	y[NCORR + W_ZMP_RIGHT] = -y[OUT_ZMP] / (c->body->T / 2);
	for (i = 0; i < ZMP_NWHEELS; i++)
		y[NCORR + W_WHEEL + i] = 1 - kin.Fz[i] / c->fz0[i];
	/* spinning is watched for models that are not linear only
	 * (doc/physics.md §11): no atan per evaluation for the others */
	y[NCORR + W_SPIN] = c->m->ops->linear ? 0 : fabs(atan(x[0] / c->m->U)) / c->spin;
	return 0;
}

/* The vehicle as an FRA system, and the test's FRA options: shared by the
 * sweep's points and the traces so both simulate exactly the same thing. */
void
sweep_fra_setup(const zmp_sweep *s, struct eval_ctx *ec, double f, const double *xscale,
          double yscale, double copscale, zmp_fra_system *sys, zmp_fra_opts *o)
{
	const zmp_test *t = &s->res.test;

	ec->m = &s->model;
	ec->body = &s->body;
	ec->fz0 = s->fz0;
	ec->spin = t->spin_sideslip > 0 ? t->spin_sideslip : 30 * M_PI / 180;
	memset(sys, 0, sizeof *sys);
	sys->ncorr = NCORR;
	sys->y_scale_more[OUT_COP] = copscale;
	sys->nwatch = NWATCH;
	sys->n = s->model.n;
	sys->x0 = s->model.x_trim;
	sys->scale = xscale;
	sys->y_scale = yscale;
	sys->u0 = s->model.delta_trim;
	sys->u_amp = t->steer_amplitude;
	sys->eval = vehicle_eval;
	sys->ctx = ec;
	memset(o, 0, sizeof *o);
	o->tolerance = t->tolerance;
	o->settle = t->settle;
	o->cycles = t->cycles;
	o->settle_time = s->settle_time;
	o->decay_rate = s->decay_rate;
	o->max_steps = sweep_point_step_limit(s, f);
	/* a spun run stops there (doc/physics.md §11); a linear model has no
	 * saturation to spin from, and keeps the results it always had */
	o->stop_watch = s->model.ops->linear ? 0 : 1u << W_SPIN;
	/* eq. 3's |tan(phi_r - phi_t)|: phi_r - phi_t is the suspension roll */
	sys->has_kink = 1;
	sys->kink_state = s->model.phi_index;
	sys->kink_level = 0;
}

/* One point or trace by the chosen propagation. */
int
sweep_fra_any(const zmp_sweep *s, zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
        const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err)
{
	if (s->exact)
		return fra_run_exact(ws, s->exact, sys, f, o, out, err);
	return fra_run(ws, sys, f, o, out, err);
}

/* The first wheel lift the watch saw (doc/physics.md §10): which
 * criterion, when, which wheel or side. */
static void
point_lift(const zmp_fra_result *fr, zmp_lift_by *by, double *t, int *wheel)
{
	int k;

	*by = ZMP_LIFT_NONE;
	*t = -1;
	*wheel = -1;
	for (k = 0; k < W_SPIN; k++) {
		double tk = fr->watch_t[k];
		if (tk < 0 || (*t >= 0 && tk >= *t))
			continue;
		*t = tk;
		if (k == W_ZMP_LEFT || k == W_ZMP_RIGHT) {
			/* the ZMP at the left wheels unloads the right ones */
			*by = ZMP_LIFT_ZMP;
			*wheel = k == W_ZMP_LEFT ? ZMP_LIFT_SIDE_RIGHT : ZMP_LIFT_SIDE_LEFT;
		} else {
			*by = ZMP_LIFT_LOAD;
			*wheel = k - W_WHEEL;
		}
	}
}

/* The first lift by each criterion on its own (-1: none). */
static void
point_lift_each(const zmp_fra_result *fr, double *t_zmp, double *t_load)
{
	int k;

	*t_zmp = *t_load = -1;
	for (k = 0; k < W_SPIN; k++) {
		double *t = k < W_WHEEL ? t_zmp : t_load;
		if (fr->watch_t[k] >= 0 && (*t < 0 || fr->watch_t[k] < *t))
			*t = fr->watch_t[k];
	}
}

/* The one definition of a run (doc/physics.md §11, §12): from the trim at
 * F with SYS and O as sweep_fra_setup made them, and for a model that is
 * not linear, while the run neither stopped (a spin, or O's own stops)
 * nor settled, again from the trim with twice the settle time (whole
 * periods) until it settles or the settle time would pass SETTLE_LIMIT_S.
 * Sweep points, lift probes and traces all run this, so they agree on the
 * window and on every lift and spin.  RESTART (may be NULL) is called with
 * RCTX before each run after the first (a trace drops its samples). */
int
sweep_run_extended(const zmp_sweep *s, zmp_fra_ws *ws, const zmp_fra_system *sys,
                   double f, zmp_fra_opts *o, void (*restart)(void *), void *rctx,
                   zmp_fra_result *fr, zmp_err *err)
{
	for (;;) {
		double next;
		if (sweep_fra_any(s, ws, sys, f, o, fr, err) != 0)
			return -1;
		if (fr->stopped || fr->residual <= SETTLED_RESIDUAL || s->model.ops->linear)
			return 0;
		next = 2 * fmax(fr->t_start, o->settle_time);
		if (next > SETTLE_LIMIT_S)
			return 0;
		o->settle_time = next;
		o->decay_rate = 0;      /* the decay estimate is the linearisation's */
		o->max_steps = o->max_steps * 2;
		/* the same run with a later window: it may start where the
		 * last one saved its state (fra.h, zmp_fra_opts.extend) */
		o->extend = 1;
		if (restart)
			restart(rctx);
	}
}

/* One run at F; a model that is not linear gets more whole periods of
 * settling until its response is periodic (doc/physics.md §11). */
int
sweep_fra_settled(zmp_sweep *s, zmp_fra_ws *ws, double f, const double *xscale,
                  double yscale, double copscale, zmp_fra_result *fr, zmp_err *err)
{
	struct eval_ctx ec;
	zmp_fra_system sys;
	zmp_fra_opts o;

	sweep_fra_setup(s, &ec, f, xscale, yscale, copscale, &sys, &o);
	o.cancel = &s->cancel;
	return sweep_run_extended(s, ws, &sys, f, &o, NULL, NULL, fr, err);
}

static void
run_point(zmp_sweep *s, zmp_fra_ws *ws, int i)
{
	zmp_fra_result fr;
	zmp_err err;
	double f = s->res.points[i].freq_hz;
	int rc;
	char one = 1;

	zmp_err_clear(&err);
	rc = sweep_fra_settled(s, ws, f, s->xscale[i], s->yscale[i], s->copscale[i], &fr, &err);
	if (rc == 0 && fr.stopped) {
		/* spun: the preview's numbers stand, flagged and left out */
		fr.re = s->res.points[i].lin_re;
		fr.im = s->res.points[i].lin_im;
		fr.yre[OUT_COP] = s->res.points[i].lin_cop_re;
		fr.yim[OUT_COP] = s->res.points[i].lin_cop_im;
	}
	if (rc == 0 && (!isfinite(fr.re) || !isfinite(fr.im) || !isfinite(fr.peak)
	                || (fr.re == 0 && fr.im == 0))) {
		/* never a NaN or a log of zero in a plot or a file */
		zmp_err_set(&err, ZMP_ECOMPUTE, "the correlated response is %s",
		            fr.re == 0 && fr.im == 0 ? "zero" : "not finite");
		rc = -1;
	}
	pthread_mutex_lock(&s->lock);
	if (rc == 0) {
		zmp_point *p = &s->res.points[i];
		p->re = fr.re;
		p->im = fr.im;
		p->peak_margin = 2 * fr.peak / s->res.derived.T;
		p->steps = fr.steps;
		p->evals = fr.evals;
		p->cop_re = fr.yre[OUT_COP];
		p->cop_im = fr.yim[OUT_COP];
		p->peak_ltr = 2 * fr.ypeak[OUT_COP] / s->res.derived.T;
		point_lift(&fr, &p->lift_by, &p->lift_time_s, &p->lift_wheel);
		point_lift_each(&fr, &p->lift_zmp_s, &p->lift_load_s);
		p->spun = fr.stopped;
		p->spin_time_s = fr.stopped ? fr.watch_t[W_SPIN] : -1;
		p->settle_residual = isfinite(fr.residual) ? fr.residual : 1e300;
		p->settled = !fr.stopped && fr.residual <= SETTLED_RESIDUAL;
		p->state = ZMP_PT_SIMULATED;
	} else if (err.cls != ZMP_ECANCEL) {
		s->res.points[i].state = ZMP_PT_FAILED;
		if (s->fail_index < 0 || i < s->fail_index) {
			s->fail_index = i;
			s->fail_cls = err.cls;
			if (snprintf(s->fail_msg, sizeof s->fail_msg, "f = %.6g Hz: %s", f,
			             err.msg) >= (int)sizeof s->fail_msg)
				s->fail_msg[sizeof s->fail_msg - 1] = '\0'; /* cut, not overrun */
		}
	}
	pthread_mutex_unlock(&s->lock);
	if (rc != 0 && err.cls == ZMP_ECANCEL)
		return;
	{
		int done = atomic_fetch_add(&s->ndone, 1) + 1;
		if (s->progress)
			s->progress(s->progress_ctx, i, done, s->res.npoints);
		if (s->notify_fd >= 0) {
			ssize_t wr;
			do
				wr = write(s->notify_fd, &one, 1);
			while (wr < 0 && errno == EINTR);
			(void)wr; /* a full pipe already says "something finished" */
		}
	}
}

/* N workers have stopped; the last one, when every point was simulated,
 * locates the peak and the notch between the grid points
 * (doc/physics.md §4.10), and only then is the run complete
 * (sweep_running). */
static void
workers_done(zmp_sweep *s, int n)
{
	zmp_err e;

	if (atomic_fetch_sub(&s->active, n) != n)
		return;
	if (!atomic_load(&s->cancel) && s->fail_index < 0 &&
	    atomic_load(&s->ndone) == s->res.npoints)
		(void)sweep_refine_threads(s, NULL, s->refine_threads, &e);   /* none made: null */
	atomic_store(&s->complete, 1);
}

static void *
worker(void *arg)
{
	zmp_sweep *s = arg;
	zmp_fra_ws *ws;
	int k;

	if (s->res.test.excitation == ZMP_EXC_CHIRP) {
		sweep_chirp_run(s);   /* one simulation for the whole band */
		return NULL;
	}
	ws = fra_ws_new_outputs(s->model.n, NCORR);
	if (ws == NULL) {
		pthread_mutex_lock(&s->lock);
		if (s->fail_index != 0) {   /* reported as the lowest failure */
			s->fail_index = 0;
			s->fail_cls = ZMP_ESYSTEM;
			snprintf(s->fail_msg, sizeof s->fail_msg, "out of memory");
		}
		pthread_mutex_unlock(&s->lock);
		return NULL;
	}
	while (!atomic_load(&s->cancel) &&
	       (k = atomic_fetch_add(&s->next, 1)) < s->res.npoints)
		run_point(s, ws, s->order[k]);
	fra_ws_free(ws);
	return NULL;
}

static void *
worker_thread(void *arg)
{
	worker(arg);
	workers_done(arg, 1);
	return NULL;
}

/* NTHREADS as asked (<= 0: one per processor), no more than there are
 * points, nor, for the closed form, than its work pays for. */
static int
thread_count(const zmp_sweep *s, int nthreads)
{
	if (s->res.test.excitation == ZMP_EXC_CHIRP)
		return 1;
	if (nthreads <= 0)
		nthreads = zmp_ncpus();
	if (nthreads > s->res.npoints)
		nthreads = s->res.npoints;
	if (s->exact) {
		double evals = (double)s->res.npoints * s->res.test.cycles * EXACT_EVALS_PER_CYCLE;
		int worth = (int)(evals / EXACT_EVALS_PER_THREAD) + 1;
		if (nthreads > worth)
			nthreads = worth;
	}
	return nthreads > 0 ? nthreads : 1;
}

int
sweep_start(zmp_sweep *s, int nthreads, zmp_err *err)
{
	int i;

	if (s->running)
		return zmp_err_set(err, ZMP_ESYSTEM, "sweep already running");
	nthreads = thread_count(s, nthreads);
	s->threads = calloc(nthreads, sizeof *s->threads);
	if (s->threads == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	atomic_store(&s->cancel, 0);
	atomic_store(&s->complete, 0);
	atomic_store(&s->active, nthreads);
	s->refine_threads = nthreads;
	for (i = 0; i < nthreads; i++)
		if (pthread_create(&s->threads[i], NULL, worker_thread, s) != 0)
			break;
	s->nthreads = i;
	s->running = 1;
	if (i == 0) {
		/* no thread could be made: still do the work, here */
		worker(s);
	}
	if (i < nthreads)
		workers_done(s, nthreads - i);
	return 0;
}

void
sweep_cancel(zmp_sweep *s)
{
	atomic_store(&s->cancel, 1);
}

int
sweep_wait(zmp_sweep *s, zmp_err *err)
{
	int i;

	if (!s->running)
		return zmp_err_set(err, ZMP_ESYSTEM, "sweep not started");
	for (i = 0; i < s->nthreads; i++)
		pthread_join(s->threads[i], NULL);
	free(s->threads);
	s->threads = NULL;
	s->nthreads = 0;
	s->running = 0;
	if (s->fail_index >= 0)
		return zmp_err_set(err, s->fail_cls, "%s", s->fail_msg);
	if (atomic_load(&s->cancel) || atomic_load(&s->ndone) < s->res.npoints)
		return zmp_err_set(err, ZMP_ECANCEL, "cancelled");
	return 0;
}

int
sweep_run(zmp_sweep *s, int nthreads, zmp_err *err)
{
	nthreads = thread_count(s, nthreads);
	if (nthreads == 1) {
		/* no thread for a serial run: the benchmark's baseline */
		s->running = 1;
		s->nthreads = 0;
		atomic_store(&s->complete, 0);
		atomic_store(&s->active, 1);
		s->refine_threads = 1;
		worker(s);
		workers_done(s, 1);
		return sweep_wait(s, err);
	}
	if (sweep_start(s, nthreads, err) != 0)
		return -1;
	return sweep_wait(s, err);
}

int
sweep_npoints(const zmp_sweep *s)
{
	return s->res.npoints;
}

int
sweep_ndone(zmp_sweep *s)
{
	return atomic_load(&s->ndone);
}

int
sweep_running(zmp_sweep *s)
{
	return s->running && !atomic_load(&s->complete) && !atomic_load(&s->cancel);
}

int
sweep_snapshot(zmp_sweep *s, zmp_vehicle_result *out)
{
	int rc;

	pthread_mutex_lock(&s->lock);
	rc = results_vehicle_copy(out, &s->res);
	if (rc == 0 && s->fail_index >= 0)
		snprintf(out->error, sizeof out->error, "%s", s->fail_msg);
	pthread_mutex_unlock(&s->lock);
	if (rc == 0)
		results_finish(out);
	return rc;
}

void
sweep_free(zmp_sweep *s)
{
	if (s == NULL)
		return;
	if (s->running) {
		sweep_cancel(s);
		sweep_wait(s, NULL);
	}
	pthread_mutex_destroy(&s->lock);
	exact_free(s->exact);
	results_vehicle_free(&s->res);
	free(s->xscale);
	free(s->yscale);
	free(s->copscale);
	free(s->order);
	free(s);
}
