/* columns.h - what the outputs are made of: the names, units and order of
 * every column and key that batch, the export and the designer write or
 * show, with the accessor that reads each from the results (doc/output.md
 * §1-§3).  One list each, so a header line and its rows cannot disagree.
 *
 * Units are SI as stored in the results, except where a list says what it
 * shows instead ("shown" unit and the divisor or factor that gets there).
 *
 * Owns: nothing; the tables are static and the accessors read the caller's
 * results.
 */
#ifndef ZMP_REPORT_COLUMNS_H
#define ZMP_REPORT_COLUMNS_H

#include "core/measured/measured.h"
#include "core/analysis/results.h"

/* Name of column K of a list, for report_table_header(). */
typedef const char *(*report_name_fn)(int k);

/* ---- a sweep point: freq_hz gain_db ... peak_margin ------------------- */
#define REPORT_NPOINT 7
const char *report_point_key(int k);
const char *report_point_unit(int k);
double report_point_value(const zmp_point *p, int k);

/* ---- a point's tyre-load keys (doc/output.md §5): after every column
 * above, so the original columns keep their places.  lift_time_s is not finite
 * (an empty cell) when no wheel lifted; settled and spun are 1 or 0. ----- */
#define REPORT_NTYRE 9
const char *report_tyre_key(int k);
double report_tyre_value(const zmp_point *p, int k);
#define REPORT_TYRE_LIFT_TIME 5   /* the index of lift_time_s */
#define REPORT_TYRE_SETTLED 6
#define REPORT_TYRE_SPUN 8
/* The lift's criterion ("zmp", "load") and wheel ("front-left", ...,
 * "left", "right"): "" when no wheel lifted. */
const char *report_lift_by(const zmp_point *p);
const char *report_lift_wheel(const zmp_point *p);

/* ---- the variant - baseline difference at one frequency --------------- */
#define REPORT_NDELTA 3
const char *report_delta_key(int k);   /* freq_hz delta_gain_db delta_phase_deg */
double report_delta_value(const zmp_delta_point *p, int k);

/* ---- metrics (the core's keys and order: zmp_metric_names) ------------ */
const char *report_metric_key(int i);
const char *report_metric_unit(int i);

/* ---- derived values of a vehicle (payloads folded in) ----------------- */
#define REPORT_NDERIVED 18
const char *report_derived_key(int k);
const char *report_derived_unit(int k);
/* 1 if the export's summaries list it (the batch output lists all). */
int report_derived_in_summary(int k);
double report_derived_value(const zmp_vehicle_result *r, int k);
/* 0 when derived value K does not belong in R's output: the axles'
 * cornering stiffnesses appear with a tyre file only (doc/output.md §2). */
int report_derived_applies(const zmp_vehicle_result *r, int k);

/* ---- test conditions (the numbers of [test]; spacing is text) --------- */
#define REPORT_NTEST 9
const char *report_test_key(int k);
const char *report_test_shown_unit(int k);   /* as the summaries show it */
double report_test_value(const zmp_test *t, int k);
double report_test_shown(const zmp_test *t, int k);
const char *report_spacing_name(zmp_spacing s);   /* "linear" or "log" */
const char *report_propagation_name(zmp_propagation p);  /* "exact" or "integrate" */

/* ---- a chirp's point keys (doc/output.md §2), only in chirp runs --- */
#define REPORT_NCHIRP 1
const char *report_chirp_key(int k);     /* coherence */
double report_chirp_value(const zmp_point *p, int k);
const char *report_excitation_name(zmp_excitation e);   /* "sine", "chirp" */
const char *report_sweep_name(zmp_sweep_law s);         /* "log", "linear" */
const char *report_estimator_name(zmp_estimator e);     /* "ratio", "stft", "h1" */

/* ---- a time trace: t steer y_zmp roll a_y ----------------------------- */
#define REPORT_NTRACE 5
typedef struct report_trace_col {
	const char *name;        /* batch header and JSON key: "a_y" */
	const char *unit;        /* SI, as written: "m/s^2" */
	const char *note;        /* what it is, for data headers: "CG lateral acceleration" */
	const char *shown_unit;  /* as the designer plots it: "deg" for radians */
	double shown_scale;      /* value * shown_scale is in shown_unit */
} report_trace_col;
extern const report_trace_col report_trace_cols[REPORT_NTRACE];
const char *report_trace_name(int k);
/* The samples of column K (tr->n of them). */
const double *report_trace_column(const zmp_trace *tr, int k);
/* "NAME_UNIT" with the unit's '/' as '_' and '^' dropped: "a_y_m_s2", the
 * column label of the export's trace.dat.  BUF of LEN bytes. */
void report_trace_label(char *buf, size_t len, int k);

/* ---- a measured log's point (doc/output.md §6): JSON keys as they are,
 * TSV/CSV columns after every other as measured_ + the key but freq_hz
 * (the row's).  gain_db and phase_deg are not finite (null, an empty
 * cell) where the steer has no power; low_coherence is 1 or 0. ------- */
#define REPORT_NMEASURED 5
const char *report_measured_key(int k);  /* freq_hz gain_db phase_deg coherence low_coherence */
double report_measured_value(const zmp_measured_point *p, int k);
#define REPORT_MEASURED_LOW 4   /* the index of low_coherence (a boolean) */
/* ... and with the log's wheel loads (zmp_measured.has_cop), after them:
 * cop_gain_db cop_phase_deg cop_coherence (y_cop's response) */
#define REPORT_NMEASURED_COP 3
const char *report_measured_cop_key(int k);
double report_measured_cop_value(const zmp_measured_point *p, int k);

#endif
