/* commands.c - the designer's ':' commands: what each does to the session,
 * and the one table that drives dispatch and the help screen (the words
 * are cut by cmdparse.c, which also names the commands for completion).
 *
 * Every command returns a tui_react (tui_int.h): what should happen next
 * (redraw, a question, the help, quit); tui.c does it.  A question carries
 * its continuation and data (tui_ask): ':w' stopping at a file changed on
 * disk, ':load' over unsaved edits.
 */
#include "tui/tui_int.h"
#include "tui/cmdparse.h"
#include "tui/measured_view.h"
#include "tui/designjob.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/tilde.h>

typedef tui_react (*cmd_fn)(tui *t, char *args);

static const char *
short_name(const char *path)
{
	const char *s = path ? strrchr(path, '/') : NULL;
	return s ? s + 1 : path ? path : "";
}

tui_react
cmd_edited(tui *t, const char *key)
{
	char now[256] = "";
	config_get_text(t->ses.c[t->shown].cfg, key, now, sizeof now);
	tui_message(t, 0, "%s: %s = %s", tui_vehicle_name(t, t->shown), key, now);
	return tui_after_edit(t);
}

tui_react
cmd_set_value(tui *t, const char *key, const char *text)
{
	char buf[1024];
	zmp_err e;
	snprintf(buf, sizeof buf, "%s", text);
	if (session_set(&t->ses, t->shown, key, cmdparse_unquote(buf), &e) < 0)
		return tui_message(t, 1, "%s", e.msg);
	return cmd_edited(t, key);
}

static tui_react
cmd_set(tui *t, char *args)
{
	char *key, *val;
	if (cmdparse_set(args, &key, &val) < 0)
		return tui_message(t, 1, "usage: :set KEY VALUE [UNIT]");
	return cmd_set_value(t, key, val);
}

static tui_react
cmd_payload(tui *t, char *args)
{
	char *name, *assign;
	zmp_err e;
	payload_verb verb = cmdparse_payload(args, &name, &assign);
	const char *who = tui_vehicle_name(t, t->shown);

	if (verb == PAYLOAD_ADD) {
		if (session_payload_add(&t->ses, t->shown, name, assign, &e) < 0)
			return tui_message(t, 1, "%s", e.msg);
		tui_message(t, 0, "%s: payload %s added", who, name);
	} else if (verb == PAYLOAD_RM) {
		if (session_payload_rm(&t->ses, t->shown, name, &e) < 0)
			return tui_message(t, 1, "%s", e.msg);
		tui_message(t, 0, "%s: payload %s removed", who, name);
	} else
		return tui_message(t, 1, "usage: :payload add NAME mass=... x=... height=...  |  "
		                   ":payload rm NAME");
	return tui_after_edit(t);
}

/* ---- load, reload, drop ------------------------------------------------ */

typedef struct load_req {
	int which;                 /* SES_BASE / SES_VAR */
	char path[PATH_MAX];       /* tilde-expanded; "" drops the variant */
	const char *verb;          /* for the messages */
} load_req;

static tui_react
load_now(tui *t, const load_req *lr)
{
	zmp_err e;
	const char *path = lr->path[0] ? lr->path : NULL;
	const char *who = tui_vehicle_name(t, lr->which);
	int rc = session_load(&t->ses, lr->which, path, &e);
	if (rc < 0)
		return tui_message(t, 1, "%s", e.msg);
	if (path && t->ses.c[lr->which].error[0])
		tui_message(t, 1, "%s: %s", short_name(path), t->ses.c[lr->which].error);
	else if (path == NULL)
		tui_message(t, 0, "variant dropped (u undoes)");
	else
		tui_message(t, 0, "%s %s%s (u undoes)", who, short_name(path),
		            strcmp(lr->verb, "reload") == 0 ? " reloaded from disk" : "");
	if (path && lr->which == SES_VAR && !t->lower_set)
		t->lower = LOWER_DELTA;
	return tui_after_edit(t);
}

static tui_react
load_answer(tui *t, int yes, void *data)
{
	const load_req *lr = data;
	if (yes)
		return load_now(t, lr);
	if (lr->path[0] == '\0')
		return tui_message(t, 0, "variant kept (your edits are kept)");
	return tui_message(t, 0, "%s not %s (your edits are kept)", short_name(lr->path),
	                   strcmp(lr->verb, "reload") == 0 ? "reloaded" : "loaded");
}

/* Replace (or drop) a config.  Over a config with unsaved edits it asks
 * first: the edits would be left only in the undo history, and ':q' would
 * then quit without a word. */
static tui_react
load_request(tui *t, int which, const char *path, const char *verb)
{
	load_req *lr = calloc(1, sizeof *lr);
	if (lr == NULL)
		return tui_message(t, 1, "out of memory");
	lr->which = which;
	lr->verb = verb;
	snprintf(lr->path, sizeof lr->path, "%s", path);
	if (!session_load_drops(&t->ses, which)) {
		tui_react r = load_now(t, lr);
		free(lr);
		return r;
	}
	/* Ask only when the load can succeed: a FILE that is not there or does
	 * not parse is refused now, and the edits were never in question. */
	if (path[0] != '\0') {
		zmp_err e;
		zmp_config *probe = config_load(path, &e);
		if (probe == NULL) {
			free(lr);
			return tui_message(t, 1, "%s (nothing loaded; your edits are kept)", e.msg);
		}
		config_free(probe);
	}
	char q[1024];
	const zmp_config *c = t->ses.c[which].cfg;
	if (path[0] == '\0')
		snprintf(q, sizeof q, "Unsaved edits in %.300s. Drop them and the variant? (y/n) ",
		         short_name(config_path(c)));
	else
		snprintf(q, sizeof q, "Unsaved edits in %.300s. Drop them and %s %.300s? (y/n) ",
		         short_name(config_path(c)), verb, short_name(path));
	return tui_ask(t, q, load_answer, lr, free, 0);
}

static tui_react
load_file(tui *t, char *args, int which)
{
	char *arg = cmdparse_arg(args);
	if (*arg == '\0')
		return tui_message(t, 1, "usage: :%s FILE", which == SES_BASE ? "load" : "variant");
	/* readline completes "~/..." names; expand them like a shell would */
	char *path = tilde_expand(arg);
	tui_react r = path ? load_request(t, which, path, "load")
	                   : tui_message(t, 1, "out of memory");
	free(path);
	return r;
}

static tui_react
cmd_load(tui *t, char *args)
{
	return load_file(t, args, SES_BASE);
}

static tui_react
cmd_variant(tui *t, char *args)
{
	return load_file(t, args, SES_VAR);
}

static tui_react
cmd_drop(tui *t, char *args)
{
	(void)args;
	if (t->ses.c[SES_VAR].cfg == NULL)
		return tui_message(t, 1, "no variant loaded (:variant FILE)");
	return load_request(t, SES_VAR, "", "drop");
}

/* ':reload': the shown config read again from its file (a colleague's
 * newer values); one undo step, like ':load' of the same file. */
static tui_react
cmd_reload(tui *t, char *args)
{
	(void)args;
	const zmp_config *c = t->ses.c[t->shown].cfg;
	if (c == NULL)
		return tui_message(t, 1, "nothing to reload");
	return load_request(t, t->shown, config_path(c), "reload");
}

static tui_react
cmd_swap(tui *t, char *args)
{
	zmp_err e;
	(void)args;
	if (session_swap(&t->ses, &e) < 0)
		return tui_message(t, 1, "%s", e.msg);
	tui_message(t, 0, "baseline and variant swapped");
	return tui_after_edit(t);
}

static tui_react
cmd_run(tui *t, char *args)
{
	(void)args;
	if (session_busy(&t->ses))
		return tui_message(t, 0, "the sweep is running (Ctrl-C cancels)");
	if (!session_run(&t->ses))
		return tui_message(t, 0, "nothing to run: every point is simulated");
	return tui_message(t, 0, "sweep restarted");
}

/* ---- saving ------------------------------------------------------------ */

/* A ':w' / ':wq' under way: every file with unsaved edits (else the shown
 * one), or the shown parameters to FILE.  A save over a file that changed
 * on disk since it was loaded stops to ask, with this as the question's
 * data; 'n' leaves that file and the edits as they are, and drops the rest
 * of the ':w' (and the quit of ':wq'). */
typedef struct save_req {
	int todo[2];               /* SES_BASE / SES_VAR still to write */
	int force[2];              /* the user said "overwrite" for it */
	int asking;                /* the file the question is about */
	int then_quit;             /* ':wq' */
	char path[PATH_MAX];       /* ':w FILE', else "" (own files) */
	char done[600];            /* names written so far, for the message */
} save_req;

static tui_react save_answer(tui *t, int yes, void *data);

/* Runs until done, a refusal, or a question (then SV goes with it). */
static tui_react
save_run(tui *t, save_req *sv, int *asked)
{
	const char *path = sv->path[0] ? sv->path : NULL;
	zmp_err e;

	*asked = 0;
	for (int i = 0; i < 2; i++) {
		if (!sv->todo[i])
			continue;
		zmp_config *c = t->ses.c[i].cfg;
		if (session_save(&t->ses, i, path, sv->force[i], &e) < 0) {
			if (e.cls == ZMP_ECHANGED) {
				char q[1024];
				snprintf(q, sizeof q, "%.600s changed on disk since it was loaded: "
				         "overwrite? (y/n) ", short_name(path ? path : config_path(c)));
				sv->asking = i;
				*asked = 1;
				return tui_ask(t, q, save_answer, sv, free, 0);
			}
			if (sv->done[0])
				return tui_message(t, 1, "%s (saved %s)", e.msg, sv->done);
			return tui_message(t, 1, "%s", e.msg);
		}
		sv->todo[i] = 0;
		size_t k = strlen(sv->done);
		snprintf(sv->done + k, sizeof sv->done - k, "%s%s", k ? ", " : "",
		         path ? path : short_name(config_path(c)));
	}
	tui_message(t, 0, "%s %s", path ? "wrote" : "saved", sv->done);
	return sv->then_quit ? tui_request_quit(t, 0) : TR_REDRAW;
}

static tui_react
save_answer(tui *t, int yes, void *data)
{
	save_req *sv = data;
	int asked;
	if (yes) {
		sv->force[sv->asking] = 1;
		/* SV is this question's data: asked again, it stays alive */
		return save_run(t, sv, &asked);
	}
	const zmp_config *c = t->ses.c[sv->asking].cfg;
	return tui_message(t, 0, "%s not saved (changed on disk; your edits are kept)%s%s",
	                   short_name(sv->path[0] ? sv->path : c ? config_path(c) : ""),
	                   sv->done[0] ? "; saved " : "", sv->done);
}

static tui_react
save_begin(tui *t, char *args, int then_quit)
{
	char *arg = cmdparse_arg(args);
	save_req *sv = calloc(1, sizeof *sv);
	int asked;

	if (sv == NULL)
		return tui_message(t, 1, "out of memory");
	sv->then_quit = then_quit;
	if (*arg) {
		char *path = tilde_expand(arg);
		snprintf(sv->path, sizeof sv->path, "%s", path ? path : arg);
		free(path);
		sv->todo[t->shown] = 1;
	} else {
		for (int i = 0; i < 2; i++) {
			const zmp_config *c = t->ses.c[i].cfg;
			if (c && (config_dirty(c) || (!session_dirty(&t->ses) && i == t->shown)))
				sv->todo[i] = 1;
		}
	}
	tui_react r = save_run(t, sv, &asked);
	if (!asked)
		free(sv);
	return r;
}

static tui_react
cmd_save(tui *t, char *args)
{
	return save_begin(t, args, 0);
}

static tui_react
cmd_save_quit(tui *t, char *args)
{
	return save_begin(t, args, 1);
}

/* ':export DIR' / ':export! DIR': a design-review folder of what the screen
 * shows, the trace at the cursor's frequency (the trace view's).  The work
 * runs on a thread (jobs.c); a refusal (DIR not empty without '!', a file,
 * no parent) comes at once with export's own message. */
static tui_react
export_to(tui *t, char *args, int force)
{
	char *arg = cmdparse_arg(args);

	if (*arg == '\0')
		return tui_message(t, 1, "usage: :export DIR  (:export! DIR replaces a folder "
		                   "that is not empty)");
	char *dir = tilde_expand(arg);
	tui_react r = jobs_export(t, dir ? dir : arg, force);
	free(dir);
	return r;
}

static tui_react
cmd_export(tui *t, char *args)
{
	return export_to(t, args, 0);
}

static tui_react
cmd_export_force(tui *t, char *args)
{
	return export_to(t, args, 1);
}

static tui_react
cmd_help(tui *t, char *args)
{
	(void)t;
	(void)args;
	return TR_HELP;
}

static tui_react
cmd_quit(tui *t, char *args)
{
	(void)args;
	return tui_request_quit(t, 0);
}

static tui_react
cmd_quit_force(tui *t, char *args)
{
	(void)args;
	return tui_request_quit(t, 1);
}

/* ':study FILE' loads and runs a study; ':study' shows the loaded one
 * again.  Either way a running study is the one shown (a new one cancels
 * it: studyjob_start). */
static tui_react
cmd_study(tui *t, char *args)
{
	char *arg = cmdparse_arg(args);
	if (*arg == '\0') {
		if (t->study == NULL)
			return tui_message(t, 1, "usage: :study FILE (no study loaded)");
		return tui_set_view(t, VIEW_STUDY);
	}
	char *path = tilde_expand(arg);
	tui_react r = path ? studyjob_start(t, path) : tui_message(t, 1, "out of memory");
	free(path);
	return r;
}

/* ':view NAME' shows the view of that row of the view table (tui_int.h);
 * ':view' alone lists them. */
static tui_react
cmd_view(tui *t, char *args)
{
	char *arg = cmdparse_arg(args), list[512] = "";
	size_t n = 0;
	int v = *arg ? view_lookup(arg) : -1;
	if (v >= 0)
		return tui_set_view(t, (tui_view_id)v);
	for (int i = 0; i < VIEW_COUNT && n < sizeof list; i++)
		n += (size_t)snprintf(list + n, sizeof list - n, "%s%s%s", i ? ", " : "",
		                      tui_views[i].name, !*arg && i == (int)t->view ? " (shown)" : "");
	if (*arg == '\0')
		return tui_message(t, 0, "views: %s", list);
	return tui_message(t, 1, ":view: '%s' is not one of %s", arg, list);
}

static tui_react
cmd_manoeuvre(tui *t, char *args)
{
	return manjob_start(t, cmdparse_arg(args));
}

static tui_react
cmd_fmvss126(tui *t, char *args)
{
	(void)args;
	return manjob_fmvss126(t);
}

/* The design analyses (designjob.c): the batch options' words. */
static tui_react
cmd_sensitivity(tui *t, char *args)
{
	return designjob_start(t, DJ_SENS, args);
}

static tui_react
cmd_optimise(tui *t, char *args)
{
	return designjob_start(t, DJ_OPT, args);
}

static tui_react
cmd_fit(tui *t, char *args)
{
	return designjob_start(t, DJ_FIT, args);
}

/* ':tyre': the tyre view (draw_tyre.c) on or off; it is drawn from the
 * configs, so there is nothing to start. */
static tui_react
cmd_tyre(tui *t, char *args)
{
	(void)args;
	return tui_set_view(t, t->view == VIEW_TYRE ? VIEW_BODE : VIEW_TYRE);
}

/* Indexed by cmd_id (cmdparse.h, which names them): what runs and what the
 * help says, so help cannot drift from dispatch.  USAGE is shown as
 * ":NAME USAGE"; an alias (same function) with HELP NULL is listed on its
 * command's line. */
static const struct cmd_entry {
	cmd_fn fn;
	const char *usage;
	const char *help;
} cmd_table[CMD_COUNT] = {
	[CMD_SET] = { cmd_set, "KEY VALUE [UNIT]", "set a value of the parameters shown: "
	              ":set cg_height 0.8 m, :set speed 50 mph, "
	              ":set payload.rack.mass 800 kg, :set name \"Truck #2\"; "
	              "by a share of the value: :set mass +10%" },
	[CMD_PAYLOAD] = { cmd_payload, "add NAME mass=.. x=.. height=.. | rm NAME",
	                  "add a payload (inertias optional: roll_inertia= ...) or remove one" },
	[CMD_LOAD] = { cmd_load, "FILE", "open FILE as the baseline" },
	[CMD_VARIANT] = { cmd_variant, "FILE", "compare FILE against the baseline" },
	[CMD_DROP] = { cmd_drop, "", "drop the variant (u brings it back)" },
	[CMD_SWAP] = { cmd_swap, "", "exchange baseline and variant" },
	[CMD_RELOAD] = { cmd_reload, "", "read the shown file again from disk "
	                 "(asks over unsaved edits; u undoes)" },
	[CMD_RUN] = { cmd_run, "", "sweep again what Ctrl-C cancelled" },
	[CMD_SAVE] = { cmd_save, "[FILE]", "save the files with unsaved edits, or write the "
	               "shown parameters to FILE; over a file changed on disk since it "
	               "was loaded it asks first" },
	[CMD_W] = { cmd_save, "[FILE]", NULL },
	[CMD_EXPORT] = { cmd_export, "DIR", "write a design-review folder (gnuplot scripts, "
	                 "data, PNG/SVG/PDF, summaries; the trace at the cursor's "
	                 "frequency); a second export waits for the first" },
	[CMD_EXPORT_FORCE] = { cmd_export_force, "DIR", "the same, replacing a DIR that is "
	                       "not empty" },
	[CMD_HELP] = { cmd_help, "", "this help" },
	[CMD_Q] = { cmd_quit, "", "quit (asks when there are unsaved edits)" },
	[CMD_Q_FORCE] = { cmd_quit_force, "", "quit without saving, without asking" },
	[CMD_QUIT] = { cmd_quit, "", NULL },
	[CMD_WQ] = { cmd_save_quit, "[FILE]", "save, then quit" },
	[CMD_STUDY] = { cmd_study, "[FILE]", "run the study FILE's cases in the background "
	                "and list them (j/k select, Enter opens a case as the variant, "
	                "Esc the plots); without FILE, show the loaded study again; an "
	                "edit or the next :study cancels a running one" },
	[CMD_MEASURED] = { measured_cmd, "FILE | off", "a measured log's estimate on the plots" },
	[CMD_MANOEUVRE] = { cmd_manoeuvre, "NAME", "the manoeuvre view (fishhook, ...)" },
	[CMD_VIEW] = { cmd_view, "[NAME]", "show the view NAME (Esc: the Bode plots); "
	               "alone, list the views" },
	[CMD_FMVSS126] = { cmd_fmvss126, "", "FMVSS 126's sine-with-dwell series: yaw rates, "
	                   "ratios, displacement, pass/fail (no ESC in the model)" },
	[CMD_SENSITIVITY] = { cmd_sensitivity, "[--simulated]", "tornado of the shown "
	                      "vehicle: metrics' change for +1 % of each key" },
	[CMD_OPTIMISE] = { cmd_optimise, "min:M --free K=LO..HI ...", "as --optimise; "
	                   "the optimum opens as the variant" },
	[CMD_FIT] = { cmd_fit, "KEYS --measured LOG [--max-iterations N]",
	               "as --fit; the fit opens as the variant" },
	[CMD_TYRE] = { cmd_tyre, "", "the tyre view: each axle's tyre force over slip at its "
	               "static load, cornering stiffness and peak friction (again: back)" },
};

tui_react
cmd_execute(tui *t, const char *line)
{
	char buf[4096], *name, *args;
	snprintf(buf, sizeof buf, "%s", line);
	cmdparse_split(buf, &name, &args);
	if (name == NULL)
		return TR_NONE;
	int id = cmdparse_lookup(name);
	if (id >= 0)
		return cmd_table[id].fn(t, args);
	return tui_message(t, 1, "%s: unknown command (:help lists them)", name);
}

/* ---- the help screen --------------------------------------------------- */

/* The keys (keys.c and tui.c handle them; the order of doc/designer.md §2). */
static const char *const help_keys[][2] = {
	{ "Up/Down, j/k", "select a parameter" },
	{ "PgUp/PgDn, g/G", "page; first/last parameter" },
	{ "/ TEXT, n", "find the next parameter holding TEXT, whole words first; n finds "
	  "the next" },
	{ "Enter", "edit the value in place (Esc or Ctrl-C cancels; a refused value stays "
	  "in the field)" },
	{ "+ / -", "nudge the value (about 1 %; integers by 1; words step)" },
	{ "Left/Right, h/l", "move the frequency cursor (Home/End, 0/$: first/last)" },
	{ "Tab", "focus: the editor (keys select) or the plots (Up/Down switch the "
	  "second plot); the focused panel's title is bold" },
	{ "v", "show (and edit) the baseline's or the variant's parameters" },
	{ "p", "second plot: phase or delta gain (when two fit)" },
	{ "t", "trace view: time histories at the cursor's frequency (steer, y_zmp "
	  "against +-T/2, roll, a_y); t again: Bode; ] and [ show the other plots "
	  "when not all four fit (80x24)" },
	{ "c", "y_cop over y_zmp in the Bode plots (the baseline's as bullets, the "
	  "variant's as crosses; c and C in ASCII) and in the readout; c again hides it" },
	{ "a", "views in turn: amplitude family, critical steer, Bode" },
	{ "u / Ctrl-R", "undo / redo" },
	{ "Ctrl-C", "cancel the running sweep (does not quit; :run restarts it)" },
	{ "Ctrl-Z", "suspend (fg returns)" },
	{ "Ctrl-L", "redraw" },
	{ "?", "this help" },
	{ "q", "quit (asks when there are unsaved edits)" },
};

static const char *const help_notes[] = {
	"In the editor: * marks a value edited in this session (unsaved until :w);",
	"a dim value is inherited from the included file, not set in this one.",
	"Edits go to the parameters shown (v).  A variant that includes the",
	"baseline's file follows the baseline's values it does not set itself.",
	"The analytic preview is drawn at once; simulated points replace it.",
	"Metrics: a delta that worsens rollover is bold and marked '!'.",
};

typedef struct help_out {
	char **lines;
	int n, cap, w;
} help_out;

static void
help_add(help_out *h, const char *s)
{
	if (h->n == h->cap) {
		int cap = h->cap ? 2 * h->cap : 64;
		char **p = realloc(h->lines, (size_t)cap * sizeof *p);
		if (p == NULL)
			return;
		h->lines = p;
		h->cap = cap;
	}
	char *d = strdup(s);
	if (d)
		h->lines[h->n++] = d;
}

/* LEFT in a column of LW, TEXT wrapped at word boundaries into the rest of
 * the width; continuation lines indented to the text's column. */
static void
help_item(help_out *h, const char *left, int lw, const char *text)
{
	int room = h->w - lw - 3;
	char line[512];
	if (room < 20) {   /* too narrow for two columns: one under the other */
		snprintf(line, sizeof line, "  %s", left);
		help_add(h, line);
		lw = 2;
		room = h->w - 5;
	}
	const char *p = text;
	int first = 1;
	do {
		size_t n = strlen(p);
		if ((int)n > room) {
			n = (size_t)room;
			while (n > 0 && p[n] != ' ')
				n--;
			if (n == 0)
				n = (size_t)room;
		}
		snprintf(line, sizeof line, "  %-*s %.*s", lw, first && lw > 2 ? left : "",
		         (int)n, p);
		help_add(h, line);
		p += n;
		while (*p == ' ')
			p++;
		first = 0;
	} while (*p);
}

char **
help_build(int w, int ascii, int *n)
{
	help_out h = { NULL, 0, 0, w };
	char left[128];

	help_add(&h, "zmptui - keys");
	for (size_t i = 0; i < sizeof help_keys / sizeof help_keys[0]; i++)
		help_item(&h, help_keys[i][0], 16, help_keys[i][1]);
	help_add(&h, "");
	help_add(&h, "commands  (':' opens the command line; Tab completes, Up/Down history)");
	for (int i = 0; i < CMD_COUNT; i++) {
		if (cmd_table[i].help == NULL)
			continue;
		/* the aliases: later entries with the same function and no help */
		int k = snprintf(left, sizeof left, ":%s", cmdparse_name(i));
		for (int j = 0; j < CMD_COUNT; j++)
			if (j != i && cmd_table[j].fn == cmd_table[i].fn && cmd_table[j].help == NULL &&
			    k > 0 && (size_t)k < sizeof left)
				k += snprintf(left + k, sizeof left - (size_t)k, ", :%s", cmdparse_name(j));
		if (cmd_table[i].usage[0] && k > 0 && (size_t)k < sizeof left)
			snprintf(left + k, sizeof left - (size_t)k, " %s", cmd_table[i].usage);
		const char *text = cmd_table[i].help;
		char views[512];
		if (i == CMD_VIEW) {
			/* the views by name, from their table (tui_int.h) */
			size_t nv = (size_t)snprintf(views, sizeof views, "show a view:");
			for (int v = 0; v < VIEW_COUNT && nv < sizeof views; v++) {
				char key[8] = "";
				if (tui_views[v].hotkey)
					snprintf(key, sizeof key, " (%c)", tui_views[v].hotkey);
				nv += (size_t)snprintf(views + nv, sizeof views - nv, "%s %s%s",
				                       v ? "," : "", tui_views[v].name, key);
			}
			if (nv < sizeof views)
				snprintf(views + nv, sizeof views - nv, "; Esc: Bode; alone, list them");
			text = views;
		}
		if ((int)strlen(left) > 16) {
			/* a long synopsis on a line of its own, its text below */
			char line[160];
			snprintf(line, sizeof line, "  %s", left);
			help_add(&h, line);
			help_item(&h, "", 16, text);
		} else
			help_item(&h, left, 16, text);
	}
	help_add(&h, "");
	for (size_t i = 0; i < sizeof help_notes / sizeof help_notes[0]; i++)
		help_item(&h, "", 0, help_notes[i]);
	/* the glyphs as this screen draws them (draw_plots.c, draw_editor.c) */
	help_item(&h, "", 0, ascii ? "Gain plot: v above a peak, ^ below a notch (refined "
	          "between grid points)." : "Gain plot: \xe2\x96\xbc above a peak, \xe2\x96\xb2 "
	          "below a notch (refined between grid points).");
	help_item(&h, "", 0, ascii ? "Editor header: ^ / ... rows above / below; (v): v "
	          "switches." : "Editor header: \xe2\x86\x91 / \xe2\x86\x93 rows above / "
	          "below; (v): v switches.");
	*n = h.n;
	return h.lines;
}

void
help_free(char **lines, int n)
{
	for (int i = 0; i < n; i++)
		free(lines[i]);
	free(lines);
}
