/* design_run.h - the batch front end of the design analyses:
 * --sensitivity, --optimise, --fit (doc/output.md §8, doc/physics.md §17).
 *
 * Owns: nothing beyond the call.  Parses the words, runs the core's
 * analysis (core/analysis/design.h) on the baseline (--set applied), writes the
 * variant file when asked and prints the results with the analysis's block
 * (report/design_out.h).  Nothing is printed or written unless the whole
 * analysis succeeded.  Exit status: 0 done; 1 a computation failed, an
 * infeasible optimisation or a fit that did not converge; 2 bad usage or
 * input.
 */
#ifndef ZMP_BATCH_DESIGN_RUN_H
#define ZMP_BATCH_DESIGN_RUN_H

#include "batch/batch.h"

typedef struct design_options {
	int sensitivity;          /* --sensitivity */
	int simulated;            /* --simulated */
	const char *optimise;     /* --optimise min:METRIC|max:METRIC */
	const char **frees;       /* --free KEY=LO..HI */
	int nfrees;
	const char **constraints; /* --constraint 'METRIC>=X' */
	int nconstraints;
	const char *band;         /* --band F1..F2 */
	const char *write_variant;/* --write-variant FILE */
	const char *fit;          /* --fit KEY[,KEY...]; its log is --measured
	                           * (zmp_batch_options.measured) */
	const char *max_iter;     /* --max-iterations N, as given (with --fit) */
	int given;                /* any of these options was given */
} design_options;

/* What an analysis needs beyond the modes main.c's option table checks
 * (--optimise a --free key, --fit a --measured log, a whole --max-iterations);
 * returns 2 with a message when it is missing, else -1. */
int design_check_options(const design_options *d, const zmp_batch_options *bo);

/* Run the analysis; the exit status. */
int design_batch(const design_options *d, const zmp_batch_options *bo);

#endif
