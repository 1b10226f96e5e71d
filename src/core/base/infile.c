/* infile.c - opening input files without waiting (see infile.h). */
#include "core/base/infile.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

/* Is PATH itself a named pipe in a file system (not a link to a pipe the
 * process already holds, as /dev/stdin and /dev/fd/N are)? */
static int
named_fifo(const char *path)
{
	struct stat l;

	return lstat(path, &l) == 0 && S_ISFIFO(l.st_mode);
}

int
infile_open(const char *path, struct stat *stp, int *e)
{
	struct stat st;
	int fd, fl;

	/* O_NONBLOCK: a FIFO's open returns at once, writer or not; the type is
	 * then checked on what was opened, so it is the same file */
	fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
	if (fd < 0) {
		*e = errno;
		return -1;
	}
	if (fstat(fd, &st) != 0) {
		*e = errno;
		close(fd);
		return -1;
	}
	if (S_ISDIR(st.st_mode))
		*e = EISDIR;
	else if (S_ISFIFO(st.st_mode) && named_fifo(path))
		*e = INFILE_EFIFO;
	else if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
		*e = INFILE_EDEVICE;
	else
		*e = 0;
	/* reads block as usual: a pipe's writer is awaited, EOF ends it */
	if (*e == 0 && ((fl = fcntl(fd, F_GETFL)) < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0))
		*e = errno;
	if (*e != 0) {
		close(fd);
		return -1;
	}
	if (stp != NULL)
		*stp = st;
	return fd;
}

FILE *
infile_fopen(const char *path, int *e)
{
	int fd = infile_open(path, NULL, e);
	FILE *fp;

	if (fd < 0)
		return NULL;
	if ((fp = fdopen(fd, "r")) == NULL) {
		*e = errno;
		close(fd);
	}
	return fp;
}

const char *
infile_strerror(int e)
{
	switch (e) {
	case EISDIR:
		return "it is a directory";
	case INFILE_EDEVICE:
		return "not a regular file (a device?)";
	case INFILE_EFIFO:
		return "not a regular file (a named pipe: reading it would wait for a writer)";
	default:
		return strerror(e);
	}
}
