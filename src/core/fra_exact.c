/* fra_exact.c - the correlation FRA on the closed-form state of a linear
 * system (doc/physics.md §7).
 *
 * The method is the integrator path's (fra.c, doc/physics.md §4): the same
 * settle rule and window, the same integrals R and I over whole periods of
 * y(t), the same peak.  Only how the states are obtained and how the
 * integrals are taken differ:
 * - the state at any t is exact_state()'s closed form, so nothing is
 *   simulated through the settling time at all;
 * - y(t) (eq. 3, nonlinear in the states) is smooth except where the roll
 *   crosses the bank (|tan(phi_r - phi_t)|): the window is cut at quarter
 *   periods and at those crossings (the periodic part's, known in closed
 *   form, moved by Newton on the whole state), and each piece is
 *   integrated by Gauss-Legendre;
 * - max |y| over the window: the quadrature nodes are the samples, and each
 *   local maximum near the largest is refined by Brent's minimiser.
 */
#include "core/fra.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/exact.h"
#include "core/fra_int.h"

/* A sampled local maximum of |y| within this share of the largest so far
 * may hide the true peak: refine it. */
#define PEAK_CANDIDATE 0.02

struct exc {
	const zmp_exact *e;
	const zmp_fra_system *sys;
	zmp_exact_pt pt;
	double w;
	long evals;
	int failed;
	zmp_err *err;
};

/* y at T from the exact state; 0 or -1 (the reason in c->err). */
static int
ex_y(struct exc *c, double t, double *sn_out, double *cs_out, double *y)
{
	const zmp_fra_system *s = c->sys;
	double z[ZMP_EXACT_MAX_STATE], x[ZMP_EXACT_MAX_STATE], dx[ZMP_EXACT_MAX_STATE];
	double sn, cs;
	int i;

	sincos(c->w * t, &sn, &cs);
	exact_state(c->e, &c->pt, t, sn, cs, z);
	for (i = 0; i < s->n; i++)
		x[i] = s->x0[i] + z[i];
	c->evals++;
	if (sn_out) {
		*sn_out = sn;
		*cs_out = cs;
	}
	if (s->eval(s->ctx, t, x, s->u0 + s->u_amp * sn, dx, y, c->err) != 0) {
		c->failed = 1;
		return -1;
	}
	return 0;
}

static double
ex_negabs(double t, void *p)
{
	struct exc *c = p;
	double y;

	if (c->failed || ex_y(c, t, NULL, NULL, &y) != 0)
		return 0;
	return -fabs(y);
}

/* The kinks of y in [A, B): where the state's closed form crosses the kink
 * level.  The periodic part is A sin(wt + theta) + offset, whose crossings
 * are known; Newton on the whole state then adds the transient's shift
 * (tiny after the settle rule, but exact either way).  Fills at most MAX
 * times, ascending; returns the count. */
static int
kinks(struct exc *c, double a, double b, double *out, int max)
{
	const zmp_fra_system *s = c->sys;
	int k = s->kink_state, n = 0, j, per;
	double A = hypot(c->pt.xr[k], c->pt.xi[k]), th = atan2(c->pt.xi[k], c->pt.xr[k]);
	double L = s->kink_level - s->x0[k], w = c->w, T = 2 * M_PI / w, base[2];

	if (!(A > 0) || !(fabs(L) < A))
		return 0;
	/* w t + th = asin(L/A) or pi - asin(L/A), modulo 2 pi */
	base[0] = (asin(L / A) - th) / w;
	base[1] = (M_PI - asin(L / A) - th) / w;
	for (per = (int)floor((a - fmax(base[0], base[1])) / T) - 1; n < max; per++) {
		double tc[2];
		int m;
		for (m = 0; m < 2; m++) {
			double t = base[m] + per * T;
			for (j = 0; j < 4; j++) {   /* Newton; the slope from the periodic part */
				double g = exact_state_one(c->e, &c->pt, t, k) - L;
				double dg = w * A * cos(w * t + th), dt;
				if (dg == 0)
					break;
				dt = g / dg;
				t -= dt;
				if (fabs(dt) <= 1e-14 * T)
					break;
			}
			tc[m] = t;
		}
		if (tc[0] > tc[1]) {
			double x = tc[0];
			tc[0] = tc[1];
			tc[1] = x;
		}
		if (tc[0] >= b)
			break;
		for (m = 0; m < 2 && n < max; m++)
			if (tc[m] > a && tc[m] < b && (n == 0 || tc[m] > out[n - 1]))
				out[n++] = tc[m];
	}
	return n;
}

/* Peak bookkeeping over the ordered samples of |y|. */
struct peak {
	gsl_min_fminimizer *mn;
	double t[3], y[3];
	int ns;
	double best;
	double T;
};

static void
peak_refine(struct peak *pk, struct exc *c)
{
	gsl_function F = { ex_negabs, c };
	double a = pk->t[0], m = pk->t[1], b = pk->t[2];
	int it;

	if (gsl_min_fminimizer_set_with_values(pk->mn, &F, m, -pk->y[1], a, -pk->y[0],
	                                       b, -pk->y[2]) != GSL_SUCCESS)
		return;
	for (it = 0; it < 100 && !c->failed; it++) {
		if (gsl_min_fminimizer_iterate(pk->mn) != GSL_SUCCESS)
			break;
		if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(pk->mn),
		                          gsl_min_fminimizer_x_upper(pk->mn),
		                          1e-6 * pk->T, 0) == GSL_SUCCESS)
			break;
	}
	if (-gsl_min_fminimizer_f_minimum(pk->mn) > pk->best)
		pk->best = -gsl_min_fminimizer_f_minimum(pk->mn);
}

static void
peak_add(struct peak *pk, struct exc *c, double t, double y)
{
	y = fabs(y);
	if (y > pk->best)
		pk->best = y;
	if (pk->ns == 3) {
		pk->t[0] = pk->t[1]; pk->y[0] = pk->y[1];
		pk->t[1] = pk->t[2]; pk->y[1] = pk->y[2];
		pk->ns = 2;
	}
	pk->t[pk->ns] = t;
	pk->y[pk->ns] = y;
	pk->ns++;
	if (pk->ns == 3 && pk->y[1] >= pk->y[0] && pk->y[1] >= pk->y[2] &&
	    (pk->y[1] > pk->y[0] || pk->y[1] > pk->y[2]) &&
	    pk->y[1] >= (1 - PEAK_CANDIDATE) * pk->best)
		peak_refine(pk, c);
}

/* Gauss-Legendre over [A, B]: adds to *R, *I and feeds the peak search. */
static int
piece(struct exc *c, struct peak *pk, double a, double b, double *R, double *Im)
{
	int i, n = exact_gl_order(c->e);

	if (!(b > a))
		return 0;
	for (i = 0; i < n; i++) {
		double t, wt, sn, cs, y;
		exact_gl_node(c->e, a, b, i, &t, &wt);
		if (ex_y(c, t, &sn, &cs, &y) != 0)
			return -1;
		*R += wt * y * sn;
		*Im += wt * y * cs;
		peak_add(pk, c, t, y);
		if (c->failed)
			return -1;
	}
	return 0;
}

/* One quarter period [A, B], cut at the kinks inside it (KT[*KI..NK),
 * ascending, consumed as they are passed). */
static int
quarter(struct exc *c, struct peak *pk, double a, double b, const double *kt,
        int nk, int *ki, double *R, double *Im)
{
	while (*ki < nk && kt[*ki] <= a)
		(*ki)++;
	while (*ki < nk && kt[*ki] < b) {
		if (piece(c, pk, a, kt[*ki], R, Im) != 0)
			return -1;
		a = kt[(*ki)++];
	}
	return piece(c, pk, a, b, R, Im);
}

/* The trace: the exact state at t = 0, dt, 2 dt, ... to T_END. */
static void
ex_samples(struct exc *c, const zmp_fra_opts *o, double t_end)
{
	const zmp_fra_system *s = c->sys;
	double z[ZMP_EXACT_MAX_STATE], x[ZMP_EXACT_MAX_STATE];
	long k;
	int i;

	for (k = 0;; k++) {
		double t = k * o->sample_dt, sn, cs;
		if (t > t_end * (1 + 1e-12))
			break;
		sincos(c->w * t, &sn, &cs);
		exact_state(c->e, &c->pt, t, sn, cs, z);
		for (i = 0; i < s->n; i++)
			x[i] = s->x0[i] + z[i];
		o->sample(o->sample_ctx, t, x, s->u0 + s->u_amp * sn);
	}
}

int
fra_run_exact(zmp_fra_ws *ws, const zmp_exact *e, const zmp_fra_system *sys,
              double f, const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err)
{
	struct exc c;
	struct peak pk;
	int nk = 0, ki = 0;
	double T = 1 / f, TN = o->cycles * T, t_s, t_e, R = 0, Im = 0, y;
	int q, nq = 4 * o->cycles;

	memset(&c, 0, sizeof c);
	memset(&pk, 0, sizeof pk);
	c.e = e;
	c.sys = sys;
	c.w = 2 * M_PI * f;
	c.err = err;
	if (o->sample && !(o->sample_dt > 0))
		return zmp_err_set(err, ZMP_ECOMPUTE, "internal: sample_dt must be > 0");
	if (exact_point(e, c.w, sys->u_amp, &c.pt, err) != 0)
		return -1;
	t_s = fra_settle_start(f, o->settle, o->settle_time);
	t_e = t_s + TN;
	if (o->sample)
		ex_samples(&c, o, t_e);
	if (o->cancel && atomic_load_explicit(o->cancel, memory_order_relaxed))
		return zmp_err_set(err, ZMP_ECANCEL, "cancelled");

	pk.T = T;
	pk.mn = ws->mn;
	if (sys->has_kink) {
		/* two a period, and one more at each end */
		int max = 2 * o->cycles + 4;
		if (max > ws->ktcap) {
			double *p = realloc(ws->kt, max * sizeof *p);
			if (p == NULL)
				return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
			ws->kt = p;
			ws->ktcap = max;
		}
		nk = kinks(&c, t_s, t_e, ws->kt, max);
	}
	if (ex_y(&c, t_s, NULL, NULL, &y) != 0)
		goto fail;
	peak_add(&pk, &c, t_s, y);
	/* Whole quarter periods from t_s, where the input's phase is zero: a
	 * quarter holds a lobe of sin or cos, which the rule resolves. */
	for (q = 0; q < nq; q++) {
		double a = t_s + q * (T / 4), b = q + 1 == nq ? t_e : t_s + (q + 1) * (T / 4);
		if (quarter(&c, &pk, a, b, ws->kt, nk, &ki, &R, &Im) != 0)
			goto fail;
		if ((q & 15) == 15 && o->cancel &&
		    atomic_load_explicit(o->cancel, memory_order_relaxed))
			return zmp_err_set(err, ZMP_ECANCEL, "cancelled");
	}
	if (ex_y(&c, t_e, NULL, NULL, &y) != 0)
		goto fail;
	peak_add(&pk, &c, t_e, y);
	if (c.failed)
		goto fail;

	out->re = 2.0 / (sys->u_amp * TN) * R;
	out->im = 2.0 / (sys->u_amp * TN) * Im;
	out->peak = pk.best;
	out->t_start = t_s;
	out->t_end = t_e;
	out->steps = 0;
	out->evals = c.evals;
	return 0;
fail:
	if (err && err->cls == ZMP_OK)
		zmp_err_set(err, ZMP_ECOMPUTE, "the model could not be evaluated");
	return -1;
}
