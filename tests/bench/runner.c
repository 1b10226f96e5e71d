/* runner N CMD... - time whole processes for make bench (tests/bench.sh).
 *
 * Runs each CMD (split at spaces, no shell, stdout and stderr to /dev/null)
 * N times, the commands interleaved (A B C A B C ...) so that a change in
 * the machine's load hits every command alike and their ratios hold.
 * Prints per command the median wall time and the mean CPU time (user +
 * sys of the child) in ms, and the mean count of its page faults (minor
 * and major: on a virtual machine each costs microseconds, see
 * tests/bench/pagefault.c).  Exits 1 if a run fails. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "benchtime.h"

#define MAXCMD 32
#define MAXARG 64



int
main(int argc, char **argv)
{
	int n = argc > 1 ? atoi(argv[1]) : 0, m = argc - 2, i, k;
	char *av[MAXCMD][MAXARG];
	double *wall, cpu[MAXCMD] = { 0 }, flt[MAXCMD] = { 0 };

	if (n < 1 || m < 1 || m > MAXCMD) {
		fprintf(stderr, "usage: runner N CMD...  (at most %d commands)\n", MAXCMD);
		return 2;
	}
	wall = malloc(sizeof *wall * n * m);
	if (wall == NULL)
		return 2;
	for (k = 0; k < m; k++) {
		char *s = strdup(argv[2 + k]), *t;
		int j = 0;
		for (t = strtok(s, " "); t && j < MAXARG - 1; t = strtok(NULL, " "))
			av[k][j++] = t;
		av[k][j] = NULL;
	}
	for (i = 0; i < n; i++)
		for (k = 0; k < m; k++) {
			struct rusage ru;
			int st;
			double t0 = bench_now_ms();
			pid_t p = fork();
			if (p == 0) {
				int fd = open("/dev/null", O_WRONLY);
				dup2(fd, 1);
				dup2(fd, 2);
				execv(av[k][0], av[k]);
				_exit(127);
			}
			if (p < 0 || wait4(p, &st, 0, &ru) < 0)
				return 1;
			wall[k * n + i] = bench_now_ms() - t0;
			cpu[k] += ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 +
			          ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
			flt[k] += (double)ru.ru_minflt + (double)ru.ru_majflt;
			if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
				fprintf(stderr, "runner: failed: %s\n", argv[2 + k]);
				return 1;
			}
		}
	for (k = 0; k < m; k++) {
		printf("%.4f %.4f %.1f\n", bench_median(wall + k * n, n), cpu[k] / n * 1e3,
		       flt[k] / n);
	}
	free(wall);
	return 0;
}
