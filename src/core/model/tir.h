/* tir.h - Magic Formula tyre property files (.tir) and their pure lateral
 * force (doc/physics.md §18).
 *
 * Reads the MF-Tyre property files that suppliers and test labs deliver
 * (MF 5.2 / PAC2002, MF 6.1 / 6.2): sections in brackets, KEY = VALUE with
 * '$' comments and quoted strings, '!' comment lines, tables skipped,
 * case-insensitive keys, [UNITS] converted to SI (doc/config.md §9).  Of a
 * file only what the pure lateral force Fy0(alpha, Fz, gamma) needs is kept.
 *
 * Owns: nothing on the heap.  A zmp_tir is a value type (fixed arrays),
 * copied freely with the vehicle; tir_load() fills the caller's.  Every
 * function is pure and thread-safe.
 */
#ifndef ZMP_TIR_H
#define ZMP_TIR_H

#include <stddef.h>

#include "core/base/err.h"

/* The coefficients kept, by index into zmp_tir.c (the table in tir.c gives
 * each its file name, its default and the power of the angle unit it
 * carries).  Lateral coefficients, then the scaling factors. */
#define ZMP_TIR_COEFS(X) \
	X(PCY1) X(PDY1) X(PDY2) X(PDY3) X(PEY1) X(PEY2) X(PEY3) X(PEY4) X(PEY5) \
	X(PKY1) X(PKY2) X(PKY3) X(PKY4) X(PKY5) X(PKY6) X(PKY7) \
	X(PHY1) X(PHY2) X(PHY3) X(PVY1) X(PVY2) X(PVY3) X(PVY4) \
	X(PPY1) X(PPY2) X(PPY3) X(PPY4) X(PPY5) \
	X(LFZO) X(LMUY) X(LKY) X(LCY) X(LEY) X(LHY) X(LVY) X(LKYC) X(LGAY)

#define ZMP_TIR_ENUM(n) TIR_##n,
enum { ZMP_TIR_COEFS(ZMP_TIR_ENUM) TIR_NCOEF };
#undef ZMP_TIR_ENUM

/* Which equations the file's coefficients belong to. */
typedef enum {
	ZMP_TIR_MF52 = 0,   /* MF 5.2 / PAC2002: FITTYP 5, 6, 21, 52 */
	ZMP_TIR_MF6 = 1     /* MF 6.1 / 6.2: FITTYP 61, 62, with pressure terms */
} zmp_tir_form;

/* The side of the vehicle the file's tyre was measured on (TYRESIDE). */
typedef enum { ZMP_TIR_LEFT = 0, ZMP_TIR_RIGHT = 1 } zmp_tir_side;

typedef struct zmp_tir {
	int loaded;             /* 0: no file (the built-in tyre) */
	zmp_tir_form form;
	int fittyp;             /* as written; 0 when only PROPERTY_FILE_FORMAT said */
	zmp_tir_side side;
	double fnomin;          /* N */
	double nompres;         /* Pa; MF 6 only (0 for MF 5.2) */
	double inflpres;        /* Pa: the file's INFLPRES, or NOMPRES */
	double c[TIR_NCOEF];    /* SI (radians) */
} zmp_tir;

/* The file name of coefficient I ("PCY1"). */
const char *tir_coef_name(int i);

/* Read the property file PATH into *T.  Every bad file is an error
 * (ZMP_EINPUT, or ZMP_ESYSTEM when it cannot be read) naming PATH:LINE and
 * the key; *T is left untouched then. */
int tir_load(const char *path, zmp_tir *t, zmp_err *err);

/* The same from LEN bytes of TEXT, named FNAME in messages (the fuzz
 * harness and the tests use it). */
int tir_parse_text(const char *text, size_t len, const char *fname, zmp_tir *t,
                   zmp_err *err);

/* Pure lateral force Fy0 (N) of the file's tyre, in its own ISO-W axes and
 * on its own side (doc/physics.md §18.1): slip angle ALPHA (rad), load FZ
 * (N, > 0), inclination GAMMA (rad), inflation pressure P (Pa; MF 6 only).
 * When DFZ is not NULL it receives dFy0/dFz (a central difference, checked
 * by the tests against a Richardson-extrapolated one).  FZ <= 0: 0. */
double tir_fy0(const zmp_tir *t, double alpha, double fz, double gamma, double p,
               double *dfz);

/* The force on a wheel mounted on side SIDE of the vehicle, in that wheel's
 * ISO-W axes: the file's own tyre on its own side, the mirrored one
 * (-Fy0(-alpha, -gamma)) on the other (doc/physics.md §18.2). */
double tir_fy_side(const zmp_tir *t, zmp_tir_side side, double alpha, double fz,
                   double gamma, double p, double *dfz);

/* Cornering stiffness -dFy0/dalpha at alpha = 0, gamma = 0 (N/rad, positive
 * for a real tyre: the model's convention, doc/physics.md §18.2). */
double tir_cornering_stiffness(const zmp_tir *t, double fz, double p);

#endif
