#include "core/response/fra.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/response/fra_int.h"

/* What the GSL right-hand side needs; lives on fra_run's stack. */
struct fra_ctx {
	const zmp_fra_system *sys;
	int ncorr, nout;        /* correlated outputs; all outputs */
	double w;
	double inv_scale[ZMP_FRA_MAX_STATE];
	/* 1 / (y_scale T_N / 2) per correlated output: correlation states ~ 1 */
	double inv_yc[ZMP_FRA_MAX_OUT];
	int correlating;
	int capture;            /* hand the next evaluation's y over (fra_correlate) */
	double y_captured[ZMP_FRA_MAX_OUT];
	/* the last evaluation of the outputs (while correlating or watching) */
	double t_last, y_last[ZMP_FRA_MAX_OUT];
	int failed;
	long evals;
	zmp_err *err;
	double *x, *dx;
};

zmp_fra_ws *
fra_ws_new(int n)
{
	return fra_ws_new_outputs(n, 1);
}

zmp_fra_ws *
fra_ws_new_outputs(int n, int ncorr)
{
	zmp_fra_ws *ws;
	int dim = n + 2 * ncorr;

	if (n < 1 || n > ZMP_FRA_MAX_STATE || ncorr < 1 || ncorr > ZMP_FRA_MAX_OUT)
		return NULL;
	ws = calloc(1, sizeof *ws);
	if (ws == NULL)
		return NULL;
	ws->n = n;
	ws->ncorr = ncorr;
	ws->dim = dim;
	/* the integrator's parts come with its first run (fra_ws_integrator) */
	ws->z = calloc(10 * (size_t)dim, sizeof(double));
	ws->mn = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
	if (!ws->z || !ws->mn) {
		fra_ws_free(ws);
		return NULL;
	}
	ws->zprev = ws->z + dim;
	ws->zprev2 = ws->zprev + dim;
	ws->zcur = ws->zprev2 + dim;
	ws->ztmp = ws->zcur + dim;
	ws->zerr = ws->ztmp + dim;
	ws->x = ws->zerr + dim;
	ws->dx = ws->x + dim;
	ws->wz1 = ws->dx + dim;
	ws->wz2 = ws->wz1 + dim;
	return ws;
}

/* The stepper, its twin for the peak and the controller, made on the
 * integrator's first run: the closed-form path (fra_exact.c) never uses
 * them, and a batch run by it need not page in GSL's stepper code
 * (doc/benchmarks.md §1).  0, or -1 out of memory (kept for the next call). */
static int
fra_ws_integrator(zmp_fra_ws *ws)
{
	if (ws->evo != NULL)
		return 0;
	/* rk8pd: at 1e-8 and a smooth periodic solution, the 8th order pays
	 * for its 13 stages (see tests/bench.sh for the comparison). */
	if (ws->step == NULL)
		ws->step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, ws->dim);
	if (ws->step2 == NULL)
		ws->step2 = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, ws->dim);
	if (ws->ctl == NULL)
		ws->ctl = gsl_odeiv2_control_y_new(1e-8, 1e-8);
	if (ws->step && ws->step2 && ws->ctl)
		ws->evo = gsl_odeiv2_evolve_alloc(ws->dim);
	return ws->evo != NULL ? 0 : -1;
}

void
fra_ws_free(zmp_fra_ws *ws)
{
	if (ws == NULL)
		return;
	if (ws->step)
		gsl_odeiv2_step_free(ws->step);
	if (ws->step2)
		gsl_odeiv2_step_free(ws->step2);
	if (ws->ctl)
		gsl_odeiv2_control_free(ws->ctl);
	if (ws->evo)
		gsl_odeiv2_evolve_free(ws->evo);
	if (ws->mn)
		gsl_min_fminimizer_free(ws->mn);
	free(ws->kt);
	free(ws->ck);
	free(ws->z);
	free(ws);
}

static int
fra_func(double t, const double z[], double dz[], void *params)
{
	struct fra_ctx *c = params;
	const zmp_fra_system *s = c->sys;
	/* The outputs are needed at every evaluation only for the integrands;
	 * while settling the watch takes them at step ends (fra_step_outputs),
	 * one evaluation a step instead of thirteen. */
	int i, n = s->n, want = c->correlating;
	double sn, cs, y[ZMP_FRA_MAX_OUT] = { 0 };

	sincos(c->w * t, &sn, &cs);
	for (i = 0; i < n; i++)
		c->x[i] = s->x0[i] + s->scale[i] * z[i];
	c->evals++;
	if (s->eval(s->ctx, t, c->x, s->u0 + s->u_amp * sn, c->dx,
	            want ? y : NULL, c->err) != 0) {
		c->failed = 1;
		return GSL_EBADFUNC;
	}
	for (i = 0; i < n; i++)
		dz[i] = c->dx[i] * c->inv_scale[i];
	if (want) {
		c->t_last = t;
		memcpy(c->y_last, y, c->nout * sizeof(double));
	}
	if (c->correlating) {
		if (c->capture) {
			memcpy(c->y_captured, y, c->nout * sizeof(double));
			c->capture = 0;
		}
		for (i = 0; i < c->ncorr; i++) {
			dz[n + 2 * i] = y[i] * sn * c->inv_yc[i];
			dz[n + 2 * i + 1] = y[i] * cs * c->inv_yc[i];
		}
	} else {
		for (i = 0; i < 2 * c->ncorr; i++)
			dz[n + i] = 0;
	}
	return GSL_SUCCESS;
}

/* The outputs at (t, z), outside the integration (for the peak search). */
static int
fra_output(struct fra_ctx *c, double t, const double *z, double *y)
{
	const zmp_fra_system *s = c->sys;
	int i;

	for (i = 0; i < s->n; i++)
		c->x[i] = s->x0[i] + s->scale[i] * z[i];
	c->evals++;
	return s->eval(s->ctx, t, c->x, s->u0 + s->u_amp * sin(c->w * t), c->dx, y,
	               c->err);
}

/* Hand the caller the unscaled state at T. */
static void
fra_sample(struct fra_ctx *c, const zmp_fra_opts *o, double t, const double *z)
{
	const zmp_fra_system *s = c->sys;
	double x[ZMP_FRA_MAX_STATE];
	int i;

	for (i = 0; i < s->n; i++)
		x[i] = s->x0[i] + s->scale[i] * z[i];
	o->sample(o->sample_ctx, t, x, s->u0 + s->u_amp * sin(c->w * t));
}

int
fra_stop_now(const zmp_fra_opts *o, const double *first, int nwatch)
{
	int k, g, groups = 0;

	for (k = 0; k < nwatch; k++)
		if ((o->stop_watch >> k & 1u) && first[k] >= 0)
			return 1;
	for (g = 0; g < ZMP_FRA_STOP_ALL; g++) {
		int hit = 0;
		if (o->stop_all[g] == 0)
			continue;
		for (k = 0; k < nwatch && !hit; k++)
			hit = (o->stop_all[g] >> k & 1u) && first[k] >= 0;
		if (!hit)
			return 0;
		groups++;
	}
	return groups > 0;
}

double
fra_settle_start(double f, int settle, double settle_time)
{
	double T = 1 / f, t = settle * T;

	if (settle_time > t)
		t = settle_time;
	/* Whole periods, so the window starts where the input starts a cycle. */
	return ceil(t / T - 1e-9) * T;
}

/* One run's moving parts, so its phases can be named steps. */
struct fra_run {
	zmp_fra_ws *ws;
	const zmp_fra_system *sys;
	const zmp_fra_opts *o;
	struct fra_ctx c;
	gsl_odeiv2_system gs;
	double T, t, h, t_start, t_end;
	long steps, max_steps;
	long nsample;          /* trace samples taken */
	double ts_next;        /* next trace sample time */
	double ts[3], ys[3];   /* the last three samples of |y| */
	int nsamp;
	double peak;
	double ypeak[ZMP_FRA_MAX_OUT];
	/* The other correlated outputs' peaks (k >= 1: y_cop's, peak_ltr):
	 * their last three samples at the same times, and the sampled local
	 * maximum with the largest sample, refined once at the window's end
	 * (fra_refine_more) as the closed-form path does (fra_exact.c) */
	double yk[ZMP_FRA_MAX_OUT][3];
	struct fra_cand {
		int have;
		double best, tb, tv;
		double zb[ZMP_FRA_MAX_STATE + 2 * ZMP_FRA_MAX_OUT];
	} cand[ZMP_FRA_MAX_OUT];
	/* the watch: the last three step ends and their watched values */
	fra_window win;         /* the watch's last three step ends */
	double watch_t[ZMP_FRA_MAX_OUT], watch_max[ZMP_FRA_MAX_OUT];
	int stopped;
	double t_per;          /* t_end - 1/f, for the residual */
	double residual;
	zmp_err *err;
	int saved;             /* this run's state is in ws->ck */
};

/* A run's state on its way through the settling (zmp_fra_opts.extend):
 * the run's moving parts, the workspace's arrays that carry over from step
 * to step (the state, the watch's last two states) and the evolver's
 * (GSL's public struct: it hands a step's final derivative to the next as
 * its first, and counts its steps).  rk8pd's stages are scratch and the
 * controller holds its tolerances only. */
struct fra_ckpt {
	int valid;
	double w;              /* the run's angular frequency */
	struct fra_run r;
	double z[3][ZMP_FRA_MAX_STATE + 2 * ZMP_FRA_MAX_OUT];
	double evo[4][ZMP_FRA_MAX_STATE + 2 * ZMP_FRA_MAX_OUT];
	double last_step;
	unsigned long count, failed_steps;
};

/* Copy the evolver's state to or from CK (TO_CK: 1 save, 0 restore). */
static void
fra_ckpt_evolve(gsl_odeiv2_evolve *e, struct fra_ckpt *ck, size_t bytes, int to_ck)
{
	double *a[4] = { e->y0, e->yerr, e->dydt_in, e->dydt_out };
	int k;

	for (k = 0; k < 4; k++)
		memcpy(to_ck ? ck->evo[k] : a[k], to_ck ? a[k] : ck->evo[k], bytes);
	if (to_ck) {
		ck->last_step = e->last_step;
		ck->count = e->count;
		ck->failed_steps = e->failed_steps;
	} else {
		e->last_step = ck->last_step;
		e->count = ck->count;
		e->failed_steps = ck->failed_steps;
	}
}

static int
fra_can_save(const zmp_fra_opts *o)
{
	return o->decay_rate == 0 && !o->sample;
}

/* Save R's state before the step from r->t (fra_settle). */
static void
fra_ckpt_save(struct fra_run *r)
{
	zmp_fra_ws *ws = r->ws;
	size_t dim = (size_t)ws->dim * sizeof(double);

	if (ws->ck == NULL && (ws->ck = malloc(sizeof *ws->ck)) == NULL)
		return;   /* no memory: the next extension runs from the trim */
	ws->ck->r = *r;
	ws->ck->w = r->c.w;
	memcpy(ws->ck->z[0], ws->z, dim);
	memcpy(ws->ck->z[1], ws->wz1, dim);
	memcpy(ws->ck->z[2], ws->wz2, dim);
	fra_ckpt_evolve(ws->evo, ws->ck, dim, 1);
	ws->ck->valid = 1;
	r->saved = 1;
}

/* Start R (fra_begin's) from the saved state where O asks for it
 * and the saved one is before R's window; else forget what is saved
 * unless O extends a run that may still save. */
static void
fra_ckpt_resume(struct fra_run *r)
{
	zmp_fra_ws *ws = r->ws;
	const zmp_fra_opts *o = r->o;
	struct fra_run now = *r;
	size_t dim = (size_t)ws->dim * sizeof(double);

	if (ws->ck == NULL)
		return;
	if (!o->extend || !fra_can_save(o) || !ws->ck->valid || ws->ck->w != r->c.w
	    || !(ws->ck->r.t < r->t_start)) {
		ws->ck->valid = 0;
		return;
	}
	*r = ws->ck->r;
	/* this run's own window, bounds and pointers */
	r->ws = now.ws;
	r->sys = now.sys;
	r->o = now.o;
	r->err = now.err;
	r->c.sys = now.c.sys;
	r->c.err = now.c.err;
	r->c.x = now.c.x;
	r->c.dx = now.c.dx;
	r->gs = now.gs;
	r->gs.params = &r->c;
	r->t_start = now.t_start;
	r->t_end = now.t_end;
	r->t_per = now.t_per;
	r->max_steps = now.max_steps;
	r->saved = 0;
	memcpy(ws->z, ws->ck->z[0], dim);
	memcpy(ws->wz1, ws->ck->z[1], dim);
	memcpy(ws->wz2, ws->ck->z[2], dim);
	fra_ckpt_evolve(ws->evo, ws->ck, dim, 0);
	ws->ck->valid = 0;   /* this run saves its own */
}

/* One step of the evolver towards T1, with every check a step needs. */
static int
fra_step(struct fra_run *r, double t1, double t_phase)
{
	zmp_fra_ws *ws = r->ws;
	const zmp_fra_opts *o = r->o;
	int i, status, dim = ws->dim;

	if (o->cancel && atomic_load_explicit(o->cancel, memory_order_relaxed))
		return zmp_err_set(r->err, ZMP_ECANCEL, "cancelled");
	if (++r->steps > r->max_steps)
		return zmp_err_set(r->err, ZMP_ECOMPUTE,
		    "step limit (%ld steps) reached at t = %.6g s of %.6g s: "
		    "the integrator needs far more steps than the parameter set "
		    "suggests (stiff or nearly unstable?)", r->max_steps, r->t, r->t_end);
	status = gsl_odeiv2_evolve_apply(ws->evo, ws->ctl, ws->step, &r->gs,
	                                 &r->t, t1, &r->h, ws->z);
	if (r->c.failed)
		return -1;
	if (status != GSL_SUCCESS)
		return zmp_err_set(r->err, ZMP_ECOMPUTE,
		    "integrator failed at t = %.6g s: %s", r->t, gsl_strerror(status));
	if (!(r->h > 1e-12 * r->T) && r->t < t_phase)
		return zmp_err_set(r->err, ZMP_ECOMPUTE,
		    "step size underflow at t = %.6g s (stiff or diverging parameter set)", r->t);
	for (i = 0; i < dim; i++)
		if (!isfinite(ws->z[i]))
			return zmp_err_set(r->err, ZMP_ECOMPUTE,
			    "state %d diverged at t = %.6g s", i, r->t);
	if (o->sample && r->t >= r->ts_next) {
		fra_sample(&r->c, o, r->t, ws->z);
		r->ts_next = ++r->nsample * o->sample_dt;
	}
	return 0;
}

/* The end of the next step: the phase's end, the step cap, a trace sample. */
static double
fra_next_stop(const struct fra_run *r, double hmax, double t_phase)
{
	double t1 = r->t + hmax < t_phase ? r->t + hmax : t_phase;

	if (r->o->sample && r->ts_next < t1)
		t1 = r->ts_next;
	return t1;
}

/* The state at TV by one step of the spare stepper from ZB at TB, off the
 * integration's path (it changes none of its steps); into ws->ztmp. */
static int
fra_substep(struct fra_run *r, const double *zb, double tb, double tv)
{
	zmp_fra_ws *ws = r->ws;

	memcpy(ws->ztmp, zb, ws->dim * sizeof(double));
	if (tv == tb)
		return 0;
	gsl_odeiv2_step_reset(ws->step2);
	if (gsl_odeiv2_step_apply(ws->step2, tb, tv - tb, ws->ztmp, ws->zerr, NULL,
	                          NULL, &r->gs) == GSL_SUCCESS)
		return 0;
	return r->c.failed ? -1 : 1;
}

/* Record the watched outputs Y at T (first crossings of 1, maxima). */
static void
watch_record(struct fra_run *r, double t, const double *y, double t_prev,
             const double *y_prev)
{
	fra_watch_note(r->sys->nwatch, r->c.ncorr, r->watch_t, r->watch_max, t, y,
	               t_prev, y_prev);
}

void
fra_watch_note(int nwatch, int nc, double *first, double *max, double t,
               const double *y, double t_prev, const double *y_prev)
{
	int k, any = 0;

	for (k = 0; k < nwatch; k++) {
		double w = y[nc + k];
		max[k] = w > max[k] ? w : max[k];
		any |= w >= 1;
	}
	for (k = 0; any && k < nwatch; k++) {
		double w = y[nc + k];
		if (w >= 1 && first[k] < 0) {
			double wp = y_prev ? y_prev[nc + k] : 0;
			first[k] = y_prev && wp < 1 && w > wp
			           ? t_prev + (1 - wp) / (w - wp) * (t - t_prev) : t;
		}
	}
}

/* A step end at T with outputs Y and state ZS: the watch (doc/physics.md
 * §10.2).  A local maximum of a watched output above half its level between
 * step ends is refined at the parabola's vertex, as the peak is, so a lift
 * between two step ends is not missed. */
static int
fra_watch(struct fra_run *r, double t, const double *y, const double *zs)
{
	zmp_fra_ws *ws = r->ws;
	const zmp_fra_system *s = r->sys;
	int k, nc = r->c.ncorr, dim = ws->dim;
	double yv[ZMP_FRA_MAX_OUT];

	if (s->nwatch <= 0)
		return 0;
	fra_window_push(&r->win, t, y, r->c.nout, nc);
	for (k = 0; fra_window_mid_top(&r->win) > 0.5 && k < s->nwatch; k++) {
		double tv, t0, t1;
		if (r->watch_t[k] >= 0 || !fra_window_vertex(&r->win, nc + k, 0.5, 1, &tv))
			continue;
		t0 = r->win.t[fra_window_slot(&r->win, 0)];
		t1 = r->win.t[fra_window_slot(&r->win, 1)];
		{
			int rc = tv < t1 ? fra_substep(r, ws->wz2, t0, tv)
			                 : fra_substep(r, ws->wz1, t1, tv);
			if (rc < 0 || (rc == 0 && fra_output(&r->c, tv, ws->ztmp, yv) != 0))
				return -1;
			if (rc == 0)
				watch_record(r, tv, yv, 0, NULL);
		}
	}
	{
		double tp = 0;
		const double *yp = NULL;
		fra_window_prev(&r->win, &tp, &yp);
		watch_record(r, t, y, tp, yp);
	}
	memcpy(ws->wz2, ws->wz1, dim * sizeof(double));
	memcpy(ws->wz1, zs, dim * sizeof(double));
	if (fra_stop_now(r->o, r->watch_t, s->nwatch))
		r->stopped = 1;
	return 0;
}

/* The outputs at the end of the step just taken: the last evaluation's
 * when it was there (rk8pd's dydt_out, see fra_correlate), else one more. */
static int
fra_step_outputs(struct fra_run *r, double *y)
{
	if (r->c.t_last == r->t) {
		memcpy(y, r->c.y_last, r->c.nout * sizeof(double));
		return 0;
	}
	return fra_output(&r->c, r->t, r->ws->z, y);
}

/* Settle: from the trim to the window, at a tolerance that tightens as the
 * window nears (doc/physics.md §4). */
static int
fra_settle(struct fra_run *r)
{
	const zmp_fra_opts *o = r->o;
	double y[ZMP_FRA_MAX_OUT];

	while (r->t < r->t_start && !r->stopped) {
		double t1 = fra_next_stop(r, HUGE_VAL, r->t_start);
		/* the first step that t_start may cut short: up to here a run
		 * with a later window is this one (zmp_fra_opts.extend) */
		if (!r->saved && fra_can_save(o) && r->t + r->h >= r->t_start)
			fra_ckpt_save(r);
		if (o->decay_rate > 0) {
			/* An error made while settling decays with the system's
			 * slowest mode before the window opens: only the state at
			 * t_start must meet the tolerance.  Half the decay rate
			 * leaves margin for non-normal growth. */
			double tl = o->tolerance * exp(0.5 * o->decay_rate * (r->t_start - r->t));
			gsl_odeiv2_control_init(r->ws->ctl, tl < 1e-4 ? tl : 1e-4,
			                        tl < 1e-4 ? tl : 1e-4, 1, 0);
		}
		r->c.t_last = NAN;
		if (fra_step(r, t1, r->t_start) != 0)
			return -1;
		if (r->sys->nwatch > 0 && (fra_step_outputs(r, y) != 0 ||
		                           fra_watch(r, r->t, y, r->ws->z) != 0))
			return -1;
	}
	return 0;
}

/* Peak search: sample (T, |Y[k]|) of every correlated output with the state
 * ZS there.  A local maximum of the sampled |y| (y_zmp's, the margin's) is
 * refined at the parabola's vertex by one short step from the sample before
 * it, so the peak is as accurate as the states; the other outputs keep
 * their largest sampled maximum for fra_refine_more. */
static int
fra_peak_sample(struct fra_run *r, double t, const double *y, const double *zs)
{
	zmp_fra_ws *ws = r->ws;
	double *ts = r->ts, *ys = r->ys, yv[ZMP_FRA_MAX_OUT], tv;
	int dim = ws->dim, k;

	for (k = 1; k < r->c.ncorr; k++)
		if (fabs(y[k]) > r->ypeak[k])
			r->ypeak[k] = fabs(y[k]);
	if (fabs(y[0]) > r->peak)
		r->peak = fabs(y[0]);
	if (r->nsamp == 3) {
		ts[0] = ts[1]; ys[0] = ys[1];
		ts[1] = ts[2]; ys[1] = ys[2];
		for (k = 1; k < r->c.ncorr; k++) {
			r->yk[k][0] = r->yk[k][1];
			r->yk[k][1] = r->yk[k][2];
		}
		r->nsamp = 2;
	}
	ts[r->nsamp] = t;
	ys[r->nsamp] = fabs(y[0]);
	for (k = 1; k < r->c.ncorr; k++)
		r->yk[k][r->nsamp] = fabs(y[k]);
	r->nsamp++;
	if (r->nsamp == 3 && zmp_vertex3(ts, ys, &tv, NULL)) {
		const double *zb = tv < ts[1] ? ws->zprev2 : ws->zprev;
		double tb = tv < ts[1] ? ts[0] : ts[1];
		if (tv != tb) {
			int rc = fra_substep(r, zb, tb, tv);
			if (rc < 0)
				return -1;
			if (rc == 0) {
				if (fra_output(&r->c, tv, ws->ztmp, yv) != 0)
					return -1;
				if (fabs(yv[0]) > r->peak)
					r->peak = fabs(yv[0]);
			}
		}
	}
	for (k = 1; r->nsamp == 3 && k < r->c.ncorr; k++) {
		struct fra_cand *cd = &r->cand[k];
		if ((!cd->have || r->yk[k][1] > cd->best) && zmp_vertex3(ts, r->yk[k], &tv, NULL)) {
			cd->have = 1;
			cd->best = r->yk[k][1];
			cd->tv = tv;
			cd->tb = tv < ts[1] ? ts[0] : ts[1];
			memcpy(cd->zb, tv < ts[1] ? ws->zprev2 : ws->zprev, dim * sizeof(double));
		}
	}
	memcpy(ws->zprev2, ws->zprev, dim * sizeof(double));
	memcpy(ws->zprev, zs, dim * sizeof(double));
	return 0;
}

/* The other correlated outputs' peaks: each at the vertex of its largest
 * sampled maximum, by one short step off the path (in steady state every
 * cycle's maxima are the same, so one refinement serves; sampled at step
 * ends, up to 16 a period, the peak read up to 2 % low). */
static int
fra_refine_more(struct fra_run *r)
{
	double yv[ZMP_FRA_MAX_OUT];
	int k;

	for (k = 1; k < r->c.ncorr; k++) {
		struct fra_cand *cd = &r->cand[k];
		int rc;
		if (!cd->have || cd->tv == cd->tb)
			continue;
		rc = fra_substep(r, cd->zb, cd->tb, cd->tv);
		if (rc < 0)
			return -1;
		if (rc > 0)
			continue;
		if (fra_output(&r->c, cd->tv, r->ws->ztmp, yv) != 0)
			return -1;
		if (fabs(yv[k]) > r->ypeak[k])
			r->ypeak[k] = fabs(yv[k]);
	}
	return 0;
}

/* The state one period before the window's end, taken off the path from
 * the step before it (ZA at TA): the residual's reference. */
static int
fra_period_state(struct fra_run *r, const double *za, double ta, double *zper)
{
	int rc = fra_substep(r, za, ta, r->t_per);

	if (rc < 0)
		return -1;
	if (rc > 0) {
		r->residual = HUGE_VAL;
		return 0;
	}
	r->residual = 0;
	memcpy(zper, r->ws->ztmp, r->sys->n * sizeof(double));
	return 0;
}

/* Correlate over the window.  The output at each step's end comes free:
 * rk8pd gives an exact dydt_out, which the evolver evaluates at the end of
 * each attempt and reuses as the next step's dydt_in, and fra_func
 * computes y there for the integrands; it keeps the last (t, y) it saw.
 * Likewise the window's first evaluation (after the reset) is at its start.
 * Only a step whose last evaluation is not at the time the evolver reports
 * (it never is, but never guess) costs an evaluation of its own. */
static int
fra_correlate(struct fra_run *r)
{
	zmp_fra_ws *ws = r->ws;
	const zmp_fra_opts *o = r->o;
	int n = r->sys->n, dim = ws->dim, first = 1, k, have_per = 0;
	double y[ZMP_FRA_MAX_OUT], zper[ZMP_FRA_MAX_STATE];

	/* The integrands switch on here: restart the step history. */
	r->c.correlating = 1;
	for (k = n; k < dim; k++)
		ws->z[k] = 0;
	gsl_odeiv2_control_init(ws->ctl, o->tolerance, o->tolerance, 1, 0);
	gsl_odeiv2_evolve_reset(ws->evo);
	gsl_odeiv2_step_reset(ws->step);
	r->nsamp = 0;
	r->peak = 0;
	while (r->t < r->t_end && !r->stopped) {
		double t1 = fra_next_stop(r, r->T / 16, r->t_end), ta = r->t;
		memcpy(ws->zcur, ws->z, dim * sizeof(double));
		r->c.capture = first;
		r->c.t_last = NAN;
		if (fra_step(r, t1, r->t_end) != 0)
			return -1;
		if (first) {
			if (r->c.capture)   /* no evaluation: cannot be */
				return zmp_err_set(r->err, ZMP_ECOMPUTE, "internal: no evaluation in a step");
			if (fra_peak_sample(r, ta, r->c.y_captured, ws->zcur) != 0)
				return -1;
			first = 0;
		}
		if (!have_per && ta <= r->t_per && r->t >= r->t_per) {
			if (fra_period_state(r, ws->zcur, ta, zper) != 0)
				return -1;
			have_per = 1;
		}
		if (fra_step_outputs(r, y) != 0)
			return -1;
		if (fra_peak_sample(r, r->t, y, ws->z) != 0)
			return -1;
		if (fra_watch(r, r->t, y, ws->z) != 0)
			return -1;
	}
	if (fra_refine_more(r) != 0)
		return -1;
	if (have_per && isfinite(r->residual))
		for (k = 0; k < n; k++)
			if (fabs(ws->z[k] - zper[k]) > r->residual)
				r->residual = fabs(ws->z[k] - zper[k]);
	return 0;
}

/* Fill R for a run of SYS at F; 0, or -1 with ERR. */
static int
fra_begin(struct fra_run *r, zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
          const zmp_fra_opts *o, zmp_err *err)
{
	int n = sys->n, i, nc = sys->ncorr > 0 ? sys->ncorr : 1;
	double TN = o->cycles / f;

	if (n != ws->n || nc != ws->ncorr)
		return zmp_err_set(err, ZMP_ECOMPUTE, "internal: workspace for %d states and "
		                   "%d outputs, system has %d and %d", ws->n, ws->ncorr, n, nc);
	if (sys->nwatch < 0 || nc + sys->nwatch > ZMP_FRA_MAX_OUT)
		return zmp_err_set(err, ZMP_ECOMPUTE, "internal: too many outputs");
	if (fra_ws_integrator(ws) != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	memset(r, 0, sizeof *r);
	r->ws = ws;
	r->sys = sys;
	r->o = o;
	r->err = err;
	r->T = 1 / f;
	r->max_steps = o->max_steps > 0 ? o->max_steps : 50000000L;
	r->ts_next = HUGE_VAL;
	r->c.sys = sys;
	r->c.ncorr = nc;
	r->c.nout = nc + sys->nwatch;
	r->c.w = 2 * M_PI * f;
	for (i = 0; i < n; i++)
		r->c.inv_scale[i] = 1 / sys->scale[i];
	for (i = 0; i < nc; i++)
		r->c.inv_yc[i] = 1 / ((i == 0 ? sys->y_scale : sys->y_scale_more[i]) * TN / 2);
	for (i = 0; i < ZMP_FRA_MAX_OUT; i++)
		r->watch_t[i] = -1;
	r->c.err = err;
	r->c.x = ws->x;
	r->c.dx = ws->dx;
	r->gs.function = fra_func;
	r->gs.jacobian = NULL;
	r->gs.dimension = ws->dim;
	r->gs.params = &r->c;
	r->t_start = fra_settle_start(f, o->settle, o->settle_time);
	r->t_end = r->t_start + TN;
	r->t_per = r->t_end - r->T;
	r->residual = HUGE_VAL;
	memset(ws->z, 0, ws->dim * sizeof(double));
	gsl_odeiv2_control_init(ws->ctl, o->tolerance, o->tolerance, 1, 0);
	gsl_odeiv2_evolve_reset(ws->evo);
	gsl_odeiv2_step_reset(ws->step);
	r->h = r->T / 64;
	if (o->sample) {
		if (!(o->sample_dt > 0))
			return zmp_err_set(err, ZMP_ECOMPUTE, "internal: sample_dt must be > 0");
		fra_sample(&r->c, o, 0, ws->z);
		r->ts_next = ++r->nsample * o->sample_dt;
	}
	if (sys->nwatch > 0) {
		double y[ZMP_FRA_MAX_OUT];
		if (fra_output(&r->c, 0, ws->z, y) != 0)
			return -1;
		if (fra_watch(r, 0, y, ws->z) != 0)
			return -1;
	}
	return 0;
}

int
fra_run(zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
        const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err)
{
	struct fra_run r;
	int n = sys->n, k;
	double TN = o->cycles / f;

	if (fra_begin(&r, ws, sys, f, o, err) != 0 || (fra_ckpt_resume(&r), 0)
	    || fra_settle(&r) != 0 || fra_correlate(&r) != 0) {
		if (err && err->cls == ZMP_OK)
			zmp_err_set(err, ZMP_ECOMPUTE, "the model could not be evaluated at t = %.6g s",
			            r.t);
		return -1;
	}
	memset(out, 0, sizeof *out);
	for (k = 0; k < r.c.ncorr; k++) {
		double ys = k == 0 ? sys->y_scale : sys->y_scale_more[k];
		out->yre[k] = 2.0 / (sys->u_amp * TN) * ws->z[n + 2 * k] * (ys * TN / 2);
		out->yim[k] = 2.0 / (sys->u_amp * TN) * ws->z[n + 2 * k + 1] * (ys * TN / 2);
		out->ypeak[k] = k == 0 ? r.peak : r.ypeak[k];
	}
	out->re = out->yre[0];
	out->im = out->yim[0];
	out->peak = r.peak;
	for (k = 0; k < ZMP_FRA_MAX_OUT; k++) {
		out->watch_t[k] = r.watch_t[k];
		out->watch_max[k] = r.watch_max[k];
	}
	out->stopped = r.stopped;
	out->residual = r.residual;
	out->t_start = r.t_start;
	out->t_end = r.t_end;
	out->steps = r.steps;
	out->evals = r.c.evals;
	return 0;
}
