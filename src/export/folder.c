/* folder.c - the export's target folder: what is allowed, and putting the
 * finished temporary folder in its place (see export.h, "Atomic"). */
#include "export/export_int.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- the target folder ------------------------------------------------ */

int
ex_target_paths(const char *dir, char *path, size_t len, char *parent, size_t plen,
             zmp_err *err)
{
	struct stat st;
	size_t n;
	char tmp[PATH_MAX];

	if (dir == NULL || *dir == '\0')
		return zmp_err_set(err, ZMP_EINPUT, "export: no folder given");
	if (strlen(dir) >= len - 32)
		return zmp_err_set(err, ZMP_EINPUT, "export: folder name too long");
	snprintf(path, len, "%s", dir);
	n = strlen(path);
	while (n > 1 && path[n - 1] == '/')
		path[--n] = '\0';
	if (strcmp(path, "/") == 0 || strcmp(path, ".") == 0 || strcmp(path, "..") == 0 ||
	    (n >= 2 && strcmp(path + n - 2, "/.") == 0) ||
	    (n >= 3 && strcmp(path + n - 3, "/..") == 0))
		return zmp_err_set(err, ZMP_EINPUT, "%s: not a folder the export can replace; "
		                   "name a new folder (e.g. %s/review)", dir,
		                   strcmp(path, "/") == 0 ? "" : path);
	if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode) && stat(path, &st) == 0 &&
	    S_ISDIR(st.st_mode)) {
		if (realpath(path, tmp) == NULL || strlen(tmp) >= len - 32)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
		snprintf(path, len, "%s", tmp);
	}
	snprintf(tmp, sizeof tmp, "%s", path);
	snprintf(parent, plen, "%s", dirname(tmp));
	return 0;
}

/* 1 if folder PATH holds anything, 0 if empty, -1 on error. */
static int
dir_nonempty(const char *path)
{
	DIR *d = opendir(path);
	struct dirent *e;
	int any = 0;

	if (d == NULL)
		return -1;
	while ((e = readdir(d)) != NULL)
		if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
			any = 1;
			break;
		}
	closedir(d);
	return any;
}

int
ex_check_paths(const char *dir, const char *path, const char *parent, int force, zmp_err *err)
{
	struct stat st;
	int ne;

	if (lstat(path, &st) != 0) {
		if (errno != ENOENT)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
		if (stat(parent, &st) != 0 || !S_ISDIR(st.st_mode))
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: the folder %s does not exist",
			                   dir, parent);
		return 0;
	}
	if (!S_ISDIR(st.st_mode))
		return zmp_err_set(err, ZMP_EINPUT, "%s exists and is not a folder", dir);
	ne = dir_nonempty(path);
	if (ne < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
	if (ne && !force)
		return zmp_err_set(err, ZMP_EINPUT,
		    "%s exists and is not empty; force to replace it (--force, or :export! in "
		    "the designer)", dir);
	return ne;
}

int
export_check_target(const char *dir, int force, zmp_err *err)
{
	char path[PATH_MAX], parent[PATH_MAX];

	if (ex_target_paths(dir, path, sizeof path, parent, sizeof parent, err) != 0)
		return -1;
	return ex_check_paths(dir, path, parent, force, err) < 0 ? -1 : 0;
}

static int
rm_one(const char *p, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)st;
	(void)flag;
	(void)ftw;
	return remove(p);
}

void
ex_rm_tree(const char *path)
{
	nftw(path, rm_one, 16, FTW_DEPTH | FTW_PHYS);
}

static void
fsync_dir(const char *path)
{
	int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
	if (fd >= 0) {
		fsync(fd);   /* best effort: the rename is what makes it atomic */
		close(fd);
	}
}

/* ---- the temporary folder --------------------------------------------- */

/* A temporary folder with no .lock older than this was left by a version of
 * zmptui that did not lock (or by a process killed in the microseconds
 * between mkdtemp and the lock): seconds. */
#define STALE_UNLOCKED_S 600

/* Is NAME (an entry of PATH's parent) BASE.tmpXXXXXX, the temporary folder
 * of an export of PATH? */
static int
is_tmp_name(const char *name, const char *base)
{
	size_t n = strlen(base);

	return strncmp(name, base, n) == 0 && strncmp(name + n, ".tmp", 4) == 0 &&
	       strlen(name + n + 4) == 6;
}

/* 1 if the temporary folder T was left behind by a process that is gone:
 * its .lock is not held (flock is released when its holder dies, kill -9
 * included), or it has none and is old. */
static int
is_stale(const char *t)
{
	char lp[PATH_MAX * 2 + 16];
	struct stat st;
	int fd, stale;

	if (lstat(t, &st) != 0 || !S_ISDIR(st.st_mode))
		return 0;
	snprintf(lp, sizeof lp, "%s/.lock", t);
	fd = open(lp, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
	if (fd < 0)
		return errno == ENOENT && time(NULL) - st.st_mtime > STALE_UNLOCKED_S;
	stale = flock(fd, LOCK_EX | LOCK_NB) == 0;
	close(fd);
	return stale;
}

/* Remove the temporary folders that killed exports of PATH left beside it. */
static void
sweep_stale(const char *path)
{
	char pc[PATH_MAX], bc[PATH_MAX], t[PATH_MAX * 2 + 2];
	const char *parent, *base;
	struct dirent *e;
	DIR *d;

	snprintf(pc, sizeof pc, "%s", path);
	snprintf(bc, sizeof bc, "%s", path);
	parent = dirname(pc);
	base = basename(bc);
	if ((d = opendir(parent)) == NULL)
		return;
	while ((e = readdir(d)) != NULL) {
		if (!is_tmp_name(e->d_name, base))
			continue;
		snprintf(t, sizeof t, "%s/%s", parent, e->d_name);
		if (is_stale(t))
			ex_rm_tree(t);
	}
	closedir(d);
}

int
ex_make_tmp(ex *x, const char *dir, const char *path, zmp_err *err)
{
	char lp[PATH_MAX + 32];
	mode_t um;

	x->dir = dir;
	x->lockfd = -1;
	sweep_stale(path);
	snprintf(x->tmp, sizeof x->tmp, "%s.tmpXXXXXX", path);
	if (mkdtemp(x->tmp) == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create a temporary folder "
		                   "beside it: %s", dir, strerror(errno));
	snprintf(lp, sizeof lp, "%s/.lock", x->tmp);
	x->lockfd = open(lp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
	if (x->lockfd < 0 || flock(x->lockfd, LOCK_EX | LOCK_NB) != 0) {
		int e = errno;
		ex_abort_tmp(x);
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create a temporary folder "
		                   "beside it: %s", dir, strerror(e));
	}
	/* mkdtemp makes it 0700; the export should look like any new folder.
	 * umask() can only be read by setting it: set it straight back. */
	um = umask(022);
	umask(um);
	chmod(x->tmp, 0777 & ~um);
	return 0;
}

void
ex_abort_tmp(ex *x)
{
	ex_rm_tree(x->tmp);
	if (x->lockfd >= 0)
		close(x->lockfd);
	x->lockfd = -1;
}

int
ex_seal_tmp(ex *x, zmp_err *err)
{
	char p[PATH_MAX * 2 + 2];
	struct dirent *e;
	DIR *d;
	int rc = 0;

	/* the lock goes first: what is renamed into place is the export alone
	 * (the descriptor keeps the lock until the end, so a concurrent export
	 * of DIR still sees a fresh folder, not a stale one) */
	snprintf(p, sizeof p, "%s/.lock", x->tmp);
	unlink(p);
	if ((d = opendir(x->tmp)) == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", x->dir, strerror(errno));
	while (rc == 0 && (e = readdir(d)) != NULL) {
		int fd;
		if (e->d_name[0] == '.')
			continue;
		snprintf(p, sizeof p, "%s/%s", x->tmp, e->d_name);
		fd = open(p, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
		if (fd < 0 || fsync(fd) != 0)
			rc = zmp_err_set(err, ZMP_ESYSTEM, "%s/%s: cannot write: %s", x->dir,
			                 e->d_name, strerror(errno));
		if (fd >= 0)
			close(fd);
	}
	closedir(d);
	if (rc == 0)
		fsync_dir(x->tmp);
	return rc;
}

/* ---- putting it in place ---------------------------------------------- */

int
ex_commit(ex *x, const char *dir, const char *path, const char *parent, int force, zmp_err *err)
{
	char old[PATH_MAX + 16];
	int st = ex_check_paths(dir, path, parent, force, err);

	if (st < 0)
		return -1;
	if (st == 0) {
		/* absent, or an empty folder: rename() replaces an empty folder */
		if (rename(x->tmp, path) != 0)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(errno));
	} else {
		/* forced over a full folder: old aside, new in, old removed */
		snprintf(old, sizeof old, "%s.oldXXXXXX", path);
		if (mkdtemp(old) == NULL)
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", old, strerror(errno));
		if (rename(path, old) != 0) {
			int e = errno;
			rmdir(old);
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot move it aside: %s", dir,
			                   strerror(e));
		}
		if (rename(x->tmp, path) != 0) {
			int e = errno;
			if (rename(old, path) != 0)
				return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s; the old export is in %s",
				                   dir, strerror(e), old);
			return zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", dir, strerror(e));
		}
		ex_rm_tree(old);
	}
	fsync_dir(parent);
	if (x->lockfd >= 0)
		close(x->lockfd);
	x->lockfd = -1;
	return 0;
}

