#include "report/chirp_out.h"

#include "report/columns.h"
#include "report/json.h"
#include "report/number.h"
#include "report/table.h"

int
report_chirp_has(const zmp_vehicle_result *r)
{
	return r->test.excitation == ZMP_EXC_CHIRP;
}

void
report_chirp_test_json(FILE *fp, const zmp_test *t)
{
	if (t->excitation != ZMP_EXC_CHIRP)
		return;
	fprintf(fp, ", \"excitation\": \"%s\", \"sweep\": \"%s\", ",
	        report_excitation_name(t->excitation), report_sweep_name(t->sweep));
	report_json_pair(fp, "sweep_time", t->sweep_time);
	fprintf(fp, ", \"estimator\": \"%s\"", report_estimator_name(t->estimator));
}

void
report_chirp_point_json(FILE *fp, const zmp_point *p)
{
	int k;

	for (k = 0; k < REPORT_NCHIRP; k++) {
		fputs(", ", fp);
		report_json_pair(fp, report_chirp_key(k), report_chirp_value(p, k));
	}
}

void
report_chirp_header(FILE *fp, char sep, const char *prefix)
{
	report_table_header(fp, sep, prefix, report_chirp_key, 0, REPORT_NCHIRP, 1);
}

void
report_chirp_cells(FILE *fp, char sep, const zmp_point *p)
{
	int k;

	for (k = 0; k < REPORT_NCHIRP; k++) {
		if (p)
			report_table_cell(fp, sep, 0, report_chirp_value(p, k));
		else
			report_table_empty(fp, sep);
	}
}
