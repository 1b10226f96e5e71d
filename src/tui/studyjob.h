/* studyjob.h - ':study FILE' in the designer: a study's cases run in the
 * background on worker threads, their headline metrics kept for the study
 * view (doc/designer.md §3, doc/studies.md).
 *
 * Why in memory: the designer shows the collected table and opens a case as
 * the variant; it writes no case folders (the batch front end does, for the
 * schedulers).  Each case is the same computation as a batch case: the base
 * config with study_apply()'s settings, swept (core/study.h, core/sweep.h).
 *
 * Owns: a tui_study per loaded study (t->study), freed by studyjob_fini()
 * or the next ':study FILE'; the workers own nothing the UI thread owns -
 * they read the study and the base (never changed while they run) and
 * write only their own case's row, then publish it through the row's
 * atomic status and one byte on the study's pipe.  No drawing here:
 * draw_study.c reads the rows.
 */
#ifndef ZMP_TUI_STUDYJOB_H
#define ZMP_TUI_STUDYJOB_H

#include <pthread.h>
#include <stdatomic.h>

#include "core/study.h"
#include "core/sweep.h"

#define STUDY_VIEW_THREADS 4
/* The metrics the study view shows per case (indices of zmp_metric_names
 * are found by name when the study is loaded). */
#define STUDY_VIEW_NMETRICS 3

enum { SC_WAITING = 0, SC_RUNNING, SC_OK, SC_FAILED, SC_CANCELLED };

typedef struct study_row {
	atomic_int status;        /* SC_*: the workers' only publication */
	double m[STUDY_VIEW_NMETRICS];
	char *error;              /* SC_FAILED: why (malloc'd; NULL: no memory) */
} study_row;

struct tui_study;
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
	int nth;                  /* workers started and not yet joined */
	int wfd;                  /* the pipe's write end (tui's study pipe) */
	int ended;                /* joined: every case done, or cancelled */
	double t0, seconds;
	long sel;                 /* the view's selected case */
	int hcol;                 /* the first column shown after the case's ('<'/'>') */
} tui_study;

#endif
