/* benchtime.h - the clock and the median of make bench's programs (the
 * in-process benches, pagefault.c, runner.c in this folder). */
#ifndef ZMP_BENCHTIME_H
#define ZMP_BENCHTIME_H

#include <stdlib.h>
#include <time.h>

/* CLOCK_MONOTONIC in ms */
static inline double
bench_now_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static inline int
bench_cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* The median of V[0..N-1] (N >= 1), which it sorts (an even N: the mean
 * of the two middle ones). */
static inline double
bench_median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, bench_cmp);
	return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

#endif
