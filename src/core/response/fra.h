/* fra.h - correlation frequency-response analysis at one frequency
 * (doc/physics.md §4).
 *
 * Generic over the system: anything with a state, an input u(t) =
 * u0 + u_amp sin(2 pi f t) and a vector of outputs: NCORR correlated ones
 * (y[0] the main one, whose peak is refined), then NWATCH watched ones,
 * whose first crossing of 1 and largest value over the whole run from the
 * trim are recorded (doc/physics.md §10.2: wheel lift).  The sweep plugs
 * the vehicle model, eq. 3 and the wheel loads in; the tests plug in a
 * damped oscillator.
 *
 * The integrator works on scaled deviations z = (x - x0) / scale, so one
 * absolute tolerance means "tolerance times this state's response amplitude"
 * for every state, and cost does not depend on the input amplitude.  The two
 * correlation integrals are extra ODE states, integrated to the same
 * tolerance.
 *
 * Owns: a zmp_fra_ws (GSL stepper, controller, evolver and buffers for one
 * state dimension) is made by fra_ws_new() and freed by fra_ws_free(); one
 * per worker thread, reused across frequencies.
 */
#ifndef ZMP_FRA_H
#define ZMP_FRA_H

#include <stdatomic.h>

#include "core/base/err.h"

#define ZMP_FRA_MAX_STATE 16
#define ZMP_FRA_MAX_OUT 10     /* correlated + watched outputs */
#define ZMP_FRA_STOP_ALL 2     /* masks in zmp_fra_opts.stop_all */

/* dx/dt at (t, x) with input u; y[0 .. ncorr + nwatch - 1] (when Y is
 * non-NULL) the outputs.  Returns 0, or -1 with the reason in ERR. */
typedef int (*zmp_fra_eval)(void *ctx, double t, const double *x, double u,
                            double *dxdt, double *y, zmp_err *err);

typedef struct zmp_fra_system {
	int n;                 /* states (at most ZMP_FRA_MAX_STATE) */
	const double *x0;      /* state at t = 0 (the trim) */
	const double *scale;   /* per-state response amplitude, > 0 */
	double y_scale;        /* output 0's response amplitude, > 0 */
	int ncorr;             /* correlated outputs, 1..ZMP_FRA_MAX_OUT (0: 1) */
	double y_scale_more[ZMP_FRA_MAX_OUT]; /* [k]: output k's amplitude, k >= 1 */
	int nwatch;            /* watched outputs after them (0: none) */
	double u0, u_amp;      /* input trim and amplitude */
	zmp_fra_eval eval;
	void *ctx;
	/* Where y is not smooth: y has a kink where state KINK_STATE crosses
	 * KINK_LEVEL (eq. 3's |tan(phi_r - phi_t)| at phi = 0).  The exact path
	 * integrates piecewise between those crossings; the integrator path
	 * ignores it (its step control copes). */
	int has_kink;
	int kink_state;
	double kink_level;
} zmp_fra_system;


typedef struct zmp_fra_opts {
	double tolerance;      /* relative */
	int settle;            /* at least this many periods discarded */
	int cycles;            /* periods correlated */
	double settle_time;    /* s: the slowest mode's decay to tolerance */
	double decay_rate;     /* 1/s: the slowest mode's |Re lambda|; > 0 lets
	                        * the settling run at a looser tolerance early
	                        * on (0: the tolerance throughout) */
	const atomic_int *cancel; /* checked between steps; may be NULL */
	long max_steps;        /* 0: a generous default */
	/* Optional time history: SAMPLE is called at t = 0, sample_dt, 2 sample_dt,
	 * ... up to the end of the window (the integrator stops exactly there,
	 * so the samples are as accurate as the steps; sampling changes the
	 * steps, so it is for traces, not for the sweep's numbers). */
	double sample_dt;
	void (*sample)(void *ctx, double t, const double *x, double u);
	void *sample_ctx;
	/* Bit k set: stop the run at watched output k's first crossing of 1
	 * (out->watch_t tells when; out->stopped says so): a spin, or a
	 * question that only asks whether a run lifts a wheel. */
	unsigned stop_watch;
	/* Stop the run once every nonzero mask here has at least one crossed
	 * watch (each mask one question, such as one lift criterion's
	 * watches): a run asked about two criteria ends when both have an
	 * answer.  Zero masks are ignored; all zero: never. */
	unsigned stop_all[ZMP_FRA_STOP_ALL];
	/* Nonzero: this run is the previous run on the same workspace again
	 * (the same system, frequency and options) with only a longer settle
	 * time - the settle extension (sweep.c) - and may start from the
	 * state that run saved on its way instead of from the trim.  A run
	 * with decay_rate 0 and no samples saves its state just before the
	 * first step of its settling that the window's start could cut short:
	 * up to there a run with a later window takes the very same steps, so
	 * the resumed run is bit for bit the run from the trim.  Any other
	 * run forgets the saved state. */
	int extend;
} zmp_fra_opts;

typedef struct zmp_fra_result {
	double re, im;         /* G = R + jI, output per unit input amplitude */
	double peak;           /* max |y(t)| over the correlated cycles */
	/* every correlated output k (index 0 repeats re, im, peak; the others'
	 * peaks are taken at the evaluation points, not refined) */
	double yre[ZMP_FRA_MAX_OUT], yim[ZMP_FRA_MAX_OUT], ypeak[ZMP_FRA_MAX_OUT];
	/* watched output k: first time it reached 1 (-1: never) and its
	 * largest value, over the whole run from t = 0 */
	double watch_t[ZMP_FRA_MAX_OUT], watch_max[ZMP_FRA_MAX_OUT];
	int stopped;           /* the run ended at a watched crossing */
	/* max over states of |x(t_end) - x(t_end - 1/f)| / scale: how far
	 * the response is from periodic (doc/physics.md §11) */
	double residual;
	double t_start, t_end; /* correlation window, s */
	long steps, evals;     /* integrator work, for benchmarks */
} zmp_fra_result;

typedef struct zmp_fra_ws zmp_fra_ws;

zmp_fra_ws *fra_ws_new(int n);
/* A workspace for N states and NCORR correlated outputs. */
zmp_fra_ws *fra_ws_new_outputs(int n, int ncorr);
void fra_ws_free(zmp_fra_ws *ws);

/* Simulate SYS from t = 0 at frequency F (Hz), settle, correlate.
 * Returns 0; -1 with ERR (class ZMP_ECOMPUTE, or ZMP_ECANCEL) otherwise.
 * The message does not name the frequency: the caller prefixes it. */
int fra_run(zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
            const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err);

/* Whether the crossings so far (FIRST[k] >= 0: watch k has crossed) end a
 * run under O (stop_watch, stop_all). */
int fra_stop_now(const zmp_fra_opts *o, const double *first, int nwatch);

/* The settle rule of doc/physics.md §4.2: start of the correlation window
 * for F. */
double fra_settle_start(double f, int settle, double settle_time);

/* The same analysis (same window, same integrals, same peak) for a linear
 * system whose states come from the closed form E (exact.h) instead of an
 * integrator: SYS->eval gives y from the exact state, the correlation
 * integrals are Gauss-Legendre quadrature between quarter periods and the
 * kinks of y, the peak a bracketed refinement (doc/physics.md §7).  SYS's
 * linear part must be the one E was made from.  out->steps is 0, out->evals
 * counts the evaluations of y.  Returns as fra_run does. */
struct zmp_exact;
int fra_run_exact(zmp_fra_ws *ws, const struct zmp_exact *e,
                  const zmp_fra_system *sys, double f, const zmp_fra_opts *o,
                  zmp_fra_result *out, zmp_err *err);

#endif
