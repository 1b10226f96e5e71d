/* measured.h - a measured log analysed like a model run: the
 * instrumented-vehicle path (doc/physics.md §15, doc/config.md §7).
 *
 * A test-track log (csvlog.h: CSV with units) gives the steer and either
 * y_zmp itself or the states eq. 3 needs; eq. 3 (zmp.h, the function the
 * model path uses) turns them into y_zmp with the config's mass
 * properties, track and bank, and the Welch H1 estimate (welch.h) gives
 * steer -> y_zmp with its coherence at the caller's grid frequencies.  The
 * file is streamed: memory is one line, five samples and one Welch
 * segment, whatever the log's length.
 *
 * Owns: a zmp_measured owns its points array (measured_free); the struct
 * itself is the caller's.  No terminal code; thread-safe (a designer may
 * run it on a worker thread).
 */
#ifndef ZMP_MEASURED_H
#define ZMP_MEASURED_H

#include <stddef.h>

#include "core/base/err.h"
#include "core/model/params.h"

/* Points whose coherence is below this are marked (and drawn apart). */
#define ZMP_MEASURED_COHERENCE_MIN 0.8

typedef struct zmp_measured_point {
	double freq_hz;
	int valid;             /* an estimate exists: the steer has power here */
	double re, im;         /* G = S_uy / S_uu, m/rad (0 when !valid) */
	double gain_db;        /* 20 log10 |G| (NAN when !valid) */
	double phase_deg;      /* unwrapped over the grid like a sweep's (NAN when !valid) */
	double coherence;      /* gamma^2 in [0, 1] (0 when !valid) */
	int low_coherence;     /* coherence < ZMP_MEASURED_COHERENCE_MIN, or !valid */
	/* y_cop's response from the logged wheel loads (zmp_measured.has_cop),
	 * as above: NAN and coherence 0 where there is no estimate */
	int cop_valid;
	double cop_gain_db, cop_phase_deg, cop_coherence;
} zmp_measured_point;

typedef struct zmp_measured {
	char file[4096];           /* the log, as given */
	char name[ZMP_NAME_MAX];   /* the config's vehicle, whose mass properties were used */
	zmp_test test;             /* the config's test (grid, bank, [measured]) */
	size_t samples;            /* lines of numbers read */
	double dt;                 /* sample interval, s */
	double duration_s;         /* (samples - 1) dt */
	size_t seglen;             /* Welch segment, samples (welch_seglen_for) */
	int segments;              /* Welch segments averaged */
	int handwheel;             /* the steer was the handwheel / steering_ratio */
	int y_zmp_logged;          /* y_zmp came from the log, not from eq. 3 */
	int roll_accel_derived;    /* roll_accel, yaw_accel differentiated (no column) */
	int yaw_accel_derived;
	zmp_ay_kind ay_kind;       /* as the config says */
	int has_cop;               /* the log has the four wheel loads fz_*: the
	                            * points carry y_cop's response too */
	int npoints;
	zmp_measured_point *points;
} zmp_measured;

/* Analyse the log PATH for vehicle V under test T (mass properties, T,
 * bank, steering_ratio, [measured] ay_kind, f_min) at the NF frequencies
 * FREQ_HZ (the baseline sweep's grid).  Returns 0, or -1 with ERR (class
 * ZMP_EINPUT: "FILE:LINE:COLUMN: what" for the text, "FILE:LINE: what" for a
 * log that is too short, lacks a channel or tips the vehicle over;
 * ZMP_ESYSTEM for I/O or memory); OUT is then empty. */
int measured_analyse(const char *path, const zmp_vehicle *v, const zmp_test *t,
                     const double *freq_hz, int nf, zmp_measured *out, zmp_err *err);

/* Deep copy; -1 on no memory (DST empty). */
int measured_copy(zmp_measured *dst, const zmp_measured *src);
void measured_free(zmp_measured *m);

/* The channels a log may have, for messages and docs: "time", "steer", ... */
extern const char *const zmp_measured_channels[];

#endif
