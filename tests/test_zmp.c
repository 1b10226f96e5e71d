/* eq. 3 (doc/physics.md §3) against hand-derived closed forms.  Each case
 * keeps only a few terms of the paper's formula alive, so the expected
 * value can be written down from the formula in SAE axes with the ISO ->
 * SAE mapping done by hand: r, rdot, q, theta, a_Gy, a_Gz and I_xz flip
 * sign; phi, p, pdot and I_yz keep it; y(ISO) = -y(SAE). */
#include "check.h"
#include "core/model/zmp.h"

static const double g = 9.80665;

static zmp_body
body(void)
{
	zmp_body b = { 2553, 0.747, 1.70, 1100, 4800, 6400, 150, 40 };
	return b;
}

int
main(void)
{
	zmp_body b = body();
	zmp_kin k;
	zmp_err err;
	double y = 0, want;
	double grad[ZMP_KIN_N];

	/* At rest on a flat road the ZMP is on the centreline. */
	memset(&k, 0, sizeof k);
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	CHECK_NEAR(y, 0, 0, 1e-15);

	/* Static on a bank with no suspension roll: y = -h tan(phi_t)
	 * (the ZMP moves downhill, to the right). */
	memset(&k, 0, sizeof k);
	k.phi_t = k.phi_r = 0.1;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	CHECK_NEAR(y, -b.h * tan(0.1), 1e-14, 0);

	/* Static with suspension roll phi = 0.05 on a bank of 0.1:
	 * num = m T |tan .05| g sin .15 + 2 m g h sin .15,
	 * den = 2 m g cos .1 / cos .05. */
	memset(&k, 0, sizeof k);
	k.phi_t = 0.1;
	k.phi_r = 0.15;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	want = -(b.m * b.T * tan(0.05) * g * sin(0.15) + 2 * b.m * g * b.h * sin(0.15))
	       / (2 * b.m * g * cos(0.1) / cos(0.05));
	CHECK_NEAR(y, want, 1e-14, 0);

	/* Pitch and yaw rates only, flat road:
	 * y = -[I_yz q^2 + (I_yy - I_zz) q r - I_yz r^2] / (m g)  (q_S r_S = q r). */
	memset(&k, 0, sizeof k);
	k.q = 0.2;
	k.r = 0.3;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	want = -(b.Iyz * 0.04 + (b.Iyy - b.Izz) * 0.06 - b.Iyz * 0.09) / (b.m * g);
	CHECK_NEAR(y, want, 1e-14, 0);

	/* Products of inertia: p q and rdot terms and I_yz q^2,
	 * y = -[I_xz (p q + rdot) + I_yz q^2]/(m g). */
	memset(&k, 0, sizeof k);
	k.p = 0.5;
	k.q = 0.2;
	k.rdot = 0.7;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	want = -(b.Ixz * (0.5 * 0.2 + 0.7) + b.Iyz * 0.04) / (b.m * g);
	CHECK_NEAR(y, want, 1e-14, 0);

	/* Pitch angle and vertical acceleration enter numerator and
	 * denominator: theta_S = -0.05, a_Gz,S = -0.3. */
	memset(&k, 0, sizeof k);
	k.phi_r = 0.1;
	k.theta = 0.05;
	k.a_Gz = 0.3;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	want = -(b.m * b.T * tan(0.1) * g * cos(0.05) * sin(0.1)
	         + 2 * b.m * g * cos(0.05) * b.h * sin(0.1))
	       / (2 * b.m * (g * cos(0.05) / cos(0.1) + 0.3));
	CHECK_NEAR(y, want, 1e-14, 0);

	/* Everything at once against a literal transcription of eq. 3 with
	 * the SAE inputs written out by hand. */
	memset(&k, 0, sizeof k);
	k.phi_t = 0.03; k.phi_r = 0.03 + 0.06;
	k.p = 0.2; k.pdot = -0.8; k.q = 0.05; k.theta = 0.02;
	k.r = 0.25; k.rdot = 0.4; k.a_Gy = 3.0; k.a_Gz = 0.1;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	{
		double phr = 0.09, pht = 0.03, p = 0.2, pd = -0.8;
		double q = -0.05, th = -0.02, r = -0.25, rd = -0.4, ay = -3.0, az = -0.1;
		double Ixz = -150, Iyz = 40;
		double num = b.m * b.T * fabs(tan(phr - pht)) * (g * cos(th) * sin(phr) - ay)
		    + 2 * (-b.Ixx * pd + Ixz * p * q + Iyz * q * q + (b.Iyy - b.Izz) * q * r
		           - Iyz * r * r + Ixz * rd + b.m * g * b.h * cos(th) * sin(phr)
		           - b.m * b.h * ay);
		double den = 2 * b.m * (g * cos(th) * cos(pht) / cos(phr - pht) - az
		                        - ay * tan(phr - pht));
		CHECK_NEAR(y, -num / den, 1e-14, 0);
	}

	/* Small angles, flat road: eq. 3 reduces to
	 * y = (I_xx pdot - I_xz rdot - m g h phi - m h a_Gy) / (m g),
	 * with an error of second order in the amplitude. */
	{
		double eps = 1e-6;
		memset(&k, 0, sizeof k);
		k.phi_r = 0.7 * eps;
		k.pdot = 2.0 * eps;
		k.rdot = -1.5 * eps;
		k.a_Gy = 3.0 * eps;
		k.p = 0.4 * eps;
		k.r = 0.2 * eps;
		CHECK(zmp_eq3(&b, &k, &y) == 0);
		want = (b.Ixx * k.pdot - b.Ixz * k.rdot - b.m * g * b.h * k.phi_r
		        - b.m * b.h * k.a_Gy) / (b.m * g);
		CHECK_NEAR(y, want, 1e-5, 0);
		zmp_eq3_gradient(&b, grad);
		CHECK_NEAR(grad[ZMP_KIN_PHI], -b.h, 1e-15, 0);
		CHECK_NEAR(grad[ZMP_KIN_PDOT], b.Ixx / (b.m * g), 1e-15, 0);
		CHECK_NEAR(grad[ZMP_KIN_RDOT], -b.Ixz / (b.m * g), 1e-15, 0);
		CHECK_NEAR(grad[ZMP_KIN_AGY], -b.h / g, 1e-15, 0);
		CHECK(grad[ZMP_KIN_P] == 0 && grad[ZMP_KIN_R] == 0);
	}

	/* A quasi-static left turn (a_Gy > 0, body rolled right phi > 0)
	 * moves the ZMP to the right: y < 0. */
	memset(&k, 0, sizeof k);
	k.a_Gy = 3;
	k.phi_r = 0.05;
	CHECK(zmp_eq3(&b, &k, &y) == 0);
	CHECK(y < 0);

	/* A denominator at or through zero is an error, never a NaN:
	 * lateral acceleration so large at a large roll that the normal load
	 * vanishes: g / cos(phi) - a_Gy,S tan(phi) <= 0 once
	 * a_Gy,S >= g / (sin(phi) cos(phi)). */
	memset(&k, 0, sizeof k);
	k.phi_r = 0.5;
	k.a_Gy = -(g / (sin(0.5) * cos(0.5)) + 1);
	y = 12345;
	CHECK(zmp_eq3(&b, &k, &y) != 0);
	CHECK(y == 12345);
	CHECK(zmp_eq3_checked(&b, &k, &y, &err) != 0);
	CHECK_STR_CONTAINS(err.msg, "denominator");
	CHECK(err.cls == ZMP_ECOMPUTE);

	return check_done("test_zmp");
}
