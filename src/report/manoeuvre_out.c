/* manoeuvre_out.c - manoeuvre and tip-up output (see manoeuvre_out.h). */
#include "report/manoeuvre_out.h"

#include <math.h>

#include "report/json.h"
#include "report/number.h"
#include "report/standards_out.h"
#include "report/table.h"
#include "report/version.h"

#define DEG (180 / M_PI)

const report_man_col report_man_cols[REPORT_NMAN] = {
	{ "time_s", -1, 1, "time (s)" },
	{ "steer_deg", ZMP_MH_STEER, DEG, "road-wheel steer (deg)" },
	{ "y_zmp_m", ZMP_MH_YZMP, 1, "y_zmp (m)" },
	{ "y_cop_m", ZMP_MH_YCOP, 1, "y_cop (m)" },
	{ "ltr", ZMP_MH_LTR, 1, "LTR" },
	{ "roll_deg", ZMP_MH_ROLL, DEG, "roll relative to the road (deg)" },
	{ "roll_rate_deg_s", ZMP_MH_ROLL_RATE, DEG, "roll rate (deg/s)" },
	{ "yaw_rate_deg_s", ZMP_MH_YAW_RATE, DEG, "yaw rate (deg/s)" },
	{ "a_y_m_s2", ZMP_MH_AY, 1, "a_Gy (m/s^2)" },
	{ "fz_front_left_n", ZMP_MH_FZ + ZMP_WHEEL_FL, 1, "front-left load (N)" },
	{ "fz_front_right_n", ZMP_MH_FZ + ZMP_WHEEL_FR, 1, "front-right load (N)" },
	{ "fz_rear_left_n", ZMP_MH_FZ + ZMP_WHEEL_RL, 1, "rear-left load (N)" },
	{ "fz_rear_right_n", ZMP_MH_FZ + ZMP_WHEEL_RR, 1, "rear-right load (N)" },
};

const char report_linear_tyre_note[] =
	"linear tyres never saturate: lift results are an upper bound on severity";

const char *
report_man_name(int k)
{
	return report_man_cols[k].name;
}

double
report_man_value(const zmp_manoeuvre_result *r, int k, int i)
{
	const report_man_col *c = &report_man_cols[k];

	return (c->channel < 0 ? r->t[i] : r->h[c->channel][i]) * c->scale;
}

/* false, or {"time_s": x, "by": "zmp", "wheel": "left"} */
static void
json_lift(FILE *fp, const zmp_man_lift *l)
{
	if (l->by == ZMP_LIFT_NONE) {
		fputs("false", fp);
		return;
	}
	fprintf(fp, "{\"time_s\": %s, \"by\": \"%s\", \"wheel\": \"%s\"}", report_n(l->time_s).s,
	        zmp_lift_by_words[l->by], zmp_lift_wheel_words[l->wheel]);
}

/* "key": x, or null when X is NAN */
static void
json_nullable(FILE *fp, const char *key, double x)
{
	if (isnan(x))
		fprintf(fp, "\"%s\": null", key);
	else
		report_json_pair(fp, key, x);
}

static void
json_history(FILE *fp, const zmp_manoeuvre_result *m)
{
	int i, k;

	fputs(",\n   \"history\": {", fp);
	for (k = 0; k < REPORT_NMAN; k++) {
		fprintf(fp, "%s\"%s\": [", k ? ",\n    " : "", report_man_name(k));
		for (i = 0; i < m->n; i++) {
			fputs(i ? (i % 8 ? ", " : ",\n      ") : "", fp);
			report_num(fp, report_man_value(m, k, i));
		}
		fputc(']', fp);
	}
	fputc('}', fp);
}

void
report_manoeuvre_json(FILE *fp, const zmp_manoeuvre_result *m, int with_history)
{
	fprintf(fp, "{\"name\": \"%s\", \"model\": ", zmp_manoeuvre_words[m->kind]);
	report_json_string(fp, m->model);
	fputs(", ", fp);
	report_json_pair(fp, "speed_mph", m->speed / 0.44704);
	fputs(", ", fp);
	json_nullable(fp, "delta_03g_deg", m->delta_03g * DEG);
	if (m->kind == ZMP_MAN_SIS) {
		fputs(", ", fp);
		json_nullable(fp, "sis_delta_03g_deg", m->sis_delta_03g * DEG);
	}
	fputs(", ", fp);
	report_json_pair(fp, "amplitude_deg", m->amplitude * DEG);
	if (m->refused[0]) {
		fputs(", \"refused\": ", fp);
		report_json_string(fp, m->refused);
	}
	if (m->linear_tyres) {
		fputs(", \"note\": ", fp);
		report_json_string(fp, report_linear_tyre_note);
	}
	fputs(",\n   \"lift\": ", fp);
	json_lift(fp, &m->lift);
	fputs(", \"lift_zmp\": ", fp);
	json_lift(fp, &m->lift_zmp);
	fputs(", \"lift_load\": ", fp);
	json_lift(fp, &m->lift_load);
	fprintf(fp, ",\n   \"min_zmp_margin\": %s, \"min_zmp_margin_time_s\": %s",
	        report_n(m->min_zmp_margin).s, report_n(m->min_zmp_margin_time_s).s);
	if (m->kind == ZMP_MAN_FISHHOOK)
		fprintf(fp, ", \"dwell_end_s\": %s", report_n(m->dwell_end_s).s);
	fprintf(fp, ", \"end_s\": %s", report_n(m->end_s).s);
	if (m->spin_s >= 0)
		fprintf(fp, ", \"spun_time_s\": %s", report_n(m->spin_s).s);
	fprintf(fp, ", \"sample_hz\": %d, \"samples\": %d", ZMP_MAN_SAMPLE_HZ, m->n);
	report_standards_manoeuvre_keys(fp, m);
	if (with_history)
		json_history(fp, m);
	fputc('}', fp);
}

void
report_tipup_json(FILE *fp, const zmp_tipup_result *t)
{
	int i;

	fputs("{", fp);
	if (t->lowest >= 0)
		report_json_pair(fp, "lowest_speed_mph", t->runs[t->lowest].speed_mph);
	else
		fputs("\"lowest_speed_mph\": null", fp);
	fputs(", ", fp);
	report_json_pair(fp, "delta_03g_deg", t->delta_03g * DEG);
	if (t->linear_tyres) {
		fputs(", \"note\": ", fp);
		report_json_string(fp, report_linear_tyre_note);
	}
	fputs(",\n   \"runs\": [", fp);
	for (i = 0; i < ZMP_TIPUP_NRUNS; i++) {
		fputs(i ? ",\n    {" : "\n    {", fp);
		report_json_pair(fp, "speed_mph", t->runs[i].speed_mph);
		fputs(", \"lift\": ", fp);
		json_lift(fp, &t->runs[i].lift);
		fputs(", ", fp);
		report_json_pair(fp, "min_zmp_margin", t->runs[i].min_zmp_margin);
		fputc('}', fp);
	}
	fputs("]}", fp);
}

static void
json_vehicle(FILE *fp, const zmp_vehicle_result *v, const zmp_manoeuvre_set *s, int i)
{
	fputs("{\"name\": ", fp);
	report_json_string(fp, v->name);
	fputs(", \"file\": ", fp);
	report_json_string(fp, v->file);
	fputs(", \"model\": ", fp);
	report_json_string(fp, v->model);
	report_manoeuvre_vehicle_keys(fp, s, i);
	fputc('}', fp);
}

void
report_manoeuvre_vehicle_keys(FILE *fp, const zmp_manoeuvre_set *s, int i)
{
	if (s == NULL || i >= s->nvehicles)
		return;
	if (s->has_manoeuvre) {
		fputs(",\n  \"manoeuvre\": ", fp);
		report_manoeuvre_json(fp, &s->m[i], 1);
	}
	if (s->has_tipup) {
		fputs(",\n  \"tip_up\": ", fp);
		report_tipup_json(fp, &s->tip[i]);
	}
	if (s->has_fmvss126) {
		fputs(",\n  \"fmvss126\": ", fp);
		report_fmvss126_json(fp, &s->fmvss126[i]);
	}
}

/* Row I of R's history, columns after the first; empty past its end. */
static void
history_cells(FILE *fp, char sep, const zmp_manoeuvre_result *m, int i, int from)
{
	int k;

	for (k = from; k < REPORT_NMAN; k++) {
		if (i < m->n)
			report_table_cell(fp, sep, k == 0 && from == 0, report_man_value(m, k, i));
		else
			report_table_empty(fp, sep);
	}
}

static void
table_history(FILE *fp, char sep, const zmp_manoeuvre_set *s)
{
	const zmp_manoeuvre_result *b = &s->m[0], *v = s->nvehicles > 1 ? &s->m[1] : NULL;
	int i, n = b->n;

	report_table_header(fp, sep, NULL, report_man_name, 0, REPORT_NMAN, 0);
	/* the variant's own time: its samples need not end where the baseline's do */
	if (v)
		report_table_header(fp, sep, "variant_", report_man_name, 0, REPORT_NMAN, 1);
	fputc('\n', fp);
	if (v && v->n > n)
		n = v->n;
	for (i = 0; i < n; i++) {
		if (i < b->n)
			report_table_cell(fp, sep, 1, report_man_value(b, 0, i));
		history_cells(fp, sep, b, i, 1);
		if (v) {
			if (i < v->n)
				report_table_cell(fp, sep, 0, report_man_value(v, 0, i));
			else
				report_table_empty(fp, sep);
			history_cells(fp, sep, v, i, 1);
		}
		fputc('\n', fp);
	}
}

static const char *const tip_cols[] = { "speed_mph", "lift_time_s", "lift_by", "lift_wheel",
                                        "min_zmp_margin" };

static const char *
tip_name(int k)
{
	return tip_cols[k];
}

static void
tip_cells(FILE *fp, char sep, const zmp_tipup_run *r, int first)
{
	report_table_cell(fp, sep, first, r->speed_mph);
	if (r->lift.by == ZMP_LIFT_NONE) {
		report_table_empty(fp, sep);
		report_table_empty(fp, sep);
		report_table_empty(fp, sep);
	} else {
		report_table_cell(fp, sep, 0, r->lift.time_s);
		fprintf(fp, "%c%s%c%s", sep, zmp_lift_by_words[r->lift.by], sep,
		        zmp_lift_wheel_words[r->lift.wheel]);
	}
	report_table_cell(fp, sep, 0, r->min_zmp_margin);
}

static void
table_tipup(FILE *fp, char sep, const zmp_manoeuvre_set *s)
{
	int i;

	report_table_header(fp, sep, NULL, tip_name, 0, 5, 0);
	if (s->nvehicles > 1)
		report_table_header(fp, sep, "variant_", tip_name, 0, 5, 1);
	fputc('\n', fp);
	for (i = 0; i < ZMP_TIPUP_NRUNS; i++) {
		tip_cells(fp, sep, &s->tip[0].runs[i], 1);
		if (s->nvehicles > 1)
			tip_cells(fp, sep, &s->tip[1].runs[i], 0);
		fputc('\n', fp);
	}
}

int
report_manoeuvre(FILE *fp, zmp_format fmt, const zmp_results *r)
{
	const zmp_manoeuvre_set *s = r->manoeuvre;

	if (s == NULL)
		return -1;
	if (fmt == ZMP_FMT_JSON) {
		fprintf(fp, "{\"zmptui\": {\"version\": \"%s\"},\n \"baseline\": ", report_version());
		json_vehicle(fp, &r->baseline, s, 0);
		if (s->nvehicles > 1) {
			fputs(",\n \"variant\": ", fp);
			json_vehicle(fp, &r->variant, s, 1);
		}
		fputs("}\n", fp);
	} else if (s->has_manoeuvre) {
		table_history(fp, REPORT_SEP(fmt == ZMP_FMT_CSV), s);
	} else if (s->has_fmvss126) {
		report_fmvss126_table(fp, REPORT_SEP(fmt == ZMP_FMT_CSV), &s->fmvss126[0],
		                      s->nvehicles > 1 ? &s->fmvss126[1] : NULL);
	} else {
		table_tipup(fp, REPORT_SEP(fmt == ZMP_FMT_CSV), s);
	}
	return ferror(fp) ? -1 : 0;
}

static int
finite_result(const zmp_manoeuvre_result *m, const char *who, char *what, size_t len)
{
	int i, k;

	for (k = 0; k < REPORT_NMAN; k++)
		for (i = 0; i < m->n; i++)
			if (!isfinite(report_man_value(m, k, i))) {
				snprintf(what, len, "%s t = %.6g s: %s is not finite", who, m->t[i],
				         report_man_name(k));
				return 0;
			}
	if (!isfinite(m->min_zmp_margin)) {
		snprintf(what, len, "%s: min_zmp_margin is not finite", who);
		return 0;
	}
	return 1;
}

int
report_manoeuvre_finite(const zmp_results *r, char *what, size_t len)
{
	const zmp_manoeuvre_set *s = r->manoeuvre;
	int i;

	if (s == NULL || !s->has_manoeuvre)
		return 1;
	for (i = 0; i < s->nvehicles; i++)
		if (!finite_result(&s->m[i], i ? "variant" : "baseline", what, len))
			return 0;
	return 1;
}
