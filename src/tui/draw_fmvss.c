/* draw_fmvss.c - the FMVSS 126 view (':fmvss126', doc/designer.md): the
 * series of sine-with-dwell runs manjob.c computed for baseline and
 * variant.  The yaw rate of each vehicle's final (largest) run against
 * time with the two check times (COS + 1.0 s, COS + 1.75 s) marked, then
 * per handwheel amplitude the two yaw-rate ratios, the lateral
 * displacement and pass/fail, and the verdicts.  It draws only; the keys
 * and sentences are the output's (report/standards_out.h).  Self-contained:
 * draw_fmvss126_view() is the whole view.
 */
#include "tui/tui_int.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/analysis/manoeuvre.h"
#include "report/standards_out.h"
#include "tui/draw_int.h"
#include "tui/plot.h"

static const char *
verdict(int pass)
{
	return pass ? "pass" : "FAIL";
}

/* LONG where it fits in W columns, else SHORT: text is never cut. */
static void
put_fit(const tui *t, int y, int x, int w, const char *lng, const char *shrt, attr_t attr)
{
	put_str(t, y, x, w, (int)strlen(lng) <= w ? lng : shrt, attr);
}

/* "  0.123" or "      -" in a field of W. */
static void
cell(char *buf, size_t len, int w, const char *fmt, double v)
{
	char tmp[24];

	if (w > 12)
		w = 12;
	if (isfinite(v))
		snprintf(tmp, sizeof tmp, fmt, v);
	else
		snprintf(tmp, sizeof tmp, "-");
	snprintf(buf, len, "%*s", w, tmp);
}

/* The final runs' yaw rates (deg/s) with COS + 1.0 s and + 1.75 s. */
static void
yaw_plot(const tui *t, const zmp_manoeuvre_set *s, int y0, int x0, int h, int w)
{
	double *ys[2] = { NULL, NULL }, tmax = 0;
	plot_spec spec;
	int ph = h - 1;

	put_fit(t, y0, x0 + 1, w - 1, "yaw rate (deg/s) of the final run;  | COS + 1 s, "
	        "COS + 1.75 s", "yaw rate deg/s, final run; | COS+1, +1.75 s", A_BOLD);
	if (ph < 2)
		return;
	for (int k = 0; k < s->nvehicles; k++)
		if (s->m[k].n > 0)
			tmax = fmax(tmax, s->m[k].t[s->m[k].n - 1]);
	time_plot_spec(t, &spec, tmax > 0 ? tmax : 1, ph, 1);
	for (int k = s->nvehicles - 1; k >= 0; k--) {
		const zmp_manoeuvre_result *r = &s->m[k];
		if (r->n <= 0 || (ys[k] = malloc((size_t)r->n * sizeof(double))) == NULL)
			continue;
		for (int i = 0; i < r->n; i++)
			ys[k][i] = r->h[ZMP_MH_YAW_RATE][i] * 180 / M_PI;
		spec.series[k] = (plot_series){ r->t, ys[k], r->n };
	}
	spec.nseries = spec.series[1].n > 0 ? 2 : spec.series[0].n > 0 ? 1 : 0;
	for (int k = 0; k < s->nvehicles && spec.nvlines + 2 <= PLOT_MAX_LINES; k++) {
		double cos_s = s->m[k].fmvss126.t_cos_s;
		/* the variant's marks only where its times differ */
		if (k == 1 && fabs(cos_s - s->m[0].fmvss126.t_cos_s) < 1e-9)
			break;
		spec.vline[spec.nvlines++] = (plot_vline){ cos_s + 1.0, k ? 0x254f : 0x250a,
			k ? '!' : ':', k ? PLOT_S_MARK1 : PLOT_S_MARK0 };
		spec.vline[spec.nvlines++] = (plot_vline){ cos_s + 1.75, k ? 0x254f : 0x250a,
			k ? '!' : ':', k ? PLOT_S_MARK1 : PLOT_S_MARK0 };
	}
	time_plot_draw(t, &spec, y0, x0, w, ph, 1);
	free(ys[0]);
	free(ys[1]);
}

/* One row of the table: per vehicle the amplitude, r1, r1.75, the
 * displacement and pass/fail ('*': responsiveness judged there). */
#define ROW_W 36   /* one vehicle's columns */

static void
table_row(const tui *t, const zmp_manoeuvre_set *s, int nv, int i, int y, int x0, int w)
{
	char line[256], a[32], b[32], c[32], d[32];
	int n = 0;

	for (int k = 0; k < nv && n < (int)sizeof line; k++) {
		const zmp_fmvss126 *f = &s->fmvss126[k];
		const char *sep = k ? "  |" : "";
		if (i >= f->nruns) {
			n += snprintf(line + n, sizeof line - (size_t)n, "%s%34s", sep, "");
			continue;
		}
		const zmp_fmvss126_run *r = &f->runs[i];
		cell(a, sizeof a, 6, "%.1f", r->handwheel_amplitude_deg);
		cell(b, sizeof b, 6, "%.3f", r->yaw_rate_ratio_1s);
		cell(c, sizeof c, 6, "%.3f", r->yaw_rate_ratio_1_75s);
		cell(d, sizeof d, 6, "%.2f", r->lateral_displacement_m);
		n += snprintf(line + n, sizeof line - (size_t)n, "%s%s %s %s %s  %s%c", sep, a, b, c,
		              d, r->pass ? "pass" : "FAIL", r->judged_responsiveness ? '*' : ' ');
	}
	put_str(t, y, x0 + 1, w - 1, line, A_NORMAL);
}

void
draw_fmvss126_view(const tui *t, int y0, int x0, int h, int w)
{
	const char *error = NULL;
	int current, running;
	double ms;
	const zmp_manoeuvre_set *s = manjob_result(t, &error, &current, &running, &ms);
	char head[512];
	int n = 0;

	if (t->panel == PANEL_PLOT && t->mode != MODE_HELP)
		put_str(t, y0, x0 + w - 1, 1, "*", A_BOLD);
	if (s && s->has_fmvss126) {
		n = snprintf(head, sizeof head, "FMVSS 126 at %.4g mph: ", s->m[0].speed / 0.44704);
		for (int k = 0; k < s->nvehicles && n < (int)sizeof head; k++)
			n += snprintf(head + n, sizeof head - (size_t)n, "%s%s %s", k ? ", " : "",
			              k ? "var" : "base", verdict(s->fmvss126[k].pass));
		if (n < (int)sizeof head)
			snprintf(head + n, sizeof head - (size_t)n, "%s",
			         running ? "  (recomputing)" : current ? "" : "  (stale)");
	} else {
		snprintf(head, sizeof head, "FMVSS 126: %s", running ? "computing the series..."
		                                                     : "no result");
	}
	put_str(t, y0, x0 + 1, w - 2, head, A_BOLD);
	if (error && current && !running) {
		put_str(t, y0 + 1, x0 + 1, w - 1, error, A_BOLD | pair_attr(t, PAIR_ERR));
		return;
	}
	if (s == NULL || !s->has_fmvss126)
		return;

	/* bottom up: the note, the verdict lines, the table, the plot above */
	int y = y0 + h - 1, nrows = 0;
	put_fit(t, y--, x0 + 1, w - 1, report_fmvss126_note, "(no ESC: the bare vehicle's "
	        "verdict)", A_DIM);
	for (int k = s->nvehicles - 1; k >= 0; k--) {
		const zmp_fmvss126 *f = &s->fmvss126[k];
		char l[256], sh[128];
		snprintf(l, sizeof l, "%s A %.1f deg: stability %s (<= 0.35, 0.20), "
		         "responsiveness %s (>= %.2f m, * judged)", k ? "var " : "base", f->a_deg,
		         verdict(f->pass_stability), verdict(f->pass_responsiveness), f->limit_m);
		snprintf(sh, sizeof sh, "%s A %.1f deg  stab %s  resp %s", k ? "var " : "base",
		         f->a_deg, verdict(f->pass_stability), verdict(f->pass_responsiveness));
		put_fit(t, y--, x0 + 1, w - 1, l, sh,
		        (k ? A_BOLD : 0) | pair_attr(t, k ? PAIR_VAR : PAIR_BASE));
	}
	/* the variant's columns only where they fit whole */
	int nv = s->nvehicles > 1 && w - 2 >= 2 * ROW_W + 3 ? 2 : 1;
	for (int k = 0; k < nv; k++)
		nrows = s->fmvss126[k].nruns > nrows ? s->fmvss126[k].nruns : nrows;
	/* the plot keeps 6 rows at least; the table takes the rest, the
	 * largest amplitudes (the judged ones) first when not all fit */
	int avail = y - (y0 + 1) + 1 - 6 - 1, shown = nrows < avail ? nrows : avail;
	if (shown < 1) {
		yaw_plot(t, s, y0 + 1, x0, y - y0, w);
		return;
	}
	int ytab = y - shown;
	put_str(t, ytab, x0 + 1, w - 1, nv > 1
	        ? "hw deg   r 1s r1.75s disp m  base  |hw deg   r 1s r1.75s disp m  var"
	        : "hw deg   r 1s r1.75s disp m  base", A_BOLD);
	for (int j = 0; j < shown; j++)
		table_row(t, s, nv, nrows - shown + j, ytab + 1 + j, x0, w);
	yaw_plot(t, s, y0 + 1, x0, ytab - (y0 + 1), w);
}
