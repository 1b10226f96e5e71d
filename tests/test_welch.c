/* test_welch - the Welch H1 estimate against closed forms: an FIR and a
 * first-order filter driven by white noise (their responses by hand), the
 * coherence of a noiseless record (1) and of one with output noise (the
 * theoretical SNR / (1 + SNR)), sines at whole cycles per segment (exact),
 * and the refusals. */
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "core/response/welch.h"
#include "testrng.h"

#define PI 3.14159265358979323846

/* a reproducible white Gaussian sequence (testrng.h), both Box-Muller
 * branches */
static uint64_t rng = 88172645463325252ull;

static double
gauss(void)
{
	static int have;
	static double spare;
	double r, a;

	if (have) {
		have = 0;
		return spare;
	}
	r = sqrt(-2 * log(test_uniform01(&rng)));
	a = 2 * PI * test_uniform01(&rng);
	spare = r * sin(a);
	have = 1;
	return r * cos(a);
}

#define NF 8
static const double freqs[NF] = { 0.5, 1, 2, 3.5, 5, 8, 13, 20 };
#define DT 0.01

/* The FIR y[n] = b0 u[n] + b1 u[n-1] + b2 u[n-2] at F Hz. */
static const double b0 = 0.5, b1 = 0.3, b2 = -0.2;
static void
fir_response(double f, double *re, double *im)
{
	double w = 2 * PI * f * DT;
	*re = b0 + b1 * cos(w) + b2 * cos(2 * w);
	*im = -b1 * sin(w) - b2 * sin(2 * w);
}

/* White input through the FIR plus white output noise of deviation SN. */
static welch *
run_fir(double sn, long n)
{
	welch *e = welch_new(freqs, NF, DT, welch_seglen_for(freqs[0], DT));
	double u1 = 0, u2 = 0;
	long i;

	for (i = 0; i < n; i++) {
		double u = gauss();
		welch_push(e, u, b0 * u + b1 * u1 + b2 * u2 + sn * gauss());
		u2 = u1;
		u1 = u;
	}
	return e;
}

static void
test_fir(void)
{
	welch *e = run_fir(0, 60000);
	int i;

	CHECK(e != NULL);
	if (e == NULL)
		return;
	/* 400-sample segments, hop 200: (60000 - 400) / 200 + 1 */
	CHECK(welch_segments(e) == 299);
	for (i = 0; i < NF; i++) {
		double re, im, c, hr, hi;
		CHECK(welch_result(e, i, &re, &im, &c) == 0);
		fir_response(freqs[i], &hr, &hi);
		CHECK_NEAR(hypot(re - hr, im - hi) / hypot(hr, hi), 0, 0, 0.01);
		CHECK_NEAR(c, 1, 0, 0.005);
	}
	welch_free(e);
}

static void
test_first_order(void)
{
	const double a = 0.9;   /* a time constant of ten samples */
	/* 333 samples: no grid frequency is a whole number of cycles, so the
	 * input's offset of 10 reaches every bin unless each mean is removed */
	welch *e = welch_new(freqs, NF, DT, 333);
	double y = 0;
	int i;
	long n;

	for (n = 0; n < 60000; n++) {
		double u = 10 + gauss();
		y = a * y + (1 - a) * u;
		welch_push(e, u, y);
	}
	for (i = 0; i < NF; i++) {
		double w = 2 * PI * freqs[i] * DT, re, im, c;
		/* H = (1 - a) / (1 - a e^{-jw}) */
		double dr = 1 - a * cos(w), di = a * sin(w), d2 = dr * dr + di * di;
		double hr = (1 - a) * dr / d2, hi = -(1 - a) * di / d2;
		CHECK(welch_result(e, i, &re, &im, &c) == 0);
		CHECK_NEAR(20 * log10(hypot(re, im) / hypot(hr, hi)), 0, 0, 0.1);
		CHECK_NEAR(atan2(im, re) - atan2(hi, hr), 0, 0, 1 * PI / 180);
		CHECK_NEAR(c, 1, 0, 0.01);
	}
	welch_free(e);
}

/* Output noise: the H1 gain stays unbiased and the coherence falls to
 * SNR / (1 + SNR) with SNR = |H|^2 var(u) / var(noise) at each frequency.
 * 2000 segments make the estimator's own spread (about 0.01) small. */
static void
test_noise(void)
{
	const double sn = 0.4;
	welch *e = run_fir(sn, 400000);
	double mean_err = 0;
	int i;

	for (i = 0; i < NF; i++) {
		double re, im, c, hr, hi, snr;
		CHECK(welch_result(e, i, &re, &im, &c) == 0);
		fir_response(freqs[i], &hr, &hi);
		snr = (hr * hr + hi * hi) / (sn * sn);
		CHECK_NEAR(c, snr / (1 + snr), 0, 0.03);
		CHECK(c < 0.99);
		mean_err += (c - snr / (1 + snr)) / NF;
		CHECK_NEAR(hypot(re - hr, im - hi), 0, 0, 0.05);
	}
	CHECK_NEAR(mean_err, 0, 0, 0.01);
	welch_free(e);
}

/* Sines at a whole number of cycles per segment (2 and 5 in 4 s) leak
 * nothing into each other's estimate through the periodic Hann window, and
 * a constant offset is removed with each segment's mean: the estimate is
 * the ratio of the phasors to rounding, the coherence 1, and a frequency
 * the input lacks (2.5 Hz, 10 cycles) has no estimate. */
static void
test_sines(void)
{
	const double f[3] = { 0.5, 1.25, 2.5 };
	welch *e = welch_new(f, 3, DT, 400);
	double re, im, c;
	long n;

	CHECK(welch_result(e, 0, &re, &im, &c) == -1);   /* no segment yet */
	for (n = 0; n < 4000; n++) {
		double t = (double)n * DT;
		double u = 5 + sin(2 * PI * 0.5 * t) + 2 * sin(2 * PI * 1.25 * t);
		double y = -1 + 3 * sin(2 * PI * 0.5 * t + 0.4) + 0.5 * 2 * sin(2 * PI * 1.25 * t - 1.0);
		welch_push(e, u, y);
		if (n == 398)
			CHECK(welch_result(e, 0, &re, &im, &c) == -1 && welch_segments(e) == 0);
		if (n == 399)
			CHECK(welch_segments(e) == 1);
	}
	CHECK(welch_segments(e) == 19);
	CHECK(welch_result(e, 0, &re, &im, &c) == 0);
	CHECK_NEAR(re, 3 * cos(0.4), 0, 1e-10);
	CHECK_NEAR(im, 3 * sin(0.4), 0, 1e-10);
	CHECK_NEAR(c, 1, 0, 1e-10);
	CHECK(welch_result(e, 1, &re, &im, &c) == 0);
	CHECK_NEAR(re, 0.5 * cos(-1.0), 0, 1e-10);
	CHECK_NEAR(im, 0.5 * sin(-1.0), 0, 1e-10);
	CHECK_NEAR(c, 1, 0, 1e-10);
	CHECK(welch_result(e, 2, &re, &im, &c) == -1);
	CHECK(welch_result(e, 3, &re, &im, &c) == -1);
	CHECK(welch_result(e, -1, &re, &im, &c) == -1);
	welch_free(e);

	/* a long segment (20 s: the phasor is re-seeded many times) and a sine
	 * at 37 cycles per segment */
	{
		const double g[1] = { 1.85 };
		e = welch_new(g, 1, DT, 2000);
		for (n = 0; n < 20000; n++) {
			double t = (double)n * DT;
			welch_push(e, cos(2 * PI * 1.85 * t), 0.25 * cos(2 * PI * 1.85 * t - 2.0));
		}
		CHECK(welch_result(e, 0, &re, &im, &c) == 0);
		CHECK_NEAR(re, 0.25 * cos(-2.0), 0, 1e-10);
		CHECK_NEAR(im, 0.25 * sin(-2.0), 0, 1e-10);
		CHECK_NEAR(c, 1, 0, 1e-10);
		welch_free(e);
	}

	/* an input of zeros has no power anywhere */
	e = welch_new(f, 3, DT, 8);
	for (n = 0; n < 100; n++)
		welch_push(e, 0, 1);
	CHECK(welch_result(e, 0, &re, &im, &c) == -1);
	welch_free(e);
}

static void
test_arguments(void)
{
	const double ok[2] = { 1, 2 }, nyq[1] = { 50 }, zero[1] = { 0 }, neg[1] = { -1 };
	welch *e;

	CHECK(welch_new(ok, 0, DT, 100) == NULL);
	CHECK(welch_new(NULL, 1, DT, 100) == NULL);
	CHECK(welch_new(ok, 2, 0, 100) == NULL);
	CHECK(welch_new(ok, 2, -DT, 100) == NULL);
	CHECK(welch_new(ok, 2, INFINITY, 100) == NULL);
	CHECK(welch_new(ok, 2, DT, 7) == NULL);
	CHECK(welch_new(nyq, 1, DT, 100) == NULL);     /* at Nyquist */
	CHECK(welch_new(zero, 1, DT, 100) == NULL);
	CHECK(welch_new(neg, 1, DT, 100) == NULL);
	CHECK((e = welch_new(ok, 2, DT, 8)) != NULL);
	welch_free(e);
	welch_free(NULL);

	CHECK(welch_seglen_for(0.1, 0.01) == 2000);    /* 2 periods of 10 s */
	CHECK(welch_seglen_for(0.5, 0.01) == 400);
	CHECK(welch_seglen_for(0.3, 0.01) == 667);     /* 666.7 rounds */
	CHECK(welch_seglen_for(40, 0.01) == 8);        /* at least 8 */
	CHECK(welch_seglen_for(0, 0.01) == 8);
}

int
main(void)
{
	test_fir();
	test_first_order();
	test_noise();
	test_sines();
	test_arguments();
	return check_done("test_welch");
}
