/* design_run.c - see design_run.h. */
#include "batch/design_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/config/config.h"
#include "core/analysis/design.h"
#include "core/base/err.h"
#include "core/analysis/results.h"
#include "core/analysis/sweep.h"
#include "export/export.h"
#include "report/design_out.h"
#include "report/results_out.h"
#include "report/version.h"

#define fail batch_fail

static int
refuse(const char *msg)
{
	fprintf(stderr, "zmptui: %s\n", msg);
	return 2;
}

int
design_check_options(const design_options *d, const zmp_batch_options *bo)
{
	if (!d->given)
		return -1;
	if (d->optimise && d->nfrees == 0)
		return refuse("--optimise needs at least one --free KEY=LO..HI");
	if (d->fit && !bo->measured)
		return refuse("--fit needs --measured LOG.csv");
	if (d->max_iter && design_parse_iterations(d->max_iter, NULL) != 0) {
		fprintf(stderr, "zmptui: --max-iterations: expected a whole number from 1 to "
		        "%d, got '%s'\n", DESIGN_MAX_ITER, d->max_iter);
		return 2;
	}
	return -1;
}

/* What one design run holds; design_batch frees it all. */
typedef struct drun {
	zmp_config *base, *best;
	zmp_results res;          /* res.design: the analysis's block */
	design_problem p;
} drun;

/* The keys the variant sets: the --set keys and the analysis's. */
static int
variant_keys(const zmp_batch_options *bo, const char (*akeys)[ZMP_NAME_MAX + 32], int na,
             size_t stride, const char **keys, char (*buf)[ZMP_NAME_MAX + 32])
{
	int i, j, n = 0;

	for (i = 0; i < na; i++)
		keys[n++] = (const char *)akeys + (size_t)i * stride;
	for (i = 0; i < bo->nsets && n < 64; i++) {
		const char *eq = strchr(bo->sets[i], '=');
		int dup = 0;
		snprintf(buf[i], sizeof buf[i], "%.*s", (int)(eq - bo->sets[i]), bo->sets[i]);
		for (j = 0; j < n; j++)
			dup |= strcmp(keys[j], buf[i]) == 0;
		if (!dup)
			keys[n++] = buf[i];
	}
	return n;
}

/* "made by ..." lines for the variant's head. */
static void
how_text(char *buf, size_t len, const zmp_batch_options *bo, const design_options *d,
         const char *what)
{
	char date[32];
	time_t now = time(NULL);
	size_t n;
	int i;

	strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&now));
	n = (size_t)snprintf(buf, len, "Made by zmptui %s on %s: %s of %s\n",
	                     report_version(), date, what, bo->load);
	for (i = 0; i < bo->nsets && n < len; i++)
		n += (size_t)snprintf(buf + n, len - n, "  --set %s\n", bo->sets[i]);
	if (d->optimise && n < len) {
		n += (size_t)snprintf(buf + n, len - n, "  --optimise %s", d->optimise);
		for (i = 0; i < d->nfrees && n < len; i++)
			n += (size_t)snprintf(buf + n, len - n, " --free %s", d->frees[i]);
		for (i = 0; i < d->nconstraints && n < len; i++)
			n += (size_t)snprintf(buf + n, len - n, " --constraint '%s'",
			                      d->constraints[i]);
		if (d->band && n < len)
			n += (size_t)snprintf(buf + n, len - n, " --band %s", d->band);
	}
	if (d->fit && n < len)
		snprintf(buf + n, len - n, "  --fit %s --measured %s", d->fit, bo->measured);
	(void)n;
}

static int
run_optimise(drun *r, const design_options *d, const zmp_batch_options *bo, zmp_err *err)
{
	design_ctl ctl = { 1, bo->nthreads, NULL, NULL, NULL, 0 };
	zmp_optimisation *o;
	int i;

	if (design_parse_objective(&r->p, d->optimise, err) != 0)
		return -1;
	for (i = 0; i < d->nfrees; i++)
		if (design_parse_free(&r->p, r->base, d->frees[i], err) != 0)
			return -1;
	for (i = 0; i < d->nconstraints; i++)
		if (design_parse_constraint(&r->p, d->constraints[i], err) != 0)
			return -1;
	if (d->band && design_parse_band(&r->p, d->band, err) != 0)
		return -1;
	o = design_optimise(r->base, &r->p, &ctl, &r->best, err);
	if (o == NULL)
		return -1;
	r->res.design->opt = o;
	if (!o->feasible) {
		char at[512] = "";
		size_t n = 0;
		for (i = 0; i < o->nfree && n < sizeof at; i++)
			n += (size_t)snprintf(at + n, sizeof at - n, "%s%s=%.12g", i ? ", " : "",
			                      o->free[i].key, o->optimum[i]);
		if (!isfinite(o->violation))
			return zmp_err_set(err, ZMP_ECOMPUTE, "--optimise: the engine refused every "
			                   "parameter set tried (%d evaluations)", o->evaluations);
		return zmp_err_set(err, ZMP_ECOMPUTE, "--optimise: infeasible: no point within "
		                   "the bounds meets the constraints; least violation %.6g "
		                   "(relative, summed over the constraints) at %s after %d "
		                   "evaluations", o->violation, at, o->evaluations);
	}
	return 0;
}

static int
run_fit(drun *r, const design_options *d, const zmp_batch_options *bo, zmp_err *err)
{
	design_ctl ana = { 0, bo->nthreads, NULL, NULL, NULL, 0 };
	char keybuf[1024], *keys[DESIGN_MAX_FREE + 1], *save = NULL, *k;
	zmp_fit *fit;
	int n = 0, i;

	snprintf(keybuf, sizeof keybuf, "%s", d->fit);
	for (k = strtok_r(keybuf, ",", &save); k && n <= DESIGN_MAX_FREE;
	     k = strtok_r(NULL, ",", &save))
		keys[n++] = k;
	if (n == 0)
		return zmp_err_set(err, ZMP_EINPUT, "--fit: expected KEY[,KEY...]");
	if (d->max_iter && design_parse_iterations(d->max_iter, &ana.max_iter) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "--max-iterations: '%s'", d->max_iter);
	fit = design_fit_log(r->base, (const char *const *)keys, n, bo->measured, &ana,
	                     &r->best, err);
	if (fit == NULL)
		return -1;
	r->res.design->fit = fit;
	if (!fit->converged) {
		char at[512] = "";
		size_t len = 0;
		for (i = 0; i < fit->nkeys && len < sizeof at; i++)
			len += (size_t)snprintf(at + len, sizeof at - len, "%s%s=%.12g", i ? ", " : "",
			                        fit->keys[i], fit->value[i]);
		return zmp_err_set(err, ZMP_ECOMPUTE, "--fit: did not converge in %d iteration%s; "
		                   "the last estimate: %s", fit->iterations,
		                   fit->iterations == 1 ? "" : "s", at);
	}
	return 0;
}

/* The analysis asked for, into R->d.  0 or -1 (ERR). */
static int
run_analysis(drun *r, const design_options *d, const zmp_batch_options *bo, zmp_err *err)
{
	design_ctl ctl = { d->simulated, bo->nthreads, NULL, NULL, NULL, 0 };

	r->res.design = calloc(1, sizeof *r->res.design);
	if (r->res.design == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	if (d->sensitivity) {
		r->res.design->sens = design_sensitivity(r->base, &ctl, err);
		return r->res.design->sens ? 0 : -1;
	}
	if (d->optimise)
		return run_optimise(r, d, bo, err);
	return run_fit(r, d, bo, err);
}

static int
write_variant(drun *r, const design_options *d, const zmp_batch_options *bo, zmp_err *err)
{
	const char *keys[DESIGN_MAX_FREE + 64];
	char setkeys[64][ZMP_NAME_MAX + 32], how[4096];
	int n = 0;

	if (d->optimise)
		n = variant_keys(bo, (const char (*)[ZMP_NAME_MAX + 32])r->res.design->opt->free[0].key, r->p.nfree,
		                 sizeof r->res.design->opt->free[0], keys, setkeys);
	else
		n = variant_keys(bo, (const char (*)[ZMP_NAME_MAX + 32])r->res.design->fit->keys[0],
		                 r->res.design->fit->nkeys, sizeof r->res.design->fit->keys[0], keys, setkeys);
	how_text(how, sizeof how, bo, d, d->optimise ? "the optimum" : "the fit");
	if (design_write_variant(r->base, r->best, keys, n, how, d->write_variant, err) != 0)
		return -1;
	if (r->res.design->opt)
		snprintf(r->res.design->opt->variant_file, sizeof r->res.design->opt->variant_file, "%s",
		         d->write_variant);
	return 0;
}

/* batch_emit's printer: JSON the whole results, TSV/CSV the analysis's
 * table (CTX: the zmp_results) */
static int
print_to(FILE *fp, const zmp_batch_options *bo, const void *ctx)
{
	const zmp_results *res = ctx;

	if (bo->format == ZMP_FMT_JSON)
		return report_results(fp, bo->format, res);
	return report_design_table(fp, bo->format, res->design);
}

static int
run_steps(drun *r, const design_options *d, const zmp_batch_options *bo, zmp_err *err)
{
	design_ctl full = { 1, bo->nthreads, NULL, NULL, NULL, 0 };
	char what[256];

	r->base = config_load(bo->load, err);
	if (r->base == NULL || batch_apply_sets(r->base, bo->sets, bo->nsets, err) != 0)
		return fail(err);
	if (run_analysis(r, d, bo, err) != 0)
		return fail(err);
	/* the baseline block of the JSON is the ordinary full sweep */
	if (design_evaluate(r->base, &full, &r->res.baseline, err) != 0)
		return fail(err);
	if (!report_results_finite(&r->res, what, sizeof what)) {
		zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
		return fail(err);
	}
	if (d->write_variant && write_variant(r, d, bo, err) != 0)
		return fail(err);
	if (bo->export_dir) {
		/* the baseline's export with the analysis's plots (tornado,
		 * history, fit) */
		int status = batch_export(bo, r->base, NULL, &r->res, NULL, NULL, err);
		if (status != 0)
			return status;
	}
	return batch_emit(bo, print_to, &r->res, err);
}

int
design_batch(const design_options *d, const zmp_batch_options *bo)
{
	drun r;
	zmp_err err;
	int status;

	memset(&r, 0, sizeof r);
	zmp_err_clear(&err);
	zmp_core_init();
	/* refuse a full export folder now, not after the analysis */
	if (bo->export_dir && export_check_target(bo->export_dir, bo->force, &err) != 0)
		return fail(&err);
	status = run_steps(&r, d, bo, &err);
	results_free(&r.res);
	config_free(r.best);
	config_free(r.base);
	return status;
}
