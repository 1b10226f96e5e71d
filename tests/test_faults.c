/* test_faults.c - the core under faults: a full disk (a file-size limit, as
 * root too), a folder that is not writable, absurd or non-finite parameter
 * sets handed to the API directly, work bounds, cancellation.
 */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "core/base/atomicfile.h"
#include "core/config/config.h"
#include "core/analysis/sweep.h"

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

/* CHECK with what was seen */
#define CHECK_MSG(cond, ...) do { check_count++; if (!(cond)) { check_failures++; \
	fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond); \
	fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); } } while (0)

static char tmpdir[4096];

static void
rm_rf(const char *dir)
{
	char cmd[8192];

	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "cannot remove %s\n", dir);
}

static char *
slurp(const char *path)
{
	FILE *fp = fopen(path, "rb");
	char *buf;
	long n;

	if (fp == NULL)
		return NULL;
	fseek(fp, 0, SEEK_END);
	n = ftell(fp);
	rewind(fp);
	buf = malloc((size_t)n + 1);
	if (buf == NULL || fread(buf, 1, (size_t)n, fp) != (size_t)n) {
		free(buf);
		fclose(fp);
		return NULL;
	}
	buf[n] = '\0';
	fclose(fp);
	return buf;
}

/* No "*.tmp*" leftovers of the atomic writer in DIR. */
static int
no_temp_files(const char *dir)
{
	char cmd[8192];

	snprintf(cmd, sizeof cmd, "ls -a '%s' | grep -q '\\.tmp'", dir);
	return system(cmd) != 0;
}

static void
copy_file(const char *from, const char *to)
{
	char *s = slurp(from);
	FILE *fp = fopen(to, "wb");

	CHECK(s != NULL && fp != NULL);
	if (s && fp)
		fputs(s, fp);
	if (fp)
		fclose(fp);
	free(s);
}

/* A save into a file-size limit: EFBIG (SIGXFSZ ignored), an error, the
 * original intact, no temporary file left. */
static void
test_save_full_disk(void)
{
	char path[4200], *before, *after;
	zmp_config *c;
	zmp_err err;
	struct rlimit old, lim;
	int rc;

	snprintf(path, sizeof path, "%s/truck.cfg", tmpdir);
	copy_file(ZMP_SRCDIR "/share/zmptui/examples/gmc2500-unladen.cfg", path);
	c = config_load(path, &err);
	CHECK_MSG(c != NULL, "%s", err.msg);
	if (c == NULL)
		return;
	before = slurp(path);
	/* grow the file past the limit: a long name */
	{
		char name[200];
		memset(name, 'N', sizeof name - 1);
		name[sizeof name - 1] = '\0';
		CHECK(config_set(c, "name", name, &err) == 0);
	}
	signal(SIGXFSZ, SIG_IGN);
	CHECK(getrlimit(RLIMIT_FSIZE, &old) == 0);
	lim = old;
	lim.rlim_cur = 1024;   /* the example is ~2.5 KiB */
	CHECK(setrlimit(RLIMIT_FSIZE, &lim) == 0);
	rc = config_save(c, NULL, &err);
	setrlimit(RLIMIT_FSIZE, &old);
	signal(SIGXFSZ, SIG_DFL);
	CHECK(rc != 0);
	CHECK_MSG(strstr(err.msg, "truck.cfg") != NULL && strstr(err.msg, "File too large") != NULL,
	          "message: %s", err.msg);
	CHECK(err.cls == ZMP_ESYSTEM);
	after = slurp(path);
	CHECK(before != NULL && after != NULL && strcmp(before, after) == 0);
	CHECK(no_temp_files(tmpdir));
	CHECK(config_dirty(c));   /* still unsaved */
	/* and without the limit the same save works */
	CHECK_MSG(config_save(c, NULL, &err) == 0, "%s", err.msg);
	CHECK(!config_dirty(c));
	free(before);
	free(after);
	config_free(c);
}

/* atomic_open/commit on its own under the limit. */
static void
test_atomic_full_disk(void)
{
	char path[4200], *s;
	atomic_file *af;
	zmp_err err;
	struct rlimit old, lim;
	FILE *fp;
	int i, rc;

	snprintf(path, sizeof path, "%s/out.tsv", tmpdir);
	fp = fopen(path, "w");
	CHECK(fp != NULL);
	if (fp == NULL)
		return;
	fputs("old\n", fp);
	fclose(fp);
	signal(SIGXFSZ, SIG_IGN);
	getrlimit(RLIMIT_FSIZE, &old);
	lim = old;
	lim.rlim_cur = 4096;
	setrlimit(RLIMIT_FSIZE, &lim);
	af = atomic_open(path, &err);
	CHECK(af != NULL);
	rc = -1;
	if (af != NULL) {
		for (i = 0; i < 10000; i++)
			fprintf(atomic_stream(af), "%d\t0.123456789012\n", i);
		rc = atomic_commit(af, &err);
	}
	setrlimit(RLIMIT_FSIZE, &old);
	signal(SIGXFSZ, SIG_DFL);
	CHECK(rc != 0);
	CHECK_MSG(strstr(err.msg, "File too large") != NULL, "%s", err.msg);
	s = slurp(path);
	CHECK(s != NULL && strcmp(s, "old\n") == 0);
	free(s);
	CHECK(no_temp_files(tmpdir));

	/* a folder as the target, a missing folder */
	CHECK(atomic_open(tmpdir, &err) == NULL);
	CHECK(strstr(err.msg, "is a directory") != NULL);
	snprintf(path, sizeof path, "%s/no/such/folder/x", tmpdir);
	CHECK(atomic_open(path, &err) == NULL);
	CHECK(strstr(err.msg, "No such file or directory") != NULL);
	/* the committed file gets its folder synced and its mode kept */
	snprintf(path, sizeof path, "%s/mode.txt", tmpdir);
	fp = fopen(path, "w");
	if (fp) {
		fputs("x\n", fp);
		fclose(fp);
	}
	chmod(path, 0640);
	af = atomic_open(path, &err);
	CHECK(af != NULL);
	if (af) {
		struct stat st;
		fputs("new\n", atomic_stream(af));
		CHECK(atomic_commit(af, &err) == 0);
		CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640);
	}
}

/* A read-only folder: only meaningful when not root (root writes anyway). */
static void
test_readonly_folder(void)
{
	char dir[4200], path[4300], *s;
	zmp_config *c;
	zmp_err err;

	if (geteuid() == 0) {
		printf("  (read-only folder: skipped as root; tests/hardening.sh covers it)\n");
		return;
	}
	snprintf(dir, sizeof dir, "%s/ro", tmpdir);
	mkdir(dir, 0755);
	snprintf(path, sizeof path, "%s/truck.cfg", dir);
	copy_file(ZMP_SRCDIR "/share/zmptui/examples/gmc2500-unladen.cfg", path);
	chmod(dir, 0555);
	c = config_load(path, &err);
	CHECK(c != NULL);
	if (c) {
		CHECK(config_set(c, "mass", "2600", &err) == 0);
		CHECK(config_save(c, NULL, &err) != 0);
		CHECK_MSG(strstr(err.msg, "Permission denied") != NULL, "%s", err.msg);
		config_free(c);
	}
	s = slurp(path);
	CHECK(s != NULL && strstr(s, "mass = 2553 kg") != NULL);
	free(s);
	chmod(dir, 0755);
}

static zmp_config *
example(void)
{
	zmp_err err;
	zmp_config *c = config_load(ZMP_SRCDIR "/share/zmptui/examples/gmc2500-unladen.cfg", &err);

	CHECK_MSG(c != NULL, "%s", err.msg);
	return c;
}

/* config_validate is public: values that never saw the parser. */
static void
test_validate_nonfinite(void)
{
	zmp_config *c = example();
	zmp_vehicle v;
	zmp_test t;
	zmp_err err;

	if (c == NULL)
		return;
	v = *config_vehicle(c);
	t = *config_test(c);
	CHECK(config_validate(&v, &t, &err) == 0);
	v.product_inertia_xz = NAN;
	CHECK(config_validate(&v, &t, &err) != 0);
	CHECK_MSG(strncmp(err.msg, "product_inertia_xz: out of range", 32) == 0, "%s", err.msg);
	v = *config_vehicle(c);
	v.mass = v.sprung_mass = INFINITY;
	CHECK(config_validate(&v, &t, &err) != 0);
	CHECK(strncmp(err.msg, "mass:", 5) == 0);
	v = *config_vehicle(c);
	t.bank_angle = NAN;
	CHECK(config_validate(&v, &t, &err) != 0);
	CHECK_MSG(strncmp(err.msg, "bank_angle:", 11) == 0, "%s", err.msg);
	t = *config_test(c);
	t.speed = 1e300;
	CHECK(config_validate(&v, &t, &err) != 0);
	CHECK(strncmp(err.msg, "speed:", 6) == 0);
	/* through config_set: a number that is finite until its unit */
	CHECK(config_set(c, "mass", "1e308 t", &err) != 0);
	CHECK_MSG(strstr(err.msg, "mass: number out of range") != NULL, "%s", err.msg);
	CHECK(config_set(c, "mass", "1e-310 kg", &err) != 0);
	CHECK(config_set(c, "product_inertia_yz", "nan", &err) != 0);
	CHECK(config_vehicle(c)->mass == 2553);
	config_free(c);
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Work bounds: stiff sets and endless grids are refused up front, with the
 * reason: by sweep_new, before any simulation (so no timing to check). */
static void
test_work_bounds(void)
{
	zmp_config *c = example();
	zmp_sweep *s;
	zmp_err err;

	if (c == NULL)
		return;
	/* stiffness bounds the integrator's steps, not the closed form's work */
	CHECK(config_set(c, "yaw_inertia", "1e-6", &err) == 0);
	CHECK(config_set(c, "propagation", "integrate", &err) == 0);
	s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	CHECK(s == NULL);
	CHECK_MSG(s == NULL && strstr(err.msg, "too stiff") != NULL && err.cls == ZMP_EINPUT,
	          "%s", err.msg);
	sweep_free(s);
	CHECK(config_set(c, "propagation", "exact", &err) == 0);
	s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	CHECK_MSG(s != NULL, "%s", err.msg);
	CHECK(s != NULL && sweep_run(s, 1, &err) == 0);
	sweep_free(s);
	CHECK(config_set(c, "yaw_inertia", "6400", &err) == 0);
	/* the integrator's grid bound */
	CHECK(config_set(c, "propagation", "integrate", &err) == 0);
	{
		const char *k[] = { "points", "settle", "cycles", "tolerance" };
		const char *v[] = { "10000", "1000", "1000", "1e-14" };
		CHECK(config_set_many(c, k, v, 4, &err) == 0);
	}
	s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	CHECK(s == NULL);
	CHECK_MSG(s == NULL && strstr(err.msg, "points: too much work") != NULL, "%s", err.msg);
	sweep_free(s);
	/* and the closed form's: 10000 points of 1000 cycles */
	CHECK(config_set(c, "propagation", "exact", &err) == 0);
	s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	CHECK(s == NULL);
	CHECK_MSG(s == NULL && strstr(err.msg, "points: too much work: about 6.4e+08 "
	                              "evaluations") != NULL, "%s", err.msg);
	sweep_free(s);
	config_free(c);
}

/* A trace of a point that would need millions of samples is refused. */
static void
test_trace_bound(void)
{
	zmp_config *c = example();
	zmp_sweep *s;
	zmp_trace tr;
	zmp_err err;

	if (c == NULL)
		return;
	s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	CHECK(s != NULL);
	if (s) {
		CHECK(sweep_trace(s, 1000, 1024, &tr, &err) != 0);
		CHECK_MSG(strstr(err.msg, "f = 1000 Hz: trace:") != NULL, "%s", err.msg);
		CHECK(tr.n == 0 && tr.t == NULL);
		CHECK(sweep_trace(s, NAN, 64, &tr, &err) != 0);
		CHECK(sweep_trace(s, 1, 64, &tr, &err) == 0);
		CHECK(tr.n > 0);
		results_trace_free(&tr);
		sweep_free(s);
	}
	config_free(c);
}

/* C's sweep (3000 points) started on two threads and cancelled after
 * 0.1 s: it stops within a second, unfinished, saying it was cancelled. */
static void
cancel_soon(const zmp_config *c)
{
	zmp_err err;
	zmp_sweep *s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	double t0;

	CHECK_MSG(s != NULL, "%s", err.msg);
	if (s == NULL)
		return;
	CHECK(sweep_start(s, 2, &err) == 0);
	usleep(100000);
	t0 = now();
	sweep_cancel(s);
	CHECK(sweep_wait(s, &err) != 0);
	CHECK(err.cls == ZMP_ECANCEL);
	CHECK(now() - t0 < 1);
	CHECK(sweep_ndone(s) < 3000);
	sweep_free(s);
}

/* A long sweep cancelled at once stops at once: the flag is checked every
 * step, and sweep_free joins the workers. */
static void
test_cancel(void)
{
	zmp_config *c = example();
	zmp_sweep *s;
	zmp_err err;
	double t0;

	if (c == NULL)
		return;
	{
		/* the integrator: the flag is checked every step */
		const char *k[] = { "points", "tolerance", "propagation" };
		const char *v[] = { "3000", "1e-13", "integrate" };
		CHECK(config_set_many(c, k, v, 3, &err) == 0);
	}
	cancel_soon(c);
	/* freeing a running sweep cancels and joins it */
	s = sweep_new(config_vehicle(c), config_test(c), "x", &err);
	if (s) {
		CHECK(sweep_start(s, 2, &err) == 0);
		t0 = now();
		sweep_free(s);
		CHECK(now() - t0 < 1);
	}
	/* the closed form checks the flag every 16 quarter periods: 3000 points
	 * of 1000 cycles (about a minute of work) stop at once too */
	{
		const char *k[] = { "cycles", "propagation" };
		const char *v[] = { "1000", "exact" };
		CHECK(config_set_many(c, k, v, 2, &err) == 0);
	}
	cancel_soon(c);
	config_free(c);
}

int
main(void)
{
	const char *tmp = getenv("TMPDIR");

	zmp_core_init();
	snprintf(tmpdir, sizeof tmpdir, "%s/zmp-faults.XXXXXX", tmp && *tmp ? tmp : "/tmp");
	if (mkdtemp(tmpdir) == NULL) {
		perror("mkdtemp");
		return 99;
	}
	test_save_full_disk();
	test_atomic_full_disk();
	test_readonly_folder();
	test_validate_nonfinite();
	test_work_bounds();
	test_trace_bound();
	test_cancel();
	rm_rf(tmpdir);
	return check_done("test_faults");
}
