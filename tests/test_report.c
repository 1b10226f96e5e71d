/* test_report.c - the report layer: numbers, JSON strings, table headers
 * and rows, and the column lists, against values written out by hand. */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "report/columns.h"
#include "report/json.h"
#include "report/number.h"
#include "report/results_out.h"
#include "report/table.h"
#include "report/version.h"

#define CHECK_STR(got, want) do { const char *g_ = (got), *w_ = (want); check_count++; \
	if (strcmp(g_, w_) != 0) { check_failures++; \
	fprintf(stderr, "%s:%d: got \"%s\", want \"%s\"\n", __FILE__, __LINE__, g_, w_); } } while (0)

/* What WRITE(fp) writes, as a malloc'd string. */
#define CAPTURE(buf, stmt) do { size_t n_; FILE *fp = open_memstream(&(buf), &n_); \
	stmt; fclose(fp); } while (0)

static void
num_is(double v, const char *want)
{
	char buf[REPORT_NUM_LEN];

	CHECK(report_num_str(buf, sizeof buf, v) == 0);
	CHECK_STR(buf, want);
	CHECK_STR(report_n(v).s, want);
}

static void
test_numbers(void)
{
	char buf[REPORT_NUM_LEN], *s = NULL;

	num_is(0, "0");
	num_is(-0.0, "0");                    /* no sign where there is none */
	num_is(1, "1");
	num_is(-1.5, "-1.5");
	num_is(0.1, "0.1");
	num_is(1.0 / 3, "0.333333333333");    /* 12 significant digits */
	num_is(-2.0 / 3, "-0.666666666667");
	num_is(123456789012.0, "123456789012");
	num_is(1234567890123.0, "1.23456789012e+12");
	num_is(1e-300, "1e-300");
	num_is(-1.25e-7, "-1.25e-07");
	num_is(5e-324, "4.94065645841e-324");  /* the smallest denormal */
	num_is(1.7976931348623157e308, "1.79769313486e+308");
	/* NaN and infinities are refused, never written */
	CHECK(report_num_str(buf, sizeof buf, NAN) == -1 && buf[0] == '\0');
	CHECK(report_num_str(buf, sizeof buf, INFINITY) == -1 && buf[0] == '\0');
	CHECK(report_num_str(buf, sizeof buf, -INFINITY) == -1 && buf[0] == '\0');
	CHECK_STR(report_n(NAN).s, "");
	CAPTURE(s, CHECK(report_num(fp, NAN) == -1); CHECK(report_num(fp, 2.5) == 0));
	CHECK_STR(s, "2.5");
	free(s);
	CHECK(report_nz(-0.0) == 0 && !signbit(report_nz(-0.0)));
	CHECK(report_nz(-3) == -3);
}

/* A decimal comma in the caller's locale must not reach the output. */
static void
test_locale(void)
{
	static const char *const names[] = { "de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "nl_NL.UTF-8" };
	char probe[16];
	size_t i;

	for (i = 0; i < sizeof names / sizeof names[0]; i++)
		if (setlocale(LC_NUMERIC, names[i]) != NULL)
			break;
	snprintf(probe, sizeof probe, "%.1f", 0.5);
	if (i == sizeof names / sizeof names[0] || strcmp(probe, "0,5") != 0) {
		printf("test_report: no locale with a decimal comma here; that check skipped\n");
		setlocale(LC_NUMERIC, "C");
		return;
	}
	num_is(0.5, "0.5");
	num_is(-1234.25, "-1234.25");
	setlocale(LC_NUMERIC, "C");
}

static void
json_is(const char *in, const char *want)
{
	char *s = NULL;

	CAPTURE(s, report_json_string(fp, in));
	CHECK_STR(s, want);
	free(s);
}

static void
test_json(void)
{
	char *s = NULL;
	report_kv kv[3] = { { "a", 1 }, { "b_c", -0.0 }, { "d", -2.5e-9 } };

	json_is("", "\"\"");
	json_is("plain text", "\"plain text\"");
	json_is("say \"hi\"", "\"say \\\"hi\\\"\"");
	json_is("C:\\dir\\", "\"C:\\\\dir\\\\\"");
	json_is("a\nb\tc", "\"a\\nb\\tc\"");
	json_is("\r\b\f\x01\x1f\x7f", "\"\\u000d\\u0008\\u000c\\u0001\\u001f\\u007f\"");
	json_is(" ~", "\" ~\"");                                 /* 0x20, 0x7e: as they are */
	json_is("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x9a",  /* UTF-8 passed through */
	        "\"\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x9a\"");
	CAPTURE(s, report_json_object(fp, kv, 3));
	CHECK_STR(s, "{\"a\": 1, \"b_c\": 0, \"d\": -2.5e-09}");
	free(s);
	CAPTURE(s, report_json_object(fp, kv, 0));
	CHECK_STR(s, "{}");
	free(s);
}

static void
test_tables(void)
{
	char *s = NULL;

	CAPTURE(s, report_table_header(fp, '\t', NULL, report_point_key, 0, REPORT_NPOINT, 0));
	CHECK_STR(s, "freq_hz\tgain_db\tphase_deg\tlin_gain_db\tlin_phase_deg\tmargin\tpeak_margin");
	free(s);
	CAPTURE(s, report_table_header(fp, ',', "variant_", report_trace_name, 1, REPORT_NTRACE, 1));
	CHECK_STR(s, ",variant_steer,variant_y_zmp,variant_roll,variant_a_y");
	free(s);
	CAPTURE(s, report_table_cell(fp, ',', 1, 2); report_table_cell(fp, ',', 0, -0.0);
	        report_table_empty(fp, ','); report_table_cell(fp, ',', 0, NAN));
	CHECK_STR(s, "2,0,,");
	free(s);
	CHECK(REPORT_SEP(1) == ',' && REPORT_SEP(0) == '\t');
}

/* Each key names the unit it is listed with (dB, Hz, deg, m), so key and
 * unit lists cannot slip against each other. */
static int
unit_matches_key(const char *key, const char *unit)
{
	size_t n = strlen(key);
	static const struct { const char *suffix, *unit; } rule[] = {
		{ "_db", "dB" }, { "_hz", "Hz" }, { "_deg", "deg" }, { "_m", "m" },
		{ "_deg_per_g", "deg/g" }, { "_1_s", "1/s" }, { "_m_s", "m/s" }, { "_g", "g" },
	};
	size_t i;

	for (i = 0; i < sizeof rule / sizeof rule[0]; i++) {
		size_t k = strlen(rule[i].suffix);
		if (n > k && strcmp(key + n - k, rule[i].suffix) == 0)
			return strcmp(unit, rule[i].unit) == 0;
	}
	return strcmp(unit, "-") == 0;   /* margins and ratios */
}

static void
test_columns(void)
{
	zmp_point p;
	zmp_metrics m;
	zmp_trace tr;
	zmp_test t;
	char label[32];
	double tt[1] = { 1 }, st[1] = { 2 }, yz[1] = { 3 }, ro[1] = { 4 }, ay[1] = { 5 };
	int k;

	/* each point column reads the field its key names */
	memset(&p, 0, sizeof p);
	p.freq_hz = 1; p.gain_db = 2; p.phase_deg = 3; p.lin_gain_db = 4;
	p.lin_phase_deg = 5; p.margin = 6; p.peak_margin = 7;
	for (k = 0; k < REPORT_NPOINT; k++) {
		CHECK(report_point_value(&p, k) == k + 1);
		CHECK(unit_matches_key(report_point_key(k), report_point_unit(k)));
	}
	CHECK_STR(report_point_key(6), "peak_margin");
	/* metrics: the core's keys, each with the unit its name says */
	memset(&m, 0, sizeof m);
	m.notch_freq_hz = 7.5;
	m.roll_damping_ratio = 0.25;
	m.critical_steer_deg = 3;
	for (k = 0; k < ZMP_NMETRICS; k++) {
		const char *key = report_metric_key(k);
		CHECK(unit_matches_key(key, report_metric_unit(k)));
		if (strcmp(key, "notch_freq_hz") == 0)
			CHECK(zmp_metric_get(&m, k) == 7.5);
		if (strcmp(key, "roll_damping_ratio") == 0)
			CHECK(zmp_metric_get(&m, k) == 0.25);
		if (strcmp(key, "critical_steer_deg") == 0)
			CHECK(zmp_metric_get(&m, k) == 3);
	}
	CHECK_STR(report_metric_key(0), "dc_gain_db");
	CHECK_STR(report_metric_key(9), "critical_freq_hz");
	CHECK_STR(report_metric_key(13), "critical_steer_lin_deg");
	CHECK_STR(report_metric_key(ZMP_NMETRICS - 1), "srt_load_g");
	/* trace columns: names, arrays, labels and shown units */
	memset(&tr, 0, sizeof tr);
	tr.n = 1; tr.t = tt; tr.steer = st; tr.y_zmp = yz; tr.roll = ro; tr.a_y = ay;
	for (k = 0; k < REPORT_NTRACE; k++)
		CHECK(report_trace_column(&tr, k)[0] == k + 1);
	CHECK_STR(report_trace_name(0), "t");
	CHECK_STR(report_trace_name(2), "y_zmp");
	report_trace_label(label, sizeof label, 0);
	CHECK_STR(label, "t_s");
	report_trace_label(label, sizeof label, 1);
	CHECK_STR(label, "steer_rad");
	report_trace_label(label, sizeof label, 4);
	CHECK_STR(label, "a_y_m_s2");
	CHECK_STR(report_trace_cols[1].shown_unit, "deg");
	CHECK_NEAR(report_trace_cols[1].shown_scale * (M_PI / 2), 90, 1e-15, 0);
	CHECK(report_trace_cols[2].shown_scale == 1);
	/* test conditions: SI in JSON, degrees in the summaries */
	memset(&t, 0, sizeof t);
	t.steer_amplitude = M_PI / 90;   /* 2 deg */
	t.speed = 25;
	CHECK_STR(report_test_key(1), "steer_amplitude");
	CHECK(report_test_value(&t, 1) == M_PI / 90);
	CHECK_NEAR(report_test_shown(&t, 1), 2, 1e-14, 0);
	CHECK(report_test_shown(&t, 0) == 25);
	CHECK_STR(report_spacing_name(ZMP_SPACING_LINEAR), "linear");
	CHECK_STR(report_spacing_name(ZMP_SPACING_LOG), "log");
	/* derived: the summaries leave out two of the batch list */
	CHECK_STR(report_derived_key(0), "mass");
	CHECK_STR(report_derived_key(REPORT_NDERIVED - 1), "trim_steer");
	CHECK(!report_derived_in_summary(REPORT_NDERIVED - 1));
}

static int
count_fields(const char *line, size_t len, char sep)
{
	int n = 1;
	size_t i;

	for (i = 0; i < len; i++)
		n += line[i] == sep;
	return n;
}

static zmp_point
pt(double f, double g)
{
	zmp_point p;

	memset(&p, 0, sizeof p);
	p.freq_hz = f;
	p.gain_db = g;
	p.phase_deg = -90;
	p.lin_gain_db = g + 0.5;
	p.lin_phase_deg = -89.5;
	p.margin = 0.125;
	p.peak_margin = 0.25;
	p.state = ZMP_PT_SIMULATED;
	return p;
}

/* A baseline on 1, 2, 4 Hz and a variant on 1, 2 Hz: the 4 Hz row has
 * empty variant and delta cells, and every row as many cells as the header
 * has names. */
static void
test_results_table(void)
{
	static zmp_results r;
	zmp_point bp[3], vp[2];
	zmp_delta_point dp[2] = { { 1, -1, 0 }, { 2, 1.5, 0 } };
	char *s = NULL, what[128];
	const char *line, *nl;
	int rows = 0, k;

	memset(&r, 0, sizeof r);
	bp[0] = pt(1, -3.25); bp[1] = pt(2, 1); bp[2] = pt(4, -20);
	vp[0] = pt(1, -4.25); vp[1] = pt(2, 2.5);
	r.baseline.points = bp; r.baseline.npoints = 3;
	r.variant.points = vp; r.variant.npoints = 2;
	r.has_variant = 1;
	r.delta.points = dp; r.delta.npoints = 2;
	for (k = 0; k < 2; k++) {
		char sep = k ? ',' : '\t';
		CAPTURE(s, CHECK(report_results(fp, k ? ZMP_FMT_CSV : ZMP_FMT_TSV, &r) == 0));
		nl = strchr(s, '\n');
		/* the original columns, then the tyre-load ones of both (doc/output.md §5) */
		CHECK(nl != NULL && count_fields(s, (size_t)(nl - s), sep)
		      == 2 * REPORT_NPOINT + 2 + 2 * (REPORT_NTYRE + 2));
		for (rows = 0, line = nl + 1; (nl = strchr(line, '\n')) != NULL; line = nl + 1, rows++)
			CHECK(count_fields(line, (size_t)(nl - line), sep)
			      == 2 * REPORT_NPOINT + 2 + 2 * (REPORT_NTYRE + 2));
		CHECK(rows == 3);
		if (!k) {
			CHECK_STR_CONTAINS(s, "\tvariant_peak_margin\tdelta_gain_db\tdelta_phase_deg\t"
			                   "cop_gain_db\t");
			CHECK_STR_CONTAINS(s, "\tvariant_lift_by\tvariant_lift_wheel\n");
			CHECK_STR_CONTAINS(s, "\n1\t-3.25\t-90\t-2.75\t-89.5\t0.125\t0.25\t"
			                   "1\t-4.25\t-90\t-3.75\t-89.5\t0.125\t0.25\t-1\t0\t");
			/* outside the variant's band: its cells empty, the original and the tyre's */
			CHECK_STR_CONTAINS(s, "\n4\t-20\t-90\t-19.5\t-89.5\t0.125\t0.25\t\t\t\t\t\t\t\t\t\t");
			CHECK_STR_CONTAINS(s, "\t\t\t\t\t\t\t\t\t\t\t\n");
		} else {
			CHECK(strncmp(s, "freq_hz,gain_db,phase_deg,", 26) == 0);
		}
		free(s);
	}
	CAPTURE(s, CHECK(report_results(fp, ZMP_FMT_JSON, &r) == 0));
	CHECK_STR_CONTAINS(s, "{\"freq_hz\": 2, \"delta_gain_db\": 1.5, \"delta_phase_deg\": 0}");
	CHECK_STR_CONTAINS(s, "\"version\": \"");
	CHECK_STR_CONTAINS(s, report_version());
	free(s);
	CHECK(report_results_finite(&r, what, sizeof what));
	bp[1].lin_phase_deg = NAN;
	CHECK(!report_results_finite(&r, what, sizeof what));
	CHECK_STR_CONTAINS(what, "baseline f = 2 Hz: lin_phase_deg is not finite");
}

static void
test_formats(void)
{
	zmp_format f = ZMP_FMT_JSON;

	CHECK(report_parse_format("csv", &f) == 0 && f == ZMP_FMT_CSV);
	CHECK(report_parse_format("tsv", &f) == 0 && f == ZMP_FMT_TSV);
	CHECK(report_parse_format("json", &f) == 0 && f == ZMP_FMT_JSON);
	CHECK(report_parse_format("JSON", &f) == -1 && f == ZMP_FMT_JSON);
	CHECK(report_parse_format("", &f) == -1);
#ifdef PACKAGE_VERSION
	CHECK_STR(report_version(), PACKAGE_VERSION);
#endif
}

int
main(void)
{
	test_numbers();
	test_locale();
	test_json();
	test_tables();
	test_columns();
	test_results_table();
	test_formats();
	return check_done("test_report");
}
