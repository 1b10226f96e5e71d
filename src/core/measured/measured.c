/* measured.c - a measured log through eq. 3 and Welch H1 (measured.h).
 *
 * The samples pass through a window of five: the middle one is analysed
 * when the fifth arrives, so the Savitzky-Golay derivative of roll_rate and
 * yaw_rate (when the log has no roll_accel, yaw_accel) is centred on it and
 * steer and y_zmp stay aligned.  The first and last two samples of a log
 * are therefore not analysed.
 */
#include "core/measured/measured.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/measured/csvlog.h"
#include "core/model/model.h"
#include "core/model/vehicle.h"
#include "core/response/welch.h"
#include "core/model/zmp.h"

enum { C_TIME, C_STEER, C_HANDWHEEL, C_YZMP, C_ROLL, C_ROLL_RATE, C_YAW_RATE, C_AY,
       C_ROLL_ACCEL, C_YAW_ACCEL, C_PITCH, C_PITCH_RATE, C_AZ,
       C_FZ_FL, C_FZ_FR, C_FZ_RL, C_FZ_RR, NCOL };

/* doc/config.md §7: angles default to degrees like the .cfg keys, time to
 * seconds and y_zmp to metres; rates and accelerations need their unit
 * (deg/s or rad/s, m/s^2 or g: guessing would be a factor of 57 or 10). */
static const csvlog_column cols[NCOL] = {
	[C_TIME] = { "time", ZMP_Q_TIME, 1.0 },
	[C_STEER] = { "steer", ZMP_Q_ANGLE, ZMP_DEG },
	[C_HANDWHEEL] = { "handwheel", ZMP_Q_ANGLE, ZMP_DEG },
	[C_YZMP] = { "y_zmp", ZMP_Q_LENGTH, 1.0 },
	[C_ROLL] = { "roll", ZMP_Q_ANGLE, ZMP_DEG },
	[C_ROLL_RATE] = { "roll_rate", ZMP_Q_ANGULAR_RATE, 0 },
	[C_YAW_RATE] = { "yaw_rate", ZMP_Q_ANGULAR_RATE, 0 },
	[C_AY] = { "ay", ZMP_Q_ACCEL, 0 },
	[C_ROLL_ACCEL] = { "roll_accel", ZMP_Q_ANGULAR_ACCEL, 0 },
	[C_YAW_ACCEL] = { "yaw_accel", ZMP_Q_ANGULAR_ACCEL, 0 },
	[C_PITCH] = { "pitch", ZMP_Q_ANGLE, ZMP_DEG },
	[C_PITCH_RATE] = { "pitch_rate", ZMP_Q_ANGULAR_RATE, 0 },
	[C_AZ] = { "az", ZMP_Q_ACCEL, 0 },
	/* wheel loads normal to the road, in zmp_kin.Fz's order: y_cop */
	[C_FZ_FL] = { "fz_fl", ZMP_Q_FORCE, 0 },
	[C_FZ_FR] = { "fz_fr", ZMP_Q_FORCE, 0 },
	[C_FZ_RL] = { "fz_rl", ZMP_Q_FORCE, 0 },
	[C_FZ_RR] = { "fz_rr", ZMP_Q_FORCE, 0 },
};

const char *const zmp_measured_channels[NCOL + 1] = {
	"time", "steer", "handwheel", "y_zmp", "roll", "roll_rate", "yaw_rate", "ay",
	"roll_accel", "yaw_accel", "pitch", "pitch_rate", "az", "fz_fl", "fz_fr", "fz_rl",
	"fz_rr", NULL
};

/* The five-sample Savitzky-Golay first derivative (quadratic fit) at the
 * middle sample: (-2 x0 - x1 + x3 + 2 x4) / (10 dt).  Its gain is
 * 1 - 0.567 (w dt)^2 of the true derivative's: 0.2 % at 1 Hz, 2 % at 3 Hz
 * sampled at 100 Hz (doc/physics.md §15). */
static double
sg_derivative(const double win[5][NCOL], const int idx[5], int c, double dt)
{
	return (-2 * win[idx[0]][c] - win[idx[1]][c] + win[idx[3]][c] + 2 * win[idx[4]][c])
	       / (10 * dt);
}

/* The analysis state while the log streams. */
typedef struct mstate {
	const char *path;
	const zmp_vehicle *v;
	const zmp_test *t;
	zmp_body body;
	zmp_model model;       /* for model_y_cop: the track and the load rule */
	csvlog *r;
	welch *w;
	welch *wc;             /* steer -> y_cop, with the wheel loads */
	const double *freq;
	int nf;
	double win[5][NCOL];   /* the last five samples, a ring */
	size_t n;              /* samples read */
	int has[NCOL];
} mstate;

/* The road-axes a_Gy of a body-fixed lateral accelerometer reading F at
 * the CG: F = (a_y + g sin phi_t) cos d + (a_z + g cos phi_t) sin d with
 * d = phi_r - phi_t the roll relative to the road (doc/physics.md §15). */
static double
ay_from_accelerometer(double f, double phi_r, double phi_t, double a_z)
{
	double d = phi_r - phi_t;

	return (f - (a_z + ZMP_G * cos(phi_t)) * sin(d)) / cos(d) - ZMP_G * sin(phi_t);
}

/* The middle sample of the window: steer and y_zmp into the estimator. */
static int
analyse_middle(mstate *s, zmp_err *err)
{
	int idx[5], k;
	const double *x;
	double dt = csvlog_dt(s->r), u, y;

	for (k = 0; k < 5; k++)
		idx[k] = (int)((s->n - 5 + (size_t)k) % 5);
	x = s->win[idx[2]];
	u = s->has[C_STEER] ? x[C_STEER] : x[C_HANDWHEEL] / s->v->steering_ratio;
	if (s->has[C_YZMP]) {
		y = x[C_YZMP];
	} else {
		zmp_kin kin;
		memset(&kin, 0, sizeof kin);
		kin.phi_r = x[C_ROLL];
		kin.phi_t = s->t->bank_angle;
		kin.p = x[C_ROLL_RATE];
		kin.pdot = s->has[C_ROLL_ACCEL] ? x[C_ROLL_ACCEL]
		         : sg_derivative(s->win, idx, C_ROLL_RATE, dt);
		kin.q = s->has[C_PITCH_RATE] ? x[C_PITCH_RATE] : 0;
		kin.theta = s->has[C_PITCH] ? x[C_PITCH] : 0;
		kin.r = x[C_YAW_RATE];
		kin.rdot = s->has[C_YAW_ACCEL] ? x[C_YAW_ACCEL]
		         : sg_derivative(s->win, idx, C_YAW_RATE, dt);
		kin.a_Gz = s->has[C_AZ] ? x[C_AZ] : 0;
		kin.a_Gy = s->t->measured.ay_kind == ZMP_AY_ACCELEROMETER
		         ? ay_from_accelerometer(x[C_AY], kin.phi_r, kin.phi_t, kin.a_Gz)
		         : x[C_AY];
		if (zmp_eq3(&s->body, &kin, &y) != 0)
			/* the header is line 1: sample i (from 0) is line i + 2 */
			return zmp_err_set(err, ZMP_EINPUT, "%s:%zu: the ZMP's normal load reaches "
			                   "zero here (roll %.4g deg, ay %.4g m/s^2): the vehicle "
			                   "has tipped over, or a column's unit is wrong", s->path,
			                   s->n - 3 + 2, kin.phi_r / ZMP_DEG, kin.a_Gy);
	}
	welch_push(s->w, u, y);
	if (s->wc != NULL) {
		zmp_kin kin;
		memset(&kin, 0, sizeof kin);
		for (k = 0; k < ZMP_NWHEELS; k++)
			kin.Fz[k] = x[C_FZ_FL + k];
		welch_push(s->wc, u, model_y_cop(&s->model, &kin));
	}
	return 0;
}

/* The channels the header must have (line 1). */
static int
check_channels(mstate *s, zmp_err *err)
{
	static const int eq3[4] = { C_ROLL, C_ROLL_RATE, C_YAW_RATE, C_AY };
	int k;

	for (k = 0; k < NCOL; k++)
		s->has[k] = csvlog_has(s->r, cols[k].name);
	if (!s->has[C_STEER] && !s->has[C_HANDWHEEL])
		return zmp_err_set(err, ZMP_EINPUT, "%s:1: no 'steer' column (the road-wheel "
		                   "angle) or 'handwheel' (divided by steering_ratio)", s->path);
	if (s->has[C_STEER] && s->has[C_HANDWHEEL])
		return zmp_err_set(err, ZMP_EINPUT, "%s:1: both 'steer' and 'handwheel': give "
		                   "one steer column", s->path);
	for (k = C_FZ_FL; k <= C_FZ_RR; k++)
		if (!s->has[k] && (s->has[C_FZ_FL] || s->has[C_FZ_FR] || s->has[C_FZ_RL]
		                   || s->has[C_FZ_RR]))
			return zmp_err_set(err, ZMP_EINPUT, "%s:1: no '%s' column: wheel loads "
			                   "need all four, fz_fl, fz_fr, fz_rl and fz_rr", s->path,
			                   cols[k].name);
	if (s->has[C_YZMP])
		return 0;
	for (k = 0; k < 4; k++)
		if (!s->has[eq3[k]])
			return zmp_err_set(err, ZMP_EINPUT, "%s:1: no '%s' column: without 'y_zmp' "
			                   "the log needs roll, roll_rate, yaw_rate and ay (eq. 3)",
			                   s->path, cols[eq3[k]].name);
	return 0;
}

/* The most samples a Welch segment may hold (three buffers of doubles:
 * 24 MB), doc/config.md §7. */
#define MEASURED_SEG_MAX 1048576u

/* The estimator, once the first interval is known. */
static int
start_welch(mstate *s, zmp_err *err)
{
	double dt = csvlog_dt(s->r);
	size_t seglen = welch_seglen_for(s->t->f_min, dt);
	int i;

	for (i = 0; i < s->nf; i++)
		if (!(s->freq[i] < 0.5 / dt))
			return zmp_err_set(err, ZMP_EINPUT, "%s:3: sampled every %.6g s, the log "
			                   "holds frequencies below %.6g Hz: f_max = %.6g Hz is "
			                   "beyond them", s->path, dt, 0.5 / dt, s->freq[s->nf - 1]);
	/* a segment is 2/f_min of samples, held while it fills: a log sampled so
	 * finely that one would not fit in bounded memory is refused (a fuzzed
	 * 1e-301 s interval asked for 8 GB) */
	if (seglen > MEASURED_SEG_MAX)
		return zmp_err_set(err, ZMP_EINPUT, "%s:3: sampled every %.6g s: a segment of "
		                   "2/f_min = %.6g s would hold more than %u samples; resample "
		                   "the log to at most %.6g Hz", s->path, dt, 2 / s->t->f_min,
		                   MEASURED_SEG_MAX, MEASURED_SEG_MAX * s->t->f_min / 2);
	s->w = welch_new(s->freq, s->nf, dt, seglen);
	if (s->has[C_FZ_FL])
		s->wc = welch_new(s->freq, s->nf, dt, seglen);
	if (s->w == NULL || (s->has[C_FZ_FL] && s->wc == NULL))
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", s->path);
	return 0;
}

/* Read every sample, analysing as it comes. */
static int
stream(mstate *s, zmp_err *err)
{
	double row[NCOL];
	char msg[ZMP_ERR_MAX];
	int rc;

	while ((rc = csvlog_next(s->r, row, msg, sizeof msg)) == 1) {
		memcpy(s->win[s->n % 5], row, sizeof row);
		s->n++;
		if (s->n == 2 && start_welch(s, err) != 0)
			return -1;
		if (s->n >= 5 && analyse_middle(s, err) != 0)
			return -1;
	}
	if (rc < 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s", msg);
	return 0;
}

/* Estimate I of W as gain and phase; the phase unwrapped against *PREV
 * (NAN: the first, in (-180, 180]) as a sweep's are.  0, or -1 with no
 * estimate there. */
static int
estimate(const welch *w, int i, double *prev, double *re, double *im, double *gain,
         double *phase, double *coh)
{
	if (welch_result(w, i, re, im, coh) != 0 || !(hypot(*re, *im) > 0))
		return -1;
	*gain = 20 * log10(hypot(*re, *im));
	*phase = atan2(*im, *re) * 180 / M_PI;
	if (isnan(*prev)) {
		if (*phase <= -180)
			*phase += 360;
	} else {
		*phase -= 360 * floor((*phase - *prev + 180) / 360);
	}
	*prev = *phase;
	return 0;
}

/* G, gain and coherence at every grid frequency (y_cop's too with loads). */
static void
fill_points(const mstate *s, zmp_measured *out)
{
	double prev = NAN, cprev = NAN, re, im;
	int i;

	for (i = 0; i < s->nf; i++) {
		zmp_measured_point *p = &out->points[i];
		memset(p, 0, sizeof *p);
		p->freq_hz = s->freq[i];
		p->gain_db = p->phase_deg = p->cop_gain_db = p->cop_phase_deg = NAN;
		p->valid = estimate(s->w, i, &prev, &p->re, &p->im, &p->gain_db, &p->phase_deg,
		                    &p->coherence) == 0;
		if (!p->valid)
			p->re = p->im = p->coherence = 0;
		p->low_coherence = !p->valid || p->coherence < ZMP_MEASURED_COHERENCE_MIN;
		if (s->wc != NULL)
			p->cop_valid = estimate(s->wc, i, &cprev, &re, &im, &p->cop_gain_db,
			                        &p->cop_phase_deg, &p->cop_coherence) == 0;
		if (!p->cop_valid)
			p->cop_coherence = 0;
	}
}

static int
finish(mstate *s, zmp_measured *out, zmp_err *err)
{
	double dt = csvlog_dt(s->r), dur = s->n >= 2 ? (double)(s->n - 1) * dt : 0;
	double need = 4 / s->t->f_min;

	if (s->n < 2 || dur < need * (1 - 1e-9))
		return zmp_err_set(err, ZMP_EINPUT, "%s:%zu: the log is %.6g s long: at least "
		                   "4 periods of f_min = %.6g Hz (%.6g s) are needed", s->path,
		                   s->n + 1, dur, s->t->f_min, need);
	if (welch_segments(s->w) < 1)   /* 2 periods a segment, 4 in the log: not reached */
		return zmp_err_set(err, ZMP_EINPUT, "%s: too short for one Welch segment", s->path);
	out->points = calloc((size_t)s->nf, sizeof *out->points);
	if (out->points == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", s->path);
	out->npoints = s->nf;
	snprintf(out->file, sizeof out->file, "%s", s->path);
	snprintf(out->name, sizeof out->name, "%s", s->v->name);
	out->test = *s->t;
	out->samples = s->n;
	out->dt = dt;
	out->duration_s = dur;
	out->seglen = welch_seglen_for(s->t->f_min, dt);
	out->segments = welch_segments(s->w);
	out->handwheel = s->has[C_HANDWHEEL];
	out->y_zmp_logged = s->has[C_YZMP];
	out->roll_accel_derived = !s->has[C_YZMP] && !s->has[C_ROLL_ACCEL];
	out->yaw_accel_derived = !s->has[C_YZMP] && !s->has[C_YAW_ACCEL];
	out->ay_kind = s->t->measured.ay_kind;
	out->has_cop = s->wc != NULL;
	fill_points(s, out);
	return 0;
}

int
measured_analyse(const char *path, const zmp_vehicle *v, const zmp_test *t,
                 const double *freq_hz, int nf, zmp_measured *out, zmp_err *err)
{
	mstate s;
	zmp_derived d;
	char msg[ZMP_ERR_MAX];
	int rc = -1;

	memset(out, 0, sizeof *out);
	memset(&s, 0, sizeof s);
	s.path = path;
	s.v = v;
	s.t = t;
	s.freq = freq_hz;
	s.nf = nf;
	if (nf < 1)
		return zmp_err_set(err, ZMP_EINPUT, "%s: no frequencies to estimate at", path);
	if (vehicle_derive(v, &d, err) != 0
	    || model_init(&s.model, model_find(zmp_model_words[t->model]), &d, t, err) != 0)
		return -1;
	zmp_body_from_derived(&s.body, &d);
	if (csvlog_open(path, cols, NCOL, CSVLOG_UNIFORM, &s.r, msg, sizeof msg) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s", msg);
	if (check_channels(&s, err) == 0 && stream(&s, err) == 0)
		rc = finish(&s, out, err);
	csvlog_close(s.r);
	welch_free(s.w);
	welch_free(s.wc);
	if (rc != 0)
		measured_free(out);
	return rc;
}

int
measured_copy(zmp_measured *dst, const zmp_measured *src)
{
	*dst = *src;
	dst->points = NULL;
	if (src->npoints > 0) {
		dst->points = malloc((size_t)src->npoints * sizeof *dst->points);
		if (dst->points == NULL) {
			memset(dst, 0, sizeof *dst);
			return -1;
		}
		memcpy(dst->points, src->points, (size_t)src->npoints * sizeof *dst->points);
	}
	return 0;
}

void
measured_free(zmp_measured *m)
{
	if (m == NULL)
		return;
	free(m->points);
	memset(m, 0, sizeof *m);
}
