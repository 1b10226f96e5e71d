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
#include "core/sweep_int.h"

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

/* The analytic response at w: states X (per rad of steer), y_zmp and
 * (COP, may be NULL) y_cop from the model's linearised wheel loads. */
int
sweep_analytic(const zmp_sweep *s, double w, double complex X[ZMP_MAX_STATE],
         double complex *Y, double complex *COP)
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
	if (COP != NULL) {
		double complex c = m->Cu;
		for (j = 0; j < m->n; j++)
			c += m->Cx[j] * X[j];
		if (!isfinite(creal(c)) || !isfinite(cimag(c)))
			return -1;
		*COP = c;
	}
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
double
sweep_point_work(const zmp_sweep *s, double f, double *stiff)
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
	double lim = POINT_STEP_FACTOR * sweep_point_work(s, f, NULL) + POINT_STEP_SLACK;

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
		total += sweep_point_work(s, r->points[i].freq_hz, &st);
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
	s->copscale = calloc(n, sizeof *s->copscale);
	if (!s->res.points || !s->xscale || !s->yscale || !s->order || !s->copscale)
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
	if (check_modes(s, share, err) != 0)
		goto fail;
	choose_propagation(s);

	/* the static ZMP offset at the trim (zero on a flat road) */
	if (s->model.ops->rhs(&s->model, s->model.x_trim, s->model.delta_trim, dx, &kin,
	                      err) != 0 ||
	    zmp_eq3_checked(&s->body, &kin, &s->res.y0, err) != 0) {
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
		double complex X[ZMP_MAX_STATE], Y, C;
		if (sweep_analytic(s, w, X, &Y, &C) != 0) {
			zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the analytic response is singular or not finite",
			            p->freq_hz);
			goto fail;
		}
		p->lin_re = creal(Y);
		p->lin_im = cimag(Y);
		p->lin_cop_re = creal(C);
		p->lin_cop_im = cimag(C);
		p->lift_by = ZMP_LIFT_NONE;
		p->lift_time_s = -1;
		p->lift_wheel = -1;
		p->spin_time_s = -1;
		s->copscale[i] = fmax(cabs(C) * t->steer_amplitude, 1e-12);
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
	y[NCORR + W_SPIN] = fabs(atan(x[0] / c->m->U)) / c->spin;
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
	o->max_steps = point_step_limit(s, f);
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

/* One point's run; a model that is not linear gets more whole periods of
 * settling until its response is periodic (doc/physics.md §11). */
static int
point_fra(zmp_sweep *s, zmp_fra_ws *ws, int i, zmp_fra_result *fr, zmp_err *err)
{
	struct eval_ctx ec;
	zmp_fra_system sys;
	zmp_fra_opts o;
	double f = s->res.points[i].freq_hz;

	sweep_fra_setup(s, &ec, f, s->xscale[i], s->yscale[i], s->copscale[i], &sys, &o);
	o.cancel = &s->cancel;
	for (;;) {
		double next;
		if (sweep_fra_any(s, ws, &sys, f, &o, fr, err) != 0)
			return -1;
		if (fr->stopped || fr->residual <= SETTLED_RESIDUAL || s->model.ops->linear)
			return 0;
		next = 2 * fmax(fr->t_start, o.settle_time);
		if (next > SETTLE_LIMIT_S)
			return 0;
		o.settle_time = next;
		o.decay_rate = 0;      /* the decay estimate is the linearisation's */
		o.max_steps = o.max_steps * 2;
	}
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
	rc = point_fra(s, ws, i, &fr, &err);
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

static void *
worker(void *arg)
{
	zmp_sweep *s = arg;
	zmp_fra_ws *ws = fra_ws_new_outputs(s->model.n, NCORR);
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
	free(s->copscale);
	free(s->order);
	free(s);
}
