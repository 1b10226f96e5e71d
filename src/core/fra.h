/* fra.h - correlation frequency-response analysis at one frequency
 * (doc/physics.md §4).
 *
 * Generic over the system: anything with a state, an input u(t) =
 * u0 + u_amp sin(2 pi f t) and a scalar output y.  The sweep plugs the
 * vehicle model and eq. 3 in; the tests plug in a damped oscillator.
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

#include "core/err.h"

/* dx/dt at (t, x) with input u; *y (when Y is non-NULL) the output.
 * Returns 0, or -1 with the reason in ERR. */
typedef int (*zmp_fra_eval)(void *ctx, double t, const double *x, double u,
                            double *dxdt, double *y, zmp_err *err);

typedef struct zmp_fra_system {
	int n;                 /* states (at most ZMP_FRA_MAX_STATE) */
	const double *x0;      /* state at t = 0 (the trim) */
	const double *scale;   /* per-state response amplitude, > 0 */
	double y_scale;        /* output response amplitude, > 0 */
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

#define ZMP_FRA_MAX_STATE 16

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
} zmp_fra_opts;

typedef struct zmp_fra_result {
	double re, im;         /* G = R + jI, output per unit input amplitude */
	double peak;           /* max |y(t)| over the correlated cycles */
	double t_start, t_end; /* correlation window, s */
	long steps, evals;     /* integrator work, for benchmarks */
} zmp_fra_result;

typedef struct zmp_fra_ws zmp_fra_ws;

zmp_fra_ws *fra_ws_new(int n);
void fra_ws_free(zmp_fra_ws *ws);

/* Simulate SYS from t = 0 at frequency F (Hz), settle, correlate.
 * Returns 0; -1 with ERR (class ZMP_ECOMPUTE, or ZMP_ECANCEL) otherwise.
 * The message does not name the frequency: the caller prefixes it. */
int fra_run(zmp_fra_ws *ws, const zmp_fra_system *sys, double f,
            const zmp_fra_opts *o, zmp_fra_result *out, zmp_err *err);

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
