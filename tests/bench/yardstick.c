/* yardstick - the bare C + GSL baseline that make bench times zmptui against.
 *
 * What an engineer would write by hand for the default example (the
 * unladen stand-in GMC 2500, 1 deg, 0.1-3 Hz, 30 log-spaced points, settle
 * 3 periods and until the slowest mode has decayed to 1e-8, 4 correlated
 * cycles): the 4-state yaw-roll model with the two correlation integrals as
 * extra ODE states, GSL's rk8pd driver at 1e-8, eq. 3 on a flat road.  No
 * config parser, no threads, no output formatting beyond one line a point.
 * It shares no code with zmptui (doc/architecture.md §3): the figures in
 * doc/benchmarks.md are ratios of its whole-process time to zmptui's. */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>

#define G0 9.80665

struct veh {
	double m, ms, a, b, T, h, hR, hu, Ixx, Izz, Cf, Cr, Kp, Cp, U, d0;
	double hs, IxxR, MA[16], MB[4];
	double w;
	int corr;
};

/* eq. 3 on a flat road (theta = q = a_Gz = 0, I_xz = I_yz = 0), ISO out */
static double
yzmp(const struct veh *v, const double *x, const double *dx)
{
	double phi = x[2], ay = dx[0] + v->U * x[1] - v->ms / v->m * v->hs * dx[3];
	double ays = -ay, tn = tan(phi);
	double num = v->m * v->T * fabs(tn) * (G0 * sin(phi) - ays)
	           + 2 * (-v->Ixx * dx[3] + v->m * G0 * v->h * sin(phi) - v->m * v->h * ays);
	double den = 2 * v->m * (G0 / cos(phi) - ays * tn);
	return -num / den;
}

static int
rhs(double t, const double y[], double dy[], void *p)
{
	struct veh *v = p;
	double sn = sin(v->w * t), d = v->d0 * sn;
	int i;

	for (i = 0; i < 4; i++)
		dy[i] = v->MA[i * 4] * y[0] + v->MA[i * 4 + 1] * y[1] + v->MA[i * 4 + 2] * y[2]
		      + v->MA[i * 4 + 3] * y[3] + v->MB[i] * d;
	if (v->corr) {
		double yz = yzmp(v, y, dy);
		dy[4] = yz * sn;
		dy[5] = yz * cos(v->w * t);
	} else {
		dy[4] = dy[5] = 0;
	}
	return GSL_SUCCESS;
}

int
main(void)
{
	struct veh v = { 2553, 2050, 1.416, 1.924, 1.70, 0.747, 0.50, 0.387, 1100, 6400,
	                 130000, 150000, 70450, 6440, 22.35, M_PI / 180,
	                 0, 0, { 0 }, { 0 }, 0, 0 };
	double M[16] = { 0 }, A[16] = { 0 }, B[4], sig = HUGE_VAL, zs;
	gsl_matrix_view Mv = gsl_matrix_view_array(M, 4, 4);
	gsl_permutation *perm = gsl_permutation_alloc(4);
	gsl_matrix *Mi = gsl_matrix_alloc(4, 4), *J = gsl_matrix_alloc(4, 4);
	gsl_vector_complex *ev = gsl_vector_complex_alloc(4);
	gsl_eigen_nonsymm_workspace *ew = gsl_eigen_nonsymm_alloc(4);
	gsl_odeiv2_system sys = { rhs, NULL, 6, &v };
	int i, j, k, sgn;

	gsl_set_error_handler_off();
	zs = (v.m * v.h - (v.m - v.ms) * v.hu) / v.ms;
	v.hs = zs - v.hR;
	v.IxxR = v.Ixx + v.ms * v.hs * v.hs;
	M[0] = v.m; M[3] = -v.ms * v.hs; M[5] = v.Izz; M[10] = 1;
	M[12] = -v.ms * v.hs; M[15] = v.IxxR;
	A[0] = -(v.Cf + v.Cr) / v.U; A[1] = -(v.a * v.Cf - v.b * v.Cr) / v.U - v.m * v.U;
	A[4] = -(v.a * v.Cf - v.b * v.Cr) / v.U; A[5] = -(v.a * v.a * v.Cf + v.b * v.b * v.Cr) / v.U;
	A[11] = 1; A[13] = v.ms * v.hs * v.U; A[14] = v.ms * G0 * v.hs - v.Kp; A[15] = -v.Cp;
	B[0] = v.Cf; B[1] = v.a * v.Cf; B[2] = B[3] = 0;
	gsl_linalg_LU_decomp(&Mv.matrix, perm, &sgn);
	gsl_linalg_LU_invert(&Mv.matrix, perm, Mi);
	for (i = 0; i < 4; i++) {
		v.MB[i] = 0;
		for (j = 0; j < 4; j++) {
			double s = 0;
			for (k = 0; k < 4; k++)
				s += gsl_matrix_get(Mi, i, k) * A[k * 4 + j];
			v.MA[i * 4 + j] = s;
			gsl_matrix_set(J, i, j, s);
			v.MB[i] += gsl_matrix_get(Mi, i, j) * B[j];
		}
	}
	gsl_eigen_nonsymm(J, ev, ew);
	for (i = 0; i < 4; i++)
		if (-GSL_REAL(gsl_vector_complex_get(ev, i)) < sig)
			sig = -GSL_REAL(gsl_vector_complex_get(ev, i));

	for (k = 0; k < 30; k++) {
		double f = 0.1 * pow(30.0, k / 29.0), T = 1 / f, t = 0, ts, te;
		double y[6] = { 0 };
		gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd,
		                                                     T / 64, 1e-8, 1e-8);
		v.w = 2 * M_PI * f;
		ts = fmax(3 * T, log(1e8) / sig);
		ts = ceil(ts / T - 1e-9) * T;
		te = ts + 4 * T;
		v.corr = 0;
		if (gsl_odeiv2_driver_apply(d, &t, ts, y) != GSL_SUCCESS)
			return 1;
		v.corr = 1;
		gsl_odeiv2_driver_reset(d);
		if (gsl_odeiv2_driver_apply(d, &t, te, y) != GSL_SUCCESS)
			return 1;
		{
			double R = 2 / (v.d0 * 4 * T) * y[4], I = 2 / (v.d0 * 4 * T) * y[5];
			printf("%.6g\t%.10g\t%.10g\n", f, 20 * log10(hypot(R, I)),
			       atan2(I, R) * 180 / M_PI);
		}
		gsl_odeiv2_driver_free(d);
	}
	gsl_eigen_nonsymm_free(ew);
	gsl_vector_complex_free(ev);
	gsl_matrix_free(J);
	gsl_matrix_free(Mi);
	gsl_permutation_free(perm);
	return 0;
}
