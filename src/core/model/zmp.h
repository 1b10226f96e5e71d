/* zmp.h - the lateral Zero-Moment Point, the paper's eq. 3 (doc/physics.md §3).
 *
 * Owns: nothing.  Pure functions of a body description and the model's
 * kinematics; thread-safe.  The formula is evaluated literally in SAE axes
 * (y right, z down) after mapping the ISO quantities the model produces, and
 * the result is returned in ISO (positive = left of the centreline).
 */
#ifndef ZMP_ZMP_H
#define ZMP_ZMP_H

#include "core/base/err.h"
#include "core/model/model.h"
#include "core/model/vehicle.h"

typedef struct zmp_body {
	double m, h, T;          /* whole-vehicle mass, CG height; track */
	double Ixx;              /* the (folded) config roll inertia */
	double Iyy, Izz;         /* whole vehicle */
	double Ixz, Iyz;         /* ISO products (I_xz changes sign in SAE) */
} zmp_body;

void zmp_body_from_derived(zmp_body *b, const zmp_derived *d);

/* y_zmp (ISO, m) from eq. 3.  Returns 0, or -1 when the denominator (the
 * normal load 2 m [g cos(theta) cos(phi_t) sec(phi_r - phi_t) - a_Gz - ...])
 * is at or through zero; then *y is left untouched. */
int zmp_eq3(const zmp_body *b, const zmp_kin *k, double *y);

/* Same, with the failure explained in ERR. */
int zmp_eq3_checked(const zmp_body *b, const zmp_kin *k, double *y, zmp_err *err);

/* Gradient of eq. 3 at rest on a flat road with respect to the zmp_kin
 * components ZMP_KIN_* (the small-angle form of doc/physics.md §3:
 * y = (I_xx pdot - I_xz rdot - m g h phi - m h a_Gy) / (m g)). */
void zmp_eq3_gradient(const zmp_body *b, double grad[ZMP_KIN_N]);

#endif
