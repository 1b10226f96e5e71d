/* design.h - design analyses over a configuration: sensitivity, constrained
 * optimisation and fitting the model to a measured frequency response
 * (doc/physics.md §17, doc/output.md §8).
 *
 * Every analysis works on copies of the caller's config: edits go through
 * config_set() (so every bound and relation of doc/config.md applies, as
 * for --set), each edited copy is swept by the ordinary engine (sweep.h)
 * and its metrics read from the one results structure (results.h).  No
 * terminal code; progress and cancel are optional (from the caller's
 * thread: every analysis here is blocking).
 *
 * Owns: a zmp_design (design_free) owns its three optional blocks and
 * their arrays; zmp_results may carry one (results.h: `design`), freed by
 * results_free().  The caller's config is never changed.
 */
#ifndef ZMP_DESIGN_H
#define ZMP_DESIGN_H

#include <stdatomic.h>

#include "core/config/config.h"
#include "core/base/err.h"
#include "core/analysis/results.h"

/* ---- metrics --------------------------------------------------------- */

/* The metric space: every zmp_metric_names key (index 0 .. ZMP_NMETRICS-1)
 * and then "ssf" (derived). */
#define DESIGN_NMETRICS (ZMP_NMETRICS + 1)
#define DESIGN_METRIC_SSF ZMP_NMETRICS
/* Index of NAME, or -1. */
int design_metric_index(const char *name);
const char *design_metric_name(int id);
/* The six headline metrics of the sensitivity, in output order: the
 * refined peak gain and notch frequency (doc/physics.md §17.1), roll
 * frequency, critical steer, ssf, y_cop's peak gain. */
#define DESIGN_NHEAD 6
extern const int design_head[DESIGN_NHEAD];
/* 1 if a --band restricts metric ID (the gain metrics and where they are:
 * dc/peak/notch gain and frequency, grid and refined, cop_dc/cop_peak,
 * the linear critical steer and its frequency). */
int design_metric_banded(int id);
/* Metric ID of R; BAND (NULL: the whole grid) restricts a banded metric to
 * the grid points with BAND[0] <= f <= BAND[1].  NAN where it has none. */
double design_metric(const zmp_vehicle_result *r, int id, const double *band);

/* ---- evaluation ------------------------------------------------------ */

typedef void (*design_progress_fn)(void *ctx, int done, int total);

typedef struct design_ctl {
	int simulated;            /* full sweeps (else the analytic preview) */
	int nthreads;             /* for simulated sweeps; <= 0: all processors */
	const atomic_int *cancel; /* NULL: none; checked between evaluations */
	design_progress_fn progress;
	void *progress_ctx;
	int max_iter;             /* design_fit's iteration limit; <= 0: its own (200) */
} design_ctl;

/* Sweep C (analytic preview only unless CTL->simulated) into OUT (the
 * caller frees it with results_vehicle_free).  0 or -1 with ERR. */
int design_evaluate(const zmp_config *c, const design_ctl *ctl, zmp_vehicle_result *out,
                    zmp_err *err);
/* The same, with the refined peak and notch (doc/physics.md §4.10) of the
 * grid points in BAND (NULL: none beyond the whole grid's) made too, so
 * design_metric() over BAND has them. */
int design_evaluate_band(const zmp_config *c, const design_ctl *ctl, const double *band,
                         zmp_vehicle_result *out, zmp_err *err);

/* A number with a unit as --set takes it ("50000", "50 kN*m/rad" is not a
 * unit; "70000 N*m/rad", "2 deg"), for key KEY of C: a bare number is in
 * the unit the key shows.  Into *SI.  0 or -1 with ERR ("KEY: ..."). */
int design_parse_value(const zmp_config *c, const char *key, const char *text, double *si,
                       zmp_err *err);
/* Set KEY of C to SI (written in the unit the key shows).  0 or -1. */
int design_set_si(zmp_config *c, const char *key, double si, zmp_err *err);

/* ---- sensitivity ----------------------------------------------------- */

typedef struct design_sens_row {
	char key[ZMP_NAME_MAX + 32];
	double value;                 /* SI */
	const char *unit;             /* SI unit name ("" none) */
	double effects[DESIGN_NHEAD]; /* metric change for +1 % (NAN: none) */
	/* "central"; "forward"/"backward" where one side of the step is out
	 * of the key's bounds (then the one-sided difference) */
	const char *difference;
	double rank;                  /* largest |effect| relative to the
	                               * metric's largest over all keys */
} design_sens_row;

typedef struct design_skip {
	char key[ZMP_NAME_MAX + 32];
	char reason[256];
} design_skip;

typedef struct zmp_sensitivity {
	int simulated;
	double step_percent;          /* 1 */
	int nrows;
	design_sens_row *rows;        /* ranked, largest first */
	int nskipped;
	design_skip *skipped;
	double base[DESIGN_NHEAD];    /* the metrics at the config's values */
} zmp_sensitivity;

/* Every numeric [vehicle], [tyre] and payload key of C (name and the
 * integer keys aside).  Keys that cannot be perturbed (value 0, or both
 * sides out of bounds) are listed in SKIPPED with the reason.  Returns a
 * new block, or NULL with ERR. */
zmp_sensitivity *design_sensitivity(const zmp_config *c, const design_ctl *ctl, zmp_err *err);

/* ---- optimisation ---------------------------------------------------- */

#define DESIGN_MAX_FREE 16
#define DESIGN_MAX_CONSTRAINTS 16

typedef struct design_freekey {
	char key[ZMP_NAME_MAX + 32];
	double lo, hi;                /* SI */
} design_freekey;

typedef struct design_constraint {
	char expr[128];               /* as given, white space removed */
	int metric;
	int ge;                       /* 1: metric >= bound, 0: <= */
	double bound;
	double value;                 /* at the optimum */
	int active;                   /* binding (within 1e-3 relative) or violated */
} design_constraint;

typedef struct design_problem {
	int metric;                   /* objective */
	int maximise;
	int has_band;
	double band[2];               /* Hz */
	int nfree;
	design_freekey free[DESIGN_MAX_FREE];
	int ncons;
	design_constraint cons[DESIGN_MAX_CONSTRAINTS];
	int max_evaluations;          /* <= 0: 400 per free key */
} design_problem;

/* "min:METRIC" / "max:METRIC" into P.  0 or -1 with ERR. */
int design_parse_objective(design_problem *p, const char *text, zmp_err *err);
/* "KEY=LO..HI" (values as design_parse_value) for C.  0 or -1. */
int design_parse_free(design_problem *p, const zmp_config *c, const char *text,
                      zmp_err *err);
/* "METRIC>=X" or "METRIC<=X" (white space allowed).  0 or -1. */
int design_parse_constraint(design_problem *p, const char *text, zmp_err *err);
/* "F1..F2" (Hz, or with a frequency unit).  0 or -1. */
int design_parse_band(design_problem *p, const char *text, zmp_err *err);
/* A fit's iteration limit, "N" with 1 <= N <= DESIGN_MAX_ITER, into *N (may
 * be NULL: only checked).  0 or -1. */
#define DESIGN_MAX_ITER 100000
int design_parse_iterations(const char *text, int *n);

typedef struct zmp_optimisation {
	char objective[64];           /* "min:peak_gain_db" */
	int has_band;
	double band[2];
	int nfree;
	design_freekey free[DESIGN_MAX_FREE];
	double start[DESIGN_MAX_FREE], optimum[DESIGN_MAX_FREE];   /* SI */
	double objective_start, objective_value;
	int ncons;
	design_constraint cons[DESIGN_MAX_CONSTRAINTS];
	int evaluations, refused;     /* refused: parameter sets the engine refused */
	int converged, feasible;
	double violation;             /* the least total relative violation seen */
	char variant_file[4096];      /* "" none */
	/* the objective after each evaluation, for the history plot (NAN where
	 * a constraint was violated or the engine refused the set) */
	int nhistory;
	double *history;
} zmp_optimisation;

/* Minimise (or maximise) P's objective over its free keys from C's values
 * (a start outside a key's bounds is an input error).  Returns a new block
 * (also when infeasible: feasible = 0, violation the least seen), or NULL
 * with ERR.  *BEST, if non-NULL, receives a copy of C at the optimum (the
 * caller frees it). */
zmp_optimisation *design_optimise(const zmp_config *c, const design_problem *p,
                                  const design_ctl *ctl, zmp_config **best, zmp_err *err);

/* ---- fitting --------------------------------------------------------- */

/* A measured frequency response: G = y_zmp per rad of road-wheel steer
 * (m/rad) and its coherence at N frequencies.  Arrays are the caller's. */
typedef struct zmp_frf {
	int n;
	const double *freq_hz, *re, *im, *coherence;
} zmp_frf;

typedef struct zmp_fit {
	int nkeys;
	char keys[DESIGN_MAX_FREE][ZMP_NAME_MAX + 32];
	double start[DESIGN_MAX_FREE], value[DESIGN_MAX_FREE], stderr_[DESIGN_MAX_FREE];
	double residual;              /* sqrt(weighted SSR / (2 N - p)), m/rad */
	int iterations, converged;
	/* the measured and fitted responses at the measured frequencies, for
	 * the Bode plot (owned) */
	int n;
	double *freq_hz, *meas_re, *meas_im, *coherence, *model_re, *model_im;
} zmp_fit;

/* Fit KEYS of C so that the model's analytic response matches M (weights:
 * the coherence).  Returns a new block (converged = 0 when the trust
 * region stopped without converging: the last estimate), or NULL with ERR.
 * *BEST as for design_optimise. */
zmp_fit *design_fit(const zmp_config *c, const char *const *keys, int nkeys,
                    const zmp_frf *m, const design_ctl *ctl, zmp_config **best,
                    zmp_err *err);

/* The same with the target from the measured log LOG (measured.h: Welch
 * H1 of steer -> y_zmp on C's grid; the points where the steer has power,
 * weighted by their coherence).  Errors of the log are its FILE:LINE
 * messages. */
zmp_fit *design_fit_log(const zmp_config *c, const char *const *keys, int nkeys,
                        const char *log, const design_ctl *ctl, zmp_config **best,
                        zmp_err *err);

/* ---- the block results carry ----------------------------------------- */

typedef struct zmp_design {
	zmp_sensitivity *sens;
	zmp_optimisation *opt;
	zmp_fit *fit;
} zmp_design;

void design_sensitivity_free(zmp_sensitivity *s);
void design_optimisation_free(zmp_optimisation *o);
void design_fit_free(zmp_fit *f);
void design_free(zmp_design *d);
/* A deep copy of D (NULL D: NULL with 0); -1 on no memory (*OUT NULL). */
int design_copy(const zmp_design *d, zmp_design **out);

/* Write a variant of BASE's file to PATH: "include = BASE" and only the
 * keys in KEYS (their values from VAL), after the comment lines HOW (each
 * line without "# ", may be NULL).  Atomic (config_save); loaded back and
 * checked first.  0 or -1 with ERR (nothing written). */
int design_write_variant(const zmp_config *base, const zmp_config *val,
                         const char *const *keys, int nkeys, const char *how,
                         const char *path, zmp_err *err);

#endif
