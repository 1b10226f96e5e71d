/* recovery.c - the session's recovery files: where they live, writing them
 * (on SIGHUP/SIGTERM/SIGINT and fatal errors) and applying one, whole or
 * only the lost session's own edits (see session.h).  Split from session.c
 * along that seam; every edit still goes through ses_mutate() there. */
#include "tui/session.h"
#include "tui/session_int.h"

#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- recovery --------------------------------------------------------- */

static int
mkdir_p(char *path)
{
	for (char *p = path + 1; *p; p++)
		if (*p == '/') {
			*p = '\0';
			int rc = mkdir(path, 0700);
			*p = '/';
			if (rc < 0 && errno != EEXIST)
				return -1;
		}
	if (mkdir(path, 0700) < 0 && errno != EEXIST)
		return -1;
	return 0;
}

int
session_state_dir(char *buf, size_t len)
{
	const char *x = getenv("XDG_STATE_HOME"), *home = getenv("HOME");
	int n;
	/* XDG: a relative XDG_STATE_HOME is invalid and must be ignored */
	if (x && x[0] == '/')
		n = snprintf(buf, len, "%s/zmptui", x);
	else if (home && *home)
		n = snprintf(buf, len, "%s/.local/state/zmptui", home);
	else
		return -1;
	if (n < 0 || (size_t)n >= len)
		return -1;
	return mkdir_p(buf);
}

int
session_recovery_path(const char *path, char *buf, size_t len)
{
	char real[PATH_MAX], dir[PATH_MAX];
	const char *p = realpath(path, real) ? real : path;
	/* FNV-1a: a stable name per file, no crypto needed */
	uint64_t h = 1469598103934665603ull;
	for (; *p; p++) {
		h ^= (unsigned char)*p;
		h *= 1099511628211ull;
	}
	if (session_state_dir(dir, sizeof dir) < 0)
		return -1;
	int n = snprintf(buf, len, "%s/recover-%016llx.cfg", dir, (unsigned long long)h);
	return n < 0 || (size_t)n >= len ? -1 : 0;
}

/* Beside the recovery file, REC.keys: the keys edited in the session, one
 * a line, so a later start can restore only those (and keep what a
 * colleague saved to the file meanwhile).  Best effort: without it the
 * whole recovery file is still there. */
static void
write_edited_keys(const zmp_config *c, const char *rec)
{
	char path[PATH_MAX + 80];
	snprintf(path, sizeof path, "%s.keys", rec);
	FILE *fp = fopen(path, "w");
	if (fp == NULL)
		return;
	for (int i = 0; i < config_nkeys(c); i++) {
		zmp_keyinfo ki;
		if (config_key_at(c, i, &ki) == 0 && ki.edited)
			fprintf(fp, "%s\n", ki.key);
	}
	if (fclose(fp) != 0)
		unlink(path);
}

int
session_write_recovery(session *s)
{
	int n = 0, bad = 0;
	for (int i = 0; i < 2; i++) {
		zmp_config *c = s->c[i].cfg;
		char rec[PATH_MAX + 64];
		if (c == NULL || !config_dirty(c))
			continue;
		if (session_recovery_path(config_path(c), rec, sizeof rec) < 0 ||
		    config_save(c, rec, NULL) < 0)
			bad = 1;
		else {
			write_edited_keys(c, rec);
			n++;
		}
	}
	return bad ? -1 : n;
}

void
session_recovery_remove(const char *rec)
{
	char path[PATH_MAX + 80];
	unlink(rec);
	snprintf(path, sizeof path, "%s.keys", rec);
	unlink(path);
}

static int
has_payload(const zmp_config *c, const char *name)
{
	const zmp_vehicle *v = config_vehicle(c);
	for (int i = 0; i < v->npayloads; i++)
		if (strcmp(v->payloads[i].name, name) == 0)
			return 1;
	return 0;
}

/* Does the recovery file give KI's value itself?  A value it takes from its
 * include (or a default) is what that file says on disk, not an edit: the
 * config being recovered has it from the same place - or, for a variant
 * that includes the baseline, from the baseline's current, possibly
 * recovered, values (config_rebase) - and setting it here would turn an
 * inherited key into the variant's own edit of the old value.  An edit of
 * an inherited key is written into the file's own layer (config_save), so
 * it is still applied. */
static int
own_value(const zmp_keyinfo *ki)
{
	return ki->is_set && !ki->from_include;
}

/* Bring cfg to the recovered values key by key through the public editing
 * API, so the result is the user's own file with the edits pending (saved
 * to its own path, dirty), not the recovery file. */
/* What to recover: the recovery file's config, and (ONLY: NULL for all)
 * the keys edited in the lost session, NUL-separated, "" at the end. */
struct recover_ctx {
	zmp_config *r;
	const char *only;
};

static int
in_list(const char *list, const char *key)
{
	for (const char *p = list; p && *p; p += strlen(p) + 1)
		if (strcmp(p, key) == 0)
			return 1;
	return 0;
}

/* The payloads of R that C lacks, added to C (with ONLY, those with a key
 * in the list: added in the lost session). */
static int
add_payloads(zmp_config *c, const zmp_config *r, const char *only, zmp_err *err)
{
	const zmp_vehicle *rv = config_vehicle(r);
	static const char *const pk[] = { "mass", "x", "height", "roll_inertia",
	                                  "pitch_inertia", "yaw_inertia" };
	for (int i = 0; i < rv->npayloads; i++) {
		const char *name = rv->payloads[i].name;
		if (has_payload(c, name))
			continue;
		if (only) {
			char k0[ZMP_NAME_MAX + 32];
			snprintf(k0, sizeof k0, "payload.%s.mass", name);
			if (!in_list(only, k0))
				continue;
		}
		char assign[1024] = "", t[128], key[ZMP_NAME_MAX + 32];
		for (size_t k = 0; k < sizeof pk / sizeof pk[0]; k++) {
			snprintf(key, sizeof key, "payload.%s.%s", name, pk[k]);
			if (config_get_text(r, key, t, sizeof t) < 0)
				continue;
			size_t n = strlen(assign);
			snprintf(assign + n, sizeof assign - n, "%s%s=", n ? " " : "", pk[k]);
			n = strlen(assign);
			for (const char *q = t; *q && n + 1 < sizeof assign; q++)
				if (*q != ' ')   /* assignments are split at blanks */
					assign[n++] = *q;
			assign[n] = '\0';
		}
		if (config_payload_add(c, name, assign, err) < 0)
			return -1;
	}
	return 0;
}

/* Set C's keys to R's values: with ONLY, the keys it lists (the lost
 * session's edits); else every value R sets itself (own_value()).  Keys
 * one at a time; an intermediate state may be invalid (mass lowered below
 * the old sprung mass), so retry until no progress.  WHAT names the values
 * in the message when some cannot be applied. */
static int
apply_values(zmp_config *c, const zmp_config *r, const char *only, const char *what,
             zmp_err *err)
{
	int nk = config_nkeys(r);

	for (int pass = 0; pass < 4; pass++) {
		int left = 0, progress = 0;
		for (int i = 0; i < nk; i++) {
			zmp_keyinfo ki;
			char a[512], b[512];
			if (config_key_at(r, i, &ki) < 0 ||
			    !(only ? in_list(only, ki.key) : own_value(&ki)) ||
			    config_get_text(r, ki.key, a, sizeof a) < 0)
				continue;
			if (config_get_text(c, ki.key, b, sizeof b) == 0 && strcmp(a, b) == 0)
				continue;
			if (config_set(c, ki.key, a, pass == 3 ? err : NULL) == 0)
				progress = 1;
			else
				left++;
		}
		if (left == 0)
			return 0;
		if (!progress && pass == 3)
			return -1;
	}
	return zmp_err_set(err, ZMP_EINPUT, "recovery: could not apply every %s", what);
}

static int
do_recover(session *s, int which, void *ctx, zmp_err *err)
{
	struct recover_ctx *rc = ctx;
	zmp_config *c = s->c[which].cfg, *r = rc->r;
	if (c == NULL)
		return ses_no_variant(err);
	/* Only the lost session's edits: each edited key set to its recovered
	 * value, a payload added there added; nothing else touched, so what
	 * the file on disk says now (a colleague's save) stays. */
	if (rc->only)
		return add_payloads(c, r, rc->only, err) < 0 ? -1
		       : apply_values(c, r, rc->only, "edit", err);

	for (int i = 0; i < config_vehicle(c)->npayloads; i++) {
		const char *name = config_vehicle(c)->payloads[i].name;
		if (!has_payload(r, name)) {
			if (config_payload_remove(c, name, err) < 0)
				return -1;
			i--;
		}
	}
	if (add_payloads(c, r, NULL, err) < 0)
		return -1;
	return apply_values(c, r, NULL, "value", err);
}

int
session_recover(session *s, int which, const char *rec, zmp_err *err)
{
	struct recover_ctx ctx = { config_load(rec, err), NULL };
	if (ctx.r == NULL)
		return -1;
	int rc = ses_mutate(s, which, do_recover, &ctx, "recovered edits", 0, err);
	config_free(ctx.r);
	return rc;
}

int
session_recover_mine(session *s, int which, const char *rec, zmp_err *err)
{
	char path[PATH_MAX + 80], line[ZMP_NAME_MAX + 64], *list = NULL;
	size_t n = 0;
	snprintf(path, sizeof path, "%s.keys", rec);
	FILE *fp = fopen(path, "r");
	if (fp == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s (without it only the whole "
		                   "recovery can be restored)", path, strerror(errno));
	while (fgets(line, sizeof line, fp) != NULL) {
		size_t l = strcspn(line, "\r\n");
		char *p = realloc(list, n + l + 2);
		if (p == NULL) {
			free(list);
			fclose(fp);
			return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		}
		list = p;
		memcpy(list + n, line, l);
		list[n + l] = '\0';
		n += l + 1;
	}
	fclose(fp);
	char *p = realloc(list, n + 1);
	if (p == NULL) {
		free(list);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	list = p;
	list[n] = '\0';
	struct recover_ctx ctx = { config_load(rec, err), list };
	int rc = -1;
	if (ctx.r != NULL) {
		rc = ses_mutate(s, which, do_recover, &ctx, "recovered edits (mine only)", 0, err);
		config_free(ctx.r);
	}
	free(list);
	return rc;
}
