/* atomicfile.h - write a file so that readers see the old or the new
 * content, never half of it: a temporary file in the same folder, fsync,
 * then rename() over the target, then fsync of the folder (best effort) so
 * the new name survives a crash.  The target's permission bits are kept
 * (new files get 0666 & ~umask).  A full disk or a file-size limit (EFBIG,
 * when SIGXFSZ is ignored) shows up as a failed commit: the target stays as
 * it was and the temporary file is removed.
 *
 * Owns: an atomic_file (its FILE, its temporary path) from atomic_open()
 * until atomic_commit() or atomic_abort(), either of which frees it and
 * closes the stream; after a failed commit the temporary file is removed and
 * the target is untouched.
 */
#ifndef ZMP_ATOMICFILE_H
#define ZMP_ATOMICFILE_H

#include <stdio.h>

#include "core/base/err.h"

typedef struct atomic_file atomic_file;

atomic_file *atomic_open(const char *path, zmp_err *err);
FILE *atomic_stream(atomic_file *af);
int atomic_commit(atomic_file *af, zmp_err *err);
void atomic_abort(atomic_file *af);

#endif
