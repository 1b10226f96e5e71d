/* fra_int.h - the FRA workspace, shared by the integrator path (fra.c) and
 * the closed-form path (fra_exact.c); not for other modules.
 *
 * Owns: everything in it; fra_ws_new() makes it, fra_ws_free() frees it.
 * One per worker thread, reused across frequencies, so no point allocates.
 */
#ifndef ZMP_FRA_INT_H
#define ZMP_FRA_INT_H

#include <math.h>
#include <string.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_odeiv2.h>

#include "core/response/fra.h"
#include "core/base/vertex.h"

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
	/* fra.c: a run's state saved for its settle extension
	 * (zmp_fra_opts.extend), made on first use */
	struct fra_ckpt *ck;
};

/* The last three samples of every output, for the watch: both paths refine
 * a sampled local maximum of a watched margin at its parabola's vertex so
 * a lift between two samples is not missed (doc/physics.md §10.2).  A ring:
 * every evaluation of the exact path pushes a sample, so a push copies one
 * sample, not three. */
typedef struct fra_window {
	double t[3];
	double v[3][ZMP_FRA_MAX_OUT];
	double top[3];   /* per slot: the largest watched output (outputs from
	                  * the push's NC on), so that a sample with every
	                  * margin below half its level is passed over at once */
	int ns;      /* samples held, 0..3 */
	int head;    /* slot of the oldest */
} fra_window;

/* The slot of the I-th oldest sample held (0 .. ns-1). */
static inline int
fra_window_slot(const fra_window *w, int i)
{
	int k = w->head + i;
	return k >= 3 ? k - 3 : k;
}

/* Push the sample (T, Y[0..NOUT)), dropping the oldest of three; outputs
 * NC.. are the watched ones. */
static inline void
fra_window_push(fra_window *w, double t, const double *y, int nout, int nc)
{
	int k, j;
	double top = -HUGE_VAL;

	if (w->ns == 3) {
		k = w->head;
		w->head = w->head == 2 ? 0 : w->head + 1;
	} else {
		k = fra_window_slot(w, w->ns++);
	}
	w->t[k] = t;
	memcpy(w->v[k], y, nout * sizeof(double));
	for (j = nc; j < nout; j++)
		if (y[j] > top)
			top = y[j];
	w->top[k] = top;
}

/* The largest watched output of the middle sample of three (-inf before). */
static inline double
fra_window_mid_top(const fra_window *w)
{
	return w->ns < 3 ? -HUGE_VAL : w->top[fra_window_slot(w, 1)];
}

/* The sample before the newest: 1 with its time and outputs, or 0 when
 * fewer than two are held. */
static inline int
fra_window_prev(const fra_window *w, double *t, const double **y)
{
	int k;

	if (w->ns < 2)
		return 0;
	k = fra_window_slot(w, w->ns - 2);
	*t = w->t[k];
	*y = w->v[k];
	return 1;
}

/* Output J's window (three samples) holds a local maximum in (LO, HI) with
 * a concave parabola whose vertex lies inside it: 1 and *TV, else 0.
 * Inline, the middle sample tested first: nearly every call ends there. */
static inline int
fra_window_vertex(const fra_window *w, int j, double lo, double hi, double *tv)
{
	double tt[3], yy[3];
	int a, b, c;

	if (w->ns < 3)
		return 0;
	b = fra_window_slot(w, 1);
	yy[1] = w->v[b][j];
	if (!(yy[1] > lo && yy[1] < hi))
		return 0;
	a = w->head;
	c = fra_window_slot(w, 2);
	tt[0] = w->t[a], tt[1] = w->t[b], tt[2] = w->t[c];
	yy[0] = w->v[a][j], yy[2] = w->v[c][j];
	return zmp_vertex3(tt, yy, tv, NULL);
}

/* The watch's bookkeeping, both paths: outputs NC.. are the NWATCH watched
 * margins; MAX[k] their largest so far, FIRST[k] (-1 until then) when each
 * first reached 1, interpolated linearly from the previous sample
 * (T_PREV, Y_PREV; NULL: none). */
void fra_watch_note(int nwatch, int nc, double *first, double *max, double t,
                    const double *y, double t_prev, const double *y_prev);

#endif
