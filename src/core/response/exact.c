/* exact.c - closed-form propagation of a linear system (doc/physics.md §7).
 * See exact.h for the formula; here the numerics: the eigenbasis, its
 * conditioning check, the modal solve per frequency, and dropping modes
 * that have decayed below double precision. */
#include "core/response/exact.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* Gauss-Legendre nodes per piece of the correlation window (fra_exact.c
 * cuts it at quarter periods and at the kinks of eq. 3): 8 nodes integrate
 * a quarter period of the fundamental to ~1e-20 of its amplitude, the 3rd
 * harmonic to ~2e-12 and the 5th to ~6e-9 of theirs, which eq. 3 makes
 * smaller than the fundamental by about phi^2 and phi^4. */
#define GL_ORDER 8
/* An eigenbasis worse conditioned than this loses more than the
 * tolerance's digits in the transient: integrate instead. */
#define COND_MAX 1e7
/* A mode whose contribution has fallen below this share of every state's
 * amplitude is dropped: it no longer changes a double. */
#define DEAD_SHARE 1e-18

struct zmp_exact {
	int n;
	double complex lam[ZMP_EXACT_MAX_STATE];
	double complex V[ZMP_EXACT_MAX_STATE][ZMP_EXACT_MAX_STATE];    /* columns = v_k */
	double complex Vinv[ZMP_EXACT_MAX_STATE][ZMP_EXACT_MAX_STATE];
	double complex g[ZMP_EXACT_MAX_STATE];                        /* V^-1 G */
	int pair[ZMP_EXACT_MAX_STATE]; /* 2: first of a conjugate pair (counts twice), 0: its partner, 1: real */
	double gl_x[GL_ORDER], gl_w[GL_ORDER];                        /* on [-1, 1], ascending */
};

static double
cinf_norm(const double complex A[][ZMP_EXACT_MAX_STATE], int n)
{
	double best = 0;
	int i, j;

	for (i = 0; i < n; i++) {
		double s = 0;
		for (j = 0; j < n; j++)
			s += cabs(A[i][j]);
		if (s > best)
			best = s;
	}
	return best;
}

/* Eigen-decomposition of F into e->lam, e->V. */
static int
decompose(zmp_exact *e, const double *F, zmp_err *err)
{
	int n = e->n, i, j, status;
	gsl_matrix *J = gsl_matrix_alloc(n, n);
	gsl_matrix_complex *evec = gsl_matrix_complex_alloc(n, n);
	gsl_vector_complex *eval = gsl_vector_complex_alloc(n);
	gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(n);

	status = (J && evec && eval && w) ? 0 : GSL_ENOMEM;
	if (status == 0) {
		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++)
				gsl_matrix_set(J, i, j, F[i * n + j]);
		status = gsl_eigen_nonsymmv(J, eval, evec, w);
	}
	if (status == 0)
		for (j = 0; j < n; j++) {
			gsl_complex l = gsl_vector_complex_get(eval, j);
			e->lam[j] = GSL_REAL(l) + I * GSL_IMAG(l);
			for (i = 0; i < n; i++) {
				gsl_complex c = gsl_matrix_complex_get(evec, i, j);
				e->V[i][j] = GSL_REAL(c) + I * GSL_IMAG(c);
			}
		}
	if (w)
		gsl_eigen_nonsymmv_free(w);
	if (eval)
		gsl_vector_complex_free(eval);
	if (evec)
		gsl_matrix_complex_free(evec);
	if (J)
		gsl_matrix_free(J);
	if (status != 0)
		return zmp_err_set(err, ZMP_ECOMPUTE, "exact propagation: eigenvalues: %s",
		                   gsl_strerror(status));
	return 0;
}

/* Vinv = V^-1 by Gauss-Jordan with partial pivoting; -1 if singular. */
static int
invert(zmp_exact *e)
{
	int n = e->n, i, j, k;
	double complex A[ZMP_EXACT_MAX_STATE][2 * ZMP_EXACT_MAX_STATE];

	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			A[i][j] = e->V[i][j];
			A[i][n + j] = i == j;
		}
	for (k = 0; k < n; k++) {
		int piv = k;
		for (i = k + 1; i < n; i++)
			if (cabs(A[i][k]) > cabs(A[piv][k]))
				piv = i;
		if (cabs(A[piv][k]) == 0)
			return -1;
		if (piv != k)
			for (j = 0; j < 2 * n; j++) {
				double complex t = A[k][j];
				A[k][j] = A[piv][j];
				A[piv][j] = t;
			}
		for (j = 2 * n - 1; j >= k; j--)
			A[k][j] /= A[k][k];
		for (i = 0; i < n; i++)
			if (i != k && A[i][k] != 0) {
				double complex f = A[i][k];
				for (j = k; j < 2 * n; j++)
					A[i][j] -= f * A[k][j];
			}
	}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			e->Vinv[i][j] = A[i][n + j];
	return 0;
}

/* Refuse a basis that does not reproduce F or is too ill-conditioned. */
static int
check_basis(const zmp_exact *e, const double *F, zmp_err *err)
{
	int n = e->n, i, j, k;
	double fn = 0, res = 0, cond;

	for (i = 0; i < n; i++) {
		double s = 0;
		for (j = 0; j < n; j++)
			s += fabs(F[i * n + j]);
		if (s > fn)
			fn = s;
	}
	/* || F V - V Lambda ||, column by column */
	for (k = 0; k < n; k++)
		for (i = 0; i < n; i++) {
			double complex s = -e->V[i][k] * e->lam[k];
			for (j = 0; j < n; j++)
				s += F[i * n + j] * e->V[j][k];
			if (cabs(s) > res)
				res = cabs(s);
		}
	cond = cinf_norm(e->V, n) * cinf_norm(e->Vinv, n);
	if (!(res <= 1e-11 * (fn > 0 ? fn : 1)) || !(cond <= COND_MAX))
		return zmp_err_set(err, ZMP_ECOMPUTE,
		    "exact propagation: the system's eigenvectors are (nearly) dependent "
		    "(condition %.3g, limit %g): a defective or nearly defective mode",
		    cond, COND_MAX);
	return 0;
}

/* Conjugate pairs: the sum over both members is twice the real part of one. */
static void
find_pairs(zmp_exact *e)
{
	int n = e->n, k, i;

	for (k = 0; k < n; k++)
		e->pair[k] = 1;
	for (k = 0; k + 1 < n; k++) {
		double tol = 1e-12 * cabs(e->lam[k]);
		int same = cimag(e->lam[k]) > 0 &&
		           cabs(e->lam[k + 1] - conj(e->lam[k])) <= tol;
		for (i = 0; same && i < n; i++)
			if (cabs(e->V[i][k + 1] - conj(e->V[i][k])) > 1e-12)
				same = 0;
		if (same) {
			e->pair[k] = 2;
			e->pair[k + 1] = 0;
			k++;
		}
	}
}

static void
gl_table(zmp_exact *e)
{
	gsl_integration_glfixed_table *tb = gsl_integration_glfixed_table_alloc(GL_ORDER);
	int i, j;

	for (i = 0; i < GL_ORDER; i++)
		gsl_integration_glfixed_point(-1, 1, i, &e->gl_x[i], &e->gl_w[i], tb);
	gsl_integration_glfixed_table_free(tb);
	for (i = 1; i < GL_ORDER; i++)         /* ascending, for the peak search */
		for (j = i; j > 0 && e->gl_x[j - 1] > e->gl_x[j]; j--) {
			double t = e->gl_x[j];
			e->gl_x[j] = e->gl_x[j - 1];
			e->gl_x[j - 1] = t;
			t = e->gl_w[j];
			e->gl_w[j] = e->gl_w[j - 1];
			e->gl_w[j - 1] = t;
		}
}

zmp_exact *
exact_new(int n, const double *F, const double *G, zmp_err *err)
{
	zmp_exact *e;
	int i, j;

	if (n < 1 || n > ZMP_EXACT_MAX_STATE) {
		zmp_err_set(err, ZMP_ECOMPUTE, "exact propagation: %d states", n);
		return NULL;
	}
	e = calloc(1, sizeof *e);
	if (e == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	e->n = n;
	if (decompose(e, F, err) != 0)
		goto fail;
	if (invert(e) != 0) {
		zmp_err_set(err, ZMP_ECOMPUTE,
		    "exact propagation: the system's eigenvectors are dependent (a defective mode)");
		goto fail;
	}
	if (check_basis(e, F, err) != 0)
		goto fail;
	for (i = 0; i < n; i++) {
		double complex s = 0;
		for (j = 0; j < n; j++)
			s += e->Vinv[i][j] * G[j];
		e->g[i] = s;
	}
	find_pairs(e);
	gl_table(e);
	return e;
fail:
	free(e);
	return NULL;
}

void
exact_free(zmp_exact *e)
{
	free(e);
}

int
exact_point(const zmp_exact *e, double w, double u_amp, zmp_exact_pt *pt,
            zmp_err *err)
{
	int n = e->n, i, k;
	double complex q[ZMP_EXACT_MAX_STATE];

	/* every field but the weights' unused rows (4 kB, cleared per point
	 * for nothing) */
	memset(pt, 0, offsetof(zmp_exact_pt, wr));
	pt->n = n;
	pt->w = w;
	pt->u_amp = u_amp;
	/* X = V (jw - Lambda)^-1 V^-1 G */
	for (k = 0; k < n; k++) {
		double complex den = I * w - e->lam[k];
		if (cabs(den) == 0)
			return zmp_err_set(err, ZMP_ECOMPUTE,
			    "exact propagation: the input frequency sits on an undamped mode");
		q[k] = e->g[k] / den;
	}
	for (i = 0; i < n; i++) {
		double complex s = 0;
		for (k = 0; k < n; k++)
			s += e->V[i][k] * q[k];
		pt->xr[i] = u_amp * creal(s);
		pt->xi[i] = u_amp * cimag(s);
	}
	/* z(0) = 0: the transient starts at minus the periodic part's value */
	for (k = 0; k < n; k++) {
		double complex s = 0;
		for (i = 0; i < n; i++)
			s -= e->Vinv[k][i] * pt->xi[i];
		pt->c[k] = s;
	}
	/* the latest time each mode still matters, as a magnitude bound */
	for (k = 0; k < n; k++) {
		double share = 0;
		for (i = 0; i < n; i++) {
			double amp = hypot(pt->xr[i], pt->xi[i]);
			double v = cabs(pt->c[k] * e->V[i][k]);
			if (amp > 0 && v / amp > share)
				share = v / amp;
			else if (amp == 0 && v > 0)
				share = HUGE_VAL;
		}
		if (share == 0 || e->pair[k] == 0)
			pt->cmag[k] = -1;          /* never contributes on its own */
		else if (creal(e->lam[k]) < 0 && isfinite(share))
			pt->cmag[k] = log(share / DEAD_SHARE) / -creal(e->lam[k]);
		else
			pt->cmag[k] = HUGE_VAL;
	}
	for (k = 0; k < n; k++) {
		int m = pt->nmode;
		if (pt->cmag[k] < 0)
			continue;
		pt->mode[m] = k;
		for (i = 0; i < n; i++) {
			double complex v = e->pair[k] * pt->c[k] * e->V[i][k];
			pt->wr[m][i] = creal(v);
			pt->wi[m][i] = cimag(v);
		}
		pt->nmode++;
	}
	return 0;
}

void
exact_modes(const zmp_exact *e, const zmp_exact_pt *pt, double t, zmp_exact_ex *ex)
{
	int m;

	for (m = 0; m < pt->nmode; m++) {
		int k = pt->mode[m];
		double mag, sn, cs;
		if (!(t <= pt->cmag[k])) {
			ex->re[m] = ex->im[m] = 0;
			continue;
		}
		mag = exp(creal(e->lam[k]) * t);
		if (cimag(e->lam[k]) == 0) {
			ex->re[m] = mag;
			ex->im[m] = 0;
			continue;
		}
		sincos(cimag(e->lam[k]) * t, &sn, &cs);
		ex->re[m] = mag * cs;
		ex->im[m] = mag * sn;
	}
}

void
exact_modes_shift(const zmp_exact_pt *pt, const zmp_exact_ex *at_t,
                  const zmp_exact_ex *rot, zmp_exact_ex *out)
{
	int m;

	for (m = 0; m < pt->nmode; m++) {
		double ar = at_t->re[m], ai = at_t->im[m], br = rot->re[m], bi = rot->im[m];
		out->re[m] = ar * br - ai * bi;
		out->im[m] = ar * bi + ai * br;
	}
}

void
exact_state_ex(const zmp_exact_pt *pt, double sn, double cs, const zmp_exact_ex *ex,
               double *z)
{
	int n = pt->n, i, m;

	for (i = 0; i < n; i++)
		z[i] = pt->xr[i] * sn + pt->xi[i] * cs;
	for (m = 0; m < pt->nmode; m++) {
		double er = ex->re[m], ei = ex->im[m];
		if (er == 0 && ei == 0)
			continue;
		for (i = 0; i < n; i++)
			z[i] += er * pt->wr[m][i] - ei * pt->wi[m][i];
	}
}

void
exact_state(const zmp_exact *e, const zmp_exact_pt *pt, double t, double sn,
            double cs, double *z)
{
	zmp_exact_ex ex;

	exact_modes(e, pt, t, &ex);
	exact_state_ex(pt, sn, cs, &ex, z);
}

double
exact_transient_share(const zmp_exact *e, const zmp_exact_pt *pt, double t)
{
	double share = 0;
	int i, k;

	for (i = 0; i < e->n; i++) {
		double amp = hypot(pt->xr[i], pt->xi[i]), s = 0;
		for (k = 0; k < e->n; k++)
			if (t <= pt->cmag[k])
				s += e->pair[k] * cabs(pt->c[k] * e->V[i][k]) * exp(creal(e->lam[k]) * t);
		if (amp > 0 && s / amp > share)
			share = s / amp;
	}
	return share;
}

double
exact_state_one(const zmp_exact *e, const zmp_exact_pt *pt, double t, int i)
{
	zmp_exact_ex ex;
	double sn, cs, z;
	int m;

	sincos(pt->w * t, &sn, &cs);
	exact_modes(e, pt, t, &ex);
	z = pt->xr[i] * sn + pt->xi[i] * cs;
	for (m = 0; m < pt->nmode; m++)
		z += ex.re[m] * pt->wr[m][i] - ex.im[m] * pt->wi[m][i];
	return z;
}

int
exact_gl_order(const zmp_exact *e)
{
	(void)e;
	return GL_ORDER;
}

void
exact_gl_node(const zmp_exact *e, double a, double b, int i, double *t, double *wt)
{
	double h = 0.5 * (b - a);

	*t = a + h * (1 + e->gl_x[i]);
	*wt = h * e->gl_w[i];
}
