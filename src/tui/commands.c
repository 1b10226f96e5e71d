/* commands.c - the designer's ':' commands.  One table; each entry names its
 * function, so help, completion and dispatch cannot drift apart. */
#include "tui/tui_int.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/tilde.h>

typedef void (*cmd_fn)(tui *t, char *args);

typedef struct cmd_entry {
	const char *name;
	cmd_fn fn;
} cmd_entry;

static char *
skip_ws(char *s)
{
	while (*s && isspace((unsigned char)*s))
		s++;
	return s;
}

static void
trim_end(char *s)
{
	size_t n = strlen(s);
	while (n > 0 && isspace((unsigned char)s[n - 1]))
		s[--n] = '\0';
}

/* Cut the first word off *S (returns it, NUL-terminated, or NULL). */
static char *
next_word(char **s)
{
	char *p = skip_ws(*s), *w = p;
	if (*p == '\0')
		return NULL;
	while (*p && !isspace((unsigned char)*p))
		p++;
	if (*p)
		*p++ = '\0';
	*s = p;
	return w;
}

static const char *
short_name(const char *path)
{
	const char *s = path ? strrchr(path, '/') : NULL;
	return s ? s + 1 : path ? path : "";
}

static void
cmd_set(tui *t, char *args)
{
	char *key = next_word(&args);
	char *val = skip_ws(args);
	zmp_err e;

	trim_end(val);
	if (key == NULL || *val == '\0') {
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
	char *verb = next_word(&args);
	char *name = next_word(&args);
	zmp_err e;

	if (verb && name && strcmp(verb, "add") == 0) {
		char *assign = skip_ws(args);
		trim_end(assign);
		if (session_payload_add(&t->ses, t->shown, name, assign, &e) < 0) {
			tui_message(t, 1, "%s", e.msg);
			return;
		}
		tui_message(t, 0, "payload %s added", name);
	} else if (verb && name && (strcmp(verb, "rm") == 0 || strcmp(verb, "remove") == 0)) {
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
load_file(tui *t, char *args, int which)
{
	char *arg = skip_ws(args);
	zmp_err e;

	trim_end(arg);
	if (*arg == '\0') {
		tui_message(t, 1, "usage: :%s FILE", which == SES_BASE ? "load" : "variant");
		return;
	}
	/* readline completes "~/..." names; expand them like a shell would */
	char *path = tilde_expand(arg);
	int rc = session_load(&t->ses, which, path, &e);
	if (rc < 0)
		tui_message(t, 1, "%s", e.msg);
	else if (t->ses.c[which].error[0])
		tui_message(t, 1, "%s: %s", short_name(path), t->ses.c[which].error);
	else
		tui_message(t, 0, "%s %s (u undoes)", which == SES_BASE ? "baseline" : "variant",
		            short_name(path));
	free(path);
	if (rc == 0) {
		if (which == SES_VAR && !t->lower_set)
			t->lower = LOWER_DELTA;
		tui_after_edit(t);
	}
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
	char *arg = skip_ws(args);

	trim_end(arg);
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
	char *arg = skip_ws(args);

	trim_end(arg);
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

static const cmd_entry cmd_table[] = {
	{ "set", cmd_set },
	{ "payload", cmd_payload },
	{ "load", cmd_load },
	{ "variant", cmd_variant },
	{ "swap", cmd_swap },
	{ "save", cmd_save },
	{ "w", cmd_save },
	{ "export", cmd_export },
	{ "export!", cmd_export_force },
	{ "help", cmd_help },
	{ "q", cmd_quit },
	{ "q!", cmd_quit_force },
	{ "quit", cmd_quit },
	{ "wq", cmd_save_quit },
};

#define NCMDS (sizeof cmd_table / sizeof cmd_table[0])

const char *
cmd_name(int i)
{
	return i >= 0 && (size_t)i < NCMDS ? cmd_table[i].name : NULL;
}

void
cmd_execute(tui *t, const char *line)
{
	char buf[4096];
	snprintf(buf, sizeof buf, "%s", line);
	char *p = skip_ws(buf);
	while (*p == ':')   /* ":set" typed after the ':' prompt */
		p++;
	char *name = next_word(&p);
	if (name == NULL)
		return;
	for (size_t i = 0; i < NCMDS; i++)
		if (strcmp(cmd_table[i].name, name) == 0) {
			cmd_table[i].fn(t, p);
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
