/* study_run.h - the study front end: list a study's cases, run them into
 * one folder, collect the folder into one table, and the study exports
 * (doc/studies.md §3-§6).
 *
 * Files are the interface, so that GNU parallel, a Slurm array or HTCondor
 * can run the cases (one process per case, or per chunk) and this machine
 * can run them all (worker threads, one case each): DIR/study.cfg (the
 * study's canonical text and hash: the folder's owner), DIR/NAME.shard (each
 * worker's append-only records, one line a case, report/study_shard.h),
 * DIR/claims (a byte-range lock per case, released by the kernel even
 * after kill -9, so one process runs a case while any other skips it), and
 * with --full a folder per case (config.cfg, results.json or error.txt).
 *
 * Owns: nothing beyond the call.  Results go to DIR, the collected table to
 * stdout or OUTPUT (atomically), messages and the progress bar to stderr.
 * Returns the exit status (doc/output.md §2): 0 every case asked for is
 * done and none failed; 1 a case failed (or, collecting, one failed or is
 * missing); 2 bad usage, a bad study or base, a folder refused.
 */
#ifndef ZMP_STUDY_RUN_H
#define ZMP_STUDY_RUN_H

#include "core/study/study.h"
#include "report/results_out.h"

typedef struct study_options {
	const char *study;       /* --study S */
	const char *collect;     /* --collect DIR */
	const char *output;      /* running: the folder DIR; collecting: the table file */
	int list;                /* --list */
	int have_range;          /* --case N / --cases A-B given */
	long first, last;        /* that range (last clipped to the study's last case) */
	int force;               /* rerun complete cases */
	int full;                /* --full: a folder per case too (or [study] keep = full) */
	int critical;            /* --critical: each case's simulated critical steer */
	int nthreads;            /* <= 0: one per online processor */
	zmp_format format;       /* the collected table */
	const char *export_dir;  /* --collect DIR --export OUT: carpet and effects */
	const char *metric;      /* --metric M (default peak_gain_refined_db) */
	const char *over;        /* --over K1,K2 (default: the first two keys) */
} study_options;

int study_main(const study_options *o);

/* --cases A-B (or --case N when DASH is 0): 0, or -1 for bad text. */
int study_parse_range(const char *arg, int dash, long *first, long *last);

/* Internal to the study front end (study_run.c, study_collect.c). */
int study_collect(const study_options *o);
/* "DIR/case-NNNNNN" into BUF. */
void study_case_dir(char *buf, size_t len, const char *dir, long i);

#endif
