/* config.h - .cfg files: parse, validate, edit, save (doc/config.md).
 *
 * Owns: a zmp_config holds the parsed file(s) - this file's lines kept
 * verbatim for saving, the included file's layer, every key's value, unit as
 * written, and file:line origin.  config_load() returns a new object the
 * caller frees with config_free(); everything returned by accessors points
 * into it and lives until the next edit or config_free().
 *
 * Errors: every failure returns NULL/-1 and fills a zmp_err with
 * "FILE:LINE: KEY: message" (class ZMP_EINPUT; ZMP_ESYSTEM for I/O).  Nothing
 * is ever half-loaded or half-applied: a failed config_set() leaves the
 * config exactly as it was.
 *
 * Keys: "[vehicle]" and "[test]" keys by their bare name ("mass", "speed"),
 * payload keys as "payload.NAME.KEY".  "vehicle.mass" and "test.speed" are
 * accepted too.  Payload names are letters, digits, '_' and '-'.  Manoeuvre
 * keys as "manoeuvre.NAME.KEY" ("manoeuvre.fishhook.rate").
 *
 * File rules beyond the plain syntax (doc/config.md §1, §2, §3, §4; keep
 * the man page in step):
 *  - names of keys, sections and units are case-sensitive;
 *  - a section may appear once per file ([vehicle], [test], each [payload
 *    NAME]); repeating one is an error, even if the keys differ;
 *  - integers (points, settle, cycles) are plain digits: no unit, no "3.0";
 *  - the vehicle name defaults to the top file's base name without ".cfg",
 *    even when an included file would have had another default;
 *  - a UTF-8 byte-order mark on line 1 and CRLF line ends are accepted;
 *  - a missing required key is reported at the header of the [vehicle] (or
 *    [payload NAME]) section in force, or at line 1 of the top file;
 *  - an error in an included file is reported with that file's name and line;
 *    an include that cannot be read, with the including file's line;
 *  - errors of the text itself (NUL byte, bad UTF-8, over-long line, a line
 *    that is no key, section or comment) are "FILE:LINE: message";
 *  - an include (or a file given to config_load) must be a regular file or
 *    a pipe ("--load <(generate)"); devices, sockets and folders are refused;
 *  - physical checks beyond the obvious (doc/config.md §2): track, CG
 *    heights, roll and yaw inertia, cornering and roll stiffness > 0; pitch
 *    inertia, roll damping and payload inertias >= 0; payload height > 0;
 *    the laden CG between the axles; roll_axis_height may be any value as
 *    long as h_s > 0.
 */
#ifndef ZMP_CONFIG_H
#define ZMP_CONFIG_H

#include "core/base/err.h"
#include "core/model/params.h"
#include "core/base/units.h"

typedef struct zmp_config zmp_config;

/* Limits (doc/config.md §4). */
#define ZMP_CFG_LINE_MAX (64 * 1024)
#define ZMP_CFG_INCLUDE_DEPTH 16
/* Also limits (doc/config.md §4), so that no file can make a load slow or
 * a number overflow: a file (with what it includes, each) at most 16 MiB;
 * every number, in SI units, at most 1e12 in magnitude (a million tonnes is
 * 1e9 kg).  Numbers too small for a double's normal range (1e-310) are out
 * of range too. */
#define ZMP_CFG_FILE_MAX (16L * 1024 * 1024)
#define ZMP_CFG_MAGNITUDE_MAX 1e12

/* Read and validate PATH (and what it includes). */
zmp_config *config_load(const char *path, zmp_err *err);
/* Parse from memory; NAME is used in messages and as the default vehicle name;
 * DIR is where relative includes are looked up (NULL: current directory). */
zmp_config *config_load_string(const char *text, size_t len, const char *name,
                               const char *dir, zmp_err *err);
zmp_config *config_dup(const zmp_config *c);
void config_free(zmp_config *c);
/* The bytes C holds: its own struct and everything it owns on the heap
 * (the layers' payloads and lists, the file's lines, the names).  A copy
 * (config_dup) takes this many: a config holding no payloads is small,
 * and each payload adds its entries in the layers that hold it. */
size_t config_bytes(const zmp_config *c);

/* Effective (merged, validated) values. */
const zmp_vehicle *config_vehicle(const zmp_config *c);
const zmp_test *config_test(const zmp_config *c);
const char *config_path(const zmp_config *c);       /* as given to config_load */
const char *config_include_path(const zmp_config *c); /* resolved, or NULL */
/* 1 when C is bound to a file of its own (config_load), 0 when it came from
 * memory (config_load_string) or was detached. */
int config_has_file(const zmp_config *c);
/* C forgets its own file, as if config_load_string had made it under NAME
 * (messages, titles): its values, layout and include are kept, it no longer
 * saves over the file it was read from (saving needs a PATH) and its edits
 * count as unsaved.  For a copy that is no longer that file's (an optimum
 * made from the baseline's copy).  0, or -1 with ERR (C unchanged). */
int config_detach(zmp_config *c, const char *name, zmp_err *err);

/* One editable key, for editors and listings. */
typedef struct zmp_keyinfo {
	char key[ZMP_NAME_MAX + 32]; /* "mass", "payload.rack.height" */
	const char *section;         /* "vehicle", "payload", "test" */
	zmp_quantity quantity;
	const char *unit;            /* unit shown: as written in the file, else SI/default */
	int is_text;                 /* name, and the word keys (spacing, propagation) */
	const char *const *choices;  /* a word key's words, NULL-terminated; else NULL */
	int is_integer;              /* points, settle, cycles */
	int is_list;                 /* numbers with one unit: amplitudes */
	int is_set;                  /* given in this file or its include (else default) */
	int from_include;            /* the value comes from the included file */
	const char *origin_file;     /* where it was set, or NULL */
	int origin_line;
	int edited;                  /* changed since load/save */
} zmp_keyinfo;

int config_nkeys(const zmp_config *c);   /* vehicle, tyre, then payloads, then test */
int config_key_at(const zmp_config *c, int i, zmp_keyinfo *out);
int config_key_info(const zmp_config *c, const char *key, zmp_keyinfo *out);
/* " (did you mean roll_stiffness?)" into OUT when KEY, which C does not
 * have, is a slip of one it has (core/base/suggest.h), else "". */
void config_key_hint(const zmp_config *c, const char *key, char *out, size_t len);
/* The value of KEY as it would be written ("2553 kg", "log", "1 deg"). */
int config_get_text(const zmp_config *c, const char *key, char *buf, size_t len);
/* Numeric SI value of KEY (radians for angles); -1 for the text key and
 * lists (read those from config_test). */
int config_get(const zmp_config *c, const char *key, double *si);

/* Set KEY from TEXT ("2600", "2600 kg", "50 mph").  A number without a unit
 * is in the unit the key currently shows (config_key_info's unit): so on a
 * line that says "5628 lb", "5700" means 5700 lb; the TUI's +/- and
 * ":set mass 2600" rely on this.  A unit changes the unit the file will show,
 * except that the key's display unit on a line written without one (e.g.
 * "2 deg" on "steer_amplitude = 1") keeps the line bare.  The whole
 * configuration is re-validated; on any error the config is unchanged and
 * ERR says "KEY: message" (e.g. "mass: sprung_mass: must not exceed mass"). */
int config_set(zmp_config *c, const char *key, const char *text, zmp_err *err);
/* Several edits at once, validated together (so raising f_min above the old
 * f_max along with f_max works): all applied or none. */
int config_set_many(zmp_config *c, const char *const *keys, const char *const *texts,
                    int n, zmp_err *err);
/* Add payload NAME with ASSIGNMENTS "mass=784kg x=-1.524 m height=1.6m ...":
 * KEY=VALUE words separated by white space or commas (a word without '='
 * continues the value before it, so "x=-1.524 m" works).  mass, x and height
 * are required.  Removing a payload that the included file defines is
 * refused (an override here cannot delete it): remove it in that file. */
int config_payload_add(zmp_config *c, const char *name, const char *assignments,
                       zmp_err *err);
int config_payload_remove(zmp_config *c, const char *name, zmp_err *err);

/* In the designer a variant that includes the baseline's file sees the
 * baseline's current (possibly unsaved) values for keys it does not set
 * itself.  Re-merge C's own layer over BASE's current values; a no-op if C
 * does not include BASE's file.  Returns 1 if rebased, 0 if not related,
 * -1 if the merge is invalid (C unchanged). */
int config_rebase(zmp_config *c, const zmp_config *base, zmp_err *err);

int config_dirty(const zmp_config *c);

/* TEXT as a config file writes a text value (doc/config.md §1, quoting):
 * bare when it reads back as itself, else in double quotes with '"' and
 * '\\' escaped; ALWAYS: in quotes in any case.  The one rule of the writers
 * (saving, variant files, an export's BASELINE.cfg) and the parser's
 * reading of quotes.  0, or -1 when BUF (LEN bytes) is too short. */
int config_quote_value(const char *text, int always, char *buf, size_t len);

/* Write to PATH (NULL: the file it was loaded from) as doc/config.md §5 says:
 * layout and comments kept, edited values rewritten in place in their line's
 * unit (a trailing comment keeps its column while there is room), edits of
 * included keys added as "key = value" after the last key of their section
 * here (sections this file lacks are appended), new payloads appended as
 * "[payload NAME]" sections, removed ones deleted with the comment lines
 * right above their header.  Before writing, the new text is parsed again and
 * must give exactly the session's values.  Atomic (atomicfile.h: temp file in
 * the same folder, fsync, rename; through a symlink the target is replaced),
 * permissions kept; on failure the file is untouched.  Saving elsewhere
 * rewrites a relative include so it still names the same file and leaves C
 * bound to (and dirty against) its own file; saving to its own file clears
 * the dirty state.  A config from config_load_string() needs a PATH.
 *
 * Over its own file (PATH NULL or naming the same file) config_save refuses,
 * with class ZMP_ECHANGED and "FILE: not saved: the file changed on disk
 * since it was loaded", when the file no longer holds the bytes it held when
 * C read or last wrote it (config_changed_on_disk); the file and C are left
 * as they were.  config_save_force() is config_save without that check (the
 * user said "overwrite").  Saving elsewhere is never checked. */
int config_save(zmp_config *c, const char *path, zmp_err *err);
int config_save_force(zmp_config *c, const char *path, zmp_err *err);

/* Has C's own file changed on disk since C read or last wrote it?  The
 * bytes decide (compared by size and a 64-bit hash, so a rewrite within
 * one tick of a coarse mtime is seen, and a touch or an identical copy is no
 * change); the recorded st_dev/st_ino/st_size/st_mtim decide only when the
 * file can no longer be read.  1: changed (ERR, class ZMP_ECHANGED, says
 * so); 0: unchanged, or nothing to compare (loaded from a string or a pipe,
 * or the file has been removed - writing it back loses nothing); -1: it
 * cannot be examined (ERR, ZMP_ESYSTEM).  Re-reads the file: call it when
 * about to save, not in a loop. */
int config_changed_on_disk(const zmp_config *c, zmp_err *err);

/* TO and FROM are copies of one file's config (an undo snapshot and the
 * current state): let TO know what FROM last saw on disk - the file's
 * fingerprint and its content as read or saved - so that going back to an
 * older copy after a save is neither taken for an outside change nor for a
 * clean state (TO's values differ from the saved file: it is dirty, and its
 * save rewrites the saved file's lines).  A no-op unless both are bound to
 * the same file. */
void config_take_disk_state(zmp_config *to, const zmp_config *from);

/* Validate a parameter set (bounds and non-physical values); used by the
 * loader and by config_set, exposed for tests.  Messages name the key. */
int config_validate(const zmp_vehicle *v, const zmp_test *t, zmp_err *err);

/* The [manoeuvre NAME] sections in force (doc/config.md §8), defaults
 * where a key is not given, into the caller's OUT. */
void config_manoeuvres(const zmp_config *c, zmp_manoeuvres *out);
/* Their bounds; messages name "manoeuvre.NAME.KEY".  Used by the loader and
 * config_set, exposed for tests. */
int config_validate_manoeuvres(const zmp_manoeuvres *m, zmp_err *err);

#endif
