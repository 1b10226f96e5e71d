/* tyrecurve.h - a tyre's lateral force over slip, for --tyre-curve and the
 * designer's tyre view (doc/physics.md §18.4, doc/output.md §10).
 *
 * Each curve is one axle's tyre at one load and one camber, in the ISO-W
 * axes of its property file and on the file's own side (what MFeval or
 * MF-Tyre print for that file); an axle without a file gives the built-in
 * tyre's curve (doc/physics.md §8.1) in the same axes, on the left side.
 *
 * Owns: tyre_curves() fills a zmp_tyre_curves whose array the caller frees
 * with tyre_curves_free().  Pure otherwise.
 */
#ifndef ZMP_TYRECURVE_H
#define ZMP_TYRECURVE_H

#include "core/base/err.h"
#include "core/model/params.h"

/* slip -20 .. 20 deg in 0.5 deg steps */
#define ZMP_TC_NPTS 81
#define ZMP_TC_SLIP_MAX_DEG 20.0
#define ZMP_TC_STEP_DEG 0.5
#define ZMP_TC_LIST_MAX 16

typedef struct zmp_tyre_curve {
	int axle;                    /* 0 front, 1 rear */
	const char *file;            /* the property file (points into the
	                              * vehicle given), NULL: the built-in tyre */
	double fz;                   /* N */
	double camber;               /* rad, ISO-W inclination */
	double slip[ZMP_TC_NPTS];    /* rad */
	double fy[ZMP_TC_NPTS];      /* N */
} zmp_tyre_curve;

typedef struct zmp_tyre_curves {
	int n;
	zmp_tyre_curve *c;           /* heap, n of them */
} zmp_tyre_curves;

/* One axle's tyre in ISO-W on its file's side: its force at slip ALPHA,
 * load FZ, camber GAMMA (the built-in tyre ignores camber). */
double tyre_force_w(const zmp_vehicle *v, int axle, double alpha, double fz, double gamma);

/* The static wheel load of axle AX (N): the vehicle as loaded, flat road. */
double tyre_static_load(const zmp_vehicle *v, int axle);

/* Curves for both axles at each of the NFZ loads FZ (NULL: 0.5, 1, 1.5 x
 * the axle's static wheel load) and each of the NCAM cambers CAM (rad;
 * NULL: 0), axle by axle, then load, then camber.  0 or -1 with ERR. */
int tyre_curves(const zmp_vehicle *v, const double *fz, int nfz, const double *cam,
                int ncam, zmp_tyre_curves *out, zmp_err *err);
void tyre_curves_free(zmp_tyre_curves *tc);

/* At axle AX's static wheel load and zero camber: the cornering stiffness
 * of one tyre (-dFy/dalpha at 0, N/rad) and its peak friction (the largest
 * |Fy| / Fz over the curve's slip range). */
void tyre_axle_stats(const zmp_vehicle *v, int axle, double *stiffness, double *peak_mu);

#endif
