/* units.h - numbers with units, as the .cfg format writes them
 * (doc/config.md §1).
 *
 * Owns: a static unit table; no heap.  Parsing is locale-independent (C
 * locale rules whatever setlocale() says) and refuses NaN, inf, hex floats,
 * overflow and trailing garbage.
 */
#ifndef ZMP_UNITS_H
#define ZMP_UNITS_H

#include <stddef.h>

/* One degree in radians: the factor of the keys that are degrees without a unit. */
#define ZMP_DEG (3.14159265358979323846 / 180.0)

/* Longest unit spelling plus its NUL (units are short: "N*m*s/deg"). */
#define ZMP_UNIT_MAX 24

typedef enum {
	ZMP_Q_NONE = 0,      /* dimensionless: points, settle, cycles, tolerance */
	ZMP_Q_MASS,          /* kg, g, t, lb */
	ZMP_Q_LENGTH,        /* m, cm, mm, in, ft */
	ZMP_Q_ANGLE,         /* rad, deg */
	ZMP_Q_SPEED,         /* m/s, km/h, mph */
	ZMP_Q_FREQUENCY,     /* Hz, rad/s */
	ZMP_Q_INERTIA,       /* kg*m^2, lb*ft^2 */
	ZMP_Q_CORNERING,     /* N/rad, N/deg */
	ZMP_Q_ROLL_STIFFNESS,/* N*m/rad, N*m/deg */
	ZMP_Q_ROLL_DAMPING,  /* N*m*s/rad, N*m*s/deg */
	/* Time-domain quantities: manoeuvre keys, sweep_time, log columns */
	ZMP_Q_TIME,          /* s, ms, min */
	ZMP_Q_ANGULAR_RATE,  /* rad/s, deg/s */
	ZMP_Q_ANGULAR_ACCEL, /* rad/s^2, deg/s^2 */
	ZMP_Q_ACCEL,         /* m/s^2, g (standard gravity) */
	ZMP_Q_FORCE,         /* N, kN, lbf */
	ZMP_Q_PRESSURE       /* Pa, kPa, bar, psi: tyre inflation */
} zmp_quantity;

/* The SI unit's spelling for a quantity ("kg", "m", "rad", ...; "" for NONE). */
const char *units_si_name(zmp_quantity q);

/* Factor that converts a value in UNIT to SI for quantity Q.  UNIT may be
 * any accepted spelling (doc/config.md §1): the table's ("N*m/deg"), one
 * with another product separator ("N.m/deg", "N-m/deg", "N m/deg", a middle
 * dot), run together ("Nm/deg", "Nms/deg", "kgm^2"), the degree sign and
 * superscript two, or an alias ("kph", "kmh", "km/hr", "lbs", "mi/h",
 * "Nm/(rad/s)").  Case matters: "KG" is unknown.
 * Returns 0 and sets *factor, or -1 if UNIT is unknown or of another kind
 * (then *kind_of_unit, if non-NULL, names the kind UNIT belongs to, or NULL). */
int units_factor(zmp_quantity q, const char *unit, double *factor,
                 const char **kind_of_unit);

/* The table's spelling of UNIT if it is a unit of Q ("N*m/deg" for
 * "Nm/deg"), else NULL: two spellings name the same unit when these agree. */
const char *units_canonical(zmp_quantity q, const char *unit);

/* Parse "NUMBER [UNIT]" (white space around and between allowed).
 * Without a unit the number is multiplied by DEFAULT_FACTOR (1 for SI; pi/180
 * for the keys that are degrees without a unit).  On success returns 0, stores
 * the SI value in *si and the unit as written (or "" when none) in UNIT_OUT.
 * On failure returns -1 with a message (no file/line/key prefix) in ERRBUF. */
int units_parse(const char *text, zmp_quantity q, double default_factor,
                double *si, char *unit_out, size_t unit_len,
                char *errbuf, size_t errlen);

/* Like units_parse, but returns the number as written (not converted) in
 * *num, and the unit as written in UNIT_OUT; the unit is still checked
 * against Q.  The config layer keeps values this way so that a saved file
 * shows exactly the number the engineer typed. */
int units_parse_number(const char *text, zmp_quantity q, double *num,
                       char *unit_out, size_t unit_len,
                       char *errbuf, size_t errlen);

/* A change by a share of the value, as edits take it: a signed number and
 * a per cent sign, "+10%", "-5 %", "+2.5%" (white space around allowed).
 * Returns 1 and the signed per cent in *PCT; 0 when TEXT has no '%' (not a
 * relative change); -1 with a message when it has one but is not a
 * relative change ("10%" without its sign, "+10% kg", "+x%"). */
int units_relative(const char *text, double *pct, char *errbuf, size_t errlen);

/* NUM changed by PCT per cent, rounded to 15 significant digits so that
 * the decimal the engineer reads back carries no product noise
 * (0.747 +10% is 0.8217, 5628 +10% is 6190.8). */
double units_relative_apply(double num, double pct);

/* "a mass", "a length", ... for messages. */
const char *units_kind(zmp_quantity q);

/* Parse a plain C-locale floating number, whole string (no white space);
 * -1 on anything else. */
int units_strtod(const char *text, double *out);

/* Format SI value V in UNIT (as written by the user, "" = SI/default, i.e.
 * V / DEFAULT_FACTOR) with the shortest precision whose reading, times the
 * unit's factor, gives back V exactly (17 digits if none does).  Writes the
 * number only, without the unit, in the C locale ("2553", "1e-8", "0.747").
 * Returns -1 if UNIT is not a unit of Q or BUF is too small. */
int units_format(double v, zmp_quantity q, const char *unit, double default_factor,
                 char *buf, size_t len);

#endif
