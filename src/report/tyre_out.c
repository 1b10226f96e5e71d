/* tyre_out.c - the --tyre-curve output (doc/output.md §10). */
#include "report/tyre_out.h"

#include <math.h>
#include <string.h>

#include "core/base/units.h"
#include "report/json.h"
#include "report/number.h"

const char *
report_axle_name(int axle)
{
	return axle == 0 ? "front" : "rear";
}

/* A text cell: CSV quotes it when it must, TSV turns tabs and line ends
 * into spaces (a path may hold anything). */
static void
text_cell(FILE *fp, int csv, const char *s)
{
	if (csv && strpbrk(s, ",\"\r\n") != NULL) {
		fputc('"', fp);
		for (; *s; s++) {
			if (*s == '"')
				fputc('"', fp);
			fputc(*s, fp);
		}
		fputc('"', fp);
		return;
	}
	for (; *s; s++)
		fputc(!csv && (*s == '\t' || *s == '\n' || *s == '\r') ? ' ' : *s, fp);
}

static int
finite_all(const zmp_tyre_curves *tc)
{
	int i, k;

	for (i = 0; i < tc->n; i++) {
		if (!isfinite(tc->c[i].fz) || !isfinite(tc->c[i].camber))
			return 0;
		for (k = 0; k < ZMP_TC_NPTS; k++)
			if (!isfinite(tc->c[i].fy[k]))
				return 0;
	}
	return 1;
}

int
report_tyre_curves(FILE *fp, zmp_format fmt, const zmp_tyre_curves *tc)
{
	int i, k;

	if (!finite_all(tc))
		return -1;
	if (fmt == ZMP_FMT_JSON) {
		fputs("{\"tyre_curve\": [", fp);
		for (i = 0; i < tc->n; i++) {
			const zmp_tyre_curve *c = &tc->c[i];
			fprintf(fp, "%s\n  {\"axle\": \"%s\", \"file\": ", i ? "," : "",
			        report_axle_name(c->axle));
			if (c->file != NULL)
				report_json_string(fp, c->file);
			else
				fputs("null", fp);
			fprintf(fp, ", \"fz_n\": %s, \"camber_deg\": %s, \"points\": [",
			        report_n(c->fz).s, report_n(c->camber / ZMP_DEG).s);
			for (k = 0; k < ZMP_TC_NPTS; k++)
				fprintf(fp, "%s{\"slip_deg\": %s, \"fy_n\": %s}", k ? ", " : "",
				        report_n(-ZMP_TC_SLIP_MAX_DEG + k * ZMP_TC_STEP_DEG).s, report_n(c->fy[k]).s);
			fputs("]}", fp);
		}
		fputs("\n]}\n", fp);
		return 0;
	}
	{
		int csv = fmt == ZMP_FMT_CSV;
		char sep = csv ? ',' : '\t';
		fprintf(fp, "axle%cfile%cfz_n%ccamber_deg%cslip_deg%cfy_n\n", sep, sep, sep, sep, sep);
		for (i = 0; i < tc->n; i++) {
			const zmp_tyre_curve *c = &tc->c[i];
			for (k = 0; k < ZMP_TC_NPTS; k++) {
				fprintf(fp, "%s%c", report_axle_name(c->axle), sep);
				if (c->file != NULL)
					text_cell(fp, csv, c->file);
				fprintf(fp, "%c%s%c%s%c%s%c%s\n", sep, report_n(c->fz).s, sep,
				        report_n(c->camber / ZMP_DEG).s, sep,
				        report_n(-ZMP_TC_SLIP_MAX_DEG + k * ZMP_TC_STEP_DEG).s, sep, report_n(c->fy[k]).s);
			}
		}
	}
	return 0;
}
