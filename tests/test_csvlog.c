/* test_csvlog - the CSV-with-units reader: every error with its exact
 * FILE:LINE:COLUMN message, conversions to SI by hand, CRLF, a header-only
 * file, the whole-file reader. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "core/measured/csvlog.h"

#define PI 3.14159265358979323846

static char dir[256];
static char path[512];

static const csvlog_column cols[] = {
	{ "time", ZMP_Q_TIME, 1.0 },
	{ "steer", ZMP_Q_ANGLE, PI / 180 },
	{ "roll", ZMP_Q_ANGLE, PI / 180 },
	{ "ay", ZMP_Q_ACCEL, 0 },
};
#define NCOLS 4

static const char *
put(const char *text, size_t len)
{
	FILE *f;

	snprintf(path, sizeof path, "%s/t.csv", dir);
	f = fopen(path, "wb");
	if (f == NULL) {
		perror(path);
		exit(2);
	}
	fwrite(text, 1, len, f);
	fclose(f);
	return path;
}

/* Read TEXT whole; the message of its first error ("" if none), without
 * the directory. */
static const char *
first_error(const char *text, unsigned opts)
{
	static char err[600];
	csvlog *r;
	double row[NCOLS];
	int rc;

	err[0] = '\0';
	put(text, strlen(text));
	if (csvlog_open(path, cols, NCOLS, opts, &r, err, sizeof err) != 0) {
		CHECK(r == NULL);
	} else {
		while ((rc = csvlog_next(r, row, err, sizeof err)) == 1)
			;
		if (rc == 0)
			err[0] = '\0';
		else   /* spent: a second call fails too */
			CHECK(csvlog_next(r, row, (char[64]){ 0 }, 64) == -1);
		csvlog_close(r);
	}
	if (strncmp(err, dir, strlen(dir)) == 0)
		return err + strlen(dir) + 1;
	return err;
}

#define CHECK_ERR(text, opts, want) do { const char *e_ = first_error(text, opts); \
	check_count++; if (strcmp(e_, want) != 0) { check_failures++; \
	fprintf(stderr, "%s:%d: got  \"%s\"\n    want \"%s\"\n", __FILE__, __LINE__, e_, want); } \
	} while (0)

static const char *const H = "time [s], steer [deg], roll [rad], ay [m/s^2]\n";

static void
test_header_errors(void)
{
	CHECK_ERR("", CSVLOG_UNIFORM, "t.csv:1:1: empty file, expected a header line 'time [s], ...'");
	CHECK_ERR("   \n0,0,0,0\n", 0, "t.csv:1:1: blank header line, expected 'time [s], ...'");
	CHECK_ERR("time [s], steer [deg], rol [deg]\n", 0,
	          "t.csv:1:3: unknown column 'rol' (known: time, steer, roll, ay)");
	CHECK_ERR("time [s], steer [deg], steer [rad]\n", 0, "t.csv:1:3: duplicate column 'steer'");
	CHECK_ERR("steer [deg], roll [deg]\n", 0,
	          "t.csv:1:1: no 'time' column: the header must name 'time [s]'");
	CHECK_ERR("time [s], steer [m]\n", 0,
	          "t.csv:1:2: steer: unit 'm' is a length, expected an angle (rad)");
	CHECK_ERR("time [s],steer [dg]\n", 0,
	          "t.csv:1:2: steer: unknown unit 'dg', expected an angle (rad)");
	CHECK_ERR("time [s], ay [g], roll [deg/s]\n", 0,
	          "t.csv:1:3: roll: unit 'deg/s' is an angular rate, expected an angle (rad)");
	CHECK_ERR("time [s], ay\n", 0, "t.csv:1:2: ay: a unit is required, e.g. 'ay [...]'");
	CHECK_ERR("time [s], ay []\n", 0, "t.csv:1:2: ay: a unit is required, e.g. 'ay [...]'");
	CHECK_ERR("time [s], steer [deg\n", 0, "t.csv:1:2: 'steer [deg': expected 'name [unit]'");
	CHECK_ERR("time [s], steer [deg] x\n", 0,
	          "t.csv:1:2: 'steer [deg] x': expected 'name [unit]'");
	CHECK_ERR("time [s],, roll\n", 0, "t.csv:1:2: empty column name in the header");
	CHECK_ERR("time [s], st\xe9" "er [deg]\n", 0, "t.csv:1:2: invalid UTF-8 (byte 13 of the line)");
	CHECK_ERR("time [s], roll [\xc0\xae]\n", 0, "t.csv:1:2: invalid UTF-8 (byte 17 of the line)");
	/* a header-only file is a log of no samples, not an error */
	CHECK_ERR("time [s], steer [deg]\n", CSVLOG_UNIFORM, "");
	CHECK_ERR("time [s], steer [deg]", CSVLOG_UNIFORM, "");
	/* the degree sign and a BOM are text, not errors */
	CHECK_ERR("\xEF\xBB\xBFtime [s], steer [\xc2\xb0]\n0, 1\n", 0, "");
}

static void
test_line_errors(void)
{
	char buf[1024];

#define L(rest) (snprintf(buf, sizeof buf, "%s%s", H, rest), buf)
	CHECK_ERR(L("0, 1, 2, 3\n0.01, nan, 0, 0\n"), 0, "t.csv:3:2: steer: not a finite number 'nan'");
	CHECK_ERR(L("0, 1, 2, NaN\n"), 0, "t.csv:2:4: ay: not a finite number 'NaN'");
	CHECK_ERR(L("0, 1, inf, 0\n"), 0, "t.csv:2:3: roll: not a finite number 'inf'");
	CHECK_ERR(L("0, 1, -Infinity, 0\n"), 0, "t.csv:2:3: roll: not a finite number '-Infinity'");
	CHECK_ERR(L("0, 0x1p3, 0, 0\n"), 0, "t.csv:2:2: steer: hexadecimal is not accepted '0x1p3'");
	CHECK_ERR(L("0, 1e999, 0, 0\n"), 0, "t.csv:2:2: steer: not a number (or out of range) '1e999'");
	CHECK_ERR(L("0, 1.2.3, 0, 0\n"), 0, "t.csv:2:2: steer: not a number (or out of range) '1.2.3'");
	CHECK_ERR(L("0, abc, 0, 0\n"), 0, "t.csv:2:2: steer: not a number 'abc'");
	CHECK_ERR(L("0, 1 deg, 0, 0\n"), 0, "t.csv:2:2: steer: not a number '1 deg'");
	CHECK_ERR(L("0, , 0, 0\n"), 0, "t.csv:2:2: steer: empty field, expected a number");
	CHECK_ERR(L("0, 1, 2, 3\n\n0.02, 1, 2, 3\n"), 0, "t.csv:3:1: blank line, expected 4 fields");
	CHECK_ERR(L("0, 1, 2, 3\n \t\r\n"), 0, "t.csv:3:1: blank line, expected 4 fields");
	CHECK_ERR(L("0, 1, 2\n"), 0, "t.csv:2:4: too few fields: ay missing (the line has 3)");
	CHECK_ERR(L("0\n"), 0, "t.csv:2:2: too few fields: steer missing (the line has 1)");
	CHECK_ERR(L("0, 1, 2, 3, 4\n"), 0, "t.csv:2:5: too many fields (the header names 4)");
	CHECK_ERR(L("0, 1, 2, 3,\n"), 0, "t.csv:2:5: too many fields (the header names 4)");
	CHECK_ERR(L("0, 1, 2, 3\n0.01, 1\xff, 2, 3\n"), 0, "t.csv:3:2: invalid UTF-8 (byte 8 of the line)");
	/* valid UTF-8 that is not a number is a number error */
	CHECK_ERR(L("0, 1\xc2\xb0, 2, 3\n"), 0, "t.csv:2:2: steer: not a number '1\xc2\xb0'");
	/* time */
	CHECK_ERR(L("0, 0, 0, 0\n0.01, 0, 0, 0\n0.02, 0, 0, 0\n0.01, 0, 0, 0\n"), 0,
	          "t.csv:5:1: time: not increasing (0.01 s after 0.02 s)");
	CHECK_ERR(L("0, 0, 0, 0\n0, 0, 0, 0\n"), 0, "t.csv:3:1: time: not increasing (0 s after 0 s)");
	CHECK_ERR(L("0, 0, 0, 0\n0.01, 0, 0, 0\n0.02, 0, 0, 0\n0.04, 0, 0, 0\n"), CSVLOG_UNIFORM,
	          "t.csv:5:1: time: a gap of 0.02 s in samples 0.01 s apart (sampling must be "
	          "uniform within 1 %)");
	CHECK_ERR(L("0, 0, 0, 0\n0.01, 0, 0, 0\n0.0202, 0, 0, 0\n"), CSVLOG_UNIFORM,
	          "t.csv:4:1: time: interval 0.0102 s differs from the first, 0.01 s, by more than 1 %");
	/* 0.9 % off is uniform enough; without CSVLOG_UNIFORM any increase is */
	CHECK_ERR(L("0, 0, 0, 0\n0.01, 0, 0, 0\n0.02009, 0, 0, 0\n0.0301, 0, 0, 0\n"), CSVLOG_UNIFORM, "");
	CHECK_ERR(L("0, 0, 0, 0\n0.01, 0, 0, 0\n0.5, 0, 0, 0\n0.51, 0, 0, 0\n"), 0, "");
	/* the time column's own position is the one named */
	CHECK_ERR("steer [deg], time [ms]\n0, 0\n0, 10\n0, 30\n", CSVLOG_UNIFORM,
	          "t.csv:4:2: time: a gap of 0.02 s in samples 0.01 s apart (sampling must be "
	          "uniform within 1 %)");
#undef L
}

static void
test_text_errors(void)
{
	static char big[70000];
	const char nul[] = "time [s], steer [deg]\n0, 1\n0.01, \0\n";
	char err[600];
	csvlog *r;
	double row[NCOLS];

	put(nul, sizeof nul - 1);
	CHECK(csvlog_open(path, cols, NCOLS, 0, &r, err, sizeof err) == 0);
	CHECK(csvlog_next(r, row, err, sizeof err) == 1);
	CHECK(csvlog_next(r, row, err, sizeof err) == -1);
	CHECK_STR_CONTAINS(err, "t.csv:3:1: NUL byte in the file (not a text file?)");
	csvlog_close(r);

	memset(big, '1', sizeof big - 1);
	memcpy(big, "time [s]\n", 9);
	CHECK_ERR(big, 0, "t.csv:2:1: line longer than 64 KiB (not a log?)");

	snprintf(path, sizeof path, "%s/absent.csv", dir);
	CHECK(csvlog_open(path, cols, NCOLS, 0, &r, err, sizeof err) == -1);
	CHECK(r == NULL);
	CHECK_STR_CONTAINS(err, "absent.csv: No such file or directory");
}

static void
test_values(void)
{
	const char *text = "time [ms], steer [deg], ay [g], roll\r\n"
	                   "0, 180, 1, 90\r\n"
	                   "10, -90, 0.5, 0\r\n"
	                   "20,1e-3,-2,45\r\n";
	char err[600] = "";
	csvlog *r;
	double row[NCOLS];

	put(text, strlen(text));
	CHECK(csvlog_open(path, cols, NCOLS, CSVLOG_UNIFORM, &r, err, sizeof err) == 0);
	if (r == NULL) {
		fprintf(stderr, "%s\n", err);
		return;
	}
	CHECK(csvlog_has(r, "time") && csvlog_has(r, "steer") && csvlog_has(r, "ay")
	      && csvlog_has(r, "roll"));
	CHECK(csvlog_dt(r) == 0 && csvlog_count(r) == 0);
	CHECK(csvlog_next(r, row, err, sizeof err) == 1);
	CHECK_NEAR(row[0], 0, 0, 0);
	CHECK_NEAR(row[1], PI, 1e-15, 0);            /* deg -> rad */
	CHECK_NEAR(row[2], PI / 2, 1e-15, 0);        /* roll without a unit: degrees */
	CHECK_NEAR(row[3], 9.80665, 1e-15, 0);       /* g -> m/s^2 */
	CHECK(csvlog_next(r, row, err, sizeof err) == 1);
	CHECK_NEAR(row[0], 0.01, 1e-15, 0);          /* ms -> s */
	CHECK_NEAR(row[1], -PI / 2, 1e-15, 0);
	CHECK_NEAR(row[3], 4.903325, 1e-15, 0);
	CHECK_NEAR(csvlog_dt(r), 0.01, 1e-15, 0);
	CHECK(csvlog_next(r, row, err, sizeof err) == 1);
	CHECK_NEAR(row[1], 1e-3 * PI / 180, 1e-15, 0);
	CHECK_NEAR(row[3], -2 * 9.80665, 1e-15, 0);
	CHECK(csvlog_next(r, row, err, sizeof err) == 0);
	CHECK(csvlog_count(r) == 3);
	csvlog_close(r);

	/* a column the file lacks reads NAN and csvlog_has says so */
	put("time [s], steer [rad]\n0, 0.5\n", 29);
	CHECK(csvlog_open(path, cols, NCOLS, 0, &r, err, sizeof err) == 0);
	if (r != NULL) {
		CHECK(!csvlog_has(r, "roll") && !csvlog_has(r, "nope"));
		CHECK(csvlog_next(r, row, err, sizeof err) == 1);
		CHECK(row[1] == 0.5 && isnan(row[2]) && isnan(row[3]));
		csvlog_close(r);
	}
	csvlog_close(NULL);
}

static void
test_read_all(void)
{
	const char *text = "time [s], steer [rad]\n0, 1\n0.5, 2\n2, 3\n";
	csvlog_data d;
	char err[600] = "";

	put(text, strlen(text));
	CHECK(csvlog_read_all(path, cols, NCOLS, 0, &d, err, sizeof err) == 0);
	CHECK(d.n == 3 && d.nknown == NCOLS);
	CHECK(d.has[0] && d.has[1] && !d.has[2] && !d.has[3]);
	if (d.n == 3) {
		CHECK(d.v[2 * NCOLS + 0] == 2 && d.v[2 * NCOLS + 1] == 3);
		CHECK(isnan(d.v[1 * NCOLS + 3]));
	}
	csvlog_data_free(&d);
	CHECK(d.v == NULL && d.n == 0);

	/* not uniform: an error with UNIFORM, and OUT left empty */
	CHECK(csvlog_read_all(path, cols, NCOLS, CSVLOG_UNIFORM, &d, err, sizeof err) == -1);
	CHECK_STR_CONTAINS(err, "t.csv:4:1: time: a gap of 1.5 s");
	CHECK(d.v == NULL && d.n == 0 && d.has == NULL);

	/* many rows: the array grows */
	{
		FILE *f;
		int i;
		snprintf(path, sizeof path, "%s/t.csv", dir);
		f = fopen(path, "w");
		fprintf(f, "time [s], roll [deg]\n");
		for (i = 0; i < 1000; i++)
			fprintf(f, "%d, %d\n", i, i % 7);
		fclose(f);
		CHECK(csvlog_read_all(path, cols, NCOLS, CSVLOG_UNIFORM, &d, err, sizeof err) == 0);
		CHECK(d.n == 1000);
		if (d.n == 1000)
			CHECK_NEAR(d.v[999 * NCOLS + 2], 5 * PI / 180, 1e-15, 0);
		csvlog_data_free(&d);
	}
}

/* Every number reads as strtod reads it, bit for bit: the fast path for
 * short decimals and the full reader beyond it (long mantissas, large
 * exponents, leading zeros, signs). */
static void
test_numbers_exact(void)
{
	static const char *const fixed[] = {
		"0", "-0", "0.1", "0.3", "1e22", "1e23", "9007199254740993", "123456789012345678",
		"1234567890123456789", "0.000000000000000000000001", "4.9406564584124654e-300",
		"2.2250738585072014e-308", "179769313486231570000000000000000", "+7.5", "-.5",
		"5.", "1E-5", "0.1e+2", "00012.50"
	};
	enum { NRAND = 3000 };
	unsigned long long s = 12345;
	char (*txt)[40] = malloc((NRAND + 19) * sizeof *txt);
	csvlog_data d;
	char err[600];
	FILE *f;
	int i, n = 0, bad = 0;

	snprintf(path, sizeof path, "%s/t.csv", dir);
	f = fopen(path, "w");
	fprintf(f, "time [s], roll [rad]\n");
	for (i = 0; i < 19; i++)
		snprintf(txt[n++], 40, "%s", fixed[i]);
	for (i = 0; i < NRAND; i++) {
		int nd, e, k;
		char digits[24];
		s = s * 6364136223846793005ull + 1442695040888963407ull;
		nd = 1 + (int)((s >> 33) % 20);
		for (k = 0; k < nd; k++) {
			s = s * 6364136223846793005ull + 1442695040888963407ull;
			digits[k] = (char)('0' + (s >> 40) % 10);
		}
		digits[nd] = '\0';
		e = (int)((s >> 20) % 61) - 30;
		snprintf(txt[n++], 40, "%s%.1s.%se%d", (s >> 7) & 1 ? "-" : "", digits,
		         digits + 1, e);
	}
	for (i = 0; i < n; i++)
		fprintf(f, "%d, %s\n", i, txt[i]);
	fclose(f);
	CHECK(csvlog_read_all(path, cols, NCOLS, 0, &d, err, sizeof err) == 0);
	CHECK(d.n == (size_t)n);
	for (i = 0; i < n && (size_t)i < d.n; i++) {
		double want = strtod(txt[i], NULL);
		if (memcmp(&want, &d.v[i * NCOLS + 2], sizeof want) != 0 && bad++ < 5)
			fprintf(stderr, "%s: read %.17g, strtod %.17g\n", txt[i],
			        d.v[i * NCOLS + 2], want);
	}
	CHECK(bad == 0);
	csvlog_data_free(&d);
	free(txt);
}

int
main(void)
{
	const char *tmp = getenv("TMPDIR");

	snprintf(dir, sizeof dir, "%s/test_csvlog.XXXXXX", tmp && *tmp ? tmp : "/tmp");
	if (mkdtemp(dir) == NULL) {
		perror(dir);
		return 2;
	}
	test_header_errors();
	test_line_errors();
	test_text_errors();
	test_values();
	test_read_all();
	test_numbers_exact();
	snprintf(path, sizeof path, "%s/t.csv", dir);
	unlink(path);
	rmdir(dir);
	return check_done("test_csvlog");
}
