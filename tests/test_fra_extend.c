/* test_fra_extend.c - a settle extension resumed from the state the last
 * run saved (zmp_fra_opts.extend, doc/physics.md §11) is bit for bit the
 * run from the trim with the longer settle time: every number of the
 * result, the step and evaluation counts included.  The system is a
 * lightly damped oscillator driven through a cubic spring (not linear, so
 * the path matters), watched for a level it crosses late. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "core/response/fra.h"

static int
duff_eval(void *ctx, double t, const double *x, double u, double *dxdt, double *y,
          zmp_err *err)
{
	(void)ctx;
	(void)t;
	(void)err;
	dxdt[0] = x[1];
	dxdt[1] = 40 * (u - x[0]) - 8 * x[0] * x[0] * x[0] - 0.2 * x[1];
	if (y) {
		y[0] = x[0];
		y[1] = x[0] / 0.9;   /* watched: reaches 1 at x = 0.9 */
	}
	return 0;
}

/* Run at settle time ST, on WS, with EXTEND; OUT the result. */
static int
run(zmp_fra_ws *ws, double st, int extend, unsigned stop, zmp_fra_result *out)
{
	static const double x0[2] = { 0, 0 }, scale[2] = { 0.5, 3 };
	zmp_fra_system s;
	zmp_fra_opts o;
	zmp_err err;

	memset(&s, 0, sizeof s);
	s.n = 2;
	s.x0 = x0;
	s.scale = scale;
	s.y_scale = 0.5;
	s.nwatch = 1;
	s.u_amp = 0.3;
	s.eval = duff_eval;
	memset(&o, 0, sizeof o);
	o.tolerance = 1e-9;
	o.settle = 2;
	o.cycles = 3;
	o.settle_time = st;
	o.decay_rate = 0;   /* the extension's runs hold the tolerance throughout */
	o.extend = extend;
	o.stop_watch = stop;
	return fra_run(ws, &s, 0.8, &o, out, &err);
}

static int
same(const zmp_fra_result *a, const zmp_fra_result *b)
{
	return a->re == b->re && a->im == b->im && a->peak == b->peak &&
	       a->residual == b->residual && a->steps == b->steps && a->evals == b->evals &&
	       a->watch_t[0] == b->watch_t[0] && a->watch_max[0] == b->watch_max[0] &&
	       a->t_start == b->t_start && a->t_end == b->t_end && a->stopped == b->stopped;
}

int
main(void)
{
	zmp_fra_ws *ws = fra_ws_new(2), *fresh = fra_ws_new(2);
	zmp_fra_result a, b;
	double st;

	CHECK(ws != NULL && fresh != NULL);
	if (ws == NULL || fresh == NULL)
		return check_done("test_fra_extend");
	/* a chain of doublings, each resumed from the one before, against
	 * each run from the trim on a workspace of its own */
	CHECK(run(ws, 10, 0, 0, &a) == 0);
	for (st = 20; st <= 320; st *= 2) {
		CHECK(run(ws, st, 1, 0, &a) == 0);
		CHECK(run(fresh, st, 0, 0, &b) == 0);
		CHECK(same(&a, &b));
		CHECK(a.steps > 100);
	}
	/* a run that is not an extension forgets the saved state: the same
	 * numbers again from the trim */
	CHECK(run(ws, 40, 0, 0, &a) == 0);
	CHECK(run(fresh, 40, 0, 0, &b) == 0);
	CHECK(same(&a, &b));
	/* an "extension" to a shorter settle time than the saved state's
	 * starts from the trim */
	CHECK(run(ws, 640, 0, 0, &a) == 0);
	CHECK(run(ws, 20, 1, 0, &a) == 0);
	CHECK(run(fresh, 20, 0, 0, &b) == 0);
	CHECK(same(&a, &b));
	/* the watch carries over: a run stopped at its crossing agrees */
	CHECK(run(ws, 10, 0, 1, &a) == 0);
	CHECK(run(ws, 80, 1, 1, &a) == 0);
	CHECK(run(fresh, 80, 0, 1, &b) == 0);
	CHECK(same(&a, &b));
	fra_ws_free(ws);
	fra_ws_free(fresh);
	return check_done("test_fra_extend");
}
