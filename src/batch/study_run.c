/* study_run.c - running a study's cases into one folder (doc/studies.md
 * §3-§4): the folder's owner check, what the shards already hold, one case
 * under its claim with its record appended to the worker's shard, and every
 * case of a range on this machine's cores with a progress bar.
 */
#include "batch/study_run.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/analysis/analysis.h"
#include "core/base/atomicfile.h"
#include "core/config/config.h"
#include "core/analysis/results.h"
#include "core/analysis/sweep.h"
#include "report/study_shard.h"

static int
fail(const zmp_err *e)
{
	fprintf(stderr, "zmptui: %s\n", e->msg);
	return 2;
}

int
study_parse_range(const char *arg, int dash, long *first, long *last)
{
	char *end;
	long a, b;

	if (*arg < '0' || *arg > '9')
		return -1;
	errno = 0;
	a = strtol(arg, &end, 10);
	if (errno)
		return -1;
	if (!dash) {
		if (*end)
			return -1;
		*first = *last = a;
		return 0;
	}
	if (*end != '-' || end[1] < '0' || end[1] > '9')
		return -1;
	b = strtol(end + 1, &end, 10);
	if (errno || *end || b < a)
		return -1;
	*first = a;
	*last = b;
	return 0;
}

void
study_case_dir(char *buf, size_t len, const char *dir, long i)
{
	snprintf(buf, len, "%s/case-%06ld", dir, i);
}

/* Write TEXT to PATH atomically (atomicfile.h). */
static int
write_file(const char *path, const char *text, zmp_err *err)
{
	atomic_file *af = atomic_open(path, err);

	if (af == NULL)
		return -1;
	if (fputs(text, atomic_stream(af)) == EOF) {
		atomic_abort(af);
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot write: %s", path, strerror(errno));
	}
	return atomic_commit(af, err);
}

/* ---- the folder's owner ------------------------------------------------- */

/* "# hash HEX" then the canonical text: what DIR/study.cfg holds. */
static char *
owner_text(const zmp_study *s)
{
	char *canon = study_canonical(s), *text = NULL;

	if (canon != NULL && asprintf(&text, "# hash %016llx\n%s",
	                              (unsigned long long)study_hash(s), canon) < 0)
		text = NULL;
	free(canon);
	return text;
}

static int is_shard_name(const char *name);

/* Does DIR hold anything but what a claim in progress writes (and what a
 * run that lost the study.cfg would have left: shards, claims)? */
static int
holds_other_files(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int other = 0;

	if (d == NULL)
		return 0;
	while (!other && (e = readdir(d)) != NULL)
		other = strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
		        strcmp(e->d_name, "study.cfg") && strncmp(e->d_name, ".study.cfg.", 11) &&
		        strcmp(e->d_name, "claims") && !is_shard_name(e->d_name);
	closedir(d);
	return other;
}

/* Claim DIR for the study, or find it is already ours.  A folder holding
 * another study's study.cfg, or other files but none, is refused. */
static int
claim_folder(const char *dir, const char *text, zmp_err *err)
{
	char path[PATH_MAX + 32], tmp[PATH_MAX + 32];
	FILE *fp;
	char *have = NULL;
	size_t cap = 0;
	ssize_t n;
	int rc;

	struct stat sb;

	if (mkdir(dir, 0777) != 0 && errno != EEXIST)
		return zmp_err_set(err, ZMP_EINPUT, "%s: cannot create: %s", dir, strerror(errno));
	if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
		return zmp_err_set(err, ZMP_EINPUT, "%s exists and is not a folder: --output DIR "
		                   "takes a folder for the study's results", dir);
	snprintf(path, sizeof path, "%s/study.cfg", dir);
	snprintf(tmp, sizeof tmp, "%s/.study.cfg.%ld", dir, (long)getpid());
	if (access(path, F_OK) != 0 && holds_other_files(dir) && access(path, F_OK) != 0)
		return zmp_err_set(err, ZMP_EINPUT, "%s: not empty and not a study folder (no "
		                   "study.cfg): use another folder", dir);
	if (access(path, F_OK) != 0) {
		/* written aside, then linked in: of two processes claiming an
		 * empty folder one links, the other finds its file */
		if (write_file(tmp, text, err) != 0)
			return -1;
		rc = link(tmp, path);
		unlink(tmp);
		if (rc != 0 && errno != EEXIST)
			return zmp_err_set(err, ZMP_EINPUT, "%s: cannot create: %s", path,
			                   strerror(errno));
		if (rc == 0)
			return 0;
	}
	fp = fopen(path, "r");
	if (fp == NULL)
		return zmp_err_set(err, ZMP_EINPUT, "%s: cannot read: %s", path, strerror(errno));
	n = getdelim(&have, &cap, '\0', fp);
	fclose(fp);
	rc = n >= 0 && strcmp(have, text) == 0;
	free(have);
	if (!rc)
		return zmp_err_set(err, ZMP_EINPUT,
		                   "%s: the folder holds another study's cases (its study.cfg "
		                   "differs from this study's): use another folder", dir);
	return 0;
}

/* ---- one case ------------------------------------------------------------ */

typedef enum { CASE_OK, CASE_FAILED, CASE_BUSY, CASE_SYSTEM } case_status;

/* What the shards say of a case of the range: nothing yet, a complete ok
 * or failed record (the newest), a broken record only. */
enum { DONE_NONE = 0, DONE_OK, DONE_FAILED };

typedef struct seen_shard {
	char *name;
	off_t off;                 /* read up to here: whole lines only */
	long line;
	int have_hdr, skip;        /* skip: a header that is not this run's */
	shard_hdr h;
} seen_shard;

#define BROKEN_SAY 64          /* broken records whose reason is kept */

typedef struct run_ctx {
	const zmp_study *s;
	const zmp_config *base;
	const char *dir;
	uint64_t hash;
	int force, full, critical, sweep_threads;
	long first, last;
	atomic_long next;
	atomic_long ran, skipped, failed, busy, finished;
	atomic_int sysfail;
	pthread_mutex_t msg_lock;
	int bar;                   /* a progress bar is on stderr */
	mode_t mode;               /* of new files: 0666 less the umask */
	int claims;                /* DIR/claims: a byte-range lock per case */
	char host[64];
	/* what the shards hold, for the range (index i - first) */
	atomic_uchar *done;
	unsigned char *brk;        /* a broken record was seen */
	uint64_t *created;         /* of the shard whose record DONE is from */
	pthread_mutex_t scan_lock; /* the three arrays' writers, and SEEN */
	seen_shard *seen;
	int nseen, capseen;
	struct { long i; char *why; } say[BROKEN_SAY];
	int nsay;
} run_ctx;

/* A message about case I on stderr, whole lines only, even from threads. */
static void
case_msg(run_ctx *x, long i, const char *msg)
{
	pthread_mutex_lock(&x->msg_lock);
	fprintf(stderr, "%szmptui: case %ld: %s\n", x->bar ? "\r\033[K" : "", i, msg);
	pthread_mutex_unlock(&x->msg_lock);
}

/* ---- reading the shards: what is complete ------------------------------
 *
 * Every record goes through shard_check(), the check --collect makes, so a
 * case a resumed run skips is one collect shows.  The scan is incremental:
 * each shard is read from where the last scan stopped, whole lines only
 * (a line without its end may be a live writer's, not yet written). */

static void
note_record(run_ctx *x, const seen_shard *sh, long i, int ok, const shard_rec *r,
            const char *why)
{
	long j = i - x->first;

	if (i < x->first || i > x->last)
		return;
	if (!ok) {
		if (!x->brk[j] && x->nsay < BROKEN_SAY &&
		    asprintf(&x->say[x->nsay].why, "its record in %s/%s:%ld is broken (%s)",
		             x->dir, sh->name, sh->line, why) >= 0)
			x->say[x->nsay++].i = i;
		x->brk[j] = 1;
		return;
	}
	if (atomic_load(&x->done[j]) == DONE_NONE || sh->h.created >= x->created[j]) {
		atomic_store(&x->done[j], r->failed ? DONE_FAILED : DONE_OK);
		x->created[j] = sh->h.created;
	}
}

/* Read what shard SH gained since the last scan.  0, or -1 with ERR (a
 * shard of another study). */
static int
scan_one(run_ctx *x, seen_shard *sh, zmp_err *err)
{
	char path[PATH_MAX + 300], why[256];
	char *line = NULL;
	size_t cap = 0;
	ssize_t n;
	FILE *fp;
	int rc = 0;

	snprintf(path, sizeof path, "%s/%s", x->dir, sh->name);
	if (sh->skip || (fp = fopen(path, "r")) == NULL)
		return 0;
	if (fseeko(fp, sh->off, SEEK_SET) != 0)
		goto out;
	while ((n = getline(&line, &cap, fp)) > 0) {
		if (line[n - 1] != '\n') {
			/* a writer's line not yet whole, or a dead one's cut short:
			 * not read past, but said if its case is run again */
			shard_rec r;
			if (sh->have_hdr &&
			    shard_check(x->s, &sh->h, line, (size_t)n, &r, why, sizeof why) != 0 &&
			    r.index >= 0) {
				sh->line++;
				note_record(x, sh, r.index, 0, &r, why);
				sh->line--;
			}
			break;
		}
		if (!sh->have_hdr) {
			int h = shard_parse_header(line, (size_t)n, x->hash, &sh->h, why, sizeof why);
			if (h == -2) {
				rc = zmp_err_set(err, ZMP_EINPUT, "%s: %s: remove it or use another folder",
				                 path, why);
				goto out;
			}
			if (h == -1) {
				fprintf(stderr, "zmptui: %s: left out: %s\n", path, why);
				sh->skip = 1;
				goto out;
			}
			/* a shard of cases run without --critical does not hold
			 * what a run with it asks for, nor the other way round */
			sh->skip = sh->h.critical != x->critical;
			sh->have_hdr = 1;
			sh->line = 1;
			sh->off += n;
			if (sh->skip)
				goto out;
			continue;
		}
		sh->line++;
		sh->off += n;
		/* a case outside the range is another job's: not even checked
		 * (a chunk of a big array reads every shard of the folder) */
		char *end;
		long i = strtol(line, &end, 10);
		if (line[0] >= '0' && line[0] <= '9' && *end == '\t' && (i < x->first || i > x->last))
			continue;
		shard_rec r;
		int ok = n <= SHARD_LINE_MAX &&
		         shard_check(x->s, &sh->h, line, (size_t)n, &r, why, sizeof why) == 0;
		if (n > SHARD_LINE_MAX)
			r.index = -1;
		if (r.index >= 0)
			note_record(x, sh, r.index, ok, &r, why);
	}
out:
	free(line);
	fclose(fp);
	return rc;
}

static int
is_shard_name(const char *name)
{
	size_t n = strlen(name), k = strlen(SHARD_SUFFIX);

	return n > k && strcmp(name + n - k, SHARD_SUFFIX) == 0 && name[0] != '.';
}

/* Every shard of DIR, new ones first added.  Call with scan_lock held. */
static int
scan_shards(run_ctx *x, zmp_err *err)
{
	DIR *d = opendir(x->dir);
	struct dirent *e;
	int k;

	if (d == NULL)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot read: %s", x->dir, strerror(errno));
	while ((e = readdir(d)) != NULL) {
		if (!is_shard_name(e->d_name))
			continue;
		for (k = 0; k < x->nseen && strcmp(x->seen[k].name, e->d_name) != 0; k++)
			;
		if (k < x->nseen)
			continue;
		if (x->nseen == x->capseen) {
			int cap = x->capseen ? 2 * x->capseen : 16;
			seen_shard *p = realloc(x->seen, (size_t)cap * sizeof *p);
			if (p == NULL)
				break;
			x->seen = p;
			x->capseen = cap;
		}
		memset(&x->seen[x->nseen], 0, sizeof x->seen[0]);
		if ((x->seen[x->nseen].name = strdup(e->d_name)) != NULL)
			x->nseen++;
	}
	closedir(d);
	for (k = 0; k < x->nseen; k++)
		if (scan_one(x, &x->seen[k], err) != 0)
			return -1;
	return 0;
}

/* ---- the claims: one byte-range lock per case ----------------------------
 *
 * DIR/claims is never written but one byte per case: a process holds a
 * write lock on byte I (fcntl, F_SETLK) while it runs case I, and writes
 * 'd' there once the case's record is in its shard.  The kernel (or the
 * NFS lock manager) drops a dead process's locks, so a killed job's case is
 * free at once.  The byte is a hint: a process that takes the lock and
 * finds 'd' reads the shards again, and only a record there counts. */

static int
claim(run_ctx *x, long i, short type)
{
	struct flock fl;

	memset(&fl, 0, sizeof fl);
	fl.l_type = type;
	fl.l_whence = SEEK_SET;
	fl.l_start = (off_t)i;
	fl.l_len = 1;
	return fcntl(x->claims, F_SETLK, &fl);
}

/* ---- a case's own folder (--full) ----------------------------------------
 *
 * No fsync, unlike atomicfile.h: a case's files are cheap to redo.  The
 * shard's record, not these files, says whether the case is complete. */

typedef struct case_file {
	char tmp[PATH_MAX + 48];
	const char *path;
	FILE *fp;
} case_file;

static FILE *
cf_open(case_file *f, const char *path, mode_t mode, zmp_err *err)
{
	int fd;

	f->path = path;
	snprintf(f->tmp, sizeof f->tmp, "%s.tmpXXXXXX", path);
	if ((fd = mkstemp(f->tmp)) < 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create a temporary file: %s", path,
		            strerror(errno));
		return NULL;
	}
	fchmod(fd, mode);
	if ((f->fp = fdopen(fd, "w")) == NULL) {
		close(fd);
		unlink(f->tmp);
		zmp_err_set(err, ZMP_ESYSTEM, "%s: %s", path, strerror(errno));
	}
	return f->fp;
}

static int
cf_commit(case_file *f, zmp_err *err)
{
	int bad = fflush(f->fp) != 0 || ferror(f->fp), e = errno;

	if (fclose(f->fp) != 0 && !bad)
		bad = 1, e = errno;
	if (!bad && rename(f->tmp, f->path) != 0)
		bad = 1, e = errno;
	if (bad) {
		unlink(f->tmp);
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot write: %s", f->path, strerror(e));
	}
	return 0;
}

/* What a process killed while writing left in CDIR: its temporary files
 * (we hold the case's claim, so no live process is writing them). */
static void
remove_leftovers(const char *cdir)
{
	DIR *d = opendir(cdir);
	struct dirent *e;
	char path[PATH_MAX + 300];

	if (d == NULL)
		return;
	while ((e = readdir(d)) != NULL)
		if (strstr(e->d_name, ".tmp") != NULL) {
			snprintf(path, sizeof path, "%s/%s", cdir, e->d_name);
			unlink(path);
		}
	closedir(d);
}

/* Does case I's folder hold its outcome (results.json or error.txt)? */
static int
folder_complete(const run_ctx *x, long i)
{
	char cdir[PATH_MAX], path[PATH_MAX + 32];
	struct stat sb;

	study_case_dir(cdir, sizeof cdir, x->dir, i);
	snprintf(path, sizeof path, "%s/results.json", cdir);
	if (stat(path, &sb) == 0 && sb.st_size > 0)
		return 1;
	snprintf(path, sizeof path, "%s/error.txt", cdir);
	return stat(path, &sb) == 0 && sb.st_size > 0;
}

/* ---- a worker's shard ---------------------------------------------------- */

typedef struct shard_out {
	int fd;                    /* -1 until the first record */
	char path[PATH_MAX + 128];
	off_t size;
	shard_buf buf;
	unsigned serial;
} shard_out;

static uint64_t
now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_REALTIME, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* A new shard of a name no other process can have (host, pid, a random
 * word; O_EXCL makes sure), its header in B ahead of the first record. */
static int
shard_create(run_ctx *x, shard_out *o, zmp_err *err)
{
	uint64_t created = now_ns();
	int tries;

	for (tries = 0; tries < 100; tries++) {
		uint64_t r = study_mix64(created ^ ((uint64_t)getpid() << 32) ^
		                         (uint64_t)(uintptr_t)o ^ (uint64_t)tries ^ o->serial++);
		snprintf(o->path, sizeof o->path, "%s/%s-%ld-%016llx%s", x->dir, x->host,
		         (long)getpid(), (unsigned long long)r, SHARD_SUFFIX);
		o->fd = open(o->path, O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, x->mode);
		if (o->fd >= 0 || errno != EEXIST)
			break;
	}
	if (o->fd < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create: %s", o->path,
		                   strerror(errno));
	o->size = 0;
	shard_header(&o->buf, x->hash, x->host, (long)getpid(), created, x->critical);
	return 0;
}

/* B's text to the shard, whole (one write(2) as a rule).  A short write (a
 * full disk) is cut off again, so the shard ends in a whole record. */
static int
shard_put(shard_out *o, zmp_err *err)
{
	size_t done = 0;
	int e = 0;

	if (o->buf.nomem)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	while (done < o->buf.len) {
		ssize_t n = write(o->fd, o->buf.p + done, o->buf.len - done);
		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0) {
			e = n < 0 ? errno : ENOSPC;
			break;
		}
		done += (size_t)n;
	}
	if (e) {
		if (done && ftruncate(o->fd, o->size) != 0) {
			/* the torn tail stays: its checksum tells it (shard_check) */
		}
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot write: %s", o->path, strerror(e));
	}
	o->size += (off_t)o->buf.len;
	return 0;
}

/* Sweep C (and its critical steer with --critical) into RES.  0, or -1
 * with ERR. */
static int
sweep_case(run_ctx *x, const zmp_config *c, const char *cfgpath, zmp_results *res,
           zmp_err *err)
{
	zmp_sweep *sw = sweep_new(config_vehicle(c), config_test(c), cfgpath, err);
	char what[256];
	int rc = -1;

	if (sw == NULL)
		return -1;
	if (sweep_run(sw, x->sweep_threads, err) != 0)
		goto out;
	if (x->critical && analysis_critical(sw, x->sweep_threads, NULL, NULL, NULL, err) != 0)
		goto out;
	if (sweep_snapshot(sw, &res->baseline) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	if (!report_results_finite(res, what, sizeof what)) {
		zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
		goto out;
	}
	rc = 0;
out:
	sweep_free(sw);
	return rc;
}

/* --full: the case's folder, with its config (written first) and then its
 * results JSON or error. */
static int
write_folder(run_ctx *x, long i, const zmp_results *res, const char *error, zmp_err *err)
{
	char cdir[PATH_MAX], path[PATH_MAX + 32], other[PATH_MAX + 32];
	case_file f;

	study_case_dir(cdir, sizeof cdir, x->dir, i);
	snprintf(path, sizeof path, "%s/%s", cdir, error ? "error.txt" : "results.json");
	snprintf(other, sizeof other, "%s/%s", cdir, error ? "results.json" : "error.txt");
	unlink(other);   /* what an earlier run (--force) left of the other outcome */
	if (cf_open(&f, path, x->mode, err) == NULL)
		return -1;
	if (error)
		fprintf(f.fp, "%s\n", error);
	else
		report_results(f.fp, ZMP_FMT_JSON, res);
	return cf_commit(&f, err);
}

/* Settings, sweep, record.  A failure of the case itself is recorded; one
 * of the folder (ESYSTEM) is not. */
static case_status
compute_case(run_ctx *x, shard_out *o, long i, zmp_err *err)
{
	char cdir[PATH_MAX], cfg[PATH_MAX + 32];
	zmp_config *c = config_dup(x->base);
	zmp_results res;
	case_file f;
	int rc, applied, failed;

	memset(&res, 0, sizeof res);
	if (c == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return CASE_SYSTEM;
	}
	rc = study_apply(x->s, i, c, err);
	applied = rc == 0;
	snprintf(cfg, sizeof cfg, "%s", config_path(x->base));
	if (applied && x->full) {
		study_case_dir(cdir, sizeof cdir, x->dir, i);
		snprintf(cfg, sizeof cfg, "%s/config.cfg", cdir);
		if (mkdir(cdir, 0777) != 0 && errno != EEXIST) {
			zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create: %s", cdir, strerror(errno));
			goto system;
		}
		remove_leftovers(cdir);
		if (cf_open(&f, cfg, x->mode, err) == NULL)
			goto system;
		study_write_case_config(f.fp, x->s, x->base, i);
		if (cf_commit(&f, err) != 0)
			goto system;
	}
	if (applied)
		rc = sweep_case(x, c, cfg, &res, err);
	if (rc != 0 && err->cls == ZMP_ESYSTEM)
		goto system;
	failed = rc != 0;
	if (x->full && write_folder(x, i, &res, failed ? err->msg : NULL, err) != 0)
		goto system;
	o->buf.len = 0;
	if (o->fd < 0 && shard_create(x, o, err) != 0)
		goto system;
	shard_record(&o->buf, x->s, i, x->base, applied ? c : NULL,
	             failed ? NULL : &res.baseline.metrics, failed ? err->msg : NULL);
	if (shard_put(o, err) != 0)
		goto system;
	if (pwrite(x->claims, "d", 1, (off_t)i) != 1) {
		/* only a hint for a concurrent process (the record is there) */
	}
	results_free(&res);
	config_free(c);
	return failed ? CASE_FAILED : CASE_OK;
system:
	results_free(&res);
	config_free(c);
	return CASE_SYSTEM;
}

/* Complete in the shards (and, with --full, in its folder)? */
static int
complete(run_ctx *x, long i)
{
	return atomic_load(&x->done[i - x->first]) != DONE_NONE &&
	       (!x->full || folder_complete(x, i));
}

/* Case I under its claim: skipped when complete (unless --force) or when
 * another process holds it. */
static case_status
run_case(run_ctx *x, shard_out *o, long i, int *skipped, zmp_err *err)
{
	char hint = 0;
	case_status st;
	int k;

	*skipped = 0;
	if (!x->force && complete(x, i)) {
		*skipped = 1;
		return atomic_load(&x->done[i - x->first]) == DONE_FAILED ? CASE_FAILED : CASE_OK;
	}
	if (claim(x, i, F_WRLCK) != 0) {
		if (errno == EACCES || errno == EAGAIN)
			return CASE_BUSY;
		zmp_err_set(err, ZMP_ESYSTEM, "%s/claims: cannot lock: %s (doc/studies.md §5: the "
		            "folder's file system needs working locks)", x->dir, strerror(errno));
		return CASE_SYSTEM;
	}
	if (!x->force && pread(x->claims, &hint, 1, (off_t)i) == 1 && hint == 'd') {
		/* another process finished it since our last look */
		pthread_mutex_lock(&x->scan_lock);
		int rc = scan_shards(x, err);
		pthread_mutex_unlock(&x->scan_lock);
		if (rc != 0) {
			claim(x, i, F_UNLCK);
			return CASE_SYSTEM;
		}
		if (complete(x, i)) {
			claim(x, i, F_UNLCK);
			*skipped = 1;
			return atomic_load(&x->done[i - x->first]) == DONE_FAILED ? CASE_FAILED : CASE_OK;
		}
	}
	if (x->brk[i - x->first] && !x->force) {
		const char *why = "its record is broken";
		for (k = 0; k < x->nsay; k++)
			if (x->say[k].i == i)
				why = x->say[k].why;
		pthread_mutex_lock(&x->msg_lock);
		fprintf(stderr, "%szmptui: case %ld: %s: run again\n", x->bar ? "\r\033[K" : "", i,
		        why);
		pthread_mutex_unlock(&x->msg_lock);
	}
	st = compute_case(x, o, i, err);
	if (st != CASE_SYSTEM) {
		pthread_mutex_lock(&x->scan_lock);
		atomic_store(&x->done[i - x->first], st == CASE_FAILED ? DONE_FAILED : DONE_OK);
		x->created[i - x->first] = UINT64_MAX;   /* ours: the newest */
		pthread_mutex_unlock(&x->scan_lock);
	}
	claim(x, i, F_UNLCK);
	return st;
}

/* ---- many cases ---------------------------------------------------------- */

static void *
worker(void *arg)
{
	run_ctx *x = arg;
	long i;
	zmp_err err;
	int skipped;
	shard_out o;

	memset(&o, 0, sizeof o);
	o.fd = -1;   /* made with the worker's first record: no empty shards */
	while ((i = atomic_fetch_add(&x->next, 1)) <= x->last && !atomic_load(&x->sysfail)) {
		case_status st;
		zmp_err_clear(&err);
		st = run_case(x, &o, i, &skipped, &err);
		if (st == CASE_SYSTEM) {
			/* the folder is unusable (disk full, permissions): stop */
			case_msg(x, i, err.msg);
			atomic_store(&x->sysfail, 1);
		} else if (st == CASE_BUSY) {
			atomic_fetch_add(&x->busy, 1);
		} else {
			if (st == CASE_FAILED) {
				atomic_fetch_add(&x->failed, 1);
				if (!skipped)
					case_msg(x, i, err.msg);
			}
			atomic_fetch_add(skipped ? &x->skipped : &x->ran, 1);
		}
		atomic_fetch_add(&x->finished, 1);
	}
	if (o.fd >= 0)
		close(o.fd);
	shard_buf_free(&o.buf);
	return NULL;
}

static void
draw_bar(run_ctx *x, long total)
{
	long done = atomic_load(&x->finished), w = 30, f = total ? done * w / total : w, k;
	char bar[64];

	for (k = 0; k < w; k++)
		bar[k] = k < f ? '#' : '.';
	bar[w] = '\0';
	pthread_mutex_lock(&x->msg_lock);
	fprintf(stderr, "\rstudy [%s] %ld/%ld cases, %ld failed", bar, done, total,
	        (long)atomic_load(&x->failed));
	fflush(stderr);
	pthread_mutex_unlock(&x->msg_lock);
}

/* Cases FIRST..LAST on NTHREADS: workers take the next case from a shared
 * counter; a case's own sweep gets the threads no case needs. */
static int
run_range(run_ctx *x, int nthreads)
{
	long total = x->last - x->first + 1;
	int nw = nthreads < total ? nthreads : (int)total, w, started = 0;
	pthread_t *tid = calloc((size_t)nw, sizeof *tid);
	struct timespec tick = { 0, 100 * 1000 * 1000 };

	if (tid == NULL) {
		fputs("zmptui: out of memory\n", stderr);
		return 2;
	}
	x->sweep_threads = nthreads / nw > 0 ? nthreads / nw : 1;
	atomic_store(&x->next, x->first);
	x->bar = total > 1 && isatty(STDERR_FILENO);
	for (w = 0; w < nw; w++, started++)
		if (pthread_create(&tid[w], NULL, worker, x) != 0)
			break;
	if (started == 0)
		worker(x);   /* no thread could start: run them here */
	while (x->bar && atomic_load(&x->finished) < total && !atomic_load(&x->sysfail)) {
		draw_bar(x, total);
		nanosleep(&tick, NULL);
	}
	for (w = 0; w < started; w++)
		pthread_join(tid[w], NULL);
	free(tid);
	if (x->bar) {
		draw_bar(x, total);
		fputc('\n', stderr);
	}
	if (atomic_load(&x->sysfail))
		return 2;
	if (total > 1 || atomic_load(&x->busy))
		fprintf(stderr, "zmptui: %s: cases %ld-%ld: %ld run, %ld already complete, "
		        "%ld failed, %ld left to another process\n", x->dir, x->first, x->last,
		        (long)atomic_load(&x->ran), (long)atomic_load(&x->skipped),
		        (long)atomic_load(&x->failed), (long)atomic_load(&x->busy));
	return atomic_load(&x->failed) ? 1 : 0;
}

/* ---- front: --list, running ------------------------------------------- */

static int
list_cases(const zmp_study *s)
{
	char text[128];
	long i;
	int k;

	for (i = 0; i < study_ncases(s); i++) {
		printf("%ld", i);
		for (k = 0; k < study_nkeys(s); k++)
			if (study_case_text(s, i, k, text, sizeof text) == 1)
				printf("\t%s=%s", study_key(s, k), text);
		putchar('\n');
	}
	if (fflush(stdout) != 0 || ferror(stdout)) {
		fprintf(stderr, "zmptui: standard output: cannot write: %s\n", strerror(errno));
		return 2;
	}
	return 0;
}

/* The claims file, the host's name for shard names, and a first read of
 * every shard: what is complete.  0, or -1 with ERR. */
static int
open_run(run_ctx *x, zmp_err *err)
{
	char path[PATH_MAX + 32];
	size_t n = (size_t)(x->last - x->first + 1), k;

	x->claims = -1;
	pthread_mutex_init(&x->scan_lock, NULL);
	if (gethostname(x->host, sizeof x->host - 1) != 0 || !x->host[0])
		strcpy(x->host, "host");
	x->host[sizeof x->host - 1] = '\0';
	for (k = 0; x->host[k]; k++)
		if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._",
		            x->host[k]))
			x->host[k] = '_';   /* a name safe in any file system and shell */
	x->done = calloc(n, sizeof *x->done);
	x->brk = calloc(n, 1);
	x->created = calloc(n, sizeof *x->created);
	if (!x->done || !x->brk || !x->created)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	snprintf(path, sizeof path, "%s/claims", x->dir);
	x->claims = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
	if (x->claims < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot open: %s", path, strerror(errno));
	return scan_shards(x, err);
}

static void
close_run(run_ctx *x)
{
	int k;

	if (x->claims >= 0)
		close(x->claims);
	for (k = 0; k < x->nseen; k++)
		free(x->seen[k].name);
	for (k = 0; k < x->nsay; k++)
		free(x->say[k].why);
	free(x->seen);
	free(x->done);
	free(x->brk);
	free(x->created);
	pthread_mutex_destroy(&x->scan_lock);
}

static int
run_cases(const study_options *o, const zmp_study *s, const zmp_config *base)
{
	run_ctx x;
	char *text;
	zmp_err err;
	int nthreads = o->nthreads > 0 ? o->nthreads : (int)sysconf(_SC_NPROCESSORS_ONLN);
	int status;

	memset(&x, 0, sizeof x);
	x.s = s;
	x.base = base;
	x.dir = o->output;
	x.force = o->force;
	x.mode = umask(022);   /* read once, before any thread */
	umask(x.mode);
	x.mode = 0666 & ~x.mode;
	x.first = o->have_range ? o->first : 0;
	x.last = o->have_range ? o->last : study_ncases(s) - 1;
	if (x.first >= study_ncases(s)) {
		fprintf(stderr, "zmptui: %s: case %ld: the study has cases 0-%ld\n",
		        study_path(s), x.first, study_ncases(s) - 1);
		return 2;
	}
	if (x.last >= study_ncases(s))
		x.last = study_ncases(s) - 1;   /* the last chunk of an array may be short */
	if (strlen(o->output) > PATH_MAX - 64) {
		fprintf(stderr, "zmptui: --output: the folder's name is too long\n");
		return 2;
	}
	x.hash = study_hash(s);
	x.full = o->full || study_keep_full(s);
	x.critical = o->critical;
	if ((text = owner_text(s)) == NULL) {
		fputs("zmptui: out of memory\n", stderr);
		return 2;
	}
	zmp_err_clear(&err);
	status = claim_folder(o->output, text, &err);
	free(text);
	if (status != 0)
		return fail(&err);
	status = open_run(&x, &err);
	if (status == 0) {
		pthread_mutex_init(&x.msg_lock, NULL);
		status = run_range(&x, nthreads < 1 ? 1 : nthreads);
		pthread_mutex_destroy(&x.msg_lock);
	} else
		status = fail(&err);
	close_run(&x);
	return status;
}

int
study_main(const study_options *o)
{
	zmp_study *s;
	zmp_config *base = NULL;
	zmp_err err;
	int status;

	zmp_err_clear(&err);
	if (o->collect)
		return study_collect(o);
	if ((s = study_load(o->study, &err)) == NULL)
		return fail(&err);
	base = config_load(study_base_path(s), &err);
	if (base == NULL) {
		zmp_err_prefix(&err, "%s: base", study_path(s));
		status = fail(&err);
	} else if (study_resolve(s, base, &err) != 0)
		status = fail(&err);
	else if (o->list)
		status = list_cases(s);
	else
		status = run_cases(o, s, base);
	config_free(base);
	study_free(s);
	return status;
}
