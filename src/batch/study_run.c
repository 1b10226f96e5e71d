/* study_run.c - running a study's cases into their folders (doc/studies.md
 * §3-§4): the folder's owner check, one case under its lock, and every case
 * of a range on this machine's cores with a progress bar.
 */
#include "batch/study_run.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/atomicfile.h"
#include "core/config.h"
#include "core/results.h"
#include "core/sweep.h"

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

/* Does DIR hold anything but what a claim in progress writes? */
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
		        strcmp(e->d_name, "study.cfg") && strncmp(e->d_name, ".study.cfg.", 11);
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

	if (mkdir(dir, 0777) != 0 && errno != EEXIST)
		return zmp_err_set(err, ZMP_EINPUT, "%s: cannot create: %s", dir, strerror(errno));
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

typedef struct run_ctx {
	const zmp_study *s;
	const zmp_config *base;
	const char *dir;
	char hash[20];
	int force, sweep_threads;
	long first, last;
	atomic_long next;
	atomic_long ran, skipped, failed, busy, finished;
	atomic_int sysfail;
	pthread_mutex_t msg_lock;
	int bar;                   /* a progress bar is on stderr */
	mode_t mode;               /* of new files: 0666 less the umask */
} run_ctx;

/* A message about case I on stderr, whole lines only, even from threads. */
static void
case_msg(run_ctx *x, long i, const char *msg)
{
	pthread_mutex_lock(&x->msg_lock);
	fprintf(stderr, "%szmptui: case %ld: %s\n", x->bar ? "\r\033[K" : "", i, msg);
	pthread_mutex_unlock(&x->msg_lock);
}

/* The status a complete case's done marker records: CASE_OK, CASE_FAILED,
 * or -1 when it has none (or one of another study). */
static int
done_status(const char *cdir, const char *hash)
{
	char path[PATH_MAX + 32], line[64], want[64];
	FILE *fp;
	int st = -1;

	snprintf(path, sizeof path, "%s/done", cdir);
	if ((fp = fopen(path, "r")) == NULL)
		return -1;
	if (fgets(line, sizeof line, fp) != NULL) {
		snprintf(want, sizeof want, "ok %s\n", hash);
		if (strcmp(line, want) == 0)
			st = CASE_OK;
		snprintf(want, sizeof want, "failed %s\n", hash);
		if (strcmp(line, want) == 0)
			st = CASE_FAILED;
	}
	fclose(fp);
	if (st >= 0) {
		struct stat sb;
		snprintf(path, sizeof path, "%s/%s", cdir, st == CASE_OK ? "results.json" : "error.txt");
		if (stat(path, &sb) != 0 || sb.st_size == 0)
			st = -1;   /* a marker without its data (doc/studies.md §4) */
	}
	return st;
}

/* ---- a case's files: temporary file, then rename ----------------------
 *
 * No fsync here, unlike atomicfile.h: a case's files are cheap to redo and
 * fsync would cost more than the sweep.  A killed process leaves a case
 * without its done marker (redone); a machine that loses power may leave a
 * marker whose data did not reach the disk, so a marker counts only with a
 * non-empty results.json or error.txt beside it (done_status). */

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

static int
put_text(const char *path, const char *text, mode_t mode, zmp_err *err)
{
	case_file f;

	if (cf_open(&f, path, mode, err) == NULL)
		return -1;
	fputs(text, f.fp);
	return cf_commit(&f, err);
}

/* Sweep C and write its results JSON to PATH.  0, or -1 with ERR. */
static int
sweep_case(run_ctx *x, const zmp_config *c, const char *cfgpath, const char *path,
           zmp_err *err)
{
	zmp_sweep *sw = sweep_new(config_vehicle(c), config_test(c), cfgpath, err);
	zmp_results res;
	char what[256];
	case_file f;
	int rc = -1;

	memset(&res, 0, sizeof res);
	if (sw == NULL)
		return -1;
	if (sweep_run(sw, x->sweep_threads, err) != 0)
		goto out;
	if (sweep_snapshot(sw, &res.baseline) != 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		goto out;
	}
	if (!report_results_finite(&res, what, sizeof what)) {
		zmp_err_set(err, ZMP_ECOMPUTE, "%s", what);
		goto out;
	}
	if (cf_open(&f, path, x->mode, err) == NULL)
		goto out;
	report_results(f.fp, ZMP_FMT_JSON, &res);
	rc = cf_commit(&f, err);
out:
	results_free(&res);
	sweep_free(sw);
	return rc;
}

/* Settings, the case's config, results (or the error), then done.  A
 * failure of the case itself is recorded; one of the folder (ESYSTEM) is
 * not. */
static case_status
compute_case(run_ctx *x, long i, const char *cdir, zmp_err *err)
{
	char cfg[PATH_MAX + 32], path[PATH_MAX + 32], text[ZMP_ERR_MAX + 64];
	zmp_config *c = config_dup(x->base);
	case_file f;
	int rc, failed;

	if (c == NULL) {
		zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		return CASE_SYSTEM;
	}
	snprintf(cfg, sizeof cfg, "%s/config.cfg", cdir);
	snprintf(path, sizeof path, "%s/results.json", cdir);
	rc = study_apply(x->s, i, c, err);
	if (rc == 0) {
		if (cf_open(&f, cfg, x->mode, err) == NULL) {
			config_free(c);
			return CASE_SYSTEM;
		}
		study_write_case_config(f.fp, x->s, x->base, i);
		if (cf_commit(&f, err) != 0) {
			config_free(c);
			return CASE_SYSTEM;
		}
		rc = sweep_case(x, c, cfg, path, err);
	}
	config_free(c);
	if (rc != 0 && err->cls == ZMP_ESYSTEM)
		return CASE_SYSTEM;
	failed = rc != 0;
	snprintf(path, sizeof path, "%s/%s", cdir, failed ? "results.json" : "error.txt");
	unlink(path);   /* what an earlier run (--force) left of the other outcome */
	if (failed) {
		snprintf(path, sizeof path, "%s/error.txt", cdir);
		snprintf(text, sizeof text, "%s\n", err->msg);
		if (put_text(path, text, x->mode, err) != 0)
			return CASE_SYSTEM;
	}
	snprintf(path, sizeof path, "%s/done", cdir);
	snprintf(text, sizeof text, "%s %s\n", failed ? "failed" : "ok", x->hash);
	if (put_text(path, text, x->mode, err) != 0)
		return CASE_SYSTEM;
	return failed ? CASE_FAILED : CASE_OK;
}

/* What a process killed while writing left in CDIR: its temporary files
 * (we hold the case's lock, so no live process is writing them). */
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

/* Case I under its lock: skipped when complete (unless --force) or when
 * another process holds it. */
static case_status
run_case(run_ctx *x, long i, int *skipped, zmp_err *err)
{
	char cdir[PATH_MAX], lock[PATH_MAX + 32];
	int fd, st;

	*skipped = 0;
	study_case_dir(cdir, sizeof cdir, x->dir, i);
	snprintf(lock, sizeof lock, "%s/.lock", cdir);
	if (mkdir(cdir, 0777) != 0 && errno != EEXIST) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot create: %s", cdir, strerror(errno));
		return CASE_SYSTEM;
	}
	fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
	if (fd < 0) {
		zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot open: %s", lock, strerror(errno));
		return CASE_SYSTEM;
	}
	if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
		close(fd);
		return CASE_BUSY;
	}
	st = done_status(cdir, x->hash);
	if (st >= 0 && !x->force) {
		*skipped = 1;
	} else {
		snprintf(lock, sizeof lock, "%s/done", cdir);
		/* from here until the new marker the case is incomplete */
		if (unlink(lock) != 0 && errno != ENOENT) {
			zmp_err_set(err, ZMP_ESYSTEM, "%s: cannot remove: %s", lock, strerror(errno));
			st = CASE_SYSTEM;
		} else {
			remove_leftovers(cdir);
			st = compute_case(x, i, cdir, err);
		}
	}
	close(fd);   /* releases the lock */
	return (case_status)st;
}

/* ---- many cases ---------------------------------------------------------- */

static void *
worker(void *arg)
{
	run_ctx *x = arg;
	long i;
	zmp_err err;
	int skipped;

	while ((i = atomic_fetch_add(&x->next, 1)) <= x->last && !atomic_load(&x->sysfail)) {
		case_status st;
		zmp_err_clear(&err);
		st = run_case(x, i, &skipped, &err);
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
	snprintf(x.hash, sizeof x.hash, "%016llx", (unsigned long long)study_hash(s));
	if ((text = owner_text(s)) == NULL) {
		fputs("zmptui: out of memory\n", stderr);
		return 2;
	}
	zmp_err_clear(&err);
	status = claim_folder(o->output, text, &err);
	free(text);
	if (status != 0)
		return fail(&err);
	pthread_mutex_init(&x.msg_lock, NULL);
	status = run_range(&x, nthreads < 1 ? 1 : nthreads);
	pthread_mutex_destroy(&x.msg_lock);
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
