/* config_value.c - one value of a .cfg file as written: white space,
 * UTF-8, payload names, numbers with units, lists and words into a slot
 * (cfg_parse_value), and the quoting rule every writer shares
 * (config_quote_value) with the parser's reading of quotes
 * (config_parse.c's read_value; doc/config.md section 1).
 */
#define _XOPEN_SOURCE 700

#include "core/config/config_int.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- small helpers ------------------------------------------------------ */

int
cfg_is_ws(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

int
cfg_valid_payload_name(const char *s)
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
int
cfg_utf8_len(const unsigned char *s, size_t n)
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

/* Nothing but separators from P on. */
static int
last_token(const char *p)
{
	while (*p == ',' || cfg_is_ws(*p))
		p++;
	return *p == '\0';
}

/* A KT_LIST value: numbers separated by white space or commas, one unit
 * after the last that applies to all ("1 2 4 8 deg", "0.02, 0.04 rad"),
 * or "none".  Into S->list, as written; S->val is the count. */
static int
parse_list(const keydef *k, const char *text, slot *s, char *msg, size_t msglen)
{
	const char *p = text;
	double f = k->default_factor, list[ZMP_LIST_MAX];
	int n = 0, j;

	s->val = 0;
	s->unit[0] = '\0';
	s->list = NULL;
	if (strcmp(text, "none") == 0)
		return 0;
	while (*p) {
		const char *tok;
		char *end;
		size_t len;
		double x;
		while (*p == ',' || cfg_is_ws(*p))
			p++;
		if (*p == '\0')
			break;
		tok = p;
		while (*p && *p != ',' && !cfg_is_ws(*p))
			p++;
		len = (size_t)(p - tok);
		errno = 0;
		x = strtod(tok, &end);
		if (end == tok && n > 0 && last_token(p)) {   /* the unit of them all */
			char tmp[ZMP_UNIT_MAX + 8];
			double one;
			if (len >= ZMP_UNIT_MAX) {
				snprintf(msg, msglen, "unknown unit '%.*s'", (int)len, tok);
				return -1;
			}
			snprintf(tmp, sizeof tmp, "1 %.*s", (int)len, tok);
			if (units_parse_number(tmp, k->q, &one, s->unit, sizeof s->unit, msg, msglen) != 0)
				return -1;
			continue;
		}
		if (errno == ERANGE && end == p) {
			snprintf(msg, msglen, "number %d: out of range '%.*s'", n + 1, (int)len, tok);
			return -1;
		}
		if (end != p || end == tok) {
			snprintf(msg, msglen, "number %d: '%.*s' is not a number (write \"1 2 4 8 "
			         "deg\": one unit after the last)", n + 1, (int)len, tok);
			return -1;
		}
		if (n == ZMP_LIST_MAX) {
			snprintf(msg, msglen, "at most %d numbers", ZMP_LIST_MAX);
			return -1;
		}
		list[n++] = x;
	}
	if (n == 0) {
		snprintf(msg, msglen, "no numbers (write \"none\" for none)");
		return -1;
	}
	if (s->unit[0] != '\0')
		units_factor(k->q, s->unit, &f, NULL);
	for (j = 0; j < n; j++)
		if (!isfinite(list[j]) || !isfinite(list[j] * f)) {
			snprintf(msg, msglen, "number %d: out of range", j + 1);
			return -1;
		}
	/* the slot's own copy (S->list is not S's to free: see config_int.h) */
	s->list = malloc((size_t)n * sizeof *s->list);
	if (s->list == NULL) {
		snprintf(msg, msglen, "out of memory");
		return -1;
	}
	memcpy(s->list, list, (size_t)n * sizeof *s->list);
	s->val = n;
	return 0;
}

/* Parse TEXT (a value as written, quotes removed) for key K into slot S. */
int
cfg_parse_value(const keydef *k, const char *text, slot *s, char *textval,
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
	case KT_CHOICE:
		if (cfg_choice_index(k, text) < 0) {
			char words[256];
			cfg_choice_list(k, words, sizeof words);
			snprintf(msg, msglen, "must be %s, not '%s'", words, text);
			return -1;
		}
		s->val = cfg_choice_index(k, text);
		s->unit[0] = '\0';
		return 0;
	case KT_LIST:
		return parse_list(k, text, s, msg, msglen);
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

/* Whether read_value would read TEXT, written bare, as other than itself:
 * empty, blanks at an end (trimmed), a leading quote (a quoted value), or a
 * '#' or ';' (a comment after a blank; never written bare, so a value need
 * not be looked at for the blank).  A '\\' or '"' elsewhere reads as
 * itself, but is quoted all the same, as a save always has. */
static int
needs_quotes(const char *s)
{
	size_t n = strlen(s);

	if (n == 0 || cfg_is_ws(s[0]) || cfg_is_ws(s[n - 1]))
		return 1;
	return strpbrk(s, "#;\"\\") != NULL;
}

int
config_quote_value(const char *text, int always, char *buf, size_t len)
{
	size_t o = 0;
	const char *s;

	if (!always && !needs_quotes(text))
		return snprintf(buf, len, "%s", text) < (int)len ? 0 : -1;
	if (len < 3)
		return -1;
	buf[o++] = '"';
	for (s = text; *s; s++) {
		if (o + 4 > len)   /* room for an escape, the closing quote, the NUL */
			return -1;
		if (*s == '"' || *s == '\\')
			buf[o++] = '\\';
		buf[o++] = *s;
	}
	buf[o++] = '"';
	buf[o] = '\0';
	return 0;
}
