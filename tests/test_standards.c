/* test_standards.c - the standards' numbers (doc/physics.md §19) against
 * computations of the test's own: ISO 4138's gradients and the static
 * rollover threshold of the linear model in closed form (and eq. 3 solved
 * here for the steady turn); ISO 7401's step metrics against the linear
 * step response integrated here from the state-space matrices of
 * doc/physics.md §2 (RK4 at 0.1 ms); FMVSS 126's ratios and displacement
 * from the run's own 100 Hz history by the trapezoid; the series'
 * amplitudes by hand. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/analysis/manoeuvre.h"
#include "core/model/model.h"
#include "core/analysis/standards.h"
#include "core/analysis/sweep.h"
#include "core/base/units.h"
#include "core/model/vehicle.h"
#include "core/model/zmp.h"

static const double G = 9.80665;

/* The model and body of V under T, as the sweep makes them. */
static void
make_model(const zmp_vehicle *v, const zmp_test *t, zmp_derived *d, zmp_model *m, zmp_body *b)
{
	zmp_err err;

	CHECK(vehicle_derive(v, d, &err) == 0);
	CHECK(model_init(m, model_find(zmp_model_words[t->model == ZMP_MODEL_YAWROLL_MF]), d, t,
	                 &err) == 0);
	zmp_body_from_derived(b, d);
}

/* eq. 3 literally in SAE for a steady turn on a flat road (doc/physics.md
 * §3): roll PHI, lateral acceleration A (ISO), yaw rate R (ISO). */
static double
eq3_steady(const zmp_derived *d, double phi, double a, double r)
{
	double aS = -a, rS = -r, num, den;

	num = d->m * d->T * fabs(tan(phi)) * (G * sin(phi) - aS) +
	      2 * (-d->Iyz * rS * rS + d->m * G * d->h * sin(phi) - d->m * d->h * aS);
	den = 2 * d->m * (G / cos(phi) - aS * tan(phi));
	return -num / den;
}

static void
test_steady_closed_form(int loaded)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_model m;
	zmp_body b;
	zmp_steady s;
	zmp_err err;
	double K, rho, L, U, lo = 0, hi = 3 * G, small, fz0[4];
	int i;

	example_vehicle(&v, &t);
	if (loaded)
		example_rack(&v);
	make_model(&v, &t, &d, &m, &b);
	CHECK(standards_steady(&m, &b, t.steer_limit, &s, &err) == 0);
	L = d.a + d.b;
	U = t.speed;
	K = d.m / L * (d.b / d.Cf - d.a / d.Cr);
	rho = d.ms * d.hs / (d.Kphi - d.ms * G * d.hs);   /* rad per m/s^2 */
	CHECK_NEAR(s.understeer_deg_per_g, K * G * 180 / M_PI, 1e-9, 1e-12);
	CHECK_NEAR(s.roll_deg_per_g, rho * G * 180 / M_PI, 1e-9, 1e-12);
	CHECK_NEAR(s.sideslip_deg_per_g, (d.b / (U * U) - d.m * d.a / (L * d.Cr)) * G * 180 / M_PI,
	           1e-9, 1e-12);
	CHECK_NEAR(s.yaw_rate_gain_1_s, U / L / (1 + K * U * U / L), 1e-9, 0);
	CHECK(K > 0);
	CHECK_NEAR(s.characteristic_speed_m_s, sqrt(L / K), 1e-9, 0);
	CHECK(isnan(s.critical_speed_m_s));
	/* the threshold: |y_zmp| = T/2 with phi = rho a, r = a / U, bisected here */
	for (i = 0; i < 200; i++) {
		double mid = 0.5 * (lo + hi);
		if (fabs(eq3_steady(&d, rho * mid, mid, mid / U)) >= d.T / 2)
			hi = mid;
		else
			lo = mid;
	}
	CHECK_NEAR(s.srt_g, hi / G, 1e-8, 0);
	/* the small-angle form, SSF / (1 + m_s g h_s / (K_phi - m_s g h_s)),
	 * is above it by 0.6 % (unladen) and 1.7 % (loaded): doc/physics.md
	 * §18.2 */
	small = d.ssf / (1 + d.ms * G * d.hs / (d.Kphi - d.ms * G * d.hs));
	CHECK(fabs(s.srt_g - small) < 0.02 * small);
	CHECK(s.srt_g < small);
	/* the load threshold: each axle's transfer (doc/physics.md §9.1) at
	 * the steady turn, linear in a, against its static load */
	model_static_loads(&m, fz0);
	{
		double L0 = d.a0 + d.b0, muf = d.mu * d.b0 / L0, mur = d.mu * d.a0 / L0;
		double arm = d.hu - d.hR;
		double kf = (d.sf * d.Kphi * rho + d.m * d.b / L * d.hR + muf * arm) / d.T;
		double kr = ((1 - d.sf) * d.Kphi * rho + d.m * d.a / L * d.hR + mur * arm) / d.T;
		double al = fmin(fz0[ZMP_WHEEL_FL] / kf, fz0[ZMP_WHEEL_RL] / kr);
		CHECK_NEAR(s.srt_load_g, al / G, 1e-8, 0);
	}
	CHECK(isnan(s.slides_g));
}

/* An oversteering truck below its critical speed: the critical speed, no
 * characteristic speed. */
static void
test_steady_oversteer(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_model m;
	zmp_body b;
	zmp_steady s;
	zmp_err err;
	double K, L;

	example_vehicle(&v, &t);
	v.cornering_stiffness_front = 200000;
	v.cornering_stiffness_rear = 90000;
	t.speed = 15;
	make_model(&v, &t, &d, &m, &b);
	CHECK(standards_steady(&m, &b, t.steer_limit, &s, &err) == 0);
	L = d.a + d.b;
	K = d.m / L * (d.b / d.Cf - d.a / d.Cr);
	CHECK(K < 0);
	CHECK_NEAR(s.critical_speed_m_s, sqrt(-L / K), 1e-9, 0);
	CHECK(isnan(s.characteristic_speed_m_s));
	CHECK_NEAR(s.yaw_rate_gain_1_s, t.speed / L / (1 + K * t.speed * t.speed / L), 1e-9, 0);
}

/* yawroll-mf: its gradients are its linearisation's (the linear model's
 * with the Magic Formula's cornering stiffness), and the tyres saturate
 * before either threshold: null, and where they slide. */
static void
test_steady_mf(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_model m;
	zmp_body b;
	zmp_steady s;
	zmp_err err;

	example_vehicle(&v, &t);
	t.model = ZMP_MODEL_YAWROLL_MF;
	make_model(&v, &t, &d, &m, &b);
	CHECK(standards_steady(&m, &b, t.steer_limit, &s, &err) == 0);
	CHECK(isnan(s.srt_g) && isnan(s.srt_load_g));
	CHECK(s.slides_g > 0.3 && s.slides_g < v.tyre.friction);
	CHECK(s.understeer_deg_per_g > 0 && s.roll_deg_per_g > 0);
}

static void
test_amplitudes(void)
{
	double a[ZMP_FMVSS126_MAX_RUNS];
	int n, k;

	/* A = 20: 6.5 A = 130 <= 300, final max(130, 270) = 270: 30, 40, ..., 260, 270 */
	n = standards_fmvss126_amplitudes(20, a, ZMP_FMVSS126_MAX_RUNS);
	CHECK(n == 25);
	for (k = 0; k < 24 && k < n; k++)
		CHECK_NEAR(a[k], 30 + 10 * k, 1e-12, 0);
	CHECK(n >= 1 && a[n - 1] == 270);
	/* A = 44: 6.5 A = 286: 66, 88, ..., 264, 286 */
	n = standards_fmvss126_amplitudes(44, a, ZMP_FMVSS126_MAX_RUNS);
	CHECK(n == 11);
	for (k = 0; k < n; k++)
		CHECK_NEAR(a[k], 66 + 22 * k, 1e-12, 0);
	/* A = 50: 6.5 A = 325 > 300: 75, 100, ..., 275, 300 */
	n = standards_fmvss126_amplitudes(50, a, ZMP_FMVSS126_MAX_RUNS);
	CHECK(n == 10);
	for (k = 0; k < n; k++)
		CHECK_NEAR(a[k], 75 + 25 * k, 1e-12, 0);
	/* A = 250: 1.5 A already past 300: one run at 300 */
	n = standards_fmvss126_amplitudes(250, a, ZMP_FMVSS126_MAX_RUNS);
	CHECK(n == 1 && a[0] == 300);
	CHECK(standards_fmvss126_amplitudes(0, a, ZMP_FMVSS126_MAX_RUNS) == 0);
}

/* ---- ISO 7401 against a step response integrated here --------------------- */

/* M dx/dt = A x + B delta of doc/physics.md §2, flat road, built here. */
struct lin {
	double Mi[16], A[16], B[4], U, c;
};

static void
build_lin(const zmp_derived *d, double U, struct lin *s)
{
	double M[16] = { d->m, 0, 0, -d->ms * d->hs,
	                 0, d->Izz, 0, -d->Ixz,
	                 0, 0, 1, 0,
	                 -d->ms * d->hs, -d->Ixz, 0, d->IxxR };
	double A[16] = { -(d->Cf + d->Cr) / U, -(d->a * d->Cf - d->b * d->Cr) / U - d->m * U, 0, 0,
	                 -(d->a * d->Cf - d->b * d->Cr) / U,
	                 -(d->a * d->a * d->Cf + d->b * d->b * d->Cr) / U, 0, 0,
	                 0, 0, 0, 1,
	                 0, d->ms * d->hs * U, d->ms * G * d->hs - d->Kphi, -d->Cphi };
	double aug[4][8];
	int i, j, k;

	for (i = 0; i < 4; i++)
		for (j = 0; j < 8; j++)
			aug[i][j] = j < 4 ? M[i * 4 + j] : (j - 4 == i);
	for (i = 0; i < 4; i++) {   /* Gauss-Jordan with partial pivoting */
		int p = i;
		for (k = i + 1; k < 4; k++)
			if (fabs(aug[k][i]) > fabs(aug[p][i]))
				p = k;
		for (j = 0; j < 8; j++) {
			double tmp = aug[i][j];
			aug[i][j] = aug[p][j];
			aug[p][j] = tmp;
		}
		for (k = 0; k < 4; k++) {
			double f = aug[k][i] / aug[i][i];
			if (k == i)
				continue;
			for (j = 0; j < 8; j++)
				aug[k][j] -= f * aug[i][j];
		}
	}
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			s->Mi[i * 4 + j] = aug[i][j + 4] / aug[i][i];
	memcpy(s->A, A, sizeof A);
	s->B[0] = d->Cf;
	s->B[1] = d->a * d->Cf;
	s->B[2] = s->B[3] = 0;
	s->U = U;
	s->c = d->ms / d->m * d->hs;
}

static void
lin_f(const struct lin *s, const double *x, double delta, double *dx)
{
	double r[4];
	int i, j;

	for (i = 0; i < 4; i++) {
		r[i] = s->B[i] * delta;
		for (j = 0; j < 4; j++)
			r[i] += s->A[i * 4 + j] * x[j];
	}
	for (i = 0; i < 4; i++) {
		dx[i] = 0;
		for (j = 0; j < 4; j++)
			dx[i] += s->Mi[i * 4 + j] * r[j];
	}
}

static double
step_steer(double t, double A, double R)
{
	return t < A / R ? R * t : A;
}

/* The step's three channels on a fine grid: n samples into T, Y[3]. */
static int
lin_step(const struct lin *s, double A, double R, double hold, double *t, double *y[3], int cap)
{
	double x[4] = { 0 }, k1[4], k2[4], k3[4], k4[4], xt[4], dx[4], tn = 0;
	double tr = A / R, h1 = tr / 100, h2 = 1e-4;
	int n = 0, i, j;

	for (;;) {
		double h = tn < tr - 1e-12 ? h1 : h2;
		lin_f(s, x, step_steer(tn, A, R), dx);
		t[n] = tn;
		y[0][n] = x[1];
		y[1][n] = dx[0] + s->U * x[1] - s->c * dx[3];
		y[2][n] = x[2];
		if (++n == cap || tn >= tr + hold - 1e-9)
			break;
		/* RK4; on the ramp the steer's kink is a step end */
		lin_f(s, x, step_steer(tn, A, R), k1);
		for (j = 0; j < 4; j++) xt[j] = x[j] + h / 2 * k1[j];
		lin_f(s, xt, step_steer(tn + h / 2, A, R), k2);
		for (j = 0; j < 4; j++) xt[j] = x[j] + h / 2 * k2[j];
		lin_f(s, xt, step_steer(tn + h / 2, A, R), k3);
		for (j = 0; j < 4; j++) xt[j] = x[j] + h * k3[j];
		lin_f(s, xt, step_steer(tn + h, A, R), k4);
		for (j = 0; j < 4; j++)
			x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
		tn = tn < tr - 1e-12 && fabs(tn + h - tr) < 1e-12 ? tr : tn + h;
	}
	(void)i;
	return n;
}

static void
test_iso7401(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_err err;
	struct lin s;
	int cap = 60000, n, c, i;
	double *tt = malloc(cap * sizeof *tt), *y[3], A, R;

	for (c = 0; c < 3; c++)
		y[c] = malloc(cap * sizeof *y[c]);
	example_vehicle(&v, &t);
	example_rack(&v);
	CHECK(vehicle_derive(&v, &d, &err) == 0);
	zmp_manoeuvre_defaults(&mp);
	memset(&r, 0, sizeof r);
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_STEP, NULL, &r, &err) == 0);
	A = t.steer_amplitude;
	R = mp.step.rate / v.steering_ratio;
	build_lin(&d, t.speed, &s);
	n = lin_step(&s, A, R, mp.step.hold, tt, y, cap);
	CHECK(r.iso7401.valid);
	CHECK_NEAR(r.iso7401.t50_s, 0.5 * A / R, 1e-12, 0);
	for (c = 0; c < 3; c++) {
		const zmp_iso_channel *ch = &r.iso7401.ch[c];
		double sum = 0, span = 0, st, thr, resp = NAN, peak = NAN, over = 0, end = tt[n - 1];
		for (i = 1; i < n; i++)
			if (tt[i - 1] >= end - 0.5 - 1e-9) {
				sum += 0.5 * (tt[i] - tt[i - 1]) * (y[c][i] + y[c][i - 1]);
				span += tt[i] - tt[i - 1];
			}
		st = sum / span;
		thr = 0.9 * st;
		for (i = 1; i < n && isnan(resp); i++)
			if (y[c][i] >= thr && y[c][i - 1] < thr)
				resp = tt[i - 1] + (thr - y[c][i - 1]) / (y[c][i] - y[c][i - 1]) *
				       (tt[i] - tt[i - 1]) - 0.5 * A / R;
		for (i = 1; i + 1 < n && isnan(peak); i++)
			if (y[c][i] >= y[c][i - 1] && y[c][i] > y[c][i + 1] && y[c][i] > st) {
				peak = tt[i] - 0.5 * A / R;
				over = y[c][i] / st - 1;
			}
		CHECK_NEAR(ch->steady, st, 1e-5, 0);
		CHECK_NEAR(ch->gain, st / A, 1e-5, 0);
		CHECK_NEAR(ch->gain_hw, st / (A * v.steering_ratio), 1e-5, 0);
		CHECK_NEAR(ch->response_time_s, resp, 0, 1e-3);
		CHECK_NEAR(ch->peak_response_time_s, peak, 0, 5e-3);
		CHECK_NEAR(ch->overshoot, over, 0, 1e-4);
	}
	manoeuvre_result_free(&r);
	free(tt);
	for (c = 0; c < 3; c++)
		free(y[c]);
}

/* ---- FMVSS 126 from the run's own history --------------------------------- */

static double
lerp_at(const double *t, const double *y, int n, double x)
{
	int i;

	for (i = 1; i < n; i++)
		if (t[i] >= x)
			return y[i - 1] + (y[i] - y[i - 1]) * (x - t[i - 1]) / (t[i] - t[i - 1]);
	return NAN;
}

static void
check_run_history(const zmp_manoeuvre_result *r, const zmp_derived *d, double f,
                  double dwell, double ratio)
{
	const zmp_fmvss126_run *o = &r->fmvss126;
	const double *t = r->t, *yr = r->h[ZMP_MH_YAW_RATE];
	double *psi = calloc(r->n, sizeof *psi), X = 0, Y = 0, Xb = 0, Yb = 0, c, H, peak = 0;
	double tb, tc = 1 / f + dwell;
	int i, found = 0;

	/* BOS: the handwheel first at 5 deg; the samples either side */
	H = r->amplitude * ratio * 180 / M_PI;
	CHECK_NEAR(o->handwheel_amplitude_deg, H, 1e-12, 0);
	tb = o->t_bos_s;
	CHECK_NEAR(ratio * (r->amplitude * sin(2 * M_PI * f * tb)) * 180 / M_PI, 5, 1e-9, 0);
	CHECK_NEAR(o->t_cos_s, tc, 1e-12, 0);
	for (i = 1; i < r->n; i++)
		if (t[i] > tc - 1e-9) {
			CHECK(fabs(r->h[ZMP_MH_STEER][i] - r->delta_trim) < 1e-12 ||
			      t[i] > tc + 1e-9);
			break;
		}
	/* the peak: the first sample minimum of the second lobe */
	for (i = 1; i + 1 < r->n; i++)
		if (t[i] > 0.5 / f && yr[i] < 0 && yr[i] <= yr[i - 1] && yr[i] < yr[i + 1]) {
			peak = yr[i];
			found = 1;
			break;
		}
	CHECK(found);
	CHECK_NEAR(o->peak_yaw_rate_deg_s, peak * 180 / M_PI, 1e-3, 0);
	CHECK_NEAR(o->yaw_rate_ratio_1s, lerp_at(t, yr, r->n, tc + 1) / peak, 0, 2e-4);
	CHECK_NEAR(o->yaw_rate_ratio_1_75s, lerp_at(t, yr, r->n, tc + 1.75) / peak, 0, 2e-4);
	/* the displacement: heading and the CG's ground velocity by the
	 * trapezoid (flat road: the initial path is the x axis) */
	c = d->ms / d->m * d->hs;
	for (i = 1; i < r->n; i++) {
		double h = t[i] - t[i - 1];
		double vg0 = r->h[ZMP_MH_V][i - 1] - c * r->h[ZMP_MH_ROLL_RATE][i - 1];
		double vg1 = r->h[ZMP_MH_V][i] - c * r->h[ZMP_MH_ROLL_RATE][i];
		psi[i] = psi[i - 1] + h / 2 * (yr[i] + yr[i - 1]);
		Xb = X;
		Yb = Y;
		X += h / 2 * (r->speed * cos(psi[i - 1]) - vg0 * sin(psi[i - 1]) +
		              r->speed * cos(psi[i]) - vg1 * sin(psi[i]));
		Y += h / 2 * (r->speed * sin(psi[i - 1]) + vg0 * cos(psi[i - 1]) +
		              r->speed * sin(psi[i]) + vg1 * cos(psi[i]));
		if (t[i] >= tb + 1.07) {
			double u = (tb + 1.07 - t[i - 1]) / h;
			CHECK_NEAR(o->lateral_displacement_m, Yb + u * (Y - Yb), 0, 1e-3);
			break;
		}
	}
	(void)Xb;
	CHECK(o->pass_stability == (o->yaw_rate_ratio_1s <= 0.35 && o->yaw_rate_ratio_1_75s <= 0.2));
	free(psi);
}

static void
test_fmvss126_run(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_err err;
	double sc[3] = { 1.5, 4, 6.5 };
	int k, model;

	for (model = 0; model < 2; model++)
		for (k = 0; k < 3; k++) {
			example_vehicle(&v, &t);
			example_rack(&v);
			t.model = model ? ZMP_MODEL_YAWROLL_MF : ZMP_MODEL_YAWROLL;
			CHECK(vehicle_derive(&v, &d, &err) == 0);
			zmp_manoeuvre_defaults(&mp);
			mp.sine_dwell.scale = sc[k];
			memset(&r, 0, sizeof r);
			CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_SINE_DWELL, NULL, &r, &err) == 0);
			if (model && k > 0 && r.spin_s >= 0) {
				manoeuvre_result_free(&r);
				continue;   /* spun before the check times: nothing to compare */
			}
			check_run_history(&r, &d, mp.sine_dwell.frequency, mp.sine_dwell.dwell,
			                  v.steering_ratio);
			manoeuvre_result_free(&r);
		}
}

/* The series: A from sis's steady gain (linear model: the bicycle
 * model's 0.3 g (L + K U^2) / U^2 at 50 mph), its amplitudes, the verdicts
 * from the runs, the limit from the GVWR. */
static void
test_fmvss126_series(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_derived d;
	zmp_manoeuvres mp;
	zmp_fmvss126 f;
	zmp_err err;
	double K, L, U, A, amp[ZMP_FMVSS126_MAX_RUNS];
	int n, i, stab = 1, resp = 1, judged = 0;

	example_vehicle(&v, &t);
	CHECK(vehicle_derive(&v, &d, &err) == 0);
	zmp_manoeuvre_defaults(&mp);
	CHECK(manoeuvre_fmvss126(&v, &t, &mp, NULL, &f, NULL, &err) == 0);
	L = d.a + d.b;
	K = d.m / L * (d.b / d.Cf - d.a / d.Cr);
	U = 50 * 0.44704;
	A = 0.3 * G * (L + K * U * U) / (U * U) * v.steering_ratio * 180 / M_PI;
	CHECK_NEAR(f.a_deg, A, 1e-6, 0);
	n = standards_fmvss126_amplitudes(A, amp, ZMP_FMVSS126_MAX_RUNS);
	CHECK(f.nruns == n);
	CHECK(f.limit_m == 1.83 && f.gvwr_kg == d.m);
	for (i = 0; i < f.nruns && i < n; i++) {
		CHECK_NEAR(f.runs[i].handwheel_amplitude_deg, amp[i], 1e-9, 0);
		stab &= f.runs[i].pass_stability;
		if (amp[i] >= 5 * A * (1 - 1e-12)) {
			judged++;
			resp &= f.runs[i].lateral_displacement_m >= 1.83;
		}
	}
	CHECK(f.judged == judged && judged > 0);
	CHECK(f.pass_stability == stab && f.pass_responsiveness == resp);
	CHECK(f.pass == (stab && resp));
	/* over 3500 kg the limit is 1.52 m */
	v.gvwr = 4000;
	CHECK(manoeuvre_fmvss126(&v, &t, &mp, NULL, &f, NULL, &err) == 0);
	CHECK(f.limit_m == 1.52 && f.gvwr_kg == 4000);
}

int
main(void)
{
	zmp_core_init();
	test_steady_closed_form(0);
	test_steady_closed_form(1);
	test_steady_oversteer();
	test_steady_mf();
	test_amplitudes();
	test_iso7401();
	test_fmvss126_run();
	test_fmvss126_series();
	return check_done("test_standards");
}
