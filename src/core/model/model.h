/* model.h - the vehicle-model interface (doc/physics.md §2).
 *
 * A model is a parameter set, a state vector, a trim and a right-hand side
 * that also returns the kinematic quantities the ZMP formula needs.  The FRA
 * and the sweep only see this interface, so the second model
 * ("yawroll-mf", yawroll_mf.c: Magic-Formula tyres, doc/physics.md §8) plugs
 * in beside "yawroll" without touching them.
 *
 * Owns: a zmp_model is a plain value (fixed-size arrays, no heap); the caller
 * keeps it, model_init() fills it, nothing to free.  It is read-only after
 * init, so worker threads share one.
 */
#ifndef ZMP_MODEL_H
#define ZMP_MODEL_H

#include "core/base/err.h"
#include "core/model/params.h"
#include "core/model/vehicle.h"

#define ZMP_MAX_STATE 8

/* What the ZMP formula needs, in ISO axes (x forward, y left, z up).
 * phi_r is the absolute roll (suspension roll + bank). */
typedef struct zmp_kin {
	double phi_r, phi_t;   /* rad */
	double p, pdot;        /* roll rate, roll acceleration */
	double q;              /* pitch rate */
	double theta;          /* pitch angle */
	double r, rdot;        /* yaw rate, yaw acceleration */
	double a_Gy, a_Gz;     /* CG kinematic accelerations */
	/* Wheel loads normal to the road (doc/physics.md §9), N, in the order
	 * of zmp_wheel_names, as the load-transfer balance gives them: not
	 * clamped, so a value <= 0 is a lifted wheel. */
	double Fz[4];
} zmp_kin;

/* Wheels, in the order of zmp_kin.Fz. */
enum { ZMP_WHEEL_FL, ZMP_WHEEL_FR, ZMP_WHEEL_RL, ZMP_WHEEL_RR, ZMP_NWHEELS };
extern const char *const zmp_wheel_names[ZMP_NWHEELS];  /* "front-left", ... */

/* The components of zmp_kin that vary, in this order, for linearisations. */
enum { ZMP_KIN_PHI, ZMP_KIN_P, ZMP_KIN_PDOT, ZMP_KIN_R, ZMP_KIN_RDOT, ZMP_KIN_AGY,
       ZMP_KIN_N };

typedef struct zmp_model zmp_model;

typedef struct zmp_model_ops {
	const char *name;
	/* Fill M->n, the trim, the linearisation; refuse unusable parameters. */
	int (*init)(zmp_model *m, zmp_err *err);
	/* dx/dt at state X and road-wheel steer DELTA (rad); when KIN is non-NULL
	 * also the ZMP inputs and the wheel loads.  Pure function of its
	 * arguments: thread-safe.  Returns 0, or -1 with ERR (may be NULL)
	 * naming the states when the model cannot be evaluated there (a
	 * nonlinear model's tyre forces); the caller adds the time. */
	int (*rhs)(const zmp_model *m, const double *x, double delta,
	           double *dxdt, zmp_kin *kin, zmp_err *err);
	/* Human names of the states, for messages ("v", "r", "phi", "p"). */
	const char *const *state_names;
	/* Nonzero when RHS is exactly its linearisation M dx/dt = A x + B delta
	 * + const: then the FRA may use the closed-form state (exact.h). */
	int linear;
	/* Nonzero when lifted wheels carry no load in y_cop (loads clamped at
	 * 0, doc/physics.md §10.1); a linear model's loads are not clamped. */
	int clamp_loads;
} zmp_model_ops;

#define ZMP_TYRE_TAB (64 * 12)

struct zmp_model {
	const zmp_model_ops *ops;
	zmp_derived d;
	double U;              /* forward speed, m/s */
	double phi_t;          /* bank, rad */
	double sin_phi_t, cos_phi_t;  /* of the bank, once: the wheel loads
	                               * need them at every evaluation */
	int n;                 /* number of states */
	int phi_index;         /* which state is the roll angle */
	double x_trim[ZMP_MAX_STATE];
	double delta_trim;     /* rad */
	/* Linearisation at the trim in descriptor form M dx/dt = A x + B delta,
	 * row-major n x n, and the kinematics as kin = Kx x + Kd dx/dt + Ku delta
	 * (rows ZMP_KIN_*), so analytic responses need no model-specific code. */
	double M[ZMP_MAX_STATE * ZMP_MAX_STATE];
	double A[ZMP_MAX_STATE * ZMP_MAX_STATE];
	double B[ZMP_MAX_STATE];
	double Kx[ZMP_KIN_N * ZMP_MAX_STATE];
	double Kd[ZMP_KIN_N * ZMP_MAX_STATE];
	/* y_cop linearised at the trim: y_cop - y_cop0 = Cx x + Cu delta
	 * (model_init fills it for every model, from the model's own rhs). */
	double Cx[ZMP_MAX_STATE], Cu;
	double cop0;           /* y_cop at the trim, m */
	/* Model-private precomputations (yawroll: M^-1 A, M^-1 B, M^-1 E). */
	double priv[64];
	/* yawroll-mf: its tyre's shape function as piecewise polynomials
	 * (yawroll_mf.c), ZMP_TYRE_TAB doubles; unused by other models. */
	double tyre_tab[ZMP_TYRE_TAB];
};

/* y_cop (ISO, m) from the wheel loads in KIN (doc/physics.md §10.1). */
double model_y_cop(const zmp_model *m, const zmp_kin *kin);

/* The static wheel load F_z0,i / 2 of each wheel (N), for lift margins. */
void model_static_loads(const zmp_model *m, double fz0[ZMP_NWHEELS]);

/* The ZMP inputs of a yaw-roll model (states [v, r, phi, p], doc/physics.md
 * §2) from the state X, its derivative DXDT and the axle forces FYF, FYR
 * (for the wheel loads); MSHS_M is (m_s/m) h_s, for a_Gy.  Both models
 * share it. */
void model_yawroll_kin(const zmp_model *m, const double *x, const double *dxdt,
                       double mshs_m, double fyf, double fyr, zmp_kin *kin);
/* Lateral load transfer of doc/physics.md §9.1 for both models: the wheel
 * loads at state X with derivatives DXDT and axle forces FYF, FYR. */
void model_wheel_loads(const zmp_model *m, const double *x, const double *dxdt,
                       double fyf, double fyr, double Fz[ZMP_NWHEELS]);

/* The finite-difference step linearisations use for state J (J = n: the
 * steer): about 1e-4 rad of slip or roll. */
double model_fd_step(const zmp_model *m, int j);

/* Look a model up by name ("yawroll"); NULL if unknown. */
const zmp_model_ops *model_find(const char *name);

/* Initialise M as model OPS for derived vehicle D under test T. */
int model_init(zmp_model *m, const zmp_model_ops *ops, const zmp_derived *d,
               const zmp_test *t, zmp_err *err);

/* Eigenvalues of M^-1 A, sorted by real part descending then imaginary part
 * descending, and for each the share |x_phi| / ||x|| of its eigenvector.
 * Returns the count (m->n) or -1. */
int model_eigen(const zmp_model *m, double *re, double *im, double *phi_share,
                zmp_err *err);

extern const zmp_model_ops zmp_model_yawroll;
extern const zmp_model_ops zmp_model_yawroll_mf;

#endif
