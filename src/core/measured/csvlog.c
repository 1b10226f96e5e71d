/* csvlog.c - the streaming CSV-with-units reader of csvlog.h.
 *
 * One line is held at a time in a fixed buffer (CSVLOG_LINE_MAX), read byte
 * by byte so that a NUL or an over-long line is caught where it is rather
 * than silently truncated: memory is the buffer and the header's columns,
 * whatever the file's size.  Numbers go through units_strtod, the config
 * reader's C-locale grammar, so a log refuses exactly what a .cfg refuses
 * (NaN, inf, hex floats, overflow).
 */
#define _POSIX_C_SOURCE 200809L

#include "core/measured/csvlog.h"
#include "core/base/infile.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config_int.h"   /* cfg_utf8_len: the same UTF-8 rule as configs */

/* Longest line accepted, bytes: a log line is a few numbers; a file with a
 * longer one is not a log (and must not make the reader grow without end). */
#define CSVLOG_LINE_MAX 65536

/* Longest column name kept for messages. */
#define CSVLOG_NAME_MAX 64

/* One column of the file, in the header's order. */
typedef struct filecol {
	int known;                  /* index into known[] */
	double factor;              /* SI per number */
	char name[CSVLOG_NAME_MAX]; /* as the header spells it */
} filecol;

struct csvlog {
	FILE *f;
	char *path;
	const csvlog_column *known;
	int nknown;
	unsigned options;
	filecol *cols;
	int ncols;
	int time_col;       /* index into cols */
	int *has;           /* nknown flags */
	char *line;         /* CSVLOG_LINE_MAX + 1 */
	size_t len;         /* bytes in line */
	long lineno;        /* of the line in line[] */
	size_t count;
	double t_prev, dt;
	int spent;
};

/* "FILE:LINE:COLUMN: what" into ERR. */
static void set_err(char *err, size_t errlen, const csvlog *r, long line, int col,
                    const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static void
set_err(char *err, size_t errlen, const csvlog *r, long line, int col,
        const char *fmt, ...)
{
	char what[448];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	snprintf(err, errlen, "%s:%ld:%d: %s", r->path, line, col, what);
}

/* Read the next line into r->line (without its LF or CRLF).  Returns 1, 0 at
 * the end of the file (nothing read), -1 with the message in ERR. */
static int
read_line(csvlog *r, char *err, size_t errlen)
{
	int c;
	size_t n = 0;

	r->lineno++;
	while ((c = getc_unlocked(r->f)) != EOF && c != '\n') {
		if (c == '\0') {
			set_err(err, errlen, r, r->lineno, 1, "NUL byte in the file (not a text "
			        "file?)");
			return -1;
		}
		if (n >= CSVLOG_LINE_MAX) {
			set_err(err, errlen, r, r->lineno, 1, "line longer than 64 KiB (not a "
			        "log?)");
			return -1;
		}
		r->line[n++] = (char)c;
	}
	if (ferror(r->f)) {
		set_err(err, errlen, r, r->lineno, 1, "read error: %s", strerror(errno));
		return -1;
	}
	if (c == EOF && n == 0)
		return 0;
	if (n > 0 && r->line[n - 1] == '\r')
		n--;
	r->line[n] = '\0';
	r->len = n;
	return 1;
}

/* The 1-based field of byte offset OFF in the current line. */
static int
field_of(const csvlog *r, size_t off)
{
	int col = 1;
	size_t i;

	for (i = 0; i < off && i < r->len; i++)
		if (r->line[i] == ',')
			col++;
	return col;
}

/* The current line is valid UTF-8, else -1 naming the field of the bad byte. */
static int
check_utf8(const csvlog *r, char *err, size_t errlen)
{
	const unsigned char *u = (const unsigned char *)r->line;
	size_t j;
	int l;

	for (j = 0; j < r->len; j += (size_t)l) {
		if (u[j] < 0x80) {
			l = 1;
			continue;
		}
		l = cfg_utf8_len(u + j, r->len - j);
		if (l == 0) {
			set_err(err, errlen, r, r->lineno, field_of(r, j),
			        "invalid UTF-8 (byte %zu of the line)", j + 1);
			return -1;
		}
	}
	return 0;
}

static char *
trim(char *s)
{
	char *e;

	while (*s == ' ' || *s == '\t')
		s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
		e--;
	*e = '\0';
	return s;
}

/* The names KNOWN offers, "time, steer, roll", for messages. */
static void
known_list(const csvlog *r, char *buf, size_t len)
{
	size_t n = 0;
	int j;

	buf[0] = '\0';
	for (j = 0; j < r->nknown && n < len; j++)
		n += (size_t)snprintf(buf + n, len - n, "%s%s", j ? ", " : "", r->known[j].name);
}

/* Header field FIELD (column COL, 1-based): "name [unit]" or "name". */
static int
parse_header_field(csvlog *r, char *field, int col, char *err, size_t errlen)
{
	char *name = field, *unit = NULL, *open = strchr(field, '[');
	const csvlog_column *k = NULL;
	const char *kind = NULL;
	filecol *fc = &r->cols[col - 1];
	char list[512];
	int j;

	if (open != NULL) {
		char *close = strchr(open, ']');
		if (close == NULL || *trim(close + 1) != '\0') {
			set_err(err, errlen, r, 1, col, "'%s': expected 'name [unit]'",
			        trim(field));
			return -1;
		}
		*open = '\0';
		*close = '\0';
		unit = trim(open + 1);
	}
	name = trim(name);
	if (*name == '\0') {
		set_err(err, errlen, r, 1, col, "empty column name in the header");
		return -1;
	}
	for (j = 0; j < r->nknown && k == NULL; j++)
		if (strcmp(r->known[j].name, name) == 0)
			k = &r->known[j];
	if (k == NULL) {
		known_list(r, list, sizeof list);
		set_err(err, errlen, r, 1, col, "unknown column '%s' (known: %s)", name, list);
		return -1;
	}
	j = (int)(k - r->known);
	if (r->has[j]) {
		set_err(err, errlen, r, 1, col, "duplicate column '%s'", name);
		return -1;
	}
	r->has[j] = 1;
	fc->known = j;
	snprintf(fc->name, sizeof fc->name, "%s", name);
	if (unit == NULL || *unit == '\0') {
		if (k->default_factor == 0) {
			set_err(err, errlen, r, 1, col, "%s: a unit is required, e.g. '%s [...]'",
			        name, name);
			return -1;
		}
		fc->factor = k->default_factor;
	} else if (units_factor(k->q, unit, &fc->factor, &kind) != 0) {
		char what[200];
		if (kind != NULL)
			snprintf(what, sizeof what, "unit '%s' is %s, expected %s (%s)", unit, kind,
			         units_kind(k->q), units_si_name(k->q));
		else
			snprintf(what, sizeof what, "unknown unit '%s', expected %s (%s)", unit,
			         units_kind(k->q), units_si_name(k->q));
		set_err(err, errlen, r, 1, col, "%s: %s", name, what);
		return -1;
	}
	if (strcmp(name, "time") == 0)
		r->time_col = col - 1;
	return 0;
}

static int
parse_header(csvlog *r, char *err, size_t errlen)
{
	char *p, *comma;
	int col, rc;

	rc = read_line(r, err, errlen);
	if (rc < 0)
		return -1;
	if (rc == 0) {
		set_err(err, errlen, r, 1, 1, "empty file, expected a header line "
		        "'time [s], ...'");
		return -1;
	}
	p = r->line;
	if (r->len >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0) {  /* a BOM */
		memmove(p, p + 3, r->len - 2);
		r->len -= 3;
	}
	if (check_utf8(r, err, errlen) != 0)
		return -1;
	if (*trim(p) == '\0') {
		set_err(err, errlen, r, 1, 1, "blank header line, expected 'time [s], ...'");
		return -1;
	}
	r->ncols = 1;
	for (comma = p; (comma = strchr(comma, ',')) != NULL; comma++)
		r->ncols++;
	r->cols = calloc((size_t)r->ncols, sizeof *r->cols);
	if (r->cols == NULL) {
		set_err(err, errlen, r, 1, 1, "out of memory");
		return -1;
	}
	for (col = 1; col <= r->ncols; col++) {
		comma = strchr(p, ',');
		if (comma != NULL)
			*comma = '\0';
		if (parse_header_field(r, p, col, err, errlen) != 0)
			return -1;
		if (comma != NULL)   /* the last field has none (NULL + 1 is UB) */
			p = comma + 1;
	}
	if (r->time_col < 0) {
		set_err(err, errlen, r, 1, 1, "no 'time' column: the header must name "
		        "'time [s]'");
		return -1;
	}
	return 0;
}

int
csvlog_open(const char *path, const csvlog_column *known, int nknown,
            unsigned options, csvlog **out, char *err, size_t errlen)
{
	csvlog *r = calloc(1, sizeof *r);
	int e;

	*out = NULL;
	if (r == NULL || (r->path = strdup(path)) == NULL
	    || (r->line = malloc(CSVLOG_LINE_MAX + 1)) == NULL
	    || (r->has = calloc((size_t)(nknown > 0 ? nknown : 1), sizeof *r->has)) == NULL) {
		snprintf(err, errlen, "%s: out of memory", path);
		csvlog_close(r);
		return -1;
	}
	r->known = known;
	r->nknown = nknown;
	r->options = options;
	r->time_col = -1;
	r->f = infile_fopen(path, &e);   /* never waits: a named pipe is refused */
	if (r->f == NULL) {
		snprintf(err, errlen, "%s: %s", path, infile_strerror(e));
		csvlog_close(r);
		return -1;
	}
	if (parse_header(r, err, errlen) != 0) {
		csvlog_close(r);
		return -1;
	}
	*out = r;
	return 0;
}

int
csvlog_has(const csvlog *r, const char *name)
{
	int j;

	for (j = 0; j < r->nknown; j++)
		if (strcmp(r->known[j].name, name) == 0)
			return r->has[j];
	return 0;
}

/* The common case of S, a plain decimal of at most 18 significant digits
 * and a small exponent ("0.01", "-8.222691561e-08"), into *OUT: an integer
 * mantissa below 2^53 times or over an exact power of ten <= 1e22 is one
 * correctly rounded operation, the same double strtod gives (Clinger's fast
 * path).  -1 for anything else, which units_strtod then reads or refuses:
 * logs are mostly such numbers, and strtod under a C locale was most of a
 * log's reading time. */
static int
fast_number(const char *s, double *out)
{
	static const double p10[23] = {
		1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13,
		1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
	};
	unsigned long long m = 0;
	int neg = 0, e10 = 0, digits = 0, ex = 0, eneg = 0, ed = 0;
	double v;

	if (*s == '+' || *s == '-')
		neg = *s++ == '-';
	for (; *s >= '0' && *s <= '9'; s++, digits++) {
		if (m >= 100000000000000000ull)
			return -1;
		m = m * 10 + (unsigned)(*s - '0');
	}
	if (*s == '.')
		for (s++; *s >= '0' && *s <= '9'; s++, digits++, e10--) {
			if (m >= 100000000000000000ull)
				return -1;
			m = m * 10 + (unsigned)(*s - '0');
		}
	if (digits == 0)
		return -1;
	if (*s == 'e' || *s == 'E') {
		s++;
		if (*s == '+' || *s == '-')
			eneg = *s++ == '-';
		for (; *s >= '0' && *s <= '9' && ed < 4; s++, ed++)
			ex = ex * 10 + (*s - '0');
		if (ed == 0)
			return -1;
		e10 += eneg ? -ex : ex;
	}
	if (*s != '\0' || m > (1ull << 53) || e10 < -22 || e10 > 22)
		return -1;
	v = e10 < 0 ? (double)m / p10[-e10] : (double)m * p10[e10];
	*out = neg ? -v : v;
	return 0;
}

/* FIELD of column COL (1-based) as SI into *V. */
static int
parse_value(csvlog *r, char *field, int col, double *v, char *err, size_t errlen)
{
	const filecol *fc = &r->cols[col - 1];
	char *s = trim(field);
	double x;

	if (*s == '\0') {
		set_err(err, errlen, r, r->lineno, col, "%s: empty field, expected a number",
		        fc->name);
		return -1;
	}
	if (fast_number(s, &x) != 0 && units_strtod(s, &x) != 0) {
		const char *why = "not a number";
		char t[8];
		size_t i;

		for (i = 0; s[i] && i + 1 < sizeof t; i++)
			t[i] = (char)(s[i] >= 'A' && s[i] <= 'Z' ? s[i] - 'A' + 'a' : s[i]);
		t[i] = '\0';
		if (strstr(t, "nan") || strstr(t, "inf"))
			why = "not a finite number";
		else if (strstr(t, "0x"))
			why = "hexadecimal is not accepted";
		else if (strspn(s, "+-.0123456789eE") == strlen(s))
			why = "not a number (or out of range)";
		{
			char what[160];
			snprintf(what, sizeof what, "%s '%.40s'", why, s);
			set_err(err, errlen, r, r->lineno, col, "%s: %s", fc->name, what);
		}
		return -1;
	}
	x *= fc->factor;
	if (!isfinite(x)) {
		set_err(err, errlen, r, r->lineno, col, "%s: out of range '%s'", fc->name, s);
		return -1;
	}
	*v = x;
	return 0;
}

/* Time T of the current line against the samples before it. */
static int
check_time(csvlog *r, double t, char *err, size_t errlen)
{
	char a[64], b[64];
	int col = r->time_col + 1;
	double step = t - r->t_prev;

	if (r->count == 0)
		return 0;
	if (!(step > 0)) {
		snprintf(a, sizeof a, "%.15g", t);
		snprintf(b, sizeof b, "%.15g", r->t_prev);
		set_err(err, errlen, r, r->lineno, col, "time: not increasing (%s s after "
		        "%s s)", a, b);
		return -1;
	}
	if (r->count == 1 || !(r->options & CSVLOG_UNIFORM))
		return 0;
	if (fabs(step - r->dt) > 0.01 * r->dt) {
		snprintf(a, sizeof a, "%.6g", step);
		snprintf(b, sizeof b, "%.6g", r->dt);
		set_err(err, errlen, r, r->lineno, col, step > 1.5 * r->dt
		        ? "time: a gap of %s s in samples %s s apart (sampling must be "
		          "uniform within 1 %%)"
		        : "time: interval %s s differs from the first, %s s, by more than 1 %%",
		        a, b);
		return -1;
	}
	return 0;
}

int
csvlog_next(csvlog *r, double *row, char *err, size_t errlen)
{
	char *p, *comma;
	int col, j, rc;
	double t = 0;

	if (r->spent) {
		snprintf(err, errlen, "%s: the reader stopped at an error", r->path);
		return -1;
	}
	rc = read_line(r, err, errlen);
	if (rc <= 0) {
		r->spent = rc < 0;
		return rc;
	}
	r->spent = 1;     /* until the line is found good */
	if (check_utf8(r, err, errlen) != 0)
		return -1;
	p = r->line;
	if (*trim(p) == '\0') {
		set_err(err, errlen, r, r->lineno, 1, "blank line, expected %d fields",
		        r->ncols);
		return -1;
	}
	for (j = 0; j < r->nknown; j++)
		row[j] = NAN;
	for (col = 1; ; col++) {
		comma = strchr(p, ',');
		if (comma != NULL)
			*comma = '\0';
		if (col > r->ncols) {
			char n[16];
			snprintf(n, sizeof n, "%d", r->ncols);
			set_err(err, errlen, r, r->lineno, col, "too many fields (the header "
			        "names %s)", n);
			return -1;
		}
		if (parse_value(r, p, col, &row[r->cols[col - 1].known], err, errlen) != 0)
			return -1;
		if (comma == NULL)
			break;
		p = comma + 1;
	}
	if (col < r->ncols) {
		char n[16];
		snprintf(n, sizeof n, "%d", col);
		set_err(err, errlen, r, r->lineno, col + 1, "too few fields: %s missing "
		        "(the line has %s)", r->cols[col].name, n);
		return -1;
	}
	t = row[r->cols[r->time_col].known];
	if (check_time(r, t, err, errlen) != 0)
		return -1;
	if (r->count == 1)
		r->dt = t - r->t_prev;
	r->t_prev = t;
	r->count++;
	r->spent = 0;
	return 1;
}

double
csvlog_dt(const csvlog *r)
{
	return r->count >= 2 ? r->dt : 0;
}

size_t
csvlog_count(const csvlog *r)
{
	return r->count;
}

void
csvlog_close(csvlog *r)
{
	if (r == NULL)
		return;
	if (r->f != NULL)
		fclose(r->f);
	free(r->path);
	free(r->line);
	free(r->cols);
	free(r->has);
	free(r);
}

int
csvlog_read_all(const char *path, const csvlog_column *known, int nknown,
                unsigned options, csvlog_data *out, char *err, size_t errlen)
{
	csvlog *r;
	size_t cap = 0;
	double *row;
	int rc, j;

	memset(out, 0, sizeof *out);
	if (csvlog_open(path, known, nknown, options, &r, err, errlen) != 0)
		return -1;
	out->nknown = nknown;
	out->has = calloc((size_t)(nknown > 0 ? nknown : 1), sizeof *out->has);
	row = malloc((size_t)(nknown > 0 ? nknown : 1) * sizeof *row);
	if (out->has == NULL || row == NULL)
		goto nomem;
	for (j = 0; j < nknown; j++)
		out->has[j] = r->has[j];
	while ((rc = csvlog_next(r, row, err, errlen)) == 1) {
		if (out->n == cap) {
			size_t ncap = cap ? 2 * cap : 256;
			double *nv = realloc(out->v, ncap * (size_t)nknown * sizeof *nv);
			if (nv == NULL)
				goto nomem;
			out->v = nv;
			cap = ncap;
		}
		memcpy(out->v + out->n * (size_t)nknown, row, (size_t)nknown * sizeof *row);
		out->n++;
	}
	free(row);
	csvlog_close(r);
	if (rc < 0) {
		csvlog_data_free(out);
		return -1;
	}
	return 0;
nomem:
	snprintf(err, errlen, "%s: out of memory", path);
	free(row);
	csvlog_close(r);
	csvlog_data_free(out);
	return -1;
}

void
csvlog_data_free(csvlog_data *d)
{
	free(d->v);
	free(d->has);
	memset(d, 0, sizeof *d);
}
