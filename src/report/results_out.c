/* results_out.c - TSV, CSV and JSON of the results (see results_out.h). */
#include "report/results_out.h"

#include <math.h>
#include <string.h>

#include "report/chirp_out.h"
#include "report/columns.h"
#include "report/design_out.h"
#include "report/json.h"
#include "report/measured_out.h"
#include "report/number.h"
#include "report/table.h"
#include "report/manoeuvre_out.h"
#include "report/version.h"

int
report_parse_format(const char *s, zmp_format *f)
{
	if (strcmp(s, "tsv") == 0)
		*f = ZMP_FMT_TSV;
	else if (strcmp(s, "csv") == 0)
		*f = ZMP_FMT_CSV;
	else if (strcmp(s, "json") == 0)
		*f = ZMP_FMT_JSON;
	else
		return -1;
	return 0;
}

/* A metric that may be null (doc/output.md §5): the simulated critical
 * steer where no wheel lifts below steer_limit, the metrics of the
 * points when every point was left out (spun or unsettled), and the
 * refined peak and notch where a point they rest on is (doc/output.md §1). */
static int
metric_nullable(int i)
{
	static const char *const keys[] = {
		"critical_steer_deg", "critical_freq_hz", "dc_gain_db", "peak_gain_db",
		"peak_freq_hz", "notch_gain_db", "notch_freq_hz", "cop_dc_gain_db",
		"cop_peak_gain_db", "peak_gain_refined_db", "peak_freq_refined_hz",
		"notch_gain_refined_db", "notch_freq_refined_hz", "characteristic_speed_m_s", "critical_speed_m_s", "srt_g",
		"srt_load_g"
	};
	size_t k;

	for (k = 0; k < sizeof keys / sizeof keys[0]; k++)
		if (strcmp(report_metric_key(i), keys[k]) == 0)
			return 1;
	return 0;
}

/* SLIDES_G: where srt_g is null because the tyres saturate first, the
 * a_Gy (g) they slide at, said as "srt_note" (doc/output.md §5); NAN:
 * nothing to say (a delta, or a threshold found). */
static void
json_metrics(FILE *fp, const zmp_metrics *m, double slides_g)
{
	int i;

	fputc('{', fp);
	for (i = 0; i < ZMP_NMETRICS; i++) {
		double v = zmp_metric_get(m, i);
		if (i)
			fputs(", ", fp);
		if (!isfinite(v) && metric_nullable(i))
			fprintf(fp, "\"%s\": null", report_metric_key(i));
		else
			report_json_pair(fp, report_metric_key(i), v);
	}
	if (isnan(m->srt_g) && isfinite(slides_g)) {
		char note[64];
		snprintf(note, sizeof note, "slides at %.3g g", slides_g);
		fputs(", \"srt_note\": ", fp);
		report_json_string(fp, note);
	}
	fputc('}', fp);
}

/* "KEY": the critical steer in degrees, or null with NOTE_KEY saying why
 * (doc/output.md §5a). */
static void
json_critical(FILE *fp, const char *key, const char *note_key, double deg, double spin)
{
	if (isfinite(deg)) {
		fputs(", ", fp);
		report_json_pair(fp, key, deg);
		return;
	}
	fprintf(fp, ", \"%s\": null, \"%s\": ", key, note_key);
	if (isfinite(spin)) {
		char buf[80];
		snprintf(buf, sizeof buf, "no lift below steer_limit; spins from %.4g deg",
		         spin);   /* a scan amplitude */
		report_json_string(fp, buf);
	} else {
		report_json_string(fp, "no lift below steer_limit");
	}
}

/* "KEY": [lower, upper] of a criterion's bisection, or null. */
static void
json_bracket(FILE *fp, const char *key, double lo, double hi)
{
	fprintf(fp, ", \"%s\": ", key);
	if (!isfinite(lo) || !isfinite(hi)) {
		fputs("null", fp);
		return;
	}
	fputc('[', fp);
	report_num(fp, lo);
	fputs(", ", fp);
	report_num(fp, hi);
	fputc(']', fp);
}

/* A point's critical-steer keys, after its others. */
static void
json_point_critical(FILE *fp, const zmp_point *p)
{
	json_critical(fp, "critical_steer_deg", "critical_note", p->crit_zmp_deg,
	              p->crit_zmp_spin_deg);
	json_critical(fp, "critical_steer_load_deg", "critical_load_note",
	              p->crit_load_deg, p->crit_load_spin_deg);
	fputs(", \"critical_spin_deg\": ", fp);
	if (isfinite(p->crit_spin_deg))
		report_num(fp, p->crit_spin_deg);
	else
		fputs("null", fp);
	json_bracket(fp, "critical_bracket_deg", p->crit_zmp_lo_deg, p->crit_zmp_deg);
	json_bracket(fp, "critical_load_bracket_deg", p->crit_load_lo_deg, p->crit_load_deg);
}

/* "test": every number, then the words: spacing, propagation (as asked) */
static void
json_test(FILE *fp, const zmp_test *t)
{
	int k;

	fputc('{', fp);
	for (k = 0; k < REPORT_NTEST; k++) {
		report_json_pair(fp, report_test_key(k), report_test_value(t, k));
		fputs(", ", fp);
	}
	fprintf(fp, "\"spacing\": \"%s\", \"propagation\": \"%s\"",
	        report_spacing_name(t->spacing), report_propagation_name(t->propagation));
	report_chirp_test_json(fp, t);
	fputc('}', fp);
}

/* A point's tyre-load keys after its earlier ones (doc/output.md §5):
 * "lift" is false or {"time_s", "by", "wheel"}; settled, spun booleans. */
static void
json_tyre_keys(FILE *fp, const zmp_point *p)
{
	int k;

	for (k = 0; k < REPORT_NTYRE; k++) {
		if (k == REPORT_TYRE_LIFT_TIME) {
			fputs(", \"lift\": ", fp);
			if (p->lift_by == ZMP_LIFT_NONE) {
				fputs("false", fp);
				continue;
			}
			fputc('{', fp);
			report_json_pair(fp, "time_s", p->lift_time_s);
			fprintf(fp, ", \"by\": \"%s\", \"wheel\": \"%s\"}", report_lift_by(p),
			        report_lift_wheel(p));
		} else if (k == REPORT_TYRE_SETTLED || k == REPORT_TYRE_SPUN) {
			fprintf(fp, ", \"%s\": %s", report_tyre_key(k),
			        report_tyre_value(p, k) != 0 ? "true" : "false");
		} else {
			fputs(", ", fp);
			report_json_pair(fp, report_tyre_key(k), report_tyre_value(p, k));
		}
	}
}

static void
json_points(FILE *fp, const zmp_vehicle_result *r)
{
	int i, k;

	fputs(", \"points\": [", fp);
	for (i = 0; i < r->npoints; i++) {
		const zmp_point *p = &r->points[i];
		fputs(i ? ",\n    {" : "\n    {", fp);
		for (k = 0; k < REPORT_NPOINT; k++) {
			if (k)
				fputs(", ", fp);
			report_json_pair(fp, report_point_key(k), report_point_value(p, k));
		}
		json_tyre_keys(fp, p);
		if (report_chirp_has(r))
			report_chirp_point_json(fp, p);
		if (r->has_critical)
			json_point_critical(fp, p);
		fputc('}', fp);
	}
	fputc(']', fp);
}

static void
json_vehicle_amp(FILE *fp, const zmp_vehicle_result *r, int full, int with_amp,
                 const zmp_manoeuvre_set *ms, int idx);

/* A vehicle block; with a manoeuvre set, its manoeuvre and tip-up keys
 * (report/manoeuvre_out.h) close it. */
static void
json_vehicle(FILE *fp, const zmp_results *res, const zmp_vehicle_result *r, int full, int idx)
{
	json_vehicle_amp(fp, r, full, 0, res->manoeuvre, idx);
}

/* WITH_AMP: a family member, "amplitude_deg" first (doc/output.md §5). */
static void
json_vehicle_amp(FILE *fp, const zmp_vehicle_result *r, int full, int with_amp,
                 const zmp_manoeuvre_set *ms, int idx)
{
	report_kv kv[REPORT_NDERIVED];
	int i;

	fputc('{', fp);
	if (with_amp) {
		report_json_pair(fp, "amplitude_deg", r->test.steer_amplitude * 180 / M_PI);
		fputs(", ", fp);
	}
	fputs("\"name\": ", fp);
	report_json_string(fp, r->name);
	fputs(", \"file\": ", fp);
	report_json_string(fp, r->file);
	fputs(", \"model\": ", fp);
	report_json_string(fp, r->model);
	fputs(", \"test\": ", fp);
	json_test(fp, &r->test);
	/* what the sweep used, and why not exact when exact was asked for
	 * (doc/output.md §2) */
	fprintf(fp, ", \"propagation\": \"%s\"", report_propagation_name(r->propagation));
	if (r->propagation_note[0]) {
		fputs(", \"propagation_note\": ", fp);
		report_json_string(fp, r->propagation_note);
	}
	fputs(", \"derived\": ", fp);
	{
		int n = 0;
		for (i = 0; i < REPORT_NDERIVED; i++)
			if (report_derived_applies(r, i))
				kv[n++] = (report_kv){ report_derived_key(i), report_derived_value(r, i) };
		report_json_object(fp, kv, n);
	}
	fputs(", \"eigenvalues\": [", fp);
	for (i = 0; i < r->neig; i++)
		fprintf(fp, "%s[%s, %s]", i ? ", " : "", report_n(r->eig_re[i]).s,
		        report_n(r->eig_im[i]).s);
	fputc(']', fp);
	if (full) {
		fputs(", \"metrics\": ", fp);
		json_metrics(fp, &r->metrics, r->slides_g);
		json_points(fp, r);
	}
	report_manoeuvre_vehicle_keys(fp, ms, idx);
	fputc('}', fp);
}

static void
json_delta(FILE *fp, const zmp_delta *d)
{
	report_kv kv[REPORT_NDELTA];
	int i, k;

	fputs(",\n \"delta\": {\"points\": [", fp);
	for (i = 0; i < d->npoints; i++) {
		for (k = 0; k < REPORT_NDELTA; k++)
			kv[k] = (report_kv){ report_delta_key(k), report_delta_value(&d->points[i], k) };
		fputs(i ? ",\n    " : "\n    ", fp);
		report_json_object(fp, kv, REPORT_NDELTA);
	}
	fputs("], \"metrics\": ", fp);
	json_metrics(fp, &d->metrics, NAN);
	fputc('}', fp);
}

/* The amplitude family beside the baseline: one vehicle block each, with
 * "amplitude_deg" first (doc/output.md §5). */
static void
json_family(FILE *fp, const zmp_results *r)
{
	int k;

	fputs(",\n \"family\": [", fp);
	for (k = 0; k < r->nfamily; k++) {
		fputs(k ? ",\n  " : "\n  ", fp);
		json_vehicle_amp(fp, &r->family[k], 1, 1, NULL, 0);
	}
	fputc(']', fp);
}

static void
json_results(FILE *fp, const zmp_results *r, int full)
{
	fprintf(fp, "{\"zmptui\": {\"version\": \"%s\"},\n \"baseline\": ", report_version());
	json_vehicle(fp, r, &r->baseline, full, 0);
	if (full && r->nfamily > 0)
		json_family(fp, r);
	if (r->has_variant) {
		fputs(",\n \"variant\": ", fp);
		json_vehicle(fp, r, &r->variant, full, 1);
		if (full)
			json_delta(fp, &r->delta);
	}
	if (full && r->measured)
		report_measured_json(fp, r->measured);
	if (full)
		report_design_json(fp, r->design);
	fputs("}\n", fp);
}

/* The delta point at baseline frequency F, or NULL outside the overlap. */
static const zmp_delta_point *
delta_at(const zmp_delta *d, double f)
{
	int i;

	for (i = 0; i < d->npoints; i++)
		if (d->points[i].freq_hz == f)
			return &d->points[i];
	return NULL;
}

/* The variant's cells of a row at baseline frequency F: the variant there
 * (interpolated in log f where the grids differ), empty outside its band;
 * then the delta, empty outside the overlap. */
static void
variant_cells(FILE *fp, char sep, const zmp_results *r, double f)
{
	const zmp_delta_point *dp = delta_at(&r->delta, f);
	zmp_point q;
	int have = results_point_at(&r->variant, f, &q) == 0;
	int k;

	for (k = 0; k < REPORT_NPOINT; k++) {
		if (have)
			report_table_cell(fp, sep, 0, report_point_value(&q, k));
		else
			report_table_empty(fp, sep);
	}
	for (k = 1; k < REPORT_NDELTA; k++) {
		if (dp)
			report_table_cell(fp, sep, 0, report_delta_value(dp, k));
		else
			report_table_empty(fp, sep);
	}
}

static const char *
crit_key(int k)
{
	return k == 0 ? "critical_steer_deg" : "critical_steer_load_deg";
}

static const char *
lift_by_key(int k)
{
	return k == 0 ? "lift_by" : "lift_wheel";
}

/* The tyre-load cells of point P (NULL: empty), then lift_by, lift_wheel
 * as words. */
static void
tyre_cells(FILE *fp, char sep, const zmp_point *p)
{
	int k;

	for (k = 0; k < REPORT_NTYRE; k++) {
		if (p)
			report_table_cell(fp, sep, 0, report_tyre_value(p, k));
		else
			report_table_empty(fp, sep);
	}
	fprintf(fp, "%c%s%c%s", sep, p ? report_lift_by(p) : "", sep,
	        p ? report_lift_wheel(p) : "");
}

/* The original columns first, in their places (doc/output.md §2), then the
 * tyre-load ones: the baseline's, and with a variant the variant's. */
static void
table_results(FILE *fp, char sep, const zmp_results *r)
{
	int i, k;

	report_table_header(fp, sep, NULL, report_point_key, 0, REPORT_NPOINT, 0);
	if (r->has_variant) {
		report_table_header(fp, sep, "variant_", report_point_key, 0, REPORT_NPOINT, 1);
		report_table_header(fp, sep, NULL, report_delta_key, 1, REPORT_NDELTA, 1);
	}
	report_table_header(fp, sep, NULL, report_tyre_key, 0, REPORT_NTYRE, 1);
	report_table_header(fp, sep, NULL, lift_by_key, 0, 2, 1);
	if (r->has_variant) {
		report_table_header(fp, sep, "variant_", report_tyre_key, 0, REPORT_NTYRE, 1);
		report_table_header(fp, sep, "variant_", lift_by_key, 0, 2, 1);
	}
	if (r->baseline.has_critical)
		report_table_header(fp, sep, NULL, crit_key, 0, 2, 1);
	if (report_chirp_has(&r->baseline))
		report_chirp_header(fp, sep, NULL);
	if (r->has_variant && report_chirp_has(&r->variant))
		report_chirp_header(fp, sep, "variant_");
	if (r->measured)
		report_measured_header(fp, sep, r->measured);
	fputc('\n', fp);
	for (i = 0; i < r->baseline.npoints; i++) {
		const zmp_point *p = &r->baseline.points[i];
		zmp_point q;
		for (k = 0; k < REPORT_NPOINT; k++)
			report_table_cell(fp, sep, k == 0, report_point_value(p, k));
		if (r->has_variant)
			variant_cells(fp, sep, r, p->freq_hz);
		tyre_cells(fp, sep, p);
		if (r->has_variant)
			tyre_cells(fp, sep, results_point_at(&r->variant, p->freq_hz, &q) == 0
			                    ? &q : NULL);
		if (r->baseline.has_critical) {   /* empty: no lift below steer_limit */
			report_table_cell(fp, sep, 0, p->crit_zmp_deg);
			report_table_cell(fp, sep, 0, p->crit_load_deg);
		}
		if (report_chirp_has(&r->baseline))
			report_chirp_cells(fp, sep, p);
		if (r->has_variant && report_chirp_has(&r->variant))
			report_chirp_cells(fp, sep, results_point_at(&r->variant, p->freq_hz, &q) == 0
			                            ? &q : NULL);
		if (r->measured)
			report_measured_cells(fp, sep, r->measured, p->freq_hz);
		fputc('\n', fp);
	}
}

/* KEY, then the baseline's V and, with a variant that has it, the variant's. */
static void
check_row(FILE *fp, char sep, const char *key, double b, int has_v, double v)
{
	fputs(key, fp);
	report_table_cell(fp, sep, 0, b);
	if (has_v)
		report_table_cell(fp, sep, 0, v);
	fputc('\n', fp);
}

static void
table_check(FILE *fp, char sep, const zmp_results *r)
{
	const zmp_vehicle_result *b = &r->baseline, *v = &r->variant;
	char key[64];
	int i, hv = r->has_variant;

	fprintf(fp, "key%cbaseline", sep);
	if (hv)
		fprintf(fp, "%cvariant", sep);
	fputc('\n', fp);
	for (i = 0; i < REPORT_NDERIVED; i++)
		if (report_derived_applies(b, i) || (hv && report_derived_applies(v, i)))
			check_row(fp, sep, report_derived_key(i), report_derived_value(b, i), hv,
			          hv ? report_derived_value(v, i) : 0);
	for (i = 0; i < b->neig; i++) {
		int vh = hv && i < v->neig;
		snprintf(key, sizeof key, "eigenvalue_%d_re", i + 1);
		check_row(fp, sep, key, b->eig_re[i], vh, vh ? v->eig_re[i] : 0);
		snprintf(key, sizeof key, "eigenvalue_%d_im", i + 1);
		check_row(fp, sep, key, b->eig_im[i], vh, vh ? v->eig_im[i] : 0);
	}
}

int
report_results(FILE *fp, zmp_format fmt, const zmp_results *r)
{
	if (fmt == ZMP_FMT_JSON)
		json_results(fp, r, 1);
	else
		table_results(fp, REPORT_SEP(fmt == ZMP_FMT_CSV), r);
	return ferror(fp) ? -1 : 0;
}

int
report_check(FILE *fp, zmp_format fmt, const zmp_results *r)
{
	if (fmt == ZMP_FMT_JSON)
		json_results(fp, r, 0);
	else
		table_check(fp, REPORT_SEP(fmt == ZMP_FMT_CSV), r);
	return ferror(fp) ? -1 : 0;
}

static int
vehicle_finite(const zmp_vehicle_result *v, const char *who, char *what, size_t len)
{
	int i, k;

	for (i = 0; i < v->npoints; i++) {
		for (k = 0; k < REPORT_NPOINT; k++)
			if (!isfinite(report_point_value(&v->points[i], k))) {
				snprintf(what, len, "%s f = %.6g Hz: %s is not finite", who,
				         v->points[i].freq_hz, report_point_key(k));
				return 0;
			}
		for (k = 0; k < REPORT_NTYRE; k++)
			if (k != REPORT_TYRE_LIFT_TIME &&
			    !isfinite(report_tyre_value(&v->points[i], k))) {
				snprintf(what, len, "%s f = %.6g Hz: %s is not finite", who,
				         v->points[i].freq_hz, report_tyre_key(k));
				return 0;
			}
	}
	for (i = 0; i < ZMP_NMETRICS; i++)
		if (!isfinite(zmp_metric_get(&v->metrics, i)) && !metric_nullable(i)) {
			snprintf(what, len, "%s: metric %s is not finite", who, report_metric_key(i));
			return 0;
		}
	return 1;
}

int
report_results_finite(const zmp_results *r, char *what, size_t len)
{
	int i;

	if (!vehicle_finite(&r->baseline, "baseline", what, len))
		return 0;
	for (i = 0; i < r->nfamily; i++)
		if (!vehicle_finite(&r->family[i], "family", what, len))
			return 0;
	if (r->has_variant) {
		if (!vehicle_finite(&r->variant, "variant", what, len))
			return 0;
		for (i = 0; i < r->delta.npoints; i++)
			if (!isfinite(r->delta.points[i].delta_gain_db) ||
			    !isfinite(r->delta.points[i].delta_phase_deg)) {
				snprintf(what, len, "delta f = %.6g Hz is not finite",
				         r->delta.points[i].freq_hz);
				return 0;
			}
	}
	return 1;
}
