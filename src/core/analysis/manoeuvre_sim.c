/* manoeuvre_sim.c - one manoeuvre's simulation (doc/physics.md §16).
 *
 * Segment by segment from the trim, with rkck (Cash-Karp 4(5): the steps
 * are capped at the sample interval, and at 10 ms rk8pd's 13 stages bought
 * nothing over rkck's 6 but twice the evaluations); each step ends at the next
 * sample time or the segment's end at the latest, so no step straddles a
 * kink of the steer and the samples are the integrator's own states.  An
 * event function that changes sign over a step is located by bisection,
 * each trial state one rkck step from the step's start: the integrator's
 * accuracy at any time inside the step, not an interpolation of samples.
 */
#include "core/analysis/manoeuvre_int.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/units.h"
#include "core/base/vertex.h"

/* Events located to this (s): well under the 1 ms the output promises. */
#define EV_TOL 1e-7
#define MAX_STEPS 10000000L

/* The watched functions, each >= 0 when its event has happened. */
enum { G_ZMP_LEFT, G_ZMP_RIGHT, G_WHEEL, G_SEG = G_WHEEL + ZMP_NWHEELS, G_N };

struct sim {
	const zmp_model *m;
	const zmp_body *b;
	const man_seg *sg;       /* the current segment */
	double t_seg;            /* its start */
	double fz0[ZMP_NWHEELS];
	double spin;             /* [test] spin_sideslip, rad */
	int failed;
	zmp_err *err;
	gsl_odeiv2_system sys;
	gsl_odeiv2_step *st, *st2;
	gsl_odeiv2_control *ctl;
	gsl_odeiv2_evolve *evo;
};

/* The outputs at one state: the channels and the watched functions. */
struct outs {
	double h[ZMP_MH_NALL];
	double g[G_N];
};

static double
steer_at(const struct sim *s, double t)
{
	return s->m->delta_trim + man_seg_steer(s->sg, t - s->t_seg);
}

static int
sim_rhs(double t, const double x[], double dxdt[], void *params)
{
	struct sim *s = params;

	if (s->m->ops->rhs(s->m, x, steer_at(s, t), dxdt, NULL, s->err) != 0) {
		s->failed = 1;
		zmp_err_prefix(s->err, "t = %.6g s", t);
		return GSL_EBADFUNC;
	}
	return GSL_SUCCESS;
}

static int
sim_outputs(struct sim *s, double t, const double *x, struct outs *o)
{
	double dx[ZMP_MAX_STATE], y, half = s->b->T / 2;
	zmp_kin kin;
	int i;

	o->h[ZMP_MH_STEER] = steer_at(s, t);
	if (s->m->ops->rhs(s->m, x, o->h[ZMP_MH_STEER], dx, &kin, s->err) != 0 ||
	    zmp_eq3_checked(s->b, &kin, &y, s->err) != 0)
		return zmp_err_prefix(s->err, "t = %.6g s", t);
	o->h[ZMP_MH_YZMP] = y;
	o->h[ZMP_MH_YCOP] = model_y_cop(s->m, &kin);
	o->h[ZMP_MH_LTR] = -o->h[ZMP_MH_YCOP] / half;
	o->h[ZMP_MH_ROLL] = x[s->m->phi_index];
	o->h[ZMP_MH_ROLL_RATE] = kin.p;
	o->h[ZMP_MH_YAW_RATE] = kin.r;
	o->h[ZMP_MH_AY] = kin.a_Gy;
	o->h[ZMP_MH_V] = x[0];
	for (i = 0; i < ZMP_NWHEELS; i++) {
		o->h[ZMP_MH_FZ + i] = kin.Fz[i];
		o->g[G_WHEEL + i] = -kin.Fz[i] / s->fz0[i];
	}
	o->g[G_ZMP_LEFT] = y / half - 1;
	o->g[G_ZMP_RIGHT] = -y / half - 1;
	switch (s->sg->ev) {
	case EV_AY:
		o->g[G_SEG] = fabs(kin.a_Gy) - s->sg->level;
		break;
	case EV_ROLL_RATE:
		o->g[G_SEG] = s->sg->level - fabs(kin.p);
		break;
	default:
		o->g[G_SEG] = -1;
	}
	return 0;
}

/* The state at T in [T0, T0 + step]: one step from (T0, X0). */
static int
state_at(struct sim *s, double t0, const double *x0, double t, double *x)
{
	double yerr[ZMP_MAX_STATE];

	memcpy(x, x0, (size_t)s->m->n * sizeof *x);
	if (t <= t0)
		return 0;
	gsl_odeiv2_step_reset(s->st2);
	if (gsl_odeiv2_step_apply(s->st2, t0, t - t0, x, yerr, NULL, NULL, &s->sys) != GSL_SUCCESS)
		return -1;
	return 0;
}

/* Where watched function J first reaches 0 in (T0, T1], given it is < 0 at
 * T0 and >= 0 at T1: bisection to EV_TOL, the upper end (the first time
 * the event holds). */
static int
locate(struct sim *s, int j, double t0, const double *x0, double t1, double *te)
{
	double lo = t0, hi = t1, x[ZMP_MAX_STATE];
	struct outs o;

	while (hi - lo > EV_TOL) {
		double mid = 0.5 * (lo + hi);
		if (state_at(s, t0, x0, mid, x) != 0 || sim_outputs(s, mid, x, &o) != 0)
			return -1;
		if (o.g[j] >= 0)
			hi = mid;
		else
			lo = mid;
	}
	*te = hi;
	return 0;
}

/* What the run keeps besides the state: samples, events, the margin. */
struct track {
	zmp_manoeuvre_result *out;
	int keep, cap;
	double t_ev[G_WHEEL + ZMP_NWHEELS];   /* first time of each lift event; -1 */
	/* the last three step ends: time, state, |y_zmp| and the lift
	 * functions, for the maxima between them (track_window) */
	double wt[3], wx[3][ZMP_MAX_STATE], wy[3], wg[3][G_WHEEL + ZMP_NWHEELS];
	int nw;
	double ymax, tmax;
	double max_ay;
};

static int
record(struct track *k, double t, const struct outs *o)
{
	zmp_manoeuvre_result *r = k->out;
	int j;

	if (!k->keep)
		return 0;
	if (r->n == k->cap) {
		int cap = k->cap ? 2 * k->cap : 1024;
		double *p = realloc(r->t, (size_t)cap * sizeof *p);
		if (p == NULL)
			return -1;
		r->t = p;
		for (j = 0; j < ZMP_MH_NALL; j++) {
			p = realloc(r->h[j], (size_t)cap * sizeof *p);
			if (p == NULL)
				return -1;
			r->h[j] = p;
		}
		k->cap = cap;
	}
	r->t[r->n] = t;
	for (j = 0; j < ZMP_MH_NALL; j++)
		r->h[j][r->n] = o->h[j];
	r->n++;
	return 0;
}

/* The outputs at TV between the window's step ends, from the step end
 * before it: one rkck step, the integrator's own accuracy. */
static int
window_at(struct sim *s, const struct track *k, double tv, int *base, struct outs *o)
{
	double x[ZMP_MAX_STATE];

	*base = tv < k->wt[1] ? 0 : 1;
	if (state_at(s, k->wt[*base], k->wx[*base], tv, x) != 0)
		return -1;
	return sim_outputs(s, tv, x, o);
}

/* A lift function J that peaks at or past 0 between step ends whose values
 * are all below it (an excursion shorter than a step): where three step
 * ends bracket a maximum within GRAZE of 0, the function at their vertex on
 * the state; at or past 0 there, the first crossing is bisected between
 * the step end before and the vertex. */
#define GRAZE 1e-2

static int
window_lift(struct sim *s, struct track *k, int j)
{
	double y[3], tv, gv;
	struct outs o;
	int i, base;

	for (i = 0; i < 3; i++)
		y[i] = k->wg[i][j];
	if (k->t_ev[j] >= 0 || !(y[0] < 0 && y[1] < 0 && y[2] < 0) ||
	    !zmp_vertex3(k->wt, y, &tv, &gv) || gv < -GRAZE)
		return 0;
	if (window_at(s, k, tv, &base, &o) != 0)
		return -1;
	if (o.g[j] < 0)
		return 0;
	return locate(s, j, k->wt[base], k->wx[base], tv, &k->t_ev[j]);
}

/* Push the step end (T, X, O).  max |y_zmp|: the step ends, and where
 * three of them bracket a maximum, |y_zmp| on the state at their
 * parabola's vertex (so that the smallest margin and the lifts agree: a
 * margin <= 0 is a lift found); and the lifts that graze (window_lift). */
static int
track_window(struct sim *s, struct track *k, double t, const double *x, const struct outs *o)
{
	double y = fabs(o->h[ZMP_MH_YZMP]), tv, yv;
	int j, n = s->m->n;

	if (y > k->ymax) {
		k->ymax = y;
		k->tmax = t;
	}
	if (k->nw == 3) {
		memmove(k->wt, k->wt + 1, 2 * sizeof k->wt[0]);
		memmove(k->wx, k->wx + 1, 2 * sizeof k->wx[0]);
		memmove(k->wy, k->wy + 1, 2 * sizeof k->wy[0]);
		memmove(k->wg, k->wg + 1, 2 * sizeof k->wg[0]);
		k->nw = 2;
	}
	k->wt[k->nw] = t;
	memcpy(k->wx[k->nw], x, (size_t)n * sizeof *x);
	k->wy[k->nw] = y;
	memcpy(k->wg[k->nw], o->g, sizeof k->wg[0]);
	if (++k->nw < 3 || k->wt[1] <= k->wt[0] || k->wt[2] <= k->wt[1])
		return 0;
	if (zmp_vertex3(k->wt, k->wy, &tv, &yv) && yv > k->ymax) {
		struct outs ov;
		int base;
		if (window_at(s, k, tv, &base, &ov) != 0)
			return -1;
		if (fabs(ov.h[ZMP_MH_YZMP]) > k->ymax) {
			k->ymax = fabs(ov.h[ZMP_MH_YZMP]);
			k->tmax = tv;
		}
	}
	for (j = 0; j < G_WHEEL + ZMP_NWHEELS; j++)
		if (window_lift(s, k, j) != 0)
			return -1;
	return 0;
}

/* Lift events over the step (T0, X0, O0) -> (T1, O1). */
static int
track_lifts(struct sim *s, struct track *k, double t0, const double *x0, const struct outs *o0,
            double t1, const struct outs *o1)
{
	int j;

	for (j = 0; j < G_WHEEL + ZMP_NWHEELS; j++)
		if (k->t_ev[j] < 0 && o0->g[j] < 0 && o1->g[j] >= 0 &&
		    locate(s, j, t0, x0, t1, &k->t_ev[j]) != 0)
			return -1;
	return 0;
}

/* The first lifts by each criterion (doc/physics.md §16). */
static void
finish_lifts(const struct track *k, zmp_manoeuvre_result *r)
{
	zmp_man_lift none = { ZMP_LIFT_NONE, -1, -1 };
	int j;

	r->lift_zmp = r->lift_load = none;
	for (j = 0; j < G_WHEEL + ZMP_NWHEELS; j++) {
		zmp_man_lift *l = j < G_WHEEL ? &r->lift_zmp : &r->lift_load;
		if (k->t_ev[j] < 0 || (l->by != ZMP_LIFT_NONE && k->t_ev[j] >= l->time_s))
			continue;
		l->time_s = k->t_ev[j];
		if (j < G_WHEEL) {
			/* the ZMP at the left wheels unloads the right ones */
			l->by = ZMP_LIFT_ZMP;
			l->wheel = j == G_ZMP_LEFT ? ZMP_LIFT_SIDE_RIGHT : ZMP_LIFT_SIDE_LEFT;
		} else {
			l->by = ZMP_LIFT_LOAD;
			l->wheel = j - G_WHEEL;
		}
	}
	r->lift = r->lift_zmp;
	if (r->lift_load.by != ZMP_LIFT_NONE &&
	    (r->lift.by == ZMP_LIFT_NONE || r->lift_load.time_s < r->lift.time_s))
		r->lift = r->lift_load;
}

/* One segment from (*T, X) with outputs *O there; *NEXT is the next
 * sample's index.  *STOP set when an event ends the run. */
static int
run_segment(struct sim *s, struct track *k, man_plan *pl, int i, double dt, long *nstep,
            const atomic_int *cancel, double *t, double *x, struct outs *o, long *next,
            int *stop)
{
	const man_seg *sg = &pl->seg[i];
	double t_end = *t + sg->dur, h = fmin(dt, 1e-3), x0[ZMP_MAX_STATE];
	int n = s->m->n;

	s->sg = sg;
	s->t_seg = *t;
	gsl_odeiv2_evolve_reset(s->evo);
	gsl_odeiv2_step_reset(s->st);
	if (sim_outputs(s, *t, x, o) != 0)
		return -1;
	/* the window starts afresh with the segment: a state between its step
	 * ends is taken under the segment's own steer law (state_at) */
	k->nw = 0;
	if (track_window(s, k, *t, x, o) != 0)
		return -1;
	if (sg->ev != EV_NONE && o->g[G_SEG] >= 0) {   /* already there: ends at once */
		pl->seg_end[i] = *t;
		return 0;
	}
	while (*t < t_end) {
		double t0 = *t, ts = *next * dt, target = fmin(ts, t_end);
		struct outs o0 = *o;
		int st;

		if (cancel && atomic_load(cancel))
			return zmp_err_set(s->err, ZMP_ECANCEL, "cancelled");
		if (++*nstep > MAX_STEPS)
			return zmp_err_set(s->err, ZMP_ECOMPUTE, "t = %.6g s: more than %ld steps",
			                   *t, MAX_STEPS);
		memcpy(x0, x, (size_t)n * sizeof *x);
		st = gsl_odeiv2_evolve_apply(s->evo, s->ctl, s->st, &s->sys, t, target, &h, x);
		if (st != GSL_SUCCESS || s->failed)
			return s->failed ? -1 : zmp_err_set(s->err, ZMP_ECOMPUTE,
			                   "t = %.6g s: the integrator failed (%s)", *t, gsl_strerror(st));
		if (sim_outputs(s, *t, x, o) != 0)
			return -1;
		if (sg->ev != EV_NONE && o->g[G_SEG] >= 0) {
			/* the segment ends at the event: the step is cut there */
			double te;
			if (locate(s, G_SEG, t0, x0, *t, &te) != 0 || state_at(s, t0, x0, te, x) != 0)
				return -1;
			*t = te;
			if (sim_outputs(s, te, x, o) != 0)
				return -1;
			t_end = te;
			if (sg->ends_run) {
				pl->event_steer = man_seg_steer(sg, te - s->t_seg);
				*stop = 1;
			}
		}
		if (track_lifts(s, k, t0, x0, &o0, *t, o) != 0 || track_window(s, k, *t, x, o) != 0)
			return -1;
		k->max_ay = fmax(k->max_ay, fabs(o->h[ZMP_MH_AY]));
		if (*t >= ts) {
			if (record(k, *t, o) != 0)
				return zmp_err_set(s->err, ZMP_ESYSTEM, "out of memory");
			++*next;
		}
		if (!s->m->ops->linear && fabs(atan(x[0] / s->m->U)) > s->spin) {
			k->out->spin_s = *t;   /* spun (doc/physics.md §11): the run stops */
			*stop = 1;
		}
		if (*stop)
			break;
	}
	pl->seg_end[i] = *t;
	return 0;
}

int
man_simulate(const zmp_model *m, const zmp_body *b, const zmp_test *t, man_plan *pl,
             const zmp_manoeuvre_opts *o, int keep, zmp_manoeuvre_result *out, zmp_err *err)
{
	struct sim s;
	struct track k;
	struct outs ou;
	double x[ZMP_MAX_STATE], tnow = 0, hz = o && o->sample_hz > 0 ? o->sample_hz
	                                              : ZMP_MAN_SAMPLE_HZ;
	long next = 1, nstep = 0;
	int i, j, stop = 0, rc = -1;

	if (!(hz <= 100000))
		return zmp_err_set(err, ZMP_EINPUT, "manoeuvre: sample rate %g Hz over 100000 Hz", hz);
	memset(&s, 0, sizeof s);
	memset(&k, 0, sizeof k);
	s.m = m;
	s.b = b;
	s.err = err;
	s.spin = t->spin_sideslip;
	s.sg = &pl->seg[0];
	model_static_loads(m, s.fz0);
	s.sys.function = sim_rhs;
	s.sys.dimension = (size_t)m->n;
	s.sys.params = &s;
	s.st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkck, (size_t)m->n);
	s.st2 = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkck, (size_t)m->n);
	s.ctl = gsl_odeiv2_control_y_new(1e-9, 1e-9);
	s.evo = gsl_odeiv2_evolve_alloc((size_t)m->n);
	k.out = out;
	k.keep = keep;
	for (j = 0; j < G_WHEEL + ZMP_NWHEELS; j++)
		k.t_ev[j] = -1;
	snprintf(out->model, sizeof out->model, "%s", m->ops->name);
	out->linear_tyres = m->ops->linear;
	out->speed = m->U;
	out->delta_trim = m->delta_trim;
	out->half_track = b->T / 2;
	out->dwell_end_s = -1;
	out->spin_s = -1;
	pl->event_steer = NAN;
	if (!s.st || !s.st2 || !s.ctl || !s.evo) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	memcpy(x, m->x_trim, sizeof x);
	if (sim_outputs(&s, 0, x, &ou) != 0)
		goto out;
	if (record(&k, 0, &ou) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	for (i = 0; i < pl->n && !stop; i++)
		if (run_segment(&s, &k, pl, i, 1 / hz, &nstep, o ? o->cancel : NULL, &tnow, x, &ou,
		                &next, &stop) != 0)
			goto out;
	finish_lifts(&k, out);
	out->min_zmp_margin = 1 - k.ymax / out->half_track;
	out->min_zmp_margin_time_s = k.tmax;
	out->end_s = tnow;
	if (pl->dwell_seg > 0)
		out->dwell_end_s = pl->seg_end[pl->dwell_seg];
	pl->max_ay = k.max_ay;
	rc = 0;
out:
	if (rc != 0)
		manoeuvre_result_free(out);
	if (s.evo)
		gsl_odeiv2_evolve_free(s.evo);
	if (s.ctl)
		gsl_odeiv2_control_free(s.ctl);
	if (s.st)
		gsl_odeiv2_step_free(s.st);
	if (s.st2)
		gsl_odeiv2_step_free(s.st2);
	return rc;
}
