/* draw_tyre.c - the tyre view (':tyre'): each axle's tyre force over slip
 * at its static wheel load, baseline and variant, with each tyre's
 * cornering stiffness and peak friction (doc/physics.md §18.4,
 * doc/designer.md).  Self-contained: draw_tyre_view() draws the whole
 * right-hand side from the session's configs; the curves and the figures
 * are the core's (tyrecurve.h), computed per frame (two axles, 81 points:
 * microseconds), so the view is never stale and needs no job.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config.h"
#include "core/model/tyrecurve.h"
#include "core/base/units.h"
#include "report/tyre_out.h"
#include "tui/draw_int.h"
#include "tui/plot.h"

/* One vehicle's axle AX: its curve at the static load (0 if it has none). */
static int
axle_curve(const zmp_vehicle *v, int ax, double *slip, double *fy)
{
	double fz = tyre_static_load(v, ax);
	int k;

	if (!(fz > 0))
		return 0;
	for (k = 0; k < ZMP_TC_NPTS; k++) {
		slip[k] = -ZMP_TC_SLIP_MAX_DEG + k * ZMP_TC_STEP_DEG;
		fy[k] = tyre_force_w(v, ax, slip[k] * ZMP_DEG, fz, 0);
		if (!isfinite(fy[k]))
			return 0;
	}
	return ZMP_TC_NPTS;
}

/* The readout of vehicle V's axle AX in at most W columns: file, load,
 * stiffness, peak friction, the file's name dropped first and the load
 * next when they do not fit (a number is shown whole or not at all). */
static void
axle_text(const zmp_vehicle *v, int ax, const char *who, int w, char *buf, size_t len)
{
	double K, mu, fz = tyre_static_load(v, ax);
	const char *file = v->tyre.tir[ax].loaded ? base_name(v->tyre.file[ax]) : "built-in tyre";
	int i;

	tyre_axle_stats(v, ax, &K, &mu);
	if (!isfinite(K) || !isfinite(mu) || !isfinite(fz)) {
		snprintf(buf, len, "%s %s", who, file);
		return;
	}
	for (i = 0; i < 4; i++) {
		if (i == 0)
			snprintf(buf, len, "%s %s: Fz %.4g N, K %.4g kN/rad, mu %.3g", who, file,
			         fz, K / 1e3, mu);
		else if (i == 1)
			snprintf(buf, len, "%s Fz %.4g N  K %.4g kN/rad  mu %.3g", who, fz, K / 1e3, mu);
		else if (i == 2)
			snprintf(buf, len, "%s K %.4g kN/rad  mu %.3g", who, K / 1e3, mu);
		else
			snprintf(buf, len, "%s K %.3gk mu %.2g", who, K / 1e3, mu);
		if ((int)strlen(buf) <= w)
			return;
	}
}

/* One axle's plot: title row, readouts, then the canvas over -20..20 deg. */
static void
tyre_plot(const tui *t, const zmp_vehicle *const veh[2], int ax, int y0, int x0, int h, int w,
          int last)
{
	double slip[2][ZMP_TC_NPTS], fy[2][ZMP_TC_NPTS];
	char title[160], line[512];
	plot_spec spec;
	plot_cell *cells;
	int k, rows = 1, ph;

	snprintf(title, sizeof title, "%s axle: Fy N over slip deg (ISO-W, file's side), "
	         "static load", report_axle_name(ax));
	if ((int)strlen(title) > w - 1)
		snprintf(title, sizeof title, "%s: Fy N over slip deg, ISO-W", report_axle_name(ax));
	put_str(t, y0, x0 + 1, w - 1, title, A_BOLD);
	for (k = 0; k < 2; k++) {
		if (veh[k] == NULL || rows >= h - 3)
			continue;
		axle_text(veh[k], ax, k ? "var " : "base", w - 1, line, sizeof line);
		put_str(t, y0 + rows++, x0 + 1, w - 1, line,
		        (k ? A_BOLD : 0) | pair_attr(t, k ? PAIR_VAR : PAIR_BASE));
	}
	ph = h - rows;
	if (ph < 3)
		return;
	memset(&spec, 0, sizeof spec);
	spec.ymin = spec.ymax = NAN;
	spec.ascii = t->ascii;
	spec.xlinear = 1;
	spec.no_xaxis = !last;
	spec.xmin = -ZMP_TC_SLIP_MAX_DEG;
	spec.xmax = ZMP_TC_SLIP_MAX_DEG;
	spec.zero_line = ph >= 5;
	for (k = 1; k >= 0; k--) {
		int n = veh[k] != NULL ? axle_curve(veh[k], ax, slip[k], fy[k]) : 0;
		spec.series[k] = (plot_series){ slip[k], fy[k], n };
	}
	spec.nseries = spec.series[1].n > 0 ? 2 : spec.series[0].n > 0 ? 1 : 0;
	cells = malloc((size_t)(w * ph) * sizeof *cells);
	if (cells == NULL)
		return;
	plot_render(&spec, cells, w, ph);
	blit(t, cells, y0 + rows, x0, w, ph);
	free(cells);
	if (last)
		put_str(t, y0 + rows + ph - 1, x0, PLOT_YLABEL_W - 1, " slip", A_DIM);
}

void
draw_tyre_view(const tui *t, int y0, int x0, int h, int w)
{
	const zmp_vehicle *veh[2] = { NULL, NULL };
	int k, hf;

	for (k = 0; k < 2; k++)
		if (t->ses.c[k].cfg != NULL)
			veh[k] = config_vehicle(t->ses.c[k].cfg);
	if (t->panel == PANEL_PLOT && t->mode != MODE_HELP)
		put_str(t, y0, x0 + w - 1, 1, "*", A_BOLD);
	if (veh[0] == NULL) {
		put_str(t, y0, x0 + 1, w - 1, "tyre view: no vehicle loaded", A_BOLD);
		return;
	}
	/* the two axles stacked, the rear (with the slip axis) below */
	hf = h / 2;
	tyre_plot(t, veh, 0, y0, x0, hf, w, 0);
	tyre_plot(t, veh, 1, y0 + hf, x0, h - hf, w, 1);
}
