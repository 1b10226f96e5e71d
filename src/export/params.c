/* params.c - the parameters an export was made from: BASELINE.cfg and
 * VARIANT.cfg (every key as used, flat: no include, so the file alone
 * reproduces the curves) and the summaries' parameter table.  The configs
 * are the caller's (export_options.config), read only. */
#include "export/export_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/config/config.h"

/* The value as a .cfg line takes it: the config files' one quoting rule
 * (config_quote_value, doc/config.md §1), so the file reads back to it. */
static void
cfg_value(char *out, size_t len, const char *v)
{
	if (config_quote_value(v, 0, out, len) != 0)
		snprintf(out, len, "\"\"");   /* cannot happen: OUT holds any V quoted */
}

/* "[payload rack]" for payload.rack.mass, "[vehicle]" for mass, "[tyre]"
 * for tyre.friction, "[manoeuvre sis]" for manoeuvre.sis.speed; *NAME the
 * key inside it. */
static void
key_section(const zmp_keyinfo *ki, char *sec, size_t len, const char **name)
{
	if (strcmp(ki->section, "payload") == 0 || strcmp(ki->section, "manoeuvre") == 0) {
		/* "[payload rack]" mass, "[manoeuvre fishhook]" rate */
		const char *p = ki->key + strlen(ki->section) + 1;
		const char *dot = strrchr(p, '.');
		int l = dot ? (int)(dot - p) : (int)strlen(p);
		snprintf(sec, len, "[%s %.*s]", ki->section, l, p);
		*name = dot ? dot + 1 : p;
	} else {
		/* a section whose keys carry its name ("tyre.friction") */
		size_t l = strlen(ki->section);
		snprintf(sec, len, "[%s]", ki->section);
		*name = strncmp(ki->key, ki->section, l) == 0 && ki->key[l] == '.'
		        ? ki->key + l + 1 : ki->key;
	}
}

void
ex_write_params(ex *x, int which)
{
	const zmp_config *c = x->cfg[which];
	const char *file = which ? "variant.cfg" : "baseline.cfg";
	char sec[ZMP_NAME_MAX + 48] = "", s[ZMP_NAME_MAX + 48], v[1200], q[2 * 1200 + 3];
	if (c == NULL)
		return;
	FILE *fp = ex_open(x, file);
	if (fp == NULL)
		return;
	fprintf(fp, "# The %s's parameters as this export used them: every key, no include,\n"
	        "# so this file alone reproduces the curves (zmptui --batch --load %s).\n",
	        which ? "variant" : "baseline", file);
	fprintf(fp, "# From %s%s\n", config_path(c),
	        config_dirty(c) ? "\n# WITH UNSAVED EDITS: that file does not hold these values; "
	        "the keys marked 'unsaved edit' below differ from it" : "");
	for (int i = 0; i < config_nkeys(c); i++) {
		zmp_keyinfo ki;
		const char *name;
		if (config_key_at(c, i, &ki) < 0 || config_get_text(c, ki.key, v, sizeof v) < 0)
			continue;
		key_section(&ki, s, sizeof s, &name);
		if (strcmp(s, sec) != 0) {
			fprintf(fp, "\n%s\n", s);
			snprintf(sec, sizeof sec, "%s", s);
		}
		/* the tyre files (doc/config.md §9) as the paths that were read,
		 * absolute, one per axle, so the copy reads them from the export;
		 * the built-in tyre's keys only where an axle has no file */
		if (strcmp(ki.section, "tyre") == 0) {
			const zmp_vehicle *veh = config_vehicle(c);
			int both = veh->tyre.tir[0].loaded && veh->tyre.tir[1].loaded;
			int ax = strcmp(name, "file_front") == 0 ? 0 : strcmp(name, "file_rear") == 0 ? 1 : -1;
			if (ax < 0 && strncmp(name, "file", 4) == 0)
				continue;
			if (ax >= 0) {
				char *abs;
				if (!veh->tyre.tir[ax].loaded)
					continue;
				abs = realpath(veh->tyre.file[ax], NULL);
				snprintf(v, sizeof v, "%s", abs ? abs : veh->tyre.file[ax]);
				free(abs);
			} else if (both && strcmp(name, "inflation_pressure") != 0) {
				continue;
			}
		}
		cfg_value(q, sizeof q, v);
		/* a manoeuvre key left out means something no number says
		 * (fishhook.dwell: the roll-rate trigger; step.amplitude: [test]
		 * steer_amplitude): its default is shown, not set */
		if (strcmp(ki.section, "manoeuvre") == 0 && !ki.is_set) {
			/* a comment: the value as shown, never read back */
			fprintf(fp, "# %s = %s   (default, not set)\n", name, v);
			continue;
		}
		fprintf(fp, "%s = %s%s\n", name, q, ki.edited ? "   # unsaved edit" : "");
	}
	ex_close(x, fp, file);
}

/* The summaries' table: key, baseline, variant; '*' after an unsaved edit. */
void
ex_params_table(ex *x, FILE *fp, int md)
{
	const zmp_config *b = x->cfg[0], *vc = x->cfg[1];
	if (b == NULL)
		return;
	if (md)
		fprintf(fp, "\n| key | baseline |%s\n|---|---|%s\n", vc ? " variant |" : "",
		        vc ? "---|" : "");
	for (int i = 0; i < config_nkeys(b); i++) {
		zmp_keyinfo ki, kv;
		char a[600], bv[600] = "";
		if (config_key_at(b, i, &ki) < 0 || config_get_text(b, ki.key, a, sizeof a) < 0)
			continue;
		int ve = 0;
		if (vc) {
			if (config_get_text(vc, ki.key, bv, sizeof bv) < 0)
				snprintf(bv, sizeof bv, "-");
			else
				ve = config_key_info(vc, ki.key, &kv) == 0 && kv.edited;
		}
		if (md)
			fprintf(fp, "| %s | %s%s |%s%s%s%s\n", ki.key, a, ki.edited ? " *" : "",
			        vc ? " " : "", vc ? bv : "", vc && ve ? " *" : "", vc ? " |" : "");
		else
			fprintf(fp, "  %-28s %-24s%s %s%s\n", ki.key, a, ki.edited ? "*" : " ",
			        vc ? bv : "", ve ? " *" : "");
	}
	/* the variant's own payloads, which the baseline has not */
	for (int i = 0; vc && i < config_nkeys(vc); i++) {
		zmp_keyinfo kv, kb;
		char bv[600];
		if (config_key_at(vc, i, &kv) < 0 || config_key_info(b, kv.key, &kb) == 0 ||
		    config_get_text(vc, kv.key, bv, sizeof bv) < 0)
			continue;
		if (md)
			fprintf(fp, "| %s | - | %s%s |\n", kv.key, bv, kv.edited ? " *" : "");
		else
			fprintf(fp, "  %-28s %-24s  %s%s\n", kv.key, "-", bv, kv.edited ? " *" : "");
	}
	fprintf(fp, "%s* an unsaved edit: the file named above does not hold this value; "
	        "%s do.\n", md ? "\n" : "\n  ", vc ? "baseline.cfg and variant.cfg" : "baseline.cfg");
}
