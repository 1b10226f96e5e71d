/* chirp_run.c - a sweep whose excitation is the chirp (doc/physics.md §14):
 * one integrated simulation of the whole record, from rest to rest, then
 * the estimator at every grid point.  Shares the sweep's internals
 * (sweep_int.h); the law and the estimators are chirp.c's.
 *
 * The integrator (rk8pd, the tolerances of §4.5: states scaled by their
 * largest response amplitude over the band) takes its own steps, capped
 * at a fraction of the period of the faster of the input and the
 * oscillating modes; the record's uniform samples between two step ends
 * come from a quintic interpolant of the state (interp_init), with the
 * outputs evaluated from the model at the interpolated state and the exact
 * input.  No step stops at a sample.
 */
#include "core/response/chirp.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/analysis/sweep_int.h"

/* The step cap: this many steps a period of the fastest oscillation. */
#define STEPS_PER_PERIOD 4

struct crun {
	const zmp_sweep *s;
	zmp_chirp law;
	int n;
	double scale[ZMP_MAX_STATE], inv_scale[ZMP_MAX_STATE];
	double f_mode;          /* Hz: the fastest oscillating mode */
	int failed;
	long evals;
	zmp_err *err;
};

static void
unscale(const struct crun *c, const double *z, double *x)
{
	int j;

	for (j = 0; j < c->n; j++)
		x[j] = c->s->model.x_trim[j] + c->scale[j] * z[j];
}

static int
crun_func(double t, const double z[], double dz[], void *params)
{
	struct crun *c = params;
	double x[ZMP_MAX_STATE], dx[ZMP_MAX_STATE];
	int j;

	unscale(c, z, x);
	c->evals++;
	if (c->s->model.ops->rhs(&c->s->model, x, c->s->model.delta_trim + chirp_input(&c->law, t),
	                         dx, NULL, c->err) != 0) {
		c->failed = 1;
		return GSL_EBADFUNC;
	}
	for (j = 0; j < c->n; j++)
		dz[j] = dx[j] * c->inv_scale[j];
	return GSL_SUCCESS;
}

/* Sample I of the record at T from the state X: the outputs as the sweep
 * computes them (eq. 3, y_cop, the wheel loads).  LIFT: the first time a
 * wheel lifted by either criterion (-1: not yet), and by what. */
struct lift {
	double t;
	zmp_lift_by by;
	int wheel;
};

static int
record_sample(struct crun *c, zmp_chirp_record *r, long i, double t, const double *x,
              struct lift *lift)
{
	const zmp_sweep *s = c->s;
	double u = chirp_input(&c->law, t), dx[ZMP_MAX_STATE], y, half = s->body.T / 2;
	zmp_kin kin;
	int k;

	c->evals++;
	if (s->model.ops->rhs(&s->model, x, s->model.delta_trim + u, dx, &kin, c->err) != 0 ||
	    zmp_eq3_checked(&s->body, &kin, &y, c->err) != 0)
		return zmp_err_prefix(c->err, "t = %.6g s", t);
	r->ch[CHIRP_U][i] = u;
	r->ch[CHIRP_Y][i] = y - s->res.y0;
	r->ch[CHIRP_COP][i] = model_y_cop(&s->model, &kin);
	r->ch[CHIRP_ROLL][i] = x[s->model.phi_index];
	r->ch[CHIRP_AY][i] = kin.a_Gy;
	if (fabs(y - s->res.y0) > r->peak_y)
		r->peak_y = fabs(y - s->res.y0);
	/* a spun record means nothing after the spin (doc/physics.md §11):
	 * the run fails, naming when and at what frequency */
	if (!s->model.ops->linear && s->res.test.spin_sideslip > 0 &&
	    fabs(atan(x[0] / s->model.U)) > s->res.test.spin_sideslip)
		return zmp_err_set(c->err, ZMP_ECOMPUTE, "spun at t = %.4g s, the input at "
		                   "%.4g Hz (sideslip beyond spin_sideslip): lower "
		                   "steer_amplitude", t, chirp_freq(&c->law, fmin(t, c->law.T)));
	if (lift->t >= 0)
		return 0;
	if (fabs(y) >= half) {
		/* the ZMP at the left wheels unloads the right ones */
		lift->t = t;
		lift->by = ZMP_LIFT_ZMP;
		lift->wheel = y > 0 ? ZMP_LIFT_SIDE_RIGHT : ZMP_LIFT_SIDE_LEFT;
		return 0;
	}
	for (k = 0; k < ZMP_NWHEELS; k++)
		if (kin.Fz[k] <= 0) {
			lift->t = t;
			lift->by = ZMP_LIFT_LOAD;
			lift->wheel = k;
			return 0;
		}
	return 0;
}

/* The interpolant of the state over one step [TA, TA + H]: the cubic
 * Hermite of the values and derivatives at both ends, raised to a quintic
 * by the derivatives at s = 1/4 and 3/4, taken from the model at the cubic's
 * states there (two evaluations a step; each lifts the order by one, so
 * the error is O(h^6) instead of O(h^4): doc/physics.md §14.2). */
struct interp {
	double ta, h;
	const double *za, *da, *zb, *db;
	double a[ZMP_MAX_STATE], b[ZMP_MAX_STATE];   /* the quintic's two terms */
};

static void
cubic(const struct interp *p, int n, double s, double *z, double *dz)
{
	double s2 = s * s, s3 = s2 * s, h = p->h;
	double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
	double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
	double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -d00, d11 = 3 * s2 - 2 * s;
	int j;

	for (j = 0; j < n; j++) {
		z[j] = h00 * p->za[j] + h10 * h * p->da[j] + h01 * p->zb[j] + h11 * h * p->db[j];
		if (dz)   /* d/ds */
			dz[j] = d00 * p->za[j] + d10 * h * p->da[j] + d01 * p->zb[j]
			        + d11 * h * p->db[j];
	}
}

static int
interp_init(struct crun *c, struct interp *p)
{
	/* q1 = s^2 (1-s)^2 and q2 = q1 (s - 1/2) vanish with their slopes at
	 * both ends; their slopes at 1/4 and 3/4 are +-3/16 and -3/256 */
	double z1[ZMP_MAX_STATE], z3[ZMP_MAX_STATE], c1[ZMP_MAX_STATE], c3[ZMP_MAX_STATE];
	double f1[ZMP_MAX_STATE], f3[ZMP_MAX_STATE];
	int j;

	cubic(p, c->n, 0.25, z1, c1);
	cubic(p, c->n, 0.75, z3, c3);
	if (crun_func(p->ta + 0.25 * p->h, z1, f1, c) != GSL_SUCCESS ||
	    crun_func(p->ta + 0.75 * p->h, z3, f3, c) != GSL_SUCCESS)
		return -1;
	for (j = 0; j < c->n; j++) {
		double r1 = p->h * f1[j] - c1[j], r3 = p->h * f3[j] - c3[j];
		p->a[j] = (r1 - r3) / (2 * 0.1875);
		p->b[j] = -(r1 + r3) / (2 * 0.01171875);
	}
	return 0;
}

static void
interp_at(const struct crun *c, const struct interp *p, double t, double *x)
{
	double s = (t - p->ta) / p->h, q1 = s * s * (1 - s) * (1 - s), z[ZMP_MAX_STATE];
	int j;

	cubic(p, c->n, s, z, NULL);
	for (j = 0; j < c->n; j++)
		z[j] += p->a[j] * q1 + p->b[j] * q1 * (s - 0.5);
	unscale(c, z, x);
}

/* The law, the scales and the fastest mode of S's chirp. */
static void
crun_init(struct crun *c, const zmp_sweep *s, zmp_err *err)
{
	int i, j;

	memset(c, 0, sizeof *c);
	c->s = s;
	c->n = s->model.n;
	c->err = err;
	chirp_init(&c->law, &s->res.test);
	for (j = 0; j < c->n; j++) {
		for (i = 0; i < s->res.npoints; i++)
			if (s->xscale[i][j] > c->scale[j])
				c->scale[j] = s->xscale[i][j];
		if (!(c->scale[j] > 0))
			c->scale[j] = 1e-12;
		c->inv_scale[j] = 1 / c->scale[j];
	}
	for (i = 0; i < s->res.neig; i++)
		if (fabs(s->res.eig_im[i]) / (2 * M_PI) > c->f_mode)
			c->f_mode = fabs(s->res.eig_im[i]) / (2 * M_PI);
}

double
sweep_chirp_record_time(const zmp_sweep *s)
{
	const zmp_test *t = &s->res.test;

	/* the sweep, then zero input until every mode has decayed below the
	 * tolerance, at least `settle` periods of its last frequency (§4.2) */
	return t->sweep_time + fra_settle_start(2 * t->f_max, t->settle, s->settle_time);
}

double
sweep_chirp_work(const zmp_sweep *s)
{
	const zmp_test *t = &s->res.test;
	double fm = 0, tr = sweep_chirp_record_time(s);
	int i;

	for (i = 0; i < s->res.neig; i++)
		fm = fmax(fm, fabs(s->res.eig_im[i]) / (2 * M_PI));
	/* the step cap over the sweep's cycles and the modes' over the
	 * record, and the stiffness bound as for a point */
	return STEPS_PER_PERIOD * (chirp_cycles(t) + fm * tr) + tr * s->lambda_max / 5 + 200;
}

/* Tell the front ends that points up to DONE (of the grid's) are passed. */
static void
progress_to(zmp_sweep *s, int done)
{
	char one = 1;

	while (atomic_load(&s->ndone) < done) {
		int d = atomic_fetch_add(&s->ndone, 1) + 1;
		if (s->progress)
			s->progress(s->progress_ctx, d - 1, d, s->res.npoints);
		if (s->notify_fd >= 0) {
			ssize_t wr;
			do
				wr = write(s->notify_fd, &one, 1);
			while (wr < 0 && errno == EINTR);
			(void)wr; /* a full pipe already says "something finished" */
		}
	}
}

/* The integration of the record: steps to TR, samples between. */
struct cint {
	gsl_odeiv2_step *step;
	gsl_odeiv2_control *ctl;
	gsl_odeiv2_evolve *evo;
	double z[ZMP_MAX_STATE], za[ZMP_MAX_STATE], da[ZMP_MAX_STATE], db[ZMP_MAX_STATE];
};

static int
cint_loop(struct crun *c, struct cint *g, zmp_sweep *prog, const atomic_int *cancel,
          zmp_chirp_record *r, struct lift *lift, long *steps_out)
{
	gsl_odeiv2_system gs = { crun_func, NULL, (size_t)c->n, c };
	double tr = (r->n - 1) * r->dt, t = 0, h = 1 / (64 * c->law.f1), x[ZMP_MAX_STATE];
	long i = 1, steps = 0, max_steps = 20 * (long)sweep_chirp_work(c->s) + 10000;
	struct interp ip = { 0, 0, g->za, g->da, g->z, g->db, { 0 }, { 0 } };
	int j;

	unscale(c, g->z, x);
	if (record_sample(c, r, 0, 0, x, lift) != 0 || crun_func(0, g->z, g->da, c) != GSL_SUCCESS)
		return -1;
	while (i < r->n) {
		double ta = t, fast = fmax(chirp_freq(&c->law, fmin(t, c->law.T)), c->f_mode);
		double t1 = fmin(t + 1 / (STEPS_PER_PERIOD * fast), tr);
		int status;
		if (cancel && atomic_load_explicit(cancel, memory_order_relaxed))
			return zmp_err_set(c->err, ZMP_ECANCEL, "cancelled");
		if (++steps > max_steps)
			return zmp_err_set(c->err, ZMP_ECOMPUTE, "step limit (%ld steps) reached at "
			                   "t = %.6g s of %.6g s (stiff or nearly unstable?)",
			                   max_steps, t, tr);
		memcpy(g->za, g->z, c->n * sizeof(double));
		status = gsl_odeiv2_evolve_apply(g->evo, g->ctl, g->step, &gs, &t, t1, &h, g->z);
		if (c->failed)
			return -1;
		if (status != GSL_SUCCESS)
			return zmp_err_set(c->err, ZMP_ECOMPUTE, "integrator failed at t = %.6g s: %s",
			                   t, gsl_strerror(status));
		for (j = 0; j < c->n; j++)
			if (!isfinite(g->z[j]))
				return zmp_err_set(c->err, ZMP_ECOMPUTE, "state %d diverged at t = %.6g s",
				                   j, t);
		if (crun_func(t, g->z, g->db, c) != GSL_SUCCESS)
			return -1;
		ip.ta = ta;
		ip.h = t - ta;
		if (i < r->n && (i * r->dt <= t || t >= tr) && interp_init(c, &ip) != 0)
			return -1;
		for (; i < r->n && (i * r->dt <= t || t >= tr); i++) {
			interp_at(c, &ip, i * r->dt, x);
			if (record_sample(c, r, i, i * r->dt, x, lift) != 0)
				return -1;
		}
		memcpy(g->da, g->db, c->n * sizeof(double));
		if (prog)
			progress_to(prog, (int)((double)(prog->res.npoints - 1) * t / tr));
	}
	*steps_out = steps;
	return 0;
}

int
sweep_chirp_simulate(const zmp_sweep *s, zmp_sweep *prog, const atomic_int *cancel,
                     zmp_chirp_record *r, zmp_chirp_stats *st, zmp_err *err)
{
	struct crun c;
	struct cint g;
	struct lift lift = { -1, ZMP_LIFT_NONE, -1 };
	double dt = 1 / chirp_sample_rate(&s->res.test);
	long n = (long)ceil(sweep_chirp_record_time(s) / dt) + 1, steps = 0;
	int rc, j;

	memset(st, 0, sizeof *st);
	if (n > CHIRP_MAX_SAMPLES)
		return zmp_err_key(err, ZMP_EINPUT, "sweep_time", "the record needs %ld samples "
		                   "(limit %ld): shorten sweep_time or lower f_max", n,
		                   CHIRP_MAX_SAMPLES);
	crun_init(&c, s, err);
	memset(&g, 0, sizeof g);
	if (chirp_record_alloc(r, n, dt) != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	g.step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, c.n);
	g.ctl = gsl_odeiv2_control_y_new(s->res.test.tolerance, s->res.test.tolerance);
	g.evo = gsl_odeiv2_evolve_alloc(c.n);
	if (!g.step || !g.ctl || !g.evo)
		rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	else
		rc = cint_loop(&c, &g, prog, cancel, r, &lift, &steps);
	if (g.step)
		gsl_odeiv2_step_free(g.step);
	if (g.ctl)
		gsl_odeiv2_control_free(g.ctl);
	if (g.evo)
		gsl_odeiv2_evolve_free(g.evo);
	if (rc != 0) {
		chirp_record_free(r);
		if (err && err->cls == ZMP_OK)
			zmp_err_set(err, ZMP_ECOMPUTE, "the model could not be evaluated");
		return zmp_err_prefix(err, "chirp");
	}
	st->steps = steps;
	st->evals = c.evals;
	st->lift_t = lift.t;
	st->lift_by = lift.by;
	st->lift_wheel = lift.wheel;
	/* how far from rest the record ends (the tail's purpose), per state
	 * in its response amplitude */
	for (j = 0; j < c.n; j++)
		st->residual = fmax(st->residual, fabs(g.z[j]));
	return 0;
}

/* The estimator of the test at every grid frequency, for channel CH. */
static int
estimate(const zmp_sweep *s, const zmp_chirp_record *r, int ch, const double *freq,
         zmp_chirp_est *out, zmp_err *err)
{
	zmp_chirp law;

	chirp_init(&law, &s->res.test);
	switch (s->res.test.estimator) {
	case ZMP_EST_STFT:
		return chirp_stft(r, &law, ch, freq, s->res.npoints, out, err);
	case ZMP_EST_H1:
		return chirp_h1(r, &s->res.test, ch, freq, s->res.npoints, out, err);
	case ZMP_EST_RATIO:
	default:
		return chirp_ratio(r, ch, freq, s->res.npoints, out, err);
	}
}

/* The grid point nearest the chirp's frequency at T (log or linear as the
 * grid is spaced). */
static int
nearest_point(const zmp_sweep *s, double t)
{
	zmp_chirp law;
	double f, best = HUGE_VAL;
	int i, k = 0;

	chirp_init(&law, &s->res.test);
	f = chirp_freq(&law, fmin(t, law.T));
	for (i = 0; i < s->res.npoints; i++) {
		double d = s->res.test.spacing == ZMP_SPACING_LINEAR
		           ? fabs(s->res.points[i].freq_hz - f)
		           : fabs(log(s->res.points[i].freq_hz / f));
		if (d < best) {
			best = d;
			k = i;
		}
	}
	return k;
}

/* Fill the sweep's points from the estimates (under its lock). */
static void
fill_points(zmp_sweep *s, const zmp_chirp_est *ey, const zmp_chirp_est *ec,
            const zmp_chirp_stats *st)
{
	double amp = s->res.test.steer_amplitude, T = s->res.derived.T;
	int i, np = s->res.npoints, lp = st->lift_t >= 0 ? nearest_point(s, st->lift_t) : -1;

	for (i = 0; i < np; i++) {
		zmp_point *p = &s->res.points[i];
		p->re = ey[i].re;
		p->im = ey[i].im;
		p->cop_re = ec[i].re;
		p->cop_im = ec[i].im;
		p->coherence = ey[i].coherence;
		/* a chirp has no steady cycles at one frequency to take a peak
		 * over: the estimate's amplitude, as the preview's */
		p->peak_margin = 2 * (hypot(p->re, p->im) * amp + fabs(s->res.y0)) / T;
		p->peak_ltr = 2 * hypot(p->cop_re, p->cop_im) * amp / T;
		/* the record's work, shared out */
		p->steps = st->steps / np + (i < st->steps % np);
		p->evals = st->evals / np + (i < st->evals % np);
		p->lift_by = i == lp ? st->lift_by : ZMP_LIFT_NONE;
		p->lift_time_s = i == lp ? st->lift_t : -1;
		p->lift_wheel = i == lp ? st->lift_wheel : -1;
		p->lift_zmp_s = i == lp && st->lift_by == ZMP_LIFT_ZMP ? st->lift_t : -1;
		p->lift_load_s = i == lp && st->lift_by == ZMP_LIFT_LOAD ? st->lift_t : -1;
		p->spun = 0;
		p->spin_time_s = -1;
		p->settle_residual = st->residual;
		p->settled = st->residual <= SETTLED_RESIDUAL;
		p->state = ZMP_PT_SIMULATED;
	}
}

void
sweep_chirp_run(zmp_sweep *s)
{
	zmp_chirp_record r;
	zmp_chirp_stats st;
	zmp_chirp_est *ey = NULL, *ec = NULL;
	double *freq = NULL;
	zmp_err err;
	int i, np = s->res.npoints, rc;

	zmp_err_clear(&err);
	rc = sweep_chirp_simulate(s, s, &s->cancel, &r, &st, &err);
	if (rc == 0) {
		ey = calloc(np, sizeof *ey);
		ec = calloc(np, sizeof *ec);
		freq = calloc(np, sizeof *freq);
		if (!ey || !ec || !freq)
			rc = zmp_err_set(&err, ZMP_ESYSTEM, "out of memory");
		for (i = 0; rc == 0 && i < np; i++)
			freq[i] = s->res.points[i].freq_hz;
		if (rc == 0 && (estimate(s, &r, CHIRP_Y, freq, ey, &err) != 0 ||
		                estimate(s, &r, CHIRP_COP, freq, ec, &err) != 0))
			rc = -1;
		chirp_record_free(&r);
	}
	pthread_mutex_lock(&s->lock);
	if (rc == 0) {
		fill_points(s, ey, ec, &st);
	} else if (err.cls != ZMP_ECANCEL) {
		for (i = 0; i < np; i++)
			s->res.points[i].state = ZMP_PT_FAILED;
		s->fail_index = 0;
		s->fail_cls = err.cls;
		if (snprintf(s->fail_msg, sizeof s->fail_msg, "%s", err.msg)
		    >= (int)sizeof s->fail_msg)
			s->fail_msg[sizeof s->fail_msg - 1] = '\0';
	}
	pthread_mutex_unlock(&s->lock);
	free(ey);
	free(ec);
	free(freq);
	if (rc == 0 || err.cls != ZMP_ECANCEL)
		progress_to(s, np);
}

int
sweep_chirp_trace(zmp_sweep *s, zmp_trace *out, zmp_err *err)
{
	zmp_chirp_record r;
	zmp_chirp_stats st;
	long i;

	memset(out, 0, sizeof *out);
	if (s->res.test.excitation != ZMP_EXC_CHIRP)
		return zmp_err_set(err, ZMP_EINPUT, "the test's excitation is sine: set excitation = chirp");
	if (sweep_chirp_simulate(s, NULL, NULL, &r, &st, err) != 0)
		return -1;
	/* the record's own arrays become the trace's (steer as the road-wheel
	 * angle with its trim, y_zmp with its offset, as sweep_trace gives) */
	out->n = (int)r.n;
	out->t = malloc(r.n * sizeof(double));
	if (out->t == NULL) {
		chirp_record_free(&r);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	for (i = 0; i < r.n; i++) {
		out->t[i] = i * r.dt;
		r.ch[CHIRP_U][i] += s->res.delta_trim;
		r.ch[CHIRP_Y][i] += s->res.y0;
	}
	out->steer = r.ch[CHIRP_U];
	out->y_zmp = r.ch[CHIRP_Y];
	out->roll = r.ch[CHIRP_ROLL];
	out->a_y = r.ch[CHIRP_AY];
	free(r.ch[CHIRP_COP]);
	out->freq_hz = 0;
	out->half_track = s->res.derived.T / 2;
	out->t_start = 0;
	out->t_end = (r.n - 1) * r.dt;
	return 0;
}

/* sweep_new's part for a chirp: the integrator whatever the model (one
 * simulation of a record has no closed form), and the work's bound. */
int
sweep_chirp_setup(zmp_sweep *s, zmp_err *err)
{
	zmp_vehicle_result *r = &s->res;
	double work = sweep_chirp_work(s);
	double n = sweep_chirp_record_time(s) * chirp_sample_rate(&r->test);

	exact_free(s->exact);
	s->exact = NULL;
	if (r->test.propagation == ZMP_PROP_EXACT && r->propagation == ZMP_PROP_EXACT)
		snprintf(r->propagation_note, sizeof r->propagation_note,
		         "a chirp is one integrated simulation of its whole record");
	r->propagation = ZMP_PROP_INTEGRATE;
	if (n > CHIRP_MAX_SAMPLES)
		return zmp_err_key(err, ZMP_EINPUT, "sweep_time", "the record needs %.3g samples "
		                   "(limit %ld): shorten sweep_time or lower f_max", n,
		                   CHIRP_MAX_SAMPLES);
	if (work > SWEEP_STEP_BUDGET)
		return zmp_err_key(err, ZMP_EINPUT, "sweep_time", "too much work: about %.3g "
		                   "integrator steps for the chirp (limit %g); shorten sweep_time "
		                   "or lower f_max", work, SWEEP_STEP_BUDGET);
	return 0;
}
