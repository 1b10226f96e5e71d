/* fuzz_config.c - libFuzzer harness for the config layer (parse, include,
 * validate, edit, save, reload) and the sweep set-up behind it.
 *
 * Input: a .cfg text, optionally followed by a line "%%%" and edit lines:
 *     KEY=VALUE         config_set (and, all together, config_set_many)
 *     +NAME ASSIGNS     config_payload_add(NAME, ASSIGNS)
 *     -NAME             config_payload_remove(NAME)
 * Relative includes are looked up in tests/data/bad (so the bad-config
 * catalogue's "include = inc/vehicle.cfg" seeds work).
 *
 * Besides "no crash, no leak, no UB" (ASan/UBSan), the harness checks the
 * config layer's promises and abort()s when one is broken:
 *  - a failed load or edit leaves a message (and a failed edit changes nothing);
 *  - a loaded config passes config_validate and every value is finite;
 *  - sweep_new either refuses with a message or gives a finite preview;
 *  - config_save + config_load gives back exactly the session's values.
 *
 * Built by "make fuzz" (clang -fsanitize=fuzzer,address,undefined); the same
 * file is linked into tests/test_fuzz_regress (gcc, make check), which feeds
 * it every file in tests/fuzz/regress and the seed corpus.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/config/config.h"
#include "core/config/config_int.h"   /* the key tables' sizes: MAXKEYS */
#include "core/analysis/sweep.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* config_nkeys() at its most: every section's keys and every payload's
 * (from the key tables, so a new key cannot outgrow it) */
#define MAXKEYS (NVKEYS + NYKEYS + NTKEYS + NLKEYS + NMKEYS + NPKEYS * ZMP_MAX_PAYLOADS)

typedef struct snap {
	int n;
	double v[MAXKEYS];
	char name[ZMP_NAME_MAX];
} snap;

static void
die(const char *what, const char *detail)
{
	fprintf(stderr, "fuzz_config: BROKEN PROMISE: %s%s%s\n", what,
	        detail ? ": " : "", detail ? detail : "");
	abort();
}

static int
same_double(double a, double b)
{
	return a == b || (isnan(a) && isnan(b));
}

static void
take(const zmp_config *c, snap *s)
{
	zmp_keyinfo ki;
	int i;

	memset(s, 0, sizeof *s);
	s->n = config_nkeys(c);
	if (s->n < 0 || s->n > MAXKEYS)
		die("config_nkeys out of range", NULL);
	for (i = 0; i < s->n; i++) {
		if (config_key_at(c, i, &ki) != 0)
			die("config_key_at failed", NULL);
		if (ki.is_list) {
			/* no one number: the list's count and numbers, folded
			 * so that a change of any shows (compared like the rest) */
			const zmp_numlist *l = &config_test(c)->amplitudes;
			s->v[i] = l->n;
			for (int k = 0; k < l->n; k++)
				s->v[i] += (k + 1) * l->v[k];
		} else if (!ki.is_text || ki.is_integer) {
			if (config_get(c, ki.key, &s->v[i]) != 0)
				die("config_get failed", ki.key);
		}
		{
			char buf[ZMP_NAME_MAX + 64];
			if (config_get_text(c, ki.key, buf, sizeof buf) != 0)
				die("config_get_text failed", ki.key);
		}
	}
	snprintf(s->name, sizeof s->name, "%s", config_vehicle(c)->name);
}

static int
snap_equal(const snap *a, const snap *b)
{
	int i;

	if (a->n != b->n || strcmp(a->name, b->name) != 0)
		return 0;
	for (i = 0; i < a->n; i++)
		if (!same_double(a->v[i], b->v[i]))
			return 0;
	return 1;
}

/* A loaded or edited config: valid, finite, and its sweep set-up sane. */
static void
check_config(const zmp_config *c)
{
	const zmp_vehicle *v = config_vehicle(c);
	const zmp_test *t = config_test(c);
	zmp_err err;
	snap s;
	int i;

	zmp_err_clear(&err);
	if (config_validate(v, t, &err) != 0)
		die("a loaded config fails config_validate", err.msg);
	take(c, &s);
	for (i = 0; i < s.n; i++)
		if (!isfinite(s.v[i]))
			die("a value is not finite", NULL);
	/* The preview of a big grid costs real time: keep executions fast. */
	if (t->points <= 200) {
		zmp_sweep *sw = sweep_new(v, t, "fuzz", &err);
		if (sw == NULL) {
			if (err.msg[0] == '\0')
				die("sweep_new failed without a message", NULL);
		} else {
			zmp_vehicle_result r;
			memset(&r, 0, sizeof r);
			if (sweep_snapshot(sw, &r) == 0) {
				for (i = 0; i < r.npoints; i++) {
					const zmp_point *p = &r.points[i];
					if (!isfinite(p->freq_hz) || !isfinite(p->lin_re)
					    || !isfinite(p->lin_im))
						die("non-finite analytic preview", NULL);
				}
				results_vehicle_free(&r);
			}
			sweep_free(sw);
		}
	}
}

static char *
dupn(const char *s, size_t n)
{
	char *d = malloc(n + 1);

	if (d == NULL)
		abort();
	memcpy(d, s, n);
	d[n] = '\0';
	return d;
}

static void
do_edits(zmp_config *c, const char *text, size_t len)
{
	const char *keys[16], *vals[16];
	char *owned[16];
	int nset = 0, i;
	size_t pos = 0;
	zmp_err err;
	snap before, after;

	while (pos < len && nset < 16) {
		const char *nl = memchr(text + pos, '\n', len - pos);
		size_t n = nl ? (size_t)(nl - (text + pos)) : len - pos;
		char *line = dupn(text + pos, n);
		int rc;

		pos += n + (nl != NULL);
		take(c, &before);
		zmp_err_clear(&err);
		if (line[0] == '+') {
			char *sp = strchr(line + 1, ' ');
			if (sp != NULL)
				*sp++ = '\0';
			rc = config_payload_add(c, line + 1, sp ? sp : "", &err);
		} else if (line[0] == '-') {
			rc = config_payload_remove(c, line + 1, &err);
		} else {
			char *eq = strchr(line, '=');
			if (eq == NULL) {
				free(line);
				continue;
			}
			*eq = '\0';
			rc = config_set(c, line, eq + 1, &err);
			if (rc != 0) {
				/* keep it for the all-at-once attempt */
				keys[nset] = line;
				vals[nset] = eq + 1;
				owned[nset++] = line;
				line = NULL;
			}
		}
		if (rc != 0) {
			if (err.msg[0] == '\0')
				die("a failed edit left no message", NULL);
			take(c, &after);
			if (!snap_equal(&before, &after))
				die("a failed edit changed the config", err.msg);
		} else {
			check_config(c);
		}
		free(line);
	}
	if (nset > 0) {
		take(c, &before);
		zmp_err_clear(&err);
		if (config_set_many(c, keys, vals, nset, &err) != 0) {
			if (err.msg[0] == '\0')
				die("a failed config_set_many left no message", NULL);
			take(c, &after);
			if (!snap_equal(&before, &after))
				die("a failed config_set_many changed the config", err.msg);
		} else {
			check_config(c);
		}
	}
	for (i = 0; i < nset; i++)
		free(owned[i]);
}

static void
save_and_reload(zmp_config *c)
{
	static char path[4096];
	zmp_err err;
	zmp_config *back;
	snap a, b;

	if (path[0] == '\0') {
		const char *tmp = getenv("TMPDIR");
		snprintf(path, sizeof path, "%s/zmp-fuzz-%ld.cfg",
		         tmp && tmp[0] ? tmp : "/tmp", (long)getpid());
	}
	zmp_err_clear(&err);
	if (config_save(c, path, &err) != 0) {
		/* Only the disk may refuse: "internal error" is a broken promise. */
		if (strstr(err.msg, "internal error") != NULL)
			die("config_save", err.msg);
		return;
	}
	back = config_load(path, &err);
	if (back == NULL)
		die("a saved config does not load", err.msg);
	take(c, &a);
	take(back, &b);
	/* The vehicle name defaults to the file name: compare only if set. */
	{
		zmp_keyinfo ki;
		if (config_key_info(c, "name", &ki) == 0 && !ki.is_set) {
			a.name[0] = '\0';
			b.name[0] = '\0';
		}
	}
	if (!snap_equal(&a, &b))
		die("a saved config loads with other values", path);
	config_free(back);
	unlink(path);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *text = (const char *)data;
	const char *sep = NULL;
	size_t cfglen = size, i;
	zmp_config *c, *d;
	zmp_err err;

	zmp_core_init();
	for (i = 0; i + 5 <= size; i++)
		if (memcmp(text + i, "\n%%%\n", 5) == 0) {
			sep = text + i + 5;
			cfglen = i + 1;
			break;
		}
	zmp_err_clear(&err);
	c = config_load_string(text, cfglen, "fuzz.cfg", ZMP_SRCDIR "/tests/data/bad", &err);
	if (c == NULL) {
		if (err.msg[0] == '\0' || (err.cls != ZMP_EINPUT && err.cls != ZMP_ESYSTEM))
			die("a refused config has no message or a wrong class", err.msg);
		return 0;
	}
	check_config(c);
	d = config_dup(c);
	if (d == NULL)
		die("config_dup failed", NULL);
	if (sep != NULL)
		do_edits(c, sep, size - (size_t)(sep - text));
	save_and_reload(c);
	config_free(c);
	config_free(d);
	return 0;
}
