/* config_save.c - writing a configuration back as the engineer wrote it.
 *
 * The file's own lines are the template: only the difference between the
 * session's layer (mine) and what the file said (own) is written into them.
 * Before anything touches the disk the new text is parsed again and must give
 * exactly the session's values, so a save can never write a file that loads
 * differently from what the screen shows.
 */
#define _XOPEN_SOURCE 700

#include "core/config/config_int.h"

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

/* The value of a slot as it goes into the file (quoted when it must be). */
static char *
value_for_file(const keydef *k, const slot *s, const char *name)
{
	char buf[ZMP_NAME_MAX + 64], q[2 * (ZMP_NAME_MAX + 64) + 3];
	sbuf b = { 0 };

	if (cfg_value_text(k, s, name, buf, sizeof buf) != 0
	    || config_quote_value(buf, 0, q, sizeof q) != 0)
		return NULL;
	sb_add(&b, k->type == KT_TEXT ? q : buf);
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
	sbuf vsec, psec, tsec, ysec, lsec;  /* sections this file lacks, appended at the end */
	sbuf msec;                    /* as are [manoeuvre NAME] sections, in table order */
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
	free(p->ysec.s);
	free(p->lsec.s);
	free(p->msec.s);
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

/* ---- the steps of a save ---------------------------------------------------- */

static int
nomem(zmp_err *err, const char *target)
{
	return zmp_err_set(err, ZMP_ESYSTEM, "%s: not saved: out of memory", target);
}

/* An empty plan over C's lines. */
static int
plan_init(plan *p, const zmp_config *c)
{
	memset(p, 0, sizeof *p);
	p->n = c->nlines;
	p->crlf = c->crlf;
	p->repl = calloc((size_t)p->n + 1, sizeof *p->repl);
	p->del = calloc((size_t)p->n + 1, 1);
	p->after = calloc((size_t)p->n + 1, sizeof *p->after);
	return p->repl == NULL || p->del == NULL || p->after == NULL ? -1 : 0;
}

/* Line LINE of C holds slot OS; give it the value of MS instead. */
static void
plan_rewrite(plan *p, const zmp_config *c, const keydef *k, const slot *os,
             const slot *ms, const char *name)
{
	char *val = value_for_file(k, ms, name);

	if (val == NULL) {
		p->oom = 1;
		return;
	}
	plan_replace(p, os->line, rewrite_line(c->lines[os->line - 1], os->vstart,
	                                       os->vend, os->cstart, val));
	free(val);
}

/* The keys of section D ([vehicle], [test], [tyre] or [measured]) the
 * session set differently from the file: rewritten in place, added after
 * the section's last key (keys of the included file overridden here), or
 * in a new section NS at the end. */
static void
plan_section_keys(plan *p, const zmp_config *c, const cfg_sectiondef *d, sbuf *ns)
{
	const valset *o = &c->own, *m = &c->mine;
	const keydef *tab = d->keys;
	const slot *os = cfg_sec_cslots(o, d), *ms = cfg_sec_cslots(m, d);
	const section *sec = (const section *)(const void *)((const char *)o + d->sec);
	char header[64];
	int i;

	snprintf(header, sizeof header, "[%s]", d->label);
	for (i = 0; i < d->nkeys; i++) {
		/* a text key's value: the vehicle's name, a [tyre] file */
		const char *otext = tab[i].type == KT_TEXT ? cfg_key_text((valset *)o, d, i) : "";
		const char *mtext = tab[i].type == KT_TEXT ? cfg_key_text((valset *)m, d, i) : NULL;
		int differs = !cfg_slot_equal(&os[i], &ms[i])   /* a list's numbers too */
		    || (tab[i].type == KT_TEXT && ms[i].set && strcmp(otext, mtext) != 0);
		if (!differs || !ms[i].set)
			continue;
		if (os[i].set) {
			plan_rewrite(p, c, &tab[i], &os[i], &ms[i], mtext);
		} else if (sec->present) {
			plan_add_key(p, &p->after[sec->last - 1], &tab[i], &ms[i], mtext);
		} else {
			if (ns->n == 0)
				sb_line(ns, header, p->crlf);
			plan_add_key(p, ns, &tab[i], &ms[i], mtext);
		}
	}
}

/* The [manoeuvre NAME] keys as plan_section_keys does the others': each
 * written under its own section, KEY without the "NAME." of its entry. */
static void
plan_manoeuvre_keys(plan *p, const zmp_config *c)
{
	const valset *o = &c->own, *m = &c->mine;
	int i, last = -1;

	for (i = 0; i < NMKEYS; i++) {
		const slot *os = &o->m[i], *ms = &m->m[i];
		int kind = cfg_mkey_section(i);
		const section *sec = &o->msec[kind];
		keydef k = cfg_mkeys[i];

		int text = k.type == KT_TEXT;   /* the profile's file */
		if (!ms->set || (os->set && os->val == ms->val && strcmp(os->unit, ms->unit) == 0
		                 && (!text || strcmp(o->mfile, m->mfile) == 0)))
			continue;
		k.name = cfg_mkey_short(i);
		if (os->set) {
			plan_rewrite(p, c, &k, os, ms, m->mfile);
		} else if (sec->present) {
			plan_add_key(p, &p->after[sec->last - 1], &k, ms, m->mfile);
		} else {
			if (kind != last) {
				char hdr[64];
				if (p->msec.n > 0)
					sb_line(&p->msec, "", p->crlf);
				snprintf(hdr, sizeof hdr, "[manoeuvre %s]", zmp_manoeuvre_words[kind]);
				sb_line(&p->msec, hdr, p->crlf);
				last = kind;
			}
			plan_add_key(p, &p->msec, &k, ms, m->mfile);
		}
	}
}

/* Payloads this file had and the session removed: drop their section with
 * the comment block right above its header (it describes it), but not the
 * block that introduces the next section, nor the file's own leading
 * comment. */
static void
plan_removed_payloads(plan *p, const zmp_config *c)
{
	int i, j;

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
			p->del[i - 1] = 1;
	}
}

/* A payload of the file (OP) as the session has it (MP): keys rewritten,
 * deleted or added after the section's last key. */
static void
plan_payload_edits(plan *p, const zmp_config *c, const payload_l *op, const payload_l *mp)
{
	int i;

	for (i = 0; i < NPKEYS; i++) {
		const slot *os = &op->k[i], *ms = &mp->k[i];
		if (os->set == ms->set && (!ms->set || (os->val == ms->val
		    && strcmp(os->unit, ms->unit) == 0)))
			continue;
		if (os->set && !ms->set)
			p->del[os->line - 1] = 1;
		else if (os->set)
			plan_rewrite(p, c, &cfg_pkeys[i], os, ms, NULL);
		else
			plan_add_key(p, &p->after[op->sec.last - 1], &cfg_pkeys[i], ms, NULL);
	}
}

/* A payload the file lacks (new, or an override of an included one): a
 * "[payload NAME]" section at the end, if it sets anything. */
static void
plan_new_payload(plan *p, const payload_l *mp)
{
	sbuf hdr = { 0 };
	int i, any = 0;

	for (i = 0; i < NPKEYS; i++)
		any |= mp->k[i].set;
	if (!any)
		return;
	if (p->psec.n > 0)
		sb_line(&p->psec, "", p->crlf);
	sb_add(&hdr, "[payload ");
	sb_add(&hdr, mp->name);
	sb_add(&hdr, "]");
	if (hdr.oom) {
		p->oom = 1;
		return;
	}
	sb_line(&p->psec, hdr.s, p->crlf);
	free(hdr.s);
	for (i = 0; i < NPKEYS; i++)
		if (mp->k[i].set)
			plan_add_key(p, &p->psec, &cfg_pkeys[i], &mp->k[i], NULL);
}

static void
plan_payloads(plan *p, const zmp_config *c)
{
	int j, oj;

	plan_removed_payloads(p, c);
	for (j = 0; j < c->mine.npay; j++) {
		oj = cfg_find_payload(&c->own, c->mine.pay[j].name);
		if (oj >= 0)
			plan_payload_edits(p, c, &c->own.pay[oj], &c->mine.pay[j]);
		else
			plan_new_payload(p, &c->mine.pay[j]);
	}
}

/* Saved elsewhere (TARGET, resolved TREAL or NULL), a relative include must
 * still name the same file. */
static int
plan_include(plan *p, const zmp_config *c, const char *target, const char *treal,
             zmp_err *err)
{
	char *tdir, *rdir, *newinc;
	sbuf q = { 0 };

	if (!c->inc.present || c->inc.value[0] == '/' || c->inc_real == NULL)
		return 0;
	tdir = cfg_dir_of(treal ? treal : target);
	if (tdir == NULL)
		return nomem(err, target);
	rdir = realpath(tdir, NULL);
	if (rdir == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot save: folder '%s': %s",
		            target, tdir, strerror(errno));
		free(tdir);
		return -1;
	}
	free(tdir);
	newinc = relative_path(rdir, c->inc_real);
	free(rdir);
	if (newinc == NULL)
		return nomem(err, target);
	if (strcmp(newinc, c->inc.value) != 0) {
		size_t qlen = 2 * strlen(newinc) + 3;
		q.s = malloc(qlen);
		if (q.s != NULL && config_quote_value(newinc, 0, q.s, qlen) != 0)
			q.oom = 1;
		if (q.s == NULL || q.oom) {
			free(q.s);
			free(newinc);
			return nomem(err, target);
		}
		plan_replace(p, c->inc.line, rewrite_line(c->lines[c->inc.line - 1],
		             c->inc.vstart, c->inc.vend, -1, q.s));
		free(q.s);
	}
	free(newinc);
	return 0;
}

/* The new text: C's lines with the plan applied, then the sections the file
 * lacked, each after a blank line. */
static void
assemble(const plan *p, const zmp_config *c, sbuf *out)
{
	const sbuf *blocks[6] = { &p->vsec, &p->psec, &p->tsec, &p->ysec, &p->lsec, &p->msec };
	int i, last_emitted_blank = 1;

	for (i = 0; i < c->nlines; i++) {
		const char *l = p->repl[i] ? p->repl[i] : c->lines[i];
		if (!p->del[i]) {
			sb_add(out, l);
			if (i + 1 < c->nlines || c->final_nl)
				sb_add(out, "\n");
			else if (p->after[i].n > 0 || p->vsec.n || p->psec.n || p->tsec.n
			         || p->ysec.n || p->lsec.n || p->msec.n)
				sb_add(out, p->crlf ? "\r\n" : "\n");  /* the last line gets one */
			last_emitted_blank = l[strspn(l, " \t\r")] == '\0';
		}
		if (p->after[i].n > 0) {
			sb_addn(out, p->after[i].s, p->after[i].n);
			last_emitted_blank = 0;
		}
	}
	for (i = 0; i < 6; i++) {
		if (blocks[i]->n == 0)
			continue;
		if (!last_emitted_blank)
			sb_line(out, "", p->crlf);
		sb_addn(out, blocks[i]->s, blocks[i]->n);
		last_emitted_blank = 0;
	}
}

/* The new text parsed again, to check it and to become C's file if saved
 * over its own. */
typedef struct readback {
	valset *own;
	incinfo inc;
	char **lines;
	int n, final_nl, crlf;
} readback;

/* The new text must read back to exactly the session's values. */
static int
read_back(const zmp_config *c, const sbuf *out, const char *target, readback *rb,
          zmp_err *err)
{
	zmp_err perr;

	if (cfg_parse_text(out->s ? out->s : "", out->n, target, 0, rb->own, &rb->inc,
	                   &rb->lines, &rb->n, &rb->final_nl, &rb->crlf, &perr) != 0
	    || !cfg_layer_equal(rb->own, &c->mine)
	    || rb->own->v[CFG_VNAME].set != c->mine.v[CFG_VNAME].set
	    || (rb->own->v[CFG_VNAME].set && strcmp(rb->own->name, c->mine.name) != 0))
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: not saved: internal error, the new "
		                   "text would not read back to the same values", target);
	return 0;
}

/* Saved over its own file: what was written is C's file now, and the
 * reference for the next save. */
static void
adopt(zmp_config *c, readback *rb, const char *target, const sbuf *out)
{
	int bad = 0;

	cfg_free_lines(c->lines, c->nlines);
	c->lines = rb->lines;
	c->nlines = rb->n;
	c->final_nl = rb->final_nl;
	c->crlf = rb->crlf;
	rb->lines = NULL;
	free(c->inc.value);
	c->inc = rb->inc;
	rb->inc.value = NULL;
	/* Out of memory here keeps the old mine and eff: read_back found them
	 * equal in value to what was written. */
	if (cfg_valset_copy(&c->mine, rb->own) == 0) {
		valset eff;
		memset(&eff, 0, sizeof eff);
		if (cfg_overlay(&eff, &c->base, &c->mine, &bad) == 0) {
			cfg_valset_free(&c->eff);
			c->eff = eff;
		} else {
			cfg_valset_free(&eff);
		}
	}
	cfg_valset_free(&c->own);
	c->own = *rb->own;
	memset(rb->own, 0, sizeof *rb->own);
	cfg_disk_written(&c->disk, target, out->s ? out->s : "", out->n);
}

/* Plan the edits, build the text, read it back, write it atomically. */
static int
write_plan(zmp_config *c, const char *target, const char *treal, int same, int force,
           zmp_err *err)
{
	plan p;
	sbuf out = { 0 };
	readback rb;
	int rc = -1;

	memset(&rb, 0, sizeof rb);
	rb.own = calloc(1, sizeof *rb.own);
	if (plan_init(&p, c) != 0 || rb.own == NULL) {
		nomem(err, target);
		goto out;
	}
	plan_section_keys(&p, c, &cfg_sections[CFG_SEC_VEHICLE], &p.vsec);
	plan_section_keys(&p, c, &cfg_sections[CFG_SEC_TEST], &p.tsec);
	plan_section_keys(&p, c, &cfg_sections[CFG_SEC_TYRE], &p.ysec);
	plan_section_keys(&p, c, &cfg_sections[CFG_SEC_MEASURED], &p.lsec);
	plan_manoeuvre_keys(&p, c);
	plan_payloads(&p, c);
	if (!same && plan_include(&p, c, target, treal, err) != 0)
		goto out;
	if (p.oom || p.vsec.oom || p.psec.oom || p.tsec.oom || p.ysec.oom || p.lsec.oom
	    || p.msec.oom) {
		nomem(err, target);
		goto out;
	}
	assemble(&p, c, &out);
	if (out.oom) {
		nomem(err, target);
		goto out;
	}
	if (read_back(c, &out, target, &rb, err) != 0)
		goto out;
	/* Over its own file: not over someone else's changes unless told to.
	 * Checked last, to keep the window before the rename small. */
	if (same && !force && cfg_disk_changed(&c->disk, target, err) != 0)
		goto out;
	if (cfg_write_atomic(target, out.s ? out.s : "", out.n, err) != 0)
		goto out;
	if (same)
		adopt(c, &rb, target, &out);
	rc = 0;
out:
	cfg_free_lines(rb.lines, rb.n);
	free(rb.inc.value);
	if (rb.own != NULL)
		cfg_valset_free(rb.own);
	free(rb.own);
	free(out.s);
	plan_free(&p);
	return rc;
}

static int
save(zmp_config *c, const char *path, int force, zmp_err *err)
{
	const char *target = path ? path : c->path;
	char *treal;
	int same, rc;

	if (path == NULL && c->real == NULL)
		return zmp_err_set(err, ZMP_EINPUT, "%s: not loaded from a file; give a path "
		                   "to save to", c->path);
	treal = realpath(target, NULL);
	same = path == NULL || (treal != NULL && c->real != NULL && strcmp(treal, c->real) == 0);
	rc = write_plan(c, target, treal, same, force, err);
	free(treal);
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
