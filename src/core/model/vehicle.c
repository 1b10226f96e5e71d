#include "core/model/vehicle.h"

#include <math.h>
#include <stdio.h>

/* The laden CG is not between the axles: blame the payload that moves it
 * most (the largest |mass x|), so the message leads to a key; without
 * payloads (validation keeps the unladen CG between the axles) "payload x". */
static int
off_axles(const zmp_vehicle *v, const zmp_derived *d, zmp_err *err)
{
	char key[ZMP_NAME_MAX + 16];
	int k, worst = 0;

	for (k = 1; k < v->npayloads; k++)
		if (fabs(v->payloads[k].mass * v->payloads[k].x)
		    > fabs(v->payloads[worst].mass * v->payloads[worst].x))
			worst = k;
	if (v->npayloads > 0)
		snprintf(key, sizeof key, "payload.%s.x", v->payloads[worst].name);
	else
		snprintf(key, sizeof key, "payload x");
	return zmp_err_key(err, ZMP_EINPUT, key, "the laden CG must lie between the axles "
	                   "(a' = %.4g m, b' = %.4g m)", d->a, d->b);
}

int
vehicle_derive(const zmp_vehicle *v, zmp_derived *d, zmp_err *err)
{
	double m = v->mass, ms = v->sprung_mass, h = v->cg_height;
	double mu = m - ms;
	double zs, ML = 0, Mx = 0, Mz = 0, mp, msp, s, hp, xsp, zsp;
	int k;

	if (!(ms > 0))
		return zmp_err_key(err, ZMP_EINPUT, "sprung_mass", "must be > 0");
	/* Sprung CG from the whole-vehicle CG and the unsprung CG
	 * (doc/physics.md §2). */
	zs = (m * h - mu * v->unsprung_cg_height) / ms;

	for (k = 0; k < v->npayloads; k++) {
		ML += v->payloads[k].mass;
		Mx += v->payloads[k].mass * v->payloads[k].x;
		Mz += v->payloads[k].mass * v->payloads[k].height;
	}
	mp = m + ML;
	msp = ms + ML;
	s = Mx / mp;            /* whole-vehicle CG shift forward */
	hp = (m * h + Mz) / mp;
	xsp = Mx / msp;         /* sprung CG, from the unladen CG */
	zsp = (ms * zs + Mz) / msp;

	d->m = mp;
	d->ms = msp;
	d->mu = mp - msp;
	d->a = v->cg_to_front_axle - s;
	d->b = v->cg_to_rear_axle + s;
	d->L = d->a + d->b;
	d->T = v->track_width;
	d->h = hp;
	d->hR = v->roll_axis_height;
	d->hu = v->unsprung_cg_height;
	d->zs = zsp;
	d->hs = zsp - d->hR;

	/* Parallel-axis sums, every term about the new CGs
	 * (doc/physics.md §5). */
	d->Ixx = v->roll_inertia + ms * (zsp - zs) * (zsp - zs);
	d->Ixz = v->product_inertia_xz + ms * (0 - xsp) * (zs - zsp);
	d->Iyy = v->pitch_inertia + m * (s * s + (hp - h) * (hp - h));
	d->Izz = v->yaw_inertia + m * s * s;
	for (k = 0; k < v->npayloads; k++) {
		const zmp_payload *p = &v->payloads[k];
		double dz = p->height - zsp;
		d->Ixx += p->mass * dz * dz + p->roll_inertia;
		d->Ixz += p->mass * (p->x - xsp) * dz;
		d->Iyy += p->mass * ((p->x - s) * (p->x - s)
		                     + (p->height - hp) * (p->height - hp))
		          + p->pitch_inertia;
		d->Izz += p->mass * (p->x - s) * (p->x - s) + p->yaw_inertia;
	}
	d->Iyz = v->product_inertia_yz;
	d->IxxR = d->Ixx + d->ms * d->hs * d->hs;
	d->Cf = v->cornering_stiffness_front;
	d->Cr = v->cornering_stiffness_rear;
	d->Kphi = v->roll_stiffness;
	d->Cphi = v->roll_damping;
	d->ssf = d->T / (2 * d->h);
	d->m0 = m;
	d->mu0 = mu;
	d->a0 = v->cg_to_front_axle;
	d->b0 = v->cg_to_rear_axle;
	d->sf = v->roll_stiffness_front_share;
	d->tyre = v->tyre;
	d->camber_gain[0] = v->camber_gain_front;
	d->camber_gain[1] = v->camber_gain_rear;
	d->static_camber[0] = v->static_camber_front;
	d->static_camber[1] = v->static_camber_rear;

	if (!(d->hs > 0))
		return zmp_err_key(err, ZMP_EINPUT, "cg_height",
		    "the sprung CG (%.4g m above ground) must lie above "
		    "roll_axis_height (%.4g m): h_s = %.4g m <= 0",
		    d->zs, d->hR, d->hs);
	if (!(d->a > 0) || !(d->b > 0))
		return off_axles(v, d, err);
	if (!(d->h > 0))
		return zmp_err_key(err, ZMP_EINPUT, "cg_height", "the laden CG height must be > 0");
	if (!(d->Ixx > 0))
		return zmp_err_key(err, ZMP_EINPUT, "roll_inertia", "must be > 0");
	if (!(d->Izz > 0))
		return zmp_err_key(err, ZMP_EINPUT, "yaw_inertia", "must be > 0");
	return 0;
}
