/* Payload folding (doc/physics.md §5) against hand computation.  The
 * expected values were worked out in exact rational arithmetic from the
 * folding formulas with the small round numbers below, so they are written
 * as fractions. */
#include "check.h"
#include "core/model/vehicle.h"

static void
base_vehicle(zmp_vehicle *v)
{
	memset(v, 0, sizeof *v);
	v->mass = 1000;
	v->sprung_mass = 800;
	v->cg_to_front_axle = 1.2;
	v->cg_to_rear_axle = 1.4;
	v->track_width = 1.6;
	v->cg_height = 0.5;
	v->roll_axis_height = 0.3;
	v->unsprung_cg_height = 0.3;
	v->roll_inertia = 300;
	v->pitch_inertia = 1500;
	v->yaw_inertia = 1600;
	v->product_inertia_xz = 20;
	v->product_inertia_yz = 5;
	v->cornering_stiffness_front = 60000;
	v->cornering_stiffness_rear = 70000;
	v->roll_stiffness = 40000;
	v->roll_damping = 3000;
}

static void
add_payload(zmp_vehicle *v, double m, double x, double z, double ixx, double iyy, double izz)
{
	zmp_payload *p = &v->payloads[v->npayloads++];
	snprintf(p->name, sizeof p->name, "p%d", v->npayloads);
	p->mass = m;
	p->x = x;
	p->height = z;
	p->roll_inertia = ixx;
	p->pitch_inertia = iyy;
	p->yaw_inertia = izz;
}

int
main(void)
{
	zmp_vehicle v;
	zmp_derived d;
	zmp_err err;
	const double r = 1e-13;

	/* No payload: zs = (m h - m_u h_u)/m_s = (500 - 60)/800 = 0.55 */
	base_vehicle(&v);
	CHECK(vehicle_derive(&v, &d, &err) == 0);
	CHECK_NEAR(d.zs, 0.55, r, 0);
	CHECK_NEAR(d.hs, 0.25, r, 0);
	CHECK_NEAR(d.IxxR, 300 + 800 * 0.25 * 0.25, r, 0);
	CHECK_NEAR(d.Ixx, 300, r, 0);
	CHECK_NEAR(d.Ixz, 20, r, 0);
	CHECK_NEAR(d.Iyz, 5, r, 0);
	CHECK_NEAR(d.ssf, 1.6, r, 0);
	CHECK_NEAR(d.mu, 200, r, 0);

	/* One payload: 200 kg at x = -1 m, z = 1.5 m, own inertias 10/20/30. */
	add_payload(&v, 200, -1, 1.5, 10, 20, 30);
	CHECK(vehicle_derive(&v, &d, &err) == 0);
	CHECK_NEAR(d.m, 1200, r, 0);
	CHECK_NEAR(d.ms, 1000, r, 0);
	CHECK_NEAR(d.h, 2.0 / 3, r, 0);          /* (500 + 300)/1200 */
	CHECK_NEAR(d.a, 1.2 + 1.0 / 6, r, 0);    /* s = -200/1200 */
	CHECK_NEAR(d.b, 1.4 - 1.0 / 6, r, 0);
	CHECK_NEAR(d.zs, 0.74, r, 0);            /* (440 + 300)/1000 */
	CHECK_NEAR(d.hs, 0.44, r, 0);
	CHECK_NEAR(d.Ixx, 454.4, r, 0);          /* 300 + 28.88 + 115.52 + 10 */
	CHECK_NEAR(d.Ixz, -132, r, 0);           /* 20 - 30.4 - 121.6 */
	CHECK_NEAR(d.Iyy, 1520 + 3000.0 / 9, r, 0);
	CHECK_NEAR(d.Izz, 1630 + 6000.0 / 36, r, 0);
	CHECK_NEAR(d.IxxR, 648, r, 0);           /* 454.4 + 1000 * 0.44^2 */
	CHECK_NEAR(d.ssf, 1.2, r, 0);

	/* Two payloads: add 100 kg at x = 0.5 m, z = 1 m. */
	add_payload(&v, 100, 0.5, 1.0, 0, 0, 0);
	CHECK(vehicle_derive(&v, &d, &err) == 0);
	CHECK_NEAR(d.m, 1300, r, 0);
	CHECK_NEAR(d.ms, 1100, r, 0);
	CHECK_NEAR(d.h, 9.0 / 13, r, 0);
	CHECK_NEAR(d.zs, 42.0 / 55, r, 0);
	CHECK_NEAR(d.a, 171.0 / 130, r, 0);
	CHECK_NEAR(d.b, 167.0 / 130, r, 0);
	CHECK_NEAR(d.hs, 51.0 / 110, r, 0);
	CHECK_NEAR(d.Ixx, 5066.0 / 11, r, 0);
	CHECK_NEAR(d.Ixz, -1270.0 / 11, r, 0);
	CHECK_NEAR(d.Iyy, 24760.0 / 13, r, 0);
	CHECK_NEAR(d.Izz, 23890.0 / 13, r, 0);
	CHECK_NEAR(d.IxxR, 697, r, 0);
	CHECK_NEAR(d.Iyz, 5, r, 0);              /* payloads on the centreline */

	/* Non-physical: the sprung CG below the roll axis. */
	base_vehicle(&v);
	v.roll_axis_height = 0.6;
	CHECK(vehicle_derive(&v, &d, &err) != 0);
	CHECK_STR_CONTAINS(err.msg, "h_s");
	CHECK(err.cls == ZMP_EINPUT);

	/* A payload so far aft that the CG leaves the wheelbase. */
	base_vehicle(&v);
	add_payload(&v, 5000, -3, 1, 0, 0, 0);
	CHECK(vehicle_derive(&v, &d, &err) != 0);
	CHECK_STR_CONTAINS(err.msg, "between the axles");

	return check_done("test_vehicle");
}
