/* cmdline.c - GNU Readline inside curses, through readline's callback
 * interface.
 *
 * Curses owns the terminal: readline gets no terminal setup of its own (no-op
 * prep/deprep), no signal handlers, no environment changes, and no output
 * stream worth the name (/dev/null).  Keys reach it one byte at a time from
 * the designer's getch loop through rl_getc_function; it shows nothing
 * itself - every key fed is followed by a redraw (cmdline_key returns
 * TR_REDRAW), and draw.c paints rl_line_buffer and rl_point into the command
 * line or the edit field.  A finished line goes to its handler (commands,
 * the in-place edit, '/' find), whose tui_react cmdline_key hands back to
 * tui.c: readline never changes the mode itself.
 */
#include "tui/tui_int.h"
#include "tui/cmdparse.h"
#include "core/analysis/design.h"
#include "core/model/params.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <wchar.h>

#include <sys/stat.h>

#include <readline/history.h>
#include <readline/readline.h>
#include <readline/tilde.h>

/* Readline's callbacks carry no context pointer, so the designer's state
 * reaches them through this one static; it is set for the duration of
 * tui_run() only. */
static tui *rl_tui;

static int pending_key = -1;   /* the byte rl_getc_function hands over next */
static tui_mode line_mode;     /* what the line being read is for */
static tui_react line_react;   /* what its handler wanted, for cmdline_key */
static char history_path[PATH_MAX];
static FILE *devnull;

static int
rl_getc_cb(FILE *f)
{
	(void)f;
	int c = pending_key;
	pending_key = -1;
	return c < 0 ? EOF : c;
}

static int
rl_avail_cb(void)
{
	return pending_key >= 0;
}

static void
rl_redisplay_cb(void)
{
	/* nothing: cmdline_key asks tui.c for a redraw after every key */
}

static void
rl_prep_cb(int meta)
{
	(void)meta;   /* curses has set the terminal up already */
}

static void
rl_deprep_cb(void)
{
}

/* Matches go to the message line instead of being printed below the
 * prompt, which would scribble over the curses screen. */
static void
rl_matches_cb(char **matches, int num, int max_len)
{
	(void)max_len;
	if (rl_tui == NULL)
		return;
	char m[sizeof rl_tui->msg];
	size_t n = 0, cap = sizeof m;
	m[0] = '\0';
	for (int i = 1; i <= num && n + 8 < cap; i++) {
		int k = snprintf(m + n, cap - n, "%s%s", i > 1 ? "  " : "", matches[i]);
		if (k < 0 || (size_t)k >= cap - n) {
			snprintf(m + cap - 5, 5, "...");
			break;
		}
		n += (size_t)k;
	}
	tui_message(rl_tui, 0, "%s", m);
}

/* The text of an in-place edit the engine refused, for the field that
 * opens again at once (cmdline_begin); "" otherwise. */
static char edit_retry[512];

static void
line_cb(char *line)
{
	tui *t = rl_tui;

	/* The line is done: readline's handler goes; tui.c leaves the mode
	 * (TR_NORMAL) before the handler's own reaction (help, a question). */
	rl_callback_handler_remove();
	line_react = TR_NORMAL | TR_REDRAW;
	if (line == NULL)   /* Ctrl-D on an empty line */
		return;
	if (line_mode == MODE_COMMAND) {
		if (*line)
			cmdline_history_add(line);
		line_react |= cmd_execute(t, line);
	} else if (line_mode == MODE_EDIT) {
		/* history gets the equivalent command, so an edit can be
		 * repeated or adapted from the ':' line */
		char hist[1200];
		snprintf(hist, sizeof hist, "set %s %s", t->edit_key, line);
		cmdline_history_add(hist);
		line_react |= cmd_set_value(t, t->edit_key, line);
		/* refused: the field opens again with what was typed, beside the
		 * message, so it can be corrected rather than typed anew */
		if (t->msg_err && strlen(line) < sizeof edit_retry) {
			snprintf(edit_retry, sizeof edit_retry, "%s", line);
			line_react |= TR_EDIT;
		}
	} else if (line_mode == MODE_FIND) {
		if (*line == '\0')
			line_react |= keys_find(t, t->find_last, 1) < 0 && t->find_last[0]
			              ? tui_message(t, 1, "/%s: no such key", t->find_last) : TR_NONE;
		else {
			snprintf(t->find_last, sizeof t->find_last, "%s", line);
			if (keys_find(t, line, 1) < 0)   /* from the next row */
				line_react |= tui_message(t, 1, "/%s: no such key (n repeats a find)", line);
			else
				line_react |= tui_message(t, 0, "/%s (n: next)", line);
		}
	}
	free(line);
}

/* ---- completion ------------------------------------------------------- */

static char **comp_list;
static int comp_n;

static void
comp_reset(void)
{
	for (int i = 0; i < comp_n; i++)
		free(comp_list[i]);
	free(comp_list);
	comp_list = NULL;
	comp_n = 0;
}

static void
comp_add(const char *s)
{
	char **p = realloc(comp_list, (size_t)(comp_n + 1) * sizeof *p);
	if (p == NULL)
		return;
	comp_list = p;
	if ((comp_list[comp_n] = strdup(s)) != NULL)
		comp_n++;
}

static char *
comp_gen(const char *text, int state)
{
	static int i;
	size_t len = strlen(text);
	if (state == 0)
		i = 0;
	while (i < comp_n) {
		const char *s = comp_list[i++];
		if (strncmp(s, text, len) == 0)
			return strdup(s);
	}
	return NULL;
}

/* Readline's file name completion, folders only (':export DIR'). */
static char *
dir_gen(const char *text, int state)
{
	char *m;
	while ((m = rl_filename_completion_function(text, state)) != NULL) {
		struct stat st;
		char *path = tilde_expand(m);
		int isdir = stat(path, &st) == 0 && S_ISDIR(st.st_mode);
		free(path);
		if (isdir)
			return m;
		free(m);
		state = 1;   /* go on with the same listing */
	}
	return NULL;
}

/* ':measured WORD': "off" when it matches, then readline's file names. */
static char *
measured_gen(const char *text, int state)
{
	static int off_done, files_state;
	if (state == 0) {
		off_done = 0;
		files_state = 0;
	}
	if (!off_done) {
		off_done = 1;
		if (strncmp("off", text, strlen(text)) == 0)
			return strdup("off");
	}
	char *m = rl_filename_completion_function(text, files_state);
	files_state = 1;
	return m;
}

static char **
complete_cb(const char *text, int start, int end)
{
	(void)end;
	rl_attempted_completion_over = 1;   /* no file names unless asked for */
	if (rl_tui == NULL || line_mode != MODE_COMMAND)
		return NULL;

	comp_reset();
	const zmp_config *c = tui_shown_config(rl_tui);
	comp_kind kind = cmdparse_complete(rl_line_buffer, start > 0 ? (size_t)start : 0);
	switch (kind) {
	case COMP_COMMAND:
		for (int i = 0; cmdparse_name(i); i++)
			comp_add(cmdparse_name(i));
		break;
	case COMP_FILE:
		rl_attempted_completion_over = 0;
		return rl_completion_matches(text, rl_filename_completion_function);
	case COMP_DIR:
		/* folders only, and no fall-back to readline's files when none
		 * match; treated as file names (a '/' appended, quoting) */
		rl_filename_completion_desired = 1;
		return rl_completion_matches(text, dir_gen);
	case COMP_KEY:
		for (int i = 0; c && i < config_nkeys(c); i++) {
			zmp_keyinfo ki;
			if (config_key_at(c, i, &ki) == 0)
				comp_add(ki.key);
		}
		break;
	case COMP_PAYLOAD_VERB:
		comp_add("add");
		comp_add("rm");
		break;
	case COMP_PAYLOAD_NAME:
		for (int i = 0; c && i < config_vehicle(c)->npayloads; i++)
			comp_add(config_vehicle(c)->payloads[i].name);
		break;
	case COMP_PAYLOAD_ASSIGN:
		for (int i = 0; cmdparse_payload_key(i); i++)
			comp_add(cmdparse_payload_key(i));
		rl_completion_append_character = '\0';
		break;
	case COMP_VIEW:
		for (int v = 0; v < VIEW_COUNT; v++)
			comp_add(tui_views[v].name);
		break;
	case COMP_VALUE: {
		/* the words the config takes for that key (its own table) */
		char key[256];
		zmp_keyinfo ki;
		cmdparse_word(rl_line_buffer, start > 0 ? (size_t)start : 0, 1, key, sizeof key);
		if (c && config_key_info(c, key, &ki) == 0 && ki.choices)
			for (int i = 0; ki.choices[i]; i++)
				comp_add(ki.choices[i]);
		break;
	}
	case COMP_MANOEUVRE:
		for (int i = 0; zmp_manoeuvre_words[i]; i++)
			comp_add(zmp_manoeuvre_words[i]);
		break;
	case COMP_MEASURED:
		/* 'off', then the log's file names */
		rl_filename_completion_desired = 1;
		return rl_completion_matches(text, measured_gen);
	case COMP_SENS_OPTION:
		comp_add("--simulated");
		break;
	case COMP_OBJECTIVE:
		for (int i = 0; i < DESIGN_NMETRICS; i++) {
			char w[96];
			snprintf(w, sizeof w, "min:%s", design_metric_name(i));
			comp_add(w);
			snprintf(w, sizeof w, "max:%s", design_metric_name(i));
			comp_add(w);
		}
		break;
	case COMP_OPT_OPTION:
		comp_add("--free");
		comp_add("--constraint");
		comp_add("--band");
		comp_add("--write-variant");
		break;
	case COMP_FREE_KEY:
	case COMP_FIT_KEY:
		for (int i = 0; c && i < config_nkeys(c); i++) {
			zmp_keyinfo ki;
			if (config_key_at(c, i, &ki) == 0 && !ki.is_text && !ki.is_list) {
				char w[300];
				snprintf(w, sizeof w, "%s%s", ki.key, kind == COMP_FREE_KEY ? "=" : "");
				comp_add(w);
			}
		}
		if (kind == COMP_FREE_KEY)
			rl_completion_append_character = '\0';
		break;
	case COMP_FIT_OPTION:
		comp_add("--measured");
		comp_add("--max-iterations");
		break;
	case COMP_NONE:
	case COMP_KINDS:
		break;
	}
	if (comp_n == 0)
		return NULL;
	return rl_completion_matches(text, comp_gen);
}

/* ---- history ---------------------------------------------------------- */

void
cmdline_history_add(const char *line)
{
	HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1)
	                                      : NULL;
	if (last && strcmp(last->line, line) == 0)
		return;   /* no runs of the same line */
	add_history(line);
	/* Appended at once, so a dropped SSH link keeps the history too. */
	if (history_path[0])
		append_history(1, history_path);
}

void
cmdline_init(tui *t)
{
	rl_tui = t;
	rl_readline_name = "zmptui";
	rl_catch_signals = 0;
	rl_catch_sigwinch = 0;
	rl_change_environment = 0;
	rl_prep_term_function = rl_prep_cb;
	rl_deprep_term_function = rl_deprep_cb;
	rl_getc_function = rl_getc_cb;
	rl_input_available_hook = rl_avail_cb;
	rl_redisplay_function = rl_redisplay_cb;
	rl_completion_display_matches_hook = rl_matches_cb;
	rl_attempted_completion_function = complete_cb;
	devnull = fopen("/dev/null", "w");
	rl_outstream = devnull ? devnull : stderr;
	rl_instream = stdin;
	rl_variable_bind("bell-style", "none");
	rl_variable_bind("enable-bracketed-paste", "off");
	rl_variable_bind("completion-query-items", "10000");
	rl_variable_bind("page-completions", "off");

	using_history();
	stifle_history(1000);
	char dir[PATH_MAX];
	history_path[0] = '\0';
	if (session_state_dir(dir, sizeof dir) == 0 &&
	    (size_t)snprintf(history_path, sizeof history_path, "%s/history", dir) <
	        sizeof history_path) {
		int fd = open(history_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
		if (fd >= 0)
			close(fd);
		read_history(history_path);
	} else
		history_path[0] = '\0';
}

void
cmdline_fini(tui *t)
{
	if (t->mode == MODE_EDIT || t->mode == MODE_COMMAND || t->mode == MODE_FIND)
		rl_callback_handler_remove();
	if (history_path[0])
		history_truncate_file(history_path, 1000);
	comp_reset();
	rl_outstream = stdout;
	if (devnull)
		fclose(devnull);
	devnull = NULL;
	rl_tui = NULL;
}

void
cmdline_begin(tui_mode mode, const char *prefill)
{
	line_mode = mode;
	if (mode == MODE_EDIT && edit_retry[0])
		prefill = edit_retry;   /* a refused edit's text (line_cb) */
	rl_callback_handler_install(mode == MODE_COMMAND ? ":" : mode == MODE_FIND ? "/" : "",
	                            line_cb);
	if (prefill && *prefill) {
		rl_insert_text(prefill);
		rl_point = rl_end;
	}
	edit_retry[0] = '\0';
}

void
cmdline_abort(void)
{
	/* Clear readline's half-done state (an isearch, a numeric argument)
	 * before dropping the line. */
	rl_callback_sigcleanup();
	rl_replace_line("", 0);
	rl_point = rl_end = 0;
	rl_callback_handler_remove();
}

static void
feed(int byte)
{
	pending_key = byte;
	rl_callback_read_char();
}

tui_react
cmdline_key(tui *t, int ch)
{
	(void)t;
	line_react = TR_NONE;
	/* Curses decodes the special keys (keypad mode); readline has no
	 * terminfo of ours, so map them onto its commands directly. */
	switch (ch) {
	case KEY_LEFT: rl_backward_char(1, 0); break;
	case KEY_RIGHT: rl_forward_char(1, 0); break;
	case KEY_HOME: rl_beg_of_line(1, 0); break;
	case KEY_END: rl_end_of_line(1, 0); break;
	case KEY_UP:
		if (line_mode == MODE_COMMAND)
			rl_get_previous_history(1, 0);
		break;
	case KEY_DOWN:
		if (line_mode == MODE_COMMAND)
			rl_get_next_history(1, 0);
		break;
	case KEY_DC: rl_delete(1, 0); break;
	case KEY_BACKSPACE: feed(127); break;
	case KEY_ENTER: feed('\r'); break;
	default:
		if (ch >= 0 && ch < 256)
			feed(ch);
		break;
	}
	return line_react | TR_REDRAW;
}

const char *
cmdline_prompt(void)
{
	return rl_display_prompt ? rl_display_prompt : "";
}

const char *
cmdline_buffer(void)
{
	return rl_line_buffer ? rl_line_buffer : "";
}

int
cmdline_point(void)
{
	return rl_line_buffer ? cmdparse_columns(rl_line_buffer, rl_point) : 0;
}
