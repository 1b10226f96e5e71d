/* config.c - a configuration as a whole: loading, copies, the merged layers
 * and what the designer reads of them.
 *
 * The other seams: the text of one file (config_parse.c), files and includes
 * on disk (config_disk.c), the key tables and validation (config_keys.c),
 * edits and rebase (config_edit.c), saving (config_save.c).  The layer model
 * is described in config_int.h.
 */
#define _XOPEN_SOURCE 700

#include "core/config_int.h"
#include "core/suggest.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- small helpers ------------------------------------------------------ */

char *
cfg_strdup(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);

	if (d != NULL)
		memcpy(d, s, n);
	return d;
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
		cfg_valset_copy(out, base);
	if (top->v[CFG_VNAME].set)
		strcpy(out->name, top->name);
	overlay_slots(out->v, top->v, NVKEYS);
	overlay_slots(out->t, top->t, NTKEYS);
	overlay_slots(out->y, top->y, NYKEYS);
	overlay_slots(out->l, top->l, NLKEYS);
	overlay_slots(out->m, top->m, NMKEYS);
	if (top->m[cfg_mkey_file()].set)
		strcpy(out->mfile, top->mfile);
	for (i = 0; i < CFG_NYTEXT; i++)
		if (top->y[CFG_YTEXT0 + i].set)
			strcpy(out->ytext[i], top->ytext[i]);
	for (i = 0; i < ZMP_MAN_N; i++)
		if (top->msec[i].present)
			out->msec[i] = top->msec[i];
	if (top->vsec.present)
		out->vsec = top->vsec;
	if (top->tsec.present)
		out->tsec = top->tsec;
	if (top->ysec.present)
		out->ysec = top->ysec;
	if (top->lsec.present)
		out->lsec = top->lsec;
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

int
cfg_slot_equal(const slot *a, const slot *b)
{
	int j;

	if (a->set != b->set)
		return 0;
	if (!a->set)
		return 1;
	if (a->val != b->val || strcmp(a->unit, b->unit) != 0)
		return 0;
	/* a list's numbers (val is their count; other slots keep list zero) */
	for (j = 0; j < (int)a->val && j < ZMP_LIST_MAX; j++)
		if (a->list[j] != b->list[j])
			return 0;
	return 1;
}

int
cfg_layer_equal(const valset *a, const valset *b)
{
	int i, j, k;

	if (a->v[CFG_VNAME].set != b->v[CFG_VNAME].set || (a->v[CFG_VNAME].set && strcmp(a->name, b->name) != 0))
		return 0;
	for (i = 0; i < NVKEYS; i++)
		if (i != CFG_VNAME && !cfg_slot_equal(&a->v[i], &b->v[i]))
			return 0;
	for (i = 0; i < NTKEYS; i++)
		if (!cfg_slot_equal(&a->t[i], &b->t[i]))
			return 0;
	for (i = 0; i < NYKEYS; i++)
		if (!cfg_slot_equal(&a->y[i], &b->y[i]))
			return 0;
	for (i = 0; i < NLKEYS; i++)
		if (!cfg_slot_equal(&a->l[i], &b->l[i]))
			return 0;
	for (i = 0; i < NMKEYS; i++)
		if (!cfg_slot_equal(&a->m[i], &b->m[i]))
			return 0;
	if (a->m[cfg_mkey_file()].set && strcmp(a->mfile, b->mfile) != 0)
		return 0;
	for (i = 0; i < CFG_NYTEXT; i++)
		if (a->y[CFG_YTEXT0 + i].set && strcmp(a->ytext[i], b->ytext[i]) != 0)
			return 0;
	if (a->npay != b->npay)
		return 0;
	for (i = 0; i < a->npay; i++) {
		j = cfg_find_payload(b, a->pay[i].name);
		if (j < 0)
			return 0;
		for (k = 0; k < NPKEYS; k++)
			if (!cfg_slot_equal(&a->pay[i].k[k], &b->pay[j].k[k]))
				return 0;
	}
	return 1;
}

/* ---- whole-set checks with origins --------------------------------------- */

const char *
cfg_file_name(const zmp_config *c, int idx)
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
		if (cfg_parse_key(key, &r) == 0)
			s = cfg_ref_slot(eff, &r, &sec);
	}
	if (s != NULL && s->set && s->line > 0)
		return zmp_err_prefix(err, "%s:%d", cfg_file_name(c, s->file), s->line);
	if (sec != NULL && sec->present)
		return zmp_err_prefix(err, "%s:%d", cfg_file_name(c, sec->file), sec->line);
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
		/* an axle with a tyre file has the file's (config_tyre.c) */
		if ((strcmp(cfg_vkeys[i].name, "cornering_stiffness_front") == 0
		     && cfg_axle_file(vs, 0) >= 0)
		    || (strcmp(cfg_vkeys[i].name, "cornering_stiffness_rear") == 0
		        && cfg_axle_file(vs, 1) >= 0))
			continue;
		if (with_origin)
			snprintf(where, sizeof where, "%s:%d: ",
			         vs->vsec.present ? cfg_file_name(c, vs->vsec.file) : c->files[0],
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
				         cfg_file_name(c, p->sec.file), p->sec.line);
			return zmp_err_set(err, ZMP_EINPUT,
			                   "%spayload.%s.%s: required key missing in [payload %s]",
			                   where, p->name, cfg_pkeys[i].name, p->name);
		}
	}
	return 0;
}

/* Messages with origins when WITH_ORIGIN (loading), bare "KEY: message"
 * otherwise (edits). */
int
cfg_check_set(const zmp_config *c, valset *eff, int with_origin,
          zmp_vehicle *v, zmp_test *t, zmp_err *err)
{
	zmp_manoeuvres m;

	if (check_required(c, eff, with_origin, err) != 0)
		return -1;
	cfg_build_params(eff, c->defname, v, t);
	cfg_build_manoeuvres(eff, &m);
	if (cfg_tyre_files(c, eff, with_origin, v, err) != 0)
		return -1;
	if (cfg_tyre_stiffness(c, eff, with_origin, v, err) != 0
	    || config_validate(v, t, err) != 0 || config_validate_manoeuvres(&m, err) != 0)
		return with_origin ? locate(c, eff, err) : -1;
	return 0;
}

/* ---- loading and copies ------------------------------------------------- */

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
	int bad = 0;

	if (c == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		return NULL;
	}
	c->path = cfg_strdup(path);
	c->dir = dir ? cfg_strdup(dir) : cfg_dir_of(path);
	c->real = real ? cfg_strdup(real) : NULL;
	if (c->path == NULL || c->dir == NULL || (real && c->real == NULL)
	    || cfg_add_file(c, path) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		goto fail;
	}
	default_name(path, c->defname, sizeof c->defname);
	if (cfg_parse_text(text, len, path, 0, &c->own, &c->inc, &c->lines, &c->nlines,
	                   &c->final_nl, &c->crlf, err) != 0)
		goto fail;
	if (c->inc.present
	    && cfg_load_include(c, c->real, &c->inc, path, c->dir, &c->base, &c->inc_path,
	                        &c->inc_real, err) != 0)
		goto fail;
	cfg_valset_copy(&c->mine, &c->own);
	if (cfg_overlay(&c->eff, &c->base, &c->mine, &bad) != 0) {
		zmp_err_set(err, ZMP_EINPUT, "%s:%d: [payload %s]: more than %d payloads",
		            path, c->own.pay[bad].sec.line, c->own.pay[bad].name,
		            ZMP_MAX_PAYLOADS);
		goto fail;
	}
	if (cfg_check_set(c, &c->eff, 1, &c->veh, &c->test, err) != 0)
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

	e = cfg_slurp(path, &data, &len, &st);
	if (e != 0) {
		cfg_slurp_error(err, path, e);
		return NULL;
	}
	real = realpath(path, NULL);
	c = load_common(data, len, path, NULL, real, err);
	if (c != NULL)
		cfg_disk_record(&c->disk, &st, data, len);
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
	*dst = cfg_strdup(src);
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
	cfg_valset_copy(&to->own, &from->own);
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
config_has_file(const zmp_config *c)
{
	return c->real != NULL;
}

int
config_detach(zmp_config *c, const char *name, zmp_err *err)
{
	char *p = cfg_strdup(name);

	if (p == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", name);
	free(c->path);
	c->path = p;
	free(c->real);
	c->real = NULL;
	/* nothing on disk to compare with: config_changed_on_disk says 0 */
	memset(&c->disk, 0, sizeof c->disk);
	return 0;
}

int
config_nkeys(const zmp_config *c)
{
	return NVKEYS + NPKEYS * c->eff.npay + NTKEYS + NYKEYS + NLKEYS + NMKEYS;
}

static void
fill_info(const zmp_config *c, const keyref *r, const char *key, zmp_keyinfo *out)
{
	const keydef *k = cfg_ref_def(r);
	slot *s = cfg_ref_slot((valset *)&c->eff, r, NULL);
	slot *m = cfg_ref_slot((valset *)&c->mine, r, NULL);
	slot *o = cfg_ref_slot((valset *)&c->own, r, NULL);

	memset(out, 0, sizeof *out);
	snprintf(out->key, sizeof out->key, "%s", key);
	out->section = r->kind == 'v' ? "vehicle" : r->kind == 't' ? "test"
	             : r->kind == 'y' ? "tyre" : r->kind == 'l' ? "measured"
	             : r->kind == 'm' ? "manoeuvre" : "payload";
	out->quantity = k->q;
	out->unit = cfg_display_unit(k, s);
	out->is_text = k->type == KT_TEXT || k->type == KT_CHOICE;
	out->choices = k->type == KT_CHOICE ? k->choices : NULL;
	out->is_integer = k->type == KT_INT;
	out->is_list = k->type == KT_LIST;
	out->is_set = s->set;
	out->from_include = s->set && s->file > 0;
	out->origin_file = (s->set && s->file >= 0) ? cfg_file_name(c, s->file) : NULL;
	out->origin_line = s->set ? s->line : 0;
	if (m == NULL || o == NULL)
		out->edited = m != NULL && m->set;
	else
		out->edited = !cfg_slot_equal(m, o)
		              || (r->kind == 'v' && r->idx == CFG_VNAME && m->set
		                  && strcmp(c->mine.name, c->own.name) != 0)
		              || (r->kind == 'm' && k->type == KT_TEXT && m->set
		                  && strcmp(c->mine.mfile, c->own.mfile) != 0)
		              || (r->kind == 'y' && CFG_IS_YTEXT(r->idx) && m->set
		                  && strcmp(c->mine.ytext[r->idx - CFG_YTEXT0],
		                            c->own.ytext[r->idx - CFG_YTEXT0]) != 0);
}

int
config_key_at(const zmp_config *c, int i, zmp_keyinfo *out)
{
	char key[ZMP_NAME_MAX + 64];
	keyref r;

	if (i < 0 || i >= config_nkeys(c))
		return -1;
	/* vehicle, its tyre, the payloads, the test, how logs are read */
	if (i < NVKEYS) {
		snprintf(key, sizeof key, "%s", cfg_vkeys[i].name);
	} else if (i < NVKEYS + NYKEYS) {
		snprintf(key, sizeof key, "tyre.%s", cfg_ykeys[i - NVKEYS].name);
	} else if (i < NVKEYS + NYKEYS + NPKEYS * c->eff.npay) {
		int j = (i - NVKEYS - NYKEYS) / NPKEYS, k = (i - NVKEYS - NYKEYS) % NPKEYS;
		snprintf(key, sizeof key, "payload.%s.%s", c->eff.pay[j].name, cfg_pkeys[k].name);
	} else if (i < NVKEYS + NYKEYS + NPKEYS * c->eff.npay + NTKEYS) {
		snprintf(key, sizeof key, "%s",
		         cfg_tkeys[i - NVKEYS - NYKEYS - NPKEYS * c->eff.npay].name);
	} else if (i < NVKEYS + NYKEYS + NPKEYS * c->eff.npay + NTKEYS + NLKEYS) {
		snprintf(key, sizeof key, "measured.%s",
		         cfg_lkeys[i - NVKEYS - NYKEYS - NPKEYS * c->eff.npay - NTKEYS].name);
	} else {   /* the manoeuvres last: they are not the sweep's */
		snprintf(key, sizeof key, "manoeuvre.%s",
		         cfg_mkeys[i - NVKEYS - NYKEYS - NPKEYS * c->eff.npay - NTKEYS - NLKEYS].name);
	}
	if (cfg_parse_key(key, &r) != 0)
		return -1;
	fill_info(c, &r, key, out);
	return 0;
}

void
config_key_hint(const zmp_config *c, const char *key, char *out, size_t len)
{
	int n = config_nkeys(c), i;
	char (*names)[ZMP_NAME_MAX + 32] = malloc((size_t)n * sizeof *names);
	const char **cands = malloc((size_t)n * sizeof *cands);
	const char *near = NULL;

	if (len > 0)
		out[0] = '\0';
	if (names != NULL && cands != NULL) {
		for (i = 0; i < n; i++) {
			zmp_keyinfo ki;
			cands[i] = NULL;
			if (config_key_at(c, i, &ki) == 0) {
				snprintf(names[i], sizeof names[i], "%s", ki.key);
				cands[i] = names[i];
			}
		}
		near = zmp_suggest(key, cands, n);
	}
	if (near != NULL)
		snprintf(out, len, " (did you mean %s?)", near);
	free(cands);
	free(names);
}

int
config_key_info(const zmp_config *c, const char *key, zmp_keyinfo *out)
{
	keyref r;

	if (cfg_parse_key(key, &r) != 0 || cfg_ref_slot((valset *)&c->eff, &r, NULL) == NULL)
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

/* "1 2 4 8 deg" (UNIT after the last number; "none" for no numbers). */
static int
list_text(const slot *s, const char *unit, char *buf, size_t len)
{
	size_t used = 0;
	int j, n = (int)s->val, w;
	char num[64];

	if (n <= 0)
		return snprintf(buf, len, "none") < (int)len ? 0 : -1;
	for (j = 0; j < n && j < ZMP_LIST_MAX; j++) {
		if (number_text(s->list[j], num, sizeof num) != 0)
			return -1;
		w = snprintf(buf + used, len - used, "%s%s", j ? " " : "", num);
		if (w < 0 || (size_t)w >= len - used)
			return -1;
		used += (size_t)w;
	}
	w = snprintf(buf + used, len - used, "%s%s", unit[0] ? " " : "", unit);
	return (w < 0 || (size_t)w >= len - used) ? -1 : 0;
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
	case KT_CHOICE:
		n = snprintf(buf, len, "%s", cfg_choice_word(k, (int)s->val));
		break;
	case KT_INT:
		n = snprintf(buf, len, "%d", cfg_slot_int(s));
		break;
	case KT_LIST:
		return list_text(s, s->unit, buf, len);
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

	if (cfg_parse_key(key, &r) != 0 || (s = cfg_ref_slot((valset *)&c->eff, &r, NULL)) == NULL)
		return -1;
	k = cfg_ref_def(&r);
	if (k->type == KT_TEXT && r.kind == 'm')   /* the profile's file: "" unset */
		return snprintf(buf, len, "%s", s->set ? c->eff.mfile : "") < (int)len ? 0 : -1;
	if (k->type == KT_TEXT && r.kind == 'y')   /* a tyre file: "" unset */
		return snprintf(buf, len, "%s", s->set ? c->eff.ytext[r.idx - CFG_YTEXT0] : "")
		       < (int)len ? 0 : -1;
	if (k->type == KT_TEXT)
		return snprintf(buf, len, "%s", c->veh.name) < (int)len ? 0 : -1;
	if (k->type == KT_LIST) {   /* the default is no numbers */
		if (!s->set)
			return snprintf(buf, len, "none") < (int)len ? 0 : -1;
		return list_text(s, cfg_display_unit(k, s), buf, len);
	}
	if (!s->set) {
		/* A default: show it in the key's display unit. */
		double si;
		memset(&tmp, 0, sizeof tmp);
		config_get(c, key, &si);
		tmp.set = 1;
		tmp.val = si / k->default_factor;
		if (k->default_factor != 1.0) {
			/* 1000 deg/s comes back as 1000.0000000000001: the
			 * division's last bit is noise, not the default */
			char nb[64];
			snprintf(nb, sizeof nb, "%.15g", tmp.val);
			tmp.val = strtod(nb, NULL);
		}
		if (k->type == KT_CHOICE)
			tmp.val = cfg_field_get(k, &c->test);
		s = &tmp;
	}
	if (k->type != KT_NUM)
		return cfg_value_text(k, s, NULL, buf, len);
	if (number_text(s->val, num, sizeof num) != 0)
		return -1;
	u = cfg_display_unit(k, s);
	n = snprintf(buf, len, "%s%s%s", num, u[0] ? " " : "", u);
	return (n < 0 || (size_t)n >= len) ? -1 : 0;
}

int
config_get(const zmp_config *c, const char *key, double *si)
{
	const keydef *k;
	keyref r;
	int j;

	if (cfg_parse_key(key, &r) != 0)
		return -1;
	k = cfg_ref_def(&r);
	if (k->type == KT_TEXT || k->type == KT_LIST)   /* not one number */
		return -1;
	if (r.kind == 'v' || r.kind == 'y') {   /* the tyre is the vehicle's */
		*si = cfg_field_get(k, &c->veh);
		return 0;
	}
	if (r.kind == 't' || r.kind == 'l') {   /* [measured] is the test's */
		*si = cfg_field_get(k, &c->test);
		return 0;
	}
	if (r.kind == 'm') {
		zmp_manoeuvres m;
		config_manoeuvres(c, &m);
		*si = cfg_field_get(k, &m);
		return 0;
	}
	for (j = 0; j < c->veh.npayloads; j++)
		if (strcmp(c->veh.payloads[j].name, r.pname) == 0) {
			*si = cfg_field_get(k, &c->veh.payloads[j]);
			return 0;
		}
	return -1;
}

void
config_manoeuvres(const zmp_config *c, zmp_manoeuvres *out)
{
	const slot *s = &c->eff.m[cfg_mkey_file()];

	cfg_build_manoeuvres(&c->eff, out);
	/* a relative profile is the file's neighbour, as an include is */
	if (s->set && out->profile.file[0] != '/' && s->file >= 0) {
		char *dir = cfg_dir_of(cfg_file_name(c, s->file));
		if (dir != NULL) {
			char full[sizeof out->profile.file + 8];
			int n = snprintf(full, sizeof full, "%s/%s", dir, out->profile.file);
			if (n > 0 && (size_t)n < sizeof out->profile.file)
				memcpy(out->profile.file, full, (size_t)n + 1);
			free(dir);
		}
	}
}

int
config_dirty(const zmp_config *c)
{
	return !cfg_layer_equal(&c->mine, &c->own)
	    || (c->mine.m[cfg_mkey_file()].set && strcmp(c->mine.mfile, c->own.mfile) != 0)
	    || (c->mine.v[CFG_VNAME].set && strcmp(c->mine.name, c->own.name) != 0);
}

