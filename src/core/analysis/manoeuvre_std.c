/* manoeuvre_std.c - the standards' numbers of a manoeuvre's history
 * (doc/physics.md §19.3, §18.4): ISO 7401's step-steer metrics and FMVSS
 * 126's sine-with-dwell checks, from the 100 Hz samples the simulation
 * keeps (they are the integrator's own states, §16.2).  Quadratures and
 * interpolations here are cubic (fourth order in the sample interval),
 * so at 100 Hz they are well inside the standards' resolution. */
#include "core/analysis/manoeuvre_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/units.h"
#include "core/base/vertex.h"

/* Y (N samples at times T) at time X by the cubic through the four
 * samples around it (fewer at the ends); NAN outside [T[0], T[N-1]]. */
static double
interp(const double *t, const double *y, int n, double x)
{
	int lo = 0, hi = n - 1, i, j, i0;
	double s = 0;

	if (n < 2 || !(x >= t[0]) || !(x <= t[n - 1]))
		return NAN;
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;
		if (t[mid] <= x)
			lo = mid;
		else
			hi = mid;
	}
	if (n < 4)
		return y[lo] + (y[hi] - y[lo]) * (x - t[lo]) / (t[hi] - t[lo]);
	i0 = lo - 1 < 0 ? 0 : lo - 1 > n - 4 ? n - 4 : lo - 1;
	for (i = i0; i < i0 + 4; i++) {
		double l = 1;
		for (j = i0; j < i0 + 4; j++)
			if (j != i)
				l *= (x - t[j]) / (t[i] - t[j]);
		s += l * y[i];
	}
	return s;
}

/* The running integral C of Y over T (C[0] = 0): each interval by the
 * cubic through its four neighbours where the grid is uniform around
 * it, else the trapezoid. */
static void
cumulative(const double *t, const double *y, int n, double *c)
{
	int i;

	if (n > 0)
		c[0] = 0;
	for (i = 0; i + 1 < n; i++) {
		double h = t[i + 1] - t[i], q;
		int uni = i >= 1 && i + 2 < n && fabs(t[i] - t[i - 1] - h) < 1e-9 * h &&
		          fabs(t[i + 2] - t[i + 1] - h) < 1e-9 * h;
		if (uni)
			q = h / 24 * (-y[i - 1] + 13 * y[i] + 13 * y[i + 1] - y[i + 2]);
		else
			q = h / 2 * (y[i] + y[i + 1]);
		c[i + 1] = c[i] + q;
	}
}

/* ---- ISO 7401 ------------------------------------------------------------- */

static const int iso_channel[ZMP_ISO_N] = { ZMP_MH_YAW_RATE, ZMP_MH_AY, ZMP_MH_ROLL };

static void
iso_channel_metrics(const zmp_manoeuvre_result *r, int c, const zmp_iso7401 *o,
                    zmp_iso_channel *ch)
{
	const double *y = r->h[iso_channel[c]], *t = r->t;
	double y0 = y[0], sum = 0, span = 0, s, thr;
	int i, n = r->n;

	for (i = 1; i < n; i++)   /* the trapezoid over the window's samples */
		if (t[i - 1] >= o->steady_from_s - 1e-9) {
			sum += 0.5 * (t[i] - t[i - 1]) * (y[i] + y[i - 1] - 2 * y0);
			span += t[i] - t[i - 1];
		}
	ch->steady = span > 0 ? sum / span : NAN;
	ch->gain = ch->steady / o->steer;
	ch->gain_hw = ch->steady / o->steer_hw;
	ch->response_time_s = ch->peak_response_time_s = NAN;
	ch->overshoot = 0;
	if (!(fabs(ch->steady) > 0))
		return;
	s = ch->steady > 0 ? 1 : -1;
	thr = 0.9 * fabs(ch->steady);
	for (i = 1; i < n; i++)
		if (s * (y[i] - y0) >= thr && s * (y[i - 1] - y0) < thr) {
			double u = (thr - s * (y[i - 1] - y0)) / (s * (y[i] - y[i - 1]));
			ch->response_time_s = t[i - 1] + u * (t[i] - t[i - 1]) - o->t50_s;
			break;
		}
	/* the first local maximum past the steady value: the peak */
	for (i = 1; i + 1 < n; i++) {
		double yy[3] = { s * (y[i - 1] - y0), s * (y[i] - y0), s * (y[i + 1] - y0) };
		double tv, yv;
		if (!(yy[1] >= yy[0] && yy[1] > yy[2]) || !(yy[1] > fabs(ch->steady)))
			continue;
		if (!zmp_vertex3(&t[i - 1], yy, &tv, &yv)) {
			tv = t[i];
			yv = yy[1];
		}
		ch->peak_response_time_s = tv - o->t50_s;
		ch->overshoot = yv / fabs(ch->steady) - 1;
		break;
	}
}

void
man_iso7401(const zmp_manoeuvre_result *r, double A, double rate, double ratio,
            zmp_iso7401 *o)
{
	int c;

	memset(o, 0, sizeof *o);
	o->steer = A;
	o->steer_hw = A * ratio;
	o->ramp_end_s = A / rate;
	o->t50_s = 0.5 * A / rate;
	o->steady_to_s = r->end_s;
	o->steady_from_s = r->end_s - 0.5;
	/* the window must lie in the hold, and the run not have spun */
	o->valid = r->n >= 4 && A > 0 && o->steady_from_s >= o->ramp_end_s && r->spin_s < 0;
	for (c = 0; c < ZMP_ISO_N; c++) {
		zmp_iso_channel *ch = &o->ch[c];
		if (o->valid) {
			iso_channel_metrics(r, c, o, ch);
		} else {
			ch->steady = ch->gain = ch->gain_hw = ch->response_time_s = NAN;
			ch->peak_response_time_s = ch->overshoot = NAN;
		}
	}
}

/* ---- FMVSS 126 ------------------------------------------------------------ */

/* The CG's lateral displacement from its initial path at TX: heading psi =
 * the integral of r, the CG's velocity in the yawing frame (U, v - (m_s/m)
 * h_s p) turned through psi and integrated, the distance normal to the
 * initial velocity (doc/physics.md §19.4). */
static double
displacement(const zmp_manoeuvre_result *r, double U, double c, double tx, double *work,
             int cap)
{
	double *psi = work, *vx = work + cap, *vy = work + 2 * cap, *X = work + 3 * cap;
	double *Y = work + 4 * cap, th0, x, y;
	int i, n = r->n;

	cumulative(r->t, r->h[ZMP_MH_YAW_RATE], n, psi);
	for (i = 0; i < n; i++) {
		double vg = r->h[ZMP_MH_V][i] - c * r->h[ZMP_MH_ROLL_RATE][i];
		vx[i] = U * cos(psi[i]) - vg * sin(psi[i]);
		vy[i] = U * sin(psi[i]) + vg * cos(psi[i]);
	}
	cumulative(r->t, vx, n, X);
	cumulative(r->t, vy, n, Y);
	th0 = atan2(vy[0], vx[0]);
	x = interp(r->t, X, n, tx);
	y = interp(r->t, Y, n, tx);
	return -sin(th0) * x + cos(th0) * y;
}

int
man_fmvss126_run(const zmp_manoeuvre_result *r, const zmp_manoeuvres *mp, double ratio,
                 double A, double a_deg, double limit_m, double c, zmp_fmvss126_run *o)
{
	double f = mp->sine_dwell.frequency, w = 2 * M_PI * f, H = A * ratio / ZMP_DEG;
	double t_sign = 0.5 / f, *work;
	const double *t = r->t, *yr = r->h[ZMP_MH_YAW_RATE];
	int i, n = r->n;

	memset(o, 0, sizeof *o);
	o->handwheel_amplitude_deg = H;
	/* BOS: the handwheel first at 5 deg; COS: back at zero after the dwell */
	o->t_bos_s = H > 5 ? asin(5 / H) / w : 0;
	o->t_cos_s = 1 / f + mp->sine_dwell.dwell;
	o->peak_yaw_rate_deg_s = o->yaw_rate_ratio_1s = o->yaw_rate_ratio_1_75s = NAN;
	o->lateral_displacement_m = NAN;
	if (n < 4)
		return 0;
	/* the first local peak of the second lobe (negative: left first) */
	for (i = 1; i + 1 < n; i++) {
		double yy[3] = { -yr[i - 1], -yr[i], -yr[i + 1] }, tv, yv;
		if (t[i] <= t_sign || !(yy[1] > 0 && yy[1] >= yy[0] && yy[1] > yy[2]))
			continue;
		if (!zmp_vertex3(&t[i - 1], yy, &tv, &yv))
			yv = yy[1];
		o->peak_yaw_rate_deg_s = -yv / ZMP_DEG;
		break;
	}
	if (isfinite(o->peak_yaw_rate_deg_s)) {
		o->yaw_rate_ratio_1s = interp(t, yr, n, o->t_cos_s + 1.0) / ZMP_DEG /
		                       o->peak_yaw_rate_deg_s;
		o->yaw_rate_ratio_1_75s = interp(t, yr, n, o->t_cos_s + 1.75) / ZMP_DEG /
		                          o->peak_yaw_rate_deg_s;
	}
	work = malloc(5 * (size_t)n * sizeof *work);
	if (work == NULL)
		return -1;
	o->lateral_displacement_m = displacement(r, r->speed, c, o->t_bos_s + 1.07, work, n);
	free(work);
	o->valid = 1;
	o->pass_stability = o->yaw_rate_ratio_1s <= 0.35 && o->yaw_rate_ratio_1_75s <= 0.20;
	o->judged_responsiveness = a_deg > 0 && H >= 5 * a_deg * (1 - 1e-12);
	o->pass_responsiveness = o->lateral_displacement_m >= limit_m;
	o->pass = o->pass_stability && (!o->judged_responsiveness || o->pass_responsiveness);
	return 0;
}
