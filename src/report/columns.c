/* columns.c - the column and key lists (see columns.h). */
#include "report/columns.h"

#include <stdio.h>

#include <math.h>

#include "core/base/units.h"

static const char *const point_keys[REPORT_NPOINT] = {
	"freq_hz", "gain_db", "phase_deg", "lin_gain_db", "lin_phase_deg",
	"margin", "peak_margin"
};
/* margin 2|G|delta0/T and peak_margin 2max|y_zmp|/T: 1 is wheel lift */
static const char *const point_units[REPORT_NPOINT] = {
	"Hz", "dB", "deg", "dB", "deg", "-", "-"
};

const char *
report_point_key(int k)
{
	return point_keys[k];
}

const char *
report_point_unit(int k)
{
	return point_units[k];
}

double
report_point_value(const zmp_point *p, int k)
{
	switch (k) {
	case 0: return p->freq_hz;
	case 1: return p->gain_db;
	case 2: return p->phase_deg;
	case 3: return p->lin_gain_db;
	case 4: return p->lin_phase_deg;
	case 5: return p->margin;
	default: return p->peak_margin;
	}
}

static const char *const tyre_keys[REPORT_NTYRE] = {
	"cop_gain_db", "cop_phase_deg", "lin_cop_gain_db", "lin_cop_phase_deg",
	"peak_ltr", "lift_time_s", "settled", "settle_residual", "spun"
};

const char *
report_tyre_key(int k)
{
	return tyre_keys[k];
}

double
report_tyre_value(const zmp_point *p, int k)
{
	switch (k) {
	case 0: return p->cop_gain_db;
	case 1: return p->cop_phase_deg;
	case 2: return p->lin_cop_gain_db;
	case 3: return p->lin_cop_phase_deg;
	case 4: return p->peak_ltr;
	case 5: return p->lift_by != ZMP_LIFT_NONE ? p->lift_time_s : NAN;
	case 6: return p->settled;
	case 7: return p->settle_residual;
	default: return p->spun;
	}
}

const char *
report_lift_by(const zmp_point *p)
{
	return p->lift_by == ZMP_LIFT_ZMP || p->lift_by == ZMP_LIFT_LOAD
	       ? zmp_lift_by_words[p->lift_by] : "";
}

const char *
report_lift_wheel(const zmp_point *p)
{
	return p->lift_by != ZMP_LIFT_NONE && p->lift_wheel >= 0 && p->lift_wheel < 6
	       ? zmp_lift_wheel_words[p->lift_wheel] : "";
}

static const char *const delta_keys[REPORT_NDELTA] = {
	"freq_hz", "delta_gain_db", "delta_phase_deg"
};

const char *
report_delta_key(int k)
{
	return delta_keys[k];
}

double
report_delta_value(const zmp_delta_point *p, int k)
{
	return k == 0 ? p->freq_hz : k == 1 ? p->delta_gain_db : p->delta_phase_deg;
}

/* in the order of zmp_metric_names */
static const char *const metric_units[ZMP_NMETRICS] = {
	"dB", "dB", "Hz", "dB", "Hz", "Hz", "-", "m", "deg", "Hz", "dB", "dB", "-", "deg",
	"dB", "Hz", "dB", "Hz",
	"deg/g", "deg/g", "deg/g", "1/s", "m/s", "m/s", "g", "g"
};

const char *
report_metric_key(int i)
{
	return zmp_metric_names[i];
}

const char *
report_metric_unit(int i)
{
	return metric_units[i];
}

static const struct { const char *key, *unit; int summary; } derived[REPORT_NDERIVED] = {
	{ "mass", "kg", 1 },
	{ "sprung_mass", "kg", 1 },
	{ "cg_height", "m", 1 },
	{ "h_s", "m", 1 },
	{ "roll_inertia", "kg*m^2", 1 },
	{ "roll_inertia_axis", "kg*m^2", 1 },
	{ "pitch_inertia", "kg*m^2", 1 },
	{ "yaw_inertia", "kg*m^2", 1 },
	{ "product_inertia_xz", "kg*m^2", 1 },
	{ "cg_to_front_axle", "m", 1 },
	{ "cg_to_rear_axle", "m", 1 },
	{ "ssf", "-", 1 },
	/* beyond the batch contract's list: useful and harmless */
	{ "track_width", "m", 1 },
	{ "product_inertia_yz", "kg*m^2", 0 },
	{ "sprung_cg_height", "m", 1 },
	/* axles' cornering stiffnesses, shown with a tyre file only
	 * (report_derived_applies): there they may be the file's */
	{ "cornering_stiffness_front", "N/rad", 1 },
	{ "cornering_stiffness_rear", "N/rad", 1 },
	{ "trim_steer", "rad", 0 },
};
#define DERIVED_CF 15   /* the first of the two */

int
report_derived_applies(const zmp_vehicle_result *r, int k)
{
	if (k != DERIVED_CF && k != DERIVED_CF + 1)
		return 1;
	return r->derived.tyre.tir[0].loaded || r->derived.tyre.tir[1].loaded;
}

const char *
report_derived_key(int k)
{
	return derived[k].key;
}

const char *
report_derived_unit(int k)
{
	return derived[k].unit;
}

int
report_derived_in_summary(int k)
{
	return derived[k].summary;
}

double
report_derived_value(const zmp_vehicle_result *r, int k)
{
	const zmp_derived *d = &r->derived;
	const double v[REPORT_NDERIVED] = {
		d->m, d->ms, d->h, d->hs, d->Ixx, d->IxxR, d->Iyy, d->Izz, d->Ixz,
		d->a, d->b, d->ssf, d->T, d->Iyz, d->zs, d->Cf, d->Cr, r->delta_trim
	};
	return v[k];
}

/* divisor 1 leaves the value exactly as stored */
static const struct { const char *key, *unit, *shown; double div; } tests[REPORT_NTEST] = {
	{ "speed", "m/s", "m/s", 1 },
	{ "steer_amplitude", "rad", "deg", ZMP_DEG },
	{ "bank_angle", "rad", "deg", ZMP_DEG },
	{ "f_min", "Hz", "Hz", 1 },
	{ "f_max", "Hz", "Hz", 1 },
	{ "points", "-", "-", 1 },
	{ "settle", "periods", "periods", 1 },
	{ "cycles", "periods", "periods", 1 },
	{ "tolerance", "-", "-", 1 },
};

const char *
report_test_key(int k)
{
	return tests[k].key;
}

const char *
report_test_shown_unit(int k)
{
	return tests[k].shown;
}

double
report_test_value(const zmp_test *t, int k)
{
	const double v[REPORT_NTEST] = {
		t->speed, t->steer_amplitude, t->bank_angle, t->f_min, t->f_max,
		t->points, t->settle, t->cycles, t->tolerance
	};
	return v[k];
}

double
report_test_shown(const zmp_test *t, int k)
{
	return report_test_value(t, k) / tests[k].div;
}

const char *
report_spacing_name(zmp_spacing s)
{
	return zmp_spacing_words[s == ZMP_SPACING_LINEAR];
}

const char *
report_propagation_name(zmp_propagation p)
{
	return zmp_propagation_words[p == ZMP_PROP_INTEGRATE];
}

const char *
report_chirp_key(int k)
{
	static const char *const keys[REPORT_NCHIRP] = { "coherence" };

	return keys[k];
}

double
report_chirp_value(const zmp_point *p, int k)
{
	(void)k;
	return p->coherence;
}

const char *
report_excitation_name(zmp_excitation e)
{
	return zmp_excitation_words[e == ZMP_EXC_CHIRP];
}

const char *
report_sweep_name(zmp_sweep_law s)
{
	return zmp_sweep_words[s == ZMP_SWEEP_LINEAR];
}

const char *
report_estimator_name(zmp_estimator e)
{
	return zmp_estimator_words[e == ZMP_EST_STFT ? 1 : e == ZMP_EST_H1 ? 2 : 0];
}

const report_trace_col report_trace_cols[REPORT_NTRACE] = {
	{ "t", "s", "from the trim", "s", 1 },
	{ "steer", "rad", "road wheel", "deg", 180 / M_PI },
	{ "y_zmp", "m", "ISO, left +", "m", 1 },
	{ "roll", "rad", "suspension roll phi", "deg", 180 / M_PI },
	{ "a_y", "m/s^2", "CG lateral acceleration", "m/s^2", 1 },
};

const char *
report_trace_name(int k)
{
	return report_trace_cols[k].name;
}

const double *
report_trace_column(const zmp_trace *tr, int k)
{
	const double *a[REPORT_NTRACE] = { tr->t, tr->steer, tr->y_zmp, tr->roll, tr->a_y };
	return a[k];
}

void
report_trace_label(char *buf, size_t len, int k)
{
	const char *u = report_trace_cols[k].unit;
	size_t n;

	n = (size_t)snprintf(buf, len, "%s_", report_trace_cols[k].name);
	for (; *u && n + 1 < len; u++)
		if (*u != '^')
			buf[n++] = *u == '/' ? '_' : *u;
	if (n < len)
		buf[n] = '\0';
}

static const char *const measured_keys[REPORT_NMEASURED] = {
	"freq_hz", "gain_db", "phase_deg", "coherence", "low_coherence"
};

const char *
report_measured_key(int k)
{
	return measured_keys[k];
}

double
report_measured_value(const zmp_measured_point *p, int k)
{
	switch (k) {
	case 0: return p->freq_hz;
	case 1: return p->valid ? p->gain_db : NAN;
	case 2: return p->valid ? p->phase_deg : NAN;
	case 3: return p->coherence;
	default: return p->low_coherence;
	}
}

static const char *const measured_cop_keys[REPORT_NMEASURED_COP] = {
	"cop_gain_db", "cop_phase_deg", "cop_coherence"
};

const char *
report_measured_cop_key(int k)
{
	return measured_cop_keys[k];
}

double
report_measured_cop_value(const zmp_measured_point *p, int k)
{
	switch (k) {
	case 0: return p->cop_valid ? p->cop_gain_db : NAN;
	case 1: return p->cop_valid ? p->cop_phase_deg : NAN;
	default: return p->cop_coherence;
	}
}
