/* export.h - design-review exports: a folder with gnuplot scripts and their
 * data, rendered plots, plain-text and Markdown summaries, and the results
 * in CSV and JSON (doc/output.md §4).
 *
 * What goes into DIR (names fixed, so reviews and tools can rely on them):
 *   gain.gp phase.gp          |y_zmp/delta| gain and phase over frequency,
 *                             baseline and variant, simulated (lines and
 *                             points) and linear analytic (dotted); notch and
 *                             peak marked; the band is the x range
 *   delta.gp                  variant - baseline gain, both notches marked
 *                             (only with a variant whose band overlaps)
 *   trace.gp                  time histories at one frequency: steer, y_zmp
 *                             against +-T/2, roll angle, lateral acceleration
 *                             (only when a trace is given)
 *   cop.gp cop.dat            y_cop over y_zmp, gain and phase, both vehicles
 *   family.gp family.dat      the amplitude family (when RESULTS has one)
 *   critical.gp critical.dat  the critical steer, both criteria (when the
 *                             baseline has_critical)
 *   baseline.dat variant.dat delta.dat trace.dat    the scripts' data (TSV
 *                             with '#' headers naming the columns, SI units)
 *   summary.txt summary.md    test conditions, derived values, eigenvalues,
 *                             metrics of both vehicles and their deltas, the
 *                             trace's closest approach to wheel lift, version
 *   results.csv results.json  exactly what --batch --format csv/json prints
 *   baseline.cfg variant.cfg  the parameters used, every key, no include
 *                             (when the caller gives the configs): they
 *                             reproduce the curves alone, and mark the keys
 *                             with unsaved edits, which the summaries list
 *   *.png *.svg (*.pdf)       when gnuplot is found: each script rendered
 *
 * Scripts: "cd DIR && gnuplot gain.gp" writes gain.png; a terminal is chosen
 * with  gnuplot -e "term='svg'" gain.gp  ('png', 'svg', 'pdf' write
 * NAME.EXT; any other gnuplot terminal name, e.g. 'qt' or 'dumb', draws
 * there).  Scripts refer to their data by relative path only.  Every string
 * from a config (vehicle names, file names) goes into a script through
 * gp_put_string() (gnuplot.h), so a config from someone else cannot run
 * commands through gnuplot.
 *
 * Atomic: everything is written (and rendered) in DIR.tmpXXXXXX beside DIR
 * and renamed into place, so a failure never leaves half an export.  A DIR
 * that exists and is not empty is refused unless FORCE; then the old folder
 * is renamed aside, the new one renamed in, and the old one removed.  DIR
 * must not be a file; if it is a symbolic link to a folder, the folder it
 * names is the one replaced.
 *
 * Numbers are written in the C locale whatever the caller's locale (the
 * designer runs under setlocale(LC_ALL, "")): export_write() switches its
 * own thread to "C" with uselocale() for the duration.  Data numbers, column
 * names and results.csv/results.json come from src/report (the same writers
 * as --batch); the exporter's own files are listed in export_int.h.
 *
 * Owns: nothing beyond the call; the results and traces stay the caller's.
 * export_write() blocks (rendering takes a few hundred milliseconds; each
 * gnuplot run is killed after TIMEOUT_S).
 *
 * Calling it from the designer (':export DIR', ':export! DIR'):
 *     zmp_trace bt, vt;        // sweep_trace(sweep, f, EXPORT_TRACE_SAMPLES, ...)
 *     export_options o = { .dir = dir, .force = bang, .render = 1 };
 *     export_report rep;
 *     zmp_err e;
 *     if (export_write(&o, &results, &bt, has_var ? &vt : NULL, &rep, &e) < 0)
 *             show e.msg (nothing was written)
 *     else
 *             show rep.note if non-empty, else "exported to DIR (png svg pdf)"
 * with RESULTS a snapshot of both sweeps and their delta (results_delta), and
 * the trace at the frequency the trace view shows (default: the baseline's
 * metrics.critical_freq_hz).  Points still at the analytic preview are
 * exported as such (state column 0) and the summary says so.
 */
#ifndef ZMP_EXPORT_H
#define ZMP_EXPORT_H

#include "core/base/err.h"
#include "core/analysis/results.h"

/* Samples a period for sweep_trace() in exports and --trace. */
#define EXPORT_TRACE_SAMPLES 128
/* Seconds each gnuplot run may take before it is killed. */
#define EXPORT_TIMEOUT_S 30

typedef struct export_options {
	const char *dir;         /* the folder to create */
	int force;               /* replace a DIR that exists and is not empty */
	int render;              /* 1: run gnuplot when found; 0: scripts and data only */
	const char *gnuplot;     /* NULL: $ZMPTUI_GNUPLOT, else "gnuplot" in $PATH;
	                            ZMPTUI_GNUPLOT="" switches rendering off */
	int timeout_s;           /* <= 0: EXPORT_TIMEOUT_S */
	/* The configs the results come from (NULL: not written): baseline.cfg,
	 * variant.cfg and the summaries' parameter table.  Read by the export's
	 * thread, so the caller must not edit them meanwhile (the designer
	 * gives copies). */
	const struct zmp_config *config[2];
} export_options;

typedef struct export_report {
	char dir[4096];          /* the folder written */
	int nfiles;              /* files in it */
	int rendered;            /* images written by gnuplot */
	int began;               /* the folder was being written when it failed: the
	                            failure is the export's own (batch exit 1), not a
	                            refusal (exit 2) */
	int render_failed;       /* gnuplot ran and failed: NOTE has its words (the
	                            export then fails: nothing is put in place) */
	int gnuplot_missing;     /* not found (or switched off): NOTE says how to render */
	char formats[32];        /* the image formats written: "png svg pdf" */
	char note[4096];         /* for a person, "" when there is nothing to say */
} export_report;

/* Would an export to DIR be allowed (not a file, empty or absent unless
 * FORCE, parent folder exists)?  Front ends call it before a long sweep so
 * a refusal comes at once; export_write() checks again.  0 or -1 (ERR:
 * ZMP_EINPUT for a refusal, ZMP_ESYSTEM for I/O). */
int export_check_target(const char *dir, int force, zmp_err *err);

/* Write the export of R (baseline, variant if R->has_variant, delta) and
 * the traces (BASE_TRACE may be NULL: no trace.gp; VAR_TRACE NULL: the
 * baseline's only) to O->dir.  Returns 0 when the folder is in place, whole
 * (REP says what was rendered, or why nothing was: no gnuplot), -1 when
 * nothing was put in place (ERR names the file and why; an existing DIR is
 * untouched; REP->began tells a failure while writing, the disk full or
 * gnuplot failing or leaving an image torn, from a refusal). */
int export_write(const export_options *o, const zmp_results *r,
                 const zmp_trace *base_trace, const zmp_trace *var_trace,
                 export_report *rep, zmp_err *err);

#endif
