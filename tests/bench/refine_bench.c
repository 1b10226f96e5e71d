/* refine_bench CFG [RUNS] [KEY=VALUE...] - the in-process cost of
 * locating the peak and the notch between the grid points (make bench,
 * doc/physics.md §4.10): a whole -j 1 sweep (the refinement after it
 * included), then the refinement alone, made again on the finished sweep.
 * Medians of RUNS; figures only, no pass/fail. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "benchtime.h"
#include "core/config/config.h"
#include "core/analysis/sweep.h"
/* to forget the refinements made, so they are made again and timed */
#include "core/analysis/sweep_int.h"

int
main(int argc, char **argv)
{
	int runs = argc > 2 ? atoi(argv[2]) : 11, k, i, nruns = 0, npoints = 0;
	double *whole, *refine;
	zmp_config *c;
	zmp_err err;

	whole = calloc((size_t)(runs > 0 ? runs : 1), sizeof *whole);
	refine = calloc((size_t)(runs > 0 ? runs : 1), sizeof *refine);
	if (argc < 2 || runs < 1 || whole == NULL || refine == NULL ||
	    (c = config_load(argv[1], &err)) == NULL) {
		fprintf(stderr, "usage: refine_bench CFG [RUNS] [KEY=VALUE...]\n");
		return 2;
	}
	for (i = 3; i < argc; i++) {
		char key[256], *eq = strchr(argv[i], '=');
		if (eq == NULL || (size_t)(eq - argv[i]) >= sizeof key)
			return fprintf(stderr, "refine_bench: %s: not KEY=VALUE\n", argv[i]), 2;
		memcpy(key, argv[i], (size_t)(eq - argv[i]));
		key[eq - argv[i]] = '\0';
		if (config_set(c, key, eq + 1, &err) != 0)
			return fprintf(stderr, "refine_bench: %s\n", err.msg), 2;
	}
	for (k = 0; k < runs; k++) {
		double t0 = bench_now_ms();
		zmp_sweep *s = sweep_new(config_vehicle(c), config_test(c), argv[1], &err);
		if (s == NULL || sweep_run(s, 1, &err) != 0)
			return fprintf(stderr, "refine_bench: %s\n", err.msg), 1;
		whole[k] = bench_now_ms() - t0;
		npoints = s->res.npoints;
		/* only the simulated refinements again */
		for (i = 0; i < s->res.nrefined; i++)
			if (s->res.refined[i].simulated)
				break;
		s->res.nrefined = i;
		t0 = bench_now_ms();
		if (sweep_refine(s, NULL, &err) != 0)
			return fprintf(stderr, "refine_bench: %s\n", err.msg), 1;
		refine[k] = bench_now_ms() - t0;
		nruns = 0;
		for (i = 0; i < s->res.nrefined; i++)
			if (s->res.refined[i].simulated)
				nruns += s->res.refined[i].runs;
		sweep_free(s);
	}
	printf("    %d points, sweep + refinement %9.2f ms; refinement alone %8.2f ms "
	       "(%d runs, %.3f ms a run)\n", npoints, bench_median(whole, runs),
	       bench_median(refine, runs), nruns,
	       nruns > 0 ? bench_median(refine, runs) / nruns : 0.0);
	config_free(c);
	free(whole);
	free(refine);
	return 0;
}
