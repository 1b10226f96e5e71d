#include "batch/batch.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch/measured_run.h"
#include "batch/traceout.h"
#include "core/analysis/analysis.h"
#include "core/base/atomicfile.h"
#include "core/config/config.h"
#include "core/base/datadir.h"
#include "core/analysis/results.h"
#include "core/analysis/sweep.h"
#include "export/export.h"
#include "report/manoeuvre_out.h"
#include "report/results_out.h"

int
batch_fail(const zmp_err *e)
{
	fprintf(stderr, "zmptui: %s\n", e->msg);
	return e->cls == ZMP_ECOMPUTE ? 1 : 2;
}

#define fail batch_fail

/* --set KEY=VALUE...: the value may carry a unit ("mass=2600 kg").  All
 * edits are validated together, as if they had been written in the file. */
int
batch_apply_sets(zmp_config *c, const char *const *args, int n, zmp_err *err)
{
	char **keys = calloc(n > 0 ? n : 1, sizeof *keys);
	const char **vals = calloc(n > 0 ? n : 1, sizeof *vals);
	int i, rc = 0;

	if (keys == NULL || vals == NULL)
		rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (i = 0; rc == 0 && i < n; i++) {
		const char *eq = strchr(args[i], '=');
		if (eq == NULL || eq == args[i]) {
			rc = zmp_err_set(err, ZMP_EINPUT, "--set %s: expected KEY=VALUE", args[i]);
			break;
		}
		keys[i] = strndup(args[i], (size_t)(eq - args[i]));
		vals[i] = eq + 1;
		if (keys[i] == NULL)
			rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	if (rc == 0 && n > 0 &&
	    config_set_many(c, (const char *const *)keys, vals, n, err) != 0)
		rc = zmp_err_prefix(err, "--set");
	for (i = 0; keys && i < n; i++)
		free(keys[i]);
	free(keys);
	free(vals);
	return rc;
}

/* Build (and with RUN, simulate) one vehicle's results; the sweep is kept in
 * *SP (the caller frees it) for a trace.  WITH says how --set reached C
 * ("" when it did not), for messages. */
static int
sweep_vehicle(const zmp_config *c, const char *with, const zmp_batch_options *o, int run,
              zmp_vehicle_result *out, zmp_sweep **sp, zmp_err *err)
{
	zmp_sweep *s = sweep_new(config_vehicle(c), config_test(c), config_path(c), err);
	int rc = 0;

	*sp = s;
	if (s == NULL)
		return zmp_err_prefix(err, "%s%s", config_path(c), with);
	if (run)
		rc = sweep_run(s, o->nthreads, err);
	if (rc == 0 && sweep_snapshot(s, out) != 0)
		rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	if (rc != 0 && run && err->cls == ZMP_ECOMPUTE)
		zmp_err_prefix(err, "%s", config_path(c));
	return rc;
}

static int
trace_vehicle(zmp_sweep *s, const zmp_config *c, double f, zmp_trace *out, zmp_err *err)
{
	if (f == 0) {   /* --trace chirp (doc/output.md §3) */
		if (sweep_chirp_trace(s, out, err) != 0)
			return zmp_err_prefix(err, "%s: --trace chirp", config_path(c));
		return 0;
	}
	if (sweep_trace(s, f, EXPORT_TRACE_SAMPLES, out, err) != 0)
		return zmp_err_prefix(err, "%s: --trace", config_path(c));
	return 0;
}

static int
report_export(const struct export_report *rep)
{
	if (rep->note[0])
		fprintf(stderr, "zmptui: %s: %s\n", rep->dir, rep->note);
	return 0;
}

/* Print what was asked for (results, --check values or the trace) to FP. */
static int
print_to(FILE *fp, const zmp_batch_options *o, const zmp_results *res,
         const zmp_trace *bt, const zmp_trace *vt)
{
	if (o->check)
		return report_check(fp, o->format, res);
	if (o->trace)
		return traceout_write(fp, o->format, res, bt, vt);
	if (o->manoeuvre || o->tip_up || o->fmvss126)
		return report_manoeuvre(fp, o->format, res);
	return report_results(fp, o->format, res);
}

/* What one batch run holds; batch_run frees it all. */
typedef struct run {
	zmp_config *base, *var;
	int var_follows;          /* the variant follows the baseline's --set */
	zmp_sweep *bs, *vs;
	zmp_results res;
	zmp_trace bt, vt;
} run;

/* The configs, --set applied to the baseline.  0 or -1 (ERR). */
static int
load_configs(run *b, const zmp_batch_options *o, zmp_err *err)
{
	b->base = config_load(o->load, err);
	if (b->base == NULL)
		return -1;
	if (batch_apply_sets(b->base, o->sets, o->nsets, err) != 0)
		return -1;
	if (o->variant) {
		b->var = config_load(o->variant, err);
		if (b->var == NULL)
			return -1;
	}
	/* A variant that includes the baseline's file sees the baseline's
	 * edited values for the keys it does not set itself, as in the
	 * designer, so its comparison can be reproduced from the shell
	 * (doc/output.md §2).  Without --set it would see the same values. */
	if (b->var && o->nsets > 0) {
		int rc = config_rebase(b->var, b->base, err);
		if (rc < 0)
			return zmp_err_prefix(err, "%s with the baseline's --set",
			                      config_path(b->var));
		b->var_follows = rc == 1;
	}
	return 0;
}

/* Both sweeps (simulated with SIMULATE) and their delta, all finite.
 * 0 or -1 (ERR). */
static int
sweep_both(run *b, const zmp_batch_options *o, int simulate, zmp_err *err)
{
	char what[256];

	if (sweep_vehicle(b->base, o->nsets ? " with --set" : "", o, simulate,
	                  &b->res.baseline, &b->bs, err) != 0)
		return -1;
	if (b->var) {
		b->res.has_variant = 1;
		if (sweep_vehicle(b->var, b->var_follows ? " with the baseline's --set" : "", o,
		                  simulate, &b->res.variant, &b->vs, err) != 0) {
			b->res.has_variant = 0;
			return -1;
		}
		if (simulate && results_delta(&b->res.baseline, &b->res.variant, &b->res.delta) != 0)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	if (simulate && !report_results_finite(&b->res, what, sizeof what))
		return zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
	return 0;
}

int
batch_export(const zmp_batch_options *o, const zmp_config *base, const zmp_config *var,
             const zmp_results *res, const zmp_trace *bt, const zmp_trace *vt,
             zmp_err *err)
{
	export_options eo;
	export_report rep;

	memset(&eo, 0, sizeof eo);
	eo.dir = o->export_dir;
	eo.force = o->force;
	eo.render = 1;
	eo.config[0] = base;   /* baseline.cfg, variant.cfg: the values used */
	eo.config[1] = var;
	if (export_write(&eo, res, bt, vt, &rep, err) != 0) {
		/* a refusal is exit 2; a failure while the folder was being written
		 * (a full disk, gnuplot) is the export's own, exit 1 (doc/output.md §2) */
		fail(err);
		return rep.began ? 1 : 2;
	}
	return report_export(&rep);
}

int
batch_emit(const zmp_batch_options *o, batch_print_fn print, const void *ctx, zmp_err *err)
{
	if (o->output) {
		atomic_file *af = atomic_open(o->output, err);
		if (af == NULL)
			return fail(err);
		errno = 0;
		if (print(atomic_stream(af), o, ctx) != 0) {
			int e = errno ? errno : EIO;   /* before abort's calls change it */
			atomic_abort(af);
			zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot write: %s", o->output, strerror(e));
			return fail(err);
		}
		return atomic_commit(af, err) != 0 ? fail(err) : 0;
	}
	errno = 0;
	if (print(stdout, o, ctx) != 0 || fflush(stdout) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "standard output: cannot write: %s",
		            strerror(errno ? errno : EIO));
		return fail(err);
	}
	return 0;
}

/* batch_emit's printer for a run: what print_to prints of it */
static int
print_run(FILE *fp, const zmp_batch_options *o, const void *ctx)
{
	const run *b = ctx;

	return print_to(fp, o, &b->res, &b->bt, b->var ? &b->vt : NULL);
}

/* The family's steers: --amplitudes, else the baseline's [test] amplitudes
 * when the output holds a family (JSON, or an export's family.gp; TSV and
 * CSV are one table).  1 if there is a family to run. */
static int
family_amplitudes(const run *b, const zmp_batch_options *o, const double **amp, int *n)
{
	const zmp_numlist *l = &config_test(b->base)->amplitudes;

	*amp = o->amplitudes;
	*n = o->namplitudes;
	if (*n == 0 && l->n > 0 && (o->format == ZMP_FMT_JSON || o->export_dir)) {
		*amp = l->v;
		*n = l->n;
	}
	return *n > 0;
}

/* --critical and --amplitudes (doc/physics.md §12): the critical steer of
 * both vehicles, and the baseline's family.  0 or -1 (ERR). */
static int
run_amplitudes(run *b, const zmp_batch_options *o, zmp_err *err)
{
	char what[256];
	const double *amp;
	int namp;

	if (o->critical) {
		if (analysis_critical(b->bs, o->nthreads, NULL, NULL, NULL, err) != 0 ||
		    (b->vs && analysis_critical(b->vs, o->nthreads, NULL, NULL, NULL, err) != 0))
			return -1;
		results_free(&b->res);
		b->res.has_variant = b->vs != NULL;
		if (sweep_snapshot(b->bs, &b->res.baseline) != 0 ||
		    (b->vs && sweep_snapshot(b->vs, &b->res.variant) != 0) ||
		    (b->vs && results_delta(&b->res.baseline, &b->res.variant, &b->res.delta) != 0))
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	if (family_amplitudes(b, o, &amp, &namp)) {
		b->res.family = calloc((size_t)namp, sizeof *b->res.family);
		if (b->res.family == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		b->res.nfamily = namp;
		if (analysis_family(config_vehicle(b->base), config_test(b->base),
		                    config_path(b->base), amp, namp,
		                    o->nthreads, NULL, NULL, NULL, b->res.family, err) != 0)
			return zmp_err_prefix(err, "%s", config_path(b->base));
	}
	if (!report_results_finite(&b->res, what, sizeof what))
		return zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
	return 0;
}

/* Load, sweep, trace, export, print: each step's failure ends the run. */
static int
run_steps(run *b, const zmp_batch_options *o, zmp_err *err)
{
	/* --trace alone needs no sweep; an export does */
	int simulate = !o->check && (!o->trace || o->export_dir);
	int want_trace = !o->check && (o->trace || o->export_dir);
	int status;

	if (load_configs(b, o, err) != 0)
		return fail(err);
	if ((o->manoeuvre || o->tip_up || o->fmvss126) && !o->export_dir)   /* no sweep (manoeuvre_run.c) */
		return batch_manoeuvres(b->base, b->var, o, &b->res, err) != 0 ? fail(err)
		       : batch_emit(o, print_run, b, err);
	if (sweep_both(b, o, simulate, err) != 0)
		return fail(err);
	if (simulate && (o->critical || o->namplitudes
	                 || config_test(b->base)->amplitudes.n > 0)
	    && run_amplitudes(b, o, err) != 0)
		return fail(err);
	if (simulate && o->measured && batch_measured(&b->res, b->base, o->measured, err) != 0)
		return fail(err);
	if (want_trace) {
		/* by default where the wheel comes closest to lifting */
		double f = o->trace ? o->trace_hz : b->res.baseline.metrics.critical_freq_hz;
		if (o->trace_chirp)
			f = 0;   /* the record (never with --export) */
		else if (!(f > 0))   /* --critical found no lift anywhere: the lowest frequency */
			f = b->res.baseline.points[0].freq_hz;
		if (trace_vehicle(b->bs, b->base, f, &b->bt, err) != 0 ||
		    (b->var && trace_vehicle(b->vs, b->var, f, &b->vt, err) != 0))
			return fail(err);
	}
	if (o->manoeuvre && batch_manoeuvres(b->base, b->var, o, &b->res, err) != 0)
		return fail(err);   /* the export's manoeuvre.gp; printed as without it */
	if (o->export_dir) {
		status = batch_export(o, b->base, b->var, &b->res, &b->bt,
		                      b->var ? &b->vt : NULL, err);
		if (status != 0)
			return status;   /* exit 1 prints nothing (doc/output.md §2) */
	}
	return batch_emit(o, print_run, b, err);
}

int
batch_run(const zmp_batch_options *o)
{
	run b;
	zmp_err err;
	int status;

	memset(&b, 0, sizeof b);
	zmp_err_clear(&err);
	zmp_core_init();
	/* refuse a full export folder now, not after the sweep */
	if (o->export_dir && export_check_target(o->export_dir, o->force, &err) != 0)
		return fail(&err);
	status = run_steps(&b, o, &err);
	results_trace_free(&b.bt);
	results_trace_free(&b.vt);
	sweep_free(b.vs);
	sweep_free(b.bs);
	results_free(&b.res);
	config_free(b.var);
	config_free(b.base);
	return status;
}

int
batch_list_keys(const char *load)
{
	char path[PATH_MAX];
	zmp_config *c;
	zmp_err err;
	int i, n;

	zmp_err_clear(&err);
	if (load == NULL) {
		/* every file has these; only payload keys need a file */
		if (zmp_example_path("gmc2500-unladen.cfg", path, sizeof path) != 0) {
			fputs("zmptui: --list-keys: the bundled examples are not installed: "
			      "give --load FILE\n", stderr);
			return 2;
		}
		load = path;
	}
	c = config_load(load, &err);
	if (c == NULL)
		return fail(&err);
	n = config_nkeys(c);
	for (i = 0; i < n; i++) {
		zmp_keyinfo ki;
		if (config_key_at(c, i, &ki) == 0)
			printf("%s\n", ki.key);
	}
	config_free(c);
	if (fflush(stdout) != 0 || ferror(stdout)) {
		fprintf(stderr, "zmptui: standard output: cannot write: %s\n",
		        strerror(errno ? errno : EIO));
		return 2;
	}
	return 0;
}
