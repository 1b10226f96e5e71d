/* config.c - a configuration as a whole: loading, copies, the merged layers
 * and what the designer reads of them.
 *
 * The other seams: the layers themselves (config_layer.c), the text of one
 * file (config_parse.c) and of one value (config_value.c), files and includes on disk (config_disk.c), the key
 * tables and validation (config_keys.c), edits and rebase (config_edit.c),
 * saving (config_save.c).  The layer model
 * is described in config_int.h.
 */
#define _XOPEN_SOURCE 700

#include "core/config/config_int.h"
#include "core/base/suggest.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- whole-set checks with origins --------------------------------------- */

/* The name of origin file IDX (files[0] when out of range); config_tyre.c
 * names a tyre file's key by it too. */
const char *
cfg_file_name(const zmp_config *c, int idx)
{
	return (idx >= 0 && idx < c->nfiles) ? c->files[idx] : c->files[0];
}

/* ERR's key (the field, set where the error was raised) located: at the
 * line that set it, else its section's header, else the file's first
 * line. */
int
cfg_locate(const zmp_config *c, valset *eff, zmp_err *err)
{
	keyref r;
	slot *s = NULL;
	section *sec = NULL;

	if (err == NULL)
		return -1;
	if (err->key[0] != '\0' && cfg_parse_key(err->key, &r) == 0)
		s = cfg_ref_slot(eff, &r, &sec);
	if (s != NULL && s->set && s->line > 0)
		return zmp_err_at(err, cfg_file_name(c, s->file), s->line);
	if (sec != NULL && sec->present)
		return zmp_err_at(err, cfg_file_name(c, sec->file), sec->line);
	return zmp_err_at(err, c->files[0], 1);
}

/* Required keys present?  "KEY: required key missing ...", at the section's
 * header when WITH_ORIGIN. */
static int
check_required(const zmp_config *c, const valset *vs, int with_origin, zmp_err *err)
{
	char key[ZMP_NAME_MAX + 64];
	int i, j;

	for (i = 0; i < NVKEYS; i++) {
		if (!cfg_vkeys[i].required || vs->v[i].set)
			continue;
		/* an axle with a tyre file has the file's (config_tyre.c) */
		if ((strcmp(cfg_vkeys[i].name, "cornering_stiffness_front") == 0
		     && cfg_axle_file(vs, 0) >= 0)
		    || (strcmp(cfg_vkeys[i].name, "cornering_stiffness_rear") == 0
		        && cfg_axle_file(vs, 1) >= 0))
			continue;
		zmp_err_key(err, ZMP_EINPUT, cfg_vkeys[i].name, "required key missing in [vehicle]%s",
		            vs->vsec.present ? "" : " (there is no [vehicle] section)");
		if (!with_origin)
			return -1;
		return zmp_err_at(err, vs->vsec.present ? cfg_file_name(c, vs->vsec.file) : c->files[0],
		                  vs->vsec.present ? vs->vsec.line : 1);
	}
	for (j = 0; j < vs->npay; j++) {
		const payload_l *p = &vs->pay[j];
		for (i = 0; i < NPKEYS; i++) {
			if (!cfg_pkeys[i].required || p->k[i].set)
				continue;
			snprintf(key, sizeof key, "payload.%s.%s", p->name, cfg_pkeys[i].name);
			zmp_err_key(err, ZMP_EINPUT, key, "required key missing in [payload %s]", p->name);
			if (with_origin && p->sec.present)
				return zmp_err_at(err, cfg_file_name(c, p->sec.file), p->sec.line);
			return -1;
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
		return with_origin ? cfg_locate(c, eff, err) : -1;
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
	int bad = 0, rc;

	if (c == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		return NULL;
	}
	c->path = strdup(path);
	c->dir = dir ? strdup(dir) : cfg_dir_of(path);
	c->real = real ? strdup(real) : NULL;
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
	if (cfg_valset_copy(&c->mine, &c->own) != 0
	    || (rc = cfg_overlay(&c->eff, &c->base, &c->mine, &bad)) == -2) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		goto fail;
	}
	if (rc != 0) {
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
	cfg_valset_free(&c->own);
	cfg_valset_free(&c->mine);
	cfg_valset_free(&c->base);
	cfg_valset_free(&c->eff);
	free(c);
}

static int
dup_str(char **dst, const char *src)
{
	*dst = NULL;
	if (src == NULL)
		return 0;
	*dst = strdup(src);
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
	memset(&d->own, 0, sizeof d->own);
	memset(&d->mine, 0, sizeof d->mine);
	memset(&d->base, 0, sizeof d->base);
	memset(&d->eff, 0, sizeof d->eff);
	bad |= cfg_valset_copy(&d->own, &c->own);
	bad |= cfg_valset_copy(&d->mine, &c->mine);
	bad |= cfg_valset_copy(&d->base, &c->base);
	bad |= cfg_valset_copy(&d->eff, &c->eff);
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

/* The heap block of a string (its bytes and the NUL). */
static size_t
str_bytes(const char *s)
{
	return s ? strlen(s) + 1 : 0;
}

size_t
config_bytes(const zmp_config *c)
{
	size_t b = sizeof *c;
	int i;

	b += cfg_valset_bytes(&c->own) + cfg_valset_bytes(&c->mine)
	   + cfg_valset_bytes(&c->base) + cfg_valset_bytes(&c->eff);
	b += str_bytes(c->path) + str_bytes(c->real) + str_bytes(c->dir)
	   + str_bytes(c->inc.value) + str_bytes(c->inc_path) + str_bytes(c->inc_real);
	b += (size_t)c->nlines * sizeof *c->lines + (size_t)c->nfiles * sizeof *c->files;
	for (i = 0; i < c->nlines; i++)
		b += str_bytes(c->lines[i]);
	for (i = 0; i < c->nfiles; i++)
		b += str_bytes(c->files[i]);
	return b;
}

void
config_take_disk_state(zmp_config *to, const zmp_config *from)
{
	char **lines = NULL, *incv = NULL;
	valset own;
	int i, n = 0, bad = 0;

	if (to == from || to->real == NULL || from->real == NULL ||
	    strcmp(to->real, from->real) != 0)
		return;
	memset(&own, 0, sizeof own);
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
	bad |= cfg_valset_copy(&own, &from->own);
	if (bad) {
		/* Out of memory: keep TO whole; it only misjudges its dirtiness. */
		for (i = 0; i < n; i++)
			free(lines[i]);
		free(lines);
		free(incv);
		cfg_valset_free(&own);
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
	cfg_valset_free(&to->own);
	to->own = own;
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

/* The order config_key_at lists the sections in: the vehicle, its tyre,
 * the payloads, the test, how logs are read, the manoeuvres last (they are
 * not the sweep's). */
static const cfg_seckind listing[CFG_NSEC] = {
	CFG_SEC_VEHICLE, CFG_SEC_TYRE, CFG_SEC_PAYLOAD, CFG_SEC_TEST, CFG_SEC_MEASURED,
	CFG_SEC_MANOEUVRE
};

int
config_has_file(const zmp_config *c)
{
	return c->real != NULL;
}

int
config_detach(zmp_config *c, const char *name, zmp_err *err)
{
	char *p = strdup(name);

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
	int i, n = 0;

	for (i = 0; i < CFG_NSEC; i++)
		n += cfg_sections[i].nkeys * (cfg_sections[i].kind == CFG_SEC_PAYLOAD ? c->eff.npay : 1);
	return n;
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
	out->section = cfg_sections[r->kind].label;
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
		              || (k->type == KT_TEXT && m->set
		                  && strcmp(cfg_key_text((valset *)&c->mine, &cfg_sections[r->kind], r->idx),
		                            cfg_key_text((valset *)&c->own, &cfg_sections[r->kind], r->idx)) != 0);
}

int
config_key_at(const zmp_config *c, int i, zmp_keyinfo *out)
{
	char key[ZMP_NAME_MAX + 64];
	keyref r;

	int j, n;

	if (i < 0 || i >= config_nkeys(c))
		return -1;
	for (j = 0; j < CFG_NSEC; j++) {
		const cfg_sectiondef *d = &cfg_sections[listing[j]];
		n = d->nkeys * (d->kind == CFG_SEC_PAYLOAD ? c->eff.npay : 1);
		if (i >= n) {
			i -= n;
			continue;
		}
		if (d->kind == CFG_SEC_PAYLOAD)
			snprintf(key, sizeof key, "payload.%s.%s", c->eff.pay[i / d->nkeys].name,
			         d->keys[i % d->nkeys].name);
		else   /* [vehicle] and [test] keys bare, as --set takes them */
			snprintf(key, sizeof key, "%s%s", cfg_sec_named_bare(d) ? "" : d->prefix,
			         d->keys[i].name);
		break;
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
	if (k->type == KT_TEXT && (r.kind == CFG_SEC_MANOEUVRE || r.kind == CFG_SEC_TYRE))
		/* the profile's file, a tyre file: "" unset */
		return snprintf(buf, len, "%s", s->set ? cfg_key_text((valset *)&c->eff,
		                &cfg_sections[r.kind], r.idx) : "") < (int)len ? 0 : -1;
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
	switch (cfg_sections[r.kind].rec) {
	case CFG_REC_VEHICLE:   /* the tyre is the vehicle's */
		*si = cfg_field_get(k, &c->veh);
		return 0;
	case CFG_REC_TEST:      /* [measured] is the test's */
		*si = cfg_field_get(k, &c->test);
		return 0;
	case CFG_REC_MANOEUVRES: {
		zmp_manoeuvres m;
		config_manoeuvres(c, &m);
		*si = cfg_field_get(k, &m);
		return 0;
	}
	case CFG_REC_PAYLOAD:
		break;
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

