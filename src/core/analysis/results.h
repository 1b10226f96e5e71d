/* results.h - the one results structure every front end reads
 * (doc/output.md §1).
 *
 * The TUI plots it, batch prints it, the exporter writes it; none of them
 * computes anything from the physics beyond what is here.
 *
 * Owns: a zmp_vehicle_result owns its points array (results_vehicle_free);
 * a zmp_delta owns its points (results_delta_free); zmp_results owns both
 * vehicles, the delta and the manoeuvre set (results_free).  The structs themselves are the
 * caller's (stack or embedded).
 */
#ifndef ZMP_RESULTS_H
#define ZMP_RESULTS_H

#include "core/model/model.h"
#include "core/model/params.h"
#include "core/model/vehicle.h"

typedef enum {
	ZMP_PT_ANALYTIC = 0,   /* only the linear preview is known yet */
	ZMP_PT_SIMULATED = 1,  /* simulated and correlated */
	ZMP_PT_FAILED = 2      /* the simulation failed (see the result's error) */
} zmp_point_state;

/* Which criterion saw a wheel lift first (doc/physics.md §10). */
typedef enum { ZMP_LIFT_NONE = 0, ZMP_LIFT_ZMP = 1, ZMP_LIFT_LOAD = 2 } zmp_lift_by;
extern const char *const zmp_lift_by_words[3];   /* "", "zmp", "load" */
/* "front-left" .. "rear-right" (ZMP_WHEEL_*), then "left", "right" */
#define ZMP_LIFT_SIDE_LEFT 4
#define ZMP_LIFT_SIDE_RIGHT 5
extern const char *const zmp_lift_wheel_words[6];

typedef struct zmp_point {
	double freq_hz;
	double gain_db, phase_deg;         /* simulated (= analytic until then) */
	double lin_gain_db, lin_phase_deg; /* analytic linear response */
	double margin;        /* 2 |G| delta0 / T */
	double peak_margin;   /* 2 max|y_zmp(t)| / T (analytic estimate until simulated) */
	double re, im;        /* G, m/rad */
	double lin_re, lin_im;
	zmp_point_state state;
	long steps, evals;    /* integrator work */
	/* The tyre-load outputs (doc/physics.md §10, every model): y_cop's
	 * response, simulated and analytic, as gain_db/phase_deg are */
	double cop_gain_db, cop_phase_deg, lin_cop_gain_db, lin_cop_phase_deg;
	double cop_re, cop_im, lin_cop_re, lin_cop_im;
	double peak_ltr;      /* max |LTR| over the correlated cycles */
	/* Wheel lift anywhere from the trim to the end of the run */
	zmp_lift_by lift_by;  /* ZMP_LIFT_NONE: no lift (lift_time_s is -1) */
	double lift_time_s;   /* s from the trim */
	int lift_wheel;       /* index into zmp_lift_wheel_words: a wheel
	                       * (ZMP_WHEEL_*, load criterion) or the side whose
	                       * wheels lift (ZMP criterion); -1 none */
	/* doc/physics.md §11: a response that does not settle */
	int settled, spun;
	double settle_residual;
	double spin_time_s;   /* -1 unless spun */
	/* The first lift by each criterion on its own (s from the trim, -1:
	 * none before the run ended); lift_* above is the first of the two.
	 * No writer prints them: they let a caller (and the tests) ask
	 * whether a run lifts by one criterion (doc/physics.md §12). */
	double lift_zmp_s, lift_load_s;
	/* The critical steer (doc/physics.md §12), when asked for: the
	 * upper end (deg) of each criterion's bisection, NAN where nothing
	 * lifts below steer_limit; *_lo_deg the lower end (NAN with it).
	 * crit_spin_deg: the smallest scan amplitude whose run spun (NAN:
	 * none); *_spin_deg: the same where that criterion has no value
	 * (its note's "spins from X deg"), NAN where it has one. */
	double crit_zmp_deg, crit_load_deg;
	double crit_zmp_lo_deg, crit_load_lo_deg;
	double crit_spin_deg;
	double crit_zmp_spin_deg, crit_load_spin_deg;
	/* A chirp's estimate only (doc/physics.md §14.3): 0..1 */
	double coherence;
} zmp_point;

/* 1 if P counts in the metrics and the phase unwrapping (doc/physics.md
 * §11): simulated, settled and not spun, or still the preview. */
int results_point_included(const zmp_point *p);

typedef struct zmp_metrics {
	double dc_gain_db;
	double peak_gain_db, peak_freq_hz;
	double notch_gain_db, notch_freq_hz;
	double roll_freq_hz, roll_damping_ratio;
	double static_y_zmp_m;
	double critical_steer_deg, critical_freq_hz;
	double cop_dc_gain_db, cop_peak_gain_db;   /* y_cop's, as dc/peak_gain_db */
	double points_left_out;                    /* spun or unsettled points */
	/* critical_steer_deg's linear estimate; with the critical steer
	 * computed, critical_steer_deg/critical_freq_hz are the simulated
	 * minimum over the band (NAN: no lift anywhere) */
	double critical_steer_lin_deg;
	/* The peak and the notch located between the grid points
	 * (doc/physics.md §4.10): the edge point's at a band edge, NAN where
	 * points are left out or no refinement was made (chirp, mid-sweep). */
	double peak_gain_refined_db, peak_freq_refined_hz;
	double notch_gain_refined_db, notch_freq_refined_hz;
	/* ISO 4138's steady-state quantities and the static rollover
	 * threshold (core/analysis/standards.h, doc/physics.md §19.1-§18.2) */
	double understeer_gradient_deg_per_g, roll_gradient_deg_per_g;
	double sideslip_gradient_deg_per_g, yaw_rate_gain_1_s;
	double characteristic_speed_m_s, critical_speed_m_s;   /* one is NAN */
	double srt_g, srt_load_g;                              /* NAN: slides first */
} zmp_metrics;

/* Metric keys in output order, with accessors, so every writer lists the
 * same keys in the same order. */
#define ZMP_NMETRICS 26
extern const char *const zmp_metric_names[ZMP_NMETRICS];
double *zmp_metric_ptr(zmp_metrics *m, int i);
double zmp_metric_get(const zmp_metrics *m, int i);

/* One grid extreme located between its neighbours (doc/physics.md §4.10),
 * made by the sweep (sweep_refine) and read by results_finish: the
 * refined value applies while the grid extreme is the point at GRID_F in
 * the same state (simulated or preview). */
typedef struct zmp_refined {
	double grid_f;             /* Hz: the grid extreme it refines */
	int peak;                  /* 1 the peak (largest gain), 0 the notch */
	int simulated;             /* from simulated runs, else |G_lin(jw)| */
	double f, g;               /* Hz, dB; NAN: a run was left out or failed */
	int runs;                  /* evaluations it took */
} zmp_refined;
#define ZMP_MAX_REFINED 8

typedef struct zmp_vehicle_result {
	char name[ZMP_NAME_MAX];
	char file[4096];
	zmp_test test;
	zmp_derived derived;
	int neig;
	double eig_re[ZMP_MAX_STATE], eig_im[ZMP_MAX_STATE];
	int roll_mode;             /* index into eig_* */
	double delta_trim;         /* rad */
	double y0;                 /* static ZMP offset at the trim, m */
	zmp_metrics metrics;
	char model[32];            /* the model's name: "yawroll", "yawroll-mf" */
	zmp_propagation propagation;  /* what the sweep used (doc/physics.md §7) */
	char propagation_note[1024];  /* why not exact, when asked for: "" else */
	int npoints, nsimulated, nfailed;
	zmp_point *points;
	int has_critical;          /* points carry the critical steer */
	int nrefined;              /* refinements made, oldest first */
	zmp_refined refined[ZMP_MAX_REFINED];
	double slides_g;           /* srt_g is NAN: the tyres saturate at this a_Gy (g) */
	char error[1024];          /* first failure, "" if none */
} zmp_vehicle_result;

typedef struct zmp_delta_point {
	double freq_hz, delta_gain_db, delta_phase_deg;
} zmp_delta_point;

typedef struct zmp_delta {
	int npoints;
	zmp_delta_point *points;
	zmp_metrics metrics;
} zmp_delta;

typedef struct zmp_results {
	zmp_vehicle_result baseline, variant;
	int has_variant;
	zmp_delta delta;
	/* An amplitude family of the baseline (doc/physics.md §12): one
	 * vehicle result per amplitude, owned (results_free); NULL/0: none. */
	zmp_vehicle_result *family;
	int nfamily;
	/* A measured log's estimate beside the baseline (measured.h), owned
	 * (results_free); NULL: none. */
	struct zmp_measured *measured;
	/* Manoeuvres and the tip-up sequence (core/analysis/manoeuvre.h), owned
	 * (results_free); NULL: none asked for. */
	struct zmp_manoeuvre_set *manoeuvre;
	/* Design analyses of the baseline (core/analysis/design.h, doc/output.md §8),
	 * owned (results_free); NULL: none. */
	struct zmp_design *design;
} zmp_results;

/* A time history at one frequency (the trace view and export): how close
 * the ZMP comes to the wheels.  Arrays of n samples, owned by the trace
 * (results_trace_free). */
typedef struct zmp_trace {
	double freq_hz;
	double half_track;       /* T/2, m: |y_zmp| there is wheel lift */
	double t_start, t_end;   /* the correlation window, s */
	int n;
	double *t;               /* s, from the trim */
	double *steer;           /* road-wheel steer, rad */
	double *y_zmp;           /* m, ISO (left positive) */
	double *roll;            /* suspension roll angle phi, rad */
	double *a_y;             /* whole-vehicle CG lateral acceleration a_Gy, m/s^2 */
} zmp_trace;

void results_trace_free(zmp_trace *tr);

/* Deep copy (points array duplicated); -1 on no memory. */
int results_vehicle_copy(zmp_vehicle_result *dst, const zmp_vehicle_result *src);
void results_vehicle_free(zmp_vehicle_result *r);
/* The index of R's point whose frequency is nearest F (Hz) on a log scale,
 * the first of equals; -1 when R is NULL or has no points.  For cursors
 * and readouts over a grid. */
int results_nearest_point(const zmp_vehicle_result *r, double f);

/* Unwrap the phases over the grid (starting in (-180, 180] at the lowest
 * frequency) and compute the metrics from the points as they stand (the
 * refined ones from R's refinements that still apply). */
void results_finish(zmp_vehicle_result *r);
/* The grid's peak and notch of finished points (results_finish): the
 * first included point of the largest and of the smallest gain_db, -1
 * when no point is included. */
void results_grid_extremes(const zmp_vehicle_result *r, int *ipeak, int *inotch);
/* The refinement of R's grid extreme I (PEAK 1: a peak), or NULL. */
const zmp_refined *results_refined_find(const zmp_vehicle_result *r, int i, int peak);

/* V's response at frequency F inside its band: a grid point, or every
 * quantity interpolated linearly in log-frequency between the two around F.
 * Returns 0, or -1 when F lies outside V's band. */
int results_point_at(const zmp_vehicle_result *v, double f, zmp_point *out);

/* Baseline vs variant (doc/output.md §1): at the baseline's frequencies
 * within the overlap of the two bands, the variant interpolated linearly in
 * log-frequency.  Returns 0 or -1 (no memory). */
int results_delta(const zmp_vehicle_result *base, const zmp_vehicle_result *var,
                  zmp_delta *d);
void results_delta_free(zmp_delta *d);

void results_free(zmp_results *r);

/* Wrap an angle in degrees to (-180, 180]. */
double zmp_wrap_deg(double deg);

#endif
