/* units.c - the unit table and C-locale number reading/writing.
 *
 * Numbers are checked against the C grammar by hand first, so that nothing
 * strtod would also take (hex floats, "nan", "inf", "infinity") slips in; the
 * digits are then converted by strtod under a thread-local C locale
 * (uselocale), which gives correctly rounded results without our own
 * decimal-to-binary code and without touching the process locale.
 */
#define _POSIX_C_SOURCE 200809L

#include "core/base/units.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct unit_def {
	zmp_quantity q;
	const char *name;
	double factor;  /* SI per unit */
} unit_def;

#define LB 0.45359237   /* kg, exact by definition */
#define FT 0.3048       /* m, exact */
#define ZMP_G0 9.80665  /* m/s^2, standard gravity (the unit "g"), exact */

/* The first entry of each quantity is its SI unit. */
static const unit_def unit_table[] = {
	{ ZMP_Q_MASS, "kg", 1.0 },
	{ ZMP_Q_MASS, "g", 1e-3 },
	{ ZMP_Q_MASS, "t", 1e3 },
	{ ZMP_Q_MASS, "lb", LB },
	{ ZMP_Q_LENGTH, "m", 1.0 },
	{ ZMP_Q_LENGTH, "cm", 1e-2 },
	{ ZMP_Q_LENGTH, "mm", 1e-3 },
	{ ZMP_Q_LENGTH, "in", 0.0254 },
	{ ZMP_Q_LENGTH, "ft", FT },
	{ ZMP_Q_ANGLE, "rad", 1.0 },
	{ ZMP_Q_ANGLE, "deg", ZMP_DEG },
	{ ZMP_Q_SPEED, "m/s", 1.0 },
	{ ZMP_Q_SPEED, "km/h", 1000.0 / 3600.0 },
	{ ZMP_Q_SPEED, "mph", 0.44704 },          /* 1609.344 m / 3600 s, exact */
	{ ZMP_Q_FREQUENCY, "Hz", 1.0 },
	{ ZMP_Q_FREQUENCY, "rad/s", 1.0 / (2.0 * 3.14159265358979323846) },
	{ ZMP_Q_INERTIA, "kg*m^2", 1.0 },
	{ ZMP_Q_INERTIA, "lb*ft^2", LB * FT * FT },
	{ ZMP_Q_CORNERING, "N/rad", 1.0 },
	{ ZMP_Q_CORNERING, "N/deg", 1.0 / ZMP_DEG },
	{ ZMP_Q_ROLL_STIFFNESS, "N*m/rad", 1.0 },
	{ ZMP_Q_ROLL_STIFFNESS, "N*m/deg", 1.0 / ZMP_DEG },
	{ ZMP_Q_ROLL_DAMPING, "N*m*s/rad", 1.0 },
	{ ZMP_Q_ROLL_DAMPING, "N*m*s/deg", 1.0 / ZMP_DEG },
	{ ZMP_Q_TIME, "s", 1.0 },
	{ ZMP_Q_TIME, "ms", 1e-3 },
	{ ZMP_Q_TIME, "min", 60.0 },
	{ ZMP_Q_ANGULAR_RATE, "rad/s", 1.0 },
	{ ZMP_Q_ANGULAR_RATE, "deg/s", ZMP_DEG },
	{ ZMP_Q_ANGULAR_ACCEL, "rad/s^2", 1.0 },
	{ ZMP_Q_ANGULAR_ACCEL, "deg/s^2", ZMP_DEG },
	{ ZMP_Q_ACCEL, "m/s^2", 1.0 },
	{ ZMP_Q_ACCEL, "g", ZMP_G0 },             /* standard gravity, exact */
	{ ZMP_Q_FORCE, "N", 1.0 },
	{ ZMP_Q_FORCE, "kN", 1e3 },
	{ ZMP_Q_FORCE, "lbf", LB * ZMP_G0 },      /* exact by definition */
	{ ZMP_Q_PRESSURE, "Pa", 1.0 },
	{ ZMP_Q_PRESSURE, "kPa", 1e3 },
	{ ZMP_Q_PRESSURE, "bar", 1e5 },
	{ ZMP_Q_PRESSURE, "psi", LB * ZMP_G0 / (0.0254 * 0.0254) },  /* lbf/in^2 */
};
#define NUNITS (sizeof unit_table / sizeof unit_table[0])

/* Other spellings engineers type for the units above, written as
 * normalise_unit() leaves them (doc/config.md §1): "Nm/deg", "N.m/deg",
 * "N-m/deg" and "N m/deg" all reach "Nm/deg" or "N*m/deg".  A value keeps the
 * spelling it was given, so a saved file shows what was typed. */
typedef struct unit_alias {
	const char *alias;
	const char *name;   /* its unit_table spelling */
} unit_alias;

static const unit_alias alias_table[] = {
	{ "lbs", "lb" },
	{ "kph", "km/h" },
	{ "kmh", "km/h" },
	{ "km/hr", "km/h" },
	{ "mi/h", "mph" },
	{ "mi/hr", "mph" },
	{ "kgm^2", "kg*m^2" },
	{ "lbft^2", "lb*ft^2" },
	{ "Nm/rad", "N*m/rad" },
	{ "Nm/deg", "N*m/deg" },
	{ "Nms/rad", "N*m*s/rad" },
	{ "Nms/deg", "N*m*s/deg" },
	{ "sec", "s" },
	{ "m/s2", "m/s^2" },
	{ "deg/s2", "deg/s^2" },
	{ "rad/s2", "rad/s^2" },
	/* damping as torque per roll rate */
	{ "Nm/(rad/s)", "N*m*s/rad" },
	{ "N*m/(rad/s)", "N*m*s/rad" },
	{ "Nm/(deg/s)", "N*m*s/deg" },
	{ "N*m/(deg/s)", "N*m*s/deg" },
};
#define NALIASES (sizeof alias_table / sizeof alias_table[0])

static const char *const kind_names[] = {
	[ZMP_Q_NONE] = "a plain number",
	[ZMP_Q_MASS] = "a mass",
	[ZMP_Q_LENGTH] = "a length",
	[ZMP_Q_ANGLE] = "an angle",
	[ZMP_Q_SPEED] = "a speed",
	[ZMP_Q_FREQUENCY] = "a frequency",
	[ZMP_Q_INERTIA] = "a moment of inertia",
	[ZMP_Q_CORNERING] = "a cornering stiffness",
	[ZMP_Q_ROLL_STIFFNESS] = "a roll stiffness",
	[ZMP_Q_ROLL_DAMPING] = "a roll damping",
	[ZMP_Q_TIME] = "a time",
	[ZMP_Q_ANGULAR_RATE] = "an angular rate",
	[ZMP_Q_ANGULAR_ACCEL] = "an angular acceleration",
	[ZMP_Q_ACCEL] = "an acceleration",
	[ZMP_Q_FORCE] = "a force",
	[ZMP_Q_PRESSURE] = "a pressure",
};

const char *
units_si_name(zmp_quantity q)
{
	size_t i;

	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q)
			return unit_table[i].name;
	return "";
}

/* "a length (m, cm, mm, in, ft)" for messages. */
static void
describe_kind(zmp_quantity q, char *buf, size_t len)
{
	size_t i, n;
	int first = 1;

	n = (size_t)snprintf(buf, len, "%s", kind_names[q]);
	if (q == ZMP_Q_NONE || n >= len)
		return;
	for (i = 0; i < NUNITS && n < len; i++) {
		if (unit_table[i].q != q)
			continue;
		n += (size_t)snprintf(buf + n, len - n, "%s%s", first ? " (" : ", ",
		                      unit_table[i].name);
		first = 0;
	}
	if (n < len)
		snprintf(buf + n, len - n, ")");
}

static int
is_space(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

static int
is_digit(char c)
{
	return c >= '0' && c <= '9';
}

static int
is_ascii_alpha(unsigned char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/* Length of the product separator at P (' ', tab, '*', '.', '-', U+00B7
 * middle dot, U+22C5 dot operator), 0 if none. */
static size_t
separator_len(const unsigned char *p)
{
	if (*p == ' ' || *p == '\t' || *p == '*' || *p == '.' || *p == '-')
		return 1;
	if (p[0] == 0xC2 && p[1] == 0xB7)
		return 2;
	if (p[0] == 0xE2 && p[1] == 0x8B && p[2] == 0x85)
		return 3;
	return 0;
}

/* UNIT as the tables spell it: U+00B0 (degree sign) becomes "deg", U+00B2
 * (superscript two) "^2", and a run of separators between a letter or digit
 * and a letter one '*' ("N.m", "N-m", "N m", "N\u00b7m": "N*m").  A separator
 * anywhere else is kept, so ".kg" or "k g" stay unknown.  -1 if too long. */
static int
normalise_unit(const char *unit, char *out, size_t len)
{
	const unsigned char *p = (const unsigned char *)unit;
	size_t n = 0;

	while (*p != '\0') {
		const char *rep = NULL;
		size_t in = 0, k, r;

		if (p[0] == 0xC2 && p[1] == 0xB0) {
			rep = "deg";
			in = 2;
		} else if (p[0] == 0xC2 && p[1] == 0xB2) {
			rep = "^2";
			in = 2;
		} else if ((k = separator_len(p)) > 0) {
			size_t run = 0;
			while ((k = separator_len(p + run)) > 0)
				run += k;
			in = run;
			if (n > 0 && (is_ascii_alpha((unsigned char)out[n - 1]) || is_digit(out[n - 1]))
			    && (is_ascii_alpha(p[run]) || (p[run] == 0xC2 && p[run + 1] == 0xB0)))
				rep = "*";
		}
		if (rep == NULL) {
			if (in == 0)
				in = 1;
			for (r = 0; r < in; r++) {
				if (n + 1 >= len)
					return -1;
				out[n++] = (char)p[r];
			}
		} else {
			r = strlen(rep);
			if (n + r >= len)
				return -1;
			memcpy(out + n, rep, r);
			n += r;
		}
		p += in;
	}
	out[n] = '\0';
	return 0;
}

/* The unit_table entry UNIT spells (in any accepted spelling), or NULL.
 * One spelling can name units of two kinds ("g": gram or standard gravity;
 * "rad/s": a frequency or an angular rate): the entry of kind Q wins, else
 * the first, so that a message can say which kind the unit is. */
static const unit_def *
find_unit(zmp_quantity q, const char *unit)
{
	char norm[64];
	const char *name = NULL;
	const unit_def *first = NULL;
	size_t i, j;

	if (normalise_unit(unit, norm, sizeof norm) != 0)
		return NULL;
	for (i = 0; i < NUNITS && name == NULL; i++)
		if (strcmp(unit_table[i].name, norm) == 0)
			name = unit_table[i].name;
	for (j = 0; j < NALIASES && name == NULL; j++)
		if (strcmp(alias_table[j].alias, norm) == 0)
			name = alias_table[j].name;
	if (name == NULL)
		return NULL;
	for (i = 0; i < NUNITS; i++) {
		if (strcmp(unit_table[i].name, name) != 0)
			continue;
		if (unit_table[i].q == q)
			return &unit_table[i];
		if (first == NULL)
			first = &unit_table[i];
	}
	return first;
}

/* ASCII strcmp ignoring case, whatever the locale. */
static int
same_ignoring_case(const char *a, const char *b)
{
	for (; *a && *b; a++, b++) {
		char x = *a >= 'A' && *a <= 'Z' ? (char)(*a - 'A' + 'a') : *a;
		char y = *b >= 'A' && *b <= 'Z' ? (char)(*b - 'A' + 'a') : *b;
		if (x != y)
			return 0;
	}
	return *a == *b;
}

/* For "KG" or "Kph": the spelling of Q's unit that differs only in case,
 * or NULL.  Units are case-sensitive ("M" would be mega), so it is only a
 * hint in the message. */
static const char *
case_hint(zmp_quantity q, const char *unit)
{
	char norm[64];
	size_t i;

	if (normalise_unit(unit, norm, sizeof norm) != 0)
		return NULL;
	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q && same_ignoring_case(unit_table[i].name, norm))
			return unit_table[i].name;
	for (i = 0; i < NALIASES; i++) {
		const unit_def *d = find_unit(q, alias_table[i].name);
		if (d != NULL && d->q == q && same_ignoring_case(alias_table[i].alias, norm))
			return alias_table[i].alias;
	}
	return NULL;
}

int
units_factor(zmp_quantity q, const char *unit, double *factor,
             const char **kind_of_unit)
{
	const unit_def *d = find_unit(q, unit);

	if (kind_of_unit != NULL)
		*kind_of_unit = NULL;
	if (d == NULL)
		return -1;
	if (d->q == q) {
		if (factor != NULL)
			*factor = d->factor;
		return 0;
	}
	if (kind_of_unit != NULL)
		*kind_of_unit = kind_names[d->q];
	return -1;
}

const char *
units_canonical(zmp_quantity q, const char *unit)
{
	const unit_def *d = find_unit(q, unit);

	return d != NULL && d->q == q ? d->name : NULL;
}

/* Length of the C-grammar decimal number at S ([+-] digits [. digits]
 * [e [+-] digits], at least one mantissa digit), 0 if none, -1 if an
 * exponent marker has no digits ("1e", "2e+"). */
static int
scan_number(const char *s)
{
	const char *p = s;
	int digits = 0;

	if (*p == '+' || *p == '-')
		p++;
	while (is_digit(*p)) {
		p++;
		digits++;
	}
	if (*p == '.') {
		p++;
		while (is_digit(*p)) {
			p++;
			digits++;
		}
	}
	if (digits == 0)
		return 0;
	if (*p == 'e' || *p == 'E') {
		const char *q = p + 1;
		if (*q == '+' || *q == '-')
			q++;
		if (!is_digit(*q))
			return -1;
		while (is_digit(*q))
			q++;
		p = q;
	}
	return (int)(p - s);
}

/* Convert the first N bytes of S, already checked by scan_number. */
static int
convert_c(const char *s, size_t n, double *out)
{
	char buf[512];
	locale_t cloc, old;
	double v;
	int e;

	if (n >= sizeof buf)
		return -1;   /* no sane number has 500 digits */
	memcpy(buf, s, n);
	buf[n] = '\0';
	cloc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	if (cloc == (locale_t)0)
		return -1;
	old = uselocale(cloc);
	errno = 0;
	v = strtod(buf, NULL);
	e = errno;
	uselocale(old);
	freelocale(cloc);
	if (e == ERANGE || !isfinite(v))
		return -2;
	*out = v;
	return 0;
}

int
units_strtod(const char *text, double *out)
{
	int n = scan_number(text);

	if (n <= 0 || text[n] != '\0')
		return -1;
	return convert_c(text, (size_t)n, out) == 0 ? 0 : -1;
}

const char *
units_kind(zmp_quantity q)
{
	if ((int)q < 0 || (size_t)q >= sizeof kind_names / sizeof kind_names[0])
		return "a number";
	return kind_names[q];
}

int
units_parse_number(const char *text, zmp_quantity q, double *num,
                   char *unit_out, size_t unit_len,
                   char *errbuf, size_t errlen)
{
	const char *p = text, *u;
	size_t ulen;
	char unit[64], kinds[160];
	const char *kind;
	double v, factor;
	int n, rc;

	while (is_space(*p))
		p++;
	if (*p == '\0') {
		snprintf(errbuf, errlen, "empty value, expected a number");
		return -1;
	}
	n = scan_number(p);
	if (n > 0 && (p[n] == 'x' || p[n] == 'X') && p[n - 1] == '0') {
		snprintf(errbuf, errlen, "bad number '%s': hexadecimal is not accepted", p);
		return -1;
	}
	/* "1.2.3" or "1e" is a mangled number, not a number with a unit. */
	if (n <= 0 || p[n] == '.' || is_digit(p[n]) || p[n] == '+' || p[n] == '-') {
		snprintf(errbuf, errlen, "bad number '%s'", p);
		return -1;
	}
	rc = convert_c(p, (size_t)n, &v);
	if (rc == -2) {
		snprintf(errbuf, errlen, "number out of range '%.*s'", n, p);
		return -1;
	}
	if (rc != 0) {
		snprintf(errbuf, errlen, "bad number '%s'", p);
		return -1;
	}
	u = p + n;
	while (is_space(*u))
		u++;
	ulen = strlen(u);
	while (ulen > 0 && is_space(u[ulen - 1]))
		ulen--;
	if (ulen >= sizeof unit) {
		snprintf(errbuf, errlen, "unknown unit '%.40s...'", u);
		return -1;
	}
	memcpy(unit, u, ulen);
	unit[ulen] = '\0';

	if (ulen > 0 && q == ZMP_Q_NONE) {
		snprintf(errbuf, errlen, "takes a plain number without a unit, not '%s'", unit);
		return -1;
	}
	if (ulen > 0 && units_factor(q, unit, &factor, &kind) != 0) {
		const char *hint = case_hint(q, unit);
		describe_kind(q, kinds, sizeof kinds);
		if (strcmp(unit, "%") == 0)
			snprintf(errbuf, errlen, "'%%' is not a unit: a change by a share of the "
			         "value (+10%%, -5%%) is an edit (--set KEY=+10%%, :set KEY +10%%), "
			         "not a value");
		else if (kind != NULL)
			snprintf(errbuf, errlen, "unit '%s' is %s, expected %s", unit, kind, kinds);
		else if (hint != NULL)
			snprintf(errbuf, errlen, "unknown unit '%s' (units are case-sensitive: "
			         "'%s'?), expected %s", unit, hint, kinds);
		else
			snprintf(errbuf, errlen, "unknown unit '%s', expected %s", unit, kinds);
		return -1;
	}
	if (unit_out != NULL) {
		if (ulen >= unit_len) {
			snprintf(errbuf, errlen, "unit '%s' too long", unit);
			return -1;
		}
		memcpy(unit_out, unit, ulen + 1);
	}
	*num = v;
	return 0;
}

int
units_parse(const char *text, zmp_quantity q, double default_factor,
            double *si, char *unit_out, size_t unit_len,
            char *errbuf, size_t errlen)
{
	char unit[ZMP_UNIT_MAX];
	double num, factor = default_factor;

	if (units_parse_number(text, q, &num, unit, sizeof unit, errbuf, errlen) != 0)
		return -1;
	if (unit[0] != '\0')
		units_factor(q, unit, &factor, NULL);
	num *= factor;
	if (!isfinite(num)) {
		snprintf(errbuf, errlen, "number out of range '%s'", text);
		return -1;
	}
	if (unit_out != NULL && unit_len > 0) {
		if (strlen(unit) >= unit_len) {
			snprintf(errbuf, errlen, "unit '%s' too long", unit);
			return -1;
		}
		strcpy(unit_out, unit);
	}
	*si = num;
	return 0;
}

/* "%.*g" under the C locale; returns snprintf's count. */
static int
format_c(char *buf, size_t len, const char *fmt, int prec, double x)
{
	locale_t cloc, old;
	int n;

	cloc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	if (cloc == (locale_t)0)
		return -1;
	old = uselocale(cloc);
	n = snprintf(buf, len, fmt, prec, x);
	uselocale(old);
	freelocale(cloc);
	return n;
}

int
units_relative(const char *text, double *pct, char *errbuf, size_t errlen)
{
	const char *p = text, *q;
	double v;
	int n, percent;

	if (strchr(text, '%') == NULL)
		return 0;
	while (is_space(*p))
		p++;
	if (*p != '+' && *p != '-') {
		snprintf(errbuf, errlen, "'%s': a change by a share of the value needs its "
		         "sign: +10%% or -10%%", p);
		return -1;
	}
	n = scan_number(p);
	if (n <= 0 || convert_c(p, (size_t)n, &v) != 0) {
		snprintf(errbuf, errlen, "'%s': bad change by a share of the value "
		         "(+10%%, -5%%, +2.5%%)", p);
		return -1;
	}
	/* "NUMBER %" and white space only: no unit, nothing after the '%' */
	for (q = p + n; is_space(*q); q++)
		;
	percent = *q == '%';
	for (q += percent; is_space(*q); q++)
		;
	if (!percent || *q != '\0') {
		snprintf(errbuf, errlen, "'%s': a change by a share of the value is a signed "
		         "number and '%%' only (+10%%, -5%%), without a unit", p);
		return -1;
	}
	*pct = v;
	return 1;
}

double
units_relative_apply(double num, double pct)
{
	/* (100 + p) / 100 rather than 1 + p/100: for whole per cents the
	 * product is exact before the one rounding of the division. */
	double x = num * (100.0 + pct) / 100.0, back;
	char buf[64];

	if (!isfinite(x) || x == 0)
		return x;
	/* 5628 lb +10% is 6190.8 lb, not 6190.800000000001: any decimal of 15
	 * significant digits survives a round trip through a double
	 * (DBL_DIG), so rounding there drops only the product's noise. */
	if (format_c(buf, sizeof buf, "%.*g", 15, x) > 0 && units_strtod(buf, &back) == 0)
		return back;
	return x;
}

/* "1e+03" -> "1e3", "1e-08" -> "1e-8": the way people write exponents. */
static void
tidy_exponent(char *s)
{
	char *e = strchr(s, 'e'), *d, *src;

	if (e == NULL)
		return;
	d = e + 1;
	src = d;
	if (*src == '+')
		src++;
	else if (*src == '-')
		*d++ = *src++;
	while (*src == '0' && src[1] != '\0')
		src++;
	memmove(d, src, strlen(src) + 1);
}

int
units_format(double v, zmp_quantity q, const char *unit, double default_factor,
             char *buf, size_t len)
{
	double factor, x, back;
	char tmp[64], fixed[64];
	int p, n;

	if (unit == NULL || unit[0] == '\0')
		factor = default_factor;
	else if (units_factor(q, unit, &factor, NULL) != 0)
		return -1;
	x = v / factor;
	/* v / factor may land an ulp off the number whose product is v, so the
	 * neighbours are tried too, shortest digits first. */
	for (p = 1; p <= 17; p++) {
		double cand = x;
		int k, found = 0;
		for (k = 0; k < 5 && !found; k++) {
			cand = k == 0 ? x : k == 1 ? nextafter(x, -INFINITY)
			     : k == 2 ? nextafter(x, INFINITY)
			     : k == 3 ? nextafter(nextafter(x, -INFINITY), -INFINITY)
			     : nextafter(nextafter(x, INFINITY), INFINITY);
			if (format_c(tmp, sizeof tmp, "%.*g", p, cand) < 0)
				return -1;
			found = units_strtod(tmp, &back) == 0 && back * factor == v;
		}
		if (found) {
			x = cand;
			break;
		}
	}
	if (p > 17) {
		/* No decimal maps back exactly through the factor: the nearest. */
		format_c(tmp, sizeof tmp, "%.*g", 17, x);
	}
	/* Prefer 2553000 to 2.553e+06 while the digits stay few. */
	if (strchr(tmp, 'e') != NULL) {
		int e10 = (int)floor(log10(fabs(x)));
		int digits = p > 17 ? 17 : p;
		if (e10 >= -4 && e10 < 16) {
			int prec = digits - 1 - e10;
			if (prec < 0)
				prec = 0;
			if (format_c(fixed, sizeof fixed, "%.*f", prec, x) > 0
			    && units_strtod(fixed, &back) == 0
			    && units_strtod(tmp, &x) == 0 && back == x)
				memcpy(tmp, fixed, strlen(fixed) + 1);
		}
		tidy_exponent(tmp);
	}
	n = snprintf(buf, len, "%s", tmp);
	return (n < 0 || (size_t)n >= len) ? -1 : 0;
}
