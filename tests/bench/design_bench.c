/* design_bench CFG [RUNS] - the in-process cost of the design analyses
 * (make bench, doc/physics.md §17): analytic sensitivity of every key, a
 * one-key optimisation (full sweeps, -j 1), a three-key fit to the
 * model's own response.  Medians of RUNS; figures only, no pass/fail. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "benchtime.h"
#include "core/config/config.h"
#include "core/analysis/design.h"




int
main(int argc, char **argv)
{
	static const char *keys[3] = { "roll_stiffness", "roll_damping",
	                               "cornering_stiffness_rear" };
	int runs = argc > 2 ? atoi(argv[2]) : 11, k, i, nrows = 0, nev = 0, nit = 0;
	double *ms = calloc((size_t)(runs > 0 ? runs : 1), sizeof *ms);
	design_ctl ana = { 0, 1, NULL, NULL, NULL, 0 }, full = { 1, 1, NULL, NULL, NULL, 0 };
	double f[30], re[30], im[30], coh[30];
	zmp_config *c, *t;
	zmp_vehicle_result r;
	design_problem p;
	zmp_err err;
	zmp_frf m;

	if (argc < 2 || runs < 1 || ms == NULL || (c = config_load(argv[1], &err)) == NULL) {
		fprintf(stderr, "usage: design_bench CFG [RUNS]\n");
		return 2;
	}
	for (k = 0; k < runs; k++) {
		double t0 = bench_now_ms();
		zmp_sensitivity *s = design_sensitivity(c, &ana, &err);
		ms[k] = bench_now_ms() - t0;
		nrows = s ? s->nrows : -1;
		design_sensitivity_free(s);
	}
	printf("  design analyses (in process, -j 1, median of %d):\n", runs);
	printf("    analytic sensitivity, %d keys x 2 steps   %9.2f ms   (target < 50 ms)\n",
	       nrows, bench_median(ms, runs));
	memset(&p, 0, sizeof p);
	if (design_parse_objective(&p, "min:peak_gain_db", &err) != 0 ||
	    design_parse_free(&p, c, "roll_stiffness=40000..150000", &err) != 0 ||
	    design_parse_constraint(&p, "roll_freq_hz<=1.3", &err) != 0)
		return fprintf(stderr, "design_bench: %s\n", err.msg), 1;
	for (k = 0; k < runs; k++) {
		double t0 = bench_now_ms();
		zmp_optimisation *o = design_optimise(c, &p, &full, NULL, &err);
		ms[k] = bench_now_ms() - t0;
		nev = o ? o->evaluations : -1;
		design_optimisation_free(o);
	}
	printf("    one-key optimisation, %d full sweeps       %9.2f ms   (target < 2 s)\n", nev,
	       bench_median(ms, runs));
	/* the fit: the model at other values is the "measured" response */
	t = config_dup(c);
	design_set_si(t, keys[0], 81000, &err);
	design_set_si(t, keys[1], 5200, &err);
	design_set_si(t, keys[2], 168000, &err);
	if (design_evaluate(t, &ana, &r, &err) != 0 || r.npoints > 30)
		return fprintf(stderr, "design_bench: %s\n", err.msg), 1;
	for (i = 0; i < r.npoints; i++) {
		f[i] = r.points[i].freq_hz;
		re[i] = r.points[i].lin_re;
		im[i] = r.points[i].lin_im;
		coh[i] = 1;
	}
	m = (zmp_frf){ r.npoints, f, re, im, coh };
	for (k = 0; k < runs; k++) {
		double t0 = bench_now_ms();
		zmp_fit *fit = design_fit(c, keys, 3, &m, &ana, NULL, &err);
		ms[k] = bench_now_ms() - t0;
		nit = fit ? fit->iterations : -1;
		design_fit_free(fit);
	}
	printf("    three-key fit, %d iterations              %9.2f ms   (target < 5 s)\n", nit,
	       bench_median(ms, runs));
	results_vehicle_free(&r);
	config_free(t);
	config_free(c);
	free(ms);
	return 0;
}
