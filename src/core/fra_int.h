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
	int n, dim;
	gsl_odeiv2_step *step, *step2;  /* step2: peak refinement, off the path */
	gsl_odeiv2_control *ctl;
	gsl_odeiv2_evolve *evo;
	double *z, *zprev, *zprev2, *zcur, *ztmp, *zerr, *x, *dx;
	/* fra_exact.c: the peak's minimiser, and the kinks of one window
	 * (grown as cycles ask) */
	gsl_min_fminimizer *mn;
	double *kt;
	int ktcap;
};

#endif
