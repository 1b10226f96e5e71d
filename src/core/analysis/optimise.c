/* optimise.c - a metric minimised or maximised over free keys within
 * bounds, under metric constraints (design.h, doc/physics.md §17.2).
 *
 * GSL's Nelder-Mead (nmsimplex2) on unbounded variables u, one per free
 * key, x = lo + (hi - lo) (1 + sin u) / 2: every u is a value within the
 * bounds, and the bounds themselves are reachable (a monotone metric's
 * optimum is on one).  Constraints by an exact (L1) penalty: the objective
 * plus PENALTY times the sum of the relative violations, so that for a
 * large enough weight the constrained optimum is the penalised one's with
 * no residual violation (a quadratic penalty always leaves some); the
 * simplex needs no smoothness.  A parameter set the engine refuses
 * (unstable) scores REFUSED. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/design.h"

#define PENALTY 1e4
#define REFUSED 1e12
#define SIZE_TOL 1e-7

typedef struct opt_ctx {
	const zmp_config *base;
	const design_problem *p;
	const design_ctl *ctl;
	zmp_optimisation *o;
	int cap;                      /* history capacity */
	zmp_err err;                  /* the first hard failure */
	int failed, cancelled;
	double best_f, best_x[DESIGN_MAX_FREE];      /* best feasible */
	double least_v, least_x[DESIGN_MAX_FREE];    /* least violation */
	double best_m[DESIGN_MAX_CONSTRAINTS];
} opt_ctx;

static double
to_x(const design_freekey *f, double u)
{
	return f->lo + (f->hi - f->lo) * (1 + sin(u)) / 2;
}

static double
to_u(const design_freekey *f, double x)
{
	double s = 2 * (x - f->lo) / (f->hi - f->lo) - 1;

	return asin(s > 1 ? 1 : s < -1 ? -1 : s);
}

/* Relative violation of K at metric value M (>= 0). */
static double
violation(const design_constraint *k, double m)
{
	double scale = fabs(k->bound) > 1e-9 ? fabs(k->bound) : 1.0;
	double v = k->ge ? k->bound - m : m - k->bound;

	if (!isfinite(m))
		return 1.0;
	return v > 0 ? v / scale : 0;
}

static void
record(opt_ctx *x, double f)
{
	zmp_optimisation *o = x->o;

	if (o->nhistory == x->cap) {
		int cap = x->cap ? 2 * x->cap : 256;
		double *h = realloc(o->history, (size_t)cap * sizeof *h);
		if (h == NULL)
			return;
		o->history = h;
		x->cap = cap;
	}
	o->history[o->nhistory++] = f;
}

/* The objective (sign for min), the total violation and the constraint
 * metrics at X.  0, 1 refused, or -1 on a hard failure (ctx error). */
static int
eval_at(opt_ctx *c, const double *xv, double *obj, double *viol, double *cm)
{
	const design_problem *p = c->p;
	zmp_config *cp = config_dup(c->base);
	zmp_vehicle_result r;
	zmp_err e;
	int i, rc;

	if (cp == NULL) {
		zmp_err_set(&c->err, ZMP_ESYSTEM, "out of memory");
		return -1;
	}
	for (i = 0; i < p->nfree; i++)
		if (design_set_si(cp, p->free[i].key, xv[i], &e) != 0) {
			/* another bound (sprung_mass <= mass, ...) refuses it */
			config_free(cp);
			return 1;
		}
	rc = design_evaluate_band(cp, c->ctl, p->has_band ? p->band : NULL, &r, &e);
	config_free(cp);
	if (rc != 0) {
		if (e.cls == ZMP_EINPUT)
			return 1;
		c->err = e;
		return -1;
	}
	*obj = design_metric(&r, p->metric, p->has_band ? p->band : NULL);
	*viol = 0;
	for (i = 0; i < p->ncons; i++) {
		cm[i] = design_metric(&r, p->cons[i].metric, p->has_band ? p->band : NULL);
		*viol += violation(&p->cons[i], cm[i]);
	}
	results_vehicle_free(&r);
	return isfinite(*obj) ? 0 : 1;
}

static double
penalised(const gsl_vector *u, void *params)
{
	opt_ctx *c = params;
	const design_problem *p = c->p;
	double xv[DESIGN_MAX_FREE], obj = 0, viol = 0, cm[DESIGN_MAX_CONSTRAINTS], f;
	int i, rc;

	if (c->failed || c->cancelled)
		return REFUSED;
	if (c->ctl && c->ctl->cancel && atomic_load(c->ctl->cancel)) {
		c->cancelled = 1;
		return REFUSED;
	}
	for (i = 0; i < p->nfree; i++)
		xv[i] = to_x(&p->free[i], gsl_vector_get(u, (size_t)i));
	rc = eval_at(c, xv, &obj, &viol, cm);
	c->o->evaluations++;
	if (rc < 0) {
		c->failed = 1;
		return REFUSED;
	}
	if (rc > 0) {
		c->o->refused++;
		record(c, NAN);
		return REFUSED;
	}
	if (p->maximise)
		obj = -obj;
	f = obj + PENALTY * viol;
	if (viol == 0 && f < c->best_f) {
		c->best_f = f;
		memcpy(c->best_x, xv, sizeof xv);
		memcpy(c->best_m, cm, sizeof cm);
	}
	if (viol < c->least_v) {
		c->least_v = viol;
		memcpy(c->least_x, xv, sizeof xv);
		if (c->best_f == HUGE_VAL)
			memcpy(c->best_m, cm, sizeof cm);
	}
	/* the history is the objective itself where every constraint is met */
	record(c, viol == 0 ? (p->maximise ? -obj : obj) : NAN);
	if (c->ctl && c->ctl->progress)
		c->ctl->progress(c->ctl->progress_ctx, c->o->evaluations, p->max_evaluations > 0
		                 ? p->max_evaluations : 400 * p->nfree);
	return f;
}

/* Run the simplex from C's start; fills the optimum into the block. */
static int
simplex(opt_ctx *c, int maxev, zmp_err *err)
{
	const design_problem *p = c->p;
	const gsl_multimin_fminimizer_type *T = gsl_multimin_fminimizer_nmsimplex2;
	gsl_multimin_fminimizer *m = gsl_multimin_fminimizer_alloc(T, (size_t)p->nfree);
	gsl_vector *u = gsl_vector_alloc((size_t)p->nfree);
	gsl_vector *step = gsl_vector_alloc((size_t)p->nfree);
	gsl_multimin_function fn = { penalised, (size_t)p->nfree, c };
	int i, status = GSL_CONTINUE;

	if (m == NULL || u == NULL || step == NULL) {
		status = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto done;
	}
	for (i = 0; i < p->nfree; i++) {
		double u0 = to_u(&p->free[i], c->o->start[i]);
		/* a start on a bound: step inwards (sin is flat there) */
		gsl_vector_set(u, (size_t)i, u0);
		gsl_vector_set(step, (size_t)i, u0 > 0 ? -0.6 : 0.6);
	}
	gsl_multimin_fminimizer_set(m, &fn, u, step);
	while (status == GSL_CONTINUE && c->o->evaluations < maxev && !c->failed &&
	       !c->cancelled) {
		if (gsl_multimin_fminimizer_iterate(m) != GSL_SUCCESS)
			break;
		status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(m), SIZE_TOL);
	}
	c->o->converged = status == GSL_SUCCESS;
	status = 0;
done:
	gsl_vector_free(step);
	gsl_vector_free(u);
	gsl_multimin_fminimizer_free(m);
	return status;
}

static void
fill_constraints(opt_ctx *c)
{
	zmp_optimisation *o = c->o;
	int i;

	for (i = 0; i < o->ncons; i++) {
		design_constraint *k = &o->cons[i];
		double scale = fabs(k->bound) > 1e-9 ? fabs(k->bound) : 1.0;
		k->value = c->best_m[i];
		k->active = violation(k, k->value) > 0 ||
		            fabs(k->value - k->bound) <= 1e-3 * scale;
	}
}

zmp_optimisation *
design_optimise(const zmp_config *base, const design_problem *p, const design_ctl *ctl,
                zmp_config **best, zmp_err *err)
{
	zmp_optimisation *o = calloc(1, sizeof *o);
	double obj, viol, cm[DESIGN_MAX_CONSTRAINTS];
	int i, maxev = p->max_evaluations > 0 ? p->max_evaluations : 400 * p->nfree;
	opt_ctx c;

	if (best)
		*best = NULL;
	if (o == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	memset(&c, 0, sizeof c);
	c.base = base;
	c.p = p;
	c.ctl = ctl;
	c.o = o;
	c.best_f = c.least_v = HUGE_VAL;
	snprintf(o->objective, sizeof o->objective, "%s:%s", p->maximise ? "max" : "min",
	         design_metric_name(p->metric));
	o->has_band = p->has_band;
	memcpy(o->band, p->band, sizeof o->band);
	o->nfree = p->nfree;
	memcpy(o->free, p->free, sizeof o->free);
	o->ncons = p->ncons;
	memcpy(o->cons, p->cons, sizeof o->cons);
	if (p->nfree < 1) {
		zmp_err_set(err, ZMP_EINPUT, "--optimise needs at least one --free KEY=LO..HI");
		goto fail;
	}
	for (i = 0; i < p->nfree; i++) {
		const design_freekey *f = &p->free[i];
		if (config_get(base, f->key, &o->start[i]) != 0) {
			char hint[ZMP_NAME_MAX + 64];
			config_key_hint(base, f->key, hint, sizeof hint);
			zmp_err_set(err, ZMP_EINPUT, "--free %s: unknown key%s", f->key, hint);
			goto fail;
		}
		if (o->start[i] < f->lo || o->start[i] > f->hi) {
			zmp_err_set(err, ZMP_EINPUT, "--free %s=%.12g..%.12g: the start %.12g (the "
			            "config's value, SI) is outside the bounds", f->key, f->lo, f->hi,
			            o->start[i]);
			goto fail;
		}
	}
	if (eval_at(&c, o->start, &obj, &viol, cm) != 0) {
		zmp_err_set(err, c.err.cls ? c.err.cls : ZMP_EINPUT, "--optimise: the start: %s",
		            c.err.cls ? c.err.msg : "the objective is not defined there");
		goto fail;
	}
	o->objective_start = obj;
	if (p->has_band && !isfinite(design_metric_banded(p->metric) ? obj : 0)) {
		zmp_err_set(err, ZMP_EINPUT, "--band: no grid point inside");
		goto fail;
	}
	if (simplex(&c, maxev, err) != 0)
		goto fail;
	if (c.failed || c.cancelled) {
		if (c.cancelled)
			zmp_err_set(err, ZMP_ECANCEL, "cancelled");
		else if (err)
			*err = c.err;
		goto fail;
	}
	o->feasible = c.best_f < HUGE_VAL;
	o->violation = o->feasible ? 0 : c.least_v;
	memcpy(o->optimum, o->feasible ? c.best_x : c.least_x, sizeof o->optimum);
	o->objective_value = p->maximise ? -c.best_f : c.best_f;
	if (!o->feasible && eval_at(&c, o->optimum, &obj, &viol, cm) == 0)
		o->objective_value = obj;
	fill_constraints(&c);
	if (best) {
		*best = config_dup(base);
		for (i = 0; *best && i < p->nfree; i++)
			if (design_set_si(*best, p->free[i].key, o->optimum[i], err) != 0) {
				config_free(*best);
				*best = NULL;
				goto fail;
			}
	}
	return o;
fail:
	design_optimisation_free(o);
	return NULL;
}
