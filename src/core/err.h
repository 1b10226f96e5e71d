/* err.h - the core's error value.
 *
 * Owns: nothing on the heap.  A zmp_err is a fixed buffer the caller provides
 * (usually on its stack); core functions that can fail take a zmp_err * and fill
 * it with a complete, human-readable message ("FILE:LINE: key: what is wrong",
 * or "f = 1.234 Hz: why") and a class that front ends map to exit codes.
 * A NULL zmp_err * is allowed everywhere and means "don't care".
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

typedef struct zmp_err {
	zmp_errclass cls;
	char msg[ZMP_ERR_MAX];
} zmp_err;

/* Set *err (if non-NULL) and return -1, so callers can write
 * "return zmp_err_set(err, ZMP_EINPUT, "...", ...);". */
int zmp_err_set(zmp_err *err, zmp_errclass cls, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* Prefix an existing message: "PREFIX: old message". Returns -1. */
int zmp_err_prefix(zmp_err *err, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

void zmp_err_clear(zmp_err *err);

#endif
