/* table.c - see table.h. */
#include "report/table.h"

#include "report/number.h"

void
report_table_header(FILE *fp, char sep, const char *prefix, report_name_fn name,
                    int from, int to, int lead)
{
	int k;

	for (k = from; k < to; k++) {
		if (k > from || lead)
			fputc(sep, fp);
		fprintf(fp, "%s%s", prefix ? prefix : "", name(k));
	}
}

void
report_table_cell(FILE *fp, char sep, int first, double v)
{
	if (!first)
		fputc(sep, fp);
	report_num(fp, v);
}

void
report_table_empty(FILE *fp, char sep)
{
	fputc(sep, fp);
}
