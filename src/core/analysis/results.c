#include "core/analysis/results.h"

#include "core/measured/measured.h"
#include "core/analysis/manoeuvre.h"
#include "core/analysis/design.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const zmp_metric_names[ZMP_NMETRICS] = {
	"dc_gain_db", "peak_gain_db", "peak_freq_hz", "notch_gain_db", "notch_freq_hz",
	"roll_freq_hz", "roll_damping_ratio", "static_y_zmp_m",
	"critical_steer_deg", "critical_freq_hz", "cop_dc_gain_db", "cop_peak_gain_db",
	"points_left_out", "critical_steer_lin_deg",
	"peak_gain_refined_db", "peak_freq_refined_hz",
	"notch_gain_refined_db", "notch_freq_refined_hz",
	"understeer_gradient_deg_per_g", "roll_gradient_deg_per_g",
	"sideslip_gradient_deg_per_g", "yaw_rate_gain_1_s", "characteristic_speed_m_s",
	"critical_speed_m_s", "srt_g", "srt_load_g"
};

const char *const zmp_lift_by_words[3] = { "", "zmp", "load" };
const char *const zmp_lift_wheel_words[6] = {
	"front-left", "front-right", "rear-left", "rear-right", "left", "right"
};

int
results_point_included(const zmp_point *p)
{
	if (p->state == ZMP_PT_FAILED)
		return 0;
	return p->state != ZMP_PT_SIMULATED || (p->settled && !p->spun);
}

int
results_nearest_point(const zmp_vehicle_result *r, double f)
{
	double bd = INFINITY;
	int best = -1, i;

	for (i = 0; r != NULL && i < r->npoints; i++) {
		double d = fabs(log(r->points[i].freq_hz / f));
		if (d < bd) {
			bd = d;
			best = i;
		}
	}
	return best;
}

double *
zmp_metric_ptr(zmp_metrics *m, int i)
{
	double *p[ZMP_NMETRICS] = {
		&m->dc_gain_db, &m->peak_gain_db, &m->peak_freq_hz, &m->notch_gain_db,
		&m->notch_freq_hz, &m->roll_freq_hz, &m->roll_damping_ratio,
		&m->static_y_zmp_m, &m->critical_steer_deg, &m->critical_freq_hz,
		&m->cop_dc_gain_db, &m->cop_peak_gain_db, &m->points_left_out,
		&m->critical_steer_lin_deg,
		&m->peak_gain_refined_db, &m->peak_freq_refined_hz,
		&m->notch_gain_refined_db, &m->notch_freq_refined_hz,
		&m->understeer_gradient_deg_per_g, &m->roll_gradient_deg_per_g,
		&m->sideslip_gradient_deg_per_g, &m->yaw_rate_gain_1_s,
		&m->characteristic_speed_m_s, &m->critical_speed_m_s, &m->srt_g, &m->srt_load_g
	};
	return i >= 0 && i < ZMP_NMETRICS ? p[i] : NULL;
}

double
zmp_metric_get(const zmp_metrics *m, int i)
{
	return *zmp_metric_ptr((zmp_metrics *)m, i);
}

double
zmp_wrap_deg(double deg)
{
	double w = fmod(deg, 360.0);

	if (w <= -180)
		w += 360;
	else if (w > 180)
		w -= 360;
	return w;
}

int
results_vehicle_copy(zmp_vehicle_result *dst, const zmp_vehicle_result *src)
{
	zmp_point *pts = NULL;

	if (src->npoints > 0) {
		pts = malloc(src->npoints * sizeof *pts);
		if (pts == NULL)
			return -1;
		memcpy(pts, src->points, src->npoints * sizeof *pts);
	}
	*dst = *src;
	dst->points = pts;
	return 0;
}

void
results_vehicle_free(zmp_vehicle_result *r)
{
	free(r->points);
	r->points = NULL;
	r->npoints = 0;
}

/* Make each phase continuous with the previous one, the first in (-180, 180]. */
static double
unwrap_next(double prev, double cur, int first)
{
	if (first)
		return zmp_wrap_deg(cur);
	return cur + 360.0 * round((prev - cur) / 360.0);
}

void
results_grid_extremes(const zmp_vehicle_result *r, int *ipeak, int *inotch)
{
	double gmax = -HUGE_VAL, gmin = HUGE_VAL;
	int i;

	*ipeak = *inotch = -1;
	for (i = 0; i < r->npoints; i++) {
		const zmp_point *p = &r->points[i];
		if (!results_point_included(p))
			continue;
		if (p->gain_db > gmax) {
			gmax = p->gain_db;
			*ipeak = i;
		}
		if (p->gain_db < gmin) {
			gmin = p->gain_db;
			*inotch = i;
		}
	}
}

const zmp_refined *
results_refined_find(const zmp_vehicle_result *r, int i, int peak)
{
	int k, sim;

	if (i < 0 || i >= r->npoints)
		return NULL;
	sim = r->points[i].state == ZMP_PT_SIMULATED;
	for (k = r->nrefined - 1; k >= 0; k--) {
		const zmp_refined *rf = &r->refined[k];
		if (rf->peak == peak && rf->simulated == sim && rf->grid_f == r->points[i].freq_hz)
			return rf;
	}
	return NULL;
}

/* The refined metric of grid extreme I (doc/physics.md §4.10): the edge
 * point's own at an end of the grid; null where a neighbour is left out
 * or no refinement of this point in this state was made. */
static void
refined_metric(const zmp_vehicle_result *r, int i, int peak, double *f, double *g)
{
	const zmp_refined *rf;

	*f = *g = NAN;
	if (i < 0)
		return;
	if (i == 0 || i == r->npoints - 1) {
		*f = r->points[i].freq_hz;
		*g = r->points[i].gain_db;
		return;
	}
	if (!results_point_included(&r->points[i - 1]) ||
	    !results_point_included(&r->points[i + 1]))
		return;
	rf = results_refined_find(r, i, peak);
	if (rf != NULL) {
		*f = rf->f;
		*g = rf->g;
	}
}

void
results_finish(zmp_vehicle_result *r)
{
	zmp_metrics *m = &r->metrics;
	double prev = 0, prevl = 0, half = r->derived.T / 2;
	double cprev = 0, cprevl = 0, cmax = -HUGE_VAL;
	int i, first = 1, firstl = 1, best = -1, cfirst = 1, cfirstl = 1, dc = -1;
	double crit = HUGE_VAL;
	int ipk, inot;

	r->nsimulated = r->nfailed = 0;
	m->points_left_out = 0;
	/* a metric with no included point is null (doc/physics.md §11) */
	m->peak_gain_db = m->peak_freq_hz = m->notch_gain_db = m->notch_freq_hz = NAN;
	m->cop_peak_gain_db = NAN;
	for (i = 0; i < r->npoints; i++) {
		zmp_point *p = &r->points[i];
		double lmag = hypot(p->lin_re, p->lin_im), clmag = hypot(p->lin_cop_re, p->lin_cop_im);
		int in = results_point_included(p);
		p->lin_gain_db = 20 * log10(lmag);
		p->lin_phase_deg = unwrap_next(prevl, atan2(p->lin_im, p->lin_re) * 180 / M_PI, firstl);
		prevl = p->lin_phase_deg;
		firstl = 0;
		p->lin_cop_gain_db = 20 * log10(clmag);
		p->lin_cop_phase_deg = unwrap_next(cprevl, atan2(p->lin_cop_im, p->lin_cop_re)
		                                   * 180 / M_PI, cfirstl);
		cprevl = p->lin_cop_phase_deg;
		cfirstl = 0;
		if (p->state == ZMP_PT_SIMULATED) {
			double mag = hypot(p->re, p->im), cmag = hypot(p->cop_re, p->cop_im);
			p->gain_db = 20 * log10(mag);
			/* a point left out keeps its phase in (-180, 180] and does
			 * not carry the unwrapping (doc/physics.md §11) */
			p->phase_deg = unwrap_next(prev, atan2(p->im, p->re) * 180 / M_PI, first || !in);
			p->margin = 2 * mag * r->test.steer_amplitude / r->derived.T;
			p->cop_gain_db = 20 * log10(cmag);
			p->cop_phase_deg = unwrap_next(cprev, atan2(p->cop_im, p->cop_re) * 180 / M_PI,
			                               cfirst || !in);
			if (in) {
				prev = p->phase_deg;
				first = 0;
				cprev = p->cop_phase_deg;
				cfirst = 0;
			} else {
				m->points_left_out++;
			}
			r->nsimulated++;
		} else {
			/* The preview stands in until the simulation arrives. */
			p->gain_db = p->lin_gain_db;
			p->phase_deg = p->lin_phase_deg;
			p->margin = 2 * lmag * r->test.steer_amplitude / r->derived.T;
			p->cop_gain_db = p->lin_cop_gain_db;
			p->cop_phase_deg = p->lin_cop_phase_deg;
			if (p->state == ZMP_PT_FAILED)
				r->nfailed++;
		}
		if (in && dc < 0)
			dc = i;
		if (in && p->cop_gain_db > cmax) {
			cmax = p->cop_gain_db;
			m->cop_peak_gain_db = p->cop_gain_db;
		}
		if (lmag > 0 && (half - fabs(r->y0)) / lmag < crit) {
			crit = (half - fabs(r->y0)) / lmag;
			best = i;
		}
	}
	results_grid_extremes(r, &ipk, &inot);
	if (ipk >= 0) {
		m->peak_gain_db = r->points[ipk].gain_db;
		m->peak_freq_hz = r->points[ipk].freq_hz;
	}
	if (inot >= 0) {
		m->notch_gain_db = r->points[inot].gain_db;
		m->notch_freq_hz = r->points[inot].freq_hz;
	}
	refined_metric(r, ipk, 1, &m->peak_freq_refined_hz, &m->peak_gain_refined_db);
	refined_metric(r, inot, 0, &m->notch_freq_refined_hz, &m->notch_gain_refined_db);
	m->dc_gain_db = dc >= 0 ? r->points[dc].gain_db : NAN;
	m->cop_dc_gain_db = dc >= 0 ? r->points[dc].cop_gain_db : NAN;
	m->static_y_zmp_m = r->y0;
	if (best >= 0) {
		m->critical_steer_deg = crit * 180 / M_PI;
		m->critical_freq_hz = r->points[best].freq_hz;
		m->critical_steer_lin_deg = m->critical_steer_deg;
	}
	if (r->has_critical) {
		/* the simulated critical steer replaces the estimate (§12) */
		m->critical_steer_deg = m->critical_freq_hz = NAN;
		for (i = 0; i < r->npoints; i++)
			if (isfinite(r->points[i].crit_zmp_deg) &&
			    !(r->points[i].crit_zmp_deg >= m->critical_steer_deg)) {
				m->critical_steer_deg = r->points[i].crit_zmp_deg;
				m->critical_freq_hz = r->points[i].freq_hz;
			}
	}
	if (r->roll_mode >= 0 && r->roll_mode < r->neig) {
		double re = r->eig_re[r->roll_mode], im = r->eig_im[r->roll_mode];
		double mag = hypot(re, im);
		m->roll_freq_hz = mag / (2 * M_PI);
		m->roll_damping_ratio = mag > 0 ? -re / mag : 0;
	}
}

int
results_point_at(const zmp_vehicle_result *v, double f, zmp_point *out)
{
	int lo = 0, hi = v->npoints - 1, k;
	double u, eps;
	const zmp_point *a, *b;

	if (v->npoints == 0)
		return -1;
	eps = 1e-9 * v->points[hi].freq_hz;
	if (f < v->points[0].freq_hz - eps || f > v->points[hi].freq_hz + eps)
		return -1;
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;
		if (v->points[mid].freq_hz <= f)
			lo = mid;
		else
			hi = mid;
	}
	a = &v->points[lo];
	b = &v->points[hi];
	if (fabs(f - a->freq_hz) <= eps || hi == lo) {
		*out = *a;
		return 0;
	}
	if (fabs(f - b->freq_hz) <= eps) {
		*out = *b;
		return 0;
	}
	u = log(f / a->freq_hz) / log(b->freq_hz / a->freq_hz);
	*out = *a;
	out->freq_hz = f;
	{
		/* every plotted/printed quantity, linearly in log f */
		double *o[] = { &out->gain_db, &out->phase_deg, &out->lin_gain_db,
		                &out->lin_phase_deg, &out->margin, &out->peak_margin,
		                &out->cop_gain_db, &out->cop_phase_deg, &out->lin_cop_gain_db,
		                &out->lin_cop_phase_deg, &out->peak_ltr };
		const double av[] = { a->gain_db, a->phase_deg, a->lin_gain_db,
		                      a->lin_phase_deg, a->margin, a->peak_margin,
		                      a->cop_gain_db, a->cop_phase_deg, a->lin_cop_gain_db,
		                      a->lin_cop_phase_deg, a->peak_ltr };
		const double bv[] = { b->gain_db, b->phase_deg, b->lin_gain_db,
		                      b->lin_phase_deg, b->margin, b->peak_margin,
		                      b->cop_gain_db, b->cop_phase_deg, b->lin_cop_gain_db,
		                      b->lin_cop_phase_deg, b->peak_ltr };
		for (k = 0; k < 11; k++)
			*o[k] = av[k] + u * (bv[k] - av[k]);
	}
	if (b->state != ZMP_PT_SIMULATED)
		out->state = b->state;
	return 0;
}

int
results_delta(const zmp_vehicle_result *b, const zmp_vehicle_result *v, zmp_delta *d)
{
	int i, n = 0;

	memset(d, 0, sizeof *d);
	if (b->npoints == 0 || v->npoints == 0)
		return 0;
	d->points = malloc(b->npoints * sizeof *d->points);
	if (d->points == NULL)
		return -1;
	for (i = 0; i < b->npoints; i++) {
		const zmp_point *p = &b->points[i];
		zmp_point q;
		/* every baseline point is in its own band: the overlap is where
		 * the variant has a value */
		if (results_point_at(v, p->freq_hz, &q) != 0)
			continue;
		d->points[n].freq_hz = p->freq_hz;
		d->points[n].delta_gain_db = q.gain_db - p->gain_db;
		d->points[n].delta_phase_deg = zmp_wrap_deg(q.phase_deg - p->phase_deg);
		n++;
	}
	d->npoints = n;
	for (i = 0; i < ZMP_NMETRICS; i++)
		*zmp_metric_ptr(&d->metrics, i) =
		    zmp_metric_get(&v->metrics, i) - zmp_metric_get(&b->metrics, i);
	return 0;
}

void
results_delta_free(zmp_delta *d)
{
	free(d->points);
	d->points = NULL;
	d->npoints = 0;
}

void
results_free(zmp_results *r)
{
	int i;

	for (i = 0; i < r->nfamily; i++)
		results_vehicle_free(&r->family[i]);
	free(r->family);
	r->family = NULL;
	r->nfamily = 0;
	results_vehicle_free(&r->baseline);
	if (r->has_variant)
		results_vehicle_free(&r->variant);
	results_delta_free(&r->delta);
	measured_free(r->measured);
	free(r->measured);
	r->measured = NULL;
	manoeuvre_set_free(r->manoeuvre);
	r->manoeuvre = NULL;
	design_free(r->design);
	r->design = NULL;
}

void
results_trace_free(zmp_trace *tr)
{
	free(tr->t);
	free(tr->steer);
	free(tr->y_zmp);
	free(tr->roll);
	free(tr->a_y);
	memset(tr, 0, sizeof *tr);
}
