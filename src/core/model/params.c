#include "core/model/params.h"

#include "core/base/units.h"

#include <string.h>

const char *const zmp_spacing_words[] = { "log", "linear", NULL };
const char *const zmp_propagation_words[] = { "exact", "integrate", NULL };
const char *const zmp_model_words[] = { "yawroll", "yawroll-mf", NULL };
const char *const zmp_manoeuvre_words[] = { "sis", "j-turn", "fishhook", "sine-dwell", "step",
                                            "profile", NULL };
const char *const zmp_excitation_words[] = { "sine", "chirp", NULL };
const char *const zmp_sweep_words[] = { "log", "linear", NULL };
const char *const zmp_estimator_words[] = { "ratio", "stft", "h1", NULL };

double
zmp_sweep_time_default(zmp_estimator e)
{
	/* doc/physics.md §14.4 */
	switch (e) {
	case ZMP_EST_STFT:
		return 240;   /* the shortest within 0.5 dB and 3 deg on both examples */
	case ZMP_EST_H1:
		return 60;    /* within 0.5 dB and 5 deg on both examples */
	case ZMP_EST_RATIO:
	default:
		return 20;
	}
}
const char *const zmp_ay_kind_words[] = { "kinematic", "accelerometer", NULL };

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
	t->model = ZMP_MODEL_YAWROLL;
	t->spin_sideslip = 30 * ZMP_DEG;
	t->steer_limit = 30 * ZMP_DEG;
	t->excitation = ZMP_EXC_SINE;
	t->sweep = ZMP_SWEEP_LOG;
	t->estimator = ZMP_EST_RATIO;
	t->sweep_time = zmp_sweep_time_default(t->estimator);
	/* no amplitude family; logs' a_y kinematic (doc/config.md §2, §7): set
	 * here too, for a record not cleared first */
	memset(&t->amplitudes, 0, sizeof t->amplitudes);
	t->measured.ay_kind = ZMP_AY_KINEMATIC;
}

void
zmp_tyre_defaults(zmp_tyre *y)
{
	/* doc/physics.md §8.1: a light-truck tyre on dry asphalt */
	y->friction = 0.85;
	y->friction_load_sensitivity = -0.1;
	y->shape_factor = 1.3;
	y->curvature_factor = -1.0;
	y->stiffness_peak_load = 2.0;
}

void
zmp_vehicle_defaults(zmp_vehicle *v)
{
	v->roll_stiffness_front_share = 0.5;
	v->steering_ratio = 17.0;
	zmp_tyre_defaults(&v->tyre);
}

void
zmp_manoeuvre_defaults(zmp_manoeuvres *m)
{
	/* doc/physics.md §16: NHTSA's slowly increasing steer, J-turn and
	 * fishhook, FMVSS 126's sine with dwell, ISO 7401's step */
	memset(m, 0, sizeof *m);
	m->sis.speed = 50 * 0.44704;
	m->sis.rate = 13.5 * ZMP_DEG;
	m->sis.lateral_acceleration = 0.3 * 9.80665;
	m->sis.max_time = 30;
	m->jturn.rate = 1000 * ZMP_DEG;
	m->jturn.scale = 8;
	m->jturn.hold = 4;
	m->fishhook.rate = 720 * ZMP_DEG;
	m->fishhook.scale = 6.5;
	m->fishhook.roll_rate = 1.5 * ZMP_DEG;
	m->fishhook.dwell = 0;
	m->fishhook.hold = 3;
	m->fishhook.return_time = 2;
	m->fishhook.max_dwell = 5;
	m->sine_dwell.frequency = 0.7;
	m->sine_dwell.scale = 1.5;
	m->sine_dwell.dwell = 0.5;
	m->sine_dwell.after = 3;
	m->sine_dwell.speed = 50 * 0.44704;
	m->step.rate = 500 * ZMP_DEG;
	m->step.amplitude = 1 * ZMP_DEG;
	m->step.hold = 4;
}
