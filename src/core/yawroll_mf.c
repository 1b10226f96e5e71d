/* yawroll_mf.c - model yawroll-mf: the yaw-roll model with saturating tyres
 * and lateral load transfer (doc/physics.md §8, §9).
 *
 * The states, the mass matrix and every term of the equations of motion but
 * the axle forces are yawroll's (yawroll.c), so init starts from it: its
 * M (inverted here once), its kinematics rows and its linear trim as
 * Newton's first guess.  Each axle force is the sum of two wheels'
 * Magic-Formula forces under their own loads, and those loads depend on the
 * forces and on dv/dt, dr/dt (§9.1): the right-hand side solves that loop
 * by fixed-point iteration on (F_yf, F_yr) every time it is called.
 *
 * The linearisation the analytic preview and the eigenvalues use is this
 * model's own, by central differences with a Richardson step (M = I,
 * A = df/dx, B = df/ddelta at the trim).
 */
#include "core/model.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Layout of m->priv. */
#define P_MINV 0   /* M^-1, 16 */
#define P_MSHS 16  /* (m_s/m) h_s, for a_Gy */
#define P_FZNF 17  /* nominal wheel loads, front and rear (N) */
#define P_FZNR 18
#define P_KREF 19  /* sin(2 atan(1/k_2)): K_y at the nominal load */

/* The algebraic loop: relative accuracy, and iterations before giving up
 * (it contracts by the load transfer's small share, ~0.1 an iteration). */
#define LOOP_TOL 1e-12
#define LOOP_MAX 100
/* Below this share of mu0 a wheel's friction is not a tyre any more. */
#define MU_FLOOR 0.05

static const char *const mf_state_names[] = { "v", "r", "phi", "p" };

/* One wheel's lateral force at slip ALPHA and load FZ (doc/physics.md §8.1);
 * *MU_LOW is set when its friction falls below the floor. */
static double
mf_force(const zmp_model *mo, double c_axle, double fzn, double alpha, double fz,
         int *mu_low)
{
	const zmp_tyre *y = &mo->d.tyre;
	double rho, ky, mu, D, B, Ba;

	if (!(fz > 0))
		return 0;   /* lifted: no force */
	rho = fz / fzn;
	/* sin(2 atan(u)) = 2u / (1 + u^2): the same K_y(rho), without the
	 * trigonometry (this runs ~40 times a right-hand side) */
	{
		double u = rho / y->stiffness_peak_load;
		ky = c_axle / 2 * (2 * u / (1 + u * u)) / mo->priv[P_KREF];
	}
	mu = y->friction * (1 + y->friction_load_sensitivity * (rho - 1));
	if (mu < MU_FLOOR * y->friction) {
		*mu_low = 1;
		return 0;
	}
	D = mu * fz;
	B = ky / (y->shape_factor * D);
	Ba = B * alpha;
	return D * sin(y->shape_factor
	               * atan(Ba - y->curvature_factor * (Ba - atan(Ba))));
}

/* dx/dt for given axle forces: M^-1 times the right-hand side of doc/physics.md §2's
 * equations of motion with F_yf, F_yr left free. */
static void
mf_accel(const zmp_model *mo, const double *x, double fyf, double fyr, double *dxdt)
{
	const zmp_derived *d = &mo->d;
	const double *Mi = mo->priv + P_MINV;
	double g = ZMP_G, st = mo->sin_phi_t, mshs = d->ms * d->hs, q[4];
	int i;

	q[0] = fyf + fyr - d->m * mo->U * x[1] - d->m * g * st;
	q[1] = d->a * fyf - d->b * fyr;
	q[2] = x[3];
	q[3] = mshs * mo->U * x[1] + (mshs * g - d->Kphi) * x[2] - d->Cphi * x[3]
	       + mshs * g * st;
	for (i = 0; i < 4; i++)
		dxdt[i] = Mi[i * 4] * q[0] + Mi[i * 4 + 1] * q[1] + Mi[i * 4 + 2] * q[2]
		          + Mi[i * 4 + 3] * q[3];
}

static int
mf_rhs(const zmp_model *mo, const double *x, double delta, double *dxdt,
       zmp_kin *kin, zmp_err *err)
{
	const zmp_derived *d = &mo->d;
	double U = mo->U, Fz[ZMP_NWHEELS], fyf = 0, fyr = 0, tiny;
	double af = delta - atan((x[0] + d->a * x[1]) / U);
	double ar = -atan((x[0] - d->b * x[1]) / U);
	double fnf = mo->priv[P_FZNF], fnr = mo->priv[P_FZNR];
	double hf[2] = { 0, 0 }, hr[2] = { 0, 0 };   /* the last two iterates */
	int it, low = 0;

	tiny = LOOP_TOL * 1e-6 * d->m * ZMP_G;
	for (it = 0; it < LOOP_MAX; it++) {
		double nf, nr;
		/* Aitken's delta-squared every third iterate: the map is nearly
		 * affine (the loads are affine in the forces), so the
		 * extrapolation lands close to the fixed point */
		if (it >= 2 && it % 3 == 2) {
			double df1 = hf[1] - hf[0], df2 = fyf - hf[1];
			double dr1 = hr[1] - hr[0], dr2 = fyr - hr[1];
			if (df2 - df1 != 0 && fabs(df2) < fabs(df1))
				fyf -= df2 * df2 / (df2 - df1);
			if (dr2 - dr1 != 0 && fabs(dr2) < fabs(dr1))
				fyr -= dr2 * dr2 / (dr2 - dr1);
		}
		hf[0] = hf[1];
		hf[1] = fyf;
		hr[0] = hr[1];
		hr[1] = fyr;
		mf_accel(mo, x, fyf, fyr, dxdt);
		model_wheel_loads(mo, x, dxdt, fyf, fyr, Fz);
		nf = mf_force(mo, d->Cf, fnf, af, Fz[ZMP_WHEEL_FL], &low)
		     + mf_force(mo, d->Cf, fnf, af, Fz[ZMP_WHEEL_FR], &low);
		nr = mf_force(mo, d->Cr, fnr, ar, Fz[ZMP_WHEEL_RL], &low)
		     + mf_force(mo, d->Cr, fnr, ar, Fz[ZMP_WHEEL_RR], &low);
		if (low) {
			int w;
			for (w = 0; w < ZMP_NWHEELS; w++) {
				double fn = w < ZMP_WHEEL_RL ? fnf : fnr, rho = Fz[w] / fn;
				if (Fz[w] > 0 && d->tyre.friction * (1 + d->tyre.friction_load_sensitivity
				                  * (rho - 1)) < MU_FLOOR * d->tyre.friction)
					break;
			}
			if (w == ZMP_NWHEELS)
				w = 0;
			return zmp_err_set(err, ZMP_ECOMPUTE,
			    "wheel %s: friction below %g mu0 at load %.6g N (%.3g x nominal; "
			    "friction_load_sensitivity %g)", zmp_wheel_names[w], MU_FLOOR, Fz[w],
			    Fz[w] / (w < ZMP_WHEEL_RL ? fnf : fnr),
			    d->tyre.friction_load_sensitivity);
		}
		if (fabs(nf - fyf) + fabs(nr - fyr) <= LOOP_TOL * (fabs(nf) + fabs(nr)) + tiny) {
			fyf = nf;
			fyr = nr;
			break;
		}
		fyf = nf;
		fyr = nr;
	}
	if (it == LOOP_MAX || !isfinite(fyf) || !isfinite(fyr))
		return zmp_err_set(err, ZMP_ECOMPUTE,
		    "the tyre forces and wheel loads do not converge (v = %.6g m/s, "
		    "r = %.6g rad/s, phi = %.6g rad, p = %.6g rad/s)", x[0], x[1], x[2], x[3]);
	mf_accel(mo, x, fyf, fyr, dxdt);
	if (kin != NULL)
		model_yawroll_kin(mo, x, dxdt, mo->priv[P_MSHS], fyf, fyr, kin);
	return 0;
}

/* df/dx_j (j = n: df/ddelta) at (X, DELTA), central differences with one
 * Richardson step: O(h^4), about 1e-12 relative at model_fd_step's h. */
static int
mf_column(const zmp_model *mo, const double *x0, double delta, int j, double *col,
          zmp_err *err)
{
	double x[ZMP_MAX_STATE], fp[4], fm[4], D[2][4], h = model_fd_step(mo, j);
	int k, i;

	for (k = 0; k < 2; k++, h /= 2) {
		memcpy(x, x0, sizeof x);
		if (j < 4)
			x[j] += h;
		if (mf_rhs(mo, x, j < 4 ? delta : delta + h, fp, NULL, err) != 0)
			return -1;
		memcpy(x, x0, sizeof x);
		if (j < 4)
			x[j] -= h;
		if (mf_rhs(mo, x, j < 4 ? delta : delta - h, fm, NULL, err) != 0)
			return -1;
		for (i = 0; i < 4; i++)
			D[k][i] = (fp[i] - fm[i]) / (2 * h);
	}
	for (i = 0; i < 4; i++)
		col[i] = (4 * D[1][i] - D[0][i]) / 3;
	return 0;
}

/* Trim (doc/physics.md §8.2): r = p = 0 and dv/dt = dr/dt = dp/dt = 0,
 * Newton on (v, phi, delta) from yawroll's linear trim.  On a flat road the
 * start is the answer (all zero) and Newton stops at once. */
static int
mf_trim(zmp_model *mo, zmp_err *err)
{
	static const int var[3] = { 0, 2, 4 };   /* v, phi, delta (4) */
	static const int row[3] = { 0, 1, 3 };   /* dv/dt, dr/dt, dp/dt */
	double x[ZMP_MAX_STATE] = { 0 }, f[4], J[3][4], cols[3][4];
	int it, i, k;

	x[0] = mo->x_trim[0];
	x[2] = mo->x_trim[2];
	for (it = 0; it < 50; it++) {
		double det, s[3], scale[3] = { mo->U, 1, 1 }, big = 0;
		if (mf_rhs(mo, x, mo->delta_trim, f, NULL, err) != 0)
			return -1;
		if (f[0] == 0 && f[1] == 0 && f[3] == 0)
			break;
		for (k = 0; k < 3; k++)
			if (mf_column(mo, x, mo->delta_trim, var[k], cols[k], err) != 0)
				return -1;
		for (i = 0; i < 3; i++) {
			for (k = 0; k < 3; k++)
				J[i][k] = cols[k][row[i]];
			J[i][3] = -f[row[i]];
		}
		/* Cramer's rule: 3x3, solved a few times per parameter set */
		det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1])
		    - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0])
		    + J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
		if (!(fabs(det) > 0) || !isfinite(det))
			break;
		for (k = 0; k < 3; k++) {
			double M[3][3];
			int a, b;
			for (a = 0; a < 3; a++)
				for (b = 0; b < 3; b++)
					M[a][b] = b == k ? J[a][3] : J[a][b];
			s[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
			      - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
			      + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
		}
		x[0] += s[0];
		x[2] += s[1];
		mo->delta_trim += s[2];
		for (k = 0; k < 3; k++)
			if (fabs(s[k]) / scale[k] > big)
				big = fabs(s[k]) / scale[k];
		if (big < 1e-14)
			break;
	}
	if (mf_rhs(mo, x, mo->delta_trim, f, NULL, err) != 0)
		return -1;
	if (it == 50 || !(fabs(f[0]) + fabs(f[1]) + fabs(f[3]) < 1e-9 * ZMP_G))
		return zmp_err_set(err, ZMP_EINPUT,
		    "bank_angle: no straight-running trim with these tyres (the "
		    "residual stays %.3g m/s^2): the bank is too steep for their friction",
		    fabs(f[0]) + fabs(f[1]) + fabs(f[3]));
	memcpy(mo->x_trim, x, sizeof x);
	return 0;
}

static int
mf_init(zmp_model *mo, zmp_err *err)
{
	const zmp_derived *d;
	double Mc[16], Minv[16], L0;
	int i, j, sgn, status;

	/* yawroll's M, kinematics rows, mass-matrix check and linear trim */
	if (zmp_model_yawroll.init(mo, err) != 0)
		return -1;
	d = &mo->d;
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			Mc[i * 4 + j] = mo->M[i * ZMP_MAX_STATE + j];
	{
		gsl_matrix_view mv = gsl_matrix_view_array(Mc, 4, 4);
		gsl_matrix_view iv = gsl_matrix_view_array(Minv, 4, 4);
		gsl_permutation *perm = gsl_permutation_alloc(4);
		if (perm == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		status = gsl_linalg_LU_decomp(&mv.matrix, perm, &sgn);
		if (status == 0)
			status = gsl_linalg_LU_invert(&mv.matrix, perm, &iv.matrix);
		gsl_permutation_free(perm);
		if (status != 0)
			return zmp_err_set(err, ZMP_EINPUT, "product_inertia_xz: the mass "
			                   "matrix is singular");
	}
	memset(mo->priv, 0, sizeof mo->priv);
	memcpy(mo->priv + P_MINV, Minv, sizeof Minv);
	mo->priv[P_MSHS] = d->ms * d->hs / d->m;
	/* the tyre's reference: the unladen vehicle on a flat road (§8.1) */
	L0 = d->a0 + d->b0;
	mo->priv[P_FZNF] = d->m0 * ZMP_G * d->b0 / (2 * L0);
	mo->priv[P_FZNR] = d->m0 * ZMP_G * d->a0 / (2 * L0);
	{
		double u = 1 / d->tyre.stiffness_peak_load;
		mo->priv[P_KREF] = 2 * u / (1 + u * u);   /* sin(2 atan(1/k_2)) */
	}
	if (!(d->tyre.friction > 0) || !(d->tyre.stiffness_peak_load > 0)
	    || !(d->tyre.shape_factor > 0))
		return zmp_err_set(err, ZMP_EINPUT, "friction: the [tyre] values are not usable");

	if (mf_trim(mo, err) != 0)
		return -1;
	/* the model's own linearisation at its trim, in M dx/dt = A x + B u
	 * form with M = I (eigenvalues and analytic response as for yawroll) */
	memset(mo->M, 0, sizeof mo->M);
	memset(mo->A, 0, sizeof mo->A);
	for (j = 0; j <= 4; j++) {
		double col[4];
		if (mf_column(mo, mo->x_trim, mo->delta_trim, j, col, err) != 0)
			return zmp_err_prefix(err, "trim");
		for (i = 0; i < 4; i++) {
			if (j < 4)
				mo->A[i * ZMP_MAX_STATE + j] = col[i];
			else
				mo->B[i] = col[i];
		}
	}
	for (i = 0; i < 4; i++)
		mo->M[i * ZMP_MAX_STATE + i] = 1;
	return 0;
}

const zmp_model_ops zmp_model_yawroll_mf = {
	"yawroll-mf", mf_init, mf_rhs, mf_state_names, 0, 1
};
