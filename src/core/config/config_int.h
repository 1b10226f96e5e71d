/* config_int.h - what the config module's files share.  Not part of the
 * library's API.
 *
 * The module, by seam:
 *   config.c        loading, copies, accessors, whole-set checks with origins
 *   config_layer.c  layers: copy, free, payloads, merge, compare (below the
 *                   others: it calls none of them)
 *   config_parse.c  one file's text: lines, sections, comments, reading quotes
 *   config_value.c  one value as written: numbers with units, lists, words,
 *                   the quoting rule of the writers
 *   config_disk.c   reading files, includes (resolution, depth, cycles), what
 *                   is on disk (changed-on-disk detection), atomic writes
 *   config_keys.c   the key tables, slots to parameters, validation
 *   config_edit.c   edits the designer makes (set, payloads), rebase
 *   config_save.c   writing the session's edits back into the file's lines
 * File syntax, keys and bounds: doc/config.md sections 1-5.
 *
 * A configuration is kept as layers of "slots", one per key:
 *   own   what this file says, with each key's line and value span (for saving);
 *   mine  own plus the session's edits (config_set, payload add/remove);
 *   base  the merged include chain (or, after config_rebase, the baseline's
 *         current values);
 *   eff   base overlaid with mine: the values in force, always valid.
 * Saving writes the difference between mine and own into the file's lines.
 */
#ifndef ZMP_CONFIG_INT_H
#define ZMP_CONFIG_INT_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>

#include "core/config/config.h"

enum { NVKEYS = 25, NPKEYS = 6, NTKEYS = 19, NYKEYS = 9, NLKEYS = 1, NMKEYS = 23 };

/* KT_CHOICE: one word of the entry's CHOICES, kept as its index (the field
 * is an enum whose values are those indexes: spacing, propagation).
 * KT_LIST: up to ZMP_LIST_MAX numbers with one unit after the last
 * ("1 2 4 8 deg", commas allowed; "none" for no numbers), the field a
 * zmp_numlist; the entry's bound applies to each number. */
typedef enum { KT_NUM, KT_INT, KT_TEXT, KT_CHOICE, KT_LIST } keytype;

/* What validation asks of a value besides, for a number, being finite and at
 * most ZMP_CFG_MAGNITUDE_MAX in magnitude (doc/config.md section 4).  Each
 * kind has its own message; LO and HI of the key's entry are its limits. */
typedef enum {
	BD_NONE,
	BD_POSITIVE,      /* > 0 */
	BD_NONNEG,        /* >= 0 */
	BD_NONNEG_TERSE,  /* >= 0, the message without the value (payload inertias) */
	BD_ANGLE_OPEN,    /* LO < value < HI, shown in degrees */
	BD_ANGLE_ABS,     /* -HI < value < HI, shown in degrees */
	BD_AT_MOST,       /* value <= HI */
	BD_INT_RANGE,     /* LO <= value <= HI, a whole number */
	BD_CHOICE,        /* an index into the entry's CHOICES */
	BD_TOLERANCE,     /* LO <= value <= HI, the limits written as 1e-14 and 1e-2 */
	BD_RANGE,         /* LO <= value <= HI */
	BD_RANGE_OPEN_LO, /* LO < value <= HI */
	BD_RATE,          /* LO < value <= HI, an angular rate shown in deg/s */
} boundkind;

/* One key: its name, how it is written, the field it fills and what its
 * value must satisfy.  Validation, building parameters and reading values
 * back all walk these entries, so a key's name cannot come apart from its
 * field. */
typedef struct keydef {
	const char *name;
	zmp_quantity q;
	keytype type;
	int required;
	double default_factor;   /* meaning of a number written without a unit */
	size_t off;              /* offsetof the field in zmp_vehicle (vehicle and
	                          * tyre tables), zmp_test or zmp_payload (by
	                          * table): double for KT_NUM, int
	                          * for KT_INT, an enum for KT_CHOICE, char[] for
	                          * KT_TEXT, zmp_numlist for KT_LIST */
	boundkind bound;
	double lo, hi;
	/* A check against another key of the same record, made right after
	 * this key's own; NULL: none.  Returns 0 or -1 with ERR filled. */
	int (*relation)(const void *rec, zmp_err *err);
	const char *const *choices; /* KT_CHOICE: the words, NULL-terminated */
} keydef;

/* KT_CHOICE helpers: the word for index I ("" if out of range), the index of
 * WORD (-1 if none), and "log or linear" / "exact, integrate or ..." for
 * messages. */
const char *cfg_choice_word(const keydef *k, int i);
int cfg_choice_index(const keydef *k, const char *word);
void cfg_choice_list(const keydef *k, char *buf, size_t len);

/* The key tables, one per section.  Each is an array defined in
 * config_keys.c; its N*KEYS above sizes the layers' slot arrays, and
 * config_keys.c checks with _Static_assert that the two agree (add a key:
 * one entry in its table, one more in its count). */
extern const keydef cfg_vkeys[];
/* cfg_vkeys' "name", the one text key: its slot says whether it is set, its
 * value is in valset.name. */
#define CFG_VNAME 0
extern const keydef cfg_pkeys[];
extern const keydef cfg_tkeys[];
/* [tyre]: fields of zmp_vehicle's tyre (doc/config.md) */
extern const keydef cfg_ykeys[];
/* cfg_ykeys' text keys, the tyre files (file, file_front, file_rear, in
 * this order from CFG_YTEXT0): their values are in valset.ytext. */
#define CFG_YTEXT0 5
#define CFG_NYTEXT 3
#define CFG_IS_YTEXT(i) ((i) >= CFG_YTEXT0 && (i) < CFG_YTEXT0 + CFG_NYTEXT)
/* [measured]: fields of zmp_test's measured (how logs are read) */
extern const keydef cfg_lkeys[];
/* The [manoeuvre NAME] sections, one table for all of them: each entry is
 * named "NAME.KEY" ("fishhook.rate"), its field in zmp_manoeuvres; the key
 * is written KEY in the section and "manoeuvre.NAME.KEY" elsewhere. */
extern const keydef cfg_mkeys[];
/* The section (ZMP_MAN_*) of cfg_mkeys[I], and KEY after "NAME.". */
int cfg_mkey_section(int i);
const char *cfg_mkey_short(int i);
/* The index in cfg_mkeys of KEY in section KIND, -1 if none. */
int cfg_mkey_index(int kind, const char *key);
/* cfg_mkeys' one text key, "profile.file": its value is in valset.mfile. */
int cfg_mkey_file(void);

/* The kinds of section a file has (doc/config.md §1). */
typedef enum {
	CFG_SEC_VEHICLE, CFG_SEC_TEST, CFG_SEC_TYRE, CFG_SEC_MEASURED,
	CFG_SEC_MANOEUVRE, CFG_SEC_PAYLOAD, CFG_NSEC
} cfg_seckind;

/* A record a section's keys fill (keydef.off is into it). */
typedef enum { CFG_REC_VEHICLE, CFG_REC_TEST, CFG_REC_MANOEUVRES, CFG_REC_PAYLOAD } cfg_reckind;

/* One kind of section: what every loop over the sections needs, so no
 * function writes a branch per section (cfg_sections[], config_keys.c, in
 * cfg_seckind order, which is also the order bare keys are looked up in). */
typedef struct cfg_sectiondef {
	cfg_seckind kind;
	const char *label;        /* "vehicle": the header's word, config_key_at's section */
	const char *prefix;       /* a full key name's prefix: "vehicle.", "tyre.",
	                           * "manoeuvre." (then NAME.KEY), "payload." (then NAME.KEY) */
	int bare;                 /* a key of it may be written without the prefix */
	const keydef *keys;
	int nkeys;
	cfg_reckind rec;
	/* Where its slots and its headers live: offsetof into valset, except
	 * for payloads, whose are offsetof into payload_l (one per payload).
	 * NSEC headers at SEC: 1, or ZMP_MAN_N for the manoeuvres (msec[], by
	 * ZMP_MAN_*). */
	size_t slots, sec;
	int nsec;
	/* HAS_TEXT: it has KT_TEXT keys (vehicle name, profile file, the tyre
	 * files), whose values are char[ZMP_NAME_MAX] one after another from
	 * offsetof TEXT in valset (cfg_key_text). */
	int has_text;
	size_t text;
} cfg_sectiondef;

extern const cfg_sectiondef cfg_sections[CFG_NSEC];

typedef struct slot {
	int set;
	double val;               /* the number as written, in UNIT (a choice: its
	                           * index; a list: its count) */
	char unit[ZMP_UNIT_MAX];  /* as written; "" = none (SI, or deg for angles) */
	int file, line;           /* origin: index into files[] and 1-based line; -1/0 none */
	int vstart, vend, cstart; /* own layer: value bytes [vstart, vend), comment at cstart or -1 */
	/* KT_LIST: the numbers as written, in UNIT, val of them; NULL for no
	 * numbers and for every other key.  Heap, owned by the layer the slot
	 * is in: a slot is copied by the layer functions below (config.c),
	 * never by assignment. */
	double *list;
} slot;

typedef struct section {
	int present;
	int file, line;           /* the header */
	int last;                 /* own layer: last key line (new keys go after it) */
	int end;                  /* own layer: last line before the next header */
} section;

typedef struct payload_l {
	char name[ZMP_NAME_MAX];
	section sec;
	slot k[NPKEYS];
} payload_l;

/* One layer.  It owns its payload array (NPAY entries in use of PAYCAP) and
 * its slots' lists: a layer starts zeroed (an empty layer), is copied with
 * cfg_valset_copy and freed with cfg_valset_free, so a copy costs what the
 * layer holds. */
typedef struct valset {
	char name[ZMP_NAME_MAX];  /* vehicle name when v[CFG_VNAME].set */
	section vsec, tsec, ysec, lsec;
	slot v[NVKEYS];
	slot t[NTKEYS];
	slot y[NYKEYS];
	slot l[NLKEYS];
	section msec[ZMP_MAN_N];  /* [manoeuvre NAME], by ZMP_MAN_* */
	slot m[NMKEYS];
	char mfile[ZMP_NAME_MAX]; /* [manoeuvre profile] file, when its slot is set */
	char ytext[CFG_NYTEXT][ZMP_NAME_MAX]; /* [tyre] files, when their slots are set */
	int npay, paycap;
	payload_l *pay;           /* heap, NULL while paycap is 0 */
} valset;

/* S into D (an initialised layer: zeroed or a layer), deep: 0, or -1 out of
 * memory (D unchanged). */
int cfg_valset_copy(valset *d, const valset *s);
/* Free what VS owns; VS is left an empty layer. */
void cfg_valset_free(valset *vs);
/* A new, cleared payload entry named NAME at the end of VS: its index, or
 * -1 (out of memory, or ZMP_MAX_PAYLOADS in use). */
int cfg_valset_add_payload(valset *vs, const char *name);
/* Remove payload J of VS, keeping the others' order. */
void cfg_valset_remove_payload(valset *vs, int j);
/* The heap bytes VS holds beyond its own struct. */
size_t cfg_valset_bytes(const valset *vs);

/* Section D's slots in VS (not for payloads: see cfg_ref_slot). */
static inline slot *
cfg_sec_slots(valset *vs, const cfg_sectiondef *d)
{
	return (slot *)(void *)((char *)vs + d->slots);
}

static inline const slot *
cfg_sec_cslots(const valset *vs, const cfg_sectiondef *d)
{
	return (const slot *)(const void *)((const char *)vs + d->slots);
}

/* Section D's headers in VS (D->nsec of them; not for payloads). */
static inline section *
cfg_sec_headers(valset *vs, const cfg_sectiondef *d)
{
	return (section *)(void *)((char *)vs + d->sec);
}

/* Whether section D's keys are named without their prefix in messages and
 * key lists ([vehicle] and [test]: "mass", "speed"; "tyre.friction"). */
static inline int
cfg_sec_named_bare(const cfg_sectiondef *d)
{
	return d->kind == CFG_SEC_VEHICLE || d->kind == CFG_SEC_TEST;
}

/* The text value of key IDX (a KT_TEXT key) of section D in VS: the
 * section's text keys' values lie one after another from D->text
 * (char[ZMP_NAME_MAX] each: the vehicle's name, the profile's file, the
 * three [tyre] files); NULL for a key that is not text. */
static inline char *
cfg_key_text(valset *vs, const cfg_sectiondef *d, int idx)
{
	int i, k = 0;

	if (!d->has_text || idx < 0 || idx >= d->nkeys || d->keys[idx].type != KT_TEXT)
		return NULL;
	for (i = 0; i < idx; i++)
		k += d->keys[i].type == KT_TEXT;
	return (char *)vs + d->text + (size_t)k * ZMP_NAME_MAX;
}

/* The include line of a file. */
typedef struct incinfo {
	int present;
	char *value;              /* as written (unquoted), heap */
	int line, vstart, vend;
} incinfo;

/* What this file was on disk when it was last read or written (for
 * config_changed_on_disk).  The bytes decide; the metadata is kept for the
 * case the file can no longer be read, and says nothing on its own (a
 * filesystem's mtime may be coarser than two writes). */
typedef struct cfg_diskstate {
	int valid;                /* a regular file was read or written */
	dev_t dev;
	ino_t ino;
	off_t size;
	struct timespec mtim;
	uint64_t hash;            /* cfg_hash of its bytes */
} cfg_diskstate;

struct zmp_config {
	char *path;               /* as given */
	char *real;               /* realpath(path); NULL for string loads */
	char *dir;                /* where relative includes are looked up */
	incinfo inc;
	char *inc_path;           /* include as opened (dir joined), or NULL */
	char *inc_real;           /* its realpath */
	char **lines;             /* this file's lines, verbatim, without '\n' */
	int nlines;
	int final_nl;             /* the text ended with a newline */
	int crlf;                 /* lines end in "\r" (kept for new lines) */
	char **files;             /* origin names; files[0] is this file */
	int nfiles;
	char defname[ZMP_NAME_MAX];
	valset own, mine, base, eff;
	zmp_vehicle veh;
	zmp_test test;
	cfg_diskstate disk;       /* this file as last read or written */
};

/* ---- config_parse.c: one file's text ----------------------------------------- */

/* Parse TEXT as one file's layer (no include is followed).  LINES (may be
 * NULL) receives the verbatim lines, malloc'ed (free with cfg_free_lines);
 * INC->value is malloc'ed when INC->present (the caller frees it).  On error
 * nothing is left allocated. */
int cfg_parse_text(const char *text, size_t len, const char *fname, int fileidx,
                   valset *layer, incinfo *inc, char ***lines, int *nlines,
                   int *final_nl, int *crlf, zmp_err *err);
void cfg_free_lines(char **lines, int n);

/* ---- config_value.c: one value as written ------------------------------------ */

/* One value as written, quotes removed, into slot S of key K (TEXTVAL, of
 * ZMP_NAME_MAX bytes, receives a text key's value); -1 with MSG filled.  A
 * list's numbers go into a new S->list (whatever S->list held is not freed:
 * the caller's slot is a copy). */
int cfg_parse_value(const keydef *k, const char *text, slot *s, char *textval,
                    char *msg, size_t msglen);
/* White space within a line (' ', '\t', '\r'). */
int cfg_is_ws(char c);
/* Length of a valid UTF-8 sequence at S (N bytes left), 0 if invalid. */
int cfg_utf8_len(const unsigned char *s, size_t n);
/* Letters, digits, '_' and '-', at least one. */
int cfg_valid_payload_name(const char *s);

/* ---- config_disk.c: files, includes, what is on disk ----------------------------- */

/* Read PATH whole into *DATA (malloc'ed, NUL-terminated; the caller frees
 * it): 0 or an errno value (EISDIR, ENODEV for devices, EFBIG past
 * ZMP_CFG_FILE_MAX).  STP (may be NULL) receives the fstat of what was read. */
int cfg_slurp(const char *path, char **data, size_t *len, struct stat *stp);
/* "PATH: cannot ..." for such an errno value; returns -1. */
int cfg_slurp_error(zmp_err *err, const char *path, int e);

/* Add NAME to C's origin names (a copy): its index, -1 if out of memory. */
int cfg_add_file(zmp_config *c, const char *name);
/* Follow the include INC of file FNAME (its folder DIR) and what that
 * includes, merged, into BASE.  STACK0 is FNAME's realpath (NULL for a
 * string), for cycle detection.  PATH_OUT/REAL_OUT (may be NULL) receive
 * the include's opened and real path, malloc'ed, for the caller to free. */
int cfg_load_include(zmp_config *c, const char *stack0, const incinfo *inc,
                     const char *fname, const char *dir, valset *base,
                     char **path_out, char **real_out, zmp_err *err);
/* The folder part of PATH ("." when none), malloc'ed (NULL: no memory). */
char *cfg_dir_of(const char *path);

/* Record in DS the file ST describes, whose bytes TEXT (LEN) were read. */
void cfg_disk_record(cfg_diskstate *ds, const struct stat *st, const char *text, size_t len);
/* Record in DS that PATH (just written with TEXT, LEN bytes) is what is on
 * disk now. */
void cfg_disk_written(cfg_diskstate *ds, const char *path, const char *text, size_t len);
/* 1 if the file at PATH no longer holds what DS recorded (ERR, class
 * ZMP_ECHANGED, says so), 0 if it does or cannot be compared (no record, the
 * file is gone), -1 if it cannot be examined (ERR). */
int cfg_disk_changed(const cfg_diskstate *ds, const char *path, zmp_err *err);

/* Write TEXT to PATH (or the file a symlink PATH points at) with
 * atomicfile.h: temp file in the same folder, fsync, rename, mode kept. */
int cfg_write_atomic(const char *path, const char *text, size_t len, zmp_err *err);

/* ---- config_keys.c: the key tables and validation ------------------------------ */

/* Index of NAME in TAB (N entries), -1 if absent. */
int cfg_keyindex(const keydef *tab, int n, const char *name);

/* A key's number (or whole number, or spacing) in its record REC, as a
 * double; 0 for the text key. */
double cfg_field_get(const keydef *k, const void *rec);

/* A slot's number clamped to int. */
int cfg_slot_int(const slot *s);

/* The unit a key shows: S's own, else "deg" for angles, the SI unit, or ""
 * for plain numbers. */
const char *cfg_display_unit(const keydef *k, const slot *s);

/* The parameters VS describes (DEFNAME when it names no vehicle); not
 * validated. */
void cfg_build_params(const valset *vs, const char *defname, zmp_vehicle *v, zmp_test *t);
/* The [manoeuvre NAME] parameters VS describes; not validated. */
void cfg_build_manoeuvres(const valset *vs, zmp_manoeuvres *m);

/* A key name resolved: "mass", "vehicle.mass", "payload.rack.x". */
typedef struct keyref {
	cfg_seckind kind;
	int idx;           /* in the key table */
	char pname[ZMP_NAME_MAX];
} keyref;

int cfg_parse_key(const char *key, keyref *r);
const keydef *cfg_ref_def(const keyref *r);
/* The slot (and section) for R in VS; NULL if the payload does not exist. */
slot *cfg_ref_slot(valset *vs, const keyref *r, section **sec);

/* ---- config_tyre.c: the [tyre] files ------------------------------------------ */

/* The slot index in cfg_ykeys of the file axle AX (0 front, 1 rear) uses:
 * file_front / file_rear, else file; -1 for the built-in tyre. */
int cfg_axle_file(const valset *vs, int axle);
/* Refuse built-in tyre keys beside files on both axles, then read each
 * axle's file into V->tyre (messages name FILE.tir:LINE and the key). */
int cfg_tyre_files(const zmp_config *c, const valset *eff, int with_origin, zmp_vehicle *v,
                   zmp_err *err);
/* An axle with a file and no cornering_stiffness_* key: twice the file's
 * cornering stiffness at the axle's static wheel load (doc/config.md §9). */
int cfg_tyre_stiffness(const zmp_config *c, const valset *eff, int with_origin,
                       zmp_vehicle *v, zmp_err *err);

/* ---- config_layer.c and config.c: layers and whole-set checks ------------------- */

int cfg_find_payload(const valset *vs, const char *name);

/* 1 if two slots are both unset or hold the same number and unit. */
int cfg_slot_equal(const slot *a, const slot *b);
/* 1 if A and B set the same keys (the vehicle name too) to the same values
 * and units. */
int cfg_layer_equal(const valset *a, const valset *b);

/* OUT = BASE with TOP's keys over it (OUT may be BASE).  Returns -1 with
 * *BAD set to TOP's payload index when the payload limit would be passed. */
int cfg_overlay(valset *out, const valset *base, const valset *top, int *bad);

/* Locate ERR, whose key field names the key at fault, in C: the FILE:LINE
 * that set the key in EFF (or its section's header, or the file's first
 * line) put into ERR's fields and message.  Returns -1. */
int cfg_locate(const zmp_config *c, valset *eff, zmp_err *err);
/* The name of origin file IDX of C (files[0] when out of range). */
const char *cfg_file_name(const zmp_config *c, int idx);

/* Check EFF fully (required keys, config_validate) and build its parameters
 * into V and T; messages with FILE:LINE when WITH_ORIGIN (loading), bare
 * "KEY: message" otherwise (edits). */
int cfg_check_set(const zmp_config *c, valset *eff, int with_origin,
                  zmp_vehicle *v, zmp_test *t, zmp_err *err);

/* The value of slot S of key K as it would be written in a file. */
int cfg_value_text(const keydef *k, const slot *s, const char *text_value,
                   char *buf, size_t len);

#endif
