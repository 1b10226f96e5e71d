/* config_save.c - writing a configuration back as the engineer wrote it.
 *
 * The file's own lines are the template: only the difference between the
 * session's layer (mine) and what the file said (own) is written into them.
 * Before anything touches the disk the new text is parsed again and must give
 * exactly the session's values, so a save can never write a file that loads
 * differently from what the screen shows.
 */
#define _XOPEN_SOURCE 700

#include "core/config_int.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- a growable string ---------------------------------------------------- */

typedef struct sbuf {
	char *s;
	size_t n, cap;
	int oom;
} sbuf;

static void
sb_addn(sbuf *b, const char *s, size_t n)
{
	if (b->oom)
		return;
	if (b->n + n + 1 > b->cap) {
		size_t cap = b->cap ? b->cap : 256;
		char *ns;
		while (cap < b->n + n + 1)
			cap *= 2;
		ns = realloc(b->s, cap);
		if (ns == NULL) {
			b->oom = 1;
			return;
		}
		b->s = ns;
		b->cap = cap;
	}
	memcpy(b->s + b->n, s, n);
	b->n += n;
	b->s[b->n] = '\0';
}

static void
sb_add(sbuf *b, const char *s)
{
	sb_addn(b, s, strlen(s));
}

/* A generated line, with the file's line ending. */
static void
sb_line(sbuf *b, const char *s, int crlf)
{
	sb_add(b, s);
	sb_add(b, crlf ? "\r\n" : "\n");
}

/* ---- value text ------------------------------------------------------------ */

static int
needs_quotes(const char *s)
{
	size_t n = strlen(s);

	if (n == 0 || s[0] == ' ' || s[0] == '\t' || s[n - 1] == ' ' || s[n - 1] == '\t')
		return 1;
	return strpbrk(s, "#;\"\\") != NULL;
}

static void
quote_into(sbuf *b, const char *s)
{
	sb_add(b, "\"");
	for (; *s; s++) {
		if (*s == '"' || *s == '\\')
			sb_add(b, "\\");
		sb_addn(b, s, 1);
	}
	sb_add(b, "\"");
}

/* The value of a slot as it goes into the file (quoted when it must be). */
static char *
value_for_file(const keydef *k, const slot *s, const char *name)
{
	char buf[ZMP_NAME_MAX + 64];
	sbuf b = { 0 };

	if (cfg_value_text(k, s, name, buf, sizeof buf) != 0)
		return NULL;
	if (k->type == KT_TEXT && needs_quotes(buf))
		quote_into(&b, buf);
	else
		sb_add(&b, buf);
	if (b.oom) {
		free(b.s);
		return NULL;
	}
	return b.s;
}

/* LINE with its value bytes [vstart, vend) replaced by VAL; a trailing
 * comment keeps its column while there is room. */
static char *
rewrite_line(const char *line, int vstart, int vend, int cstart, const char *val)
{
	sbuf b = { 0 };

	sb_addn(&b, line, (size_t)vstart);
	sb_add(&b, val);
	if (cstart < 0) {
		sb_add(&b, line + vend);
	} else {
		const char *gap = line + vend;
		size_t gaplen = (size_t)(cstart - vend);
		if (memchr(gap, '\t', gaplen) != NULL) {
			sb_addn(&b, gap, gaplen);
		} else {
			long pad = (long)(cstart - vstart) - (long)strlen(val);
			if (pad < 1)
				pad = 1;
			while (pad-- > 0)
				sb_add(&b, " ");
		}
		sb_add(&b, line + cstart);
	}
	if (b.oom) {
		free(b.s);
		return NULL;
	}
	return b.s;
}

/* ---- paths ------------------------------------------------------------------ */

/* TO (absolute, resolved) relative to the folder FROM (absolute, resolved). */
static char *
relative_path(const char *from, const char *to)
{
	sbuf b = { 0 };
	size_t i = 0, common = 0;

	/* Longest common prefix that ends at a component boundary. */
	while (from[i] && to[i] && from[i] == to[i]) {
		if (from[i] == '/')
			common = i;
		i++;
	}
	if (from[i] == '\0' && to[i] == '/')
		common = i;
	if (strcmp(from, "/") == 0)
		common = 0;
	for (i = common; from[i]; i++)
		if (from[i] == '/' && from[i + 1] != '\0')
			sb_add(&b, "../");
	sb_add(&b, to + common + 1);
	if (b.oom) {
		free(b.s);
		return NULL;
	}
	return b.s;
}

/* ---- the plan ----------------------------------------------------------------- */

typedef struct plan {
	int n;
	char **repl;    /* replacement of line i, or NULL */
	char *del;      /* line i dropped */
	sbuf *after;    /* lines inserted after line i */
	sbuf vsec, psec, tsec;  /* sections this file lacks, appended at the end */
	int crlf;
	int oom;
} plan;

static void
plan_free(plan *p)
{
	int i;

	for (i = 0; i < p->n; i++) {
		if (p->repl)
			free(p->repl[i]);
		if (p->after)
			free(p->after[i].s);
	}
	free(p->repl);
	free(p->del);
	free(p->after);
	free(p->vsec.s);
	free(p->psec.s);
	free(p->tsec.s);
}

static void
plan_replace(plan *p, int line, char *text)
{
	if (text == NULL) {
		p->oom = 1;
		return;
	}
	free(p->repl[line - 1]);
	p->repl[line - 1] = text;
}

/* "key = value" for a key this file does not have yet. */
static void
plan_add_key(plan *p, sbuf *to, const keydef *k, const slot *s, const char *name)
{
	char *val = value_for_file(k, s, name);
	sbuf b = { 0 };

	if (val == NULL) {
		p->oom = 1;
		return;
	}
	sb_add(&b, k->name);
	sb_add(&b, " = ");
	sb_add(&b, val);
	free(val);
	if (!b.oom)
		sb_line(to, b.s, p->crlf);
	p->oom |= b.oom;
	free(b.s);
}

static int
is_comment_line(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	return *s == '#' || *s == ';';
}

static int
save(zmp_config *c, const char *path, int force, zmp_err *err)
{
	const char *target = path ? path : c->path;
	char *treal = NULL, *newinc = NULL;
	plan p;
	sbuf out = { 0 };
	valset *nown = NULL;
	incinfo ninc;
	char **nlines = NULL;
	int nn = 0, nfinal = 0, ncrlf = 0;
	int same, i, j, rc = -1, last_emitted_blank = 1;
	zmp_err perr;

	memset(&p, 0, sizeof p);
	memset(&ninc, 0, sizeof ninc);
	if (path == NULL && c->real == NULL)
		return zmp_err_set(err, ZMP_EINPUT, "%s: not loaded from a file; give a path "
		                   "to save to", c->path);
	treal = realpath(target, NULL);
	same = path == NULL || (treal != NULL && c->real != NULL && strcmp(treal, c->real) == 0);

	p.n = c->nlines;
	p.crlf = c->crlf;
	p.repl = calloc((size_t)p.n + 1, sizeof *p.repl);
	p.del = calloc((size_t)p.n + 1, 1);
	p.after = calloc((size_t)p.n + 1, sizeof *p.after);
	nown = malloc(sizeof *nown);
	if (p.repl == NULL || p.del == NULL || p.after == NULL || nown == NULL)
		goto nomem;

	/* Vehicle and test keys. */
	{
		const valset *o = &c->own, *m = &c->mine;
		int k;
		for (k = 0; k < 2; k++) {
			const keydef *tab = k == 0 ? cfg_vkeys : cfg_tkeys;
			int nkeys = k == 0 ? NVKEYS : NTKEYS;
			const slot *os = k == 0 ? o->v : o->t, *ms = k == 0 ? m->v : m->t;
			const section *sec = k == 0 ? &o->vsec : &o->tsec;
			sbuf *ns = k == 0 ? &p.vsec : &p.tsec;
			for (i = 0; i < nkeys; i++) {
				int differs = os[i].set != ms[i].set
				    || (ms[i].set && (os[i].val != ms[i].val
				                      || strcmp(os[i].unit, ms[i].unit) != 0))
				    || (tab[i].type == KT_TEXT && ms[i].set
				        && strcmp(o->name, m->name) != 0);
				char *val;
				if (!differs || !ms[i].set)
					continue;
				if (os[i].set) {
					val = value_for_file(&tab[i], &ms[i], m->name);
					if (val == NULL)
						goto nomem;
					plan_replace(&p, os[i].line,
					    rewrite_line(c->lines[os[i].line - 1], os[i].vstart,
					                 os[i].vend, os[i].cstart, val));
					free(val);
				} else if (sec->present) {
					plan_add_key(&p, &p.after[sec->last - 1], &tab[i], &ms[i], m->name);
				} else {
					if (ns->n == 0)
						sb_line(ns, k == 0 ? "[vehicle]" : "[test]", p.crlf);
					plan_add_key(&p, ns, &tab[i], &ms[i], m->name);
				}
			}
		}
	}

	/* Payloads this file had and the session removed: drop their section
	 * with the comment block right above its header (it describes it), but
	 * not the block that introduces the next section, nor the file's own
	 * leading comment. */
	for (j = 0; j < c->own.npay; j++) {
		const section *s = &c->own.pay[j].sec;
		int start = s->line, end = s->end;
		if (cfg_find_payload(&c->mine, c->own.pay[j].name) >= 0)
			continue;
		if (end < c->nlines)
			while (end > s->last && is_comment_line(c->lines[end - 1]))
				end--;
		while (start > 1 && is_comment_line(c->lines[start - 2]))
			start--;
		if (start == 1)
			start = s->line;
		for (i = start; i <= end; i++)
			p.del[i - 1] = 1;
	}
	/* Payloads of the session: edited in place, overridden or new. */
	for (j = 0; j < c->mine.npay; j++) {
		const payload_l *mp = &c->mine.pay[j];
		int oj = cfg_find_payload(&c->own, mp->name);
		if (oj >= 0) {
			const payload_l *op = &c->own.pay[oj];
			for (i = 0; i < NPKEYS; i++) {
				const slot *os = &op->k[i], *ms = &mp->k[i];
				char *val;
				if (os->set == ms->set && (!ms->set || (os->val == ms->val
				    && strcmp(os->unit, ms->unit) == 0)))
					continue;
				if (os->set && !ms->set) {
					p.del[os->line - 1] = 1;
				} else if (os->set) {
					val = value_for_file(&cfg_pkeys[i], ms, NULL);
					if (val == NULL)
						goto nomem;
					plan_replace(&p, os->line,
					    rewrite_line(c->lines[os->line - 1], os->vstart, os->vend,
					                 os->cstart, val));
					free(val);
				} else {
					plan_add_key(&p, &p.after[op->sec.last - 1], &cfg_pkeys[i], ms, NULL);
				}
			}
		} else {
			sbuf hdr = { 0 };
			int any = 0;
			for (i = 0; i < NPKEYS; i++)
				any |= mp->k[i].set;
			if (!any)
				continue;
			if (p.psec.n > 0)
				sb_line(&p.psec, "", p.crlf);
			sb_add(&hdr, "[payload ");
			sb_add(&hdr, mp->name);
			sb_add(&hdr, "]");
			if (hdr.oom)
				goto nomem;
			sb_line(&p.psec, hdr.s, p.crlf);
			free(hdr.s);
			for (i = 0; i < NPKEYS; i++)
				if (mp->k[i].set)
					plan_add_key(&p, &p.psec, &cfg_pkeys[i], &mp->k[i], NULL);
		}
	}

	/* Elsewhere, a relative include must still name the same file. */
	if (!same && c->inc.present && c->inc.value[0] != '/' && c->inc_real != NULL) {
		char *tdir = cfg_dir_of(treal ? treal : target), *rdir;
		if (tdir == NULL)
			goto nomem;
		rdir = realpath(tdir, NULL);
		if (rdir == NULL) {
			zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot save: folder '%s': %s",
			            target, tdir, strerror(errno));
			free(tdir);
			goto out;
		}
		free(tdir);
		newinc = relative_path(rdir, c->inc_real);
		free(rdir);
		if (newinc == NULL)
			goto nomem;
		if (strcmp(newinc, c->inc.value) != 0) {
			sbuf q = { 0 };
			if (needs_quotes(newinc))
				quote_into(&q, newinc);
			else
				sb_add(&q, newinc);
			if (q.oom)
				goto nomem;
			plan_replace(&p, c->inc.line, rewrite_line(c->lines[c->inc.line - 1],
			             c->inc.vstart, c->inc.vend, -1, q.s));
			free(q.s);
		}
	}
	if (p.oom || p.vsec.oom || p.psec.oom || p.tsec.oom)
		goto nomem;

	/* Assemble. */
	for (i = 0; i < c->nlines; i++) {
		const char *l = p.repl[i] ? p.repl[i] : c->lines[i];
		if (!p.del[i]) {
			sb_add(&out, l);
			if (i + 1 < c->nlines || c->final_nl)
				sb_add(&out, "\n");
			else if (p.after[i].n > 0 || p.vsec.n || p.psec.n || p.tsec.n)
				sb_add(&out, p.crlf ? "\r\n" : "\n");  /* the last line gets one */
			last_emitted_blank = l[strspn(l, " \t\r")] == '\0';
		}
		if (p.after[i].n > 0) {
			sb_addn(&out, p.after[i].s, p.after[i].n);
			last_emitted_blank = 0;
		}
	}
	{
		sbuf *blocks[3] = { &p.vsec, &p.psec, &p.tsec };
		for (i = 0; i < 3; i++) {
			if (blocks[i]->n == 0)
				continue;
			if (!last_emitted_blank)
				sb_line(&out, "", p.crlf);
			sb_addn(&out, blocks[i]->s, blocks[i]->n);
			last_emitted_blank = 0;
		}
	}
	if (out.oom)
		goto nomem;

	/* The new text must read back to exactly the session's values. */
	if (cfg_parse_text(out.s ? out.s : "", out.n, target, 0, nown, &ninc, &nlines, &nn,
	                   &nfinal, &ncrlf, &perr) != 0
	    || !cfg_layer_equal(nown, &c->mine)
	    || nown->v[0].set != c->mine.v[0].set
	    || (nown->v[0].set && strcmp(nown->name, c->mine.name) != 0)) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: not saved: internal error, the new text "
		            "would not read back to the same values", target);
		goto out;
	}
	/* Over its own file: not over someone else's changes unless told to.
	 * Checked last, to keep the window before the rename small. */
	if (same && !force && cfg_disk_changed(&c->disk, target, err) != 0)
		goto out;
	if (cfg_write_atomic(target, out.s ? out.s : "", out.n, err) != 0)
		goto out;

	if (same) {
		int bad = 0;
		cfg_free_lines(c->lines, c->nlines);
		c->lines = nlines;
		c->nlines = nn;
		c->final_nl = nfinal;
		c->crlf = ncrlf;
		nlines = NULL;
		free(c->inc.value);
		c->inc = ninc;
		ninc.value = NULL;
		c->own = *nown;
		c->mine = *nown;
		cfg_overlay(&c->eff, &c->base, &c->mine, &bad);
		/* What we wrote is the new reference for the next save. */
		cfg_disk_written(&c->disk, target, out.s ? out.s : "", out.n);
	}
	rc = 0;
	goto out;
nomem:
	zmp_err_set(err, ZMP_ESYSTEM, "%s: not saved: out of memory", target);
out:
	cfg_free_lines(nlines, nn);
	free(ninc.value);
	free(nown);
	free(newinc);
	free(treal);
	free(out.s);
	plan_free(&p);
	return rc;
}

int
config_save(zmp_config *c, const char *path, zmp_err *err)
{
	return save(c, path, 0, err);
}

int
config_save_force(zmp_config *c, const char *path, zmp_err *err)
{
	return save(c, path, 1, err);
}
