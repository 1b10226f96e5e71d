/* ampjob.h - the designer's amplitude views' work (doc/designer.md §2):
 * the baseline's amplitude family and the critical steer of both
 * vehicles, computed on worker threads (analysis.h) while the keyboard and
 * the redraws go on.
 *
 * One job runs at a time, for the view on screen (t->view): the family
 * view wants the family, the critical view the critical steer.  A job is
 * made from fresh sweeps of the current configs (as jobs.c's are), tagged
 * with the session generation; an edit (a new generation) cancels the
 * running job through its flag, and the next ampjob_poll() starts one for
 * the new parameters.  job.c runs it (progress and the end on the main
 * loop).
 *
 * Owns: struct tui_amp (t->amp), its job and the last results it took; the
 * results are read by draw_family.c through the accessors below and live
 * until the next result of the same kind replaces them or ampjob_fini().
 */
#ifndef ZMP_TUI_AMPJOB_H
#define ZMP_TUI_AMPJOB_H

#include "tui/tui_int.h"

enum { AMP_VIEW_NONE = 0, AMP_VIEW_FAMILY = 1, AMP_VIEW_CRITICAL = 2 };

/* The family's steers when the baseline's [test] amplitudes is none. */
#define AMP_DEFAULT_N 4
/* Those steers as the editor shows them in place of "none": "1 2 4 8 deg". */
void ampjob_default_steers(char *buf, size_t len);

int ampjob_init(tui *t);     /* 0, or -1 with errno */
void ampjob_fini(tui *t);    /* cancels a running job (the runner frees it) */
/* Cancel a job made from older parameters (or for another view), start
 * the one the view wants; TR_REDRAW when there is something new to draw. */
tui_react ampjob_poll(tui *t);

/* The view's state for drawing.  RUNNING: a job of the view's kind is on
 * its way, DONE of TOTAL steps (points) so far. */
typedef struct amp_status {
	int running;
	int done, total;
	int current;              /* the results shown are of the current parameters */
	char error[ZMP_ERR_MAX];  /* the last job's failure, or "" */
} amp_status;
void ampjob_status(const tui *t, int kind, amp_status *st);

/* The last family: N vehicle results (NULL, 0: none yet), their steers in
 * degrees in *AMP_DEG. */
const zmp_vehicle_result *ampjob_family(const tui *t, int *n, const double **amp_deg);
/* The last critical steer of curve I (SES_BASE, SES_VAR): a result with
 * has_critical, or NULL. */
const zmp_vehicle_result *ampjob_critical(const tui *t, int i);

/* For ':export': what the amplitude views computed for the current
 * parameters goes into R too (R's points get the critical steer, R->family
 * a deep copy of the family), so the export draws family.gp and
 * critical.gp.  0, or -1 when out of memory (R then holds what was
 * copied; results_free() frees it). */
int ampjob_export_add(const tui *t, zmp_results *r);

#endif
