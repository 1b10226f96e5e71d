/* session.h - what the designer is editing: the baseline and variant
 * configurations, their sweeps and latest results, undo/redo, recovery.
 *
 * Owns: a session owns both zmp_configs, both zmp_sweeps, their result
 * snapshots, the delta, the undo/redo snapshots (config_dup copies) and the
 * notify pipe the sweeps' worker threads write to.  session_fini() frees
 * everything (cancelling and joining running sweeps first).  Nothing here
 * touches the terminal: the TUI calls in, redraws from ses->c[...].res and
 * ses->delta, and polls session_notify_fd() beside the keyboard.
 *
 * Every edit is all-or-nothing: the configuration is changed, the variant
 * rebased on the baseline (config_rebase) and the new parameter set swept
 * (sweep_new: the analytic preview) - if any step fails the session is left
 * exactly as it was and the engine's message comes back in ERR.
 */
#ifndef ZMP_TUI_SESSION_H
#define ZMP_TUI_SESSION_H

#include <stdio.h>

#include "core/config/config.h"
#include "core/base/err.h"
#include "core/analysis/results.h"
#include "core/analysis/sweep.h"

enum { SES_BASE = 0, SES_VAR = 1 };

typedef struct ses_curve {
	zmp_config *cfg;          /* NULL: none (only the variant may be absent) */
	zmp_sweep *sweep;         /* NULL when the set could not be swept */
	zmp_vehicle_result res;   /* latest snapshot, valid when have_res */
	int have_res;
	int finished;             /* the sweep was waited for (done/cancelled/failed) */
	int cancelled;
	int pending_start;        /* made, preview taken, simulation not yet started */
	char error[ZMP_ERR_MAX];  /* why there is no sweep, or its failure */
	double t_start;           /* when the sweep started (monotonic s) */
	double t_done;            /* when it finished */
} ses_curve;

/* Undo keeps what each edit did, not copies of the configs (doc/designer.md
 * §4): the history is a list of states, each reached from the one before
 * by its step's edit.  A step holds the edit as data (a key and its text, a
 * payload's words, a swap) - a few hundred bytes - and only some steps hold
 * a checkpoint (the configs of that state, config_dup copies): the first,
 * every SES_CHECKPOINT_EVERY-th, and an edit that is no replayable op (a
 * load, a study case, a recovery: its checkpoint is the edited layer it
 * brought).  A state is made again from the checkpoint at or before it and
 * the edits after it, replayed the way they were done the first time. */
typedef enum { SES_OP_NONE = 0, SES_OP_SET, SES_OP_PAYLOAD_ADD, SES_OP_PAYLOAD_RM,
               SES_OP_SWAP } ses_op_kind;

typedef struct ses_step {
	ses_op_kind op;           /* how this state came from the one before */
	int which;                /* SES_BASE / SES_VAR */
	char *a, *b;              /* key and text, or payload name and words (malloc'ed) */
	int has_cp;               /* cp[] holds this state's configs */
	zmp_config *cp[2];        /* (cp[1] NULL: no variant in this state) */
	char what[128];           /* "mass", "payload rack added" */
} ses_step;

#define SES_UNDO_MAX 200
#define SES_CHECKPOINT_EVERY 16

typedef struct session {
	ses_curve c[2];
	zmp_delta delta;
	int have_delta;
	ses_step hist[SES_UNDO_MAX + 1];   /* states; hist[cur] is the shown one */
	int nhist, cur;           /* nhist 0: no edit yet */
	int nundo, nredo;         /* steps that can be undone / redone */
	int nthreads;
	int notify[2];            /* [0] non-blocking read end, [1] for the sweeps */
	char last_edit[128];      /* "mass" - for the status line */
	unsigned gen;             /* counts parameter changes (new sweeps), so
	                             the trace view knows when to recompute */
	/* ZMPTUI_DEBUG_LOG timing: edit -> preview drawn -> all simulated. */
	FILE *log;
	double t0;                /* session start */
	double t_edit;
	int pending_preview, pending_full;
} session;

int session_init(session *s, int nthreads, zmp_err *err);
void session_fini(session *s);

/* Open BASE (and VAR, may be NULL) as the starting point: no undo entry.
 * A file that loads but cannot be swept (unstable...) still opens; its
 * curve carries the message in error[]. */
int session_open(session *s, const char *base, const char *var, zmp_err *err);

/* Replace the baseline or variant by FILE (VAR: NULL path drops it). */
int session_load(session *s, int which, const char *path, zmp_err *err);
/* The same with a config made in memory (a study's case): the session
 * takes C whatever happens; WHAT names the edit for undo and the status. */
int session_load_config(session *s, int which, zmp_config *c, const char *what,
                        zmp_err *err);
/* Would session_load(WHICH) drop unsaved edits?  The designer asks first
 * (the edits would survive only in the undo history). */
int session_load_drops(const session *s, int which);
int session_set(session *s, int which, const char *key, const char *text,
                zmp_err *err);
int session_payload_add(session *s, int which, const char *name,
                        const char *assignments, zmp_err *err);
int session_payload_rm(session *s, int which, const char *name, zmp_err *err);
int session_swap(session *s, zmp_err *err);
/* Undo/redo the last edit; WHAT (if non-NULL) receives its description.
 * -1 when there is nothing to undo/redo. */
int session_undo(session *s, char *what, size_t len);
int session_redo(session *s, char *what, size_t len);
/* Bytes the undo history's edits hold (steps and their words; the
 * checkpoints' configs are not counted), and in *NCHECKPOINTS how many
 * states hold a checkpoint: for tests and the debug log. */
size_t session_undo_bytes(const session *s, int *ncheckpoints);

/* Save WHICH to PATH (NULL: its own file).  Over its own file, a file that
 * changed on disk since it was loaded or saved is refused with class
 * ZMP_ECHANGED (config_save) unless FORCE. */
int session_save(session *s, int which, const char *path, int force, zmp_err *err);
int session_dirty(const session *s);   /* either config has unsaved edits */

/* Drain the notify pipe and take new snapshots; 1 if anything changed. */
int session_poll(session *s);
int session_notify_fd(const session *s);
int session_busy(const session *s);    /* a sweep is unfinished */
int session_cancel(session *s);        /* 1 if a running sweep was cancelled */
/* Sweep again every curve whose sweep stopped short (cancelled): 1 if one
 * was restarted (it starts at the next session_drawn), 0 if none needed. */
int session_run(session *s);
void session_progress(const session *s, int *done, int *total);

/* The TUI calls this after each redraw: it logs the preview's timing
 * (ZMPTUI_DEBUG_LOG) and starts the simulations the last edit made, so the
 * preview is drawn before worker threads compete for the CPUs. */
void session_drawn(session *s);
void session_start_pending(session *s);
void session_log(session *s, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* ---- recovery (SIGHUP/SIGTERM/SIGINT, tui_fatal) ------------------------- */

/* $XDG_STATE_HOME/zmptui (default ~/.local/state/zmptui), created. */
int session_state_dir(char *buf, size_t len);
/* The recovery file of the config at PATH: recover-<hash of realpath>.cfg. */
int session_recovery_path(const char *path, char *buf, size_t len);
/* Write every config with unsaved edits to its recovery file; returns how
 * many were written, -1 if one failed. */
int session_write_recovery(session *s);
/* Apply the recovery file REC to WHICH (as an edit that can be undone);
 * the file itself is left for the caller to remove. */
int session_recover(session *s, int which, const char *rec, zmp_err *err);
/* Only the lost session's own edits (the keys listed in REC.keys, which
 * session_write_recovery writes beside it), every other value as the file
 * now says (a colleague's newer save kept).  A payload removed in the lost
 * session is not removed again. */
int session_recover_mine(session *s, int which, const char *rec, zmp_err *err);
/* Remove the recovery file REC and its list of edited keys. */
void session_recovery_remove(const char *rec);

double session_now(void);

#endif
