/* check.h - the tiny assertion kit of the C unit tests.
 * Each test program counts failures and exits 1 if any (automake's harness
 * reads the exit status; 77 would mean skipped).  Failures print file:line
 * and both values so a red test says what it saw. */
#ifndef ZMP_CHECK_H
#define ZMP_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures;
static int check_count;

#define CHECK(cond) do { check_count++; if (!(cond)) { check_failures++; \
	fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); } } while (0)

/* |got - want| <= tol_abs + tol_rel |want| */
#define CHECK_NEAR(got, want, tol_rel, tol_abs) do { double g_ = (got), w_ = (want); \
	check_count++; if (!(fabs(g_ - w_) <= (tol_abs) + (tol_rel) * fabs(w_))) { check_failures++; \
	fprintf(stderr, "%s:%d: %s = %.17g, want %.17g (diff %.3g)\n", __FILE__, __LINE__, \
	        #got, g_, w_, g_ - w_); } } while (0)

#define CHECK_STR_CONTAINS(hay, needle) do { const char *h_ = (hay); check_count++; \
	if (h_ == NULL || strstr(h_, (needle)) == NULL) { check_failures++; \
	fprintf(stderr, "%s:%d: \"%s\" does not contain \"%s\"\n", __FILE__, __LINE__, \
	        h_ ? h_ : "(null)", (needle)); } } while (0)

static inline int
check_done(const char *name)
{
	printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
	return check_failures ? 1 : 0;
}

#endif
