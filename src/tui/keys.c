/* keys.c - the designer's keys in normal mode: the editor's selection,
 * in-place edits and +/- nudges, the frequency cursor, the view toggles,
 * undo/redo.  The other modes' keys are tui.c's (handle_key). */
#include "tui/tui_int.h"
#include "tui/cmdparse.h"

#include <curses.h>
#include <stdio.h>
#include <string.h>

static int
key_count(const tui *t)
{
	const zmp_config *c = tui_shown_config(t);
	return c ? config_nkeys(c) : 0;
}

static void
begin_edit(tui *t)
{
	const zmp_config *c = tui_shown_config(t);
	zmp_keyinfo ki;
	char val[512];
	if (c == NULL || config_key_at(c, t->sel, &ki) < 0)
		return;
	if (config_get_text(c, ki.key, val, sizeof val) < 0)
		val[0] = '\0';
	snprintf(t->edit_key, sizeof t->edit_key, "%s", ki.key);
	t->msg[0] = '\0';
	tui_message(t, 0, "%s: Enter sets, Esc cancels", ki.key);
	cmdline_begin(t, MODE_EDIT, val);
}

/* +/-: cmdparse_nudge() for numbers; a word key steps through its words. */
static void
nudge(tui *t, int dir)
{
	const zmp_config *c = tui_shown_config(t);
	zmp_keyinfo ki;
	char val[512], text[600];
	zmp_err e;
	if (c == NULL || config_key_at(c, t->sel, &ki) < 0 ||
	    config_get_text(c, ki.key, val, sizeof val) < 0)
		return;
	if (ki.is_text) {
		if (ki.choices != NULL) {
			int i = 0, n = 0;
			while (ki.choices[n])
				n++;
			while (i < n && strcmp(ki.choices[i], val) != 0)
				i++;
			i = n > 0 ? ((i < n ? i : 0) + dir + n) % n : 0;
			snprintf(text, sizeof text, "%s", n > 0 ? ki.choices[i] : val);
		} else {
			tui_message(t, 1, "%s: not a number (Enter edits it)", ki.key);
			return;
		}
	} else if (cmdparse_nudge(val, ki.is_integer, dir, text, sizeof text) < 0) {
		tui_message(t, 1, "%s: cannot nudge \"%s\"", ki.key, val);
		return;
	}
	if (session_set(&t->ses, t->shown, ki.key, text, &e) < 0) {
		tui_message(t, 1, "%s", e.msg);
		return;
	}
	char now[256] = "";
	config_get_text(tui_shown_config(t), ki.key, now, sizeof now);
	tui_message(t, 0, "%s = %s", ki.key, now);
	tui_after_edit(t);
}

static void
move_cursor(tui *t, int d)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	int n = b->have_res ? b->res.npoints : 0;
	t->fcur += d;
	if (t->fcur >= n)
		t->fcur = n - 1;
	if (t->fcur < 0)
		t->fcur = 0;
}

/* The editor panel's keys: selection, page, edit, nudge. */
static void
key_editor(tui *t, int ch)
{
	int page = LINES / 2 > 1 ? LINES / 2 : 1;

	switch (ch) {
	case KEY_UP: case 'k': t->sel--; break;
	case KEY_DOWN: case 'j': t->sel++; break;
	case KEY_PPAGE: t->sel -= page; break;
	case KEY_NPAGE: t->sel += page; break;
	case 'g': t->sel = 0; break;
	case 'G': t->sel = key_count(t) - 1; break;
	case '\r': case '\n': case KEY_ENTER:
		begin_edit(t);
		break;
	case '+': case '=':
		nudge(t, 1);
		break;
	case '-': case '_':
		nudge(t, -1);
		break;
	default:
		break;
	}
	if (t->sel >= key_count(t))
		t->sel = key_count(t) - 1;
	if (t->sel < 0)
		t->sel = 0;
}

/* u / Ctrl-R */
static void
key_undo(tui *t, int redo)
{
	char what[128];

	if ((redo ? session_redo(&t->ses, what, sizeof what)
	          : session_undo(&t->ses, what, sizeof what)) < 0)
		tui_message(t, 1, "nothing to %s", redo ? "redo" : "undo");
	else
		tui_message(t, 0, "%s: %s", redo ? "redone" : "undone", what);
	tui_after_edit(t);
}

void
keys_normal(tui *t, int ch)
{
	if (t->too_small && ch != 'q' && ch != 3)
		return;
	if (draw_msg_two_lines(t, COLS))
		t->msg[0] = '\0';   /* read: the status row is the sweep's again */
	switch (ch) {
	case 'q':
		tui_request_quit(t, 0);
		return;
	case ':':
		t->msg[0] = '\0';
		cmdline_begin(t, MODE_COMMAND, NULL);
		return;
	case '?':
		t->mode = MODE_HELP;
		t->help_top = 0;
		return;
	case '\t':
		t->panel = t->panel == PANEL_EDITOR ? PANEL_PLOT : PANEL_EDITOR;
		return;
	case 'v':
		if (t->ses.c[SES_VAR].cfg == NULL) {
			tui_message(t, 1, "no variant loaded (:variant FILE)");
			return;
		}
		t->shown = !t->shown;
		tui_message(t, 0, "showing the %s's parameters",
		            t->shown == SES_BASE ? "baseline" : "variant");
		return;
	case 'p':
		t->lower = !t->lower;
		t->lower_set = 1;
		return;
	case 't':
		t->trace_view = !t->trace_view;
		if (t->trace_view)
			tui_message(t, 0, "trace view: Left/Right change the frequency, "
			            "t returns to the Bode plots");
		else
			t->msg[0] = '\0';
		return;
	case 'u':
		key_undo(t, 0);
		return;
	case 18: /* Ctrl-R */
		key_undo(t, 1);
		return;
	case 3: /* Ctrl-C: raw mode, so it is a key, not SIGINT */
		if (session_cancel(&t->ses))
			tui_message(t, 0, "sweep cancelled: unfinished points show the analytic "
			            "preview (edit to restart)");
		else
			tui_message(t, 0, "nothing running (q quits)");
		return;
	case 12: /* Ctrl-L */
		clearok(curscr, TRUE);
		return;
	case KEY_LEFT: case 'h':
		move_cursor(t, -1);
		return;
	case KEY_RIGHT: case 'l':
		move_cursor(t, 1);
		return;
	case KEY_HOME: case '0':
		move_cursor(t, -100000);
		return;
	case KEY_END: case '$':
		move_cursor(t, 100000);
		return;
	default:
		break;
	}
	if (t->panel == PANEL_PLOT) {
		if (ch == KEY_UP || ch == KEY_DOWN || ch == 'j' || ch == 'k') {
			t->lower = !t->lower;
			t->lower_set = 1;
		}
		return;
	}
	key_editor(t, ch);
}
