/* study.c - study files and their cases (doc/studies.md §1-§3).
 *
 * The text rules are the config files' (doc/config.md §1): INI sections,
 * "key = value", '#' or ';' comments at the start of a line or after white
 * space, double quotes keep them.  Values keep their text as written, so a
 * case hands config_set exactly the number the engineer typed and the
 * config layer's unit rules decide what it means.
 */
#include "core/study/study.h"
#include "core/base/infile.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/study/study_int.h"

/* ---- errors, small helpers --------------------------------------------- */

int
st_err(zmp_err *err, const char *file, int line, const char *fmt, ...)
{
	char what[ZMP_ERR_MAX];
	va_list ap;

	if (err == NULL)
		return -1;
	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	/* the place as data too (err.h), the message "FILE:LINE: what" */
	zmp_err_set(err, ZMP_EINPUT, "%s", what);
	if (line > 0)
		return zmp_err_at(err, file, line);
	snprintf(err->file, sizeof err->file, "%s", file);
	return zmp_err_prefix(err, "%s:%d", file, line);   /* as it always read */
}

static int
is_ws(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

static char *
trim(char *s)
{
	char *e;

	while (is_ws(*s))
		s++;
	e = s + strlen(s);
	while (e > s && is_ws(e[-1]))
		*--e = '\0';
	return s;
}

/* Cut a comment off LINE ('#' or ';' at the start or after white space,
 * outside double quotes). */
static void
cut_comment(char *line)
{
	int q = 0;
	char *p;

	for (p = line; *p; p++) {
		if (q && *p == '\\' && p[1]) {
			p++;
			continue;
		}
		if (*p == '"')
			q = !q;
		else if (!q && (*p == '#' || *p == ';') && (p == line || is_ws(p[-1]))) {
			*p = '\0';
			return;
		}
	}
}

/* A value in double quotes, unquoted in place (\" and \\ escapes); a bare
 * value is left as it is.  -1 for an unterminated quote or text after it. */
static int
unquote(char *v)
{
	char *r, *w;

	if (*v != '"')
		return 0;
	for (r = v + 1, w = v; *r && *r != '"'; r++) {
		if (*r == '\\' && (r[1] == '"' || r[1] == '\\'))
			r++;
		*w++ = *r;
	}
	if (*r != '"' || *trim(r + 1) != '\0')
		return -1;
	*w = '\0';
	return 0;
}

/* A whole number from digits only, LO..HI; -1 otherwise. */
static int
parse_count(const char *s, long lo, long hi, long *out)
{
	char *end;
	long v;

	if (*s < '0' || *s > '9')
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (errno || *end || v < lo || v > hi)
		return -1;
	*out = v;
	return 0;
}

/* The SI factor of UNIT, whatever quantity it belongs to ("" is 1): a
 * resolved study names every unit, so its SI values need no base config. */
static double
unit_factor_any(const char *unit)
{
	double f;
	int q;

	if (*unit == '\0')
		return 1.0;
	for (q = ZMP_Q_NONE + 1; q <= ZMP_Q_ROLL_DAMPING; q++)
		if (units_factor((zmp_quantity)q, unit, &f, NULL) == 0)
			return f;
	return NAN;
}

/* One number, or a number with its unit glued on ("2.0m"): the number's
 * text into NUM (a copy, NUMLEN bytes) and the rest into UNIT.  -1 when T
 * does not start with a number. */
static int
split_number(const char *t, char *num, size_t numlen, char *unit, size_t ulen)
{
	size_t n = 0;
	double d;

	while (t[n] && strchr("0123456789+-.eE", t[n]))
		n++;
	/* "1e" of "1em" is no number: back off an exponent without digits */
	while (n > 0 && strchr("eE+-", t[n - 1]))
		n--;
	if (n == 0 || n >= numlen)
		return -1;
	memcpy(num, t, n);
	num[n] = '\0';
	if (units_strtod(num, &d) != 0)
		return -1;
	if (strlen(t + n) >= ulen)
		return -1;
	strcpy(unit, t + n);
	return 0;
}

/* ---- parsing ------------------------------------------------------------- */

typedef struct sparser {
	zmp_study *s;
	const char *file;
	int line;
	int sec;           /* 0 none, 1 [study], 2 [vary] */
	st_key *cur;
	int study_line;
	int seen_base, seen_design, seen_samples, seen_seed, seen_keep;
	zmp_err *err;
} sparser;

static int
set_unit(sparser *p, st_key *k, const char *unit, const char *what)
{
	if (*unit == '\0')
		return 0;
	if (k->unit[0] && strcmp(k->unit, unit) != 0)
		return st_err(p->err, p->file, p->line, "%s: %s: two units, '%s' and '%s'",
		              k->key, what, k->unit, unit);
	if (strlen(unit) >= sizeof k->unit || !isfinite(unit_factor_any(unit)))
		return st_err(p->err, p->file, p->line, "%s: %s: unknown unit '%s'",
		              k->key, what, unit);
	strcpy(k->unit, unit);
	return 0;
}

/* values = N N N [UNIT]: numbers separated by white space or commas, the
 * unit (if any) after the last one. */
static int
parse_values(sparser *p, st_key *k, char *v)
{
	char *tok, *save = NULL, num[64], unit[ZMP_UNIT_MAX];
	int cap = 0;

	for (tok = strtok_r(v, " \t,", &save); tok; tok = strtok_r(NULL, " \t,", &save)) {
		if (split_number(tok, num, sizeof num, unit, sizeof unit) != 0) {
			if (k->nvals > 0 && strtok_r(NULL, " \t,", &save) == NULL) {
				if (set_unit(p, k, tok, "values") != 0)
					return -1;
				break;
			}
			return st_err(p->err, p->file, p->line,
			              "%s: values: '%s' is not a number (numbers, then one unit)",
			              k->key, tok);
		}
		if (*unit && set_unit(p, k, unit, "values") != 0)
			return -1;
		if (k->nvals >= STUDY_MAX_STEPS)
			return st_err(p->err, p->file, p->line, "%s: values: more than %ld",
			              k->key, STUDY_MAX_STEPS);
		if (k->nvals == cap) {
			int nc = cap ? 2 * cap : 8;
			char **nt = realloc(k->tok, (size_t)nc * sizeof *nt);
			if (nt == NULL)
				return zmp_err_set(p->err, ZMP_ESYSTEM, "out of memory");
			k->tok = nt;
			cap = nc;
		}
		if ((k->tok[k->nvals] = strdup(num)) == NULL)
			return zmp_err_set(p->err, ZMP_ESYSTEM, "out of memory");
		k->nvals++;
	}
	if (k->nvals == 0)
		return st_err(p->err, p->file, p->line, "%s: values: empty", k->key);
	return 0;
}

/* One end of a range: "A" or "A UNIT" (or "AUNIT"). */
static int
parse_end(sparser *p, st_key *k, char *t, double *out)
{
	char *tok, *save = NULL, num[64], unit[ZMP_UNIT_MAX];

	tok = strtok_r(t, " \t", &save);
	if (tok == NULL || split_number(tok, num, sizeof num, unit, sizeof unit) != 0)
		return st_err(p->err, p->file, p->line,
		              "%s: range: expected A .. B [UNIT], e.g. 1.2 .. 2.0 m", k->key);
	units_strtod(num, out);
	if (*unit == '\0' && (tok = strtok_r(NULL, " \t", &save)) != NULL)
		strcpy(unit, strlen(tok) < sizeof unit ? tok : "?");
	if (strtok_r(NULL, " \t", &save) != NULL)
		return st_err(p->err, p->file, p->line,
		              "%s: range: expected A .. B [UNIT], e.g. 1.2 .. 2.0 m", k->key);
	return set_unit(p, k, unit, "range");
}

static int
parse_range(sparser *p, st_key *k, char *v)
{
	char *dots = strstr(v, "..");

	if (dots == NULL)
		return st_err(p->err, p->file, p->line,
		              "%s: range: expected A .. B [UNIT], e.g. 1.2 .. 2.0 m", k->key);
	*dots = '\0';
	if (parse_end(p, k, v, &k->lo) != 0 || parse_end(p, k, dots + 2, &k->hi) != 0)
		return -1;
	if (k->lo == k->hi)
		return st_err(p->err, p->file, p->line, "%s: range: both ends are equal", k->key);
	k->is_range = 1;
	return 0;
}

static int
vary_key(sparser *p, const char *name, char *v)
{
	st_key *k = p->cur;

	if (strcmp(name, "values") == 0 || strcmp(name, "range") == 0) {
		if (k->vline)
			return st_err(p->err, p->file, p->line,
			              "%s: %s: the section already has %s (line %d): one of the two",
			              k->key, name, k->is_range ? "range" : "values", k->vline);
		k->vline = p->line;
		return name[0] == 'v' ? parse_values(p, k, v) : parse_range(p, k, v);
	}
	if (strcmp(name, "steps") == 0) {
		if (k->sline)
			return st_err(p->err, p->file, p->line, "%s: steps: given twice (line %d)",
			              k->key, k->sline);
		k->sline = p->line;
		if (parse_count(v, 0, LONG_MAX, &k->steps) != 0 || k->steps < 2 ||
		    k->steps > STUDY_MAX_STEPS)
			return st_err(p->err, p->file, p->line,
			              "%s: steps: '%s' is not a whole number from 2 to %ld",
			              k->key, v, STUDY_MAX_STEPS);
		return 0;
	}
	return st_err(p->err, p->file, p->line,
	              "%s: unknown key '%s' in [vary] (values, range, steps)", k->key, name);
}

static int
study_key_line(sparser *p, const char *name, char *v)
{
	zmp_study *s = p->s;
	int *seen = strcmp(name, "base") == 0 ? &p->seen_base
	          : strcmp(name, "design") == 0 ? &p->seen_design
	          : strcmp(name, "samples") == 0 ? &p->seen_samples
	          : strcmp(name, "seed") == 0 ? &p->seen_seed
	          : strcmp(name, "keep") == 0 ? &p->seen_keep : NULL;
	long n;

	if (seen == NULL)
		return st_err(p->err, p->file, p->line,
		              "unknown key '%s' in [study] (base, design, samples, seed, keep)",
		              name);
	if (*seen)
		return st_err(p->err, p->file, p->line, "%s: given twice (line %d)", name, *seen);
	*seen = p->line;
	if (seen == &p->seen_base) {
		if (*v == '\0' || strlen(v) >= sizeof s->base)
			return st_err(p->err, p->file, p->line, "base: expected a config file");
		strcpy(s->base, v);
	} else if (seen == &p->seen_design) {
		if (strcmp(v, "full") == 0)
			s->design = STUDY_FULL;
		else if (strcmp(v, "oat") == 0)
			s->design = STUDY_OAT;
		else if (strcmp(v, "lhs") == 0)
			s->design = STUDY_LHS;
		else
			return st_err(p->err, p->file, p->line,
			              "design: '%s' is not one of full, oat, lhs", v);
	} else if (seen == &p->seen_keep) {
		/* where the results go, not which cases: not in the canonical
		 * text, so it does not change the folder's hash */
		if (strcmp(v, "full") == 0)
			s->keep_full = 1;
		else if (strcmp(v, "results") != 0)
			return st_err(p->err, p->file, p->line,
			              "keep: '%s' is not one of results, full", v);
	} else if (seen == &p->seen_samples) {
		if (parse_count(v, 1, STUDY_MAX_CASES, &n) != 0)
			return st_err(p->err, p->file, p->line,
			              "samples: '%s' is not a whole number from 1 to %ld", v,
			              STUDY_MAX_CASES);
		s->samples = n;
	} else {
		char *end;
		errno = 0;
		s->seed = strtoull(v, &end, 10);
		if (*v < '0' || *v > '9' || errno || *end)
			return st_err(p->err, p->file, p->line,
			              "seed: '%s' is not a whole number from 0 to 18446744073709551615", v);
	}
	return 0;
}

static int
open_section(sparser *p, char *h)
{
	zmp_study *s = p->s;
	char *close = strchr(h, ']'), *name;
	int k;

	if (close == NULL || *trim(close + 1) != '\0')
		return st_err(p->err, p->file, p->line, "bad section header");
	*close = '\0';
	name = trim(h + 1);
	if (strcmp(name, "study") == 0) {
		if (p->study_line)
			return st_err(p->err, p->file, p->line, "[study] given twice (line %d)",
			              p->study_line);
		p->study_line = p->line;
		p->sec = 1;
		return 0;
	}
	if (strncmp(name, "vary", 4) != 0 || !is_ws(name[4]))
		return st_err(p->err, p->file, p->line,
		              "unknown section [%s] ([study], [vary KEY])", name);
	name = trim(name + 5);
	if (*name == '\0' || strlen(name) >= sizeof s->keys[0].key || strpbrk(name, " \t"))
		return st_err(p->err, p->file, p->line, "[vary KEY]: expected one config key");
	for (k = 0; k < s->nkeys; k++)
		if (strcmp(s->keys[k].key, name) == 0)
			return st_err(p->err, p->file, p->line, "[vary %s] given twice (line %d)",
			              name, s->keys[k].line);
	if (s->nkeys >= STUDY_MAX_KEYS)
		return st_err(p->err, p->file, p->line, "more than %d [vary] sections",
		              STUDY_MAX_KEYS);
	p->cur = &s->keys[s->nkeys++];
	strcpy(p->cur->key, name);
	p->cur->line = p->line;
	p->sec = 2;
	return 0;
}

static int
parse_line(sparser *p, char *line)
{
	char *eq, *name, *v;

	cut_comment(line);
	line = trim(line);
	if (*line == '\0')
		return 0;
	if (*line == '[')
		return open_section(p, line);
	eq = strchr(line, '=');
	if (eq == NULL)
		return st_err(p->err, p->file, p->line, "expected 'key = value' or a [section]");
	*eq = '\0';
	name = trim(line);
	v = trim(eq + 1);
	if (p->sec == 0)
		return st_err(p->err, p->file, p->line, "%s: outside a section", name);
	if (unquote(v) != 0)
		return st_err(p->err, p->file, p->line, "%s: unterminated quote", name);
	return p->sec == 1 ? study_key_line(p, name, v) : vary_key(p, name, v);
}

/* Whole-file rules, once every line is read. */
static int
check_whole(sparser *p)
{
	zmp_study *s = p->s;
	int k;

	if (!p->study_line)
		return st_err(p->err, p->file, 1, "no [study] section");
	if (!p->seen_base)
		return st_err(p->err, p->file, p->study_line, "[study]: base: required");
	if (s->design == STUDY_LHS && !p->seen_samples)
		return st_err(p->err, p->file, p->study_line,
		              "[study]: samples: required by design = lhs");
	if (s->nkeys == 0)
		return st_err(p->err, p->file, p->study_line, "no [vary KEY] section");
	for (k = 0; k < s->nkeys; k++) {
		st_key *key = &s->keys[k];
		if (!key->vline)
			return st_err(p->err, p->file, key->line, "%s: values or range: required",
			              key->key);
		if (!key->is_range && key->sline)
			return st_err(p->err, p->file, key->sline,
			              "%s: steps: goes with range, not values", key->key);
		if (key->is_range && !key->sline && s->design != STUDY_LHS)
			return st_err(p->err, p->file, key->line,
			              "%s: steps: required with range (design = %s)", key->key,
			              study_design_name(s->design));
		key->factor = unit_factor_any(key->unit);
	}
	return st_count_cases(s, p->file, p->study_line, p->err);
}

static int
parse_text(zmp_study *s, char *text, size_t len, const char *name, zmp_err *err)
{
	sparser p;
	char *line = text, *nl;

	memset(&p, 0, sizeof p);
	p.s = s;
	p.file = name;
	p.err = err;
	if (memchr(text, '\0', len) != NULL)
		return st_err(err, name, 1, "a NUL byte: not a text file");
	if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
		line += 3;
	for (p.line = 1; line != NULL; p.line++, line = nl) {
		nl = strchr(line, '\n');
		if (nl)
			*nl++ = '\0';
		if (strlen(line) > ZMP_CFG_LINE_MAX)
			return st_err(err, name, p.line, "line longer than %d bytes",
			              ZMP_CFG_LINE_MAX);
		if (parse_line(&p, line) != 0)
			return -1;
	}
	return check_whole(&p);
}

void
study_free(zmp_study *s)
{
	int k, j;

	if (s == NULL)
		return;
	for (k = 0; k < s->nkeys; k++) {
		for (j = 0; j < s->keys[k].nvals; j++)
			free(s->keys[k].tok[j]);
		free(s->keys[k].tok);
	}
	free(s->path);
	free(s->base_path);
	free(s);
}

zmp_study *
study_load_string(const char *text, size_t len, const char *name, const char *dir,
                  zmp_err *err)
{
	zmp_study *s = calloc(1, sizeof *s);
	char *copy = malloc(len + 1);

	if (s == NULL || copy == NULL || (s->path = strdup(name)) == NULL) {
		free(copy);
		study_free(s);
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	memcpy(copy, text, len);
	copy[len] = '\0';
	s->seed = 1;
	if (parse_text(s, copy, len, name, err) != 0 || st_join_base(s, dir, err) != 0) {
		free(copy);
		study_free(s);
		return NULL;
	}
	free(copy);
	return s;
}

zmp_study *
study_load(const char *path, zmp_err *err)
{
	int e;
	FILE *fp = infile_fopen(path, &e);   /* never waits: a named pipe is refused */
	char *buf = NULL, *dir, *slash;
	size_t len = 0, cap = 0, n;
	zmp_study *s = NULL;

	if (fp == NULL) {
		zmp_err_set(err, ZMP_EINPUT, "%s: cannot open: %s", path, infile_strerror(e));
		return NULL;
	}
	do {
		if (len + 65536 > cap) {
			char *nb = realloc(buf, cap = len + 65536 + cap);
			if (nb == NULL || cap > (size_t)ZMP_CFG_FILE_MAX + 65536) {
				free(nb ? nb : buf);
				fclose(fp);
				zmp_err_set(err, ZMP_EINPUT, "%s: %s", path,
				            nb ? "larger than 16 MiB" : "out of memory");
				return NULL;
			}
			buf = nb;
		}
		n = fread(buf + len, 1, cap - len, fp);
		len += n;
	} while (n > 0);
	if (ferror(fp)) {
		zmp_err_set(err, ZMP_EINPUT, "%s: cannot read: %s", path, strerror(errno));
		free(buf);
		fclose(fp);
		return NULL;
	}
	fclose(fp);
	dir = strdup(path);
	if (dir != NULL) {
		slash = strrchr(dir, '/');
		if (slash)
			slash[1] = '\0';
		else
			strcpy(dir, ".");
		s = study_load_string(buf, len, path, dir, err);
	} else
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	free(dir);
	free(buf);
	return s;
}
