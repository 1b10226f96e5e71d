/* sweep_int.h - what the sweep's files share (sweep.c: building and
 * running a sweep; sweep_probe.c: single runs at one frequency outside it,
 * the traces and the lift probes).  Not part of the library's API.
 *
 * Owns: nothing; struct zmp_sweep is sweep.h's opaque type, made and freed
 * by sweep.c.
 */
#ifndef ZMP_SWEEP_INT_H
#define ZMP_SWEEP_INT_H

#include <complex.h>
#include <pthread.h>
#include <stdatomic.h>

#include "core/response/exact.h"
#include "core/response/fra.h"
#include "core/model/model.h"
#include "core/analysis/sweep.h"
#include "core/model/zmp.h"

/* Simulated time beyond which a parameter set is refused
 * (doc/physics.md §4.2). */
#define SETTLE_LIMIT_S 3600.0

/* Bounds on the work, in integrator steps rather than seconds so that a run
 * is reproducible whatever the machine's load (see sweep_work()).  A sweep
 * estimated above SWEEP_STEP_BUDGET is refused before it starts (about two
 * minutes of one core); a point that needs POINT_STEP_FACTOR times its own
 * estimate (plus POINT_STEP_SLACK) fails with "step limit" instead of
 * running on: the estimate is within a factor of about three of the real
 * count over the whole valid range (tests/hardening.sh), so that only
 * happens when the integrator is in real trouble. */
#define SWEEP_STEP_BUDGET 1e8
/* The same bound for exact propagation (doc/physics.md §7), in evaluations
 * of the model and eq. 3 (about 0.1 us each): a point costs about
 * EXACT_EVALS_PER_CYCLE a correlated cycle, whatever its frequency, settle
 * time or stiffness.  2e8 is about a minute of one core. */
#define EXACT_EVAL_BUDGET 2e8
#define EXACT_EVALS_PER_CYCLE 64
/* A worker thread costs ~0.1 ms to make and join (and a malloc arena); one
 * per this many evaluations at most, so the default 30-point exact sweep
 * (~8000, about 1 ms) runs on one. */
#define EXACT_EVALS_PER_THREAD 2e4
#define POINT_STEP_FACTOR 20
#define POINT_STEP_SLACK 10000
/* Traces keep every sample: 5 arrays of this many doubles at most. */
#define TRACE_MAX_SAMPLES (1L << 21)
/* doc/physics.md §11: a point is settled when its state changes by at most
 * this share of its response amplitude over the last period. */
#define SETTLED_RESIDUAL 1e-4

/* The FRA's outputs (fra.h): y_zmp and y_cop correlated, then the watched
 * margins, each reaching 1 at its event (doc/physics.md §10, §11). */
enum {
	OUT_ZMP, OUT_COP, NCORR,
	W_ZMP_LEFT = 0,   /* y_zmp / (T/2): the ZMP at the left wheels */
	W_ZMP_RIGHT,      /* -y_zmp / (T/2) */
	W_WHEEL,          /* + ZMP_WHEEL_*: 1 - F_z / (F_z0 / 2) */
	W_SPIN = W_WHEEL + ZMP_NWHEELS,   /* |atan(v/U)| / spin_sideslip */
	NWATCH
};

struct zmp_sweep {
	zmp_model model;
	zmp_exact *exact;           /* closed-form propagation, or NULL: integrate */
	zmp_body body;
	double settle_time;
	double decay_rate;          /* the slowest mode's |Re lambda| */
	double lambda_max;          /* the fastest mode's |lambda| */
	int fast_index;             /* which eigenvalue that is */
	double grad[ZMP_KIN_N];
	/* per point, from the analytic response: response amplitudes */
	double (*xscale)[ZMP_MAX_STATE];
	double *yscale;
	double *copscale;           /* y_cop's response amplitude per point */
	double fz0[ZMP_NWHEELS];    /* static wheel loads */
	int *order;                 /* queue order: most expensive first */

	pthread_mutex_t lock;       /* guards res.points and errors */
	zmp_vehicle_result res;
	int fail_index;             /* lowest failing point, or -1 */
	char fail_msg[ZMP_ERR_MAX];
	zmp_errclass fail_cls;

	atomic_int active;          /* workers not yet stopped */
	int refine_threads;         /* the run's threads, for its refinement */
	atomic_int complete;        /* every worker stopped, the refinement made */
	atomic_int next;            /* the shared queue: next index into order */
	atomic_int ndone;
	atomic_int cancel;
	int nthreads;
	pthread_t *threads;
	int running;                /* started and not yet waited for */

	zmp_progress_fn progress;
	void *progress_ctx;
	int notify_fd;
};

/* The vehicle and eq. 3 as the FRA sees them. */
struct eval_ctx {
	const zmp_model *m;
	const zmp_body *body;
	const double *fz0;      /* static wheel loads */
	double spin;            /* spin_sideslip, rad */
};

/* Integrator steps one point at F takes, estimated (*STIFF, may be NULL:
 * the stiffness term). */
double sweep_point_work(const zmp_sweep *s, double f, double *stiff);
/* The vehicle as an FRA system at F with these response amplitudes, and
 * the test's FRA options. */
void sweep_fra_setup(const zmp_sweep *s, struct eval_ctx *ec, double f,
                     const double *xscale, double yscale, double copscale,
                     zmp_fra_system *sys, zmp_fra_opts *o);
/* sweep_setup.c: the steps of sweep_new().  Each refusal fills ERR with
 * its reason (class ZMP_EINPUT) and returns -1. */
void sweep_choose_propagation(zmp_sweep *s);
int sweep_check_modes(zmp_sweep *s, const double *phi_share, zmp_err *err);
long sweep_point_step_limit(const zmp_sweep *s, double f);
int sweep_check_work(const zmp_sweep *s, zmp_err *err);
int sweep_build_grid(zmp_sweep *s);   /* 0, or -1: out of memory */
void sweep_sort_order(int *order, int n, const double *cost);
int sweep_preview(zmp_sweep *s, zmp_err *err);
/* chirp_run.c: a sweep whose excitation is the chirp (doc/physics.md §14). */
struct zmp_chirp_record;
typedef struct zmp_chirp_stats {
	long steps, evals;      /* integrator work over the record */
	double lift_t;          /* s: the first wheel lift (-1: none) */
	zmp_lift_by lift_by;
	int lift_wheel;
	double residual;        /* max |x - x_trim| / scale at the record's end */
} zmp_chirp_stats;
/* sweep_new's part: propagation, bounds.  0, or -1 with ERR (ZMP_EINPUT). */
int sweep_chirp_setup(zmp_sweep *s, zmp_err *err);
double sweep_chirp_record_time(const zmp_sweep *s);   /* s */
double sweep_chirp_work(const zmp_sweep *s);          /* integrator steps */
/* Simulate S's chirp into R (chirp_record_free frees it); PROG (may be
 * NULL) receives progress as the record advances.  0, or -1 with ERR. */
int sweep_chirp_simulate(const zmp_sweep *s, zmp_sweep *prog, const atomic_int *cancel,
                         struct zmp_chirp_record *r, zmp_chirp_stats *st, zmp_err *err);
/* The worker's whole job for a chirp: simulate, estimate, fill every point. */
void sweep_chirp_run(zmp_sweep *s);

/* One run at F by the propagation the sweep chose, settled as a sweep
 * point is (doc/physics.md §11), with these response amplitudes. */
int sweep_fra_settled(zmp_sweep *s, zmp_fra_ws *ws, double f, const double *xscale,
                      double yscale, double copscale, zmp_fra_result *fr, zmp_err *err);

/* sweep_refine() with the peak's and the notch's runs on two threads
 * when NTHREADS > 1 (sweep_refine.c). */
int sweep_refine_threads(zmp_sweep *s, const double *band, int nthreads, zmp_err *err);

/* One run by the propagation the sweep chose. */
int sweep_fra_any(const zmp_sweep *s, zmp_fra_ws *ws, const zmp_fra_system *sys,
                  double f, const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err);
/* The run every point, probe and trace makes (sweep.c): sweep_fra_any,
 * then the settle extension of a model that is not linear
 * (doc/physics.md §11).  O's settle time, decay rate and step limit are
 * updated as it extends; RESTART(RCTX) (may be NULL) before each rerun. */
int sweep_run_extended(const zmp_sweep *s, zmp_fra_ws *ws, const zmp_fra_system *sys,
                       double f, zmp_fra_opts *o, void (*restart)(void *), void *rctx,
                       zmp_fra_result *fr, zmp_err *err);

#endif
