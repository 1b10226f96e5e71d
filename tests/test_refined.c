/* The peak and notch located between grid points (doc/physics.md §4.10):
 * which refinement results_finish() takes (hand-made points: the band
 * edge, a neighbour left out, a refinement of the other state, none), a
 * --band's sub-grid, the headline's names; and the sweep's own refinement
 * of the example truck, preview and simulated, against a dense grid's
 * smallest gain searched here. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "example_vehicle.h"
#include "core/analysis/design.h"
#include "core/analysis/sweep.h"

/* Five simulated points at 1..5 Hz with these gains (dB), settled. */
static void
five_points(zmp_vehicle_result *r, zmp_point *p, const double *gain)
{
	int i;

	memset(r, 0, sizeof *r);
	memset(p, 0, 5 * sizeof *p);
	r->points = p;
	r->npoints = 5;
	r->roll_mode = -1;
	r->derived.T = 1.7;
	r->test.steer_amplitude = 0.01;
	for (i = 0; i < 5; i++) {
		p[i].freq_hz = i + 1;
		p[i].re = p[i].lin_re = p[i].cop_re = p[i].lin_cop_re = pow(10, gain[i] / 20);
		p[i].state = ZMP_PT_SIMULATED;
		p[i].settled = 1;
	}
}

static void
add_refined(zmp_vehicle_result *r, double grid_f, int peak, int sim, double f, double g)
{
	zmp_refined *rf = &r->refined[r->nrefined++];

	rf->grid_f = grid_f;
	rf->peak = peak;
	rf->simulated = sim;
	rf->f = f;
	rf->g = g;
}

static void
test_finish(void)
{
	static const double gain[5] = { 3, 2, 1, 2, 5 };
	zmp_vehicle_result r;
	zmp_point p[5];
	const double band[2] = { 2.5, 5 };
	int ipk, inot;

	/* no refinement made: the notch (inside) is null, the peak (at the
	 * top edge) the edge point's own */
	five_points(&r, p, gain);
	results_finish(&r);
	results_grid_extremes(&r, &ipk, &inot);
	CHECK(ipk == 4 && inot == 2);
	CHECK(isnan(r.metrics.notch_freq_refined_hz) && isnan(r.metrics.notch_gain_refined_db));
	CHECK(r.metrics.peak_freq_refined_hz == 5);
	CHECK_NEAR(r.metrics.peak_gain_refined_db, 5, 1e-12, 0);
	CHECK(r.metrics.notch_freq_hz == 3);
	/* a refinement of the preview does not stand for the simulated point */
	add_refined(&r, 3, 0, 0, 3.2, 0.5);
	results_finish(&r);
	CHECK(isnan(r.metrics.notch_freq_refined_hz));
	/* nor the peak's for the notch, nor one of another grid point */
	add_refined(&r, 3, 1, 1, 3.2, 0.5);
	add_refined(&r, 4, 0, 1, 4.2, 0.5);
	results_finish(&r);
	CHECK(isnan(r.metrics.notch_freq_refined_hz));
	/* the simulated notch's refinement */
	add_refined(&r, 3, 0, 1, 3.1, 0.9);
	results_finish(&r);
	CHECK(r.metrics.notch_freq_refined_hz == 3.1 && r.metrics.notch_gain_refined_db == 0.9);
	CHECK(r.metrics.notch_freq_hz == 3);   /* the grid's stays */
	/* a --band whose notch is its lower edge: that point's own */
	CHECK(design_metric(&r, design_metric_index("notch_freq_refined_hz"), band) == 3);
	CHECK_NEAR(design_metric(&r, design_metric_index("notch_gain_refined_db"), band), 1, 1e-12, 0);
	CHECK(design_metric(&r, design_metric_index("notch_freq_refined_hz"), NULL) == 3.1);
	/* a neighbour left out: null, though the refinement exists */
	p[3].settled = 0;
	results_finish(&r);
	CHECK(isnan(r.metrics.notch_freq_refined_hz) && isnan(r.metrics.notch_gain_refined_db));
	CHECK(r.metrics.notch_freq_hz == 3);
	/* the extreme itself left out: the next smallest, whose neighbour
	 * (point 2) is left out too */
	p[3].settled = 1;
	p[2].spun = 1;
	results_finish(&r);
	results_grid_extremes(&r, &ipk, &inot);
	CHECK(inot == 1 || inot == 3);
	CHECK(isnan(r.metrics.notch_freq_refined_hz));
	/* every point left out: every refined metric null */
	for (int i = 0; i < 5; i++)
		p[i].spun = 1;
	results_finish(&r);
	CHECK(isnan(r.metrics.peak_freq_refined_hz) && isnan(r.metrics.notch_gain_refined_db));
}

/* The smallest of KEY's gain (0 simulated, 1 linear) over a sweep of the
 * example at N linear points F1..F2, and where. */
static void
dense_min(double f1, double f2, int n, int lin, double *fmin, double *gmin)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_vehicle_result r;
	zmp_err err;
	zmp_sweep *s;

	example_vehicle(&v, &t);
	t.f_min = f1;
	t.f_max = f2;
	t.points = n;
	t.spacing = ZMP_SPACING_LINEAR;
	*fmin = *gmin = NAN;
	s = sweep_new(&v, &t, "dense", &err);
	CHECK(s != NULL);
	if (s == NULL)
		return;
	if (!lin)
		CHECK(sweep_run(s, 2, &err) == 0);
	CHECK(sweep_snapshot(s, &r) == 0);
	*gmin = HUGE_VAL;
	for (int i = 0; i < r.npoints; i++) {
		double g = lin ? r.points[i].lin_gain_db : r.points[i].gain_db;
		if (g < *gmin) {
			*gmin = g;
			*fmin = r.points[i].freq_hz;
		}
	}
	results_vehicle_free(&r);
	sweep_free(s);
}

static void
test_sweep(void)
{
	zmp_vehicle v;
	zmp_test t;
	zmp_vehicle_result pre, sim;
	zmp_err err;
	zmp_sweep *s;
	double f, g;

	example_vehicle(&v, &t);
	s = sweep_new(&v, &t, "test", &err);
	CHECK(s != NULL);
	if (s == NULL)
		return;
	/* the preview's: |G_lin| between the grid points */
	CHECK(sweep_snapshot(s, &pre) == 0);
	dense_min(1.7, 1.9, 2001, 1, &f, &g);
	CHECK_NEAR(pre.metrics.notch_freq_refined_hz, f, 0, 5e-4);
	CHECK_NEAR(pre.metrics.notch_gain_refined_db, g, 0, 1e-5);
	CHECK(fabs(pre.metrics.notch_freq_hz - f) > 0.05);   /* the grid's is far */
	/* the simulated: single runs between the grid points */
	CHECK(sweep_run(s, 1, &err) == 0);
	CHECK(sweep_snapshot(s, &sim) == 0);
	dense_min(1.7, 1.9, 2001, 0, &f, &g);
	CHECK_NEAR(sim.metrics.notch_freq_refined_hz, f, 0, 5e-4);
	CHECK_NEAR(sim.metrics.notch_gain_refined_db, g, 0, 1e-5);
	printf("notch: preview %.5f Hz %.5f dB, simulated %.5f Hz %.5f dB (dense %.5f Hz %.5f dB)\n",
	       pre.metrics.notch_freq_refined_hz, pre.metrics.notch_gain_refined_db,
	       sim.metrics.notch_freq_refined_hz, sim.metrics.notch_gain_refined_db, f, g);
	/* the peak is at the band's lower edge: that point's */
	CHECK(sim.metrics.peak_freq_refined_hz == sim.points[0].freq_hz);
	CHECK(sim.metrics.peak_gain_refined_db == sim.points[0].gain_db);
	/* asking again makes nothing new */
	{
		int n = sim.nrefined;
		CHECK(sweep_refine(s, NULL, &err) == 0);
		results_vehicle_free(&sim);
		CHECK(sweep_snapshot(s, &sim) == 0);
		CHECK(sim.nrefined == n);
	}
	/* threads refine the same as serial */
	{
		zmp_sweep *s2 = sweep_new(&v, &t, "test", &err);
		zmp_vehicle_result r2;
		CHECK(s2 != NULL && sweep_run(s2, 2, &err) == 0 && sweep_snapshot(s2, &r2) == 0);
		CHECK(r2.metrics.notch_freq_refined_hz == sim.metrics.notch_freq_refined_hz);
		CHECK(r2.metrics.notch_gain_refined_db == sim.metrics.notch_gain_refined_db);
		results_vehicle_free(&r2);
		sweep_free(s2);
	}
	results_vehicle_free(&pre);
	results_vehicle_free(&sim);
	sweep_free(s);
}

int
main(void)
{
	test_finish();
	test_sweep();
	/* the sensitivity's headline names the refined peak and notch */
	CHECK(strcmp(design_metric_name(design_head[0]), "peak_gain_refined_db") == 0);
	CHECK(strcmp(design_metric_name(design_head[1]), "notch_freq_refined_hz") == 0);
	CHECK(design_metric_banded(design_metric_index("peak_freq_refined_hz")));
	return check_done("test_refined");
}
