/* manoeuvre.h - steer manoeuvres in the time domain (doc/physics.md §16):
 * NHTSA's slowly increasing steer (sis), J-turn and fishhook, FMVSS 126's
 * sine with dwell, ISO 7401's step; the NHTSA tip-up sequence.
 *
 * A manoeuvre is one simulation from the trim of either model, the steer a
 * closed form per segment (ramps, holds, sine pieces) above the trim steer,
 * integrated with GSL's rkck segment by segment (no step straddles a
 * kink), every step at most one sample interval long.  Events (the 0.3 g of
 * sis, the fishhook's roll-rate dwell end, each lift criterion) are located
 * by bisection on the integrator's own step from the last step start, to
 * 1e-6 s, not on the samples.
 *
 * Owns: a zmp_manoeuvre_result owns its history arrays
 * (manoeuvre_result_free); a zmp_manoeuvre_set owns its two results
 * (manoeuvre_set_free frees the arrays and the set itself: zmp_results
 * holds it by one pointer and results_free() calls it).  Nothing here
 * keeps state between calls; calls are thread-safe.
 */
#ifndef ZMP_MANOEUVRE_H
#define ZMP_MANOEUVRE_H

#include <stdatomic.h>

#include "core/base/err.h"
#include "core/model/params.h"
#include "core/analysis/results.h"
#include "core/analysis/standards.h"

/* The history's sampling rate (doc/output.md §7). */
#define ZMP_MAN_SAMPLE_HZ 100
/* NHTSA's entry speeds for the tip-up sequence, mph. */
#define ZMP_TIPUP_NRUNS 5
extern const double zmp_tipup_speeds_mph[ZMP_TIPUP_NRUNS];

/* The recorded channels, in this order, SI (rad, rad/s, m/s^2, N). */
enum {
	ZMP_MH_STEER,      /* road-wheel steer, absolute (trim included), rad */
	ZMP_MH_YZMP,       /* eq. 3, ISO (left positive), m */
	ZMP_MH_YCOP,       /* centre of pressure of the wheel loads, m */
	ZMP_MH_LTR,        /* -2 y_cop / T */
	ZMP_MH_ROLL,       /* suspension roll, relative to the road, rad */
	ZMP_MH_ROLL_RATE,  /* rad/s */
	ZMP_MH_YAW_RATE,   /* rad/s */
	ZMP_MH_AY,         /* a_Gy, m/s^2 */
	ZMP_MH_FZ,         /* four wheel loads from here, ZMP_WHEEL_* order, N */
	ZMP_MH_N = ZMP_MH_FZ + ZMP_NWHEELS,   /* the channels the history shows */
	/* kept for the standards' numbers (core/analysis/standards.h), not shown */
	ZMP_MH_V = ZMP_MH_N, /* lateral velocity state v (yawing frame), m/s */
	ZMP_MH_NALL
};

/* A first lift by one criterion (or both: the earlier). */
typedef struct zmp_man_lift {
	zmp_lift_by by;    /* ZMP_LIFT_NONE: none (time_s -1, wheel -1) */
	double time_s;     /* from the start of the manoeuvre */
	int wheel;         /* zmp_lift_wheel_words: a wheel (load) or side (ZMP) */
} zmp_man_lift;

typedef struct zmp_manoeuvre_result {
	zmp_manoeuvre_kind kind;
	char model[32];
	int linear_tyres;        /* the model is linear: tyres never saturate */
	double speed;            /* m/s, the run's */
	double delta_trim;       /* rad */
	double half_track;       /* T/2, m */
	/* delta_03g (rad above the trim): from the sis simulation, or for a
	 * linear model 0.3 g over its steady gain; NAN when sis never reached
	 * the lateral acceleration (refused says so) or the manoeuvre needs
	 * none (step) */
	double delta_03g;
	double sis_delta_03g;    /* what the sis ramp itself gave (NAN: not run) */
	double amplitude;        /* the manoeuvre's peak steer above the trim, rad */
	double dwell_end_s;      /* fishhook: when the dwell ended; -1 otherwise */
	double end_s;            /* when the run ended, s */
	double spin_s;           /* a model that is not linear spun (sideslip past
	                          * [test] spin_sideslip) and stopped here; -1 */
	zmp_man_lift lift, lift_zmp, lift_load;
	double min_zmp_margin;   /* 1 - 2 max|y_zmp| / T over the run */
	double min_zmp_margin_time_s;
	int n;                   /* samples */
	double *t;               /* s */
	double *h[ZMP_MH_NALL];
	/* the standards' blocks (doc/physics.md §19): step, sine-dwell */
	zmp_iso7401 iso7401;
	zmp_fmvss126_run fmvss126;
	double fmvss126_a_deg;   /* A of the run (handwheel deg at 0.3 g); NAN */
	char refused[512];       /* "" or why it did not run (sis) */
} zmp_manoeuvre_result;

typedef struct zmp_tipup_run {
	double speed_mph;
	zmp_man_lift lift;
	double min_zmp_margin;
} zmp_tipup_run;

typedef struct zmp_tipup_result {
	double delta_03g;        /* rad */
	int linear_tyres;        /* as in zmp_manoeuvre_result */
	int lowest;              /* index into runs of the lowest speed that lifts; -1 */
	zmp_tipup_run runs[ZMP_TIPUP_NRUNS];
} zmp_tipup_result;

/* What a batch run or the designer computed, baseline [0] and variant [1];
 * zmp_results points at one (results.h). */
typedef struct zmp_manoeuvre_set {
	int has_manoeuvre, has_tipup, has_fmvss126, nvehicles;
	zmp_manoeuvre_result m[2];
	zmp_tipup_result tip[2];
	zmp_fmvss126 fmvss126[2];
} zmp_manoeuvre_set;

/* Options of one run beyond the config: SAMPLE_HZ (0: ZMP_MAN_SAMPLE_HZ;
 * at most 100000) and SPEED (m/s; 0: [test] speed, sis its own). */
typedef struct zmp_manoeuvre_opts {
	double sample_hz;
	double speed;
	const atomic_int *cancel;   /* may be NULL; raised: ZMP_ECANCEL */
} zmp_manoeuvre_opts;

/* "fishhook" -> ZMP_MAN_FISHHOOK; -1 if unknown. */
int manoeuvre_find(const char *name);

/* Run manoeuvre KIND for vehicle V under T with the manoeuvre parameters
 * MP.  The ones scaled by delta_03g run sis first (or, for a linear
 * model, take its steady gain).  OUT is filled (and owns its arrays) on 0;
 * -1 with ERR: ZMP_ECOMPUTE for a run that failed or refused (sis never
 * reached its lateral acceleration: OUT->refused holds the reason, for sis
 * itself the run is returned with 0), ZMP_EINPUT for a profile or
 * parameters it cannot run. */
int manoeuvre_run(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
                  zmp_manoeuvre_kind kind, const zmp_manoeuvre_opts *o,
                  zmp_manoeuvre_result *out, zmp_err *err);

/* NHTSA's sequence: delta_03g once, then the fishhook at each of
 * zmp_tipup_speeds_mph, no histories kept. */
int manoeuvre_tipup(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
                    const atomic_int *cancel, zmp_tipup_result *out, zmp_err *err);

/* FMVSS 126's series (doc/physics.md §19.4): A from sis (delta_03g times
 * steering_ratio), then sine-dwell at each of the series' handwheel
 * amplitudes; GVWR ([vehicle] gvwr, else the folded mass) picks the
 * displacement limit.  LAST (may be NULL) receives the final run with its
 * history (the caller frees it with manoeuvre_result_free); no other
 * history is kept. */
int manoeuvre_fmvss126(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
                       const atomic_int *cancel, zmp_fmvss126 *out,
                       zmp_manoeuvre_result *last, zmp_err *err);

/* 0.3 g's road-wheel angle over a linear model's steady lateral gain at
 * speed U: delta_03g for "yawroll" (rad above the trim); -1 with ERR if the
 * model has no steady turn. */
int manoeuvre_linear_delta(const zmp_vehicle *v, const zmp_test *t, double U,
                           double a_y, double *delta, zmp_err *err);

/* A deep copy of S (NULL on no memory), freed by manoeuvre_set_free(). */
zmp_manoeuvre_set *manoeuvre_set_copy(const zmp_manoeuvre_set *s);

void manoeuvre_result_free(zmp_manoeuvre_result *r);
void manoeuvre_set_free(zmp_manoeuvre_set *s);

#endif
