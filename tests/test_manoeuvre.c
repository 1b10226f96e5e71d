/* test_manoeuvre.c - the manoeuvres of doc/physics.md §16 against values
 * derived here, apart from the code under test: the bicycle model's steady
 * state in closed form (the yaw-roll model's first two rows are exactly it
 * on a flat road), the steer histories written out from their definitions,
 * lift times found by scanning a run sampled two hundred times as densely
 * (its own, shorter integrator steps) instead of by the events' bisection.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/analysis/manoeuvre.h"
#include "core/analysis/sweep.h"
#include "core/base/units.h"
#include "core/model/vehicle.h"

#define MPH 0.44704

/* The bicycle model's steady lateral acceleration per radian of steer at
 * speed U: a_y = U r, r / delta = U / (L + K U^2), K = m (b C_r - a C_f) /
 * (L C_f C_r). */
static double
bicycle_ay_gain(const zmp_vehicle *v, double U)
{
	zmp_derived d;
	double K;

	CHECK(vehicle_derive(v, &d, NULL) == 0);
	K = d.m * (d.b * d.Cr - d.a * d.Cf) / (d.L * d.Cf * d.Cr);
	return U * U / (d.L + K * U * U);
}

static void
test_sis_linear(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_err err;
	double want;
	int loaded;

	for (loaded = 0; loaded < 2; loaded++) {
		example_vehicle(&v, &t);
		if (loaded)
			example_rack(&v);
		zmp_manoeuvre_defaults(&mp);
		want = 0.3 * ZMP_G / bicycle_ay_gain(&v, 50 * MPH);
		CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_SIS, NULL, &r, &err) == 0);
		CHECK_NEAR(r.delta_03g, want, 1e-3, 0);
		CHECK(r.linear_tyres == 1);
		CHECK(r.refused[0] == '\0');
		/* the ramp itself lags the steady state: a little more steer */
		CHECK(r.sis_delta_03g > want && r.sis_delta_03g < 1.5 * want);
		/* the run ends at 0.3 g: the last sample is at or below it */
		CHECK(r.n > 100 && fabs(r.h[ZMP_MH_AY][r.n - 1]) <= 0.3 * ZMP_G);
		CHECK_NEAR(r.end_s, r.sis_delta_03g / (13.5 * ZMP_DEG / 17), 1e-9, 0);
		manoeuvre_result_free(&r);
	}
}

/* sis refused: a steer limit below delta_03g (linear), too short a
 * max_time (saturating tyres); the dependent manoeuvres refuse with it. */
static void
test_sis_refused(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_tipup_result tip;
	zmp_err err;

	example_vehicle(&v, &t);
	zmp_manoeuvre_defaults(&mp);
	t.steer_limit = 0.5 * ZMP_DEG;
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_SIS, NULL, &r, &err) == 0);
	CHECK(isnan(r.delta_03g));
	CHECK_STR_CONTAINS(r.refused, "beyond steer_limit");
	manoeuvre_result_free(&r);
	err.msg[0] = '\0';
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, NULL, &r, &err) == -1);
	CHECK(err.cls == ZMP_ECOMPUTE);
	CHECK_STR_CONTAINS(err.msg, "fishhook: refused: sis:");
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_JTURN, NULL, &r, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "j-turn: refused");
	CHECK(manoeuvre_tipup(&v, &t, &mp, NULL, &tip, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "refused");

	example_vehicle(&v, &t);
	t.model = ZMP_MODEL_YAWROLL_MF;
	mp.sis.max_time = 0.5;
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_SIS, NULL, &r, &err) == 0);
	CHECK(isnan(r.delta_03g));
	CHECK_STR_CONTAINS(r.refused, "never reaches 0.3 g");
	CHECK_NEAR(r.end_s, 0.5, 1e-12, 0);
	manoeuvre_result_free(&r);
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_SINE_DWELL, NULL, &r, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "sine-dwell: refused: sis: |a_Gy| never reaches");
}

/* A step steer settles to the closed-form steady turn: yaw rate, a_y and
 * the roll phi = m_s h_s a_y / (K_phi - m_s h_s g). */
static void
test_step_steady(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_derived d;
	zmp_err err;
	double U, amp = 2 * ZMP_DEG, ay, rr, phi;
	int e;

	example_vehicle(&v, &t);
	example_rack(&v);
	CHECK(vehicle_derive(&v, &d, NULL) == 0);
	zmp_manoeuvre_defaults(&mp);
	mp.step.amplitude = amp;
	mp.step.amplitude_set = 1;
	mp.step.hold = 8;
	U = t.speed;
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_STEP, NULL, &r, &err) == 0);
	e = r.n - 1;
	ay = bicycle_ay_gain(&v, U) * amp;
	rr = ay / U;
	phi = d.ms * d.hs * ay / (d.Kphi - d.ms * d.hs * ZMP_G);
	CHECK_NEAR(r.h[ZMP_MH_STEER][e], amp, 1e-12, 0);
	CHECK_NEAR(r.h[ZMP_MH_YAW_RATE][e], rr, 1e-5, 0);
	CHECK_NEAR(r.h[ZMP_MH_AY][e], ay, 1e-5, 0);
	CHECK_NEAR(r.h[ZMP_MH_ROLL][e], phi, 1e-5, 0);
	CHECK_NEAR(r.h[ZMP_MH_ROLL_RATE][e], 0, 0, 1e-7);
	/* the ramp at 500 deg/s handwheel, ratio 17, then the hold */
	CHECK_NEAR(r.end_s, amp / (500 * ZMP_DEG / 17) + 8, 1e-12, 0);
	manoeuvre_result_free(&r);
}

/* The fishhook's steer as doc/physics.md §16 defines it, from the ramp
 * end T1 and the dwell end TD. */
static double
fishhook_steer(double t, double A, double R, double td, double hold, double ret)
{
	double t1 = A / R, t2 = td + 2 * A / R, t3 = t2 + hold;

	if (t <= t1)
		return R * t;
	if (t <= td)
		return A;
	if (t <= t2)
		return A - R * (t - td);
	if (t <= t3)
		return -A;
	return -A + A * (t - t3) / ret;
}

static void
check_fishhook(const zmp_manoeuvre_result *r, const zmp_manoeuvres *mp, double hz,
               int fixed)
{
	double R = mp->fishhook.rate / 17, A = mp->fishhook.scale * r->delta_03g;
	double t1 = A / R, td = r->dwell_end_s, thr = mp->fishhook.roll_rate, maxd = 0;
	int i, below = 0;

	CHECK_NEAR(r->amplitude, A, 1e-12, 0);
	CHECK(td >= t1 - 1e-12 && td <= t1 + mp->fishhook.max_dwell + 1e-12);
	if (fixed)
		CHECK_NEAR(td, t1 + mp->fishhook.dwell, 1e-12, 0);
	CHECK_NEAR(r->end_s, td + 2 * A / R + mp->fishhook.hold + mp->fishhook.return_time,
	           1e-12, 0);
	for (i = 0; i < r->n; i++) {
		double t = r->t[i], want;
		CHECK_NEAR(t, i / hz, 1e-9, 1e-12);   /* the sample grid */
		want = r->delta_trim + fishhook_steer(t, A, R, td, mp->fishhook.hold,
		                                      mp->fishhook.return_time);
		maxd = fmax(maxd, fabs(r->h[ZMP_MH_STEER][i] - want));
		/* the dwell goes on while the roll rate is above the threshold */
		if (!fixed && t > t1 && t < td && fabs(r->h[ZMP_MH_ROLL_RATE][i]) <= thr)
			below++;
	}
	CHECK(maxd < 1e-12);
	CHECK(below == 0);
	if (!fixed && td > t1) {
		/* and it ends where |p| reaches the threshold: the samples on
		 * either side of TD straddle it */
		i = (int)floor(td * hz);
		CHECK(i + 1 < r->n);
		if (i + 1 < r->n) {
			double p0 = fabs(r->h[ZMP_MH_ROLL_RATE][i]), p1 = fabs(r->h[ZMP_MH_ROLL_RATE][i + 1]);
			double tp = r->t[i] + (thr - p0) / (p1 - p0) / hz;   /* linear between them */
			CHECK(p0 > thr && p1 <= thr);
			CHECK_NEAR(tp, td, 0, 2e-6);
		}
	}
}

static void
test_fishhook_history(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_manoeuvre_opts o = { 1000, 0, NULL };
	zmp_err err;
	int mf;

	for (mf = 0; mf < 2; mf++) {
		example_vehicle(&v, &t);
		t.model = mf ? ZMP_MODEL_YAWROLL_MF : ZMP_MODEL_YAWROLL;
		t.speed = 25 * MPH;   /* the unladen truck does not spin here */
		zmp_manoeuvre_defaults(&mp);
		CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, &o, &r, &err) == 0);
		CHECK(r.spin_s < 0);
		CHECK(r.dwell_end_s > r.amplitude / (mp.fishhook.rate / 17) + 0.05);
		check_fishhook(&r, &mp, 1000, 0);
		manoeuvre_result_free(&r);
	}
	/* a fixed dwell */
	example_vehicle(&v, &t);
	zmp_manoeuvre_defaults(&mp);
	mp.fishhook.dwell = 0.25;
	mp.fishhook.dwell_set = 1;
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, &o, &r, &err) == 0);
	check_fishhook(&r, &mp, 1000, 1);
	manoeuvre_result_free(&r);
	/* the roll rate already below the threshold at the ramp's end: no dwell */
	zmp_manoeuvre_defaults(&mp);
	mp.fishhook.roll_rate = 500 * ZMP_DEG;
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, &o, &r, &err) == 0);
	CHECK_NEAR(r.dwell_end_s, r.amplitude / (mp.fishhook.rate / 17), 1e-12, 0);
	check_fishhook(&r, &mp, 1000, 0);
	manoeuvre_result_free(&r);
	/* at most max_dwell */
	zmp_manoeuvre_defaults(&mp);
	mp.fishhook.roll_rate = 1e-9;
	mp.fishhook.max_dwell = 0.4;
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, &o, &r, &err) == 0);
	CHECK_NEAR(r.dwell_end_s, r.amplitude / (mp.fishhook.rate / 17) + 0.4, 1e-12, 0);
	manoeuvre_result_free(&r);
}

/* FMVSS 126's sine with dwell, sample by sample. */
static void
test_sine_dwell(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r;
	zmp_err err;
	double f = 0.7, A, maxd = 0, t3, t4;
	int i;

	example_vehicle(&v, &t);
	zmp_manoeuvre_defaults(&mp);
	CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_SINE_DWELL, NULL, &r, &err) == 0);
	A = 1.5 * r.delta_03g;
	t3 = 0.75 / f;
	t4 = t3 + 0.5;
	for (i = 0; i < r.n; i++) {
		double tt = r.t[i], want;
		want = tt <= t3 ? A * sin(2 * M_PI * f * tt)
		     : tt <= t4 ? -A
		     : tt <= t4 + 0.25 / f ? A * sin(2 * M_PI * f * (tt - 0.5)) : 0;
		maxd = fmax(maxd, fabs(r.h[ZMP_MH_STEER][i] - want));
	}
	CHECK(maxd < 1e-12);
	CHECK_NEAR(r.end_s, 1 / f + 0.5 + 3, 1e-12, 0);
	manoeuvre_result_free(&r);
}

/* The first sample at or past each criterion in a densely sampled run. */
static void
scan_lifts(const zmp_manoeuvre_result *r, double *tz, double *tl, int *wl)
{
	int i, w;

	*tz = *tl = -1;
	*wl = -1;
	for (i = 0; i < r->n; i++) {
		if (*tz < 0 && fabs(r->h[ZMP_MH_YZMP][i]) >= r->half_track)
			*tz = r->t[i];
		for (w = 0; w < ZMP_NWHEELS && *tl < 0; w++)
			if (r->h[ZMP_MH_FZ + w][i] <= 0) {
				*tl = r->t[i];
				*wl = w;
			}
	}
}

static void
test_lift_times(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_manoeuvre_result r, dense;
	zmp_manoeuvre_opts o = { 20000, 0, NULL };
	zmp_err err;
	double tz, tl;
	int wl, mf;

	for (mf = 0; mf < 2; mf++) {
		example_vehicle(&v, &t);
		example_rack(&v);
		t.model = mf ? ZMP_MODEL_YAWROLL_MF : ZMP_MODEL_YAWROLL;
		zmp_manoeuvre_defaults(&mp);
		CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, NULL, &r, &err) == 0);
		CHECK(manoeuvre_run(&v, &t, &mp, ZMP_MAN_FISHHOOK, &o, &dense, &err) == 0);
		scan_lifts(&dense, &tz, &tl, &wl);
		CHECK(tz > 0 && tl > 0);   /* the loaded truck lifts by both */
		CHECK(r.lift_zmp.by == ZMP_LIFT_ZMP && r.lift_load.by == ZMP_LIFT_LOAD);
		/* within one dense sample (50 us) before the scan's: far under 1 ms */
		CHECK(r.lift_zmp.time_s <= tz + 1e-9 && r.lift_zmp.time_s > tz - 1 / o.sample_hz - 1e-9);
		CHECK(r.lift_load.time_s <= tl + 1e-9 && r.lift_load.time_s > tl - 1 / o.sample_hz - 1e-9);
		CHECK(r.lift_load.wheel == wl);
		/* left first: the body rolls right, the left wheels lift */
		CHECK(r.lift_zmp.wheel == ZMP_LIFT_SIDE_LEFT);
		CHECK(wl == ZMP_WHEEL_FL || wl == ZMP_WHEEL_RL);
		CHECK(r.lift.time_s == fmin(r.lift_zmp.time_s, r.lift_load.time_s));
		/* the margin: 1 - 2 max|y_zmp| / T against the dense run's samples */
		{
			double ymax = 0;
			int i;
			for (i = 0; i < dense.n; i++)
				ymax = fmax(ymax, fabs(dense.h[ZMP_MH_YZMP][i]));
			CHECK_NEAR(r.min_zmp_margin, 1 - ymax / dense.half_track, 0, 1e-6);
			CHECK(r.min_zmp_margin < 0);
		}
		manoeuvre_result_free(&r);
		manoeuvre_result_free(&dense);
	}
}

/* With saturating tyres the loaded example lifts from a lower entry speed
 * than the unladen one, or neither lifts (doc/cli.md §5). */
static void
test_tipup(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvres mp;
	zmp_tipup_result u, l;
	zmp_err err;
	int iu, il;

	zmp_manoeuvre_defaults(&mp);
	example_vehicle(&v, &t);
	t.model = ZMP_MODEL_YAWROLL_MF;
	CHECK(manoeuvre_tipup(&v, &t, &mp, NULL, &u, &err) == 0);
	example_rack(&v);
	CHECK(manoeuvre_tipup(&v, &t, &mp, NULL, &l, &err) == 0);
	iu = u.lowest < 0 ? ZMP_TIPUP_NRUNS : u.lowest;
	il = l.lowest < 0 ? ZMP_TIPUP_NRUNS : l.lowest;
	CHECK(il < iu || (u.lowest < 0 && l.lowest < 0));
	CHECK(l.runs[0].speed_mph == 35 && l.runs[4].speed_mph == 50);
	printf("tip-up with yawroll-mf: unladen lowest %s, loaded lowest %s\n",
	       u.lowest < 0 ? "none" : "lifts", l.lowest < 0 ? "none" : "lifts");
}

/* A lift that only grazes: a step steer on the loaded truck whose |y_zmp|
 * overshoot just reaches T/2.  The amplitude where the smallest margin is
 * 0 is found by bisection; just above it the excursion past T/2 lasts far
 * less than a 10 ms step, and the lift must still be reported (at the
 * margin's time), just below it not: the margin and the lift agree
 * (doc/physics.md §16.3). */
static double
step_margin(zmp_vehicle *v, zmp_test *t, double amp, zmp_manoeuvre_result *r)
{
	zmp_manoeuvres mp;
	zmp_err err;

	zmp_manoeuvre_defaults(&mp);
	mp.step.amplitude = amp;
	mp.step.amplitude_set = 1;
	mp.step.hold = 3;
	CHECK(manoeuvre_run(v, t, &mp, ZMP_MAN_STEP, NULL, r, &err) == 0);
	return r->min_zmp_margin;
}

static void
test_grazing_lift(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_manoeuvre_result r;
	double lo = 0.5 * ZMP_DEG, hi = 10 * ZMP_DEG, d[] = { -1e-3, -1e-7, 1e-9, 1e-7, 1e-5, 1e-3 };
	int i, k;

	example_vehicle(&v, &t);
	example_rack(&v);
	CHECK(step_margin(&v, &t, lo, &r) > 0);
	manoeuvre_result_free(&r);
	CHECK(step_margin(&v, &t, hi, &r) < 0);
	manoeuvre_result_free(&r);
	for (i = 0; i < 60; i++) {
		double mid = 0.5 * (lo + hi), m = step_margin(&v, &t, mid, &r);
		manoeuvre_result_free(&r);
		if (m > 0)
			lo = mid;
		else
			hi = mid;
	}
	for (k = 0; k < (int)(sizeof d / sizeof d[0]); k++) {
		double m = step_margin(&v, &t, hi * (1 + d[k]), &r);
		int lifted = r.lift_zmp.by == ZMP_LIFT_ZMP;
		printf("step at %.9g deg (threshold %+.0e): margin %.3g, lift %s at %.6g s "
		       "(margin's time %.6g s)\n", hi * (1 + d[k]) / ZMP_DEG, d[k], m,
		       lifted ? "by the ZMP" : "none", r.lift_zmp.time_s, r.min_zmp_margin_time_s);
		CHECK(lifted == (m <= 0));
		CHECK(d[k] < 0 ? m > 0 : m <= 0);
		if (lifted)   /* the first crossing, just before the peak */
			CHECK(r.lift_zmp.time_s <= r.min_zmp_margin_time_s + 1e-6 &&
			      r.lift_zmp.time_s > r.min_zmp_margin_time_s - 0.2);
		manoeuvre_result_free(&r);
	}
}

int
main(void)
{
	zmp_core_init();
	test_sis_linear();
	test_sis_refused();
	test_step_steady();
	test_fishhook_history();
	test_sine_dwell();
	test_lift_times();
	test_grazing_lift();
	test_tipup();
	return check_done("test_manoeuvre");
}
