/* tyre_out.h - the --tyre-curve output (doc/output.md §10): TSV/CSV rows of
 * axle, file, load, camber, slip and force, or the "tyre_curve" JSON block.
 *
 * Owns: nothing; writes to the caller's FILE.
 */
#ifndef ZMP_REPORT_TYRE_OUT_H
#define ZMP_REPORT_TYRE_OUT_H

#include <stdio.h>

#include "core/model/tyrecurve.h"
#include "report/results_out.h"

/* 0, or -1 when a number is not finite (nothing sensible was written). */
int report_tyre_curves(FILE *fp, zmp_format fmt, const zmp_tyre_curves *tc);

/* "front" / "rear" */
const char *report_axle_name(int axle);

#endif
