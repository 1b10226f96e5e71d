/* sweep_probe.c - single runs of a sweep's vehicle at one frequency,
 * outside the sweep's queue: the time traces (sweep_trace) and the lift
 * probes the critical steer is made of (sweep_probe, analysis.c).  They
 * simulate exactly what a sweep point does (sweep_fra_setup). */
#include "core/analysis/sweep.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/sweep_int.h"

zmp_fra_ws *
sweep_probe_ws(const zmp_sweep *s)
{
	return fra_ws_new_outputs(s->model.n, NCORR);
}

const zmp_test *
sweep_test(const zmp_sweep *s)
{
	return &s->res.test;
}

int
sweep_probe(zmp_sweep *s, zmp_fra_ws *ws, int i, double amp, unsigned ask,
            const atomic_int *cancel, zmp_probe *out, zmp_err *err)
{
	struct eval_ctx ec;
	zmp_fra_system sys;
	zmp_fra_opts o;
	zmp_fra_result fr;
	double xs[ZMP_MAX_STATE], k = amp / s->res.test.steer_amplitude, f;
	int j, g = 0;

	if (i < 0 || i >= s->res.npoints || !(amp > 0))
		return zmp_err_set(err, ZMP_EINPUT, "internal: probe out of range");
	f = s->res.points[i].freq_hz;
	/* the response amplitudes scale with the input's: the scales a sweep
	 * at AMP has (sweep_preview) */
	for (j = 0; j < s->model.n; j++)
		xs[j] = s->xscale[i][j] * k;
	sweep_fra_setup(s, &ec, f, xs, s->yscale[i] * k, s->copscale[i] * k, &sys, &o);
	sys.u_amp = amp;
	o.cancel = cancel;
	/* one mask per criterion asked: the run ends when each has lifted;
	 * one criterion alone ends it at its first crossing (stop_watch) */
	if (ask & ZMP_PROBE_ZMP)
		o.stop_all[g++] = 1u << W_ZMP_LEFT | 1u << W_ZMP_RIGHT;
	if (ask & ZMP_PROBE_LOAD) {
		for (j = 0; j < ZMP_NWHEELS; j++)
			o.stop_all[g] |= 1u << (W_WHEEL + j);
		g++;
	}
	if (g == 1) {
		o.stop_watch |= o.stop_all[0];
		o.stop_all[0] = 0;
	}
	if (sweep_run_extended(s, ws, &sys, f, &o, NULL, NULL, &fr, err) != 0)
		return zmp_err_prefix(err, "f = %.6g Hz, %.4g deg", f, amp * 180 / M_PI);
	out->t_zmp = out->t_load = -1;
	for (j = 0; j < W_SPIN; j++) {
		double *t = j < W_WHEEL ? &out->t_zmp : &out->t_load;
		if (fr.watch_t[j] >= 0 && (*t < 0 || fr.watch_t[j] < *t))
			*t = fr.watch_t[j];
	}
	out->t_spin = fr.watch_t[W_SPIN];
	return 0;
}

void
sweep_set_critical(zmp_sweep *s, int i, const zmp_critical *c)
{
	pthread_mutex_lock(&s->lock);
	if (i >= 0 && i < s->res.npoints) {
		zmp_point *p = &s->res.points[i];
		p->crit_zmp_deg = c->hi[0];
		p->crit_load_deg = c->hi[1];
		p->crit_zmp_lo_deg = isnan(c->hi[0]) ? NAN : c->lo[0];
		p->crit_load_lo_deg = isnan(c->hi[1]) ? NAN : c->lo[1];
		p->crit_spin_deg = c->spin;
		p->crit_zmp_spin_deg = isnan(c->hi[0]) ? c->spin : NAN;
		p->crit_load_spin_deg = isnan(c->hi[1]) ? c->spin : NAN;
		s->res.has_critical = 1;
	}
	pthread_mutex_unlock(&s->lock);
}

/* Collects (t, x, u) samples for sweep_trace; y and the kinematics are
 * computed afterwards from the model, the same way the sweep does. */
struct trace_buf {
	const zmp_sweep *s;
	zmp_trace *tr;
	int cap;
	int failed;
	zmp_err err;
};

static void
trace_sample(void *ctx, double t, const double *x, double u)
{
	struct trace_buf *b = ctx;
	zmp_trace *tr = b->tr;
	double dx[ZMP_MAX_STATE], y;
	zmp_kin kin;

	if (b->failed)
		return;
	if (tr->n >= TRACE_MAX_SAMPLES) {   /* a settle extension ran long */
		b->failed = 1;
		zmp_err_set(&b->err, ZMP_EINPUT, "trace: more than %ld samples (the response "
		            "settles late): use fewer samples a period", TRACE_MAX_SAMPLES);
		return;
	}
	if (tr->n == b->cap) {
		int cap = b->cap ? 2 * b->cap : 1024;
		double **arr[] = { &tr->t, &tr->steer, &tr->y_zmp, &tr->roll, &tr->a_y };
		size_t i;
		for (i = 0; i < sizeof arr / sizeof arr[0]; i++) {
			double *p = realloc(*arr[i], cap * sizeof(double));
			if (p == NULL) {
				b->failed = 1;
				zmp_err_set(&b->err, ZMP_ESYSTEM, "out of memory");
				return;
			}
			*arr[i] = p;
		}
		b->cap = cap;
	}
	if (b->s->model.ops->rhs(&b->s->model, x, u, dx, &kin, &b->err) != 0 ||
	    zmp_eq3_checked(&b->s->body, &kin, &y, &b->err) != 0) {
		b->failed = 1;
		return;
	}
	tr->t[tr->n] = t;
	tr->steer[tr->n] = u;
	tr->y_zmp[tr->n] = y;
	tr->roll[tr->n] = x[b->s->model.phi_index];
	tr->a_y[tr->n] = kin.a_Gy;
	tr->n++;
}

/* A rerun with a longer settle time records its samples afresh. */
static void
trace_restart(void *ctx)
{
	struct trace_buf *b = ctx;

	b->tr->n = 0;
}

int
sweep_trace(zmp_sweep *s, double f, int samples_per_period, zmp_trace *out,
            zmp_err *err)
{
	const zmp_test *t = &s->res.test;
	struct eval_ctx ec;
	struct trace_buf b;
	zmp_fra_system sys;
	zmp_fra_opts o;
	zmp_fra_result fr;
	zmp_fra_ws *ws;
	double xs[ZMP_MAX_STATE], ys, w = 2 * M_PI * f, nsamples;
	double complex X[ZMP_MAX_STATE], Y, C;
	int j, rc;

	memset(out, 0, sizeof *out);
	if (!(f > 0) || !(f <= 1000))
		return zmp_err_set(err, ZMP_EINPUT, "trace: frequency %g Hz is not in (0, 1000] Hz", f);
	if (samples_per_period < 8 || samples_per_period > 1024)
		return zmp_err_set(err, ZMP_EINPUT, "trace: %d samples a period is not in 8..1024",
		                   samples_per_period);
	/* Every sample is kept, and one point's work must stay in the budget
	 * a sweep has (the frequency need not be on the grid). */
	nsamples = (fra_settle_start(f, t->settle, s->settle_time) + t->cycles / f)
	           * f * samples_per_period;
	if (nsamples > TRACE_MAX_SAMPLES)
		return zmp_err_set(err, ZMP_EINPUT, "f = %.6g Hz: trace: %.3g samples "
		                   "(limit %ld): use fewer samples a period", f, nsamples,
		                   TRACE_MAX_SAMPLES);
	if (s->exact == NULL && sweep_point_work(s, f, NULL) > SWEEP_STEP_BUDGET)
		return zmp_err_set(err, ZMP_EINPUT, "f = %.6g Hz: trace: too much work "
		                   "(about %.3g integrator steps, limit %g)", f,
		                   sweep_point_work(s, f, NULL), SWEEP_STEP_BUDGET);
	/* scales from the analytic response at F, as for a sweep point */
	if (sweep_analytic(s, w, X, &Y, &C) != 0)
		return zmp_err_set(err, ZMP_ECOMPUTE, "f = %.6g Hz: the analytic response is singular or not finite", f);
	for (j = 0; j < s->model.n; j++)
		xs[j] = fmax(cabs(X[j]) * t->steer_amplitude, 1e-12);
	ys = fmax(cabs(Y) * t->steer_amplitude, 1e-12);
	ws = fra_ws_new_outputs(s->model.n, NCORR);
	if (ws == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");

	sweep_fra_setup(s, &ec, f, xs, ys, fmax(cabs(C) * t->steer_amplitude, 1e-12), &sys, &o);
	o.sample_dt = 1.0 / (f * samples_per_period);
	o.max_steps += (long)nsamples;   /* every sample ends a step */
	o.sample = trace_sample;
	memset(&b, 0, sizeof b);
	b.s = s;
	b.tr = out;
	o.sample_ctx = &b;

	/* the sweep's own run: the same window and settle extension */
	rc = sweep_run_extended(s, ws, &sys, f, &o, trace_restart, &b, &fr, err);
	fra_ws_free(ws);
	if (rc == 0 && b.failed) {
		if (err)
			*err = b.err;
		rc = -1;
	}
	if (rc != 0) {
		results_trace_free(out);
		return zmp_err_prefix(err, "f = %.6g Hz", f);
	}
	out->freq_hz = f;
	out->half_track = s->res.derived.T / 2;
	out->t_start = fr.t_start;
	out->t_end = fr.t_end;
	return 0;
}
