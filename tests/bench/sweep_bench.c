/* sweep_bench CFG [RUNS] - the in-process cost of one sweep (make bench).
 *
 * Loads CFG, then times sweep_new + sweep_run (serial: -j 1) RUNS times for
 * each propagation (doc/physics.md §7) and prints the medians, with the
 * work per point (evaluations of the model, integrator steps).  Figures
 * only, no pass/fail: the benchmark is for ratios on one machine. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "benchtime.h"
#include "core/config/config.h"
#include "core/analysis/sweep.h"



static int
one(const zmp_vehicle *v, zmp_test t, int runs, const char *label)
{
	double *ms = calloc(runs, sizeof *ms), med;
	long evals = 0, steps = 0;
	int k, i, n = 0;

	if (ms == NULL)
		return 1;
	for (k = 0; k < runs; k++) {
		zmp_err err;
		zmp_vehicle_result r;
		double t0 = bench_now_ms();
		zmp_sweep *s = sweep_new(v, &t, NULL, &err);
		if (s == NULL || sweep_run(s, 1, &err) != 0) {
			fprintf(stderr, "sweep_bench: %s\n", err.msg);
			sweep_free(s);
			free(ms);
			return 1;
		}
		ms[k] = bench_now_ms() - t0;
		if (k == 0 && sweep_snapshot(s, &r) == 0) {
			n = r.npoints;
			for (i = 0; i < r.npoints; i++) {
				evals += r.points[i].evals;
				steps += r.points[i].steps;
			}
			results_vehicle_free(&r);
		}
		sweep_free(s);
	}
	med = bench_median(ms, runs);
	printf("  %-34s %9.3f ms median  %8.1f evals/point  %8.1f steps/point  %6.0f ns/eval\n",
	       label, med, n ? (double)evals / n : 0, n ? (double)steps / n : 0,
	       evals ? med * 1e6 / evals : 0);
	free(ms);
	return 0;
}

int
main(int argc, char **argv)
{
	zmp_err err;
	zmp_config *c;
	zmp_test t;
	int runs = argc > 2 ? atoi(argv[2]) : 101, rc = 0;

	if (argc < 2) {
		fprintf(stderr, "usage: sweep_bench CFG [RUNS]\n");
		return 2;
	}
	if (runs < 1)
		runs = 1;
	zmp_core_init();
	c = config_load(argv[1], &err);
	if (c == NULL) {
		fprintf(stderr, "sweep_bench: %s\n", err.msg);
		return 2;
	}
	t = *config_test(c);
	printf("  in-process sweep (sweep_new + sweep_run, -j 1, %d runs):\n", runs);
	t.propagation = ZMP_PROP_EXACT;
	rc |= one(config_vehicle(c), t, runs, "30 points, exact");
	t.propagation = ZMP_PROP_INTEGRATE;
	rc |= one(config_vehicle(c), t, runs > 21 ? 21 : runs, "30 points, integrate");
	t.model = ZMP_MODEL_YAWROLL_MF;   /* integrated whatever propagation says */
	rc |= one(config_vehicle(c), t, runs > 21 ? 21 : runs, "30 points, yawroll-mf");
	t.model = ZMP_MODEL_YAWROLL;
	t.propagation = ZMP_PROP_EXACT;
	t.points = 300;
	rc |= one(config_vehicle(c), t, runs > 21 ? 21 : runs, "300 points, exact");
	config_free(c);
	return rc;
}
