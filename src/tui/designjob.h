/* designjob.h - ':sensitivity', ':optimise' and ':fit' in the designer: the
 * design analyses (core/analysis/design.h) of the shown vehicle on a worker thread,
 * with progress, cancelled by the next edit; the sensitivity's tornado and
 * the optimisation's history in the design view (draw_design.c,
 * doc/designer.md §3.3).
 *
 * Owns: one tui_design per designer (t->design, made by the first command,
 * freed by designjob_fini): the copy of the config analysed and the latest
 * results.  The job (job.c runs it) reads only that copy and writes only
 * the result fields, which the UI thread reads once it has ended
 * (st->ended); while it runs the UI reads only the atomic progress.
 */
#ifndef ZMP_TUI_DESIGNJOB_H
#define ZMP_TUI_DESIGNJOB_H

#include <stdatomic.h>

#include "core/analysis/design.h"

struct job;

enum { DJ_SENS = 0, DJ_OPT, DJ_FIT };

typedef struct tui_design {
	int kind;                 /* DJ_* of the latest analysis */
	int which;                /* SES_BASE / SES_VAR it is of */
	int simulated;            /* the sensitivity's method */
	zmp_config *cfg;          /* the copy analysed */
	design_problem p;
	char write_variant[4096]; /* "" none */
	char words[1024];         /* the command as typed, for messages */
	atomic_int done, total;
	struct job *job;          /* running (job.h), or NULL */
	int ended;                /* finished; the result fields are the UI's */
	int nthreads;
	/* results: written by the worker, read once joined */
	zmp_sensitivity *sens;
	zmp_optimisation *opt;
	zmp_fit *fit;
	char fitkeys[DESIGN_MAX_FREE][ZMP_NAME_MAX + 32];   /* :fit's keys */
	int nfitkeys;
	int max_iter;             /* :fit's --max-iterations N (0: the fit's own) */
	char log[4096];           /* :fit's --measured LOG */
	zmp_config *best;         /* the optimum's config (NULL: none) */
	zmp_err err;
	int rc;
	double t0, seconds;
	int sel;                  /* the view's selected row */
	int opened;               /* the optimum is the variant now */
} tui_design;

#endif
