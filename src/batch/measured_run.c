/* measured_run.c - the measured log of a batch run (measured_run.h). */
#include "batch/measured_run.h"

#include <stdlib.h>

#include "core/measured/measured.h"

int
batch_measured(zmp_results *res, const zmp_config *c, const char *log, zmp_err *err)
{
	const zmp_vehicle_result *b = &res->baseline;
	double *f = malloc((size_t)(b->npoints > 0 ? b->npoints : 1) * sizeof *f);
	zmp_measured *m = calloc(1, sizeof *m);
	int i, rc;

	if (f == NULL || m == NULL) {
		free(f);
		free(m);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	for (i = 0; i < b->npoints; i++)
		f[i] = b->points[i].freq_hz;
	rc = measured_analyse(log, config_vehicle(c), config_test(c), f, b->npoints, m, err);
	free(f);
	if (rc != 0) {
		free(m);
		return -1;
	}
	res->measured = m;
	return 0;
}
