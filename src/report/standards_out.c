/* standards_out.c - the standards' blocks (see standards_out.h). */
#include "report/standards_out.h"

#include <math.h>

#include "report/json.h"
#include "report/number.h"
#include "report/table.h"

#define DEG (180 / M_PI)

const char report_fmvss126_note[] =
	"the model has no ESC: the verdict is the bare vehicle's";

const report_iso_col report_iso_cols[ZMP_ISO_N] = {
	{ "yaw_rate", "deg_s", DEG },
	{ "lateral_acceleration", "m_s2", 1 },
	{ "roll_angle", "deg", DEG },
};

/* ', "KEY": x' or null when X is not finite */
static void
pair(FILE *fp, const char *key, double x)
{
	if (isfinite(x))
		fprintf(fp, ", \"%s\": %s", key, report_n(x).s);
	else
		fprintf(fp, ", \"%s\": null", key);
}

static void
iso_json(FILE *fp, const zmp_iso7401 *o)
{
	char key[96];
	int c;

	fprintf(fp, "{\"valid\": %s", o->valid ? "true" : "false");
	pair(fp, "steer_deg", o->steer * DEG);
	pair(fp, "handwheel_deg", o->steer_hw * DEG);
	pair(fp, "t50_s", o->t50_s);
	pair(fp, "ramp_end_s", o->ramp_end_s);
	if (o->valid)
		fprintf(fp, ", \"steady_window_s\": [%s, %s]", report_n(o->steady_from_s).s,
		        report_n(o->steady_to_s).s);
	else
		fputs(", \"steady_window_s\": null", fp);
	for (c = 0; c < ZMP_ISO_N; c++) {
		const report_iso_col *k = &report_iso_cols[c];
		const zmp_iso_channel *ch = &o->ch[c];
		double st = ch->steady * k->scale;
		fputs(",\n    ", fp);
		snprintf(key, sizeof key, "%s_steady_%s", k->name, k->unit);
		fprintf(fp, "\"%s\": %s", key, isfinite(st) ? report_n(st).s : "null");
		snprintf(key, sizeof key, "%s_gain_%s_per_deg", k->name, k->unit);
		pair(fp, key, st / (o->steer * DEG));
		snprintf(key, sizeof key, "%s_gain_%s_per_handwheel_deg", k->name, k->unit);
		pair(fp, key, st / (o->steer_hw * DEG));
		snprintf(key, sizeof key, "%s_response_time_s", k->name);
		pair(fp, key, ch->response_time_s);
		snprintf(key, sizeof key, "%s_peak_response_time_s", k->name);
		pair(fp, key, ch->peak_response_time_s);
		snprintf(key, sizeof key, "%s_overshoot", k->name);
		pair(fp, key, ch->overshoot);
	}
	fputc('}', fp);
}

/* The per-run keys, from "handwheel_amplitude_deg" to "pass". */
static void
run_keys(FILE *fp, const zmp_fmvss126_run *r)
{
	fprintf(fp, "\"handwheel_amplitude_deg\": %s", report_n(r->handwheel_amplitude_deg).s);
	pair(fp, "t_bos_s", r->t_bos_s);
	pair(fp, "t_cos_s", r->t_cos_s);
	pair(fp, "peak_yaw_rate_deg_s", r->peak_yaw_rate_deg_s);
	pair(fp, "yaw_rate_ratio_1s", r->yaw_rate_ratio_1s);
	pair(fp, "yaw_rate_ratio_1_75s", r->yaw_rate_ratio_1_75s);
	pair(fp, "lateral_displacement_m", r->lateral_displacement_m);
	fprintf(fp, ", \"pass_stability\": %s", r->pass_stability ? "true" : "false");
}

void
report_standards_manoeuvre_keys(FILE *fp, const zmp_manoeuvre_result *m)
{
	if (m->kind == ZMP_MAN_STEP) {
		fputs(",\n   \"iso7401\": ", fp);
		iso_json(fp, &m->iso7401);
	} else if (m->kind == ZMP_MAN_SINE_DWELL) {
		const zmp_fmvss126_run *r = &m->fmvss126;
		fputs(",\n   \"fmvss126\": {", fp);
		run_keys(fp, r);
		fputs(", \"pass_responsiveness\": ", fp);
		fputs(!r->judged_responsiveness ? "null" : r->pass_responsiveness ? "true" : "false",
		      fp);
		fprintf(fp, ", \"pass\": %s", r->pass ? "true" : "false");
		pair(fp, "a_deg", m->fmvss126_a_deg);
		fputs(", \"note\": ", fp);
		report_json_string(fp, report_fmvss126_note);
		fputc('}', fp);
	}
}

void
report_fmvss126_json(FILE *fp, const zmp_fmvss126 *f)
{
	int i;

	fprintf(fp, "{\"a_deg\": %s, \"runs\": [", report_n(f->a_deg).s);
	for (i = 0; i < f->nruns; i++) {
		fputs(i ? ",\n    {" : "\n    {", fp);
		run_keys(fp, &f->runs[i]);
		fprintf(fp, ", \"pass\": %s}", f->runs[i].pass ? "true" : "false");
	}
	fprintf(fp, "],\n   \"pass_stability\": %s, \"pass_responsiveness\": %s, \"pass\": %s",
	        f->pass_stability ? "true" : "false", f->pass_responsiveness ? "true" : "false",
	        f->pass ? "true" : "false");
	fputs(", \"note\": ", fp);
	report_json_string(fp, report_fmvss126_note);
	fputc('}', fp);
}

static const char *const fm_cols[] = {
	"handwheel_amplitude_deg", "t_bos_s", "t_cos_s", "peak_yaw_rate_deg_s",
	"yaw_rate_ratio_1s", "yaw_rate_ratio_1_75s", "lateral_displacement_m",
	"pass_stability", "pass_responsiveness", "pass"
};
#define FM_NCOLS 10

static const char *
fm_name(int k)
{
	return fm_cols[k];
}

static void
word(FILE *fp, char sep, int first, const char *w)
{
	if (!first)
		fputc(sep, fp);
	fputs(w, fp);
}

static void
fm_cells(FILE *fp, char sep, const zmp_fmvss126_run *r, int first)
{
	double v[7] = { r->handwheel_amplitude_deg, r->t_bos_s, r->t_cos_s,
	                r->peak_yaw_rate_deg_s, r->yaw_rate_ratio_1s, r->yaw_rate_ratio_1_75s,
	                r->lateral_displacement_m };
	int k;

	for (k = 0; k < 7; k++) {
		if (isfinite(v[k]))
			report_table_cell(fp, sep, first && k == 0, v[k]);
		else if (first && k == 0)
			;   /* never: the amplitude is always there */
		else
			report_table_empty(fp, sep);
	}
	word(fp, sep, 0, r->pass_stability ? "true" : "false");
	if (r->judged_responsiveness)
		word(fp, sep, 0, r->pass_responsiveness ? "true" : "false");
	else
		report_table_empty(fp, sep);
	word(fp, sep, 0, r->pass ? "true" : "false");
}

void
report_fmvss126_table(FILE *fp, char sep, const zmp_fmvss126 *b, const zmp_fmvss126 *v)
{
	int i, k, n = b->nruns;

	report_table_header(fp, sep, NULL, fm_name, 0, FM_NCOLS, 0);
	if (v)
		report_table_header(fp, sep, "variant_", fm_name, 0, FM_NCOLS, 1);
	fputc('\n', fp);
	if (v && v->nruns > n)
		n = v->nruns;
	for (i = 0; i < n; i++) {
		if (i < b->nruns) {
			fm_cells(fp, sep, &b->runs[i], 1);
		} else {
			for (k = 1; k < FM_NCOLS; k++)
				fputc(sep, fp);
		}
		if (v) {
			if (i < v->nruns)
				fm_cells(fp, sep, &v->runs[i], 0);
			else
				for (k = 0; k < FM_NCOLS; k++)
					report_table_empty(fp, sep);
		}
		fputc('\n', fp);
	}
}
