/* The yaw-roll model (doc/physics.md §2) against closed forms: steady-state
 * yaw-rate gain U/(L + K_us U^2), steady roll gradient
 * m_s h_s/(K_phi - m_s g h_s), the trim on a bank, and eigenvalues that
 * really are roots of det(lambda M - A). */
#include <complex.h>
#include <stdlib.h>
#include <gsl/gsl_linalg.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/model/model.h"
#include "core/analysis/sweep.h"
#include "core/model/vehicle.h"

static const double g = 9.80665;

/* Solve the steady state rhs(x, delta) = 0 by probing the affine RHS. */
static void
steady_state(const zmp_model *m, double delta, double *x)
{
	double J[16], b[4], f0[4], f[4], e[4] = { 0 };
	int i, j, s;
	gsl_matrix_view Jv = gsl_matrix_view_array(J, 4, 4);
	gsl_vector_view bv = gsl_vector_view_array(b, 4), xv = gsl_vector_view_array(x, 4);
	gsl_permutation *p = gsl_permutation_alloc(4);

	m->ops->rhs(m, e, 0, f0, NULL, NULL);
	for (j = 0; j < 4; j++) {
		e[j] = 1;
		m->ops->rhs(m, e, 0, f, NULL, NULL);
		for (i = 0; i < 4; i++)
			J[i * 4 + j] = f[i] - f0[i];
		e[j] = 0;
	}
	m->ops->rhs(m, e, delta, f, NULL, NULL);
	for (i = 0; i < 4; i++)
		b[i] = -f[i];
	gsl_linalg_LU_decomp(&Jv.matrix, p, &s);
	gsl_linalg_LU_solve(&Jv.matrix, p, &bv.vector, &xv.vector);
	gsl_permutation_free(p);
}

/* det(lambda M - A) by Gaussian elimination, for the eigenvalue check. */
static double complex
char_det(const zmp_model *m, double complex l)
{
	double complex Z[4][4], det = 1;
	int i, j, k;

	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			Z[i][j] = l * m->M[i * ZMP_MAX_STATE + j] - m->A[i * ZMP_MAX_STATE + j];
	for (k = 0; k < 4; k++) {
		int piv = k;
		for (i = k + 1; i < 4; i++)
			if (cabs(Z[i][k]) > cabs(Z[piv][k]))
				piv = i;
		if (piv != k) {
			for (j = 0; j < 4; j++) {
				double complex t = Z[k][j];
				Z[k][j] = Z[piv][j];
				Z[piv][j] = t;
			}
			det = -det;
		}
		det *= Z[k][k];
		if (Z[k][k] == 0)
			return 0;
		for (i = k + 1; i < 4; i++) {
			double complex f = Z[i][k] / Z[k][k];
			for (j = k; j < 4; j++)
				Z[i][j] -= f * Z[k][j];
		}
	}
	return det;
}

int
main(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_model m;
	zmp_err err;
	double x[4], dx[4], re[8], im[8], share[8];
	int n, i, speed;

	example_vehicle(&v, &t);
	CHECK(vehicle_derive(&v, &d, &err) == 0);

	/* Steady state at three speeds. */
	for (speed = 0; speed < 3; speed++) {
		double U = 10 + 10 * speed, Kus, want;
		t.speed = U;
		CHECK(model_init(&m, &zmp_model_yawroll, &d, &t, &err) == 0);
		steady_state(&m, 0.01, x);
		Kus = d.m / d.L * (d.b / d.Cf - d.a / d.Cr);
		want = U / (d.L + Kus * U * U);
		CHECK_NEAR(x[1] / 0.01, want, 1e-10, 0);
		/* roll gradient phi / a_y with a_y = U r in the steady turn */
		want = d.ms * d.hs / (d.Kphi - d.ms * g * d.hs);
		CHECK_NEAR(x[2] / (U * x[1]), want, 1e-10, 0);
		CHECK_NEAR(x[3], 0, 0, 1e-15);
		/* a left steer rolls the body to the right: phi > 0 */
		CHECK(x[1] > 0 && x[2] > 0);
	}
	/* The stand-in's roll gradient is about 6 deg/g (doc/physics.md §6). */
	CHECK_NEAR(d.ms * d.hs / (d.Kphi - d.ms * g * d.hs) * g * 180 / M_PI, 6.0, 0.05, 0);

	/* Trim on a bank of 5 degrees: a true equilibrium with r = p = 0 and
	 * phi_0 = m_s g h_s sin(phi_t) / (K_phi - m_s g h_s). */
	t.speed = 22.35;
	t.bank_angle = 5 * M_PI / 180;
	CHECK(model_init(&m, &zmp_model_yawroll, &d, &t, &err) == 0);
	m.ops->rhs(&m, m.x_trim, m.delta_trim, dx, NULL, NULL);
	for (i = 0; i < 4; i++)
		CHECK_NEAR(dx[i], 0, 0, 1e-12);
	CHECK(m.x_trim[1] == 0 && m.x_trim[3] == 0);
	CHECK_NEAR(m.x_trim[2], d.ms * g * d.hs * sin(t.bank_angle) / (d.Kphi - d.ms * g * d.hs),
	           1e-12, 0);
	/* crab and steer from rows 1-2 solved by hand:
	 * v = -m g sin(phi_t) U a / (C_r L), delta = -(a C_f - b C_r) m g sin(phi_t) / (C_f C_r L) */
	CHECK_NEAR(m.x_trim[0], -d.m * g * sin(t.bank_angle) * t.speed * d.a / (d.Cr * d.L), 1e-12, 0);
	CHECK_NEAR(m.delta_trim,
	           -(d.a * d.Cf - d.b * d.Cr) * d.m * g * sin(t.bank_angle) / (d.Cf * d.Cr * d.L),
	           1e-12, 0);
	/* flat road: the trim is all zero */
	t.bank_angle = 0;
	CHECK(model_init(&m, &zmp_model_yawroll, &d, &t, &err) == 0);
	CHECK(m.x_trim[0] == 0 && m.x_trim[2] == 0 && m.delta_trim == 0);

	/* Eigenvalues: roots of det(lambda M - A), sorted, stable. */
	n = model_eigen(&m, re, im, share, &err);
	CHECK(n == 4);
	for (i = 0; i < n; i++) {
		double complex l = re[i] + I * im[i];
		double scale = cabs(char_det(&m, l + 1.0)) + cabs(char_det(&m, 0));
		CHECK(cabs(char_det(&m, l)) < 1e-9 * scale);
		CHECK(re[i] < 0);
		if (i > 0)
			CHECK(re[i] < re[i - 1] || (re[i] == re[i - 1] && im[i] <= im[i - 1]));
	}

	/* Refusals, naming the mode and the cause. */
	zmp_core_init();
	{
		zmp_vehicle bad = v;
		zmp_sweep *s;
		bad.roll_stiffness = 5000;      /* < m_s g h_s ~ 6741 N m/rad */
		s = sweep_new(&bad, &t, "bad.cfg", &err);
		CHECK(s == NULL);
		CHECK_STR_CONTAINS(err.msg, "roll mode");
		CHECK_STR_CONTAINS(err.msg, "roll_stiffness");
		CHECK(err.cls == ZMP_EINPUT);

		bad = v;
		bad.cornering_stiffness_rear = 40000;  /* strong oversteer */
		t.speed = 60;
		s = sweep_new(&bad, &t, "bad.cfg", &err);
		CHECK(s == NULL);
		CHECK_STR_CONTAINS(err.msg, "critical speed");
		t.speed = 22.35;

		bad = v;
		/* barely above the roll-stability limit: a real roll root so
		 * close to zero that the transient lasts for hours */
		bad.roll_stiffness = d.ms * g * d.hs * (1 + 1e-7);
		s = sweep_new(&bad, &t, "bad.cfg", &err);
		CHECK(s == NULL);
		CHECK_STR_CONTAINS(err.msg, "is over-damped: a creep");
		CHECK_STR_CONTAINS(err.msg, "check roll_damping and roll_stiffness");

		s = sweep_new(&v, &t, "ok.cfg", &err);
		CHECK(s != NULL);
		sweep_free(s);
	}
	return check_done("test_model");
}
