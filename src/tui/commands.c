/* commands.c - the designer's ':' commands: what each does to the session
 * and the screen.  The words are cut by cmdparse.c (no terminal code); the
 * table here maps its cmd_id onto the functions. */
#include "tui/tui_int.h"
#include "tui/cmdparse.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/tilde.h>

typedef void (*cmd_fn)(tui *t, char *args);

static const char *
short_name(const char *path)
{
	const char *s = path ? strrchr(path, '/') : NULL;
	return s ? s + 1 : path ? path : "";
}

static void
cmd_set(tui *t, char *args)
{
	char *key, *val;
	zmp_err e;

	if (cmdparse_set(args, &key, &val) < 0) {
		tui_message(t, 1, "usage: :set KEY VALUE [UNIT]");
		return;
	}
	if (session_set(&t->ses, t->shown, key, val, &e) < 0) {
		tui_message(t, 1, "%s", e.msg);
		return;
	}
	char now[256] = "";
	config_get_text(t->ses.c[t->shown].cfg, key, now, sizeof now);
	tui_message(t, 0, "%s = %s", key, now);
	tui_after_edit(t);
}

static void
cmd_payload(tui *t, char *args)
{
	char *name, *assign;
	zmp_err e;
	payload_verb verb = cmdparse_payload(args, &name, &assign);

	if (verb == PAYLOAD_ADD) {
		if (session_payload_add(&t->ses, t->shown, name, assign, &e) < 0) {
			tui_message(t, 1, "%s", e.msg);
			return;
		}
		tui_message(t, 0, "payload %s added", name);
	} else if (verb == PAYLOAD_RM) {
		if (session_payload_rm(&t->ses, t->shown, name, &e) < 0) {
			tui_message(t, 1, "%s", e.msg);
			return;
		}
		tui_message(t, 0, "payload %s removed", name);
	} else {
		tui_message(t, 1, "usage: :payload add NAME mass=... x=... height=...  |  "
		            ":payload rm NAME");
		return;
	}
	tui_after_edit(t);
}

static void
load_now(tui *t, int which, const char *path)
{
	zmp_err e;
	int rc = session_load(&t->ses, which, path, &e);
	if (rc < 0)
		tui_message(t, 1, "%s", e.msg);
	else if (t->ses.c[which].error[0])
		tui_message(t, 1, "%s: %s", short_name(path), t->ses.c[which].error);
	else
		tui_message(t, 0, "%s %s (u undoes)", which == SES_BASE ? "baseline" : "variant",
		            short_name(path));
	if (rc == 0) {
		if (which == SES_VAR && !t->lower_set)
			t->lower = LOWER_DELTA;
		tui_after_edit(t);
	}
}

/* ':load FILE' / ':variant FILE'.  Over a config with unsaved edits it asks
 * first (CONFIRM_LOAD; cmd_load_answer() carries on): the edits would be
 * left only in the undo history, and ':q' would then quit without a word. */
static void
load_file(tui *t, char *args, int which)
{
	char *arg = cmdparse_arg(args);

	if (*arg == '\0') {
		tui_message(t, 1, "usage: :%s FILE", which == SES_BASE ? "load" : "variant");
		return;
	}
	/* readline completes "~/..." names; expand them like a shell would */
	char *path = tilde_expand(arg);
	if (session_load_drops(&t->ses, which)) {
		char q[1024];
		const zmp_config *c = t->ses.c[which].cfg;
		t->load_which = which;
		snprintf(t->load_path, sizeof t->load_path, "%s", path);
		snprintf(q, sizeof q, "Unsaved edits in %.300s. Drop them and load %.300s? (y/n) ",
		         short_name(config_path(c)), short_name(path));
		tui_ask(t, CONFIRM_LOAD, q);
	} else
		load_now(t, which, path);
	free(path);
}

void
cmd_load_answer(tui *t, int yes)
{
	t->mode = MODE_NORMAL;
	if (yes)
		load_now(t, t->load_which, t->load_path);
	else
		tui_message(t, 0, "%s not loaded (your edits are kept)",
		            short_name(t->load_path));
	t->load_path[0] = '\0';
}

static void
cmd_load(tui *t, char *args)
{
	load_file(t, args, SES_BASE);
}

static void
cmd_variant(tui *t, char *args)
{
	load_file(t, args, SES_VAR);
}

static void
cmd_swap(tui *t, char *args)
{
	zmp_err e;
	(void)args;
	if (session_swap(&t->ses, &e) < 0) {
		tui_message(t, 1, "%s", e.msg);
		return;
	}
	tui_message(t, 0, "baseline and variant swapped");
	tui_after_edit(t);
}

/* Saving: every file with unsaved edits (else the shown one), or the shown
 * parameters to FILE.  A save over a file that changed on disk since it was
 * loaded stops to ask (CONFIRM_OVERWRITE); cmd_save_answer() carries on.
 * 'n' leaves that file and the edits as they are, and drops the rest of
 * the ':w' (and the quit of ':wq'). */
static void
save_run(tui *t)
{
	tui_saving *sv = &t->saving;
	const char *path = sv->path[0] ? sv->path : NULL;
	zmp_err e;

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
				tui_ask(t, CONFIRM_OVERWRITE, q);
				return;
			}
			if (sv->done[0])
				tui_message(t, 1, "%s (saved %s)", e.msg, sv->done);
			else
				tui_message(t, 1, "%s", e.msg);
			memset(sv, 0, sizeof *sv);
			return;
		}
		sv->todo[i] = 0;
		size_t k = strlen(sv->done);
		snprintf(sv->done + k, sizeof sv->done - k, "%s%s", k ? ", " : "",
		         path ? path : short_name(config_path(c)));
	}
	tui_message(t, 0, "%s %s", path ? "wrote" : "saved", sv->done);
	int quit = sv->then_quit;
	memset(sv, 0, sizeof *sv);
	if (quit)
		tui_request_quit(t, 0);
}

static void
save_begin(tui *t, char *args, int then_quit)
{
	tui_saving *sv = &t->saving;
	char *arg = cmdparse_arg(args);

	memset(sv, 0, sizeof *sv);
	sv->then_quit = then_quit;
	if (*arg) {
		char *path = tilde_expand(arg);
		snprintf(sv->path, sizeof sv->path, "%s", path);
		free(path);
		sv->todo[t->shown] = 1;
	} else {
		for (int i = 0; i < 2; i++) {
			const zmp_config *c = t->ses.c[i].cfg;
			if (c && (config_dirty(c) || (!session_dirty(&t->ses) && i == t->shown)))
				sv->todo[i] = 1;
		}
	}
	save_run(t);
}

void
cmd_save_answer(tui *t, int yes)
{
	tui_saving *sv = &t->saving;
	const zmp_config *c = t->ses.c[sv->asking].cfg;

	t->mode = MODE_NORMAL;
	if (yes) {
		sv->force[sv->asking] = 1;
		save_run(t);
		return;
	}
	tui_message(t, 0, "%s not saved (changed on disk; your edits are kept)%s%s",
	            short_name(sv->path[0] ? sv->path : c ? config_path(c) : ""),
	            sv->done[0] ? "; saved " : "", sv->done);
	memset(sv, 0, sizeof *sv);
}

static void
cmd_save(tui *t, char *args)
{
	save_begin(t, args, 0);
}

static void
cmd_save_quit(tui *t, char *args)
{
	save_begin(t, args, 1);
}

/* ':export DIR' / ':export! DIR': a design-review folder of what the screen
 * shows, the trace at the cursor's frequency (the trace view's).  The work
 * runs on a thread (jobs.c); a refusal (DIR not empty without '!', a file,
 * no parent) comes at once with export's own message. */
static void
export_to(tui *t, char *args, int force)
{
	char *arg = cmdparse_arg(args);

	if (*arg == '\0') {
		tui_message(t, 1, "usage: :export DIR  (:export! DIR replaces a folder that is not empty)");
		return;
	}
	char *dir = tilde_expand(arg);
	jobs_export(t, dir, force);
	free(dir);
}

static void
cmd_export(tui *t, char *args)
{
	export_to(t, args, 0);
}

static void
cmd_export_force(tui *t, char *args)
{
	export_to(t, args, 1);
}

static void
cmd_help(tui *t, char *args)
{
	(void)args;
	t->mode = MODE_HELP;
	t->help_top = 0;
}

static void
cmd_quit(tui *t, char *args)
{
	(void)args;
	tui_request_quit(t, 0);
}

static void
cmd_quit_force(tui *t, char *args)
{
	(void)args;
	tui_request_quit(t, 1);
}

/* indexed by cmd_id (cmdparse.h), which names them */
static const cmd_fn cmd_table[CMD_COUNT] = {
	[CMD_SET] = cmd_set,
	[CMD_PAYLOAD] = cmd_payload,
	[CMD_LOAD] = cmd_load,
	[CMD_VARIANT] = cmd_variant,
	[CMD_SWAP] = cmd_swap,
	[CMD_SAVE] = cmd_save,
	[CMD_W] = cmd_save,
	[CMD_EXPORT] = cmd_export,
	[CMD_EXPORT_FORCE] = cmd_export_force,
	[CMD_HELP] = cmd_help,
	[CMD_Q] = cmd_quit,
	[CMD_Q_FORCE] = cmd_quit_force,
	[CMD_QUIT] = cmd_quit,
	[CMD_WQ] = cmd_save_quit,
};

void
cmd_execute(tui *t, const char *line)
{
	char buf[4096], *name, *args;
	snprintf(buf, sizeof buf, "%s", line);
	cmdparse_split(buf, &name, &args);
	if (name == NULL)
		return;
	int id = cmdparse_lookup(name);
	if (id >= 0) {
		cmd_table[id](t, args);
		return;
	}
	tui_message(t, 1, "%s: unknown command (:help lists them)", name);
}

static const char *const help_text[] = {
	"zmptui - keys",
	"  Up/Down, j/k     select a parameter   PgUp/PgDn, g/G  page, first/last",
	"  Enter            edit the value in place (Esc or Ctrl-C cancels)",
	"  + / -            nudge the value (about 1 %; integers by 1)",
	"  Left/Right, h/l  move the frequency cursor  (Home/End: first/last)",
	"  Tab              switch between the editor and the plots",
	"  v                show the baseline's or the variant's parameters",
	"  p                second plot: phase or delta gain (when two fit)",
	"  t                trace view: time histories at the cursor's frequency",
	"                   (steer, y_zmp against +-T/2, roll, a_y); t again: Bode",
	"  u / Ctrl-R       undo / redo",
	"  Ctrl-C           cancel the running sweep (does not quit)",
	"  Ctrl-L           redraw      ?  this help      q  quit",
	"",
	"commands  (':' opens the command line; Tab completes, Up/Down history)",
	"  :set KEY VALUE [UNIT]  e.g. :set cg_height 0.8 m, :set speed 50 mph",
	"                         payload keys: :set payload.rack.mass 800 kg",
	"                         by a share of the value: :set mass +10%",
	"  :payload add NAME mass=784kg x=-1.524m height=1.6m [roll_inertia=..]",
	"  :payload rm NAME",
	"  :load FILE       open FILE as the baseline",
	"  :variant FILE    compare FILE against the baseline",
	"  :swap            exchange baseline and variant",
	"  :save [FILE]     (:w) save the files with unsaved edits,",
	"                   or write the shown parameters to FILE; a file changed",
	"                   on disk since it was loaded: asks before overwriting",
	"  :export DIR      write a design-review folder (gnuplot scripts, data,",
	"                   PNG/SVG/PDF, summaries; trace at the cursor's frequency)",
	"  :export! DIR     the same, replacing a DIR that is not empty",
	"  :q               quit (asks when there are unsaved edits);  :q!  anyway",
	"  :help            this help",
	"",
	"Edits go to the parameters shown (v).  A variant that includes the",
	"baseline's file follows the baseline's values it does not set itself.",
	"The analytic preview is drawn at once; simulated points replace it.",
};

const char *const *
help_lines(int *n)
{
	*n = (int)(sizeof help_text / sizeof help_text[0]);
	return help_text;
}
