/* fit.c - keys of a config fitted so that the model's analytic response
 * matches a measured one (design.h, doc/physics.md §17.3).
 *
 * Least squares on the complex misfit, real and imaginary parts as two
 * residuals per frequency, each weighted by the square root of the
 * coherence there (so a frequency's squared misfit counts by gamma^2);
 * GSL multifit_nlinear, trust region with Levenberg-Marquardt steps and a
 * finite-difference Jacobian.  The unknowns are the keys relative to their
 * start (theta = value / start), so that keys of very different sizes (N/rad
 * beside m) are scaled alike.  Standard errors from the Jacobian at the
 * solution: cov = s^2 (J^T J)^-1 with s^2 the weighted residual sum of
 * squares over 2N - p.  A trial step the config refuses (out of a key's
 * bounds, unstable) gets a large misfit, so the trust region shrinks. */
#include <complex.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/design.h"
#include "core/measured/measured.h"
#include "core/analysis/sweep.h"

#define REFUSED_RESIDUAL 1e6
#define MAX_ITER 200

typedef struct fit_ctx {
	const zmp_config *base;
	const char *const *keys;
	int nkeys;
	const double *start;
	const zmp_frf *m;
	const design_ctl *ctl;
	int cancelled, failed;
	zmp_err err;
} fit_ctx;

/* The model's response at M's frequencies for THETA into RE/IM.  0, 1
 * refused, -1 failed (ctx error). */
static int
model_at(fit_ctx *c, const double *theta, double *re, double *im)
{
	zmp_config *cp = config_dup(c->base);
	zmp_sweep *s;
	zmp_err e;
	int i;

	if (cp == NULL) {
		zmp_err_set(&c->err, ZMP_ESYSTEM, "out of memory");
		return -1;
	}
	for (i = 0; i < c->nkeys; i++)
		if (design_set_si(cp, c->keys[i], theta[i] * c->start[i], &e) != 0) {
			config_free(cp);
			return 1;
		}
	s = sweep_new(config_vehicle(cp), config_test(cp), NULL, &e);
	config_free(cp);
	if (s == NULL)
		return e.cls == ZMP_EINPUT ? 1 : (c->err = e, -1);
	for (i = 0; i < c->m->n; i++) {
		double complex X[ZMP_MAX_STATE], Y;
		if (sweep_analytic(s, 2 * M_PI * c->m->freq_hz[i], X, &Y, NULL) != 0) {
			sweep_free(s);
			return 1;
		}
		re[i] = creal(Y);
		im[i] = cimag(Y);
	}
	sweep_free(s);
	return 0;
}

static int
residuals(const gsl_vector *x, void *params, gsl_vector *f)
{
	fit_ctx *c = params;
	const zmp_frf *m = c->m;
	double theta[DESIGN_MAX_FREE];
	double *re = malloc((size_t)m->n * 2 * sizeof *re), *im = re ? re + m->n : NULL;
	int i, rc;

	if (re == NULL)
		return GSL_ENOMEM;
	for (i = 0; i < c->nkeys; i++)
		theta[i] = gsl_vector_get(x, (size_t)i);
	if (c->ctl && c->ctl->cancel && atomic_load(c->ctl->cancel))
		c->cancelled = 1;
	rc = c->cancelled || c->failed ? 1 : model_at(c, theta, re, im);
	if (rc < 0)
		c->failed = 1;
	for (i = 0; i < m->n; i++) {
		double w = sqrt(m->coherence[i] > 0 ? m->coherence[i] : 0);
		gsl_vector_set(f, (size_t)(2 * i), rc ? REFUSED_RESIDUAL : w * (re[i] - m->re[i]));
		gsl_vector_set(f, (size_t)(2 * i + 1), rc ? REFUSED_RESIDUAL : w * (im[i] - m->im[i]));
	}
	free(re);
	return GSL_SUCCESS;
}

/* The result's copy of the measured response and the fitted model's. */
static int
keep_curves(zmp_fit *r, fit_ctx *c, const double *theta)
{
	const zmp_frf *m = c->m;
	size_t n = (size_t)m->n;

	r->n = m->n;
	r->freq_hz = malloc(6 * n * sizeof *r->freq_hz);
	if (r->freq_hz == NULL)
		return -1;
	r->meas_re = r->freq_hz + n;
	r->meas_im = r->meas_re + n;
	r->coherence = r->meas_im + n;
	r->model_re = r->coherence + n;
	r->model_im = r->model_re + n;
	memcpy(r->freq_hz, m->freq_hz, n * sizeof *r->freq_hz);
	memcpy(r->meas_re, m->re, n * sizeof *r->freq_hz);
	memcpy(r->meas_im, m->im, n * sizeof *r->freq_hz);
	memcpy(r->coherence, m->coherence, n * sizeof *r->freq_hz);
	return model_at(c, theta, r->model_re, r->model_im) == 0 ? 0 : -1;
}

static int
check_input(const zmp_config *base, const char *const *keys, int nkeys, const zmp_frf *m,
            double *start, zmp_err *err)
{
	int i, j;

	if (nkeys < 1 || nkeys > DESIGN_MAX_FREE)
		return zmp_err_set(err, ZMP_EINPUT, "--fit: 1 to %d keys", DESIGN_MAX_FREE);
	if (m->n < nkeys)
		return zmp_err_set(err, ZMP_EINPUT, "--fit: %d frequencies cannot fit %d keys",
		                   m->n, nkeys);
	for (i = 0; i < nkeys; i++) {
		if (design_parse_value(base, keys[i], "0", &start[i], err) != 0)
			return zmp_err_prefix(err, "--fit");
		for (j = 0; j < i; j++)
			if (strcmp(keys[i], keys[j]) == 0)
				return zmp_err_set(err, ZMP_EINPUT, "--fit: %s given twice", keys[i]);
		config_get(base, keys[i], &start[i]);
		if (start[i] == 0)
			return zmp_err_set(err, ZMP_EINPUT, "--fit: %s is 0 in the config: the fit "
			                   "scales each key by its start, give it a value first",
			                   keys[i]);
	}
	for (i = 0; i < m->n; i++)
		if (!isfinite(m->re[i]) || !isfinite(m->im[i]) || !(m->freq_hz[i] > 0) ||
		    !(m->coherence[i] >= 0 && m->coherence[i] <= 1))
			return zmp_err_set(err, ZMP_EINPUT, "--fit: the measured response at point "
			                   "%d is not usable", i + 1);
	return 0;
}

/* A key the response does not depend on (its Jacobian column is nil at the
 * solution) cannot be estimated: the index of the first, or -1. */
static int
unidentifiable(gsl_multifit_nlinear_workspace *w, int nkeys)
{
	gsl_matrix *J = gsl_multifit_nlinear_jac(w);
	double top = 0, norm[DESIGN_MAX_FREE];
	int i;

	for (i = 0; i < nkeys; i++) {
		gsl_vector_view col = gsl_matrix_column(J, (size_t)i);
		norm[i] = gsl_blas_dnrm2(&col.vector);
		top = fmax(top, norm[i]);
	}
	for (i = 0; i < nkeys; i++)
		if (!(norm[i] > 1e-9 * top))
			return i;
	return -1;
}

/* Standard errors and residual from the workspace at the solution. */
static void
fill_errors(zmp_fit *r, gsl_multifit_nlinear_workspace *w, const double *start, int nres)
{
	gsl_matrix *J = gsl_multifit_nlinear_jac(w);
	gsl_matrix *cov = gsl_matrix_alloc((size_t)r->nkeys, (size_t)r->nkeys);
	gsl_vector *f = gsl_multifit_nlinear_residual(w);
	double chisq, s2;
	int i;

	gsl_blas_ddot(f, f, &chisq);
	s2 = nres > r->nkeys ? chisq / (nres - r->nkeys) : 0;
	r->residual = sqrt(s2);
	for (i = 0; i < r->nkeys; i++)
		r->stderr_[i] = NAN;
	if (cov && gsl_multifit_nlinear_covar(J, 0.0, cov) == GSL_SUCCESS)
		for (i = 0; i < r->nkeys; i++)
			r->stderr_[i] = fabs(start[i]) * sqrt(s2 * gsl_matrix_get(cov, (size_t)i,
			                                                          (size_t)i));
	gsl_matrix_free(cov);
}

zmp_fit *
design_fit(const zmp_config *base, const char *const *keys, int nkeys, const zmp_frf *m,
           const design_ctl *ctl, zmp_config **best, zmp_err *err)
{
	gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
	gsl_multifit_nlinear_workspace *w = NULL;
	gsl_multifit_nlinear_fdf fdf;
	gsl_vector *x0 = NULL;
	zmp_fit *r = calloc(1, sizeof *r);
	double theta[DESIGN_MAX_FREE];
	int i, info = 0, status;
	fit_ctx c;

	if (best)
		*best = NULL;
	if (r == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	if (check_input(base, keys, nkeys, m, r->start, err) != 0)
		goto fail;
	memset(&c, 0, sizeof c);
	c = (fit_ctx){ base, keys, nkeys, r->start, m, ctl, 0, 0, { 0 } };
	r->nkeys = nkeys;
	for (i = 0; i < nkeys; i++)
		snprintf(r->keys[i], sizeof r->keys[i], "%s", keys[i]);
	memset(&fdf, 0, sizeof fdf);
	fdf.f = residuals;
	fdf.n = (size_t)(2 * m->n);
	fdf.p = (size_t)nkeys;
	fdf.params = &c;
	w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, fdf.n, fdf.p);
	x0 = gsl_vector_alloc(fdf.p);
	if (w == NULL || x0 == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto fail;
	}
	gsl_vector_set_all(x0, 1.0);
	if (gsl_multifit_nlinear_init(x0, &fdf, w) != GSL_SUCCESS) {
		zmp_err_set(err, ZMP_ECOMPUTE, "--fit: cannot start");
		goto fail;
	}
	status = gsl_multifit_nlinear_driver(ctl && ctl->max_iter > 0 ? (size_t)ctl->max_iter
	                                     : MAX_ITER, 1e-10, 1e-10, 0.0, NULL, NULL, &info, w);
	if (c.failed || c.cancelled) {
		if (c.cancelled)
			zmp_err_set(err, ZMP_ECANCEL, "cancelled");
		else if (err)
			*err = c.err;
		goto fail;
	}
	if ((i = unidentifiable(w, nkeys)) >= 0) {
		zmp_err_set(err, ZMP_EINPUT, "--fit: %s does not change the model's response: "
		            "it cannot be fitted", keys[i]);
		goto fail;
	}
	r->iterations = (int)gsl_multifit_nlinear_niter(w);
	r->converged = status == GSL_SUCCESS;
	for (i = 0; i < nkeys; i++) {
		theta[i] = gsl_vector_get(gsl_multifit_nlinear_position(w), (size_t)i);
		r->value[i] = theta[i] * r->start[i];
	}
	fill_errors(r, w, r->start, (int)fdf.n);
	if (keep_curves(r, &c, theta) != 0) {
		zmp_err_set(err, ZMP_ECOMPUTE, "--fit: the model is not defined at the estimate");
		goto fail;
	}
	if (best) {
		*best = config_dup(base);
		for (i = 0; *best && i < nkeys; i++)
			if (design_set_si(*best, keys[i], r->value[i], err) != 0) {
				config_free(*best);
				*best = NULL;
				goto fail;
			}
	}
	gsl_vector_free(x0);
	gsl_multifit_nlinear_free(w);
	return r;
fail:
	gsl_vector_free(x0);
	if (w)
		gsl_multifit_nlinear_free(w);
	design_fit_free(r);
	return NULL;
}

/* The log's estimate on C's grid into T (arrays in *BUF, the caller's to
 * free): the valid points only. */
static int
log_target(const zmp_config *c, const char *log, zmp_frf *t, double **buf, zmp_err *err)
{
	design_ctl ana = { 0, 1, NULL, NULL, NULL, 0 };
	zmp_vehicle_result g;
	zmp_measured m;
	double *f;
	int i, n = 0, nf;

	if (design_evaluate(c, &ana, &g, err) != 0)
		return -1;
	nf = g.npoints;
	f = malloc((size_t)(nf > 0 ? nf : 1) * 4 * sizeof *f);
	if (f == NULL) {
		results_vehicle_free(&g);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	*buf = f;
	for (i = 0; i < nf; i++)
		f[i] = g.points[i].freq_hz;
	results_vehicle_free(&g);
	memset(&m, 0, sizeof m);
	if (measured_analyse(log, config_vehicle(c), config_test(c), f, nf, &m, err) != 0)
		return -1;
	for (i = 0; i < m.npoints && i < nf; i++)
		if (m.points[i].valid) {
			f[n] = m.points[i].freq_hz;
			f[nf + n] = m.points[i].re;
			f[2 * nf + n] = m.points[i].im;
			f[3 * nf + n] = m.points[i].coherence;
			n++;
		}
	measured_free(&m);
	*t = (zmp_frf){ n, f, f + nf, f + 2 * nf, f + 3 * nf };
	return 0;
}

zmp_fit *
design_fit_log(const zmp_config *c, const char *const *keys, int nkeys, const char *log,
               const design_ctl *ctl, zmp_config **best, zmp_err *err)
{
	double *buf = NULL;
	zmp_fit *r = NULL;
	zmp_frf t;

	if (best)
		*best = NULL;
	if (log_target(c, log, &t, &buf, err) == 0)
		r = design_fit(c, keys, nkeys, &t, ctl, best, err);
	free(buf);
	return r;
}
