/* pagefault [PAGES] - what one page fault costs on this machine, for make
 * bench (tests/bench.sh): the time to write one byte into each of PAGES
 * (default 256) fresh anonymous pages.  The median of 21 rounds, in us a
 * page.
 *
 * Why it is in the bench: a short batch run's time beyond its computing is
 * mostly first touches of memory and code (doc/benchmarks.md §1), so the cost of
 * a fault sets the floor of any whole-process ratio. */
#define _DEFAULT_SOURCE 1
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <time.h>

#include "benchtime.h"

#define ROUNDS 21



/* us a page to write one byte of each of N fresh pages */
static double
round_us(long n)
{
	size_t len = (size_t)n * 4096;
	volatile char *p;
	double t0, t1;
	long i;

	t0 = (bench_now_ms() * 1e3);
	p = mmap(NULL, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
	if (p == MAP_FAILED)
		return -1;
	for (i = 0; i < n; i++)
		p[i * 4096] = 1;
	t1 = (bench_now_ms() * 1e3);
	munmap((void *)p, len);
	return (t1 - t0) / n;
}

int
main(int argc, char **argv)
{
	long n = argc > 1 ? atol(argv[1]) : 256;
	double touch[ROUNDS];
	int k;

	if (n < 1 || n > 1L << 20) {
		fputs("usage: pagefault [PAGES]  (1 to 1048576)\n", stderr);
		return 2;
	}
	for (k = 0; k < ROUNDS; k++) {
		touch[k] = round_us(n);
		if (touch[k] < 0) {
			perror("pagefault: mmap");
			return 1;
		}
	}
	printf("%.2f\n", bench_median(touch, ROUNDS));
	return 0;
}
