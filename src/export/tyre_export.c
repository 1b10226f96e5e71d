/* tyre_export.c - the export's tyre.gp and tyre.dat (doc/output.md §4): each
 * axle's tyre force over slip at its static wheel load, both vehicles,
 * when either has a tyre property file (doc/config.md §9).  The curves and
 * figures are the core's (tyrecurve.h); this file only writes them. */
#include "export/export_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/config/config.h"
#include "core/model/tyrecurve.h"
#include "export/gnuplot.h"
#include "report/tyre_out.h"
#include "report/version.h"

#define COL_BASE "#0072b2"
#define COL_VAR "#d55e00"

/* The vehicles the export shows (the variant only with the results'). */
static int
vehicles(const ex *x, const zmp_vehicle **v)
{
	int n = 0;

	for (int k = 0; k < 2; k++)
		if (x->cfg[k] != NULL && (k == 0 || x->r->has_variant))
			v[n++] = config_vehicle(x->cfg[k]);
	return n;
}

int
ex_has_tyre_file(const ex *x)
{
	const zmp_vehicle *v[2];
	int n = vehicles(x, v);

	for (int k = 0; k < n; k++)
		if (v[k]->tyre.tir[0].loaded || v[k]->tyre.tir[1].loaded)
			return 1;
	return 0;
}

static void
write_data(ex *x, const zmp_vehicle **v, int n)
{
	FILE *fp = ex_open(x, "tyre.dat");

	if (fp == NULL)
		return;
	fprintf(fp, "# zmptui %s - each axle's tyre at its static wheel load (doc/physics.md\n"
	        "# §18.4), ISO-W axes of its file, the file's side; one block per vehicle and\n"
	        "# axle (gnuplot index 0 baseline front, 1 baseline rear, 2, 3 the variant's)\n"
	        "# columns: 1 slip_deg  2 fy_n\n", report_version());
	for (int k = 0; k < n; k++)
		for (int ax = 0; ax < 2; ax++) {
			double fz = tyre_static_load(v[k], ax);
			fprintf(fp, "%s# %s %s, fz_n %s\n", k || ax ? "\n\n" : "",
			        k ? "variant" : "baseline", report_axle_name(ax), gp_n(fz).s);
			for (int i = 0; i < ZMP_TC_NPTS; i++) {
				double s = -ZMP_TC_SLIP_MAX_DEG + i * ZMP_TC_STEP_DEG;
				fprintf(fp, "%s\t%s\n", gp_n(s).s,
				        gp_n(tyre_force_w(v[k], ax, s * ZMP_DEG, fz, 0)).s);
			}
		}
	ex_close(x, fp, "tyre.dat");
}

void
ex_write_tyre_plot(ex *x)
{
	const zmp_vehicle *v[2];
	int n = vehicles(x, v);
	FILE *fp;
	char t[1200];

	write_data(x, v, n);
	if (x->failed || (fp = ex_open(x, "tyre.gp")) == NULL)
		return;
	gp_preamble(fp, "tyre", "each axle's tyre force over slip at its static load",
	            "tyre.dat", 1000, 760);
	fputs("set grid lc rgb '#d8d8d8'\nset xrange [-20:20]\nset key below maxrows 2 font ',9'\n"
	      "set multiplot layout 2,1 title 'Tyre lateral force at the static wheel load "
	      "(ISO-W axes of the file, its side)'\n", fp);
	for (int ax = 0; ax < 2; ax++) {
		fprintf(fp, "set ylabel '%s axle Fy, N'\n%s\n", report_axle_name(ax),
		        ax ? "set xlabel 'slip angle, deg'" : "unset xlabel");
		for (int k = 0; k < n; k++) {
			double K, mu;
			tyre_axle_stats(v[k], ax, &K, &mu);
			fprintf(fp, "%s 'tyre.dat' index %d using 1:2 with lines lw 2 %slc rgb '%s' "
			        "title ", k ? ", \\\n    " : "plot", 2 * k + ax, k ? "dt 2 " : "",
			        k ? COL_VAR : COL_BASE);
			{
				const char *f = v[k]->tyre.file[ax], *b = strrchr(f, '/');
				snprintf(t, sizeof t, "%s: %s, K %.4g kN/rad, mu %.3g", v[k]->name,
				         v[k]->tyre.tir[ax].loaded ? (b ? b + 1 : f) : "built-in tyre",
				         K / 1e3, mu);
			}
			gp_put_string(fp, t);
		}
		fputc('\n', fp);
	}
	fputs("unset multiplot\n", fp);
	gp_epilogue(fp);
	ex_close(x, fp, "tyre.gp");
}
