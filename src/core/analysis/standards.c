/* standards.c - ISO 4138's steady-state quantities and the static rollover
 * threshold of a model (doc/physics.md §19.1, §18.2); the FMVSS 126
 * series' amplitudes (§18.4).  See standards.h. */
#include "core/analysis/standards.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <string.h>

#include "core/base/units.h"

/* x = A^-1 b for M's n x n linearisation A (rows ZMP_MAX_STATE long), or
 * for the n x n row-major J when given; 0 or -1 (singular). */
static int
solve_n(const double *J, int stride, int n, const double *b, double *x)
{
	double a[ZMP_MAX_STATE * ZMP_MAX_STATE], r[ZMP_MAX_STATE];
	gsl_matrix_view av;
	gsl_vector_view bv, xv;
	gsl_permutation *p;
	int i, sgn, st;

	for (i = 0; i < n * n; i++)
		a[i] = J[(i / n) * stride + i % n];
	memcpy(r, b, (size_t)n * sizeof *r);
	av = gsl_matrix_view_array(a, (size_t)n, (size_t)n);
	bv = gsl_vector_view_array(r, (size_t)n);
	xv = gsl_vector_view_array(x, (size_t)n);
	p = gsl_permutation_alloc((size_t)n);
	if (p == NULL)
		return -1;
	st = gsl_linalg_LU_decomp(&av.matrix, p, &sgn);
	if (st == 0 && fabs(gsl_linalg_LU_det(&av.matrix, sgn)) > 0)
		st = gsl_linalg_LU_solve(&av.matrix, p, &bv.vector, &xv.vector);
	else
		st = -1;
	gsl_permutation_free(p);
	for (i = 0; st == 0 && i < n; i++)
		if (!isfinite(x[i]))
			st = -1;
	return st == 0 ? 0 : -1;
}

#define NEWTON_MAX 30

/* The steady turn at steer D above the trim: the state X with dx/dt = 0
 * (from X's value as the first guess: Newton on the model's rhs with a
 * finite-difference Jacobian), its kinematics in KIN.  Exact at once for
 * a linear model.  0, or -1 (no steady turn there). */
static int
steady_turn(const zmp_model *m, double d, double *x, zmp_kin *kin)
{
	double f[ZMP_MAX_STATE], f2[ZMP_MAX_STATE], J[ZMP_MAX_STATE * ZMP_MAX_STATE];
	double dx[ZMP_MAX_STATE], xp[ZMP_MAX_STATE];
	int n = m->n, it, i, j;
	double prev = HUGE_VAL;

	if (m->ops->linear) {
		/* M dx/dt = A x + B delta + E exactly: one step of x -= A^-1 M f */
		double r[ZMP_MAX_STATE];
		if (m->ops->rhs(m, x, m->delta_trim + d, f, NULL, NULL) != 0)
			return -1;
		for (i = 0; i < n; i++) {
			r[i] = 0;
			for (j = 0; j < n; j++)
				r[i] += m->M[i * ZMP_MAX_STATE + j] * f[j];
		}
		if (solve_n(m->A, ZMP_MAX_STATE, n, r, dx) != 0)
			return -1;
		for (i = 0; i < n; i++)
			x[i] -= dx[i];
		return m->ops->rhs(m, x, m->delta_trim + d, f, kin, NULL) == 0 ? 0 : -1;
	}

	/* Newton converges in a few steps where a steady turn exists; near a
	 * fold it stalls or grows: give up there (the callers bisect) */
	for (it = 0; it < NEWTON_MAX; it++) {
		double nf = 0, ns = 0;
		if (m->ops->rhs(m, x, m->delta_trim + d, f, NULL, NULL) != 0)
			return -1;
		for (j = 0; j < n; j++) {
			double h = model_fd_step(m, j);
			memcpy(xp, x, (size_t)n * sizeof *xp);
			xp[j] += h;
			if (m->ops->rhs(m, xp, m->delta_trim + d, f2, NULL, NULL) != 0)
				return -1;
			for (i = 0; i < n; i++)
				J[i * n + j] = (f2[i] - f[i]) / h;
		}
		for (i = 0; i < n; i++)
			f[i] = -f[i];
		if (solve_n(J, n, n, f, dx) != 0)
			return -1;
		for (i = 0; i < n; i++) {
			x[i] += dx[i];
			nf = fmax(nf, fabs(dx[i]));
			ns = fmax(ns, fabs(x[i]));
		}
		if (m->ops->linear || nf <= 1e-13 * fmax(ns, 1e-3))
			break;
		if (it >= 6 && nf > prev)
			return -1;   /* growing: no turn here */
		prev = nf;
	}
	if (it == NEWTON_MAX)
		return -1;
	if (m->ops->rhs(m, x, m->delta_trim + d, f, kin, NULL) != 0)
		return -1;
	for (i = 0; i < n; i++)
		if (!isfinite(x[i]) || fabs(f[i]) > 1e-6 * fmax(1, fabs(x[i])))
			return -1;
	return 0;
}

/* What the thresholds watch at a steady turn: |y_zmp| / (T/2) - 1 and the
 * smallest wheel load over its static value, each >= 0 when reached. */
static void
watch(const zmp_model *m, const zmp_body *b, const zmp_kin *k, const double *fz0,
      double *gz, double *gl)
{
	double y;
	int i;

	*gz = zmp_eq3(b, k, &y) == 0 ? fabs(y) / (b->T / 2) - 1 : 1;   /* tipped: reached */
	*gl = -HUGE_VAL;
	for (i = 0; i < ZMP_NWHEELS; i++)
		*gl = fmax(*gl, -k->Fz[i] / fz0[i]);
	(void)m;
}

/* The steer magnitude of the first threshold crossing (which = 0 ZMP, 1
 * load) turning to SIDE between D0 (state X0, not reached) and D1
 * (reached), bisected to 1e-12 rad; |a_Gy - AY0| there, in g, in *G. */
static int
bisect(const zmp_model *m, const zmp_body *b, const double *fz0, int which, int side,
       double ay0, double d0, const double *x0, double d1, double *g)
{
	double lo = d0, hi = d1, x[ZMP_MAX_STATE], xl[ZMP_MAX_STATE], gz, gl;
	zmp_kin k;

	memcpy(xl, x0, sizeof xl);
	while (hi - lo > (m->ops->linear ? 1e-12 : 1e-10) * fmax(1, hi)) {
		double mid = 0.5 * (lo + hi);
		memcpy(x, xl, sizeof x);
		if (steady_turn(m, side * mid, x, &k) != 0)
			return -1;
		watch(m, b, &k, fz0, &gz, &gl);
		if ((which ? gl : gz) >= 0) {
			hi = mid;
		} else {
			lo = mid;
			memcpy(xl, x, sizeof xl);
		}
	}
	memcpy(x, xl, sizeof x);
	if (steady_turn(m, side * hi, x, &k) != 0)
		return -1;
	*g = fabs(k.a_Gy - ay0) / ZMP_G;
	return 0;
}

/* The thresholds turning to the side SIDE (+1 left, -1 right): steady
 * turns from the trim in steps of about 0.01 g of a_Gy (at the linear
 * gain), the first crossing of each bisected.  A model that is not linear
 * stops where its steady turn ends (the tyres saturate: a_Gy stops
 * growing, or Newton finds none) or at STEER_LIMIT. */
/* One steady turn at D (rad, to SIDE) from the guess X: 0 and X, K, *A
 * (|a_Gy - AY0|) when it exists and, for a model that is not linear, its
 * a_Gy grows past APREV (else the tyres have saturated). */
static int
turn_ok(const zmp_model *m, int side, double ay0, double aprev, double d, double *x,
        zmp_kin *k, double *a)
{
	if (steady_turn(m, side * d, x, k) != 0)
		return -1;
	*a = side * (k->a_Gy - ay0);
	return m->ops->linear || *a > aprev ? 0 : -1;
}

/* The thresholds turning to the side SIDE (+1 left, -1 right): steady
 * turns from the trim in steps of about 0.01 g of a_Gy (at the linear
 * gain), the first crossing of each bisected.  A model that is not linear
 * stops where its steady turns end (a fold: Newton finds none) or stop
 * growing (the tyres' peak), located to 1e-9 rad, or at STEER_LIMIT; the
 * largest a_Gy is then *SLIDES (g). */
static void
thresholds(const zmp_model *m, const zmp_body *b, double gain, double steer_limit, int side,
           double *srt, double *srt_load, double *slides)
{
	double fz0[ZMP_NWHEELS], x[ZMP_MAX_STATE], xprev[ZMP_MAX_STATE], d, dprev = 0;
	/* a linear model's thresholds are smooth in the steer: coarser steps */
	double step = (m->ops->linear ? 0.05 : 0.01) * ZMP_G / fabs(gain);
	double aprev = 0, amax = 0, ay0, gz, gl, a = 0, g;
	double limit = m->ops->linear ? 10 * ZMP_G / fabs(gain) : steer_limit;
	zmp_kin k;
	int zdone = 0, ldone = 0, last = 0;

	*srt = *srt_load = *slides = NAN;
	model_static_loads(m, fz0);
	memcpy(x, m->x_trim, sizeof x);
	if (steady_turn(m, 0, x, &k) != 0)
		return;
	ay0 = k.a_Gy;
	memcpy(xprev, x, sizeof xprev);
	while (!(zdone && ldone) && dprev < limit && !last) {
		d = fmin(dprev + step, limit);
		memcpy(x, xprev, sizeof x);
		if (turn_ok(m, side, ay0, aprev, d, x, &k, &a) != 0) {
			double lo = dprev, hi = d, xm[ZMP_MAX_STATE], am;
			zmp_kin km;
			if (m->ops->linear)
				break;
			while (hi - lo > 1e-9) {
				double mid = 0.5 * (lo + hi);
				memcpy(xm, xprev, sizeof xm);
				if (turn_ok(m, side, ay0, aprev, mid, xm, &km, &am) == 0) {
					lo = mid;
					memcpy(x, xm, sizeof x);
					k = km;
					a = am;
				} else {
					hi = mid;
				}
			}
			if (lo == dprev)
				break;
			d = lo;
			last = 1;
		}
		amax = fmax(amax, a);
		watch(m, b, &k, fz0, &gz, &gl);
		if (!zdone && gz >= 0) {
			zdone = 1;
			if (bisect(m, b, fz0, 0, side, ay0, dprev, xprev, d, &g) == 0)
				*srt = g;
		}
		if (!ldone && gl >= 0) {
			ldone = 1;
			if (bisect(m, b, fz0, 1, side, ay0, dprev, xprev, d, &g) == 0)
				*srt_load = g;
		}
		aprev = a;
		dprev = d;
		memcpy(xprev, x, sizeof xprev);
	}
	if ((!zdone || !ldone) && !m->ops->linear)   /* linear tyres never slide */
		*slides = amax / ZMP_G;
}

int
standards_steady(const zmp_model *m, const zmp_body *b, double steer_limit, zmp_steady *out,
                 zmp_err *err)
{
	double xs[ZMP_MAX_STATE], nb[ZMP_MAX_STATE], x[ZMP_MAX_STATE], dx[ZMP_MAX_STATE];
	double d1 = m->ops->linear ? 1.0 : 1e-6, r, ay, phi, v, L = m->d.L, U = m->U, K;
	double s[2][3];
	zmp_kin k0, k1;
	int i, n = m->n, side;

	for (i = 0; i < n; i++)
		nb[i] = -m->B[i];
	if (solve_n(m->A, ZMP_MAX_STATE, n, nb, xs) != 0)
		return zmp_err_set(err, ZMP_ECOMPUTE, "steady state: the model has no steady turn "
		                   "(its linearisation is singular)");
	/* per radian of steer: the model's own kinematics at the trim and D1
	 * above it along the linear steady state (exact for a linear model) */
	if (m->ops->rhs(m, m->x_trim, m->delta_trim, dx, &k0, err) != 0)
		return -1;
	for (i = 0; i < n; i++)
		x[i] = m->x_trim[i] + xs[i] * d1;
	if (m->ops->rhs(m, x, m->delta_trim + d1, dx, &k1, err) != 0)
		return -1;
	r = (k1.r - k0.r) / d1;
	ay = (k1.a_Gy - k0.a_Gy) / d1;
	phi = (k1.phi_r - k0.phi_r) / d1;
	v = xs[0];
	if (!(fabs(ay) > 0) || !isfinite(ay))
		return zmp_err_set(err, ZMP_ECOMPUTE, "steady state: no steady lateral acceleration");
	K = (1 - L * r / U) / ay;   /* rad per m/s^2 */
	out->understeer_deg_per_g = K * ZMP_G / ZMP_DEG;
	out->roll_deg_per_g = phi / ay * ZMP_G / ZMP_DEG;
	out->sideslip_deg_per_g = v / U / ay * ZMP_G / ZMP_DEG;
	out->yaw_rate_gain_1_s = r;
	out->characteristic_speed_m_s = out->critical_speed_m_s = NAN;
	/* neutral steer within rounding has neither speed */
	if (K * ZMP_G / ZMP_DEG > 1e-9)
		out->characteristic_speed_m_s = sqrt(L / K);
	else if (K * ZMP_G / ZMP_DEG < -1e-9)
		out->critical_speed_m_s = sqrt(-L / K);
	/* both directions (a bank makes them differ): the lower threshold; on
	 * a flat road the vehicle is symmetric and one side is both */
	for (side = 0; side < 2; side++)
		if (side == 1 && m->phi_t == 0)
			memcpy(s[1], s[0], sizeof s[1]);
		else
			thresholds(m, b, ay, steer_limit, side ? -1 : 1, &s[side][0], &s[side][1],
			           &s[side][2]);
	out->srt_g = fmin(s[0][0], s[1][0]);
	out->srt_load_g = fmin(s[0][1], s[1][1]);
	if (isnan(s[0][0]) || isnan(s[1][0]))
		out->srt_g = NAN;
	if (isnan(s[0][1]) || isnan(s[1][1]))
		out->srt_load_g = NAN;
	out->slides_g = NAN;
	if (isnan(out->srt_g) || isnan(out->srt_load_g))
		out->slides_g = fmin(isnan(s[0][2]) ? HUGE_VAL : s[0][2],
		                     isnan(s[1][2]) ? HUGE_VAL : s[1][2]);
	if (!isfinite(out->slides_g))
		out->slides_g = NAN;
	return 0;
}

int
standards_fmvss126_amplitudes(double a_deg, double *amp, int max)
{
	double final = 6.5 * a_deg <= 300 ? fmax(6.5 * a_deg, 270) : 300;
	int n = 0, k;

	if (!(a_deg > 0) || max < 1)
		return 0;
	for (k = 0; n < max - 1; k++) {
		double a = (1.5 + 0.5 * k) * a_deg;
		if (a >= final * (1 - 1e-12))
			break;
		amp[n++] = a;
	}
	amp[n++] = final;
	return n;
}
