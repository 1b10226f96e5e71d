/* standards.h - the numbers the test standards define (doc/physics.md
 * §18): ISO 4138's steady-state gradients and the static rollover
 * threshold of a model, ISO 7401's step-steer response metrics and FMVSS
 * 126's sine-with-dwell checks of a manoeuvre's history.
 *
 * Owns: nothing.  Every block is a value type filled by its function;
 * the functions are pure (a model and a history in, numbers out) and
 * thread-safe.  A number that does not exist is NAN (printed null).
 */
#ifndef ZMP_STANDARDS_H
#define ZMP_STANDARDS_H

#include "core/base/err.h"
#include "core/model/model.h"
#include "core/model/zmp.h"

/* ISO 4138 quantities of the linearisation at the trim and the static
 * rollover threshold (doc/physics.md §19.1, §18.2).  Gradients are per g of
 * steady lateral acceleration; the yaw-rate gain is per radian of
 * road-wheel steer at the model's speed. */
typedef struct zmp_steady {
	double understeer_deg_per_g;
	double roll_deg_per_g;
	double sideslip_deg_per_g;
	double yaw_rate_gain_1_s;
	double characteristic_speed_m_s;   /* understeer only, else NAN */
	double critical_speed_m_s;         /* oversteer only, else NAN */
	double srt_g;        /* |y_zmp| reaches T/2 in steady turning; NAN: slides first */
	double srt_load_g;   /* a wheel load reaches 0; NAN: slides first */
	double slides_g;     /* the largest steady a_Gy when the tyres saturate
	                      * before either threshold (NAN otherwise) */
} zmp_steady;

/* The block of M (its linearisation, and for a model that is not linear
 * its steady turns up to STEER_LIMIT rad above the trim) with eq. 3 of B.
 * 0, or -1 with ERR (no steady turn: a singular linearisation). */
int standards_steady(const zmp_model *m, const zmp_body *b, double steer_limit,
                     zmp_steady *out, zmp_err *err);

/* ISO 7401 step steer: one response channel's metrics (doc/physics.md
 * §18.3).  Times from the 50 % point of the steer ramp. */
typedef struct zmp_iso_channel {
	double steady;          /* mean over the last 0.5 s, in SI */
	double gain;            /* steady / road-wheel steer (SI per rad) */
	double gain_hw;         /* steady / handwheel steer (SI per rad) */
	double response_time_s; /* to 90 % of steady; NAN: never */
	double peak_response_time_s;   /* to the first peak past steady; NAN: none */
	double overshoot;       /* peak / steady - 1; 0 when there is no peak */
} zmp_iso_channel;

enum { ZMP_ISO_YAW_RATE, ZMP_ISO_AY, ZMP_ISO_ROLL, ZMP_ISO_N };

typedef struct zmp_iso7401 {
	int valid;              /* 0: not a step, or too short (see doc) */
	double steer;           /* road-wheel step, rad above the trim */
	double steer_hw;        /* handwheel, rad */
	double t50_s;           /* the ramp's 50 % point */
	double ramp_end_s;
	double steady_from_s, steady_to_s;   /* the averaging window */
	zmp_iso_channel ch[ZMP_ISO_N];
} zmp_iso7401;

/* FMVSS 126 sine with dwell (doc/physics.md §19.4), one run. */
typedef struct zmp_fmvss126_run {
	int valid;
	double handwheel_amplitude_deg;
	double t_bos_s, t_cos_s;
	double peak_yaw_rate_deg_s;     /* signed; NAN: none found */
	double yaw_rate_ratio_1s, yaw_rate_ratio_1_75s;   /* signed; NAN: run too short */
	double lateral_displacement_m;  /* at BOS + 1.07 s, toward the first steer */
	int pass_stability;             /* ratios <= 0.35 and <= 0.20 */
	int judged_responsiveness;      /* amplitude at least 5 A */
	int pass_responsiveness;        /* displacement >= the limit (when judged) */
	int pass;                       /* stability, and responsiveness when judged */
} zmp_fmvss126_run;

#define ZMP_FMVSS126_MAX_RUNS 64

/* The series of --fmvss126. */
typedef struct zmp_fmvss126 {
	double a_deg;           /* handwheel angle at 0.3 g (sis) */
	double gvwr_kg;         /* the GVWR judged against */
	double limit_m;         /* 1.83 or 1.52 m */
	int nruns;
	zmp_fmvss126_run runs[ZMP_FMVSS126_MAX_RUNS];
	int pass_stability, pass_responsiveness, pass;
	int judged;             /* runs at 5 A or more */
} zmp_fmvss126;

/* FMVSS 126's lateral-displacement limits (m) and their GVWR boundary (kg). */
#define ZMP_FMVSS126_GVWR_SPLIT 3500.0
#define ZMP_FMVSS126_LIMIT_LIGHT 1.83
#define ZMP_FMVSS126_LIMIT_HEAVY 1.52

/* The series' handwheel amplitudes (deg) for A (deg): 1.5 A in steps of
 * 0.5 A up to the final run (the larger of 6.5 A and 270 deg where 6.5 A
 * is at most 300 deg, else 300 deg).  Returns how many (<= MAX). */
int standards_fmvss126_amplitudes(double a_deg, double *amp, int max);

#endif
