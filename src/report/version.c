/* version.c - see version.h. */
#include "report/version.h"

#ifndef PACKAGE_VERSION
#define PACKAGE_VERSION "unknown"
#endif

const char *
report_version(void)
{
	return PACKAGE_VERSION;
}
