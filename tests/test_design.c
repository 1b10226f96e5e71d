/* test_design.c - the design analyses' core (doc/physics.md §17) against
 * answers that do not come from the program: ssf = T / (2 h) in closed
 * form (its effects, a bounded and a constrained optimum), and a fit that
 * recovers three keys of a truck from a noisy synthetic response made with
 * known values.  The batch front end and its error paths are in
 * tests/design.sh. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "testrng.h"
#include "core/config/config.h"
#include "core/analysis/design.h"

#define EX ZMP_SRCDIR "/share/zmptui/examples/"

static zmp_config *base;

static const design_sens_row *
row_of(const zmp_sensitivity *s, const char *key)
{
	int i;

	for (i = 0; i < s->nrows; i++)
		if (strcmp(s->rows[i].key, key) == 0)
			return &s->rows[i];
	return NULL;
}

static int
head_index(const char *metric)
{
	int i;

	for (i = 0; i < DESIGN_NHEAD; i++)
		if (design_head[i] == design_metric_index(metric))
			return i;
	return -1;
}

/* ssf = T/(2h): +1 % of T changes it by ssf/100; of h by
 * (ssf/1.01 - ssf/0.99)/2; masses and stiffnesses not at all. */
static void
test_sensitivity(void)
{
	design_ctl ctl = { 0, 1, NULL, NULL, NULL, 0 };
	zmp_err err;
	zmp_sensitivity *s = design_sensitivity(base, &ctl, &err);
	const design_sens_row *t, *h, *k;
	int ssf = head_index("ssf"), i, zero_skipped = 0;
	double T = 1.70, hh = 0.747, s0 = T / (2 * hh);

	CHECK(s != NULL);
	if (s == NULL)
		return;
	t = row_of(s, "track_width");
	h = row_of(s, "cg_height");
	k = row_of(s, "roll_stiffness");
	CHECK(t != NULL && h != NULL && k != NULL);
	if (t && h && k) {
		CHECK_NEAR(t->effects[ssf], s0 / 100, 1e-9, 0);
		CHECK_NEAR(h->effects[ssf], (s0 / 1.01 - s0 / 0.99) / 2, 1e-9, 0);
		CHECK_NEAR(k->effects[ssf], 0, 0, 1e-15);
		CHECK(strcmp(t->difference, "central") == 0);
		CHECK(strcmp(t->unit, "m") == 0 && strcmp(k->unit, "N*m/rad") == 0);
	}
	/* no [test] key, no text or integer key; product_inertia_xz = 0 skipped */
	CHECK(row_of(s, "speed") == NULL && row_of(s, "name") == NULL);
	CHECK(row_of(s, "product_inertia_xz") == NULL);
	for (i = 0; i < s->nskipped; i++)
		zero_skipped |= strcmp(s->skipped[i].key, "product_inertia_xz") == 0 &&
		                strstr(s->skipped[i].reason, "value 0") != NULL;
	CHECK(zero_skipped);
	/* ranked: the first row has a metric's largest effect */
	CHECK(s->nrows > 10 && s->rows[0].rank == 1.0);
	for (i = 1; i < s->nrows; i++)
		CHECK(s->rows[i].rank <= s->rows[i - 1].rank);
	/* a deep copy (the designer's :export takes one) */
	zmp_design d = { s, NULL, NULL }, *cp = NULL;
	CHECK(design_copy(&d, &cp) == 0 && cp && cp->sens && cp->sens != s);
	if (cp && cp->sens) {
		CHECK(cp->sens->nrows == s->nrows && cp->sens->rows != s->rows);
		CHECK(strcmp(cp->sens->rows[0].key, s->rows[0].key) == 0);
		CHECK(cp->sens->nskipped == s->nskipped && cp->opt == NULL && cp->fit == NULL);
	}
	design_free(cp);
	CHECK(design_copy(NULL, &cp) == 0 && cp == NULL);
	design_sensitivity_free(s);
}

/* roll_stiffness_front_share = 1: +1 % is out of its bounds, so the
 * difference is one-sided (backward). */
static void
test_one_sided(void)
{
	design_ctl ctl = { 0, 1, NULL, NULL, NULL, 0 };
	zmp_config *c = config_dup(base);
	zmp_err err;
	zmp_sensitivity *s;
	const design_sens_row *r;

	CHECK(config_set(c, "roll_stiffness_front_share", "1", &err) == 0);
	s = design_sensitivity(c, &ctl, &err);
	CHECK(s != NULL);
	r = s ? row_of(s, "roll_stiffness_front_share") : NULL;
	CHECK(r != NULL && strcmp(r->difference, "backward") == 0);
	design_sensitivity_free(s);
	config_free(c);
}

static void
problem(design_problem *p, const char *obj, const char *free1, const char *cons)
{
	zmp_err err;

	memset(p, 0, sizeof *p);
	CHECK(design_parse_objective(p, obj, &err) == 0);
	CHECK(design_parse_free(p, base, free1, &err) == 0);
	if (cons)
		CHECK(design_parse_constraint(p, cons, &err) == 0);
}

/* max ssf over T in [1.5, 1.9]: the upper bound; min ssf with ssf >= 1.1:
 * T = 2.2 h, the constraint active. */
static void
test_optimise(void)
{
	design_ctl ctl = { 1, 1, NULL, NULL, NULL, 0 };
	design_problem p;
	zmp_optimisation *o;
	zmp_config *best = NULL;
	zmp_err err;
	double v;

	problem(&p, "max:ssf", "track_width=1.5..1.9", NULL);
	o = design_optimise(base, &p, &ctl, &best, &err);
	CHECK(o != NULL);
	if (o) {
		CHECK_NEAR(o->optimum[0], 1.9, 1e-6, 0);
		CHECK_NEAR(o->objective_value, 1.9 / (2 * 0.747), 1e-6, 0);
		CHECK(o->feasible && o->converged && o->evaluations > 2);
		CHECK(o->nhistory == o->evaluations);
		zmp_design d = { NULL, o, NULL }, *cp = NULL;
		CHECK(design_copy(&d, &cp) == 0 && cp && cp->opt && cp->opt->history != o->history);
		if (cp && cp->opt)
			CHECK(cp->opt->nhistory == o->nhistory &&
			      memcmp(cp->opt->history, o->history, sizeof *o->history * o->nhistory) == 0);
		design_free(cp);
	}
	CHECK(best != NULL && config_get(best, "track_width", &v) == 0 &&
	      fabs(v - 1.9) < 1e-5);
	config_free(best);
	design_optimisation_free(o);

	problem(&p, "min:ssf", "track_width=150cm..1.9", "ssf >= 1.1");
	o = design_optimise(base, &p, &ctl, NULL, &err);
	CHECK(o != NULL);
	if (o) {
		CHECK_NEAR(o->optimum[0], 2.2 * 0.747, 1e-5, 0);
		CHECK(o->cons[0].active && o->feasible);
		CHECK(o->cons[0].value >= 1.1);
	}
	design_optimisation_free(o);

	/* infeasible: ssf >= 2 needs T = 2.988 m, above the bound */
	problem(&p, "min:peak_gain_db", "track_width=1.5..1.9", "ssf>=2");
	o = design_optimise(base, &p, &ctl, NULL, &err);
	CHECK(o != NULL && !o->feasible);
	if (o) {
		/* the least violation is at T = 1.9: (2 - 1.9/1.494)/2 */
		CHECK_NEAR(o->violation, (2 - 1.9 / (2 * 0.747)) / 2, 1e-4, 0);
		CHECK_NEAR(o->optimum[0], 1.9, 1e-4, 0);
	}
	design_optimisation_free(o);
}

/* The problem's words: what is refused, with what message. */
static void
test_words(void)
{
	design_problem p;
	zmp_err err;

	memset(&p, 0, sizeof p);
	CHECK(design_parse_objective(&p, "minimise:peak_gain_db", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "min:METRIC");
	CHECK(design_parse_objective(&p, "min:peak_gain", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "unknown metric");
	CHECK(design_parse_free(&p, base, "roll_stifness=1..2", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "roll_stifness: unknown key");
	CHECK(design_parse_free(&p, base, "roll_stiffness=2..1", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "LO must be below HI");
	CHECK(design_parse_free(&p, base, "roll_stiffness=1..1", &err) < 0);
	CHECK(design_parse_free(&p, base, "roll_stiffness=1", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "KEY=LO..HI");
	CHECK(design_parse_free(&p, base, "roll_stiffness=1 kg..2", &err) < 0);
	CHECK(design_parse_free(&p, base, "name=1..2", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "not a real-valued key");
	CHECK(design_parse_free(&p, base, "points=10..20", &err) < 0);
	CHECK(design_parse_constraint(&p, "roll_freq_hz>1", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "METRIC>=X");
	CHECK(design_parse_constraint(&p, "roll_freq_hz>=one", &err) < 0);
	CHECK(design_parse_constraint(&p, "roll_frq>=1", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "unknown metric 'roll_frq'");
	CHECK(design_parse_band(&p, "2..1", &err) < 0);
	CHECK(design_parse_band(&p, "1-2", &err) < 0);
	CHECK(design_parse_band(&p, "0.5Hz..2 Hz", &err) == 0 && p.band[0] == 0.5 &&
	      p.band[1] == 2);
	/* a bare number is in the unit the key shows: steer_amplitude in deg */
	CHECK(design_parse_free(&p, base, "steer_amplitude=0.5..2", &err) == 0);
	CHECK_NEAR(p.free[0].hi, 2 * M_PI / 180, 1e-12, 0);
	CHECK(design_parse_free(&p, base, "steer_amplitude=0.5..3", &err) < 0);
	CHECK_STR_CONTAINS(err.msg, "free already");
}

/* A start outside the bounds is refused. */
static void
test_start_outside(void)
{
	design_ctl ctl = { 1, 1, NULL, NULL, NULL, 0 };
	design_problem p;
	zmp_err err;

	problem(&p, "min:peak_gain_db", "roll_stiffness=80000..90000", NULL);
	CHECK(design_optimise(base, &p, &ctl, NULL, &err) == NULL);
	CHECK(err.cls == ZMP_EINPUT);
	CHECK_STR_CONTAINS(err.msg, "outside the bounds");
}

/* The truck with known roll_stiffness, roll_damping and
 * cornering_stiffness_rear: its analytic response plus 1 % noise is the
 * "measured" one; the fit from the baseline's values recovers each within
 * 2 %, and its standard errors cover the truth (within 2 sigma). */
static void
test_fit(void)
{
	static const char *keys[3] = { "roll_stiffness", "roll_damping",
	                               "cornering_stiffness_rear" };
	const double truth[3] = { 81000, 5200, 168000 };
	design_ctl ctl = { 0, 1, NULL, NULL, NULL, 0 };
	zmp_config *t = config_dup(base), *best = NULL;
	zmp_vehicle_result r;
	double f[60], re[60], im[60], coh[60], scale = 0;
	uint64_t seed = 88172645463325252ULL;
	zmp_frf m;
	zmp_fit *fit;
	zmp_err err;
	int i, n;

	for (i = 0; i < 3; i++)
		CHECK(design_set_si(t, keys[i], truth[i], &err) == 0);
	CHECK(config_set(t, "points", "60", &err) == 0);
	CHECK(design_evaluate(t, &ctl, &r, &err) == 0);
	n = r.npoints;
	for (i = 0; i < n; i++)
		scale += hypot(r.points[i].lin_re, r.points[i].lin_im) / n;
	for (i = 0; i < n; i++) {
		f[i] = r.points[i].freq_hz;
		re[i] = r.points[i].lin_re + 0.01 * scale * test_gauss(&seed);
		im[i] = r.points[i].lin_im + 0.01 * scale * test_gauss(&seed);
		coh[i] = 0.95;
	}
	results_vehicle_free(&r);
	m = (zmp_frf){ n, f, re, im, coh };
	fit = design_fit(base, keys, 3, &m, &ctl, &best, &err);
	CHECK(fit != NULL);
	if (fit == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		config_free(t);
		return;
	}
	CHECK(fit->converged && fit->iterations > 0);
	for (i = 0; i < 3; i++) {
		printf("fit %s: %.6g +- %.3g (truth %.6g, start %.6g)\n", keys[i], fit->value[i],
		       fit->stderr_[i], truth[i], fit->start[i]);
		CHECK_NEAR(fit->value[i], truth[i], 0.02, 0);
		CHECK(fabs(fit->value[i] - truth[i]) <= 2 * fit->stderr_[i]);
		CHECK(fit->stderr_[i] > 0 && fit->stderr_[i] < 0.02 * truth[i]);
	}
	/* the residual is the noise's size: 1 % of the mean |G|, times sqrt(0.95) */
	CHECK_NEAR(fit->residual, 0.01 * scale * sqrt(0.95), 0.25, 0);
	CHECK(fit->n == n && best != NULL);
	design_fit_free(fit);
	config_free(best);
	/* stopped by its iteration limit: not converged, and says so, with
	 * the estimate it reached (the batch run's exit 1 names it) */
	ctl.max_iter = 1;
	fit = design_fit(base, keys, 3, &m, &ctl, &best, &err);
	CHECK(fit != NULL);
	if (fit != NULL) {
		CHECK(!fit->converged && fit->iterations == 1);
		for (i = 0; i < 3; i++)
			CHECK(isfinite(fit->value[i]) && fit->value[i] != fit->start[i]);
		design_fit_free(fit);
	}
	config_free(best);

	/* bad input: a key twice, a text key, fewer points than keys */
	CHECK(design_fit(base, (const char *[]){ "mass", "mass" }, 2, &m, &ctl, NULL, &err)
	      == NULL);
	CHECK_STR_CONTAINS(err.msg, "twice");
	CHECK(design_fit(base, (const char *[]){ "name" }, 1, &m, &ctl, NULL, &err) == NULL);
	/* the steering ratio does not enter the road-wheel response */
	CHECK(design_fit(base, (const char *[]){ "roll_stiffness", "steering_ratio" }, 2, &m,
	                 &ctl, NULL, &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "steering_ratio does not change the model's response");
	/* a key at 0 cannot be scaled by its start */
	CHECK(design_fit(base, (const char *[]){ "product_inertia_xz" }, 1, &m, &ctl, NULL,
	                 &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "is 0 in the config");
	m.n = 1;
	CHECK(design_fit(base, keys, 3, &m, &ctl, NULL, &err) == NULL);
	CHECK_STR_CONTAINS(err.msg, "cannot fit");
	config_free(t);
}

int
main(void)
{
	zmp_err err;

	base = config_load(EX "gmc2500-unladen.cfg", &err);
	if (base == NULL) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	test_sensitivity();
	test_one_sided();
	test_words();
	test_optimise();
	test_start_outside();
	test_fit();
	config_free(base);
	return check_done("test_design");
}
