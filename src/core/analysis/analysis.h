/* analysis.h - analyses over whole sweeps (doc/physics.md §12): amplitude
 * families and the critical steer.
 *
 * Both run on worker threads with progress through a callback (from worker
 * threads: keep it short and thread-safe) and honour a cancel flag; neither
 * touches a terminal.
 *
 * Owns: nothing beyond the call.  analysis_family() fills the caller's
 * array of N vehicle results (each freed with results_vehicle_free);
 * analysis_critical() writes into the sweep it is given, so its next
 * snapshot carries the critical steer.
 */
#ifndef ZMP_ANALYSIS_H
#define ZMP_ANALYSIS_H

#include <stdatomic.h>

#include "core/base/err.h"
#include "core/model/params.h"
#include "core/analysis/results.h"
#include "core/analysis/sweep.h"

/* The largest number of amplitudes in a family. */
#define ZMP_MAX_AMPLITUDES 64

/* Sweep vehicle V under test T at each amplitude AMP_RAD[0..N-1] (rad),
 * one after the other, each on NTHREADS workers; OUT[k] is amplitude k's
 * result.  PROGRESS (may be NULL) gets (ctx, k, points done over the whole
 * family, total).  Returns 0, or -1 with ERR naming the amplitude. */
int analysis_family(const zmp_vehicle *v, const zmp_test *t, const char *file,
                    const double *amp_rad, int n, int nthreads,
                    zmp_progress_fn progress, void *ctx, const atomic_int *cancel,
                    zmp_vehicle_result *out, zmp_err *err);

/* The critical steer of every grid point of S, both criteria, by the scan
 * and bisection of doc/physics.md §12, on NTHREADS workers taking
 * frequencies from a shared queue.  PROGRESS gets (ctx, point, done,
 * total).  Returns 0, or -1 with ERR (ZMP_ECANCEL when cancelled). */
int analysis_critical(zmp_sweep *s, int nthreads, zmp_progress_fn progress, void *ctx,
                      const atomic_int *cancel, zmp_err *err);

/* Parse "1,2,4,8" or "1 2 4 8" (degrees, each > 0 and < 90) into OUT
 * (radians); returns the count, or -1 with ERR. */
int analysis_parse_amplitudes(const char *text, double *out, int max, zmp_err *err);

#endif
