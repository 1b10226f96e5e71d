/* test_units - every unit against hand values, the bad numbers, the C locale
 * and the shortest round-trip formatting. */
#include <locale.h>
#include <stdlib.h>

#include "check.h"
#include "core/base/units.h"

#define PI 3.14159265358979323846

/* Parse TEXT as Q and return the SI value (NAN on failure). */
static double
si_of(const char *text, zmp_quantity q, double dflt)
{
	double v;
	char unit[ZMP_UNIT_MAX], msg[256];

	if (units_parse(text, q, dflt, &v, unit, sizeof unit, msg, sizeof msg) != 0) {
		fprintf(stderr, "unexpected failure: '%s': %s\n", text, msg);
		return NAN;
	}
	return v;
}

/* Parse must fail with a message containing WANT. */
static void
check_fail(const char *text, zmp_quantity q, const char *want)
{
	double v = 12345;
	char unit[ZMP_UNIT_MAX], msg[256] = "";

	CHECK(units_parse(text, q, 1.0, &v, unit, sizeof unit, msg, sizeof msg) == -1);
	CHECK(v == 12345);
	CHECK_STR_CONTAINS(msg, want);
}

static void
test_table(void)
{
	const double lb = 0.45359237, ft = 0.3048;

	CHECK_NEAR(si_of("2553 kg", ZMP_Q_MASS, 1), 2553, 0, 0);
	CHECK_NEAR(si_of("2553", ZMP_Q_MASS, 1), 2553, 0, 0);
	CHECK_NEAR(si_of("1500 g", ZMP_Q_MASS, 1), 1.5, 1e-15, 0);
	CHECK_NEAR(si_of("2.5 t", ZMP_Q_MASS, 1), 2500, 1e-15, 0);
	CHECK_NEAR(si_of("1 lb", ZMP_Q_MASS, 1), lb, 0, 0);
	CHECK_NEAR(si_of("5628 lb", ZMP_Q_MASS, 1), 5628 * lb, 1e-15, 0);

	CHECK_NEAR(si_of("1.70 m", ZMP_Q_LENGTH, 1), 1.70, 0, 0);
	CHECK_NEAR(si_of("74.7 cm", ZMP_Q_LENGTH, 1), 0.747, 1e-15, 0);
	CHECK_NEAR(si_of("747 mm", ZMP_Q_LENGTH, 1), 0.747, 1e-15, 0);
	CHECK_NEAR(si_of("1 in", ZMP_Q_LENGTH, 1), 0.0254, 0, 0);
	CHECK_NEAR(si_of("-5 ft", ZMP_Q_LENGTH, 1), -1.524, 1e-15, 0);

	CHECK_NEAR(si_of("1 rad", ZMP_Q_ANGLE, 1), 1, 0, 0);
	CHECK_NEAR(si_of("180 deg", ZMP_Q_ANGLE, 1), PI, 1e-15, 0);
	CHECK_NEAR(si_of("1", ZMP_Q_ANGLE, ZMP_DEG), PI / 180, 1e-15, 0);
	CHECK_NEAR(si_of("0.5 rad", ZMP_Q_ANGLE, ZMP_DEG), 0.5, 0, 0);

	CHECK_NEAR(si_of("22.35 m/s", ZMP_Q_SPEED, 1), 22.35, 0, 0);

	/* the time-domain quantities, against their definitions */
	CHECK_NEAR(si_of("4 s", ZMP_Q_TIME, 1), 4, 0, 0);
	CHECK_NEAR(si_of("250 ms", ZMP_Q_TIME, 1), 0.25, 1e-16, 0);
	CHECK_NEAR(si_of("1.5 min", ZMP_Q_TIME, 1), 90, 0, 0);
	CHECK_NEAR(si_of("2 sec", ZMP_Q_TIME, 1), 2, 0, 0);
	CHECK_NEAR(si_of("720 deg/s", ZMP_Q_ANGULAR_RATE, 1), 4 * PI, 1e-14, 0);
	CHECK_NEAR(si_of("1.5 \u00b0/s", ZMP_Q_ANGULAR_RATE, 1), 1.5 * PI / 180, 1e-15, 0);
	CHECK_NEAR(si_of("2 rad/s", ZMP_Q_ANGULAR_RATE, 1), 2, 0, 0);
	CHECK_NEAR(si_of("90 deg/s^2", ZMP_Q_ANGULAR_ACCEL, 1), PI / 2, 1e-15, 0);
	CHECK_NEAR(si_of("0.3 g", ZMP_Q_ACCEL, 1), 0.3 * 9.80665, 1e-15, 0);
	CHECK_NEAR(si_of("9.81 m/s\u00b2", ZMP_Q_ACCEL, 1), 9.81, 0, 0);
	CHECK_NEAR(si_of("9.81 m/s2", ZMP_Q_ACCEL, 1), 9.81, 0, 0);
	CHECK_NEAR(si_of("12 kN", ZMP_Q_FORCE, 1), 12000, 0, 0);
	CHECK_NEAR(si_of("1 lbf", ZMP_Q_FORCE, 1), lb * 9.80665, 1e-15, 0);
	check_fail("3 kg", ZMP_Q_TIME, "a mass");
	check_fail("3 deg", ZMP_Q_ANGULAR_RATE, "an angle");
	CHECK_NEAR(si_of("50 mph", ZMP_Q_SPEED, 1), 22.352, 1e-15, 0);
	CHECK_NEAR(si_of("90 km/h", ZMP_Q_SPEED, 1), 25, 1e-15, 0);

	CHECK_NEAR(si_of("3 Hz", ZMP_Q_FREQUENCY, 1), 3, 0, 0);
	CHECK_NEAR(si_of("6.283185307179586 rad/s", ZMP_Q_FREQUENCY, 1), 1, 1e-15, 0);

	CHECK_NEAR(si_of("1100 kg*m^2", ZMP_Q_INERTIA, 1), 1100, 0, 0);
	CHECK_NEAR(si_of("1 lb*ft^2", ZMP_Q_INERTIA, 1), lb * ft * ft, 1e-15, 0);
	CHECK_NEAR(si_of("1 lb*ft^2", ZMP_Q_INERTIA, 1), 0.0421401100938048, 1e-14, 0);

	CHECK_NEAR(si_of("130000 N/rad", ZMP_Q_CORNERING, 1), 130000, 0, 0);
	CHECK_NEAR(si_of("1 N/deg", ZMP_Q_CORNERING, 1), 180 / PI, 1e-15, 0);
	CHECK_NEAR(si_of("70450 N*m/rad", ZMP_Q_ROLL_STIFFNESS, 1), 70450, 0, 0);
	CHECK_NEAR(si_of("1229.6 N*m/deg", ZMP_Q_ROLL_STIFFNESS, 1), 1229.6 * 180 / PI, 1e-15, 0);
	CHECK_NEAR(si_of("6440 N*m*s/rad", ZMP_Q_ROLL_DAMPING, 1), 6440, 0, 0);
	CHECK_NEAR(si_of("2 N*m*s/deg", ZMP_Q_ROLL_DAMPING, 1), 360 / PI, 1e-15, 0);

	/* Spacing: none, several, tabs; exponents; signs. */
	CHECK_NEAR(si_of("784kg", ZMP_Q_MASS, 1), 784, 0, 0);
	CHECK_NEAR(si_of("  784 \t kg  ", ZMP_Q_MASS, 1), 784, 0, 0);
	CHECK_NEAR(si_of("1e-8", ZMP_Q_NONE, 1), 1e-8, 0, 0);
	CHECK_NEAR(si_of("+2.5E3 kg", ZMP_Q_MASS, 1), 2500, 0, 0);
	CHECK_NEAR(si_of(".5 m", ZMP_Q_LENGTH, 1), 0.5, 0, 0);
	CHECK_NEAR(si_of("5. m", ZMP_Q_LENGTH, 1), 5, 0, 0);

	CHECK(strcmp(units_si_name(ZMP_Q_MASS), "kg") == 0);
	CHECK(strcmp(units_si_name(ZMP_Q_ROLL_DAMPING), "N*m*s/rad") == 0);
	CHECK(strcmp(units_si_name(ZMP_Q_NONE), "") == 0);
	{
		double f;
		const char *kind;
		CHECK(units_factor(ZMP_Q_LENGTH, "ft", &f, &kind) == 0 && f == 0.3048);
		CHECK(units_factor(ZMP_Q_LENGTH, "kg", &f, &kind) == -1);
		CHECK(kind != NULL && strcmp(kind, "a mass") == 0);
		CHECK(units_factor(ZMP_Q_LENGTH, "furlong", &f, &kind) == -1 && kind == NULL);
	}
	{
		double num;
		char unit[ZMP_UNIT_MAX], msg[256];
		CHECK(units_parse_number("5628 lb", ZMP_Q_MASS, &num, unit, sizeof unit,
		                         msg, sizeof msg) == 0);
		CHECK(num == 5628 && strcmp(unit, "lb") == 0);
	}
}

/* Every other spelling (doc/config.md §1), each against its hand factor:
 * the same SI value as the table's spelling, and the same canonical name. */
static void
test_spellings(void)
{
	static const struct {
		const char *text;
		zmp_quantity q;
		double si;
		const char *canonical;
	} cases[] = {
		{ "100 lbs", ZMP_Q_MASS, 100 * 0.45359237, "lb" },
		{ "90 kph", ZMP_Q_SPEED, 25, "km/h" },
		{ "90 kmh", ZMP_Q_SPEED, 25, "km/h" },
		{ "90 km/hr", ZMP_Q_SPEED, 25, "km/h" },
		{ "90km/hr", ZMP_Q_SPEED, 25, "km/h" },
		{ "50 mi/h", ZMP_Q_SPEED, 22.352, "mph" },
		{ "50 mi/hr", ZMP_Q_SPEED, 22.352, "mph" },
		{ "180 \302\260", ZMP_Q_ANGLE, PI, "deg" },            /* degree sign */
		{ "180\302\260", ZMP_Q_ANGLE, PI, "deg" },
		{ "1100 kgm^2", ZMP_Q_INERTIA, 1100, "kg*m^2" },
		{ "1100 kg m^2", ZMP_Q_INERTIA, 1100, "kg*m^2" },
		{ "1100 kg.m^2", ZMP_Q_INERTIA, 1100, "kg*m^2" },
		{ "1100 kg\302\267m\302\262", ZMP_Q_INERTIA, 1100, "kg*m^2" },  /* kg·m² */
		{ "1100 kg*m\302\262", ZMP_Q_INERTIA, 1100, "kg*m^2" },
		{ "1 lbft^2", ZMP_Q_INERTIA, 0.45359237 * 0.3048 * 0.3048, "lb*ft^2" },
		{ "1 lb ft^2", ZMP_Q_INERTIA, 0.45359237 * 0.3048 * 0.3048, "lb*ft^2" },
		{ "1 N/\302\260", ZMP_Q_CORNERING, 180 / PI, "N/deg" },
		{ "70450 Nm/rad", ZMP_Q_ROLL_STIFFNESS, 70450, "N*m/rad" },
		{ "70450 N m/rad", ZMP_Q_ROLL_STIFFNESS, 70450, "N*m/rad" },
		{ "1 Nm/deg", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" },
		{ "1 N.m/deg", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" },
		{ "1 N-m/deg", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" },
		{ "1 N\302\267m/deg", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" },    /* N·m */
		{ "1 N\342\213\205m/deg", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" }, /* N⋅m */
		{ "1 N * m/deg", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" },
		{ "1 Nm/\302\260", ZMP_Q_ROLL_STIFFNESS, 180 / PI, "N*m/deg" },
		{ "6440 Nms/rad", ZMP_Q_ROLL_DAMPING, 6440, "N*m*s/rad" },
		{ "6440 N m s/rad", ZMP_Q_ROLL_DAMPING, 6440, "N*m*s/rad" },
		{ "6440 N.m.s/rad", ZMP_Q_ROLL_DAMPING, 6440, "N*m*s/rad" },
		{ "6440 Nm/(rad/s)", ZMP_Q_ROLL_DAMPING, 6440, "N*m*s/rad" },
		{ "6440 N*m/(rad/s)", ZMP_Q_ROLL_DAMPING, 6440, "N*m*s/rad" },
		{ "1 Nms/deg", ZMP_Q_ROLL_DAMPING, 180 / PI, "N*m*s/deg" },
		{ "1 Nm/(deg/s)", ZMP_Q_ROLL_DAMPING, 180 / PI, "N*m*s/deg" },
		{ "1 N\302\267m/(\302\260/s)", ZMP_Q_ROLL_DAMPING, 180 / PI, "N*m*s/deg" },
	};
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		const char *u = cases[i].text, *canon;
		double num;
		char unit[ZMP_UNIT_MAX], msg[256];

		CHECK_NEAR(si_of(u, cases[i].q, 1), cases[i].si, 1e-15, 0);
		/* the unit is kept as written, and names the table's unit */
		CHECK(units_parse_number(u, cases[i].q, &num, unit, sizeof unit, msg, sizeof msg) == 0);
		canon = units_canonical(cases[i].q, unit);
		if (canon == NULL || strcmp(canon, cases[i].canonical) != 0) {
			check_failures++;
			fprintf(stderr, "units_canonical('%s') = %s, want %s\n", unit,
			        canon ? canon : "NULL", cases[i].canonical);
		}
		check_count++;
	}
	CHECK(strcmp(units_canonical(ZMP_Q_MASS, "kg"), "kg") == 0);
	CHECK(units_canonical(ZMP_Q_LENGTH, "kg") == NULL);
	CHECK(units_canonical(ZMP_Q_LENGTH, "furlong") == NULL);
	{
		/* a spelling of another kind's unit still says which kind */
		double f;
		const char *kind;
		CHECK(units_factor(ZMP_Q_ROLL_STIFFNESS, "Nms/deg", &f, &kind) == -1);
		CHECK(kind != NULL && strcmp(kind, "a roll damping") == 0);
	}
	/* A separator joins two unit symbols only; case is kept. */
	check_fail("1 .kg", ZMP_Q_MASS, "unknown unit '.kg'");
	check_fail("1 k g", ZMP_Q_MASS, "unknown unit 'k g'");
	check_fail("1 kg.", ZMP_Q_MASS, "unknown unit 'kg.'");
	check_fail("1 Nm/deg", ZMP_Q_CORNERING, "unit 'Nm/deg' is a roll stiffness, expected a "
	           "cornering stiffness (N/rad, N/deg)");
	check_fail("90 KPH", ZMP_Q_SPEED, "unknown unit 'KPH' (units are case-sensitive: 'kph'?), "
	           "expected a speed (m/s, km/h, mph)");
	check_fail("1 HZ", ZMP_Q_FREQUENCY, "(units are case-sensitive: 'Hz'?)");
	check_fail("1 KG", ZMP_Q_MASS, "(units are case-sensitive: 'kg'?)");
	check_fail("1 NM/DEG", ZMP_Q_ROLL_STIFFNESS, "(units are case-sensitive: 'Nm/deg'?)");
	check_fail("1 HZ", ZMP_Q_MASS, "unknown unit 'HZ', expected a mass");   /* no hint across kinds */
	check_fail("+10%", ZMP_Q_MASS, "'%' is not a unit: a change by a share of the value "
	           "(+10%, -5%) is an edit (--set KEY=+10%, :set KEY +10%), not a value");
}

/* units_relative: what is a relative change, what is refused and why. */
static void
check_rel_parse(const char *text, int want_rc, double want_pct, const char *want_msg)
{
	double pct = 12345;
	char msg[256] = "";
	int rc = units_relative(text, &pct, msg, sizeof msg);

	CHECK(rc == want_rc);
	if (rc != want_rc)
		fprintf(stderr, "  units_relative('%s') = %d: %s\n", text, rc, msg);
	if (want_rc == 1)
		CHECK(pct == want_pct);
	else
		CHECK(pct == 12345);
	if (want_msg != NULL)
		CHECK_STR_CONTAINS(msg, want_msg);
}

static void
test_relative(void)
{
	check_rel_parse("+10%", 1, 10, NULL);
	check_rel_parse("-5%", 1, -5, NULL);
	check_rel_parse("  +2.5 %  ", 1, 2.5, NULL);
	check_rel_parse("-0.5%", 1, -0.5, NULL);
	check_rel_parse("+1e1%", 1, 10, NULL);
	check_rel_parse("2600 kg", 0, 0, NULL);
	check_rel_parse("+2600", 0, 0, NULL);
	check_rel_parse("10%", -1, 0, "'10%': a change by a share of the value needs its sign");
	check_rel_parse("%", -1, 0, "needs its sign");
	check_rel_parse("+%", -1, 0, "'+%': bad change by a share of the value");
	check_rel_parse("+x%", -1, 0, "bad change");
	check_rel_parse("+1e999%", -1, 0, "bad change");
	check_rel_parse("+10% kg", -1, 0, "is a signed number and '%' only");
	check_rel_parse("+10 kg%", -1, 0, "is a signed number and '%' only");
	check_rel_parse("+10%%", -1, 0, "is a signed number and '%' only");
	check_rel_parse("+10%5", -1, 0, "is a signed number and '%' only");
	check_rel_parse("+10", 0, 0, NULL);

	/* hand products, exact as decimals */
	CHECK(units_relative_apply(2553, 10) == 2808.3);
	CHECK(units_relative_apply(2553, -5) == 2425.35);
	CHECK(units_relative_apply(0.747, 10) == 0.8217);
	CHECK(units_relative_apply(5628, 10) == 6190.8);
	CHECK(units_relative_apply(-1.524, 10) == -1.6764);
	CHECK(units_relative_apply(22.35, 2.5) == 22.90875);
	CHECK(units_relative_apply(1.0 / 3.0, 10) == 0.366666666666667);   /* 15 digits */
	CHECK(units_relative_apply(2553, -100) == 0);
	CHECK(units_relative_apply(0.5, -150) == -0.25);
	CHECK(!isfinite(units_relative_apply(1e308, 1e10)));
}

static void
test_errors(void)
{
	check_fail("1 kg", ZMP_Q_LENGTH, "unit 'kg' is a mass, expected a length (m, cm, mm, in, ft)");
	check_fail("1 m", ZMP_Q_MASS, "unit 'm' is a length, expected a mass (kg, g, t, lb)");
	check_fail("1 Hz", ZMP_Q_SPEED, "unit 'Hz' is a frequency, expected a speed (m/s, km/h, mph)");
	check_fail("1 N/rad", ZMP_Q_ROLL_STIFFNESS, "is a cornering stiffness, expected a roll stiffness");
	check_fail("1 deg", ZMP_Q_INERTIA, "is an angle");
	check_fail("12 kgs", ZMP_Q_MASS, "unknown unit 'kgs', expected a mass");
	check_fail("1 KG", ZMP_Q_MASS, "unknown unit 'KG'");
	check_fail("nan", ZMP_Q_MASS, "bad number 'nan'");
	check_fail("NAN kg", ZMP_Q_MASS, "bad number");
	check_fail("inf", ZMP_Q_MASS, "bad number 'inf'");
	check_fail("-infinity", ZMP_Q_MASS, "bad number");
	check_fail("1e400", ZMP_Q_MASS, "out of range");
	check_fail("-1e400 kg", ZMP_Q_MASS, "out of range");
	check_fail("1e308 t", ZMP_Q_MASS, "out of range");   /* finite number, overflows in SI */
	check_fail("0x10", ZMP_Q_MASS, "hexadecimal");
	check_fail("0x1p3", ZMP_Q_MASS, "hexadecimal");
	check_fail("1.2.3", ZMP_Q_MASS, "bad number '1.2.3'");
	check_fail("", ZMP_Q_MASS, "empty value");
	check_fail("   ", ZMP_Q_MASS, "empty value");
	check_fail("kg", ZMP_Q_MASS, "bad number 'kg'");
	check_fail("1e", ZMP_Q_NONE, "bad number");
	check_fail("1e+ kg", ZMP_Q_MASS, "bad number");
	check_fail("1,5", ZMP_Q_NONE, "without a unit");
	check_fail("1,5 kg", ZMP_Q_MASS, "unknown unit ',5 kg'");
	check_fail("1 2", ZMP_Q_MASS, "unknown unit '2'");
	check_fail("1--2", ZMP_Q_MASS, "bad number");
	check_fail("1e-8 Hz", ZMP_Q_NONE, "takes a plain number without a unit, not 'Hz'");

	{
		double v = 7;
		CHECK(units_strtod("1.5", &v) == 0 && v == 1.5);
		CHECK(units_strtod("-2e3", &v) == 0 && v == -2000);
		CHECK(units_strtod("1.5 ", &v) == -1);
		CHECK(units_strtod("", &v) == -1);
		CHECK(units_strtod("nan", &v) == -1);
		CHECK(units_strtod("0x10", &v) == -1);
		CHECK(units_strtod("1e999", &v) == -1);
		CHECK(v == -2000);
	}
}

static void
test_locale(void)
{
	static const char *const comma_locales[] = {
		"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8",
		"ru_RU.UTF-8", "de_DE", NULL
	};
	int i;
	const char *got = NULL;
	char buf[64];

	char dir[] = "/tmp/zmp-locale-XXXXXX", cmd[256];
	int made = 0;

	for (i = 0; comma_locales[i] && got == NULL; i++)
		got = setlocale(LC_ALL, comma_locales[i]);
	/* Minimal systems ship no locales; build one if the tools are there,
	 * so the comma-decimal case is really exercised. */
	if (got == NULL && mkdtemp(dir) != NULL) {
		made = 1;
		snprintf(cmd, sizeof cmd, "localedef -i de_DE -f UTF-8 %s/de_DE.UTF-8 "
		         ">/dev/null 2>&1", dir);
		if (system(cmd) == 0 && setenv("LOCPATH", dir, 1) == 0)
			got = setlocale(LC_ALL, "de_DE.UTF-8");
	}
	if (got == NULL) {
		printf("test_units: no comma-decimal locale installed; "
		       "checking under the C locale only\n");
	} else {
		/* The locale is in force: its printf really writes a comma. */
		snprintf(buf, sizeof buf, "%.1f", 1.5);
		CHECK(strcmp(buf, "1,5") == 0);
	}
	CHECK_NEAR(si_of("1.5", ZMP_Q_NONE, 1), 1.5, 0, 0);
	CHECK_NEAR(si_of("0.747 m", ZMP_Q_LENGTH, 1), 0.747, 0, 0);
	check_fail("1,5", ZMP_Q_NONE, "without a unit");
	CHECK(units_format(0.747, ZMP_Q_LENGTH, "", 1, buf, sizeof buf) == 0);
	CHECK(strcmp(buf, "0.747") == 0);
	CHECK(units_format(2553, ZMP_Q_MASS, "", 1, buf, sizeof buf) == 0);
	CHECK(strcmp(buf, "2553") == 0);
	setlocale(LC_ALL, "C");
	if (made) {
		snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
		if (system(cmd) != 0)
			fprintf(stderr, "test_units: could not remove %s\n", dir);
	}
}

/* format(v) must read back to v exactly, and be no longer than needed. */
static void
check_format_x(double v, zmp_quantity q, const char *unit, double dflt, const char *want,
               int exact)
{
	char buf[64], text[96];
	double back;

	CHECK(units_format(v, q, unit, dflt, buf, sizeof buf) == 0);
	if (want != NULL && strcmp(buf, want) != 0) {
		check_failures++;
		fprintf(stderr, "units_format(%.17g, %s) = '%s', want '%s'\n", v, unit, buf, want);
	}
	snprintf(text, sizeof text, "%s %s", buf, unit);
	back = si_of(text, q, dflt);
	if (want != NULL || exact)
		CHECK(back == v);
	else    /* not every double is a decimal times the factor: an ulp or two */
		CHECK_NEAR(back, v, 4.5e-16, 0);
}

static void
check_format(double v, zmp_quantity q, const char *unit, double dflt, const char *want)
{
	check_format_x(v, q, unit, dflt, want, 1);
}

static void
test_format(void)
{
	const double lb = 0.45359237;
	char buf[64];
	double v;
	int i;

	check_format(2553, ZMP_Q_MASS, "kg", 1, "2553");
	check_format(2553, ZMP_Q_MASS, "", 1, "2553");
	check_format(2600 * lb, ZMP_Q_MASS, "lb", 1, "2600");
	check_format(0.747, ZMP_Q_LENGTH, "m", 1, "0.747");
	check_format(0.747, ZMP_Q_LENGTH, "mm", 1, "747");
	check_format(1000, ZMP_Q_MASS, "kg", 1, "1000");
	check_format(130000, ZMP_Q_CORNERING, "N/rad", 1, "130000");
	check_format(1e-8, ZMP_Q_NONE, "", 1, "1e-8");
	check_format(1e-14, ZMP_Q_NONE, "", 1, "1e-14");
	check_format(0.1, ZMP_Q_FREQUENCY, "Hz", 1, "0.1");
	check_format(-1.524, ZMP_Q_LENGTH, "m", 1, "-1.524");
	check_format(1e20, ZMP_Q_MASS, "kg", 1, "1e20");
	check_format(ZMP_DEG, ZMP_Q_ANGLE, "", ZMP_DEG, "1");
	check_format(ZMP_DEG, ZMP_Q_ANGLE, "deg", 1, "1");
	check_format(22.352, ZMP_Q_SPEED, "mph", 1, NULL);
	check_format(1.0 / 3.0, ZMP_Q_LENGTH, "m", 1, "0.3333333333333333");
	check_format(0.1 + 0.2, ZMP_Q_LENGTH, "m", 1, "0.30000000000000004");
	check_format(0, ZMP_Q_LENGTH, "m", 1, "0");

	/* A spread of awkward values through awkward factors. */
	v = 1.234567890123e-3;
	for (i = 0; i < 200; i++) {
		check_format(v, ZMP_Q_MASS, "kg", 1, NULL);
		check_format_x(v, ZMP_Q_MASS, "lb", 1, NULL, 0);
		check_format_x(v, ZMP_Q_INERTIA, "lb*ft^2", 1, NULL, 0);
		check_format_x(v, ZMP_Q_SPEED, "km/h", 1, NULL, 0);
		/* A number typed in the unit always comes back exactly. */
		check_format(floor(v * 1000) / 1000 * 0.45359237, ZMP_Q_MASS, "lb", 1, NULL);
		v *= 1.6180339887;
	}
	CHECK(units_format(1, ZMP_Q_MASS, "m", 1, buf, sizeof buf) == -1);
	CHECK(units_format(2553, ZMP_Q_MASS, "kg", 1, buf, 3) == -1);
}

int
main(void)
{
	test_table();
	test_spellings();
	test_relative();
	test_errors();
	test_locale();
	test_format();
	return check_done("test_units");
}
