/* config.c - .cfg parsing, include merging, validation and edits.
 * Saving is in config_save.c; the layer model is described in config_int.h. */
#define _XOPEN_SOURCE 700

#include "core/config_int.h"
#include "core/vehicle.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define NUM(n, q, req) { n, q, KT_NUM, req, 1.0 }

const keydef cfg_vkeys[NVKEYS] = {
	{ "name", ZMP_Q_NONE, KT_TEXT, 0, 1.0 },
	NUM("mass", ZMP_Q_MASS, 1),
	NUM("sprung_mass", ZMP_Q_MASS, 1),
	NUM("cg_to_front_axle", ZMP_Q_LENGTH, 1),
	NUM("cg_to_rear_axle", ZMP_Q_LENGTH, 1),
	NUM("track_width", ZMP_Q_LENGTH, 1),
	NUM("cg_height", ZMP_Q_LENGTH, 1),
	NUM("roll_axis_height", ZMP_Q_LENGTH, 1),
	NUM("unsprung_cg_height", ZMP_Q_LENGTH, 1),
	NUM("roll_inertia", ZMP_Q_INERTIA, 1),
	NUM("pitch_inertia", ZMP_Q_INERTIA, 0),
	NUM("yaw_inertia", ZMP_Q_INERTIA, 1),
	NUM("product_inertia_xz", ZMP_Q_INERTIA, 0),
	NUM("product_inertia_yz", ZMP_Q_INERTIA, 0),
	NUM("cornering_stiffness_front", ZMP_Q_CORNERING, 1),
	NUM("cornering_stiffness_rear", ZMP_Q_CORNERING, 1),
	NUM("roll_stiffness", ZMP_Q_ROLL_STIFFNESS, 1),
	NUM("roll_damping", ZMP_Q_ROLL_DAMPING, 1),
};

const keydef cfg_pkeys[NPKEYS] = {
	NUM("mass", ZMP_Q_MASS, 1),
	NUM("x", ZMP_Q_LENGTH, 1),
	NUM("height", ZMP_Q_LENGTH, 1),
	NUM("roll_inertia", ZMP_Q_INERTIA, 0),
	NUM("pitch_inertia", ZMP_Q_INERTIA, 0),
	NUM("yaw_inertia", ZMP_Q_INERTIA, 0),
};

const keydef cfg_tkeys[NTKEYS] = {
	NUM("speed", ZMP_Q_SPEED, 0),
	{ "steer_amplitude", ZMP_Q_ANGLE, KT_NUM, 0, ZMP_DEG },
	{ "bank_angle", ZMP_Q_ANGLE, KT_NUM, 0, ZMP_DEG },
	NUM("f_min", ZMP_Q_FREQUENCY, 0),
	NUM("f_max", ZMP_Q_FREQUENCY, 0),
	{ "points", ZMP_Q_NONE, KT_INT, 0, 1.0 },
	{ "spacing", ZMP_Q_NONE, KT_SPACING, 0, 1.0 },
	{ "settle", ZMP_Q_NONE, KT_INT, 0, 1.0 },
	{ "cycles", ZMP_Q_NONE, KT_INT, 0, 1.0 },
	NUM("tolerance", ZMP_Q_NONE, 0),
};

enum { T_SPEED, T_STEER, T_BANK, T_FMIN, T_FMAX, T_POINTS, T_SPACING, T_SETTLE,
       T_CYCLES, T_TOL };

/* ---- small helpers ------------------------------------------------------ */

static int
is_ws(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

static char *
xstrdup(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);

	if (d != NULL)
		memcpy(d, s, n);
	return d;
}

static int
keyindex(const keydef *tab, int n, const char *name)
{
	int i;

	for (i = 0; i < n; i++)
		if (strcmp(tab[i].name, name) == 0)
			return i;
	return -1;
}

int
cfg_find_payload(const valset *vs, const char *name)
{
	int i;

	for (i = 0; i < vs->npay; i++)
		if (strcmp(vs->pay[i].name, name) == 0)
			return i;
	return -1;
}

static int
valid_payload_name(const char *s)
{
	if (*s == '\0')
		return 0;
	for (; *s; s++)
		if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z')
		      || (*s >= '0' && *s <= '9') || *s == '_' || *s == '-'))
			return 0;
	return 1;
}

/* Length of a valid UTF-8 sequence at S (N bytes left), 0 if invalid:
 * overlongs, surrogates and code points past U+10FFFF are refused too. */
static int
utf8_len(const unsigned char *s, size_t n)
{
	unsigned c = s[0];
	int len, i;
	unsigned cp;

	if (c < 0x80)
		return 1;
	if (c >= 0xC2 && c <= 0xDF)
		len = 2, cp = c & 0x1F;
	else if (c >= 0xE0 && c <= 0xEF)
		len = 3, cp = c & 0x0F;
	else if (c >= 0xF0 && c <= 0xF4)
		len = 4, cp = c & 0x07;
	else
		return 0;
	if ((size_t)len > n)
		return 0;
	for (i = 1; i < len; i++) {
		if ((s[i] & 0xC0) != 0x80)
			return 0;
		cp = (cp << 6) | (s[i] & 0x3F);
	}
	if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF
	    || (cp >= 0xD800 && cp <= 0xDFFF))
		return 0;
	return len;
}

/* ---- parsing one file --------------------------------------------------- */

typedef enum { SEC_NONE, SEC_VEHICLE, SEC_TEST, SEC_PAYLOAD } seckind;

typedef struct parser {
	const char *fname;
	int fileidx;
	int lineno;
	valset *vs;
	incinfo *inc;
	seckind sec;
	int pay;          /* current payload index in vs */
	section *cursec;
	int seen_section;
	zmp_err *err;
} parser;

static int perr(parser *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* "FILE:LINE: " + the message: every parse error names where it is. */
static int
perr(parser *p, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (p->err == NULL)
		return -1;
	p->err->cls = ZMP_EINPUT;
	n = snprintf(p->err->msg, sizeof p->err->msg, "%s:%d: ", p->fname, p->lineno);
	if (n > 0 && (size_t)n < sizeof p->err->msg) {
		va_start(ap, fmt);
		vsnprintf(p->err->msg + n, sizeof p->err->msg - (size_t)n, fmt, ap);
		va_end(ap);
	}
	return -1;
}

static void
close_section(parser *p, int lastline)
{
	if (p->cursec != NULL)
		p->cursec->end = lastline;
	p->cursec = NULL;
}

static int
open_section(parser *p, char *s)
{
	char label[ZMP_NAME_MAX + 16], first[32];
	char *name;
	size_t n = strlen(s);
	section *sec;
	int i;

	while (n > 0 && is_ws(s[n - 1]))
		s[--n] = '\0';
	while (is_ws(*s))
		s++;
	snprintf(label, sizeof label, "[%.*s]", ZMP_NAME_MAX, s);
	i = 0;
	while (s[i] && !is_ws(s[i]) && i < (int)sizeof first - 1) {
		first[i] = s[i];
		i++;
	}
	first[i] = '\0';
	name = s + i;
	while (is_ws(*name))
		name++;
	close_section(p, p->lineno - 1);

	if (strcmp(s, "vehicle") == 0) {
		p->sec = SEC_VEHICLE;
		sec = &p->vs->vsec;
	} else if (strcmp(s, "test") == 0) {
		p->sec = SEC_TEST;
		sec = &p->vs->tsec;
	} else if (strcmp(first, "payload") == 0 && s[i] == '\0') {
		return perr(p, "%s: a payload section needs a name: [payload NAME]", label);
	} else if (strcmp(first, "payload") == 0 && is_ws(s[i])) {
		if (!valid_payload_name(name))
			return perr(p, "%s: bad payload name '%s' (letters, digits, '_' and '-' only)",
			            label, name);
		if (strlen(name) >= ZMP_NAME_MAX)
			return perr(p, "%s: payload name too long", label);
		i = cfg_find_payload(p->vs, name);
		if (i >= 0) {
			char first_at[32];
			snprintf(first_at, sizeof first_at, "%d", p->vs->pay[i].sec.line);
			return perr(p, "%s: duplicate section (first at line %s)", label, first_at);
		}
		if (p->vs->npay >= ZMP_MAX_PAYLOADS)
			return perr(p, "%s: more than 64 payloads", label);
		i = p->vs->npay++;
		memset(&p->vs->pay[i], 0, sizeof p->vs->pay[i]);
		strcpy(p->vs->pay[i].name, name);
		p->sec = SEC_PAYLOAD;
		p->pay = i;
		sec = &p->vs->pay[i].sec;
	} else {
		return perr(p, "%s: unknown section (expected [vehicle], [test] or [payload NAME])",
		            label);
	}
	if (sec->present) {
		char first_at[32];
		snprintf(first_at, sizeof first_at, "%d", sec->line);
		return perr(p, "%s: duplicate section (first at line %s)", label, first_at);
	}
	sec->present = 1;
	sec->file = p->fileidx;
	sec->line = p->lineno;
	sec->last = p->lineno;
	sec->end = p->lineno;
	p->cursec = sec;
	p->seen_section = 1;
	return 0;
}

/* Full key name for messages: payload keys as payload.NAME.KEY. */
static void
full_key(parser *p, const char *key, char *buf, size_t len)
{
	if (p->sec == SEC_PAYLOAD)
		snprintf(buf, len, "payload.%s.%s", p->vs->pay[p->pay].name, key);
	else
		snprintf(buf, len, "%s", key);
}

/* Parse TEXT (a value as written, quotes removed) for key K into slot S. */
static int
parse_value(const keydef *k, const char *text, slot *s, char *textval,
            char *msg, size_t msglen)
{
	const char *t;

	switch (k->type) {
	case KT_TEXT:
		if (text[0] == '\0') {
			snprintf(msg, msglen, "empty value");
			return -1;
		}
		if (strlen(text) >= ZMP_NAME_MAX) {
			snprintf(msg, msglen, "longer than %d bytes", ZMP_NAME_MAX - 1);
			return -1;
		}
		strcpy(textval, text);
		s->val = 0;
		s->unit[0] = '\0';
		return 0;
	case KT_SPACING:
		if (strcmp(text, "log") == 0)
			s->val = ZMP_SPACING_LOG;
		else if (strcmp(text, "linear") == 0)
			s->val = ZMP_SPACING_LINEAR;
		else {
			snprintf(msg, msglen, "must be log or linear, not '%s'", text);
			return -1;
		}
		s->unit[0] = '\0';
		return 0;
	case KT_INT:
		t = text;
		if (*t == '+' || *t == '-')
			t++;
		if (*t == '\0')
			goto notint;
		for (; *t; t++)
			if (*t < '0' || *t > '9')
				goto notint;
		errno = 0;
		{
			long v = strtol(text, NULL, 10);
			if (errno == ERANGE || v > INT_MAX || v < INT_MIN)
				v = v < 0 ? INT_MIN : INT_MAX;
			s->val = (double)v;
		}
		s->unit[0] = '\0';
		return 0;
	notint:
		snprintf(msg, msglen, "must be a whole number without a unit, not '%s'", text);
		return -1;
	case KT_NUM: {
		double f = k->default_factor;
		if (units_parse_number(text, k->q, &s->val, s->unit, sizeof s->unit,
		                       msg, msglen) != 0)
			return -1;
		/* "1e308 t" is a finite number in a unit whose SI value is not. */
		if (s->unit[0] != '\0')
			units_factor(k->q, s->unit, &f, NULL);
		if (!isfinite(s->val * f)) {
			snprintf(msg, msglen, "number out of range '%s'", text);
			return -1;
		}
		return 0;
	}
	}
	return -1;
}

static int
key_line(parser *p, char *line, int off)
{
	char *s = line + off, *v, *out;
	char key[64], fk[ZMP_NAME_MAX + 96], msg[ZMP_ERR_MAX];
	int klen = 0, vstart, vend, cstart = -1, i, idx, n;
	const keydef *tab;
	slot *sl;
	char *textval = NULL;

	while ((s[klen] >= 'a' && s[klen] <= 'z') || (s[klen] >= 'A' && s[klen] <= 'Z')
	       || (s[klen] >= '0' && s[klen] <= '9') || s[klen] == '_')
		klen++;
	i = klen;
	while (is_ws(s[i]))
		i++;
	if (klen == 0 || s[i] != '=' || klen >= (int)sizeof key)
		return zmp_err_set(p->err, ZMP_EINPUT,
		    "%s:%d: expected 'key = value', '[section]' or a comment",
		    p->fname, p->lineno);
	memcpy(key, s, (size_t)klen);
	key[klen] = '\0';
	i++;
	while (is_ws(s[i]))
		i++;
	vstart = off + i;
	v = line + vstart;
	out = v;   /* values are unquoted in place: never longer than written */

	if (*v == '"') {
		char *r = v + 1;
		for (;;) {
			if (*r == '\0' || *r == '\r')
				return perr(p, "%s: missing closing '\"'", key);
			if (*r == '"')
				break;
			if (*r == '\\') {
				if (r[1] == '"' || r[1] == '\\') {
					*out++ = r[1];
					r += 2;
					continue;
				}
				return perr(p, "%s: unknown escape in quotes (only \\\" and \\\\)", key);
			}
			*out++ = *r++;
		}
		r++;
		vend = (int)(r - line);
		while (is_ws(*r))
			r++;
		if (*r != '\0' && *r != '#' && *r != ';')
			return perr(p, "%s: text after the closing '\"'", key);
		if (*r != '\0')
			cstart = (int)(r - line);
		*out = '\0';
	} else {
		char *r = v;
		while (*r) {
			if ((*r == '#' || *r == ';') && r > line && is_ws(r[-1])) {
				cstart = (int)(r - line);
				break;
			}
			r++;
		}
		while (r > v && is_ws(r[-1]))
			r--;
		vend = (int)(r - line);
		*r = '\0';
		if (*v == '\0')
			return perr(p, "%s: missing value", key);
	}

	if (strcmp(key, "include") == 0) {
		if (p->seen_section)
			return perr(p, "include: must come before any section");
		if (p->inc->present) {
			char first_at[32];
			snprintf(first_at, sizeof first_at, "%d", p->inc->line);
			return perr(p, "include: only one include per file (first at line %s)",
			            first_at);
		}
		if (*v == '\0')
			return perr(p, "include: empty file name");
		p->inc->value = xstrdup(v);
		if (p->inc->value == NULL)
			return zmp_err_set(p->err, ZMP_ESYSTEM, "%s:%d: out of memory",
			                   p->fname, p->lineno);
		p->inc->present = 1;
		p->inc->line = p->lineno;
		p->inc->vstart = vstart;
		p->inc->vend = vend;
		return 0;
	}

	switch (p->sec) {
	case SEC_NONE:
		return perr(p, "%s: outside any section (put it under [vehicle], [test] "
		            "or [payload NAME])", key);
	case SEC_VEHICLE:
		tab = cfg_vkeys, n = NVKEYS;
		break;
	case SEC_TEST:
		tab = cfg_tkeys, n = NTKEYS;
		break;
	default:
		tab = cfg_pkeys, n = NPKEYS;
		break;
	}
	full_key(p, key, fk, sizeof fk);
	idx = keyindex(tab, n, key);
	if (idx < 0) {
		const char *secname = p->sec == SEC_VEHICLE ? "[vehicle]"
		                     : p->sec == SEC_TEST ? "[test]" : "[payload]";
		return perr(p, "%s: unknown key in %s", fk, secname);
	}
	if (p->sec == SEC_VEHICLE) {
		sl = &p->vs->v[idx];
		if (idx == 0)
			textval = p->vs->name;
	} else if (p->sec == SEC_TEST) {
		sl = &p->vs->t[idx];
	} else {
		sl = &p->vs->pay[p->pay].k[idx];
	}
	if (sl->set) {
		char first_at[32];
		snprintf(first_at, sizeof first_at, "%d", sl->line);
		return perr(p, "%s: duplicate key (first set at line %s)", fk, first_at);
	}
	{
		char namebuf[ZMP_NAME_MAX];
		slot tmp;
		memset(&tmp, 0, sizeof tmp);
		if (parse_value(&tab[idx], v, &tmp, namebuf, msg, sizeof msg) != 0)
			return perr(p, "%s: %s", fk, msg);
		if (textval != NULL)
			strcpy(textval, namebuf);
		*sl = tmp;
	}
	sl->set = 1;
	sl->file = p->fileidx;
	sl->line = p->lineno;
	sl->vstart = vstart;
	sl->vend = vend;
	sl->cstart = cstart;
	p->cursec->last = p->lineno;
	return 0;
}

void
cfg_free_lines(char **lines, int n)
{
	int i;

	if (lines == NULL)
		return;
	for (i = 0; i < n; i++)
		free(lines[i]);
	free(lines);
}

int
cfg_parse_text(const char *text, size_t len, const char *fname, int fileidx,
               valset *layer, incinfo *inc, char ***lines_out, int *nlines_out,
               int *final_nl, int *crlf, zmp_err *err)
{
	parser p;
	char *buf = NULL, **lines = NULL;
	size_t pos = 0;
	int nlines = 0, cap = 0, rc = 0;

	memset(layer, 0, sizeof *layer);
	memset(inc, 0, sizeof *inc);
	memset(&p, 0, sizeof p);
	p.fname = fname;
	p.fileidx = fileidx;
	p.vs = layer;
	p.inc = inc;
	p.err = err;
	if (crlf)
		*crlf = 0;
	buf = malloc(ZMP_CFG_LINE_MAX + 1);
	if (buf == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", fname);

	while (pos < len) {
		const char *nl = memchr(text + pos, '\n', len - pos);
		size_t n = nl ? (size_t)(nl - (text + pos)) : len - pos;
		const unsigned char *u = (const unsigned char *)text + pos;
		size_t j;
		int off = 0;

		p.lineno++;
		if (n > ZMP_CFG_LINE_MAX) {
			rc = zmp_err_set(err, ZMP_EINPUT, "%s:%d: line longer than 64 KiB",
			                 fname, p.lineno);
			goto out;
		}
		for (j = 0; j < n; ) {
			int l;
			if (u[j] == 0) {
				rc = zmp_err_set(err, ZMP_EINPUT, "%s:%d: NUL byte in the file "
				                 "(not a text file?)", fname, p.lineno);
				goto out;
			}
			l = utf8_len(u + j, n - j);
			if (l == 0) {
				rc = zmp_err_set(err, ZMP_EINPUT, "%s:%d: invalid UTF-8 (byte %zu "
				                 "of the line)", fname, p.lineno, j + 1);
				goto out;
			}
			j += (size_t)l;
		}
		memcpy(buf, text + pos, n);
		buf[n] = '\0';
		if (lines_out != NULL) {
			if (nlines == cap) {
				int ncap = cap ? 2 * cap : 64;
				char **nl2 = realloc(lines, (size_t)ncap * sizeof *lines);
				if (nl2 == NULL) {
					rc = zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", fname);
					goto out;
				}
				lines = nl2;
				cap = ncap;
			}
			lines[nlines] = xstrdup(buf);
			if (lines[nlines] == NULL) {
				rc = zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", fname);
				goto out;
			}
			nlines++;
		}
		if (crlf && p.lineno == 1 && n > 0 && buf[n - 1] == '\r')
			*crlf = 1;
		pos += n + (nl ? 1 : 0);
		if (final_nl)
			*final_nl = nl != NULL;

		/* A byte-order mark from Windows editors: not content. */
		if (p.lineno == 1 && n >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
			off = 3;
		while (is_ws(buf[off]))
			off++;
		if (buf[off] == '\0' || buf[off] == '#' || buf[off] == ';')
			continue;
		if (buf[off] == '[') {
			char *close = strchr(buf + off, ']'), *r;
			if (close == NULL) {
				rc = zmp_err_set(err, ZMP_EINPUT, "%s:%d: section header without ']'",
				                 fname, p.lineno);
				goto out;
			}
			r = close + 1;
			while (is_ws(*r))
				r++;
			if (*r != '\0' && *r != '#' && *r != ';') {
				rc = zmp_err_set(err, ZMP_EINPUT, "%s:%d: text after the section header",
				                 fname, p.lineno);
				goto out;
			}
			*close = '\0';
			if (open_section(&p, buf + off + 1) != 0) {
				rc = -1;
				goto out;
			}
			continue;
		}
		if (key_line(&p, buf, off) != 0) {
			rc = -1;
			goto out;
		}
	}
	close_section(&p, p.lineno);
out:
	free(buf);
	if (rc != 0) {
		cfg_free_lines(lines, nlines);
		free(inc->value);
		inc->value = NULL;
		return -1;
	}
	if (lines_out != NULL) {
		*lines_out = lines;
		*nlines_out = nlines;
	}
	return 0;
}

/* ---- merging ------------------------------------------------------------ */

static void
overlay_slots(slot *dst, const slot *src, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if (src[i].set)
			dst[i] = src[i];
}

/* OUT = BASE with TOP's keys over it.  Returns -1 with *bad set to TOP's
 * payload index when the merge would exceed the payload limit. */
int
cfg_overlay(valset *out, const valset *base, const valset *top, int *bad)
{
	int i, j;

	if (out != base)
		memcpy(out, base, sizeof *out);
	if (top->v[0].set)
		strcpy(out->name, top->name);
	overlay_slots(out->v, top->v, NVKEYS);
	overlay_slots(out->t, top->t, NTKEYS);
	if (top->vsec.present)
		out->vsec = top->vsec;
	if (top->tsec.present)
		out->tsec = top->tsec;
	for (i = 0; i < top->npay; i++) {
		j = cfg_find_payload(out, top->pay[i].name);
		if (j < 0) {
			if (out->npay >= ZMP_MAX_PAYLOADS) {
				if (bad)
					*bad = i;
				return -1;
			}
			j = out->npay++;
			memset(&out->pay[j], 0, sizeof out->pay[j]);
			strcpy(out->pay[j].name, top->pay[i].name);
		}
		if (top->pay[i].sec.present)
			out->pay[j].sec = top->pay[i].sec;
		overlay_slots(out->pay[j].k, top->pay[i].k, NPKEYS);
	}
	return 0;
}

static int
slot_equal(const slot *a, const slot *b)
{
	if (a->set != b->set)
		return 0;
	return !a->set || (a->val == b->val && strcmp(a->unit, b->unit) == 0);
}

int
cfg_layer_equal(const valset *a, const valset *b)
{
	int i, j, k;

	if (a->v[0].set != b->v[0].set || (a->v[0].set && strcmp(a->name, b->name) != 0))
		return 0;
	for (i = 1; i < NVKEYS; i++)
		if (!slot_equal(&a->v[i], &b->v[i]))
			return 0;
	for (i = 0; i < NTKEYS; i++)
		if (!slot_equal(&a->t[i], &b->t[i]))
			return 0;
	if (a->npay != b->npay)
		return 0;
	for (i = 0; i < a->npay; i++) {
		j = cfg_find_payload(b, a->pay[i].name);
		if (j < 0)
			return 0;
		for (k = 0; k < NPKEYS; k++)
			if (!slot_equal(&a->pay[i].k[k], &b->pay[j].k[k]))
				return 0;
	}
	return 1;
}

/* ---- from slots to parameters ------------------------------------------- */

static double
slot_si(const keydef *k, const slot *s)
{
	double f = k->default_factor;

	if (s->unit[0] != '\0')
		units_factor(k->q, s->unit, &f, NULL);
	return s->val * f;
}

static int
slot_int(const slot *s)
{
	if (s->val > INT_MAX)
		return INT_MAX;
	if (s->val < INT_MIN)
		return INT_MIN;
	return (int)s->val;
}

static void
build_params(const valset *vs, const char *defname, zmp_vehicle *v, zmp_test *t)
{
	double *vf[NVKEYS] = {
		NULL, &v->mass, &v->sprung_mass, &v->cg_to_front_axle, &v->cg_to_rear_axle,
		&v->track_width, &v->cg_height, &v->roll_axis_height, &v->unsprung_cg_height,
		&v->roll_inertia, &v->pitch_inertia, &v->yaw_inertia, &v->product_inertia_xz,
		&v->product_inertia_yz, &v->cornering_stiffness_front,
		&v->cornering_stiffness_rear, &v->roll_stiffness, &v->roll_damping,
	};
	int i, j;

	memset(v, 0, sizeof *v);
	snprintf(v->name, sizeof v->name, "%s", vs->v[0].set ? vs->name : defname);
	for (i = 1; i < NVKEYS; i++)
		*vf[i] = vs->v[i].set ? slot_si(&cfg_vkeys[i], &vs->v[i]) : 0.0;
	v->npayloads = vs->npay;
	for (j = 0; j < vs->npay; j++) {
		zmp_payload *p = &v->payloads[j];
		double *pf[NPKEYS] = { &p->mass, &p->x, &p->height, &p->roll_inertia,
		                       &p->pitch_inertia, &p->yaw_inertia };
		strcpy(p->name, vs->pay[j].name);
		for (i = 0; i < NPKEYS; i++)
			*pf[i] = vs->pay[j].k[i].set
			         ? slot_si(&cfg_pkeys[i], &vs->pay[j].k[i]) : 0.0;
	}
	zmp_test_defaults(t);
	{
		double *tf[NTKEYS] = { &t->speed, &t->steer_amplitude, &t->bank_angle,
		                       &t->f_min, &t->f_max, NULL, NULL, NULL, NULL,
		                       &t->tolerance };
		for (i = 0; i < NTKEYS; i++)
			if (vs->t[i].set && tf[i] != NULL)
				*tf[i] = slot_si(&cfg_tkeys[i], &vs->t[i]);
	}
	if (vs->t[T_POINTS].set)
		t->points = slot_int(&vs->t[T_POINTS]);
	if (vs->t[T_SETTLE].set)
		t->settle = slot_int(&vs->t[T_SETTLE]);
	if (vs->t[T_CYCLES].set)
		t->cycles = slot_int(&vs->t[T_CYCLES]);
	if (vs->t[T_SPACING].set)
		t->spacing = vs->t[T_SPACING].val == ZMP_SPACING_LINEAR
		             ? ZMP_SPACING_LINEAR : ZMP_SPACING_LOG;
}

/* ---- validation ----------------------------------------------------------- */

#define DEG(x) ((x) / ZMP_DEG)

int
config_validate(const zmp_vehicle *v, const zmp_test *t, zmp_err *err)
{
	zmp_derived d;
	zmp_err e2;
	int k;

#define NEED(cond, ...) do { if (!(cond)) return zmp_err_set(err, ZMP_EINPUT, __VA_ARGS__); } while (0)
	/* Every number finite and within ZMP_CFG_MAGNITUDE_MAX first: the
	 * physical checks below and the model's products (m U, a^2 C_f / U,
	 * ...) then cannot overflow.  Callers may pass values that never went
	 * through the parser, so NaN is checked here too. */
	{
		const double vv[] = {
			v->mass, v->sprung_mass, v->cg_to_front_axle, v->cg_to_rear_axle,
			v->track_width, v->cg_height, v->roll_axis_height, v->unsprung_cg_height,
			v->roll_inertia, v->pitch_inertia, v->yaw_inertia, v->product_inertia_xz,
			v->product_inertia_yz, v->cornering_stiffness_front,
			v->cornering_stiffness_rear, v->roll_stiffness, v->roll_damping,
		};
		const double tv[] = { t->speed, t->steer_amplitude, t->bank_angle, t->f_min,
		                      t->f_max, 0, 0, 0, 0, t->tolerance };
		for (k = 0; k < NVKEYS - 1; k++)
			NEED(isfinite(vv[k]) && fabs(vv[k]) <= ZMP_CFG_MAGNITUDE_MAX,
			     "%s: out of range: at most %g %s in magnitude (is %.6g %s)",
			     cfg_vkeys[k + 1].name, ZMP_CFG_MAGNITUDE_MAX,
			     units_si_name(cfg_vkeys[k + 1].q), vv[k],
			     units_si_name(cfg_vkeys[k + 1].q));
		for (k = 0; k < NTKEYS; k++)
			NEED(isfinite(tv[k]) && fabs(tv[k]) <= ZMP_CFG_MAGNITUDE_MAX,
			     "%s: out of range: at most %g %s in magnitude (is %.6g %s)",
			     cfg_tkeys[k].name, ZMP_CFG_MAGNITUDE_MAX,
			     units_si_name(cfg_tkeys[k].q), tv[k], units_si_name(cfg_tkeys[k].q));
		for (k = 0; k >= 0 && k < v->npayloads && k < ZMP_MAX_PAYLOADS; k++) {
			const zmp_payload *p = &v->payloads[k];
			const double pv[NPKEYS] = { p->mass, p->x, p->height, p->roll_inertia,
			                            p->pitch_inertia, p->yaw_inertia };
			int i;
			for (i = 0; i < NPKEYS; i++)
				NEED(isfinite(pv[i]) && fabs(pv[i]) <= ZMP_CFG_MAGNITUDE_MAX,
				     "payload.%s.%s: out of range: at most %g %s in magnitude "
				     "(is %.6g %s)", p->name, cfg_pkeys[i].name, ZMP_CFG_MAGNITUDE_MAX,
				     units_si_name(cfg_pkeys[i].q), pv[i], units_si_name(cfg_pkeys[i].q));
		}
	}
#define POSITIVE(key, val, unit) NEED((val) > 0, "%s: must be > 0 (is %.6g %s)", key, (double)(val), unit)
#define NONNEG(key, val, unit) NEED((val) >= 0, "%s: must be >= 0 (is %.6g %s)", key, (double)(val), unit)
	POSITIVE("mass", v->mass, "kg");
	POSITIVE("sprung_mass", v->sprung_mass, "kg");
	NEED(v->sprung_mass <= v->mass,
	     "sprung_mass: must not exceed mass (%.6g kg > %.6g kg)", v->sprung_mass, v->mass);
	POSITIVE("cg_to_front_axle", v->cg_to_front_axle, "m");
	POSITIVE("cg_to_rear_axle", v->cg_to_rear_axle, "m");
	POSITIVE("track_width", v->track_width, "m");
	POSITIVE("cg_height", v->cg_height, "m");
	POSITIVE("unsprung_cg_height", v->unsprung_cg_height, "m");
	POSITIVE("roll_inertia", v->roll_inertia, "kg*m^2");
	NONNEG("pitch_inertia", v->pitch_inertia, "kg*m^2");
	POSITIVE("yaw_inertia", v->yaw_inertia, "kg*m^2");
	POSITIVE("cornering_stiffness_front", v->cornering_stiffness_front, "N/rad");
	POSITIVE("cornering_stiffness_rear", v->cornering_stiffness_rear, "N/rad");
	POSITIVE("roll_stiffness", v->roll_stiffness, "N*m/rad");
	NONNEG("roll_damping", v->roll_damping, "N*m*s/rad");
	NEED(v->npayloads >= 0 && v->npayloads <= ZMP_MAX_PAYLOADS,
	     "payload: at most %d payloads", ZMP_MAX_PAYLOADS);
	for (k = 0; k < v->npayloads; k++) {
		const zmp_payload *p = &v->payloads[k];
		NEED(p->mass > 0, "payload.%s.mass: must be > 0 (is %.6g kg)", p->name, p->mass);
		NEED(p->height > 0, "payload.%s.height: must be > 0 (is %.6g m)", p->name, p->height);
		NEED(p->roll_inertia >= 0, "payload.%s.roll_inertia: must be >= 0", p->name);
		NEED(p->pitch_inertia >= 0, "payload.%s.pitch_inertia: must be >= 0", p->name);
		NEED(p->yaw_inertia >= 0, "payload.%s.yaw_inertia: must be >= 0", p->name);
	}

	POSITIVE("speed", t->speed, "m/s");
	NEED(t->steer_amplitude > 0 && t->steer_amplitude < 90 * ZMP_DEG,
	     "steer_amplitude: must be > 0 and < 90 deg (is %.6g deg)", DEG(t->steer_amplitude));
	NEED(fabs(t->bank_angle) < 90 * ZMP_DEG,
	     "bank_angle: must lie between -90 and 90 deg (is %.6g deg)", DEG(t->bank_angle));
	POSITIVE("f_min", t->f_min, "Hz");
	NEED(t->f_max <= 1000, "f_max: must be at most 1000 Hz (is %.6g Hz)", t->f_max);
	NEED(t->f_min < t->f_max, "f_min: must be below f_max (%.6g Hz >= %.6g Hz)",
	     t->f_min, t->f_max);
	NEED(t->points >= 2 && t->points <= 10000,
	     "points: must be between 2 and 10000 (is %d)", t->points);
	NEED(t->spacing == ZMP_SPACING_LOG || t->spacing == ZMP_SPACING_LINEAR,
	     "spacing: must be log or linear");
	NEED(t->settle >= 0 && t->settle <= 1000,
	     "settle: must be between 0 and 1000 (is %d)", t->settle);
	NEED(t->cycles >= 1 && t->cycles <= 1000,
	     "cycles: must be between 1 and 1000 (is %d)", t->cycles);
	NEED(t->tolerance >= 1e-14 && t->tolerance <= 1e-2,
	     "tolerance: must be between 1e-14 and 1e-2 (is %.3g)", t->tolerance);
#undef NEED
#undef POSITIVE
#undef NONNEG

	if (vehicle_derive(v, &d, &e2) != 0) {
		/* vehicle_derive blames "payload x" collectively; name the payload
		 * that moves the CG most, so the message leads to a key. */
		if (strncmp(e2.msg, "payload x:", 10) == 0 && v->npayloads > 0) {
			int worst = 0;
			for (k = 1; k < v->npayloads; k++)
				if (fabs(v->payloads[k].mass * v->payloads[k].x)
				    > fabs(v->payloads[worst].mass * v->payloads[worst].x))
					worst = k;
			return zmp_err_set(err, ZMP_EINPUT, "payload.%s.x:%s",
			                   v->payloads[worst].name, e2.msg + 10);
		}
		return zmp_err_set(err, e2.cls, "%s", e2.msg);
	}
	return 0;
}

/* ---- key names ------------------------------------------------------------ */

typedef struct keyref {
	int kind;          /* 'v', 't', 'p' */
	int idx;           /* in the key table */
	char pname[ZMP_NAME_MAX];
} keyref;

static int
parse_key(const char *key, keyref *r)
{
	const char *dot;

	memset(r, 0, sizeof *r);
	if (strncmp(key, "payload.", 8) == 0) {
		dot = strrchr(key + 8, '.');
		if (dot == NULL || dot == key + 8 || (size_t)(dot - (key + 8)) >= ZMP_NAME_MAX)
			return -1;
		memcpy(r->pname, key + 8, (size_t)(dot - (key + 8)));
		r->pname[dot - (key + 8)] = '\0';
		r->kind = 'p';
		r->idx = keyindex(cfg_pkeys, NPKEYS, dot + 1);
		return r->idx < 0 ? -1 : 0;
	}
	if (strncmp(key, "vehicle.", 8) == 0) {
		r->kind = 'v';
		r->idx = keyindex(cfg_vkeys, NVKEYS, key + 8);
		return r->idx < 0 ? -1 : 0;
	}
	if (strncmp(key, "test.", 5) == 0) {
		r->kind = 't';
		r->idx = keyindex(cfg_tkeys, NTKEYS, key + 5);
		return r->idx < 0 ? -1 : 0;
	}
	if ((r->idx = keyindex(cfg_vkeys, NVKEYS, key)) >= 0) {
		r->kind = 'v';
		return 0;
	}
	if ((r->idx = keyindex(cfg_tkeys, NTKEYS, key)) >= 0) {
		r->kind = 't';
		return 0;
	}
	return -1;
}

static const keydef *
ref_def(const keyref *r)
{
	return r->kind == 'v' ? &cfg_vkeys[r->idx]
	     : r->kind == 't' ? &cfg_tkeys[r->idx] : &cfg_pkeys[r->idx];
}

/* The slot (and section) for R in VS; NULL if the payload does not exist. */
static slot *
ref_slot(valset *vs, const keyref *r, section **sec)
{
	int j;

	if (r->kind == 'v') {
		if (sec)
			*sec = &vs->vsec;
		return &vs->v[r->idx];
	}
	if (r->kind == 't') {
		if (sec)
			*sec = &vs->tsec;
		return &vs->t[r->idx];
	}
	j = cfg_find_payload(vs, r->pname);
	if (j < 0)
		return NULL;
	if (sec)
		*sec = &vs->pay[j].sec;
	return &vs->pay[j].k[r->idx];
}

/* ---- whole-set checks with origins --------------------------------------- */

static const char *
file_name(const zmp_config *c, int idx)
{
	return (idx >= 0 && idx < c->nfiles) ? c->files[idx] : c->files[0];
}

/* Prefix ERR's "KEY: message" with the FILE:LINE the key came from. */
static int
locate(const zmp_config *c, valset *eff, zmp_err *err)
{
	char key[ZMP_NAME_MAX + 64];
	const char *colon;
	keyref r;
	slot *s = NULL;
	section *sec = NULL;
	size_t n;

	if (err == NULL)
		return -1;
	colon = strstr(err->msg, ": ");
	n = colon ? (size_t)(colon - err->msg) : 0;
	if (n > 0 && n < sizeof key) {
		memcpy(key, err->msg, n);
		key[n] = '\0';
		if (parse_key(key, &r) == 0)
			s = ref_slot(eff, &r, &sec);
	}
	if (s != NULL && s->set && s->line > 0)
		return zmp_err_prefix(err, "%s:%d", file_name(c, s->file), s->line);
	if (sec != NULL && sec->present)
		return zmp_err_prefix(err, "%s:%d", file_name(c, sec->file), sec->line);
	return zmp_err_prefix(err, "%s:1", c->files[0]);
}

/* Required keys present?  Message "KEY: required key missing ..." */
static int
check_required(const zmp_config *c, const valset *vs, int with_origin, zmp_err *err)
{
	int i, j;
	char where[ZMP_NAME_MAX + 64] = "";

	for (i = 0; i < NVKEYS; i++) {
		if (!cfg_vkeys[i].required || vs->v[i].set)
			continue;
		if (with_origin)
			snprintf(where, sizeof where, "%s:%d: ",
			         vs->vsec.present ? file_name(c, vs->vsec.file) : c->files[0],
			         vs->vsec.present ? vs->vsec.line : 1);
		return zmp_err_set(err, ZMP_EINPUT, "%s%s: required key missing in [vehicle]%s",
		                   where, cfg_vkeys[i].name,
		                   vs->vsec.present ? "" : " (there is no [vehicle] section)");
	}
	for (j = 0; j < vs->npay; j++) {
		const payload_l *p = &vs->pay[j];
		for (i = 0; i < NPKEYS; i++) {
			if (!cfg_pkeys[i].required || p->k[i].set)
				continue;
			if (with_origin && p->sec.present)
				snprintf(where, sizeof where, "%s:%d: ",
				         file_name(c, p->sec.file), p->sec.line);
			return zmp_err_set(err, ZMP_EINPUT,
			                   "%spayload.%s.%s: required key missing in [payload %s]",
			                   where, p->name, cfg_pkeys[i].name, p->name);
		}
	}
	return 0;
}

/* Check EFF fully and build its parameters; messages with origins when
 * WITH_ORIGIN (loading), bare "KEY: message" otherwise (edits). */
static int
check_set(const zmp_config *c, valset *eff, int with_origin,
          zmp_vehicle *v, zmp_test *t, zmp_err *err)
{
	if (check_required(c, eff, with_origin, err) != 0)
		return -1;
	build_params(eff, c->defname, v, t);
	if (config_validate(v, t, err) != 0)
		return with_origin ? locate(c, eff, err) : -1;
	return 0;
}

/* ---- loading ------------------------------------------------------------ */

typedef struct loadctx {
	zmp_config *c;
	char *stack[ZMP_CFG_INCLUDE_DEPTH + 2];  /* realpaths of the include chain */
	int depth;
} loadctx;

static int
add_file(zmp_config *c, const char *name)
{
	char **nf = realloc(c->files, (size_t)(c->nfiles + 1) * sizeof *nf);

	if (nf == NULL)
		return -1;
	c->files = nf;
	if ((c->files[c->nfiles] = xstrdup(name)) == NULL)
		return -1;
	return c->nfiles++;
}

/* Read PATH whole; returns 0 or an errno value (EISDIR for folders).  STP
 * (may be NULL) receives the fstat of what was read, so the metadata and
 * the bytes are of the same file even if PATH is replaced meanwhile. */
static int
slurp(const char *path, char **data, size_t *len, struct stat *stp)
{
	int fd = open(path, O_RDONLY);
	struct stat st;
	char *buf = NULL;
	size_t n = 0, cap = 0;
	int e;

	if (fd < 0)
		return errno;
	if (fstat(fd, &st) != 0) {
		e = errno;
		close(fd);
		return e;
	}
	/* A folder, or a device: /dev/zero or /dev/urandom would be read until
	 * memory runs out, a terminal would wait for typing.  Pipes are fine
	 * ("--load <(generate)"): the size limit stops an endless one. */
	if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) {
		close(fd);
		return S_ISDIR(st.st_mode) ? EISDIR : ENODEV;
	}
	if (S_ISREG(st.st_mode) && st.st_size > ZMP_CFG_FILE_MAX) {
		close(fd);
		return EFBIG;
	}
	for (;;) {
		ssize_t r;
		if (n > (size_t)ZMP_CFG_FILE_MAX) {
			free(buf);
			close(fd);
			return EFBIG;
		}
		if (n == cap) {
			size_t ncap = cap ? 2 * cap : 8192;
			char *nb = realloc(buf, ncap + 1);
			if (nb == NULL) {
				free(buf);
				close(fd);
				return ENOMEM;
			}
			buf = nb;
			cap = ncap;
		}
		r = read(fd, buf + n, cap - n);
		if (r < 0) {
			if (errno == EINTR)
				continue;
			e = errno;
			free(buf);
			close(fd);
			return e;
		}
		if (r == 0)
			break;
		n += (size_t)r;
	}
	close(fd);
	buf[n] = '\0';
	*data = buf;
	*len = n;
	if (stp != NULL)
		*stp = st;
	return 0;
}

/* ---- what is on disk ---------------------------------------------------------- */

uint64_t
cfg_hash(const char *p, size_t len)
{
	uint64_t h = 1469598103934665603ull;
	size_t i;

	for (i = 0; i < len; i++) {
		h ^= (unsigned char)p[i];
		h *= 1099511628211ull;
	}
	return h;
}

static void
disk_record(cfg_diskstate *ds, const struct stat *st, const char *text, size_t len)
{
	memset(ds, 0, sizeof *ds);
	ds->valid = S_ISREG(st->st_mode);   /* a pipe cannot be read again */
	ds->dev = st->st_dev;
	ds->ino = st->st_ino;
	ds->size = st->st_size;
	ds->mtim = st->st_mtim;
	ds->hash = cfg_hash(text, len);
}

void
cfg_disk_written(cfg_diskstate *ds, const char *path, const char *text, size_t len)
{
	struct stat st;

	if (stat(path, &st) == 0) {
		disk_record(ds, &st, text, len);
	} else {
		/* Written, yet gone already: no reference (nothing to compare). */
		memset(ds, 0, sizeof *ds);
	}
}

int
cfg_disk_changed(const cfg_diskstate *ds, const char *path, zmp_err *err)
{
	struct stat st;
	char *data = NULL;
	size_t len = 0;
	int e, changed;

	if (!ds->valid)
		return 0;
	if (stat(path, &st) != 0) {
		if (errno == ENOENT)
			return 0;   /* removed: writing it back loses nothing */
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot examine it: %s", path,
		                   strerror(errno));
	}
	e = slurp(path, &data, &len, &st);
	if (e == 0) {
		/* The bytes decide: a touch, or a copy of the same text, is no change;
		 * a rewrite within the mtime's granularity is. */
		changed = (off_t)len != ds->size || cfg_hash(data, len) != ds->hash;
		free(data);
	} else if (e == ENOENT) {
		return 0;
	} else {
		/* Unreadable now (permissions?): the metadata is all there is. */
		changed = st.st_dev != ds->dev || st.st_ino != ds->ino || st.st_size != ds->size
		    || st.st_mtim.tv_sec != ds->mtim.tv_sec
		    || st.st_mtim.tv_nsec != ds->mtim.tv_nsec;
	}
	if (changed)
		zmp_err_set(err, ZMP_ECHANGED, "%s: not saved: the file changed on disk since "
		            "it was loaded", path);
	return changed;
}

int
config_changed_on_disk(const zmp_config *c, zmp_err *err)
{
	if (c->real == NULL)
		return 0;   /* from a string: no file of its own */
	return cfg_disk_changed(&c->disk, c->path, err);
}

/* The folder part of PATH ("." when none), malloc'ed; also used by the
 * writer to place its temporary file. */
/* "PATH: cannot ...": load_include relies on the ": cannot" after PATH. */
static int
slurp_error(zmp_err *err, const char *path, int e)
{
	switch (e) {
	case EISDIR:
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read it: it is a directory", path);
	case ENODEV:
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read it: not a regular file "
		                   "(a device?)", path);
	case EFBIG:
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read it: larger than %ld MiB "
		                   "(not a configuration file?)", path, ZMP_CFG_FILE_MAX >> 20);
	default:
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot open it: %s", path, strerror(e));
	}
}

char *
cfg_dir_of(const char *path)
{
	const char *slash = strrchr(path, '/');
	char *d;

	if (slash == NULL)
		return xstrdup(".");
	if (slash == path)
		return xstrdup("/");
	d = malloc((size_t)(slash - path) + 1);
	if (d != NULL) {
		memcpy(d, path, (size_t)(slash - path));
		d[slash - path] = '\0';
	}
	return d;
}

static char *
join_path(const char *dir, const char *rel)
{
	size_t a, b;
	char *p;

	if (rel[0] == '/' || dir == NULL || dir[0] == '\0' || strcmp(dir, ".") == 0)
		return xstrdup(rel);
	a = strlen(dir);
	b = strlen(rel);
	p = malloc(a + b + 2);
	if (p != NULL) {
		memcpy(p, dir, a);
		p[a] = '/';
		memcpy(p + a + 1, rel, b + 1);
	}
	return p;
}

static int load_chain(loadctx *lc, const char *path, valset *out, zmp_err *err);

/* Follow INC of file FNAME (folder DIR) into BASE.  PATH_OUT/REAL_OUT, when
 * non-NULL, receive the opened and the real path. */
static int
load_include(loadctx *lc, const incinfo *inc, const char *fname, const char *dir,
             valset *base, char **path_out, char **real_out, zmp_err *err)
{
	char *path, *real;
	int i, rc;

	if (lc->depth + 1 > ZMP_CFG_INCLUDE_DEPTH)
		return zmp_err_set(err, ZMP_EINPUT,
		    "%s:%d: include: includes nested deeper than %d files",
		    fname, inc->line, ZMP_CFG_INCLUDE_DEPTH);
	path = join_path(dir, inc->value);
	if (path == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s:%d: include: out of memory",
		                   fname, inc->line);
	real = realpath(path, NULL);
	if (real == NULL) {
		rc = zmp_err_set(err, ZMP_ESYSTEM, "%s:%d: include: cannot open '%s': %s",
		                 fname, inc->line, path, strerror(errno));
		free(path);
		return rc;
	}
	for (i = 0; i <= lc->depth; i++) {
		if (lc->stack[i] != NULL && strcmp(lc->stack[i], real) == 0) {
			rc = zmp_err_set(err, ZMP_EINPUT,
			    "%s:%d: include: include cycle: '%s' is already being read",
			    fname, inc->line, path);
			free(path);
			free(real);
			return rc;
		}
	}
	lc->depth++;
	lc->stack[lc->depth] = real;
	rc = load_chain(lc, path, base, err);
	if (rc != 0 && err != NULL && err->cls == ZMP_ESYSTEM
	    && strncmp(err->msg, path, strlen(path)) == 0
	    && strncmp(err->msg + strlen(path), ": cannot", 8) == 0) {
		/* The included file itself could not be read: blame the include line. */
		char old[ZMP_ERR_MAX];
		memcpy(old, err->msg, sizeof old);
		zmp_err_set(err, ZMP_ESYSTEM, "%s:%d: include: %s", fname, inc->line, old);
	}
	lc->stack[lc->depth] = NULL;
	lc->depth--;
	if (rc == 0 && path_out != NULL) {
		*path_out = path;
		*real_out = real;
	} else {
		free(path);
		free(real);
	}
	return rc;
}

/* Read PATH and what it includes, merged, into OUT (an included file). */
static int
load_chain(loadctx *lc, const char *path, valset *out, zmp_err *err)
{
	char *data = NULL, *dir = NULL;
	size_t len;
	valset *layer = NULL, *base = NULL;
	incinfo inc;
	int e, idx, bad = 0, rc = -1;

	memset(&inc, 0, sizeof inc);
	e = slurp(path, &data, &len, NULL);
	if (e != 0)
		return slurp_error(err, path, e);
	idx = add_file(lc->c, path);
	layer = malloc(sizeof *layer);
	base = calloc(1, sizeof *base);
	dir = cfg_dir_of(path);
	if (idx < 0 || layer == NULL || base == NULL || dir == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		goto out;
	}
	if (cfg_parse_text(data, len, path, idx, layer, &inc, NULL, NULL, NULL, NULL, err) != 0)
		goto out;
	if (inc.present && load_include(lc, &inc, path, dir, base, NULL, NULL, err) != 0)
		goto out;
	if (cfg_overlay(out, base, layer, &bad) != 0) {
		zmp_err_set(err, ZMP_EINPUT, "%s:%d: [payload %s]: more than %d payloads",
		            path, layer->pay[bad].sec.line, layer->pay[bad].name,
		            ZMP_MAX_PAYLOADS);
		goto out;
	}
	rc = 0;
out:
	free(inc.value);
	free(data);
	free(dir);
	free(layer);
	free(base);
	return rc;
}

/* "dir/gmc2500-loaded.cfg" -> "gmc2500-loaded" */
static void
default_name(const char *path, char *buf, size_t len)
{
	const char *b = strrchr(path, '/');
	size_t n;

	b = b ? b + 1 : path;
	n = strlen(b);
	if (n > 4 && strcmp(b + n - 4, ".cfg") == 0)
		n -= 4;
	if (n >= len)
		n = len - 1;
	memcpy(buf, b, n);
	buf[n] = '\0';
}

static zmp_config *
load_common(const char *text, size_t len, const char *path, const char *dir,
            const char *real, zmp_err *err)
{
	zmp_config *c = calloc(1, sizeof *c);
	loadctx lc;
	int bad = 0;

	if (c == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		return NULL;
	}
	memset(&lc, 0, sizeof lc);
	lc.c = c;
	c->path = xstrdup(path);
	c->dir = dir ? xstrdup(dir) : cfg_dir_of(path);
	c->real = real ? xstrdup(real) : NULL;
	if (c->path == NULL || c->dir == NULL || (real && c->real == NULL)
	    || add_file(c, path) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		goto fail;
	}
	default_name(path, c->defname, sizeof c->defname);
	if (cfg_parse_text(text, len, path, 0, &c->own, &c->inc, &c->lines, &c->nlines,
	                   &c->final_nl, &c->crlf, err) != 0)
		goto fail;
	lc.stack[0] = c->real;
	if (c->inc.present
	    && load_include(&lc, &c->inc, path, c->dir, &c->base, &c->inc_path,
	                    &c->inc_real, err) != 0)
		goto fail;
	c->mine = c->own;
	if (cfg_overlay(&c->eff, &c->base, &c->mine, &bad) != 0) {
		zmp_err_set(err, ZMP_EINPUT, "%s:%d: [payload %s]: more than %d payloads",
		            path, c->own.pay[bad].sec.line, c->own.pay[bad].name,
		            ZMP_MAX_PAYLOADS);
		goto fail;
	}
	if (check_set(c, &c->eff, 1, &c->veh, &c->test, err) != 0)
		goto fail;
	return c;
fail:
	config_free(c);
	return NULL;
}

zmp_config *
config_load(const char *path, zmp_err *err)
{
	char *data = NULL, *real;
	size_t len;
	zmp_config *c;
	int e;

	struct stat st;

	e = slurp(path, &data, &len, &st);
	if (e != 0) {
		slurp_error(err, path, e);
		return NULL;
	}
	real = realpath(path, NULL);
	c = load_common(data, len, path, NULL, real, err);
	if (c != NULL)
		disk_record(&c->disk, &st, data, len);
	free(real);
	free(data);
	return c;
}

zmp_config *
config_load_string(const char *text, size_t len, const char *name,
                   const char *dir, zmp_err *err)
{
	return load_common(text, len, name ? name : "(string)", dir ? dir : ".", NULL, err);
}

void
config_free(zmp_config *c)
{
	int i;

	if (c == NULL)
		return;
	free(c->path);
	free(c->real);
	free(c->dir);
	free(c->inc.value);
	free(c->inc_path);
	free(c->inc_real);
	cfg_free_lines(c->lines, c->nlines);
	for (i = 0; i < c->nfiles; i++)
		free(c->files[i]);
	free(c->files);
	free(c);
}

static int
dup_str(char **dst, const char *src)
{
	*dst = NULL;
	if (src == NULL)
		return 0;
	*dst = xstrdup(src);
	return *dst == NULL ? -1 : 0;
}

zmp_config *
config_dup(const zmp_config *c)
{
	zmp_config *d = malloc(sizeof *d);
	int i, bad = 0;

	if (d == NULL)
		return NULL;
	memcpy(d, c, sizeof *d);
	d->lines = NULL;
	d->files = NULL;
	d->nlines = d->nfiles = 0;
	bad |= dup_str(&d->path, c->path);
	bad |= dup_str(&d->real, c->real);
	bad |= dup_str(&d->dir, c->dir);
	bad |= dup_str(&d->inc.value, c->inc.value);
	bad |= dup_str(&d->inc_path, c->inc_path);
	bad |= dup_str(&d->inc_real, c->inc_real);
	if (c->nlines > 0) {
		d->lines = calloc((size_t)c->nlines, sizeof *d->lines);
		bad |= d->lines == NULL;
		for (i = 0; d->lines && i < c->nlines; i++, d->nlines++)
			bad |= dup_str(&d->lines[i], c->lines[i]);
	}
	d->files = calloc((size_t)c->nfiles, sizeof *d->files);
	bad |= d->files == NULL;
	for (i = 0; d->files && i < c->nfiles; i++, d->nfiles++)
		bad |= dup_str(&d->files[i], c->files[i]);
	if (bad) {
		config_free(d);
		return NULL;
	}
	return d;
}

void
config_take_disk_state(zmp_config *to, const zmp_config *from)
{
	char **lines = NULL, *incv = NULL;
	int i, n = 0, bad = 0;

	if (to == from || to->real == NULL || from->real == NULL ||
	    strcmp(to->real, from->real) != 0)
		return;
	/* The file as FROM last read or wrote it: its bytes' fingerprint, its
	 * lines, the own layer that indexes them, and the include line.  TO
	 * keeps its own values (mine), so config_dirty(TO) compares them with
	 * what is really on disk and a save rewrites FROM's lines. */
	if (from->nlines > 0) {
		lines = calloc((size_t)from->nlines, sizeof *lines);
		bad |= lines == NULL;
		for (i = 0; lines && i < from->nlines; i++, n++)
			bad |= dup_str(&lines[i], from->lines[i]);
	}
	bad |= dup_str(&incv, from->inc.value);
	if (bad) {
		/* Out of memory: keep TO whole; it only misjudges its dirtiness. */
		for (i = 0; i < n; i++)
			free(lines[i]);
		free(lines);
		free(incv);
		return;
	}
	for (i = 0; i < to->nlines; i++)
		free(to->lines[i]);
	free(to->lines);
	to->lines = lines;
	to->nlines = n;
	to->final_nl = from->final_nl;
	to->crlf = from->crlf;
	free(to->inc.value);
	to->inc = from->inc;
	to->inc.value = incv;
	to->own = from->own;
	to->disk = from->disk;
}

/* ---- accessors ------------------------------------------------------------ */

const zmp_vehicle *
config_vehicle(const zmp_config *c)
{
	return &c->veh;
}

const zmp_test *
config_test(const zmp_config *c)
{
	return &c->test;
}

const char *
config_path(const zmp_config *c)
{
	return c->path;
}

const char *
config_include_path(const zmp_config *c)
{
	return c->inc_path;
}

int
config_nkeys(const zmp_config *c)
{
	return NVKEYS + NPKEYS * c->eff.npay + NTKEYS;
}

/* The unit a key shows when its line has none. */
static const char *
display_unit(const keydef *k, const slot *s)
{
	if (s->unit[0] != '\0')
		return s->unit;
	if (k->type != KT_NUM || k->q == ZMP_Q_NONE)
		return "";
	if (k->default_factor == ZMP_DEG)
		return "deg";
	return units_si_name(k->q);
}

static void
fill_info(const zmp_config *c, const keyref *r, const char *key, zmp_keyinfo *out)
{
	const keydef *k = ref_def(r);
	slot *s = ref_slot((valset *)&c->eff, r, NULL);
	slot *m = ref_slot((valset *)&c->mine, r, NULL);
	slot *o = ref_slot((valset *)&c->own, r, NULL);

	memset(out, 0, sizeof *out);
	snprintf(out->key, sizeof out->key, "%s", key);
	out->section = r->kind == 'v' ? "vehicle" : r->kind == 't' ? "test" : "payload";
	out->quantity = k->q;
	out->unit = display_unit(k, s);
	out->is_text = k->type == KT_TEXT || k->type == KT_SPACING;
	out->is_integer = k->type == KT_INT;
	out->is_set = s->set;
	out->from_include = s->set && s->file > 0;
	out->origin_file = (s->set && s->file >= 0) ? file_name(c, s->file) : NULL;
	out->origin_line = s->set ? s->line : 0;
	if (m == NULL || o == NULL)
		out->edited = m != NULL && m->set;
	else
		out->edited = !slot_equal(m, o)
		              || (r->kind == 'v' && r->idx == 0 && m->set
		                  && strcmp(c->mine.name, c->own.name) != 0);
}

int
config_key_at(const zmp_config *c, int i, zmp_keyinfo *out)
{
	char key[ZMP_NAME_MAX + 64];
	keyref r;

	if (i < 0 || i >= config_nkeys(c))
		return -1;
	if (i < NVKEYS) {
		snprintf(key, sizeof key, "%s", cfg_vkeys[i].name);
	} else if (i < NVKEYS + NPKEYS * c->eff.npay) {
		int j = (i - NVKEYS) / NPKEYS, k = (i - NVKEYS) % NPKEYS;
		snprintf(key, sizeof key, "payload.%s.%s", c->eff.pay[j].name, cfg_pkeys[k].name);
	} else {
		snprintf(key, sizeof key, "%s", cfg_tkeys[i - NVKEYS - NPKEYS * c->eff.npay].name);
	}
	if (parse_key(key, &r) != 0)
		return -1;
	fill_info(c, &r, key, out);
	return 0;
}

int
config_key_info(const zmp_config *c, const char *key, zmp_keyinfo *out)
{
	keyref r;

	if (parse_key(key, &r) != 0 || ref_slot((valset *)&c->eff, &r, NULL) == NULL)
		return -1;
	fill_info(c, &r, key, out);
	return 0;
}

/* Shortest text of a number as written in its own unit. */
static int
number_text(double val, char *buf, size_t len)
{
	return units_format(val, ZMP_Q_NONE, "", 1.0, buf, len);
}

int
cfg_value_text(const keydef *k, const slot *s, const char *text_value,
               char *buf, size_t len)
{
	char num[64];
	int n;

	switch (k->type) {
	case KT_TEXT:
		n = snprintf(buf, len, "%s", text_value);
		break;
	case KT_SPACING:
		n = snprintf(buf, len, "%s", s->val == ZMP_SPACING_LINEAR ? "linear" : "log");
		break;
	case KT_INT:
		n = snprintf(buf, len, "%d", slot_int(s));
		break;
	default:
		if (number_text(s->val, num, sizeof num) != 0)
			return -1;
		n = snprintf(buf, len, "%s%s%s", num, s->unit[0] ? " " : "", s->unit);
		break;
	}
	return (n < 0 || (size_t)n >= len) ? -1 : 0;
}

int
config_get_text(const zmp_config *c, const char *key, char *buf, size_t len)
{
	keyref r;
	const keydef *k;
	slot *s, tmp;
	char num[64];
	const char *u;
	int n;

	if (parse_key(key, &r) != 0 || (s = ref_slot((valset *)&c->eff, &r, NULL)) == NULL)
		return -1;
	k = ref_def(&r);
	if (k->type == KT_TEXT)
		return snprintf(buf, len, "%s", c->veh.name) < (int)len ? 0 : -1;
	if (!s->set) {
		/* A default: show it in the key's display unit. */
		double si;
		memset(&tmp, 0, sizeof tmp);
		config_get(c, key, &si);
		tmp.set = 1;
		tmp.val = si / k->default_factor;
		if (k->type == KT_SPACING)
			tmp.val = c->test.spacing;
		s = &tmp;
	}
	if (k->type != KT_NUM)
		return cfg_value_text(k, s, NULL, buf, len);
	if (number_text(s->val, num, sizeof num) != 0)
		return -1;
	u = display_unit(k, s);
	n = snprintf(buf, len, "%s%s%s", num, u[0] ? " " : "", u);
	return (n < 0 || (size_t)n >= len) ? -1 : 0;
}

int
config_get(const zmp_config *c, const char *key, double *si)
{
	keyref r;
	const zmp_vehicle *v = &c->veh;
	const zmp_test *t = &c->test;
	int j;

	if (parse_key(key, &r) != 0)
		return -1;
	if (r.kind == 'v') {
		const double *vf[NVKEYS] = {
			NULL, &v->mass, &v->sprung_mass, &v->cg_to_front_axle, &v->cg_to_rear_axle,
			&v->track_width, &v->cg_height, &v->roll_axis_height, &v->unsprung_cg_height,
			&v->roll_inertia, &v->pitch_inertia, &v->yaw_inertia, &v->product_inertia_xz,
			&v->product_inertia_yz, &v->cornering_stiffness_front,
			&v->cornering_stiffness_rear, &v->roll_stiffness, &v->roll_damping,
		};
		if (vf[r.idx] == NULL)
			return -1;
		*si = *vf[r.idx];
		return 0;
	}
	if (r.kind == 't') {
		switch (r.idx) {
		case T_SPEED: *si = t->speed; break;
		case T_STEER: *si = t->steer_amplitude; break;
		case T_BANK: *si = t->bank_angle; break;
		case T_FMIN: *si = t->f_min; break;
		case T_FMAX: *si = t->f_max; break;
		case T_POINTS: *si = t->points; break;
		case T_SPACING: *si = t->spacing; break;
		case T_SETTLE: *si = t->settle; break;
		case T_CYCLES: *si = t->cycles; break;
		default: *si = t->tolerance; break;
		}
		return 0;
	}
	for (j = 0; j < v->npayloads; j++) {
		const zmp_payload *p = &v->payloads[j];
		const double pf[NPKEYS] = { p->mass, p->x, p->height, p->roll_inertia,
		                            p->pitch_inertia, p->yaw_inertia };
		if (strcmp(p->name, r.pname) == 0) {
			*si = pf[r.idx];
			return 0;
		}
	}
	return -1;
}

int
config_dirty(const zmp_config *c)
{
	return !cfg_layer_equal(&c->mine, &c->own)
	    || (c->mine.v[0].set && strcmp(c->mine.name, c->own.name) != 0);
}

/* ---- edits ------------------------------------------------------------------ */

/* Make NEWMINE the layer in force if the merged set is valid. */
static int
commit_mine(zmp_config *c, valset *newmine, zmp_err *err)
{
	valset *eff = malloc(sizeof *eff);
	zmp_vehicle v;
	zmp_test t;
	int bad = 0;

	if (eff == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	if (cfg_overlay(eff, &c->base, newmine, &bad) != 0) {
		free(eff);
		return zmp_err_set(err, ZMP_EINPUT, "payload: at most %d payloads",
		                   ZMP_MAX_PAYLOADS);
	}
	if (check_set(c, eff, 0, &v, &t, err) != 0) {
		free(eff);
		return -1;
	}
	c->mine = *newmine;
	c->eff = *eff;
	c->veh = v;
	c->test = t;
	free(eff);
	return 0;
}

/* Parse TEXT into slot S of key K, as an edit of a slot whose current
 * (effective) state is CUR.  A number without a unit is in CUR's unit. */
static int
edit_slot(const keydef *k, const slot *cur, const char *text, slot *s, char *textval,
          char *msg, size_t msglen)
{
	char buf[ZMP_NAME_MAX + 64];
	size_t n;
	slot tmp = *s;
	const char *t = text;

	while (is_ws(*t) || *t == '\n')
		t++;
	n = strlen(t);
	while (n > 0 && (is_ws(t[n - 1]) || t[n - 1] == '\n'))
		n--;
	if (n >= sizeof buf) {
		snprintf(msg, msglen, "value too long");
		return -1;
	}
	memcpy(buf, t, n);
	buf[n] = '\0';
	/* What a file could not hold, an edit must not bring in either: the
	 * save would write a file that does not load. */
	{
		size_t j;
		for (j = 0; j < n; ) {
			int l = utf8_len((const unsigned char *)buf + j, n - j);
			if (l == 0) {
				snprintf(msg, msglen, "invalid UTF-8 (byte %zu of the value)", j + 1);
				return -1;
			}
			if (l == 1 && ((unsigned char)buf[j] < 0x20 || buf[j] == 0x7f) && buf[j] != '\t') {
				snprintf(msg, msglen, "control character (byte %zu of the value)", j + 1);
				return -1;
			}
			j += (size_t)l;
		}
	}
	if (parse_value(k, buf, &tmp, textval, msg, msglen) != 0)
		return -1;
	if (k->type == KT_NUM) {
		if (tmp.unit[0] == '\0')
			strcpy(tmp.unit, cur->set ? cur->unit : "");
		else if (cur->set && cur->unit[0] == '\0'
		         && strcmp(tmp.unit, display_unit(k, cur)) == 0)
			tmp.unit[0] = '\0';   /* "2600 kg" on a line that says "2553": keep it bare */
	}
	tmp.set = 1;
	if (!s->set) {
		tmp.file = -1;
		tmp.line = 0;
	}
	*s = tmp;
	return 0;
}

/* "KEY: message", unless the message already starts with KEY. */
static int
blame(zmp_err *err, const char *key)
{
	size_t n = strlen(key);

	if (err == NULL)
		return -1;
	if (strncmp(err->msg, key, n) == 0 && err->msg[n] == ':')
		return -1;
	return zmp_err_prefix(err, "%s", key);
}

/* Apply one KEY = TEXT edit to the layer NM (not yet validated as a whole). */
static int
edit_key(zmp_config *c, valset *nm, const char *key, const char *text, zmp_err *err)
{
	keyref r;
	slot *cur, *s;
	char msg[ZMP_ERR_MAX], namebuf[ZMP_NAME_MAX];

	if (parse_key(key, &r) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s: unknown key", key);
	cur = ref_slot(&c->eff, &r, NULL);
	if (cur == NULL)
		return zmp_err_set(err, ZMP_EINPUT, "%s: no payload named '%s'", key, r.pname);
	s = ref_slot(nm, &r, NULL);
	if (s == NULL) {
		/* An included payload edited here: an override entry in this layer. */
		payload_l *p;
		if (nm->npay >= ZMP_MAX_PAYLOADS)
			return zmp_err_set(err, ZMP_EINPUT, "%s: at most %d payloads", key,
			                   ZMP_MAX_PAYLOADS);
		p = &nm->pay[nm->npay++];
		memset(p, 0, sizeof *p);
		strcpy(p->name, r.pname);
		s = &p->k[r.idx];
	} else if (s->set) {
		cur = s;   /* an earlier edit of the same batch decides the unit */
	}
	namebuf[0] = '\0';
	if (edit_slot(ref_def(&r), cur, text, s, namebuf, msg, sizeof msg) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s: %s", key, msg);
	if (r.kind == 'v' && r.idx == 0)
		strcpy(nm->name, namebuf);
	return 0;
}

int
config_set_many(zmp_config *c, const char *const *keys, const char *const *texts,
                int n, zmp_err *err)
{
	valset *nm;
	int i, rc;

	nm = malloc(sizeof *nm);
	if (nm == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	*nm = c->mine;
	for (i = 0; i < n; i++)
		if (edit_key(c, nm, keys[i], texts[i], err) != 0) {
			free(nm);
			return -1;
		}
	rc = commit_mine(c, nm, err);
	free(nm);
	/* one key edited: blame it; several: the message names the key at fault */
	return rc == 0 ? 0 : (n == 1 ? blame(err, keys[0]) : -1);
}

int
config_set(zmp_config *c, const char *key, const char *text, zmp_err *err)
{
	return config_set_many(c, &key, &text, 1, err);
}

int
config_payload_add(zmp_config *c, const char *name, const char *assignments,
                   zmp_err *err)
{
	valset *nm;
	payload_l *p;
	char *buf, *tok, *save = NULL, *eq;
	char key[ZMP_NAME_MAX + 64], msg[ZMP_ERR_MAX];
	int idx, rc = -1;
	slot none;

	if (!valid_payload_name(name) || strlen(name) >= ZMP_NAME_MAX)
		return zmp_err_set(err, ZMP_EINPUT,
		    "payload %s: bad payload name (letters, digits, '_' and '-' only)", name);
	if (cfg_find_payload(&c->eff, name) >= 0)
		return zmp_err_set(err, ZMP_EINPUT, "payload %s: already exists", name);
	if (c->eff.npay >= ZMP_MAX_PAYLOADS)
		return zmp_err_set(err, ZMP_EINPUT, "payload %s: at most %d payloads",
		                   name, ZMP_MAX_PAYLOADS);
	nm = malloc(sizeof *nm);
	buf = xstrdup(assignments ? assignments : "");
	if (nm == NULL || buf == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "payload %s: out of memory", name);
		goto out;
	}
	*nm = c->mine;
	if (cfg_find_payload(nm, name) >= 0) {
		/* Only possible for a name this file lists but the merge dropped. */
		zmp_err_set(err, ZMP_EINPUT, "payload %s: already exists", name);
		goto out;
	}
	p = &nm->pay[nm->npay++];
	memset(p, 0, sizeof *p);
	strcpy(p->name, name);
	memset(&none, 0, sizeof none);

	/* "mass=784kg x=-1.524 m": a word without '=' continues the value before. */
	{
		char *vals[NPKEYS] = { NULL };
		char *lastv = NULL;
		int lastk = -1;
		for (tok = strtok_r(buf, " \t,", &save); tok; tok = strtok_r(NULL, " \t,", &save)) {
			eq = strchr(tok, '=');
			if (eq == NULL) {
				if (lastv == NULL) {
					zmp_err_set(err, ZMP_EINPUT, "payload %s: expected KEY=VALUE, not '%s'",
					            name, tok);
					goto out;
				}
				/* Rejoin: tokens are in BUF, so the gap is just NULs. */
				memset(lastv + strlen(lastv), ' ', (size_t)(tok - (lastv + strlen(lastv))));
				continue;
			}
			*eq = '\0';
			lastk = keyindex(cfg_pkeys, NPKEYS, tok);
			if (lastk < 0) {
				zmp_err_set(err, ZMP_EINPUT, "payload.%s.%s: unknown payload key", name, tok);
				goto out;
			}
			if (vals[lastk] != NULL) {
				zmp_err_set(err, ZMP_EINPUT, "payload.%s.%s: given twice", name, tok);
				goto out;
			}
			vals[lastk] = lastv = eq + 1;
		}
		for (idx = 0; idx < NPKEYS; idx++) {
			if (vals[idx] == NULL)
				continue;
			snprintf(key, sizeof key, "payload.%s.%s", name, cfg_pkeys[idx].name);
			if (edit_slot(&cfg_pkeys[idx], &none, vals[idx], &p->k[idx], NULL,
			              msg, sizeof msg) != 0) {
				zmp_err_set(err, ZMP_EINPUT, "%s: %s", key, msg);
				goto out;
			}
		}
		(void)lastk;
	}
	rc = commit_mine(c, nm, err);
out:
	free(nm);
	free(buf);
	return rc;
}

int
config_payload_remove(zmp_config *c, const char *name, zmp_err *err)
{
	valset *nm;
	int j, rc;

	if (cfg_find_payload(&c->eff, name) < 0)
		return zmp_err_set(err, ZMP_EINPUT, "payload %s: no such payload", name);
	if (cfg_find_payload(&c->base, name) >= 0)
		return zmp_err_set(err, ZMP_EINPUT,
		    "payload %s: it comes from the included file %s and cannot be removed "
		    "here; remove it there", name, c->inc_path ? c->inc_path : "(included)");
	nm = malloc(sizeof *nm);
	if (nm == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "payload %s: out of memory", name);
	*nm = c->mine;
	j = cfg_find_payload(nm, name);
	if (j >= 0) {
		memmove(&nm->pay[j], &nm->pay[j + 1], (size_t)(nm->npay - j - 1) * sizeof nm->pay[0]);
		nm->npay--;
	}
	rc = commit_mine(c, nm, err);
	free(nm);
	return rc;
}

static void
shift_files(slot *s, int n, int by)
{
	int i;

	for (i = 0; i < n; i++)
		if (s[i].set && s[i].file >= 0)
			s[i].file += by;
}

int
config_rebase(zmp_config *c, const zmp_config *base, zmp_err *err)
{
	valset *nb, *eff;
	char **files;
	zmp_vehicle v;
	zmp_test t;
	int i, bad = 0, n;

	if (c->inc_real == NULL || base->real == NULL || strcmp(c->inc_real, base->real) != 0)
		return 0;
	nb = malloc(sizeof *nb);
	eff = malloc(sizeof *eff);
	files = calloc((size_t)base->nfiles + 1, sizeof *files);
	if (nb == NULL || eff == NULL || files == NULL)
		goto nomem;
	/* The baseline's origins keep their names: files[0] stays ours. */
	*nb = base->eff;
	shift_files(nb->v, NVKEYS, 1);
	shift_files(nb->t, NTKEYS, 1);
	for (i = 0; i < nb->npay; i++) {
		shift_files(nb->pay[i].k, NPKEYS, 1);
		nb->pay[i].sec.file++;
	}
	nb->vsec.file++;
	nb->tsec.file++;
	if (cfg_overlay(eff, nb, &c->mine, &bad) != 0) {
		zmp_err_set(err, ZMP_EINPUT, "payload: at most %d payloads", ZMP_MAX_PAYLOADS);
		goto fail;
	}
	if (check_set(c, eff, 0, &v, &t, err) != 0)
		goto fail;
	n = 1;
	files[0] = xstrdup(c->files[0]);
	for (i = 0; i < base->nfiles; i++, n++)
		files[n] = xstrdup(base->files[i]);
	for (i = 0; i < n; i++)
		if (files[i] == NULL) {
			for (i = 0; i < n; i++)
				free(files[i]);
			free(files);
			files = NULL;
			goto nomem;
		}
	for (i = 0; i < c->nfiles; i++)
		free(c->files[i]);
	free(c->files);
	c->files = files;
	c->nfiles = n;
	c->base = *nb;
	c->eff = *eff;
	c->veh = v;
	c->test = t;
	free(nb);
	free(eff);
	return 1;
nomem:
	zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
fail:
	free(nb);
	free(eff);
	free(files);
	return -1;
}
