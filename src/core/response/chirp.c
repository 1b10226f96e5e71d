/* chirp.c - the swept sine's law and the estimators on a record
 * (doc/physics.md §14).  Pure functions; the simulation is chirp_run.c's. */
#include "core/response/chirp.h"

#include "core/response/welch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void
chirp_init(zmp_chirp *c, const zmp_test *t)
{
	memset(c, 0, sizeof *c);
	c->f0 = t->f_min / 2;
	c->f1 = 2 * t->f_max;
	c->T = t->sweep_time;
	c->amp = t->steer_amplitude;
	c->linear = t->sweep == ZMP_SWEEP_LINEAR;
	c->lnk = log(c->f1 / c->f0);
	c->theta_end = chirp_theta(c, c->T);
	/* A taper scales the input: the band (f_min .. f_max) must see the
	 * whole steer, or a model that is not linear answers a smaller one
	 * there.  So the first taper ends by the time the frequency reaches
	 * f_min / sqrt 2 and the last starts after it passes sqrt 2 f_max
	 * (half an octave clear of the band), a whole cycle where that fits
	 * (doc/physics.md §14.1). */
	c->taper_in = fmin(2 * M_PI, chirp_theta(c, chirp_time_at(c, t->f_min / M_SQRT2)));
	c->taper_out = fmin(2 * M_PI, c->theta_end
	                    - chirp_theta(c, chirp_time_at(c, t->f_max * M_SQRT2)));
}

double
chirp_cycles(const zmp_test *t)
{
	zmp_chirp c;

	chirp_init(&c, t);
	return c.theta_end / (2 * M_PI);
}

double
chirp_sample_rate(const zmp_test *t)
{
	return CHIRP_SAMPLES_PER_CYCLE * 2 * t->f_max;
}

double
chirp_theta(const zmp_chirp *c, double t)
{
	if (c->linear)
		return 2 * M_PI * (c->f0 * t + (c->f1 - c->f0) * t * t / (2 * c->T));
	/* f0 T / ln k (k^(t/T) - 1), expm1 so a short t loses no digits */
	return 2 * M_PI * c->f0 * c->T / c->lnk * expm1(c->lnk * t / c->T);
}

double
chirp_freq(const zmp_chirp *c, double t)
{
	if (c->linear)
		return c->f0 + (c->f1 - c->f0) * t / c->T;
	return c->f0 * exp(c->lnk * t / c->T);
}

double
chirp_rate(const zmp_chirp *c, double t)
{
	if (c->linear)
		return (c->f1 - c->f0) / c->T;
	return chirp_freq(c, t) * c->lnk / c->T;
}

double
chirp_time_at(const zmp_chirp *c, double f)
{
	if (c->linear)
		return (f - c->f0) * c->T / (c->f1 - c->f0);
	return c->T * log(f / c->f0) / c->lnk;
}

double
chirp_input(const zmp_chirp *c, double t)
{
	double th, w = 1;

	if (!(t > 0) || !(t < c->T))
		return 0;
	th = chirp_theta(c, t);
	/* raised cosines over the tapers' phase (chirp_init): the input and
	 * its rate start and end at zero */
	if (th < c->taper_in)
		w = 0.5 * (1 - cos(M_PI * th / c->taper_in));
	else if (c->theta_end - th < c->taper_out)
		w = 0.5 * (1 - cos(M_PI * (c->theta_end - th) / c->taper_out));
	return c->amp * w * sin(th);
}

int
chirp_record_alloc(zmp_chirp_record *r, long n, double dt)
{
	int k;

	memset(r, 0, sizeof *r);
	r->n = n;
	r->dt = dt;
	for (k = 0; k < CHIRP_NCH; k++) {
		r->ch[k] = calloc(n > 0 ? (size_t)n : 1, sizeof(double));
		if (r->ch[k] == NULL) {
			chirp_record_free(r);
			return -1;
		}
	}
	return 0;
}

void
chirp_record_free(zmp_chirp_record *r)
{
	int k;

	for (k = 0; k < CHIRP_NCH; k++) {
		free(r->ch[k]);
		r->ch[k] = NULL;
	}
	r->n = 0;
}

/* sum over samples I0..I1-1 of WIN(t) x[i] e^{-j w t}, for the input and
 * channel CH at once; WIN NULL: 1.  The phasor turns by a fixed rotation
 * per sample and is set afresh every 256 samples, so rounding cannot
 * build up over a long record. */
struct dft2 {
	double ure, uim, yre, yim;
};

/* The whole record, unwindowed (the ratio estimator): DFT_LANES phasors
 * a sample apart, each turned by DFT_LANES samples' angle, so the sums
 * are DFT_LANES independent chains rather than one whose every step waits
 * for the last rotation (four times the throughput: doc/benchmarks.md §1).  As
 * in dft_span the phasors are set afresh every 256 samples. */
#define DFT_LANES 4

static void
dft_flat(const double *u, const double *y, double w, double dt, long n, struct dft2 *out)
{
	double ur[DFT_LANES] = { 0 }, ui[DFT_LANES] = { 0 };
	double yr[DFT_LANES] = { 0 }, yi[DFT_LANES] = { 0 };
	double pr[DFT_LANES], pi[DFT_LANES];
	double cr = cos(w * DFT_LANES * dt), ci = -sin(w * DFT_LANES * dt);
	long i = 0, end;
	int j;

	while (i + DFT_LANES <= n) {
		for (j = 0; j < DFT_LANES; j++) {
			pr[j] = cos(w * ((i + j) * dt));
			pi[j] = -sin(w * ((i + j) * dt));
		}
		end = i + 256 <= n ? i + 256 : n - (n - i) % DFT_LANES;
		for (; i < end; i += DFT_LANES)
			for (j = 0; j < DFT_LANES; j++) {
				double a = u[i + j], b = y[i + j], nr;
				ur[j] += a * pr[j];
				ui[j] += a * pi[j];
				yr[j] += b * pr[j];
				yi[j] += b * pi[j];
				nr = pr[j] * cr - pi[j] * ci;
				pi[j] = pr[j] * ci + pi[j] * cr;
				pr[j] = nr;
			}
	}
	memset(out, 0, sizeof *out);
	for (; i < n; i++) {   /* the last few samples, each on its own */
		double c = cos(w * (i * dt)), s = -sin(w * (i * dt));
		out->ure += u[i] * c;
		out->uim += u[i] * s;
		out->yre += y[i] * c;
		out->yim += y[i] * s;
	}
	for (j = 0; j < DFT_LANES; j++) {
		out->ure += ur[j];
		out->uim += ui[j];
		out->yre += yr[j];
		out->yim += yi[j];
	}
}

static void
dft_span(const zmp_chirp_record *r, int ch, double f, long i0, long i1, double tc,
         double half, struct dft2 *out)
{
	const double *u = r->ch[CHIRP_U], *y = r->ch[ch];
	double w = 2 * M_PI * f, cr = cos(w * r->dt), ci = -sin(w * r->dt);
	double pr = 0, pi = 0;
	long i;

	memset(out, 0, sizeof *out);
	if (i0 < 0)
		i0 = 0;
	if (i1 > r->n)
		i1 = r->n;
	if (i0 == 0 && i1 == r->n && !(half > 0)) {
		dft_flat(u, y, w, r->dt, r->n, out);
		return;
	}
	for (i = i0; i < i1; i++) {
		double t = i * r->dt, g = 1, a, b;
		if (((i - i0) & 255) == 0) {
			pr = cos(w * t);
			pi = -sin(w * t);
		}
		if (half > 0) {
			double x = (t - tc) / half;
			g = fabs(x) < 1 ? 0.5 * (1 + cos(M_PI * x)) : 0;
		}
		a = g * u[i];
		b = g * y[i];
		out->ure += a * pr;
		out->uim += a * pi;
		out->yre += b * pr;
		out->yim += b * pi;
		{
			double nr = pr * cr - pi * ci;
			pi = pr * ci + pi * cr;
			pr = nr;
		}
	}
}

/* The frames on the ridge at F: Hann windows of 1 / sqrt(df/dt) centred
 * CHIRP_STFT_FRAMES times an eighth of a window apart around the time F is
 * passed.  *G the mean of their ratios, *COH their coherence; -1 where the
 * input has no power there. */
static int
ridge(const zmp_chirp_record *r, const zmp_chirp *c, int ch, double f, double *gre,
      double *gim, double *coh)
{
	double tk = chirp_time_at(c, f), L = 1 / sqrt(chirp_rate(c, tk));
	double hop = L / 8, sre = 0, sim = 0, suu = 0, syy = 0, cre = 0, cim = 0;
	int m, used = 0, half = CHIRP_STFT_FRAMES / 2;

	for (m = -half; m <= half; m++) {
		double tc = tk + m * hop, uu, d;
		struct dft2 s;
		dft_span(r, ch, f, (long)floor((tc - L / 2) / r->dt),
		         (long)ceil((tc + L / 2) / r->dt) + 1, tc, L / 2, &s);
		uu = s.ure * s.ure + s.uim * s.uim;
		if (!(uu > 0))
			continue;
		/* Y / U */
		d = 1 / uu;
		sre += (s.yre * s.ure + s.yim * s.uim) * d;
		sim += (s.yim * s.ure - s.yre * s.uim) * d;
		/* U* Y */
		cre += s.ure * s.yre + s.uim * s.yim;
		cim += s.ure * s.yim - s.uim * s.yre;
		suu += uu;
		syy += s.yre * s.yre + s.yim * s.yim;
		used++;
	}
	if (used == 0)
		return -1;
	if (gre) {
		*gre = sre / used;
		*gim = sim / used;
	}
	*coh = suu > 0 && syy > 0 ? (cre * cre + cim * cim) / (suu * syy) : 0;
	if (*coh > 1)
		*coh = 1;
	return 0;
}

int
chirp_ratio(const zmp_chirp_record *r, int ch, const double *freq,
            int nf, zmp_chirp_est *out, zmp_err *err)
{
	int k;

	for (k = 0; k < nf; k++) {
		struct dft2 s;
		double uu;
		dft_span(r, ch, freq[k], 0, r->n, 0, 0, &s);
		uu = s.ure * s.ure + s.uim * s.uim;
		if (!(uu > 0))
			return zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the chirp has no power "
			                   "there", freq[k]);
		out[k].re = (s.yre * s.ure + s.yim * s.uim) / uu;
		out[k].im = (s.yim * s.ure - s.yre * s.uim) / uu;
		/* one transform of one noiseless record: a single "average", whose
		 * |S_uy|^2 / (S_uu S_yy) is 1 identically (doc/physics.md §14.3) */
		out[k].coherence = 1;
	}
	return 0;
}

int
chirp_stft(const zmp_chirp_record *r, const zmp_chirp *c, int ch, const double *freq,
           int nf, zmp_chirp_est *out, zmp_err *err)
{
	int k;

	for (k = 0; k < nf; k++)
		if (ridge(r, c, ch, freq[k], &out[k].re, &out[k].im, &out[k].coherence) != 0)
			return zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the chirp has no power "
			                   "there", freq[k]);
	return 0;
}

int
chirp_h1(const zmp_chirp_record *r, const zmp_test *t, int ch, const double *freq, int nf,
         zmp_chirp_est *out, zmp_err *err)
{
	size_t seg = welch_seglen_for(t->f_min, r->dt);
	welch *w;
	long i;
	int k, rc = 0;

	if ((long)seg > r->n)
		return zmp_err_set(err, ZMP_ECOMPUTE, "h1: the record (%.6g s) is shorter than "
		                   "one Welch segment (%.6g s, 2 / f_min)", r->n * r->dt,
		                   seg * r->dt);
	w = welch_new(freq, nf, r->dt, seg);
	if (w == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "h1: out of memory");
	for (i = 0; i < r->n; i++)
		welch_push(w, r->ch[CHIRP_U][i], r->ch[ch][i]);
	for (k = 0; k < nf && rc == 0; k++)
		if (welch_result(w, k, &out[k].re, &out[k].im, &out[k].coherence) != 0)
			rc = zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: h1: the chirp has no "
			                 "power there", freq[k]);
	welch_free(w);
	return rc;
}
