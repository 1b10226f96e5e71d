/* config_parse.c - one .cfg file's text into a layer of slots.
 *
 * Lines, sections, quoting and numbers with units (doc/config.md section 1);
 * no include is followed here (config_disk.c does that).  Every value keeps
 * its line and byte span so that a save can rewrite it in place.
 */
#define _XOPEN_SOURCE 700

#include "core/config/config_int.h"
#include "core/base/suggest.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parsing one file --------------------------------------------------- */


typedef struct parser {
	const char *fname;
	int fileidx;
	int lineno;
	valset *vs;
	incinfo *inc;
	const cfg_sectiondef *sec;   /* the current section's kind; NULL: none yet */
	int pay;          /* current payload index in vs */
	int man;          /* current manoeuvre (ZMP_MAN_*) */
	section *cursec;
	int seen_section;
	zmp_err *err;
} parser;

static int perr(parser *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int perr_key(parser *p, const char *key, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* P's error at its file and line: the fields set and the message prefixed
 * "FILE:LINE: " from them (err.h). */
static int
perr_at(parser *p)
{
	return zmp_err_at(p->err, p->fname, p->lineno);
}

/* "FILE:LINE: " + the message (KEY NULL), or "FILE:LINE: KEY: " + it:
 * every parse error names where it is, and the key when there is one. */
static int
perr_va(parser *p, const char *key, const char *fmt, va_list ap)
{
	char what[ZMP_ERR_MAX];

	if (p->err == NULL)
		return -1;
	vsnprintf(what, sizeof what, fmt, ap);
	if (key)
		zmp_err_key(p->err, ZMP_EINPUT, key, "%s", what);
	else
		zmp_err_set(p->err, ZMP_EINPUT, "%s", what);
	return perr_at(p);
}

static int
perr(parser *p, const char *fmt, ...)
{
	va_list ap;
	int rc;

	va_start(ap, fmt);
	rc = perr_va(p, NULL, fmt, ap);
	va_end(ap);
	return rc;
}

static int
perr_key(parser *p, const char *key, const char *fmt, ...)
{
	va_list ap;
	int rc;

	va_start(ap, fmt);
	rc = perr_va(p, key, fmt, ap);
	va_end(ap);
	return rc;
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
	int i, k;

	while (n > 0 && cfg_is_ws(s[n - 1]))
		s[--n] = '\0';
	while (cfg_is_ws(*s))
		s++;
	snprintf(label, sizeof label, "[%.*s]", ZMP_NAME_MAX, s);
	i = 0;
	while (s[i] && !cfg_is_ws(s[i]) && i < (int)sizeof first - 1) {
		first[i] = s[i];
		i++;
	}
	first[i] = '\0';
	name = s + i;
	while (cfg_is_ws(*name))
		name++;
	close_section(p, p->lineno - 1);

	for (k = 0; k < CFG_NSEC; k++)   /* "[vehicle]", "[test]", "[tyre]", "[measured]" */
		if (cfg_sections[k].kind != CFG_SEC_MANOEUVRE && cfg_sections[k].kind != CFG_SEC_PAYLOAD
		    && strcmp(s, cfg_sections[k].label) == 0)
			break;
	if (k < CFG_NSEC) {
		p->sec = &cfg_sections[k];
		sec = cfg_sec_headers(p->vs, p->sec);
	} else if (strcmp(first, "manoeuvre") == 0) {
		for (k = 0; k < ZMP_MAN_N && strcmp(zmp_manoeuvre_words[k], name) != 0; k++)
			;
		if (k == ZMP_MAN_N || !cfg_is_ws(s[i]))
			return perr(p, "%s: expected [manoeuvre NAME], NAME one of sis, j-turn, "
			            "fishhook, sine-dwell, step, profile", label);
		p->sec = &cfg_sections[CFG_SEC_MANOEUVRE];
		p->man = k;
		sec = &cfg_sec_headers(p->vs, p->sec)[k];
	} else if (strcmp(first, "payload") == 0 && s[i] == '\0') {
		return perr(p, "%s: a payload section needs a name: [payload NAME]", label);
	} else if (strcmp(first, "payload") == 0 && cfg_is_ws(s[i])) {
		if (!cfg_valid_payload_name(name))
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
		if ((i = cfg_valset_add_payload(p->vs, name)) < 0)
			return zmp_err_set(p->err, ZMP_ESYSTEM, "%s: out of memory", p->fname);
		p->sec = &cfg_sections[CFG_SEC_PAYLOAD];
		p->pay = i;
		sec = &p->vs->pay[i].sec;
	} else {
		return perr(p, "%s: unknown section (expected [vehicle], [test], [tyre], "
		            "[measured], [payload NAME] or [manoeuvre NAME])",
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

/* Full key name for messages: payload keys as payload.NAME.KEY, manoeuvre
 * keys as manoeuvre.NAME.KEY, [tyre] and [measured] keys with their prefix,
 * [vehicle] and [test] keys bare. */
static void
full_key(parser *p, const char *key, char *buf, size_t len)
{
	if (p->sec->kind == CFG_SEC_PAYLOAD)
		snprintf(buf, len, "payload.%s.%s", p->vs->pay[p->pay].name, key);
	else if (p->sec->kind == CFG_SEC_MANOEUVRE)
		snprintf(buf, len, "manoeuvre.%s.%s", zmp_manoeuvre_words[p->man], key);
	else
		snprintf(buf, len, "%s%s", cfg_sec_named_bare(p->sec) ? "" : p->sec->prefix, key);
}

/* The value of a key line, starting at byte VSTART of LINE: unquoted in place
 * (never longer than written) and cut at a trailing comment.  *VEND receives
 * the end of the value as written, *CSTART the comment's start or -1. */
static int
read_value(parser *p, char *line, const char *key, int vstart, int *vend, int *cstart)
{
	char *v = line + vstart, *out = v, *r;

	*cstart = -1;
	if (*v != '"') {
		r = v;
		while (*r) {
			if ((*r == '#' || *r == ';') && r > line && cfg_is_ws(r[-1])) {
				*cstart = (int)(r - line);
				break;
			}
			r++;
		}
		while (r > v && cfg_is_ws(r[-1]))
			r--;
		*vend = (int)(r - line);
		*r = '\0';
		if (*v == '\0')
			return perr_key(p, key, "missing value");
		return 0;
	}
	r = v + 1;
	for (;;) {
		if (*r == '\0' || *r == '\r')
			return perr_key(p, key, "missing closing '\"'");
		if (*r == '"')
			break;
		if (*r == '\\') {
			if (r[1] == '"' || r[1] == '\\') {
				*out++ = r[1];
				r += 2;
				continue;
			}
			return perr_key(p, key, "unknown escape in quotes (only \\\" and \\\\)");
		}
		*out++ = *r++;
	}
	r++;
	*vend = (int)(r - line);
	while (cfg_is_ws(*r))
		r++;
	if (*r != '\0' && *r != '#' && *r != ';')
		return perr_key(p, key, "text after the closing '\"'");
	if (*r != '\0')
		*cstart = (int)(r - line);
	*out = '\0';
	return 0;
}

/* "include = FILE" (doc/config.md section 3): one, before any section. */
static int
include_line(parser *p, const char *v, int vstart, int vend)
{
	if (p->seen_section)
		return perr_key(p, "include", "must come before any section");
	if (p->inc->present) {
		char first_at[32];
		snprintf(first_at, sizeof first_at, "%d", p->inc->line);
		return perr_key(p, "include", "only one include per file (first at line %s)",
		                first_at);
	}
	if (*v == '\0')
		return perr_key(p, "include", "empty file name");
	p->inc->value = strdup(v);
	if (p->inc->value == NULL)
		return zmp_err_set(p->err, ZMP_ESYSTEM, "%s:%d: out of memory",
		                   p->fname, p->lineno);
	p->inc->present = 1;
	p->inc->line = p->lineno;
	p->inc->vstart = vstart;
	p->inc->vend = vend;
	return 0;
}

/* KEY = V in the current section: its slot gets the value and where it is. */
/* What to add to "KEY: unknown key in [SECTION]": " (it is a [test] key)"
 * when KEY belongs to another section, " (did you mean roll_stiffness?)"
 * when it is a slip of one of this section's keys (suggest.h), else "". */
static void
unknown_hint(const parser *p, const keydef *tab, int n, const char *key, char *out,
             size_t len)
{
	const char *cands[128], *near;
	int i, m = 0;

	out[0] = '\0';
	for (i = 0; i < CFG_NSEC; i++) {
		const cfg_sectiondef *d = &cfg_sections[i];
		if (d->kind == CFG_SEC_MANOEUVRE || d == p->sec
		    || cfg_keyindex(d->keys, d->nkeys, key) < 0)
			continue;
		snprintf(out, len, " (it is a [%s%s] key)", d->label,
		         d->kind == CFG_SEC_PAYLOAD ? " NAME" : "");
		return;
	}
	for (i = 0; p->sec->kind != CFG_SEC_MANOEUVRE && i < NMKEYS; i++)
		if (strcmp(cfg_mkey_short(i), key) == 0) {
			snprintf(out, len, " (it is a [manoeuvre NAME] key)");
			return;
		}
	if (p->sec->kind == CFG_SEC_MANOEUVRE) {
		for (i = 0; i < NMKEYS && m < (int)(sizeof cands / sizeof cands[0]); i++)
			if (cfg_mkey_section(i) == p->man)
				cands[m++] = cfg_mkey_short(i);
	} else {
		for (i = 0; i < n && m < (int)(sizeof cands / sizeof cands[0]); i++)
			cands[m++] = tab[i].name;
	}
	near = zmp_suggest(key, cands, m);
	if (near != NULL)
		snprintf(out, len, " (did you mean %s?)", near);
}

static int
assign_key(parser *p, const char *key, const char *v, int vstart, int vend, int cstart)
{
	char fk[ZMP_NAME_MAX + 96], msg[ZMP_ERR_MAX], namebuf[ZMP_NAME_MAX];
	const keydef *tab;
	char *textval = NULL;
	slot *sl, tmp;
	int idx, n;

	if (p->sec == NULL)
		return perr_key(p, key, "outside any section (put it under [vehicle], [test] "
		                "or [payload NAME])");
	tab = p->sec->keys;
	n = p->sec->nkeys;
	full_key(p, key, fk, sizeof fk);
	idx = p->sec->kind == CFG_SEC_MANOEUVRE ? cfg_mkey_index(p->man, key)
	                                        : cfg_keyindex(tab, n, key);
	if (idx < 0) {
		char secname[64], hint[ZMP_NAME_MAX + 64];
		if (p->sec->kind == CFG_SEC_MANOEUVRE)
			snprintf(secname, sizeof secname, "this [manoeuvre] section");
		else
			snprintf(secname, sizeof secname, "[%s]", p->sec->label);
		unknown_hint(p, tab, n, key, hint, sizeof hint);
		return perr_key(p, fk, "unknown key in %s%s", secname, hint);
	}
	if (p->sec->kind == CFG_SEC_PAYLOAD)
		sl = &p->vs->pay[p->pay].k[idx];
	else
		sl = &cfg_sec_slots(p->vs, p->sec)[idx];
	if (tab[idx].type == KT_TEXT)   /* the name, the profile's file, a tyre file */
		textval = cfg_key_text(p->vs, p->sec, idx);
	if (sl->set) {
		char first_at[32];
		snprintf(first_at, sizeof first_at, "%d", sl->line);
		return perr_key(p, fk, "duplicate key (first set at line %s)", first_at);
	}
	memset(&tmp, 0, sizeof tmp);
	if (cfg_parse_value(&tab[idx], v, &tmp, namebuf, msg, sizeof msg) != 0)
		return perr_key(p, fk, "%s", msg);
	if (textval != NULL)
		strcpy(textval, namebuf);
	*sl = tmp;
	sl->set = 1;
	sl->file = p->fileidx;
	sl->line = p->lineno;
	sl->vstart = vstart;
	sl->vend = vend;
	sl->cstart = cstart;
	p->cursec->last = p->lineno;
	return 0;
}

/* A line that is not blank, a comment or a section header: KEY = VALUE. */
static int
key_line(parser *p, char *line, int off)
{
	char *s = line + off;
	char key[64];
	int klen = 0, vstart, vend = 0, cstart = -1, i;

	while ((s[klen] >= 'a' && s[klen] <= 'z') || (s[klen] >= 'A' && s[klen] <= 'Z')
	       || (s[klen] >= '0' && s[klen] <= '9') || s[klen] == '_')
		klen++;
	i = klen;
	while (cfg_is_ws(s[i]))
		i++;
	if (klen == 0 || s[i] != '=' || klen >= (int)sizeof key)
		return perr(p, "expected 'key = value', '[section]' or a comment");
	memcpy(key, s, (size_t)klen);
	key[klen] = '\0';
	i++;
	while (cfg_is_ws(s[i]))
		i++;
	vstart = off + i;
	if (read_value(p, line, key, vstart, &vend, &cstart) != 0)
		return -1;
	if (strcmp(key, "include") == 0)
		return include_line(p, line + vstart, vstart, vend);
	return assign_key(p, key, line + vstart, vstart, vend, cstart);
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

/* The text of line P->lineno (N bytes at U; WHOLE_FILE: the text has no
 * line feed) may be stored: no carriage return but one ending it (CRLF),
 * not too long, no NUL byte, valid UTF-8.  A CR inside the only line is a
 * file with CR-only line endings (classic Mac OS, some exports): said as
 * such, not left to read as one long line whose keys then seem missing
 * (doc/config.md §1). */
static int
check_line_text(parser *p, const unsigned char *u, size_t n, int whole_file)
{
	const unsigned char *cr = n > 1 ? memchr(u, '\r', n - 1) : NULL;
	size_t j;
	int l;

	if (cr != NULL && whole_file)   /* not one line feed in the file */
		return perr(p, "the file has CR-only line endings (a carriage return at byte "
		            "%zu, no line feed): save it with LF or CRLF line endings",
		            (size_t)(cr - u) + 1);
	if (cr != NULL)
		return perr(p, "a carriage return inside the line (byte %zu): lines end in LF "
		            "or CRLF, not in CR alone", (size_t)(cr - u) + 1);
	if (n > ZMP_CFG_LINE_MAX)
		return perr(p, "line longer than 64 KiB");
	for (j = 0; j < n; j += (size_t)l) {
		if (u[j] == 0)
			return perr(p, "NUL byte in the file (not a text file?)");
		l = cfg_utf8_len(u + j, n - j);
		if (l == 0)
			return perr(p, "invalid UTF-8 (byte %zu of the line)", j + 1);
	}
	return 0;
}

/* The verbatim lines a save rewrites. */
typedef struct linevec {
	char **v;
	int n, cap;
} linevec;

static int
keep_line(parser *p, linevec *lv, const char *text)
{
	if (lv->n == lv->cap) {
		int ncap = lv->cap ? 2 * lv->cap : 64;
		char **nv = realloc(lv->v, (size_t)ncap * sizeof *nv);
		if (nv == NULL)
			return zmp_err_set(p->err, ZMP_ESYSTEM, "%s: out of memory", p->fname);
		lv->v = nv;
		lv->cap = ncap;
	}
	lv->v[lv->n] = strdup(text);
	if (lv->v[lv->n] == NULL)
		return zmp_err_set(p->err, ZMP_ESYSTEM, "%s: out of memory", p->fname);
	lv->n++;
	return 0;
}

/* "[NAME]" at S, with only a comment after it. */
static int
header_line(parser *p, char *s)
{
	char *close = strchr(s, ']'), *r;

	if (close == NULL)
		return perr(p, "section header without ']'");
	r = close + 1;
	while (cfg_is_ws(*r))
		r++;
	if (*r != '\0' && *r != '#' && *r != ';')
		return perr(p, "text after the section header");
	*close = '\0';
	return open_section(p, s + 1);
}

/* One line's content (BUF, N bytes, a copy the parser may cut up). */
static int
parse_line(parser *p, char *buf, size_t n)
{
	int off = 0;

	/* A byte-order mark from Windows editors: not content. */
	if (p->lineno == 1 && n >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
		off = 3;
	while (cfg_is_ws(buf[off]))
		off++;
	if (buf[off] == '\0' || buf[off] == '#' || buf[off] == ';')
		return 0;
	if (buf[off] == '[')
		return header_line(p, buf + off);
	return key_line(p, buf, off);
}

int
cfg_parse_text(const char *text, size_t len, const char *fname, int fileidx,
               valset *layer, incinfo *inc, char ***lines_out, int *nlines_out,
               int *final_nl, int *crlf, zmp_err *err)
{
	parser p;
	linevec lv = { NULL, 0, 0 };
	char *buf;
	size_t pos = 0;
	int rc = 0;

	cfg_valset_free(layer);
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

	while (rc == 0 && pos < len) {
		const char *nl = memchr(text + pos, '\n', len - pos);
		size_t n = nl ? (size_t)(nl - (text + pos)) : len - pos;

		p.lineno++;
		if (check_line_text(&p, (const unsigned char *)text + pos, n,
		                    pos == 0 && nl == NULL) != 0) {
			rc = -1;
			break;
		}
		memcpy(buf, text + pos, n);
		buf[n] = '\0';
		if (lines_out != NULL && keep_line(&p, &lv, buf) != 0) {
			rc = -1;
			break;
		}
		if (crlf && p.lineno == 1 && n > 0 && buf[n - 1] == '\r')
			*crlf = 1;
		pos += n + (nl ? 1 : 0);
		if (final_nl)
			*final_nl = nl != NULL;
		rc = parse_line(&p, buf, n);
	}
	if (rc == 0)
		close_section(&p, p.lineno);
	free(buf);
	if (rc != 0) {
		cfg_free_lines(lv.v, lv.n);
		cfg_valset_free(layer);
		free(inc->value);
		inc->value = NULL;
		return -1;
	}
	if (lines_out != NULL) {
		*lines_out = lv.v;
		*nlines_out = lv.n;
	}
	return 0;
}
