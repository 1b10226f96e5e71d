/* err.h - the core's error value.
 *
 * Owns: nothing on the heap.  A zmp_err is a fixed buffer the caller provides
 * (usually on its stack); core functions that can fail take a zmp_err * and fill
 * it with a complete, human-readable message ("FILE:LINE: key: what is wrong",
 * or "f = 1.234 Hz: why") and a class that front ends map to exit codes.
 * A NULL zmp_err * is allowed everywhere and means "don't care".
 *
 * Where an error concerns a key or a place in a file, it says so as data,
 * set where the error is raised: KEY (zmp_err_key), FILE and LINE
 * (zmp_err_at).  The message's "FILE:LINE: key: " prefix is built from
 * them, and whatever needs the key or the place reads these fields, never
 * the message's text (doc/architecture.md §2.1).
 */
#ifndef ZMP_ERR_H
#define ZMP_ERR_H

#include <stddef.h>

typedef enum {
	ZMP_OK = 0,
	ZMP_ECOMPUTE = 1,  /* a computation failed (batch exit 1) */
	ZMP_EINPUT = 2,    /* bad input, unstable or unsettleable parameters (exit 2) */
	ZMP_ESYSTEM = 3,   /* I/O or memory: reported like input errors (exit 2) */
	ZMP_ECANCEL = 4,   /* the caller's cancel flag was raised */
	ZMP_ECHANGED = 5   /* config_save: the file changed on disk since it was
	                      read (config.h); reported like input errors (exit 2) */
} zmp_errclass;

#define ZMP_ERR_MAX 1024
#define ZMP_ERR_KEY_MAX 320   /* "payload." + a payload name + "." + a key */
#define ZMP_ERR_FILE_MAX 1024

typedef struct zmp_err {
	zmp_errclass cls;
	char msg[ZMP_ERR_MAX];        /* the complete message */
	char key[ZMP_ERR_KEY_MAX];    /* the key at fault ("mass", "payload.rack.x"); "" none */
	char file[ZMP_ERR_FILE_MAX];  /* the file the fault is in; "" none */
	int line;                     /* its line, from 1; 0 none */
} zmp_err;

/* Set *err (if non-NULL) and return -1, so callers can write
 * "return zmp_err_set(err, ZMP_EINPUT, "...", ...);".  No key, no place. */
int zmp_err_set(zmp_err *err, zmp_errclass cls, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* An error about KEY: the message is "KEY: " and the text.  Returns -1. */
int zmp_err_key(zmp_err *err, zmp_errclass cls, const char *key, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

/* The error is at FILE:LINE (LINE 0: the file as a whole): the fields set
 * and the message prefixed "FILE:LINE: " (or "FILE: ").  Returns -1. */
int zmp_err_at(zmp_err *err, const char *file, int line);

/* Prefix an existing message: "PREFIX: old message"; the fields stay.
 * Returns -1. */
int zmp_err_prefix(zmp_err *err, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

void zmp_err_clear(zmp_err *err);

#endif
