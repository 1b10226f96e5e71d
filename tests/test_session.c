/* test_session.c - the designer's session without a terminal: all-or-
 * nothing edits, undo/redo against saves, a variant that includes the
 * baseline, the recovery file and the question before ':load' drops edits
 * (doc/designer.md §4).  The expectations are the example files' values as
 * written in share/zmptui/examples (cg_height = 0.747 m, the rack's
 * mass = 784 kg) and the edits made here, not the program's output. */
#include "tui/cmdparse.h"
#include "tui/session.h"
#include "check.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif
#define EXAMPLES ZMP_SRCDIR "/share/zmptui/examples/"

static char dir[256], base_path[300], var_path[300];

static int
copy_file(const char *from, const char *to)
{
	FILE *in = fopen(from, "rb"), *out = fopen(to, "wb");
	char buf[4096];
	size_t n;
	int rc = in && out ? 0 : -1;
	while (rc == 0 && (n = fread(buf, 1, sizeof buf, in)) > 0)
		if (fwrite(buf, 1, n, out) != n)
			rc = -1;
	if (in)
		fclose(in);
	if (out && fclose(out) != 0)
		rc = -1;
	return rc;
}

/* Fresh copies of both examples (the variant includes the baseline by its
 * relative name, so they share a folder) and a private recovery folder. */
static void
setup(void)
{
	const char *tmp = getenv("TMPDIR");
	snprintf(dir, sizeof dir, "%s/zmp-session-XXXXXX", tmp && *tmp ? tmp : "/tmp");
	if (mkdtemp(dir) == NULL) {
		perror("mkdtemp");
		exit(99);
	}
	snprintf(base_path, sizeof base_path, "%s/gmc2500-unladen.cfg", dir);
	snprintf(var_path, sizeof var_path, "%s/gmc2500-loaded.cfg", dir);
	if (copy_file(EXAMPLES "gmc2500-unladen.cfg", base_path) < 0 ||
	    copy_file(EXAMPLES "gmc2500-loaded.cfg", var_path) < 0) {
		perror("copy examples");
		exit(99);
	}
	char state[300];
	snprintf(state, sizeof state, "%s/state", dir);
	setenv("XDG_STATE_HOME", state, 1);
}

static void
teardown(void)
{
	char cmd[600];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", dir);
}

static const char *
text(const session *s, int which, const char *key)
{
	static char buf[4][256];
	static int k;
	char *b = buf[k++ % 4];
	if (s->c[which].cfg == NULL || config_get_text(s->c[which].cfg, key, b, 256) < 0)
		snprintf(b, 256, "(no %s)", key);
	return b;
}

static int
edited(const session *s, int which, const char *key)
{
	zmp_keyinfo ki;
	return config_key_info(s->c[which].cfg, key, &ki) == 0 ? ki.edited : -1;
}

/* Every key's text, one line each: the whole visible state of a config. */
static char *
dump(const zmp_config *c)
{
	size_t cap = 1 << 16, n = 0;
	char *out = calloc(1, cap);
	for (int i = 0; out && i < config_nkeys(c); i++) {
		zmp_keyinfo ki;
		char v[256];
		if (config_key_at(c, i, &ki) == 0 && config_get_text(c, ki.key, v, sizeof v) == 0)
			n += (size_t)snprintf(out + n, cap - n, "%s=%s%s\n", ki.key, v,
			                      ki.edited ? " *" : "");
	}
	return out;
}

static int
count_edited(const zmp_config *c)
{
	int n = 0;
	for (int i = 0; i < config_nkeys(c); i++) {
		zmp_keyinfo ki;
		if (config_key_at(c, i, &ki) == 0 && ki.edited)
			n++;
	}
	return n;
}

static void
open_both(session *s)
{
	zmp_err e;
	CHECK(session_init(s, 1, &e) == 0);
	CHECK(session_open(s, base_path, var_path, &e) == 0);
}

/* A refused edit leaves everything as it was: values, dirty state, undo. */
static void
test_refused_edit(void)
{
	session s;
	zmp_err e;
	open_both(&s);
	char *before[2] = { dump(s.c[0].cfg), dump(s.c[1].cfg) };

	/* the engine refuses it: sprung mass above the total mass */
	CHECK(session_set(&s, SES_BASE, "sprung_mass", "99999 kg", &e) < 0);
	CHECK_STR_CONTAINS(e.msg, "sprung_mass");
	/* unknown key */
	CHECK(session_set(&s, SES_VAR, "no_such_key", "1", &e) < 0);
	CHECK_STR_CONTAINS(e.msg, "no_such_key");
	/* a payload without its required height */
	CHECK(session_payload_add(&s, SES_BASE, "box", "mass=10kg x=0m", &e) < 0);
	for (int i = 0; i < 2; i++) {
		char *now = dump(s.c[i].cfg);
		CHECK(before[i] && now && strcmp(before[i], now) == 0);
		free(now);
		free(before[i]);
	}
	CHECK(!session_dirty(&s));
	CHECK(s.nundo == 0);
	CHECK(strcmp(text(&s, SES_BASE, "cg_height"), "0.747 m") == 0);
	CHECK(session_undo(&s, NULL, 0) == -1);
	session_fini(&s);
}

/* After a save the state is clean; undoing the saved edit is unsaved work
 * again (the file holds the edit, the session does not). */
static void
test_undo_past_save(void)
{
	session s;
	zmp_err e;
	char what[128];
	CHECK(session_init(&s, 1, &e) == 0);
	CHECK(session_open(&s, base_path, NULL, &e) == 0);
	CHECK(session_set(&s, SES_BASE, "cg_height", "0.85 m", &e) == 0);
	CHECK(session_dirty(&s));
	CHECK(session_save(&s, SES_BASE, NULL, 0, &e) == 0);
	CHECK(!session_dirty(&s));
	CHECK(session_undo(&s, what, sizeof what) == 0);
	CHECK(strcmp(what, "cg_height") == 0);
	CHECK(strcmp(text(&s, SES_BASE, "cg_height"), "0.747 m") == 0);
	CHECK(session_dirty(&s));
	CHECK(session_load_drops(&s, SES_BASE));
	/* saving it again writes the old value back, over our own save (no
	 * "changed on disk" refusal: the session knows it wrote the file) */
	CHECK(session_save(&s, SES_BASE, NULL, 0, &e) == 0);
	CHECK(!session_dirty(&s));
	zmp_config *disk = config_load(base_path, &e);
	char v[64] = "";
	CHECK(disk && config_get_text(disk, "cg_height", v, sizeof v) == 0 &&
	      strcmp(v, "0.747 m") == 0);
	config_free(disk);
	session_fini(&s);
}

/* An including variant shows the baseline's new value as inherited. */
static void
test_variant_follows(void)
{
	session s;
	zmp_err e;
	zmp_keyinfo ki;
	open_both(&s);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.747 m") == 0);
	CHECK(session_set(&s, SES_BASE, "cg_height", "0.85 m", &e) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.85 m") == 0);
	CHECK(config_key_info(s.c[SES_VAR].cfg, "cg_height", &ki) == 0);
	CHECK(ki.from_include && !ki.edited);
	CHECK(!config_dirty(s.c[SES_VAR].cfg));
	CHECK(!session_load_drops(&s, SES_VAR));
	CHECK(session_load_drops(&s, SES_BASE));
	/* its own key stays its own */
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "784 kg") == 0);
	/* undo takes the variant back with the baseline */
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.747 m") == 0);
	session_fini(&s);
}

/* The recovery file brings back exactly what was there: the baseline's
 * edit, the variant's own edit, and the variant's inheritance. */
static void
test_recovery(void)
{
	session s;
	zmp_err e;
	char rec[2][PATH_MAX + 64];
	open_both(&s);
	CHECK(session_set(&s, SES_BASE, "cg_height", "0.85 m", &e) == 0);
	CHECK(session_set(&s, SES_VAR, "payload.rack.mass", "800 kg", &e) == 0);
	CHECK(session_write_recovery(&s) == 2);
	session_fini(&s);
	CHECK(session_recovery_path(base_path, rec[0], sizeof rec[0]) == 0);
	CHECK(session_recovery_path(var_path, rec[1], sizeof rec[1]) == 0);
	CHECK(strcmp(rec[0], rec[1]) != 0);
	CHECK(access(rec[0], R_OK) == 0 && access(rec[1], R_OK) == 0);

	/* the next start: the files as they are on disk, then the recovery */
	open_both(&s);
	CHECK(!session_dirty(&s));
	CHECK(session_recover(&s, SES_BASE, rec[0], &e) == 0);
	CHECK(session_recover(&s, SES_VAR, rec[1], &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "cg_height"), "0.85 m") == 0);
	CHECK(edited(&s, SES_BASE, "cg_height") == 1);
	CHECK(count_edited(s.c[SES_BASE].cfg) == 1);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.85 m") == 0);
	CHECK(edited(&s, SES_VAR, "cg_height") == 0);   /* inherited, not "*0.747 m" */
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "800 kg") == 0);
	CHECK(edited(&s, SES_VAR, "payload.rack.mass") == 1);
	CHECK(count_edited(s.c[SES_VAR].cfg) == 1);
	/* and the variant still follows the baseline afterwards */
	CHECK(session_set(&s, SES_BASE, "cg_height", "0.9 m", &e) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.9 m") == 0);
	/* the recovered state is not saved: the files are as they were */
	CHECK(session_dirty(&s));
	session_fini(&s);

	/* recovering only the variant: it inherits the baseline's disk value */
	open_both(&s);
	CHECK(session_recover(&s, SES_VAR, rec[1], &e) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.747 m") == 0);
	CHECK(edited(&s, SES_VAR, "cg_height") == 0);
	CHECK(count_edited(s.c[SES_VAR].cfg) == 1);
	CHECK(!config_dirty(s.c[SES_BASE].cfg));
	/* one undo takes the whole recovery back */
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "784 kg") == 0);
	CHECK(!session_dirty(&s));
	session_fini(&s);

	/* Only my edits: a colleague saved the baseline meanwhile (mass 2600
	 * kg in the file); the whole recovery would put the old mass back, the
	 * edits-only one keeps it and sets cg_height, the one key edited. */
	char keys[PATH_MAX + 80], line[128];
	snprintf(keys, sizeof keys, "%s.keys", rec[0]);
	FILE *kf = fopen(keys, "r");
	CHECK(kf != NULL && fgets(line, sizeof line, kf) && strcmp(line, "cg_height\n") == 0);
	CHECK(kf == NULL || fgets(line, sizeof line, kf) == NULL);   /* that one only */
	if (kf)
		fclose(kf);
	zmp_config *other = config_load(base_path, &e);   /* the colleague's editor */
	CHECK(other != NULL && config_set(other, "mass", "2600 kg", &e) == 0 &&
	      config_save(other, NULL, &e) == 0);
	config_free(other);
	open_both(&s);
	CHECK(session_recover_mine(&s, SES_BASE, rec[0], &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "cg_height"), "0.85 m") == 0);
	CHECK(strcmp(text(&s, SES_BASE, "mass"), "2600 kg") == 0);   /* the colleague's */
	CHECK(count_edited(s.c[SES_BASE].cfg) == 1);
	CHECK(session_recover_mine(&s, SES_VAR, rec[1], &e) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "800 kg") == 0);
	session_fini(&s);
	open_both(&s);
	CHECK(session_recover(&s, SES_BASE, rec[0], &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "mass"), "2553 kg") == 0);   /* all: the old mass */
	session_fini(&s);
	session_recovery_remove(rec[0]);
	session_recovery_remove(rec[1]);
	CHECK(access(rec[0], F_OK) != 0 && access(keys, F_OK) != 0);
	open_both(&s);
	CHECK(session_recover_mine(&s, SES_BASE, rec[0], &e) < 0);   /* no list: said */
	CHECK_STR_CONTAINS(e.msg, ".keys");
	session_fini(&s);
	other = config_load(base_path, &e);   /* the file back as it was */
	CHECK(other != NULL && config_set(other, "mass", "2553 kg", &e) == 0 &&
	      config_save(other, NULL, &e) == 0);
	config_free(other);
}

/* ':load' / ':variant' over unsaved edits: the session says so. */
static void
test_load_drops(void)
{
	session s;
	zmp_err e;
	open_both(&s);
	CHECK(!session_load_drops(&s, SES_BASE) && !session_load_drops(&s, SES_VAR));
	CHECK(session_set(&s, SES_VAR, "payload.rack.mass", "800 kg", &e) == 0);
	CHECK(!session_load_drops(&s, SES_BASE));
	CHECK(session_load_drops(&s, SES_VAR));
	CHECK(session_load(&s, SES_VAR, NULL, &e) == 0);   /* drop the variant */
	CHECK(s.c[SES_VAR].cfg == NULL && !session_load_drops(&s, SES_VAR));
	CHECK(!session_dirty(&s));
	/* the edits live on in the undo history */
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "800 kg") == 0);
	session_fini(&s);
}

/* Wait for the sweeps the way the designer's loop does: draw (which starts
 * them), then poll until nothing is running. */
static int
run_sweeps(session *s)
{
	session_drawn(s);
	double t0 = session_now();
	while (session_busy(s)) {
		if (session_now() - t0 > 120)
			return -1;
		usleep(2000);
		session_poll(s);
	}
	session_poll(s);
	return 0;
}

/* Sweeps run to the end; a swap, payload edits and a cancel. */
static void
test_sweeps_and_edits(void)
{
	session s;
	zmp_err e;
	int done, total;
	open_both(&s);
	/* before the draw: the analytic preview only, nothing simulated */
	CHECK(s.c[SES_BASE].have_res && s.c[SES_BASE].res.nsimulated == 0);
	CHECK(s.c[SES_BASE].res.npoints == 30);   /* points = 30 in the file */
	CHECK(run_sweeps(&s) == 0);
	for (int i = 0; i < 2; i++) {
		CHECK(s.c[i].finished && !s.c[i].cancelled && s.c[i].error[0] == '\0');
		CHECK(s.c[i].res.nsimulated + s.c[i].res.nfailed == 30);
	}
	session_progress(&s, &done, &total);
	CHECK(done == 60 && total == 60);
	CHECK(s.have_delta);

	/* swap: the names follow the configs */
	CHECK(session_swap(&s, &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "name"), "1989 GMC 2500 pickup, 784 kg rack") == 0);
	CHECK(strcmp(text(&s, SES_VAR, "name"), "1989 GMC 2500 pickup, unladen") == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "name"), "1989 GMC 2500 pickup, unladen") == 0);

	/* a payload added and removed, each one undo step */
	CHECK(session_payload_add(&s, SES_BASE, "box", "mass=100kg x=-1 m height=1.2m", &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "payload.box.mass"), "100 kg") == 0);
	CHECK(session_dirty(&s));
	CHECK(session_payload_rm(&s, SES_BASE, "box", &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "payload.box.mass"), "(no payload.box.mass)") == 0);
	/* the variant's rack comes from its own file: removable there */
	CHECK(session_payload_rm(&s, SES_VAR, "rack", &e) == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(!session_dirty(&s));
	CHECK(session_redo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "payload.box.mass"), "100 kg") == 0);
	/* a new edit drops what could be redone */
	CHECK(session_set(&s, SES_BASE, "mass", "2600 kg", &e) == 0);
	CHECK(session_redo(&s, NULL, 0) == -1);
	/* the last edit's name follows undo and redo (the status line's
	 * "edited: KEY"): after an undo it is the edit before, not the one
	 * undone */
	CHECK(session_set(&s, SES_BASE, "cg_height", "0.8 m", &e) == 0);
	CHECK(strcmp(s.last_edit, "cg_height") == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(s.last_edit, "mass") == 0);
	CHECK(session_redo(&s, NULL, 0) == 0);
	CHECK(strcmp(s.last_edit, "cg_height") == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);

	/* Ctrl-C: the sweeps the edit started stop, the preview stays */
	session_drawn(&s);
	CHECK(session_busy(&s));
	CHECK(session_cancel(&s) == 1);
	CHECK(!session_busy(&s));
	CHECK(s.c[SES_BASE].have_res && s.c[SES_BASE].res.npoints == 30);
	CHECK(session_cancel(&s) == 0);

	/* ':run' sweeps a cancelled set again, to the end.  Cancelled before
	 * the first draw, so no point was simulated whatever the machine's
	 * speed: the restart has all 30 to do. */
	CHECK(session_set(&s, SES_BASE, "mass", "2610 kg", &e) == 0);
	CHECK(session_cancel(&s) == 1);
	CHECK(s.c[SES_BASE].cancelled && s.c[SES_BASE].res.nsimulated == 0);
	CHECK(session_run(&s) == 1);
	CHECK(run_sweeps(&s) == 0);
	for (int i = 0; i < 2; i++)
		CHECK(!s.c[i].cancelled && s.c[i].res.nsimulated + s.c[i].res.nfailed == 30);
	CHECK(strcmp(text(&s, SES_BASE, "mass"), "2610 kg") == 0);
	CHECK(session_run(&s) == 0);   /* nothing stopped short: nothing to do */
	session_fini(&s);
}

/* Edits to a variant-less session's variant are refused with the hint. */
static void
test_no_variant(void)
{
	session s;
	zmp_err e;
	CHECK(session_init(&s, 1, &e) == 0);
	CHECK(session_open(&s, base_path, NULL, &e) == 0);
	CHECK(session_set(&s, SES_VAR, "mass", "2600 kg", &e) < 0);
	CHECK_STR_CONTAINS(e.msg, "no variant loaded");
	CHECK(session_swap(&s, &e) < 0);
	CHECK(session_save(&s, SES_VAR, NULL, 0, &e) < 0);
	CHECK(s.nundo == 0 && !session_dirty(&s));
	CHECK(session_load(&s, SES_VAR, var_path, &e) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "784 kg") == 0);
	session_fini(&s);
}

/* ":set KEY +10%" is config_set's relative edit (doc/config.md §2.1): the
 * command line hands it over whole, and the variant follows the baseline's.
 * Hand values: 0.747 m * 1.1 = 0.8217 m, 784 kg * 1.1 = 862.4 kg. */
static void
test_relative_edit(void)
{
	session s;
	zmp_err e;
	char line[] = "mass +10 %", *key, *val;

	CHECK(cmdparse_set(line, &key, &val) == 0);
	CHECK(strcmp(key, "mass") == 0 && strcmp(val, "+10 %") == 0);
	open_both(&s);
	CHECK(session_set(&s, SES_BASE, "cg_height", "+10%", &e) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "cg_height"), "0.8217 m") == 0);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.8217 m") == 0);
	CHECK(session_set(&s, SES_VAR, "payload.rack.mass", "+10%", &e) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "862.4 kg") == 0);
	CHECK(session_set(&s, SES_BASE, "spacing", "+10%", &e) < 0);
	CHECK_STR_CONTAINS(e.msg, "spacing: takes a word");
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "payload.rack.mass"), "784 kg") == 0);
	CHECK(session_undo(&s, NULL, 0) == 0);
	CHECK(strcmp(text(&s, SES_VAR, "cg_height"), "0.747 m") == 0);
	session_fini(&s);
}

static char *
slurp(const char *path)
{
	FILE *fp = fopen(path, "rb");
	char *b = calloc(1, 1 << 16);
	if (fp && b)
		fread(b, 1, (1 << 16) - 1, fp);
	if (fp)
		fclose(fp);
	return b;
}

/* A variant made in memory from the baseline's copy (the designer's
 * optimum, fit or study case) is never written into the baseline's file:
 * ':w' without FILE refuses it, the file keeps its bytes, and ':w FILE'
 * writes it elsewhere.  Hand value: 70450 N*m/rad in the example file. */
static void
test_copy_not_saved_over_base(void)
{
	session s;
	zmp_err e;
	char other[400], *before, *after;

	CHECK(session_init(&s, 1, &e) == 0);
	CHECK(session_open(&s, base_path, NULL, &e) == 0);
	before = slurp(base_path);
	/* bound to the baseline's file, as config_dup leaves it */
	zmp_config *c = config_dup(s.c[SES_BASE].cfg);
	CHECK(c && config_set(c, "roll_stiffness", "90554.77", &e) == 0);
	CHECK(session_load_config(&s, SES_VAR, c, "variant: the optimum", &e) == 0);
	CHECK(session_save(&s, SES_VAR, NULL, 0, &e) < 0);
	CHECK_STR_CONTAINS(e.msg, ":w FILE");
	after = slurp(base_path);
	CHECK(before && after && strcmp(before, after) == 0);
	free(after);
	/* detached, as the designer opens an optimum */
	c = config_dup(s.c[SES_BASE].cfg);
	CHECK(c && config_set(c, "roll_stiffness", "90554.77", &e) == 0);
	CHECK(config_detach(c, "optimum of gmc2500-unladen.cfg", &e) == 0);
	CHECK(!config_has_file(c) && config_has_file(s.c[SES_BASE].cfg));
	CHECK(session_load_config(&s, SES_VAR, c, "variant: the optimum", &e) == 0);
	CHECK(session_dirty(&s));
	CHECK(session_save(&s, SES_VAR, NULL, 0, &e) < 0);
	CHECK_STR_CONTAINS(e.msg, "optimum of gmc2500-unladen.cfg has no file of its own");
	after = slurp(base_path);
	CHECK(before && after && strcmp(before, after) == 0);
	free(after);
	snprintf(other, sizeof other, "%s/optimum.cfg", dir);
	CHECK(session_save(&s, SES_VAR, other, 0, &e) == 0);
	after = slurp(other);
	CHECK(after && strstr(after, "roll_stiffness = 90554.77 N*m/rad") != NULL);
	free(after);
	/* ... and is that file's from then on: bound to it, nothing unsaved */
	CHECK(config_has_file(s.c[SES_VAR].cfg));
	CHECK(strcmp(config_path(s.c[SES_VAR].cfg), other) == 0);
	CHECK(!session_dirty(&s));
	CHECK(strcmp(text(&s, SES_VAR, "roll_stiffness"), "90554.77 N*m/rad") == 0);
	CHECK(session_set(&s, SES_VAR, "roll_stiffness", "90000", &e) == 0);
	CHECK(session_save(&s, SES_VAR, NULL, 0, &e) == 0);
	after = slurp(other);
	CHECK(after && strstr(after, "roll_stiffness = 90000 N*m/rad") != NULL);
	free(after);
	after = slurp(base_path);
	CHECK(before && after && strcmp(before, after) == 0);
	CHECK(strcmp(text(&s, SES_BASE, "roll_stiffness"), "70450 N*m/rad") == 0);
	free(after);
	free(before);
	session_fini(&s);
}

int
main(void)
{
	setup();
	test_refused_edit();
	test_undo_past_save();
	test_variant_follows();
	test_recovery();
	test_load_drops();
	test_sweeps_and_edits();
	test_no_variant();
	test_relative_edit();
	test_copy_not_saved_over_base();
	teardown();
	return check_done("test_session");
}
