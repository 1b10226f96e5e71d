#include "batch.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomicfile.h"
#include "config.h"
#include "results.h"
#include "sweep.h"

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

/* Build (and with RUN, simulate) one vehicle's results. */
static int
sweep_vehicle(const zmp_config *c, int c_is_base, const zmp_batch_options *o, int run,
              zmp_vehicle_result *out, zmp_err *err)
{
	zmp_sweep *s = sweep_new(config_vehicle(c), config_test(c), config_path(c), err);
	int rc = 0;

	if (s == NULL)
		return zmp_err_prefix(err, "%s%s", config_path(c),
		                      c_is_base && o->nsets ? " with --set" : "");
	if (run)
		rc = sweep_run(s, o->nthreads, err);
	if (rc == 0 && sweep_snapshot(s, out) != 0)
		rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	sweep_free(s);
	if (rc != 0 && run && err->cls == ZMP_ECOMPUTE)
		zmp_err_prefix(err, "%s", config_path(c));
	return rc;
}

int
batch_run(const zmp_batch_options *o)
{
	zmp_config *base = NULL, *var = NULL;
	zmp_results res;
	zmp_err err;
	int status = 0;
	char what[256];

	memset(&res, 0, sizeof res);
	zmp_err_clear(&err);
	zmp_core_init();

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
	if (sweep_vehicle(base, 1, o, !o->check, &res.baseline, &err) != 0) {
		status = fail(&err);
		goto out;
	}
	if (var) {
		res.has_variant = 1;
		if (sweep_vehicle(var, 0, o, !o->check, &res.variant, &err) != 0) {
			res.has_variant = 0;
			status = fail(&err);
			goto out;
		}
		if (!o->check && results_delta(&res.baseline, &res.variant, &res.delta) != 0) {
			zmp_err_set(&err, ZMP_ESYSTEM, "out of memory");
			status = fail(&err);
			goto out;
		}
	}
	if (!o->check && !output_results_finite(&res, what, sizeof what)) {
		zmp_err_set(&err, ZMP_ECOMPUTE, "%s", what);
		status = fail(&err);
		goto out;
	}

	if (o->output) {
		atomic_file *af = atomic_open(o->output, &err);
		int wr;
		if (af == NULL) {
			status = fail(&err);
			goto out;
		}
		wr = o->check ? output_check(atomic_stream(af), o->format, &res)
		              : output_results(atomic_stream(af), o->format, &res);
		if (wr != 0) {
			atomic_abort(af);
			zmp_err_set(&err, ZMP_ESYSTEM, "%s: write error", o->output);
			status = fail(&err);
		} else if (atomic_commit(af, &err) != 0) {
			status = fail(&err);
		}
	} else {
		int wr = o->check ? output_check(stdout, o->format, &res)
		                  : output_results(stdout, o->format, &res);
		if (wr != 0 || fflush(stdout) != 0) {
			zmp_err_set(&err, ZMP_ESYSTEM, "standard output: write error");
			status = fail(&err);
		}
	}
out:
	results_free(&res);
	config_free(var);
	config_free(base);
	return status;
}
