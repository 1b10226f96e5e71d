/* launch.c - tui_run() for the batch binary: hand over to the designer.
 *
 * zmptui itself links no terminal library: the designer (ncurses + GNU
 * Readline) is its own program, zmptui-designer, installed in
 * $(pkglibexecdir) as git and other tools install their helpers.  A batch
 * run, the scripts' and CI's case, then loads only the libraries it uses,
 * which is most of what a whole-process run costs (doc/architecture.md §1).
 * Without --batch, main.c calls tui_run() as it would in the designer, and
 * this tui_run() replaces the process by the designer with the same
 * options, so the pid, the terminal and the exit status are the designer's.
 *
 * Where it is looked for, first found: $ZMPTUI_DESIGNER; beside this binary
 * (a build tree); $(pkglibexecdir).
 */
#include "tui/tui.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef ZMP_PKGLIBEXECDIR
#define ZMP_PKGLIBEXECDIR "/usr/local/libexec/zmptui"
#endif

#define DESIGNER "zmptui-designer"

/* Beside /proc/self/exe, if that file exists; 0 or -1. */
static int
beside_self(char *buf, size_t len)
{
	char self[PATH_MAX];
	ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
	char *slash;

	if (n <= 0)
		return -1;
	self[n] = '\0';
	slash = strrchr(self, '/');
	if (slash == NULL)
		return -1;
	*slash = '\0';
	if (snprintf(buf, len, "%s/%s", self, DESIGNER) >= (int)len)
		return -1;
	return access(buf, X_OK) == 0 ? 0 : -1;
}

int
tui_run(const zmp_tui_options *o)
{
	char path[PATH_MAX], jobs[32];
	const char *argv[12];
	const char *env = getenv("ZMPTUI_DESIGNER");
	int n = 0;

	if (env != NULL && env[0] != '\0')
		snprintf(path, sizeof path, "%s", env);
	else if (beside_self(path, sizeof path) != 0)
		snprintf(path, sizeof path, "%s/%s", ZMP_PKGLIBEXECDIR, DESIGNER);
	argv[n++] = "zmptui";
	/* The designer opens the bundled example and its variant when no
	 * --load is given, so --load goes over only when it was given. */
	if (o->no_variant_default && o->load != NULL) {
		argv[n++] = "--load";
		argv[n++] = o->load;
	}
	if (o->variant != NULL) {
		argv[n++] = "--variant";
		argv[n++] = o->variant;
	}
	if (o->ascii)
		argv[n++] = "--ascii";
	if (o->nthreads > 0) {
		snprintf(jobs, sizeof jobs, "%d", o->nthreads);
		argv[n++] = "-j";
		argv[n++] = jobs;
	}
	argv[n] = NULL;
	fflush(NULL);
	execv(path, (char *const *)argv);
	fprintf(stderr, "zmptui: cannot start the designer %s: %s (--batch works without it; "
	        "ZMPTUI_DESIGNER names another)\n", path, strerror(errno));
	return 2;
}
