/* suggest.c - the nearest word (see suggest.h). */
#include "core/base/suggest.h"

#include <string.h>

int
zmp_edit_distance(const char *a, const char *b, int cap)
{
	/* three rows of the dynamic programme: the one before last (for the
	 * swap), the last and the current */
	int r0[ZMP_SUGGEST_MAX + 1], r1[ZMP_SUGGEST_MAX + 1], r2[ZMP_SUGGEST_MAX + 1];
	int *pp = r0, *p = r1, *c = r2, *t;
	size_t na = strlen(a), nb = strlen(b), i, j;

	if (na > ZMP_SUGGEST_MAX || nb > ZMP_SUGGEST_MAX)
		return cap + 1;
	if ((na > nb ? na - nb : nb - na) > (size_t)cap)
		return cap + 1;
	for (j = 0; j <= nb; j++)
		p[j] = (int)j;
	for (i = 1; i <= na; i++) {
		int best;
		c[0] = (int)i;
		best = c[0];
		for (j = 1; j <= nb; j++) {
			int cost = a[i - 1] != b[j - 1], v = p[j - 1] + cost;
			if (p[j] + 1 < v)
				v = p[j] + 1;
			if (c[j - 1] + 1 < v)
				v = c[j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
			    pp[j - 2] + 1 < v)
				v = pp[j - 2] + 1;
			c[j] = v;
			if (v < best)
				best = v;
		}
		if (best > cap)
			return cap + 1;
		t = pp;
		pp = p;
		p = c;
		c = t;
	}
	return p[nb] <= cap ? p[nb] : cap + 1;
}

const char *
zmp_suggest(const char *word, const char *const *cands, int n)
{
	size_t len = strlen(word);
	int cap = len <= 4 ? 1 : len <= 8 ? 2 : 3, best = cap + 1, i;
	const char *pick = NULL;

	for (i = 0; i < n; i++) {
		int d;
		if (cands[i] == NULL)
			continue;
		d = zmp_edit_distance(word, cands[i], cap);
		if (d == 0)
			return NULL;   /* it is one: nothing to suggest */
		if (d < best) {
			best = d;
			pick = cands[i];
		}
	}
	return pick;
}
