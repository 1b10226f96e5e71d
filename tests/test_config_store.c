/* test_config_store - how a configuration is stored (doc/architecture.md §2.1):
 * a copy costs what the config holds, measured by the allocator itself
 * (glibc's mallinfo2, independent of config_bytes); slots compare without
 * turning a number into an index; layers copy, overlay and compare through
 * the one table of sections. */
#define _GNU_SOURCE

#include <malloc.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "core/config/config.h"
#include "core/config/config_int.h"   /* slots, layers, cfg_sections */
#include "core/base/err.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

static const char VEH[] =
	"[vehicle]\n"
	"mass = 2553 kg\n"
	"sprung_mass = 2050 kg\n"
	"cg_to_front_axle = 1.416 m\n"
	"cg_to_rear_axle = 1.924 m\n"
	"track_width = 1.70 m\n"
	"cg_height = 0.747 m\n"
	"roll_axis_height = 0.50 m\n"
	"unsprung_cg_height = 0.387 m\n"
	"roll_inertia = 1100\n"
	"pitch_inertia = 4800\n"
	"yaw_inertia = 6400\n"
	"cornering_stiffness_front = 130000\n"
	"cornering_stiffness_rear = 150000\n"
	"roll_stiffness = 70450\n"
	"roll_damping = 6440\n";

/* The bytes the allocator hands out right now (small blocks and mmapped
 * ones: a config of the old fixed size, 441,520 bytes, was one of those). */
static size_t
heap_in_use(void)
{
	struct mallinfo2 mi = mallinfo2();

	return mi.uordblks + mi.hblkhd;
}

/* VEH with N payloads of three keys each, loaded. */
static zmp_config *
with_payloads(int n)
{
	size_t cap = sizeof VEH + (size_t)n * 96 + 64;
	char *text = malloc(cap);
	size_t len;
	zmp_config *c;
	zmp_err err;
	int i;

	if (text == NULL)
		return NULL;
	len = (size_t)snprintf(text, cap, "%s", VEH);
	for (i = 0; i < n; i++)
		len += (size_t)snprintf(text + len, cap - len,
		                        "[payload p%d]\nmass = 1 kg\nx = 0 m\nheight = 1 m\n", i);
	c = config_load_string(text, len, "store.cfg", ".", &err);
	if (c == NULL)
		fprintf(stderr, "with_payloads(%d): %s\n", n, err.msg);
	free(text);
	return c;
}

/* The bytes config_dup(C) takes from the allocator; -1 if it failed. */
static long
dup_cost(const zmp_config *c, size_t *claimed)
{
	size_t before = heap_in_use(), after;
	zmp_config *d = config_dup(c);

	after = heap_in_use();
	if (d == NULL)
		return -1;
	*claimed = config_bytes(d);
	config_free(d);
	return (long)(after - before);
}

static void
test_copy_cost(void)
{
	zmp_config *c0 = with_payloads(0), *c32 = with_payloads(32), *c64 = with_payloads(64);
	size_t k0 = 0, k32 = 0, k64 = 0;
	long b0, b32, b64, per;

	CHECK(c0 != NULL && c32 != NULL && c64 != NULL);
	if (c0 == NULL || c32 == NULL || c64 == NULL)
		goto out;
	CHECK(config_vehicle(c64)->npayloads == 64);
	b0 = dup_cost(c0, &k0);
	b32 = dup_cost(c32, &k32);
	b64 = dup_cost(c64, &k64);
	printf("copy: %ld bytes without payloads, %ld with 32, %ld with 64 (config_bytes %zu, %zu, %zu; a layer entry %zu)\n",
	       b0, b32, b64, k0, k32, k64, sizeof(payload_l));
	if (b0 <= 0) {
		/* the allocator is not glibc's (valgrind, a sanitizer build):
		 * mallinfo2 says nothing, so config_bytes' own account is checked
		 * against the same bounds */
		printf("copy: the allocator does not count (valgrind or a sanitizer): "
		       "config_bytes checked alone\n");
		b0 = (long)k0;
		b32 = (long)k32;
		b64 = (long)k64;
	}
	/* Small without payloads: four layers of about 5 KB and the vehicle
	 * record (64 fixed payload entries of 304 bytes), where one copy was
	 * 441,520 bytes. */
	CHECK(b0 > 0 && b0 < 64 * 1024);
	/* Each payload adds its entry in the three layers that hold it (own,
	 * mine, eff: no include here), its four lines of text and their
	 * pointers: linear in the count. */
	per = (b64 - b0) / 64;
	CHECK(per >= (long)(3 * sizeof(payload_l)));
	CHECK(per <= (long)(3 * sizeof(payload_l) + 4 * (24 + sizeof(char *)) + 64));
	CHECK(labs((b32 - b0) - (b64 - b32)) <= 64 * 32);   /* the same per payload */
	/* config_bytes says what a copy takes, to the allocator's rounding (a
	 * chunk header and up to 15 bytes of padding, 24 bytes a block, over
	 * the text's 16 + 4 N lines and at most a dozen other blocks) */
	CHECK(k0 <= (size_t)b0 && (size_t)b0 - k0 <= 24 * (size_t)(16 + 12));
	CHECK(k64 <= (size_t)b64 && (size_t)b64 - k64 <= 24 * (size_t)(16 + 4 * 64 + 12));
out:
	config_free(c0);
	config_free(c32);
	config_free(c64);
}

/* A list's numbers are the layer's own: a copy, an overlay and an edit each
 * keep theirs. */
static void
test_lists(void)
{
	char text[sizeof VEH + 64];
	zmp_config *c, *d;
	zmp_err err;
	int n = snprintf(text, sizeof text, "%s[test]\namplitudes = 1 2 4 8 deg\n", VEH);

	c = config_load_string(text, (size_t)n, "list.cfg", ".", &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	d = config_dup(c);
	CHECK(d != NULL);
	if (d != NULL) {
		CHECK(config_set(d, "amplitudes", "3 5 deg", &err) == 0);
		CHECK(config_test(d)->amplitudes.n == 2);
		CHECK(config_test(c)->amplitudes.n == 4);
		CHECK_NEAR(config_test(c)->amplitudes.v[3], 8 * 3.14159265358979323846 / 180, 1e-15, 0);
		CHECK(config_dirty(d) && !config_dirty(c));
		CHECK(config_set(d, "amplitudes", "1 2 4 8 deg", &err) == 0);
		CHECK(!config_dirty(d));   /* the same numbers again: as loaded */
		CHECK(config_set(d, "amplitudes", "none", &err) == 0);
		CHECK(config_test(d)->amplitudes.n == 0 && config_dirty(d));
		config_free(d);
	}
	config_free(c);
}

/* Two slots compare by value, unit and (lists only) numbers; a number of
 * any size never becomes a count (a non-list slot's 1e12 used to be cast to
 * int: undefined behaviour, which a sanitizer build stops on). */
static void
test_slot_equal(void)
{
	slot a, b;
	double la[3] = { 1, 2, 4 }, lb[3] = { 1, 2, 5 };

	memset(&a, 0, sizeof a);
	memset(&b, 0, sizeof b);
	CHECK(cfg_slot_equal(&a, &b));   /* both unset */
	a.set = b.set = 1;
	a.val = b.val = 1e12;
	CHECK(cfg_slot_equal(&a, &b));
	b.val = -1e300;
	CHECK(!cfg_slot_equal(&a, &b));
	a.val = b.val = 3e9;             /* past INT_MAX */
	CHECK(cfg_slot_equal(&a, &b));
	strcpy(b.unit, "kg");
	CHECK(!cfg_slot_equal(&a, &b));
	b.unit[0] = '\0';
	/* lists: the count is val, the numbers are compared */
	a.val = b.val = 3;
	a.list = la;
	b.list = la;
	CHECK(cfg_slot_equal(&a, &b));
	b.list = lb;
	CHECK(!cfg_slot_equal(&a, &b));
	b.list = NULL;                   /* a list against a number that reads 3 */
	CHECK(!cfg_slot_equal(&a, &b));
}

/* The same through whole configs: a layer holding yaw_inertia = 1e12
 * compared with another (what config_dirty does after every edit). */
static void
test_huge_values_compare(void)
{
	char text[sizeof VEH + 64];
	zmp_config *c;
	zmp_err err;
	int n = snprintf(text, sizeof text, "%s", VEH);

	c = config_load_string(text, (size_t)n, "big.cfg", ".", &err);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	if (config_set(c, "yaw_inertia", "1e12", &err) == 0) {
		CHECK(config_dirty(c));
	} else {
		/* refused as a whole set (the modes): the config is unchanged */
		CHECK(!config_dirty(c));
	}
	CHECK(config_set(c, "points", "3000000000", &err) == -1);
	CHECK_STR_CONTAINS(err.msg, "points");
	config_free(c);
}

/* The sections table: its counts are its key tables', every key resolves
 * to its own section's row, and each row's slots are where the layer's
 * arrays are. */
static void
test_sections(void)
{
	int i, k;
	valset vs;

	memset(&vs, 0, sizeof vs);
	CHECK(cfg_sections[CFG_SEC_VEHICLE].nkeys == NVKEYS);
	CHECK(cfg_sections[CFG_SEC_TEST].nkeys == NTKEYS);
	CHECK(cfg_sections[CFG_SEC_TYRE].nkeys == NYKEYS);
	CHECK(cfg_sections[CFG_SEC_MEASURED].nkeys == NLKEYS);
	CHECK(cfg_sections[CFG_SEC_MANOEUVRE].nkeys == NMKEYS);
	CHECK(cfg_sections[CFG_SEC_PAYLOAD].nkeys == NPKEYS);
	CHECK(cfg_sec_slots(&vs, &cfg_sections[CFG_SEC_VEHICLE]) == vs.v);
	CHECK(cfg_sec_slots(&vs, &cfg_sections[CFG_SEC_TEST]) == vs.t);
	CHECK(cfg_sec_slots(&vs, &cfg_sections[CFG_SEC_TYRE]) == vs.y);
	CHECK(cfg_sec_slots(&vs, &cfg_sections[CFG_SEC_MEASURED]) == vs.l);
	CHECK(cfg_sec_slots(&vs, &cfg_sections[CFG_SEC_MANOEUVRE]) == vs.m);
	CHECK(cfg_key_text(&vs, &cfg_sections[CFG_SEC_VEHICLE], CFG_VNAME) == vs.name);
	CHECK(cfg_key_text(&vs, &cfg_sections[CFG_SEC_MANOEUVRE], cfg_mkey_file()) == vs.mfile);
	for (i = 0; i < CFG_NYTEXT; i++)   /* the three tyre files, one after another */
		CHECK(cfg_key_text(&vs, &cfg_sections[CFG_SEC_TYRE], CFG_YTEXT0 + i) == vs.ytext[i]);
	CHECK(cfg_key_text(&vs, &cfg_sections[CFG_SEC_TYRE], 0) == NULL);   /* a number */
	CHECK(cfg_key_text(&vs, &cfg_sections[CFG_SEC_TEST], 0) == NULL);
	for (i = 0; i < CFG_NSEC; i++) {
		const cfg_sectiondef *d = &cfg_sections[i];
		CHECK(d->kind == (cfg_seckind)i);
		for (k = 0; k < d->nkeys; k++) {
			char key[ZMP_NAME_MAX + 64];
			keyref r;
			if (d->kind == CFG_SEC_PAYLOAD)
				snprintf(key, sizeof key, "payload.box.%s", d->keys[k].name);
			else
				snprintf(key, sizeof key, "%s%s", d->prefix, d->keys[k].name);
			CHECK(cfg_parse_key(key, &r) == 0);
			CHECK(r.kind == d->kind && r.idx == k);
			CHECK(cfg_ref_def(&r) == &d->keys[k]);
		}
	}
}

/* Errors carry their key and place as data (err.h): the place comes from
 * the key field, never from the message's words.  A message reworded so
 * that it starts with other words, or with another key's name, is located
 * by its key all the same. */
static void
test_errors_as_data(void)
{
	char text[sizeof VEH + 128];
	zmp_config *c;
	zmp_err e;
	int n = snprintf(text, sizeof text, "%s[payload rack]\nmass = 100 kg\nx = -1 m\n"
	                 "height = 1.2 m\n", VEH);

	c = config_load_string(text, (size_t)n, "store.cfg", ".", &e);
	CHECK(c != NULL);
	if (c == NULL)
		return;
	/* cg_height is line 7 of VEH; the words name "mass" first */
	zmp_err_key(&e, ZMP_EINPUT, "cg_height", "reworded: mass: the words say nothing");
	CHECK(cfg_locate(c, &c->eff, &e) == -1);
	CHECK(strcmp(e.file, "store.cfg") == 0 && e.line == 7);
	CHECK(strcmp(e.key, "cg_height") == 0);
	CHECK(strcmp(e.msg, "store.cfg:7: cg_height: reworded: mass: the words say nothing") == 0);
	/* a message whose words name no key at all, its key given as data */
	zmp_err_set(&e, ZMP_EINPUT, "the laden CG is off the axles");
	snprintf(e.key, sizeof e.key, "payload.rack.x");
	cfg_locate(c, &c->eff, &e);
	CHECK(e.line == 19);   /* [payload rack] is line 17, its x line 19 */
	CHECK(strcmp(e.msg, "store.cfg:19: the laden CG is off the axles") == 0);
	/* no key: the file's first line */
	zmp_err_set(&e, ZMP_EINPUT, "payload.rack.x: only words");
	cfg_locate(c, &c->eff, &e);
	CHECK(e.line == 1 && strcmp(e.msg, "store.cfg:1: payload.rack.x: only words") == 0);
	/* an edit's error is the edited key's */
	CHECK(config_set(c, "mass", "-1", &e) == -1);
	CHECK(strcmp(e.key, "mass") == 0);
	CHECK_STR_CONTAINS(e.msg, "mass: must be > 0");
	/* a key whose bound fails because of another: the other's, blamed on
	 * the edit (the message names both) */
	CHECK(config_set(c, "mass", "2000 kg", &e) == -1);
	CHECK(strcmp(e.key, "mass") == 0);
	CHECK(strcmp(e.msg, "mass: sprung_mass: must not exceed mass (2050 kg > 2000 kg)") == 0);
	config_free(c);

	/* loading: the key's own line, set where the check is made */
	n = snprintf(text, sizeof text, "%s", VEH);
	memcpy(strstr(text, "sprung_mass = 2050"), "sprung_mass = 2950", 18);
	c = config_load_string(text, (size_t)n, "heavy.cfg", ".", &e);
	CHECK(c == NULL);
	CHECK(strcmp(e.key, "sprung_mass") == 0 && strcmp(e.file, "heavy.cfg") == 0 && e.line == 3);
	CHECK_STR_CONTAINS(e.msg, "heavy.cfg:3: sprung_mass: must not exceed mass");
	config_free(c);
	/* a parse error: the place and the key */
	n = snprintf(text, sizeof text, "[vehicle]\nmass = heavy\n");
	c = config_load_string(text, (size_t)n, "words.cfg", ".", &e);
	CHECK(c == NULL && strcmp(e.key, "mass") == 0 && e.line == 2);
	CHECK(strcmp(e.file, "words.cfg") == 0);
	CHECK_STR_CONTAINS(e.msg, "words.cfg:2: mass: ");
	/* an include that cannot be read: blamed on the include line */
	n = snprintf(text, sizeof text, "# a comment\ninclude = no-such-file.cfg\n");
	c = config_load_string(text, (size_t)n, "inc.cfg", "/nonexistent", &e);
	CHECK(c == NULL && strcmp(e.key, "include") == 0);
	CHECK(strcmp(e.file, "inc.cfg") == 0 && e.line == 2);
	CHECK_STR_CONTAINS(e.msg, "inc.cfg:2: include: ");
}

/* The hostile-name catalogue (tests/data/hostile-names.txt) through a save
 * over the file itself, as the designer's :w does: each name set by an edit,
 * saved, and read back as itself (doc/config.md §1, quoting).  Names with
 * blanks at an end are left to tests/names.sh: an edit trims them. */
static void
test_names_saved(void)
{
	char path[] = "/tmp/zmp-store-XXXXXX", line[1024];
	FILE *cat = fopen(ZMP_SRCDIR "/tests/data/hostile-names.txt", "r");
	int fd = mkstemp(path), n = 0;

	CHECK(cat != NULL && fd >= 0);
	if (cat == NULL || fd < 0) {
		if (cat)
			fclose(cat);
		return;
	}
	close(fd);
	while (fgets(line, sizeof line, cat) != NULL) {
		size_t len = strlen(line);
		FILE *fp;
		zmp_config *c;
		zmp_err e;
		if (len > 0 && line[len - 1] == '\n')
			line[--len] = '\0';
		if (len == 0 || line[0] == ' ' || line[0] == '\t' || line[len - 1] == ' ')
			continue;
		fp = fopen(path, "w");
		CHECK(fp != NULL);
		if (fp == NULL)
			break;
		fprintf(fp, "[vehicle]\nname = plain\n%s", strchr(VEH, '\n') + 1);
		fclose(fp);
		c = config_load(path, &e);
		CHECK(c != NULL);
		if (c == NULL)
			continue;
		CHECK(config_set(c, "name", line, &e) == 0);
		CHECK(strcmp(config_vehicle(c)->name, line) == 0);
		CHECK(config_save(c, NULL, &e) == 0);
		config_free(c);
		c = config_load(path, &e);
		CHECK(c != NULL);
		if (c != NULL) {
			if (strcmp(config_vehicle(c)->name, line) != 0)
				fprintf(stderr, "saved name '%s' reads back as '%s'\n", line,
				        config_vehicle(c)->name);
			CHECK(strcmp(config_vehicle(c)->name, line) == 0);
			CHECK(!config_dirty(c));
			config_free(c);
		} else {
			fprintf(stderr, "saved name '%s': %s\n", line, e.msg);
		}
		n++;
	}
	fclose(cat);
	unlink(path);
	CHECK(n >= 10);
}

/* A file with CR-only line endings is said to be one, at its line 1, not
 * read as one long line (a comment, say) whose keys then seem missing; a CR
 * inside a line of an LF file is said as such; CRLF is read as before. */
static void
test_cr_line_endings(void)
{
	static const char cr_only[] = "# a comment\r[vehicle]\rmass = 2553 kg\r";
	static const char cr_inside[] = "[vehicle]\nname = a\rb\n";
	char text[2 * sizeof VEH];
	zmp_config *c;
	zmp_err e;
	size_t i, n = 0;

	c = config_load_string(cr_only, sizeof cr_only - 1, "mac.cfg", ".", &e);
	CHECK(c == NULL && e.line == 1 && strcmp(e.file, "mac.cfg") == 0);
	CHECK_STR_CONTAINS(e.msg, "mac.cfg:1: the file has CR-only line endings");
	CHECK(strstr(e.msg, "required key missing") == NULL);
	config_free(c);
	c = config_load_string(cr_inside, sizeof cr_inside - 1, "lf.cfg", ".", &e);
	CHECK(c == NULL && e.line == 2);
	CHECK_STR_CONTAINS(e.msg, "lf.cfg:2: a carriage return inside the line (byte 9)");
	config_free(c);
	for (i = 0; VEH[i]; i++) {   /* VEH with CRLF line endings loads */
		if (VEH[i] == '\n')
			text[n++] = '\r';
		text[n++] = VEH[i];
	}
	c = config_load_string(text, n, "dos.cfg", ".", &e);
	CHECK(c != NULL);
	if (c != NULL)
		CHECK(config_vehicle(c)->mass == 2553);
	config_free(c);
}

int
main(void)
{
	test_copy_cost();
	test_lists();
	test_slot_equal();
	test_huge_values_compare();
	test_sections();
	test_errors_as_data();
	test_names_saved();
	test_cr_line_endings();
	return check_done("test_config_store");
}
