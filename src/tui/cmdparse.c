/* cmdparse.c - the ':' command line as words (see cmdparse.h). */
#include "tui/cmdparse.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <wchar.h>

#include "core/base/units.h"

/* One table: help, completion and dispatch (commands.c indexes its
 * functions by cmd_id) cannot drift apart. */
static const char *const cmd_names[CMD_COUNT] = {
	[CMD_SET] = "set", [CMD_PAYLOAD] = "payload", [CMD_LOAD] = "load",
	[CMD_VARIANT] = "variant", [CMD_DROP] = "drop", [CMD_SWAP] = "swap",
	[CMD_RELOAD] = "reload", [CMD_RUN] = "run", [CMD_SAVE] = "save",
	[CMD_W] = "w", [CMD_EXPORT] = "export", [CMD_EXPORT_FORCE] = "export!",
	[CMD_HELP] = "help", [CMD_Q] = "q", [CMD_Q_FORCE] = "q!",
	[CMD_QUIT] = "quit", [CMD_WQ] = "wq", [CMD_STUDY] = "study",
	[CMD_MEASURED] = "measured",
	[CMD_MANOEUVRE] = "manoeuvre", [CMD_FMVSS126] = "fmvss126",
	[CMD_SENSITIVITY] = "sensitivity", [CMD_OPTIMISE] = "optimise", [CMD_FIT] = "fit",
	[CMD_VIEW] = "view",
	[CMD_TYRE] = "tyre",
};

const char *
cmdparse_name(int i)
{
	return i >= 0 && i < CMD_COUNT ? cmd_names[i] : NULL;
}

int
cmdparse_lookup(const char *name)
{
	for (int i = 0; i < CMD_COUNT; i++)
		if (strcmp(cmd_names[i], name) == 0)
			return i;
	return -1;
}

static char *
cmdparse_skip_ws(char *s)
{
	while (*s && isspace((unsigned char)*s))
		s++;
	return s;
}

static void
cmdparse_trim_end(char *s)
{
	size_t n = strlen(s);
	while (n > 0 && isspace((unsigned char)s[n - 1]))
		s[--n] = '\0';
}

/* Cut the first word off *S (returns it, NUL-terminated, or NULL). */
static char *
cmdparse_next_word(char **s)
{
	char *p = cmdparse_skip_ws(*s), *w = p;
	if (*p == '\0')
		return NULL;
	while (*p && !isspace((unsigned char)*p))
		p++;
	if (*p)
		*p++ = '\0';
	*s = p;
	return w;
}

void
cmdparse_split(char *line, char **name, char **args)
{
	char *p = cmdparse_skip_ws(line);
	while (*p == ':')   /* ":set" typed after the ':' prompt */
		p++;
	*name = cmdparse_next_word(&p);
	*args = p;
}

int
cmdparse_set(char *args, char **key, char **value)
{
	*key = cmdparse_next_word(&args);
	*value = cmdparse_skip_ws(args);
	cmdparse_trim_end(*value);
	if (*key == NULL || **value == '\0')
		return -1;
	*value = cmdparse_unquote(*value);
	return 0;
}

char *
cmdparse_unquote(char *value)
{
	size_t n = strlen(value);
	if (n >= 2 && (value[0] == '"' || value[0] == '\'') && value[n - 1] == value[0] &&
	    memchr(value + 1, value[0], n - 2) == NULL) {
		value[n - 1] = '\0';
		return value + 1;
	}
	return value;
}

payload_verb
cmdparse_payload(char *args, char **name, char **assign)
{
	char *verb = cmdparse_next_word(&args);
	*name = cmdparse_next_word(&args);
	*assign = NULL;
	if (verb == NULL || *name == NULL)
		return PAYLOAD_BAD;
	if (strcmp(verb, "add") == 0) {
		*assign = cmdparse_skip_ws(args);
		cmdparse_trim_end(*assign);
		return PAYLOAD_ADD;
	}
	if (strcmp(verb, "rm") == 0 || strcmp(verb, "remove") == 0)
		return PAYLOAD_RM;
	return PAYLOAD_BAD;
}

char *
cmdparse_arg(char *args)
{
	char *a = cmdparse_skip_ws(args);
	cmdparse_trim_end(a);
	return a;
}

comp_kind
cmdparse_complete(const char *line, size_t start)
{
	/* The words before the one being completed. */
	char before[1024];
	size_t n = start < sizeof before - 1 ? start : sizeof before - 1;
	memcpy(before, line, n);
	before[n] = '\0';
	char *words[4] = { NULL, NULL, NULL, NULL }, *p = before, *w, *last = NULL;
	int nw = 0;
	while ((w = cmdparse_next_word(&p)) != NULL && (last = w) != NULL)
		if (nw < 4)
			words[nw++] = w;
		else
			nw++;
	if (nw == 0)
		return COMP_COMMAND;
	while (*words[0] == ':')
		words[0]++;
	/* the word before the one completed, for the options that take one */
	const char *prev = last;
	switch (cmdparse_lookup(words[0])) {
	case CMD_LOAD: case CMD_VARIANT: case CMD_SAVE: case CMD_W: case CMD_STUDY:
		return COMP_FILE;
	case CMD_MEASURED:
		return nw == 1 ? COMP_MEASURED : COMP_NONE;
	case CMD_EXPORT: case CMD_EXPORT_FORCE:
		return COMP_DIR;
	case CMD_SET:
		return nw == 1 ? COMP_KEY : nw == 2 ? COMP_VALUE : COMP_NONE;
	case CMD_MANOEUVRE:
		return nw == 1 ? COMP_MANOEUVRE : COMP_NONE;
	case CMD_SENSITIVITY:
		return COMP_SENS_OPTION;
	case CMD_OPTIMISE: case CMD_FIT:
		/* inside a word ("KEY=" then Tab, readline breaks at '='): no
		 * option names there */
		if (start > 0 && !isspace((unsigned char)line[start - 1]))
			return COMP_NONE;
		break;
	default:
		break;
	}
	switch (cmdparse_lookup(words[0])) {
	case CMD_OPTIMISE:
		if (nw == 1)
			return COMP_OBJECTIVE;
		if (strcmp(prev, "--free") == 0)
			return COMP_FREE_KEY;
		if (strcmp(prev, "--write-variant") == 0)
			return COMP_FILE;
		if (strcmp(prev, "--constraint") == 0 || strcmp(prev, "--band") == 0)
			return COMP_NONE;
		return COMP_OPT_OPTION;
	case CMD_FIT:
		if (nw == 1)
			return COMP_FIT_KEY;
		if (strcmp(prev, "--measured") == 0)
			return COMP_FILE;
		if (strcmp(prev, "--max-iterations") == 0)
			return COMP_NONE;
		return COMP_FIT_OPTION;
	case CMD_PAYLOAD:
		if (nw == 1)
			return COMP_PAYLOAD_VERB;
		if (nw == 2 && strcmp(words[1], "rm") == 0)
			return COMP_PAYLOAD_NAME;
		if (nw >= 3 && strcmp(words[1], "add") == 0)
			return COMP_PAYLOAD_ASSIGN;
		return COMP_NONE;
	case CMD_VIEW:
		return nw == 1 ? COMP_VIEW : COMP_NONE;
	default:
		return COMP_NONE;
	}
}

void
cmdparse_word(const char *line, size_t start, int n, char *buf, size_t len)
{
	char before[1024], *p = before, *w = NULL;
	size_t k = start < sizeof before - 1 ? start : sizeof before - 1;

	memcpy(before, line, k);
	before[k] = '\0';
	for (int i = 0; i <= n && (w = cmdparse_next_word(&p)) != NULL; i++)
		;
	snprintf(buf, len, "%s", w ? w : "");
}

const char *
cmdparse_payload_key(int i)
{
	static const char *const k[] = { "mass=", "x=", "height=", "roll_inertia=",
	                                 "pitch_inertia=", "yaw_inertia=" };
	return i >= 0 && (size_t)i < sizeof k / sizeof k[0] ? k[i] : NULL;
}

int
cmdparse_columns(const char *buf, int point)
{
	/* columns, not bytes: the buffer may hold UTF-8 */
	mbstate_t st;
	memset(&st, 0, sizeof st);
	int col = 0;
	for (int i = 0; i < point && buf[i];) {
		wchar_t wc;
		size_t k = mbrtowc(&wc, buf + i, (size_t)(point - i), &st);
		if (k == (size_t)-1 || k == (size_t)-2 || k == 0) {
			memset(&st, 0, sizeof st);
			k = 1;
			col++;
		} else {
			int w = wcwidth(wc);
			col += w > 0 ? w : 0;
		}
		i += (int)k;
	}
	return col;
}

int
cmdparse_nudge(const char *val, int is_integer, int dir, char *out, size_t len)
{
	const char *sp = strchr(val, ' ');
	size_t nl = sp ? (size_t)(sp - val) : strlen(val);
	char num[128];
	double v;
	snprintf(num, sizeof num, "%.*s", (int)nl, val);
	if (units_strtod(num, &v) < 0)
		return -1;
	double step = is_integer ? 1 :
	              v != 0 ? pow(10.0, floor(log10(fabs(v) * 0.01) + 0.5)) : 1;
	double nv = v + dir * step;
	if (!is_integer && step > 0)
		nv = floor(nv / step + 0.5) * step;
	/* near the double's ends (1.7e308, 5e-324) the step overflows or
	 * vanishes, and past 2^53 an integer's step of 1 is lost: no nudge
	 * rather than an "inf", a "nan" or a value that does not move */
	if (!isfinite(nv) || !(step > 0) || (dir > 0 ? !(nv > v) : !(nv < v)))
		return -1;
	/* 12 digits read well; a step below the 12th digit of a large value
	 * (an integer key near 1e12) needs them all, or the nudge would print
	 * as the value itself or past it the wrong way */
	double shown;
	snprintf(num, sizeof num, "%.12g", nv);
	if (units_strtod(num, &shown) < 0 || (dir > 0 ? !(shown > v) : !(shown < v)))
		snprintf(num, sizeof num, "%.17g", nv);
	snprintf(out, len, "%s%s", num, sp ? sp : "");
	return 0;
}
