/* measured_out.c - the measured block of the outputs (measured_out.h). */
#include "report/measured_out.h"

#include <math.h>

#include "report/columns.h"
#include "report/json.h"
#include "report/table.h"

/* "test": the numbers of [test] as the vehicle blocks write them */
static void
json_test(FILE *fp, const zmp_test *t)
{
	int k;

	fputc('{', fp);
	for (k = 0; k < REPORT_NTEST; k++) {
		if (k)
			fputs(", ", fp);
		report_json_pair(fp, report_test_key(k), report_test_value(t, k));
	}
	fprintf(fp, ", \"spacing\": \"%s\"}", report_spacing_name(t->spacing));
}

/* What was read and how: the log's sampling, the Welch segments, the
 * channels' meaning. */
static void
json_log(FILE *fp, const zmp_measured *m)
{
	fputs("\"log\": {", fp);
	report_json_pair(fp, "samples", (double)m->samples);
	fputs(", ", fp);
	report_json_pair(fp, "sample_interval_s", m->dt);
	fputs(", ", fp);
	report_json_pair(fp, "duration_s", m->duration_s);
	fputs(", ", fp);
	report_json_pair(fp, "segment_s", (double)m->seglen * m->dt);
	fputs(", ", fp);
	report_json_pair(fp, "segments", m->segments);
	fprintf(fp, ", \"steer\": \"%s\", \"y_zmp\": \"%s\", \"ay_kind\": \"%s\", "
	        "\"roll_accel\": \"%s\", \"yaw_accel\": \"%s\", ",
	        m->handwheel ? "handwheel" : "road-wheel", m->y_zmp_logged ? "logged" : "eq3",
	        zmp_ay_kind_words[m->ay_kind],
	        m->y_zmp_logged ? "unused" : m->roll_accel_derived ? "differentiated" : "logged",
	        m->y_zmp_logged ? "unused" : m->yaw_accel_derived ? "differentiated" : "logged");
	report_json_pair(fp, "coherence_min", ZMP_MEASURED_COHERENCE_MIN);
	fputc('}', fp);
}

static void
json_point(FILE *fp, const zmp_measured_point *p, int cop)
{
	int k;

	fputc('{', fp);
	for (k = 0; k < REPORT_NMEASURED; k++) {
		double v = report_measured_value(p, k);
		if (k)
			fputs(", ", fp);
		if (k == REPORT_MEASURED_LOW)
			fprintf(fp, "\"%s\": %s", report_measured_key(k), v != 0 ? "true" : "false");
		else if (!isfinite(v))
			fprintf(fp, "\"%s\": null", report_measured_key(k));
		else
			report_json_pair(fp, report_measured_key(k), v);
	}
	for (k = 0; cop && k < REPORT_NMEASURED_COP; k++) {
		double v = report_measured_cop_value(p, k);
		if (!isfinite(v))
			fprintf(fp, ", \"%s\": null", report_measured_cop_key(k));
		else {
			fputs(", ", fp);
			report_json_pair(fp, report_measured_cop_key(k), v);
		}
	}
	fputc('}', fp);
}

void
report_measured_json(FILE *fp, const zmp_measured *m)
{
	int i;

	fputs(",\n \"measured\": {\"source\": \"measured\", \"file\": ", fp);
	report_json_string(fp, m->file);
	fputs(", \"name\": ", fp);
	report_json_string(fp, m->name);
	fputs(", \"test\": ", fp);
	json_test(fp, &m->test);
	fputs(", ", fp);
	json_log(fp, m);
	fputs(", \"points\": [", fp);
	for (i = 0; i < m->npoints; i++) {
		fputs(i ? ",\n    " : "\n    ", fp);
		json_point(fp, &m->points[i], m->has_cop);
	}
	fputs("]}", fp);
}

static const char *
measured_name(int k)
{
	return report_measured_key(k);
}

void
report_measured_header(FILE *fp, char sep, const zmp_measured *m)
{
	report_table_header(fp, sep, "measured_", measured_name, 1, REPORT_NMEASURED, 1);
	if (m->has_cop)
		report_table_header(fp, sep, "measured_", report_measured_cop_key, 0,
		                    REPORT_NMEASURED_COP, 1);
}

void
report_measured_cells(FILE *fp, char sep, const zmp_measured *m, double f)
{
	const zmp_measured_point *p = NULL;
	int i, k;

	for (i = 0; i < m->npoints && p == NULL; i++)
		if (m->points[i].freq_hz == f)
			p = &m->points[i];
	for (k = 1; k < REPORT_NMEASURED; k++) {
		if (p)
			report_table_cell(fp, sep, 0, report_measured_value(p, k));
		else
			report_table_empty(fp, sep);
	}
	for (k = 0; m->has_cop && k < REPORT_NMEASURED_COP; k++) {
		if (p)
			report_table_cell(fp, sep, 0, report_measured_cop_value(p, k));
		else
			report_table_empty(fp, sep);
	}
}
