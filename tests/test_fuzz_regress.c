/* test_fuzz_regress.c - the fuzz harness (tests/fuzz/fuzz_config.c) over
 * every input the fuzzer once crashed on (tests/fuzz/regress), the seeds it
 * starts from (tests/fuzz/seeds, tests/data/bad, the bundled examples), and
 * any files or folders given as arguments.  Built with ZMP_FUZZ_CSVLOG it
 * is tests/test_fuzz_csvlog: tests/fuzz/fuzz_csvlog.c over
 * tests/fuzz/regress-csvlog, tests/fuzz/seeds-csvlog and tests/data/bad/log;
 * likewise ZMP_FUZZ_STUDY, ZMP_FUZZ_PROFILE and ZMP_FUZZ_CMDPARSE replay
 * the study, steer-profile and command-line harnesses over their
 * regress-NAME and seeds-NAME folders, and ZMP_FUZZ_TIR (tests/test_fuzz_tir)
 * tests/fuzz/fuzz_tir.c over tests/fuzz/regress-tir, tests/data/tir,
 * tests/data/bad/tir and the examples.  Each must return cleanly: the
 * harness abort()s on a broken promise, and a sanitizer build turns memory
 * errors and UB into failures.  make check runs it without arguments.
 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifndef ZMP_SRCDIR
#define ZMP_SRCDIR "."
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int nfiles;

static int
run_file(const char *path)
{
	FILE *fp = fopen(path, "rb");
	char *buf = NULL;
	size_t n = 0, cap = 0;

	if (fp == NULL) {
		fprintf(stderr, "test_fuzz_regress: cannot open %s\n", path);
		return -1;
	}
	for (;;) {
		size_t r;
		if (n == cap) {
			char *nb;
			cap = cap ? 2 * cap : 65536;
			nb = realloc(buf, cap);
			if (nb == NULL) {
				free(buf);
				fclose(fp);
				return -1;
			}
			buf = nb;
		}
		r = fread(buf + n, 1, cap - n, fp);
		if (r == 0)
			break;
		n += r;
	}
	fclose(fp);
	printf("  %s (%zu bytes)\n", path, n);
	fflush(stdout);
	LLVMFuzzerTestOneInput((const uint8_t *)buf, n);
	free(buf);
	nfiles++;
	return 0;
}

static int
cmp(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every regular file in DIR (not below it), in name order. */
static int
run_dir(const char *dir, int required)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	char **names = NULL;
	int n = 0, cap = 0, i, rc = 0;

	if (d == NULL) {
		if (required)
			fprintf(stderr, "test_fuzz_regress: cannot open folder %s\n", dir);
		return required ? -1 : 0;
	}
	while ((e = readdir(d)) != NULL) {
		char path[4096];
		struct stat st;
		if (e->d_name[0] == '.')
			continue;
		snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
		if (stat(path, &st) != 0 || !S_ISREG(st.st_mode))
			continue;
		if (n == cap) {
			char **nn;
			cap = cap ? 2 * cap : 64;
			nn = realloc(names, (size_t)cap * sizeof *names);
			if (nn == NULL)
				abort();
			names = nn;
		}
		names[n] = strdup(path);
		if (names[n++] == NULL)
			abort();
	}
	closedir(d);
	qsort(names, (size_t)n, sizeof *names, cmp);
	for (i = 0; i < n; i++) {
		if (run_file(names[i]) != 0)
			rc = -1;
		free(names[i]);
	}
	free(names);
	return rc;
}

int
main(int argc, char **argv)
{
#if defined(ZMP_FUZZ_CSVLOG)
	static const char *const dirs[] = {
		"/tests/fuzz/regress-csvlog", "/tests/fuzz/seeds-csvlog", "/tests/data/bad/log",
	};
#elif defined(ZMP_FUZZ_STUDY)
	static const char *const dirs[] = {
		"/tests/fuzz/regress-study", "/tests/fuzz/seeds-study",
	};
#elif defined(ZMP_FUZZ_PROFILE)
	static const char *const dirs[] = {
		"/tests/fuzz/regress-profile", "/tests/fuzz/seeds-profile",
	};
#elif defined(ZMP_FUZZ_CMDPARSE)
	static const char *const dirs[] = {
		"/tests/fuzz/regress-cmdparse", "/tests/fuzz/seeds-cmdparse",
	};
#elif defined ZMP_FUZZ_TIR
	static const char *const dirs[] = {
		"/tests/fuzz/regress-tir", "/tests/data/tir", "/tests/data/bad/tir",
		"/share/zmptui/examples",
	};
#else
	static const char *const dirs[] = {
		"/tests/fuzz/regress", "/tests/fuzz/seeds", "/tests/data/bad",
		"/tests/data/bad/inc", "/share/zmptui/examples",
	};
#endif
	size_t i;
	int rc = 0, k;

	if (argc > 1) {
		for (k = 1; k < argc; k++) {
			struct stat st;
			if (stat(argv[k], &st) == 0 && S_ISDIR(st.st_mode))
				rc |= run_dir(argv[k], 1);
			else
				rc |= run_file(argv[k]);
		}
	} else {
		for (i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
			char path[4096];
			snprintf(path, sizeof path, "%s%s", ZMP_SRCDIR, dirs[i]);
			rc |= run_dir(path, 1);
		}
	}
	printf("test_fuzz_regress: %d inputs, %s\n", nfiles, rc ? "some unreadable" : "all clean");
	return rc ? 1 : 0;
}
