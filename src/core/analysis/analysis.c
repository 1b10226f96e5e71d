/* analysis.c - amplitude families and the critical steer (analysis.h,
 * doc/physics.md §12). */
#include "core/analysis/analysis.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "core/response/fra.h"
#include "core/base/units.h"

/* The scan of doc/physics.md §12: 0.25 x 1.25^k deg up to the limit, then
 * bisection to this width. */
#define SCAN_START_DEG 0.25
#define SCAN_RATIO 1.25
#define BISECT_DEG 0.01

int
analysis_parse_amplitudes(const char *text, double *out, int max, zmp_err *err)
{
	const char *p = text;
	int n = 0;

	while (*p) {
		char *end;
		double a;
		while (*p == ' ' || *p == ',' || *p == '\t')
			p++;
		if (*p == '\0')
			break;
		a = strtod(p, &end);
		if (end == p || (*end && *end != ',' && *end != ' ' && *end != '\t'))
			return zmp_err_set(err, ZMP_EINPUT, "amplitudes: bad number in '%s' "
			                   "(degrees, separated by commas)", text);
		if (!(a > 0 && a < 90))
			return zmp_err_set(err, ZMP_EINPUT, "amplitudes: %g deg is not > 0 and < 90 deg", a);
		if (n == max)
			return zmp_err_set(err, ZMP_EINPUT, "amplitudes: at most %d", max);
		out[n++] = a * ZMP_DEG;
		p = end;
	}
	if (n == 0)
		return zmp_err_set(err, ZMP_EINPUT, "amplitudes: none given");
	return n;
}

struct fam_progress {
	zmp_progress_fn fn;
	void *ctx;
	int k, before, total;
};

static void
fam_progress(void *ctx, int index, int done, int total)
{
	struct fam_progress *f = ctx;

	(void)index;
	(void)total;
	f->fn(f->ctx, f->k, f->before + done, f->total);
}

int
analysis_family(const zmp_vehicle *v, const zmp_test *t, const char *file,
                const double *amp_rad, int n, int nthreads,
                zmp_progress_fn progress, void *ctx, const atomic_int *cancel,
                zmp_vehicle_result *out, zmp_err *err)
{
	struct fam_progress fp = { progress, ctx, 0, 0, n * t->points };
	int k;

	memset(out, 0, (size_t)n * sizeof *out);
	for (k = 0; k < n; k++) {
		zmp_test tk = *t;
		zmp_sweep *s;
		int rc;
		if (cancel && atomic_load(cancel))
			return zmp_err_set(err, ZMP_ECANCEL, "cancelled");
		tk.steer_amplitude = amp_rad[k];
		s = sweep_new(v, &tk, file, err);
		if (s == NULL)
			return zmp_err_prefix(err, "amplitude %g deg", amp_rad[k] / ZMP_DEG);
		fp.k = k;
		fp.before = k * t->points;
		if (progress)
			sweep_set_progress(s, fam_progress, &fp);
		rc = sweep_run(s, nthreads, err);
		if (rc == 0 && sweep_snapshot(s, &out[k]) != 0)
			rc = zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
		sweep_free(s);
		if (rc != 0)
			return zmp_err_prefix(err, "amplitude %g deg", amp_rad[k] / ZMP_DEG);
	}
	return 0;
}

/* ---- the critical steer -------------------------------------------------- */

struct crit {
	zmp_sweep *s;
	const atomic_int *cancel;
	zmp_progress_fn progress;
	void *ctx;
	atomic_int next, done, failed;
	pthread_mutex_t lock;
	zmp_err err;           /* the first failure */
};

/* Did a run lift by criterion C (ZMP_PROBE_*) before any spin?  A run
 * that spins before it lifts counts as no lift (doc/physics.md §12). */
static int
lifted(const zmp_probe *p, unsigned c)
{
	double t = c == ZMP_PROBE_ZMP ? p->t_zmp : p->t_load;

	return t >= 0 && !(p->t_spin >= 0 && p->t_spin < t);
}

/* One frequency, by doc/physics.md §12: the scan, its runs shared by the
 * criteria still without a bracket and each ending once they have all
 * lifted (or at a spin), until both have one or the next amplitude passes
 * steer_limit; then each bracket bisected to BISECT_DEG, one run serving
 * both while their brackets are the same. */
static int
crit_point(struct crit *c, zmp_fra_ws *ws, int i, zmp_err *err)
{
	const unsigned cr[2] = { ZMP_PROBE_ZMP, ZMP_PROBE_LOAD };
	double limit = sweep_test(c->s)->steer_limit / ZMP_DEG, prev = 0;
	zmp_critical res = { { 0, 0 }, { NAN, NAN }, NAN };
	zmp_probe p;
	int k, j;

	for (k = 0;; k++) {
		double amp = SCAN_START_DEG * pow(SCAN_RATIO, k);
		unsigned ask = 0;
		if (amp > limit * (1 + 1e-12))
			break;
		for (j = 0; j < 2; j++)
			if (isnan(res.hi[j]))
				ask |= cr[j];
		if (ask == 0)
			break;
		if (sweep_probe(c->s, ws, i, amp * ZMP_DEG, ask, c->cancel, &p, err) != 0)
			return -1;
		if (p.t_spin >= 0 && isnan(res.spin))
			res.spin = amp;   /* kept as information; the scan goes on */
		for (j = 0; j < 2; j++)
			if ((ask & cr[j]) && lifted(&p, cr[j])) {
				res.lo[j] = prev;
				res.hi[j] = amp;
			}
		prev = amp;
	}
	for (;;) {
		int open[2];
		unsigned ask = 0;
		double mid = NAN;
		for (j = 0; j < 2; j++)
			open[j] = !isnan(res.hi[j]) && res.hi[j] - res.lo[j] > BISECT_DEG;
		for (j = 0; j < 2; j++) {
			if (!open[j])
				continue;
			if (ask == 0) {
				mid = 0.5 * (res.lo[j] + res.hi[j]);
				ask = cr[j];
			} else if (res.lo[j] == res.lo[0] && res.hi[j] == res.hi[0]) {
				ask |= cr[j];   /* the same bracket: one run for both */
			}
		}
		if (ask == 0)
			break;
		if (sweep_probe(c->s, ws, i, mid * ZMP_DEG, ask, c->cancel, &p, err) != 0)
			return -1;
		for (j = 0; j < 2; j++) {
			if (!(ask & cr[j]))
				continue;
			if (lifted(&p, cr[j]))
				res.hi[j] = mid;
			else
				res.lo[j] = mid;
		}
	}
	sweep_set_critical(c->s, i, &res);
	return 0;
}

static void *
crit_worker(void *arg)
{
	struct crit *c = arg;
	zmp_fra_ws *ws = sweep_probe_ws(c->s);
	int n = sweep_npoints(c->s), i;
	zmp_err e;

	if (ws == NULL) {
		pthread_mutex_lock(&c->lock);
		if (!atomic_load(&c->failed))
			zmp_err_set(&c->err, ZMP_ESYSTEM, "out of memory");
		atomic_store(&c->failed, 1);
		pthread_mutex_unlock(&c->lock);
		return NULL;
	}
	while (!atomic_load(&c->failed) && (i = atomic_fetch_add(&c->next, 1)) < n) {
		zmp_err_clear(&e);
		if (crit_point(c, ws, i, &e) != 0) {
			pthread_mutex_lock(&c->lock);
			if (!atomic_load(&c->failed))
				c->err = e;
			atomic_store(&c->failed, 1);
			pthread_mutex_unlock(&c->lock);
			break;
		}
		{
			int done = atomic_fetch_add(&c->done, 1) + 1;
			if (c->progress)
				c->progress(c->ctx, i, done, n);
		}
	}
	fra_ws_free(ws);
	return NULL;
}

int
analysis_critical(zmp_sweep *s, int nthreads, zmp_progress_fn progress, void *ctx,
                  const atomic_int *cancel, zmp_err *err)
{
	struct crit c;
	pthread_t th[64];
	int i, nt;

	memset(&c, 0, sizeof c);
	c.s = s;
	c.cancel = cancel;
	c.progress = progress;
	c.ctx = ctx;
	zmp_err_clear(&c.err);
	pthread_mutex_init(&c.lock, NULL);
	if (nthreads <= 0)
		nthreads = zmp_ncpus();
	if (nthreads > 64)
		nthreads = 64;
	if (nthreads > sweep_npoints(s))
		nthreads = sweep_npoints(s);
	for (nt = 0; nt < nthreads; nt++)
		if (pthread_create(&th[nt], NULL, crit_worker, &c) != 0)
			break;
	if (nt == 0)
		crit_worker(&c);   /* no thread could be made: do the work here */
	for (i = 0; i < nt; i++)
		pthread_join(th[i], NULL);
	pthread_mutex_destroy(&c.lock);
	if (atomic_load(&c.failed)) {
		if (err)
			*err = c.err;
		return -1;
	}
	return 0;
}
