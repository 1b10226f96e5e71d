/* chirp.h - the swept sine: its input law, its record and the estimators
 * that turn one record into a frequency response (doc/physics.md §14).
 *
 * The input runs from rest: delta(t) = delta_trim + delta0 w(t) sin(theta(t)),
 * the instantaneous frequency theta'(t) / 2 pi going from f_min / 2 to
 * 2 f_max over sweep_time (exponentially for `log`, linearly for `linear`,
 * theta in closed form), w(t) a raised cosine over the first and the last
 * cycle (in phase, so each taper is one whole cycle whatever the law), cut
 * short so that the first ends half an octave below f_min and the last
 * starts half an octave above f_max, then zero input while the modes decay
 * (the settle rule of §4.2).
 *
 * The record is the whole run sampled uniformly: the input's and the
 * outputs' deviations from the trim.  The estimators here are pure
 * functions of a record, so the tests can feed them records made by hand;
 * chirp_run.c simulates the vehicle into one (sweep_int.h).
 *
 * Owns: a zmp_chirp_record owns its arrays (chirp_record_free); the rest
 * are value types and pure functions.
 */
#ifndef ZMP_CHIRP_H
#define ZMP_CHIRP_H

#include "core/base/err.h"
#include "core/model/params.h"

/* The input law of a test (value type). */
typedef struct zmp_chirp {
	double f0, f1;        /* Hz: start (f_min / 2) and end (2 f_max) */
	double T;             /* s: sweep_time */
	double amp;           /* rad: delta0 */
	int linear;           /* 1: linear law, 0: exponential */
	double lnk;           /* ln(f1 / f0) */
	double theta_end;     /* rad: theta(T) */
	/* rad: the phase the first and the last taper span: a whole cycle, or
	 * less where that would reach into the band (doc/physics.md §14.1) */
	double taper_in, taper_out;
} zmp_chirp;

/* The law of test T (excitation aside). */
void chirp_init(zmp_chirp *c, const zmp_test *t);
/* Cycles the sweep holds (theta(T) / 2 pi): the config needs at least
 * CHIRP_MIN_CYCLES (two of them are the tapers). */
double chirp_cycles(const zmp_test *t);
#define CHIRP_MIN_CYCLES 4
/* Samples a second of the record: CHIRP_SAMPLES_PER_CYCLE at 2 f_max. */
#define CHIRP_SAMPLES_PER_CYCLE 8
double chirp_sample_rate(const zmp_test *t);
/* The record's length limit (samples of each channel). */
#define CHIRP_MAX_SAMPLES (1L << 22)

double chirp_theta(const zmp_chirp *c, double t);     /* rad, t in [0, T] */
double chirp_freq(const zmp_chirp *c, double t);      /* Hz */
double chirp_rate(const zmp_chirp *c, double t);      /* Hz/s: df/dt */
double chirp_time_at(const zmp_chirp *c, double f);   /* s: when f is passed */
/* The input's deviation delta - delta_trim at t (0 before 0 and after T). */
double chirp_input(const zmp_chirp *c, double t);

/* One run, sampled every DT from t = 0: n samples of each channel. */
enum { CHIRP_U, CHIRP_Y, CHIRP_COP, CHIRP_ROLL, CHIRP_AY, CHIRP_NCH };
typedef struct zmp_chirp_record {
	long n;
	double dt;
	double *ch[CHIRP_NCH];   /* u and y, y_cop as deviations from the trim,
	                          * roll (phi, rad) and a_Gy (m/s^2) as they are */
	double peak_y;           /* max |y_zmp - y_0| over the record */
} zmp_chirp_record;

/* N samples of every channel, zeroed; 0 or -1 (no memory). */
int chirp_record_alloc(zmp_chirp_record *r, long n, double dt);
void chirp_record_free(zmp_chirp_record *r);

/* An estimate at one frequency: G = Y / U (output per input unit) and the
 * coherence in [0, 1]. */
typedef struct zmp_chirp_est {
	double re, im;
	double coherence;
} zmp_chirp_est;

/* `ratio`: the Fourier integrals of output channel CH and of the input over
 * the whole record at each of the NF frequencies FREQ (Hz), by the
 * trapezoidal rule (spectrally accurate here: the record starts and ends at
 * rest), G = Y / U.  The coherence is 1: one transform of one record is a
 * single average (doc/physics.md §14.3).  Returns 0, or -1 with ERR where
 * the input has no power at a frequency. */
int chirp_ratio(const zmp_chirp_record *r, int ch, const double *freq, int nf,
                zmp_chirp_est *out, zmp_err *err);

/* `stft`: at each frequency f, Hann-windowed frames of length
 * 1 / sqrt(df/dt) (the resolution limit at f) centred on the ridge around
 * the time f is passed, CHIRP_STFT_FRAMES of them an eighth of a window
 * apart; G is the mean of the frames' Y(f) / U(f), the coherence
 * |sum U* Y|^2 / (sum |U|^2 sum |Y|^2) over the same frames. */
#define CHIRP_STFT_FRAMES 7
int chirp_stft(const zmp_chirp_record *r, const zmp_chirp *c, int ch,
               const double *freq, int nf, zmp_chirp_est *out, zmp_err *err);

/* `h1`: the Welch H1 estimate of welch.h over the whole record (segments
 * of 2 / f_min, Hann, half overlap) with its coherence. */
int chirp_h1(const zmp_chirp_record *r, const zmp_test *t, int ch, const double *freq,
             int nf, zmp_chirp_est *out, zmp_err *err);

#endif
