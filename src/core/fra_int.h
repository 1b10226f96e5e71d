/* fra_int.h - the FRA workspace, shared by the integrator path (fra.c) and
 * the closed-form path (fra_exact.c); not for other modules.
 *
 * Owns: everything in it; fra_ws_new() makes it, fra_ws_free() frees it.
 * One per worker thread, reused across frequencies, so no point allocates.
 */
#ifndef ZMP_FRA_INT_H
#define ZMP_FRA_INT_H

#include <gsl/gsl_min.h>
#include <gsl/gsl_odeiv2.h>

#include "core/fra.h"

struct zmp_fra_ws {
	int n, ncorr, dim;
	gsl_odeiv2_step *step, *step2;  /* step2: peak refinement, off the path */
	gsl_odeiv2_control *ctl;
	gsl_odeiv2_evolve *evo;
	double *z, *zprev, *zprev2, *zcur, *ztmp, *zerr, *x, *dx;
	double *wz1, *wz2;              /* the watch's last two step-end states */
	/* fra_exact.c: the peak's minimiser, and the kinks of one window
	 * (grown as cycles ask) */
	gsl_min_fminimizer *mn;
	double *kt;
	int ktcap;
};

/* The last three samples of every output, for the watch: both paths refine
 * a sampled local maximum of a watched margin at its parabola's vertex so
 * a lift between two samples is not missed (doc/physics.md §10.2). */
typedef struct fra_window {
	double t[3];
	double v[3][ZMP_FRA_MAX_OUT];
	int ns;
} fra_window;

/* Push the sample (T, Y[0..NOUT)), dropping the oldest of three. */
void fra_window_push(fra_window *w, double t, const double *y, int nout);

/* Output J's window (three samples) holds a local maximum in (LO, HI) with
 * a concave parabola whose vertex lies inside it: 1 and *TV, else 0. */
int fra_window_vertex(const fra_window *w, int j, double lo, double hi, double *tv);

#endif
