/* measured_files.c - a measured log in the export (doc/output.md §6):
 * measured.dat, from columns.c's measured list, and its two series on the
 * gain and phase plots (coherence 0.8 or more: filled dots; below: open
 * grey circles, apart as in the designer). */
#include "export/export_int.h"

#include <stdio.h>

#include "export/gnuplot.h"
#include "report/columns.h"
#include "report/number.h"
#include "report/table.h"
#include "report/version.h"

void
ex_write_measured(ex *x)
{
	const zmp_measured *m = x->r->measured;
	FILE *fp;
	char file[4096];
	int i, k;

	if (m == NULL || (fp = ex_open(x, "measured.dat")) == NULL)
		return;
	gp_clean_text(file, sizeof file, m->file);
	fprintf(fp, "# zmptui %s - measured log %s (Welch H1, %d segments of %.6g s)\n",
	        report_version(), file, m->segments, (double)m->seglen * m->dt);
	fputs("# columns:", fp);
	for (k = 0; k < REPORT_NMEASURED; k++)
		fprintf(fp, "%s%d %s", k ? "  " : " ", k + 1, report_measured_key(k));
	fputs("\n# ", fp);
	report_table_header(fp, '\t', NULL, report_measured_key, 0, REPORT_NMEASURED, 0);
	fputc('\n', fp);
	for (i = 0; i < m->npoints; i++) {
		for (k = 0; k < REPORT_NMEASURED; k++) {
			if (k)
				fputc('\t', fp);
			if (report_num(fp, report_measured_value(&m->points[i], k)) != 0)
				fputs("NaN", fp);   /* no estimate there: gnuplot skips it */
		}
		fputc('\n', fp);
	}
	ex_close(x, fp, "measured.dat");
}

void
ex_plot_measured(ex *x, FILE *fp, int col)
{
	const zmp_measured *m = x->r->measured;

	if (m == NULL)
		return;
	/* column 5 is low_coherence (1/0); col is gain 2 or phase 3, as in
	 * baseline.dat */
	fprintf(fp, ", \\\n     'measured.dat' using 1:($5 == 0 ? $%d : NaN) with points pt 7 "
	        "ps 1.2 lc rgb '#2ca02c' title 'measured (coherence >= 0.8)'", col);
	fprintf(fp, ", \\\n     'measured.dat' using 1:($5 != 0 ? $%d : NaN) with points pt 6 "
	        "ps 1.2 lc rgb '#999999' title 'measured, coherence < 0.8'", col);
}
