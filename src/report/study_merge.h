/* study_merge.h - a study folder's shards read back in case order
 * (doc/studies.md §4, §6): what --collect, the study exports and the
 * designer's study view read.
 *
 * Streaming: a first pass reads every shard's header (a shard of another
 * study is refused, naming it) and finds its runs of increasing case
 * numbers (a run's worker writes one); the merge then walks the runs
 * together, a heap of one cursor each, so memory grows with the number of
 * runs, not of cases.  Every record goes through shard_check(), the same
 * check a resumed run makes, so collect and resume agree on what is
 * complete.  Of two complete records of one case the newer shard's wins
 * (a --force rerun).
 *
 * Owns: a study_shards from study_shards_open() until study_shards_close()
 * (its open files, the runs found).  The record handed to the callback is
 * valid during the call only.
 */
#ifndef ZMP_STUDY_MERGE_H
#define ZMP_STUDY_MERGE_H

#include <stdio.h>

#include "core/base/err.h"
#include "core/study/study.h"
#include "report/study_shard.h"

enum { STUDY_OK, STUDY_FAILED, STUDY_MISSING };

typedef struct study_shards study_shards;

/* DIR's shards, for study S (whose hash they must carry).  NULL with ERR:
 * a shard of another study (ZMP_EINPUT, naming it), a folder or shard that
 * cannot be read (ZMP_ESYSTEM), no memory.  A shard whose header is cut
 * short or unreadable is left out and said on NOTES (when not NULL). */
study_shards *study_shards_open(const char *dir, const zmp_study *s, FILE *notes,
                                zmp_err *err);
void study_shards_close(study_shards *sh);
/* Shards found (with a usable header). */
int study_shards_count(const study_shards *sh);

/* Every case 0..n-1 in order: FN(CTX, I, STATUS, R, BROKEN) with R the
 * winning record (NULL when missing) and BROKEN, for a missing case with
 * a broken record, "FILE:LINE: why" (else NULL).  FN returns 0 to go on.
 * 0, or -1 with ERR (a read error, or FN's nonzero: ERR untouched). */
typedef int (*study_case_fn)(void *ctx, long i, int status, const shard_rec *r,
                             const char *broken);
int study_shards_merge(study_shards *sh, study_case_fn fn, void *ctx, zmp_err *err);

#endif
