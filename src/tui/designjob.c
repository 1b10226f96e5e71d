/* designjob.c - the design analyses' commands and their worker thread
 * (designjob.h says who owns what).
 *
 * The words are the batch options' (doc/output.md §8): ':sensitivity
 * [--simulated]', ':optimise min:METRIC --free KEY=LO..HI ... [--constraint
 * 'M>=X']... [--band F1..F2] [--write-variant FILE]', ':fit KEYS --measured
 * LOG.csv [--max-iterations N]'.  Cancelling (the next edit, the next
 * analysis): the flag is checked between evaluations, each of which is a
 * sweep of milliseconds, so the join is short. */
#include "tui/tui_int.h"
#include "tui/designjob.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <curses.h>

#include "tui/job.h"

struct wctx { tui_design *st; job *j; };

static void
progress(void *ctx, int done, int total)
{
	struct wctx *w = ctx;

	atomic_store(&w->st->done, done);
	atomic_store(&w->st->total, total);
	job_wake(w->j);
}

static void
worker(job *j, void *arg)
{
	tui_design *st = arg;
	struct wctx w = { st, j };
	design_ctl ctl = { st->kind == DJ_SENS ? st->simulated : 1, st->nthreads,
	                   job_cancel_flag(j), progress, &w, 0 };

	st->rc = 0;
	if (st->kind == DJ_SENS) {
		st->sens = design_sensitivity(st->cfg, &ctl, &st->err);
		st->rc = st->sens ? 0 : -1;
	} else if (st->kind == DJ_OPT) {
		st->opt = design_optimise(st->cfg, &st->p, &ctl, &st->best, &st->err);
		st->rc = st->opt ? 0 : -1;
	} else {
		const char *keys[DESIGN_MAX_FREE];
		for (int i = 0; i < st->nfitkeys; i++)
			keys[i] = st->fitkeys[i];
		ctl.simulated = 0;
		ctl.max_iter = st->max_iter;
		st->fit = design_fit_log(st->cfg, keys, st->nfitkeys, st->log, &ctl, &st->best,
		                         &st->err);
		st->rc = st->fit ? 0 : -1;
	}
}

static unsigned finished(void *ctx, void *arg);

static unsigned
redraw(void *ctx, void *arg)
{
	(void)ctx;
	(void)arg;
	return TR_REDRAW;   /* the view's progress */
}

/* The state is t->design's, not the job's: no free function (a cancel
 * waits for the job, so the state outlives it). */
static const job_fns design_fns = { worker, finished, redraw, NULL, NULL };

static void
clear_results(tui_design *st)
{
	design_sensitivity_free(st->sens);
	design_optimisation_free(st->opt);
	design_fit_free(st->fit);
	st->fit = NULL;
	config_free(st->best);
	config_free(st->cfg);
	st->sens = NULL;
	st->opt = NULL;
	st->best = st->cfg = NULL;
	st->opened = 0;
	st->sel = 0;
}

int
designjob_running(const tui *t)
{
	return t->design && t->design->job;
}

int
designjob_progress(const tui *t, int *done, int *total)
{
	if (!designjob_running(t))
		return 0;
	*done = atomic_load(&t->design->done);
	*total = atomic_load(&t->design->total);
	return 1;
}

/* Stopped and waited for: each evaluation is a sweep of milliseconds, and
 * the next analysis reuses the state. */
int
designjob_cancel(tui *t)
{
	tui_design *st = t->design;
	if (!designjob_running(t))
		return 0;
	job *j = st->job;
	job_cancel(j);   /* clears st->job */
	job_wait(j);
	st->ended = 1;
	st->seconds = session_now() - st->t0;
	return 1;
}

void
designjob_fini(tui *t)
{
	tui_design *st = t->design;

	if (st == NULL)
		return;
	designjob_cancel(t);
	clear_results(st);
	free(st);
	t->design = NULL;
}

const char *
designjob_ready(const tui *t)
{
	return t->design ? NULL : "no design analysis yet (:sensitivity, :optimise, :fit)";
}

static tui_design *
state(tui *t)
{
	if (t->design)
		return t->design;
	tui_design *st = calloc(1, sizeof *st);
	if (st == NULL)
		return NULL;
	t->design = st;
	return st;
}

/* ---- the words ------------------------------------------------------- */

#define MAX_WORDS 64

/* ARGS cut into words in place: blanks separate, '...' or "..." keep
 * blanks (and the quotes go). */
static int
split_words(char *s, char **w, int max)
{
	int n = 0;

	while (*s && n < max) {
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s == '\0')
			break;
		char *out = s;
		w[n++] = out;
		char q = 0;
		while (*s && (q || (*s != ' ' && *s != '\t'))) {
			if (!q && (*s == '\'' || *s == '"'))
				q = *s++;
			else if (q && *s == q)
				q = 0, s++;
			else
				*out++ = *s++;
		}
		if (*s)
			s++;
		*out = '\0';
	}
	return n;
}

/* ':optimise' words into ST's problem.  0 or -1 with ERR. */
static int
parse_optimise(tui_design *st, const zmp_config *c, char **w, int n, zmp_err *err)
{
	memset(&st->p, 0, sizeof st->p);
	st->write_variant[0] = '\0';
	if (n < 1)
		return zmp_err_set(err, ZMP_EINPUT, "usage: :optimise min:METRIC|max:METRIC "
		                   "--free KEY=LO..HI [--constraint 'M>=X'] [--band F1..F2] "
		                   "[--write-variant FILE]");
	if (design_parse_objective(&st->p, w[0], err) != 0)
		return -1;
	for (int i = 1; i < n; i++) {
		const char *o = w[i], *a = i + 1 < n ? w[i + 1] : NULL;
		if (a == NULL)
			return zmp_err_set(err, ZMP_EINPUT, ":optimise: %s needs a value", o);
		int rc = strcmp(o, "--free") == 0 ? design_parse_free(&st->p, c, a, err)
		       : strcmp(o, "--constraint") == 0 ? design_parse_constraint(&st->p, a, err)
		       : strcmp(o, "--band") == 0 ? design_parse_band(&st->p, a, err)
		       : strcmp(o, "--write-variant") == 0
		         ? (snprintf(st->write_variant, sizeof st->write_variant, "%s", a), 0)
		       : zmp_err_set(err, ZMP_EINPUT, ":optimise: '%s' is not --free, "
		                     "--constraint, --band or --write-variant", o);
		if (rc != 0)
			return -1;
		i++;
	}
	if (st->p.nfree == 0)
		return zmp_err_set(err, ZMP_EINPUT, ":optimise needs at least one --free "
		                   "KEY=LO..HI");
	return 0;
}

/* ':fit KEY[,KEY...] --measured LOG [--max-iterations N]' into ST.  0 or
 * -1 with ERR. */
static int
parse_fit(tui_design *st, char **w, int n, zmp_err *err)
{
	char *save = NULL, *k;

	st->nfitkeys = 0;
	st->max_iter = 0;
	if ((n != 3 && n != 5) || strcmp(w[1], "--measured") != 0 ||
	    (n == 5 && strcmp(w[3], "--max-iterations") != 0))
		return zmp_err_set(err, ZMP_EINPUT, "usage: :fit KEY[,KEY...] --measured LOG.csv "
		                   "[--max-iterations N]");
	if (n == 5 && design_parse_iterations(w[4], &st->max_iter) != 0)
		return zmp_err_set(err, ZMP_EINPUT, ":fit: --max-iterations: expected a whole "
		                   "number from 1 to %d, got '%s'", DESIGN_MAX_ITER, w[4]);
	for (k = strtok_r(w[0], ",", &save); k; k = strtok_r(NULL, ",", &save)) {
		if (st->nfitkeys >= DESIGN_MAX_FREE)
			return zmp_err_set(err, ZMP_EINPUT, ":fit: at most %d keys", DESIGN_MAX_FREE);
		snprintf(st->fitkeys[st->nfitkeys++], sizeof st->fitkeys[0], "%s", k);
	}
	snprintf(st->log, sizeof st->log, "%s", w[2]);
	return 0;
}

/* Start KIND on the shown vehicle with ARGS. */
tui_react
designjob_start(tui *t, int kind, char *args)
{
	tui_design *st = state(t);
	char buf[1024], *w[MAX_WORDS];
	zmp_err e;
	int n;

	if (st == NULL)
		return tui_message(t, 1, "design analyses: %s", strerror(errno));
	snprintf(buf, sizeof buf, "%s", args);
	n = split_words(buf, w, MAX_WORDS);
	const zmp_config *c = tui_shown_config(t);
	designjob_cancel(t);
	int simulated = 0;
	if (kind == DJ_SENS) {
		for (int i = 0; i < n; i++) {
			if (strcmp(w[i], "--simulated") != 0)
				return tui_message(t, 1, ":sensitivity: '%s' is not --simulated", w[i]);
			simulated = 1;
		}
	} else if (kind == DJ_OPT ? parse_optimise(st, c, w, n, &e) : parse_fit(st, w, n, &e)) {
		return tui_message(t, 1, "%s", e.msg);
	}
	clear_results(st);
	st->cfg = config_dup(c);
	if (st->cfg == NULL)
		return tui_message(t, 1, "out of memory");
	st->kind = kind;
	st->which = t->ses.c[t->shown].cfg ? t->shown : SES_BASE;
	st->simulated = simulated;
	snprintf(st->words, sizeof st->words, "%s", args);
	atomic_store(&st->done, 0);
	atomic_store(&st->total, 0);
	st->nthreads = t->ses.nthreads;
	st->ended = 0;
	st->t0 = session_now();
	if (job_start(t->runner, &design_fns, st, t, NULL, &st->job) != 0) {
		st->ended = 1;
		return tui_message(t, 1, "cannot start a thread");
	}
	tui_set_view(t, VIEW_ANALYSIS);
	return tui_message(t, 0, "%s of the %s running (Esc: the plots; an edit cancels it)",
	                   kind == DJ_SENS ? "sensitivity" : kind == DJ_OPT ? "optimisation"
	                   : "fit",
	                   tui_vehicle_name(t, st->which));
}

/* A copy of the optimum (or the fit) in memory: a copy of the analysed
 * config, detached from that config's file so that ':w' never writes it
 * there (':w FILE' does), titled "optimum of FILE". NULL with E. */
static zmp_config *
optimum_copy(const tui_design *st, zmp_err *e)
{
	char name[600];
	const char *p = config_path(st->cfg), *b = strrchr(p, '/');
	zmp_config *c = config_dup(st->best);

	if (c == NULL) {
		zmp_err_set(e, ZMP_ESYSTEM, "out of memory");
		return NULL;
	}
	snprintf(name, sizeof name, "%s of %.500s", st->kind == DJ_FIT ? "fit" : "optimum",
	         b ? b + 1 : p);
	/* the free keys to 6 significant digits, the precision that means
	 * something (90554.8, not 90554.76905022634), in the unit they show */
	int n = st->kind == DJ_FIT ? st->fit->nkeys : st->opt->nfree;
	for (int i = 0; i < n; i++) {
		const char *key = st->kind == DJ_FIT ? st->fit->keys[i] : st->opt->free[i].key;
		char text[128], num[160], *end;
		if (config_get_text(c, key, text, sizeof text) != 0)
			continue;
		double v = strtod(text, &end);
		if (end == text || !isfinite(v))
			continue;
		snprintf(num, sizeof num, "%.6g%s", v, end);
		if (config_set(c, key, num, e) != 0) {
			config_free(c);
			return NULL;
		}
	}
	if (config_detach(c, name, e) != 0) {
		config_free(c);
		return NULL;
	}
	return c;
}

/* The optimum as the variant: from the variant file when one was written
 * (so :w saves there), else the config in memory. */
static tui_react
open_optimum(tui *t)
{
	tui_design *st = t->design;
	zmp_err e;

	if (st->best == NULL || st->opened)
		return TR_NONE;
	if (session_load_drops(&t->ses, SES_VAR))
		return tui_message(t, 0, "optimum found; the variant has unsaved edits: Enter "
		                   "in the design view opens the optimum as the variant");
	int rc;
	if (st->kind == DJ_OPT && st->write_variant[0]) {
		rc = session_load(&t->ses, SES_VAR, st->write_variant, &e);
	} else {
		zmp_config *c = optimum_copy(st, &e);
		rc = c ? session_load_config(&t->ses, SES_VAR, c, st->kind == DJ_FIT
		                             ? "variant: the fit" : "variant: the optimum", &e) : -1;
	}
	if (rc < 0)
		return tui_message(t, 1, "%s", e.msg);
	st->opened = 1;
	if (!t->lower_set)
		t->lower = LOWER_DELTA;
	return TR_REDRAW;
}

static unsigned
finished(void *ctx, void *arg)
{
	tui *t = ctx;
	tui_design *st = arg;
	zmp_err e;

	st->ended = 1;
	st->seconds = session_now() - st->t0;
	if (st->rc != 0)
		return tui_message(t, st->err.cls != ZMP_ECANCEL, "%s", st->err.msg);
	if (st->kind == DJ_SENS)
		return tui_message(t, 0, "sensitivity of the %s (%s): %d keys in %.2f s "
		                   "(j/k select, b/v the vehicle, Esc the plots)",
		                   tui_vehicle_name(t, st->which),
		                   st->simulated ? "simulated" : "analytic", st->sens->nrows,
		                   st->seconds);
	if (st->kind == DJ_FIT) {
		zmp_fit *f = st->fit;
		if (!f->converged)
			return tui_message(t, 1, "fit: did not converge in %d iteration%s (the last "
			                   "estimate shown; nothing opened)", f->iterations,
			                   f->iterations == 1 ? "" : "s");
		tui_react r = open_optimum(t);
		if (t->msg[0] && t->msg_err)
			return r;
		tui_message(t, 0, "fit of %d key%s in %d iteration%s, residual %.3g m/rad; the "
		            "fitted model is the variant (u undoes)", f->nkeys,
		            f->nkeys == 1 ? "" : "s", f->iterations, f->iterations == 1 ? "" : "s",
		            f->residual);
		return r | tui_after_edit(t);
	}
	zmp_optimisation *o = st->opt;
	if (!o->feasible)
		return tui_message(t, 1, "optimisation infeasible: least violation %.4g after %d "
		                   "evaluations (nothing opened)", o->violation, o->evaluations);
	if (st->write_variant[0]) {
		const char *keys[DESIGN_MAX_FREE];
		char how[1200];
		for (int i = 0; i < o->nfree; i++)
			keys[i] = o->free[i].key;
		snprintf(how, sizeof how, "Made by the zmptui designer: :optimise %s", st->words);
		if (design_write_variant(st->cfg, st->best, keys, o->nfree, how, st->write_variant,
		                         &e) != 0)
			return tui_message(t, 1, "%s", e.msg);
		snprintf(o->variant_file, sizeof o->variant_file, "%s", st->write_variant);
	}
	tui_react r = open_optimum(t);
	if (t->msg[0] && t->msg_err)
		return r;
	tui_message(t, 0, "%s = %.6g (from %.6g) in %d evaluations%s; the optimum is the "
	            "variant (u undoes)", o->objective, o->objective_value, o->objective_start,
	            o->evaluations, o->converged ? "" : ", not converged");
	return r | tui_after_edit(t);
}

tui_react
designjob_key(tui *t, int ch, int *known)
{
	tui_design *st = t->design;
	int nrows;

	*known = 0;
	if (st == NULL)
		return TR_NONE;
	nrows = st->ended && st->sens ? st->sens->nrows : 0;
	*known = 1;
	switch (ch) {
	case 'j': case KEY_DOWN:
		st->sel += st->sel + 1 < nrows;
		return TR_REDRAW;
	case 'k': case KEY_UP:
		st->sel -= st->sel > 0;
		return TR_REDRAW;
	case 'b': case 'v': {
		if (st->kind != DJ_SENS || st->job)
			break;
		int which = ch == 'b' ? SES_BASE : SES_VAR;
		if (t->ses.c[which].cfg == NULL)
			return tui_message(t, 1, "no variant loaded");
		t->shown = which;
		char words[32];
		snprintf(words, sizeof words, "%s", st->simulated ? "--simulated" : "");
		return designjob_start(t, DJ_SENS, words);
	}
	case '\n': case '\r': case KEY_ENTER:
		if (st->ended && st->best && !st->opened) {
			zmp_err e;
			zmp_config *c = optimum_copy(st, &e);
			if (c == NULL || session_load_config(&t->ses, SES_VAR, c, st->kind == DJ_FIT
			                                     ? "variant: the fit"
			                                     : "variant: the optimum", &e) < 0)
				return tui_message(t, 1, "%s", e.msg);
			st->opened = 1;
			return tui_after_edit(t);
		}
		return TR_NONE;
	}
	*known = 0;
	return TR_NONE;
}

int
designjob_results(const tui *t, zmp_design **out)
{
	const tui_design *st = t->design;
	zmp_design d = { NULL, NULL, NULL };

	*out = NULL;
	if (st == NULL || !st->ended || st->rc != 0)
		return 0;
	d.sens = st->sens;
	d.opt = st->opt;
	d.fit = st->fit;
	return design_copy(&d, out);
}
