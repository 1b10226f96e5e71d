#include "core/model.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const zmp_model_ops *const models[] = { &zmp_model_yawroll };

const zmp_model_ops *
model_find(const char *name)
{
	size_t i;

	for (i = 0; i < sizeof models / sizeof models[0]; i++)
		if (strcmp(models[i]->name, name) == 0)
			return models[i];
	return NULL;
}

int
model_init(zmp_model *m, const zmp_model_ops *ops, const zmp_derived *d,
           const zmp_test *t, zmp_err *err)
{
	memset(m, 0, sizeof *m);
	m->ops = ops;
	m->d = *d;
	m->U = t->speed;
	m->phi_t = t->bank_angle;
	if (!(m->U > 0))
		return zmp_err_set(err, ZMP_EINPUT, "speed: must be > 0");
	return ops->init(m, err);
}

struct eig_entry { double re, im, share; };

static int
eig_cmp(const void *pa, const void *pb)
{
	const struct eig_entry *a = pa, *b = pb;

	if (a->re != b->re)
		return a->re > b->re ? -1 : 1;
	if (a->im != b->im)
		return a->im > b->im ? -1 : 1;
	return 0;
}

int
model_eigen(const zmp_model *m, double *re, double *im, double *phi_share,
            zmp_err *err)
{
	int n = m->n, i, j, sgn, status;
	struct eig_entry e[ZMP_MAX_STATE];
	gsl_matrix *Mm = gsl_matrix_alloc(n, n), *Am = gsl_matrix_alloc(n, n);
	gsl_matrix *J = gsl_matrix_alloc(n, n);
	gsl_matrix_complex *evec = gsl_matrix_complex_alloc(n, n);
	gsl_vector_complex *eval = gsl_vector_complex_alloc(n);
	gsl_permutation *perm = gsl_permutation_alloc(n);
	gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(n);

	status = (Mm && Am && J && evec && eval && perm && w) ? 0 : GSL_ENOMEM;
	if (status == 0) {
		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++) {
				gsl_matrix_set(Mm, i, j, m->M[i * ZMP_MAX_STATE + j]);
				gsl_matrix_set(Am, i, j, m->A[i * ZMP_MAX_STATE + j]);
			}
		/* J = M^-1 A, solved column by column */
		status = gsl_linalg_LU_decomp(Mm, perm, &sgn);
		for (j = 0; status == 0 && j < n; j++) {
			gsl_vector_view col = gsl_matrix_column(Am, j);
			gsl_vector_view out = gsl_matrix_column(J, j);
			status = gsl_linalg_LU_solve(Mm, perm, &col.vector, &out.vector);
		}
	}
	if (status == 0)
		status = gsl_eigen_nonsymmv(J, eval, evec, w);
	if (status == 0) {
		for (i = 0; i < n; i++) {
			gsl_complex l = gsl_vector_complex_get(eval, i);
			double nrm = 0, ph;
			for (j = 0; j < n; j++) {
				gsl_complex c = gsl_matrix_complex_get(evec, j, i);
				nrm += GSL_REAL(c) * GSL_REAL(c) + GSL_IMAG(c) * GSL_IMAG(c);
			}
			{
				gsl_complex c = gsl_matrix_complex_get(evec, m->phi_index, i);
				ph = sqrt(GSL_REAL(c) * GSL_REAL(c) + GSL_IMAG(c) * GSL_IMAG(c));
			}
			e[i].re = GSL_REAL(l);
			e[i].im = GSL_IMAG(l);
			e[i].share = nrm > 0 ? ph / sqrt(nrm) : 0;
		}
		qsort(e, n, sizeof e[0], eig_cmp);
		for (i = 0; i < n; i++) {
			re[i] = e[i].re;
			im[i] = e[i].im;
			if (phi_share)
				phi_share[i] = e[i].share;
		}
	}
	gsl_eigen_nonsymmv_free(w);
	gsl_permutation_free(perm);
	gsl_vector_complex_free(eval);
	gsl_matrix_complex_free(evec);
	gsl_matrix_free(J);
	gsl_matrix_free(Am);
	gsl_matrix_free(Mm);
	if (status != 0)
		return zmp_err_set(err, ZMP_ECOMPUTE, "eigenvalues: %s",
		                   gsl_strerror(status));
	return n;
}
