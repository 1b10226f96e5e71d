/* The stand-in GMC 2500 (doc/physics.md §6) written out in C, so model tests do
 * not depend on the config parser. */
#ifndef ZMP_TEST_EXAMPLE_VEHICLE_H
#define ZMP_TEST_EXAMPLE_VEHICLE_H

#include <string.h>

#include "core/model/params.h"

static inline void
example_vehicle(zmp_vehicle *v, zmp_test *t)
{
	memset(v, 0, sizeof *v);
	strcpy(v->name, "gmc2500");
	v->mass = 2553;
	v->sprung_mass = 2050;
	v->cg_to_front_axle = 1.416;
	v->cg_to_rear_axle = 1.924;
	v->track_width = 1.70;
	v->cg_height = 0.747;
	v->roll_axis_height = 0.50;
	v->unsprung_cg_height = 0.387;
	v->roll_inertia = 1100;
	v->pitch_inertia = 4800;
	v->yaw_inertia = 6400;
	v->cornering_stiffness_front = 130000;
	v->cornering_stiffness_rear = 150000;
	v->roll_stiffness = 70450;
	v->roll_damping = 6440;
	zmp_vehicle_defaults(v);
	if (t)
		/* [test] defaults (doc/config.md §2), as the example file */
		zmp_test_defaults(t);
}

static inline void
example_rack(zmp_vehicle *v)
{
	zmp_payload *p = &v->payloads[v->npayloads++];
	memset(p, 0, sizeof *p);
	strcpy(p->name, "rack");
	p->mass = 784;
	p->x = -1.524;
	p->height = 1.6;
	p->roll_inertia = 163;
	p->yaw_inertia = 300;
}

#endif
