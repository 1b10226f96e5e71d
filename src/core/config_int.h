/* config_int.h - what config.c (parse, merge, validate, edit) and
 * config_save.c (write back) share.  Not part of the library's API.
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

#include <stdint.h>
#include <sys/types.h>
#include <time.h>

#include "core/config.h"

enum { NVKEYS = 18, NPKEYS = 6, NTKEYS = 10 };

typedef enum { KT_NUM, KT_INT, KT_TEXT, KT_SPACING } keytype;

typedef struct keydef {
	const char *name;
	zmp_quantity q;
	keytype type;
	int required;
	double default_factor;   /* meaning of a number written without a unit */
} keydef;

extern const keydef cfg_vkeys[NVKEYS];
extern const keydef cfg_pkeys[NPKEYS];
extern const keydef cfg_tkeys[NTKEYS];

typedef struct slot {
	int set;
	double val;               /* the number as written, in UNIT (spacing: 0/1) */
	char unit[ZMP_UNIT_MAX];  /* as written; "" = none (SI, or deg for angles) */
	int file, line;           /* origin: index into files[] and 1-based line; -1/0 none */
	int vstart, vend, cstart; /* own layer: value bytes [vstart, vend), comment at cstart or -1 */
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

typedef struct valset {
	char name[ZMP_NAME_MAX];  /* vehicle name when v[0].set */
	section vsec, tsec;
	slot v[NVKEYS];
	slot t[NTKEYS];
	int npay;
	payload_l pay[ZMP_MAX_PAYLOADS];
} valset;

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

/* Parse TEXT as one file's layer (no include is followed).  LINES (may be
 * NULL) receives the verbatim lines. */
int cfg_parse_text(const char *text, size_t len, const char *fname, int fileidx,
                   valset *layer, incinfo *inc, char ***lines, int *nlines,
                   int *final_nl, int *crlf, zmp_err *err);

/* 1 if A and B set the same keys to the same values and units. */
int cfg_layer_equal(const valset *a, const valset *b);

/* OUT = BASE with TOP's keys over it (OUT may be BASE).  Returns -1 with
 * *BAD set to TOP's payload index when the payload limit would be passed. */
int cfg_overlay(valset *out, const valset *base, const valset *top, int *bad);

int cfg_find_payload(const valset *vs, const char *name);

/* The value of slot S of key K as it would be written in a file. */
int cfg_value_text(const keydef *k, const slot *s, const char *text_value,
                   char *buf, size_t len);

/* Write TEXT to PATH (or the file a symlink PATH points at) with
 * atomicfile.h: temp file in the same folder, fsync, rename, mode kept. */
int cfg_write_atomic(const char *path, const char *text, size_t len, zmp_err *err);

void cfg_free_lines(char **lines, int n);

/* 64-bit FNV-1a of LEN bytes: change detection, not security. */
uint64_t cfg_hash(const char *p, size_t len);

/* Record in DS that PATH (just written with TEXT, LEN bytes) is what is on
 * disk now. */
void cfg_disk_written(cfg_diskstate *ds, const char *path, const char *text, size_t len);

/* 1 if the file at PATH no longer holds what DS recorded (ERR, class
 * ZMP_ECHANGED, says so), 0 if it does or cannot be compared (no record, the
 * file is gone), -1 if it cannot be examined (ERR). */
int cfg_disk_changed(const cfg_diskstate *ds, const char *path, zmp_err *err);

/* The folder part of PATH, malloc'ed (NULL: no memory). */
char *cfg_dir_of(const char *path);

#endif
