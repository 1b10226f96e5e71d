/* test_tyre.c - model yawroll-mf and the tyre-load outputs of both models
 * (doc/physics.md §8, §9, §10) against closed forms and doc/physics.md §2's linear model. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "example_vehicle.h"

#include "core/model/model.h"
#include "core/model/params.h"
#include "core/analysis/sweep.h"
#include "core/base/units.h"
#include "core/model/vehicle.h"

static const zmp_model_ops *
mf(void)
{
	return model_find("yawroll-mf");
}

/* Solve the n x n system A x = b (row-major, stride ZMP_MAX_STATE) in place
 * by Gaussian elimination with partial pivoting. */
static void
solve(int n, double A[ZMP_MAX_STATE * ZMP_MAX_STATE], double *b)
{
	int i, j, k;

	for (k = 0; k < n; k++) {
		int piv = k;
		for (i = k + 1; i < n; i++)
			if (fabs(A[i * ZMP_MAX_STATE + k]) > fabs(A[piv * ZMP_MAX_STATE + k]))
				piv = i;
		for (j = 0; j < n; j++) {
			double t = A[k * ZMP_MAX_STATE + j];
			A[k * ZMP_MAX_STATE + j] = A[piv * ZMP_MAX_STATE + j];
			A[piv * ZMP_MAX_STATE + j] = t;
		}
		{
			double t = b[k];
			b[k] = b[piv];
			b[piv] = t;
		}
		for (i = k + 1; i < n; i++) {
			double f = A[i * ZMP_MAX_STATE + k] / A[k * ZMP_MAX_STATE + k];
			for (j = k; j < n; j++)
				A[i * ZMP_MAX_STATE + j] -= f * A[k * ZMP_MAX_STATE + j];
			b[i] -= f * b[k];
		}
	}
	for (i = n - 1; i >= 0; i--) {
		for (j = i + 1; j < n; j++)
			b[i] -= A[i * ZMP_MAX_STATE + j] * b[j];
		b[i] /= A[i * ZMP_MAX_STATE + i];
	}
}

/* The steady turn of M's linearisation at steer DELTA: A x = -B delta. */
static void
steady_linear(const zmp_model *m, double delta, double *x)
{
	double A[ZMP_MAX_STATE * ZMP_MAX_STATE];
	int i;

	memcpy(A, m->A, sizeof A);
	for (i = 0; i < m->n; i++)
		x[i] = -m->B[i] * delta;
	solve(m->n, A, x);
}

/* M^-1 A and M^-1 B of a model's linearisation. */
static void
state_matrix(const zmp_model *m, double *F, double *G)
{
	int j, i;

	for (j = 0; j <= m->n; j++) {
		double Mc[ZMP_MAX_STATE * ZMP_MAX_STATE], col[ZMP_MAX_STATE];
		memcpy(Mc, m->M, sizeof Mc);
		for (i = 0; i < m->n; i++)
			col[i] = j < m->n ? m->A[i * ZMP_MAX_STATE + j] : m->B[i];
		solve(m->n, Mc, col);
		for (i = 0; i < m->n; i++) {
			if (j < m->n)
				F[i * m->n + j] = col[i];
			else
				G[i] = col[i];
		}
	}
}

static void
init_model(zmp_model *m, const zmp_model_ops *ops, const zmp_vehicle *v,
           const zmp_test *t)
{
	zmp_derived d;
	zmp_err err;

	CHECK(vehicle_derive(v, &d, &err) == 0);
	CHECK(model_init(m, ops, &d, t, &err) == 0);
}

/* On a flat road without payloads the tyres' linearisation is yawroll's. */
static void
test_linearisation(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_model lin, mfm;
	double F1[16], G1[4], F2[16], G2[4];
	int i;

	example_vehicle(&v, &t);
	init_model(&lin, &zmp_model_yawroll, &v, &t);
	init_model(&mfm, mf(), &v, &t);
	CHECK(mfm.delta_trim == 0 && mfm.x_trim[0] == 0 && mfm.x_trim[2] == 0);
	state_matrix(&lin, F1, G1);
	state_matrix(&mfm, F2, G2);
	for (i = 0; i < 16; i++)
		CHECK_NEAR(F2[i], F1[i], 1e-9, 1e-9 * fabs(F1[0]));
	for (i = 0; i < 4; i++)
		CHECK_NEAR(G2[i], G1[i], 1e-9, 1e-9 * fabs(G1[0]));
	/* y_cop's linearisation is the same for both models there */
	for (i = 0; i < 4; i++)
		CHECK_NEAR(mfm.Cx[i], lin.Cx[i], 1e-8, 1e-12);
	CHECK_NEAR(mfm.Cu, lin.Cu, 1e-8, 1e-12);
}

/* The steady-turn identities of doc/physics.md §9.1 and §10 (linear tyres,
 * flat road): T (dF_zf + dF_zr) = m a_y h + m_s g h_s phi, and
 * y_cop = -(h a_y / g) - (m_s h_s / m) phi, from the rhs and from the
 * linearised y_cop the analytic response uses. */
static void
test_steady_identities(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_model m;
	zmp_kin kin;
	double x[ZMP_MAX_STATE] = { 0 }, dx[ZMP_MAX_STATE], delta = 1 * ZMP_DEG;
	double ay, phi, dff, dfr, g = ZMP_G, ycop, ylin;
	int pass, i;

	for (pass = 0; pass < 3; pass++) {
		example_vehicle(&v, &t);
		if (pass >= 1)
			example_rack(&v);
		if (pass == 2)
			v.roll_stiffness_front_share = 0.8;   /* the sum does not depend on it */
		init_model(&m, &zmp_model_yawroll, &v, &t);
		steady_linear(&m, delta, x);
		CHECK(m.ops->rhs(&m, x, delta, dx, &kin, NULL) == 0);
		for (i = 0; i < 4; i++)
			CHECK_NEAR(dx[i], 0, 0, 1e-9);
		ay = m.U * x[1];
		phi = x[2];
		dff = (kin.Fz[ZMP_WHEEL_FR] - kin.Fz[ZMP_WHEEL_FL]) / 2;
		dfr = (kin.Fz[ZMP_WHEEL_RR] - kin.Fz[ZMP_WHEEL_RL]) / 2;
		CHECK(ay > 0 && phi > 0 && dff > 0 && dfr > 0);   /* left turn loads the right */
		CHECK_NEAR(m.d.T * (dff + dfr), m.d.m * ay * m.d.h + m.d.ms * g * m.d.hs * phi,
		           1e-12, 1e-9);
		ycop = model_y_cop(&m, &kin);
		CHECK_NEAR(ycop, -(m.d.h * ay / g) - m.d.ms * m.d.hs / m.d.m * phi, 1e-12, 1e-15);
		CHECK(ycop < 0);
		/* the linear y_cop DC value, through the model's own Cx, Cu */
		ylin = m.cop0 + m.Cu * delta;
		for (i = 0; i < 4; i++)
			ylin += m.Cx[i] * x[i];
		CHECK_NEAR(ylin, ycop, 1e-9, 1e-15);
	}
	/* the same identity for yawroll-mf at a small steer, where its tyres are
	 * linear to 1e-6 */
	example_vehicle(&v, &t);
	init_model(&m, mf(), &v, &t);
	steady_linear(&m, 1e-4, x);
	CHECK(m.ops->rhs(&m, x, 1e-4, dx, &kin, NULL) == 0);
	ay = m.U * x[1];
	phi = x[2];
	dff = (kin.Fz[ZMP_WHEEL_FR] - kin.Fz[ZMP_WHEEL_FL]) / 2;
	dfr = (kin.Fz[ZMP_WHEEL_RR] - kin.Fz[ZMP_WHEEL_RL]) / 2;
	CHECK_NEAR(m.d.T * (dff + dfr), m.d.m * ay * m.d.h + m.d.ms * g * m.d.hs * phi, 1e-5, 0);
}

/* A slow ramp steer (0.8 deg/s road wheel from the trim), RK4 on the rhs.
 * Returns the largest |a_y| reached before a spin or SECONDS; *AY_AT the
 * a_y when the steer passes AT_DEG. */
static double
ramp(const zmp_vehicle *v, double seconds, double at_deg, double *ay_at)
{
	zmp_test t;
	zmp_model m;
	double x[ZMP_MAX_STATE], k[4][ZMP_MAX_STATE], xs[ZMP_MAX_STATE], dt = 2e-3;
	double rate = 0.8 * ZMP_DEG, aymax = 0, tt;
	int s, i, ok = 1;

	zmp_test_defaults(&t);
	t.model = ZMP_MODEL_YAWROLL_MF;
	init_model(&m, mf(), v, &t);
	memcpy(x, m.x_trim, sizeof x);
	*ay_at = NAN;
	for (tt = 0; tt < seconds && ok; tt += dt) {
		double d0 = m.delta_trim + rate * tt, ay;
		for (s = 0; s < 4 && ok; s++) {
			double ts = s == 0 ? 0 : s == 3 ? dt : dt / 2;
			for (i = 0; i < 4; i++)
				xs[i] = x[i] + (s == 0 ? 0 : ts * k[s - 1][i]);
			ok = m.ops->rhs(&m, xs, d0 + rate * ts, k[s], NULL, NULL) == 0;
		}
		if (!ok)
			break;
		ay = k[0][0] + m.U * x[1];
		if (fabs(ay) > aymax)
			aymax = fabs(ay);
		if (isnan(*ay_at) && rate * tt >= at_deg * ZMP_DEG)
			*ay_at = ay;
		for (i = 0; i < 4; i++)
			x[i] += dt / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
		if (fabs(atan(x[0] / m.U)) > 30 * ZMP_DEG)
			break;   /* spun */
	}
	CHECK(ok);
	return aymax;
}

static void
test_ramp_and_front_share(void)
{
	zmp_vehicle v;
	double mu0g, a_unladen, a_loaded, ay_soft, ay_stiff, dummy;

	example_vehicle(&v, NULL);
	mu0g = v.tyre.friction * ZMP_G;
	a_unladen = ramp(&v, 40, 90, &dummy);
	CHECK(a_unladen < mu0g);
	CHECK(a_unladen > 0.6 * mu0g);   /* it did saturate: the test can fail */
	example_rack(&v);
	a_loaded = ramp(&v, 40, 90, &dummy);
	CHECK(a_loaded < mu0g);
	CHECK(a_loaded < a_unladen);     /* load sensitivity and transfer cost grip */
	printf("ramp: max |a_y| unladen %.3f g, loaded %.3f g (mu0 = %.2f)\n",
	       a_unladen / ZMP_G, a_loaded / ZMP_G, v.tyre.friction);

	/* a stiffer front share: more understeer, less a_y at the same steer */
	v.roll_stiffness_front_share = 0.3;
	ramp(&v, 6, 3.0, &ay_soft);
	v.roll_stiffness_front_share = 0.7;
	ramp(&v, 6, 3.0, &ay_stiff);
	printf("a_y at 3 deg steer: front share 0.3 %.4f g, 0.7 %.4f g\n",
	       ay_soft / ZMP_G, ay_stiff / ZMP_G);
	CHECK(ay_stiff < ay_soft);
}

/* At 1e-5 rad yawroll-mf matches yawroll's analytic response over the band. */
static void
test_small_amplitude(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_err err;
	zmp_sweep *lin, *mfs;
	zmp_vehicle_result rl, rm;
	int i;

	example_vehicle(&v, &t);
	t.steer_amplitude = 1e-5;
	lin = sweep_new(&v, &t, NULL, &err);
	t.model = ZMP_MODEL_YAWROLL_MF;
	mfs = sweep_new(&v, &t, NULL, &err);
	CHECK(lin != NULL && mfs != NULL);
	if (lin == NULL || mfs == NULL)
		goto out;
	CHECK(sweep_run(mfs, 0, &err) == 0);
	CHECK(sweep_snapshot(lin, &rl) == 0 && sweep_snapshot(mfs, &rm) == 0);
	CHECK(strcmp(rm.model, "yawroll-mf") == 0 && strcmp(rl.model, "yawroll") == 0);
	CHECK(rm.propagation == ZMP_PROP_INTEGRATE);
	for (i = 0; i < rm.npoints; i++) {
		const zmp_point *p = &rm.points[i], *q = &rl.points[i];
		CHECK(p->state == ZMP_PT_SIMULATED && p->settled && !p->spun);
		CHECK_NEAR(p->gain_db, q->lin_gain_db, 0, 0.001);
		CHECK_NEAR(p->phase_deg, q->lin_phase_deg, 0, 0.01);
		/* y_cop, analytic vs simulated */
		CHECK_NEAR(p->cop_gain_db, q->lin_cop_gain_db, 0, 0.001);
		CHECK_NEAR(p->cop_phase_deg, q->lin_cop_phase_deg, 0, 0.01);
		CHECK(p->lift_by == ZMP_LIFT_NONE);
	}
	results_vehicle_free(&rl);
	results_vehicle_free(&rm);
out:
	sweep_free(lin);
	sweep_free(mfs);
}

/* yawroll's y_cop is linear in its states, so its correlation on either
 * path (the closed form and the integrator) is its analytic response, at
 * any amplitude; and peak_ltr is its fundamental's share of T/2. */
static void
test_cop_both_paths(void)
{
	int prop;

	for (prop = 0; prop < 2; prop++) {
		zmp_vehicle v;
		zmp_test t;
		zmp_err err;
		zmp_sweep *s;
		zmp_vehicle_result r;
		int i;
		example_vehicle(&v, &t);
		example_rack(&v);
		t.steer_amplitude = 2 * ZMP_DEG;
		t.points = 8;
		t.propagation = prop ? ZMP_PROP_INTEGRATE : ZMP_PROP_EXACT;
		s = sweep_new(&v, &t, NULL, &err);
		CHECK(s != NULL);
		if (s == NULL)
			continue;
		CHECK(sweep_run(s, 1, &err) == 0);
		CHECK(sweep_snapshot(s, &r) == 0);
		CHECK(r.propagation == t.propagation);
		for (i = 0; i < r.npoints; i++) {
			const zmp_point *p = &r.points[i];
			double share = 2 * hypot(p->lin_cop_re, p->lin_cop_im) * t.steer_amplitude / r.derived.T;
			CHECK_NEAR(p->cop_gain_db, p->lin_cop_gain_db, 0, 1e-6);
			CHECK_NEAR(p->cop_phase_deg, p->lin_cop_phase_deg, 0, 1e-5);
			/* a pure sinusoid: its peak is its amplitude (sampled: 2 %) */
			CHECK_NEAR(p->peak_ltr, share, 0.02, 0);
			CHECK(p->settled && !p->spun && p->settle_residual < 1e-6);
		}
		results_vehicle_free(&r);
		sweep_free(s);
	}
}

/* The loaded truck with saturating tyres at 4 deg spins at the lowest
 * frequencies: flagged, left out of the metrics, the phase unwrapping
 * carried by the others. */
static void
test_spin(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_err err;
	zmp_sweep *s;
	zmp_vehicle_result r;
	int i, spun = 0, first_in = -1;

	example_vehicle(&v, &t);
	example_rack(&v);
	t.model = ZMP_MODEL_YAWROLL_MF;
	t.steer_amplitude = 4 * ZMP_DEG;
	t.points = 6;
	s = sweep_new(&v, &t, NULL, &err);
	CHECK(s != NULL);
	if (s == NULL)
		return;
	CHECK(sweep_run(s, 0, &err) == 0);
	CHECK(sweep_snapshot(s, &r) == 0);
	for (i = 0; i < r.npoints; i++) {
		const zmp_point *p = &r.points[i];
		if (p->spun) {
			spun++;
			CHECK(!p->settled && p->spin_time_s > 0);
		} else if (first_in < 0) {
			first_in = i;
		}
	}
	CHECK(r.points[0].spun);          /* 0.1 Hz: a long enough half period to spin */
	CHECK(!r.points[r.npoints - 1].spun);
	CHECK(spun > 0 && r.metrics.points_left_out == spun);
	if (first_in >= 0)
		CHECK(r.metrics.dc_gain_db == r.points[first_in].gain_db);
	results_vehicle_free(&r);
	sweep_free(s);
}

/* A sweep that lifts a wheel: which criterion and which wheel. */
static void
test_lift(void)
{
	static const struct { double sf; zmp_lift_by by; int wheel; } cases[] = {
		{ 0.0, ZMP_LIFT_LOAD, ZMP_WHEEL_RL },   /* all roll moment at the rear */
		{ 1.0, ZMP_LIFT_LOAD, ZMP_WHEEL_FL },
		{ 0.5, ZMP_LIFT_ZMP, ZMP_LIFT_SIDE_LEFT },
	};
	size_t c;

	for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		zmp_vehicle v;
		zmp_test t;
		zmp_err err;
		zmp_sweep *s;
		zmp_vehicle_result r;
		example_vehicle(&v, &t);
		v.roll_stiffness_front_share = cases[c].sf;
		t.steer_amplitude = 10 * ZMP_DEG;   /* well past the 6.25 deg estimate */
		t.f_min = 0.1;
		t.f_max = 0.2;
		t.points = 2;
		s = sweep_new(&v, &t, NULL, &err);
		CHECK(s != NULL);
		if (s == NULL)
			continue;
		CHECK(sweep_run(s, 1, &err) == 0);
		CHECK(sweep_snapshot(s, &r) == 0);
		/* a left turn first: the left wheels lift */
		CHECK(r.points[0].lift_by == cases[c].by);
		CHECK(r.points[0].lift_wheel == cases[c].wheel);
		CHECK(r.points[0].lift_time_s > 0 && r.points[0].lift_time_s < 2.5);
		results_vehicle_free(&r);
		sweep_free(s);
	}
}

static void
test_errors(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_model m;
	zmp_derived d;
	zmp_err err;
	zmp_sweep *s;
	double x[ZMP_MAX_STATE] = { 0, 0, 2.0, 0 }, dx[ZMP_MAX_STATE];

	/* friction below 0.05 mu0 at an extreme load names the wheel */
	example_vehicle(&v, &t);
	v.tyre.friction_load_sensitivity = -0.25;
	init_model(&m, mf(), &v, &t);
	CHECK(m.ops->rhs(&m, x, 0, dx, NULL, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "wheel front-right: friction below 0.05 mu0");

	/* a bank the tyres cannot hold: no trim, blamed on bank_angle */
	example_vehicle(&v, &t);
	v.tyre.friction = 0.3;
	t.bank_angle = 40 * ZMP_DEG;
	t.model = ZMP_MODEL_YAWROLL_MF;
	s = sweep_new(&v, &t, NULL, &err);
	CHECK(s == NULL);
	CHECK_STR_CONTAINS(err.msg, "bank_angle: no straight-running trim");
	sweep_free(s);

	/* a bank they can hold: Newton's trim holds the vehicle there */
	t.bank_angle = 5 * ZMP_DEG;
	v.tyre.friction = 0.85;
	CHECK(vehicle_derive(&v, &d, &err) == 0);
	CHECK(model_init(&m, mf(), &d, &t, &err) == 0);
	CHECK(m.ops->rhs(&m, m.x_trim, m.delta_trim, dx, NULL, NULL) == 0);
	CHECK_NEAR(dx[0], 0, 0, 1e-9);
	CHECK_NEAR(dx[1], 0, 0, 1e-9);
	CHECK_NEAR(dx[3], 0, 0, 1e-9);
	CHECK(m.x_trim[2] > 0);   /* the right edge lower: rolls right */
}

/* doc/physics.md §8.1's tyre, written out here with libm's atan and sin:
 * one wheel's force on axle stiffness C_AXLE at slip ALPHA and load FZ. */
static double
ref_wheel(const zmp_derived *d, double c_axle, double fzn, double alpha, double fz)
{
	const zmp_tyre *y = &d->tyre;
	double rho = fz / fzn, ky, mu, D, B, Ba;

	if (!(fz > 0))
		return 0;
	ky = c_axle / 2 * sin(2 * atan(rho / y->stiffness_peak_load))
	     / sin(2 * atan(1 / y->stiffness_peak_load));
	mu = y->friction * (1 + y->friction_load_sensitivity * (rho - 1));
	D = mu * fz;
	B = ky / (y->shape_factor * D);
	Ba = B * alpha;
	return D * sin(y->shape_factor * atan(Ba - y->curvature_factor * (Ba - atan(Ba))));
}

/* The algebraic loop's answer (forces and loads, mf_rhs) satisfies the loop:
 * each axle's force, recovered from dx/dt through yawroll's mass matrix, is
 * the sum of its wheels' §8.1 forces at the loads the model reports, to the
 * loop's tolerance - from small slips through saturation to a lifted wheel. */
static void
test_loop_solution(void)
{
	static const double states[][5] = {   /* v, r, phi, p, delta */
		{ 0.01, 0.002, 0.001, 0.0, 1e-3 },
		{ 0.3, 0.1, 0.02, 0.05, 0.0175 },
		{ -0.5, 0.25, -0.04, -0.1, -0.05 },
		{ 1.5, 0.5, 0.08, 0.3, 0.14 },      /* 8 deg: saturated */
		{ -2.0, -0.6, -0.12, 0.4, -0.25 },  /* deep in saturation */
		{ 0.2, 0.9, 0.15, 0.8, 0.2 },       /* hard roll: a wheel lifted */
	};
	zmp_vehicle v;
	zmp_test t;
	zmp_model m, ly;
	zmp_kin kin;
	int pass, k, i, j, lifted = 0;

	for (pass = 0; pass < 2; pass++) {
		example_vehicle(&v, &t);
		if (pass)
			example_rack(&v);
		init_model(&m, mf(), &v, &t);
		init_model(&ly, &zmp_model_yawroll, &v, &t);
		for (k = 0; k < (int)(sizeof states / sizeof states[0]); k++) {
			const zmp_derived *d = &m.d;
			double x[ZMP_MAX_STATE] = { 0 }, dx[ZMP_MAX_STATE], q[4], fyf, fyr;
			double L0 = d->a0 + d->b0, fnf = d->m0 * ZMP_G * d->b0 / (2 * L0);
			double fnr = d->m0 * ZMP_G * d->a0 / (2 * L0), delta = states[k][4];
			double af, ar, nf, nr;
			memcpy(x, states[k], 4 * sizeof x[0]);
			if (m.ops->rhs(&m, x, delta, dx, &kin, NULL) != 0) {
				CHECK(0);
				continue;
			}
			/* M dx/dt = q: q0 = F_yf + F_yr - m U r - m g sin(phi_t),
			 * q1 = a F_yf - b F_yr (doc/physics.md §2) */
			for (i = 0; i < 4; i++) {
				q[i] = 0;
				for (j = 0; j < 4; j++)
					q[i] += ly.M[i * ZMP_MAX_STATE + j] * dx[j];
			}
			q[0] += d->m * m.U * x[1] + d->m * ZMP_G * m.sin_phi_t;
			fyr = (d->a * q[0] - q[1]) / (d->a + d->b);
			fyf = q[0] - fyr;
			af = delta - atan((x[0] + d->a * x[1]) / m.U);
			ar = -atan((x[0] - d->b * x[1]) / m.U);
			nf = ref_wheel(d, d->Cf, fnf, af, kin.Fz[ZMP_WHEEL_FL])
			     + ref_wheel(d, d->Cf, fnf, af, kin.Fz[ZMP_WHEEL_FR]);
			nr = ref_wheel(d, d->Cr, fnr, ar, kin.Fz[ZMP_WHEEL_RL])
			     + ref_wheel(d, d->Cr, fnr, ar, kin.Fz[ZMP_WHEEL_RR]);
			/* 1e-12 of the forces is the loop's; recovering them through
			 * M costs a few 1e-13 of the larger terms of q */
			CHECK_NEAR(fyf, nf, 0, 1e-11 * (fabs(nf) + fabs(nr)) + 1e-9);
			CHECK_NEAR(fyr, nr, 0, 1e-11 * (fabs(nf) + fabs(nr)) + 1e-9);
			for (i = 0; i < ZMP_NWHEELS; i++)
				lifted += !(kin.Fz[i] > 0);
		}
	}
	CHECK(lifted > 0);   /* the lifted case was one */
}

int
main(void)
{
	zmp_core_init();
	test_linearisation();
	test_steady_identities();
	test_ramp_and_front_share();
	test_small_amplitude();
	test_lift();
	test_cop_both_paths();
	test_spin();
	test_errors();
	test_loop_solution();
	return check_done("test_tyre");
}
