/* yawroll.c - the linear yaw-roll model of doc/physics.md §2.
 *
 * States x = [v, r, phi, p].  The descriptor form M dx/dt = A x + B delta + E
 * is solved for dx/dt once at init (M^-1 A, M^-1 B, M^-1 E kept in priv), so
 * the right-hand side the integrator calls thousands of times per frequency
 * is a 4x4 product and nothing else.
 */
#include "core/model/model.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <string.h>

/* Layout of m->priv. */
#define P_MA 0    /* M^-1 A, 16 */
#define P_MB 16   /* M^-1 B, 4  */
#define P_ME 20   /* M^-1 E, 4  */
#define P_MSHS 24 /* (m_s/m) h_s, for a_Gy */

static const char *const yawroll_state_names[] = { "v", "r", "phi", "p" };

/* Trim: straight along the road, r = p = 0.  Rows 1-2 give the crab v
 * and the steer; row 4 the roll.  The 2x2 determinant is -Cf Cr L / U,
 * never zero for a physical vehicle.  A, B, E row-major 4x4, 4, 4. */
static void
yawroll_trim(zmp_model *mo, const double *A, const double *B, const double *E)
{
	const zmp_derived *d = &mo->d;
	double g = ZMP_G, st = sin(mo->phi_t), mshs = d->ms * d->hs;
	double a11 = A[0 * 4 + 0], a21 = A[1 * 4 + 0];
	double det = a11 * B[1] - B[0] * a21;
	double v0 = (-E[0] * B[1] + B[0] * E[1]) / det;
	double d0 = (-a11 * E[1] + a21 * E[0]) / det;
	double kr = d->Kphi - mshs * g;

	memset(mo->x_trim, 0, sizeof mo->x_trim);
	mo->x_trim[0] = v0;
	mo->x_trim[2] = kr != 0 ? mshs * g * st / kr : 0;
	mo->delta_trim = d0;
}

static int
yawroll_init(zmp_model *mo, zmp_err *err)
{
	const zmp_derived *d = &mo->d;
	double U = mo->U, g = ZMP_G, st = sin(mo->phi_t);
	double mshs = d->ms * d->hs;
	double M[16], A[16], B[4], E[4], Minv[16];
	double Mc[16];
	int i, j, k, sgn, status;

	mo->n = 4;
	mo->phi_index = 2;
	memset(M, 0, sizeof M);
	memset(A, 0, sizeof A);
	M[0 * 4 + 0] = d->m;    M[0 * 4 + 3] = -mshs;
	M[1 * 4 + 1] = d->Izz;  M[1 * 4 + 3] = -d->Ixz;
	M[2 * 4 + 2] = 1;
	M[3 * 4 + 0] = -mshs;   M[3 * 4 + 1] = -d->Ixz;  M[3 * 4 + 3] = d->IxxR;

	A[0 * 4 + 0] = -(d->Cf + d->Cr) / U;
	A[0 * 4 + 1] = -(d->a * d->Cf - d->b * d->Cr) / U - d->m * U;
	A[1 * 4 + 0] = -(d->a * d->Cf - d->b * d->Cr) / U;
	A[1 * 4 + 1] = -(d->a * d->a * d->Cf + d->b * d->b * d->Cr) / U;
	A[2 * 4 + 3] = 1;
	A[3 * 4 + 1] = mshs * U;
	A[3 * 4 + 2] = mshs * g - d->Kphi;
	A[3 * 4 + 3] = -d->Cphi;

	B[0] = d->Cf; B[1] = d->a * d->Cf; B[2] = 0; B[3] = 0;
	E[0] = -d->m * g * st; E[1] = 0; E[2] = 0; E[3] = mshs * g * st;

	/* M^-1 by LU: M is symmetric positive definite for any physical
	 * vehicle, but Ixz can be large enough to make it singular. */
	{
		gsl_matrix_view mv;
		gsl_matrix_view iv = gsl_matrix_view_array(Minv, 4, 4);
		gsl_permutation *perm = gsl_permutation_alloc(4);
		if (perm == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		memcpy(Mc, M, sizeof Mc);
		mv = gsl_matrix_view_array(Mc, 4, 4);
		status = gsl_linalg_LU_decomp(&mv.matrix, perm, &sgn);
		if (status == 0 && fabs(gsl_linalg_LU_det(&mv.matrix, sgn)) <
		    1e-12 * d->m * d->Izz * d->IxxR)
			status = GSL_ESING;
		if (status == 0)
			status = gsl_linalg_LU_invert(&mv.matrix, perm, &iv.matrix);
		gsl_permutation_free(perm);
		if (status != 0)
			return zmp_err_set(err, ZMP_EINPUT,
			    "product_inertia_xz: the mass matrix is singular "
			    "(I_xz^2 too large against I_zz I_xxR)");
	}
	for (i = 0; i < 4; i++) {
		double sb = 0, se = 0;
		for (j = 0; j < 4; j++) {
			double s = 0;
			for (k = 0; k < 4; k++)
				s += Minv[i * 4 + k] * A[k * 4 + j];
			mo->priv[P_MA + i * 4 + j] = s;
			sb += Minv[i * 4 + j] * B[j];
			se += Minv[i * 4 + j] * E[j];
		}
		mo->priv[P_MB + i] = sb;
		mo->priv[P_ME + i] = se;
	}
	mo->priv[P_MSHS] = mshs / d->m;

	/* Linearisation for eigenvalues and the analytic response. */
	memset(mo->M, 0, sizeof mo->M);
	memset(mo->A, 0, sizeof mo->A);
	for (i = 0; i < 4; i++) {
		for (j = 0; j < 4; j++) {
			mo->M[i * ZMP_MAX_STATE + j] = M[i * 4 + j];
			mo->A[i * ZMP_MAX_STATE + j] = A[i * 4 + j];
		}
		mo->B[i] = B[i];
	}
	memset(mo->Kx, 0, sizeof mo->Kx);
	memset(mo->Kd, 0, sizeof mo->Kd);
	mo->Kx[ZMP_KIN_PHI * ZMP_MAX_STATE + 2] = 1;
	mo->Kx[ZMP_KIN_P * ZMP_MAX_STATE + 3] = 1;
	mo->Kd[ZMP_KIN_PDOT * ZMP_MAX_STATE + 3] = 1;
	mo->Kx[ZMP_KIN_R * ZMP_MAX_STATE + 1] = 1;
	mo->Kd[ZMP_KIN_RDOT * ZMP_MAX_STATE + 1] = 1;
	mo->Kd[ZMP_KIN_AGY * ZMP_MAX_STATE + 0] = 1;
	mo->Kx[ZMP_KIN_AGY * ZMP_MAX_STATE + 1] = U;
	mo->Kd[ZMP_KIN_AGY * ZMP_MAX_STATE + 3] = -mshs / d->m;

	yawroll_trim(mo, A, B, E);
	return 0;
}

static int
yawroll_rhs(const zmp_model *mo, const double *x, double delta, double *dxdt,
            zmp_kin *kin, zmp_err *err)
{
	const double *MA = mo->priv + P_MA, *MB = mo->priv + P_MB, *ME = mo->priv + P_ME;
	int i;

	for (i = 0; i < 4; i++)
		dxdt[i] = MA[i * 4 + 0] * x[0] + MA[i * 4 + 1] * x[1]
		        + MA[i * 4 + 2] * x[2] + MA[i * 4 + 3] * x[3]
		        + MB[i] * delta + ME[i];
	/* the linear tyres' forces in the load transfer, never clamped
	 * (doc/physics.md §10.1) */
	if (kin != NULL)
		model_yawroll_kin(mo, x, dxdt, mo->priv[P_MSHS],
		                  mo->d.Cf * (delta - (x[0] + mo->d.a * x[1]) / mo->U),
		                  -mo->d.Cr * (x[0] - mo->d.b * x[1]) / mo->U, kin);
	(void)err;
	return 0;
}

const zmp_model_ops zmp_model_yawroll = {
	"yawroll", yawroll_init, yawroll_rhs, yawroll_state_names, 1, 0
};
