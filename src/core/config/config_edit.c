/* config_edit.c - the edits the designer makes to a configuration.
 *
 * Every edit builds a new "mine" layer, merges it over the base and checks
 * the whole set before anything changes, so a failed edit leaves the config
 * exactly as it was (config.h).  config_rebase lets a variant that includes
 * the baseline see the baseline's unsaved values (doc/designer.md section 4).
 */
#define _XOPEN_SOURCE 700

#include "core/config/config_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Make NEWMINE the layer in force if the merged set is valid: NEWMINE's
 * storage becomes C's (NEWMINE is left empty either way). */
static int
commit_mine(zmp_config *c, valset *newmine, zmp_err *err)
{
	valset eff;
	zmp_vehicle v;
	zmp_test t;
	int bad = 0, rc;

	memset(&eff, 0, sizeof eff);
	rc = cfg_overlay(&eff, &c->base, newmine, &bad);
	if (rc == -2) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto fail;
	}
	if (rc != 0) {
		zmp_err_set(err, ZMP_EINPUT, "payload: at most %d payloads", ZMP_MAX_PAYLOADS);
		goto fail;
	}
	if (cfg_check_set(c, &eff, 0, &v, &t, err) != 0)
		goto fail;
	cfg_valset_free(&c->mine);
	c->mine = *newmine;
	memset(newmine, 0, sizeof *newmine);
	cfg_valset_free(&c->eff);
	c->eff = eff;
	c->veh = v;
	c->test = t;
	return 0;
fail:
	cfg_valset_free(&eff);
	cfg_valset_free(newmine);
	return -1;
}

/* A change by a share of the value (doc/config.md §2.1): TEXT "+10%" on a
 * key whose current number, in the unit it shows, is CUR's (or, when CUR is
 * not set, *CUR_SI in the key's bare unit; NULL: the key has no value yet)
 * becomes the absolute value in OUT, "2808.3 kg", in that unit.  1 when it
 * did, 0 when TEXT is no relative change, -1 with MSG. */
static int
relative_text(const keydef *k, const slot *cur, const double *cur_si, const char *text,
              char *out, size_t outlen, char *msg, size_t msglen)
{
	double pct, num;
	const char *unit = "";
	char nbuf[64];
	int rc = units_relative(text, &pct, msg, msglen);

	/* a name may hold a '%' ("100% steel"), and a word key says what it takes */
	if (rc < 0 && (k->type == KT_TEXT || k->type == KT_CHOICE))
		return 0;
	if (rc <= 0)
		return rc;
	if (k->type == KT_TEXT) {
		snprintf(msg, msglen, "is text: a change by a share of the value (%s) "
		         "applies to numbers only", text);
		return -1;
	}
	if (k->type == KT_CHOICE) {
		char words[256];
		cfg_choice_list(k, words, sizeof words);
		snprintf(msg, msglen, "takes a word (%s), not a change by a share of the "
		         "value (%s)", words, text);
		return -1;
	}
	if (k->type == KT_LIST) {
		snprintf(msg, msglen, "is a list: give its numbers (\"1 2 4 8 deg\"), not a "
		         "change by a share of the value (%s)", text);
		return -1;
	}
	if (cur->set) {
		num = cur->val;
		unit = cur->unit;
	} else if (cur_si != NULL) {
		num = k->type == KT_NUM ? *cur_si / k->default_factor : *cur_si;
	} else {
		snprintf(msg, msglen, "has no value yet for %s to change: give one", text);
		return -1;
	}
	if (num == 0) {
		snprintf(msg, msglen, "is 0, which %s leaves at 0: give the new value", text);
		return -1;
	}
	num = units_relative_apply(num, pct);
	if (!isfinite(num)) {
		snprintf(msg, msglen, "number out of range after %s", text);
		return -1;
	}
	if (k->type == KT_INT) {
		/* a count moves to the nearest whole number (half away from zero) */
		if (!(fabs(num) < 2e9)) {
			snprintf(msg, msglen, "number out of range after %s", text);
			return -1;
		}
		snprintf(out, outlen, "%.0f", round(num));
		return 1;
	}
	if (units_format(num, ZMP_Q_NONE, "", 1.0, nbuf, sizeof nbuf) != 0) {
		snprintf(msg, msglen, "number out of range after %s", text);
		return -1;
	}
	snprintf(out, outlen, "%s%s%s", nbuf, unit[0] ? " " : "", unit);
	return 1;
}

/* Parse TEXT into slot S of key K, as an edit of a slot whose current
 * (effective) state is CUR (CUR_SI: see relative_text).  A number without a
 * unit is in CUR's unit. */
static int
edit_slot(const keydef *k, const slot *cur, const double *cur_si, const char *text,
          slot *s, char *textval, char *msg, size_t msglen)
{
	char buf[ZMP_NAME_MAX + 64], rel[ZMP_UNIT_MAX + 64];
	size_t n;
	slot tmp = *s;
	const char *t = text;
	int r;

	while (cfg_is_ws(*t) || *t == '\n')
		t++;
	n = strlen(t);
	while (n > 0 && (cfg_is_ws(t[n - 1]) || t[n - 1] == '\n'))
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
			int l = cfg_utf8_len((const unsigned char *)buf + j, n - j);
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
	r = relative_text(k, cur, cur_si, buf, rel, sizeof rel, msg, msglen);
	if (r < 0)
		return -1;
	if (r == 0 && buf[0] == '+' && (k->type == KT_NUM || k->type == KT_INT)) {
		/* "+0.1 m" reads as "add 0.1 m" as much as "set 0.1 m": refuse both */
		snprintf(msg, msglen, "'%s' is ambiguous: write %s to set the value, or a "
		         "change by a share of it such as +10%%", buf, buf + 1);
		return -1;
	}
	tmp.list = NULL;   /* a list's new numbers are tmp's own */
	if (cfg_parse_value(k, r ? rel : buf, &tmp, textval, msg, msglen) != 0)
		return -1;
	if (k->type == KT_NUM || (k->type == KT_LIST && tmp.val > 0)) {
		const char *same = units_canonical(k->q, cfg_display_unit(k, cur));
		if (tmp.unit[0] == '\0')
			strcpy(tmp.unit, cur->set ? cur->unit : "");
		else if (cur->set && cur->unit[0] == '\0' && same != NULL
		         && strcmp(units_canonical(k->q, tmp.unit), same) == 0)
			tmp.unit[0] = '\0';   /* "2600 kg" on a line that says "2553": keep it bare */
	}
	tmp.set = 1;
	if (!s->set) {
		tmp.file = -1;
		tmp.line = 0;
	}
	free(s->list);
	*s = tmp;
	return 0;
}

/* "KEY: message", unless the error is already KEY's (its key field); the
 * error is KEY's then. */
static int
blame(zmp_err *err, const char *key)
{
	if (err == NULL || strcmp(err->key, key) == 0)
		return -1;
	zmp_err_prefix(err, "%s", key);
	snprintf(err->key, sizeof err->key, "%s", key);
	return -1;
}

/* Apply one KEY = TEXT edit to the layer NM (not yet validated as a whole). */
static int
edit_key(zmp_config *c, valset *nm, const char *key, const char *text, zmp_err *err)
{
	keyref r;
	slot *cur, *s;
	char msg[ZMP_ERR_MAX], namebuf[ZMP_NAME_MAX];
	double si;
	int have_si;

	if (cfg_parse_key(key, &r) != 0) {
		char hint[ZMP_NAME_MAX + 64];
		config_key_hint(c, key, hint, sizeof hint);
		return zmp_err_key(err, ZMP_EINPUT, key, "unknown key%s", hint);
	}
	cur = cfg_ref_slot(&c->eff, &r, NULL);
	if (cur == NULL)
		return zmp_err_key(err, ZMP_EINPUT, key, "no payload named '%s'", r.pname);
	s = cfg_ref_slot(nm, &r, NULL);
	if (s == NULL) {
		/* An included payload edited here: an override entry in this layer. */
		int j;
		if (nm->npay >= ZMP_MAX_PAYLOADS)
			return zmp_err_key(err, ZMP_EINPUT, key, "at most %d payloads",
			                   ZMP_MAX_PAYLOADS);
		if ((j = cfg_valset_add_payload(nm, r.pname)) < 0)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", key);
		s = &nm->pay[j].k[r.idx];
	} else if (s->set) {
		cur = s;   /* an earlier edit of the same batch decides the unit */
	}
	namebuf[0] = '\0';
	have_si = config_get(c, key, &si) == 0;
	if (edit_slot(cfg_ref_def(&r), cur, have_si ? &si : NULL, text, s, namebuf,
	              msg, sizeof msg) != 0)
		return zmp_err_key(err, ZMP_EINPUT, key, "%s", msg);
	if (cfg_ref_def(&r)->type == KT_TEXT)   /* the name, the profile's file, a tyre file */
		strcpy(cfg_key_text(nm, &cfg_sections[r.kind], r.idx), namebuf);
	return 0;
}

int
config_set_many(zmp_config *c, const char *const *keys, const char *const *texts,
                int n, zmp_err *err)
{
	valset nm;
	int i, rc;

	memset(&nm, 0, sizeof nm);
	if (cfg_valset_copy(&nm, &c->mine) != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (i = 0; i < n; i++)
		if (edit_key(c, &nm, keys[i], texts[i], err) != 0) {
			cfg_valset_free(&nm);
			return -1;
		}
	rc = commit_mine(c, &nm, err);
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
	valset nm;
	payload_l *p;
	char *buf, *tok, *save = NULL, *eq;
	char key[ZMP_ERR_MAX], msg[ZMP_ERR_MAX];
	int idx, rc = -1;
	slot none;

	if (!cfg_valid_payload_name(name) || strlen(name) >= ZMP_NAME_MAX)
		return zmp_err_set(err, ZMP_EINPUT,
		    "payload %s: bad payload name (letters, digits, '_' and '-' only)", name);
	if (cfg_find_payload(&c->eff, name) >= 0)
		return zmp_err_set(err, ZMP_EINPUT, "payload %s: already exists", name);
	if (c->eff.npay >= ZMP_MAX_PAYLOADS)
		return zmp_err_set(err, ZMP_EINPUT, "payload %s: at most %d payloads",
		                   name, ZMP_MAX_PAYLOADS);
	memset(&nm, 0, sizeof nm);
	buf = strdup(assignments ? assignments : "");
	if (buf == NULL || cfg_valset_copy(&nm, &c->mine) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "payload %s: out of memory", name);
		goto out;
	}
	if (cfg_find_payload(&nm, name) >= 0) {
		/* Only possible for a name this file lists but the merge dropped. */
		zmp_err_set(err, ZMP_EINPUT, "payload %s: already exists", name);
		goto out;
	}
	if ((idx = cfg_valset_add_payload(&nm, name)) < 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "payload %s: out of memory", name);
		goto out;
	}
	p = &nm.pay[idx];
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
			snprintf(key, sizeof key, "payload.%s.%s", name, tok);
			lastk = cfg_keyindex(cfg_pkeys, NPKEYS, tok);
			if (lastk < 0) {
				zmp_err_key(err, ZMP_EINPUT, key, "unknown payload key");
				goto out;
			}
			if (vals[lastk] != NULL) {
				zmp_err_key(err, ZMP_EINPUT, key, "given twice");
				goto out;
			}
			vals[lastk] = lastv = eq + 1;
		}
		for (idx = 0; idx < NPKEYS; idx++) {
			if (vals[idx] == NULL)
				continue;
			snprintf(key, sizeof key, "payload.%s.%s", name, cfg_pkeys[idx].name);
			if (edit_slot(&cfg_pkeys[idx], &none, NULL, vals[idx], &p->k[idx], NULL,
			              msg, sizeof msg) != 0) {
				zmp_err_key(err, ZMP_EINPUT, key, "%s", msg);
				goto out;
			}
			/* A number without a unit is in the key's default unit; a new
			 * line says so, as the file's other lines do (doc/config.md §5) */
			if (cfg_pkeys[idx].type == KT_NUM && p->k[idx].unit[0] == '\0')
				snprintf(p->k[idx].unit, sizeof p->k[idx].unit, "%s",
				         cfg_display_unit(&cfg_pkeys[idx], &none));
		}
		(void)lastk;
	}
	rc = commit_mine(c, &nm, err);
out:
	cfg_valset_free(&nm);
	free(buf);
	return rc;
}

int
config_payload_remove(zmp_config *c, const char *name, zmp_err *err)
{
	valset nm;
	int j, rc;

	if (cfg_find_payload(&c->eff, name) < 0)
		return zmp_err_set(err, ZMP_EINPUT, "payload %s: no such payload", name);
	if (cfg_find_payload(&c->base, name) >= 0)
		return zmp_err_set(err, ZMP_EINPUT,
		    "payload %s: it comes from the included file %s and cannot be removed "
		    "here; remove it there", name, c->inc_path ? c->inc_path : "(included)");
	memset(&nm, 0, sizeof nm);
	if (cfg_valset_copy(&nm, &c->mine) != 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "payload %s: out of memory", name);
	j = cfg_find_payload(&nm, name);
	cfg_valset_remove_payload(&nm, j);
	rc = commit_mine(c, &nm, err);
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
	valset nb, eff;
	char **files;
	zmp_vehicle v;
	zmp_test t;
	int i, h, bad = 0, n, rc;

	if (c->inc_real == NULL || base->real == NULL || strcmp(c->inc_real, base->real) != 0)
		return 0;
	memset(&nb, 0, sizeof nb);
	memset(&eff, 0, sizeof eff);
	files = calloc((size_t)base->nfiles + 1, sizeof *files);
	if (files == NULL || cfg_valset_copy(&nb, &base->eff) != 0)
		goto nomem;
	/* The baseline's origins keep their names: files[0] stays ours. */
	for (i = 0; i < CFG_NSEC; i++) {
		const cfg_sectiondef *d = &cfg_sections[i];
		if (d->kind == CFG_SEC_PAYLOAD)
			continue;
		shift_files(cfg_sec_slots(&nb, d), d->nkeys, 1);
		for (h = 0; h < d->nsec; h++)
			cfg_sec_headers(&nb, d)[h].file++;
	}
	for (i = 0; i < nb.npay; i++) {
		shift_files(nb.pay[i].k, NPKEYS, 1);
		nb.pay[i].sec.file++;
	}
	rc = cfg_overlay(&eff, &nb, &c->mine, &bad);
	if (rc == -2)
		goto nomem;
	if (rc != 0) {
		zmp_err_set(err, ZMP_EINPUT, "payload: at most %d payloads", ZMP_MAX_PAYLOADS);
		goto fail;
	}
	if (cfg_check_set(c, &eff, 0, &v, &t, err) != 0)
		goto fail;
	n = 1;
	files[0] = strdup(c->files[0]);
	for (i = 0; i < base->nfiles; i++, n++)
		files[n] = strdup(base->files[i]);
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
	cfg_valset_free(&c->base);
	c->base = nb;
	cfg_valset_free(&c->eff);
	c->eff = eff;
	c->veh = v;
	c->test = t;
	return 1;
nomem:
	zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
fail:
	cfg_valset_free(&nb);
	cfg_valset_free(&eff);
	free(files);
	return -1;
}
