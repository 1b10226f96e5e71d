/* exact.h - closed-form propagation of a linear system under sinusoidal
 * input (doc/physics.md §7).
 *
 * For dz/dt = F z + G u_amp sin(w t), z(0) = 0 (z the deviation from the
 * trim), the state is known at any time:
 *
 *     z(t) = u_amp Im(X e^{jwt}) + sum_k c_k e^{lambda_k t} v_k,
 *     X = (jw I - F)^-1 G,   sum_k c_k v_k = -u_amp Im(X)
 *
 * with lambda_k, v_k the eigenpairs of F.  The eigen-decomposition is made
 * once (exact_new) and shared read-only by every frequency and thread; a
 * frequency's X and c (exact_point) cost one complex solve each.  Evaluating
 * z(t) costs one sincos and one complex exponential per mode that is still
 * alive, whatever t is: there is no step control and no error growth.
 *
 * A matrix whose eigenvectors are (nearly) dependent (a defective or almost
 * defective F, e.g. a critically damped mode) cannot be propagated this way
 * to working accuracy: exact_new refuses it, and the caller integrates.
 *
 * Owns: a zmp_exact (exact_new / exact_free), which also holds the
 * Gauss-Legendre table the exact FRA uses.  zmp_exact_pt is a plain value.
 */
#ifndef ZMP_EXACT_H
#define ZMP_EXACT_H

#include <complex.h>

#include "core/base/err.h"

#define ZMP_EXACT_MAX_STATE 16
#define ZMP_EXACT_GL_MAX 16      /* the most nodes exact_gl_order() gives */

typedef struct zmp_exact zmp_exact;

/* One frequency's closed form. */
typedef struct zmp_exact_pt {
	int n;
	double w;                                /* rad/s */
	double u_amp;
	double xr[ZMP_EXACT_MAX_STATE];          /* u_amp Re X */
	double xi[ZMP_EXACT_MAX_STATE];          /* u_amp Im X */
	double complex c[ZMP_EXACT_MAX_STATE];   /* modal coefficients of the transient */
	double cmag[ZMP_EXACT_MAX_STATE];        /* the time after which mode k no
	                                          * longer changes a double (-1: it
	                                          * never counts on its own) */
	/* The modes that count (a conjugate pair once), in order, and the
	 * transient's weights in real arithmetic: mode m adds
	 * Re(e^{lambda t}) wr[m][i] - Im(e^{lambda t}) wi[m][i] to z[i]
	 * (w = pair factor x c_k v_k,i), so a state costs no complex product. */
	int nmode;
	int mode[ZMP_EXACT_MAX_STATE];
	double wr[ZMP_EXACT_MAX_STATE][ZMP_EXACT_MAX_STATE];
	double wi[ZMP_EXACT_MAX_STATE][ZMP_EXACT_MAX_STATE];
} zmp_exact_pt;

/* e^{lambda t} of a point's modes (pt->mode order), 0 for a mode dead at
 * T: the factors exact_state_ex takes. */
typedef struct zmp_exact_ex {
	double re[ZMP_EXACT_MAX_STATE], im[ZMP_EXACT_MAX_STATE];
} zmp_exact_ex;

/* F row-major n x n, G n.  NULL with ERR (ZMP_ECOMPUTE) when F has no
 * well-conditioned eigenbasis or the eigensolver fails. */
zmp_exact *exact_new(int n, const double *F, const double *G, zmp_err *err);
void exact_free(zmp_exact *e);

/* The closed form at W (rad/s) for input amplitude U_AMP.  0, or -1 with ERR
 * when jw I - F is singular (w at an undamped eigenvalue). */
int exact_point(const zmp_exact *e, double w, double u_amp, zmp_exact_pt *pt,
                zmp_err *err);

/* z(t), the deviation from the trim, given sin(w t) and cos(w t). */
void exact_state(const zmp_exact *e, const zmp_exact_pt *pt, double t,
                 double sn, double cs, double *z);

/* The modes' factors at T (one exp and sincos per live mode). */
void exact_modes(const zmp_exact *e, const zmp_exact_pt *pt, double t, zmp_exact_ex *ex);

/* The modes' factors at T + TAU from those at T, when TAU is one of a few
 * offsets used again and again (the quadrature nodes of a quarter period):
 * ROT is exact_modes at TAU.  A mode dead at T stays dead. */
void exact_modes_shift(const zmp_exact_pt *pt, const zmp_exact_ex *at_t,
                       const zmp_exact_ex *rot, zmp_exact_ex *out);

/* z from sin(w t), cos(w t) and the modes' factors at t: exact_state split
 * so that a caller can make the factors by exact_modes_shift. */
void exact_state_ex(const zmp_exact_pt *pt, double sn, double cs,
                    const zmp_exact_ex *ex, double *z);

/* A bound on the transient's share of the response at T: the largest, over
 * the states, of sum_k |c_k v_k,i| e^{Re lambda_k t} over the state's
 * periodic amplitude.  It falls from about 1 at the trim to 0. */
double exact_transient_share(const zmp_exact *e, const zmp_exact_pt *pt, double t);

/* One component of z(t) (the kink search needs only the roll). */
double exact_state_one(const zmp_exact *e, const zmp_exact_pt *pt, double t,
                       int k);

/* The Gauss-Legendre rule of the exact FRA on [A, B]: node I (0..order-1),
 * nodes ascending.  exact_gl_order() is the rule's number of nodes. */
int exact_gl_order(const zmp_exact *e);
void exact_gl_node(const zmp_exact *e, double a, double b, int i, double *t,
                   double *wt);

#endif
