/* welch.c - the Welch H1 estimate of welch.h.
 *
 * The samples of the current segment are kept in one buffer of SEGLEN
 * pairs; when it is full the segment's DFT is taken at every frequency, the
 * spectra are accumulated and the buffer slides by the hop (SEGLEN / 2), so
 * memory is that buffer whatever the record's length.
 *
 * The DFT at angular frequency w (radians per sample) of a segment x[n],
 * windowed by h[n] with its mean m removed, is
 *     X = sum h[n] (x[n] - m) e^{-j w n} = sum h[n] x[n] e^{-j w n} - m H(w),
 * with H(w) = sum h[n] e^{-j w n} computed once, so one pass serves both.
 * The phasor e^{-j w n} advances by a complex rotation and is re-seeded from
 * cos/sin every RESEED samples, which holds its drift at a few ulps without a
 * table of SEGLEN x NF values.
 */
#include "core/response/welch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.28318530717958647692
#define RESEED 128

struct welch {
	int nf;
	double *w;          /* nf angular frequencies, rad per sample */
	double *hre, *him;  /* nf: the window's own DFT H(w) */
	double *suu, *syy, *suy_re, *suy_im;   /* nf accumulated spectra */
	double *win;        /* seglen Hann weights */
	double *u, *y;      /* seglen samples of the current segment */
	size_t seglen, hop, n;
	double pu;          /* accumulated windowed input power, all frequencies */
	int nseg;
};

size_t
welch_seglen_for(double f_min, double dt)
{
	double n;

	if (!(f_min > 0) || !(dt > 0))
		return 8;
	n = floor(2.0 / (f_min * dt) + 0.5);
	if (!(n >= 8))
		return 8;
	if (n > 1e9)
		return (size_t)1e9;
	return (size_t)n;
}

welch *
welch_new(const double *freq_hz, int nf, double dt, size_t seglen)
{
	welch *e;
	size_t n;
	int i;

	if (freq_hz == NULL || nf < 1 || !(dt > 0) || !isfinite(dt) || seglen < 8)
		return NULL;
	for (i = 0; i < nf; i++)
		if (!(freq_hz[i] > 0) || !(freq_hz[i] < 0.5 / dt))
			return NULL;
	e = calloc(1, sizeof *e);
	if (e == NULL)
		return NULL;
	e->nf = nf;
	e->seglen = seglen;
	e->hop = seglen / 2;
	e->w = malloc((size_t)nf * sizeof *e->w);
	e->hre = malloc((size_t)nf * sizeof *e->hre);
	e->him = malloc((size_t)nf * sizeof *e->him);
	e->suu = calloc((size_t)nf, sizeof *e->suu);
	e->syy = calloc((size_t)nf, sizeof *e->syy);
	e->suy_re = calloc((size_t)nf, sizeof *e->suy_re);
	e->suy_im = calloc((size_t)nf, sizeof *e->suy_im);
	e->win = malloc(seglen * sizeof *e->win);
	e->u = malloc(seglen * sizeof *e->u);
	e->y = malloc(seglen * sizeof *e->y);
	if (!e->w || !e->hre || !e->him || !e->suu || !e->syy || !e->suy_re
	    || !e->suy_im || !e->win || !e->u || !e->y) {
		welch_free(e);
		return NULL;
	}
	/* the periodic Hann window: its DFT vanishes at whole multiples of the
	 * segment's frequency beyond the first, so a sine at a whole number of
	 * cycles per segment leaks nothing into its own estimate */
	for (n = 0; n < seglen; n++)
		e->win[n] = 0.5 - 0.5 * cos(TWO_PI * (double)n / (double)seglen);
	for (i = 0; i < nf; i++) {
		double re = 0, im = 0;
		e->w[i] = TWO_PI * freq_hz[i] * dt;
		for (n = 0; n < seglen; n++) {
			re += e->win[n] * cos(e->w[i] * (double)n);
			im -= e->win[n] * sin(e->w[i] * (double)n);
		}
		e->hre[i] = re;
		e->him[i] = im;
	}
	return e;
}

/* One full segment: its DFTs at every frequency into the sums. */
static void
take_segment(welch *e)
{
	size_t n, L = e->seglen;
	double mu = 0, my = 0;
	int i;

	for (n = 0; n < L; n++) {
		mu += e->u[n];
		my += e->y[n];
	}
	mu /= (double)L;
	my /= (double)L;
	for (n = 0; n < L; n++) {
		double d = e->win[n] * (e->u[n] - mu);
		e->pu += d * d;
	}
	for (i = 0; i < e->nf; i++) {
		double c = cos(e->w[i]), s = sin(e->w[i]);
		double ur = 0, ui = 0, yr = 0, yi = 0, er = 1, ei = 0;   /* e^{-j w n} */
		for (n = 0; n < L; n++) {
			double hu = e->win[n] * e->u[n], hy = e->win[n] * e->y[n], t;
			ur += hu * er;
			ui += hu * ei;
			yr += hy * er;
			yi += hy * ei;
			if ((n + 1) % RESEED == 0) {
				er = cos(e->w[i] * (double)(n + 1));
				ei = -sin(e->w[i] * (double)(n + 1));
			} else {
				t = er * c + ei * s;
				ei = ei * c - er * s;
				er = t;
			}
		}
		ur -= mu * e->hre[i];
		ui -= mu * e->him[i];
		yr -= my * e->hre[i];
		yi -= my * e->him[i];
		e->suu[i] += ur * ur + ui * ui;
		e->syy[i] += yr * yr + yi * yi;
		/* S_uy = conj(U) Y */
		e->suy_re[i] += ur * yr + ui * yi;
		e->suy_im[i] += ur * yi - ui * yr;
	}
	e->nseg++;
}

void
welch_push(welch *e, double u, double y)
{
	e->u[e->n] = u;
	e->y[e->n] = y;
	if (++e->n < e->seglen)
		return;
	take_segment(e);
	memmove(e->u, e->u + e->hop, (e->seglen - e->hop) * sizeof *e->u);
	memmove(e->y, e->y + e->hop, (e->seglen - e->hop) * sizeof *e->y);
	e->n = e->seglen - e->hop;
}

int
welch_segments(const welch *e)
{
	return e->nseg;
}

int
welch_result(const welch *e, int i, double *re, double *im, double *coherence)
{
	double suu, syy, cr, ci, g2;

	if (i < 0 || i >= e->nf || e->nseg == 0)
		return -1;
	suu = e->suu[i];
	syy = e->syy[i];
	cr = e->suy_re[i];
	ci = e->suy_im[i];
	/* no input power here: leakage of rounding, not a signal (the windowed
	 * power of a broadband input is of the order of pu per segment) */
	if (!(e->pu > 0) || !(suu > 1e-20 * e->pu))
		return -1;
	*re = cr / suu;
	*im = ci / suu;
	g2 = syy > 0 ? (cr * cr + ci * ci) / (suu * syy) : 0;
	*coherence = g2 > 1 ? 1 : g2;   /* 1 + rounding for a noiseless record */
	return 0;
}

void
welch_free(welch *e)
{
	if (e == NULL)
		return;
	free(e->w);
	free(e->hre);
	free(e->him);
	free(e->suu);
	free(e->syy);
	free(e->suy_re);
	free(e->suy_im);
	free(e->win);
	free(e->u);
	free(e->y);
	free(e);
}
