/* mklog - a measured log made by simulating the model (the tests' stand-in
 * for an instrumented vehicle, doc/physics.md §15).
 *
 *   mklog CONFIG OUT.csv [--input chirp|random] [--duration S] [--rate HZ]
 *         [--rms DEG] [--noise LEVEL] [--seed N] [--y-zmp] [--accel]
 *         [--handwheel] [--accelerometer] [--ay-in-g] [--units rad]
 *         [--loads] [--lines N]
 *
 * The config's model (model.h, through model_init and its rhs: the same
 * equations the sweep runs) is integrated by classical RK4, four steps a
 * sample, from its trim under a road-wheel steer about the trim of RMS
 * --rms degrees (default 0.3): a logarithmic chirp from f_min/2 to 2 f_max
 * over the whole log, tapered over its first and last two seconds, or
 * "random": 600 sines of random phase at frequencies drawn uniformly from
 * the same band (a band-limited random input with a flat spectrum).  Each
 * sample writes time, steer (or handwheel = steer x steering_ratio) and the
 * eq. 3 states: roll (absolute), roll_rate, yaw_rate, ay (kinematic, or
 * with --accelerometer what a body-fixed lateral accelerometer at the CG
 * reads), with --accel also roll_accel and yaw_accel, or with --y-zmp
 * y_zmp itself (eq. 3 of the model's states); with --loads also the four
 * wheel loads fz_fl, fz_fr, fz_rl, fz_rr [N] (zmp_kin.Fz; noise 10 N).  --noise LEVEL adds white
 * Gaussian noise of LEVEL x (0.01 deg, 0.05 deg/s, 0.01 m/s^2, 1 mm) to
 * the measured channels (not to the steer).  --lines N instead writes N
 * lines of the same columns quickly (a constant state; for the memory
 * test, whose log must be large and not exact).
 *
 * Exit 0, or 2 with a message.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config.h"
#include "core/model/model.h"
#include "core/model/vehicle.h"
#include "core/model/zmp.h"
#include "testrng.h"

#define NSINES 600
#define SUBSTEPS 4     /* RK4 steps a sample: h |lambda| < 0.03 at 100 Hz */
#define NHALF (2 * SUBSTEPS)

typedef struct opts {
	const char *cfg, *out;
	int random, y_zmp, accel, handwheel, accelerometer, ay_in_g, rad, loads;
	double duration, rate, rms_deg, noise;
	unsigned long seed;
	long lines;
} opts;

typedef struct steer {
	double f0, f1, duration, amp;     /* chirp */
	double f[NSINES], ph[NSINES], a;  /* random */
	double c[NSINES], sn[NSINES];     /* random: each sine's phasor now */
	double rc[NSINES], rs[NSINES];    /* ... and its turn in half an RK4 step */
	int random;
	double trim;
} steer;

static uint64_t rng = 0x9E3779B97F4A7C15ull;

/* Road-wheel steer at time T. */
static double
steer_at(const steer *s, double t)
{
	double v = 0, w = 1, k;
	int i;

	if (s->random) {
		for (i = 0; i < NSINES; i++)
			v += s->a * sin(2 * M_PI * s->f[i] * t + s->ph[i]);
		return s->trim + v;
	}
	k = log(s->f1 / s->f0) / s->duration;
	if (t < 2)
		w = 0.5 - 0.5 * cos(M_PI * t / 2);
	else if (t > s->duration - 2)
		w = 0.5 - 0.5 * cos(M_PI * (s->duration - t) / 2);
	if (t < 0 || t > s->duration)
		w = 0;
	return s->trim + s->amp * w * sin(2 * M_PI * s->f0 * (exp(k * t) - 1) / k);
}

/* The steer at T0 + k DT / NHALF, k = 0..NHALF, into SV (sample number
 * N).  The random input's 600 sines advance by rotating their phasors,
 * re-seeded from sin and cos every 64 samples, which keeps the tool fast. */
static void
steer_interval(steer *s, long n, double t0, double dt, double sv[NHALF + 1])
{
	int i, k;

	if (!s->random) {
		for (k = 0; k <= NHALF; k++)
			sv[k] = steer_at(s, t0 + k * dt / NHALF);
		return;
	}
	for (i = 0; i < NSINES && n % 64 == 0; i++) {
		double w = 2 * M_PI * s->f[i];
		s->c[i] = cos(w * t0 + s->ph[i]);
		s->sn[i] = sin(w * t0 + s->ph[i]);
		s->rc[i] = cos(w * dt / NHALF);
		s->rs[i] = sin(w * dt / NHALF);
	}
	for (k = 0; k <= NHALF; k++) {
		double v = 0;
		for (i = 0; i < NSINES; i++) {
			double c = s->c[i];
			v += s->sn[i];
			if (k == NHALF)
				continue;   /* the next sample's start */
			s->c[i] = c * s->rc[i] - s->sn[i] * s->rs[i];
			s->sn[i] = s->sn[i] * s->rc[i] + c * s->rs[i];
		}
		sv[k] = s->trim + s->a * v;
	}
}

/* One RK4 step of H with the steer U0 at its start, UM at its middle, U1
 * at its end. */
static void
rk4(const zmp_model *m, double u0, double um, double u1, double *x, double h)
{
	double k1[ZMP_MAX_STATE], k2[ZMP_MAX_STATE], k3[ZMP_MAX_STATE], k4[ZMP_MAX_STATE];
	double y[ZMP_MAX_STATE];
	int i, n = m->n;

	m->ops->rhs(m, x, u0, k1, NULL, NULL);
	for (i = 0; i < n; i++)
		y[i] = x[i] + h / 2 * k1[i];
	m->ops->rhs(m, y, um, k2, NULL, NULL);
	for (i = 0; i < n; i++)
		y[i] = x[i] + h / 2 * k2[i];
	m->ops->rhs(m, y, um, k3, NULL, NULL);
	for (i = 0; i < n; i++)
		y[i] = x[i] + h * k3[i];
	m->ops->rhs(m, y, u1, k4, NULL, NULL);
	for (i = 0; i < n; i++)
		x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

static int
parse(opts *o, int argc, char **argv)
{
	int i;

	memset(o, 0, sizeof *o);
	o->duration = 180;
	o->rate = 100;
	o->rms_deg = 0.3;
	o->seed = 1;
	if (argc < 3)
		return -1;
	o->cfg = argv[1];
	o->out = argv[2];
	for (i = 3; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (strcmp(a, "--y-zmp") == 0) o->y_zmp = 1;
		else if (strcmp(a, "--accel") == 0) o->accel = 1;
		else if (strcmp(a, "--handwheel") == 0) o->handwheel = 1;
		else if (strcmp(a, "--accelerometer") == 0) o->accelerometer = 1;
		else if (strcmp(a, "--ay-in-g") == 0) o->ay_in_g = 1;
		else if (strcmp(a, "--loads") == 0) o->loads = 1;
		else if (v == NULL) return -1;
		else if (strcmp(a, "--input") == 0 && (strcmp(v, "chirp") == 0 || strcmp(v, "random") == 0))
			o->random = strcmp(v, "random") == 0, i++;
		else if (strcmp(a, "--units") == 0 && strcmp(v, "rad") == 0) o->rad = 1, i++;
		else if (strcmp(a, "--duration") == 0) o->duration = atof(v), i++;
		else if (strcmp(a, "--rate") == 0) o->rate = atof(v), i++;
		else if (strcmp(a, "--rms") == 0) o->rms_deg = atof(v), i++;
		else if (strcmp(a, "--noise") == 0) o->noise = atof(v), i++;
		else if (strcmp(a, "--seed") == 0) o->seed = strtoul(v, NULL, 10), i++;
		else if (strcmp(a, "--lines") == 0) o->lines = atol(v), i++;
		else return -1;
	}
	return o->duration > 0 && o->rate > 0 ? 0 : -1;
}

static void
header(FILE *f, const opts *o)
{
	const char *ang = o->rad ? "rad" : "deg", *rate = o->rad ? "rad/s" : "deg/s";

	fprintf(f, "time [s], %s [%s]", o->handwheel ? "handwheel" : "steer", ang);
	if (o->loads)
		fprintf(f, ", fz_fl [N], fz_fr [N], fz_rl [N], fz_rr [N]");
	if (o->y_zmp) {
		fprintf(f, ", y_zmp [mm]\n");
		return;
	}
	fprintf(f, ", roll [%s], roll_rate [%s], yaw_rate [%s], ay [%s]", ang, rate, rate,
	        o->ay_in_g ? "g" : "m/s^2");
	if (o->accel)
		fprintf(f, ", roll_accel [%s/s^2], yaw_accel [%s/s^2]", ang, ang);
	fputc('\n', f);
}

/* One line: the model's states X at time T with steer DELTA. */
static int
sample(FILE *f, const opts *o, const zmp_model *m, const zmp_body *b, double ratio,
       const double *x, double t, double delta)
{
	double dx[ZMP_MAX_STATE], y, ay, sc = o->rad ? 1 : 180 / M_PI, n = o->noise;
	zmp_kin k;

	if (m->ops->rhs(m, x, delta, dx, &k, NULL) != 0 || zmp_eq3(b, &k, &y) != 0)
		return -1;
	fprintf(f, "%.6f, %.10g", t, delta * sc * (o->handwheel ? ratio : 1));
	for (int w = 0; o->loads && w < ZMP_NWHEELS; w++)
		fprintf(f, ", %.10g", k.Fz[w] + n * 10 * test_gauss(&rng));
	if (o->y_zmp) {
		fprintf(f, ", %.10g\n", (y + n * 1e-3 * test_gauss(&rng)) * 1e3);
		return 0;
	}
	ay = k.a_Gy;
	if (o->accelerometer) {   /* what the sensor reads: doc/physics.md §15 */
		double d = k.phi_r - k.phi_t;
		ay = (ay + ZMP_G * sin(k.phi_t)) * cos(d) + (k.a_Gz + ZMP_G * cos(k.phi_t)) * sin(d);
	}
	ay += n * 0.01 * test_gauss(&rng);
	fprintf(f, ", %.10g, %.10g, %.10g, %.10g", (k.phi_r + n * 0.01 * M_PI / 180 * test_gauss(&rng)) * sc,
	        (k.p + n * 0.05 * M_PI / 180 * test_gauss(&rng)) * sc,
	        (k.r + n * 0.05 * M_PI / 180 * test_gauss(&rng)) * sc, o->ay_in_g ? ay / ZMP_G : ay);
	if (o->accel)
		fprintf(f, ", %.10g, %.10g", k.pdot * sc, k.rdot * sc);
	fputc('\n', f);
	return 0;
}

int
main(int argc, char **argv)
{
	opts o;
	zmp_err err;
	zmp_config *c;
	zmp_derived d;
	zmp_model m;
	zmp_body b;
	steer s;
	double x[ZMP_MAX_STATE], dt, fmin, fmax, ratio, sv[NHALF + 1];
	FILE *f;
	long i, n;
	int j;

	if (parse(&o, argc, argv) != 0) {
		fputs("usage: mklog CONFIG OUT.csv [--input chirp|random] [--duration S] "
		      "[--rate HZ] [--rms DEG] [--noise LEVEL] [--seed N] [--y-zmp] [--accel] "
		      "[--handwheel] [--accelerometer] [--ay-in-g] [--units rad] [--lines N]\n",
		      stderr);
		return 2;
	}
	c = config_load(o.cfg, &err);
	if (c == NULL || vehicle_derive(config_vehicle(c), &d, &err) != 0 ||
	    model_init(&m, model_find(zmp_model_words[config_test(c)->model]), &d,
	               config_test(c), &err) != 0) {
		fprintf(stderr, "mklog: %s\n", err.msg);
		return 2;
	}
	zmp_body_from_derived(&b, &d);
	ratio = config_vehicle(c)->steering_ratio;
	rng ^= o.seed * 0xD1B54A32D192ED03ull;
	fmin = config_test(c)->f_min / 2;
	fmax = 2 * config_test(c)->f_max;
	memset(&s, 0, sizeof s);
	s.random = o.random;
	s.trim = m.delta_trim;
	s.f0 = fmin;
	s.f1 = fmax;
	s.duration = o.duration;
	s.amp = o.rms_deg * M_PI / 180 * sqrt(2.0);
	s.a = o.rms_deg * M_PI / 180 * sqrt(2.0 / NSINES);
	for (j = 0; j < NSINES; j++) {
		s.f[j] = fmin + (fmax - fmin) * test_uniform01(&rng);
		s.ph[j] = 2 * M_PI * test_uniform01(&rng);
	}
	f = fopen(o.out, "w");
	if (f == NULL) {
		perror(o.out);
		return 2;
	}
	header(f, &o);
	memcpy(x, m.x_trim, sizeof x);
	dt = 1 / o.rate;
	n = o.lines > 0 ? o.lines : (long)floor(o.duration * o.rate + 0.5) + 1;
	for (i = 0; i < n; i++) {
		double t = (double)i * dt;
		if (o.lines > 0) {   /* the trim, a line a sample: fast, for size only */
			if (sample(f, &o, &m, &b, ratio, x, t, s.trim + 1e-3 * sin(t)) != 0)
				return 2;
			continue;
		}
		steer_interval(&s, i, t, dt, sv);
		if (sample(f, &o, &m, &b, ratio, x, t, sv[0]) != 0) {
			fprintf(stderr, "mklog: the model tipped over at %g s\n", t);
			return 2;
		}
		for (j = 0; j < SUBSTEPS; j++)
			rk4(&m, sv[2 * j], sv[2 * j + 1], sv[2 * j + 2], x, dt / SUBSTEPS);
	}
	if (fclose(f) != 0) {
		perror(o.out);
		return 2;
	}
	config_free(c);
	return 0;
}
