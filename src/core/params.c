#include "core/params.h"

#include "core/units.h"

const char *const zmp_spacing_words[] = { "log", "linear", NULL };
const char *const zmp_propagation_words[] = { "exact", "integrate", NULL };

void
zmp_test_defaults(zmp_test *t)
{
	/* [test] defaults (doc/config.md §2): a 50 mph sine steer of 1 deg over
	 * 0.1-3 Hz. */
	t->speed = 22.35;
	t->steer_amplitude = 1.0 * ZMP_DEG;
	t->bank_angle = 0.0;
	t->f_min = 0.1;
	t->f_max = 3.0;
	t->points = 30;
	t->spacing = ZMP_SPACING_LOG;
	t->settle = 3;
	t->cycles = 4;
	t->tolerance = 1e-8;
	t->propagation = ZMP_PROP_EXACT;
}
