/* session.c - baseline/variant configs, sweeps, undo/redo (see session.h);
 * the recovery files are recovery.c's. */
#include "tui/session.h"
#include "tui/session_int.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

double
session_now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void
session_log(session *s, const char *fmt, ...)
{
	va_list ap;

	if (s->log == NULL)
		return;
	fprintf(s->log, "%10.3f ms  ", (session_now() - s->t0) * 1e3);
	va_start(ap, fmt);
	vfprintf(s->log, fmt, ap);
	va_end(ap);
	fputc('\n', s->log);
	fflush(s->log);
}

int
session_init(session *s, int nthreads, zmp_err *err)
{
	memset(s, 0, sizeof *s);
	s->nthreads = nthreads;
	s->t0 = session_now();
	/* The read end is drained in a loop until EAGAIN; the write end must
	 * not block a worker when a burst of points fills the pipe (one
	 * unread byte already says "something finished"). */
	if (pipe2(s->notify, O_NONBLOCK | O_CLOEXEC) < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "pipe: %s", strerror(errno));
	const char *log = getenv("ZMPTUI_DEBUG_LOG");
	if (log && *log) {
		s->log = fopen(log, "a");
		if (s->log)
			setvbuf(s->log, NULL, _IOLBF, 0);
	}
	return 0;
}

static void
curve_stop(ses_curve *c)
{
	sweep_free(c->sweep);   /* cancels and joins */
	c->sweep = NULL;
	c->pending_start = 0;
	if (c->have_res)
		results_vehicle_free(&c->res);
	c->have_res = 0;
}

static void
step_free(ses_step *p)
{
	free(p->a);
	free(p->b);
	if (p->has_cp) {
		config_free(p->cp[0]);
		config_free(p->cp[1]);
	}
	memset(p, 0, sizeof *p);
}

static void
hist_clear(session *s)
{
	for (int i = 0; i < s->nhist; i++)
		step_free(&s->hist[i]);
	s->nhist = s->cur = s->nundo = s->nredo = 0;
}

void
session_fini(session *s)
{
	for (int i = 0; i < 2; i++) {
		curve_stop(&s->c[i]);
		config_free(s->c[i].cfg);
		s->c[i].cfg = NULL;
	}
	if (s->have_delta)
		results_delta_free(&s->delta);
	s->have_delta = 0;
	hist_clear(s);
	if (s->notify[0] > 0) {
		close(s->notify[0]);
		close(s->notify[1]);
	}
	s->notify[0] = s->notify[1] = -1;
	if (s->log)
		fclose(s->log);
	s->log = NULL;
}

static zmp_sweep *
curve_make(const zmp_config *cfg, zmp_err *err)
{
	return sweep_new(config_vehicle(cfg), config_test(cfg), config_path(cfg), err);
}

static void
update_delta(session *s)
{
	if (s->have_delta)
		results_delta_free(&s->delta);
	s->have_delta = 0;
	if (s->c[SES_VAR].cfg && s->c[SES_BASE].have_res && s->c[SES_VAR].have_res &&
	    results_delta(&s->c[SES_BASE].res, &s->c[SES_VAR].res, &s->delta) == 0)
		s->have_delta = 1;
}

/* Put SW (already made; NULL with ERRMSG when the set cannot be swept) in
 * charge of curve C: the old sweep is cancelled and joined and the preview
 * snapshot taken at once.  The simulation starts in session_drawn(), after
 * the preview is on the screen: started here, its worker threads would take
 * every CPU while the preview is still being drawn (measured: 8-10 ms to the
 * preview instead of about 1 ms on two cores). */
static void
curve_install(session *s, ses_curve *c, zmp_sweep *sw, const char *errmsg)
{
	curve_stop(c);
	s->gen++;
	c->finished = 1;
	c->cancelled = 0;
	c->error[0] = '\0';
	c->t_start = c->t_done = session_now();
	if (sw == NULL) {
		snprintf(c->error, sizeof c->error, "%s", errmsg ? errmsg : "");
		return;
	}
	c->sweep = sw;
	sweep_set_notify_fd(sw, s->notify[1]);
	if (sweep_snapshot(sw, &c->res) == 0)
		c->have_res = 1;
	c->finished = 0;
	c->pending_start = 1;
}

void
session_start_pending(session *s)
{
	for (int i = 0; i < 2; i++) {
		ses_curve *c = &s->c[i];
		zmp_err e;
		if (!c->pending_start || c->sweep == NULL)
			continue;
		c->pending_start = 0;
		c->t_start = session_now();
		if (sweep_start(c->sweep, s->nthreads, &e) < 0) {
			snprintf(c->error, sizeof c->error, "%s", e.msg);
			c->finished = 1;
		}
	}
}

static void
curve_restart(session *s, ses_curve *c)
{
	zmp_err e;

	if (c->cfg == NULL) {
		curve_stop(c);
		c->finished = 1;
		c->error[0] = '\0';
		return;
	}
	zmp_sweep *sw = curve_make(c->cfg, &e);
	curve_install(s, c, sw, e.msg);
}

static void
restart_all(session *s)
{
	for (int i = 0; i < 2; i++)
		curve_restart(s, &s->c[i]);
	update_delta(s);
	s->pending_full = 1;
}

int
session_open(session *s, const char *base, const char *var, zmp_err *err)
{
	zmp_config *b = config_load(base, err), *v = NULL;
	if (b == NULL)
		return -1;
	if (var) {
		v = config_load(var, err);
		if (v == NULL) {
			config_free(b);
			return -1;
		}
		/* rebase: a failure leaves the variant as its files say */
		config_rebase(v, b, NULL);
	}
	s->c[SES_BASE].cfg = b;
	s->c[SES_VAR].cfg = v;
	s->t_edit = session_now();
	s->pending_preview = 1;
	snprintf(s->last_edit, sizeof s->last_edit, "open");
	restart_all(s);
	return 0;
}

/* ---- edits ------------------------------------------------------------ */

static void
pair_free(zmp_config *c[2])
{
	config_free(c[0]);
	config_free(c[1]);
	c[0] = c[1] = NULL;
}

static int
pair_dup(zmp_config *const from[2], zmp_config *to[2])
{
	to[0] = to[1] = NULL;
	for (int i = 0; i < 2; i++)
		if (from[i] && (to[i] = config_dup(from[i])) == NULL) {
			pair_free(to);
			return -1;
		}
	return 0;
}

/* An edit kept as data (ses_step) done on the configs C: the session's the
 * first time, a copy when a state is made again - the same code both
 * times, so the state made again is the state that was. */
static int
op_apply(zmp_config *c[2], const ses_step *p, zmp_err *err)
{
	zmp_config *cf = c[p->which];
	if (p->op != SES_OP_SWAP && cf == NULL)
		return ses_no_variant(err);
	switch (p->op) {
	case SES_OP_SET:
		return config_set(cf, p->a, p->b, err);
	case SES_OP_PAYLOAD_ADD:
		return config_payload_add(cf, p->a, p->b, err);
	case SES_OP_PAYLOAD_RM:
		return config_payload_remove(cf, p->a, err);
	case SES_OP_SWAP:
		if (c[SES_VAR] == NULL)
			return zmp_err_set(err, ZMP_EINPUT, "swap: no variant loaded");
		cf = c[SES_BASE];
		c[SES_BASE] = c[SES_VAR];
		c[SES_VAR] = cf;
		return 0;
	case SES_OP_NONE:
		break;
	}
	return zmp_err_set(err, ZMP_EINPUT, "no such edit");
}

/* ERR is the variant's, met while editing the baseline: said so, and no
 * longer about a key of the config being edited (session_set names the
 * edit then). */
static void
variant_error(zmp_err *err)
{
	zmp_err_prefix(err, "variant");
	if (err != NULL)
		err->key[0] = '\0';
}

/* What every edit does after its change: the variant re-merged over the
 * baseline's current values. */
static int
pair_rebase(zmp_config *c[2], zmp_err *err)
{
	if (c[SES_VAR] && c[SES_BASE] && config_rebase(c[SES_VAR], c[SES_BASE], err) < 0) {
		variant_error(err);
		return -1;
	}
	return 0;
}

/* State K of the history, made again into OUT (the caller's): the
 * checkpoint at or before it, then the edits after that.  0 or -1. */
static int
state_make(const session *s, int k, zmp_config *out[2], zmp_err *err)
{
	int j = k;
	while (j > 0 && !s->hist[j].has_cp)
		j--;
	if (pair_dup(s->hist[j].cp, out) < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	for (int i = j + 1; i <= k; i++)
		if (op_apply(out, &s->hist[i], err) < 0 || pair_rebase(out, err) < 0) {
			pair_free(out);
			return -1;
		}
	return 0;
}

/* The configs C become the session's (the session's go to OLD, which the
 * caller frees).  A state made from a checkpoint taken before a save still
 * remembers the file as it was then: it learns what the current state last
 * saw on disk, or its next save would take our own save for an outside
 * change (and it is dirty exactly when its values differ from the file's). */
static void
pair_install(session *s, zmp_config *c[2], zmp_config *old[2])
{
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++)
			if (c[i] && s->c[j].cfg)
				config_take_disk_state(c[i], s->c[j].cfg);
	for (int i = 0; i < 2; i++) {
		old[i] = s->c[i].cfg;
		s->c[i].cfg = c[i];
	}
}

static void
hist_counts(session *s)
{
	s->nundo = s->cur;
	s->nredo = s->nhist > 0 ? s->nhist - 1 - s->cur : 0;
}

/* Record the edit P just done (P's words are the history's now): the redo
 * steps go, P follows the current state.  BEFORE (the configs before the
 * edit, the caller's copy) becomes the first state's checkpoint when the
 * history starts; it is freed otherwise. */
static int
hist_push(session *s, ses_step *p, zmp_config *before[2])
{
	if (s->nhist == 0) {
		ses_step *f = &s->hist[0];
		memset(f, 0, sizeof *f);
		f->has_cp = 1;
		f->cp[0] = before[0];
		f->cp[1] = before[1];
		before[0] = before[1] = NULL;
		s->nhist = 1;
		s->cur = 0;
	}
	pair_free(before);
	for (int i = s->cur + 1; i < s->nhist; i++)
		step_free(&s->hist[i]);
	s->nhist = s->cur + 1;
	if (s->nhist == SES_UNDO_MAX + 1) {
		/* forget the oldest edit rather than refuse a new one: state 1
		 * becomes the first, so it needs its checkpoint */
		zmp_config *c1[2];
		zmp_err e;
		if (!s->hist[1].has_cp) {
			if (state_make(s, 1, c1, &e) < 0)
				return -1;
			s->hist[1].has_cp = 1;
			s->hist[1].cp[0] = c1[0];
			s->hist[1].cp[1] = c1[1];
		}
		step_free(&s->hist[0]);
		memmove(s->hist, s->hist + 1, SES_UNDO_MAX * sizeof *s->hist);
		memset(&s->hist[SES_UNDO_MAX], 0, sizeof s->hist[0]);
		s->nhist--;
		s->cur--;
	}
	int k = s->nhist;
	s->hist[k] = *p;
	memset(p, 0, sizeof *p);
	if (s->hist[k].op == SES_OP_NONE || k % SES_CHECKPOINT_EVERY == 0) {
		zmp_config *now[2] = { s->c[0].cfg, s->c[1].cfg };
		if (pair_dup(now, s->hist[k].cp) < 0) {
			step_free(&s->hist[k]);
			return -1;
		}
		s->hist[k].has_cp = 1;
	}
	s->nhist++;
	s->cur = k;
	hist_counts(s);
	return 0;
}

size_t
session_undo_bytes(const session *s, int *ncheckpoints)
{
	size_t n = 0;
	int cp = 0;
	for (int i = 0; i < s->nhist; i++) {
		const ses_step *p = &s->hist[i];
		n += sizeof *p + (p->a ? strlen(p->a) + 1 : 0) + (p->b ? strlen(p->b) + 1 : 0);
		cp += p->has_cp;
	}
	if (ncheckpoints)
		*ncheckpoints = cp;
	return n;
}

/* The one path every edit takes (see the header): change, rebase, make the
 * new sweeps (which refuses unstable sets), and only then commit.  OP (NULL:
 * FN's edit is not one the history can replay) is the edit as data: its
 * words become the history's on success.  A copy of the configs before is
 * held while the edit runs, to put them back on failure; the history keeps
 * it only as its first checkpoint. */
static int
mutate(session *s, int which, ses_mutate_fn fn, void *ctx, ses_step *op, const char *what,
       int check_sweep, zmp_err *err)
{
	zmp_config *before[2], *now[2];
	zmp_sweep *sw[2] = { NULL, NULL };
	char msg[2][ZMP_ERR_MAX] = { "", "" };
	ses_step none;

	now[0] = s->c[0].cfg;
	now[1] = s->c[1].cfg;
	if (pair_dup(now, before) < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	s->t_edit = session_now();
	if (op) {
		if (op_apply(now, op, err) < 0)
			goto undo;
		s->c[0].cfg = now[0];
		s->c[1].cfg = now[1];
	} else if (fn(s, which, ctx, err) < 0)
		goto undo;
	now[0] = s->c[0].cfg;
	now[1] = s->c[1].cfg;
	if (pair_rebase(now, err) < 0)
		goto undo;
	for (int i = 0; i < 2; i++) {
		zmp_err e;
		if (s->c[i].cfg == NULL)
			continue;
		sw[i] = curve_make(s->c[i].cfg, &e);
		if (sw[i] == NULL) {
			if (check_sweep) {
				if (err) {
					*err = e;
					if (i == SES_VAR && which == SES_BASE)
						variant_error(err);
				}
				goto undo;
			}
			snprintf(msg[i], sizeof msg[i], "%s", e.msg);
		}
	}
	for (int i = 0; i < 2; i++)
		curve_install(s, &s->c[i], sw[i], msg[i]);
	update_delta(s);
	if (op == NULL) {
		memset(&none, 0, sizeof none);
		op = &none;
	}
	op->which = which;
	snprintf(op->what, sizeof op->what, "%s", what);
	if (hist_push(s, op, before) < 0) {
		/* the edit stands; only its undo step is lost */
		hist_clear(s);
		session_log(s, "edit %s: out of memory for its undo step", what);
	}
	snprintf(s->last_edit, sizeof s->last_edit, "%s", what);
	s->pending_preview = s->pending_full = 1;
	session_log(s, "edit %s: sweeps restarted", what);
	return 0;
undo:
	for (int i = 0; i < 2; i++)
		sweep_free(sw[i]);
	/* Put the configs back as they were (config_set is atomic, but the
	 * rebase or a refused sweep happen after it). */
	{
		zmp_config *old[2];
		pair_install(s, before, old);
		pair_free(old);
	}
	return -1;
}

int
ses_mutate(session *s, int which, ses_mutate_fn fn, void *ctx, const char *what,
           int check_sweep, zmp_err *err)
{
	return mutate(s, which, fn, ctx, NULL, what, check_sweep, err);
}

/* An edit the history keeps as data: KIND with words A and B (copied). */
static int
mutate_op(session *s, int which, ses_op_kind kind, const char *a, const char *b,
          const char *what, int check_sweep, zmp_err *err)
{
	ses_step op;
	memset(&op, 0, sizeof op);
	op.op = kind;
	op.which = which;
	if ((a && (op.a = strdup(a)) == NULL) || (b && (op.b = strdup(b)) == NULL)) {
		step_free(&op);
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	}
	int rc = mutate(s, which, NULL, NULL, &op, what, check_sweep, err);
	step_free(&op);   /* taken on success (then empty) */
	return rc;
}

int
ses_no_variant(zmp_err *err)
{
	return zmp_err_set(err, ZMP_EINPUT, "no variant loaded (:variant FILE)");
}

int
session_set(session *s, int which, const char *key, const char *text, zmp_err *err)
{
	zmp_err e;
	int rc = mutate_op(s, which, SES_OP_SET, key, text, key, 1, &e);
	if (rc < 0 && err) {
		*err = e;
		/* the engine's own errors are the key's (their key field); a
		 * sweep refusal (unstable, unsettleable) names the mode, so say
		 * which edit */
		if (strcmp(e.key, key) != 0) {
			zmp_err_prefix(err, "%s", key);
			snprintf(err->key, sizeof err->key, "%s", key);
		}
	}
	return rc;
}

int
session_payload_add(session *s, int which, const char *name, const char *assign,
                    zmp_err *err)
{
	char what[128];
	snprintf(what, sizeof what, "payload %s added", name);
	return mutate_op(s, which, SES_OP_PAYLOAD_ADD, name, assign, what, 1, err);
}

int
session_payload_rm(session *s, int which, const char *name, zmp_err *err)
{
	char what[128];
	snprintf(what, sizeof what, "payload %s removed", name);
	return mutate_op(s, which, SES_OP_PAYLOAD_RM, name, NULL, what, 1, err);
}

static int
do_load(session *s, int which, void *ctx, zmp_err *err)
{
	const char *path = ctx;
	zmp_config *c = NULL;
	if (path && (c = config_load(path, err)) == NULL)
		return -1;
	config_free(s->c[which].cfg);
	s->c[which].cfg = c;
	return 0;
}

int
session_load(session *s, int which, const char *path, zmp_err *err)
{
	char what[128];
	snprintf(what, sizeof what, "%s %s", which == SES_BASE ? "load" : "variant",
	         path ? path : "(none)");
	/* a file that loads but cannot be swept still opens, to be fixed */
	return ses_mutate(s, which, do_load, (void *)path, what, 0, err);
}

/* The config to take is the context; set to NULL once the session owns it. */
static int
do_take(session *s, int which, void *ctx, zmp_err *err)
{
	zmp_config **cp = ctx;
	(void)err;
	config_free(s->c[which].cfg);
	s->c[which].cfg = *cp;
	*cp = NULL;
	return 0;
}

int
session_load_config(session *s, int which, zmp_config *c, const char *what,
                    zmp_err *err)
{
	char w[128];
	int rc;
	snprintf(w, sizeof w, "%s", what);
	rc = ses_mutate(s, which, do_take, &c, w, 0, err);
	config_free(c);   /* not taken (ses_mutate failed first); NULL otherwise */
	return rc;
}

int
session_swap(session *s, zmp_err *err)
{
	return mutate_op(s, SES_BASE, SES_OP_SWAP, NULL, NULL, "swap", 0, err);
}

/* Undo or redo: state K made again and put in place. */
static int
hist_go(session *s, int k, char *what, size_t len)
{
	zmp_config *c[2], *old[2];
	zmp_err e;
	if (s->nhist == 0 || k < 0 || k >= s->nhist)
		return -1;
	if (state_make(s, k, c, &e) < 0) {
		session_log(s, "undo: %s", e.msg);
		return -1;
	}
	if (what)   /* the edit undone, or the one redone */
		snprintf(what, len, "%s", s->hist[k < s->cur ? s->cur : k].what);
	pair_install(s, c, old);
	pair_free(old);
	s->cur = k;
	hist_counts(s);
	/* the edit the state now ends with (the status line's "edited: KEY"),
	 * or none when back at the start */
	snprintf(s->last_edit, sizeof s->last_edit, "%s", k > 0 ? s->hist[k].what : "");
	s->t_edit = session_now();
	s->pending_preview = 1;
	restart_all(s);
	return 0;
}

int
session_undo(session *s, char *what, size_t len)
{
	return s->cur > 0 ? hist_go(s, s->cur - 1, what, len) : -1;
}

int
session_redo(session *s, char *what, size_t len)
{
	return s->cur + 1 < s->nhist ? hist_go(s, s->cur + 1, what, len) : -1;
}

/* A and B name one file (the same device and inode). */
static int
same_file(const char *a, const char *b)
{
	struct stat sa, sb;
	return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev
	       && sa.st_ino == sb.st_ino;
}

int
session_save(session *s, int which, const char *path, int force, zmp_err *err)
{
	zmp_config *c = s->c[which].cfg;
	if (c == NULL)
		return ses_no_variant(err);
	/* An optimum, a fit or a study case lives in memory: it has no file of
	 * its own, and must never be written into the file it was copied from
	 * or includes (doc/designer.md §4, "Saving"). */
	if (path == NULL && !config_has_file(c))
		return zmp_err_set(err, ZMP_EINPUT, "%s has no file of its own: :w FILE saves "
		                   "it", config_path(c));
	if (path == NULL && which == SES_VAR && s->c[SES_BASE].cfg
	    && config_has_file(s->c[SES_BASE].cfg)
	    && same_file(config_path(c), config_path(s->c[SES_BASE].cfg)))
		return zmp_err_set(err, ZMP_EINPUT, "the variant is bound to the baseline's file "
		                   "%s: not saved there; :w FILE saves it", config_path(c));
	if ((force ? config_save_force(c, path, err) : config_save(c, path, err)) < 0)
		return -1;
	/* A config with no file of its own becomes the file it was saved to
	 * (its values as written, which config_save checked read back the
	 * same): the next ':w' saves there, and nothing is left unsaved. */
	if (!config_has_file(c) && path) {
		zmp_config *n = config_load(path, NULL);
		if (n && (which != SES_VAR || s->c[SES_BASE].cfg == NULL
		          || config_rebase(n, s->c[SES_BASE].cfg, NULL) >= 0)) {
			config_free(c);
			s->c[which].cfg = c = n;
		} else {
			config_free(n);
		}
	}
	/* A saved own file makes its recovery copy stale. */
	char rec[PATH_MAX + 64];
	if (!config_dirty(c) && session_recovery_path(config_path(c), rec, sizeof rec) == 0)
		session_recovery_remove(rec);
	return 0;
}

int
session_load_drops(const session *s, int which)
{
	const zmp_config *c = s->c[which].cfg;
	return c != NULL && config_dirty(c);
}

int
session_dirty(const session *s)
{
	for (int i = 0; i < 2; i++)
		if (s->c[i].cfg && config_dirty(s->c[i].cfg))
			return 1;
	return 0;
}

/* ---- progress --------------------------------------------------------- */

int
session_notify_fd(const session *s)
{
	return s->notify[0];
}

int
session_busy(const session *s)
{
	for (int i = 0; i < 2; i++)
		if (s->c[i].sweep && !s->c[i].finished)
			return 1;
	return 0;
}

int
session_poll(session *s)
{
	char buf[256];
	int changed = 0;

	while (read(s->notify[0], buf, sizeof buf) > 0)
		changed = 1;
	for (int i = 0; i < 2; i++) {
		ses_curve *c = &s->c[i];
		if (c->sweep == NULL || c->finished || c->pending_start)
			continue;
		int running = sweep_running(c->sweep);
		zmp_vehicle_result r;
		memset(&r, 0, sizeof r);
		if (sweep_snapshot(c->sweep, &r) == 0) {
			if (c->have_res)
				results_vehicle_free(&c->res);
			c->res = r;
			c->have_res = 1;
			changed = 1;
		}
		if (!running) {
			zmp_err e;
			if (sweep_wait(c->sweep, &e) < 0) {
				if (e.cls == ZMP_ECANCEL)
					c->cancelled = 1;
				else
					snprintf(c->error, sizeof c->error, "%s", e.msg);
			}
			c->finished = 1;
			c->t_done = session_now();
			changed = 1;
		}
	}
	if (changed)
		update_delta(s);
	if (s->pending_full && !session_busy(s)) {
		s->pending_full = 0;
		session_log(s, "edit %s: all simulated curves complete %.1f ms after the edit "
		            "(baseline %.1f ms, variant %.1f ms)", s->last_edit,
		            (session_now() - s->t_edit) * 1e3,
		            (s->c[0].t_done - s->c[0].t_start) * 1e3,
		            s->c[1].cfg ? (s->c[1].t_done - s->c[1].t_start) * 1e3 : 0.0);
	}
	return changed;
}

int
session_cancel(session *s)
{
	int any = 0;
	for (int i = 0; i < 2; i++)
		if (s->c[i].sweep && !s->c[i].finished) {
			if (s->c[i].pending_start) {
				/* never started: nothing to join */
				s->c[i].pending_start = 0;
				s->c[i].finished = 1;
				s->c[i].cancelled = 1;
			} else
				sweep_cancel(s->c[i].sweep);
			any = 1;
		}
	if (any) {
		session_poll(s);
		s->pending_full = 0;
	}
	return any;
}

int
session_run(session *s)
{
	int any = 0;
	for (int i = 0; i < 2; i++) {
		ses_curve *c = &s->c[i];
		if (c->cfg && c->sweep && c->finished && c->have_res &&
		    c->res.nsimulated + c->res.nfailed < c->res.npoints) {
			curve_restart(s, c);
			any = 1;
		}
	}
	if (any) {
		update_delta(s);
		s->pending_full = 1;
	}
	return any;
}

void
session_progress(const session *s, int *done, int *total)
{
	*done = *total = 0;
	for (int i = 0; i < 2; i++)
		if (s->c[i].have_res) {
			*done += s->c[i].res.nsimulated + s->c[i].res.nfailed;
			*total += s->c[i].res.npoints;
		}
}

void
session_drawn(session *s)
{
	if (s->pending_preview) {
		s->pending_preview = 0;
		session_log(s, "edit %s: preview drawn %.3f ms after the edit",
		            s->last_edit, (session_now() - s->t_edit) * 1e3);
	}
	session_start_pending(s);
}
