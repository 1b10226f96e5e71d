/* test_config - the .cfg layer: the examples against hand values, every error
 * path with its FILE:LINE: key, includes, edits, saving and rebasing. */
#include <dirent.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "core/config/config.h"
#include "core/config/config_int.h"   /* the key tables, walked by test_key_table */
#include "core/base/err.h"
#include "core/base/suggest.h"
#include "core/model/vehicle.h"
#include "example_vehicle.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif
#define EXAMPLES ZMP_SRCDIR "/share/zmptui/examples/"
#define DEG (3.14159265358979323846 / 180.0)

static char tmpdir[4096];

/* ---- helpers -------------------------------------------------------------- */

static void
write_file(const char *name, const char *text)
{
	char path[8192];
	FILE *f;

	snprintf(path, sizeof path, "%s/%s", tmpdir, name);
	f = fopen(path, "w");
	if (f == NULL || fputs(text, f) == EOF || fclose(f) != 0) {
		fprintf(stderr, "cannot write %s\n", path);
		exit(99);
	}
}

static char *
read_all(const char *path)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	long n;

	if (f == NULL)
		return NULL;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	fseek(f, 0, SEEK_SET);
	buf = malloc((size_t)n + 1);
	if (buf == NULL || fread(buf, 1, (size_t)n, f) != (size_t)n) {
		fclose(f);
		free(buf);
		return NULL;
	}
	buf[n] = '\0';
	fclose(f);
	return buf;
}

static const char *
tpath(const char *name)
{
	static char path[8192];   /* test helper: one at a time */

	snprintf(path, sizeof path, "%s/%s", tmpdir, name);
	return path;
}

/* A complete, valid [vehicle] section, lines 1-15. */
static const char VEH[] =
	"[vehicle]\n"                               /* 1 */
	"mass = 2553 kg\n"                          /* 2 */
	"sprung_mass = 2050 kg\n"                   /* 3 */
	"cg_to_front_axle = 1.416 m\n"              /* 4 */
	"cg_to_rear_axle = 1.924 m\n"               /* 5 */
	"track_width = 1.70 m\n"                    /* 6 */
	"cg_height = 0.747 m\n"                     /* 7 */
	"roll_axis_height = 0.50 m\n"               /* 8 */
	"unsprung_cg_height = 0.387 m\n"            /* 9 */
	"roll_inertia = 1100 kg*m^2\n"              /* 10 */
	"yaw_inertia = 6400 kg*m^2\n"               /* 11 */
	"cornering_stiffness_front = 130000 N/rad\n"/* 12 */
	"cornering_stiffness_rear = 150000 N/rad\n" /* 13 */
	"roll_stiffness = 70450 N*m/rad\n"          /* 14 */
	"roll_damping = 6440 N*m*s/rad\n";          /* 15 */

/* VEH with line LINE (1-based) replaced by REPL ("" deletes it, NULL keeps
 * all), then TAIL appended.  Caller frees. */
static char *
veh_with(int line, const char *repl, const char *tail)
{
	size_t cap = sizeof VEH + (repl ? strlen(repl) : 0) + strlen(tail) + 8;
	char *out = malloc(cap), *o = out;
	const char *s = VEH;
	int n = 1;

	while (*s) {
		const char *nl = strchr(s, '\n');
		size_t len = (size_t)(nl - s) + 1;
		if (repl != NULL && n == line) {
			if (repl[0] != '\0')
				o += sprintf(o, "%s\n", repl);
		} else {
			memcpy(o, s, len);
			o += len;
		}
		s += len;
		n++;
	}
	strcpy(o, tail);
	return out;
}

static int
load_fails_with(const char *text, size_t len, const char *want, int line)
{
	zmp_err err;
	zmp_config *c;
	int ok;

	zmp_err_clear(&err);
	c = config_load_string(text, len, "bad.cfg", tmpdir, &err);
	ok = c == NULL && strstr(err.msg, want) != NULL && err.cls != ZMP_OK;
	check_count++;
	if (!ok) {
		check_failures++;
		fprintf(stderr, "test_config.c:%d: want error containing \"%s\", got %s\"%s\"\n",
		        line, want, c ? "SUCCESS " : "", err.msg);
	}
	config_free(c);
	return ok;
}

#define FAILS(text, want) load_fails_with((text), strlen(text), (want), __LINE__)
#define FAILS_LEN(text, len, want) load_fails_with((text), (len), (want), __LINE__)

/* VEH with a replaced line must fail with WANT. */
#define FAILS_VEH(line, repl, tail, want) do { char *t_ = veh_with((line), (repl), (tail)); \
	load_fails_with(t_, strlen(t_), (want), __LINE__); free(t_); } while (0)

static zmp_config *
load_ok(const char *text, int line)
{
	zmp_err err;
	zmp_config *c;

	zmp_err_clear(&err);
	c = config_load_string(text, strlen(text), "ok.cfg", tmpdir, &err);
	check_count++;
	if (c == NULL) {
		check_failures++;
		fprintf(stderr, "test_config.c:%d: unexpected error: %s\n", line, err.msg);
	}
	return c;
}
#define LOAD_OK(text) load_ok((text), __LINE__)

static void
veh_ok(const char *tail, int line)
{
	char *t = veh_with(0, NULL, tail);
	config_free(load_ok(t, line));
	free(t);
}
#define VEH_OK(tail) veh_ok((tail), __LINE__)

/* ---- the examples ------------------------------------------------------------ */

static void
check_unladen_values(const zmp_vehicle *v)
{
	CHECK_NEAR(v->mass, 2553, 0, 0);
	CHECK_NEAR(v->sprung_mass, 2050, 0, 0);
	CHECK_NEAR(v->cg_to_front_axle, 1.416, 0, 0);
	CHECK_NEAR(v->cg_to_rear_axle, 1.924, 0, 0);
	CHECK_NEAR(v->track_width, 1.70, 0, 0);
	CHECK_NEAR(v->cg_height, 0.747, 0, 0);
	CHECK_NEAR(v->roll_axis_height, 0.50, 0, 0);
	CHECK_NEAR(v->unsprung_cg_height, 0.387, 0, 0);
	CHECK_NEAR(v->roll_inertia, 1100, 0, 0);
	CHECK_NEAR(v->pitch_inertia, 4800, 0, 0);
	CHECK_NEAR(v->yaw_inertia, 6400, 0, 0);
	CHECK_NEAR(v->product_inertia_xz, 0, 0, 0);
	CHECK_NEAR(v->product_inertia_yz, 0, 0, 0);
	CHECK_NEAR(v->cornering_stiffness_front, 130000, 0, 0);
	CHECK_NEAR(v->cornering_stiffness_rear, 150000, 0, 0);
	CHECK_NEAR(v->roll_stiffness, 70450, 0, 0);
	CHECK_NEAR(v->roll_damping, 6440, 0, 0);
}

static void
check_default_test(const zmp_test *t)
{
	CHECK_NEAR(t->speed, 22.35, 0, 0);
	CHECK_NEAR(t->steer_amplitude, 1 * DEG, 1e-15, 0);
	CHECK_NEAR(t->bank_angle, 0, 0, 0);
	CHECK_NEAR(t->f_min, 0.1, 0, 0);
	CHECK_NEAR(t->f_max, 3.0, 0, 0);
	CHECK(t->points == 30);
	CHECK(t->spacing == ZMP_SPACING_LOG);
	CHECK(t->settle == 3);
	CHECK(t->cycles == 4);
	CHECK_NEAR(t->tolerance, 1e-8, 0, 0);
}

static void
test_examples(void)
{
	zmp_err err;
	zmp_config *u, *l;
	const zmp_vehicle *v;
	const zmp_payload *p;
	zmp_derived d, du;
	zmp_test def;
	double zs, mp, msp, s, hp, xsp, zsp, Ixx, Ixz, Iyy, Izz;

	zmp_test_defaults(&def);
	check_default_test(&def);

	u = config_load(EXAMPLES "gmc2500-unladen.cfg", &err);
	CHECK(u != NULL);
	if (u == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	v = config_vehicle(u);
	CHECK(strcmp(v->name, "1989 GMC 2500 pickup, unladen") == 0);
	check_unladen_values(v);
	CHECK(v->npayloads == 0);
	check_default_test(config_test(u));
	CHECK(config_include_path(u) == NULL);
	CHECK(strcmp(config_path(u), EXAMPLES "gmc2500-unladen.cfg") == 0);

	/* doc/physics.md §6: SSF 1.138, 57.6 % front, roll gradient ~6 deg/g,
	 * zeta ~0.35. */
	CHECK(vehicle_derive(v, &du, &err) == 0);
	CHECK_NEAR(du.ssf, 1.138, 0, 5e-4);
	CHECK_NEAR(v->cg_to_rear_axle / (v->cg_to_front_axle + v->cg_to_rear_axle), 0.576, 0, 5e-4);
	{
		double mgh = du.ms * ZMP_G * du.hs;
		double grad = du.ms * du.hs * ZMP_G / (du.Kphi - mgh) / DEG;   /* deg per g */
		double zeta = du.Cphi / (2 * sqrt((du.Kphi - mgh) * du.IxxR));
		CHECK_NEAR(grad, 6.0, 0, 0.1);
		CHECK_NEAR(zeta, 0.35, 0, 0.01);
	}

	l = config_load(EXAMPLES "gmc2500-loaded.cfg", &err);
	CHECK(l != NULL);
	if (l == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		config_free(u);
		return;
	}
	v = config_vehicle(l);
	CHECK(strcmp(v->name, "1989 GMC 2500 pickup, 784 kg rack") == 0);
	check_unladen_values(v);                 /* the unladen values, inherited */
	check_default_test(config_test(l));      /* [test] inherited too */
	CHECK(config_include_path(l) != NULL);
	CHECK_STR_CONTAINS(config_include_path(l), "gmc2500-unladen.cfg");
	CHECK(v->npayloads == 1);
	p = &v->payloads[0];
	CHECK(strcmp(p->name, "rack") == 0);
	CHECK_NEAR(p->mass, 784, 0, 0);
	CHECK_NEAR(p->x, -1.524, 0, 0);
	CHECK_NEAR(p->height, 1.6, 0, 0);
	CHECK_NEAR(p->roll_inertia, 163, 0, 0);
	CHECK_NEAR(p->pitch_inertia, 0, 0, 0);
	CHECK_NEAR(p->yaw_inertia, 300, 0, 0);

	/* The folding (doc/physics.md §5) by hand, numbers written out. */
	CHECK(vehicle_derive(v, &d, &err) == 0);
	zs = (2553 * 0.747 - 503 * 0.387) / 2050;
	mp = 3337;
	msp = 2834;
	s = 784 * -1.524 / 3337;
	hp = (2553 * 0.747 + 784 * 1.6) / 3337;
	xsp = 784 * -1.524 / 2834;
	zsp = (2050 * zs + 784 * 1.6) / 2834;
	Ixx = 1100 + 2050 * (zsp - zs) * (zsp - zs) + 784 * (1.6 - zsp) * (1.6 - zsp) + 163;
	Ixz = 0 + 2050 * (0 - xsp) * (zs - zsp) + 784 * (-1.524 - xsp) * (1.6 - zsp);
	Iyy = 4800 + 2553 * (s * s + (hp - 0.747) * (hp - 0.747))
	      + 784 * ((-1.524 - s) * (-1.524 - s) + (1.6 - hp) * (1.6 - hp)) + 0;
	Izz = 6400 + 2553 * s * s + 784 * (-1.524 - s) * (-1.524 - s) + 300;
	CHECK_NEAR(zs, 0.83533, 0, 1e-5);      /* sanity of the hand numbers */
	CHECK_NEAR(hp, 0.94741, 0, 1e-5);
	CHECK_NEAR(d.m, mp, 1e-15, 0);
	CHECK_NEAR(d.ms, msp, 1e-15, 0);
	CHECK_NEAR(d.mu, 503, 1e-12, 0);
	CHECK_NEAR(d.h, hp, 1e-14, 0);
	CHECK_NEAR(d.zs, zsp, 1e-14, 0);
	CHECK_NEAR(d.hs, zsp - 0.5, 1e-14, 0);
	CHECK_NEAR(d.a, 1.416 - s, 1e-14, 0);
	CHECK_NEAR(d.b, 1.924 + s, 1e-14, 0);
	CHECK_NEAR(d.Ixx, Ixx, 1e-13, 0);
	CHECK_NEAR(d.Ixz, Ixz, 1e-13, 1e-12);
	CHECK_NEAR(d.Iyy, Iyy, 1e-13, 0);
	CHECK_NEAR(d.Izz, Izz, 1e-13, 0);
	CHECK_NEAR(d.IxxR, Ixx + msp * (zsp - 0.5) * (zsp - 0.5), 1e-13, 0);
	CHECK_NEAR(d.ssf, 1.70 / (2 * hp), 1e-14, 0);
	/* The paper's point: the load raises the CG and lowers the SSF. */
	CHECK(d.h > du.h && d.ssf < du.ssf);

	config_free(u);
	config_free(l);
}

/* ---- errors ---------------------------------------------------------------- */

static void
test_errors(void)
{
	char *t, big[70000 + 64], many[64 * 1024];
	int i, n;

	/* Numbers and units. */
	FAILS_VEH(2, "mass = 2553.0.0 kg", "", "bad.cfg:2: mass: bad number '2553.0.0 kg'");
	FAILS_VEH(2, "mass = 2553 m", "",
	          "bad.cfg:2: mass: unit 'm' is a length, expected a mass (kg, g, t, lb)");
	FAILS_VEH(2, "mass = nan", "", "bad.cfg:2: mass: bad number 'nan'");
	FAILS_VEH(2, "mass = inf kg", "", "bad.cfg:2: mass: bad number");
	FAILS_VEH(2, "mass = 1e400 kg", "", "bad.cfg:2: mass: number out of range");
	FAILS_VEH(2, "mass = 0x10", "", "bad.cfg:2: mass: bad number '0x10': hexadecimal");
	FAILS_VEH(2, "mass = 12 kgs", "", "bad.cfg:2: mass: unknown unit 'kgs'");
	FAILS_VEH(2, "mass = 2553,5 kg", "", "bad.cfg:2: mass: unknown unit ',5 kg'");
	FAILS_VEH(2, "mass =", "", "bad.cfg:2: mass: missing value");
	FAILS_VEH(2, "mass = # nothing", "", "bad.cfg:2: mass: missing value");
	FAILS_VEH(12, "cornering_stiffness_front = 130000 N*m/rad", "",
	          "bad.cfg:12: cornering_stiffness_front: unit 'N*m/rad' is a roll stiffness, "
	          "expected a cornering stiffness (N/rad, N/deg)");
	FAILS_VEH(0, NULL, "[test]\nspeed = 30 Hz\n",
	          "bad.cfg:17: speed: unit 'Hz' is a frequency, expected a speed");
	FAILS_VEH(0, NULL, "[test]\ntolerance = 1e-8 Hz\n",
	          "bad.cfg:17: tolerance: takes a plain number without a unit");
	FAILS_VEH(0, NULL, "[test]\npoints = 2.5\n", "bad.cfg:17: points: must be a whole number");
	FAILS_VEH(0, NULL, "[test]\npoints = 30 Hz\n", "bad.cfg:17: points: must be a whole number");
	FAILS_VEH(0, NULL, "[test]\ncycles = 1e2\n", "bad.cfg:17: cycles: must be a whole number");
	FAILS_VEH(0, NULL, "[test]\nspacing = logarithmic\n",
	          "bad.cfg:17: spacing: must be log or linear, not 'logarithmic'");

	/* Keys and sections. */
	FAILS_VEH(0, NULL, "wheels = 4\n", "bad.cfg:16: wheels: unknown key in [vehicle]");
	FAILS_VEH(2, "Mass = 2553 kg", "", "bad.cfg:2: Mass: unknown key in [vehicle]");
	FAILS_VEH(0, NULL, "[test]\nmass = 3\n", "bad.cfg:17: mass: unknown key in [test]");
	FAILS_VEH(0, NULL, "[payload box]\nmass = 1 kg\nwidth = 2 m\n",
	          "bad.cfg:18: payload.box.width: unknown key in [payload]");
	FAILS_VEH(0, NULL, "mass = 2600 kg\n",
	          "bad.cfg:16: mass: duplicate key (first set at line 2)");
	FAILS_VEH(0, NULL, "[test]\npoints = 3\npoints = 4\n",
	          "bad.cfg:18: points: duplicate key (first set at line 17)");
	FAILS_VEH(7, "", "", "bad.cfg:1: cg_height: required key missing in [vehicle]");
	FAILS_VEH(15, "", "", "bad.cfg:1: roll_damping: required key missing");
	FAILS_VEH(0, NULL, "[payload box]\nx = 0 m\nheight = 1 m\n",
	          "bad.cfg:16: payload.box.mass: required key missing in [payload box]");
	FAILS_VEH(0, NULL, "[payload box]\nmass = 5 kg\nx = 0 m\n",
	          "bad.cfg:16: payload.box.height: required key missing");
	FAILS_VEH(0, NULL, "[vehicel]\n", "bad.cfg:16: [vehicel]: unknown section "
	          "(expected [vehicle], [test], [tyre], [measured], [payload NAME] or [manoeuvre NAME])");
	FAILS_VEH(0, NULL, "[Vehicle]\n", "bad.cfg:16: [Vehicle]: unknown section");
	FAILS_VEH(0, NULL, "[payload]\n", "bad.cfg:16: [payload]: a payload section needs a name");
	FAILS_VEH(0, NULL, "[payload a.b]\n", "bad.cfg:16: [payload a.b]: bad payload name 'a.b'");
	FAILS_VEH(0, NULL, "[vehicle]\n", "bad.cfg:16: [vehicle]: duplicate section (first at line 1)");
	FAILS_VEH(0, NULL, "[test]\n[test]\n", "bad.cfg:17: [test]: duplicate section (first at line 16)");
	FAILS_VEH(0, NULL, "[payload p]\nmass=1\nx=0\nheight=1\n[payload p]\n",
	          "bad.cfg:20: [payload p]: duplicate section (first at line 16)");
	FAILS_VEH(0, NULL, "[test\n", "bad.cfg:16: section header without ']'");
	FAILS_VEH(0, NULL, "[test] speed = 3\n", "bad.cfg:16: text after the section header");
	FAILS("mass = 2553 kg\n[vehicle]\n", "bad.cfg:1: mass: outside any section");
	FAILS_VEH(0, NULL, "just some words\n", "bad.cfg:16: expected 'key = value'");
	FAILS_VEH(0, NULL, "= 3\n", "bad.cfg:16: expected 'key = value'");
	FAILS_VEH(0, NULL, "include = other.cfg\n",
	          "bad.cfg:16: include: must come before any section");
	FAILS("include = a.cfg\ninclude = b.cfg\n",
	      "bad.cfg:2: include: only one include per file (first at line 1)");

	/* Quoting. */
	FAILS_VEH(0, NULL, "name = \"Truck #2\n", "bad.cfg:16: name: missing closing '\"'");
	FAILS_VEH(0, NULL, "name = \"Truck\" 2\n", "bad.cfg:16: name: text after the closing '\"'");
	FAILS_VEH(0, NULL, "name = \"a\\n\"\n", "bad.cfg:16: name: unknown escape");
	FAILS_VEH(0, NULL, "name = \"\"\n", "bad.cfg:16: name: empty value");
	memset(big, 'x', 300);
	memcpy(big, "name = ", 7);
	strcpy(big + 300, "\n");
	FAILS_VEH(0, NULL, big, "bad.cfg:16: name: longer than 255 bytes");

	/* Non-physical values, each at its own line. */
	FAILS_VEH(2, "mass = -1 kg", "", "bad.cfg:2: mass: must be > 0");
	FAILS_VEH(2, "mass = 0", "", "bad.cfg:2: mass: must be > 0");
	FAILS_VEH(3, "sprung_mass = 3000 kg", "", "bad.cfg:3: sprung_mass: must not exceed mass");
	FAILS_VEH(3, "sprung_mass = 0 kg", "", "bad.cfg:3: sprung_mass: must be > 0");
	FAILS_VEH(4, "cg_to_front_axle = 0 m", "", "bad.cfg:4: cg_to_front_axle: must be > 0");
	FAILS_VEH(5, "cg_to_rear_axle = -1 m", "", "bad.cfg:5: cg_to_rear_axle: must be > 0");
	FAILS_VEH(6, "track_width = 0", "", "bad.cfg:6: track_width: must be > 0");
	FAILS_VEH(7, "cg_height = 0 m", "", "bad.cfg:7: cg_height: must be > 0");
	FAILS_VEH(9, "unsprung_cg_height = 0 m", "", "bad.cfg:9: unsprung_cg_height: must be > 0");
	FAILS_VEH(8, "roll_axis_height = 0.9 m", "", "bad.cfg:7: cg_height:");   /* h_s <= 0 */
	FAILS_VEH(8, "roll_axis_height = 0.9 m", "", "h_s");
	FAILS_VEH(10, "roll_inertia = 0 kg*m^2", "", "bad.cfg:10: roll_inertia: must be > 0");
	FAILS_VEH(11, "yaw_inertia = -5", "", "bad.cfg:11: yaw_inertia: must be > 0");
	FAILS_VEH(0, NULL, "pitch_inertia = -1\n", "bad.cfg:16: pitch_inertia: must be >= 0");
	FAILS_VEH(12, "cornering_stiffness_front = 0 N/rad", "",
	          "bad.cfg:12: cornering_stiffness_front: must be > 0");
	FAILS_VEH(13, "cornering_stiffness_rear = -1", "",
	          "bad.cfg:13: cornering_stiffness_rear: must be > 0");
	FAILS_VEH(14, "roll_stiffness = 0", "", "bad.cfg:14: roll_stiffness: must be > 0");
	FAILS_VEH(15, "roll_damping = -1", "", "bad.cfg:15: roll_damping: must be >= 0");
	FAILS_VEH(0, NULL, "[payload box]\nmass = 0 kg\nx = 0 m\nheight = 1 m\n",
	          "bad.cfg:17: payload.box.mass: must be > 0");
	FAILS_VEH(0, NULL, "[payload box]\nmass = 5 kg\nx = 0 m\nheight = -1 m\n",
	          "bad.cfg:19: payload.box.height: must be > 0");
	FAILS_VEH(0, NULL, "[payload box]\nmass = 5 kg\nx = 0 m\nheight = 1 m\nyaw_inertia = -1\n",
	          "bad.cfg:20: payload.box.yaw_inertia: must be >= 0");
	FAILS_VEH(0, NULL, "[payload box]\nmass = 5000 kg\nx = 3 m\nheight = 1 m\n",
	          "bad.cfg:18: payload.box.x: the laden CG must lie between the axles");

	/* [test] bounds: the header is line 16, the key line 17. */
	FAILS_VEH(0, NULL, "[test]\nspeed = 0 m/s\n", "bad.cfg:17: speed: must be > 0");
	FAILS_VEH(0, NULL, "[test]\nspeed = -50 mph\n", "bad.cfg:17: speed: must be > 0");
	FAILS_VEH(0, NULL, "[test]\nsteer_amplitude = 0\n", "bad.cfg:17: steer_amplitude: must be > 0 and < 90 deg");
	FAILS_VEH(0, NULL, "[test]\nsteer_amplitude = -1 deg\n", "bad.cfg:17: steer_amplitude:");
	FAILS_VEH(0, NULL, "[test]\nsteer_amplitude = 90\n", "bad.cfg:17: steer_amplitude:");
	FAILS_VEH(0, NULL, "[test]\nsteer_amplitude = 2 rad\n", "bad.cfg:17: steer_amplitude:");
	FAILS_VEH(0, NULL, "[test]\nbank_angle = 90\n", "bad.cfg:17: bank_angle: must lie between -90 and 90 deg");
	FAILS_VEH(0, NULL, "[test]\nbank_angle = -90 deg\n", "bad.cfg:17: bank_angle:");
	FAILS_VEH(0, NULL, "[test]\nbank_angle = 1.6 rad\n", "bad.cfg:17: bank_angle:");
	FAILS_VEH(0, NULL, "[test]\nf_min = 0 Hz\n", "bad.cfg:17: f_min: must be > 0");
	FAILS_VEH(0, NULL, "[test]\nf_min = 3 Hz\n", "bad.cfg:17: f_min: must be below f_max");
	FAILS_VEH(0, NULL, "[test]\nf_min = 2\nf_max = 1\n", "bad.cfg:17: f_min: must be below f_max");
	FAILS_VEH(0, NULL, "[test]\nf_max = 0.05\n", "bad.cfg:16: f_min: must be below f_max");
	FAILS_VEH(0, NULL, "[test]\nf_max = 1001 Hz\n", "bad.cfg:17: f_max: must be at most 1000 Hz");
	FAILS_VEH(0, NULL, "[test]\nf_max = 7000 rad/s\n", "bad.cfg:17: f_max: must be at most 1000 Hz");
	FAILS_VEH(0, NULL, "[test]\npoints = 1\n", "bad.cfg:17: points: must be between 2 and 10000");
	FAILS_VEH(0, NULL, "[test]\npoints = 10001\n", "bad.cfg:17: points: must be between 2 and 10000");
	FAILS_VEH(0, NULL, "[test]\npoints = 99999999999999999999\n", "bad.cfg:17: points: must be between");
	FAILS_VEH(0, NULL, "[test]\nsettle = -1\n", "bad.cfg:17: settle: must be between 0 and 1000");
	FAILS_VEH(0, NULL, "[test]\nsettle = 1001\n", "bad.cfg:17: settle: must be between 0 and 1000");
	FAILS_VEH(0, NULL, "[test]\ncycles = 0\n", "bad.cfg:17: cycles: must be between 1 and 1000");
	FAILS_VEH(0, NULL, "[test]\ncycles = 1001\n", "bad.cfg:17: cycles: must be between 1 and 1000");
	FAILS_VEH(0, NULL, "[test]\ntolerance = 1e-15\n", "bad.cfg:17: tolerance: must be between 1e-14 and 1e-2");
	FAILS_VEH(0, NULL, "[test]\ntolerance = 0.1\n", "bad.cfg:17: tolerance: must be between");
	/* ...and the bounds themselves are allowed. */
	VEH_OK("[test]\npoints = 2\nsettle = 0\ncycles = 1\ntolerance = 1e-14\nf_max = 1000 Hz\n");
	VEH_OK("[test]\npoints = 10000\nsettle = 1000\ncycles = 1000\ntolerance = 1e-2\n");
	{
		char *t0 = veh_with(15, "roll_damping = 0", "product_inertia_xz = -50\n[test]\n"
		                    "bank_angle = -89.9\nspacing = linear\n");
		config_free(LOAD_OK(t0));
		free(t0);
	}

	/* Files that are not config text. */
	FAILS("", "bad.cfg:1: mass: required key missing in [vehicle] (there is no [vehicle] section)");
	FAILS("# only a comment\n", "bad.cfg:1: mass: required key missing");
	FAILS("\x01\x02\x03 garbage\n", "bad.cfg:1: expected 'key = value'");
	FAILS("[vehicle]\nname = Caf\xe9\n", "bad.cfg:2: invalid UTF-8");
	FAILS("[vehicle]\nname = \xc0\xaf\n", "bad.cfg:2: invalid UTF-8");        /* overlong */
	FAILS("[vehicle]\nname = \xed\xa0\x80\n", "bad.cfg:2: invalid UTF-8");    /* surrogate */
	FAILS("[vehicle]\nname = \xf4\x90\x80\x80\n", "bad.cfg:2: invalid UTF-8"); /* > U+10FFFF */
	FAILS("[vehicle]\nname = \xe2\x82\n", "bad.cfg:2: invalid UTF-8");        /* truncated */
	FAILS_LEN("[vehicle]\nmass = 2553 kg\nname = a\0b\n",
	          sizeof "[vehicle]\nmass = 2553 kg\nname = a\0b\n" - 1, "bad.cfg:3: NUL byte");
	t = veh_with(0, NULL, "");
	n = (int)strlen(t);
	memcpy(big, "# ", 2);
	memset(big + 2, 'x', 70000 - 2);
	strcpy(big + 70000, "\n");
	{
		char *t2 = malloc((size_t)n + sizeof big);
		if (t2 == NULL)
			exit(99);
		sprintf(t2, "%s%s", t, big);
		FAILS(t2, "bad.cfg:16: line longer than 64 KiB");
		/* Exactly 64 KiB is allowed. */
		sprintf(t2, "%s# ", t);
		memset(t2 + n + 2, 'y', 65536 - 2);
		strcpy(t2 + n + 65536, "\n");
		config_free(LOAD_OK(t2));
		free(t2);
	}
	free(t);

	/* More than 64 payloads. */
	{
		char *t3 = malloc(sizeof VEH + 80 * 64);
		int off = sprintf(t3, "%s", VEH);
		for (i = 0; i < 65; i++)
			off += sprintf(t3 + off, "[payload p%d]\nmass = 1 kg\nx = 0 m\nheight = 1 m\n", i);
		/* payload 64 (the 65th) starts at line 16 + 4 * 64 */
		snprintf(many, sizeof many, "bad.cfg:%d: [payload p64]: more than 64 payloads", 16 + 4 * 64);
		FAILS(t3, many);
		t3[strlen(t3) - strlen("[payload p64]\nmass = 1 kg\nx = 0 m\nheight = 1 m\n")] = '\0';
		config_free(LOAD_OK(t3));
		free(t3);
	}

	/* Top-level files that cannot be read. */
	{
		zmp_err err;
		CHECK(config_load(tpath("no-such.cfg"), &err) == NULL);
		CHECK_STR_CONTAINS(err.msg, "no-such.cfg: cannot open it: No such file or directory");
		CHECK(err.cls == ZMP_ESYSTEM);
		CHECK(config_load(tmpdir, &err) == NULL);
		CHECK_STR_CONTAINS(err.msg, "it is a directory");
	}
}

/* ---- comments, quotes, encodings -------------------------------------------- */

static void
test_lexical(void)
{
	zmp_config *c;
	char *t;

	t = veh_with(0, NULL,
	    "name = \"Truck #2; \\\"big\\\" \\\\ one\"   # a comment\n"
	    "pitch_inertia = 4800 kg*m^2;not a comment\n");
	free(t);   /* ';' not after white space is part of the value: a bad unit */
	FAILS_VEH(0, NULL, "pitch_inertia = 4800 kg*m^2;not a comment\n",
	          "bad.cfg:16: pitch_inertia: unknown unit 'kg*m^2;not a comment'");

	t = veh_with(0, NULL,
	    "name = \"Truck #2; \\\"big\\\" \\\\ one\"   # a comment\n"
	    "pitch_inertia = 4800 kg*m^2 ; a comment\n"
	    "   ; indented comment\n"
	    "\t# tab comment\n"
	    "product_inertia_xz = -12.5\t# ISO\n"
	    "[test]   # header comment\n"
	    "  speed=50mph\n"
	    "steer_amplitude = 2            # degrees without a unit\n"
	    "bank_angle = 0.05 rad\n");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		const zmp_vehicle *v = config_vehicle(c);
		CHECK(strcmp(v->name, "Truck #2; \"big\" \\ one") == 0);
		CHECK_NEAR(v->pitch_inertia, 4800, 0, 0);
		CHECK_NEAR(v->product_inertia_xz, -12.5, 0, 0);
		CHECK_NEAR(config_test(c)->speed, 22.352, 1e-15, 0);
		CHECK_NEAR(config_test(c)->steer_amplitude, 2 * DEG, 1e-15, 0);
		CHECK_NEAR(config_test(c)->bank_angle, 0.05, 0, 0);
		config_free(c);
	}
	/* Unquoted values keep '#' and ';' not preceded by white space. */
	t = veh_with(0, NULL, "name = Truck#2;x  # comment\n");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		CHECK(strcmp(config_vehicle(c)->name, "Truck#2;x") == 0);
		config_free(c);
	}
	/* The default name is the file's base name without .cfg. */
	{
		zmp_err err;
		c = config_load_string(VEH, strlen(VEH), "some/dir/my-truck.cfg", tmpdir, &err);
		CHECK(c != NULL && strcmp(config_vehicle(c)->name, "my-truck") == 0);
		config_free(c);
	}
	/* CRLF line ends, a UTF-8 BOM and UTF-8 text. */
	{
		const char *crlf = "\xEF\xBB\xBF[vehicle]\r\nname = Lkw \xc3\xbc\xe2\x82\xac\r\n"
		    "mass = 2553 kg\r\nsprung_mass = 2050 kg\r\ncg_to_front_axle = 1.416 m\r\n"
		    "cg_to_rear_axle = 1.924 m\r\ntrack_width = 1.70 m\r\ncg_height = 0.747 m\r\n"
		    "roll_axis_height = 0.50 m\r\nunsprung_cg_height = 0.387 m\r\n"
		    "roll_inertia = 1100 kg*m^2  # x\r\nyaw_inertia = 6400 kg*m^2\r\n"
		    "cornering_stiffness_front = 130000 N/rad\r\ncornering_stiffness_rear = 150000 N/rad\r\n"
		    "roll_stiffness = 70450 N*m/rad\r\nroll_damping = 6440 N*m*s/rad\r\n";
		c = LOAD_OK(crlf);
		if (c != NULL) {
			CHECK(strcmp(config_vehicle(c)->name, "Lkw \xc3\xbc\xe2\x82\xac") == 0);
			CHECK_NEAR(config_vehicle(c)->roll_inertia, 1100, 0, 0);
			config_free(c);
		}
	}
	/* Values in other units land in SI. */
	t = veh_with(2, "mass = 5628.4 lb", "[payload box]\nmass = 0.1 t\nx = 20 in\nheight = 150 cm\n"
	             "yaw_inertia = 100 lb*ft^2\n[test]\nspeed = 80 km/h\nf_min = 0.6283185307179586 rad/s\n");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		const zmp_vehicle *v = config_vehicle(c);
		CHECK_NEAR(v->mass, 5628.4 * 0.45359237, 1e-15, 0);
		CHECK_NEAR(v->payloads[0].mass, 100, 1e-15, 0);
		CHECK_NEAR(v->payloads[0].x, 0.508, 1e-15, 0);
		CHECK_NEAR(v->payloads[0].height, 1.5, 1e-15, 0);
		CHECK_NEAR(v->payloads[0].yaw_inertia, 100 * 0.45359237 * 0.3048 * 0.3048, 1e-15, 0);
		CHECK_NEAR(config_test(c)->speed, 80 / 3.6, 1e-15, 0);
		CHECK_NEAR(config_test(c)->f_min, 0.1, 1e-15, 0);
		config_free(c);
	}
}

/* ---- includes ------------------------------------------------------------------ */

static const char BASE[] =
	"# base.cfg\n"
	"[vehicle]\n"
	"name = base truck\n"
	"mass = 2553 kg\n"
	"sprung_mass = 2050 kg\n"
	"cg_to_front_axle = 1.416 m\n"
	"cg_to_rear_axle = 1.924 m\n"
	"track_width = 1.70 m\n"
	"cg_height = 0.747 m\n"
	"roll_axis_height = 0.50 m\n"
	"unsprung_cg_height = 0.387 m\n"
	"roll_inertia = 1100 kg*m^2\n"
	"pitch_inertia = 4800 kg*m^2\n"
	"yaw_inertia = 6400 kg*m^2\n"             /* line 14 */
	"cornering_stiffness_front = 130000 N/rad\n"
	"cornering_stiffness_rear = 150000 N/rad\n"
	"roll_stiffness = 70450 N*m/rad\n"
	"roll_damping = 6440 N*m*s/rad\n"
	"\n"
	"[payload rack]\n"                         /* line 20 */
	"mass = 784 kg\n"
	"x = -1.524 m\n"
	"height = 1.6 m\n"
	"roll_inertia = 163 kg*m^2\n"
	"\n"
	"[payload box]\n"
	"mass = 50 kg\n"
	"x = 0 m\n"
	"height = 1.2 m\n"
	"\n"
	"[test]\n"
	"speed = 30 m/s\n"
	"points = 20\n";

static void
test_includes(void)
{
	zmp_err err;
	zmp_config *c;
	zmp_keyinfo ki;
	char path[8192];
	int i;

	write_file("base.cfg", BASE);
	write_file("top.cfg",
	    "# a variant\n"
	    "include = base.cfg\n"
	    "[vehicle]\n"
	    "mass = 2700 kg\n"                      /* line 4 */
	    "[payload rack]\n"
	    "mass = 800 kg\n"
	    "[payload extra]\n"
	    "mass = 10 kg\n"
	    "x = 1 m\n"
	    "height = 1 m\n"
	    "[test]\n"
	    "points = 10\n");
	c = config_load(tpath("top.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	{
		const zmp_vehicle *v = config_vehicle(c);
		const zmp_test *t = config_test(c);
		CHECK(strcmp(v->name, "base truck") == 0);     /* the include's name */
		CHECK_NEAR(v->mass, 2700, 0, 0);
		CHECK_NEAR(v->sprung_mass, 2050, 0, 0);
		CHECK(v->npayloads == 3);
		CHECK(strcmp(v->payloads[0].name, "rack") == 0);
		CHECK_NEAR(v->payloads[0].mass, 800, 0, 0);           /* overridden */
		CHECK_NEAR(v->payloads[0].x, -1.524, 0, 0);           /* kept */
		CHECK_NEAR(v->payloads[0].roll_inertia, 163, 0, 0);
		CHECK(strcmp(v->payloads[1].name, "box") == 0);
		CHECK(strcmp(v->payloads[2].name, "extra") == 0);
		CHECK_NEAR(v->payloads[2].mass, 10, 0, 0);
		CHECK_NEAR(t->speed, 30, 0, 0);
		CHECK(t->points == 10);
		CHECK(t->cycles == 4);
	}
	CHECK(config_key_info(c, "mass", &ki) == 0);
	CHECK(ki.from_include == 0 && ki.origin_line == 4 && ki.is_set);
	CHECK(strcmp(ki.unit, "kg") == 0 && strcmp(ki.section, "vehicle") == 0);
	CHECK_STR_CONTAINS(ki.origin_file, "top.cfg");
	CHECK(config_key_info(c, "yaw_inertia", &ki) == 0);
	CHECK(ki.from_include == 1 && ki.origin_line == 14);
	CHECK_STR_CONTAINS(ki.origin_file, "base.cfg");
	CHECK(config_key_info(c, "payload.rack.x", &ki) == 0 && ki.from_include == 1);
	CHECK(config_key_info(c, "payload.rack.yaw_inertia", &ki) == 0 && !ki.is_set);
	CHECK(strcmp(ki.unit, "kg*m^2") == 0);
	CHECK(config_key_info(c, "cycles", &ki) == 0 && !ki.is_set && ki.is_integer);
	CHECK(config_key_info(c, "payload.nope.x", &ki) == -1);
	CHECK(config_key_info(c, "nope", &ki) == -1);
	CHECK(config_nkeys(c) == 25 + 3 * 6 + 19 + 9 + 1 + 23);
	CHECK(config_key_at(c, 0, &ki) == 0 && strcmp(ki.key, "name") == 0 && ki.is_text);
	CHECK(config_key_at(c, 25, &ki) == 0 && strcmp(ki.key, "tyre.friction") == 0
	      && strcmp(ki.section, "tyre") == 0 && !ki.is_set);
	CHECK(config_key_at(c, 25 + 9, &ki) == 0 && strcmp(ki.key, "payload.rack.mass") == 0);
	CHECK(config_key_at(c, 25 + 9 + 18, &ki) == 0 && strcmp(ki.key, "speed") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 30, &ki) == 0 && strcmp(ki.key, "steer_limit") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 29, &ki) == 0 && strcmp(ki.key, "propagation") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 28, &ki) == 0 && strcmp(ki.key, "excitation") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 25, &ki) == 0 && strcmp(ki.key, "estimator") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 24, &ki) == 0
	      && strcmp(ki.key, "measured.ay_kind") == 0 && strcmp(ki.section, "measured") == 0
	      && ki.choices == zmp_ay_kind_words && !ki.is_set);
	/* the list follows steer_amplitude, whose bound each of its numbers has */
	CHECK(config_key_at(c, 25 + 9 + 18 + 2, &ki) == 0 && strcmp(ki.key, "amplitudes") == 0
	      && ki.is_list && !ki.is_text && !ki.is_set && strcmp(ki.unit, "deg") == 0);
	/* the manoeuvres last (doc/config.md §8) */
	CHECK(config_key_at(c, config_nkeys(c) - 23, &ki) == 0
	      && strcmp(ki.key, "manoeuvre.sis.speed") == 0 && strcmp(ki.section, "manoeuvre") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 2, &ki) == 0
	      && strcmp(ki.key, "manoeuvre.step.hold") == 0 && strcmp(ki.unit, "s") == 0);
	CHECK(config_key_at(c, config_nkeys(c) - 1, &ki) == 0
	      && strcmp(ki.key, "manoeuvre.profile.file") == 0 && ki.is_text && !ki.is_set);
	CHECK(config_key_at(c, config_nkeys(c), &ki) == -1);
	for (i = 0; i < config_nkeys(c); i++) {
		char buf[300];
		double si;
		CHECK(config_key_at(c, i, &ki) == 0);
		CHECK(config_get_text(c, ki.key, buf, sizeof buf) == 0);
		if ((!ki.is_text && !ki.is_list) || strcmp(ki.key, "spacing") == 0)
			CHECK(config_get(c, ki.key, &si) == 0);
		if (ki.is_list)   /* a list is no one number */
			CHECK(config_get(c, ki.key, &si) == -1);
	}
	{
		char buf[64];
		double si;
		CHECK(config_get_text(c, "steer_amplitude", buf, sizeof buf) == 0
		      && strcmp(buf, "1 deg") == 0);
		CHECK(config_get_text(c, "spacing", buf, sizeof buf) == 0 && strcmp(buf, "log") == 0);
		CHECK(config_get_text(c, "test.points", buf, sizeof buf) == 0 && strcmp(buf, "10") == 0);
		CHECK(config_get_text(c, "vehicle.mass", buf, sizeof buf) == 0
		      && strcmp(buf, "2700 kg") == 0);
		CHECK(config_get_text(c, "payload.rack.height", buf, sizeof buf) == 0
		      && strcmp(buf, "1.6 m") == 0);
		CHECK(config_get(c, "payload.extra.x", &si) == 0 && si == 1);
		CHECK(config_get(c, "name", &si) == -1);
	}
	config_free(c);

	/* Relative to the including file, not the working directory. */
	snprintf(path, sizeof path, "%s/sub", tmpdir);
	mkdir(path, 0755);
	write_file("sub/variant.cfg", "include = ../base.cfg\n[vehicle]\nname = sub variant\n");
	c = config_load(tpath("sub/variant.cfg"), &err);
	CHECK(c != NULL && strcmp(config_vehicle(c)->name, "sub variant") == 0);
	config_free(c);
	/* ...and config_load_string looks them up in DIR. */
	c = config_load_string("include = base.cfg\n", 19, "mem.cfg", tmpdir, &err);
	CHECK(c != NULL && config_vehicle(c)->npayloads == 2);
	config_free(c);

	/* An error inside the included file carries that file's name and line. */
	write_file("inc-bad.cfg", "[vehicle]\nmass = heavy\n");
	write_file("inc-top.cfg", "include = inc-bad.cfg\n");
	CHECK(config_load(tpath("inc-top.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "inc-bad.cfg:2: mass: bad number 'heavy'");
	/* A required key missing everywhere: the header of the [vehicle] in force. */
	write_file("inc-part.cfg", "[vehicle]\nmass = 2553 kg\n");
	write_file("inc-top2.cfg", "include = inc-part.cfg\n");
	CHECK(config_load(tpath("inc-top2.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "inc-part.cfg:1: sprung_mass: required key missing");
	/* A validation error points at the file that set the value. */
	write_file("inc-top3.cfg", "include = base.cfg\n[vehicle]\nsprung_mass = 3000 kg\n");
	CHECK(config_load(tpath("inc-top3.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "inc-top3.cfg:3: sprung_mass: must not exceed mass");
	/* Merged payload count over the limit. */
	{
		char *t = malloc(80 * 70), *u = malloc(80 * 70);
		int off = sprintf(t, "%s", BASE), off2 = sprintf(u, "include = inc-many.cfg\n");
		for (i = 0; i < 62; i++)
			off += sprintf(t + off, "[payload p%d]\nmass = 1 kg\nx = 0 m\nheight = 1 m\n", i);
		write_file("inc-many.cfg", t);
		for (i = 0; i < 2; i++)
			off2 += sprintf(u + off2, "[payload q%d]\nmass = 1 kg\nx = 0 m\nheight = 1 m\n", i);
		write_file("inc-many-top.cfg", u);
		CHECK(config_load(tpath("inc-many-top.cfg"), &err) == NULL);
		CHECK_STR_CONTAINS(err.msg, "inc-many-top.cfg:2: [payload q0]: more than 64 payloads");
		free(t);
		free(u);
	}

	/* Cycles, missing files, folders, depth. */
	write_file("cyc-a.cfg", "include = cyc-b.cfg\n");
	write_file("cyc-b.cfg", "# b\ninclude = cyc-a.cfg\n");
	CHECK(config_load(tpath("cyc-a.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "cyc-b.cfg:2: include: include cycle");
	write_file("cyc-self.cfg", "include = ./cyc-self.cfg\n");
	CHECK(config_load(tpath("cyc-self.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "cyc-self.cfg:1: include: include cycle");
	write_file("miss.cfg", "\n\ninclude = not-there.cfg\n");
	CHECK(config_load(tpath("miss.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "miss.cfg:3: include: cannot open");
	CHECK_STR_CONTAINS(err.msg, "not-there.cfg': No such file or directory");
	write_file("dir.cfg", "include = sub\n");
	CHECK(config_load(tpath("dir.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "dir.cfg:1: include: ");
	CHECK_STR_CONTAINS(err.msg, "it is a directory");
	/* f0 -> f1 -> ... -> f16 is 16 includes: allowed; f17 is one too many. */
	for (i = 0; i < 17; i++) {
		char name[32], text[64];
		snprintf(name, sizeof name, "deep%d.cfg", i);
		snprintf(text, sizeof text, "include = deep%d.cfg\n", i + 1);
		write_file(name, text);
	}
	write_file("deep17.cfg", BASE);
	CHECK(config_load(tpath("deep0.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "deep16.cfg:1: include: includes nested deeper than 16 files");
	c = config_load(tpath("deep1.cfg"), &err);
	CHECK(c != NULL);
	config_free(c);
}

/* ---- edits ------------------------------------------------------------------------ */

static void
test_edits(void)
{
	zmp_err err;
	zmp_config *c, *d;
	zmp_vehicle before;
	zmp_test tbefore;
	char buf[300];

	c = config_load(tpath("top.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	CHECK(config_dirty(c) == 0);
	CHECK(config_set(c, "mass", "2600", &err) == 0);
	CHECK(config_vehicle(c)->mass == 2600);
	CHECK(config_dirty(c) == 1);
	CHECK(config_set(c, "mass", "6000 lb", &err) == 0);
	CHECK_NEAR(config_vehicle(c)->mass, 6000 * 0.45359237, 1e-15, 0);
	CHECK(config_get_text(c, "mass", buf, sizeof buf) == 0 && strcmp(buf, "6000 lb") == 0);
	/* A bare number is in the unit the key shows. */
	CHECK(config_set(c, "mass", "6100", &err) == 0);
	CHECK_NEAR(config_vehicle(c)->mass, 6100 * 0.45359237, 1e-15, 0);
	CHECK(config_get_text(c, "mass", buf, sizeof buf) == 0 && strcmp(buf, "6100 lb") == 0);
	CHECK(config_set(c, "vehicle.mass", "2650 kg", &err) == 0);
	CHECK(config_get_text(c, "mass", buf, sizeof buf) == 0 && strcmp(buf, "2650 kg") == 0);

	/* Failures leave everything as it was. */
	before = *config_vehicle(c);
	tbefore = *config_test(c);
#define SET_FAILS(key, text, want) do { CHECK(config_set(c, key, text, &err) == -1); \
	CHECK_STR_CONTAINS(err.msg, want); \
	CHECK(memcmp(&before, config_vehicle(c), sizeof before) == 0); \
	CHECK(memcmp(&tbefore, config_test(c), sizeof tbefore) == 0); } while (0)
	SET_FAILS("mass", "1000", "mass: sprung_mass: must not exceed mass");
	SET_FAILS("mass", "abc", "mass: bad number 'abc'");
	SET_FAILS("mass", "2600 m", "mass: unit 'm' is a length, expected a mass");
	SET_FAILS("mass", "", "mass: empty value");
	SET_FAILS("cg_height", "0.1", "cg_height: ");
	SET_FAILS("cg_height", "0.1", "h_s");
	SET_FAILS("roll_axis_height", "1.2", "roll_axis_height: cg_height:");
	SET_FAILS("wheels", "4", "wheels: unknown key");
	SET_FAILS("payload.nope.mass", "4", "payload.nope.mass: no payload named 'nope'");
	SET_FAILS("payload.rack.colour", "red", "payload.rack.colour: unknown key");
	SET_FAILS("points", "2.5", "points: must be a whole number");
	SET_FAILS("points", "1", "points: must be between 2 and 10000");
	SET_FAILS("spacing", "log2", "spacing: must be log or linear");
	SET_FAILS("name", "  ", "name: empty value");
	SET_FAILS("f_min", "5", "f_min: must be below f_max");
	SET_FAILS("f_max", "0.05 Hz", "f_max: f_min: must be below f_max");
	SET_FAILS("steer_amplitude", "95", "steer_amplitude: must be > 0 and < 90 deg");
	SET_FAILS("payload.rack.mass", "-1", "payload.rack.mass: must be > 0");
	CHECK(config_get_text(c, "mass", buf, sizeof buf) == 0 && strcmp(buf, "2650 kg") == 0);

	CHECK(config_set(c, "steer_amplitude", "2", &err) == 0);
	CHECK_NEAR(config_test(c)->steer_amplitude, 2 * DEG, 1e-15, 0);
	CHECK(config_get_text(c, "steer_amplitude", buf, sizeof buf) == 0 && strcmp(buf, "2 deg") == 0);
	CHECK(config_set(c, "steer_amplitude", "3 deg", &err) == 0);
	CHECK_NEAR(config_test(c)->steer_amplitude, 3 * DEG, 1e-15, 0);
	CHECK(config_set(c, "test.steer_amplitude", "0.05 rad", &err) == 0);
	CHECK_NEAR(config_test(c)->steer_amplitude, 0.05, 0, 0);
	CHECK(config_set(c, "points", "50", &err) == 0 && config_test(c)->points == 50);
	CHECK(config_set(c, "spacing", "linear", &err) == 0
	      && config_test(c)->spacing == ZMP_SPACING_LINEAR);
	CHECK(config_set(c, "name", "  Truck #2 ", &err) == 0
	      && strcmp(config_vehicle(c)->name, "Truck #2") == 0);
	CHECK(config_set(c, "payload.box.height", "130 cm", &err) == 0);
	CHECK_NEAR(config_vehicle(c)->payloads[1].height, 1.3, 1e-15, 0);
	CHECK(config_set(c, "speed", "50 mph", &err) == 0);
	CHECK_NEAR(config_test(c)->speed, 22.352, 1e-15, 0);

	/* Payloads. */
	CHECK(config_payload_add(c, "crate", "mass=50kg x=0.5 m, height=1.2m", &err) == 0);
	CHECK(config_vehicle(c)->npayloads == 4);
	CHECK(config_get_text(c, "payload.crate.x", buf, sizeof buf) == 0 && strcmp(buf, "0.5 m") == 0);
	CHECK(config_payload_add(c, "crate", "mass=1 x=0 height=1", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload crate: already exists");
	CHECK(config_payload_add(c, "p2", "mass=1 x=0", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload.p2.height: required key missing");
	CHECK(config_payload_add(c, "p2", "mass=1 x=0 height=1 colour=red", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload.p2.colour: unknown payload key");
	CHECK(config_payload_add(c, "p2", "mass=heavy x=0 height=1", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload.p2.mass: bad number 'heavy'");
	CHECK(config_payload_add(c, "p2", "mass=1 mass=2 x=0 height=1", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload.p2.mass: given twice");
	CHECK(config_payload_add(c, "a b", "mass=1 x=0 height=1", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "bad payload name");
	CHECK(config_vehicle(c)->npayloads == 4);
	CHECK(config_payload_remove(c, "rack", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload rack: it comes from the included file");
	CHECK(config_payload_remove(c, "box", &err) == -1);
	CHECK(config_payload_remove(c, "ghost", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload ghost: no such payload");
	CHECK(config_payload_remove(c, "extra", &err) == 0);
	CHECK(config_payload_remove(c, "crate", &err) == 0);
	CHECK(config_vehicle(c)->npayloads == 2);
	{
		/* the entries removals leave behind are zero again: callers may
		 * compare vehicles whole */
		static const zmp_payload zero;
		const zmp_vehicle *v = config_vehicle(c);
		int k, clean = 1;
		for (k = v->npayloads; k < ZMP_MAX_PAYLOADS; k++)
			clean &= memcmp(&v->payloads[k], &zero, sizeof zero) == 0;
		CHECK(clean);
	}

	/* A copy is independent. */
	d = config_dup(c);
	CHECK(d != NULL);
	if (d != NULL) {
		CHECK(config_set(d, "mass", "2700", &err) == 0);
		CHECK(config_vehicle(d)->mass == 2700 && config_vehicle(c)->mass == 2650);
		CHECK(strcmp(config_path(d), config_path(c)) == 0);
		config_free(d);
	}
	config_free(c);

	/* config_validate on its own. */
	{
		zmp_config *u = config_load(EXAMPLES "gmc2500-unladen.cfg", &err);
		zmp_vehicle v;
		zmp_test t;
		if (u != NULL) {
			v = *config_vehicle(u);
			t = *config_test(u);
			CHECK(config_validate(&v, &t, &err) == 0);
			v.npayloads = 65;
			CHECK(config_validate(&v, &t, &err) == -1);
			CHECK_STR_CONTAINS(err.msg, "at most 64 payloads");
			v.npayloads = 0;
			t.f_max = 1e4;
			CHECK(config_validate(&v, &t, &err) == -1);
			CHECK_STR_CONTAINS(err.msg, "f_max: must be at most 1000 Hz");
			config_free(u);
		}
	}
}

/* ---- saving --------------------------------------------------------------------- */

static const char OWN[] =
	"# own.cfg - a variant for the save test\n"
	"; semicolon comment\n"
	"include = base.cfg\n"
	"\n"
	"[vehicle]\n"
	"name = \"Truck #2\"   # quoted, keeps the hash\n"
	"mass = 2553 kg          # m, total\n"
	"sprung_mass = 2050 kg\n"
	"\tcg_height = 0.747m\t# tab before the comment\n"
	"\n"
	"[payload tray]\n"
	"mass = 100 kg\n"
	"x = 0 m\n"
	"height = 1 m\n"
	"\n"
	"# the rack override\n"
	"[payload rack]\n"
	"mass = 700 kg            # lighter rack\n";

static const char OWN_SAVED[] =
	"# own.cfg - a variant for the save test\n"
	"; semicolon comment\n"
	"include = base.cfg\n"
	"\n"
	"[vehicle]\n"
	"name = \"Truck \\\"3\\\"\" # quoted, keeps the hash\n"
	"mass = 2600.5 kg        # m, total\n"
	"sprung_mass = 4500 lb\n"
	"\tcg_height = 0.8 m\t# tab before the comment\n"
	"yaw_inertia = 7000 kg*m^2\n"
	"\n"
	"# the rack override\n"
	"[payload rack]\n"
	"mass = 700 kg            # lighter rack\n"
	"height = 1.8 m\n"
	"\n"
	"[payload crate]\n"
	"mass = 50 kg\n"
	"x = 0.5 m\n"
	"height = 1.2 m\n"
	"\n"
	"[test]\n"
	"steer_amplitude = 2\n";

static void
compare_lines(const char *got, const char *want, int line)
{
	int n = 1;

	while (*got || *want) {
		const char *g = strchr(got, '\n'), *w = strchr(want, '\n');
		size_t gl = g ? (size_t)(g - got) : strlen(got);
		size_t wl = w ? (size_t)(w - want) : strlen(want);
		check_count++;
		if (gl != wl || memcmp(got, want, gl) != 0) {
			check_failures++;
			fprintf(stderr, "test_config.c:%d: saved line %d is \"%.*s\", want \"%.*s\"\n",
			        line, n, (int)gl, got, (int)wl, want);
			return;
		}
		got += gl + (g ? 1 : 0);
		want += wl + (w ? 1 : 0);
		n++;
	}
}

static void
same_params(const zmp_config *a, const zmp_config *b)
{
	CHECK(memcmp(config_vehicle(a), config_vehicle(b), sizeof(zmp_vehicle)) == 0);
	CHECK(memcmp(config_test(a), config_test(b), sizeof(zmp_test)) == 0);
}

static int
count_temp_files(void)
{
	DIR *d = opendir(tmpdir);
	struct dirent *e;
	int n = 0;

	if (d == NULL)
		return -1;
	while ((e = readdir(d)) != NULL)
		if (strstr(e->d_name, ".tmp") != NULL || strstr(e->d_name, "XXXX") != NULL)
			n++;
	closedir(d);
	return n;
}

static void
test_save(void)
{
	zmp_err err;
	zmp_config *c, *r;
	struct stat st;
	char *text, path[8192];

	write_file("own.cfg", OWN);
	c = config_load(tpath("own.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return;
	}
	/* Saving an unedited file changes nothing. */
	CHECK(config_save(c, NULL, &err) == 0);
	text = read_all(tpath("own.cfg"));
	CHECK(text != NULL && strcmp(text, OWN) == 0);
	free(text);

	CHECK(config_set(c, "mass", "2600.5", &err) == 0);
	CHECK(config_set(c, "sprung_mass", "4500 lb", &err) == 0);
	CHECK(config_set(c, "cg_height", "0.8", &err) == 0);
	CHECK(config_set(c, "yaw_inertia", "7000", &err) == 0);       /* from base.cfg */
	CHECK(config_set(c, "name", "Truck \"3\"", &err) == 0);
	CHECK(config_payload_remove(c, "tray", &err) == 0);
	CHECK(config_set(c, "payload.rack.height", "1.8", &err) == 0); /* override of base */
	CHECK(config_payload_add(c, "crate", "mass=50kg x=0.5m height=1.2m", &err) == 0);
	CHECK(config_set(c, "steer_amplitude", "2", &err) == 0);      /* no [test] here */
	CHECK(config_dirty(c));
	{
		zmp_keyinfo ki;
		CHECK(config_key_info(c, "mass", &ki) == 0 && ki.edited);
		CHECK(config_key_info(c, "track_width", &ki) == 0 && !ki.edited);
	}

	CHECK(chmod(tpath("own.cfg"), 0640) == 0);
	zmp_err_clear(&err);
	CHECK(config_save(c, NULL, &err) == 0);
	if (err.msg[0])
		fprintf(stderr, "%s\n", err.msg);
	CHECK(stat(tpath("own.cfg"), &st) == 0 && (st.st_mode & 07777) == 0640);
	CHECK(config_dirty(c) == 0);
	text = read_all(tpath("own.cfg"));
	CHECK(text != NULL);
	if (text != NULL)
		compare_lines(text, OWN_SAVED, __LINE__);
	free(text);
	CHECK(count_temp_files() == 0);

	/* Reading it again gives the same parameters. */
	r = config_load(tpath("own.cfg"), &err);
	CHECK(r != NULL);
	if (r != NULL) {
		same_params(c, r);
		CHECK(strcmp(config_vehicle(r)->name, "Truck \"3\"") == 0);
		CHECK_NEAR(config_vehicle(r)->sprung_mass, 4500 * 0.45359237, 1e-15, 0);
		config_free(r);
	}
	/* Edits after a save are relative to the saved text. */
	CHECK(config_set(c, "mass", "2601", &err) == 0);
	CHECK(config_save(c, NULL, &err) == 0);
	text = read_all(tpath("own.cfg"));
	CHECK_STR_CONTAINS(text, "\nmass = 2601 kg          # m, total\n");
	free(text);

	/* Save elsewhere: the relative include still names base.cfg; the
	 * config stays bound to (and dirty against) its own file. */
	CHECK(config_set(c, "mass", "2602", &err) == 0);
	snprintf(path, sizeof path, "%s/copy", tmpdir);
	mkdir(path, 0755);
	CHECK(config_save(c, tpath("copy/other.cfg"), &err) == 0);
	CHECK(config_dirty(c) == 1);
	text = read_all(tpath("copy/other.cfg"));
	CHECK_STR_CONTAINS(text, "\ninclude = ../base.cfg\n");
	CHECK_STR_CONTAINS(text, "\nmass = 2602 kg ");
	free(text);
	r = config_load(tpath("copy/other.cfg"), &err);
	CHECK(r != NULL);
	if (r != NULL) {
		same_params(c, r);
		config_free(r);
	}
	/* Saved into the same folder under another name: include unchanged. */
	CHECK(config_save(c, tpath("other2.cfg"), &err) == 0);
	text = read_all(tpath("other2.cfg"));
	CHECK_STR_CONTAINS(text, "\ninclude = base.cfg\n");
	free(text);

	/* Failed saves leave the original untouched and no temporary file. */
	text = read_all(tpath("own.cfg"));
	CHECK(config_save(c, tpath("no-such-dir/x.cfg"), &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "no-such-dir");
	CHECK(config_save(c, tpath("sub"), &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "is a directory");
	{
		char *again = read_all(tpath("own.cfg"));
		CHECK(again != NULL && text != NULL && strcmp(again, text) == 0);
		free(again);
	}
	free(text);
	CHECK(count_temp_files() == 0);
	config_free(c);

	/* Removing a payload written in this file deletes its section; comments
	 * that introduce the next section stay. */
	write_file("rm.cfg",
	    "include = base.cfg\n"
	    "[payload a]\n"
	    "mass = 1 kg\n"
	    "x = 0 m\n"
	    "height = 1 m\n"
	    "# about b\n"
	    "[payload b]\n"
	    "mass = 2 kg\n"
	    "x = 0 m\n"
	    "height = 1 m\n");
	c = config_load(tpath("rm.cfg"), &err);
	CHECK(c != NULL);
	if (c != NULL) {
		CHECK(config_payload_remove(c, "a", &err) == 0);
		CHECK(config_save(c, NULL, &err) == 0);
		text = read_all(tpath("rm.cfg"));
		compare_lines(text, "include = base.cfg\n# about b\n[payload b]\nmass = 2 kg\n"
		              "x = 0 m\nheight = 1 m\n", __LINE__);
		free(text);
		CHECK(config_payload_remove(c, "b", &err) == 0);
		CHECK(config_set(c, "speed", "25", &err) == 0);
		CHECK(config_set(c, "track_width", "1.8", &err) == 0);
		CHECK(config_save(c, NULL, &err) == 0);
		text = read_all(tpath("rm.cfg"));
		compare_lines(text, "include = base.cfg\n\n[vehicle]\ntrack_width = 1.8 m\n\n"
		              "[test]\nspeed = 25 m/s\n", __LINE__);
		free(text);
		config_free(c);
	}
	/* A file without a final newline, and CRLF line ends, stay so. */
	{
		char *t = veh_with(0, NULL, "[test]\nspeed = 30");
		FILE *f = fopen(tpath("crlf.cfg"), "w");
		char *p;
		for (p = t; *p; p++) {
			if (*p == '\n')
				fputc('\r', f);
			fputc(*p, f);
		}
		fclose(f);
		free(t);
		c = config_load(tpath("crlf.cfg"), &err);
		CHECK(c != NULL);
		if (c != NULL) {
			CHECK(config_set(c, "speed", "31", &err) == 0);
			CHECK(config_set(c, "pitch_inertia", "10", &err) == 0);
			CHECK(config_save(c, NULL, &err) == 0);
			text = read_all(tpath("crlf.cfg"));
			CHECK_STR_CONTAINS(text, "roll_damping = 6440 N*m*s/rad\r\npitch_inertia = 10\r\n[test]\r\nspeed = 31");
			CHECK(text != NULL && text[strlen(text) - 1] == '1');
			free(text);
			config_free(c);
		}
	}
	/* A string-loaded config needs a path. */
	c = config_load_string(VEH, strlen(VEH), "mem.cfg", tmpdir, &err);
	CHECK(c != NULL);
	if (c != NULL) {
		CHECK(config_save(c, NULL, &err) == -1);
		CHECK_STR_CONTAINS(err.msg, "give a path");
		CHECK(config_save(c, tpath("from-mem.cfg"), &err) == 0);
		text = read_all(tpath("from-mem.cfg"));
		CHECK(text != NULL && strcmp(text, VEH) == 0);
		free(text);
		config_free(c);
	}
}

/* ---- rebase ----------------------------------------------------------------------- */

static void
test_rebase(void)
{
	zmp_err err;
	zmp_config *base, *var, *other;
	zmp_vehicle before;

	write_file("base.cfg", BASE);
	write_file("var.cfg", "include = base.cfg\n[vehicle]\nmass = 2100 kg\n");
	base = config_load(tpath("base.cfg"), &err);
	var = config_load(tpath("var.cfg"), &err);
	other = config_load(EXAMPLES "gmc2500-unladen.cfg", &err);
	CHECK(base && var && other);
	if (!(base && var && other))
		goto out;
	CHECK(config_rebase(var, other, &err) == 0);     /* unrelated */
	CHECK(config_set(base, "cg_height", "0.8", &err) == 0);
	CHECK(config_set(base, "speed", "25", &err) == 0);
	CHECK(config_rebase(var, base, &err) == 1);
	CHECK_NEAR(config_vehicle(var)->cg_height, 0.8, 0, 0);   /* the baseline's edit */
	CHECK_NEAR(config_vehicle(var)->mass, 2100, 0, 0);       /* its own value */
	CHECK_NEAR(config_test(var)->speed, 25, 0, 0);
	CHECK(config_dirty(var) == 0);                          /* its own file is unchanged */
	/* Its own edits survive the next rebase. */
	CHECK(config_set(var, "track_width", "1.8", &err) == 0);
	CHECK(config_set(base, "roll_stiffness", "80000", &err) == 0);
	CHECK(config_rebase(var, base, &err) == 1);
	CHECK_NEAR(config_vehicle(var)->track_width, 1.8, 0, 0);
	CHECK_NEAR(config_vehicle(var)->roll_stiffness, 80000, 0, 0);
	/* A baseline edit that the variant's values make invalid: refused. */
	before = *config_vehicle(var);
	CHECK(config_set(base, "sprung_mass", "2500", &err) == 0);
	CHECK(config_rebase(var, base, &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "sprung_mass: must not exceed mass");
	CHECK(memcmp(&before, config_vehicle(var), sizeof before) == 0);
	{
		zmp_keyinfo ki;
		CHECK(config_key_info(var, "cg_height", &ki) == 0 && ki.from_include);
		CHECK_STR_CONTAINS(ki.origin_file, "base.cfg");
	}
out:
	config_free(base);
	config_free(var);
	config_free(other);
}

/* ---- relative edits: "+10%", "-5%" ---------------------------------------- */

/* config_set(KEY, TEXT) must succeed and leave get_text WANT. */
static void
check_rel(zmp_config *c, const char *key, const char *text, const char *want)
{
	zmp_err err;
	char buf[300] = "";

	err.msg[0] = '\0';
	if (config_set(c, key, text, &err) != 0) {
		check_failures++;
		fprintf(stderr, "test_config.c: set %s %s: refused: %s\n", key, text, err.msg);
		return;
	}
	CHECK(config_get_text(c, key, buf, sizeof buf) == 0);
	if (strcmp(buf, want) != 0) {
		check_failures++;
		fprintf(stderr, "test_config.c: set %s %s: now '%s', want '%s'\n", key, text,
		        buf, want);
	}
	check_count++;
}

static void
test_relative(void)
{
	zmp_err err;
	zmp_config *c;
	zmp_vehicle before;
	zmp_test tbefore;
	char buf[300];

	write_file("base.cfg", BASE);
	c = config_load(tpath("base.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	/* In the unit the line shows; hand products: 2553 * 1.10, 2553 * 0.95,
	 * 0.747 * 1.1, -1.524 * 1.1 (a negative value grows away from 0). */
	check_rel(c, "mass", "+10%", "2808.3 kg");
	CHECK(config_vehicle(c)->mass == 2808.3);
	check_rel(c, "mass", "2553", "2553 kg");
	check_rel(c, "mass", "-5%", "2425.35 kg");
	check_rel(c, "mass", "  +10 %  ", "2667.885 kg");   /* 2425.35 * 1.1 */
	check_rel(c, "cg_height", "+10%", "0.8217 m");
	CHECK(config_vehicle(c)->cg_height == 0.8217);
	check_rel(c, "payload.rack.x", "+10%", "-1.6764 m");
	check_rel(c, "payload.rack.height", "+2.5%", "1.64 m");
	/* a line in lb stays in lb: 5628 lb * 1.1 = 6190.8 lb */
	check_rel(c, "mass", "5628 lb", "5628 lb");
	check_rel(c, "mass", "+10%", "6190.8 lb");
	CHECK_NEAR(config_vehicle(c)->mass, 6190.8 * 0.45359237, 1e-15, 0);
	/* the file's speed 30 m/s and points 20; the defaults f_max 3 Hz and
	 * steer 1 deg (degrees without a unit) */
	check_rel(c, "speed", "+10%", "33 m/s");
	check_rel(c, "f_max", "+10%", "3.3 Hz");
	check_rel(c, "steer_amplitude", "+50%", "1.5 deg");
	CHECK_NEAR(config_test(c)->steer_amplitude, 1.5 * DEG, 1e-15, 0);
	check_rel(c, "points", "+10%", "22");
	check_rel(c, "points", "30", "30");
	check_rel(c, "points", "-5%", "29");     /* 28.5: the nearest whole number, half away */
	check_rel(c, "points", "+1%", "29");     /* 29.29 */
	/* several at once apply in order: 2553 * 1.1 * 1.1; 2600 then +10% */
	{
		const char *keys[2] = { "mass", "mass" }, *t1[2] = { "+10%", "+10%" };
		const char *t2[2] = { "2600 kg", "+10%" };
		check_rel(c, "mass", "2553 kg", "2553 kg");
		CHECK(config_set_many(c, keys, t1, 2, &err) == 0);
		CHECK(config_get_text(c, "mass", buf, sizeof buf) == 0 && strcmp(buf, "3089.13 kg") == 0);
		CHECK(config_set_many(c, keys, t2, 2, &err) == 0);
		CHECK(config_get_text(c, "mass", buf, sizeof buf) == 0 && strcmp(buf, "2860 kg") == 0);
	}

	/* Refusals name the key and change nothing. */
	before = *config_vehicle(c);
	tbefore = *config_test(c);
	SET_FAILS("name", "+10%", "name: is text: a change by a share of the value (+10%) "
	          "applies to numbers only");
	SET_FAILS("spacing", "+10%", "spacing: takes a word (log or linear), not a change");
	SET_FAILS("propagation", "-5%", "propagation: takes a word (");
	SET_FAILS("mass", "10%", "mass: '10%': a change by a share of the value needs its "
	          "sign: +10% or -10%");
	SET_FAILS("mass", "+10% kg", "mass: '+10% kg': a change by a share of the value is a "
	          "signed number and '%' only");
	SET_FAILS("mass", "+10%%", "mass: '+10%%': a change by a share");
	SET_FAILS("mass", "+x%", "mass: '+x%': bad change by a share of the value");
	SET_FAILS("mass", "+%", "mass: '+%': bad change");
	SET_FAILS("mass", "+1e400%", "mass: '+1e400%': bad change");
	SET_FAILS("mass", "+1e300%", "mass: out of range: at most 1e+12 kg");
	SET_FAILS("mass", "+1e308%", "mass: number out of range after +1e308%");
	SET_FAILS("points", "+1e20%", "points: number out of range after +1e20%");
	SET_FAILS("bank_angle", "+10%", "bank_angle: is 0, which +10% leaves at 0: give the new value");
	SET_FAILS("payload.box.roll_inertia", "+10%", "payload.box.roll_inertia: is 0");
	SET_FAILS("mass", "-100%", "mass: must be > 0");
	SET_FAILS("sprung_mass", "+50%", "sprung_mass: must not exceed mass");   /* 3075 > 2860 */
	SET_FAILS("points", "-95%", "points: must be between 2 and 10000");
	/* "+0.1 m" could mean "add 0.1 m": an edit refuses the sign */
	SET_FAILS("cg_height", "+0.1 m", "cg_height: '+0.1 m' is ambiguous: write 0.1 m to set "
	          "the value, or a change by a share of it such as +10%");
	SET_FAILS("points", "+40", "points: '+40' is ambiguous");
	CHECK(config_set(c, "payload.rack.x", "-1.5 m", &err) == 0);   /* a minus is a sign */
	/* a '%' that is no relative change is text in a name */
	CHECK(config_set(c, "name", "100% steel", &err) == 0
	      && strcmp(config_vehicle(c)->name, "100% steel") == 0);
	CHECK(config_set(c, "spacing", "10%", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "spacing: must be log or linear, not '10%'");
	CHECK(config_payload_add(c, "p3", "mass=+10% x=0 height=1", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "payload.p3.mass: has no value yet for +10% to change: give one");
	config_free(c);

	/* In a file a per cent sign is no unit. */
	write_file("pct.cfg", "include = base.cfg\n[vehicle]\nmass = +10%\n");
	CHECK(config_load(tpath("pct.cfg"), &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "pct.cfg:3: mass: '%' is not a unit: a change by a share "
	                   "of the value (+10%, -5%) is an edit");

	/* A bare line stays bare when the edit names its unit in another
	 * spelling (the degree sign for deg, "Nm/rad" for N*m/rad). */
	write_file("bare.cfg", "include = base.cfg\n[vehicle]\nroll_stiffness = 70450\n"
	           "[test]\nsteer_amplitude = 1\n");
	c = config_load(tpath("bare.cfg"), &err);
	CHECK(c != NULL);
	if (c != NULL) {
		char *text;
		CHECK(config_set(c, "steer_amplitude", "2\302\260", &err) == 0);
		CHECK(config_set(c, "roll_stiffness", "80000 Nm/rad", &err) == 0);
		CHECK(config_save(c, tpath("bare-saved.cfg"), &err) == 0);
		text = read_all(tpath("bare-saved.cfg"));
		CHECK_STR_CONTAINS(text, "\nsteer_amplitude = 2\n");
		CHECK_STR_CONTAINS(text, "\nroll_stiffness = 80000\n");
		free(text);
		/* a bare line and a relative edit: the number stays bare */
		CHECK(config_set(c, "roll_stiffness", "+10%", &err) == 0);
		CHECK(config_vehicle(c)->roll_stiffness == 88000);
		config_free(c);
	}
}

/* ---- the file changed on disk behind the config's back ---------------------- */

/* TEXT into NAME through a new file renamed over it: a new inode, as
 * editors and "git checkout" do. */
static void
replace_file(const char *name, const char *text)
{
	char tmp[8192];

	snprintf(tmp, sizeof tmp, "%s.new", name);
	write_file(tmp, text);
	snprintf(tmp, sizeof tmp, "%s/%s.new", tmpdir, name);
	if (rename(tmp, tpath(name)) != 0) {
		perror("rename");
		exit(99);
	}
}

/* mtime of NAME set to TS (utimensat: to the nanosecond). */
static void
set_mtime(const char *name, struct timespec ts)
{
	struct timespec t[2] = { ts, ts };

	if (utimensat(AT_FDCWD, tpath(name), t, 0) != 0) {
		perror("utimensat");
		exit(99);
	}
}

static int
file_is(const char *name, const char *want)
{
	char *got = read_all(tpath(name));
	int ok = got != NULL && strcmp(got, want) == 0;

	free(got);
	return ok;
}

static void
test_changed_on_disk(void)
{
	zmp_err err;
	zmp_config *c, *old;
	struct stat st;
	struct timespec long_ago = { 1000000000, 0 };
	char *a, *b;

	write_file("disk.cfg", VEH);
	c = config_load(tpath("disk.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	/* An untouched file is not flagged, saved or not. */
	CHECK(config_changed_on_disk(c, &err) == 0);
	CHECK(config_set(c, "mass", "2600", &err) == 0);
	CHECK(config_save(c, NULL, &err) == 0);
	/* Our own save is the new reference. */
	CHECK(config_changed_on_disk(c, &err) == 0);
	/* A touch, or the same bytes put back by a rename, is no change. */
	set_mtime("disk.cfg", long_ago);
	CHECK(config_changed_on_disk(c, &err) == 0);
	a = read_all(tpath("disk.cfg"));
	CHECK(a != NULL);
	if (a == NULL)
		goto out;
	replace_file("disk.cfg", a);
	CHECK(config_changed_on_disk(c, &err) == 0);

	/* 1. Rewritten in place with other content. */
	b = malloc(strlen(a) + 64);
	CHECK(b != NULL);
	if (b == NULL)
		goto out_a;
	sprintf(b, "%s# added by someone else\n", a);
	write_file("disk.cfg", b);
	zmp_err_clear(&err);
	CHECK(config_changed_on_disk(c, &err) == 1);
	CHECK(err.cls == ZMP_ECHANGED);
	CHECK_STR_CONTAINS(err.msg, "disk.cfg: not saved: the file changed on disk");
	/* config_save refuses: the file and the edits stay as they were. */
	CHECK(config_set(c, "mass", "2700", &err) == 0);
	zmp_err_clear(&err);
	CHECK(config_save(c, NULL, &err) == -1);
	CHECK(err.cls == ZMP_ECHANGED);
	CHECK(file_is("disk.cfg", b));
	CHECK(config_dirty(c));
	/* ... also when the own file is named. */
	zmp_err_clear(&err);
	CHECK(config_save(c, tpath("disk.cfg"), &err) == -1 && err.cls == ZMP_ECHANGED);
	CHECK(file_is("disk.cfg", b));
	/* Saving elsewhere is not checked, and moves no reference. */
	CHECK(config_save(c, tpath("elsewhere.cfg"), &err) == 0);
	CHECK(config_changed_on_disk(c, &err) == 1);
	/* Forced: written, and the new text is the reference. */
	CHECK(config_save_force(c, NULL, &err) == 0);
	CHECK(!config_dirty(c));
	CHECK(config_changed_on_disk(c, &err) == 0);
	free(a);
	a = read_all(tpath("disk.cfg"));
	CHECK(a != NULL && strstr(a, "mass = 2700 kg") != NULL);
	CHECK(a != NULL && strstr(a, "# added by someone else") == NULL);
	if (a == NULL)
		goto out_b;

	/* 2. Same size, mtime put back: first to an old time, then to the very
	 * nanosecond it had (a coarse-mtime filesystem does that on its own):
	 * only the bytes can tell. */
	CHECK(stat(tpath("disk.cfg"), &st) == 0);
	strcpy(b, a);
	{
		char *m = strstr(b, "2700 kg");
		CHECK(m != NULL);
		if (m != NULL)
			m[1] = '8';   /* 2800 kg, same length */
	}
	write_file("disk.cfg", b);
	set_mtime("disk.cfg", long_ago);
	CHECK(config_changed_on_disk(c, &err) == 1);
	set_mtime("disk.cfg", st.st_mtim);
	{
		struct stat now;
		CHECK(stat(tpath("disk.cfg"), &now) == 0 && now.st_size == st.st_size
		      && now.st_mtim.tv_sec == st.st_mtim.tv_sec
		      && now.st_mtim.tv_nsec == st.st_mtim.tv_nsec);
	}
	CHECK(config_changed_on_disk(c, &err) == 1);
	CHECK(config_set(c, "cg_height", "0.8", &err) == 0);
	CHECK(config_save(c, NULL, &err) == -1 && err.cls == ZMP_ECHANGED);
	CHECK(file_is("disk.cfg", b));
	CHECK(config_save_force(c, NULL, &err) == 0);
	CHECK(config_changed_on_disk(c, &err) == 0);

	/* 3. Replaced by a rename (new inode) with other content. */
	replace_file("disk.cfg", VEH);
	CHECK(config_changed_on_disk(c, &err) == 1);
	CHECK(config_save(c, NULL, &err) == -1 && err.cls == ZMP_ECHANGED);
	CHECK(file_is("disk.cfg", VEH));

	/* An undo copy taken before a save learns what the save wrote. */
	CHECK(config_save_force(c, NULL, &err) == 0);
	old = config_dup(c);
	CHECK(old != NULL);
	if (old != NULL) {
		CHECK(config_set(c, "mass", "2900", &err) == 0);
		CHECK(config_save(c, NULL, &err) == 0);
		CHECK(config_changed_on_disk(old, &err) == 1);   /* by itself it would not know */
		CHECK(!config_dirty(old));   /* its stale picture of the file says clean */
		config_take_disk_state(old, c);
		CHECK(config_changed_on_disk(old, &err) == 0);
		/* the file now says 2900, the undo copy 2600-or-whatever it had:
		 * that difference is unsaved work */
		CHECK(config_dirty(old));
		CHECK(config_save(old, NULL, &err) == 0);         /* an undo, then :w */
		CHECK(!config_dirty(old));
		{
			zmp_config *re = config_load(tpath("disk.cfg"), &err);
			double m1 = 0, m2 = -1;
			CHECK(re != NULL);
			if (re != NULL) {
				config_get(re, "mass", &m1);
				config_get(old, "mass", &m2);
				CHECK(m1 == m2 && m1 != 2900);
				config_free(re);
			}
		}
		config_free(old);
	}
	CHECK(config_save_force(c, NULL, &err) == 0);   /* c's text again */

	/* Unreadable now: the metadata decides (root reads everything). */
	if (geteuid() != 0) {
		CHECK(chmod(tpath("disk.cfg"), 0) == 0);
		CHECK(config_changed_on_disk(c, &err) == 0);      /* chmod: same mtime, size */
		CHECK(chmod(tpath("disk.cfg"), 0644) == 0);
		replace_file("disk.cfg", b);
		CHECK(chmod(tpath("disk.cfg"), 0) == 0);
		CHECK(config_changed_on_disk(c, &err) == 1);
		CHECK(chmod(tpath("disk.cfg"), 0644) == 0);
		CHECK(config_save_force(c, NULL, &err) == 0);
	}

	/* Removed: writing it back loses nothing. */
	CHECK(unlink(tpath("disk.cfg")) == 0);
	CHECK(config_changed_on_disk(c, &err) == 0);
	CHECK(config_set(c, "mass", "3000", &err) == 0);
	CHECK(config_save(c, NULL, &err) == 0);
	CHECK(config_changed_on_disk(c, &err) == 0);

	/* From a string: no file of its own to compare with. */
	{
		zmp_config *m = config_load_string(VEH, strlen(VEH), "mem", tmpdir, &err);
		CHECK(m != NULL && config_changed_on_disk(m, &err) == 0);
		config_free(m);
	}
out_b:
	free(b);
out_a:
	free(a);
out:
	config_free(c);
}

/* ---- the key tables ------------------------------------------------------------ */

/* MSG is "KEY: ..." and what follows is not another key's "NAME:": the
 * message blames KEY itself, not some key a wrong table entry pointed to. */
static int
blames(const char *msg, const char *key)
{
	const keydef *tabs[6] = { cfg_vkeys, cfg_pkeys, cfg_tkeys, cfg_ykeys, cfg_lkeys, cfg_mkeys };
	const int ns[6] = { NVKEYS, NPKEYS, NTKEYS, NYKEYS, NLKEYS, NMKEYS };
	size_t n = strlen(key);
	const char *rest = msg + n + 2;
	int i, j;

	if (strncmp(msg, key, n) != 0 || msg[n] != ':' || msg[n + 1] != ' ')
		return 0;
	if (strncmp(rest, "payload.", 8) == 0)
		return 0;
	for (i = 0; i < 6; i++)
		for (j = 0; j < ns[i]; j++) {
			size_t m = strlen(tabs[i][j].name);
			if (strncmp(rest, tabs[i][j].name, m) == 0 && rest[m] == ':')
				return 0;
		}
	return 1;
}

/* Values outside entry K's bounds, from its own limits; N of them in OUT. */
static int
bad_values(const keydef *k, double *out)
{
	int n = 0;

	if (k->type == KT_NUM) {
		out[n++] = NAN;
		out[n++] = -INFINITY;
		out[n++] = 2 * ZMP_CFG_MAGNITUDE_MAX;
		out[n++] = -2 * ZMP_CFG_MAGNITUDE_MAX;
	}
	switch (k->bound) {
	case BD_NONE:
		break;
	case BD_POSITIVE:
		out[n++] = 0;
		out[n++] = -1;
		break;
	case BD_NONNEG:
	case BD_NONNEG_TERSE:
		out[n++] = -1e-9;
		break;
	case BD_ANGLE_OPEN:
	case BD_INT_RANGE:
	case BD_TOLERANCE:
		out[n++] = k->lo - (k->type == KT_INT ? 1 : fabs(k->lo) / 2 + 1e-300);
		out[n++] = k->hi + (k->type == KT_INT ? 1 : k->hi);
		if (k->bound == BD_ANGLE_OPEN) {
			out[n++] = k->lo;   /* open at both ends */
			out[n++] = k->hi;
		}
		break;
	case BD_ANGLE_ABS:
		out[n++] = k->hi;
		out[n++] = -k->hi;
		break;
	case BD_AT_MOST:
		out[n++] = k->hi * 1.5;
		break;
	case BD_RANGE:
	case BD_RANGE_OPEN_LO:
	case BD_RATE:
		out[n++] = k->lo - (fabs(k->lo) + 1) / 2;
		out[n++] = k->hi + (fabs(k->hi) + 1) / 2;
		if (k->bound == BD_RANGE_OPEN_LO || k->bound == BD_RATE)
			out[n++] = k->lo;   /* open below */
		break;
	case BD_CHOICE: {
		int w = 0;
		while (k->choices[w])
			w++;
		out[n++] = w;   /* one past the last word */
		out[n++] = -1;
	}
		break;
	}
	return n;
}

static void
set_field(const keydef *k, void *rec, double x)
{
	char *f = (char *)rec + k->off;

	if (k->type == KT_NUM)
		memcpy(f, &x, sizeof x);
	else if (k->type == KT_INT)
		*(int *)(void *)f = (int)x;
	else if (k->type == KT_CHOICE)
		*(int *)(void *)f = (int)x;
	else if (k->type == KT_LIST) {   /* the bad number second of three */
		zmp_numlist *l = (zmp_numlist *)(void *)f;
		l->n = 3;
		l->v[0] = 1 * ZMP_DEG;
		l->v[1] = x;
		l->v[2] = 2 * ZMP_DEG;
	}
}

/* Every entry of TAB over a valid vehicle and test: each bad value of it,
 * alone, must make config_validate blame that entry's key.  Walking the
 * table itself means a reordered or added key is covered as it is. */
static void
check_table_blames(const keydef *tab, int n, char which)
{
	zmp_vehicle v0, v;
	zmp_test t0, t;
	zmp_err err;
	char key[ZMP_NAME_MAX + 64];
	double bad[8];
	int i, j, nb, tested = 0;

	example_vehicle(&v0, &t0);
	example_rack(&v0);
	CHECK(config_validate(&v0, &t0, &err) == 0);
	for (i = 0; i < n; i++) {
		nb = bad_values(&tab[i], bad);
		if (tab[i].type == KT_TEXT)
			continue;   /* names: any text; config_set below covers them */
		CHECK(nb > 0);  /* every number can be out of range */
		for (j = 0; j < nb; j++) {
			void *rec;
			v = v0;
			t = t0;
			rec = which == 'v' || which == 'y' ? (void *)&v
			    : which == 't' || which == 'l' ? (void *)&t : (void *)&v.payloads[0];
			set_field(&tab[i], rec, bad[j]);
			snprintf(key, sizeof key, which == 'p' ? "payload.rack.%s"
			         : which == 'y' ? "tyre.%s" : which == 'l' ? "measured.%s" : "%s",
			         tab[i].name);
			err.msg[0] = '\0';
			CHECK(config_validate(&v, &t, &err) != 0);
			if (!blames(err.msg, key)) {
				check_failures++;
				fprintf(stderr, "test_config.c: %s = %g: message \"%s\" does not "
				        "blame %s\n", key, bad[j], err.msg, key);
			}
			tested++;
		}
	}
	CHECK(tested > n / 2);
}

/* The manoeuvre table the same way, through config_validate_manoeuvres. */
static void
check_mtable_blames(void)
{
	zmp_manoeuvres m0, m;
	zmp_err err;
	char key[128];
	double bad[8];
	int i, j, nb;

	zmp_manoeuvre_defaults(&m0);
	CHECK(config_validate_manoeuvres(&m0, &err) == 0);
	for (i = 0; i < NMKEYS; i++) {
		if (cfg_mkeys[i].type == KT_TEXT)
			continue;   /* the profile's file: config_set below covers it */
		nb = bad_values(&cfg_mkeys[i], bad);
		CHECK(nb >= 5);   /* magnitudes, and each its own bound */
		snprintf(key, sizeof key, "manoeuvre.%s", cfg_mkeys[i].name);
		for (j = 0; j < nb; j++) {
			m = m0;
			set_field(&cfg_mkeys[i], &m, bad[j]);
			err.msg[0] = '\0';
			CHECK(config_validate_manoeuvres(&m, &err) != 0);
			if (!blames(err.msg, key)) {
				check_failures++;
				fprintf(stderr, "test_config.c: %s = %g: message \"%s\" does not "
				        "blame %s\n", key, bad[j], err.msg, key);
			}
		}
	}
}

/* Every key, edited to a value it cannot take, must be named by the error. */
static void
check_table_edits(zmp_config *c, const keydef *tab, int n, const char *prefix)
{
	char key[ZMP_NAME_MAX + 64];
	/* the last two: changes by a share of the value it cannot take */
	const char *texts[5] = { "bogus", "2e12", "-2e12", "10%", "+1e308%" };
	zmp_err err;
	int i, j;

	for (i = 0; i < n; i++) {
		snprintf(key, sizeof key, "%s%s", prefix, tab[i].name);
		for (j = 0; j < 5; j++) {
			const char *text = texts[j];
			if (tab[i].type == KT_TEXT)
				text = j == 0 ? "" : j < 3 ? "\x01" : "+10%";   /* empty; a control character */
			else if (tab[i].type == KT_CHOICE)
				text = j == 0 ? "bogus" : j == 1 ? "2" : j == 2 ? "logarithmic" : "-5%";
			else if (tab[i].type == KT_INT)
				text = j == 0 ? "bogus" : j == 1 ? "3.5" : j == 2 ? "20000" : texts[j];
			err.msg[0] = '\0';
			CHECK(config_set(c, key, text, &err) != 0);
			if (!blames(err.msg, key)) {
				check_failures++;
				fprintf(stderr, "test_config.c: set %s = \"%s\": message \"%s\" does "
				        "not blame %s\n", key, text, err.msg, key);
			}
		}
	}
}

/* [test] amplitudes: a list of angles with one unit, bounded number by
 * number, saved as written, edited whole. */
static void
test_lists(void)
{
	zmp_config *c;
	zmp_err err;
	char buf[256], *t, *text;
	const zmp_numlist *l;

	/* degrees without a unit; commas or white space; "none" */
	t = veh_with(0, NULL, "[test]\namplitudes = 1, 2 4   8\n");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		l = &config_test(c)->amplitudes;
		CHECK(l->n == 4);
		CHECK_NEAR(l->v[0], 1 * DEG, 0, 1e-15);
		CHECK_NEAR(l->v[3], 8 * DEG, 0, 1e-15);
		CHECK(config_get_text(c, "amplitudes", buf, sizeof buf) == 0
		      && strcmp(buf, "1 2 4 8 deg") == 0);
		config_free(c);
	}
	t = veh_with(0, NULL, "[test]\namplitudes = 0.02 0.04 rad\n");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		l = &config_test(c)->amplitudes;
		CHECK(l->n == 2 && l->v[0] == 0.02 && l->v[1] == 0.04);
		CHECK(config_get_text(c, "amplitudes", buf, sizeof buf) == 0
		      && strcmp(buf, "0.02 0.04 rad") == 0);
		/* a number without a unit is in the unit the line shows */
		CHECK(config_set(c, "amplitudes", "0.01 0.03", &err) == 0);
		CHECK_NEAR(config_test(c)->amplitudes.v[1], 0.03, 0, 1e-15);
		CHECK(config_set(c, "amplitudes", "none", &err) == 0
		      && config_test(c)->amplitudes.n == 0);
		config_free(c);
	}
	/* the default: none */
	t = veh_with(0, NULL, "");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		CHECK(config_test(c)->amplitudes.n == 0);
		CHECK(config_get_text(c, "amplitudes", buf, sizeof buf) == 0
		      && strcmp(buf, "none") == 0);
		CHECK(config_set(c, "amplitudes", "1 2 3", &err) == 0
		      && config_test(c)->amplitudes.n == 3);
		CHECK_NEAR(config_test(c)->amplitudes.v[2], 3 * DEG, 0, 1e-15);
		/* an edit that fails leaves the list as it was */
		CHECK(config_set(c, "amplitudes", "1 91", &err) != 0);
		CHECK_STR_CONTAINS(err.msg, "amplitudes: number 2 of 2: must be > 0 and < 90 deg");
		CHECK(config_set(c, "amplitudes", "+10%", &err) != 0);
		CHECK_STR_CONTAINS(err.msg, "amplitudes: is a list");
		CHECK(config_test(c)->amplitudes.n == 3);
		config_free(c);
	}
	/* each bad list with FILE:LINE: key (the list is line 17) */
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1 2 95\n",
	          "bad.cfg:17: amplitudes: number 3 of 3: must be > 0 and < 90 deg (is 95 deg)");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 0\n", "bad.cfg:17: amplitudes: number 1 of 1: ");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 2 -1\n", "bad.cfg:17: amplitudes: number 2 of 2: ");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1 x 3\n",
	          "bad.cfg:17: amplitudes: number 2: 'x' is not a number");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1 deg 2\n",
	          "bad.cfg:17: amplitudes: number 2: 'deg' is not a number (write \"1 2 4 8 deg\": "
	          "one unit after the last)");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1 2 m\n", "bad.cfg:17: amplitudes: unit 'm'");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1 2 furlong\n",
	          "bad.cfg:17: amplitudes: unknown unit 'furlong'");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1e999\n",
	          "bad.cfg:17: amplitudes: number 1: out of range");
	FAILS_VEH(0, NULL, "[test]\namplitudes = ,\n", "bad.cfg:17: amplitudes: no numbers");
	FAILS_VEH(0, NULL, "[test]\namplitudes = 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17\n",
	          "bad.cfg:17: amplitudes: at most 16 numbers");
	t = veh_with(0, NULL, "[test]\namplitudes = 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16\n");
	c = LOAD_OK(t);   /* sixteen is the limit */
	free(t);
	CHECK(c != NULL && config_test(c)->amplitudes.n == 16);
	config_free(c);

	/* saved as written; an edit rewrites only its own value */
	t = veh_with(0, NULL, "[test]\namplitudes = 1, 2, 4 deg   # the family\nspeed = 20\n");
	write_file("list.cfg", t);
	free(t);
	c = config_load(tpath("list.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	CHECK(config_set(c, "speed", "21", &err) == 0);
	CHECK(config_save(c, NULL, &err) == 0);
	text = read_all(tpath("list.cfg"));
	CHECK(text != NULL && strstr(text, "amplitudes = 1, 2, 4 deg   # the family\n") != NULL);
	free(text);
	CHECK(config_set(c, "amplitudes", "3 6", &err) == 0);
	CHECK(config_dirty(c));
	CHECK(config_save(c, NULL, &err) == 0);
	text = read_all(tpath("list.cfg"));
	CHECK(text != NULL && strstr(text, "amplitudes = 3 6 deg") != NULL
	      && strstr(text, "# the family") != NULL);
	free(text);
	config_free(c);
	c = config_load(tpath("list.cfg"), &err);
	CHECK(c != NULL && config_test(c)->amplitudes.n == 2);
	if (c != NULL)
		CHECK_NEAR(config_test(c)->amplitudes.v[1], 6 * DEG, 0, 1e-15);
	config_free(c);
}

/* [measured]: parsed into the test record, defaulted, edited, saved as an
 * appended section and read back. */
static void
test_measured_section(void)
{
	zmp_err err;
	zmp_config *c, *r;
	char *text, buf[64];
	double si;

	write_file("meas.cfg", VEH);
	c = config_load(tpath("meas.cfg"), &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	CHECK(config_test(c)->measured.ay_kind == ZMP_AY_KINEMATIC);
	CHECK(config_set(c, "ay_kind", "accelerometer", &err) == 0);
	CHECK(config_test(c)->measured.ay_kind == ZMP_AY_ACCELEROMETER);
	CHECK(config_get(c, "measured.ay_kind", &si) == 0 && si == 1);
	CHECK(config_get_text(c, "measured.ay_kind", buf, sizeof buf) == 0
	      && strcmp(buf, "accelerometer") == 0);
	CHECK(config_save(c, NULL, &err) == 0);
	text = read_all(tpath("meas.cfg"));
	CHECK_STR_CONTAINS(text, "\n[measured]\nay_kind = accelerometer\n");
	free(text);
	r = config_load(tpath("meas.cfg"), &err);
	CHECK(r != NULL && config_test(r)->measured.ay_kind == ZMP_AY_ACCELEROMETER);
	config_free(r);
	config_free(c);
	FAILS_VEH(0, NULL, "[measured]\nay_kind = imu\n",
	          "bad.cfg:17: measured.ay_kind: must be kinematic or accelerometer, not 'imu'");
	FAILS_VEH(0, NULL, "[measured]\nsteer = 1\n",
	          "bad.cfg:17: measured.steer: unknown key in [measured]");
}

static void
test_key_table(void)
{
	const keydef *tabs[5] = { cfg_vkeys, cfg_pkeys, cfg_tkeys, cfg_ykeys, cfg_lkeys };
	const int ns[5] = { NVKEYS, NPKEYS, NTKEYS, NYKEYS, NLKEYS };
	const size_t sizes[5] = { offsetof(zmp_vehicle, npayloads), sizeof(zmp_payload),
	                          sizeof(zmp_test), offsetof(zmp_vehicle, npayloads),
	                          sizeof(zmp_test) };
	zmp_config *c;
	zmp_err err;
	int i, j, k;

	/* Within a table every key has its own field, inside its record. */
	for (i = 0; i < 5; i++)
		for (j = 0; j < ns[i]; j++) {
			CHECK(tabs[i][j].off < sizes[i]);
			for (k = j + 1; k < ns[i]; k++) {
				CHECK(tabs[i][j].off != tabs[i][k].off);
				CHECK(strcmp(tabs[i][j].name, tabs[i][k].name) != 0);
			}
		}
	CHECK(cfg_vkeys[CFG_VNAME].off == offsetof(zmp_vehicle, name));
	for (j = 0; j < NVKEYS; j++)   /* the one text key */
		CHECK((cfg_vkeys[j].type == KT_TEXT) == (j == CFG_VNAME));
	for (j = 0; j < NPKEYS; j++)
		CHECK(cfg_pkeys[j].type == KT_NUM);
	for (j = 0; j < NTKEYS; j++)
		CHECK(cfg_tkeys[j].type != KT_TEXT);

	check_table_blames(cfg_vkeys, NVKEYS, 'v');
	check_table_blames(cfg_pkeys, NPKEYS, 'p');
	check_table_blames(cfg_tkeys, NTKEYS, 't');
	check_table_blames(cfg_ykeys, NYKEYS, 'y');
	check_table_blames(cfg_lkeys, NLKEYS, 'l');
	/* [measured]'s fields are the test's, apart from the test table's */
	for (j = 0; j < NLKEYS; j++)
		for (k = 0; k < NTKEYS; k++)
			CHECK(cfg_lkeys[j].off != cfg_tkeys[k].off);
	check_mtable_blames();
	/* the tyre's fields are the vehicle's, apart from the vehicle table's */
	for (j = 0; j < NYKEYS; j++)
		for (k = 0; k < NVKEYS; k++)
			CHECK(cfg_ykeys[j].off != cfg_vkeys[k].off);

	c = config_load(EXAMPLES "gmc2500-loaded.cfg", &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	check_table_edits(c, cfg_vkeys, NVKEYS, "");
	check_table_edits(c, cfg_pkeys, NPKEYS, "payload.rack.");
	check_table_edits(c, cfg_tkeys, NTKEYS, "");
	check_table_edits(c, cfg_ykeys, NYKEYS, "tyre.");
	check_table_edits(c, cfg_lkeys, NLKEYS, "measured.");
	check_table_edits(c, cfg_mkeys, NMKEYS, "manoeuvre.");
	CHECK(!config_dirty(c));   /* every failed edit left it as it was */
	config_free(c);
}

/* [manoeuvre NAME] sections (doc/config.md §8): values and units, the
 * defaults, errors with FILE:LINE: KEY, edits and saving. */
static void
test_manoeuvre_sections(void)
{
	zmp_manoeuvres m;
	zmp_keyinfo ki;
	zmp_config *c;
	zmp_err err;
	char *t, buf[256];
	FILE *fp;

	t = veh_with(0, NULL, "[manoeuvre fishhook]\nrate = 700\ndwell = 250 ms\n"
	             "[manoeuvre sis]\nspeed = 40 mph\nlateral_acceleration = 0.25 g\n"
	             "[manoeuvre step]\namplitude = 2\nrate = 5 rad/s\n");
	c = LOAD_OK(t);
	free(t);
	if (c == NULL)
		return;
	config_manoeuvres(c, &m);
	CHECK_NEAR(m.fishhook.rate, 700 * ZMP_DEG, 1e-15, 0);   /* deg/s without a unit */
	CHECK_NEAR(m.fishhook.dwell, 0.25, 1e-15, 0);
	CHECK(m.fishhook.dwell_set == 1);
	CHECK_NEAR(m.fishhook.scale, 6.5, 0, 0);                /* defaults where not given */
	CHECK_NEAR(m.fishhook.roll_rate, 1.5 * ZMP_DEG, 1e-15, 0);
	CHECK_NEAR(m.fishhook.max_dwell, 5, 0, 0);
	CHECK_NEAR(m.sis.speed, 40 * 0.44704, 1e-15, 0);
	CHECK_NEAR(m.sis.lateral_acceleration, 0.25 * 9.80665, 1e-15, 0);
	CHECK_NEAR(m.sis.rate, 13.5 * ZMP_DEG, 1e-15, 0);
	CHECK_NEAR(m.sis.max_time, 30, 0, 0);
	CHECK_NEAR(m.jturn.rate, 1000 * ZMP_DEG, 1e-15, 0);
	CHECK_NEAR(m.jturn.scale, 8, 0, 0);
	CHECK_NEAR(m.jturn.hold, 4, 0, 0);
	CHECK_NEAR(m.sine_dwell.frequency, 0.7, 0, 0);
	CHECK_NEAR(m.sine_dwell.scale, 1.5, 0, 0);
	CHECK_NEAR(m.sine_dwell.dwell, 0.5, 0, 0);
	CHECK_NEAR(m.sine_dwell.after, 3, 0, 0);
	CHECK_NEAR(m.step.amplitude, 2 * ZMP_DEG, 1e-15, 0);     /* deg without a unit */
	CHECK(m.step.amplitude_set == 1);
	CHECK_NEAR(m.step.rate, 5, 0, 0);
	CHECK_NEAR(m.step.hold, 4, 0, 0);
	CHECK(config_key_info(c, "manoeuvre.fishhook.rate", &ki) == 0 && ki.is_set
	      && ki.origin_line == 17 && strcmp(ki.unit, "deg/s") == 0);
	CHECK(config_key_info(c, "manoeuvre.j-turn.rate", &ki) == 0 && !ki.is_set
	      && strcmp(ki.unit, "deg/s") == 0);
	CHECK(config_get_text(c, "manoeuvre.j-turn.rate", buf, sizeof buf) == 0
	      && strcmp(buf, "1000 deg/s") == 0);
	CHECK(config_key_info(c, "fishhook.rate", &ki) == -1);   /* never bare */
	/* an edit, then saved: rewritten in place, added to its section, and a
	 * section the file lacks appended */
	CHECK(config_set(c, "manoeuvre.fishhook.rate", "650", &err) == 0);
	CHECK(config_set(c, "manoeuvre.fishhook.hold", "2.5 s", &err) == 0);
	CHECK(config_set(c, "manoeuvre.sine-dwell.frequency", "0.5 Hz", &err) == 0);
	CHECK(config_set(c, "manoeuvre.fishhook.scale", "21", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "manoeuvre.fishhook.scale: must be > 0 and at most 20");
	CHECK(config_save(c, tpath("man.cfg"), &err) == 0);
	config_free(c);
	c = config_load(tpath("man.cfg"), &err);
	CHECK(c != NULL);
	if (c != NULL) {
		config_manoeuvres(c, &m);
		CHECK_NEAR(m.fishhook.rate, 650 * ZMP_DEG, 1e-15, 0);
		CHECK_NEAR(m.fishhook.hold, 2.5, 0, 0);
		CHECK_NEAR(m.fishhook.dwell, 0.25, 1e-15, 0);
		CHECK_NEAR(m.sine_dwell.frequency, 0.5, 0, 0);
		CHECK_NEAR(m.sis.speed, 40 * 0.44704, 1e-15, 0);
		config_free(c);
	}
	fp = fopen(tpath("man.cfg"), "r");
	if (fp != NULL) {
		size_t n = fread(buf, 1, 0, fp);
		static char all[8192];
		n = fread(all, 1, sizeof all - 1, fp);
		all[n] = '\0';
		fclose(fp);
		CHECK_STR_CONTAINS(all, "[manoeuvre fishhook]\nrate = 650\ndwell = 250 ms\nhold = 2.5 s\n");
		CHECK_STR_CONTAINS(all, "\n[manoeuvre sine-dwell]\nfrequency = 0.5 Hz\n");
	}

	/* the profile's file: text, relative to the file that names it */
	t = veh_with(0, NULL, "[manoeuvre profile]\nfile = \"logs/lane change.csv\"\n");
	c = LOAD_OK(t);
	free(t);
	if (c != NULL) {
		config_manoeuvres(c, &m);
		CHECK(strcmp(m.profile.file, "/nowhere/logs/lane change.csv") != 0);
		CHECK_STR_CONTAINS(m.profile.file, "/logs/lane change.csv");
		CHECK(config_get_text(c, "manoeuvre.profile.file", buf, sizeof buf) == 0
		      && strcmp(buf, "logs/lane change.csv") == 0);
		CHECK(config_set(c, "manoeuvre.profile.file", "/data/dlc.csv", &err) == 0);
		config_manoeuvres(c, &m);
		CHECK(strcmp(m.profile.file, "/data/dlc.csv") == 0);
		CHECK(config_dirty(c));
		CHECK(config_save(c, tpath("prof.cfg"), &err) == 0);
		config_free(c);
		c = config_load(tpath("prof.cfg"), &err);
		CHECK(c != NULL);
		if (c != NULL) {
			config_manoeuvres(c, &m);
			CHECK(strcmp(m.profile.file, "/data/dlc.csv") == 0);
			config_free(c);
		}
	}
	c = LOAD_OK(VEH);
	if (c != NULL) {
		config_manoeuvres(c, &m);
		CHECK(m.profile.file[0] == '\0');   /* none given */
		CHECK(config_get_text(c, "manoeuvre.profile.file", buf, sizeof buf) == 0 && buf[0] == '\0');
		config_free(c);
	}
	FAILS_VEH(0, NULL, "[manoeuvre profile]\nfile = \"\"\n",
	          "bad.cfg:17: manoeuvre.profile.file: empty value");

	/* errors name the file, the line and the key */
	FAILS_VEH(0, NULL, "[manoeuvre fishhook]\nrate = 0\n",
	          "bad.cfg:17: manoeuvre.fishhook.rate: must be > 0");
	FAILS_VEH(0, NULL, "[manoeuvre fishhook]\nrate = -720 deg/s\n",
	          "bad.cfg:17: manoeuvre.fishhook.rate: must be > 0");
	FAILS_VEH(0, NULL, "[manoeuvre j-turn]\nscale = 20.5\n",
	          "bad.cfg:17: manoeuvre.j-turn.scale: must be > 0 and at most 20");
	FAILS_VEH(0, NULL, "[manoeuvre j-turn]\nhold = 601 s\n",
	          "bad.cfg:17: manoeuvre.j-turn.hold: must be between 0 and 600");
	FAILS_VEH(0, NULL, "[manoeuvre sis]\n\nmax_time = 11 min\n",
	          "bad.cfg:18: manoeuvre.sis.max_time: must be > 0 and at most 600");
	FAILS_VEH(0, NULL, "[manoeuvre sis]\nspeed = 0 mph\n",
	          "bad.cfg:17: manoeuvre.sis.speed: must be > 0");
	FAILS_VEH(0, NULL, "[manoeuvre sis]\nlateral_acceleration = 0 g\n",
	          "bad.cfg:17: manoeuvre.sis.lateral_acceleration: must be > 0");
	FAILS_VEH(0, NULL, "[manoeuvre sis]\nrate = 10 kg\n",
	          "bad.cfg:17: manoeuvre.sis.rate:");
	FAILS_VEH(0, NULL, "[manoeuvre fishhook]\nroll_rate = nan\n",
	          "bad.cfg:17: manoeuvre.fishhook.roll_rate:");
	FAILS_VEH(0, NULL, "[manoeuvre fishhook]\nmax_dwell = 1 h\n",
	          "bad.cfg:17: manoeuvre.fishhook.max_dwell:");
	FAILS_VEH(0, NULL, "[manoeuvre sine-dwell]\nfrequency = 200 Hz\n",
	          "bad.cfg:17: manoeuvre.sine-dwell.frequency: must be > 0 and at most 100");
	FAILS_VEH(0, NULL, "[manoeuvre step]\namplitude = 90\n",
	          "bad.cfg:17: manoeuvre.step.amplitude: must be > 0 and < 90 deg");
	FAILS_VEH(0, NULL, "[manoeuvre step]\nscale = 2\n",
	          "bad.cfg:17: manoeuvre.step.scale: unknown key in this [manoeuvre] section");
	FAILS_VEH(0, NULL, "[manoeuvre fishook]\n",
	          "bad.cfg:16: [manoeuvre fishook]: expected [manoeuvre NAME], NAME one of sis");
	FAILS_VEH(0, NULL, "[manoeuvre]\n",
	          "bad.cfg:16: [manoeuvre]: expected [manoeuvre NAME]");
	FAILS_VEH(0, NULL, "[manoeuvre sis]\n[manoeuvre sis]\n",
	          "bad.cfg:17: [manoeuvre sis]: duplicate section (first at line 16)");
	FAILS_VEH(0, NULL, "[manoeuvre sis]\nrate = 10\nrate = 11\n",
	          "bad.cfg:18: manoeuvre.sis.rate: duplicate key (first set at line 17)");
}

/* "did you mean": the edit distance against distances counted by hand, the
 * cap, the nearest word, and the hint the config layer adds to an unknown
 * key (suggest.h). */
static void
test_suggest(void)
{
	const char *keys[] = { "mass", "max", "roll_stiffness", "roll_damping" };
	char hint[512];
	zmp_config *c;
	zmp_err err;

	CHECK(zmp_edit_distance("kitten", "sitting", 5) == 3);   /* k->s, e->i, +g */
	CHECK(zmp_edit_distance("roll_stifness", "roll_stiffness", 5) == 1);
	CHECK(zmp_edit_distance("rlol", "roll", 5) == 1);        /* one swap */
	CHECK(zmp_edit_distance("", "abc", 5) == 3);
	CHECK(zmp_edit_distance("same", "same", 0) == 0);
	CHECK(zmp_edit_distance("abcdef", "uvwxyz", 2) == 3);    /* past the cap: cap + 1 */
	CHECK(zmp_edit_distance("a", "abcdefgh", 3) == 4);       /* lengths alone exceed it */
	CHECK(zmp_suggest("mas", keys, 4) == keys[0]);           /* mass and max tie: the first */
	CHECK(zmp_suggest("roll_damp", keys, 4) == keys[3]);     /* 3 edits, a 9-letter word */
	CHECK(zmp_suggest("roll_da", keys, 4) == NULL);          /* 5 edits */
	CHECK(zmp_suggest("zzzz", keys, 4) == NULL);
	CHECK(zmp_suggest("mass", keys, 4) == NULL);             /* a key: nothing to suggest */
	c = config_load(EXAMPLES "gmc2500-loaded.cfg", &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	config_key_hint(c, "tyre.frction", hint, sizeof hint);
	CHECK(strcmp(hint, " (did you mean tyre.friction?)") == 0);
	config_key_hint(c, "payload.rack.hieght", hint, sizeof hint);
	CHECK(strcmp(hint, " (did you mean payload.rack.height?)") == 0);
	config_key_hint(c, "wheels", hint, sizeof hint);
	CHECK(hint[0] == '\0');
	CHECK(config_set(c, "mas", "2 kg", &err) == -1);
	CHECK(strcmp(err.msg, "mas: unknown key (did you mean mass?)") == 0);
	config_free(c);
}

int
main(void)
{
	const char *t = getenv("TMPDIR");
	char cmd[8300];

	snprintf(tmpdir, sizeof tmpdir, "%s/zmp-config-XXXXXX", t && *t ? t : "/tmp");
	if (mkdtemp(tmpdir) == NULL) {
		perror("mkdtemp");
		return 99;
	}
	test_examples();
	test_suggest();
	test_errors();
	test_lexical();
	test_includes();
	test_edits();
	test_measured_section();
	test_manoeuvre_sections();
	test_save();
	test_rebase();
	test_relative();
	test_changed_on_disk();
	test_key_table();
	test_lists();
	if (check_failures == 0) {
		snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
		if (system(cmd) != 0)
			fprintf(stderr, "could not remove %s\n", tmpdir);
	} else {
		fprintf(stderr, "test files kept in %s\n", tmpdir);
	}
	return check_done("test_config");
}
