/* sweep_refine.c - a sweep's peak and notch located between its grid
 * points (sweep.h: sweep_refine, doc/physics.md §4.10).
 *
 * A parabola through three grid points is not enough (on the unladen
 * example it puts the notch 0.017 Hz from where it is), so GSL's Brent
 * minimiser is bracketed by the grid extreme's two neighbours and
 * evaluates the response itself: single runs exactly as a sweep point's
 * (sweep_fra_settled) for simulated points, |G_lin(jw)| for the preview.
 */
#include "core/analysis/sweep.h"

#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/sweep_int.h"

/* doc/physics.md §4.10: the bracket's width relative to its frequency */
#define REFINE_REL 1e-4
/* Brent's bracket shrinks at least by the golden section every other
 * step: 1e-4 from a grid spacing of up to a decade is well under 60 */
#define REFINE_MAX_ITER 100

struct refine_ctx {
	zmp_sweep *s;
	zmp_fra_ws *ws;         /* for the simulated runs */
	int simulated;          /* runs, else |G_lin(jw)| (the preview) */
	double sign;            /* -1 for a peak: the minimiser minimises */
	double floor_x[ZMP_MAX_STATE], floor_y;
	int bad;                /* a run failed or was left out */
	int runs;
};

/* One run at F as a sweep point's, its scales from the analytic response
 * at F with the grid's floors (doc/physics.md §4.5).  The gain in dB, or
 * NAN when the run fails, spins or does not settle (doc/physics.md §11). */
static double
simulated_gain(struct refine_ctx *c, double f, double complex *X, double complex Y,
               double complex C)
{
	zmp_sweep *s = c->s;
	double xs[ZMP_MAX_STATE], ys, cs, amp = s->res.test.steer_amplitude;
	zmp_fra_result fr;
	zmp_err e;
	int j;

	for (j = 0; j < s->model.n; j++) {
		xs[j] = cabs(X[j]) * amp;
		if (xs[j] < 1e-6 * c->floor_x[j] || xs[j] == 0)
			xs[j] = c->floor_x[j] > 0 ? 1e-6 * c->floor_x[j] : 1e-12;
	}
	ys = cabs(Y) * amp;
	if (ys < 1e-6 * c->floor_y || ys == 0)
		ys = c->floor_y > 0 ? 1e-6 * c->floor_y : 1e-12;
	cs = fmax(cabs(C) * amp, 1e-12);
	if (sweep_fra_settled(s, c->ws, f, xs, ys, cs, &fr, &e) != 0 || fr.stopped ||
	    !(fr.residual <= SETTLED_RESIDUAL) || !isfinite(fr.re) || !isfinite(fr.im) ||
	    (fr.re == 0 && fr.im == 0))
		return NAN;
	return 20 * log10(hypot(fr.re, fr.im));
}

/* The minimiser's function: the gain at F (Hz), negated for a peak. */
static double
refine_eval(double f, void *arg)
{
	struct refine_ctx *c = arg;
	double complex X[ZMP_MAX_STATE], Y, C;
	double g = NAN;

	c->runs++;
	if (sweep_analytic(c->s, 2 * M_PI * f, X, &Y, &C) == 0)
		g = c->simulated ? simulated_gain(c, f, X, Y, C) : 20 * log10(cabs(Y));
	if (!isfinite(g)) {
		c->bad = 1;
		return GSL_NAN;   /* the minimiser stops with GSL_EBADFUNC */
	}
	return c->sign * g;
}

/* Record RF in S's results (the oldest goes when they are full). */
static void
refine_store(zmp_sweep *s, const zmp_refined *rf)
{
	zmp_vehicle_result *r = &s->res;

	pthread_mutex_lock(&s->lock);
	if (r->nrefined == ZMP_MAX_REFINED) {
		memmove(&r->refined[0], &r->refined[1], (ZMP_MAX_REFINED - 1) * sizeof r->refined[0]);
		r->nrefined--;
	}
	r->refined[r->nrefined++] = *rf;
	pthread_mutex_unlock(&s->lock);
}

/* 1 if V's grid extreme I (PEAK: a maximum) is to be refined: not at a
 * band edge, its neighbours included and in its state, not made already. */
static int
refine_needed(const zmp_sweep *s, const zmp_vehicle_result *v, int i, int peak)
{
	const zmp_point *a, *m, *b;

	if (i <= 0 || i >= v->npoints - 1)
		return 0;
	a = &v->points[i - 1];
	m = &v->points[i];
	b = &v->points[i + 1];
	if (!results_point_included(a) || !results_point_included(b) ||
	    a->state != m->state || b->state != m->state ||
	    results_refined_find(v, i, peak) != NULL)
		return 0;
	/* a chirp's estimate is the record's, with no run at one frequency:
	 * its refined metrics stay null (doc/physics.md §4.10) */
	return !(m->state == ZMP_PT_SIMULATED && s->res.test.excitation == ZMP_EXC_CHIRP);
}

/* Refine V's grid extreme I (PEAK: a maximum) when it needs it.  0, or -1
 * with ERR. */
static int
refine_one(struct refine_ctx *c, const zmp_vehicle_result *v, int i, int peak, zmp_err *err)
{
	const zmp_point *a, *m, *b;
	gsl_min_fminimizer *mn;
	gsl_function fn;
	zmp_refined rf;
	double fa, fm, fb;
	int it, status, done = 0;

	if (!refine_needed(c->s, v, i, peak))
		return 0;
	a = &v->points[i - 1];
	m = &v->points[i];
	b = &v->points[i + 1];
	c->simulated = m->state == ZMP_PT_SIMULATED;
	c->sign = peak ? -1 : 1;
	c->bad = 0;
	c->runs = 0;
	rf.grid_f = m->freq_hz;
	rf.peak = peak;
	rf.simulated = m->state == ZMP_PT_SIMULATED;
	rf.f = rf.g = NAN;
	fa = c->sign * a->gain_db;
	fm = c->sign * m->gain_db;
	fb = c->sign * b->gain_db;
	if (!(fm < fa && fm < fb)) {
		/* level with a neighbour: nothing lies between to locate */
		rf.f = m->freq_hz;
		rf.g = m->gain_db;
		rf.runs = 0;
		refine_store(c->s, &rf);
		return 0;
	}
	mn = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
	if (mn == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	fn.function = refine_eval;
	fn.params = c;
	status = gsl_min_fminimizer_set_with_values(mn, &fn, m->freq_hz, fm, a->freq_hz, fa,
	                                            b->freq_hz, fb);
	for (it = 0; status == GSL_SUCCESS && it < REFINE_MAX_ITER; it++) {
		status = gsl_min_fminimizer_iterate(mn);
		if (status != GSL_SUCCESS || c->bad)
			break;
		if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(mn),
		                          gsl_min_fminimizer_x_upper(mn), 0.0,
		                          REFINE_REL) == GSL_SUCCESS) {
			done = 1;
			break;
		}
	}
	if (done && !c->bad) {
		rf.f = gsl_min_fminimizer_x_minimum(mn);
		rf.g = c->sign * gsl_min_fminimizer_f_minimum(mn);
	}
	rf.runs = c->runs;
	gsl_min_fminimizer_free(mn);
	if (atomic_load(&c->s->cancel))
		return 0;   /* a cancelled run's null is not the response's */
	refine_store(c->s, &rf);
	return 0;
}

/* One extreme's refinement on a thread of its own (sweep_refine_threads). */
struct refine_job {
	struct refine_ctx c;
	const zmp_vehicle_result *v;
	int i, peak, rc;
	zmp_err err;
};

static void *
refine_thread(void *arg)
{
	struct refine_job *j = arg;

	j->rc = refine_one(&j->c, j->v, j->i, j->peak, &j->err);
	return NULL;
}

int
sweep_refine_threads(zmp_sweep *s, const double *band, int nthreads, zmp_err *err)
{
	struct refine_job job[2];
	zmp_vehicle_result v;
	double floor_x[ZMP_MAX_STATE] = { 0 }, floor_y = 0;
	int i, j, n, ext[2], rc, sim = 0, k, started = 0;
	pthread_t th;

	pthread_mutex_lock(&s->lock);
	rc = results_vehicle_copy(&v, &s->res);
	pthread_mutex_unlock(&s->lock);
	if (rc != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	results_finish(&v);
	for (i = n = 0; i < v.npoints; i++)
		if (band == NULL || (v.points[i].freq_hz >= band[0] && v.points[i].freq_hz <= band[1]))
			v.points[n++] = v.points[i];
	v.npoints = n;
	for (i = 0; i < n; i++)
		sim |= v.points[i].state == ZMP_PT_SIMULATED;
	/* the floors of the grid's scales (sweep_preview): the largest is
	 * never floored */
	for (i = 0; sim && i < s->res.npoints; i++) {
		for (j = 0; j < s->model.n; j++)
			floor_x[j] = fmax(floor_x[j], s->xscale[i][j]);
		floor_y = fmax(floor_y, s->yscale[i]);
	}
	results_grid_extremes(&v, &ext[0], &ext[1]);
	for (k = 0; k < 2; k++) {
		struct refine_job *jb = &job[k];
		memset(jb, 0, sizeof *jb);
		jb->c.s = s;
		memcpy(jb->c.floor_x, floor_x, sizeof floor_x);
		jb->c.floor_y = floor_y;
		jb->v = &v;
		jb->i = ext[k];
		jb->peak = k == 0;
		jb->err.msg[0] = '\0';
		if (sim && (jb->c.ws = fra_ws_new_outputs(s->model.n, NCORR)) == NULL)
			jb->rc = zmp_err_set(&jb->err, ZMP_ESYSTEM, "out of memory");
	}
	/* the peak and the notch are independent: with threads to spare,
	 * the notch's runs go beside the peak's */
	if (sim && nthreads > 1 && job[1].rc == 0 && refine_needed(s, &v, ext[0], 1) &&
	    refine_needed(s, &v, ext[1], 0) &&
	    pthread_create(&th, NULL, refine_thread, &job[1]) == 0)
		started = 1;
	if (job[0].rc == 0)
		refine_thread(&job[0]);
	if (started)
		pthread_join(th, NULL);
	else if (job[1].rc == 0)
		refine_thread(&job[1]);
	rc = 0;
	for (k = 0; k < 2; k++) {
		if (job[k].c.ws)
			fra_ws_free(job[k].c.ws);
		if (job[k].rc != 0 && rc == 0) {
			if (err)
				*err = job[k].err;
			rc = -1;
		}
	}
	results_vehicle_free(&v);
	return rc;
}

int
sweep_refine(zmp_sweep *s, const double *band, zmp_err *err)
{
	return sweep_refine_threads(s, band, 1, err);
}
