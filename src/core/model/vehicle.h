/* vehicle.h - payload folding and derived quantities (doc/physics.md §2, §5).
 *
 * Owns: nothing; zmp_derived is a value type.  This is the one place where
 * payloads are folded into the vehicle; the model, the ZMP formula and every
 * front end read the folded values from here.
 */
#ifndef ZMP_VEHICLE_H
#define ZMP_VEHICLE_H

#include "core/base/err.h"
#include "core/model/params.h"

#define ZMP_G 9.80665   /* m/s^2 */

typedef struct zmp_derived {
	double m, ms, mu;     /* total, sprung, unsprung mass (kg), folded */
	double a, b, L;       /* CG to front / rear axle, wheelbase (m), folded */
	double T;             /* track (m) */
	double h;             /* whole-vehicle CG height (m), folded */
	double hR, hu;        /* roll-axis and unsprung CG heights (m) */
	double zs;            /* sprung CG height above ground (m) */
	double hs;            /* sprung CG above the roll axis (m) */
	double Ixx;           /* sprung roll inertia about its own CG, folded */
	double IxxR;          /* about the roll axis: Ixx + ms hs^2 */
	double Iyy, Izz;      /* whole vehicle, folded */
	double Ixz, Iyz;      /* products (ISO), folded */
	double Cf, Cr;        /* axle cornering stiffnesses (N/rad) */
	double Kphi, Cphi;    /* roll stiffness and damping */
	double ssf;           /* T / (2 h) */
	/* For the wheel loads (doc/physics.md §9): the vehicle without
	 * payloads - its mass and axle distances set the tyres' nominal loads
	 * and the axles' unsprung masses, which payloads do not move. */
	double m0, mu0, a0, b0;
	double sf;            /* front axle's share of K_phi and C_phi */
	/* per axle (front, rear): ISO inclination per roll angle, static
	 * camber (rad, top outward), doc/physics.md §18.2 */
	double camber_gain[2], static_camber[2];
	zmp_tyre tyre;
} zmp_derived;

/* Fold V's payloads and derive.  Fails (ZMP_EINPUT, message naming the keys)
 * when the result is non-physical: h_s <= 0, a' or b' <= 0, ... */
int vehicle_derive(const zmp_vehicle *v, zmp_derived *d, zmp_err *err);

#endif
