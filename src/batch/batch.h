/* batch.h - the headless front end: load, sweep, print (SPEC 7 contract).
 *
 * Owns: nothing beyond the call; reads the options, prints results to stdout
 * or --output (atomically), messages to stderr.  Returns the exit status:
 * 0 done, 1 a computation failed, 2 bad usage/input or an unusable
 * parameter set.
 */
#ifndef ZMP_BATCH_H
#define ZMP_BATCH_H

#include "output.h"

typedef struct zmp_batch_options {
	const char *load;
	const char *variant;
	const char *output;      /* NULL: stdout */
	const char **sets;       /* "KEY=VALUE", applied to the baseline */
	int nsets;
	zmp_format format;
	int check;               /* validate and print derived values only */
	int nthreads;            /* <= 0: one per online processor */
} zmp_batch_options;

int batch_run(const zmp_batch_options *o);

#endif
