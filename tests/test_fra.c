/* The correlation FRA (doc/physics.md §4) on systems with closed-form
 * responses. */
#include <complex.h>
#include <stdlib.h>

#include "check.h"
#include "core/response/fra.h"

/* x'' + 2 zeta wn x' + wn^2 x = wn^2 u,  y = x (+ a constant offset). */
struct osc { double wn, zeta, yoff; int fail_after; long calls; };

static int
osc_eval(void *ctx, double t, const double *x, double u, double *dxdt, double *y,
         zmp_err *err)
{
	struct osc *o = ctx;

	(void)t;
	if (o->fail_after > 0 && ++o->calls > o->fail_after)
		return zmp_err_set(err, ZMP_ECOMPUTE, "test failure");
	dxdt[0] = x[1];
	dxdt[1] = o->wn * o->wn * (u - x[0]) - 2 * o->zeta * o->wn * x[1];
	if (y)
		*y = x[0] + o->yoff;
	return 0;
}

static double complex
osc_G(const struct osc *o, double w)
{
	return o->wn * o->wn / (o->wn * o->wn - w * w + 2 * I * o->zeta * o->wn * w);
}

static void
setup(zmp_fra_system *s, struct osc *o, double *x0, double *scale, double f,
      double u0, double ua)
{
	double complex G = osc_G(o, 2 * M_PI * f);
	memset(s, 0, sizeof *s);
	s->n = 2;
	x0[0] = u0;          /* the trim: at rest at the input's offset */
	x0[1] = 0;
	scale[0] = cabs(G) * ua;
	scale[1] = cabs(G) * ua * 2 * M_PI * f;
	s->x0 = x0;
	s->scale = scale;
	s->y_scale = cabs(G) * ua;
	s->u0 = u0;
	s->u_amp = ua;
	s->eval = osc_eval;
	s->ctx = o;
}

int
main(void)
{
	struct osc o = { 2 * M_PI * 1.2, 0.3, 0, 0, 0 };
	zmp_fra_ws *ws = fra_ws_new(2);
	zmp_fra_system s;
	zmp_fra_opts op;
	zmp_fra_result r;
	zmp_err err;
	double x0[2], sc[2], freqs[] = { 0.1, 0.5, 1.2, 2.0, 3.0, 10.0 };
	size_t i;
	atomic_int cancel = 0;

	CHECK(ws != NULL);
	memset(&op, 0, sizeof op);
	op.tolerance = 1e-10;
	op.settle = 3;
	op.cycles = 4;
	op.settle_time = log(1 / op.tolerance) / (o.zeta * o.wn);
	op.cancel = &cancel;

	for (i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
		double f = freqs[i];
		double complex G = osc_G(&o, 2 * M_PI * f);
		setup(&s, &o, x0, sc, f, 0, 0.01);
		CHECK(fra_run(ws, &s, f, &op, &r, &err) == 0);
		/* G = R + jI to 1e-6 of |G| */
		CHECK_NEAR(r.re, creal(G), 0, 1e-6 * cabs(G));
		CHECK_NEAR(r.im, cimag(G), 0, 1e-6 * cabs(G));
		/* the peak of a pure sinusoid is its amplitude */
		CHECK_NEAR(r.peak, cabs(G) * 0.01, 1e-6, 0);
		/* the window starts at a whole period after settling */
		CHECK(r.t_start >= op.settle / f - 1e-12 && r.t_start >= op.settle_time - 1e-12);
		CHECK_NEAR(fmod(r.t_start * f + 0.5, 1.0) - 0.5, 0, 0, 1e-9);
		CHECK_NEAR(r.t_end - r.t_start, op.cycles / f, 1e-12, 0);
	}

	/* A trim offset and an output offset: correlation ignores the
	 * constant, the peak includes it. */
	o.yoff = 0.05;
	setup(&s, &o, x0, sc, 0.8, 0.2, 0.01);
	CHECK(fra_run(ws, &s, 0.8, &op, &r, &err) == 0);
	{
		double complex G = osc_G(&o, 2 * M_PI * 0.8);
		CHECK_NEAR(r.re, creal(G), 0, 1e-6 * cabs(G));
		CHECK_NEAR(r.im, cimag(G), 0, 1e-6 * cabs(G));
		CHECK_NEAR(r.peak, 0.2 + 0.05 + cabs(G) * 0.01, 1e-6, 0);
	}
	o.yoff = 0;

	/* The cost does not depend on the input amplitude. */
	{
		long steps1, steps2;
		setup(&s, &o, x0, sc, 1.5, 0, 1e-5);
		CHECK(fra_run(ws, &s, 1.5, &op, &r, &err) == 0);
		steps1 = r.steps;
		setup(&s, &o, x0, sc, 1.5, 0, 1.0);
		CHECK(fra_run(ws, &s, 1.5, &op, &r, &err) == 0);
		steps2 = r.steps;
		CHECK(labs(steps1 - steps2) <= steps1 / 50 + 2);
	}

	/* Tighter tolerance, tighter answer: 1e-12 holds to 1e-9. */
	op.tolerance = 1e-12;
	op.settle_time = log(1 / op.tolerance) / (o.zeta * o.wn);
	setup(&s, &o, x0, sc, 1.0, 0, 1.0);
	CHECK(fra_run(ws, &s, 1.0, &op, &r, &err) == 0);
	{
		double complex G = osc_G(&o, 2 * M_PI * 1.0);
		CHECK_NEAR(r.re, creal(G), 0, 1e-9 * cabs(G));
		CHECK_NEAR(r.im, cimag(G), 0, 1e-9 * cabs(G));
	}
	op.tolerance = 1e-10;

	/* Cancel: raised before the run, the run stops at once. */
	cancel = 1;
	setup(&s, &o, x0, sc, 1.0, 0, 0.01);
	CHECK(fra_run(ws, &s, 1.0, &op, &r, &err) != 0);
	CHECK(err.cls == ZMP_ECANCEL);
	cancel = 0;

	/* A model evaluation failure is reported, with its reason. */
	o.fail_after = 500;
	o.calls = 0;
	zmp_err_clear(&err);
	CHECK(fra_run(ws, &s, 1.0, &op, &r, &err) != 0);
	CHECK(err.cls == ZMP_ECOMPUTE);
	CHECK_STR_CONTAINS(err.msg, "test failure");
	o.fail_after = 0;

	/* The step limit bounds a run. */
	op.max_steps = 10;
	zmp_err_clear(&err);
	CHECK(fra_run(ws, &s, 1.0, &op, &r, &err) != 0);
	CHECK_STR_CONTAINS(err.msg, "step limit");

	/* fra_settle_start: whole periods, the longer of the two rules. */
	CHECK_NEAR(fra_settle_start(0.1, 3, 7.7), 30, 1e-12, 0);
	CHECK_NEAR(fra_settle_start(2.0, 3, 7.7), 8.0, 1e-12, 0);
	CHECK_NEAR(fra_settle_start(2.0, 0, 0), 0, 0, 1e-12);

	fra_ws_free(ws);
	return check_done("test_fra");
}
