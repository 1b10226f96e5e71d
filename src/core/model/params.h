/* params.h - the plain parameter sets a configuration describes, in SI units.
 *
 * Owns: nothing; these are value types, copied freely.  The config module
 * fills them from .cfg files, the vehicle module folds payloads and derives
 * the model's quantities from them, the sweep runs them.  Angles are radians
 * here (the config file's "degrees without a unit" rule is the parser's job).
 */
#ifndef ZMP_PARAMS_H
#define ZMP_PARAMS_H

#include "core/model/tir.h"

#define ZMP_MAX_PAYLOADS 64
#define ZMP_NAME_MAX 256

typedef struct zmp_payload {
	char name[ZMP_NAME_MAX];     /* from "[payload NAME]" */
	double mass;                 /* kg */
	double x;                    /* m, ahead (+) of the unladen vehicle's CG */
	double height;               /* m, CG above ground */
	double roll_inertia;         /* kg m^2, about its own CG */
	double pitch_inertia;
	double yaw_inertia;
} zmp_payload;

/* The [tyre] section: one Magic-Formula tyre, every wheel the same
 * (doc/physics.md §8.1).  Read by model yawroll-mf only; other models
 * accept and ignore it. */
typedef struct zmp_tyre {
	double friction;                  /* mu0, peak friction at the nominal load */
	double friction_load_sensitivity; /* k_mu: mu = mu0 (1 + k_mu (rho - 1)) */
	double shape_factor;              /* C */
	double curvature_factor;          /* E */
	double stiffness_peak_load;       /* k_2: K_y peaks at k_2 x nominal load */
	/* A Magic Formula property file per axle (doc/physics.md §18): tir[0]
	 * front, tir[1] rear, each .loaded or not; file[] the path it was read
	 * from (the config's folder joined).  With a file the five numbers
	 * above are not used. */
	zmp_tir tir[2];
	char file[2][ZMP_NAME_MAX];
	char given[3][ZMP_NAME_MAX];      /* file, file_front, file_rear as written */
	double inflation_pressure;        /* Pa; 0: each file's INFLPRES */
} zmp_tyre;

typedef struct zmp_vehicle {
	char name[ZMP_NAME_MAX];
	double mass;                 /* m, total (unladen) */
	double sprung_mass;          /* m_s */
	double cg_to_front_axle;     /* a */
	double cg_to_rear_axle;      /* b */
	double track_width;          /* T */
	double cg_height;            /* h, whole vehicle */
	double roll_axis_height;     /* h_R */
	double unsprung_cg_height;   /* h_u */
	double roll_inertia;         /* I_xx, sprung mass about its CG */
	double pitch_inertia;        /* I_yy, whole vehicle */
	double yaw_inertia;          /* I_zz, whole vehicle */
	double product_inertia_xz;   /* I_xz, ISO axes */
	double product_inertia_yz;   /* I_yz */
	double cornering_stiffness_front; /* C_f, N/rad, axle */
	double cornering_stiffness_rear;  /* C_r */
	double roll_stiffness;       /* K_phi, N m/rad */
	double roll_damping;         /* C_phi, N m s/rad */
	double roll_stiffness_front_share; /* s_f, 0..1: front axle's share of K_phi, C_phi */
	double steering_ratio;             /* handwheel angle per road-wheel angle */
	/* Wheel camber (doc/physics.md §18.2): the change of each wheel's
	 * ISO inclination per suspension roll angle (rad/rad; 1: the wheels
	 * lean with the body), and the static camber (rad, positive: the
	 * wheel's top outward). */
	double camber_gain_front, camber_gain_rear;
	double static_camber_front, static_camber_rear;
	double gvwr;                       /* kg; 0: the folded mass (FMVSS 126) */
	zmp_tyre tyre;
	int npayloads;
	zmp_payload payloads[ZMP_MAX_PAYLOADS];
} zmp_vehicle;

/* A list of numbers a key holds ([test] amplitudes), in SI units. */
#define ZMP_LIST_MAX 16
typedef struct zmp_numlist {
	int n;
	double v[ZMP_LIST_MAX];
} zmp_numlist;

typedef enum { ZMP_SPACING_LOG = 0, ZMP_SPACING_LINEAR = 1 } zmp_spacing;

/* How a linear model's states are obtained (doc/physics.md §7): in closed
 * form (the default where the model allows it) or by the integrator. */
typedef enum { ZMP_PROP_EXACT = 0, ZMP_PROP_INTEGRATE = 1 } zmp_propagation;

/* The vehicle model a sweep runs (doc/physics.md §2, §8). */
typedef enum { ZMP_MODEL_YAWROLL = 0, ZMP_MODEL_YAWROLL_MF = 1 } zmp_model_kind;

/* The test's input (doc/physics.md §14): the stepped sine of §4, or one
 * swept sine for the whole band, its sweep law and its estimator. */
typedef enum { ZMP_EXC_SINE = 0, ZMP_EXC_CHIRP = 1 } zmp_excitation;
typedef enum { ZMP_SWEEP_LOG = 0, ZMP_SWEEP_LINEAR = 1 } zmp_sweep_law;
typedef enum { ZMP_EST_RATIO = 0, ZMP_EST_STFT = 1, ZMP_EST_H1 = 2 } zmp_estimator;
/* How a measured log's lateral acceleration was taken (doc/physics.md
 * §15): the CG's kinematic a_Gy in road axes, or a body-fixed lateral
 * accelerometer at the CG (gravity and roll in it). */
typedef enum { ZMP_AY_KINEMATIC = 0, ZMP_AY_ACCELEROMETER = 1 } zmp_ay_kind;

/* The [measured] section: how a log (--measured, :measured) is read. */
typedef struct zmp_measured_opts {
	zmp_ay_kind ay_kind;
} zmp_measured_opts;

typedef struct zmp_test {
	double speed;            /* U, m/s */
	double steer_amplitude;  /* delta0, rad */
	double bank_angle;       /* phi_t, rad */
	double f_min, f_max;     /* Hz */
	int points;
	zmp_spacing spacing;
	int settle;              /* periods discarded at least */
	int cycles;              /* periods correlated */
	double tolerance;        /* relative */
	zmp_propagation propagation;
	zmp_model_kind model;
	double spin_sideslip;    /* rad: |atan(v/U)| beyond it a run has spun */
	double steer_limit;      /* rad: the critical-steer scan's largest amplitude */
	zmp_excitation excitation;
	zmp_sweep_law sweep;
	double sweep_time;       /* s: the sweep itself, tapers included */
	zmp_estimator estimator;
	zmp_numlist amplitudes;  /* rad: the amplitude family's steers; n 0: none */
	zmp_measured_opts measured;  /* the [measured] section (doc/config.md §7) */
} zmp_test;

/* The words a config file and the outputs use for the enums above, indexed
 * by value and NULL-terminated: one spelling for the parser, the writers
 * and the designer (doc/config.md §2). */
extern const char *const zmp_spacing_words[];
extern const char *const zmp_propagation_words[];
extern const char *const zmp_model_words[];
extern const char *const zmp_excitation_words[];
extern const char *const zmp_sweep_words[];
extern const char *const zmp_estimator_words[];

/* sweep_time when the config does not set it: the estimator's own default
 * (doc/physics.md §14: ratio is exact at any sweep rate, stft's bias sets
 * its default, h1 needs segments enough to average). */
double zmp_sweep_time_default(zmp_estimator e);
extern const char *const zmp_ay_kind_words[];

/* The manoeuvres of doc/physics.md §16, in the order of
 * zmp_manoeuvre_words ("sis", "j-turn", ...). */
typedef enum {
	ZMP_MAN_SIS, ZMP_MAN_JTURN, ZMP_MAN_FISHHOOK, ZMP_MAN_SINE_DWELL, ZMP_MAN_STEP,
	ZMP_MAN_PROFILE, ZMP_MAN_N
} zmp_manoeuvre_kind;

/* The [manoeuvre NAME] sections (doc/config.md §8), SI: rates are
 * handwheel rad/s (the road wheel turns rate / steering_ratio), times s.
 * The *_set flags say whether a key with no fixed default was given. */
typedef struct zmp_manoeuvres {
	struct { double speed, rate, lateral_acceleration, max_time; } sis;
	struct { double rate, scale, hold; } jturn;
	struct {
		double rate, scale, roll_rate, dwell, hold, return_time, max_dwell;
		int dwell_set;       /* a fixed dwell instead of the roll-rate trigger */
	} fishhook;
	struct { double frequency, scale, dwell, after, speed; } sine_dwell;
	struct {
		double rate, amplitude, hold;   /* amplitude: road wheel, rad */
		int amplitude_set;   /* else [test] steer_amplitude */
	} step;
	struct { char file[4096]; } profile;   /* "" = none given; relative: to the config */
} zmp_manoeuvres;

extern const char *const zmp_manoeuvre_words[];   /* "sis", ..., "profile", NULL */

/* NHTSA's, FMVSS 126's and ISO 7401's numbers (doc/config.md §8). */
void zmp_manoeuvre_defaults(zmp_manoeuvres *m);

/* The [test] defaults (doc/config.md §2). */
void zmp_test_defaults(zmp_test *t);

/* The optional vehicle keys' defaults: roll_stiffness_front_share 0.5, steering_ratio 17 and
 * the [tyre] section's light-truck tyre on dry asphalt (doc/config.md). */
void zmp_vehicle_defaults(zmp_vehicle *v);
void zmp_tyre_defaults(zmp_tyre *y);

#endif
