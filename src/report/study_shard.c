/* study_shard.c - shard records and headers: writing them, and the one
 * check of a record (see study_shard.h; the format is doc/studies.md §4).
 *
 * A line is tab-separated fields and ends in a tab, eight hex digits of the
 * CRC-32 of everything before that tab, and '\n'.  Inside a field, lists
 * are ';'-separated and '\\', tab, newline, CR and ';' are escaped with a
 * backslash, so no field can hold the framing's characters.
 */
#include "report/study_shard.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/units.h"
#include "report/number.h"

/* ---- the text being written ----------------------------------------------- */

void
shard_buf_free(shard_buf *b)
{
	free(b->p);
	memset(b, 0, sizeof *b);
}

static void
put(shard_buf *b, const char *p, size_t n)
{
	if (b->nomem)
		return;
	if (b->len + n + 1 > b->cap) {
		size_t cap = b->cap ? b->cap : 512;
		char *q;
		while (b->len + n + 1 > cap)
			cap *= 2;
		if ((q = realloc(b->p, cap)) == NULL) {
			b->nomem = 1;
			return;
		}
		b->p = q;
		b->cap = cap;
	}
	memcpy(b->p + b->len, p, n);
	b->len += n;
	b->p[b->len] = '\0';
}

static void
puts_(shard_buf *b, const char *s)
{
	put(b, s, strlen(s));
}

/* S escaped: no tab, newline, CR or ';' of its own reaches the line. */
static void
put_escaped(shard_buf *b, const char *s)
{
	const char *run = s;

	for (; *s; s++) {
		const char *e = *s == '\\' ? "\\\\" : *s == '\t' ? "\\t" : *s == '\n' ? "\\n"
		              : *s == '\r' ? "\\r" : *s == ';' ? "\\;" : NULL;
		if (e == NULL)
			continue;
		put(b, run, (size_t)(s - run));
		puts_(b, e);
		run = s + 1;
	}
	put(b, run, (size_t)(s - run));
}

/* The checksum and the end of the line begun at START. */
static void
end_line(shard_buf *b, size_t start)
{
	char tail[16];

	if (b->nomem)
		return;
	snprintf(tail, sizeof tail, "\t%08lx\n",
	         (unsigned long)shard_crc32(b->p + start, b->len - start));
	puts_(b, tail);
}

/* Slicing by 8 (eight tables, eight bytes a step): --collect checks every
 * record, a million of them in a few hundred MB, twice. */
static uint32_t crc_table[8][256];
static int crc_ready;   /* filled once; every thread writes the same words */

static void
crc_init(void)
{
	uint32_t n, v;
	int k;

	for (n = 0; n < 256; n++) {
		v = n;
		for (k = 0; k < 8; k++)
			v = v & 1 ? 0xedb88320u ^ (v >> 1) : v >> 1;
		__atomic_store_n(&crc_table[0][n], v, __ATOMIC_RELAXED);
	}
	for (n = 0; n < 256; n++)
		for (k = 1; k < 8; k++) {
			v = crc_table[k - 1][n];
			__atomic_store_n(&crc_table[k][n], (v >> 8) ^ crc_table[0][v & 0xff],
			                 __ATOMIC_RELAXED);
		}
	__atomic_store_n(&crc_ready, 1, __ATOMIC_RELEASE);
}

uint32_t
shard_crc32(const char *p, size_t len)
{
	const unsigned char *q = (const unsigned char *)p;
	uint32_t c = 0xffffffffu;

	if (!__atomic_load_n(&crc_ready, __ATOMIC_ACQUIRE))
		crc_init();
	for (; len >= 8; len -= 8, q += 8) {
		uint32_t lo = c ^ ((uint32_t)q[0] | (uint32_t)q[1] << 8 | (uint32_t)q[2] << 16 |
		                   (uint32_t)q[3] << 24);
		c = crc_table[7][lo & 0xff] ^ crc_table[6][(lo >> 8) & 0xff] ^
		    crc_table[5][(lo >> 16) & 0xff] ^ crc_table[4][lo >> 24] ^
		    crc_table[3][q[4]] ^ crc_table[2][q[5]] ^ crc_table[1][q[6]] ^ crc_table[0][q[7]];
	}
	for (; len; len--, q++)
		c = crc_table[0][(c ^ *q) & 0xff] ^ (c >> 8);
	return c ^ 0xffffffffu;
}

void
shard_header(shard_buf *b, uint64_t hash, const char *host, long pid, uint64_t created,
             int critical)
{
	size_t start = b->len;
	char num[64];
	int m;

	snprintf(num, sizeof num, "%s\t%d\tstudy\t%016llx\thost\t", SHARD_MAGIC,
	         SHARD_VERSION, (unsigned long long)hash);
	puts_(b, num);
	put_escaped(b, host);
	snprintf(num, sizeof num, "\tpid\t%ld\tcreated\t%llu\tcritical\t%d\tmetrics\t", pid,
	         (unsigned long long)created, critical != 0);
	puts_(b, num);
	for (m = 0; m < ZMP_NMETRICS; m++) {
		if (m)
			puts_(b, ";");
		puts_(b, zmp_metric_names[m]);
	}
	end_line(b, start);
}

/* Case I's settings field: KEY=TEXT items. */
static void
put_settings(shard_buf *b, const zmp_study *s, long i)
{
	char text[256];
	int k, first = 1;

	for (k = 0; k < study_nkeys(s); k++)
		if (study_case_text(s, i, k, text, sizeof text) == 1) {
			if (!first)
				puts_(b, ";");
			put_escaped(b, study_key(s, k));
			puts_(b, "=");
			put_escaped(b, text);
			first = 0;
		}
}

void
shard_record(shard_buf *b, const zmp_study *s, long i, const zmp_config *base,
             const zmp_config *c, const zmp_metrics *metrics, const char *error)
{
	size_t start = b->len;
	char num[REPORT_NUM_LEN + 32], have[512], now[512];
	int k, m, first = 1;

	snprintf(num, sizeof num, "%ld\t%s\t", i, metrics ? "ok" : "failed");
	puts_(b, num);
	put_settings(b, s, i);
	puts_(b, "\t");
	for (k = 0; c != NULL && k < config_nkeys(c); k++) {
		zmp_keyinfo ki;
		if (config_key_at(c, k, &ki) != 0 ||
		    config_get_text(c, ki.key, now, sizeof now) != 0)
			continue;
		if (config_get_text(base, ki.key, have, sizeof have) == 0 && strcmp(have, now) == 0)
			continue;
		if (!first)
			puts_(b, ";");
		put_escaped(b, ki.key);
		puts_(b, "=");
		put_escaped(b, now);
		first = 0;
	}
	puts_(b, "\t");
	for (m = 0; metrics != NULL && m < ZMP_NMETRICS; m++) {
		if (m)
			puts_(b, ";");
		if (report_num_str(num, sizeof num, zmp_metric_get(metrics, m)) == 0)
			puts_(b, num);   /* a metric that is none (null) stays empty */
	}
	puts_(b, "\t");
	if (metrics == NULL)
		put_escaped(b, error && *error ? error : "failed");
	end_line(b, start);
}

/* ---- reading -------------------------------------------------------------- */

static int
why_(char *why, size_t len, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(why, len, fmt, ap);
	va_end(ap);
	return -1;
}

/* The fields of LINE: split at tabs after its checksum was checked.  N
 * fields at most; returns how many, or -1 with WHY. */
static int
split_checked(char *line, size_t len, char **field, int n, char *why, size_t whylen)
{
	char *tab, *end;
	unsigned long want;
	int k = 0;

	if (len == 0 || line[len - 1] != '\n')
		return why_(why, whylen, "cut short (no end of line)");
	line[--len] = '\0';
	if (strlen(line) != len)
		return why_(why, whylen, "holds a NUL byte");
	if ((tab = strrchr(line, '\t')) == NULL || strlen(tab + 1) != 8)
		return why_(why, whylen, "no checksum");
	want = strtoul(tab + 1, &end, 16);
	if (*end || (uint32_t)want != shard_crc32(line, (size_t)(tab - line)))
		return why_(why, whylen, "its checksum does not match");
	*tab = '\0';
	for (char *p = line;; p = tab + 1) {
		if (k == n)
			return why_(why, whylen, "more fields than a record has");
		field[k++] = p;
		if ((tab = strchr(p, '\t')) == NULL)
			break;
		*tab = '\0';
	}
	return k;
}

/* Unescape S in place up to the first unescaped ';' (or the end): returns
 * where the next item starts (NULL: none), or (char *)-1 for a bad escape. */
static char *
take_item(char *s)
{
	char *w = s;

	for (; *s && *s != ';'; s++) {
		if (*s != '\\') {
			*w++ = *s;
			continue;
		}
		switch (*++s) {
		case '\\': *w++ = '\\'; break;
		case 't': *w++ = '\t'; break;
		case 'n': *w++ = '\n'; break;
		case 'r': *w++ = '\r'; break;
		case ';': *w++ = ';'; break;
		default: return (char *)-1;
		}
	}
	char *next = *s == ';' ? s + 1 : NULL;
	*w = '\0';
	return next;
}

int
shard_parse_header(const char *line, size_t len, uint64_t hash, shard_hdr *h,
                   char *why, size_t whylen)
{
	char *copy = malloc(len + 1), *f[16], *end;
	int n, m, j, rc = -1;

	if (copy == NULL)
		return why_(why, whylen, "out of memory");
	memcpy(copy, line, len);
	copy[len] = '\0';
	memset(h, 0, sizeof *h);
	n = split_checked(copy, len, f, 16, why, whylen);
	if (n < 0)
		goto out;
	if (n != 14 || strcmp(f[0], SHARD_MAGIC) != 0 || strcmp(f[2], "study") != 0 ||
	    strcmp(f[10], "critical") != 0 || strcmp(f[12], "metrics") != 0) {
		why_(why, whylen, "not a zmptui study shard");
		goto out;
	}
	if (strcmp(f[1], "1") != 0) {
		why_(why, whylen, "a shard of format version %s (this zmptui reads %d)", f[1],
		     SHARD_VERSION);
		goto out;
	}
	h->hash = strtoull(f[3], &end, 16);
	if (*end || strlen(f[3]) != 16) {
		why_(why, whylen, "not a zmptui study shard");
		goto out;
	}
	h->created = strtoull(f[9], &end, 10);
	h->critical = strcmp(f[11], "1") == 0;
	if (h->hash != hash) {
		why_(why, whylen, "a shard of another study (its hash %s, this folder's "
		     "study.cfg %016llx)", f[3], (unsigned long long)hash);
		rc = -2;
		goto out;
	}
	for (m = 0; m < ZMP_NMETRICS; m++)
		h->map[m] = -1;
	/* the metrics by name, so a shard of a zmptui with more or fewer
	 * metrics still gives the ones both know */
	for (char *p = f[13]; p != NULL; h->nitems++) {
		char *name = p;
		p = take_item(p);
		if (p == (char *)-1) {
			why_(why, whylen, "a bad metric name");
			goto out;
		}
		for (j = 0; j < ZMP_NMETRICS; j++)
			if (strcmp(zmp_metric_names[j], name) == 0)
				h->map[j] = h->nitems;
	}
	rc = 0;
out:
	free(copy);
	return rc;
}

/* The case number a line starts with (-1: none of S's). */
static long
line_index(const zmp_study *s, const char *line, size_t len)
{
	char *end;
	long i;

	if (len == 0 || line[0] < '0' || line[0] > '9')
		return -1;
	i = strtol(line, &end, 10);
	return *end == '\t' && i >= 0 && i < study_ncases(s) ? i : -1;
}

int
shard_frame(const zmp_study *s, const char *line, size_t len, long *index, char *why,
            size_t whylen)
{
	const char *tab;
	size_t k;
	uint32_t want = 0;

	*index = line_index(s, line, len);
	if (len == 0 || line[len - 1] != '\n')
		return why_(why, whylen, "cut short (no end of line)");
	if (memchr(line, '\0', len) != NULL)
		return why_(why, whylen, "holds a NUL byte");
	if (len < 10 || *(tab = line + len - 10) != '\t')
		return why_(why, whylen, "no checksum");
	for (k = 1; k <= 8; k++) {
		int c = tab[k], d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
		if (d < 0)
			return why_(why, whylen, "no checksum");
		want = want << 4 | (uint32_t)d;
	}
	if (want != shard_crc32(line, (size_t)(tab - line)))
		return why_(why, whylen, "its checksum does not match");
	if (*index < 0)
		return why_(why, whylen, "not a case of the study (0-%ld)", study_ncases(s) - 1);
	return 0;
}

int
shard_check(const zmp_study *s, const shard_hdr *h, char *line, size_t len,
            shard_rec *r, char *why, size_t whylen)
{
	char *f[8], *end, *p;
	double item[ZMP_NMETRICS * 2];
	const char *itext[ZMP_NMETRICS * 2];
	shard_buf want = { 0 };
	int n, k, m, same;

	r->failed = 0;
	r->error = NULL;
	if (shard_frame(s, line, len, &r->index, why, whylen) != 0)
		return -1;
	/* framed: the fields, without the checksum */
	line[len - 10] = '\0';
	n = 0;
	for (p = line;; p = end + 1) {
		if (n == 8)
			return why_(why, whylen, "more fields than a record has");
		f[n++] = p;
		if ((end = strchr(p, '\t')) == NULL)
			break;
		*end = '\0';
	}
	if (n != 6)
		return why_(why, whylen, "%d fields, not 6 and the checksum", n);
	if (strcmp(f[1], "ok") == 0)
		r->failed = 0;
	else if (strcmp(f[1], "failed") == 0)
		r->failed = 1;
	else
		return why_(why, whylen, "status '%s' is not ok or failed", f[1]);
	put_settings(&want, s, r->index);
	if (want.nomem)
		return why_(why, whylen, "out of memory");
	same = strcmp(want.p ? want.p : "", f[2]) == 0;
	shard_buf_free(&want);
	if (!same)
		return why_(why, whylen, "its settings are not case %ld's", r->index);
	for (m = 0; m < ZMP_NMETRICS; m++) {
		r->metrics[m] = NAN;
		r->text[m] = NULL;
	}
	if (r->failed) {
		if (*f[4])
			return why_(why, whylen, "a failed case with metrics");
		for (p = f[5]; p != NULL && p != (char *)-1;)
			p = take_item(p);   /* the message: unescaped in place */
		if (p == (char *)-1 || *f[5] == '\0')
			return why_(why, whylen, "a failed case without its error");
		r->error = f[5];
		return 0;
	}
	if (*f[5])
		return why_(why, whylen, "an ok case with an error");
	for (p = f[4], k = 0; p != NULL; k++) {
		char *v = p;
		p = take_item(p);
		if (p == (char *)-1 || k >= h->nitems || k >= (int)(sizeof item / sizeof item[0]))
			return why_(why, whylen, "more metrics than its shard's header names");
		item[k] = NAN;
		itext[k] = *v ? v : NULL;
		if (*v && (units_strtod(v, &item[k]) != 0 || !isfinite(item[k])))
			return why_(why, whylen, "metric %d '%s' is not a number", k + 1, v);
	}
	if (k != h->nitems)
		return why_(why, whylen, "%d metrics, not the %d its shard's header names", k,
		            h->nitems);
	for (m = 0; m < ZMP_NMETRICS; m++)
		if (h->map[m] >= 0) {
			r->metrics[m] = item[h->map[m]];
			r->text[m] = itext[h->map[m]];
		}
	return 0;
}
