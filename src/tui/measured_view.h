/* measured_view.h - ':measured FILE' in the designer: a measured log's
 * estimate (core/measured/measured.h) drawn with the baseline's curves (gain and
 * phase, each point one glyph; low coherence a dimmer, other glyph) and in
 * the cursor's readout.
 *
 * The log is analysed for the baseline's parameters and grid; after an
 * edit (tui_after_edit) it is analysed again, since eq. 3 uses the mass
 * properties, the grid is f_min.. f_max and the segment 2/f_min.  A 180 s
 * log takes some 20 ms, so it runs on the main thread.
 *
 * Owns: t->measured (measured_fini frees it); the points array
 * measured_points() returns is the caller's to free.
 */
#ifndef ZMP_TUI_MEASURED_VIEW_H
#define ZMP_TUI_MEASURED_VIEW_H

#include <stddef.h>

#include "core/measured/measured.h"
#include "tui/plot.h"
#include "tui/tui_int.h"

/* ':measured FILE' loads (a bad log: the message, the old state kept);
 * ':measured off' drops; ':measured' says what is loaded. */
tui_react measured_cmd(tui *t, char *args);
/* Analyse again when the baseline changed since (a failure drops it and
 * says why in t->msg). */
void measured_refresh(tui *t);
void measured_fini(tui *t);
/* The loaded estimate, or NULL. */
const zmp_measured *measured_current(const tui *t);
/* The points for the gain (PHASE 0) or phase plot, *N of them; NULL when
 * none is loaded. */
plot_mark *measured_points(const tui *t, int phase, int *n);
/* A copy of the loaded estimate into RES->measured (an export of what the
 * screen shows; RES owns it, results_free): 0, also when none is loaded;
 * -1 on no memory. */
int measured_attach(const tui *t, zmp_results *res);
/* "  meas 17.9 dB 174.0° coh 0.99" for the grid point at F, appended to
 * BUF (LEN bytes in all); nothing when none. */
void measured_readout(const tui *t, double f, char *buf, size_t len);

#endif
