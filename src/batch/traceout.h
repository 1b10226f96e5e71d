/* traceout.h - batch output of a time trace (--trace FREQ): TSV, CSV, JSON
 * (doc/output.md §3).
 *
 * TSV/CSV: a header line, then one row per sample: t, steer, y_zmp, roll,
 * a_y (SI: s, rad, m, rad, m/s^2; the columns are report/columns.h's
 * trace list); with a variant, variant_steer, variant_y_zmp, variant_roll,
 * variant_a_y follow (both traces are sampled at the same instants from the
 * trim; a cell is empty where one trace is longer than the other).  JSON:
 * {"zmptui": {"version"}, "trace": {"freq_hz", "baseline": {"name", "file",
 * "half_track", "t_start", "t_end", "samples", "t": [...], "steer": [...],
 * "y_zmp": [...], "roll": [...], "a_y": [...]}, "variant": {same}}}.
 *
 * Owns: nothing; writes to the caller's FILE, numbers as report/number.h
 * says.  Returns 0 or -1 (write error, or a number that is not finite).
 */
#ifndef ZMP_TRACEOUT_H
#define ZMP_TRACEOUT_H

#include <stdio.h>

#include "core/analysis/results.h"
#include "report/results_out.h"

int traceout_write(FILE *fp, zmp_format fmt, const zmp_results *r,
                   const zmp_trace *base, const zmp_trace *var);

#endif
