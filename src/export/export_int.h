/* export_int.h - the pieces of the exporter, shared between its files and
 * with no one else (export.h is the interface).
 *
 *   export.c     export_write(): the order of the files, locale, commit
 *   folder.c     the target folder: checks, the temporary folder's rename
 *                into place (atomic), removal
 *   datafiles.c  opening and closing files in the export, the .dat data,
 *                results.csv and results.json (through report/results_out.h)
 *   scripts.c    the gnuplot scripts
 *   summary.c    summary.txt and summary.md
 *   params.c     baseline.cfg, variant.cfg and the summaries' parameters
 *   render.c     running gnuplot over the scripts
 *   ampplots.c   cop.gp, family.gp/.dat, critical.gp/.dat, the tyre line
 *   manoeuvre_export.c  a manoeuvre's data and event table
 *
 * Owns: an ex is the caller's (export_write's stack); it points at the
 * caller's results and traces and owns nothing on the heap.
 */
#ifndef ZMP_EXPORT_INT_H
#define ZMP_EXPORT_INT_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>

#include "core/base/err.h"
#include "core/analysis/results.h"
#include "export/export.h"
#include "core/analysis/manoeuvre.h"
#include "report/manoeuvre_out.h"
#include "report/number.h"
#include "report/results_out.h"

/* The most gnuplot scripts one export writes (gain, phase, delta, cop,
 * family, critical, trace, manoeuvre, tornado, history, fit: 11), with
 * room; render.c renders every one of them. */
#define EX_MAX_PLOTS 16

/* One export in the making. */
typedef struct ex {
	char tmp[PATH_MAX + 16]; /* the temporary folder everything goes into */
	const char *dir;         /* the folder as the user named it, for messages */
	int lockfd;              /* TMP/.lock, held (flock) while the export is made */
	const zmp_results *r;
	const zmp_trace *bt, *vt;
	const struct zmp_config *cfg[2];   /* the parameters used, or NULL */
	int nfiles;
	int failed;
	zmp_err err;
} ex;

/* ---- folder.c ---------------------------------------------------------- */

/* DIR without trailing slashes, a symbolic link to a folder resolved, into
 * PATH, and its parent folder into PARENT.  0 or -1 (ERR). */
int ex_target_paths(const char *dir, char *path, size_t len, char *parent, size_t plen,
                    zmp_err *err);
/* 0: absent or empty; 1: non-empty and FORCE; -1 refused (ERR). */
int ex_check_paths(const char *dir, const char *path, const char *parent, int force,
                   zmp_err *err);
/* Remove a folder this module made (or renamed aside), without following
 * symbolic links in it. */
void ex_rm_tree(const char *path);
/* The temporary folder PATH.tmpXXXXXX into X->tmp (X->dir = DIR for
 * messages), with the permissions of any new folder and TMP/.lock held, so a
 * later export of the same PATH can tell it from one a killed process left
 * behind: those (unlocked) are removed here first.  0 or -1 (ERR). */
int ex_make_tmp(ex *x, const char *dir, const char *path, zmp_err *err);
/* Give up X->tmp: release its lock and remove it. */
void ex_abort_tmp(ex *x);
/* Every file of X->tmp to disk (fsync), the lock file gone: the folder as it
 * will stand.  0 or -1 (ERR names the file). */
int ex_seal_tmp(ex *x, zmp_err *err);
/* Rename X->tmp into place as PATH (checked again: the folder may have
 * changed while we wrote).  0 or -1 (ERR; X->tmp is left to the caller). */
int ex_commit(ex *x, const char *dir, const char *path, const char *parent, int force,
              zmp_err *err);

/* ---- datafiles.c ------------------------------------------------------- */

/* NAME in the temporary folder, for writing; NULL (X->failed set) on error
 * or when the export already failed. */
FILE *ex_open(ex *x, const char *name);
/* Flush, sync and close FP (NULL: nothing); a failure sets X->failed. */
void ex_close(ex *x, FILE *fp, const char *name);
void ex_write_points(ex *x, const char *file, const char *what, const zmp_vehicle_result *v);
void ex_write_delta(ex *x);
void ex_write_trace_data(ex *x);
void ex_write_results(ex *x, const char *file, zmp_format fmt);
/* Largest |y_zmp| inside the correlation window (a reading of the data
 * the core produced, no physics). */
double ex_trace_peak(const zmp_trace *tr);

/* ---- scripts.c --------------------------------------------------------- */

/* What every script shares (design_export.c's too): a number (NaN for
 * one that is not finite), the preamble choosing the terminal, the end. */
report_numstr gp_n(double v);
void gp_preamble(FILE *fp, const char *stem, const char *what, const char *data, int w,
                 int h);
void gp_epilogue(FILE *fp);
void ex_write_bode(ex *x, int phase);

/* ---- measured_files.c: a measured log (results' measured), if any -------- */

void ex_write_measured(ex *x);
/* Its series appended to a plot command of column COL (2 gain, 3 phase). */
void ex_plot_measured(ex *x, FILE *fp, int col);
void ex_write_delta_plot(ex *x);
void ex_write_trace_plot(ex *x);
void ex_write_manoeuvre_plot(ex *x);   /* manoeuvre.gp, when R has one */

/* ---- manoeuvre_export.c ------------------------------------------------ */
void ex_write_manoeuvre_data(ex *x);   /* manoeuvre.dat */
/* The summaries' event table (nothing without a manoeuvre). */
void ex_manoeuvre_summary(ex *x, FILE *fp, int md);

/* ---- tyre_export.c: tyre.gp, tyre.dat when a vehicle has a tyre file ---- */
int ex_has_tyre_file(const ex *x);
void ex_write_tyre_plot(ex *x);

/* ---- design_export.c -------------------------------------------------- */

/* The design analyses' scripts and data (X->r->design, if any): tornado,
 * history, fit; their stems appended to STEMS from NSTEMS on.  Returns the
 * new count. */
int ex_write_design(ex *x, const char **stems, int nstems);

/* ---- summary.c --------------------------------------------------------- */

void ex_write_summary(ex *x, int md);

/* ---- ampplots.c -------------------------------------------------------- */

void ex_write_cop_plot(ex *x);   /* cop.gp: y_cop over y_zmp */
void ex_write_family(ex *x);     /* family.gp, family.dat (r->nfamily > 0) */
void ex_write_critical(ex *x);   /* critical.gp, critical.dat (has_critical) */
/* V's tyre values for the summaries, "(unused by this model)" if so. */
void ex_tyre_text(const zmp_vehicle_result *v, char *buf, size_t len);

/* ---- params.c ---------------------------------------------------------- */

/* baseline.cfg (WHICH 0) or variant.cfg (1) from X->cfg[WHICH], if given. */
void ex_write_params(ex *x, int which);
/* The parameter table of the summaries (nothing without X->cfg[0]). */
void ex_params_table(ex *x, FILE *fp, int md);

/* ---- render.c ---------------------------------------------------------- */

void ex_note_add(export_report *rep, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
void ex_how_to_render(export_report *rep, const char *dir);
/* Run gnuplot over STEMS (each STEM.gp) in X->tmp and check that every
 * image it was to write is there and whole (PNG ends with its IEND chunk,
 * PDF with %%EOF, SVG with </svg>).  0 when rendered or when there is
 * nothing to render with (REP says which); -1 when gnuplot failed or left
 * a file missing or torn (ERR names the file and why; REP->note has
 * gnuplot's words). */
int ex_render(const export_options *o, ex *x, const char *const *stems, int nstems,
              export_report *rep, zmp_err *err);

#endif
