/* tyrecurve.c - tyre curves over slip (doc/physics.md §18.4). */
#include "core/model/tyrecurve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/model/tir.h"
#include "core/base/units.h"
#include "core/model/vehicle.h"

/* The built-in tyre of doc/physics.md §8.1, one wheel of axle AX at the
 * model's slip ALPHA: the formula as written (the model evaluates it
 * through its table, yawroll_mf.c). */
static double
builtin_fy(const zmp_vehicle *v, int ax, double alpha, double fz)
{
	const zmp_tyre *y = &v->tyre;
	double L0 = v->cg_to_front_axle + v->cg_to_rear_axle;
	double fzn = v->mass * ZMP_G * (ax == 0 ? v->cg_to_rear_axle : v->cg_to_front_axle)
	             / (2 * L0);
	double Cax = ax == 0 ? v->cornering_stiffness_front : v->cornering_stiffness_rear;
	double rho = fz / fzn, k2 = y->stiffness_peak_load, C = y->shape_factor;
	double ky = Cax / 2 * sin(2 * atan(rho / k2)) / sin(2 * atan(1 / k2));
	double mu = y->friction * (1 + y->friction_load_sensitivity * (rho - 1));
	double D = mu * fz, B, x;

	if (!(fz > 0) || !(D > 0))
		return 0;
	B = ky / (C * D);
	x = B * alpha;
	return D * sin(C * atan(x - y->curvature_factor * (x - atan(x))));
}

double
tyre_force_w(const zmp_vehicle *v, int axle, double alpha, double fz, double gamma)
{
	const zmp_tir *t = &v->tyre.tir[axle];
	double p;

	if (!t->loaded)   /* ISO-W slip is the model's with its sign turned */
		return builtin_fy(v, axle, -alpha, fz);
	p = v->tyre.inflation_pressure > 0 ? v->tyre.inflation_pressure : t->inflpres;
	return tir_fy0(t, alpha, fz, gamma, p, NULL);
}

double
tyre_static_load(const zmp_vehicle *v, int axle)
{
	zmp_derived d;

	if (vehicle_derive(v, &d, NULL) != 0)
		return 0;
	return d.m * ZMP_G * (axle == 0 ? d.b : d.a) / (2 * d.L);
}

int
tyre_curves(const zmp_vehicle *v, const double *fz, int nfz, const double *cam, int ncam,
            zmp_tyre_curves *out, zmp_err *err)
{
	static const double zero = 0, scale[3] = { 0.5, 1, 1.5 };
	int ax, i, j, k, n = 0;

	out->n = 0;
	out->c = NULL;
	if (fz == NULL)
		nfz = 3;
	if (cam == NULL) {
		cam = &zero;
		ncam = 1;
	}
	out->c = calloc((size_t)(2 * nfz * ncam), sizeof *out->c);
	if (out->c == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (ax = 0; ax < 2; ax++) {
		double fs = tyre_static_load(v, ax);
		if (fz == NULL && !(fs > 0)) {
			tyre_curves_free(out);
			return zmp_err_set(err, ZMP_EINPUT, "the vehicle has no static wheel load");
		}
		for (i = 0; i < nfz; i++)
			for (j = 0; j < ncam; j++) {
				zmp_tyre_curve *c = &out->c[n++];
				c->axle = ax;
				c->file = v->tyre.tir[ax].loaded ? v->tyre.file[ax] : NULL;
				c->fz = fz != NULL ? fz[i] : scale[i] * fs;
				c->camber = cam[j];
				for (k = 0; k < ZMP_TC_NPTS; k++) {
					double s = (-ZMP_TC_SLIP_MAX_DEG + k * ZMP_TC_STEP_DEG) * ZMP_DEG;
					c->slip[k] = s;
					c->fy[k] = tyre_force_w(v, ax, s, c->fz, c->camber);
				}
			}
	}
	out->n = n;
	return 0;
}

void
tyre_curves_free(zmp_tyre_curves *tc)
{
	free(tc->c);
	tc->c = NULL;
	tc->n = 0;
}

void
tyre_axle_stats(const zmp_vehicle *v, int axle, double *stiffness, double *peak_mu)
{
	double fz = tyre_static_load(v, axle), h = 1e-6, best = 0;
	int k;

	*stiffness = (tyre_force_w(v, axle, -h, fz, 0) - tyre_force_w(v, axle, h, fz, 0)) / (2 * h);
	for (k = 0; k < ZMP_TC_NPTS; k++) {
		double s = (-ZMP_TC_SLIP_MAX_DEG + k * ZMP_TC_STEP_DEG) * ZMP_DEG;
		double f = fabs(tyre_force_w(v, axle, s, fz, 0));
		if (f > best)
			best = f;
	}
	*peak_mu = fz > 0 ? best / fz : 0;
}
