/* measured_run.h - --measured LOG.csv in batch (doc/output.md §6): the
 * log's estimate beside the baseline.
 *
 * Owns: nothing beyond the call; RES->measured, which it sets, is RES's
 * (results_free).
 */
#ifndef ZMP_BATCH_MEASURED_RUN_H
#define ZMP_BATCH_MEASURED_RUN_H

#include "core/config/config.h"
#include "core/analysis/results.h"

/* Analyse LOG for config C (the baseline's, --set applied) on the
 * baseline's grid in RES.  0, or -1 with ERR (the log's FILE:LINE:COLUMN
 * message; class ZMP_EINPUT: exit 2). */
int batch_measured(zmp_results *res, const zmp_config *c, const char *log, zmp_err *err);

#endif
