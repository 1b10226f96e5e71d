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
snap_free(ses_snap *p)
{
	config_free(p->cfg[0]);
	config_free(p->cfg[1]);
	p->cfg[0] = p->cfg[1] = NULL;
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
	for (int i = 0; i < s->nundo; i++)
		snap_free(&s->undo[i]);
	for (int i = 0; i < s->nredo; i++)
		snap_free(&s->redo[i]);
	s->nundo = s->nredo = 0;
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

static int
snap_take(const session *s, ses_snap *p, const char *what)
{
	memset(p, 0, sizeof *p);
	for (int i = 0; i < 2; i++)
		if (s->c[i].cfg && (p->cfg[i] = config_dup(s->c[i].cfg)) == NULL) {
			snap_free(p);
			return -1;
		}
	snprintf(p->what, sizeof p->what, "%s", what);
	return 0;
}

static void
snap_push(ses_snap *stack, int *n, ses_snap *p)
{
	if (*n == SES_UNDO_MAX) {
		/* forget the oldest edit rather than refuse a new one */
		snap_free(&stack[0]);
		memmove(stack, stack + 1, (SES_UNDO_MAX - 1) * sizeof *stack);
		(*n)--;
	}
	stack[(*n)++] = *p;
}

/* Swap the session's configs with P's (P then holds the previous ones). */
static void
snap_exchange(session *s, ses_snap *p)
{
	/* A copy taken before a save still remembers the file as it was then:
	 * it learns what the current state last saw on disk, or its next save
	 * would take our own save for an outside change. */
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++)
			if (p->cfg[i] && s->c[j].cfg)
				config_take_disk_state(p->cfg[i], s->c[j].cfg);
	for (int i = 0; i < 2; i++) {
		zmp_config *t = s->c[i].cfg;
		s->c[i].cfg = p->cfg[i];
		p->cfg[i] = t;
	}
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

/* The one path every edit takes (see the header): snapshot, change, rebase,
 * make the new sweeps (which refuses unstable sets), and only then commit. */
int
ses_mutate(session *s, int which, ses_mutate_fn fn, void *ctx, const char *what,
       int check_sweep, zmp_err *err)
{
	ses_snap before;
	zmp_sweep *sw[2] = { NULL, NULL };
	char msg[2][ZMP_ERR_MAX] = { "", "" };

	if (snap_take(s, &before, what) < 0)
		return zmp_err_set(err, ZMP_ESYSTEM, "out of memory");
	s->t_edit = session_now();
	if (fn(s, which, ctx, err) < 0)
		goto undo;
	if (s->c[SES_VAR].cfg && s->c[SES_BASE].cfg &&
	    config_rebase(s->c[SES_VAR].cfg, s->c[SES_BASE].cfg, err) < 0) {
		variant_error(err);
		goto undo;
	}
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
	snap_push(s->undo, &s->nundo, &before);
	for (int i = 0; i < s->nredo; i++)
		snap_free(&s->redo[i]);
	s->nredo = 0;
	snprintf(s->last_edit, sizeof s->last_edit, "%s", what);
	s->pending_preview = s->pending_full = 1;
	session_log(s, "edit %s: sweeps restarted", what);
	return 0;
undo:
	for (int i = 0; i < 2; i++)
		sweep_free(sw[i]);
	/* Put the configs back as they were (config_set is atomic, but the
	 * rebase or a refused sweep happen after it). */
	snap_exchange(s, &before);
	snap_free(&before);
	return -1;
}

struct set_ctx { const char *key, *text; };

int
ses_no_variant(zmp_err *err)
{
	return zmp_err_set(err, ZMP_EINPUT, "no variant loaded (:variant FILE)");
}

static int
do_set(session *s, int which, void *ctx, zmp_err *err)
{
	struct set_ctx *c = ctx;
	if (s->c[which].cfg == NULL)
		return ses_no_variant(err);
	return config_set(s->c[which].cfg, c->key, c->text, err);
}

int
session_set(session *s, int which, const char *key, const char *text, zmp_err *err)
{
	struct set_ctx c = { key, text };
	zmp_err e;
	int rc = ses_mutate(s, which, do_set, &c, key, 1, &e);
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

struct payload_ctx { const char *name, *assign; };

static int
do_payload_add(session *s, int which, void *ctx, zmp_err *err)
{
	struct payload_ctx *c = ctx;
	if (s->c[which].cfg == NULL)
		return ses_no_variant(err);
	return config_payload_add(s->c[which].cfg, c->name, c->assign, err);
}

static int
do_payload_rm(session *s, int which, void *ctx, zmp_err *err)
{
	struct payload_ctx *c = ctx;
	if (s->c[which].cfg == NULL)
		return ses_no_variant(err);
	return config_payload_remove(s->c[which].cfg, c->name, err);
}

int
session_payload_add(session *s, int which, const char *name, const char *assign,
                    zmp_err *err)
{
	struct payload_ctx c = { name, assign };
	char what[128];
	snprintf(what, sizeof what, "payload %s added", name);
	return ses_mutate(s, which, do_payload_add, &c, what, 1, err);
}

int
session_payload_rm(session *s, int which, const char *name, zmp_err *err)
{
	struct payload_ctx c = { name, NULL };
	char what[128];
	snprintf(what, sizeof what, "payload %s removed", name);
	return ses_mutate(s, which, do_payload_rm, &c, what, 1, err);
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

static int
do_swap(session *s, int which, void *ctx, zmp_err *err)
{
	(void)which;
	(void)ctx;
	if (s->c[SES_VAR].cfg == NULL)
		return zmp_err_set(err, ZMP_EINPUT, "swap: no variant loaded");
	zmp_config *t = s->c[SES_BASE].cfg;
	s->c[SES_BASE].cfg = s->c[SES_VAR].cfg;
	s->c[SES_VAR].cfg = t;
	return 0;
}

int
session_swap(session *s, zmp_err *err)
{
	return ses_mutate(s, SES_BASE, do_swap, NULL, "swap", 0, err);
}

static int
undo_redo(session *s, ses_snap *from, int *nfrom, ses_snap *to, int *nto,
          char *what, size_t len)
{
	if (*nfrom == 0)
		return -1;
	ses_snap p = from[--(*nfrom)];
	if (what)
		snprintf(what, len, "%s", p.what);
	/* p now receives the current state and goes onto the other stack */
	snap_exchange(s, &p);
	snap_push(to, nto, &p);
	/* the edit the state now ends with (the status line's "edited: KEY"),
	 * or none when back at the start */
	snprintf(s->last_edit, sizeof s->last_edit, "%s",
	         s->nundo > 0 ? s->undo[s->nundo - 1].what : "");
	s->t_edit = session_now();
	s->pending_preview = 1;
	restart_all(s);
	return 0;
}

int
session_undo(session *s, char *what, size_t len)
{
	return undo_redo(s, s->undo, &s->nundo, s->redo, &s->nredo, what, len);
}

int
session_redo(session *s, char *what, size_t len)
{
	return undo_redo(s, s->redo, &s->nredo, s->undo, &s->nundo, what, len);
}

int
session_save(session *s, int which, const char *path, int force, zmp_err *err)
{
	zmp_config *c = s->c[which].cfg;
	if (c == NULL)
		return ses_no_variant(err);
	if ((force ? config_save_force(c, path, err) : config_save(c, path, err)) < 0)
		return -1;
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
