#include "core/model/model.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const zmp_model_ops *const models[] = { &zmp_model_yawroll, &zmp_model_yawroll_mf };

const char *const zmp_wheel_names[ZMP_NWHEELS] = {
	"front-left", "front-right", "rear-left", "rear-right"
};

void
model_static_loads(const zmp_model *m, double fz0[ZMP_NWHEELS])
{
	const zmp_derived *d = &m->d;
	double w = d->m * ZMP_G * m->cos_phi_t;

	fz0[ZMP_WHEEL_FL] = fz0[ZMP_WHEEL_FR] = w * d->b / d->L / 2;
	fz0[ZMP_WHEEL_RL] = fz0[ZMP_WHEEL_RR] = w * d->a / d->L / 2;
}

/* doc/physics.md §9.1: each axle's moment balance.  The unsprung masses
 * sit on the unladen axles (payloads do not move them); a left turn
 * (a_y > 0, phi > 0) loads the right wheels. */
void
model_wheel_loads(const zmp_model *m, const double *x, const double *dxdt,
                  double fyf, double fyr, double Fz[ZMP_NWHEELS])
{
	const zmp_derived *d = &m->d;
	double fz0[ZMP_NWHEELS], L0 = d->a0 + d->b0, gs = ZMP_G * m->sin_phi_t;
	double muf = d->mu * d->b0 / L0, mur = d->mu * d->a0 / L0;
	double ay0 = dxdt[0] + m->U * x[1];
	double ayf = ay0 + d->a * dxdt[1], ayr = ay0 - d->b * dxdt[1];
	double susp = d->Kphi * x[2] + d->Cphi * x[3], arm = d->hu - d->hR;
	double dff = (d->sf * susp + fyf * d->hR + muf * (ayf + gs) * arm) / d->T;
	double dfr = ((1 - d->sf) * susp + fyr * d->hR + mur * (ayr + gs) * arm) / d->T;

	model_static_loads(m, fz0);
	Fz[ZMP_WHEEL_FR] = fz0[ZMP_WHEEL_FR] + dff;
	Fz[ZMP_WHEEL_FL] = fz0[ZMP_WHEEL_FL] - dff;
	Fz[ZMP_WHEEL_RR] = fz0[ZMP_WHEEL_RR] + dfr;
	Fz[ZMP_WHEEL_RL] = fz0[ZMP_WHEEL_RL] - dfr;
}

void
model_yawroll_kin(const zmp_model *m, const double *x, const double *dxdt,
                  double mshs_m, double fyf, double fyr, zmp_kin *kin)
{
	kin->phi_r = x[2] + m->phi_t;
	kin->phi_t = m->phi_t;
	kin->p = x[3];
	kin->pdot = dxdt[3];
	kin->q = 0;
	kin->theta = 0;
	kin->r = x[1];
	kin->rdot = dxdt[1];
	/* whole-vehicle CG: a_y0 less the sprung mass's share of roll */
	kin->a_Gy = dxdt[0] + m->U * x[1] - mshs_m * dxdt[3];
	kin->a_Gz = 0;
	model_wheel_loads(m, x, dxdt, fyf, fyr, kin->Fz);
}

double
model_y_cop(const zmp_model *m, const zmp_kin *kin)
{
	double l = 0, r = 0;
	int i;

	for (i = 0; i < ZMP_NWHEELS; i++) {
		double f = kin->Fz[i];
		if (m->ops->clamp_loads && f < 0)
			f = 0;
		if (i == ZMP_WHEEL_FL || i == ZMP_WHEEL_RL)
			l += f;
		else
			r += f;
	}
	return l + r > 0 ? m->d.T / 2 * (l - r) / (l + r) : 0;
}

/* y_cop at (X, DELTA) through the model's own rhs; 0 or -1. */
static int
cop_at(const zmp_model *m, const double *x, double delta, double *y)
{
	double dx[ZMP_MAX_STATE];
	zmp_kin kin;

	if (m->ops->rhs(m, x, delta, dx, &kin, NULL) != 0)
		return -1;
	*y = model_y_cop(m, &kin);
	return 0;
}

/* d y_cop / d x_j (J = N: d delta) by central differences with one
 * Richardson step (error O(h^4)); H is the step for that variable. */
static int
cop_slope(const zmp_model *m, int j, double h, double *out)
{
	double x[ZMP_MAX_STATE], d0 = m->delta_trim, D[2];
	int k;

	for (k = 0; k < 2; k++, h /= 2) {
		double yp, ym;
		memcpy(x, m->x_trim, sizeof x);
		if (j < m->n)
			x[j] += h;
		if (cop_at(m, x, j < m->n ? d0 : d0 + h, &yp) != 0)
			return -1;
		memcpy(x, m->x_trim, sizeof x);
		if (j < m->n)
			x[j] -= h;
		if (cop_at(m, x, j < m->n ? d0 : d0 - h, &ym) != 0)
			return -1;
		D[k] = (yp - ym) / (2 * h);
	}
	*out = (4 * D[1] - D[0]) / 3;
	return 0;
}

/* A small step for state J (and for the steer, J = n): a change of about
 * 1e-4 rad in slip or roll, where every model is still nearly linear. */
double
model_fd_step(const zmp_model *m, int j)
{
	double lmax = m->d.a > m->d.b ? m->d.a : m->d.b;

	switch (j) {
	case 0: return 1e-4 * m->U;          /* v */
	case 1: return 1e-4 * m->U / lmax;   /* r */
	default: return 1e-4;                /* phi, p, delta */
	}
}

static int
cop_linearise(zmp_model *m, zmp_err *err)
{
	int j;

	if (cop_at(m, m->x_trim, m->delta_trim, &m->cop0) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "trim: the wheel loads cannot be evaluated");
	for (j = 0; j <= m->n; j++)
		if (cop_slope(m, j, model_fd_step(m, j), j < m->n ? &m->Cx[j] : &m->Cu) != 0)
			return zmp_err_set(err, ZMP_EINPUT,
			                   "trim: the wheel loads cannot be linearised");
	return 0;
}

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
	m->sin_phi_t = sin(m->phi_t);
	m->cos_phi_t = cos(m->phi_t);
	if (!(m->U > 0))
		return zmp_err_key(err, ZMP_EINPUT, "speed", "must be > 0");
	if (ops->init(m, err) != 0)
		return -1;
	return cop_linearise(m, err);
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
