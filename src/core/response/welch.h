/* welch.h - the Welch-averaged H1 frequency-response estimate with
 * coherence, at chosen frequencies (doc/physics.md §13).
 *
 * G(f) = S_uy(f) / S_uu(f) and gamma^2(f) = |S_uy|^2 / (S_uu S_yy), the
 * cross and auto spectra averaged over Hann-windowed segments of SEGLEN
 * samples overlapping by half, each segment's mean removed.  The spectra
 * are evaluated at the caller's frequencies directly (a DFT at each
 * frequency, not FFT bins), so the estimate sits on the config's grid.
 *
 * Streaming: samples are pushed one pair at a time and only the current
 * segments are held (2 x SEGLEN pairs), so a log of any length is analysed
 * in bounded memory as it is read.
 *
 * Owns: a welch (welch_new .. welch_free) owns its buffers and a copy of
 * the frequencies.
 */
#ifndef ZMP_WELCH_H
#define ZMP_WELCH_H

#include <stddef.h>

typedef struct welch welch;   /* opaque */

/* An estimator for NF frequencies FREQ_HZ (each > 0 and below the Nyquist
 * frequency 1/(2 DT)) of samples DT seconds apart, SEGLEN samples a
 * segment (>= 8).  NULL on bad arguments or no memory. */
welch *welch_new(const double *freq_hz, int nf, double dt, size_t seglen);

/* The segment length the docs state for a band starting at F_MIN:
 * 2 / F_MIN seconds (two periods of the lowest frequency), in samples. */
size_t welch_seglen_for(double f_min, double dt);

/* Add one sample of input U and output Y. */
void welch_push(welch *w, double u, double y);

/* Segments averaged so far. */
int welch_segments(const welch *w);

/* The estimate at frequency i: G as RE + j IM (output per input unit) and
 * the coherence in [0, 1].  Returns 0, or -1 before the first whole
 * segment or where the input has no power at that frequency. */
int welch_result(const welch *w, int i, double *re, double *im, double *coherence);

void welch_free(welch *w);

#endif
