/* test_shard.c - a study's shard lines (doc/studies.md §4.1): the CRC-32
 * against its published check value and a bit-by-bit reference written
 * here, a record written and read back, the header's study and metric map,
 * and every reason the one check gives for a line that is not a complete
 * record (cut short, changed, another case's settings, a metric that is no
 * number, too few or too many fields or metrics, a bad status).  Lines are
 * forged by hand here, with this file's own CRC, so the check is not only
 * seen to accept what its own writer wrote. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "core/config/config.h"
#include "core/study/study.h"
#include "report/study_shard.h"

#define EX ZMP_SRCDIR "/share/zmptui/examples/"

/* CRC-32 one bit at a time (the reflected polynomial 0xedb88320). */
static uint32_t
crc_ref(const char *p, size_t n)
{
	uint32_t c = 0xffffffffu;

	while (n--) {
		c ^= (unsigned char)*p++;
		for (int k = 0; k < 8; k++)
			c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
	}
	return ~c;
}

/* BODY with its checksum and end of line, into a malloc'd line. */
static char *
framed(const char *body)
{
	size_t n = strlen(body);
	char *l = malloc(n + 11);

	snprintf(l, n + 11, "%s\t%08lx\n", body, (unsigned long)crc_ref(body, n));
	return l;
}

static zmp_study *s;
static zmp_config *base;
static shard_hdr hdr;

/* The check of BODY (framed here): 0 or -1; WHY has the reason. */
static int
check_body(const char *body, shard_rec *r, char *why, size_t len)
{
	char *l = framed(body);
	int rc = shard_check(s, &hdr, l, strlen(l), r, why, len);

	free(l);
	return rc;
}

#define REFUSED(body, want) do { shard_rec r_; char w_[256] = ""; \
	CHECK(check_body(body, &r_, w_, sizeof w_) == -1); CHECK_STR_CONTAINS(w_, want); } while (0)

static void
test_crc(void)
{
	char buf[64];

	CHECK(shard_crc32("123456789", 9) == 0xcbf43926u);   /* the published check value */
	CHECK(shard_crc32("", 0) == 0);
	for (int n = 0; n < 40; n++) {   /* every length through the 8-byte steps' tails */
		for (int k = 0; k < n; k++)
			buf[k] = (char)(k * 37 + n);
		CHECK(shard_crc32(buf, (size_t)n) == crc_ref(buf, (size_t)n));
	}
}

/* Case 4 of mass 2500 2600 kg x speed 20 25 30 m/s is 2600 kg, 25 m/s. */
static const char *const SET4 = "mass=2600 kg;speed=25 m/s";

static void
test_header(void)
{
	shard_buf b = { 0 };
	char why[256];
	shard_hdr h;

	shard_header(&b, 0x0123456789abcdefULL, "node\t1", 42, 1234567890123ULL, 1);
	CHECK(shard_parse_header(b.p, b.len, 0x0123456789abcdefULL, &h, why, sizeof why) == 0);
	CHECK(h.created == 1234567890123ULL && h.critical == 1 && h.nitems == ZMP_NMETRICS);
	for (int m = 0; m < ZMP_NMETRICS; m++)
		CHECK(h.map[m] == m);
	CHECK_STR_CONTAINS(b.p, "host\tnode\\t1\tpid");   /* the tab in the name escaped */
	CHECK(shard_parse_header(b.p, b.len, 1, &h, why, sizeof why) == -2);
	CHECK_STR_CONTAINS(why, "a shard of another study (its hash 0123456789abcdef, this "
	                   "folder's study.cfg 0000000000000001)");
	b.p[3] ^= 1;
	CHECK(shard_parse_header(b.p, b.len, 0x0123456789abcdefULL, &h, why, sizeof why) == -1);
	CHECK_STR_CONTAINS(why, "checksum");
	shard_buf_free(&b);
	/* metrics by name: a header of two, in another order, one unknown */
	char body[256], *l;
	snprintf(body, sizeof body, "zmptui-study-shard\t1\tstudy\t%016llx\thost\th\tpid\t1\t"
	         "created\t5\tcritical\t0\tmetrics\tpeak_freq_hz;no_such;dc_gain_db",
	         (unsigned long long)study_hash(s));
	l = framed(body);
	CHECK(shard_parse_header(l, strlen(l), study_hash(s), &h, why, sizeof why) == 0);
	CHECK(h.nitems == 3 && h.map[0] == 2 && h.map[2] == 0 && h.map[1] == -1);
	free(l);
	l = framed("zmptui-study-shard\t2\tstudy\t0000000000000001\thost\th\tpid\t1\tcreated\t5\t"
	           "critical\t0\tmetrics\tdc_gain_db");
	CHECK(shard_parse_header(l, strlen(l), 1, &h, why, sizeof why) == -1);
	CHECK_STR_CONTAINS(why, "format version 2");
	free(l);
}

static void
test_records(void)
{
	shard_buf b = { 0 };
	zmp_metrics m;
	shard_rec r;
	char why[256], body[1024], nums[512] = "";
	zmp_config *c = config_dup(base);
	zmp_err err;

	/* written by the writer, read back by the check */
	memset(&m, 0, sizeof m);
	for (int k = 0; k < ZMP_NMETRICS; k++)
		*zmp_metric_ptr(&m, k) = k == 1 ? NAN : 1.5 * k - 3;
	CHECK(study_apply(s, 4, c, &err) == 0);
	shard_record(&b, s, 4, base, c, &m, NULL);
	CHECK(b.len > 10 && b.p[b.len - 1] == '\n');
	CHECK(shard_check(s, &hdr, b.p, b.len, &r, why, sizeof why) == 0);
	CHECK(r.index == 4 && !r.failed && r.error == NULL);
	for (int k = 0; k < ZMP_NMETRICS; k++)
		CHECK(k == 1 ? isnan(r.metrics[k]) : r.metrics[k] == 1.5 * k - 3);
	shard_buf_free(&b);
	shard_record(&b, s, 5, base, NULL, NULL, "unstable;\tsee\\here\n");
	CHECK(shard_check(s, &hdr, b.p, b.len, &r, why, sizeof why) == 0);
	CHECK(r.index == 5 && r.failed && strcmp(r.error, "unstable;\tsee\\here\n") == 0);
	shard_buf_free(&b);
	config_free(c);

	/* forged here: the fields as doc/studies.md §4.1 gives them */
	for (int k = 0; k < ZMP_NMETRICS; k++)
		snprintf(nums + strlen(nums), sizeof nums - strlen(nums), "%s%d", k ? ";" : "", k);
	snprintf(body, sizeof body, "4\tok\t%s\t\t%s\t", SET4, nums);
	CHECK(check_body(body, &r, why, sizeof why) == 0 && r.metrics[3] == 3);
	snprintf(body, sizeof body, "3\tok\t%s\t\t%s\t", SET4, nums);
	REFUSED(body, "its settings are not case 3's");
	snprintf(body, sizeof body, "4\tdone\t%s\t\t%s\t", SET4, nums);
	REFUSED(body, "status 'done' is not ok or failed");
	snprintf(body, sizeof body, "6\tok\t%s\t\t%s\t", SET4, nums);
	REFUSED(body, "not a case of the study (0-5)");
	snprintf(body, sizeof body, "4\tok\t%s\t\t%s;7\t", SET4, nums);
	REFUSED(body, "more metrics than its shard's header names");
	snprintf(body, sizeof body, "4\tok\t%s\t\t1;2\t", SET4);
	REFUSED(body, "2 metrics, not the");
	snprintf(body, sizeof body, "4\tok\t%s\t\tx%s\t", SET4, nums);
	REFUSED(body, "metric 1 'x0' is not a number");
	snprintf(body, sizeof body, "4\tok\t%s\t\tinf%s\t", SET4, nums + 1);
	REFUSED(body, "is not a number");
	snprintf(body, sizeof body, "4\tok\t%s\t\t%s\tan error", SET4, nums);
	REFUSED(body, "an ok case with an error");
	snprintf(body, sizeof body, "5\tfailed\tmass=2600 kg;speed=30 m/s\t\t\t");
	REFUSED(body, "a failed case without its error");
	snprintf(body, sizeof body, "4\tok\t%s\t%s\t", SET4, nums);
	REFUSED(body, "5 fields, not 6");

	/* framing: cut short, changed, no checksum */
	snprintf(body, sizeof body, "4\tok\t%s\t\t%s\t", SET4, nums);
	char *l = framed(body);
	size_t n = strlen(l);
	CHECK(shard_check(s, &hdr, l, n - 1, &r, why, sizeof why) == -1 && r.index == 4);
	CHECK_STR_CONTAINS(why, "cut short");
	free(l);
	l = framed(body);
	l[8] ^= 1;
	CHECK(shard_check(s, &hdr, l, n, &r, why, sizeof why) == -1);
	CHECK_STR_CONTAINS(why, "its checksum does not match");
	free(l);
	CHECK(shard_check(s, &hdr, (char[]){ "4\tok\n" }, 5, &r, why, sizeof why) == -1);
	CHECK_STR_CONTAINS(why, "no checksum");
}

int
main(void)
{
	static const char text[] = "[study]\nbase = gmc2500-unladen.cfg\n[vary mass]\n"
	                           "values = 2500 2600 kg\n[vary speed]\nrange = 20 .. 30 m/s\n"
	                           "steps = 3\n";
	zmp_err err;
	shard_buf b = { 0 };
	char why[256];

	base = config_load(EX "gmc2500-unladen.cfg", &err);
	s = base ? study_load_string(text, strlen(text), "t.study", EX, &err) : NULL;
	if (s == NULL || study_resolve(s, base, &err) != 0) {
		fprintf(stderr, "test_shard: %s\n", err.msg);
		return 1;
	}
	shard_header(&b, study_hash(s), "h", 1, 1, 0);
	CHECK(shard_parse_header(b.p, b.len, study_hash(s), &hdr, why, sizeof why) == 0);
	shard_buf_free(&b);
	test_crc();
	test_header();
	test_records();
	study_free(s);
	config_free(base);
	return check_done("test_shard");
}
