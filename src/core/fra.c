#include "core/fra.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct zmp_fra_ws {
	int n, dim;
	gsl_odeiv2_step *step, *step2;  /* step2: peak refinement, off the path */
	gsl_odeiv2_control *ctl;
	gsl_odeiv2_evolve *evo;
	double *z, *zprev, *zprev2, *ztmp, *zerr, *x, *dx;
};

/* What the GSL right-hand side needs; lives on fra_run's stack. */
struct fra_ctx {
	const zmp_fra_system *sys;
	double w;
	double inv_scale[ZMP_FRA_MAX_STATE];
	double inv_yc;          /* 1 / (y_scale T_N / 2): correlation states ~ 1 */
	int correlating;
	int failed;
	long evals;
	zmp_err *err;
	double *x, *dx;
};

zmp_fra_ws *
fra_ws_new(int n)
{
	zmp_fra_ws *ws;
	int dim = n + 2;

	if (n < 1 || n > ZMP_FRA_MAX_STATE)
		return NULL;
	ws = calloc(1, sizeof *ws);
	if (ws == NULL)
		return NULL;
	ws->n = n;
	ws->dim = dim;
	/* rk8pd: at 1e-8 and a smooth periodic solution, the 8th order pays
	 * for its 13 stages (see tests/bench.sh for the comparison). */
	ws->step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim);
	ws->step2 = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim);
	ws->ctl = gsl_odeiv2_control_y_new(1e-8, 1e-8);
	ws->evo = gsl_odeiv2_evolve_alloc(dim);
	ws->z = calloc(7 * (size_t)dim, sizeof(double));
	if (!ws->step || !ws->step2 || !ws->ctl || !ws->evo || !ws->z) {
		fra_ws_free(ws);
		return NULL;
	}
	ws->zprev = ws->z + dim;
	ws->zprev2 = ws->zprev + dim;
	ws->ztmp = ws->zprev2 + dim;
	ws->zerr = ws->ztmp + dim;
	ws->x = ws->zerr + dim;
	ws->dx = ws->x + dim;
	return ws;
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
	free(ws->z);
	free(ws);
}

static int
fra_func(double t, const double z[], double dz[], void *params)
{
	struct fra_ctx *c = params;
	const zmp_fra_system *s = c->sys;
	int i, n = s->n;
	double sn, cs, y = 0;

	sincos(c->w * t, &sn, &cs);
	for (i = 0; i < n; i++)
		c->x[i] = s->x0[i] + s->scale[i] * z[i];
	c->evals++;
	if (s->eval(s->ctx, t, c->x, s->u0 + s->u_amp * sn, c->dx,
	            c->correlating ? &y : NULL, c->err) != 0) {
		c->failed = 1;
		return GSL_EBADFUNC;
	}
	for (i = 0; i < n; i++)
		dz[i] = c->dx[i] * c->inv_scale[i];
	if (c->correlating) {
		dz[n] = y * sn * c->inv_yc;
		dz[n + 1] = y * cs * c->inv_yc;
	} else {
		dz[n] = dz[n + 1] = 0;
	}
	return GSL_SUCCESS;
}

/* y at (t, z), outside the integration (for the peak search). */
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

double
fra_settle_start(double f, int settle, double settle_time)
{
	double T = 1 / f, t = settle * T;

	if (settle_time > t)
		t = settle_time;
	/* Whole periods, so the window starts where the input starts a cycle. */
	return ceil(t / T - 1e-9) * T;
}

int
fra_run(zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
        const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err)
{
	struct fra_ctx c;
	gsl_odeiv2_system gs;
	int n = sys->n, dim = n + 2, i, k, status;
	double T = 1 / f, TN = o->cycles * T;
	double t = 0, h, t_start, t_end, hmax;
	long steps = 0, max_steps = o->max_steps > 0 ? o->max_steps : 50000000L;
	double ts[3], ys[3];   /* the last three samples of |y| */
	int nsamp = 0;
	long nsample = 0;
	double ts_next = HUGE_VAL;
	double peak = 0;

	if (n != ws->n)
		return zmp_err_set(err, ZMP_ECOMPUTE, "internal: workspace for %d states, system has %d",
		                   ws->n, n);
	memset(&c, 0, sizeof c);
	c.sys = sys;
	c.w = 2 * M_PI * f;
	for (i = 0; i < n; i++)
		c.inv_scale[i] = 1 / sys->scale[i];
	c.inv_yc = 1 / (sys->y_scale * TN / 2);
	c.err = err;
	c.x = ws->x;
	c.dx = ws->dx;
	gs.function = fra_func;
	gs.jacobian = NULL;
	gs.dimension = dim;
	gs.params = &c;

	t_start = fra_settle_start(f, o->settle, o->settle_time);
	t_end = t_start + TN;
	memset(ws->z, 0, dim * sizeof(double));
	gsl_odeiv2_control_init(ws->ctl, o->tolerance, o->tolerance, 1, 0);
	gsl_odeiv2_evolve_reset(ws->evo);
	gsl_odeiv2_step_reset(ws->step);
	h = T / 64;
	if (o->sample) {
		if (!(o->sample_dt > 0))
			return zmp_err_set(err, ZMP_ECOMPUTE, "internal: sample_dt must be > 0");
		fra_sample(&c, o, 0, ws->z);
		ts_next = ++nsample * o->sample_dt;
	}

	for (k = 0; k < 2; k++) {
		double t_phase = k == 0 ? t_start : t_end;
		hmax = k == 0 ? HUGE_VAL : T / 16;
		if (k == 1) {
			/* The integrands switch on here: restart the step history. */
			c.correlating = 1;
			ws->z[n] = ws->z[n + 1] = 0;
			gsl_odeiv2_control_init(ws->ctl, o->tolerance, o->tolerance, 1, 0);
			gsl_odeiv2_evolve_reset(ws->evo);
			gsl_odeiv2_step_reset(ws->step);
			if (fra_output(&c, t, ws->z, &ys[0]) != 0)
				goto fail;
			ys[0] = fabs(ys[0]);
			ts[0] = t;
			peak = ys[0];
			nsamp = 1;
			memcpy(ws->zprev, ws->z, dim * sizeof(double));
		}
		while (t < t_phase) {
			double t1 = t + hmax < t_phase ? t + hmax : t_phase;
			if (o->sample && ts_next < t1)
				t1 = ts_next;
			if (k == 0 && o->decay_rate > 0) {
				/* An error made while settling decays with the system's
				 * slowest mode before the window opens: only the state at
				 * t_start must meet the tolerance.  Half the decay rate
				 * leaves margin for non-normal growth. */
				double tl = o->tolerance * exp(0.5 * o->decay_rate * (t_start - t));
				gsl_odeiv2_control_init(ws->ctl, tl < 1e-4 ? tl : 1e-4,
				                        tl < 1e-4 ? tl : 1e-4, 1, 0);
			}
			if (o->cancel && atomic_load_explicit(o->cancel, memory_order_relaxed))
				return zmp_err_set(err, ZMP_ECANCEL, "cancelled");
			if (++steps > max_steps)
				return zmp_err_set(err, ZMP_ECOMPUTE,
				    "step limit (%ld steps) reached at t = %.6g s of %.6g s: "
				    "the integrator needs far more steps than the parameter set "
				    "suggests (stiff or nearly unstable?)", max_steps, t, t_end);
			status = gsl_odeiv2_evolve_apply(ws->evo, ws->ctl, ws->step, &gs,
			                                 &t, t1, &h, ws->z);
			if (c.failed)
				goto fail;
			if (status != GSL_SUCCESS)
				return zmp_err_set(err, ZMP_ECOMPUTE,
				    "integrator failed at t = %.6g s: %s", t, gsl_strerror(status));
			if (!(h > 1e-12 * T) && t < t_phase)
				return zmp_err_set(err, ZMP_ECOMPUTE,
				    "step size underflow at t = %.6g s (stiff or diverging parameter set)", t);
			for (i = 0; i < dim; i++)
				if (!isfinite(ws->z[i]))
					return zmp_err_set(err, ZMP_ECOMPUTE,
					    "state %d diverged at t = %.6g s", i, t);
			if (o->sample && t >= ts_next) {
				fra_sample(&c, o, t, ws->z);
				ts_next = ++nsample * o->sample_dt;
			}
			if (k == 0)
				continue;
			/* Peak search: a local maximum of the sampled |y| is refined at
			 * the parabola's vertex by one short step from the sample
			 * before it, so the peak is as accurate as the states. */
			{
				double y;
				if (fra_output(&c, t, ws->z, &y) != 0)
					goto fail;
				y = fabs(y);
				if (y > peak)
					peak = y;
				if (nsamp == 3) {
					ts[0] = ts[1]; ys[0] = ys[1];
					ts[1] = ts[2]; ys[1] = ys[2];
					nsamp = 2;
				}
				ts[nsamp] = t;
				ys[nsamp] = y;
				nsamp++;
				if (nsamp == 3 && ys[1] >= ys[0] && ys[1] >= ys[2]) {
					double d1 = ts[1] - ts[0], d2 = ts[2] - ts[1];
					double s1 = (ys[1] - ys[0]) / d1, s2 = (ys[2] - ys[1]) / d2;
					double curv = (s2 - s1) / (d1 + d2);
					if (curv < 0) {
						/* vertex of the parabola through the 3 samples */
						double tv = 0.5 * (ts[0] + ts[1]) - s1 / (2 * curv);
						const double *zb = tv < ts[1] ? ws->zprev2 : ws->zprev;
						double tb = tv < ts[1] ? ts[0] : ts[1];
						if (tv > ts[0] && tv < ts[2] && tv != tb) {
							memcpy(ws->ztmp, zb, dim * sizeof(double));
							gsl_odeiv2_step_reset(ws->step2);
							if (gsl_odeiv2_step_apply(ws->step2, tb, tv - tb, ws->ztmp,
							        ws->zerr, NULL, NULL, &gs) == GSL_SUCCESS) {
								if (fra_output(&c, tv, ws->ztmp, &y) != 0)
									goto fail;
								if (fabs(y) > peak)
									peak = fabs(y);
							} else if (c.failed) {
								goto fail;
							}
						}
					}
				}
				memcpy(ws->zprev2, ws->zprev, dim * sizeof(double));
				memcpy(ws->zprev, ws->z, dim * sizeof(double));
			}
		}
	}

	out->re = 2.0 / (sys->u_amp * TN) * ws->z[n] * (sys->y_scale * TN / 2);
	out->im = 2.0 / (sys->u_amp * TN) * ws->z[n + 1] * (sys->y_scale * TN / 2);
	out->peak = peak;
	out->t_start = t_start;
	out->t_end = t_end;
	out->steps = steps;
	out->evals = c.evals;
	return 0;
fail:
	if (err && err->cls == ZMP_OK)
		zmp_err_set(err, ZMP_ECOMPUTE, "the model could not be evaluated at t = %.6g s", t);
	return -1;
}
