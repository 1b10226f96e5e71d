/* manoeuvre_export.c - a manoeuvre in the export (doc/output.md §4, §7):
 * manoeuvre.dat (the histories, the columns of report/manoeuvre_out.h)
 * and the summaries' event table; manoeuvre.gp is scripts.c's. */
#include "export/export_int.h"

#include <math.h>
#include <stdio.h>

#include "export/gnuplot.h"
#include "report/number.h"
#include "report/standards_out.h"
#include "report/version.h"

static void
history_block(FILE *fp, const char *who, const zmp_vehicle_result *v,
              const zmp_manoeuvre_result *m, int index)
{
	char name[ZMP_NAME_MAX];
	int i, k;

	gp_clean_text(name, sizeof name, v->name);
	fprintf(fp, "# index %d: zmptui %s - %s %s: %s\n", index, report_version(), who,
	        zmp_manoeuvre_words[m->kind], name);
	fprintf(fp, "# %s, %s mph, T/2 = %s m, %d Hz\n", m->model, report_n(m->speed / 0.44704).s,
	        report_n(m->half_track).s, ZMP_MAN_SAMPLE_HZ);
	for (k = 0; k < REPORT_NMAN; k++)
		fprintf(fp, "%s%s", k ? "\t" : "# ", report_man_name(k));
	fputc('\n', fp);
	for (i = 0; i < m->n; i++)
		for (k = 0; k < REPORT_NMAN; k++) {
			if (report_num(fp, report_man_value(m, k, i)) != 0)
				fputs("NaN", fp);
			fputc(k + 1 < REPORT_NMAN ? '\t' : '\n', fp);
		}
}

void
ex_write_manoeuvre_data(ex *x)
{
	const zmp_manoeuvre_set *s = x->r->manoeuvre;
	FILE *fp = ex_open(x, "manoeuvre.dat");

	if (fp == NULL)
		return;
	history_block(fp, "baseline", &x->r->baseline, &s->m[0], 0);
	if (s->nvehicles > 1) {
		fputs("\n\n", fp);   /* gnuplot's next index */
		history_block(fp, "variant", &x->r->variant, &s->m[1], 1);
	}
	ex_close(x, fp, "manoeuvre.dat");
}

static void
lift_cell(char *buf, size_t len, const zmp_man_lift *l)
{
	if (l->by == ZMP_LIFT_NONE)
		snprintf(buf, len, "none");
	else
		snprintf(buf, len, "%.4f s, %s", l->time_s, zmp_lift_wheel_words[l->wheel]);
}

static void
num_cell(char *buf, size_t len, double v)
{
	if (isfinite(v))
		snprintf(buf, len, "%.4g", v);
	else
		snprintf(buf, len, "-");
}

/* ISO 7401's table of a step, FMVSS 126's line of a sine-dwell
 * (doc/output.md §7.1). */
static void
standards_summary(const zmp_manoeuvre_set *s, FILE *fp, int md)
{
	char a[32], b[32], c[32], e[32];
	int v, k;

	if (s->m[0].kind == ZMP_MAN_STEP) {
		fputs(md ? "\nISO 7401 (times from the 50 % point of the steer ramp):\n\n"
		           "| vehicle | channel | steady | gain per deg | response time, s "
		           "| peak time, s | overshoot |\n|---|---|---|---|---|---|---|\n"
		         : "  ISO 7401 (times from the 50 % point of the steer ramp):\n"
		           "    vehicle   channel              unit       steady   gain/deg   resp s"
		           "   peak s overshoot\n", fp);
		for (v = 0; v < s->nvehicles; v++)
			for (k = 0; k < ZMP_ISO_N; k++) {
				const zmp_iso_channel *ch = &s->m[v].iso7401.ch[k];
				const report_iso_col *col = &report_iso_cols[k];
				num_cell(a, sizeof a, ch->steady * col->scale);
				num_cell(b, sizeof b, ch->steady * col->scale /
				                      (s->m[v].iso7401.steer * 180 / M_PI));
				num_cell(c, sizeof c, ch->response_time_s);
				num_cell(e, sizeof e, ch->peak_response_time_s);
				fprintf(fp, md ? "| %s | %s (%s) | %s | %s | %s | %s | %.4f |\n"
				               : "    %-9s %-20s %-6s %10s %10s %8s %8s %8.4f\n",
				        v ? "variant" : "baseline", col->name, col->unit, a, b, c, e,
				        isfinite(ch->overshoot) ? ch->overshoot : 0);
			}
	}
	if (s->m[0].kind == ZMP_MAN_SINE_DWELL)
		for (v = 0; v < s->nvehicles; v++) {
			const zmp_fmvss126_run *r = &s->m[v].fmvss126;
			num_cell(a, sizeof a, r->yaw_rate_ratio_1s);
			num_cell(b, sizeof b, r->yaw_rate_ratio_1_75s);
			num_cell(c, sizeof c, r->lateral_displacement_m);
			fprintf(fp, md ? "\n%s FMVSS 126 at %.4g deg handwheel: yaw-rate ratios %s, %s; "
			                 "lateral displacement %s m; stability %s (%s).\n"
			               : "  %s FMVSS 126 at %.4g deg handwheel: yaw-rate ratios %s, %s; "
			                 "lateral displacement %s m; stability %s (%s).\n",
			        v ? "variant" : "baseline", r->handwheel_amplitude_deg, a, b, c,
			        r->pass_stability ? "pass" : "fail", report_fmvss126_note);
		}
}

void
ex_manoeuvre_summary(ex *x, FILE *fp, int md)
{
	const zmp_manoeuvre_set *s = x->r->manoeuvre;
	char h[128], a[96], b[96], c[96];
	int v;

	if (s == NULL || !s->has_manoeuvre)
		return;
	snprintf(h, sizeof h, "Manoeuvre: %s at %.4g mph (manoeuvre.gp)",
	         zmp_manoeuvre_words[s->m[0].kind], s->m[0].speed / 0.44704);
	fprintf(fp, md ? "\n## %s\n\n" : "\n%s\n", h);
	if (md)
		fputs("| vehicle | delta_03g, deg | first lift | by ZMP (side) | by load (wheel) "
		      "| min ZMP margin | at |\n|---|---|---|---|---|---|---|\n", fp);
	else
		fprintf(fp, "  %-9s %10s  %-22s %-22s %-24s %8s %8s\n", "vehicle", "d03g deg",
		        "first lift", "by ZMP (side)", "by load (wheel)", "margin", "at s");
	for (v = 0; v < s->nvehicles; v++) {
		const zmp_manoeuvre_result *m = &s->m[v];
		lift_cell(a, sizeof a, &m->lift);
		lift_cell(b, sizeof b, &m->lift_zmp);
		lift_cell(c, sizeof c, &m->lift_load);
		char d03[32];
		lift_cell(a, sizeof a, &m->lift);
		num_cell(d03, sizeof d03, m->delta_03g * 180 / M_PI);   /* step: none, "-" */
		fprintf(fp, md ? "| %s | %s | %s | %s | %s | %.4f | %.3f |\n"
		               : "  %-9s %10s  %-22s %-22s %-24s %8.4f %8.3f\n",
		        v ? "variant" : "baseline", d03, a, b, c,
		        m->min_zmp_margin, m->min_zmp_margin_time_s);
	}
	for (v = 0; v < s->nvehicles; v++)
		if (s->m[v].linear_tyres) {
			fprintf(fp, md ? "\n%s: %s.\n" : "  %s: %s.\n", v ? "variant" : "baseline",
			        report_linear_tyre_note);
		}
	standards_summary(s, fp, md);
}
