/* chirp_out.h - what a chirp run adds to the batch contract
 * (doc/output.md §2): the test's excitation words and sweep_time in the
 * JSON "test" object, and each point's coherence (a JSON key after the
 * tyre-load keys; a TSV/CSV column after every other).  A stepped-sine run
 * gets none of it, so its output stays as it was.
 *
 * Owns: nothing; writes to the caller's FILE.
 */
#ifndef ZMP_REPORT_CHIRP_OUT_H
#define ZMP_REPORT_CHIRP_OUT_H

#include <stdio.h>

#include "core/analysis/results.h"

/* 1 if R's test is a chirp (its points carry coherence). */
int report_chirp_has(const zmp_vehicle_result *r);
/* Inside the "test" object, after its last pair: ", \"excitation\": ..."
 * for a chirp, nothing for a sine. */
void report_chirp_test_json(FILE *fp, const zmp_test *t);
/* Inside a point's object: ", \"coherence\": ..." */
void report_chirp_point_json(FILE *fp, const zmp_point *p);
/* The table's header cells (PREFIX "variant_" or NULL) and a point's cells
 * (P NULL: empty), each led by SEP. */
void report_chirp_header(FILE *fp, char sep, const char *prefix);
void report_chirp_cells(FILE *fp, char sep, const zmp_point *p);

#endif
