#include "batch/output.h"

#include <math.h>
#include <string.h>

#ifndef PACKAGE_VERSION
#define PACKAGE_VERSION "unknown"
#endif

#define NUM "%.12g"

double
output_nz(double v)
{
	return v == 0 ? 0.0 : v;
}

static const char *const point_keys[] = {
	"freq_hz", "gain_db", "phase_deg", "lin_gain_db", "lin_phase_deg",
	"margin", "peak_margin"
};
#define NPOINTKEYS 7

static double
point_val(const zmp_point *p, int k)
{
	switch (k) {
	case 0: return p->freq_hz;
	case 1: return p->gain_db;
	case 2: return p->phase_deg;
	case 3: return p->lin_gain_db;
	case 4: return p->lin_phase_deg;
	case 5: return p->margin;
	default: return p->peak_margin;
	}
}

int
output_parse_format(const char *s, zmp_format *f)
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

void
output_json_string(FILE *fp, const char *s)
{
	const unsigned char *p = (const unsigned char *)s;

	fputc('"', fp);
	for (; *p; p++) {
		if (*p == '"' || *p == '\\')
			fprintf(fp, "\\%c", *p);
		else if (*p == '\n')
			fputs("\\n", fp);
		else if (*p == '\t')
			fputs("\\t", fp);
		else if (*p < 0x20 || *p == 0x7f)
			fprintf(fp, "\\u%04x", *p);
		else
			fputc(*p, fp);
	}
	fputc('"', fp);
}

/* A list of "key": number pairs. */
struct kv { const char *k; double v; };

static void
json_object(FILE *fp, const struct kv *kv, int n)
{
	int i;

	fputc('{', fp);
	for (i = 0; i < n; i++)
		fprintf(fp, "%s\"%s\": " NUM, i ? ", " : "", kv[i].k, output_nz(kv[i].v));
	fputc('}', fp);
}

static int
test_kv(const zmp_test *t, struct kv *kv)
{
	int n = 0;

	kv[n++] = (struct kv){ "speed", t->speed };
	kv[n++] = (struct kv){ "steer_amplitude", t->steer_amplitude };
	kv[n++] = (struct kv){ "bank_angle", t->bank_angle };
	kv[n++] = (struct kv){ "f_min", t->f_min };
	kv[n++] = (struct kv){ "f_max", t->f_max };
	kv[n++] = (struct kv){ "points", t->points };
	kv[n++] = (struct kv){ "settle", t->settle };
	kv[n++] = (struct kv){ "cycles", t->cycles };
	kv[n++] = (struct kv){ "tolerance", t->tolerance };
	return n;
}

static int
derived_kv(const zmp_vehicle_result *r, struct kv *kv)
{
	const zmp_derived *d = &r->derived;
	int n = 0;

	kv[n++] = (struct kv){ "mass", d->m };
	kv[n++] = (struct kv){ "sprung_mass", d->ms };
	kv[n++] = (struct kv){ "cg_height", d->h };
	kv[n++] = (struct kv){ "h_s", d->hs };
	kv[n++] = (struct kv){ "roll_inertia", d->Ixx };
	kv[n++] = (struct kv){ "roll_inertia_axis", d->IxxR };
	kv[n++] = (struct kv){ "pitch_inertia", d->Iyy };
	kv[n++] = (struct kv){ "yaw_inertia", d->Izz };
	kv[n++] = (struct kv){ "product_inertia_xz", d->Ixz };
	kv[n++] = (struct kv){ "cg_to_front_axle", d->a };
	kv[n++] = (struct kv){ "cg_to_rear_axle", d->b };
	kv[n++] = (struct kv){ "ssf", d->ssf };
	/* beyond the contract's list: useful and harmless */
	kv[n++] = (struct kv){ "track_width", d->T };
	kv[n++] = (struct kv){ "product_inertia_yz", d->Iyz };
	kv[n++] = (struct kv){ "sprung_cg_height", d->zs };
	kv[n++] = (struct kv){ "trim_steer", r->delta_trim };
	return n;
}

static void
json_vehicle(FILE *fp, const zmp_vehicle_result *r, int full)
{
	struct kv kv[32];
	int i, k, n;

	fputs("{\"name\": ", fp);
	output_json_string(fp, r->name);
	fputs(", \"file\": ", fp);
	output_json_string(fp, r->file);
	fputs(", \"test\": ", fp);
	n = test_kv(&r->test, kv);
	/* spacing is the one text value of [test] */
	fputc('{', fp);
	for (i = 0; i < n; i++)
		fprintf(fp, "\"%s\": " NUM ", ", kv[i].k, output_nz(kv[i].v));
	fprintf(fp, "\"spacing\": \"%s\"}", r->test.spacing == ZMP_SPACING_LINEAR ? "linear" : "log");
	fputs(", \"derived\": ", fp);
	json_object(fp, kv, derived_kv(r, kv));
	fputs(", \"eigenvalues\": [", fp);
	for (i = 0; i < r->neig; i++)
		fprintf(fp, "%s[" NUM ", " NUM "]", i ? ", " : "", output_nz(r->eig_re[i]), output_nz(r->eig_im[i]));
	fputc(']', fp);
	if (full) {
		fputs(", \"metrics\": ", fp);
		for (i = 0; i < ZMP_NMETRICS; i++)
			kv[i] = (struct kv){ zmp_metric_names[i], zmp_metric_get(&r->metrics, i) };
		json_object(fp, kv, ZMP_NMETRICS);
		fputs(", \"points\": [", fp);
		for (i = 0; i < r->npoints; i++) {
			for (k = 0; k < NPOINTKEYS; k++)
				kv[k] = (struct kv){ point_keys[k], point_val(&r->points[i], k) };
			fputs(i ? ",\n    " : "\n    ", fp);
			json_object(fp, kv, NPOINTKEYS);
		}
		fputc(']', fp);
	}
	fputc('}', fp);
}

static void
json_results(FILE *fp, const zmp_results *r, int full)
{
	int i;
	struct kv kv[ZMP_NMETRICS];

	fprintf(fp, "{\"zmptui\": {\"version\": \"%s\"},\n \"baseline\": ", PACKAGE_VERSION);
	json_vehicle(fp, &r->baseline, full);
	if (r->has_variant) {
		fputs(",\n \"variant\": ", fp);
		json_vehicle(fp, &r->variant, full);
		if (full) {
			fputs(",\n \"delta\": {\"points\": [", fp);
			for (i = 0; i < r->delta.npoints; i++) {
				const zmp_delta_point *p = &r->delta.points[i];
				fprintf(fp, "%s{\"freq_hz\": " NUM ", \"delta_gain_db\": " NUM
				        ", \"delta_phase_deg\": " NUM "}", i ? ",\n    " : "\n    ",
				        p->freq_hz, output_nz(p->delta_gain_db), output_nz(p->delta_phase_deg));
			}
			fputs("], \"metrics\": ", fp);
			for (i = 0; i < ZMP_NMETRICS; i++)
				kv[i] = (struct kv){ zmp_metric_names[i], zmp_metric_get(&r->delta.metrics, i) };
			json_object(fp, kv, ZMP_NMETRICS);
			fputc('}', fp);
		}
	}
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

static void
table_results(FILE *fp, char sep, const zmp_results *r)
{
	int i, k;

	for (k = 0; k < NPOINTKEYS; k++) {
		if (k)
			fputc(sep, fp);
		fputs(point_keys[k], fp);
	}
	if (r->has_variant) {
		for (k = 0; k < NPOINTKEYS; k++)
			fprintf(fp, "%cvariant_%s", sep, point_keys[k]);
		fprintf(fp, "%cdelta_gain_db%cdelta_phase_deg", sep, sep);
	}
	fputc('\n', fp);
	for (i = 0; i < r->baseline.npoints; i++) {
		const zmp_point *p = &r->baseline.points[i];
		for (k = 0; k < NPOINTKEYS; k++) {
			if (k)
				fputc(sep, fp);
			fprintf(fp, NUM, output_nz(point_val(p, k)));
		}
		if (r->has_variant) {
			/* the variant at this baseline frequency (interpolated in
			 * log f where the grids differ); empty outside its band */
			const zmp_delta_point *dp = delta_at(&r->delta, p->freq_hz);
			zmp_point q;
			int have = results_point_at(&r->variant, p->freq_hz, &q) == 0;
			for (k = 0; k < NPOINTKEYS; k++) {
				fputc(sep, fp);
				if (have)
					fprintf(fp, NUM, output_nz(point_val(&q, k)));
			}
			fputc(sep, fp);
			if (dp)
				fprintf(fp, NUM, output_nz(dp->delta_gain_db));
			fputc(sep, fp);
			if (dp)
				fprintf(fp, NUM, output_nz(dp->delta_phase_deg));
		}
		fputc('\n', fp);
	}
}

static void
table_check(FILE *fp, char sep, const zmp_results *r)
{
	struct kv kb[32], kvv[32];
	int i, n, nv = 0;

	fprintf(fp, "key%cbaseline%s\n", sep, r->has_variant ? (sep == ',' ? ",variant" : "\tvariant") : "");
	n = derived_kv(&r->baseline, kb);
	if (r->has_variant)
		nv = derived_kv(&r->variant, kvv);
	for (i = 0; i < n; i++) {
		fprintf(fp, "%s%c" NUM, kb[i].k, sep, output_nz(kb[i].v));
		if (r->has_variant && i < nv)
			fprintf(fp, "%c" NUM, sep, output_nz(kvv[i].v));
		fputc('\n', fp);
	}
	for (i = 0; i < r->baseline.neig; i++) {
		fprintf(fp, "eigenvalue_%d_re%c" NUM, i + 1, sep, output_nz(r->baseline.eig_re[i]));
		if (r->has_variant && i < r->variant.neig)
			fprintf(fp, "%c" NUM, sep, output_nz(r->variant.eig_re[i]));
		fprintf(fp, "\neigenvalue_%d_im%c" NUM, i + 1, sep, output_nz(r->baseline.eig_im[i]));
		if (r->has_variant && i < r->variant.neig)
			fprintf(fp, "%c" NUM, sep, output_nz(r->variant.eig_im[i]));
		fputc('\n', fp);
	}
}

int
output_results(FILE *fp, zmp_format fmt, const zmp_results *r)
{
	if (fmt == ZMP_FMT_JSON)
		json_results(fp, r, 1);
	else
		table_results(fp, fmt == ZMP_FMT_CSV ? ',' : '\t', r);
	return ferror(fp) ? -1 : 0;
}

int
output_check(FILE *fp, zmp_format fmt, const zmp_results *r)
{
	if (fmt == ZMP_FMT_JSON)
		json_results(fp, r, 0);
	else
		table_check(fp, fmt == ZMP_FMT_CSV ? ',' : '\t', r);
	return ferror(fp) ? -1 : 0;
}

static int
vehicle_finite(const zmp_vehicle_result *v, const char *who, char *what, size_t len)
{
	int i, k;

	for (i = 0; i < v->npoints; i++)
		for (k = 0; k < NPOINTKEYS; k++)
			if (!isfinite(point_val(&v->points[i], k))) {
				snprintf(what, len, "%s f = %.6g Hz: %s is not finite", who,
				         v->points[i].freq_hz, point_keys[k]);
				return 0;
			}
	for (i = 0; i < ZMP_NMETRICS; i++)
		if (!isfinite(zmp_metric_get(&v->metrics, i))) {
			snprintf(what, len, "%s: metric %s is not finite", who, zmp_metric_names[i]);
			return 0;
		}
	return 1;
}

int
output_results_finite(const zmp_results *r, char *what, size_t len)
{
	int i;

	if (!vehicle_finite(&r->baseline, "baseline", what, len))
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
