#include "batch/batch.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomicfile.h"
#include "batch/traceout.h"
#include "export/export.h"
#include "core/config.h"
#include "core/results.h"
#include "core/sweep.h"

static int
fail(const zmp_err *e)
{
	fprintf(stderr, "zmptui: %s\n", e->msg);
	return e->cls == ZMP_ECOMPUTE ? 1 : 2;
}

/* --set KEY=VALUE...: the value may carry a unit ("mass=2600 kg").  All
 * edits are validated together, as if they had been written in the file. */
static int
apply_sets(zmp_config *c, const char *const *args, int n, zmp_err *err)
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
 * *SP (the caller frees it) for a trace. */
static int
sweep_vehicle(const zmp_config *c, int c_is_base, const zmp_batch_options *o, int run,
              zmp_vehicle_result *out, zmp_sweep **sp, zmp_err *err)
{
	zmp_sweep *s = sweep_new(config_vehicle(c), config_test(c), config_path(c), err);
	int rc = 0;

	*sp = s;
	if (s == NULL)
		return zmp_err_prefix(err, "%s%s", config_path(c),
		                      c_is_base && o->nsets ? " with --set" : "");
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
	if (sweep_trace(s, f, EXPORT_TRACE_SAMPLES, out, err) != 0)
		return zmp_err_prefix(err, "%s: --trace", config_path(c));
	return 0;
}

/* The export's outcome on stderr; returns the exit status it implies. */
static int
report_export(const export_report *rep)
{
	if (rep->render_failed) {
		fprintf(stderr, "zmptui: %s: scripts and data written, rendering failed: %s\n",
		        rep->dir, rep->note);
		return 1;
	}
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
		return output_check(fp, o->format, res);
	if (o->trace)
		return traceout_write(fp, o->format, res, bt, vt);
	return output_results(fp, o->format, res);
}

int
batch_run(const zmp_batch_options *o)
{
	zmp_config *base = NULL, *var = NULL;
	zmp_sweep *bs = NULL, *vs = NULL;
	zmp_results res;
	zmp_trace bt, vt;
	zmp_err err;
	int status = 0, run, want_trace;
	char what[256];

	memset(&res, 0, sizeof res);
	memset(&bt, 0, sizeof bt);
	memset(&vt, 0, sizeof vt);
	zmp_err_clear(&err);
	zmp_core_init();
	/* --trace alone needs no sweep; an export does */
	run = !o->check && (!o->trace || o->export_dir);
	want_trace = !o->check && (o->trace || o->export_dir);

	/* refuse a full export folder now, not after the sweep */
	if (o->export_dir && export_check_target(o->export_dir, o->force, &err) != 0)
		return fail(&err);
	base = config_load(o->load, &err);
	if (base == NULL)
		return fail(&err);
	if (apply_sets(base, o->sets, o->nsets, &err) != 0) {
		status = fail(&err);
		goto out;
	}
	if (o->variant) {
		var = config_load(o->variant, &err);
		if (var == NULL) {
			status = fail(&err);
			goto out;
		}
	}
	if (sweep_vehicle(base, 1, o, run, &res.baseline, &bs, &err) != 0) {
		status = fail(&err);
		goto out;
	}
	if (var) {
		res.has_variant = 1;
		if (sweep_vehicle(var, 0, o, run, &res.variant, &vs, &err) != 0) {
			res.has_variant = 0;
			status = fail(&err);
			goto out;
		}
		if (run && results_delta(&res.baseline, &res.variant, &res.delta) != 0) {
			zmp_err_set(&err, ZMP_ESYSTEM, "out of memory");
			status = fail(&err);
			goto out;
		}
	}
	if (run && !output_results_finite(&res, what, sizeof what)) {
		zmp_err_set(&err, ZMP_ECOMPUTE, "%s", what);
		status = fail(&err);
		goto out;
	}
	if (want_trace) {
		/* by default where the wheel comes closest to lifting */
		double f = o->trace ? o->trace_hz : res.baseline.metrics.critical_freq_hz;
		if (trace_vehicle(bs, base, f, &bt, &err) != 0 ||
		    (var && trace_vehicle(vs, var, f, &vt, &err) != 0)) {
			status = fail(&err);
			goto out;
		}
	}
	if (o->export_dir) {
		export_options eo;
		export_report rep;
		memset(&eo, 0, sizeof eo);
		eo.dir = o->export_dir;
		eo.force = o->force;
		eo.render = 1;
		if (export_write(&eo, &res, &bt, var ? &vt : NULL, &rep, &err) != 0) {
			status = fail(&err);
			goto out;
		}
		status = report_export(&rep);
		if (status != 0)
			goto out;   /* exit 1 prints nothing (SPEC 7) */
	}

	if (o->output) {
		atomic_file *af = atomic_open(o->output, &err);
		if (af == NULL) {
			status = fail(&err);
			goto out;
		}
		errno = 0;
		if (print_to(atomic_stream(af), o, &res, &bt, var ? &vt : NULL) != 0) {
			int e = errno ? errno : EIO;   /* before abort's calls change it */
			atomic_abort(af);
			zmp_err_set(&err, ZMP_ESYSTEM, "%s: cannot write: %s", o->output, strerror(e));
			status = fail(&err);
		} else if (atomic_commit(af, &err) != 0) {
			status = fail(&err);
		}
	} else {
		errno = 0;
		if (print_to(stdout, o, &res, &bt, var ? &vt : NULL) != 0 || fflush(stdout) != 0) {
			zmp_err_set(&err, ZMP_ESYSTEM, "standard output: cannot write: %s",
			            strerror(errno ? errno : EIO));
			status = fail(&err);
		}
	}
out:
	results_trace_free(&bt);
	results_trace_free(&vt);
	sweep_free(vs);
	sweep_free(bs);
	results_free(&res);
	config_free(var);
	config_free(base);
	return status;
}
