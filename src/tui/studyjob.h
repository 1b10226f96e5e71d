/* studyjob.h - ':study FILE' in the designer: a study's cases run in the
 * background on worker threads, their headline metrics kept for the study
 * view (doc/designer.md §3, doc/studies.md).
 *
 * Why in memory: the designer shows the collected table and opens a case as
 * the variant; it writes no shards (the batch front end does, for the
 * schedulers).  ':study DIR' on a folder a batch run wrote reads its shards
 * instead (report/study_merge.h, the records --collect reads) and runs
 * nothing: its cases are ok, failed or missing.  Each case is the same computation as a batch case: the base
 * config with study_apply()'s settings, swept (core/study/study.h, core/analysis/sweep.h).
 *
 * Owns: a tui_study per loaded study (t->study), freed by studyjob_fini()
 * or the next ':study FILE'; the workers own nothing the UI thread owns -
 * they read the study and the base (never changed while they run) and
 * write only their own case's row, then publish it through the row's
 * atomic status and a wake of the study's job (job.c: the study is one job
 * whose compute function runs the case workers).  No drawing here:
 * draw_study.c reads the rows.
 */
#ifndef ZMP_TUI_STUDYJOB_H
#define ZMP_TUI_STUDYJOB_H

#include <pthread.h>
#include <stdatomic.h>

#include "core/study/study.h"
#include "core/analysis/sweep.h"

#define STUDY_VIEW_THREADS 4
/* The metrics the study view shows per case (indices of zmp_metric_names
 * are found by name when the study is loaded). */
#define STUDY_VIEW_NMETRICS 3

enum { SC_WAITING = 0, SC_RUNNING, SC_OK, SC_FAILED, SC_CANCELLED, SC_MISSING };

typedef struct study_row {
	atomic_int status;        /* SC_*: the workers' only publication */
	double m[STUDY_VIEW_NMETRICS];
	char *error;              /* SC_FAILED: why (malloc'd; NULL: no memory) */
} study_row;

struct tui_study;
struct job;
typedef struct study_worker { struct tui_study *st; int slot; } study_worker;

typedef struct tui_study {
	zmp_study *s;
	zmp_config *base;         /* the resolved base (study_resolve) */
	char name[256];           /* the file as typed, for messages */
	long n;
	study_row *rows;
	int metric[STUDY_VIEW_NMETRICS];
	atomic_long next;         /* the next case a worker takes */
	atomic_long finished;     /* cases done (ok or failed) */
	atomic_int cancel;
	pthread_mutex_t lock;     /* guards cur[] (sweep_cancel from the UI) */
	zmp_sweep *cur[STUDY_VIEW_THREADS];
	pthread_t th[STUDY_VIEW_THREADS];
	study_worker warg[STUDY_VIEW_THREADS];
	int nth;                  /* workers to start */
	struct job *job;          /* the running study (job.h), or NULL */
	struct job *self;         /* the same, for the workers' wakes */
	int ended;                /* every case done, or cancelled */
	double t0, seconds;
	long sel;                 /* the view's selected case */
	int folder;               /* read from a study folder's shards, not run */
	int hcol;                 /* the first column shown after the case's ('<'/'>') */
} tui_study;

#endif
