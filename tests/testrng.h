/* testrng.h - a reproducible random sequence for the tests and tests/mklog:
 * xorshift64* for uniform deviates, Box-Muller for Gaussian ones.  The
 * state is the caller's (any nonzero seed); header-only. */
#ifndef ZMP_TESTRNG_H
#define ZMP_TESTRNG_H

#include <math.h>
#include <stdint.h>

/* uniform on (0, 1), never 0 (log of it is finite) */
static inline double
test_uniform01(uint64_t *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return ((double)((*s * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}

/* standard normal: one deviate from two uniforms (the cosine branch) */
static inline double
test_gauss(uint64_t *s)
{
	double u1 = test_uniform01(s), u2 = test_uniform01(s);

	return sqrt(-2 * log(u1)) * cos(2 * 3.14159265358979323846 * u2);
}

#endif
