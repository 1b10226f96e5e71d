/* batch.h - the headless front end: load, sweep, print (doc/output.md §2).
 *
 * Owns: nothing beyond the call; reads the options, prints results to stdout
 * or --output (atomically), messages to stderr.  Returns the exit status:
 * 0 done, 1 a computation failed (or gnuplot failed to render an export),
 * 2 bad usage/input, an unusable parameter set, or an export refused.
 *
 * --trace F prints the time history at F (traceout.h) instead of the sweep,
 * which then is not run unless --export needs it.  --export DIR writes the
 * export (export.h) with a trace at F, or by default at the baseline's
 * critical_freq_hz; the export comes before the printing, so a failed
 * export leaves stdout empty.
 */
#ifndef ZMP_BATCH_H
#define ZMP_BATCH_H

#include "report/results_out.h"

typedef struct zmp_batch_options {
	const char *load;
	const char *variant;
	const char *output;      /* NULL: stdout */
	const char **sets;       /* "KEY=VALUE", applied to the baseline */
	int nsets;
	zmp_format format;
	int check;               /* validate and print derived values only */
	int nthreads;            /* <= 0: one per online processor */
	const char *export_dir;  /* --export DIR: also write a design-review export */
	int force;               /* --force: replace a non-empty export folder */
	int trace;               /* --trace given: print the time history instead */
	double trace_hz;         /* its frequency (Hz, > 0) */
	int trace_chirp;         /* --trace chirp: the chirp's whole record instead */
	const double *amplitudes;   /* --amplitudes: the family's, rad */
	int namplitudes;
	int critical;            /* --critical: the simulated critical steer */
	const char *measured;    /* --measured LOG: a measured log beside the baseline */
	int manoeuvre;           /* --manoeuvre NAME: ZMP_MAN_* + 1; 0 none */
	int tip_up;              /* --tip-up */
	int tyre_curve;          /* --tyre-curve: the tyres over slip instead */
	const double *fz;        /* --fz: its loads (N), nfz of them; 0: the defaults */
	int nfz;
	const double *camber;    /* --camber: its cambers (rad) */
	int ncamber;
	int fmvss126;            /* --fmvss126: the FMVSS 126 series */
} zmp_batch_options;

int batch_run(const zmp_batch_options *o);

/* --tyre-curve (tyre_run.c): the curves of doc/output.md §10; the exit
 * status.  batch_tyre_list() reads one --fz / --camber list (OPT "fz" or
 * "camber") into OUT (SI, at most MAX): the count, or -1 said on stderr. */
int batch_tyre_curve(const zmp_batch_options *o);
int batch_tyre_list(const char *opt, const char *arg, double *out, int max);

/* --manoeuvre NAME, --tip-up (manoeuvre_run.c): both vehicles' runs into
 * RES->manoeuvre (and their names into RES's vehicles), no sweep.  0 or -1
 * with ERR (ZMP_ECOMPUTE: a run failed or refused). */
struct zmp_config;
/* --manoeuvre NAME (or --tip-up: NAME NULL) into O: -1 to go on, else the
 * exit status of a bad NAME (2, said on stderr). */
int batch_manoeuvre_option(zmp_batch_options *o, const char *name);
int batch_manoeuvres(const struct zmp_config *base, const struct zmp_config *var,
                     const zmp_batch_options *o, zmp_results *res, zmp_err *err);
/* --set KEY=VALUE... (ARGS, N of them) applied to C, validated together;
 * 0 or -1 with ERR ("--set: KEY: why").  Shared with design_run.c. */
struct zmp_config;
struct zmp_err;
int batch_apply_sets(struct zmp_config *c, const char *const *args, int n,
                     struct zmp_err *err);

/* The shared ends of a batch run (design_run.c's too), each returning the
 * exit status:
 * - batch_fail: ERR on stderr as "zmptui: MESSAGE"; 1 for ZMP_ECOMPUTE,
 *   else 2;
 * - batch_emit: what PRINT writes (its CTX), to o->output atomically (all
 *   or nothing) or to stdout, a write error named;
 * - batch_export: --export o->export_dir of RES with BASE's (and VAR's)
 *   config and the traces BT, VT (either may be NULL), the outcome (a
 *   failed render, a note) said on stderr. */
struct zmp_err;
struct zmp_trace;
typedef int (*batch_print_fn)(FILE *fp, const zmp_batch_options *o, const void *ctx);
int batch_fail(const struct zmp_err *err);
int batch_emit(const zmp_batch_options *o, batch_print_fn print, const void *ctx,
               struct zmp_err *err);
int batch_export(const zmp_batch_options *o, const struct zmp_config *base,
                 const struct zmp_config *var, const zmp_results *res,
                 const struct zmp_trace *bt, const struct zmp_trace *vt,
                 struct zmp_err *err);

/* --list-keys: every key --set (and the designer's :set) takes for LOAD,
 * one a line, in the designer's order ([vehicle], payload.NAME.KEY, [test]);
 * LOAD NULL: the bundled baseline's, which are every file's (no payloads).
 * For shell completion.  Returns the exit status (2: LOAD does not load). */
int batch_list_keys(const char *load);

#endif
