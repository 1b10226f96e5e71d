#include "core/model/zmp.h"

#include <math.h>

void
zmp_body_from_derived(zmp_body *b, const zmp_derived *d)
{
	b->m = d->m;
	b->h = d->h;
	b->T = d->T;
	b->Ixx = d->Ixx;
	b->Iyy = d->Iyy;
	b->Izz = d->Izz;
	b->Ixz = d->Ixz;
	b->Iyz = d->Iyz;
}

/* The normal load below this fraction of the static 2 m g counts as "at
 * zero": the ZMP would run off to infinity and means nothing there. */
#define DEN_MIN 1e-9

int
zmp_eq3(const zmp_body *b, const zmp_kin *k, double *y)
{
	const double g = ZMP_G;
	/* ISO -> SAE: y and z flip, so yaw, pitch, lateral and vertical
	 * quantities and I_xz change sign; roll quantities and I_yz keep it. */
	double phr = k->phi_r, pht = k->phi_t;
	double p = k->p, pd = k->pdot;
	double q = -k->q, th = -k->theta;
	double r = -k->r, rd = -k->rdot;
	double ay = -k->a_Gy, az = -k->a_Gz;
	double Ixz = -b->Ixz, Iyz = b->Iyz;
	double m = b->m, h = b->h;
	double dphi = phr - pht, sd, cd, tn, gc, sphr, cpt;
	double num, den;

	/* The FRA evaluates this hundreds of times a point: one sincos, and
	 * on a flat road, pitch-free, no more trigonometry (the same values:
	 * phi_r = dphi exactly there). */
	sincos(dphi, &sd, &cd);
	tn = sd / cd;
	gc = th == 0 ? g : g * cos(th);
	sphr = pht == 0 ? sd : sin(phr);
	cpt = pht == 0 ? 1 : cos(pht);

	num = m * b->T * fabs(tn) * (gc * sphr - ay)
	    + 2 * (-b->Ixx * pd + Ixz * p * q + Iyz * q * q + (b->Iyy - b->Izz) * q * r
	           - Iyz * r * r + Ixz * rd + m * gc * h * sphr - m * h * ay);
	den = 2 * m * (gc * cpt / cd - az - ay * tn);
	if (!(den > DEN_MIN * 2 * m * g) || !(cd != 0))
		return -1;
	*y = -num / den;
	return 0;
}

int
zmp_eq3_checked(const zmp_body *b, const zmp_kin *k, double *y, zmp_err *err)
{
	if (zmp_eq3(b, k, y) == 0)
		return 0;
	return zmp_err_set(err, ZMP_ECOMPUTE,
	    "the ZMP denominator (normal load) reached zero at roll %.4g deg, "
	    "a_Gy %.4g m/s^2: the vehicle has tipped over",
	    k->phi_r * 180 / M_PI, k->a_Gy);
}

void
zmp_eq3_gradient(const zmp_body *b, double grad[ZMP_KIN_N])
{
	const double g = ZMP_G;

	grad[ZMP_KIN_PHI] = -b->h;
	grad[ZMP_KIN_P] = 0;
	grad[ZMP_KIN_PDOT] = b->Ixx / (b->m * g);
	grad[ZMP_KIN_R] = 0;
	grad[ZMP_KIN_RDOT] = -b->Ixz / (b->m * g);
	grad[ZMP_KIN_AGY] = -b->h / g;
}
