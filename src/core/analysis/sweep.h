/* sweep.h - a frequency sweep of one vehicle: the engine's entry point.
 *
 * sweep_new() derives the vehicle, builds the model, refuses unstable or
 * unsettleable parameter sets, lays out the frequency grid and computes the
 * analytic preview for every point - all at once, in well under a
 * millisecond, so a front end can draw the preview immediately.
 * sweep_run() (blocking) or sweep_start()/sweep_wait() (background) then
 * simulate every point on worker threads taking frequencies from a shared
 * queue, most expensive first.
 *
 * Progress reaches a front end two ways, both optional, both from worker
 * threads: a callback (keep it short and thread-safe) and a file descriptor
 * (one byte is written per finished point, so a UI can poll() it beside the
 * keyboard).  sweep_cancel() raises a flag the integrator checks between
 * steps.  The engine never touches a terminal.
 *
 * Owns: the zmp_sweep (sweep_free: cancels and joins a running sweep first);
 * sweep_snapshot() fills a caller's zmp_vehicle_result with its own copy of
 * the points (free it with results_vehicle_free).
 */
#ifndef ZMP_SWEEP_H
#define ZMP_SWEEP_H

#include <complex.h>
#include <stdatomic.h>

#include "core/base/err.h"
#include "core/model/model.h"   /* ZMP_MAX_STATE */
#include "core/model/params.h"
#include "core/analysis/results.h"

typedef struct zmp_sweep zmp_sweep;

typedef void (*zmp_progress_fn)(void *ctx, int index, int done, int total);

/* Turn GSL's aborting error handler off, so every GSL failure comes back as
 * a status the engine reports (idempotent; sweep_new calls it too).  Signal
 * policy, such as ignoring SIGXFSZ, is the program's (main.c), not the
 * library's. */
void zmp_core_init(void);

/* The analytic response of S's linearised model at w (rad/s): the states X
 * (per rad of steer), y_zmp and (COP, may be NULL)
 * y_cop.  0 or -1 (singular or not finite).  The fit's model response
 * (fit.c) and the sweep's analytic columns. */
int sweep_analytic(const zmp_sweep *s, double w, double complex X[ZMP_MAX_STATE],
                   double complex *Y, double complex *COP);

/* FILE is recorded in the results only (may be NULL). */
zmp_sweep *sweep_new(const zmp_vehicle *v, const zmp_test *t, const char *file,
                     zmp_err *err);
void sweep_free(zmp_sweep *s);

void sweep_set_progress(zmp_sweep *s, zmp_progress_fn fn, void *ctx);
void sweep_set_notify_fd(zmp_sweep *s, int fd);

/* NTHREADS <= 0: the number of online processors.  Returns 0 when every
 * point was simulated; -1 otherwise with ERR naming the lowest failing
 * frequency and why (ZMP_ECOMPUTE), or ZMP_ECANCEL. */
int sweep_run(zmp_sweep *s, int nthreads, zmp_err *err);
int sweep_start(zmp_sweep *s, int nthreads, zmp_err *err);
void sweep_cancel(zmp_sweep *s);
int sweep_wait(zmp_sweep *s, zmp_err *err);

int sweep_npoints(const zmp_sweep *s);
int sweep_ndone(zmp_sweep *s);      /* simulated or failed so far */
/* 1 until every point is done and the refinement after them is made. */
int sweep_running(zmp_sweep *s);

/* A consistent copy of the results as they stand (phases unwrapped, metrics
 * computed; unfinished points carry the analytic preview).  0 or -1. */
int sweep_snapshot(zmp_sweep *s, zmp_vehicle_result *out);

/* Locate the peak and the notch of S's points as they stand (all
 * simulated, else the preview) between the grid points
 * (doc/physics.md §4.10): Brent's minimiser over the grid extreme's two
 * neighbours, evaluating single runs at the frequencies it asks for
 * (|G_lin(jw)| for the preview), to 1e-4 relative in frequency.  BAND
 * (NULL: the whole grid) takes the extremes of the points with BAND[0] <=
 * f <= BAND[1] only.  sweep_new() makes the preview's, a completed run
 * the simulated ones; results_finish() reads them into the metrics.
 * Blocking, not while a run is in flight.  0, or -1 with ERR (out of
 * memory); a run that fails or is left out leaves its refinement null. */
int sweep_refine(zmp_sweep *s, const double *band, zmp_err *err);

/* Simulate one frequency F (Hz, any positive value up to 1 kHz) of S's
 * vehicle and test and record its time history, SAMPLES_PER_PERIOD samples
 * a period (8..1024), from the trim to the end of the correlation window
 * (the sweep's own run: for a model that is not linear the settle time
 * extended until it settles, doc/physics.md §11; the samples make the
 * integrator stop at them, so its steps are not the sweep's).
 * Blocking, independent of any sweep in flight (its own workspace).
 * Returns 0, or -1 with ERR naming the frequency; OUT is the caller's to
 * free with results_trace_free. */
int sweep_trace(zmp_sweep *s, double f, int samples_per_period, zmp_trace *out,
                zmp_err *err);

/* A chirp's whole record (doc/physics.md §14) as a trace: t from 0 to the
 * end of the tail, freq_hz 0, the window the whole record.  Blocking, its
 * own simulation.  -1 with ERR when the test's excitation is not chirp. */
int sweep_chirp_trace(zmp_sweep *s, zmp_trace *out, zmp_err *err);

/* ---- lift probes, for the critical steer (analysis.h) ---------------- */

/* When a run first lifted a wheel by each criterion and when it spun
 * (s from the trim; -1: never). */
typedef struct zmp_probe {
	double t_zmp, t_load, t_spin;
} zmp_probe;
enum { ZMP_PROBE_ZMP = 1, ZMP_PROBE_LOAD = 2 };

struct zmp_fra_ws;
/* A workspace for sweep_probe (one per thread; fra_ws_free frees it). */
struct zmp_fra_ws *sweep_probe_ws(const zmp_sweep *s);
/* Run grid point I of S at steer amplitude AMP (rad): the run a sweep of
 * S's vehicle at that amplitude makes at that frequency (the window with
 * its settle extension, the lift and spin watches), except that it ends
 * once every criterion in ASK (ZMP_PROBE_*, 0: none) has lifted, or at a
 * spin (models that are not linear).  CANCEL may be NULL.  Returns 0, or
 * -1 with ERR. */
int sweep_probe(zmp_sweep *s, struct zmp_fra_ws *ws, int i, double amp, unsigned ask,
                const atomic_int *cancel, zmp_probe *out, zmp_err *err);
/* Point I's critical steer as analysis_critical found it (deg; NAN:
 * none): each criterion's bracket [LO, HI] (HI the value), and SPIN, the
 * smallest scan amplitude whose run spun. */
typedef struct zmp_critical {
	double lo[2], hi[2];   /* [0] the ZMP criterion, [1] the load one */
	double spin;
} zmp_critical;
/* Record point I's critical steer (zmp_point.crit_*). */
void sweep_set_critical(zmp_sweep *s, int i, const zmp_critical *c);
/* S's test conditions, as it runs them. */
const zmp_test *sweep_test(const zmp_sweep *s);

/* The number of online processors (at least 1). */
int zmp_ncpus(void);

#endif
