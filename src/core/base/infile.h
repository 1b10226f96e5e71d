/* infile.h - opening an input file (a config, a measured log, a manoeuvre
 * profile, a study file) so that it can never hang or run the process out
 * of memory (doc/config.md §3).
 *
 * A folder, a device (/dev/zero would be read until memory runs out, a
 * terminal would wait for typing), a socket and a named pipe (FIFO: open()
 * waits for a writer, for ever if there is none) are refused by their type,
 * found without waiting (the open is non-blocking, the check is fstat's).  A
 * pipe that is already open is read: standard input (/dev/stdin), /dev/fd/N,
 * a shell's process substitution "<(generate)"; their size limits are the
 * callers'.
 *
 * Owns: nothing; the descriptor or stream returned is the caller's to close.
 */
#ifndef ZMP_INFILE_H
#define ZMP_INFILE_H

#include <stdio.h>
#include <sys/stat.h>

/* The errno values infile_open() adds for a refused type. */
#define INFILE_EDEVICE ENODEV    /* a device or a socket */
#define INFILE_EFIFO   ESPIPE    /* a named pipe */

/* Open PATH for reading (blocking reads, close-on-exec).  Returns the
 * descriptor, with ST (may be NULL) its fstat, or -1 with *E an errno value:
 * the open's own, EISDIR for a folder, INFILE_EDEVICE, INFILE_EFIFO. */
int infile_open(const char *path, struct stat *st, int *e);

/* The same as a stdio stream ("r"); NULL with *E. */
FILE *infile_fopen(const char *path, int *e);

/* Why E (from infile_open) refuses a file, for "PATH: cannot read it: ...":
 * "it is a directory", "not a regular file (a device?)", "not a regular
 * file (a named pipe: reading it would wait for a writer)", else
 * strerror(E). */
const char *infile_strerror(int e);

#endif
