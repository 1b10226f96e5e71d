#include "core/base/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static void
clear_fields(zmp_err *err)
{
	err->key[0] = '\0';
	err->file[0] = '\0';
	err->line = 0;
}

int
zmp_err_set(zmp_err *err, zmp_errclass cls, const char *fmt, ...)
{
	va_list ap;

	if (err == NULL)
		return -1;
	err->cls = cls;
	clear_fields(err);
	va_start(ap, fmt);
	vsnprintf(err->msg, sizeof err->msg, fmt, ap);
	va_end(ap);
	return -1;
}

int
zmp_err_key(zmp_err *err, zmp_errclass cls, const char *key, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (err == NULL)
		return -1;
	err->cls = cls;
	clear_fields(err);
	snprintf(err->key, sizeof err->key, "%s", key);
	n = snprintf(err->msg, sizeof err->msg, "%s: ", key);
	if (n < 0 || (size_t)n >= sizeof err->msg)
		return -1;
	va_start(ap, fmt);
	vsnprintf(err->msg + n, sizeof err->msg - (size_t)n, fmt, ap);
	va_end(ap);
	return -1;
}

int
zmp_err_at(zmp_err *err, const char *file, int line)
{
	if (err == NULL)
		return -1;
	snprintf(err->file, sizeof err->file, "%s", file);
	err->line = line > 0 ? line : 0;
	if (line > 0)
		return zmp_err_prefix(err, "%s:%d", file, line);
	return zmp_err_prefix(err, "%s", file);
}

int
zmp_err_prefix(zmp_err *err, const char *fmt, ...)
{
	char pre[ZMP_ERR_MAX], old[ZMP_ERR_MAX];
	va_list ap;

	if (err == NULL)
		return -1;
	va_start(ap, fmt);
	vsnprintf(pre, sizeof pre, fmt, ap);
	va_end(ap);
	memcpy(old, err->msg, sizeof old);
	/* a message too long for the buffer is cut, never overrun */
	if (snprintf(err->msg, sizeof err->msg, "%s: %s", pre, old) >= (int)sizeof err->msg)
		err->msg[sizeof err->msg - 1] = '\0';
	return -1;
}

void
zmp_err_clear(zmp_err *err)
{
	if (err != NULL) {
		err->cls = ZMP_OK;
		err->msg[0] = '\0';
		clear_fields(err);
	}
}
