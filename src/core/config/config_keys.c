/* config_keys.c - the keys of a .cfg file and what their values must be.
 *
 * One table per section; each entry names its field in the parameter record
 * (doc/config.md section 2 for the keys and units, section 4 for the bounds).
 * Building parameters, reading values back and validation all walk these
 * tables, so no list elsewhere has to stay in step with them.
 */
#include "core/config/config_int.h"
#include "core/response/chirp.h"
#include "core/model/vehicle.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG(x) ((x) / ZMP_DEG)

static int sprung_within_mass(const void *rec, zmp_err *err);
static int band_in_order(const void *rec, zmp_err *err);
static int sweep_holds_cycles(const void *rec, zmp_err *err);

#define VNUM(n, q, req, field, bd) \
	{ n, q, KT_NUM, req, 1.0, offsetof(zmp_vehicle, field), bd, 0, 0, NULL, NULL }

const keydef cfg_vkeys[] = {
	{ "name", ZMP_Q_NONE, KT_TEXT, 0, 1.0, offsetof(zmp_vehicle, name), BD_NONE, 0, 0, NULL, NULL },
	VNUM("mass", ZMP_Q_MASS, 1, mass, BD_POSITIVE),
	{ "sprung_mass", ZMP_Q_MASS, KT_NUM, 1, 1.0, offsetof(zmp_vehicle, sprung_mass),
	  BD_POSITIVE, 0, 0, sprung_within_mass, NULL },
	VNUM("cg_to_front_axle", ZMP_Q_LENGTH, 1, cg_to_front_axle, BD_POSITIVE),
	VNUM("cg_to_rear_axle", ZMP_Q_LENGTH, 1, cg_to_rear_axle, BD_POSITIVE),
	VNUM("track_width", ZMP_Q_LENGTH, 1, track_width, BD_POSITIVE),
	VNUM("cg_height", ZMP_Q_LENGTH, 1, cg_height, BD_POSITIVE),
	/* any value: vehicle_derive insists on h_s > 0 */
	VNUM("roll_axis_height", ZMP_Q_LENGTH, 1, roll_axis_height, BD_NONE),
	VNUM("unsprung_cg_height", ZMP_Q_LENGTH, 1, unsprung_cg_height, BD_POSITIVE),
	VNUM("roll_inertia", ZMP_Q_INERTIA, 1, roll_inertia, BD_POSITIVE),
	VNUM("pitch_inertia", ZMP_Q_INERTIA, 0, pitch_inertia, BD_NONNEG),
	VNUM("yaw_inertia", ZMP_Q_INERTIA, 1, yaw_inertia, BD_POSITIVE),
	VNUM("product_inertia_xz", ZMP_Q_INERTIA, 0, product_inertia_xz, BD_NONE),
	VNUM("product_inertia_yz", ZMP_Q_INERTIA, 0, product_inertia_yz, BD_NONE),
	VNUM("cornering_stiffness_front", ZMP_Q_CORNERING, 1, cornering_stiffness_front,
	     BD_POSITIVE),
	VNUM("cornering_stiffness_rear", ZMP_Q_CORNERING, 1, cornering_stiffness_rear,
	     BD_POSITIVE),
	VNUM("roll_stiffness", ZMP_Q_ROLL_STIFFNESS, 1, roll_stiffness, BD_POSITIVE),
	VNUM("roll_damping", ZMP_Q_ROLL_DAMPING, 1, roll_damping, BD_NONNEG),
	{ "roll_stiffness_front_share", ZMP_Q_NONE, KT_NUM, 0, 1.0,
	  offsetof(zmp_vehicle, roll_stiffness_front_share), BD_RANGE, 0, 1, NULL, NULL },
	/* handwheel angles (manoeuvres, logs) over road-wheel angles */
	{ "steering_ratio", ZMP_Q_NONE, KT_NUM, 0, 1.0,
	  offsetof(zmp_vehicle, steering_ratio), BD_RANGE_OPEN_LO, 0, 100, NULL, NULL },
	/* wheel camber (doc/physics.md §18.2): ISO inclination per roll angle,
	 * and the static camber, degrees without a unit, top outward positive */
	{ "camber_gain_front", ZMP_Q_NONE, KT_NUM, 0, 1.0,
	  offsetof(zmp_vehicle, camber_gain_front), BD_RANGE, -5, 5, NULL, NULL },
	{ "camber_gain_rear", ZMP_Q_NONE, KT_NUM, 0, 1.0,
	  offsetof(zmp_vehicle, camber_gain_rear), BD_RANGE, -5, 5, NULL, NULL },
	{ "static_camber_front", ZMP_Q_ANGLE, KT_NUM, 0, ZMP_DEG,
	  offsetof(zmp_vehicle, static_camber_front), BD_ANGLE_ABS, 0, 15 * ZMP_DEG, NULL, NULL },
	{ "static_camber_rear", ZMP_Q_ANGLE, KT_NUM, 0, ZMP_DEG,
	  offsetof(zmp_vehicle, static_camber_rear), BD_ANGLE_ABS, 0, 15 * ZMP_DEG, NULL, NULL },
	/* FMVSS 126's rating (doc/physics.md §19.4); 0 or not set: the folded mass */
	VNUM("gvwr", ZMP_Q_MASS, 0, gvwr, BD_NONNEG),
};

#define YNUM(n, field, bd, lo, hi) \
	{ n, ZMP_Q_NONE, KT_NUM, 0, 1.0, offsetof(zmp_vehicle, tyre.field), bd, lo, hi, NULL, NULL }

/* doc/config.md §6: the ranges where the Magic Formula stays a tyre. */
const keydef cfg_ykeys[] = {
	YNUM("friction", friction, BD_RANGE_OPEN_LO, 0, 3),
	YNUM("friction_load_sensitivity", friction_load_sensitivity, BD_RANGE, -0.25, 0.25),
	YNUM("shape_factor", shape_factor, BD_RANGE, 1, 2),
	YNUM("curvature_factor", curvature_factor, BD_RANGE, -10, 1),
	YNUM("stiffness_peak_load", stiffness_peak_load, BD_RANGE_OPEN_LO, 0, 100),
	/* Magic Formula property files (doc/config.md §9), at CFG_YTEXT0: the
	 * paths are in valset.ytext, the files read into tyre.tir */
	{ "file", ZMP_Q_NONE, KT_TEXT, 0, 1.0, offsetof(zmp_vehicle, tyre.given[0]), BD_NONE,
	  0, 0, NULL, NULL },
	{ "file_front", ZMP_Q_NONE, KT_TEXT, 0, 1.0, offsetof(zmp_vehicle, tyre.given[1]),
	  BD_NONE, 0, 0, NULL, NULL },
	{ "file_rear", ZMP_Q_NONE, KT_TEXT, 0, 1.0, offsetof(zmp_vehicle, tyre.given[2]),
	  BD_NONE, 0, 0, NULL, NULL },
	/* 0: each file's INFLPRES */
	{ "inflation_pressure", ZMP_Q_PRESSURE, KT_NUM, 0, 1.0,
	  offsetof(zmp_vehicle, tyre.inflation_pressure), BD_RANGE, 0, 1e7, NULL, NULL },
};

/* doc/config.md §8.  Rates are handwheel angles per second, degrees per
 * second without a unit (as angles are degrees); a scale factor is at most
 * 20 x delta_03g; every duration at most 600 s, so no manoeuvre can ask
 * for hours of simulation. */
#define MKEY(n, q, factor, field, bd, lo, hi) \
	{ n, q, KT_NUM, 0, factor, offsetof(zmp_manoeuvres, field), bd, lo, hi, NULL, NULL }
#define MRATE(n, field) MKEY(n, ZMP_Q_ANGULAR_RATE, ZMP_DEG, field, BD_RATE, 0, 1e5 * ZMP_DEG)
#define MTIME(n, field, bd) MKEY(n, ZMP_Q_TIME, 1.0, field, bd, 0, 600)
#define MSCALE(n, field) MKEY(n, ZMP_Q_NONE, 1.0, field, BD_RANGE_OPEN_LO, 0, 20)

const keydef cfg_mkeys[] = {
	MKEY("sis.speed", ZMP_Q_SPEED, 1.0, sis.speed, BD_POSITIVE, 0, 0),
	MRATE("sis.rate", sis.rate),
	MKEY("sis.lateral_acceleration", ZMP_Q_ACCEL, 1.0, sis.lateral_acceleration,
	     BD_RANGE_OPEN_LO, 0, 50),
	MTIME("sis.max_time", sis.max_time, BD_RANGE_OPEN_LO),
	MRATE("j-turn.rate", jturn.rate),
	MSCALE("j-turn.scale", jturn.scale),
	MTIME("j-turn.hold", jturn.hold, BD_RANGE),
	MRATE("fishhook.rate", fishhook.rate),
	MSCALE("fishhook.scale", fishhook.scale),
	MRATE("fishhook.roll_rate", fishhook.roll_rate),
	MTIME("fishhook.dwell", fishhook.dwell, BD_RANGE),
	MTIME("fishhook.hold", fishhook.hold, BD_RANGE),
	MTIME("fishhook.return_time", fishhook.return_time, BD_RANGE_OPEN_LO),
	MTIME("fishhook.max_dwell", fishhook.max_dwell, BD_RANGE),
	MKEY("sine-dwell.frequency", ZMP_Q_FREQUENCY, 1.0, sine_dwell.frequency,
	     BD_RANGE_OPEN_LO, 0, 100),
	MSCALE("sine-dwell.scale", sine_dwell.scale),
	MTIME("sine-dwell.dwell", sine_dwell.dwell, BD_RANGE),
	MTIME("sine-dwell.after", sine_dwell.after, BD_RANGE),
	/* FMVSS 126's entry speed (80 km/h, 50 mph in NHTSA's procedure) */
	MKEY("sine-dwell.speed", ZMP_Q_SPEED, 1.0, sine_dwell.speed, BD_POSITIVE, 0, 0),
	MRATE("step.rate", step.rate),
	MKEY("step.amplitude", ZMP_Q_ANGLE, ZMP_DEG, step.amplitude, BD_ANGLE_OPEN, 0,
	     90 * ZMP_DEG),
	MTIME("step.hold", step.hold, BD_RANGE),
	/* the CSV of a steer profile (doc/config.md §7); relative to the file
	 * that names it */
	{ "profile.file", ZMP_Q_NONE, KT_TEXT, 0, 1.0, offsetof(zmp_manoeuvres, profile.file),
	  BD_NONE, 0, 0, NULL, NULL },
};

int
cfg_mkey_file(void)
{
	return NMKEYS - 1;
}

int
cfg_mkey_section(int i)
{
	const char *dot = strchr(cfg_mkeys[i].name, '.');
	size_t n = (size_t)(dot - cfg_mkeys[i].name);
	int k;

	for (k = 0; k < ZMP_MAN_N; k++)
		if (strlen(zmp_manoeuvre_words[k]) == n
		    && strncmp(zmp_manoeuvre_words[k], cfg_mkeys[i].name, n) == 0)
			return k;
	return -1;
}

const char *
cfg_mkey_short(int i)
{
	return strchr(cfg_mkeys[i].name, '.') + 1;
}

int
cfg_mkey_index(int kind, const char *key)
{
	size_t n = strlen(zmp_manoeuvre_words[kind]);
	int i;

	for (i = 0; i < NMKEYS; i++)
		if (strncmp(cfg_mkeys[i].name, zmp_manoeuvre_words[kind], n) == 0
		    && cfg_mkeys[i].name[n] == '.' && strcmp(cfg_mkeys[i].name + n + 1, key) == 0)
			return i;
	return -1;
}

#define PNUM(n, q, req, field, bd) \
	{ n, q, KT_NUM, req, 1.0, offsetof(zmp_payload, field), bd, 0, 0, NULL, NULL }

const keydef cfg_pkeys[] = {
	PNUM("mass", ZMP_Q_MASS, 1, mass, BD_POSITIVE),
	/* any value: vehicle_derive keeps the laden CG between the axles */
	PNUM("x", ZMP_Q_LENGTH, 1, x, BD_NONE),
	PNUM("height", ZMP_Q_LENGTH, 1, height, BD_POSITIVE),
	PNUM("roll_inertia", ZMP_Q_INERTIA, 0, roll_inertia, BD_NONNEG_TERSE),
	PNUM("pitch_inertia", ZMP_Q_INERTIA, 0, pitch_inertia, BD_NONNEG_TERSE),
	PNUM("yaw_inertia", ZMP_Q_INERTIA, 0, yaw_inertia, BD_NONNEG_TERSE),
};

#define TKEY(n, q, type, factor, field, bd, lo, hi, rel) \
	{ n, q, type, 0, factor, offsetof(zmp_test, field), bd, lo, hi, rel, NULL }

#define TCHOICE(n, field, words) \
	{ n, ZMP_Q_NONE, KT_CHOICE, 0, 1.0, offsetof(zmp_test, field), BD_CHOICE, 0, 0, NULL, \
	  words }


const keydef cfg_tkeys[] = {
	TKEY("speed", ZMP_Q_SPEED, KT_NUM, 1.0, speed, BD_POSITIVE, 0, 0, NULL),
	TKEY("steer_amplitude", ZMP_Q_ANGLE, KT_NUM, ZMP_DEG, steer_amplitude,
	     BD_ANGLE_OPEN, 0, 90 * ZMP_DEG, NULL),
	/* the amplitude family's steers (doc/physics.md §12), each bounded
	 * as steer_amplitude is */
	TKEY("amplitudes", ZMP_Q_ANGLE, KT_LIST, ZMP_DEG, amplitudes,
	     BD_ANGLE_OPEN, 0, 90 * ZMP_DEG, NULL),
	TKEY("bank_angle", ZMP_Q_ANGLE, KT_NUM, ZMP_DEG, bank_angle,
	     BD_ANGLE_ABS, 0, 90 * ZMP_DEG, NULL),
	TKEY("f_min", ZMP_Q_FREQUENCY, KT_NUM, 1.0, f_min, BD_POSITIVE, 0, 0, NULL),
	TKEY("f_max", ZMP_Q_FREQUENCY, KT_NUM, 1.0, f_max, BD_AT_MOST, 0, 1000,
	     band_in_order),
	TKEY("points", ZMP_Q_NONE, KT_INT, 1.0, points, BD_INT_RANGE, 2, 10000, NULL),
	TCHOICE("spacing", spacing, zmp_spacing_words),
	TKEY("settle", ZMP_Q_NONE, KT_INT, 1.0, settle, BD_INT_RANGE, 0, 1000, NULL),
	TKEY("cycles", ZMP_Q_NONE, KT_INT, 1.0, cycles, BD_INT_RANGE, 1, 1000, NULL),
	TKEY("tolerance", ZMP_Q_NONE, KT_NUM, 1.0, tolerance, BD_TOLERANCE, 1e-14, 1e-2,
	     NULL),
	TCHOICE("model", model, zmp_model_words),
	TKEY("spin_sideslip", ZMP_Q_ANGLE, KT_NUM, ZMP_DEG, spin_sideslip,
	     BD_ANGLE_OPEN, 0, 90 * ZMP_DEG, NULL),
	TKEY("steer_limit", ZMP_Q_ANGLE, KT_NUM, ZMP_DEG, steer_limit,
	     BD_ANGLE_OPEN, 0, 90 * ZMP_DEG, NULL),
	TCHOICE("propagation", propagation, zmp_propagation_words),
	/* doc/physics.md §14: the swept sine */
	TCHOICE("excitation", excitation, zmp_excitation_words),
	TCHOICE("sweep", sweep, zmp_sweep_words),
	TKEY("sweep_time", ZMP_Q_TIME, KT_NUM, 1.0, sweep_time, BD_RANGE_OPEN_LO, 0, 3600,
	     sweep_holds_cycles),
	TCHOICE("estimator", estimator, zmp_estimator_words),
};

/* doc/config.md §7: how a measured log is read */
const keydef cfg_lkeys[] = {
	{ "ay_kind", ZMP_Q_NONE, KT_CHOICE, 0, 1.0, offsetof(zmp_test, measured.ay_kind),
	  BD_CHOICE, 0, 0, NULL, zmp_ay_kind_words },
};

#define COUNT(a) ((int)(sizeof a / sizeof a[0]))
_Static_assert(COUNT(cfg_vkeys) == NVKEYS, "NVKEYS is cfg_vkeys' size");
_Static_assert(COUNT(cfg_pkeys) == NPKEYS, "NPKEYS is cfg_pkeys' size");
_Static_assert(COUNT(cfg_tkeys) == NTKEYS, "NTKEYS is cfg_tkeys' size");
_Static_assert(COUNT(cfg_ykeys) == NYKEYS, "NYKEYS is cfg_ykeys' size");
_Static_assert(COUNT(cfg_lkeys) == NLKEYS, "NLKEYS is cfg_lkeys' size");
_Static_assert(COUNT(cfg_mkeys) == NMKEYS, "NMKEYS is cfg_mkeys' size");

#define SEC(kind, label, prefix, bare, keys, rec, slots, sec, nsec) \
	{ kind, label, prefix, bare, keys, COUNT(keys), rec, offsetof(valset, slots), \
	  offsetof(valset, sec), nsec, 0, 0 }
#define SEC_TEXT(kind, label, prefix, bare, keys, rec, slots, sec, nsec, text) \
	{ kind, label, prefix, bare, keys, COUNT(keys), rec, offsetof(valset, slots), \
	  offsetof(valset, sec), nsec, 1, offsetof(valset, text) }

const cfg_sectiondef cfg_sections[CFG_NSEC] = {
	SEC_TEXT(CFG_SEC_VEHICLE, "vehicle", "vehicle.", 1, cfg_vkeys, CFG_REC_VEHICLE, v, vsec,
	         1, name),
	SEC(CFG_SEC_TEST, "test", "test.", 1, cfg_tkeys, CFG_REC_TEST, t, tsec, 1),
	SEC_TEXT(CFG_SEC_TYRE, "tyre", "tyre.", 1, cfg_ykeys, CFG_REC_VEHICLE, y, ysec, 1, ytext),
	SEC(CFG_SEC_MEASURED, "measured", "measured.", 1, cfg_lkeys, CFG_REC_TEST, l, lsec, 1),
	SEC_TEXT(CFG_SEC_MANOEUVRE, "manoeuvre", "manoeuvre.", 0, cfg_mkeys, CFG_REC_MANOEUVRES,
	         m, msec, ZMP_MAN_N, mfile),
	/* one per payload: its slots and header are in its payload_l */
	{ CFG_SEC_PAYLOAD, "payload", "payload.", 0, cfg_pkeys, COUNT(cfg_pkeys),
	  CFG_REC_PAYLOAD, offsetof(payload_l, k), offsetof(payload_l, sec), 1, 0, 0 },
};

const char *
cfg_choice_word(const keydef *k, int i)
{
	int n;

	for (n = 0; k->choices && k->choices[n]; n++)
		if (n == i)
			return k->choices[n];
	return "";
}

int
cfg_choice_index(const keydef *k, const char *word)
{
	int i;

	for (i = 0; k->choices && k->choices[i]; i++)
		if (strcmp(k->choices[i], word) == 0)
			return i;
	return -1;
}

void
cfg_choice_list(const keydef *k, char *buf, size_t len)
{
	size_t used = 0;
	int i, n = 0;

	while (k->choices && k->choices[n])
		n++;
	buf[0] = '\0';
	for (i = 0; i < n && used < len; i++) {
		int w = snprintf(buf + used, len - used, "%s%s",
		                 i == 0 ? "" : i == n - 1 ? " or " : ", ", k->choices[i]);
		if (w < 0)
			break;
		used += (size_t)w;
	}
}

/* ---- relations between keys ------------------------------------------------ */

static int
sprung_within_mass(const void *rec, zmp_err *err)
{
	const zmp_vehicle *v = rec;

	if (v->sprung_mass <= v->mass)
		return 0;
	return zmp_err_key(err, ZMP_EINPUT, "sprung_mass", "must not exceed mass (%.6g kg > %.6g kg)",
	                   v->sprung_mass, v->mass);
}

static int
band_in_order(const void *rec, zmp_err *err)
{
	const zmp_test *t = rec;

	if (t->f_min < t->f_max)
		return 0;
	return zmp_err_key(err, ZMP_EINPUT, "f_min", "must be below f_max (%.6g Hz >= %.6g Hz)",
	                   t->f_min, t->f_max);
}

/* A chirp's sweep must hold its two tapers and more (doc/physics.md §14);
 * checked only when the test is a chirp, so a sine test's unused
 * sweep_time never refuses a config. */
static int
sweep_holds_cycles(const void *rec, zmp_err *err)
{
	const zmp_test *t = rec;
	double n;

	if (t->excitation != ZMP_EXC_CHIRP)
		return 0;
	n = chirp_cycles(t);
	if (n < CHIRP_MIN_CYCLES)
		return zmp_err_key(err, ZMP_EINPUT, "sweep_time", "too short: the sweep from %.6g Hz "
		                   "to %.6g Hz holds %.3g cycles in %.6g s, at least %d needed",
		                   t->f_min / 2, 2 * t->f_max, n, t->sweep_time, CHIRP_MIN_CYCLES);
	/* the record is kept whole: the sweep alone must fit (the decay after
	 * it is the model's, checked by the sweep) */
	n = t->sweep_time * chirp_sample_rate(t);
	if (n > CHIRP_MAX_SAMPLES)
		return zmp_err_key(err, ZMP_EINPUT, "sweep_time", "too long for f_max: %.3g samples "
		                   "at %.6g Hz (limit %ld); shorten sweep_time or lower f_max", n,
		                   chirp_sample_rate(t), CHIRP_MAX_SAMPLES);
	return 0;
}

/* ---- fields ------------------------------------------------------------------ */

int
cfg_keyindex(const keydef *tab, int n, const char *name)
{
	int i;

	for (i = 0; i < n; i++)
		if (strcmp(tab[i].name, name) == 0)
			return i;
	return -1;
}

static void *
field(const keydef *k, void *rec)
{
	return (char *)rec + k->off;
}

double
cfg_field_get(const keydef *k, const void *rec)
{
	const char *f = (const char *)rec + k->off;

	switch (k->type) {
	case KT_INT:
		return *(const int *)(const void *)f;
	case KT_CHOICE:
		return *(const int *)(const void *)f;
	case KT_NUM:
		return *(const double *)(const void *)f;
	case KT_LIST:
		return ((const zmp_numlist *)(const void *)f)->n;
	default:
		return 0;
	}
}

/* The SI value of slot S of key K. */
static double
cfg_slot_si(const keydef *k, const slot *s)
{
	double f = k->default_factor;

	if (s->unit[0] != '\0')
		units_factor(k->q, s->unit, &f, NULL);
	return s->val * f;
}

int
cfg_slot_int(const slot *s)
{
	if (s->val > INT_MAX)
		return INT_MAX;
	if (s->val < INT_MIN)
		return INT_MIN;
	return (int)s->val;
}

const char *
cfg_display_unit(const keydef *k, const slot *s)
{
	if (s->unit[0] != '\0')
		return s->unit;
	if ((k->type != KT_NUM && k->type != KT_LIST) || k->q == ZMP_Q_NONE)
		return "";
	if (k->default_factor == ZMP_DEG)
		return k->q == ZMP_Q_ANGULAR_RATE ? "deg/s" : "deg";
	return units_si_name(k->q);
}

/* A list's numbers in SI units (the slot's unit, or the key's default). */
static void
fill_list(const keydef *k, const slot *s, zmp_numlist *out)
{
	double f = k->default_factor;
	int j;

	if (s->unit[0] != '\0')
		units_factor(k->q, s->unit, &f, NULL);
	memset(out, 0, sizeof *out);
	out->n = s->val >= 0 && s->val <= ZMP_LIST_MAX ? (int)s->val : 0;
	for (j = 0; j < out->n; j++)
		out->v[j] = s->list[j] * f;
}

/* The fields of REC that slots S (N keys of TAB) set; text keys aside. */
static void
fill_record(const keydef *tab, int n, const slot *s, void *rec)
{
	int i;

	for (i = 0; i < n; i++) {
		if (!s[i].set)
			continue;
		switch (tab[i].type) {
		case KT_NUM:
			*(double *)field(&tab[i], rec) = cfg_slot_si(&tab[i], &s[i]);
			break;
		case KT_INT:
			*(int *)field(&tab[i], rec) = cfg_slot_int(&s[i]);
			break;
		case KT_CHOICE:
			*(int *)field(&tab[i], rec) = (int)s[i].val;
			break;
		case KT_LIST:
			fill_list(&tab[i], &s[i], field(&tab[i], rec));
			break;
		case KT_TEXT:
			break;
		}
	}
}

void
cfg_build_params(const valset *vs, const char *defname, zmp_vehicle *v, zmp_test *t)
{
	int j;

	memset(v, 0, sizeof *v);   /* unused payloads too: callers compare records whole */
	snprintf(v->name, sizeof v->name, "%s", vs->v[CFG_VNAME].set ? vs->name : defname);
	zmp_vehicle_defaults(v);
	fill_record(cfg_vkeys, NVKEYS, vs->v, v);
	fill_record(cfg_ykeys, NYKEYS, vs->y, v);
	v->npayloads = vs->npay;
	for (j = 0; j < vs->npay; j++) {
		strcpy(v->payloads[j].name, vs->pay[j].name);
		fill_record(cfg_pkeys, NPKEYS, vs->pay[j].k, &v->payloads[j]);
	}
	memset(t, 0, sizeof *t);   /* padding too: callers compare records whole */
	zmp_test_defaults(t);
	fill_record(cfg_tkeys, NTKEYS, vs->t, t);
	/* sweep_time unset: the estimator's own (doc/physics.md §14.4) */
	if (!vs->t[cfg_keyindex(cfg_tkeys, NTKEYS, "sweep_time")].set)
		t->sweep_time = zmp_sweep_time_default(t->estimator);
	fill_record(cfg_lkeys, NLKEYS, vs->l, t);
}

void
cfg_build_manoeuvres(const valset *vs, zmp_manoeuvres *m)
{
	zmp_manoeuvre_defaults(m);
	fill_record(cfg_mkeys, NMKEYS, vs->m, m);
	/* keys whose absence means something else than a number */
	m->fishhook.dwell_set = vs->m[cfg_mkey_index(ZMP_MAN_FISHHOOK, "dwell")].set;
	m->step.amplitude_set = vs->m[cfg_mkey_index(ZMP_MAN_STEP, "amplitude")].set;
	if (vs->m[cfg_mkey_file()].set)
		snprintf(m->profile.file, sizeof m->profile.file, "%s", vs->mfile);
}

/* ---- validation ----------------------------------------------------------------- */

typedef int (*keycheck)(const keydef *k, const char *key, const void *rec, zmp_err *err);
static int check_magnitude(const keydef *k, const char *key, const void *rec, zmp_err *err);
static int check_bound(const keydef *k, const char *key, const void *rec, zmp_err *err);

/* CHECK on each number of list K in REC, as if it were a number key of its
 * own: "amplitudes: number 3 of 4: must be > 0 and < 90 deg (is 95 deg)". */
static int
check_list(const keydef *k, const char *key, const void *rec, zmp_err *err,
           keycheck check)
{
	const zmp_numlist *l = (const zmp_numlist *)(const void *)((const char *)rec + k->off);
	keydef one = *k;
	char name[ZMP_NAME_MAX + 96];
	int j;

	if (!(l->n >= 0 && l->n <= ZMP_LIST_MAX))
		return zmp_err_key(err, ZMP_EINPUT, key, "at most %d numbers (is %d)",
		                   ZMP_LIST_MAX, l->n);
	one.type = KT_NUM;
	one.off = 0;
	one.relation = NULL;
	for (j = 0; j < l->n; j++) {
		snprintf(name, sizeof name, "%s: number %d of %d", key, j + 1, l->n);
		if (check(&one, name, &l->v[j], err) != 0) {
			if (err != NULL)   /* the key is the list's; NAME only words it */
				snprintf(err->key, sizeof err->key, "%s", key);
			return -1;
		}
	}
	return k->relation != NULL ? k->relation(rec, err) : 0;
}

/* Every number finite and within ZMP_CFG_MAGNITUDE_MAX first: the bounds
 * and the model's products (m U, a^2 C_f / U, ...) then cannot overflow.
 * Callers may pass values that never went through the parser, so NaN is
 * checked here too.  KEY is the name for messages. */
static int
check_magnitude(const keydef *k, const char *key, const void *rec, zmp_err *err)
{
	double x;

	if (k->type == KT_LIST)
		return check_list(k, key, rec, err, check_magnitude);
	if (k->type != KT_NUM)
		return 0;
	x = cfg_field_get(k, rec);
	if (isfinite(x) && fabs(x) <= ZMP_CFG_MAGNITUDE_MAX)
		return 0;
	return zmp_err_key(err, ZMP_EINPUT, key, "out of range: at most %g %s in magnitude "
	                   "(is %.6g %s)", ZMP_CFG_MAGNITUDE_MAX, units_si_name(k->q), x,
	                   units_si_name(k->q));
}

/* K's own bound, then its relation to other keys. */
static int
check_bound(const keydef *k, const char *key, const void *rec, zmp_err *err)
{
	double x = cfg_field_get(k, rec);

	if (k->type == KT_LIST)
		return check_list(k, key, rec, err, check_bound);
	switch (k->bound) {
	case BD_NONE:
		break;
	case BD_POSITIVE:
		if (!(x > 0))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be > 0 (is %.6g %s)", x,
			                   units_si_name(k->q));
		break;
	case BD_NONNEG:
		if (!(x >= 0))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be >= 0 (is %.6g %s)", x,
			                   units_si_name(k->q));
		break;
	case BD_NONNEG_TERSE:
		if (!(x >= 0))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be >= 0");
		break;
	case BD_ANGLE_OPEN:
		if (!(x > k->lo && x < k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be > %g and < %g deg (is %.6g deg)",
			                   DEG(k->lo), DEG(k->hi), DEG(x));
		break;
	case BD_ANGLE_ABS:
		if (!(fabs(x) < k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key,
			                   "must lie between %g and %g deg (is %.6g deg)", -DEG(k->hi), DEG(k->hi), DEG(x));
		break;
	case BD_AT_MOST:
		if (!(x <= k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be at most %g %s (is %.6g %s)",
			                   k->hi, units_si_name(k->q), x, units_si_name(k->q));
		break;
	case BD_INT_RANGE:
		if (!(x >= k->lo && x <= k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be between %d and %d (is %d)",
			                   (int)k->lo, (int)k->hi, (int)x);
		break;
	case BD_CHOICE:
		if (cfg_choice_word(k, (int)x)[0] == '\0' || x != (int)x) {
			char words[256];
			cfg_choice_list(k, words, sizeof words);
			return zmp_err_key(err, ZMP_EINPUT, key, "must be %s", words);
		}
		break;
	case BD_TOLERANCE:
		/* The limits as the man page writes them, not as %g would. */
		if (!(x >= k->lo && x <= k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key,
			                   "must be between 1e-14 and 1e-2 (is %.3g)", x);
		break;
	case BD_RANGE:
		if (!(x >= k->lo && x <= k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be between %g and %g (is %.6g)",
			                   k->lo, k->hi, x);
		break;
	case BD_RANGE_OPEN_LO:
		if (!(x > k->lo && x <= k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key, "must be > %g and at most %g (is %.6g)",
			                   k->lo, k->hi, x);
		break;
	case BD_RATE:
		if (!(x > k->lo && x <= k->hi))
			return zmp_err_key(err, ZMP_EINPUT, key,
			                   "must be > %g and at most %g deg/s (is %.6g deg/s)", DEG(k->lo), DEG(k->hi), DEG(x));
		break;
	}
	return k->relation != NULL ? k->relation(rec, err) : 0;
}

/* Checker for one table over one record (keycheck); PNAME: the payload's
 * name, or NULL. */
static int
walk(const keydef *tab, int n, const char *pname, const void *rec, keycheck check,
     zmp_err *err)
{
	char key[ZMP_NAME_MAX + 64];
	int i;

	for (i = 0; i < n; i++) {
		if (pname != NULL)
			snprintf(key, sizeof key, "payload.%s.%s", pname, tab[i].name);
		else   /* [tyre], [measured] and manoeuvre keys by their full name, as payload keys are */
			snprintf(key, sizeof key, "%s%s", tab == cfg_ykeys ? "tyre."
			         : tab == cfg_lkeys ? "measured." : tab == cfg_mkeys ? "manoeuvre." : "",
			         tab[i].name);
		if (check(&tab[i], key, rec, err) != 0)
			return -1;
	}
	return 0;
}

/* vehicle_derive's message names the key at fault (its error's key). */
static int
derive(const zmp_vehicle *v, zmp_err *err)
{
	zmp_derived d;

	return vehicle_derive(v, &d, err);
}

int
config_validate(const zmp_vehicle *v, const zmp_test *t, zmp_err *err)
{
	int k;

	if (walk(cfg_vkeys, NVKEYS, NULL, v, check_magnitude, err) != 0
	    || walk(cfg_ykeys, NYKEYS, NULL, v, check_magnitude, err) != 0
	    || walk(cfg_tkeys, NTKEYS, NULL, t, check_magnitude, err) != 0
	    || walk(cfg_lkeys, NLKEYS, NULL, t, check_magnitude, err) != 0)
		return -1;
	for (k = 0; k >= 0 && k < v->npayloads && k < ZMP_MAX_PAYLOADS; k++)
		if (walk(cfg_pkeys, NPKEYS, v->payloads[k].name, &v->payloads[k],
		         check_magnitude, err) != 0)
			return -1;

	if (walk(cfg_vkeys, NVKEYS, NULL, v, check_bound, err) != 0)
		return -1;
	if (!(v->npayloads >= 0 && v->npayloads <= ZMP_MAX_PAYLOADS))
		return zmp_err_set(err, ZMP_EINPUT, "payload: at most %d payloads", ZMP_MAX_PAYLOADS);
	for (k = 0; k < v->npayloads; k++)
		if (walk(cfg_pkeys, NPKEYS, v->payloads[k].name, &v->payloads[k],
		         check_bound, err) != 0)
			return -1;
	if (walk(cfg_tkeys, NTKEYS, NULL, t, check_bound, err) != 0
	    || walk(cfg_lkeys, NLKEYS, NULL, t, check_bound, err) != 0)
		return -1;
	/* [tyre] is checked whatever the model: a file that is wrong for one
	 * model is wrong (doc/config.md §6). */
	if (walk(cfg_ykeys, NYKEYS, NULL, v, check_bound, err) != 0)
		return -1;
	return derive(v, err);
}

int
config_validate_manoeuvres(const zmp_manoeuvres *m, zmp_err *err)
{
	if (walk(cfg_mkeys, NMKEYS, NULL, m, check_magnitude, err) != 0
	    || walk(cfg_mkeys, NMKEYS, NULL, m, check_bound, err) != 0)
		return -1;
	return 0;
}

/* ---- key names ------------------------------------------------------------------ */

int
cfg_parse_key(const char *key, keyref *r)
{
	const cfg_sectiondef *d;
	const char *dot, *rest;
	int i;

	memset(r, 0, sizeof *r);
	for (i = 0; i < CFG_NSEC; i++) {
		d = &cfg_sections[i];
		if (strncmp(key, d->prefix, strlen(d->prefix)) != 0)
			continue;
		rest = key + strlen(d->prefix);
		r->kind = d->kind;
		if (d->kind == CFG_SEC_PAYLOAD) {   /* payload.NAME.KEY */
			dot = strrchr(rest, '.');
			if (dot == NULL || dot == rest || (size_t)(dot - rest) >= ZMP_NAME_MAX)
				return -1;
			memcpy(r->pname, rest, (size_t)(dot - rest));
			r->pname[dot - rest] = '\0';
			rest = dot + 1;
		}
		r->idx = cfg_keyindex(d->keys, d->nkeys, rest);
		return r->idx < 0 ? -1 : 0;
	}
	/* a bare KEY, looked up in the sections' order */
	for (i = 0; i < CFG_NSEC; i++) {
		d = &cfg_sections[i];
		if (d->bare && (r->idx = cfg_keyindex(d->keys, d->nkeys, key)) >= 0) {
			r->kind = d->kind;
			return 0;
		}
	}
	return -1;
}

const keydef *
cfg_ref_def(const keyref *r)
{
	return &cfg_sections[r->kind].keys[r->idx];
}

slot *
cfg_ref_slot(valset *vs, const keyref *r, section **sec)
{
	const cfg_sectiondef *d = &cfg_sections[r->kind];
	char *base = (char *)vs;
	int j;

	if (d->kind == CFG_SEC_PAYLOAD) {   /* its slots are its payload's */
		j = cfg_find_payload(vs, r->pname);
		if (j < 0)
			return NULL;
		base = (char *)&vs->pay[j];
	}
	if (sec)
		*sec = (section *)(void *)(base + d->sec)
		       + (d->kind == CFG_SEC_MANOEUVRE ? cfg_mkey_section(r->idx) : 0);
	return (slot *)(void *)(base + d->slots) + r->idx;
}
