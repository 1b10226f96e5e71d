/* session_int.h - what session.c shares with recovery.c, and no one else:
 * the one path every edit takes (doc/designer.md §4, "all or nothing").
 * Owns nothing.
 */
#ifndef ZMP_TUI_SESSION_INT_H
#define ZMP_TUI_SESSION_INT_H

#include "tui/session.h"

/* An edit's change to S's config WHICH; 0 or -1 with ERR. */
typedef int (*ses_mutate_fn)(session *s, int which, void *ctx, zmp_err *err);

/* Snapshot, FN, rebase the variant, make the new sweeps (refusing an
 * unsweepable set when CHECK_SWEEP), and only then commit as one undo
 * step named WHAT; on failure S is left exactly as it was. */
int ses_mutate(session *s, int which, ses_mutate_fn fn, void *ctx, const char *what,
               int check_sweep, zmp_err *err);
/* The refusal of an edit to a variant that is not loaded. */
int ses_no_variant(zmp_err *err);

#endif
