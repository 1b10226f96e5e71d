/* measured_bench CFG LOG [RUNS] - the in-process cost of a measured log
 * (make bench): measured_analyse (read, eq. 3, Welch H1 at the config's
 * grid) of LOG, RUNS times; prints the median and the log's size.  Figures
 * only, no pass/fail (doc/benchmarks.md §1: a 180 s log at 100 Hz in < 50 ms). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "benchtime.h"
#include "core/config/config.h"
#include "core/measured/measured.h"
#include "core/analysis/sweep.h"



int
main(int argc, char **argv)
{
	int runs = argc > 3 ? atoi(argv[3]) : 21, k, i;
	zmp_err err;
	zmp_config *c;
	zmp_sweep *s;
	zmp_vehicle_result r;
	zmp_measured m;
	double *ms, *f, med;

	if (argc < 3 || runs < 1) {
		fputs("usage: measured_bench CFG LOG [RUNS]\n", stderr);
		return 2;
	}
	c = config_load(argv[1], &err);
	s = c ? sweep_new(config_vehicle(c), config_test(c), NULL, &err) : NULL;
	if (s == NULL || sweep_snapshot(s, &r) != 0) {
		fprintf(stderr, "measured_bench: %s\n", err.msg);
		return 2;
	}
	ms = calloc((size_t)runs, sizeof *ms);
	f = calloc((size_t)r.npoints, sizeof *f);
	if (ms == NULL || f == NULL)
		return 2;
	for (i = 0; i < r.npoints; i++)
		f[i] = r.points[i].freq_hz;
	for (k = 0; k < runs; k++) {
		double t0 = bench_now_ms();
		if (measured_analyse(argv[2], config_vehicle(c), config_test(c), f, r.npoints,
		                     &m, &err) != 0) {
			fprintf(stderr, "measured_bench: %s\n", err.msg);
			return 2;
		}
		ms[k] = bench_now_ms() - t0;
		if (k + 1 < runs)
			measured_free(&m);
	}
	med = bench_median(ms, runs);
	printf("  measured log, in process (measured_analyse: read, eq. 3, Welch H1):\n"
	       "    %zu samples (%.6g s at %.6g Hz), %d points, %d segments of %.6g s: "
	       "median %.2f ms over %d runs (target < 50 ms)\n",
	       m.samples, m.duration_s, 1 / m.dt, m.npoints, m.segments,
	       (double)m.seglen * m.dt, med, runs);
	measured_free(&m);
	results_vehicle_free(&r);
	sweep_free(s);
	config_free(c);
	free(ms);
	free(f);
	return 0;
}
