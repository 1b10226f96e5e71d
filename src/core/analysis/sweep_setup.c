/* sweep_setup.c - what sweep_new() works out before any simulation: the
 * analytic response, the modes and their refusals, the choice of
 * propagation, the work estimates and bounds, the grid and the queue's
 * order (doc/physics.md §4, §7).  Shared with sweep.c through sweep_int.h.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/response/exact.h"
#include "core/response/fra.h"
#include "core/model/model.h"
#include "core/analysis/sweep_int.h"
#include "core/model/zmp.h"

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
void
sweep_choose_propagation(zmp_sweep *s)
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

/* The slowest mode IMIN needs more than SETTLE_LIMIT_S to settle: say
 * what is wrong with it - a real eigenvalue (over-damped: a creep), an
 * oscillation with almost no damping, or just a slow mode - and name the
 * keys that drive it (doc/physics.md §4.2).  ROLL: it is a roll mode. */
static int
slow_mode_error(const zmp_sweep *s, int imin, int roll, zmp_err *err)
{
	const zmp_vehicle_result *r = &s->res;
	double re = r->eig_re[imin], im = fabs(r->eig_im[imin]);
	double wn = hypot(re, im), zeta = wn > 0 ? -re / wn : 0;
	const zmp_derived *d = &s->model.d;
	char eb[96], what[160], keys[192];

	fmt_eig(eb, sizeof eb, r->eig_re[imin], r->eig_im[imin]);
	if (im == 0)
		snprintf(what, sizeof what, "is over-damped: a creep with time constant %.4g s",
		         1 / -re);
	else if (zeta < 0.05)
		snprintf(what, sizeof what, "is too lightly damped: damping ratio %.3g at %.4g Hz",
		         zeta, im / (2 * M_PI));
	else
		snprintf(what, sizeof what, "is too slow: %.4g Hz, damping ratio %.3g",
		         im / (2 * M_PI), zeta);
	if (roll && im == 0)   /* the creep's rate is about (K_phi - m_s g h_s) / C_phi */
		snprintf(keys, sizeof keys, "roll_damping and roll_stiffness ((K_phi - m_s g h_s)"
		         " / C_phi = %.4g 1/s)", (d->Kphi - d->ms * ZMP_G * d->hs) / d->Cphi);
	else if (roll)
		snprintf(keys, sizeof keys, "roll_damping, roll_stiffness and roll_inertia");
	else
		snprintf(keys, sizeof keys, "yaw_inertia, mass, cornering_stiffness_front, "
		         "cornering_stiffness_rear and speed");
	return zmp_err_set(err, ZMP_EINPUT,
	    "the slowest mode (%s, eigenvalue %s) %s; it needs %.4g s of simulated "
	    "time to settle to tolerance %g (limit %g s): check %s",
	    roll ? "roll" : "yaw/lateral", eb, what, s->settle_time, r->test.tolerance,
	    SETTLE_LIMIT_S, keys);
}

/* Refuse parameter sets the FRA cannot settle, saying which mode and why. */
int
sweep_check_modes(zmp_sweep *s, const double *phi_share, zmp_err *err)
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
	if (s->settle_time > SETTLE_LIMIT_S)
		return slow_mode_error(s, imin, phi_share[imin] >= 0.5 * shmax, err);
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
long
sweep_point_step_limit(const zmp_sweep *s, double f)
{
	double lim = POINT_STEP_FACTOR * sweep_point_work(s, f, NULL) + POINT_STEP_SLACK;

	return lim < 4e9 ? (long)lim : 4000000000L;
}

/* Refuse a sweep whose estimated work exceeds the budget, saying why. */
int
sweep_check_work(const zmp_sweep *s, zmp_err *err)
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

int
sweep_build_grid(zmp_sweep *s)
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
void
sweep_sort_order(int *order, int n, const double *cost)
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


/* The analytic preview of every point (doc/physics.md §4.6), the response
 * amplitudes that scale the integrator's tolerances (§4.5), and the queue's
 * order: most expensive first. */
int
sweep_preview(zmp_sweep *s, zmp_err *err)
{
	const zmp_test *t = &s->res.test;
	double floor_x[ZMP_MAX_STATE] = { 0 }, floor_y = 0;
	double *cost = malloc(t->points * sizeof *cost);
	int i, j, n = s->model.n;

	if (cost == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (i = 0; i < t->points; i++) {
		zmp_point *p = &s->res.points[i];
		double w = 2 * M_PI * p->freq_hz, ts;
		double complex X[ZMP_MAX_STATE], Y, C;
		if (sweep_analytic(s, w, X, &Y, &C) != 0) {
			free(cost);
			return zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the analytic response "
			                   "is singular or not finite", p->freq_hz);
		}
		p->lin_re = creal(Y);
		p->lin_im = cimag(Y);
		p->lin_cop_re = creal(C);
		p->lin_cop_im = cimag(C);
		p->lift_by = ZMP_LIFT_NONE;
		p->lift_time_s = -1;
		p->lift_wheel = -1;
		p->lift_zmp_s = p->lift_load_s = -1;
		p->spin_time_s = -1;
		s->copscale[i] = fmax(cabs(C) * t->steer_amplitude, 1e-12);
		p->state = ZMP_PT_ANALYTIC;
		p->peak_margin = 2 * (cabs(Y) * t->steer_amplitude + fabs(s->res.y0)) / s->res.derived.T;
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
	sweep_sort_order(s->order, t->points, cost);
	free(cost);
	return 0;
}
