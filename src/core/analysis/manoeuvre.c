/* manoeuvre.c - steer manoeuvres in the time domain (doc/physics.md §16).
 *
 * The steer of every manoeuvre is a list of segments, each a closed form
 * (a ramp or a piece of a sine) over a known or event-ended duration; the
 * simulation (manoeuvre_sim.c) integrates it.  This file turns the
 * [manoeuvre NAME] parameters into segments and delta_03g into amplitudes.
 */
#include "core/analysis/manoeuvre.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/manoeuvre_int.h"
#include "core/base/units.h"
#include "core/model/vehicle.h"

const double zmp_tipup_speeds_mph[ZMP_TIPUP_NRUNS] = { 35, 40, 45, 47.5, 50 };

int
manoeuvre_find(const char *name)
{
	int k;

	for (k = 0; k < ZMP_MAN_N; k++)
		if (strcmp(zmp_manoeuvre_words[k], name) == 0)
			return k;
	return -1;
}

void
manoeuvre_result_free(zmp_manoeuvre_result *r)
{
	int j;

	if (r == NULL)
		return;
	free(r->t);
	for (j = 0; j < ZMP_MH_NALL; j++)
		free(r->h[j]);
	r->t = NULL;
	memset(r->h, 0, sizeof r->h);
	r->n = 0;
}

void
manoeuvre_set_free(zmp_manoeuvre_set *s)
{
	if (s == NULL)
		return;
	manoeuvre_result_free(&s->m[0]);
	manoeuvre_result_free(&s->m[1]);
	free(s);
}

zmp_manoeuvre_set *
manoeuvre_set_copy(const zmp_manoeuvre_set *s)
{
	zmp_manoeuvre_set *d = malloc(sizeof *d);
	int i, j, bad = 0;

	if (d == NULL)
		return NULL;
	*d = *s;
	for (i = 0; i < 2; i++) {   /* none of S's arrays left in D, even on failure */
		d->m[i].t = NULL;
		memset(d->m[i].h, 0, sizeof d->m[i].h);
	}
	for (i = 0; i < 2; i++) {
		zmp_manoeuvre_result *r = &d->m[i];
		size_t nb = (size_t)r->n * sizeof(double);
		if (r->n == 0)
			continue;
		bad |= (r->t = malloc(nb)) == NULL;
		if (!bad)
			memcpy(r->t, s->m[i].t, nb);
		for (j = 0; j < ZMP_MH_NALL && !bad; j++) {
			bad |= (r->h[j] = malloc(nb)) == NULL;
			if (!bad)
				memcpy(r->h[j], s->m[i].h[j], nb);
		}
	}
	if (bad) {
		manoeuvre_set_free(d);
		return NULL;
	}
	return d;
}

/* A model of V under T at speed U, and the body eq. 3 needs. */
int
man_model(const zmp_vehicle *v, const zmp_test *t, double U, zmp_model *m, zmp_body *b,
          zmp_err *err)
{
	zmp_derived d;
	zmp_test tu = *t;

	if (vehicle_derive(v, &d, err) != 0)
		return -1;
	tu.speed = U;
	if (model_init(m, model_find(zmp_model_words[t->model == ZMP_MODEL_YAWROLL_MF]), &d,
	               &tu, err) != 0)
		return zmp_err_prefix(err, "%.4g mph", U / 0.44704);
	zmp_body_from_derived(b, &d);
	return 0;
}

/* The steady lateral gain of M's linearisation: A x = -B, then a_Gy of
 * that state (dx/dt = 0) per radian of steer. */
static int
steady_gain(const zmp_model *m, double *gain, zmp_err *err)
{
	double A[ZMP_MAX_STATE * ZMP_MAX_STATE], b[ZMP_MAX_STATE], xs[ZMP_MAX_STATE];
	double dx[ZMP_MAX_STATE], x[ZMP_MAX_STATE], ay0, d1 = 1e-3;
	gsl_matrix_view Av;
	gsl_vector_view bv, xv;
	gsl_permutation *p;
	zmp_kin kin;
	int i, n = m->n, sgn, st;

	for (i = 0; i < n * n; i++)   /* m->A's rows are ZMP_MAX_STATE long */
		A[i] = m->A[(i / n) * ZMP_MAX_STATE + i % n];
	for (i = 0; i < n; i++)
		b[i] = -m->B[i];
	Av = gsl_matrix_view_array(A, (size_t)n, (size_t)n);
	bv = gsl_vector_view_array(b, (size_t)n);
	xv = gsl_vector_view_array(xs, (size_t)n);
	p = gsl_permutation_alloc((size_t)n);
	if (p == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	st = gsl_linalg_LU_decomp(&Av.matrix, p, &sgn);
	if (st == 0)
		st = gsl_linalg_LU_solve(&Av.matrix, p, &bv.vector, &xv.vector);
	gsl_permutation_free(p);
	if (st != 0)
		return zmp_err_set(err, ZMP_ECOMPUTE, "sis: the model has no steady turn");
	/* the model's own a_Gy at the trim and D1 above it: exact for a
	 * linear model, whatever its kinematics' form */
	if (m->ops->rhs(m, m->x_trim, m->delta_trim, dx, &kin, err) != 0)
		return -1;
	ay0 = kin.a_Gy;
	for (i = 0; i < n; i++)
		x[i] = m->x_trim[i] + xs[i] * d1;
	if (m->ops->rhs(m, x, m->delta_trim + d1, dx, &kin, err) != 0)
		return -1;
	*gain = (kin.a_Gy - ay0) / d1;
	if (!(fabs(*gain) > 0) || !isfinite(*gain))
		return zmp_err_set(err, ZMP_ECOMPUTE, "sis: the steady lateral gain is %g", *gain);
	return 0;
}

int
manoeuvre_linear_delta(const zmp_vehicle *v, const zmp_test *t, double U, double a_y,
                       double *delta, zmp_err *err)
{
	zmp_model m;
	zmp_body b;
	double g;

	if (man_model(v, t, U, &m, &b, err) != 0 || steady_gain(&m, &g, err) != 0)
		return -1;
	*delta = a_y / fabs(g);
	return 0;
}

/* ---- the steer histories (doc/physics.md §16) ------------------------------- */

static void
seg_lin(man_plan *pl, double s0, double slope, double dur)
{
	man_seg *s = &pl->seg[pl->n++];

	memset(s, 0, sizeof *s);
	s->type = SEG_LIN;
	s->s0 = s0;
	s->slope = slope;
	s->dur = dur;
}

static void
seg_sine(man_plan *pl, double amp, double w, double phase, double dur)
{
	man_seg *s = &pl->seg[pl->n++];

	memset(s, 0, sizeof *s);
	s->type = SEG_SINE;
	s->amp = amp;
	s->w = w;
	s->phase = phase;
	s->dur = dur;
}

/* The segments of KIND with amplitude A (rad above the trim) and
 * road-wheel rates from MP's handwheel rates over RATIO. */
void
man_build_plan(zmp_manoeuvre_kind kind, const zmp_manoeuvres *mp, double ratio, double A,
               double steer_limit, man_plan *pl)
{
	double R, w;

	memset(pl, 0, sizeof *pl);
	pl->seg = pl->fixed;
	pl->seg_end = pl->fixed_end;
	switch (kind) {
	case ZMP_MAN_SIS:
		R = mp->sis.rate / ratio;
		/* to the steer limit or max_time, ended by |a_Gy| at the level */
		seg_lin(pl, 0, R, fmin(mp->sis.max_time, steer_limit / R));
		pl->seg[0].ev = EV_AY;
		pl->seg[0].level = mp->sis.lateral_acceleration;
		pl->seg[0].ends_run = 1;
		break;
	case ZMP_MAN_JTURN:
		R = mp->jturn.rate / ratio;
		seg_lin(pl, 0, R, A / R);
		seg_lin(pl, A, 0, mp->jturn.hold);
		break;
	case ZMP_MAN_FISHHOOK:
		R = mp->fishhook.rate / ratio;
		seg_lin(pl, 0, R, A / R);
		if (mp->fishhook.dwell_set) {
			seg_lin(pl, A, 0, mp->fishhook.dwell);
		} else {
			/* until the roll rate first falls to the threshold */
			seg_lin(pl, A, 0, mp->fishhook.max_dwell);
			pl->seg[1].ev = EV_ROLL_RATE;
			pl->seg[1].level = mp->fishhook.roll_rate;
		}
		pl->dwell_seg = 1;
		seg_lin(pl, A, -R, 2 * A / R);
		seg_lin(pl, -A, 0, mp->fishhook.hold);
		seg_lin(pl, -A, A / mp->fishhook.return_time, mp->fishhook.return_time);
		break;
	case ZMP_MAN_SINE_DWELL:
		/* left first: up to +A, down through 0 to -A (the second peak),
		 * the dwell there, then the last quarter period back to 0 */
		w = 2 * M_PI * mp->sine_dwell.frequency;
		seg_sine(pl, A, w, 0, 0.75 / mp->sine_dwell.frequency);
		seg_lin(pl, -A, 0, mp->sine_dwell.dwell);
		seg_sine(pl, A, w, 1.5 * M_PI, 0.25 / mp->sine_dwell.frequency);
		seg_lin(pl, 0, 0, mp->sine_dwell.after);
		break;
	case ZMP_MAN_STEP:
		R = mp->step.rate / ratio;
		seg_lin(pl, 0, R, A / R);
		seg_lin(pl, A, 0, mp->step.hold);
		break;
	default:
		break;
	}
}

double
man_seg_steer(const man_seg *s, double tau)
{
	if (s->type == SEG_SINE)
		return s->amp * sin(s->w * tau + s->phase);
	return s->s0 + s->slope * tau;
}

/* ---- delta_03g and the runs ------------------------------------------------ */

/* The scale factor of KIND on delta_03g; 0 for those that need none. */
static double
man_scale(zmp_manoeuvre_kind kind, const zmp_manoeuvres *mp)
{
	switch (kind) {
	case ZMP_MAN_JTURN: return mp->jturn.scale;
	case ZMP_MAN_FISHHOOK: return mp->fishhook.scale;
	case ZMP_MAN_SINE_DWELL: return mp->sine_dwell.scale;
	default: return 0;
	}
}

static void
refusal(char *buf, size_t len, const zmp_manoeuvres *mp, const zmp_test *t, double reached,
        double d_lin)
{
	if (d_lin > 0)
		snprintf(buf, len, "sis: %.4g g needs %.4g deg of road-wheel steer above the "
		         "trim at the linear steady gain, beyond steer_limit %.4g deg",
		         mp->sis.lateral_acceleration / ZMP_G, d_lin / ZMP_DEG,
		         t->steer_limit / ZMP_DEG);
	else
		snprintf(buf, len, "sis: |a_Gy| never reaches %.4g g below steer_limit %.4g deg "
		         "within max_time %.4g s (at most %.4g g)",
		         mp->sis.lateral_acceleration / ZMP_G, t->steer_limit / ZMP_DEG,
		         mp->sis.max_time, reached / ZMP_G);
}

/* sis: the run (OUT, with a history when KEEP) and delta_03g in it. */
static int
run_sis(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
        const zmp_manoeuvre_opts *o, int keep, zmp_manoeuvre_result *out, zmp_err *err)
{
	zmp_model m;
	zmp_body b;
	man_plan pl;
	double U = o && o->speed > 0 ? o->speed : mp->sis.speed, d_lin = 0;

	if (man_model(v, t, U, &m, &b, err) != 0)
		return -1;
	if (m.ops->linear && manoeuvre_linear_delta(v, t, U, mp->sis.lateral_acceleration,
	                                            &d_lin, err) != 0)
		return -1;
	man_build_plan(ZMP_MAN_SIS, mp, v->steering_ratio, 0, t->steer_limit, &pl);
	if (man_simulate(&m, &b, t, &pl, o, keep, out, err) != 0)
		return zmp_err_prefix(err, "sis");
	out->kind = ZMP_MAN_SIS;
	out->sis_delta_03g = pl.event_steer;
	out->delta_03g = m.ops->linear ? d_lin : pl.event_steer;
	if (m.ops->linear && d_lin > t->steer_limit)
		out->delta_03g = NAN;
	if (!(out->delta_03g > 0))
		refusal(out->refused, sizeof out->refused, mp, t, pl.max_ay, d_lin);
	out->amplitude = isnan(pl.event_steer) ? man_seg_steer(&pl.seg[0], out->end_s)
	                                       : pl.event_steer;
	return 0;
}

/* delta_03g for the manoeuvres that scale it: a linear model's from its
 * steady gain, else sis simulated (no history kept). */
static int
find_delta_03g(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
               const atomic_int *cancel, double *d03, char *why, size_t whylen, zmp_err *err)
{
	zmp_manoeuvre_result sis;
	zmp_manoeuvre_opts so = { 0, 0, cancel };
	int rc;

	memset(&sis, 0, sizeof sis);
	if (t->model == ZMP_MODEL_YAWROLL) {
		if (manoeuvre_linear_delta(v, t, mp->sis.speed, mp->sis.lateral_acceleration, d03,
		                           err) != 0)
			return -1;
		if (*d03 <= t->steer_limit)
			return 0;
		refusal(why, whylen, mp, t, 0, *d03);
		*d03 = NAN;
		return 0;
	}
	rc = run_sis(v, t, mp, &so, 0, &sis, err);
	*d03 = sis.delta_03g;
	snprintf(why, whylen, "%s", sis.refused);
	manoeuvre_result_free(&sis);
	return rc;
}

/* profile: the CSV's steer from the trim at [test] speed (or O's). */
static int
run_profile(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
            const zmp_manoeuvre_opts *o, zmp_manoeuvre_result *out, zmp_err *err)
{
	zmp_model m;
	zmp_body b;
	man_plan pl;
	double peak = 0;
	int rc;

	if (mp->profile.file[0] == '\0')
		return zmp_err_set(err, ZMP_EINPUT, "profile: no file: give [manoeuvre profile] "
		                   "file = PATH (a CSV of time and steer or handwheel)");
	if (man_model(v, t, o && o->speed > 0 ? o->speed : t->speed, &m, &b, err) != 0)
		return -1;
	if (man_profile_plan(mp->profile.file, v->steering_ratio, t->steer_limit, &pl, &peak,
	                     err) != 0)
		return -1;
	rc = man_simulate(&m, &b, t, &pl, o, 1, out, err);
	man_plan_free(&pl);
	if (rc != 0)
		return zmp_err_prefix(err, "profile");
	out->kind = ZMP_MAN_PROFILE;
	out->delta_03g = NAN;
	out->amplitude = peak;
	return 0;
}

int
manoeuvre_run(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
              zmp_manoeuvre_kind kind, const zmp_manoeuvre_opts *o,
              zmp_manoeuvre_result *out, zmp_err *err)
{
	zmp_model m;
	zmp_body b;
	man_plan pl;
	double scale = man_scale(kind, mp), d03 = NAN, A, U;
	const atomic_int *cancel = o ? o->cancel : NULL;

	memset(out, 0, sizeof *out);
	out->kind = kind;
	if (kind == ZMP_MAN_SIS)
		return run_sis(v, t, mp, o, 1, out, err);
	if (kind == ZMP_MAN_PROFILE)
		return run_profile(v, t, mp, o, out, err);
	if (kind < 0 || kind >= ZMP_MAN_N)
		return zmp_err_set(err, ZMP_EINPUT, "internal: manoeuvre %d", (int)kind);
	if (scale > 0) {
		if (find_delta_03g(v, t, mp, cancel, &d03, out->refused, sizeof out->refused,
		                   err) != 0)
			return zmp_err_prefix(err, "%s", zmp_manoeuvre_words[kind]);
		if (!(d03 > 0))
			return zmp_err_set(err, ZMP_ECOMPUTE, "%s: refused: %s",
			                   zmp_manoeuvre_words[kind], out->refused);
		A = scale * d03;
	} else {
		A = mp->step.amplitude_set ? mp->step.amplitude : t->steer_amplitude;
	}
	U = o && o->speed > 0 ? o->speed : t->speed;
	if (kind == ZMP_MAN_SINE_DWELL && !(o && o->speed > 0))
		U = mp->sine_dwell.speed;   /* FMVSS 126's entry speed, its own key */
	if (man_model(v, t, U, &m, &b, err) != 0)
		return -1;
	man_build_plan(kind, mp, v->steering_ratio, A, t->steer_limit, &pl);
	if (man_simulate(&m, &b, t, &pl, o, 1, out, err) != 0)
		return zmp_err_prefix(err, "%s", zmp_manoeuvre_words[kind]);
	out->kind = kind;
	out->delta_03g = d03;
	out->amplitude = A;
	out->fmvss126_a_deg = NAN;
	if (kind == ZMP_MAN_STEP)
		man_iso7401(out, A, mp->step.rate / v->steering_ratio, v->steering_ratio,
		            &out->iso7401);
	if (kind == ZMP_MAN_SINE_DWELL) {
		double gvwr, lim = man_fmvss126_limit(v, m.d.m, &gvwr);
		out->fmvss126_a_deg = d03 * v->steering_ratio / ZMP_DEG;
		if (man_fmvss126_run(out, mp, v->steering_ratio, A, out->fmvss126_a_deg, lim,
		                     m.d.ms / m.d.m * m.d.hs, &out->fmvss126) != 0) {
			manoeuvre_result_free(out);
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		}
	}
	return 0;
}

double
man_fmvss126_limit(const zmp_vehicle *v, double m, double *gvwr)
{
	*gvwr = v->gvwr > 0 ? v->gvwr : m;
	return *gvwr <= ZMP_FMVSS126_GVWR_SPLIT ? ZMP_FMVSS126_LIMIT_LIGHT
	                                        : ZMP_FMVSS126_LIMIT_HEAVY;
}

int
manoeuvre_fmvss126(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
                   const atomic_int *cancel, zmp_fmvss126 *out, zmp_manoeuvre_result *last,
                   zmp_err *err)
{
	char why[512] = "";
	double d03, amp[ZMP_FMVSS126_MAX_RUNS];
	int i, n;

	memset(out, 0, sizeof *out);
	if (last != NULL)
		memset(last, 0, sizeof *last);
	if (find_delta_03g(v, t, mp, cancel, &d03, why, sizeof why, err) != 0)
		return zmp_err_prefix(err, "--fmvss126");
	if (!(d03 > 0))
		return zmp_err_set(err, ZMP_ECOMPUTE, "--fmvss126: sine-dwell refused: %s", why);
	out->a_deg = d03 * v->steering_ratio / ZMP_DEG;
	n = standards_fmvss126_amplitudes(out->a_deg, amp, ZMP_FMVSS126_MAX_RUNS);
	out->pass_stability = out->pass_responsiveness = 1;
	for (i = 0; i < n; i++) {
		zmp_manoeuvre_result r;
		zmp_manoeuvre_opts o = { 0, 0, cancel };
		zmp_model m;
		zmp_body b;
		man_plan pl;
		double A = amp[i] * ZMP_DEG / v->steering_ratio;
		zmp_fmvss126_run *run = &out->runs[i];
		int rc;

		memset(&r, 0, sizeof r);
		if (man_model(v, t, mp->sine_dwell.speed, &m, &b, err) != 0)
			return zmp_err_prefix(err, "--fmvss126");
		out->limit_m = man_fmvss126_limit(v, m.d.m, &out->gvwr_kg);
		man_build_plan(ZMP_MAN_SINE_DWELL, mp, v->steering_ratio, A, t->steer_limit, &pl);
		if (man_simulate(&m, &b, t, &pl, &o, 1, &r, err) != 0)
			return zmp_err_prefix(err, "--fmvss126: sine-dwell at %.4g deg handwheel", amp[i]);
		rc = man_fmvss126_run(&r, mp, v->steering_ratio, A, out->a_deg, out->limit_m,
		                      m.d.ms / m.d.m * m.d.hs, run);
		if (rc == 0 && last != NULL && i == n - 1) {
			r.kind = ZMP_MAN_SINE_DWELL;
			r.delta_03g = d03;
			r.amplitude = A;
			r.fmvss126 = *run;
			r.fmvss126_a_deg = out->a_deg;
			*last = r;   /* the arrays go with it */
		} else {
			manoeuvre_result_free(&r);
		}
		if (rc != 0)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		out->nruns = i + 1;
		out->pass_stability &= run->pass_stability;
		if (run->judged_responsiveness) {
			out->judged++;
			out->pass_responsiveness &= run->pass_responsiveness;
		}
	}
	if (out->judged == 0)
		out->pass_responsiveness = 0;
	out->pass = out->pass_stability && out->pass_responsiveness;
	return 0;
}

int
manoeuvre_tipup(const zmp_vehicle *v, const zmp_test *t, const zmp_manoeuvres *mp,
                const atomic_int *cancel, zmp_tipup_result *out, zmp_err *err)
{
	char why[512] = "";
	double d03;
	int i;

	memset(out, 0, sizeof *out);
	out->lowest = -1;
	if (find_delta_03g(v, t, mp, cancel, &d03, why, sizeof why, err) != 0)
		return zmp_err_prefix(err, "--tip-up");
	if (!(d03 > 0))
		return zmp_err_set(err, ZMP_ECOMPUTE, "--tip-up: fishhook refused: %s", why);
	out->delta_03g = d03;
	out->linear_tyres = t->model == ZMP_MODEL_YAWROLL;
	for (i = 0; i < ZMP_TIPUP_NRUNS; i++) {
		zmp_manoeuvre_result r;
		zmp_model m;
		zmp_body b;
		man_plan pl;
		zmp_manoeuvre_opts o = { 0, zmp_tipup_speeds_mph[i] * 0.44704, cancel };

		memset(&r, 0, sizeof r);
		if (man_model(v, t, o.speed, &m, &b, err) != 0)
			return zmp_err_prefix(err, "--tip-up");
		man_build_plan(ZMP_MAN_FISHHOOK, mp, v->steering_ratio, mp->fishhook.scale * d03,
		               t->steer_limit, &pl);
		if (man_simulate(&m, &b, t, &pl, &o, 0, &r, err) != 0)
			return zmp_err_prefix(err, "--tip-up: fishhook at %g mph",
			                      zmp_tipup_speeds_mph[i]);
		out->runs[i].speed_mph = zmp_tipup_speeds_mph[i];
		out->runs[i].lift = r.lift;
		out->runs[i].min_zmp_margin = r.min_zmp_margin;
		if (out->lowest < 0 && r.lift.by != ZMP_LIFT_NONE)
			out->lowest = i;
		manoeuvre_result_free(&r);
	}
	return 0;
}
