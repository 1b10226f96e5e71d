/* tyre_run.c - --tyre-curve: each axle's tyre over slip (doc/output.md §10).
 * No sweep: the config is loaded (with --set), its tyres evaluated by the
 * core (tyrecurve.h) and the curves printed through report/tyre_out.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "batch/batch.h"
#include "core/config/config.h"
#include "core/model/tyrecurve.h"
#include "core/base/units.h"
#include "report/tyre_out.h"

static int
print_curves(FILE *fp, const zmp_batch_options *o, const void *ctx)
{
	return report_tyre_curves(fp, o->format, ctx);
}

int
batch_tyre_curve(const zmp_batch_options *o)
{
	zmp_config *c;
	zmp_tyre_curves tc = { 0, NULL };
	zmp_err err;
	int status;

	zmp_err_clear(&err);
	c = config_load(o->load, &err);
	if (c == NULL)
		return batch_fail(&err);
	if (batch_apply_sets(c, o->sets, o->nsets, &err) != 0
	    || tyre_curves(config_vehicle(c), o->nfz ? o->fz : NULL, o->nfz,
	                   o->ncamber ? o->camber : NULL, o->ncamber, &tc, &err) != 0) {
		config_free(c);
		return batch_fail(&err);
	}
	{
		/* a curve the formula cannot evaluate (a file whose numbers
		 * overflow it) is a failed computation, not a write error */
		int i, k;
		for (i = 0; i < tc.n; i++)
			for (k = 0; k < ZMP_TC_NPTS; k++)
				if (!isfinite(tc.c[i].fy[k])) {
					zmp_err_set(&err, ZMP_ECOMPUTE, "--tyre-curve: the %s tyre's "
					    "force is not finite at %.6g N, %g deg of slip",
					    report_axle_name(tc.c[i].axle), tc.c[i].fz,
					    tc.c[i].slip[k] / ZMP_DEG);
					tyre_curves_free(&tc);
					config_free(c);
					return batch_fail(&err);
				}
	}
	status = batch_emit(o, print_curves, &tc, &err);
	tyre_curves_free(&tc);
	config_free(c);
	return status;
}

/* One --fz or --camber list: numbers with an optional unit each (N, deg
 * without one), comma-separated. */
int
batch_tyre_list(const char *opt, const char *arg, double *out, int max)
{
	int camber = strcmp(opt, "camber") == 0, n = 0;
	const char *p = arg;

	while (*p != '\0') {
		char item[64], unit[ZMP_UNIT_MAX], msg[256];
		const char *e = strchr(p, ',');
		size_t len = e ? (size_t)(e - p) : strlen(p);
		double v;
		if (len == 0 || len >= sizeof item || n >= max) {
			fprintf(stderr, "zmptui: --%s: '%s' is not a list of at most %d %s\n", opt,
			        arg, max, camber ? "cambers (deg)" : "loads (N)");
			return -1;
		}
		memcpy(item, p, len);
		item[len] = '\0';
		if (units_parse(item, camber ? ZMP_Q_ANGLE : ZMP_Q_FORCE, camber ? ZMP_DEG : 1.0,
		                &v, unit, sizeof unit, msg, sizeof msg) != 0
		    || (camber ? !(v >= -30 * ZMP_DEG && v <= 30 * ZMP_DEG)
		               : !(v > 0 && v <= 1e6))) {
			fprintf(stderr, "zmptui: --%s: '%s' is not %s\n", opt, item,
			        camber ? "a camber from -30 to 30 deg" : "a load in (0, 1e6] N");
			return -1;
		}
		out[n++] = v;
		p += len;
		if (*p == ',')
			p++;
		if (*p == '\0' && e != NULL) {
			fprintf(stderr, "zmptui: --%s: '%s' ends with a comma\n", opt, arg);
			return -1;
		}
	}
	if (n == 0) {
		fprintf(stderr, "zmptui: --%s: an empty list\n", opt);
		return -1;
	}
	return n;
}
