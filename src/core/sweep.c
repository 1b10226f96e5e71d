#include "core/sweep.h"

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

#include "core/exact.h"
#include "core/fra.h"
#include "core/model.h"
#include "core/vehicle.h"
#include "core/zmp.h"

/* Simulated time beyond which a parameter set is refused
 * (doc/physics.md §4.2). */
#define SETTLE_LIMIT_S 3600.0

/* Bounds on the work, in integrator steps rather than seconds so that a run
 * is reproducible whatever the machine's load (see sweep_work()).  A sweep
 * estimated above SWEEP_STEP_BUDGET is refused before it starts (about two
 * minutes of one core); a point that needs POINT_STEP_FACTOR times its own
 * estimate (plus POINT_STEP_SLACK) fails with "step limit" instead of
 * running on: the estimate is within a factor of about three of the real
 * count over the whole valid range (tests/hardening.sh), so that only
 * happens when the integrator is in real trouble. */
#define SWEEP_STEP_BUDGET 1e8
/* The same bound for exact propagation (doc/physics.md §7), in evaluations
 * of the model and eq. 3 (about 0.1 us each): a point costs about
 * EXACT_EVALS_PER_CYCLE a correlated cycle, whatever its frequency, settle
 * time or stiffness.  2e8 is about a minute of one core. */
#define EXACT_EVAL_BUDGET 2e8
#define EXACT_EVALS_PER_CYCLE 64
/* A worker thread costs ~0.1 ms to make and join (and a malloc arena); one
 * per this many evaluations at most, so the default 30-point exact sweep
 * (~8000, about 1 ms) runs on one. */
#define EXACT_EVALS_PER_THREAD 2e4
#define POINT_STEP_FACTOR 20
#define POINT_STEP_SLACK 10000
/* Traces keep every sample: 5 arrays of this many doubles at most. */
#define TRACE_MAX_SAMPLES (1L << 21)

struct zmp_sweep {
	zmp_model model;
	zmp_exact *exact;           /* closed-form propagation, or NULL: integrate */
	zmp_body body;
	double settle_time;
	double decay_rate;          /* the slowest mode's |Re lambda| */
	double lambda_max;          /* the fastest mode's |lambda| */
	int fast_index;             /* which eigenvalue that is */
	double grad[ZMP_KIN_N];
	/* per point, from the analytic response: response amplitudes */
	double (*xscale)[ZMP_MAX_STATE];
	double *yscale;
	int *order;                 /* queue order: most expensive first */

	pthread_mutex_t lock;       /* guards res.points and errors */
	zmp_vehicle_result res;
	int fail_index;             /* lowest failing point, or -1 */
	char fail_msg[ZMP_ERR_MAX];
	zmp_errclass fail_cls;

	atomic_int next;            /* the shared queue: next index into order */
	atomic_int ndone;
	atomic_int cancel;
	int nthreads;
	pthread_t *threads;
	int running;                /* started and not yet waited for */

	zmp_progress_fn progress;
	void *progress_ctx;
	int notify_fd;
};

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

/* Solve the complex n x n system (jw M - A) X = B by Gaussian elimination
 * with partial pivoting; tiny and allocation-free, used once per point. */
static int
solve_freq(const zmp_model *m, double w, double complex X[ZMP_MAX_STATE])
{
	int n = m->n, i, j, k;
	double complex Z[ZMP_MAX_STATE][ZMP_MAX_STATE + 1];

	for (i = 0; i < n; i++) {
		for (j = 0; j < n; j++)
			Z[i][j] = I * w * m->M[i * ZMP_MAX_STATE + j] - m->A[i * ZMP_MAX_STATE + j];
		Z[i][n] = m->B[i];
	}
	for (k = 0; k < n; k++) {
		int piv = k;
		for (i = k + 1; i < n; i++)
			if (cabs(Z[i][k]) > cabs(Z[piv][k]))
				piv = i;
		if (cabs(Z[piv][k]) == 0)
			return -1;
		if (piv != k)
			for (j = k; j <= n; j++) {
				double complex t = Z[k][j];
				Z[k][j] = Z[piv][j];
				Z[piv][j] = t;
			}
		for (i = k + 1; i < n; i++) {
			double complex f = Z[i][k] / Z[k][k];
			for (j = k; j <= n; j++)
				Z[i][j] -= f * Z[k][j];
		}
	}
	for (i = n - 1; i >= 0; i--) {
		double complex s = Z[i][n];
		for (j = i + 1; j < n; j++)
			s -= Z[i][j] * X[j];
		X[i] = s / Z[i][i];
	}
	return 0;
}

/* The analytic response at w: states X (per rad of steer) and y_zmp. */
static int
analytic(const zmp_sweep *s, double w, double complex X[ZMP_MAX_STATE],
         double complex *Y)
{
	const zmp_model *m = &s->model;
	double complex y = 0;
	int k, j;

	if (solve_freq(m, w, X) != 0)
		return -1;
	for (j = 0; j < m->n; j++)
		if (!isfinite(creal(X[j])) || !isfinite(cimag(X[j])))
			return -1;
	for (k = 0; k < ZMP_KIN_N; k++) {
		double complex kin = 0;
		for (j = 0; j < m->n; j++)
			kin += (m->Kx[k * ZMP_MAX_STATE + j]
			        + I * w * m->Kd[k * ZMP_MAX_STATE + j]) * X[j];
		y += s->grad[k] * kin;
	}
	if (!isfinite(creal(y)) || !isfinite(cimag(y)))
		return -1;
	*Y = y;
	return 0;
}

/* The model's linearisation solved for dx/dt: F = M^-1 A, G = M^-1 B
 * (n x n row-major, n), by Gaussian elimination with partial pivoting. */
static int
linear_part(const zmp_model *m, double *F, double *G)
{
	int n = m->n, i, j, k;
	double Z[ZMP_MAX_STATE][2 * ZMP_MAX_STATE + 1];

	for (i = 0; i < n; i++) {
		for (j = 0; j < n; j++) {
			Z[i][j] = m->M[i * ZMP_MAX_STATE + j];
			Z[i][n + j] = m->A[i * ZMP_MAX_STATE + j];
		}
		Z[i][2 * n] = m->B[i];
	}
	for (k = 0; k < n; k++) {
		int piv = k;
		for (i = k + 1; i < n; i++)
			if (fabs(Z[i][k]) > fabs(Z[piv][k]))
				piv = i;
		if (Z[piv][k] == 0)
			return -1;
		for (j = 0; j <= 2 * n && piv != k; j++) {
			double t = Z[k][j];
			Z[k][j] = Z[piv][j];
			Z[piv][j] = t;
		}
		for (j = 2 * n; j >= k; j--)
			Z[k][j] /= Z[k][k];
		for (i = 0; i < n; i++)
			if (i != k && Z[i][k] != 0) {
				double f = Z[i][k];
				for (j = k; j <= 2 * n; j++)
					Z[i][j] -= f * Z[k][j];
			}
	}
	for (i = 0; i < n; i++) {
		for (j = 0; j < n; j++)
			F[i * n + j] = Z[i][n + j];
		G[i] = Z[i][2 * n];
	}
	return 0;
}

/* Choose the propagation (doc/physics.md §7): closed form for a linear
 * model when the test asks for it and the eigenbasis allows it; else the
 * integrator, with the reason kept in the results. */
static void
choose_propagation(zmp_sweep *s)
{
	zmp_vehicle_result *r = &s->res;
	double F[ZMP_MAX_STATE * ZMP_MAX_STATE], G[ZMP_MAX_STATE];
	zmp_err e;

	r->propagation = ZMP_PROP_INTEGRATE;
	r->propagation_note[0] = '\0';
	if (r->test.propagation != ZMP_PROP_EXACT)
		return;
	if (!s->model.ops->linear) {
		snprintf(r->propagation_note, sizeof r->propagation_note,
		         "model %s is not linear", s->model.ops->name);
		return;
	}
	zmp_err_clear(&e);
	if (linear_part(&s->model, F, G) != 0) {
		snprintf(r->propagation_note, sizeof r->propagation_note,
		         "the mass matrix is singular");
		return;
	}
	s->exact = exact_new(s->model.n, F, G, &e);
	if (s->exact == NULL) {
		snprintf(r->propagation_note, sizeof r->propagation_note, "%s", e.msg);
		return;
	}
	r->propagation = ZMP_PROP_EXACT;
}

static void
fmt_eig(char *buf, size_t len, double re, double im)
{
	if (im == 0)
		snprintf(buf, len, "%.4g 1/s", re);
	else
		snprintf(buf, len, "%.4g %c %.4gi 1/s", re, im < 0 ? '-' : '+', fabs(im));
}

/* Refuse parameter sets the FRA cannot settle, saying which mode and why. */
static int
check_modes(zmp_sweep *s, const double *phi_share, zmp_err *err)
{
	const zmp_derived *d = &s->model.d;
	zmp_vehicle_result *r = &s->res;
	double sigma_min = HUGE_VAL, shmax = -1, g = ZMP_G;
	int i, imin = 0;
	char eb[96];

	for (i = 0; i < r->neig; i++) {
		if (!isfinite(r->eig_re[i]) || !isfinite(r->eig_im[i]))
			return zmp_err_set(err, ZMP_EINPUT,
			    "the parameter set is numerically out of range: an eigenvalue "
			    "of the model is not finite (check the inertias, stiffnesses "
			    "and speed for extreme values)");
		if (phi_share[i] > shmax)
			shmax = phi_share[i];
	}
	s->lambda_max = 0;
	s->fast_index = 0;
	for (i = 0; i < r->neig; i++)
		if (hypot(r->eig_re[i], r->eig_im[i]) > s->lambda_max) {
			s->lambda_max = hypot(r->eig_re[i], r->eig_im[i]);
			s->fast_index = i;
		}
	/* The two members of a pair share |phi|/||x|| up to rounding: take the
	 * first (positive imaginary part) so the choice is deterministic. */
	r->roll_mode = 0;
	for (i = r->neig - 1; i >= 0; i--)
		if (phi_share[i] >= shmax * (1 - 1e-9))
			r->roll_mode = i;
	for (i = 0; i < r->neig; i++) {
		int roll = phi_share[i] >= shmax * (1 - 1e-9);
		if (r->eig_re[i] >= 0) {
			fmt_eig(eb, sizeof eb, r->eig_re[i], r->eig_im[i]);
			if (roll && d->Kphi <= d->ms * g * d->hs)
				return zmp_err_set(err, ZMP_EINPUT,
				    "unstable roll mode (eigenvalue %s): roll_stiffness "
				    "K_phi = %.6g N*m/rad does not exceed m_s g h_s = %.6g N*m/rad",
				    eb, d->Kphi, d->ms * g * d->hs);
			if (roll)
				return zmp_err_set(err, ZMP_EINPUT,
				    "unstable roll mode (eigenvalue %s): check roll_damping "
				    "and roll_stiffness", eb);
			{
				/* understeer gradient, rad/(m/s^2) */
				double Kus = d->m / d->L * (d->b / d->Cf - d->a / d->Cr);
				if (Kus < 0)
					return zmp_err_set(err, ZMP_EINPUT,
					    "unstable yaw/lateral mode (eigenvalue %s): the vehicle "
					    "oversteers (K_us = %.4g deg/g) and speed %.4g m/s is above "
					    "its critical speed %.4g m/s",
					    eb, Kus * 180 / M_PI * g, s->model.U, sqrt(-d->L / Kus));
				return zmp_err_set(err, ZMP_EINPUT,
				    "unstable yaw/lateral mode (eigenvalue %s)", eb);
			}
		}
		if (-r->eig_re[i] < sigma_min) {
			sigma_min = -r->eig_re[i];
			imin = i;
		}
	}
	s->decay_rate = sigma_min;
	s->settle_time = log(1 / r->test.tolerance) / sigma_min;
	if (s->settle_time > SETTLE_LIMIT_S) {
		fmt_eig(eb, sizeof eb, r->eig_re[imin], r->eig_im[imin]);
		return zmp_err_set(err, ZMP_EINPUT,
		    "too lightly damped: the slowest mode (eigenvalue %s) needs %.4g s "
		    "of simulated time to settle to tolerance %g (limit %g s)",
		    eb, s->settle_time, r->test.tolerance, SETTLE_LIMIT_S);
	}
	return 0;
}

/* Integrator steps one point at F takes, estimated from the grid and the
 * eigenvalues (rk8pd, measured over the valid range): an explicit method
 * needs h |lambda_max| < ~5 whatever the accuracy (the stiffness term), and
 * per period of the forcing a count that grows as tolerance^(-1/9) (8th
 * order), about 60 in the correlated cycles at 1e-8, 8 in the settling
 * (run at a looser tolerance while the window is far), and a start-up
 * transient.  *STIFF (may be NULL) receives the stiffness term. */
static double
point_work(const zmp_sweep *s, double f, double *stiff)
{
	const zmp_test *t = &s->res.test;
	double ts = fra_settle_start(f, t->settle, s->settle_time);
	double tt = ts + t->cycles / f;
	double g = pow(1e-8 / t->tolerance, 1.0 / 9);
	double st = tt * s->lambda_max / 5, modes = 0;
	int k;

	/* each mode's oscillation, resolved while it lives (decays to tolerance) */
	for (k = 0; k < s->res.neig; k++) {
		double sig = -s->res.eig_re[k];
		double life = sig > 0 ? fmin(tt, log(1 / t->tolerance) / sig) : tt;
		modes += 0.5 * hypot(s->res.eig_re[k], s->res.eig_im[k]) / (2 * M_PI) * 30 * g * life;
	}
	if (stiff)
		*stiff = st;
	return st + modes + ts * f * 8 * g * g + t->cycles * fmax(60 * g, 16) + 150 * g;
}

/* The step limit of one point (see SWEEP_STEP_BUDGET). */
static long
point_step_limit(const zmp_sweep *s, double f)
{
	double lim = POINT_STEP_FACTOR * point_work(s, f, NULL) + POINT_STEP_SLACK;

	return lim < 4e9 ? (long)lim : 4000000000L;
}

/* Refuse a sweep whose estimated work exceeds the budget, saying why. */
static int
check_work(const zmp_sweep *s, zmp_err *err)
{
	const zmp_vehicle_result *r = &s->res;
	double total = 0, stiff = 0, st;
	char eb[96];
	int i;

	if (s->exact) {
		double evals = (double)r->npoints * r->test.cycles * EXACT_EVALS_PER_CYCLE;
		if (evals <= EXACT_EVAL_BUDGET)
			return 0;
		return zmp_err_set(err, ZMP_EINPUT,
		    "points: too much work: about %.3g evaluations for %d points of %d "
		    "cycles (limit %g); lower points or cycles", evals, r->npoints,
		    r->test.cycles, EXACT_EVAL_BUDGET);
	}
	for (i = 0; i < r->npoints; i++) {
		total += point_work(s, r->points[i].freq_hz, &st);
		stiff += st;
	}
	if (total <= SWEEP_STEP_BUDGET)
		return 0;
	fmt_eig(eb, sizeof eb, r->eig_re[s->fast_index], r->eig_im[s->fast_index]);
	if (stiff > total / 2)
		return zmp_err_set(err, ZMP_EINPUT,
		    "too stiff: the fastest mode (eigenvalue %s) allows integrator steps "
		    "of about %.3g s only, about %.3g steps for the sweep (limit %g); check "
		    "yaw_inertia, roll_inertia, mass, the cornering stiffnesses, "
		    "roll_stiffness, roll_damping and speed for extreme values",
		    eb, 5 / s->lambda_max, total, SWEEP_STEP_BUDGET);
	return zmp_err_set(err, ZMP_EINPUT,
	    "points: too much work: about %.3g integrator steps for %d points "
	    "(limit %g); lower points, settle, cycles or f_max, or loosen tolerance",
	    total, r->npoints, SWEEP_STEP_BUDGET);
}

static int
build_grid(zmp_sweep *s)
{
	const zmp_test *t = &s->res.test;
	int n = t->points, i;

	s->res.points = calloc(n, sizeof *s->res.points);
	s->xscale = calloc(n, sizeof *s->xscale);
	s->yscale = calloc(n, sizeof *s->yscale);
	s->order = calloc(n, sizeof *s->order);
	if (!s->res.points || !s->xscale || !s->yscale || !s->order)
		return -1;
	s->res.npoints = n;
	for (i = 0; i < n; i++) {
		double u = (double)i / (n - 1), f;
		if (t->spacing == ZMP_SPACING_LINEAR)
			f = t->f_min + u * (t->f_max - t->f_min);
		else
			f = t->f_min * pow(t->f_max / t->f_min, u);
		if (i == 0)
			f = t->f_min;
		if (i == n - 1)
			f = t->f_max;
		s->res.points[i].freq_hz = f;
	}
	return 0;
}

struct qitem {
	double cost;
	int i;
};

/* most expensive first, then by index (a total order: the same queue on
 * every run) */
static int
qitem_cmp(const void *a, const void *b)
{
	const struct qitem *x = a, *y = b;

	if (x->cost != y->cost)
		return x->cost > y->cost ? -1 : 1;
	return x->i - y->i;
}

/* ORDER = the indexes by COST.  qsort on (cost, index) pairs: up to 10000
 * points, so no quadratic sort (an insertion sort took 7 ms of sweep_new
 * at 3000 points).  Without memory the grid order stays: slower, not
 * wrong. */
static void
sort_order(int *order, int n, const double *cost)
{
	struct qitem *q = malloc((size_t)n * sizeof *q);
	int i;

	if (q == NULL)
		return;
	for (i = 0; i < n; i++) {
		q[i].cost = cost[order[i]];
		q[i].i = order[i];
	}
	qsort(q, (size_t)n, sizeof *q, qitem_cmp);
	for (i = 0; i < n; i++)
		order[i] = q[i].i;
	free(q);
}

zmp_sweep *
sweep_new(const zmp_vehicle *v, const zmp_test *t, const char *file, zmp_err *err)
{
	zmp_sweep *s;
	zmp_derived d;
	zmp_kin kin;
	double dx[ZMP_MAX_STATE], share[ZMP_MAX_STATE], *cost = NULL;
	double floor_x[ZMP_MAX_STATE] = { 0 }, floor_y = 0;
	int i, j, n;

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
	if (model_init(&s->model, &zmp_model_yawroll, &d, t, err) != 0)
		goto fail;
	zmp_body_from_derived(&s->body, &d);
	zmp_eq3_gradient(&s->body, s->grad);
	s->res.delta_trim = s->model.delta_trim;
	n = model_eigen(&s->model, s->res.eig_re, s->res.eig_im, share, err);
	if (n < 0)
		goto fail;
	s->res.neig = n;
	if (check_modes(s, share, err) != 0)
		goto fail;
	choose_propagation(s);

	/* the static ZMP offset at the trim (zero on a flat road) */
	s->model.ops->rhs(&s->model, s->model.x_trim, s->model.delta_trim, dx, &kin);
	if (zmp_eq3_checked(&s->body, &kin, &s->res.y0, err) != 0) {
		zmp_err_prefix(err, "trim");
		goto fail;
	}

	if (build_grid(s) != 0 || (cost = malloc(t->points * sizeof *cost)) == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto fail;
	}
	for (i = 0; i < t->points; i++) {
		zmp_point *p = &s->res.points[i];
		double w = 2 * M_PI * p->freq_hz, ts;
		double complex X[ZMP_MAX_STATE], Y;
		if (analytic(s, w, X, &Y) != 0) {
			zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the analytic response is singular or not finite",
			            p->freq_hz);
			goto fail;
		}
		p->lin_re = creal(Y);
		p->lin_im = cimag(Y);
		p->state = ZMP_PT_ANALYTIC;
		p->peak_margin = 2 * (cabs(Y) * t->steer_amplitude + fabs(s->res.y0)) / d.T;
		for (j = 0; j < n; j++) {
			s->xscale[i][j] = cabs(X[j]) * t->steer_amplitude;
			if (s->xscale[i][j] > floor_x[j])
				floor_x[j] = s->xscale[i][j];
		}
		s->yscale[i] = cabs(Y) * t->steer_amplitude;
		if (s->yscale[i] > floor_y)
			floor_y = s->yscale[i];
		/* Cost model for the queue: simulated time over a step length set
		 * by the slower of the forcing and the fastest mode. */
		ts = fra_settle_start(p->freq_hz, t->settle, s->settle_time)
		     + t->cycles / p->freq_hz;
		cost[i] = ts * (1 + p->freq_hz);
		s->order[i] = i;
	}
	/* A state the input barely moves at some frequency still needs an
	 * absolute tolerance: a millionth of its largest amplitude. */
	for (i = 0; i < t->points; i++) {
		for (j = 0; j < n; j++)
			if (s->xscale[i][j] < 1e-6 * floor_x[j] || s->xscale[i][j] == 0)
				s->xscale[i][j] = floor_x[j] > 0 ? 1e-6 * floor_x[j] : 1e-12;
		if (s->yscale[i] < 1e-6 * floor_y || s->yscale[i] == 0)
			s->yscale[i] = floor_y > 0 ? 1e-6 * floor_y : 1e-12;
	}
	if (check_work(s, err) != 0)
		goto fail;
	sort_order(s->order, t->points, cost);
	free(cost);
	cost = NULL;
	results_finish(&s->res);
	return s;
fail:
	free(cost);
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

struct eval_ctx {
	const zmp_model *m;
	const zmp_body *body;
};

static int
vehicle_eval(void *ctx, double t, const double *x, double u, double *dxdt,
             double *y, zmp_err *err)
{
	const struct eval_ctx *c = ctx;
	zmp_kin kin;

	(void)t;
	if (y == NULL) {
		c->m->ops->rhs(c->m, x, u, dxdt, NULL);
		return 0;
	}
	c->m->ops->rhs(c->m, x, u, dxdt, &kin);
	return zmp_eq3_checked(c->body, &kin, y, err);
}

/* The vehicle as an FRA system, and the test's FRA options: shared by the
 * sweep's points and the traces so both simulate exactly the same thing. */
static void
fra_setup(const zmp_sweep *s, struct eval_ctx *ec, double f, const double *xscale,
          double yscale, zmp_fra_system *sys, zmp_fra_opts *o)
{
	const zmp_test *t = &s->res.test;

	memset(sys, 0, sizeof *sys);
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
	o->max_steps = point_step_limit(s, f);
	/* eq. 3's |tan(phi_r - phi_t)|: phi_r - phi_t is the suspension roll */
	sys->has_kink = 1;
	sys->kink_state = s->model.phi_index;
	sys->kink_level = 0;
}

/* One point or trace by the chosen propagation. */
static int
fra_any(const zmp_sweep *s, zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
        const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err)
{
	if (s->exact)
		return fra_run_exact(ws, s->exact, sys, f, o, out, err);
	return fra_run(ws, sys, f, o, out, err);
}

static void
run_point(zmp_sweep *s, zmp_fra_ws *ws, int i)
{
	struct eval_ctx ec = { &s->model, &s->body };
	zmp_fra_system sys;
	zmp_fra_opts o;
	zmp_fra_result fr;
	zmp_err err;
	double f = s->res.points[i].freq_hz;
	int rc;
	char one = 1;

	zmp_err_clear(&err);
	fra_setup(s, &ec, f, s->xscale[i], s->yscale[i], &sys, &o);
	o.cancel = &s->cancel;

	rc = fra_any(s, ws, &sys, f, &o, &fr, &err);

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

static void *
worker(void *arg)
{
	zmp_sweep *s = arg;
	zmp_fra_ws *ws = fra_ws_new(s->model.n);
	int k;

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

/* NTHREADS as asked (<= 0: one per processor), no more than there are
 * points, nor, for the closed form, than its work pays for. */
static int
thread_count(const zmp_sweep *s, int nthreads)
{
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
	for (i = 0; i < nthreads; i++)
		if (pthread_create(&s->threads[i], NULL, worker, s) != 0)
			break;
	s->nthreads = i;
	s->running = 1;
	if (i == 0) {
		/* no thread could be made: still do the work, here */
		worker(s);
	}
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
		worker(s);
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
	return s->running && atomic_load(&s->ndone) < s->res.npoints &&
	       !atomic_load(&s->cancel);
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
	free(s->order);
	free(s);
}

/* Collects (t, x, u) samples for sweep_trace; y and the kinematics are
 * computed afterwards from the model, the same way the sweep does. */
struct trace_buf {
	const zmp_sweep *s;
	zmp_trace *tr;
	int cap;
	int failed;
	zmp_err err;
};

static void
trace_sample(void *ctx, double t, const double *x, double u)
{
	struct trace_buf *b = ctx;
	zmp_trace *tr = b->tr;
	double dx[ZMP_MAX_STATE], y;
	zmp_kin kin;

	if (b->failed)
		return;
	if (tr->n == b->cap) {
		int cap = b->cap ? 2 * b->cap : 1024;
		double **arr[] = { &tr->t, &tr->steer, &tr->y_zmp, &tr->roll, &tr->a_y };
		size_t i;
		for (i = 0; i < sizeof arr / sizeof arr[0]; i++) {
			double *p = realloc(*arr[i], cap * sizeof(double));
			if (p == NULL) {
				b->failed = 1;
				zmp_err_set(&b->err, ZMP_ESYSTEM, "out of memory");
				return;
			}
			*arr[i] = p;
		}
		b->cap = cap;
	}
	b->s->model.ops->rhs(&b->s->model, x, u, dx, &kin);
	if (zmp_eq3_checked(&b->s->body, &kin, &y, &b->err) != 0) {
		b->failed = 1;
		return;
	}
	tr->t[tr->n] = t;
	tr->steer[tr->n] = u;
	tr->y_zmp[tr->n] = y;
	tr->roll[tr->n] = x[b->s->model.phi_index];
	tr->a_y[tr->n] = kin.a_Gy;
	tr->n++;
}

int
sweep_trace(zmp_sweep *s, double f, int samples_per_period, zmp_trace *out,
            zmp_err *err)
{
	const zmp_test *t = &s->res.test;
	struct eval_ctx ec = { &s->model, &s->body };
	struct trace_buf b;
	zmp_fra_system sys;
	zmp_fra_opts o;
	zmp_fra_result fr;
	zmp_fra_ws *ws;
	double xs[ZMP_MAX_STATE], ys, w = 2 * M_PI * f, nsamples;
	double complex X[ZMP_MAX_STATE], Y;
	int j, rc;

	memset(out, 0, sizeof *out);
	if (!(f > 0) || !(f <= 1000))
		return zmp_err_set(err, ZMP_EINPUT, "trace: frequency %g Hz is not in (0, 1000] Hz", f);
	if (samples_per_period < 8 || samples_per_period > 1024)
		return zmp_err_set(err, ZMP_EINPUT, "trace: %d samples a period is not in 8..1024",
		                   samples_per_period);
	/* Every sample is kept, and one point's work must stay in the budget
	 * a sweep has (the frequency need not be on the grid). */
	nsamples = (fra_settle_start(f, t->settle, s->settle_time) + t->cycles / f)
	           * f * samples_per_period;
	if (nsamples > TRACE_MAX_SAMPLES)
		return zmp_err_set(err, ZMP_EINPUT, "f = %.6g Hz: trace: %.3g samples "
		                   "(limit %ld): use fewer samples a period", f, nsamples,
		                   TRACE_MAX_SAMPLES);
	if (s->exact == NULL && point_work(s, f, NULL) > SWEEP_STEP_BUDGET)
		return zmp_err_set(err, ZMP_EINPUT, "f = %.6g Hz: trace: too much work "
		                   "(about %.3g integrator steps, limit %g)", f,
		                   point_work(s, f, NULL), SWEEP_STEP_BUDGET);
	/* scales from the analytic response at F, as for a sweep point */
	if (analytic(s, w, X, &Y) != 0)
		return zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the analytic response is singular or not finite", f);
	for (j = 0; j < s->model.n; j++)
		xs[j] = fmax(cabs(X[j]) * t->steer_amplitude, 1e-12);
	ys = fmax(cabs(Y) * t->steer_amplitude, 1e-12);
	ws = fra_ws_new(s->model.n);
	if (ws == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");

	fra_setup(s, &ec, f, xs, ys, &sys, &o);
	o.sample_dt = 1.0 / (f * samples_per_period);
	o.max_steps += (long)nsamples;   /* every sample ends a step */
	o.sample = trace_sample;
	memset(&b, 0, sizeof b);
	b.s = s;
	b.tr = out;
	o.sample_ctx = &b;

	rc = fra_any(s, ws, &sys, f, &o, &fr, err);
	fra_ws_free(ws);
	if (rc == 0 && b.failed) {
		if (err)
			*err = b.err;
		rc = -1;
	}
	if (rc != 0) {
		results_trace_free(out);
		return zmp_err_prefix(err, "f = %.6g Hz", f);
	}
	out->freq_hz = f;
	out->half_track = s->res.derived.T / 2;
	out->t_start = fr.t_start;
	out->t_end = fr.t_end;
	return 0;
}
