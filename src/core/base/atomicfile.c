#include "core/base/atomicfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct atomic_file {
	char *path, *tmp;
	FILE *fp;
	mode_t mode;
};

atomic_file *
atomic_open(const char *path, zmp_err *err)
{
	atomic_file *af = calloc(1, sizeof *af);
	struct stat st;
	int fd;

	if (af == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		return NULL;
	}
	af->path = strdup(path);
	af->tmp = malloc(strlen(path) + 16);
	if (af->path == NULL || af->tmp == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		goto fail;
	}
	if (stat(path, &st) == 0) {
		if (S_ISDIR(st.st_mode)) {
			zmp_err_set(err, ZMP_ESYSTEM, "%s: is a directory", path);
			goto fail;
		}
		af->mode = st.st_mode & 07777;
	} else {
		mode_t um = umask(0);
		umask(um);
		af->mode = 0666 & ~um;
	}
	/* Same folder as the target, so rename() cannot cross file systems. */
	sprintf(af->tmp, "%s.tmpXXXXXX", path);
	fd = mkstemp(af->tmp);
	if (fd < 0) {
		/* where and why: the file is written beside its target and
		 * renamed over it, so the folder must be writable */
		int e = errno;
		const char *slash = strrchr(path, '/');
		int dl = slash == NULL ? 1 : slash == path ? 1 : (int)(slash - path);
		zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create a temporary file in %.*s "
		            "(files are written beside their target, then renamed over it): %s",
		            path, dl, slash == NULL ? "." : path, strerror(e));
		goto fail;
	}
	af->fp = fdopen(fd, "w");
	if (af->fp == NULL) {
		close(fd);
		unlink(af->tmp);
		zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", path, strerror(errno));
		goto fail;
	}
	return af;
fail:
	free(af->path);
	free(af->tmp);
	free(af);
	return NULL;
}

/* After the rename, the folder's entry must reach the disk too, or a crash
 * may bring back the old file (or none) although the new one was synced.
 * Best effort: the file is in place already, and some file systems refuse
 * fsync on a folder (EINVAL), so a failure here is not reported. */
static void
sync_folder(const char *path)
{
	const char *slash = strrchr(path, '/');
	char *dir;
	int fd;

	if (slash == NULL)
		dir = strdup(".");
	else if (slash == path)
		dir = strdup("/");
	else
		dir = strndup(path, (size_t)(slash - path));
	if (dir == NULL)
		return;
	fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
	free(dir);
	if (fd < 0)
		return;
	while (fsync(fd) != 0 && errno == EINTR)
		;
	close(fd);
}

FILE *
atomic_stream(atomic_file *af)
{
	return af->fp;
}

int
atomic_commit(atomic_file *af, zmp_err *err)
{
	int rc = 0, e = 0;

	if (fflush(af->fp) != 0 || ferror(af->fp))
		e = errno ? errno : EIO;
	else if (fchmod(fileno(af->fp), af->mode) != 0 || fsync(fileno(af->fp)) != 0)
		e = errno;
	if (fclose(af->fp) != 0 && e == 0)
		e = errno ? errno : EIO;
	af->fp = NULL;
	if (e == 0 && rename(af->tmp, af->path) != 0)
		e = errno;
	if (e == 0)
		sync_folder(af->path);
	if (e != 0) {
		unlink(af->tmp);
		rc = zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot write: %s", af->path, strerror(e));
	}
	free(af->path);
	free(af->tmp);
	free(af);
	return rc;
}

void
atomic_abort(atomic_file *af)
{
	if (af == NULL)
		return;
	if (af->fp)
		fclose(af->fp);
	unlink(af->tmp);
	free(af->path);
	free(af->tmp);
	free(af);
}
