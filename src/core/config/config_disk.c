/* config_disk.c - a configuration's files on disk.
 *
 * Reading a file whole (regular files and pipes only, at most
 * ZMP_CFG_FILE_MAX), following includes (resolution against the including
 * file's folder, depth, cycles: doc/config.md section 3), recording what a
 * file held so that a save over someone else's changes is refused, and the
 * atomic write a save ends with (doc/config.md section 5).
 */
#define _XOPEN_SOURCE 700

#include "core/base/atomicfile.h"
#include "core/config/config_int.h"
#include "core/base/infile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct loadctx {
	zmp_config *c;
	char *stack[ZMP_CFG_INCLUDE_DEPTH + 2];  /* realpaths of the include chain */
	int depth;
} loadctx;

int
cfg_add_file(zmp_config *c, const char *name)
{
	char **nf = realloc(c->files, (size_t)(c->nfiles + 1) * sizeof *nf);

	if (nf == NULL)
		return -1;
	c->files = nf;
	if ((c->files[c->nfiles] = strdup(name)) == NULL)
		return -1;
	return c->nfiles++;
}

/* Read PATH whole; returns 0 or an errno value (infile_open()'s: EISDIR
 * for folders, ENODEV for devices, ESPIPE for named pipes; EFBIG past
 * ZMP_CFG_FILE_MAX).  STP
 * (may be NULL) receives the fstat of what was read, so the metadata and
 * the bytes are of the same file even if PATH is replaced meanwhile. */
int
cfg_slurp(const char *path, char **data, size_t *len, struct stat *stp)
{
	struct stat st;
	char *buf = NULL;
	size_t n = 0, cap = 0;
	int e;
	/* folders, devices and named pipes refused by type (core/base/infile.h);
	 * open pipes are fine ("--load <(generate)"): the size limit stops an
	 * endless one */
	int fd = infile_open(path, &st, &e);

	if (fd < 0)
		return e;
	if (S_ISREG(st.st_mode) && st.st_size > ZMP_CFG_FILE_MAX) {
		close(fd);
		return EFBIG;
	}
	for (;;) {
		ssize_t r;
		if (n > (size_t)ZMP_CFG_FILE_MAX) {
			free(buf);
			close(fd);
			return EFBIG;
		}
		if (n == cap) {
			size_t ncap = cap ? 2 * cap : 8192;
			char *nb = realloc(buf, ncap + 1);
			if (nb == NULL) {
				free(buf);
				close(fd);
				return ENOMEM;
			}
			buf = nb;
			cap = ncap;
		}
		r = read(fd, buf + n, cap - n);
		if (r < 0) {
			if (errno == EINTR)
				continue;
			e = errno;
			free(buf);
			close(fd);
			return e;
		}
		if (r == 0)
			break;
		n += (size_t)r;
	}
	close(fd);
	buf[n] = '\0';
	*data = buf;
	*len = n;
	if (stp != NULL)
		*stp = st;
	return 0;
}

/* ---- what is on disk ---------------------------------------------------------- */

/* 64-bit FNV-1a of LEN bytes: change detection, not security. */
static uint64_t
cfg_hash(const char *p, size_t len)
{
	uint64_t h = 1469598103934665603ull;
	size_t i;

	for (i = 0; i < len; i++) {
		h ^= (unsigned char)p[i];
		h *= 1099511628211ull;
	}
	return h;
}

void
cfg_disk_record(cfg_diskstate *ds, const struct stat *st, const char *text, size_t len)
{
	memset(ds, 0, sizeof *ds);
	ds->valid = S_ISREG(st->st_mode);   /* a pipe cannot be read again */
	ds->dev = st->st_dev;
	ds->ino = st->st_ino;
	ds->size = st->st_size;
	ds->mtim = st->st_mtim;
	ds->hash = cfg_hash(text, len);
}

void
cfg_disk_written(cfg_diskstate *ds, const char *path, const char *text, size_t len)
{
	struct stat st;

	if (stat(path, &st) == 0) {
		cfg_disk_record(ds, &st, text, len);
	} else {
		/* Written, yet gone already: no reference (nothing to compare). */
		memset(ds, 0, sizeof *ds);
	}
}

int
cfg_disk_changed(const cfg_diskstate *ds, const char *path, zmp_err *err)
{
	struct stat st;
	char *data = NULL;
	size_t len = 0;
	int e, changed;

	if (!ds->valid)
		return 0;
	if (stat(path, &st) != 0) {
		if (errno == ENOENT)
			return 0;   /* removed: writing it back loses nothing */
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot examine it: %s", path,
		                   strerror(errno));
	}
	e = cfg_slurp(path, &data, &len, &st);
	if (e == 0) {
		/* The bytes decide: a touch, or a copy of the same text, is no change;
		 * a rewrite within the mtime's granularity is. */
		changed = (off_t)len != ds->size || cfg_hash(data, len) != ds->hash;
		free(data);
	} else if (e == ENOENT) {
		return 0;
	} else {
		/* Unreadable now (permissions?): the metadata is all there is. */
		changed = st.st_dev != ds->dev || st.st_ino != ds->ino || st.st_size != ds->size
		    || st.st_mtim.tv_sec != ds->mtim.tv_sec
		    || st.st_mtim.tv_nsec != ds->mtim.tv_nsec;
	}
	if (changed)
		zmp_err_set(err, ZMP_ECHANGED, "%s: not saved: the file changed on disk since "
		            "it was loaded", path);
	return changed;
}

int
config_changed_on_disk(const zmp_config *c, zmp_err *err)
{
	if (c->real == NULL)
		return 0;   /* from a string: no file of its own */
	return cfg_disk_changed(&c->disk, c->path, err);
}

/* "PATH: cannot ...": load_include relies on the ": cannot" after PATH. */
int
cfg_slurp_error(zmp_err *err, const char *path, int e)
{
	switch (e) {
	case EISDIR:
	case INFILE_EDEVICE:
	case INFILE_EFIFO:
		zmp_err_set(err, ZMP_ESYSTEM, "cannot read it: %s", infile_strerror(e));
		break;
	case EFBIG:
		zmp_err_set(err, ZMP_ESYSTEM, "cannot read it: larger than %ld MiB "
		            "(not a configuration file?)", ZMP_CFG_FILE_MAX >> 20);
		break;
	default:
		zmp_err_set(err, ZMP_ESYSTEM, "cannot open it: %s", strerror(e));
		break;
	}
	return zmp_err_at(err, path, 0);   /* the file as a whole */
}

char *
cfg_dir_of(const char *path)
{
	const char *slash = strrchr(path, '/');
	char *d;

	if (slash == NULL)
		return strdup(".");
	if (slash == path)
		return strdup("/");
	d = malloc((size_t)(slash - path) + 1);
	if (d != NULL) {
		memcpy(d, path, (size_t)(slash - path));
		d[slash - path] = '\0';
	}
	return d;
}

static char *
join_path(const char *dir, const char *rel)
{
	size_t a, b;
	char *p;

	if (rel[0] == '/' || dir == NULL || dir[0] == '\0' || strcmp(dir, ".") == 0)
		return strdup(rel);
	a = strlen(dir);
	b = strlen(rel);
	p = malloc(a + b + 2);
	if (p != NULL) {
		memcpy(p, dir, a);
		p[a] = '/';
		memcpy(p + a + 1, rel, b + 1);
	}
	return p;
}

static int load_chain(loadctx *lc, const char *path, valset *out, zmp_err *err);

static int inc_err(zmp_err *err, zmp_errclass cls, const char *fname, int line,
                   const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/* "FNAME:LINE: include: " + the message, the key and place as data. */
static int
inc_err(zmp_err *err, zmp_errclass cls, const char *fname, int line, const char *fmt, ...)
{
	char what[ZMP_ERR_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	zmp_err_key(err, cls, "include", "%s", what);
	return zmp_err_at(err, fname, line);
}

/* Follow INC of file FNAME (folder DIR) into BASE.  PATH_OUT/REAL_OUT, when
 * non-NULL, receive the opened and the real path. */
static int
load_include(loadctx *lc, const incinfo *inc, const char *fname, const char *dir,
             valset *base, char **path_out, char **real_out, zmp_err *err)
{
	char *path, *real;
	int i, rc;

	if (lc->depth + 1 > ZMP_CFG_INCLUDE_DEPTH)
		return inc_err(err, ZMP_EINPUT, fname, inc->line,
		    "includes nested deeper than %d files", ZMP_CFG_INCLUDE_DEPTH);
	path = join_path(dir, inc->value);
	if (path == NULL)
		return inc_err(err, ZMP_ESYSTEM, fname, inc->line, "out of memory");
	real = realpath(path, NULL);
	if (real == NULL) {
		rc = inc_err(err, ZMP_ESYSTEM, fname, inc->line, "cannot open '%s': %s", path,
		             strerror(errno));
		free(path);
		return rc;
	}
	for (i = 0; i <= lc->depth; i++) {
		if (lc->stack[i] != NULL && strcmp(lc->stack[i], real) == 0) {
			rc = inc_err(err, ZMP_EINPUT, fname, inc->line,
			    "include cycle: '%s' is already being read", path);
			free(path);
			free(real);
			return rc;
		}
	}
	lc->depth++;
	lc->stack[lc->depth] = real;
	rc = load_chain(lc, path, base, err);
	if (rc != 0 && err != NULL && err->cls == ZMP_ESYSTEM && err->line == 0
	    && strcmp(err->file, path) == 0) {
		/* The included file itself could not be read (the error is about
		 * the file as a whole, cfg_slurp_error): blame the include line. */
		zmp_err_prefix(err, "include");
		snprintf(err->key, sizeof err->key, "include");
		zmp_err_at(err, fname, inc->line);
	}
	lc->stack[lc->depth] = NULL;
	lc->depth--;
	if (rc == 0 && path_out != NULL) {
		*path_out = path;
		*real_out = real;
	} else {
		free(path);
		free(real);
	}
	return rc;
}

/* Read PATH and what it includes, merged, into OUT (an included file). */
static int
load_chain(loadctx *lc, const char *path, valset *out, zmp_err *err)
{
	char *data = NULL, *dir = NULL;
	size_t len;
	valset *layer = NULL, *base = NULL;
	incinfo inc;
	int e, idx, bad = 0, rc = -1;

	memset(&inc, 0, sizeof inc);
	e = cfg_slurp(path, &data, &len, NULL);
	if (e != 0)
		return cfg_slurp_error(err, path, e);
	idx = cfg_add_file(lc->c, path);
	layer = calloc(1, sizeof *layer);
	base = calloc(1, sizeof *base);
	dir = cfg_dir_of(path);
	if (idx < 0 || layer == NULL || base == NULL || dir == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
		goto out;
	}
	if (cfg_parse_text(data, len, path, idx, layer, &inc, NULL, NULL, NULL, NULL, err) != 0)
		goto out;
	if (inc.present && load_include(lc, &inc, path, dir, base, NULL, NULL, err) != 0)
		goto out;
	rc = cfg_overlay(out, base, layer, &bad);
	if (rc == -2)
		zmp_err_set(err, ZMP_ESYSTEM, "%s: out of memory", path);
	else if (rc != 0)
		zmp_err_set(err, ZMP_EINPUT, "%s:%d: [payload %s]: more than %d payloads",
		            path, layer->pay[bad].sec.line, layer->pay[bad].name,
		            ZMP_MAX_PAYLOADS);
	rc = rc == 0 ? 0 : -1;
out:
	free(inc.value);
	free(data);
	free(dir);
	if (layer != NULL)
		cfg_valset_free(layer);
	if (base != NULL)
		cfg_valset_free(base);
	free(layer);
	free(base);
	return rc;
}

int
cfg_load_include(zmp_config *c, const char *stack0, const incinfo *inc,
                 const char *fname, const char *dir, valset *base,
                 char **path_out, char **real_out, zmp_err *err)
{
	loadctx lc;

	memset(&lc, 0, sizeof lc);
	lc.c = c;
	lc.stack[0] = (char *)stack0;   /* only compared, never freed here */
	return load_include(&lc, inc, fname, dir, base, path_out, real_out, err);
}

/* ---- atomic write --------------------------------------------------------------- */

int
cfg_write_atomic(const char *path, const char *text, size_t len, zmp_err *err)
{
	/* Through a symlink: replace the file it points at, not the link. */
	char *real = realpath(path, NULL);
	atomic_file *af = atomic_open(real ? real : path, err);
	int rc;

	free(real);
	if (af == NULL)
		return -1;
	if (len > 0 && fwrite(text, 1, len, atomic_stream(af)) != len) {
		atomic_abort(af);
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot write: %s", path, strerror(errno));
	}
	rc = atomic_commit(af, err);
	return rc;
}
