#include "core/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int
zmp_err_set(zmp_err *err, zmp_errclass cls, const char *fmt, ...)
{
	va_list ap;

	if (err == NULL)
		return -1;
	err->cls = cls;
	va_start(ap, fmt);
	vsnprintf(err->msg, sizeof err->msg, fmt, ap);
	va_end(ap);
	return -1;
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
	}
}
