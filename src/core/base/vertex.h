/* vertex.h - the vertex of the parabola through three samples: where the
 * sweep's peak search and lift watch (doc/physics.md §4.7, §10.2) and the
 * manoeuvres' margin and grazing lifts (§16.3) refine a sampled maximum
 * before taking the state there.  Header-only, pure. */
#ifndef ZMP_VERTEX_H
#define ZMP_VERTEX_H

/* Samples (T[i], Y[i]), T increasing: when the middle one is a local
 * maximum of a concave parabola through the three whose vertex lies inside
 * (T[0], T[2]), 1 with *TV its time and *YV (may be NULL) the parabola's
 * value there; else 0 (a flat or convex fit, equal times). */
static inline int
zmp_vertex3(const double *t, const double *y, double *tv, double *yv)
{
	double d1, d2, s1, s2, c;

	if (!(y[1] >= y[0] && y[1] >= y[2]))
		return 0;
	d1 = t[1] - t[0];
	d2 = t[2] - t[1];
	s1 = (y[1] - y[0]) / d1;
	s2 = (y[2] - y[1]) / d2;
	c = (s2 - s1) / (d1 + d2);   /* the second divided difference */
	if (!(c < 0))
		return 0;
	*tv = 0.5 * (t[0] + t[1]) - s1 / (2 * c);
	if (yv != NULL)
		*yv = y[1] + (s1 + c * d1) * (*tv - t[1]) + c * (*tv - t[1]) * (*tv - t[1]);
	return *tv > t[0] && *tv < t[2];
}

#endif
