/* config_layer.c - the layers of a configuration: slots and layers copied,
 * freed and grown (a layer owns its payload array and its lists, sized by
 * use), merged (cfg_overlay) and compared (cfg_slot_equal,
 * cfg_layer_equal), by loops over the table of sections.
 *
 * Below the rest of the config module: config.c, config_parse.c,
 * config_disk.c, config_keys.c, config_edit.c and config_save.c call these;
 * these call none of theirs (they read the key tables and cfg_sections[],
 * config_keys.c's constant data).  The layer model is described in
 * config_int.h.
 */
#include "core/config/config_int.h"

#include <stdlib.h>
#include <string.h>

/* ---- layers ------------------------------------------------------------- */

/* S into D, its list copied (D's own list freed): 0, or -1 out of memory
 * (D unchanged). */
static int
cfg_slot_copy(slot *d, const slot *s)
{
	double *l = NULL;
	size_t n;

	if (d == s)
		return 0;
	if (s->list != NULL && s->val > 0) {
		n = (size_t)s->val;   /* a list's count: at most ZMP_LIST_MAX */
		l = malloc(n * sizeof *l);
		if (l == NULL)
			return -1;
		memcpy(l, s->list, n * sizeof *l);
	}
	free(d->list);
	*d = *s;
	d->list = l;
	return 0;
}

/* Free what slot S owns (its list); S is left unset. */
static void
cfg_slot_free(slot *s)
{
	free(s->list);
	memset(s, 0, sizeof *s);
}

/* Every slot array of a layer outside its payloads, as (slots, count). */
static void
free_slots(slot *s, int n)
{
	int i;

	for (i = 0; i < n; i++)
		cfg_slot_free(&s[i]);
}

/* Replace the list pointers of N slots D (shallow copies of S) by copies of
 * S's: -1 out of memory, the lists not yet copied left NULL. */
static int
dup_lists(slot *d, const slot *s, int n)
{
	int i, bad = 0;

	for (i = 0; i < n; i++) {
		d[i].list = NULL;
		if (!bad && s[i].list != NULL && cfg_slot_copy(&d[i], &s[i]) != 0)
			bad = 1;
	}
	return bad ? -1 : 0;
}

void
cfg_valset_free(valset *vs)
{
	int i;

	for (i = 0; i < CFG_NSEC; i++)
		if (cfg_sections[i].kind != CFG_SEC_PAYLOAD)
			free_slots(cfg_sec_slots(vs, &cfg_sections[i]), cfg_sections[i].nkeys);
	for (i = 0; i < vs->npay; i++)
		free_slots(vs->pay[i].k, NPKEYS);
	free(vs->pay);
	memset(vs, 0, sizeof *vs);
}

int
cfg_valset_copy(valset *d, const valset *s)
{
	valset t;
	int i, bad = 0;

	if (d == s)
		return 0;
	memcpy(&t, s, sizeof t);
	t.pay = NULL;
	t.npay = t.paycap = 0;
	for (i = 0; i < CFG_NSEC; i++) {
		const cfg_sectiondef *sd = &cfg_sections[i];
		if (sd->kind != CFG_SEC_PAYLOAD)
			bad |= dup_lists(cfg_sec_slots(&t, sd), cfg_sec_cslots(s, sd), sd->nkeys);
	}
	if (!bad && s->npay > 0) {
		t.pay = malloc((size_t)s->npay * sizeof *t.pay);
		bad |= t.pay == NULL;
		for (i = 0; t.pay != NULL && i < s->npay; i++, t.npay++) {
			t.pay[i] = s->pay[i];
			bad |= dup_lists(t.pay[i].k, s->pay[i].k, NPKEYS);
		}
		t.paycap = s->npay;
	}
	if (bad) {
		cfg_valset_free(&t);
		return -1;
	}
	cfg_valset_free(d);
	*d = t;
	return 0;
}

int
cfg_valset_add_payload(valset *vs, const char *name)
{
	payload_l *p;

	if (vs->npay >= ZMP_MAX_PAYLOADS || strlen(name) >= ZMP_NAME_MAX)
		return -1;
	if (vs->npay == vs->paycap) {
		int cap = vs->paycap ? 2 * vs->paycap : 4;
		if (cap > ZMP_MAX_PAYLOADS)
			cap = ZMP_MAX_PAYLOADS;
		p = realloc(vs->pay, (size_t)cap * sizeof *p);
		if (p == NULL)
			return -1;
		vs->pay = p;
		vs->paycap = cap;
	}
	p = &vs->pay[vs->npay];
	memset(p, 0, sizeof *p);
	strcpy(p->name, name);
	return vs->npay++;
}

void
cfg_valset_remove_payload(valset *vs, int j)
{
	if (j < 0 || j >= vs->npay)
		return;
	free_slots(vs->pay[j].k, NPKEYS);
	memmove(&vs->pay[j], &vs->pay[j + 1], (size_t)(vs->npay - j - 1) * sizeof vs->pay[0]);
	vs->npay--;
}

/* The heap bytes N slots hold (their lists). */
static size_t
slots_bytes(const slot *s, int n)
{
	size_t b = 0;
	int i;

	for (i = 0; i < n; i++)
		if (s[i].list != NULL)
			b += (size_t)s[i].val * sizeof s[i].list[0];
	return b;
}

size_t
cfg_valset_bytes(const valset *vs)
{
	size_t b = (size_t)vs->paycap * sizeof vs->pay[0];
	int i;

	for (i = 0; i < CFG_NSEC; i++)
		if (cfg_sections[i].kind != CFG_SEC_PAYLOAD)
			b += slots_bytes(cfg_sec_cslots(vs, &cfg_sections[i]), cfg_sections[i].nkeys);
	for (i = 0; i < vs->npay; i++)
		b += slots_bytes(vs->pay[i].k, NPKEYS);
	return b;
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

/* The slots of TOP that are set, over DST's: -1 out of memory. */
static int
overlay_slots(slot *dst, const slot *src, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if (src[i].set && cfg_slot_copy(&dst[i], &src[i]) != 0)
			return -1;
	return 0;
}

/* OUT = BASE with TOP's keys over it.  -1 with *bad set to TOP's payload
 * index when the merge would exceed the payload limit; -2 out of memory. */
int
cfg_overlay(valset *out, const valset *base, const valset *top, int *bad)
{
	int i, j, h, k;

	if (out != base && cfg_valset_copy(out, base) != 0)
		return -2;
	for (i = 0; i < CFG_NSEC; i++) {
		const cfg_sectiondef *d = &cfg_sections[i];
		const section *th;
		if (d->kind == CFG_SEC_PAYLOAD)
			continue;
		if (overlay_slots(cfg_sec_slots(out, d), cfg_sec_cslots(top, d), d->nkeys) != 0)
			return -2;
		for (k = 0; d->has_text && k < d->nkeys; k++)
			if (d->keys[k].type == KT_TEXT && cfg_sec_cslots(top, d)[k].set)
				strcpy(cfg_key_text(out, d, k), cfg_key_text((valset *)top, d, k));
		th = (const section *)(const void *)((const char *)top + d->sec);
		for (h = 0; h < d->nsec; h++)
			if (th[h].present)
				cfg_sec_headers(out, d)[h] = th[h];
	}
	for (i = 0; i < top->npay; i++) {
		j = cfg_find_payload(out, top->pay[i].name);
		if (j < 0) {
			if (out->npay >= ZMP_MAX_PAYLOADS) {
				if (bad)
					*bad = i;
				return -1;
			}
			if ((j = cfg_valset_add_payload(out, top->pay[i].name)) < 0)
				return -2;
		}
		if (top->pay[i].sec.present)
			out->pay[j].sec = top->pay[i].sec;
		if (overlay_slots(out->pay[j].k, top->pay[i].k, NPKEYS) != 0)
			return -2;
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
	/* a list's numbers: val is their count, and only a list has them (any
	 * other slot's val may be any number, so it is never made an index) */
	if ((a->list == NULL) != (b->list == NULL))
		return 0;
	for (j = 0; a->list != NULL && j < ZMP_LIST_MAX && j < a->val; j++)
		if (a->list[j] != b->list[j])
			return 0;
	return 1;
}

int
cfg_layer_equal(const valset *a, const valset *b)
{
	int i, j, k;

	for (i = 0; i < CFG_NSEC; i++) {
		const cfg_sectiondef *d = &cfg_sections[i];
		const slot *sa, *sb;
		if (d->kind == CFG_SEC_PAYLOAD)
			continue;
		sa = cfg_sec_cslots(a, d);
		sb = cfg_sec_cslots(b, d);
		for (k = 0; k < d->nkeys; k++)
			if (!cfg_slot_equal(&sa[k], &sb[k]))
				return 0;
		/* a text key's slot holds no value: compare the text */
		for (k = 0; d->has_text && k < d->nkeys; k++)
			if (d->keys[k].type == KT_TEXT && sa[k].set
			    && strcmp(cfg_key_text((valset *)a, d, k), cfg_key_text((valset *)b, d, k)) != 0)
				return 0;
	}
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
