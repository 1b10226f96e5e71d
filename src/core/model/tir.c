/* tir.c - MF-Tyre property files and the pure lateral Magic Formula
 * (doc/physics.md §18, file syntax doc/config.md §9).
 *
 * The reader keeps only what Fy0 needs and ignores every other key (a
 * property file carries hundreds: longitudinal, aligning, vertical,
 * dimensions); what it does read it checks, and a wrong file is refused
 * whole, naming FILE:LINE and the key.
 */
#include "core/model/tir.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/units.h"

/* Larger than any property file (a few hundred lines): a bound so that a
 * wrong path (a device, a huge log) is refused instead of read. */
#define TIR_FILE_MAX (4 * 1024 * 1024)
#define TIR_LINE_NAME 40

/* Each coefficient: its default when the file leaves it out, whether the
 * lateral force cannot do without it, and the power of the angle unit it
 * carries (a file in degrees: SI value = file value x (pi/180)^angle). */
static const struct {
	const char *name;
	double def;
	int required;
	int angle;
} coefs[TIR_NCOEF] = {
	[TIR_PCY1] = { "PCY1", 0, 1, 0 },
	[TIR_PDY1] = { "PDY1", 0, 1, 0 },
	[TIR_PDY2] = { "PDY2", 0, 0, 0 },
	[TIR_PDY3] = { "PDY3", 0, 0, -2 },
	[TIR_PEY1] = { "PEY1", 0, 0, 0 },
	[TIR_PEY2] = { "PEY2", 0, 0, 0 },
	[TIR_PEY3] = { "PEY3", 0, 0, 0 },
	[TIR_PEY4] = { "PEY4", 0, 0, -1 },
	[TIR_PEY5] = { "PEY5", 0, 0, -2 },
	[TIR_PKY1] = { "PKY1", 0, 1, -1 },
	[TIR_PKY2] = { "PKY2", 0, 1, 0 },
	[TIR_PKY3] = { "PKY3", 0, 0, -1 },
	[TIR_PKY4] = { "PKY4", 2, 0, 0 },
	[TIR_PKY5] = { "PKY5", 0, 0, -2 },
	[TIR_PKY6] = { "PKY6", 0, 0, -1 },
	[TIR_PKY7] = { "PKY7", 0, 0, -1 },
	[TIR_PHY1] = { "PHY1", 0, 0, 1 },
	[TIR_PHY2] = { "PHY2", 0, 0, 1 },
	[TIR_PHY3] = { "PHY3", 0, 0, 0 },
	[TIR_PVY1] = { "PVY1", 0, 0, 0 },
	[TIR_PVY2] = { "PVY2", 0, 0, 0 },
	[TIR_PVY3] = { "PVY3", 0, 0, -1 },
	[TIR_PVY4] = { "PVY4", 0, 0, -1 },
	[TIR_PPY1] = { "PPY1", 0, 0, 0 },
	[TIR_PPY2] = { "PPY2", 0, 0, 0 },
	[TIR_PPY3] = { "PPY3", 0, 0, 0 },
	[TIR_PPY4] = { "PPY4", 0, 0, 0 },
	[TIR_PPY5] = { "PPY5", 0, 0, 0 },
	[TIR_LFZO] = { "LFZO", 1, 0, 0 },
	[TIR_LMUY] = { "LMUY", 1, 0, 0 },
	[TIR_LKY] = { "LKY", 1, 0, 0 },
	[TIR_LCY] = { "LCY", 1, 0, 0 },
	[TIR_LEY] = { "LEY", 1, 0, 0 },
	[TIR_LHY] = { "LHY", 1, 0, 0 },
	[TIR_LVY] = { "LVY", 1, 0, 0 },
	[TIR_LKYC] = { "LKYC", 1, 0, 0 },
	[TIR_LGAY] = { "LGAY", 1, 0, 0 },
};

const char *
tir_coef_name(int i)
{
	return i >= 0 && i < TIR_NCOEF ? coefs[i].name : "";
}

/* The other keys read, after the coefficients in the parser's record. */
enum { K_FNOMIN = TIR_NCOEF, K_NOMPRES, K_INFLPRES, K_FITTYP, K_FORMAT, K_SIDE,
       K_LENGTH, K_FORCE, K_ANGLE, K_MASS, K_TIME, K_PRESSURE, K_N };
static const char *const other_names[K_N - TIR_NCOEF] = {
	"FNOMIN", "NOMPRES", "INFLPRES", "FITTYP", "PROPERTY_FILE_FORMAT", "TYRESIDE",
	"LENGTH", "FORCE", "ANGLE", "MASS", "TIME", "PRESSURE"
};
#define FIRST_UNIT K_LENGTH

static const char *
key_name(int k)
{
	return k < TIR_NCOEF ? coefs[k].name : other_names[k - TIR_NCOEF];
}

/* One unit word of [UNITS] and its factor to SI. */
typedef struct { const char *word; double f; } unitword;
static const unitword u_length[] = { { "METER", 1 }, { "METRE", 1 }, { "M", 1 },
	{ "MM", 1e-3 }, { "MILLIMETER", 1e-3 }, { "MILLIMETRE", 1e-3 }, { "CM", 1e-2 },
	{ "CENTIMETER", 1e-2 }, { NULL, 0 } };
static const unitword u_force[] = { { "NEWTON", 1 }, { "N", 1 }, { "KILONEWTON", 1e3 },
	{ "KN", 1e3 }, { NULL, 0 } };
static const unitword u_angle[] = { { "RADIAN", 1 }, { "RADIANS", 1 }, { "RAD", 1 },
	{ "DEGREE", M_PI / 180 }, { "DEGREES", M_PI / 180 }, { "DEG", M_PI / 180 }, { NULL, 0 } };
static const unitword u_mass[] = { { "KG", 1 }, { "KILOGRAM", 1 }, { "GRAM", 1e-3 },
	{ "G", 1e-3 }, { "TONNE", 1e3 }, { NULL, 0 } };
static const unitword u_time[] = { { "SECOND", 1 }, { "SECONDS", 1 }, { "SEC", 1 },
	{ "S", 1 }, { "MILLISECOND", 1e-3 }, { "MS", 1e-3 }, { NULL, 0 } };
static const unitword u_pressure[] = { { "PASCAL", 1 }, { "PA", 1 }, { "KPA", 1e3 },
	{ "KILOPASCAL", 1e3 }, { "BAR", 1e5 }, { "MPA", 1e6 }, { "PSI", 6894.757293168 },
	{ NULL, 0 } };
static const unitword *const unit_tabs[] = { u_length, u_force, u_angle, u_mass,
	u_time, u_pressure };

/* What the parser has seen of each key: the value's text (uppercased for
 * words) and its line; 0 = absent. */
typedef struct {
	int line[K_N];
	char text[K_N][64];
	int quoted[K_N];
	int sec_vertical, sec_lateral, sec_operating, sec_model, last;
} seen;

static int
eq_nocase(const char *a, const char *b)
{
	for (; *a != '\0' && *b != '\0'; a++, b++)
		if (toupper((unsigned char)*a) != toupper((unsigned char)*b))
			return 0;
	return *a == *b;
}

static int
find_key(const char *k)
{
	int i;

	for (i = 0; i < K_N; i++)
		if (eq_nocase(k, key_name(i)))
			return i;
	return -1;
}

static void
upcase(char *s)
{
	for (; *s != '\0'; s++)
		*s = (char)toupper((unsigned char)*s);
}

/* A table row ("1.00 0.20") or a table's header ("{pen fz}"). */
static int
table_line(const char *s)
{
	return *s == '{' || isdigit((unsigned char)*s) || *s == '-' || *s == '+' || *s == '.';
}

/* One line S (NUL-terminated, without its end), number LN. */
static int
parse_line(char *s, int ln, const char *fname, int *units_sec, seen *sn, zmp_err *err)
{
	char key[TIR_LINE_NAME + 1], *v, *e;
	int klen = 0, k;

	while (*s == ' ' || *s == '\t' || *s == '\r')
		s++;
	if (*s == '\0' || *s == '!' || *s == '$')
		return 0;
	if (*s == '[') {
		char *close = strchr(s, ']');
		if (close == NULL)
			return zmp_err_set(err, ZMP_EINPUT, "%s:%d: a section name without ']'",
			                   fname, ln);
		*close = '\0';
		upcase(s + 1);
		*units_sec = strcmp(s + 1, "UNITS") == 0;
		if (strcmp(s + 1, "VERTICAL") == 0)
			sn->sec_vertical = ln;
		else if (strcmp(s + 1, "LATERAL_COEFFICIENTS") == 0)
			sn->sec_lateral = ln;
		else if (strcmp(s + 1, "OPERATING_CONDITIONS") == 0)
			sn->sec_operating = ln;
		else if (strcmp(s + 1, "MODEL") == 0)
			sn->sec_model = ln;
		return 0;
	}
	if (strchr(s, '=') == NULL && table_line(s))
		return 0;
	while (isalnum((unsigned char)s[klen]) || s[klen] == '_')
		klen++;
	if (klen == 0 || klen > TIR_LINE_NAME)
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: expected 'KEY = VALUE', "
		                   "a [SECTION] or a comment", fname, ln);
	memcpy(key, s, (size_t)klen);
	key[klen] = '\0';
	v = s + klen;
	while (*v == ' ' || *v == '\t')
		v++;
	if (*v != '=')
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: expected '=' after the key",
		                   fname, ln, key);
	v++;
	while (*v == ' ' || *v == '\t')
		v++;
	k = find_key(key);
	/* the unit words count in [UNITS] only; elsewhere LENGTH is some
	 * other program's key */
	if (k >= FIRST_UNIT && !*units_sec)
		k = -1;
	if (k < 0 && *units_sec)
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: not a unit zmptui knows "
		    "(LENGTH, FORCE, ANGLE, MASS, TIME, PRESSURE)", fname, ln, key);
	if (k < 0)
		return 0;   /* a key the lateral force does not need */
	upcase(key);
	if (sn->line[k] != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: duplicate key (first set "
		                   "at line %d)", fname, ln, key, sn->line[k]);
	if (*v == '\'' || *v == '"') {
		char q = *v++;
		e = strchr(v, q);
		if (e == NULL)
			return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: a quoted value "
			                   "without its closing quote", fname, ln, key);
		*e++ = '\0';
		sn->quoted[k] = 1;
	} else {
		e = v;
		while (*e != '\0' && *e != ' ' && *e != '\t' && *e != '\r' && *e != '$'
		       && *e != '!')
			e++;
		if (*e != '\0')
			*e++ = '\0';
		else
			e = v + strlen(v);
	}
	while (*e == ' ' || *e == '\t' || *e == '\r')
		e++;
	if (*e != '\0' && *e != '$' && *e != '!')
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: unexpected '%.20s' after "
		                   "the value", fname, ln, key, e);
	if (strlen(v) >= sizeof sn->text[k])
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: value too long", fname, ln, key);
	if (*v == '\0')
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: no value", fname, ln, key);
	strcpy(sn->text[k], v);
	sn->line[k] = ln;
	return 0;
}

/* The number key K holds, or an error naming its line. */
static int
number_of(const seen *sn, int k, const char *fname, double *out, zmp_err *err)
{
	if (sn->quoted[k] || units_strtod(sn->text[k], out) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: '%s' is not a number",
		                   fname, sn->line[k], key_name(k), sn->text[k]);
	if (!isfinite(*out))
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: '%s' is not a finite number",
		                   fname, sn->line[k], key_name(k), sn->text[k]);
	return 0;
}

/* Where a missing key is reported: its section's header, else the end. */
static int
missing(const seen *sn, int sec, const char *fname, const char *key, const char *what,
        const char *secname, zmp_err *err)
{
	return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: missing (%s, in [%s])", fname,
	                   sec != 0 ? sec : sn->last, key, what, secname);
}

static int
positive(const seen *sn, int k, const char *fname, double v, zmp_err *err)
{
	if (!(v > 0))
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: must be > 0 (is %s)", fname,
		                   sn->line[k], key_name(k), sn->text[k]);
	return 0;
}

/* The version of the equations: FITTYP decides, else PROPERTY_FILE_FORMAT. */
static int
pick_form(const seen *sn, const char *fname, zmp_tir *t, zmp_err *err)
{
	if (sn->line[K_FITTYP] != 0) {
		double f;
		if (number_of(sn, K_FITTYP, fname, &f, err) != 0)
			return -1;
		/* the version's number is compared before it is made an int:
		 * FITTYP = 1e308 must be refused, not converted */
		if (f == 5 || f == 6 || f == 21 || f == 52)
			t->form = ZMP_TIR_MF52;
		else if (f == 61 || f == 62)
			t->form = ZMP_TIR_MF6;
		else
			return zmp_err_set(err, ZMP_EINPUT, "%s:%d: FITTYP: %s is not a Magic "
			    "Formula version zmptui reads (5, 6, 21, 52: MF 5.2; 61, 62: MF 6.1, 6.2)",
			    fname, sn->line[K_FITTYP], sn->text[K_FITTYP]);
		t->fittyp = (int)f;
		return 0;
	}
	if (sn->line[K_FORMAT] != 0) {
		char w[64];
		snprintf(w, sizeof w, "%s", sn->text[K_FORMAT]);
		upcase(w);
		if (strcmp(w, "PAC2002") == 0 || strcmp(w, "MF_52") == 0 || strcmp(w, "MF52") == 0) {
			t->form = ZMP_TIR_MF52;
			return 0;
		}
		if (strcmp(w, "MF_61") == 0 || strcmp(w, "MF_62") == 0 || strcmp(w, "MF61") == 0
		    || strcmp(w, "MF62") == 0) {
			t->form = ZMP_TIR_MF6;
			return 0;
		}
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: PROPERTY_FILE_FORMAT: '%s' is not a "
		    "format zmptui reads (PAC2002, MF_52, MF_61, MF_62) and no FITTYP says "
		    "the version", fname, sn->line[K_FORMAT], sn->text[K_FORMAT]);
	}
	return zmp_err_set(err, ZMP_EINPUT, "%s:%d: FITTYP: missing (neither FITTYP nor "
	                   "PROPERTY_FILE_FORMAT says the Magic Formula version, in [MODEL])",
	                   fname, sn->sec_model != 0 ? sn->sec_model : sn->last);
}

/* The factor of unit key K (1 when absent), or an error naming the word. */
static int
unit_factor(const seen *sn, int k, const char *fname, double *f, zmp_err *err)
{
	const unitword *u = unit_tabs[k - FIRST_UNIT];
	char w[64], list[256] = "";
	size_t n = 0;

	*f = 1;
	if (sn->line[k] == 0)
		return 0;
	snprintf(w, sizeof w, "%s", sn->text[k]);
	upcase(w);
	for (; u->word != NULL; u++) {
		if (strcmp(w, u->word) == 0) {
			*f = u->f;
			return 0;
		}
		if (n < sizeof list - 32)
			n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "",
			                      u->word);
	}
	return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: unit '%s' is not one zmptui "
	                   "converts (%s)", fname, sn->line[k], key_name(k), sn->text[k], list);
}

static int
build(const seen *sn, const char *fname, zmp_tir *t, zmp_err *err)
{
	double fu[K_N - FIRST_UNIT], r;
	int i;

	memset(t, 0, sizeof *t);
	for (i = FIRST_UNIT; i < K_N; i++)
		if (unit_factor(sn, i, fname, &fu[i - FIRST_UNIT], err) != 0)
			return -1;
	if (pick_form(sn, fname, t, err) != 0)
		return -1;
	r = fu[K_ANGLE - FIRST_UNIT];
	if (sn->line[K_FNOMIN] == 0)
		return missing(sn, sn->sec_vertical, fname, "FNOMIN", "the nominal wheel load",
		               "VERTICAL", err);
	if (number_of(sn, K_FNOMIN, fname, &t->fnomin, err) != 0
	    || positive(sn, K_FNOMIN, fname, t->fnomin, err) != 0)
		return -1;
	t->fnomin *= fu[K_FORCE - FIRST_UNIT];
	for (i = 0; i < TIR_NCOEF; i++) {
		if (sn->line[i] == 0) {
			if (coefs[i].required)
				return missing(sn, sn->sec_lateral, fname, coefs[i].name,
				               "a lateral coefficient the force needs",
				               "LATERAL_COEFFICIENTS", err);
			t->c[i] = coefs[i].def;
			continue;
		}
		if (number_of(sn, i, fname, &t->c[i], err) != 0)
			return -1;
		t->c[i] *= pow(r, coefs[i].angle);
	}
	/* the divisions the formula makes */
	if (t->c[TIR_PKY2] == 0 || t->c[TIR_PCY1] == 0 || t->c[TIR_PDY1] == 0) {
		int k = t->c[TIR_PKY2] == 0 ? TIR_PKY2 : t->c[TIR_PCY1] == 0 ? TIR_PCY1 : TIR_PDY1;
		return zmp_err_set(err, ZMP_EINPUT, "%s:%d: %s: must not be 0 (the force "
		                   "divides by it)", fname, sn->line[k], coefs[k].name);
	}
	if (sn->line[TIR_LFZO] != 0 && positive(sn, TIR_LFZO, fname, t->c[TIR_LFZO], err) != 0)
		return -1;
	if (t->form == ZMP_TIR_MF6) {
		double pf = fu[K_PRESSURE - FIRST_UNIT];
		if (sn->line[K_NOMPRES] == 0)
			return missing(sn, sn->sec_operating, fname, "NOMPRES",
			               "the nominal pressure MF 6 scales by", "OPERATING_CONDITIONS",
			               err);
		if (number_of(sn, K_NOMPRES, fname, &t->nompres, err) != 0
		    || positive(sn, K_NOMPRES, fname, t->nompres, err) != 0)
			return -1;
		t->nompres *= pf;
		t->inflpres = t->nompres;
		if (sn->line[K_INFLPRES] != 0) {
			if (number_of(sn, K_INFLPRES, fname, &t->inflpres, err) != 0
			    || positive(sn, K_INFLPRES, fname, t->inflpres, err) != 0)
				return -1;
			t->inflpres *= pf;
		}
	}
	t->side = ZMP_TIR_LEFT;
	if (sn->line[K_SIDE] != 0) {
		char w[64];
		snprintf(w, sizeof w, "%s", sn->text[K_SIDE]);
		upcase(w);
		if (strcmp(w, "RIGHT") == 0)
			t->side = ZMP_TIR_RIGHT;
		else if (strcmp(w, "LEFT") != 0 && strcmp(w, "UNKNOWN") != 0
		         && strcmp(w, "SYMMETRIC") != 0)
			return zmp_err_set(err, ZMP_EINPUT, "%s:%d: TYRESIDE: '%s' is not LEFT, "
			                   "RIGHT or UNKNOWN", fname, sn->line[K_SIDE], sn->text[K_SIDE]);
	}
	t->loaded = 1;
	return 0;
}

int
tir_parse_text(const char *text, size_t len, const char *fname, zmp_tir *out, zmp_err *err)
{
	seen *sn = calloc(1, sizeof *sn);
	char *line = malloc(len + 1);
	size_t i = 0;
	int ln = 0, units_sec = 0, rc = 0;
	zmp_tir t;

	if (sn == NULL || line == NULL) {
		free(sn);
		free(line);
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", fname);
	}
	while (i < len && rc == 0) {
		size_t j = i, n;
		while (j < len && text[j] != '\n')
			j++;
		n = j - i;
		ln++;
		if (memchr(text + i, '\0', n) != NULL) {
			rc = zmp_err_set(err, ZMP_EINPUT, "%s:%d: a NUL byte: not a text file",
			                 fname, ln);
			break;
		}
		memcpy(line, text + i, n);
		line[n] = '\0';
		rc = parse_line(line, ln, fname, &units_sec, sn, err);
		i = j + 1;
	}
	sn->last = ln > 0 ? ln : 1;
	if (rc == 0)
		rc = build(sn, fname, &t, err);
	if (rc == 0)
		*out = t;
	free(line);
	free(sn);
	return rc;
}

int
tir_load(const char *path, zmp_tir *t, zmp_err *err)
{
	FILE *fp = fopen(path, "rb");
	char *buf;
	size_t n;
	int rc;

	if (fp == NULL)
		return zmp_err_set(err, ZMP_EINPUT, "%s: cannot open the tyre file: %s", path,
		                   strerror(errno));
	buf = malloc(TIR_FILE_MAX + 1);
	if (buf == NULL) {
		fclose(fp);
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
	}
	n = fread(buf, 1, TIR_FILE_MAX + 1, fp);
	if (ferror(fp)) {
		int e = errno;
		fclose(fp);
		free(buf);
		return zmp_err_set(err, ZMP_EINPUT, "%s: cannot read the tyre file: %s", path,
		                   strerror(e));
	}
	fclose(fp);
	if (n > TIR_FILE_MAX) {
		free(buf);
		return zmp_err_set(err, ZMP_EINPUT, "%s: larger than %d MiB: not a tyre "
		                   "property file", path, TIR_FILE_MAX >> 20);
	}
	rc = tir_parse_text(buf, n, path, t, err);
	free(buf);
	return rc;
}

/* ---- the pure lateral force ------------------------------------------------ */

static double
sgn(double x)
{
	return x > 0 ? 1 : x < 0 ? -1 : 0;
}

/* doc/physics.md §18.1: Pacejka (3rd ed.) 4.E19-4.E30 for MF 6, the MF 5.2
 * form (PKY4 = 2, camber through LGAY, no pressure) otherwise; zeta = 1
 * (no turn slip), LMUV = 0 (no slip-speed decay). */
static double
fy0(const zmp_tir *t, double alpha, double fz, double gamma, double p)
{
	const double *c = t->c;
	double fz0 = t->fnomin * c[TIR_LFZO], dfz = (fz - fz0) / fz0;
	double as = tan(alpha), Cy = c[TIR_PCY1] * c[TIR_LCY], ky, shy, svy, ay, Dy, Ey, By, x;

	if (t->form == ZMP_TIR_MF6) {
		double dpi = (p - t->nompres) / t->nompres, gs = sin(gamma), g2 = gs * gs;
		double lmu = c[TIR_LMUY], lmup = 10 * lmu / (1 + 9 * lmu);  /* 4.E8, A_mu = 10 */
		double kyg0, svyg, muy;
		ky = c[TIR_PKY1] * fz0 * (1 + c[TIR_PPY1] * dpi) * (1 - c[TIR_PKY3] * fabs(gs))
		     * sin(c[TIR_PKY4] * atan(fz / fz0 / ((c[TIR_PKY2] + c[TIR_PKY5] * g2)
		                                           * (1 + c[TIR_PPY2] * dpi))))
		     * c[TIR_LKY];
		svyg = fz * (c[TIR_PVY3] + c[TIR_PVY4] * dfz) * gs * c[TIR_LKYC] * lmup;
		kyg0 = fz * (c[TIR_PKY6] + c[TIR_PKY7] * dfz) * (1 + c[TIR_PPY5] * dpi) * c[TIR_LKYC];
		shy = (c[TIR_PHY1] + c[TIR_PHY2] * dfz) * c[TIR_LHY]
		      + (ky != 0 ? (kyg0 * gs - svyg) / ky : 0);
		svy = fz * (c[TIR_PVY1] + c[TIR_PVY2] * dfz) * c[TIR_LVY] * lmup + svyg;
		ay = as + shy;
		muy = (c[TIR_PDY1] + c[TIR_PDY2] * dfz) * (1 + c[TIR_PPY3] * dpi + c[TIR_PPY4] * dpi * dpi)
		      * (1 - c[TIR_PDY3] * g2) * lmu;
		Dy = muy * fz;
		Ey = (c[TIR_PEY1] + c[TIR_PEY2] * dfz)
		     * (1 + c[TIR_PEY5] * g2 - (c[TIR_PEY3] + c[TIR_PEY4] * gs) * sgn(ay)) * c[TIR_LEY];
	} else {
		double gy = gamma * c[TIR_LGAY];
		ky = c[TIR_PKY1] * fz0 * sin(2 * atan(fz / (c[TIR_PKY2] * fz0)))
		     * (1 - c[TIR_PKY3] * fabs(gy)) * c[TIR_LKY];
		shy = (c[TIR_PHY1] + c[TIR_PHY2] * dfz) * c[TIR_LHY] + c[TIR_PHY3] * gy;
		svy = fz * ((c[TIR_PVY1] + c[TIR_PVY2] * dfz) * c[TIR_LVY]
		            + (c[TIR_PVY3] + c[TIR_PVY4] * dfz) * gy) * c[TIR_LMUY];
		ay = as + shy;
		Dy = (c[TIR_PDY1] + c[TIR_PDY2] * dfz) * (1 - c[TIR_PDY3] * gy * gy) * c[TIR_LMUY] * fz;
		Ey = (c[TIR_PEY1] + c[TIR_PEY2] * dfz)
		     * (1 - (c[TIR_PEY3] + c[TIR_PEY4] * gy) * sgn(ay)) * c[TIR_LEY];
	}
	if (Ey > 1)
		Ey = 1;
	if (Cy * Dy == 0)
		return svy;
	By = ky / (Cy * Dy);
	x = By * ay;
	return Dy * sin(Cy * atan(x - Ey * (x - atan(x)))) + svy;
}

double
tir_fy0(const zmp_tir *t, double alpha, double fz, double gamma, double p, double *dfz)
{
	double f;

	if (!(fz > 0)) {
		if (dfz != NULL)
			*dfz = 0;
		return 0;
	}
	f = fy0(t, alpha, fz, gamma, p);
	if (dfz != NULL) {
		/* a step of 1e-6 of the load: the central difference's error
		 * (h^2 f''' / 6) is ~1e-12 of the force; the load loop's Newton
		 * step needs far less (doc/physics.md §18.3) */
		double h = 1e-6 * fz;
		*dfz = (fy0(t, alpha, fz + h, gamma, p) - fy0(t, alpha, fz - h, gamma, p)) / (2 * h);
	}
	return f;
}

double
tir_fy_side(const zmp_tir *t, zmp_tir_side side, double alpha, double fz, double gamma,
            double p, double *dfz)
{
	double f;

	if (side == t->side)
		return tir_fy0(t, alpha, fz, gamma, p, dfz);
	f = -tir_fy0(t, -alpha, fz, -gamma, p, dfz);
	if (dfz != NULL)
		*dfz = -*dfz;
	return f;
}

double
tir_cornering_stiffness(const zmp_tir *t, double fz, double p)
{
	double h = 1e-6;

	return (tir_fy0(t, -h, fz, 0, p, NULL) - tir_fy0(t, h, fz, 0, p, NULL)) / (2 * h);
}
