/* manoeuvre_int.h - what manoeuvre.c (the steer histories) and
 * manoeuvre_sim.c (the simulation) share; not for other modules.
 *
 * Owns: a man_plan is its caller's (on the stack, never copied: SEG points
 * into it, or for a profile at its own array, freed by man_plan_free).
 */
#ifndef ZMP_MANOEUVRE_INT_H
#define ZMP_MANOEUVRE_INT_H

#include "core/analysis/manoeuvre.h"
#include "core/model/model.h"
#include "core/model/zmp.h"

typedef enum { SEG_LIN, SEG_SINE } man_segtype;
/* What may end a segment before its duration: sis's |a_Gy| reaching
 * LEVEL, the fishhook dwell's |roll rate| falling to LEVEL. */
typedef enum { EV_NONE, EV_AY, EV_ROLL_RATE } man_segevent;

/* One closed-form piece of the steer above the trim, in its own time tau
 * from its start: s0 + slope tau, or amp sin(w tau + phase). */
typedef struct man_seg {
	man_segtype type;
	double dur;              /* s; an event may end it earlier */
	double s0, slope;
	double amp, w, phase;
	man_segevent ev;
	double level;
	int ends_run;            /* the event ends the whole run (sis) */
} man_seg;

#define MAN_MAX_SEGS 8

typedef struct man_plan {
	int n;
	man_seg *seg;            /* FIXED, or a profile's heap array */
	double *seg_end;         /* when each segment ended (man_simulate) */
	int dwell_seg;           /* fishhook: which segment is the dwell (else 0) */
	/* filled by man_simulate */
	double event_steer;      /* steer above the trim at an ends_run event; NAN none */
	double max_ay;           /* max |a_Gy| seen, m/s^2 */
	man_seg fixed[MAN_MAX_SEGS];
	double fixed_end[MAN_MAX_SEGS];
} man_plan;

/* The plan of a steer profile (doc/physics.md §16.1): the CSV FILE read
 * with csvlog.h, a ramp between every two samples; RATIO turns a handwheel
 * column into road wheel; a road-wheel steer past LIMIT ([test]
 * steer_limit), not finite, or a ramp whose slope is not finite is
 * refused.  0, or -1 with ERR (ZMP_EINPUT: the file's FILE:LINE[:COLUMN]
 * message). */
int man_profile_plan(const char *file, double ratio, double limit, man_plan *pl,
                     double *peak, zmp_err *err);
void man_plan_free(man_plan *pl);

void man_build_plan(zmp_manoeuvre_kind kind, const zmp_manoeuvres *mp, double ratio,
                    double A, double steer_limit, man_plan *pl);
double man_seg_steer(const man_seg *s, double tau);
int man_model(const zmp_vehicle *v, const zmp_test *t, double U, zmp_model *m, zmp_body *b,
              zmp_err *err);

/* ISO 7401's block of the step R (amplitude A rad above the trim, reached
 * at road-wheel RATE rad/s; RATIO: handwheel per road wheel) into O
 * (doc/physics.md §19.3). */
void man_iso7401(const zmp_manoeuvre_result *r, double A, double rate, double ratio,
                 zmp_iso7401 *o);
/* FMVSS 126's checks of the sine-dwell R of road-wheel amplitude A (rad)
 * under MP (doc/physics.md §19.4): A_DEG the series' A (handwheel deg at
 * 0.3 g; NAN: responsiveness not judged), LIMIT_M the displacement limit,
 * C = (m_s/m) h_s (the CG's sway over the roll angle).  0, or -1 (no
 * memory). */
int man_fmvss126_run(const zmp_manoeuvre_result *r, const zmp_manoeuvres *mp, double ratio,
                     double A, double a_deg, double limit_m, double c, zmp_fmvss126_run *o);
/* The displacement limit of FMVSS 126 for V (its gvwr, else its folded
 * mass M, kg), and the GVWR taken, in *GVWR. */
double man_fmvss126_limit(const zmp_vehicle *v, double m, double *gvwr);

/* Simulate PL from M's trim; OUT gets the events, the margin and, with
 * KEEP, the history at O's sample rate.  0, or -1 with ERR (a failed
 * evaluation, a tipped-over ZMP denominator, cancel). */
int man_simulate(const zmp_model *m, const zmp_body *b, const zmp_test *t, man_plan *pl,
                 const zmp_manoeuvre_opts *o, int keep, zmp_manoeuvre_result *out,
                 zmp_err *err);

#endif
