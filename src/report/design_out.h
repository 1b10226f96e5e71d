/* design_out.h - the design analyses as programs read them: the JSON
 * blocks "sensitivity", "optimisation" and "fit" beside "baseline"
 * (doc/output.md §8), and their TSV/CSV tables.
 *
 * Owns: nothing; writes to the caller's FILE.  A number that is not finite
 * (an effect of a metric that has no value) is JSON null, an empty cell.
 */
#ifndef ZMP_REPORT_DESIGN_OUT_H
#define ZMP_REPORT_DESIGN_OUT_H

#include <stdio.h>

#include "core/analysis/design.h"
#include "report/results_out.h"

/* The blocks D holds, each as ",\n \"NAME\": {...}" (json_results calls it
 * before its closing brace). */
void report_design_json(FILE *fp, const zmp_design *d);

/* TSV/CSV of D's blocks (doc/output.md §8); 0 or -1 (write error). */
int report_design_table(FILE *fp, zmp_format fmt, const zmp_design *d);

#endif
