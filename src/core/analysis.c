/* analysis.c - amplitude families and the critical steer (analysis.h,
 * doc/physics.md §12). */
#include "core/analysis.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "core/fra.h"
#include "core/units.h"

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

/* Did a run lift by criterion C (ZMP_PROBE_*) before any spin? */
static int
lifted(const zmp_probe *p, unsigned c)
{
	double t = c == ZMP_PROBE_ZMP ? p->t_zmp : p->t_load;

	return t >= 0 && !(p->t_spin >= 0 && p->t_spin < t);
}

/* Bisect criterion C between LO (no lift) and HI (lift), degrees, to
 * BISECT_DEG; the upper end. */
static int
bisect(struct crit *c, zmp_fra_ws *ws, int i, unsigned crit, double lo, double hi,
       double *out, zmp_err *err)
{
	while (hi - lo > BISECT_DEG) {
		double mid = 0.5 * (lo + hi);
		zmp_probe p;
		if (sweep_probe(c->s, ws, i, mid * ZMP_DEG, crit, c->cancel, &p, err) != 0)
			return -1;
		if (lifted(&p, crit))
			hi = mid;
		else
			lo = mid;
	}
	*out = hi;
	return 0;
}

/* One frequency: the shared scan, then a bisection per criterion. */
static int
crit_point(struct crit *c, zmp_fra_ws *ws, int i, zmp_err *err)
{
	const unsigned cr[2] = { ZMP_PROBE_ZMP, ZMP_PROBE_LOAD };
	double limit = sweep_test(c->s)->steer_limit / ZMP_DEG, prev = 0, amp;
	double lo[2] = { 0, 0 }, hi[2] = { NAN, NAN }, spin[2] = { NAN, NAN }, res[2];
	int k, j, open = 2;

	for (k = 0; open > 0; k++) {
		zmp_probe p;
		amp = SCAN_START_DEG * pow(SCAN_RATIO, k);
		if (amp > limit * (1 + 1e-12))
			break;
		/* a spin always stops a run; with one criterion left open the run
		 * may stop at its lift too (the other's answer is known) */
		unsigned stop = 0;
		if (open == 1)
			stop = !isnan(hi[0]) || !isnan(spin[0]) ? cr[1] : cr[0];
		if (sweep_probe(c->s, ws, i, amp * ZMP_DEG, stop, c->cancel, &p, err) != 0)
			return -1;
		for (j = 0; j < 2; j++) {
			if (!isnan(hi[j]) || !isnan(spin[j]))
				continue;
			if (lifted(&p, cr[j])) {
				lo[j] = prev;
				hi[j] = amp;
				open--;
			} else if (p.t_spin >= 0) {
				spin[j] = amp;   /* spins before it lifts: no lift from here */
				open--;
			}
		}
		prev = amp;
	}
	for (j = 0; j < 2; j++) {
		res[j] = NAN;
		if (!isnan(hi[j]) && bisect(c, ws, i, cr[j], lo[j], hi[j], &res[j], err) != 0)
			return -1;
	}
	sweep_set_critical(c->s, i, res[0], res[1], spin[0], spin[1]);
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
