/* keys.c - the designer's keys in normal mode: the editor's selection,
 * in-place edits and +/- nudges, '/' find, the frequency cursor, the view
 * toggles, undo/redo.  Each returns what should happen (tui_react); the
 * other modes' keys are tui.c's (handle_key). */
#include "tui/tui_int.h"
#include "tui/cmdparse.h"

#include <curses.h>
#include <ctype.h>
#include <stdio.h>
#include <string.h>

static int
key_count(const tui *t)
{
	const zmp_config *c = tui_shown_config(t);
	return c ? config_nkeys(c) : 0;
}

static tui_react
begin_edit(tui *t)
{
	const zmp_config *c = tui_shown_config(t);
	zmp_keyinfo ki;
	if (c == NULL || config_key_at(c, t->sel, &ki) < 0)
		return TR_NONE;
	snprintf(t->edit_key, sizeof t->edit_key, "%s", ki.key);
	tui_message(t, 0, "%s's %s: Enter sets, Esc cancels", tui_vehicle_name(t, t->shown),
	            ki.key);
	return TR_EDIT | TR_REDRAW;
}

/* +/-: cmdparse_nudge() for numbers; a word key steps through its words. */
static tui_react
nudge(tui *t, int dir)
{
	const zmp_config *c = tui_shown_config(t);
	zmp_keyinfo ki;
	char val[512], text[600];
	zmp_err e;
	if (c == NULL || config_key_at(c, t->sel, &ki) < 0 ||
	    config_get_text(c, ki.key, val, sizeof val) < 0)
		return TR_NONE;
	if (ki.is_list)   /* which number would +/- move? */
		return tui_message(t, 1, "%s: a list (Enter edits it)", ki.key);
	if (ki.is_text) {
		if (ki.choices == NULL)
			return tui_message(t, 1, "%s: not a number (Enter edits it)", ki.key);
		int i = 0, n = 0;
		while (ki.choices[n])
			n++;
		while (i < n && strcmp(ki.choices[i], val) != 0)
			i++;
		i = n > 0 ? ((i < n ? i : 0) + dir + n) % n : 0;
		snprintf(text, sizeof text, "%s", n > 0 ? ki.choices[i] : val);
	} else if (cmdparse_nudge(val, ki.is_integer, dir, text, sizeof text) < 0)
		return tui_message(t, 1, "%s: cannot nudge \"%s\"", ki.key, val);
	if (session_set(&t->ses, t->shown, ki.key, text, &e) < 0)
		return tui_message(t, 1, "%s", e.msg);
	return cmd_edited(t, ki.key);
}

/* KEY holds TEXT; with WHOLE, as a word of it (between the key's start or
 * end, '_' and '.': "rack" in "payload.rack.mass", "mass" in
 * "sprung_mass"). */
static int
key_matches(const char *key, const char *text, int whole)
{
	size_t n = strlen(text);
	for (const char *p = strstr(key, text); p; p = strstr(p + 1, text)) {
		if (!whole)
			return 1;
		int before = p == key || p[-1] == '_' || p[-1] == '.';
		int after = p[n] == '\0' || p[n] == '_' || p[n] == '.';
		if (before && after)
			return 1;
	}
	return 0;
}

int
keys_find(tui *t, const char *text, int from_next)
{
	const zmp_config *c = tui_shown_config(t);
	int n = key_count(t);
	if (c == NULL || text == NULL || *text == '\0' || n == 0)
		return -1;
	/* whole-word matches first ("rack" is payload.rack.mass, not
	 * track_width), then any; each pass from the row after the selection */
	for (int whole = 1; whole >= 0; whole--)
		for (int k = 0; k < n; k++) {
			int i = (t->sel + k + (from_next ? 1 : 0)) % n;
			zmp_keyinfo ki;
			if (config_key_at(c, i, &ki) == 0 && key_matches(ki.key, text, whole)) {
				t->sel = i;
				return 0;
			}
		}
	return -1;
}

/* The cursor's grid point moved by D (clamped), kept as a frequency. */
static tui_react
move_cursor(tui *t, int d)
{
	const ses_curve *b = &t->ses.c[SES_BASE];
	int n = b->have_res ? b->res.npoints : 0, i = tui_cursor_index(t);
	if (n == 0 || i < 0)
		return TR_NONE;
	i = d < -n ? 0 : d > n ? n - 1 : i + d;
	if (i >= n)
		i = n - 1;
	if (i < 0)
		i = 0;
	t->fcur_hz = b->res.points[i].freq_hz;
	return TR_REDRAW;
}

/* The editor panel's keys: selection, page, edit, nudge; -1 for a key
 * that is none of them. */
static tui_react
key_editor(tui *t, int ch, int *known)
{
	int page = LINES / 2 > 1 ? LINES / 2 : 1;
	tui_react r = TR_REDRAW;

	*known = 1;
	switch (ch) {
	case KEY_UP: case 'k': t->sel--; break;
	case KEY_DOWN: case 'j': t->sel++; break;
	case KEY_PPAGE: t->sel -= page; break;
	case KEY_NPAGE: t->sel += page; break;
	case 'g': t->sel = 0; break;
	case 'G': t->sel = key_count(t) - 1; break;
	case '\r': case '\n': case KEY_ENTER:
		r = begin_edit(t);
		break;
	case '+': case '=':
		r = nudge(t, 1);
		break;
	case '-': case '_':
		r = nudge(t, -1);
		break;
	default:
		*known = 0;
		break;
	}
	if (t->sel >= key_count(t))
		t->sel = key_count(t) - 1;
	if (t->sel < 0)
		t->sel = 0;
	return r;
}

/* u / Ctrl-R */
static tui_react
key_undo(tui *t, int redo)
{
	char what[128];

	if ((redo ? session_redo(&t->ses, what, sizeof what)
	          : session_undo(&t->ses, what, sizeof what)) < 0)
		return tui_message(t, 1, "nothing to %s", redo ? "redo" : "undo");
	tui_message(t, 0, "%s: %s", redo ? "redone" : "undone", what);
	return tui_after_edit(t);
}

/* An unbound key says so, instead of doing nothing. */
static tui_react
key_unknown(tui *t, int ch)
{
	char name[32];
	if (ch >= 1 && ch < 27)
		snprintf(name, sizeof name, "Ctrl-%c", 'A' + ch - 1);
	else if (ch > 32 && ch < 127)
		snprintf(name, sizeof name, "'%c'", ch);
	else {
		const char *kn = keyname(ch);
		snprintf(name, sizeof name, "%s", kn ? kn : "that key");
	}
	return tui_message(t, 1, "%s: no such key here (? lists the keys)", name);
}

/* 'p' (and Up/Down with the plots' focus): the second of two Bode plots,
 * phase or delta - or why there is nothing to switch. */
static tui_react
key_second_plot(tui *t)
{
	if (t->ses.c[SES_VAR].cfg == NULL || !t->ses.c[SES_VAR].have_res)
		return tui_message(t, 1, "p: no variant, so no delta plot: the second plot is "
		                   "the phase (:variant FILE)");
	if (t->view == VIEW_BODE && draw_plots_three(t, LINES))
		return tui_message(t, 1, "p: gain, phase and delta are all shown (p picks the "
		                   "second plot when only two fit)");
	t->lower = !t->lower;
	t->lower_set = 1;
	return tui_message(t, 0, "second plot: %s%s", t->lower == LOWER_DELTA ? "delta"
	                   : "phase", t->view == VIEW_BODE ? ""
	                   : " (in the Bode plots: Esc shows them)");
}

/* The trace view's own keys (its row in TUI_VIEWS): ] and [ scroll the
 * plots when not all four fit. */
tui_react
keys_trace(tui *t, int ch, int *known)
{
	*known = ch == ']' || ch == '[';
	if (!*known)
		return TR_NONE;
	t->trace_top += ch == ']' ? 1 : -1;
	return TR_REDRAW;
}

static tui_react
key_view(tui *t, int ch, int *known)
{
	int v = view_for_hotkey(t->view, ch);
	*known = 1;
	if (v >= 0)   /* 't', 'a': from the view table */
		return tui_set_view(t, (tui_view_id)v);
	switch (ch) {
	case '\t':
		t->panel = t->panel == PANEL_EDITOR ? PANEL_PLOT : PANEL_EDITOR;
		return tui_message(t, 0, t->panel == PANEL_PLOT
		                   ? "focus: plots (Up/Down switch the second plot; Tab: editor)"
		                   : "focus: editor (Up/Down select a parameter; Tab: plots)");
	case 'v':
		if (t->ses.c[SES_VAR].cfg == NULL)
			return tui_message(t, 1, "no variant loaded (:variant FILE)");
		t->shown = !t->shown;
		return tui_message(t, 0, "showing the %s's parameters",
		                   tui_vehicle_name(t, t->shown));
	case 'p':
		return key_second_plot(t);
	case 'c':
		t->cop_overlay = !t->cop_overlay;
		return tui_message(t, 0, t->cop_overlay ? "y_cop shown over y_zmp (c hides it)"
		                   : "y_cop hidden");
	case KEY_LEFT: case 'h':
		return move_cursor(t, -1);
	case KEY_RIGHT: case 'l':
		return move_cursor(t, 1);
	case KEY_HOME: case '0':
		return move_cursor(t, -100000);
	case KEY_END: case '$':
		return move_cursor(t, 100000);
	default:
		*known = 0;
		return TR_NONE;
	}
}

tui_react
keys_normal(tui *t, int ch)
{
	if (t->too_small && ch != 'q' && ch != 3)
		return TR_NONE;
	if (draw_msg_two_lines(t, COLS))
		t->msg[0] = '\0';   /* read: the status row is the sweep's again */
	int known = 0;
	tui_react r = TR_NONE;
	if (tui_views[t->view].key)   /* the view's own keys first */
		r = tui_views[t->view].key(t, ch, &known);
	if (known)
		return r;
	r = key_view(t, ch, &known);
	if (known)
		return r;
	switch (ch) {
	case 'q':
		return tui_request_quit(t, 0);
	case ':':
		t->msg[0] = '\0';
		return TR_COMMAND | TR_REDRAW;
	case '/':
		t->msg[0] = '\0';
		return TR_FIND | TR_REDRAW;
	case 'n':
		if (t->find_last[0] == '\0')
			return tui_message(t, 1, "no find to repeat (/ finds a parameter)");
		if (keys_find(t, t->find_last, 1) < 0)
			return tui_message(t, 1, "/%s: no such key", t->find_last);
		return tui_message(t, 0, "/%s (n: next)", t->find_last);
	case '?':
		return TR_HELP;
	case 'u':
		return key_undo(t, 0);
	case 18: /* Ctrl-R */
		return key_undo(t, 1);
	case 26: /* Ctrl-Z: raw mode, so it is a key, not SIGTSTP */
		return TR_SUSPEND;
	case 3: /* Ctrl-C: raw mode, so it is a key, not SIGINT */
		if (session_cancel(&t->ses))
			return tui_message(t, 0, "sweep cancelled: unfinished points show the "
			                   "analytic preview (:run restarts it)");
		return tui_message(t, 0, "nothing running (q quits)");
	case 12: /* Ctrl-L */
		return TR_CLEAR | TR_REDRAW;
	case 27: /* Esc: from any view back to the Bode plots; there, only clear */
		return tui_set_view(t, VIEW_BODE);
	default:
		break;
	}
	if (t->panel == PANEL_PLOT) {
		if (ch == KEY_UP || ch == KEY_DOWN || ch == 'j' || ch == 'k')
			return key_second_plot(t);
	} else {
		r = key_editor(t, ch, &known);
		if (known)
			return r;
	}
	return key_unknown(t, ch);
}
