/* test_critical.c - the critical steer agrees with the sweep
 * (doc/physics.md §12): on the loaded tyre-model example, at every grid
 * frequency where a criterion has a value, a sweep of that vehicle at the
 * reported critical steer lifts a wheel by that criterion before any spin,
 * and a sweep at the lower end of the bracket does not.  The sweeps are
 * whole sweep_new + sweep_run runs of their own (a grid starting at that
 * frequency), not the search's probes; per criterion their points say
 * when each criterion first lifted (zmp_point.lift_zmp_s, lift_load_s).
 *
 * The grid is the example's own (30 points; some 20 s of one core: runs
 * that do not settle extend to ~2400 s of simulated time). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "core/analysis/analysis.h"
#include "core/config/config.h"
#include "core/analysis/sweep.h"

#define EXAMPLES ZMP_SRCDIR "/share/zmptui/examples/"

/* Does a sweep of V under T at AMP deg, at frequency F, lift by criterion
 * LOAD (0: ZMP) before any spin?  -1: the sweep failed. */
static int
sweep_lifts(const zmp_vehicle *v, const zmp_test *t, double f, double amp, int load)
{
	zmp_test tk = *t;
	zmp_err err;
	zmp_sweep *s;
	zmp_vehicle_result r;
	int rc = -1;

	tk.steer_amplitude = amp * M_PI / 180;
	tk.f_min = f;
	tk.f_max = f * 1.01;
	tk.points = 2;
	s = sweep_new(v, &tk, NULL, &err);
	if (s == NULL || sweep_run(s, 1, &err) != 0 || sweep_snapshot(s, &r) != 0) {
		fprintf(stderr, "sweep at %g Hz, %g deg: %s\n", f, amp, err.msg);
		sweep_free(s);
		return -1;
	}
	if (fabs(r.points[0].freq_hz - f) <= 1e-12 * f) {
		const zmp_point *p = &r.points[0];
		double tl = load ? p->lift_load_s : p->lift_zmp_s;
		rc = tl >= 0 && !(p->spun && p->spin_time_s < tl);
	}
	results_vehicle_free(&r);
	sweep_free(s);
	return rc;
}

int
main(void)
{
	zmp_err err;
	zmp_config *c = config_load(EXAMPLES "gmc2500-loaded-mf.cfg", &err);
	zmp_test t;
	zmp_sweep *s;
	zmp_vehicle_result r;
	int i, k, found[2] = { 0, 0 };

	zmp_core_init();
	CHECK(c != NULL);
	if (c == NULL)
		return check_done("test_critical");
	t = *config_test(c);
	s = sweep_new(config_vehicle(c), &t, NULL, &err);
	CHECK(s != NULL);
	if (s == NULL)
		return check_done("test_critical");
	CHECK(analysis_critical(s, 0, NULL, NULL, NULL, &err) == 0);
	CHECK(sweep_snapshot(s, &r) == 0);
	for (i = 0; i < r.npoints; i++) {
		const zmp_point *p = &r.points[i];
		for (k = 0; k < 2; k++) {
			double hi = k ? p->crit_load_deg : p->crit_zmp_deg;
			double lo = k ? p->crit_load_lo_deg : p->crit_zmp_lo_deg;
			double sp = k ? p->crit_load_spin_deg : p->crit_zmp_spin_deg;
			if (isnan(hi)) {
				/* no value: the note's spin is the point's, or none */
				CHECK(isnan(lo));
				CHECK((isnan(sp) && isnan(p->crit_spin_deg)) || sp == p->crit_spin_deg);
				continue;
			}
			found[k]++;
			CHECK(isnan(sp));
			CHECK(hi - lo <= 0.01 + 1e-12 && hi > lo && lo >= 0);
			CHECK(hi <= t.steer_limit * 180 / M_PI);
			if (sweep_lifts(config_vehicle(c), &t, p->freq_hz, hi, k) != 1) {
				CHECK(!"a sweep at the critical steer lifts by its criterion");
				fprintf(stderr, "  %.4g Hz, %s: %.6g deg\n", p->freq_hz,
				        k ? "load" : "zmp", hi);
			}
			if (lo > 0 && sweep_lifts(config_vehicle(c), &t, p->freq_hz, lo, k) != 0) {
				CHECK(!"a sweep at the bracket's lower end does not");
				fprintf(stderr, "  %.4g Hz, %s: %.6g deg\n", p->freq_hz,
				        k ? "load" : "zmp", lo);
			}
		}
	}
	/* the example lifts by both criteria at its low frequencies */
	CHECK(found[0] >= 3);
	CHECK(found[1] >= 3);
	printf("test_critical: %d ZMP and %d load values checked against sweeps\n",
	       found[0], found[1]);
	results_vehicle_free(&r);
	sweep_free(s);
	config_free(c);
	return check_done("test_critical");
}
