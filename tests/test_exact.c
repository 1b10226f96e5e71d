/* Exact propagation for linear models (doc/physics.md §7), checked against
 * closed forms worked by hand, an independent adaptive quadrature, GSL's
 * own integrator at a tight tolerance, and the sweep's integrator path. */
#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/response/exact.h"
#include "core/response/fra.h"
#include "core/analysis/sweep.h"

/* 1. The scalar system dz/dt = -a z + b u0 sin(w t), z(0) = 0, by hand:
 *    z(t) = b u0 / (a^2 + w^2) (a sin wt - w cos wt + w e^{-a t}). */
static void
test_scalar(void)
{
	double a = 0.7, b = 2.5, w = 3.1, u0 = 0.2, F = -a, G = b;
	zmp_exact *e = exact_new(1, &F, &G, NULL);
	zmp_exact_pt pt;
	double ts[] = { 0, 0.013, 0.5, 1.7, 4.2, 19.0 };
	size_t i;

	CHECK(e != NULL);
	if (e == NULL)
		return;
	CHECK(exact_point(e, w, u0, &pt, NULL) == 0);
	for (i = 0; i < sizeof ts / sizeof ts[0]; i++) {
		double t = ts[i], z, want;
		want = b * u0 / (a * a + w * w) * (a * sin(w * t) - w * cos(w * t) + w * exp(-a * t));
		exact_state(e, &pt, t, sin(w * t), cos(w * t), &z);
		CHECK_NEAR(z, want, 1e-13, 1e-16);
		CHECK_NEAR(exact_state_one(e, &pt, t, 0), want, 1e-13, 1e-16);
	}
	exact_free(e);
}

/* 2. A damped oscillator (complex pair) against GSL's rk8pd at 1e-13. */
struct lin { const double *F, *G; double w, u0; int n; };

static int
lin_rhs(double t, const double y[], double dy[], void *p)
{
	const struct lin *l = p;
	int i, j;

	for (i = 0; i < l->n; i++) {
		dy[i] = l->G[i] * l->u0 * sin(l->w * t);
		for (j = 0; j < l->n; j++)
			dy[i] += l->F[i * l->n + j] * y[j];
	}
	return GSL_SUCCESS;
}

static void
test_against_integrator(int n, const double *F, const double *G, double w)
{
	struct lin l = { F, G, w, 0.3, n };
	gsl_odeiv2_system sys = { lin_rhs, NULL, (size_t)n, &l };
	gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd,
	                                                     1e-3, 1e-14, 1e-14);
	zmp_exact *e = exact_new(n, F, G, NULL);
	zmp_exact_pt pt;
	double y[ZMP_EXACT_MAX_STATE] = { 0 }, z[ZMP_EXACT_MAX_STATE], t = 0, amp = 0;
	int k, i;

	CHECK(e != NULL && d != NULL);
	if (e == NULL || d == NULL)
		return;
	CHECK(exact_point(e, w, l.u0, &pt, NULL) == 0);
	for (i = 0; i < n; i++)
		amp = fmax(amp, hypot(pt.xr[i], pt.xi[i]));
	for (k = 1; k <= 40; k++) {
		double t1 = 0.37 * k;
		CHECK(gsl_odeiv2_driver_apply(d, &t, t1, y) == GSL_SUCCESS);
		exact_state(e, &pt, t1, sin(w * t1), cos(w * t1), z);
		for (i = 0; i < n; i++)
			CHECK_NEAR(z[i], y[i], 0, 1e-11 * amp);
	}
	gsl_odeiv2_driver_free(d);
	exact_free(e);
}

/* 3. A defective matrix has no eigenbasis: refused, with the reason. */
static void
test_defective(void)
{
	double F[4] = { -1, 1, 0, -1 }, G[2] = { 0, 1 };
	zmp_err err;

	zmp_err_clear(&err);
	CHECK(exact_new(2, F, G, &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "defective");
}

/* 4. The exact FRA on y = |x0 + c| (a kink where x0 = -c): R and I against
 * GSL's adaptive QAGS over the same exact state, and the closed form peak. */
struct osc { double wn, zeta, c; const zmp_exact *e; const zmp_exact_pt *pt; double w; int sinus; };

static int
osc_eval(void *ctx, double t, const double *x, double u, double *dxdt, double *y,
         zmp_err *err)
{
	struct osc *o = ctx;

	(void)t;
	(void)err;
	dxdt[0] = x[1];
	dxdt[1] = o->wn * o->wn * (u - x[0]) - 2 * o->zeta * o->wn * x[1];
	if (y) {
		y[0] = fabs(x[0] + o->c);
		y[1] = x[1];      /* a smooth second output: its peak too */
	}
	return 0;
}

static double
osc_integrand(double t, void *p)
{
	struct osc *o = p;
	double z = exact_state_one(o->e, o->pt, t, 0);

	return fabs(z + o->c) * (o->sinus ? sin(o->w * t) : cos(o->w * t));
}

/* SETTLE periods before the window, or the settle rule's (0): a window
 * with the transient still in it (the pieces cut at the kinks themselves)
 * and one settled (the kinks on their grid, fra_exact.c's grid_window). */
static void
kink_quadrature(int settle, double settle_time)
{
	struct osc o = { 2 * M_PI * 1.2, 0.3, 0.004, NULL, NULL, 0, 0 };
	double F[4] = { 0, 1, -o.wn * o.wn, -2 * o.zeta * o.wn }, G[2] = { 0, o.wn * o.wn };
	double x0[2] = { 0, 0 }, sc[2] = { 1, 1 }, f = 0.8, ua = 0.01;
	zmp_exact *e = exact_new(2, F, G, NULL);
	zmp_fra_ws *ws = fra_ws_new(2);
	zmp_exact_pt pt;
	zmp_fra_system s;
	zmp_fra_opts op;
	zmp_fra_result r;
	gsl_integration_workspace *iw = gsl_integration_workspace_alloc(2000);
	gsl_function gf = { osc_integrand, &o };
	double R, Ii, abserr, TN, G0, tmax;
	int k;

	CHECK(e && ws && iw);
	if (!e || !ws || !iw)
		return;
	memset(&s, 0, sizeof s);
	s.n = 2;
	s.x0 = x0;
	s.scale = sc;
	s.y_scale = 1;
	s.u_amp = ua;
	s.eval = osc_eval;
	s.ctx = &o;
	s.has_kink = 1;
	s.kink_state = 0;
	s.kink_level = -o.c;
	s.ncorr = 2;
	s.y_scale_more[1] = ua * o.wn;
	memset(&op, 0, sizeof op);
	op.tolerance = 1e-10;
	op.settle = settle;
	op.cycles = 3;
	op.settle_time = settle_time;
	CHECK(fra_run_exact(ws, e, &s, f, &op, &r, NULL) == 0);
	CHECK(r.steps == 0 && r.evals > 0);

	CHECK(exact_point(e, 2 * M_PI * f, ua, &pt, NULL) == 0);
	o.e = e;
	o.pt = &pt;
	o.w = 2 * M_PI * f;
	TN = op.cycles / f;
	o.sinus = 1;
	CHECK(gsl_integration_qags(&gf, r.t_start, r.t_end, 0, 1e-13, 2000, iw, &R, &abserr) == 0);
	o.sinus = 0;
	CHECK(gsl_integration_qags(&gf, r.t_start, r.t_end, 0, 1e-13, 2000, iw, &Ii, &abserr) == 0);
	G0 = hypot(R, Ii) * 2 / (ua * TN);
	CHECK_NEAR(r.re, 2 / (ua * TN) * R, 0, 1e-12 * G0);
	CHECK_NEAR(r.im, 2 / (ua * TN) * Ii, 0, 1e-12 * G0);
	/* the peak: a dense scan of the same state, refined by golden section */
	tmax = 0;
	{
		double vmax = 0;
		for (k = 0; k <= 200000; k++) {
			double t = r.t_start + (r.t_end - r.t_start) * k / 200000.0;
			double v = fabs(exact_state_one(e, &pt, t, 0) + o.c);
			double v1 = fabs(exact_state_one(e, &pt, t, 1));
			if (v > tmax)
				tmax = v;
			if (v1 > vmax)
				vmax = v1;
		}
		CHECK(r.peak >= tmax * (1 - 1e-12));
		CHECK_NEAR(r.peak, tmax, 1e-8, 0);  /* the scan's own resolution */
		CHECK(r.ypeak[1] >= vmax * (1 - 1e-12));
		CHECK_NEAR(r.ypeak[1], vmax, 1e-8 * vmax / tmax, 0);
	}
	printf("kink quadrature, settle %d: %ld evaluations\n", settle, r.evals);
	gsl_integration_workspace_free(iw);
	fra_ws_free(ws);
	exact_free(e);
}

static void
test_kink_quadrature(void)
{
	kink_quadrature(2, 0);    /* a short settle: the transient is still there */
	kink_quadrature(40, 0);   /* settled to 1e-10 and beyond */
}

/* 5. The vehicle: exact vs the integrator at 1e-12, and vs the analytic
 * response at small amplitude. */
static int
sweep_both(const zmp_vehicle *v, zmp_test t, double tol, zmp_vehicle_result *ex,
           zmp_vehicle_result *in)
{
	zmp_sweep *s;
	int rc = 0;

	t.tolerance = tol;
	t.propagation = ZMP_PROP_EXACT;
	s = sweep_new(v, &t, NULL, NULL);
	if (!s || sweep_run(s, 1, NULL) != 0 || sweep_snapshot(s, ex) != 0)
		rc = -1;
	sweep_free(s);
	t.propagation = ZMP_PROP_INTEGRATE;
	s = sweep_new(v, &t, NULL, NULL);
	if (!s || sweep_run(s, 2, NULL) != 0 || sweep_snapshot(s, in) != 0)
		rc = -1;
	sweep_free(s);
	return rc;
}

static void
compare_vehicle(const char *what, const zmp_vehicle *v, const zmp_test *t)
{
	zmp_vehicle_result ex, in;
	int i;
	double dg = 0, dp = 0, dm = 0, dl = 0;

	memset(&ex, 0, sizeof ex);
	memset(&in, 0, sizeof in);
	CHECK(sweep_both(v, *t, 1e-12, &ex, &in) == 0);
	CHECK(ex.propagation == ZMP_PROP_EXACT);
	CHECK(in.propagation == ZMP_PROP_INTEGRATE);
	for (i = 0; i < ex.npoints && i < in.npoints; i++) {
		dg = fmax(dg, fabs(ex.points[i].gain_db - in.points[i].gain_db));
		dp = fmax(dp, fabs(ex.points[i].phase_deg - in.points[i].phase_deg));
		dm = fmax(dm, fabs(ex.points[i].peak_margin / in.points[i].peak_margin - 1));
		dl = fmax(dl, fabs(ex.points[i].peak_ltr / in.points[i].peak_ltr - 1));
		CHECK(ex.points[i].steps == 0);
	}
	printf("%s: exact vs integrate at 1e-12: %.3g dB, %.3g deg, peak %.3g, peak_ltr %.3g "
	       "(relative)\n", what, dg, dp, dm, dl);
	CHECK(ex.npoints == t->points && in.npoints == t->points);
	CHECK(dg <= 1e-9);
	CHECK(dp <= 1e-8);
	CHECK(dm <= 1e-7);   /* the integrator refines its peak by a parabola */
	/* y_cop's too, once a point (sampled at step ends it read up to 2 % low) */
	CHECK(dl <= 1e-7);
	results_vehicle_free(&ex);
	results_vehicle_free(&in);
}

static void
test_vehicle(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_sweep *s;
	zmp_vehicle_result r;
	double dg = 0, dp = 0;
	int i;

	example_vehicle(&v, &t);
	compare_vehicle("unladen", &v, &t);
	example_rack(&v);
	compare_vehicle("loaded", &v, &t);
	/* banked, with a product of inertia: the trim is off zero, the roll
	 * need not cross the bank every half period, and I_xz couples yaw */
	example_vehicle(&v, &t);
	v.product_inertia_xz = 350;
	t.bank_angle = 3 * M_PI / 180;
	t.steer_amplitude = 2 * M_PI / 180;
	compare_vehicle("banked, I_xz 350", &v, &t);
	t.bank_angle = 0.3 * M_PI / 180;
	compare_vehicle("banked 0.3 deg, I_xz 350", &v, &t);

	/* small amplitude on a flat road: simulated = analytic */
	example_vehicle(&v, &t);
	t.steer_amplitude = 1e-5;
	s = sweep_new(&v, &t, NULL, NULL);
	CHECK(s != NULL && sweep_run(s, 1, NULL) == 0 && sweep_snapshot(s, &r) == 0);
	for (i = 0; s && i < r.npoints; i++) {
		dg = fmax(dg, fabs(r.points[i].gain_db - r.points[i].lin_gain_db));
		dp = fmax(dp, fabs(zmp_wrap_deg(r.points[i].phase_deg - r.points[i].lin_phase_deg)));
	}
	CHECK(dg <= 1e-3);
	CHECK(dp <= 1e-2);
	if (s)
		results_vehicle_free(&r);
	sweep_free(s);
}

/* 6. Traces: the exact samples are the integrator's at 1e-12. */
static void
test_trace(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_trace a, b;
	zmp_sweep *s1, *s2;
	double ymax = 0, dy = 0, dr = 0, rmax = 0;
	int i;

	example_vehicle(&v, &t);
	t.tolerance = 1e-12;
	s1 = sweep_new(&v, &t, NULL, NULL);
	t.propagation = ZMP_PROP_INTEGRATE;
	s2 = sweep_new(&v, &t, NULL, NULL);
	CHECK(s1 && s2);
	if (!s1 || !s2)
		return;
	CHECK(sweep_trace(s1, 1.2, 64, &a, NULL) == 0);
	CHECK(sweep_trace(s2, 1.2, 64, &b, NULL) == 0);
	CHECK(a.n == b.n && a.n > 64);
	for (i = 0; i < a.n && i < b.n; i++) {
		CHECK_NEAR(a.t[i], b.t[i], 1e-12, 1e-12);
		ymax = fmax(ymax, fabs(b.y_zmp[i]));
		rmax = fmax(rmax, fabs(b.roll[i]));
		dy = fmax(dy, fabs(a.y_zmp[i] - b.y_zmp[i]));
		dr = fmax(dr, fabs(a.roll[i] - b.roll[i]));
	}
	CHECK(dy <= 1e-9 * ymax);
	CHECK(dr <= 1e-9 * rmax);
	CHECK_NEAR(a.t_start, b.t_start, 1e-15, 0);
	results_trace_free(&a);
	results_trace_free(&b);
	sweep_free(s1);
	sweep_free(s2);
}

int
main(void)
{
	double F2[4] = { 0, 1, -30, -1.4 }, G2[2] = { 0, 30 };
	double F4[16] = { -3, 0.5, 0, 0.1, -0.2, -1.1, 0.3, 0, 0, 0, 0, 1, 0.4, 0.9, -40, -2.2 };
	double G4[4] = { 1, 0.4, 0, 0.2 };

	zmp_core_init();
	test_scalar();
	test_against_integrator(2, F2, G2, 2 * M_PI * 0.7);
	test_against_integrator(4, F4, G4, 2 * M_PI * 1.9);
	test_defective();
	test_kink_quadrature();
	test_vehicle();
	test_trace();
	return check_done("test_exact");
}
