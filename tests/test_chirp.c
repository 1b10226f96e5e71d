/* The swept sine (doc/physics.md §14): the law against its definition
 * (theta' = 2 pi f, computed here by quadrature), the estimators on records
 * made by hand whose response is known in closed form (a gain and a pure
 * delay), and the whole engine on both examples at 1e-5 rad against the
 * analytic response: ratio within 0.01 dB and 0.1 deg, stft and h1 at their
 * default sweep_times within the 0.5 dB and 3 deg (h1: 5 deg) the defaults
 * were chosen for (doc/physics.md §14.4). */
#include <complex.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/response/chirp.h"
#include "core/analysis/sweep.h"

static void
chirp_test(zmp_test *t, zmp_estimator e, zmp_sweep_law law, double sweep_time)
{
	zmp_vehicle v;

	example_vehicle(&v, t);
	t->excitation = ZMP_EXC_CHIRP;
	t->estimator = e;
	t->sweep = law;
	t->sweep_time = sweep_time > 0 ? sweep_time : zmp_sweep_time_default(e);
}

/* theta(t) against the integral of 2 pi f by Simpson's rule; the ends, the
 * inverse, the taper. */
static void
law(zmp_sweep_law kind)
{
	zmp_test t;
	zmp_chirp c;
	int i, n = 20000;
	double T, acc = 0, h;

	chirp_test(&t, ZMP_EST_RATIO, kind, 20);
	chirp_init(&c, &t);
	T = c.T;
	CHECK_NEAR(chirp_freq(&c, 0), 0.05, 1e-15, 0);
	CHECK_NEAR(chirp_freq(&c, T), 6, 1e-14, 0);
	h = T / n;
	for (i = 0; i < n; i += 2) {
		double t0 = i * h;
		acc += h / 3 * (chirp_freq(&c, t0) + 4 * chirp_freq(&c, t0 + h)
		                + chirp_freq(&c, t0 + 2 * h));
		if (i % 2000 == 0)
			CHECK_NEAR(chirp_theta(&c, t0 + 2 * h), 2 * M_PI * acc, 1e-10, 0);
	}
	CHECK_NEAR(c.theta_end, 2 * M_PI * acc, 1e-10, 0);
	/* log: cycles = f0 T (k - 1) / ln k; linear: (f0 + f1) T / 2 */
	CHECK_NEAR(chirp_cycles(&t), kind == ZMP_SWEEP_LOG ? 0.05 * 20 * 119 / log(120)
	                                                   : (0.05 + 6) * 20 / 2, 1e-12, 0);
	/* the rate by a central difference */
	CHECK_NEAR(chirp_rate(&c, 7), (chirp_freq(&c, 7 + 1e-4) - chirp_freq(&c, 7 - 1e-4)) / 2e-4,
	           1e-6, 0);
	CHECK_NEAR(chirp_time_at(&c, chirp_freq(&c, 13.25)), 13.25, 1e-12, 0);
	/* from rest to rest; the first taper ends where the frequency reaches
	 * f_min / sqrt 2 = 0.0707 Hz (a whole cycle would reach 0.29 Hz, past
	 * f_min, at 20 s): its phase there in closed form, log 2 pi T (f - f0)
	 * / ln k, linear 2 pi (f^2 - f0^2) T / (2 (f1 - f0)); the raised
	 * cosine is 1/2 at half of it, and the input whole from there on */
	CHECK(chirp_input(&c, 0) == 0 && chirp_input(&c, -1) == 0);
	CHECK(chirp_input(&c, T) == 0 && chirp_input(&c, T + 1) == 0);
	{
		double fa = 0.1 / sqrt(2), th, tq = 0, lo = 0, hi = T;
		double ta = kind == ZMP_SWEEP_LOG ? 2 * M_PI * 20 * (fa - 0.05) / log(120)
		                                  : 2 * M_PI * (fa * fa - 0.05 * 0.05) * 20 / (2 * 5.95);
		CHECK_NEAR(c.taper_in, ta, 1e-12, 0);
		CHECK(ta < 2 * M_PI);
		/* the last taper: a whole cycle, which starts above sqrt 2 f_max */
		CHECK(c.taper_out == 2 * M_PI);
		CHECK(chirp_freq(&c, chirp_time_at(&c, 6) - 1 / 6.0) > 3 * sqrt(2));
		for (i = 0; i < 100; i++) {   /* theta(tq) = ta / 2, by bisection */
			tq = (lo + hi) / 2;
			if (chirp_theta(&c, tq) < ta / 2)
				lo = tq;
			else
				hi = tq;
		}
		th = chirp_theta(&c, tq);
		CHECK_NEAR(chirp_input(&c, tq), c.amp * 0.5 * sin(th), 1e-9, 1e-15);
		/* at f_min, the whole steer */
		tq = chirp_time_at(&c, 0.1);
		CHECK_NEAR(chirp_input(&c, tq), c.amp * sin(chirp_theta(&c, tq)), 1e-12, 0);
		/* mid-sweep, no taper */
		th = chirp_theta(&c, T / 2);
		CHECK_NEAR(chirp_input(&c, T / 2), c.amp * sin(th), 1e-12, 0);
	}
}

/* y = g u(t - tau): G = g e^{-j w tau} exactly for ratio (the record holds
 * all of both), within a delay's sweep-rate bias for stft. */
static void
delay_record(zmp_estimator e)
{
	zmp_test t;
	zmp_chirp c;
	zmp_chirp_record r;
	zmp_chirp_est est[3];
	double freq[3] = { 0.1, 1.0, 3.0 }, g = 2.5, tau = 0.05, dt;
	zmp_err err;
	long i, n;
	int k;

	/* stft at its default sweep_time: a short sweep's first cycle (its
	 * taper) reaches past f_min, and the frames there see the taper */
	chirp_test(&t, e, ZMP_SWEEP_LOG, e == ZMP_EST_STFT ? 0 : 30);
	chirp_init(&c, &t);
	dt = 1 / chirp_sample_rate(&t);
	n = (long)((c.T + 5) / dt);
	CHECK(chirp_record_alloc(&r, n, dt) == 0);
	for (i = 0; i < n; i++) {
		r.ch[CHIRP_U][i] = chirp_input(&c, i * dt);
		r.ch[CHIRP_Y][i] = g * chirp_input(&c, i * dt - tau);
	}
	CHECK(chirp_ratio(&r, CHIRP_Y, freq, 3, est, &err) == 0);
	for (k = 0; k < 3; k++) {
		double complex want = g * cexp(-I * 2 * M_PI * freq[k] * tau);
		/* the trapezoidal rule's only error is aliasing of the record's
		 * content near the sample rate (8 samples a cycle at 2 f_max):
		 * 1e-4 is ten times tighter than 0.01 dB */
		CHECK_NEAR(est[k].re, creal(want), 0, 1e-4 * g);
		CHECK_NEAR(est[k].im, cimag(want), 0, 1e-4 * g);
		CHECK(est[k].coherence == 1);
	}
	/* stft: the frames see the delayed chirp at a slightly earlier
	 * frequency; |G| and the phase stay close, coherence near 1 */
	CHECK(chirp_stft(&r, &c, CHIRP_Y, freq, 3, est, &err) == 0);
	for (k = 0; e == ZMP_EST_STFT && k < 3; k++) {
		double complex want = g * cexp(-I * 2 * M_PI * freq[k] * tau);
		double complex got = est[k].re + I * est[k].im;
		CHECK_NEAR(cabs(got), g, 0.02, 0);
		CHECK_NEAR(carg(got / want), 0, 0, 0.02);
		CHECK(est[k].coherence > 0.99 && est[k].coherence <= 1);
	}
	/* an input without power: an error naming the frequency */
	memset(r.ch[CHIRP_U], 0, n * sizeof(double));
	CHECK(chirp_ratio(&r, CHIRP_Y, freq, 3, est, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "f = 0.1 Hz: the chirp has no power");
	CHECK(chirp_stft(&r, &c, CHIRP_Y, freq, 3, est, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "no power");
	chirp_record_free(&r);
}

static void
worst(const zmp_vehicle *v, const zmp_test *t, double *db, double *deg, double *coh)
{
	zmp_err err;
	zmp_vehicle_result r;
	zmp_sweep *s = sweep_new(v, t, "test", &err);
	int i;

	*db = *deg = HUGE_VAL;
	*coh = 2;
	CHECK(s != NULL);
	if (s == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	CHECK(sweep_run(s, 0, &err) == 0);
	CHECK(sweep_snapshot(s, &r) == 0);
	CHECK(r.nsimulated == r.npoints);
	CHECK(r.propagation == ZMP_PROP_INTEGRATE);
	*db = *deg = 0;
	for (i = 0; i < r.npoints; i++) {
		const zmp_point *p = &r.points[i];
		*db = fmax(*db, fabs(p->gain_db - p->lin_gain_db));
		*deg = fmax(*deg, fabs(p->phase_deg - p->lin_phase_deg));
		*coh = fmin(*coh, p->coherence);
		CHECK(p->settled);
	}
	results_vehicle_free(&r);
	sweep_free(s);
}

static void
examples(void)
{
	zmp_vehicle v[2];
	zmp_test t;
	const char *name[2] = { "unladen", "loaded" };
	double db, deg, coh;
	int k;

	example_vehicle(&v[0], NULL);
	example_vehicle(&v[1], NULL);
	example_rack(&v[1]);
	for (k = 0; k < 2; k++) {
		chirp_test(&t, ZMP_EST_RATIO, ZMP_SWEEP_LOG, 0);
		t.steer_amplitude = 1e-5;
		worst(&v[k], &t, &db, &deg, &coh);
		printf("%s: ratio, log, %g s: worst %.2e dB, %.2e deg\n", name[k], t.sweep_time,
		       db, deg);
		CHECK(db < 0.01 && deg < 0.1);
		CHECK(coh == 1);
		t.sweep = ZMP_SWEEP_LINEAR;
		worst(&v[k], &t, &db, &deg, &coh);
		printf("%s: ratio, linear, %g s: worst %.2e dB, %.2e deg\n", name[k],
		       t.sweep_time, db, deg);
		CHECK(db < 0.01 && deg < 0.1);
		chirp_test(&t, ZMP_EST_STFT, ZMP_SWEEP_LOG, 0);
		t.steer_amplitude = 1e-5;
		worst(&v[k], &t, &db, &deg, &coh);
		printf("%s: stft, log, %g s: worst %.3g dB, %.3g deg, coherence >= %.3f\n",
		       name[k], t.sweep_time, db, deg, coh);
		CHECK(db < 0.5 && deg < 3);
		CHECK(coh > 0.5 && coh <= 1);
		/* h1 at its default 60 s: the 0.5 dB / 5 deg it was chosen for */
		chirp_test(&t, ZMP_EST_H1, ZMP_SWEEP_LOG, 0);
		t.steer_amplitude = 1e-5;
		worst(&v[k], &t, &db, &deg, &coh);
		printf("%s: h1, log, %g s: worst %.3g dB, %.3g deg, coherence >= %.3f\n",
		       name[k], t.sweep_time, db, deg, coh);
		CHECK(db < 0.5 && deg < 5);
		CHECK(coh > 0.5 && coh <= 1);
	}
}

static atomic_int calls, last_done;

static void
on_progress(void *ctx, int index, int done, int total)
{
	(void)ctx;
	(void)index;
	(void)total;
	atomic_fetch_add(&calls, 1);
	atomic_store(&last_done, done);
}

/* Progress reaches every point once; a cancel stops the record. */
static void
progress_and_cancel(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_err err;
	zmp_sweep *s;
	zmp_trace tr;

	example_vehicle(&v, NULL);
	chirp_test(&t, ZMP_EST_RATIO, ZMP_SWEEP_LOG, 0);
	s = sweep_new(&v, &t, "test", &err);
	CHECK(s != NULL);
	if (s == NULL)
		return;
	sweep_set_progress(s, on_progress, NULL);
	CHECK(sweep_run(s, 2, &err) == 0);
	CHECK(atomic_load(&calls) == 30 && atomic_load(&last_done) == 30);
	/* the record as a trace: from rest, the input's own samples */
	CHECK(sweep_chirp_trace(s, &tr, &err) == 0);
	CHECK(tr.n > 1000 && tr.t[0] == 0 && tr.steer[0] == 0);
	CHECK_NEAR(tr.t[tr.n - 1], tr.t_end, 1e-12, 0);
	{
		zmp_chirp c;
		int i = tr.n / 3;
		chirp_init(&c, &t);
		CHECK_NEAR(tr.steer[i], chirp_input(&c, tr.t[i]), 0, 1e-15);
		CHECK(fabs(tr.y_zmp[tr.n - 1]) < 1e-6);   /* back at rest */
	}
	results_trace_free(&tr);
	sweep_free(s);

	/* a long sweep cancelled at once fails as cancelled, quickly */
	t.sweep_time = 3000;
	t.f_max = 1;
	s = sweep_new(&v, &t, "test", &err);
	CHECK(s != NULL);
	if (s == NULL)
		return;
	CHECK(sweep_start(s, 1, &err) == 0);
	sweep_cancel(s);
	CHECK(sweep_wait(s, &err) == -1 && err.cls == ZMP_ECANCEL);
	sweep_free(s);

	/* a sine test has no chirp trace */
	example_vehicle(&v, &t);
	s = sweep_new(&v, &t, "test", &err);
	CHECK(s != NULL && sweep_chirp_trace(s, &tr, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "excitation is sine");
	sweep_free(s);
}

/* ratio's sums against the same sums taken term by term in long double,
 * on records whose lengths leave every remainder of the four-phasor loop
 * and its 256-sample blocks (doc/physics.md §14.5), with a large last
 * sample so that a sample left out shows. */
static void
ratio_direct_sums(void)
{
	long lens[] = { 1, 3, 4, 5, 255, 256, 257, 258, 259, 1027, 4099 };
	double freq[2] = { 0.37, 2.9 }, dt = 1 / 48.0;
	size_t m;
	int k;

	for (m = 0; m < sizeof lens / sizeof lens[0]; m++) {
		long n = lens[m], i;
		zmp_chirp_record r;
		zmp_chirp_est est[2];
		zmp_err err;

		CHECK(chirp_record_alloc(&r, n, dt) == 0);
		for (i = 0; i < n; i++) {
			r.ch[CHIRP_U][i] = sin(0.3 * i) + 0.25 * cos(1.7 * i) + 0.1;
			r.ch[CHIRP_Y][i] = 1.5 * cos(0.2 * i) - 0.4 * sin(2.1 * i);
		}
		r.ch[CHIRP_U][n - 1] = 40;
		r.ch[CHIRP_Y][n - 1] = -30;
		CHECK(chirp_ratio(&r, CHIRP_Y, freq, 2, est, &err) == 0);
		for (k = 0; k < 2; k++) {
			long double ure = 0, uim = 0, yre = 0, yim = 0, uu, gre, gim, w;
			w = 2 * M_PI * freq[k];
			for (i = 0; i < n; i++) {
				long double c = cosl(w * i * dt), s = -sinl(w * i * dt);
				ure += r.ch[CHIRP_U][i] * c;
				uim += r.ch[CHIRP_U][i] * s;
				yre += r.ch[CHIRP_Y][i] * c;
				yim += r.ch[CHIRP_Y][i] * s;
			}
			uu = ure * ure + uim * uim;
			gre = (yre * ure + yim * uim) / uu;
			gim = (yim * ure - yre * uim) / uu;
			CHECK_NEAR(est[k].re, (double)gre, 0, 1e-12 * fabs((double)gre) + 1e-14);
			CHECK_NEAR(est[k].im, (double)gim, 0, 1e-12 * fabs((double)gim) + 1e-14);
		}
		chirp_record_free(&r);
	}
}

int
main(void)
{
	law(ZMP_SWEEP_LOG);
	law(ZMP_SWEEP_LINEAR);
	delay_record(ZMP_EST_RATIO);
	delay_record(ZMP_EST_STFT);
	ratio_direct_sums();
	examples();
	progress_and_cancel();
	return check_done("test_chirp");
}
