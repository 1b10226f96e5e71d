#include "core/base/datadir.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef ZMP_PKGDATADIR
#define ZMP_PKGDATADIR "/usr/local/share/zmptui"
#endif

static int
is_dir(const char *p)
{
	struct stat st;

	return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* Running from the build tree: the executable sits in the top build folder
 * (or libtool's .libs); then the examples are the source tree's. */
static int
in_build_tree(void)
{
#if defined(ZMP_BUILDDIR)
	char exe[PATH_MAX], bd[PATH_MAX];
	ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	char *slash;

	if (n <= 0)
		return 0;
	exe[n] = '\0';
	slash = strrchr(exe, '/');
	if (slash == NULL)
		return 0;
	*slash = '\0';
	if (realpath(ZMP_BUILDDIR, bd) == NULL)
		return 0;
	return strcmp(exe, bd) == 0 ||
	       (strncmp(exe, bd, strlen(bd)) == 0 && strcmp(exe + strlen(bd), "/tests") == 0);
#else
	return 0;
#endif
}

/* The data folder (…/share/zmptui); 0 or -1 if none exists. */
static int
zmp_datadir(char *buf, size_t len)
{
	const char *env = getenv("ZMPTUI_DATADIR");

	if (env != NULL && *env != '\0') {
		snprintf(buf, len, "%s", env);
		return is_dir(buf) ? 0 : -1;
	}
#if defined(ZMP_SRCDIR)
	if (in_build_tree()) {
		snprintf(buf, len, "%s/share/zmptui", ZMP_SRCDIR);
		if (is_dir(buf))
			return 0;
	}
#endif
	snprintf(buf, len, "%s", ZMP_PKGDATADIR);
	return is_dir(buf) ? 0 : -1;
}

int
zmp_example_path(const char *name, char *buf, size_t len)
{
	char dir[PATH_MAX];

	if (zmp_datadir(dir, sizeof dir) != 0)
		return -1;
	if ((size_t)snprintf(buf, len, "%s/examples/%s", dir, name) >= len)
		return -1;
	return access(buf, R_OK) == 0 ? 0 : -1;
}
