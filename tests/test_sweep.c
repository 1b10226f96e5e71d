/* The whole engine: simulated (eq. 3, GSL) against the analytic linear
 * response at small amplitude (doc/physics.md §4.6: 0.001 dB and 0.01 deg
 * over the default band), threads against serial, progress, cancel,
 * metrics, and the paper's qualitative finding for the loaded truck
 * (doc/physics.md §6). */
#include <complex.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <unistd.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/analysis/sweep.h"

static atomic_int progress_calls;

static void
on_progress(void *ctx, int index, int done, int total)
{
	(void)ctx;
	(void)index;
	(void)total;
	(void)done;
	atomic_fetch_add(&progress_calls, 1);
}

static void
run(const zmp_vehicle *v, const zmp_test *t, int nthreads, zmp_vehicle_result *out)
{
	zmp_err err;
	zmp_sweep *s = sweep_new(v, t, "test", &err);

	CHECK(s != NULL);
	if (s == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	CHECK(sweep_run(s, nthreads, &err) == 0);
	CHECK(sweep_snapshot(s, out) == 0);
	sweep_free(s);
}

static void
small_amplitude_matches(const zmp_vehicle *v, const char *what)
{
	zmp_test t;
	zmp_vehicle tmp;
	zmp_vehicle_result r;
	int i;
	double worst_db = 0, worst_deg = 0;

	example_vehicle(&tmp, &t);
	t.steer_amplitude = 1e-5;
	run(v, &t, 0, &r);
	CHECK(r.nsimulated == r.npoints);
	for (i = 0; i < r.npoints; i++) {
		double ddb = fabs(r.points[i].gain_db - r.points[i].lin_gain_db);
		double ddeg = fabs(r.points[i].phase_deg - r.points[i].lin_phase_deg);
		CHECK(ddb < 0.001);
		CHECK(ddeg < 0.01);
		/* almost no harmonics at this amplitude: the time-domain peak is
		 * the fundamental's amplitude (a check on the peak search) */
		CHECK_NEAR(r.points[i].peak_margin, r.points[i].margin, 1e-4, 0);
		if (ddb > worst_db)
			worst_db = ddb;
		if (ddeg > worst_deg)
			worst_deg = ddeg;
	}
	printf("%s: simulated vs analytic at 1e-5 rad: worst %.2e dB, %.2e deg\n",
	       what, worst_db, worst_deg);
	results_vehicle_free(&r);
}

int
main(void)
{
	zmp_vehicle v, loaded;
	zmp_test t;
	zmp_vehicle_result a, b, rl;
	zmp_err err;
	zmp_sweep *s;
	int i, fds[2];
	char buf[64];
	ssize_t n, total = 0;

	zmp_core_init();
	example_vehicle(&v, &t);
	loaded = v;
	example_rack(&loaded);

	small_amplitude_matches(&v, "unladen");
	small_amplitude_matches(&loaded, "loaded");

	/* Threads give the same numbers as a serial run: every point is an
	 * independent computation. */
	run(&v, &t, 1, &a);
	run(&v, &t, 2, &b);
	CHECK(a.npoints == 30 && b.npoints == 30);
	for (i = 0; i < a.npoints && i < b.npoints; i++) {
		CHECK(a.points[i].gain_db == b.points[i].gain_db);
		CHECK(a.points[i].phase_deg == b.points[i].phase_deg);
		CHECK(a.points[i].peak_margin == b.points[i].peak_margin);
	}
	/* The grid: log-spaced, both ends exact. */
	CHECK(a.points[0].freq_hz == 0.1 && a.points[29].freq_hz == 3.0);
	/* the nearest point on a log scale: beyond the ends the end, between
	 * two points the nearer by ratio (a geometric midpoint's lower side) */
	CHECK(results_nearest_point(&a, 0.01) == 0 && results_nearest_point(&a, 50) == 29);
	CHECK(results_nearest_point(&a, a.points[7].freq_hz) == 7);
	CHECK(results_nearest_point(&a, sqrt(a.points[7].freq_hz * a.points[8].freq_hz) * 0.999) == 7);
	CHECK(results_nearest_point(&a, sqrt(a.points[7].freq_hz * a.points[8].freq_hz) * 1.001) == 8);
	CHECK(results_nearest_point(NULL, 1) == -1);
	CHECK_NEAR(a.points[1].freq_hz / a.points[0].freq_hz,
	           a.points[29].freq_hz / a.points[28].freq_hz, 1e-12, 0);
	/* Metrics from the points as doc/output.md §1 defines them. */
	CHECK(a.metrics.dc_gain_db == a.points[0].gain_db);
	{
		double gmax = -1e9, gmin = 1e9, fmax = 0, fmin = 0, glin = 0, fcrit = 0;
		for (i = 0; i < a.npoints; i++) {
			double lin = hypot(a.points[i].lin_re, a.points[i].lin_im);
			if (a.points[i].gain_db > gmax) { gmax = a.points[i].gain_db; fmax = a.points[i].freq_hz; }
			if (a.points[i].gain_db < gmin) { gmin = a.points[i].gain_db; fmin = a.points[i].freq_hz; }
			if (lin > glin) { glin = lin; fcrit = a.points[i].freq_hz; }
			/* margin = 2 |G| delta0 / T */
			CHECK_NEAR(a.points[i].margin,
			           2 * pow(10, a.points[i].gain_db / 20) * t.steer_amplitude / 1.70, 1e-9, 0);
			/* the whole signal peaks at least as high as its fundamental */
			/* at 1 deg harmonics can lower the peak below the
			 * fundamental near the notch, but not by much */
			CHECK(a.points[i].peak_margin > a.points[i].margin * 0.99);
		}
		CHECK(a.metrics.peak_gain_db == gmax && a.metrics.peak_freq_hz == fmax);
		CHECK(a.metrics.notch_gain_db == gmin && a.metrics.notch_freq_hz == fmin);
		CHECK_NEAR(a.metrics.critical_steer_deg, 0.85 / glin * 180 / M_PI, 1e-12, 0);
		CHECK(a.metrics.critical_freq_hz == fcrit);
		CHECK(a.metrics.static_y_zmp_m == 0);
		/* roll mode: a lightly damped pair around 1 Hz for this truck */
		CHECK(a.metrics.roll_freq_hz > 0.5 && a.metrics.roll_freq_hz < 2.0);
		CHECK(a.metrics.roll_damping_ratio > 0.1 && a.metrics.roll_damping_ratio < 0.9);
	}
	/* Phase: first point in (-180, 180], then continuous. */
	CHECK(a.points[0].phase_deg > -180 && a.points[0].phase_deg <= 180);
	for (i = 1; i < a.npoints; i++)
		CHECK(fabs(a.points[i].phase_deg - a.points[i - 1].phase_deg) < 180);

	/* doc/physics.md §6: the loaded truck's gain is several dB higher and
	 * its notch sits at a lower frequency. */
	run(&loaded, &t, 0, &rl);
	{
		zmp_delta d;
		CHECK(results_delta(&a, &rl, &d) == 0);
		CHECK(d.npoints == 30);
		CHECK(d.metrics.dc_gain_db > 3);
		CHECK(rl.metrics.notch_freq_hz < a.metrics.notch_freq_hz);
		for (i = 0; i < d.npoints; i++) {
			CHECK(d.points[i].freq_hz == a.points[i].freq_hz);
			CHECK_NEAR(d.points[i].delta_gain_db, rl.points[i].gain_db - a.points[i].gain_db, 1e-12, 1e-12);
			CHECK(d.points[i].delta_phase_deg > -180 && d.points[i].delta_phase_deg <= 180);
		}
		printf("loaded - unladen: dc %+.2f dB, notch %.3f -> %.3f Hz\n",
		       d.metrics.dc_gain_db, a.metrics.notch_freq_hz, rl.metrics.notch_freq_hz);
		results_delta_free(&d);
	}
	/* Delta over a narrower variant band, interpolated in log f. */
	{
		zmp_test t2 = t;
		zmp_vehicle_result r2;
		zmp_delta d;
		t2.f_min = 0.5;
		t2.f_max = 2.0;
		t2.points = 7;
		run(&v, &t2, 0, &r2);
		CHECK(results_delta(&a, &r2, &d) == 0);
		for (i = 0; i < d.npoints; i++) {
			CHECK(d.points[i].freq_hz >= 0.5 - 1e-12 && d.points[i].freq_hz <= 2.0 + 1e-12);
			/* the same vehicle: the interpolated difference is small */
			CHECK(fabs(d.points[i].delta_gain_db) < 1.0);
		}
		CHECK(d.npoints > 10 && d.npoints < 20);
		results_delta_free(&d);
		results_vehicle_free(&r2);
	}

	/* On a bank the static ZMP offset is the eq. 3 value at the trim:
	 * the road's right edge lower moves it right. */
	{
		zmp_test tb = t;
		zmp_vehicle_result rb;
		zmp_derived dd;
		double g = 9.80665, pht = 5 * M_PI / 180, phi0, phr, want;
		tb.bank_angle = pht;
		tb.points = 5;
		run(&v, &tb, 0, &rb);
		vehicle_derive(&v, &dd, &err);
		phi0 = dd.ms * g * dd.hs * sin(pht) / (dd.Kphi - dd.ms * g * dd.hs);
		phr = phi0 + pht;
		want = -(dd.m * dd.T * fabs(tan(phi0)) * g * sin(phr) + 2 * dd.m * g * dd.h * sin(phr))
		       / (2 * dd.m * g * cos(pht) / cos(phi0));
		CHECK_NEAR(rb.y0, want, 1e-12, 0);
		CHECK(rb.y0 < 0);
		CHECK_NEAR(rb.metrics.critical_steer_deg,
		           (0.85 - fabs(want)) / hypot(rb.points[0].lin_re, rb.points[0].lin_im) * 180 / M_PI
		           + 0 * rb.metrics.critical_steer_deg, 10, 0); /* sane, finite */
		CHECK(rb.nsimulated == 5);
		results_vehicle_free(&rb);
	}

	/* Progress: the callback and the pipe both report every point. */
	atomic_store(&progress_calls, 0);
	CHECK(pipe(fds) == 0);
	s = sweep_new(&v, &t, "test", &err);
	sweep_set_progress(s, on_progress, NULL);
	sweep_set_notify_fd(s, fds[1]);
	CHECK(sweep_start(s, 2, &err) == 0);
	CHECK(sweep_wait(s, &err) == 0);
	CHECK(atomic_load(&progress_calls) == 30);
	fcntl(fds[0], F_SETFL, O_NONBLOCK);
	while ((n = read(fds[0], buf, sizeof buf)) > 0)
		total += n;
	CHECK(total == 30);
	sweep_free(s);

	/* Cancel: a long sweep stops early and says so. */
	{
		zmp_test tl = t;
		tl.points = 2000;
		tl.tolerance = 1e-12;
		s = sweep_new(&v, &tl, "test", &err);
		CHECK(sweep_start(s, 2, &err) == 0);
		sweep_cancel(s);
		CHECK(sweep_wait(s, &err) != 0);
		CHECK(err.cls == ZMP_ECANCEL);
		CHECK(sweep_ndone(s) < 2000);
		/* the preview is still there for every point */
		{
			zmp_vehicle_result snap;
			CHECK(sweep_snapshot(s, &snap) == 0);
			CHECK(snap.npoints == 2000);
			CHECK(isfinite(snap.points[1999].gain_db));
			results_vehicle_free(&snap);
		}
		sweep_free(s);
		/* freeing a running sweep cancels and joins it */
		s = sweep_new(&v, &tl, "test", &err);
		CHECK(sweep_start(s, 2, &err) == 0);
		sweep_free(s);
	}

	/* Tipping over: a steer so large the normal load vanishes is a
	 * computation error naming the frequency, never a NaN. */
	{
		zmp_test tt = t;
		tt.steer_amplitude = 60 * M_PI / 180;
		tt.speed = 40;
		tt.f_min = 1.0;
		tt.f_max = 1.1;
		tt.points = 2;
		s = sweep_new(&v, &tt, "test", &err);
		CHECK(s != NULL);
		CHECK(sweep_run(s, 1, &err) != 0);
		CHECK(err.cls == ZMP_ECOMPUTE);
		CHECK_STR_CONTAINS(err.msg, "f = 1 Hz");
		CHECK_STR_CONTAINS(err.msg, "denominator");
		sweep_free(s);
	}

	/* A time trace: in the window, y_zmp is the analytic sinusoid at
	 * small amplitude, and the steer is the test input. */
	{
		zmp_test ts = t;
		zmp_trace tr;
		double complex G;
		double f = 1.3, maxerr = 0, amp;
		int k, nwin = 0;
		ts.steer_amplitude = 1e-5;
		s = sweep_new(&v, &ts, "test", &err);
		CHECK(s != NULL);
		CHECK(sweep_trace(s, f, 64, &tr, &err) == 0);
		sweep_free(s);
		/* G_lin at 1.3 Hz: the preview of a grid that starts there */
		ts.f_min = f;
		ts.f_max = f * 1.5;
		ts.points = 2;
		s = sweep_new(&v, &ts, "test", &err);
		{
			zmp_vehicle_result snap;
			sweep_snapshot(s, &snap);
			G = snap.points[0].lin_re + I * snap.points[0].lin_im;
			results_vehicle_free(&snap);
		}
		sweep_free(s);
		amp = cabs(G) * 1e-5;
		CHECK(tr.n > 64 * 4);
		CHECK(tr.t[0] == 0);
		CHECK_NEAR(tr.t[1], 1 / (f * 64), 1e-12, 0);
		CHECK_NEAR(tr.t[tr.n - 1], tr.t_end, 1e-9, 0);
		CHECK_NEAR(tr.half_track, 0.85, 1e-15, 0);
		for (k = 0; k < tr.n; k++) {
			CHECK_NEAR(tr.steer[k], 1e-5 * sin(2 * M_PI * f * tr.t[k]), 0, 1e-15);
			if (tr.t[k] >= tr.t_start) {
				double want = cimag(G * 1e-5 * cexp(I * 2 * M_PI * f * tr.t[k]));
				double e = fabs(tr.y_zmp[k] - want) / amp;
				if (e > maxerr)
					maxerr = e;
				nwin++;
			}
		}
		CHECK(nwin >= 64 * 4);
		CHECK(maxerr < 1e-4);   /* eq. 3's |tan| term is ~1e-5 here */
		printf("trace at %.2g Hz: %d samples, y_zmp within %.1e of the analytic sinusoid\n",
		       f, tr.n, maxerr);
		results_trace_free(&tr);
		CHECK(tr.n == 0 && tr.t == NULL);
	}

	results_vehicle_free(&a);
	results_vehicle_free(&b);
	results_vehicle_free(&rl);
	return check_done("test_sweep");
}
