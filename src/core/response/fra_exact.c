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
 *   crosses the bank (|tan(phi_r - phi_t)|), and each smooth piece of at
 *   most a quarter period is integrated by Gauss-Legendre.  The crossings
 *   are the periodic part's, known in closed form, moved by Newton on the
 *   whole state.  Settled, they sit on the periodic part's grid, so the
 *   pieces between them come in two lengths and their nodes' states follow
 *   from a table by rotation (grid_window); else the window is cut at
 *   quarter periods and at the crossings themselves;
 * - max |y_zmp| over the window: the quadrature nodes are the samples, and
 *   each local maximum near the largest is refined by Brent's minimiser
 *   (on the grid, once per phase of the grid: struct peak); the other
 *   correlated outputs' (y_cop's) largest sample is refined at the end;
 * - the watched outputs (wheel lift) from t = 0: samples every 1/16 period
 *   through the settling time, then the quadrature nodes, each local
 *   maximum above half the level refined at its parabola's vertex.
 */
#include "core/response/fra.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "core/response/exact.h"
#include "core/response/fra_int.h"

/* A sampled local maximum of |y| within this share of the largest so far
 * may hide the true peak: refine it. */
#define PEAK_CANDIDATE 0.02

/* The watch's last three samples. */
struct exwatch {
	fra_window win;
	double first[ZMP_FRA_MAX_OUT], max[ZMP_FRA_MAX_OUT];
};

/* The nodes of a piece [a, a + len] relative to a: their offsets and
 * weights, sin/cos of w times the offset and the modes' factors over the
 * offset.  A node's state then follows from the piece's start by rotation,
 * with no sincos or exp of its own (most of what an evaluation costs
 * here).  The window's pieces come in a few lengths only (quarter periods;
 * the halves between two kinks of a settled response), one table each. */
struct extable {
	double len;
	double tau[ZMP_EXACT_GL_MAX], wt[ZMP_EXACT_GL_MAX];
	double rs[ZMP_EXACT_GL_MAX], rc[ZMP_EXACT_GL_MAX];
	zmp_exact_ex rot[ZMP_EXACT_GL_MAX];
};
#define EX_NTABLES 4
struct extables {
	int n;
	struct extable tb[EX_NTABLES];
};

struct exc {
	const zmp_exact *e;
	const zmp_fra_system *sys;
	double w, quarter;   /* rad/s; T/4, s */
	int ncorr, nout;
	struct exwatch wa;
	long evals;
	int failed;
	zmp_err *err;
	/* last, and not cleared per point (4 kB each): exact_point fills pt,
	 * ex_table tabs */
	zmp_exact_pt pt;
	struct extables tabs;
};

static int ex_y(struct exc *c, double t, double *sn_out, double *cs_out, double *y);

/* A sample of every output at T, in time order, for the watch. */
static int
exw_add(struct exc *c, double t, const double *y)
{
	struct exwatch *wa = &c->wa;
	double yv[ZMP_FRA_MAX_OUT];
	int k, nc = c->ncorr;

	if (c->sys->nwatch <= 0)
		return 0;
	fra_window_push(&wa->win, t, y, c->nout, nc);
	for (k = 0; fra_window_mid_top(&wa->win) > 0.5 && k < c->sys->nwatch; k++) {
		double tv;
		if (wa->first[k] >= 0 || !fra_window_vertex(&wa->win, nc + k, 0.5, 1, &tv))
			continue;
		if (ex_y(c, tv, NULL, NULL, yv) != 0)
			return -1;
		fra_watch_note(c->sys->nwatch, nc, wa->first, wa->max, tv, yv, 0, NULL);
	}
	{
		double tp = 0;
		const double *yp = NULL;
		fra_window_prev(&wa->win, &tp, &yp);
		fra_watch_note(c->sys->nwatch, nc, wa->first, wa->max, t, y, tp, yp);
	}
	return 0;
}

/* The outputs at T from the state's parts there: sin/cos of w T and the
 * modes' factors.  0 or -1 (the reason in c->err). */
static int
ex_eval(struct exc *c, double t, double sn, double cs, const zmp_exact_ex *ex, double *y)
{
	const zmp_fra_system *s = c->sys;
	double z[ZMP_EXACT_MAX_STATE], x[ZMP_EXACT_MAX_STATE], dx[ZMP_EXACT_MAX_STATE];
	int i;

	exact_state_ex(&c->pt, sn, cs, ex, z);
	for (i = 0; i < s->n; i++)
		x[i] = s->x0[i] + z[i];
	c->evals++;
	if (s->eval(s->ctx, t, x, s->u0 + s->u_amp * sn, dx, y, c->err) != 0) {
		c->failed = 1;
		return -1;
	}
	return 0;
}

/* The outputs at T (sin/cos of w T too, when asked). */
static int
ex_y(struct exc *c, double t, double *sn_out, double *cs_out, double *y)
{
	zmp_exact_ex ex;
	double sn, cs;

	sincos(c->w * t, &sn, &cs);
	exact_modes(c->e, &c->pt, t, &ex);
	if (sn_out) {
		*sn_out = sn;
		*cs_out = cs;
	}
	return ex_eval(c, t, sn, cs, &ex, y);
}

/* The node table of pieces of length LEN (struct extable), made on first
 * use; NULL when the cache is full. */
static const struct extable *
ex_table(struct exc *c, double len)
{
	struct extables *q = &c->tabs;
	struct extable *tb;
	int i, n = exact_gl_order(c->e);

	for (i = 0; i < q->n; i++)
		if (q->tb[i].len == len)
			return &q->tb[i];
	if (q->n == EX_NTABLES)
		return NULL;
	tb = &q->tb[q->n++];
	tb->len = len;
	for (i = 0; i < n; i++) {
		exact_gl_node(c->e, 0, len, i, &tb->tau[i], &tb->wt[i]);
		sincos(c->w * tb->tau[i], &tb->rs[i], &tb->rc[i]);
		exact_modes(c->e, &c->pt, tb->tau[i], &tb->rot[i]);
	}
	return tb;
}


/* The kinks of y in [A, B): where the state's closed form crosses the kink
 * level.  The periodic part is A sin(wt + theta) + offset, whose crossings
 * are known; Newton on the whole state then adds the transient's shift
 * (tiny after the settle rule, but exact either way).  Fills at most MAX
 * times, ascending; returns the count. */
static int
kinks(struct exc *c, double a, double b, double *out, double *nom, int max)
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
		double tc[2], tn[2];
		int m;
		for (m = 0; m < 2; m++) {
			double t = base[m] + per * T;
			tn[m] = t;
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
			x = tn[0];
			tn[0] = tn[1];
			tn[1] = x;
		}
		if (tc[0] >= b)
			break;
		for (m = 0; m < 2 && n < max; m++)
			if (tc[m] > a && tc[m] < b && (n == 0 || tc[m] > out[n - 1])) {
				nom[n] = tn[m];
				out[n++] = tc[m];
			}
	}
	return n;
}

/* Peak bookkeeping over the ordered samples of |y| of one output. */
#define PEAK_CLASSES 8
struct peak {
	gsl_min_fminimizer *mn;
	struct exc *c;
	int out;            /* the output followed */
	int defer;          /* refine only the best candidate, at the end */
	double t[3], y[3];
	int ns;
	double best;
	double T;
	double tref;           /* the minimiser's origin (peak_refine) */
	double bt[3], by[3];   /* defer: the best candidate's samples */
	int has_best;
	/* The window on the kinks' grid (grid_window): a candidate at the same
	 * phase of the grid as one refined before peaks at the same offset
	 * from its middle sample, up to the transient's shift (<= 1e-7 T
	 * there, so one evaluation at that offset is within (2 pi 1e-7)^2 / 2
	 * of the refined value): no minimiser for it. */
	int reuse;
	double t0;
	int ncls;
	double cls_phase[PEAK_CLASSES], cls_dt[PEAK_CLASSES];
};

static double
ex_negabs(double t, void *p)
{
	struct peak *pk = p;
	double y[ZMP_FRA_MAX_OUT];

	if (pk->c->failed || ex_y(pk->c, pk->tref + t, NULL, NULL, y) != 0)
		return 0;
	return -fabs(y[pk->out]);
}

/* Brent's minimiser on -|y| bracketed by the samples T[0..2], Y: the best
 * value into pk->best; the time of the maximum, or T[1] if none.  It runs
 * on the time from T[1]: GSL's Brent steps no finer than sqrt(eps) |x|, so
 * on t itself, tens of seconds into a run, it could not shrink the bracket
 * below the 1e-6 T asked for and spent its 100 iterations. */
static double
peak_refine(struct peak *pk, const double *t, const double *y)
{
	gsl_function F = { ex_negabs, pk };
	int it;

	pk->tref = t[1];
	if (gsl_min_fminimizer_set_with_values(pk->mn, &F, 0, -y[1], t[0] - t[1], -y[0],
	                                       t[2] - t[1], -y[2]) != GSL_SUCCESS)
		return t[1];
	for (it = 0; it < 100 && !pk->c->failed; it++) {
		if (gsl_min_fminimizer_iterate(pk->mn) != GSL_SUCCESS)
			break;
		if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(pk->mn),
		                          gsl_min_fminimizer_x_upper(pk->mn),
		                          1e-6 * pk->T, 0) == GSL_SUCCESS)
			break;
	}
	if (-gsl_min_fminimizer_f_minimum(pk->mn) > pk->best)
		pk->best = -gsl_min_fminimizer_f_minimum(pk->mn);
	return pk->tref + gsl_min_fminimizer_x_minimum(pk->mn);
}

/* A candidate (pk->t, pk->y) refined: by its grid phase's offset when one
 * is known (struct peak), else by the minimiser. */
static void
peak_candidate(struct peak *pk)
{
	double ph = 0, tm, y[ZMP_FRA_MAX_OUT];
	int i;

	if (pk->reuse) {
		ph = fmod(pk->t[1] - pk->t0, pk->T);
		if (ph < 0)
			ph += pk->T;
		for (i = 0; i < pk->ncls; i++) {
			if (fabs(ph - pk->cls_phase[i]) > 1e-9 * pk->T)
				continue;
			if (ex_y(pk->c, pk->t[1] + pk->cls_dt[i], NULL, NULL, y) == 0 &&
			    fabs(y[pk->out]) > pk->best)
				pk->best = fabs(y[pk->out]);
			return;
		}
	}
	tm = peak_refine(pk, pk->t, pk->y);
	if (pk->reuse && pk->ncls < PEAK_CLASSES) {
		pk->cls_phase[pk->ncls] = ph;
		pk->cls_dt[pk->ncls++] = tm - pk->t[1];
	}
}

static void
peak_add(struct peak *pk, double t, double y)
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
	if (!(pk->ns == 3 && pk->y[1] >= pk->y[0] && pk->y[1] >= pk->y[2] &&
	      (pk->y[1] > pk->y[0] || pk->y[1] > pk->y[2])))
		return;
	if (pk->defer) {
		if (!pk->has_best || pk->y[1] > pk->by[1]) {
			memcpy(pk->bt, pk->t, sizeof pk->bt);
			memcpy(pk->by, pk->y, sizeof pk->by);
			pk->has_best = 1;
		}
	} else if (pk->y[1] >= (1 - PEAK_CANDIDATE) * pk->best) {
		peak_candidate(pk);
	}
}

/* A deferred peak's refinement of its best candidate. */
static void
peak_finish(struct peak *pk)
{
	if (pk->defer && pk->has_best)
		peak_refine(pk, pk->bt, pk->by);
}

/* Gauss-Legendre over [A, B]: adds to R[k], I[k] for every correlated
 * output and feeds the peak search and the watch.  Q: the node table of
 * B - A's length (the nodes by rotation), or NULL. */
static int
piece(struct exc *c, struct peak *pk, double a, double b, const struct extable *q,
      double *R, double *Im)
{
	int i, k, n = exact_gl_order(c->e), whole = q != NULL;
	double sa = 0, ca = 0;
	zmp_exact_ex exa;

	if (!(b > a))
		return 0;
	if (whole) {
		sincos(c->w * a, &sa, &ca);
		exact_modes(c->e, &c->pt, a, &exa);
	}
	for (i = 0; i < n; i++) {
		double t, wt, sn, cs, y[ZMP_FRA_MAX_OUT];
		if (whole) {
			zmp_exact_ex ex;
			t = a + q->tau[i];
			wt = q->wt[i];
			sn = sa * q->rc[i] + ca * q->rs[i];
			cs = ca * q->rc[i] - sa * q->rs[i];
			exact_modes_shift(&c->pt, &exa, &q->rot[i], &ex);
			if (ex_eval(c, t, sn, cs, &ex, y) != 0)
				return -1;
		} else {
			exact_gl_node(c->e, a, b, i, &t, &wt);
			if (ex_y(c, t, &sn, &cs, y) != 0)
				return -1;
		}
		for (k = 0; k < c->ncorr; k++) {
			R[k] += wt * y[k] * sn;
			Im[k] += wt * y[k] * cs;
			peak_add(&pk[k], t, y[k]);
		}
		if (c->failed || exw_add(c, t, y) != 0)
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
	int whole = 1;

	while (*ki < nk && kt[*ki] < b) {
		if (piece(c, pk, a, kt[*ki], NULL, R, Im) != 0)
			return -1;
		a = kt[(*ki)++];
		whole = 0;
	}
	return piece(c, pk, a, b, whole ? ex_table(c, c->quarter) : NULL, R, Im);
}

/* [A, B] in pieces of at most a quarter period, each by the table of its
 * length when USE_TABLE (the pieces between kinks) or directly. */
static int
pieces(struct exc *c, struct peak *pk, double a, double b, int use_table,
       double *R, double *Im)
{
	int j, n = (int)ceil((b - a) / c->quarter - 1e-9);
	double h;

	if (!(b > a))
		return 0;
	if (n < 1)
		n = 1;
	h = (b - a) / n;
	for (j = 0; j < n; j++) {
		double lo = a + j * h, hi = j + 1 == n ? b : a + (j + 1) * h;
		if (piece(c, pk, lo, hi, use_table ? ex_table(c, h) : NULL, R, Im) != 0)
			return -1;
	}
	return 0;
}

/* The window when its kinks KT (NK, from kinks(), NOM their periodic
 * part's) sit on the periodic part's grid: the pieces between two kinks
 * then have two lengths only, H1 and T - H1, and their nodes come from two
 * tables by rotation; only the first and the last (from T_S to the first
 * kink, from the last to T_E) are evaluated directly.  A kink the
 * transient has moved by D off the grid falls D inside a piece, an error of
 * order (D/T)^2 of the integral: used while D <= GRID_SLACK T (1e-14),
 * else 0 and the caller cuts the window at the kinks themselves. */
#define GRID_SLACK 1e-7
static int
grid_window(struct exc *c, struct peak *pk, double t_s, double t_e, double T,
            const double *kt, const double *nom, int nk, double *R, double *Im)
{
	double g, h1, len[2];
	int j, m;

	if (nk < 3)
		return 0;
	for (j = 0; j < nk; j++)
		if (!(fabs(kt[j] - nom[j]) <= GRID_SLACK * T))
			return 0;
	h1 = nom[1] - nom[0];
	len[0] = h1;
	len[1] = T - h1;
	if (!(h1 > 0 && h1 < T))
		return 0;
	pk[0].reuse = 1;
	pk[0].t0 = nom[0];
	if (pieces(c, pk, t_s, nom[0], 0, R, Im) != 0)
		return -1;
	g = nom[0];
	for (m = 0; g + len[m] <= t_e - GRID_SLACK * T; m ^= 1) {
		if (pieces(c, pk, g, g + len[m], 1, R, Im) != 0)
			return -1;
		g += len[m];
	}
	if (pieces(c, pk, g, t_e, 0, R, Im) != 0)
		return -1;
	return 1;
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

/* The watch through the settling time [0, T_S): samples every 1/16 period
 * (a local maximum near the level is refined, exw_add). */
static int
ex_watch_settle(struct exc *c, double T, double t_s, const zmp_fra_opts *o,
                double stop_share)
{
	double y[ZMP_FRA_MAX_OUT];
	long k, nk = (long)ceil(t_s / (T / 16) - 1e-9);

	if (c->sys->nwatch <= 0)
		return 0;
	for (k = 0; k < nk; k++) {
		/* once a period, the transient's share: below STOP_SHARE nothing
		 * more can cross (see fra_run_exact) */
		if (stop_share > 0 && k % 16 == 0 && k > 0 &&
		    exact_transient_share(c->e, &c->pt, k * (T / 16)) < stop_share)
			break;
		if (ex_y(c, k * (T / 16), NULL, NULL, y) != 0 || exw_add(c, k * (T / 16), y) != 0)
			return -1;
		if (fra_stop_now(o, c->wa.first, c->sys->nwatch))
			return 1;
	}
	return 0;
}

/* The settling's watch after the window's, when nothing stops the run:
 * then the window's largest margin m bounds how far the transient must
 * reach, and sampling the settling can stop once the transient's share of
 * the response is below (1 - m) / 20.  The margins' dynamic parts are
 * (nearly) linear in the states, so a share d changes them by about d times
 * their own amplitude, itself below 1 + m: 20 leaves a margin of ten for
 * phases and eq. 3's small nonlinearity.  A margin of the window at 1 or
 * beyond leaves the whole settling to be sampled.  The first crossing is
 * the settling's if it has one, else the window's. */
static int
ex_watch_late(struct exc *c, double T, double t_s, const zmp_fra_opts *o)
{
	struct exwatch win = c->wa;
	double m = 0;
	int k;

	if (c->sys->nwatch <= 0)
		return 0;
	for (k = 0; k < c->sys->nwatch; k++)
		if (win.max[k] > m)
			m = win.max[k];
	memset(&c->wa, 0, sizeof c->wa);
	for (k = 0; k < ZMP_FRA_MAX_OUT; k++)
		c->wa.first[k] = -1;
	if (ex_watch_settle(c, T, t_s, o, m < 1 ? (1 - m) / 20 : 0) < 0)
		return -1;
	for (k = 0; k < ZMP_FRA_MAX_OUT; k++) {
		if (c->wa.first[k] < 0)
			c->wa.first[k] = win.first[k];
		if (win.max[k] > c->wa.max[k])
			c->wa.max[k] = win.max[k];
	}
	return 0;
}

/* max over states of the change over the last period, in response
 * amplitudes (doc/physics.md §11). */
static double
ex_residual(struct exc *c, double t_e, double T)
{
	double z1[ZMP_EXACT_MAX_STATE], z0[ZMP_EXACT_MAX_STATE], sn, cs, r = 0;
	int i;

	sincos(c->w * t_e, &sn, &cs);
	exact_state(c->e, &c->pt, t_e, sn, cs, z1);
	sincos(c->w * (t_e - T), &sn, &cs);
	exact_state(c->e, &c->pt, t_e - T, sn, cs, z0);
	for (i = 0; i < c->sys->n; i++)
		if (fabs(z1[i] - z0[i]) / c->sys->scale[i] > r)
			r = fabs(z1[i] - z0[i]) / c->sys->scale[i];
	return r;
}

/* The run's results: G of each correlated output over the window of TN
 * (whole periods T) from T_S, the peaks (PK, one per correlated output), the watch, the residual. */
static void
ex_result(struct exc *c, const struct peak *pk, const double *R, const double *Im,
          double t_s, double T, double TN, zmp_fra_result *out)
{
	const zmp_fra_system *sys = c->sys;
	double t_e = t_s + TN;
	int k;

	memset(out, 0, sizeof *out);
	for (k = 0; k < c->ncorr; k++) {
		out->yre[k] = 2.0 / (sys->u_amp * TN) * R[k];
		out->yim[k] = 2.0 / (sys->u_amp * TN) * Im[k];
		out->ypeak[k] = pk[k].best;
	}
	for (k = 0; k < ZMP_FRA_MAX_OUT; k++) {
		out->watch_t[k] = c->wa.first[k];
		out->watch_max[k] = c->wa.max[k];
	}
	out->residual = ex_residual(c, t_e, T);
	out->re = out->yre[0];
	out->im = out->yim[0];
	out->peak = pk[0].best;
	out->t_start = t_s;
	out->t_end = t_e;
	out->steps = 0;
	out->evals = c->evals;
}

int
fra_run_exact(zmp_fra_ws *ws, const zmp_exact *e, const zmp_fra_system *sys,
              double f, const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err)
{
	struct exc c;
	struct peak pk[ZMP_FRA_MAX_OUT];
	int nk = 0, ki = 0, k, ws_rc;
	double T = 1 / f, TN = o->cycles * T, t_s, t_e, y[ZMP_FRA_MAX_OUT];
	double R[ZMP_FRA_MAX_OUT] = { 0 }, Im[ZMP_FRA_MAX_OUT] = { 0 };
	int q, nq = 4 * o->cycles, gw;

	memset(&c, 0, offsetof(struct exc, pt));
	c.tabs.n = 0;
	memset(pk, 0, sizeof pk);
	c.e = e;
	c.sys = sys;
	c.w = 2 * M_PI * f;
	c.err = err;
	c.ncorr = sys->ncorr > 0 ? sys->ncorr : 1;
	c.nout = c.ncorr + (sys->nwatch > 0 ? sys->nwatch : 0);
	if (c.nout > ZMP_FRA_MAX_OUT)
		return zmp_err_set(err, ZMP_ECOMPUTE, "internal: too many outputs");
	for (k = 0; k < ZMP_FRA_MAX_OUT; k++)
		c.wa.first[k] = -1;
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
	/* A watch that stops the run at its first crossing looks at the
	 * settling first; else the window goes first (ex_watch_late: a run
	 * asked only for several crossings, stop_all, is not cut short here -
	 * the closed form is cheap, and the late watch's first crossings are
	 * the same) */
	ws_rc = o->stop_watch ? ex_watch_settle(&c, T, t_s, o, 0) : 0;
	if (ws_rc < 0) {
		if (err && err->cls == ZMP_OK)
			zmp_err_set(err, ZMP_ECOMPUTE, "the model could not be evaluated");
		return -1;
	}
	if (ws_rc > 0) {   /* stopped at a watched crossing */
		memset(out, 0, sizeof *out);
		for (k = 0; k < ZMP_FRA_MAX_OUT; k++) {
			out->watch_t[k] = c.wa.first[k];
			out->watch_max[k] = c.wa.max[k];
		}
		out->stopped = 1;
		out->evals = c.evals;
		return 0;
	}

	/* y_zmp's peak (the margin's) refined at every candidate near the
	 * largest; the other outputs' (y_cop's, peak_ltr) at their best */
	for (k = 0; k < c.ncorr; k++) {
		pk[k].T = T;
		pk[k].mn = ws->mn;
		pk[k].c = &c;
		pk[k].out = k;
		pk[k].defer = k > 0;
	}
	c.quarter = T / 4;
	if (sys->has_kink) {
		/* two a period, and one more at each end */
		int max = 2 * o->cycles + 4;
		if (2 * max > ws->ktcap) {    /* the kinks, then their grid's */
			double *p = realloc(ws->kt, 2 * max * sizeof *p);
			if (p == NULL)
				return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
			ws->kt = p;
			ws->ktcap = 2 * max;
		}
		nk = kinks(&c, t_s, t_e, ws->kt, ws->kt + max, max);
	}
	if (ex_y(&c, t_s, NULL, NULL, y) != 0 || exw_add(&c, t_s, y) != 0)
		goto fail;
	for (k = 0; k < c.ncorr; k++)
		peak_add(&pk[k], t_s, y[k]);
	/* Settled kinks on their grid: pieces between them (grid_window);
	 * else whole quarter periods from t_s, where the input's phase is zero
	 * (a quarter holds a lobe of sin or cos, which the rule resolves), cut
	 * at the kinks themselves. */
	gw = grid_window(&c, pk, t_s, t_e, T, ws->kt, ws->kt + (2 * o->cycles + 4), nk, R, Im);
	if (gw < 0)
		goto fail;
	for (q = 0; !gw && q < nq; q++) {
		double a = t_s + q * (T / 4), b = q + 1 == nq ? t_e : t_s + (q + 1) * (T / 4);
		if (quarter(&c, pk, a, b, ws->kt, nk, &ki, R, Im) != 0)
			goto fail;
		if ((q & 15) == 15 && o->cancel &&
		    atomic_load_explicit(o->cancel, memory_order_relaxed))
			return zmp_err_set(err, ZMP_ECANCEL, "cancelled");
	}
	if (ex_y(&c, t_e, NULL, NULL, y) != 0 || exw_add(&c, t_e, y) != 0)
		goto fail;
	for (k = 0; k < c.ncorr; k++) {
		peak_add(&pk[k], t_e, y[k]);
		peak_finish(&pk[k]);
	}
	if (c.failed || (!o->stop_watch && ex_watch_late(&c, T, t_s, o) != 0))
		goto fail;

	ex_result(&c, pk, R, Im, t_s, T, TN, out);
	return 0;
fail:
	if (err && err->cls == ZMP_OK)
		zmp_err_set(err, ZMP_ECOMPUTE, "the model could not be evaluated");
	return -1;
}
